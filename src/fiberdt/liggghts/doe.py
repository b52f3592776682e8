"""The LIGGGHTS bisection DOE: full factorial E x beta x velocity, split
into shards, one bisection per point; the velocity effect; and the chain
validation against the eigen theory."""

from __future__ import annotations

import itertools
import json
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from ..amplification import AmplificationMaps
from ..chain import Chain
from ..material import Material
from ..reference_steps import guo_step
from ..stability import chain_critical_time_step
from .bisection import BisectionResult, bisect_critical_step
from .deck import Case
from .model import GluedBondModel, ImpactContact
from .worker import Worker, run_request

DOE_COLUMNS = [
    "youngs_modulus",
    "beta",
    "velocity",
    "geometry",
    "dt_crit",
    "dt_guo",
    "runs",
    "steps",
    "wall_s",
    "verdict_history",
    "dt_ratio",
    "dt_predicted",
    "dt_unstable",
    "damping_mass",
    "start",
    "worker_restarts",
]

VALIDATION_COLUMNS = [
    "n_particles",
    "beta",
    "damping_mass",
    "youngs_modulus",
    "dt_guo",
    "dt_measured",
    "dt_predicted",
    "rel_error",
    "dt_unstable",
    "runs",
]


@dataclass(frozen=True)
class BisectionSettings:
    steps: int = 4000  # after contact
    time: float | None = None  # after contact, s; replaces steps when set
    chunk: int = 10
    ke_tolerance: float = 1e-6
    tolerance: float = 1e-3
    start: str = "bracketed"
    bracket: float = 1.1
    blind_first_guess: float = 1e-6
    max_runs: int = 80


@dataclass(frozen=True)
class FiberSetup:
    geometry: str = "head_on"
    spheres: int = 11
    gap: float = 0.001
    model: GluedBondModel = field(default_factory=GluedBondModel)
    impact: ImpactContact = field(default_factory=ImpactContact)

    def case(self, material, youngs_modulus, beta, damping_mass, velocity, *, geometry=None, seed=0) -> Case:
        return Case(
            geometry=geometry or self.geometry,
            spheres=self.spheres,
            material=material,
            youngs_modulus=youngs_modulus,
            beta=beta,
            damping_mass=damping_mass,
            velocity=velocity,
            gap=self.gap,
            model=self.model,
            impact=self.impact,
            seed=seed,
        )


def settings_from_config(config: dict) -> tuple[FiberSetup, BisectionSettings]:
    """The fiber setup and bisection settings of a validated study config."""
    lig = config["liggghts"]
    bis = lig["bisection"]
    setup = FiberSetup(
        geometry=lig["geometry"],
        spheres=lig["spheres_per_fiber"],
        gap=lig["gap"],
        model=GluedBondModel(**lig["model"]),
        impact=ImpactContact(**lig["impact"]),
    )
    settings = BisectionSettings(
        steps=lig["steps"],
        time=lig["time"],
        chunk=lig["chunk_steps"],
        ke_tolerance=lig["ke_tolerance"],
        tolerance=bis["tolerance"],
        start=bis["start"],
        bracket=bis["bracket"],
        blind_first_guess=bis["first_guess"],
        max_runs=bis["max_runs"],
    )
    return setup, settings


def doe_points(youngs_moduli, betas, velocities) -> list[tuple[float, float, float]]:
    return [(float(e), float(b), float(v)) for e, b, v in itertools.product(youngs_moduli, betas, velocities)]


def shard_points(points: list, index: int, count: int) -> list:
    """Interleaved shards: neighbouring points (similar cost) go to different shards."""
    if not 0 <= index < count:
        raise ValueError(f"shard index {index} outside 0..{count - 1}")
    return points[index::count]


def predicted_step(maps: AmplificationMaps, material: Material, youngs_modulus: float, beta: float, damping_mass: str, spheres: int) -> float:
    """The library's exact ``vv`` step of an axial chain of one fiber."""
    return chain_critical_time_step(maps, Chain(spheres, material.bond_frequency(youngs_modulus), beta, damping_mass))


def bisect_case(worker: Worker, case: Case, guess: float, settings: BisectionSettings) -> BisectionResult:
    def verdict(dt: float):
        steps = settings.steps if settings.time is None else math.ceil(settings.time / dt)
        return worker.run(run_request(case, dt, steps, chunk=settings.chunk, ke_tolerance=settings.ke_tolerance))

    start_guess = guess if settings.start == "bracketed" else settings.blind_first_guess
    return bisect_critical_step(
        verdict,
        start_guess,
        start=settings.start,
        tolerance=settings.tolerance,
        bracket=settings.bracket,
        max_runs=settings.max_runs,
    )


def history_json(result: BisectionResult) -> str:
    return json.dumps(
        [{"dt": t.dt, "stable": t.stable, "steps": t.steps, "reason": t.reason} for t in result.trials],
        separators=(",", ":"),
    )


def run_points(
    worker: Worker,
    maps: AmplificationMaps,
    material: Material,
    setup: FiberSetup,
    settings: BisectionSettings,
    damping_mass: str,
    points: list[tuple[float, float, float]],
    progress: Callable[[str], None] | None = None,
) -> pd.DataFrame:
    rows = []
    for number, (youngs_modulus, beta, velocity) in enumerate(points, start=1):
        start = time.perf_counter()
        restarts = worker.restarts
        case = setup.case(material, youngs_modulus, beta, damping_mass, velocity)
        guess = predicted_step(maps, material, youngs_modulus, beta, damping_mass, setup.spheres)
        result = bisect_case(worker, case, guess, settings)
        dt_guo = guo_step(material, youngs_modulus)
        rows.append(
            {
                "youngs_modulus": youngs_modulus,
                "beta": beta,
                "velocity": velocity,
                "geometry": setup.geometry,
                "dt_crit": result.dt_stable,
                "dt_guo": dt_guo,
                "runs": result.runs,
                "steps": result.steps,
                "wall_s": time.perf_counter() - start,
                "verdict_history": history_json(result),
                "dt_ratio": result.dt_stable / dt_guo,
                "dt_predicted": guess,
                "dt_unstable": result.dt_unstable,
                "damping_mass": damping_mass,
                "start": settings.start,
                "worker_restarts": worker.restarts - restarts,
            }
        )
        if progress:
            progress(
                f"point {number}/{len(points)}: E={youngs_modulus:.4g} beta={beta:.4g} v={velocity:g} "
                f"dt_crit={result.dt_stable:.6g} s ({result.dt_stable / guess:.4f} x vv prediction), "
                f"{result.runs} runs, {rows[-1]['wall_s']:.2f} s"
            )
    return pd.DataFrame(rows, columns=DOE_COLUMNS)


def velocity_effect(doe: pd.DataFrame) -> pd.DataFrame:
    """Per (E, beta, geometry, damping mass): percent difference of the
    critical step at each velocity level against the lowest level."""
    keys = ["youngs_modulus", "beta", "geometry", "damping_mass"]
    rows = []
    for key, group in doe.groupby(keys, sort=True):
        group = group.sort_values("velocity")
        reference = group.iloc[0]
        for _, other in group.iloc[1:].iterrows():
            rows.append(
                {
                    **dict(zip(keys, key, strict=True)),
                    "velocity_ref": reference.velocity,
                    "velocity": other.velocity,
                    "dt_ref": reference.dt_crit,
                    "dt": other.dt_crit,
                    "percent_difference": 100.0 * (other.dt_crit / reference.dt_crit - 1.0)
                    if reference.dt_crit > 0
                    else np.nan,
                }
            )
    return pd.DataFrame(
        rows, columns=[*keys, "velocity_ref", "velocity", "dt_ref", "dt", "percent_difference"]
    )


def chain_validation(
    worker: Worker,
    maps: AmplificationMaps,
    material: Material,
    setup: FiberSetup,
    settings: BisectionSettings,
    damping_mass: str,
    youngs_modulus: float,
    betas,
    perturbation: float,
    progress: Callable[[str], None] | None = None,
) -> pd.DataFrame:
    """A single straight chain, axial random velocities: measured critical
    step against the library's ``vv`` prediction for the same N, stiffness
    (contact plus harmonic: ``K_n A_b``) and damping convention."""
    rows = []
    for beta in betas:
        case = setup.case(material, youngs_modulus, float(beta), damping_mass, perturbation, geometry="chain")
        predicted = predicted_step(maps, material, youngs_modulus, float(beta), damping_mass, setup.spheres)
        result = bisect_case(worker, case, predicted, settings)
        rows.append(
            {
                "n_particles": setup.spheres,
                "beta": float(beta),
                "damping_mass": damping_mass,
                "youngs_modulus": youngs_modulus,
                "dt_guo": guo_step(material, youngs_modulus),
                "dt_measured": result.dt_stable,
                "dt_predicted": predicted,
                "rel_error": result.dt_stable / predicted - 1.0,
                "dt_unstable": result.dt_unstable,
                "runs": result.runs,
            }
        )
        if progress:
            progress(f"chain beta={beta:g}: measured {result.dt_stable:.6g} s, predicted {predicted:.6g} s ({rows[-1]['rel_error']:+.3%})")
    return pd.DataFrame(rows, columns=VALIDATION_COLUMNS)
