"""The cost of each method side by side, from the pipeline's own measurements."""

from __future__ import annotations

import json
from collections.abc import Mapping

import numpy as np
import pandas as pd

from .plan import BLIND_ENERGY

#: ``seconds_per_point`` and ``seconds_total`` are on the clock ``clock``
#: names: ``CPU`` (Snakemake's benchmark, or the solver sample's process
#: time) or ``wall`` (LIGGGHTS' in-process wall time, all its runs). Every
#: ``method`` is one row: one cost figure per method.
COST_COLUMNS = ["method", "detail", "points", "clock", "seconds_per_point", "seconds_total", "runs_per_point", "source"]

#: How the cost table and every sentence quoting it print its numbers.
COST_FORMATS = {"seconds_per_point": "{:.3g}", "seconds_total": "{:.3g}", "runs_per_point": "{:.1f}"}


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
    liggghts: Mapping[str, pd.DataFrame],
    blind: Mapping[str, pd.DataFrame],
) -> pd.DataFrame:
    """The cost of each method side by side, from the pipeline's own
    measurements: Snakemake's benchmark of every job (CPU seconds, start-up
    of each job included) and the in-process times of the solver sample and
    of every LIGGGHTS point. ``source`` says which, and ``extrapolated``
    where a sample's cost per point is multiplied up to the whole DOE.
    ``liggghts`` and ``blind`` map each LIGGGHTS bond's name (as the table
    prints it) to its DOE and blind sample: the first bond's rows are
    ``LIGGGHTS, bracketed start`` and ``LIGGGHTS, blind start``, every other
    bond's name its own (``LIGGGHTS, fork's bond, bracketed start``)."""
    rows = []

    def add(method, detail, points, per_point, total, runs, source):
        clock = "wall" if method.startswith("LIGGGHTS") else "CPU"
        rows.append(dict(zip(COST_COLUMNS, [method, detail, points, clock, per_point, total, runs, source], strict=True)))

    sampled = solver_sample is not None and len(solver_sample) > 0
    # the eigen jobs' benchmark only where no in-process sample times the
    # solvers: beside it, it was a second figure for the modal solver
    # (0.00556 s with job start-up against 0.002 s in process)
    if eigen_points and not sampled:
        total = float(eigen_benchmarks.cpu_time.sum())
        add(
            "eigen DOE jobs (modal solver)",
            "whole eigen DOE (every scheme, N, convention), job start-up included",
            eigen_points,
            total / eigen_points,
            total,
            np.nan,
            "benchmark",
        )
    if sampled:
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
            "3D fiber DOE jobs",
            "whole 3D DOE (every model, scheme, N, convention), job start-up included",
            fiber3d_points,
            total / fiber3d_points,
            total,
            np.nan,
            "benchmark",
        )
    for k, (bond, doe) in enumerate(liggghts.items()):
        if len(doe):
            _liggghts_rows(add, "LIGGGHTS" if k == 0 else f"LIGGGHTS, {bond}", bond, doe, blind.get(bond))
    return pd.DataFrame(rows, columns=COST_COLUMNS)


def _liggghts_rows(add, name: str, bond: str, liggghts: pd.DataFrame, blind: pd.DataFrame | None) -> None:
    """The rows of one LIGGGHTS bond: its whole DOE from the bracketed
    start, the blind sample's points from both starts."""

    def measured(method: str, detail: str, points: pd.DataFrame) -> None:
        """A row of measured points: their count, mean and total wall time, mean runs."""
        add(method, detail, len(points), float(points.wall_s.mean()), float(points.wall_s.sum()), float(points.runs.mean()), "measured")

    measured(f"{name}, bracketed start", f"whole LIGGGHTS DOE ({bond}), in-process wall time per point", liggghts)
    if blind is not None and len(blind):
        keys = ["youngs_modulus", "beta", "velocity", "geometry", "damping_mass"]
        same = liggghts.merge(blind[keys], on=keys)
        # the sample's DOE points, each bisected in every convention (the paper's "12 DOE points")
        sample = f"{len(blind.drop_duplicates(keys[:-1]))} DOE points x {blind.damping_mass.nunique()} conventions"
        measured(f"{name}, bracketed start, blind-sample points", f"the blind sample's {sample}", same)
        per_point = float(blind.wall_s.mean())
        # the first guess as the runs took it (the first trial of a bisection), not a typed number
        first_guess = json.loads(blind.verdict_history.iloc[0])[0]["dt"]
        # a crashed run is an unstable verdict, its restart of the worker part of the wall time
        restarts = int(blind.worker_restarts.sum()) if "worker_restarts" in blind else 0
        crashed = f"; {restarts} runs crashed the worker (each restarted, its run unstable)" if restarts else ""
        add(
            f"{name}, blind start",
            f"first guess {first_guess:g} s, {BLIND_ENERGY} kinetic energy as the criterion; a sample of {sample}{crashed}; "
            "whole-DOE total extrapolated",
            len(liggghts),
            per_point,
            per_point * len(liggghts),
            float(blind.runs.mean()),
            "measured sample, extrapolated",
        )
