"""Side-by-side comparison of the methods, for the notebooks and the paper.

The reference for "safe" is the step the DEM code can really take: the
LIGGGHTS bisection where the study ran it, otherwise the exact velocity-Verlet
map (the integrator LIGGGHTS runs). A method whose step exceeds the reference
is unsafe (the simulation would go unstable), one below it is conservative
(the simulation runs slower than it needs to).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd

from .reference_steps import model_ratio
from .regression import alpha_row

VERDICTS = ("unsafe", "agrees", "conservative")


def ratio_curves(
    eigen: Mapping[str, pd.DataFrame],
    liggghts: pd.DataFrame | None = None,
    fiber3d: Mapping[str, pd.DataFrame] | None = None,
) -> pd.DataFrame:
    """``dt / dt_Guo`` against beta per method. Eigen and 3D ratios do not
    depend on E; their mean over E is taken (method names: the scheme, and
    ``fiber3d_<model>`` for the 3D fiber under vv). LIGGGHTS takes, per
    beta, the smallest ratio over E, velocity and geometry: the step that is
    stable for all of them."""
    frames = []
    for scheme, doe in eigen.items():
        curve = doe.groupby("beta", as_index=False).dt_ratio.mean()
        frames.append(curve.assign(method=scheme))
    for model, doe in (fiber3d or {}).items():
        curve = doe.groupby("beta", as_index=False).dt_ratio.mean()
        frames.append(curve.assign(method=f"fiber3d_{model}"))
    if liggghts is not None and len(liggghts):
        curve = liggghts.groupby("beta", as_index=False).dt_ratio.min()
        frames.append(curve.assign(method="liggghts"))
    if not frames:
        return pd.DataFrame(columns=["beta", "dt_ratio", "method"])
    return pd.concat(frames, ignore_index=True)[["method", "beta", "dt_ratio"]]


#: The step a DEM user can really take, best first: LIGGGHTS where it ran
#: at this N, else the exact Verlet step of the 3D fiber, else of the chain.
REFERENCE_ORDER = ("liggghts", "fiber3d_guo", "fiber3d_composite", "vv")


def safety(curves: pd.DataFrame, tolerance: float = 0.01) -> pd.DataFrame:
    """Per method and beta: the ratio of its step to the reference (the
    first of :data:`REFERENCE_ORDER` present) and the verdict (``unsafe``
    above ``1 + tolerance``, ``conservative`` below ``1 - tolerance``).
    Beta = 0 rows of a method with a zero step (undamped Euler) are
    conservative: no step is stable."""
    reference_name = next((m for m in REFERENCE_ORDER if m in set(curves.method)), None)
    if reference_name is None:
        return pd.DataFrame(columns=["method", "beta", "reference", "ratio", "verdict"])
    reference = curves[curves.method == reference_name].set_index("beta").dt_ratio
    rows = []
    for _, row in curves[curves.method != reference_name].iterrows():
        if row.beta not in reference.index:
            continue
        ratio = row.dt_ratio / reference[row.beta]
        verdict = "unsafe" if ratio > 1 + tolerance else "conservative" if ratio < 1 - tolerance else "agrees"
        rows.append({"method": row.method, "beta": row.beta, "reference": reference_name, "ratio": ratio, "verdict": verdict})
    return pd.DataFrame(rows, columns=["method", "beta", "reference", "ratio", "verdict"])


def safety_summary(table: pd.DataFrame) -> pd.DataFrame:
    """Per method: how many beta levels are unsafe, agree, conservative, and
    the extreme ratios to the reference."""
    if table.empty:
        return pd.DataFrame(columns=["method", "reference", *VERDICTS, "min_ratio", "max_ratio"])
    counts = table.pivot_table(index=["method", "reference"], columns="verdict", values="beta", aggfunc="count", fill_value=0)
    counts = counts.reindex(columns=list(VERDICTS), fill_value=0)
    extremes = table.groupby(["method", "reference"]).ratio.agg(min_ratio="min", max_ratio="max")
    return counts.join(extremes).reset_index()


PUBLISHED_COLUMNS = ["method", "scheme", "system", "n_particles", "alpha", "adj_r2", "damping_mass", "reference_step", "convention_source"]


def read_published(path) -> pd.DataFrame:
    """The study's published values (comment lines carry the citation).

    Raises
    ------
    ValueError
        The file lacks a column or a value is not one this pipeline knows.
    """
    frame = pd.read_csv(path, comment="#")
    missing = [c for c in PUBLISHED_COLUMNS if c not in frame.columns]
    if missing:
        raise ValueError(f"published values {path}: missing columns {', '.join(missing)}")
    if not frame.convention_source.isin(["stated", "inferred"]).all():
        raise ValueError(f"published values {path}: convention_source must be stated or inferred")
    return frame


def _linearized(alpha: pd.DataFrame | None, method: str, scheme: str, n: int, damping_mass: str, reference: str, system=None):
    """The linearised alpha of one case, NaN where the table has none."""
    row = alpha_row(alpha, method, scheme, n, "linearized", damping_mass, system=system, reference_step=reference)
    return np.nan if row is None else float(row.alpha)


def reconciliation(
    published: pd.DataFrame,
    alpha: pd.DataFrame,
    damping_masses: list[str],
    geometries: list[str],
    reference_steps=("dt_guo", "sqrt_me_k"),
) -> pd.DataFrame:
    """The published values compared like with like: one row per (published
    value, damping mass, reference step), with this pipeline's linearised
    alpha for the same scheme and N from the axial chain, the 3D fiber of
    Guo's bond and of the composite bond, and LIGGGHTS per geometry (the
    LIGGGHTS columns only where N is the fiber's). ``published_convention``
    marks the row of the convention the published value belongs to
    (``convention_source`` says whether stated or inferred)."""
    rows = []
    ligghts_n = alpha[alpha.method == "liggghts"].n_particles.unique() if len(alpha) else []
    for _, pub in published.iterrows():
        for dm in damping_masses:
            for reference in reference_steps:
                row = {
                    "method": pub.method,
                    "system": pub.system,
                    "n_particles": int(pub.n_particles),
                    "published_alpha": float(pub.alpha),
                    "damping_mass": dm,
                    "reference_step": reference,
                    "convention_source": pub.convention_source,
                    "published_convention": bool(dm == pub.damping_mass and reference == pub.reference_step),
                    "alpha_axial": _linearized(alpha, "eigen", pub.scheme, pub.n_particles, dm, reference),
                    "alpha_fiber3d_guo": _linearized(alpha, "fiber3d", pub.scheme, pub.n_particles, dm, reference, "guo"),
                    "alpha_fiber3d_composite": _linearized(alpha, "fiber3d", pub.scheme, pub.n_particles, dm, reference, "composite"),
                }
                for geometry in geometries:
                    same_fiber = pub.scheme == "vv" and int(pub.n_particles) in set(ligghts_n)
                    value = _linearized(alpha, "liggghts", "vv", pub.n_particles, dm, reference, geometry) if same_fiber else np.nan
                    row[f"alpha_liggghts_{geometry}"] = value
                rows.append(row)
    return pd.DataFrame(rows)


FORK_COLUMNS = ["n_particles", "beta", "damping_mass", "dt_exact", "dt_fork", "fork_over_exact", "safe", "binding_mode"]


def fork_verdict(sweeps: list[pd.DataFrame], fork_alpha: float) -> pd.DataFrame:
    """The fork's recommended step ``sqrt(Me / K) / (1 + alpha beta)`` against
    the exact 3D critical step of Guo's bond (vv), per N, beta and damping
    convention of the sweeps: ``fork_over_exact`` above 1 is unsafe."""
    frames = []
    for sweep in sweeps:
        frame = sweep.copy()
        frame["dt_fork"] = frame.dt_sqrt_me_k * model_ratio(fork_alpha, frame.beta)
        frame["dt_exact"] = frame.dt_crit
        frame["fork_over_exact"] = frame.dt_fork / frame.dt_exact
        frame["safe"] = frame.fork_over_exact <= 1.0
        frames.append(frame[FORK_COLUMNS])
    return pd.concat(frames, ignore_index=True) if frames else pd.DataFrame(columns=FORK_COLUMNS)


COST_COLUMNS = ["method", "detail", "points", "cpu_per_point_s", "cpu_total_s", "runs_per_point", "source"]


def read_benchmarks(paths) -> pd.DataFrame:
    """Snakemake benchmark files (one row each): wall ``s`` and ``cpu_time``."""
    frames = [pd.read_csv(p, sep="\t") for p in paths]
    return pd.concat(frames, ignore_index=True) if frames else pd.DataFrame(columns=["s", "cpu_time"])


def method_costs(
    eigen_benchmarks: pd.DataFrame,
    eigen_points: int,
    solver_sample: pd.DataFrame | None,
    fiber3d_benchmarks: pd.DataFrame,
    fiber3d_points: int,
    liggghts: pd.DataFrame | None,
    blind: pd.DataFrame | None,
) -> pd.DataFrame:
    """The cost of each method side by side, from the pipeline's own
    measurements: Snakemake's benchmark of every job (CPU seconds, start-up
    of each job included) and the in-process times of the solver sample and
    of every LIGGGHTS point. ``source`` says which, and ``extrapolated``
    where a sample's cost per point is multiplied up to the whole DOE."""
    rows = []

    def add(method, detail, points, per_point, total, runs, source):
        rows.append(dict(zip(COST_COLUMNS, [method, detail, points, per_point, total, runs, source], strict=True)))

    if eigen_points:
        total = float(eigen_benchmarks.cpu_time.sum())
        add(
            "eigen, modal solver",
            "whole eigen DOE (every scheme, N, convention)",
            eigen_points,
            total / eigen_points,
            total,
            np.nan,
            "benchmark",
        )
    if solver_sample is not None and len(solver_sample):
        n = int(solver_sample.n_particles.iloc[0])
        for solver in ("modal", "dense"):
            per_point = float(solver_sample[f"cpu_{solver}_s"].mean())
            add(
                f"eigen, {solver} solver",
                f"chain N = {n}, in-process; whole-DOE total extrapolated",
                eigen_points,
                per_point,
                per_point * eigen_points,
                np.nan,
                "measured sample, extrapolated",
            )
    if fiber3d_points:
        total = float(fiber3d_benchmarks.cpu_time.sum())
        add(
            "3D fiber",
            "whole 3D DOE (every model, scheme, N, convention)",
            fiber3d_points,
            total / fiber3d_points,
            total,
            np.nan,
            "benchmark",
        )
    if liggghts is not None and len(liggghts):
        add(
            "LIGGGHTS, bracketed start",
            "whole LIGGGHTS DOE, in-process wall time per point",
            len(liggghts),
            float(liggghts.wall_s.mean()),
            float(liggghts.wall_s.sum()),
            float(liggghts.runs.mean()),
            "measured",
        )
        if blind is not None and len(blind):
            keys = ["youngs_modulus", "beta", "velocity", "geometry", "damping_mass"]
            same = liggghts.merge(blind[keys], on=keys)
            add(
                "LIGGGHTS, bracketed start",
                f"the {len(blind)} points of the blind sample",
                len(same),
                float(same.wall_s.mean()),
                float(same.wall_s.sum()),
                float(same.runs.mean()),
                "measured",
            )
            per_point = float(blind.wall_s.mean())
            add(
                "LIGGGHTS, blind start (1e-6 s)",
                f"a sample of {len(blind)} points; whole-DOE total extrapolated",
                len(liggghts),
                per_point,
                per_point * len(liggghts),
                float(blind.runs.mean()),
                "measured sample, extrapolated",
            )
    return pd.DataFrame(rows, columns=COST_COLUMNS)


PACKAGE_COLUMNS = ["model", "scheme", "damping_mass", "n_particles", "alpha", "source"]


def package_alpha_table(alpha: pd.DataFrame, published: pd.DataFrame) -> pd.DataFrame:
    """The alpha table the package ships for ``fiberdt timestep``: every
    linearised alpha against dt_Guo of the axial chain (model ``axial``) and
    the 3D fiber (``fiber3d_guo``, ``fiber3d_composite``; N = 0 the infinite
    fiber), and the fork's alpha (model ``fork``, from the published values)."""
    rows = alpha[(alpha.fit == "linearized") & (alpha.reference_step == "dt_guo") & alpha.method.isin(["eigen", "fiber3d"])]
    rows = rows.assign(
        model=np.where(rows.method == "eigen", "axial", "fiber3d_" + rows.system),
        source=np.where(rows.method == "eigen", "results/tables/alpha_eigen.csv", "results/tables/alpha_fiber3d*.csv"),
    )
    table = rows[PACKAGE_COLUMNS].drop_duplicates(["model", "scheme", "damping_mass", "n_particles"])
    fork = published[published.method == "liggghts"]
    if len(fork):
        extra = {"model": "fork", "scheme": "vv", "damping_mass": fork.damping_mass.iloc[0], "n_particles": int(fork.n_particles.iloc[0])}
        extra |= {"alpha": float(fork.alpha.iloc[0]), "source": "config/published_values.csv (the fork's getMinDt)"}
        table = pd.concat([table, pd.DataFrame([extra])], ignore_index=True)
    return table.sort_values(["model", "scheme", "damping_mass", "n_particles"], kind="stable").reset_index(drop=True)
