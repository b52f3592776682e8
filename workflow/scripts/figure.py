"""Rules fig_*: one figure (PNG and PDF) from the result tables. The rule's
`figure` param names it; the drawing is in fiberdt.presentation.figures."""

import json

import yaml

from fiberdt.liggghts.dump import read_dump
from fiberdt.presentation import figures
from fiberdt.study.alphas import read_alpha_tables
from fiberdt.study.grid import read_table
from fiberdt.study.reconciliation import read_published
from fiberdt.workflow.logs import log_to

log = log_to(snakemake.log[0])
inputs = snakemake.input
params = snakemake.params


def read_optional(key):
    return read_table(inputs[key]) if key in inputs.keys() else None


def alpha_tables():
    return read_alpha_tables(inputs.alpha) if len(inputs.alpha) else None


def liggghts_doe():
    doe = read_optional("liggghts")
    return None if doe is None else doe[doe.damping_mass == params.damping_mass]


def eigen_frames():
    return {(s, n): read_table(f) for (s, n), f in zip(params.eigen_cases, inputs.eigen, strict=True)}


def fiber3d_frames():
    return {tuple(key): read_table(f) for key, f in zip(params.fiber3d_cases, inputs.fiber3d, strict=True)}


def binding_rows():
    table = read_table(inputs.binding)
    return table[table.damping_mass == params.damping_mass]


def bisection_history():
    row = figures.history_point(read_table(inputs.doe), params.damping_mass, params.geometry)
    return figures.bisection_history(json.loads(row.verdict_history), figures.history_title(row), row.dt_predicted)


def rule_curves():
    curves = read_table(inputs.curves)
    return curves[curves.damping_mass == params.damping_mass]


def fibers():
    with open(inputs.meta) as handle:
        meta = yaml.safe_load(handle)
    return figures.fibers(read_dump(inputs.dump), meta)


DRAW = {
    "dt_vs_beta": lambda: figures.dt_vs_beta(
        eigen_frames(),
        fiber3d_frames(),
        liggghts_doe(),
        alpha_tables(),
        params.youngs_modulus,
        params.hertz_velocity,
        params.liggghts_particles,
    ),
    "dt_vs_youngs_modulus": lambda: figures.dt_vs_youngs_modulus(eigen_frames(), liggghts_doe(), params.beta, params.hertz_velocity),
    "alpha_vs_particles": lambda: figures.alpha_vs_particles(alpha_tables(), read_published(inputs.published), params.damping_mass),
    "residuals": lambda: figures.residuals({tuple(key): read_table(f) for key, f in zip(params.fit_keys, inputs.residuals, strict=True)}),
    "binding_modes": lambda: figures.binding_modes(binding_rows(), params.models),
    "velocity_effect": lambda: figures.velocity_effect(read_table(inputs.effect)),
    "bisection_history": bisection_history,
    "detector": lambda: figures.detector(read_table(inputs.detector), params.tolerance, params.steps, params.ke_tolerance),
    "fibers": fibers,
    "time_step_rules": lambda: figures.time_step_rules(rule_curves()),
}

figure = DRAW[params.figure]()
# A legend entry a reader cannot find (its markers mostly under later ones,
# or drawn like another entry) misleads: say so in the log (the
# presentation test fails on it), draw anyway.
for label, why in figures.legend_problems(figure).items():
    log.warning("hidden legend entry: %s (%s)", label, why)
log.info("%s: legend entries checked", params.figure)
figures.save(figure, snakemake.output.png, snakemake.output.pdf)
