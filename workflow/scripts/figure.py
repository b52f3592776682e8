"""Rules fig_*: one figure (PNG and PDF) from the result tables. The rule's
name says which; the drawing is in fiberdt.figures."""

import json

import pandas as pd
import yaml

from fiberdt import figures
from fiberdt.logs import log_to

log_to(snakemake.log[0])
inputs = snakemake.input
params = snakemake.params
name = snakemake.rule.removeprefix("fig_")


def read_optional(key):
    return pd.read_csv(inputs[key]) if key in inputs.keys() else None


def alpha_tables():
    tables = [pd.read_csv(f) for f in inputs.alpha]
    return pd.concat(tables, ignore_index=True) if tables else None


def liggghts_doe():
    doe = read_optional("liggghts")
    return None if doe is None else doe[doe.damping_mass == params.damping_mass]


def eigen_frames():
    return {(s, n): pd.read_csv(f) for (s, n), f in zip(params.eigen_cases, inputs.eigen, strict=True)}


if name == "dt_vs_beta":
    fig = figures.dt_vs_beta(eigen_frames(), liggghts_doe(), alpha_tables(), params.youngs_modulus, params.liggghts_particles)
elif name == "dt_vs_youngs_modulus":
    fig = figures.dt_vs_youngs_modulus(eigen_frames(), liggghts_doe(), params.beta)
elif name == "alpha_vs_particles":
    published = pd.read_csv(inputs.published, comment="#")
    fig = figures.alpha_vs_particles(alpha_tables(), published, params.damping_mass)
elif name == "residuals":
    fits = {tuple(key): pd.read_csv(f) for key, f in zip(params.fit_keys, inputs.residuals, strict=True)}
    fig = figures.residuals(fits)
elif name == "velocity_effect":
    fig = figures.velocity_effect(pd.read_csv(inputs.effect))
elif name == "bisection_history":
    row = figures.history_point(pd.read_csv(inputs.doe), params.damping_mass)
    title = f"E = {row.youngs_modulus / 1e9:.3g} GPa, beta = {row.beta:.4g}, v = {row.velocity:g} m/s ({row.damping_mass})"
    fig = figures.bisection_history(json.loads(row.verdict_history), title, row.dt_predicted)
elif name == "fibers":
    meta = yaml.safe_load(open(inputs.meta))
    fig = figures.fibers(figures.read_dump(inputs.dump), meta["dt"], meta["geometry"])
else:
    raise SystemExit(f"no figure named {name!r}")
figures.save(fig, snakemake.output.png, snakemake.output.pdf)
