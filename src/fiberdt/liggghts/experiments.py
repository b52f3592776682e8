"""The LIGGGHTS experiments: the bisection DOE (one bisection per point of
the study's E x beta x velocity x geometry factorial, in shards the plan
deals out), the velocity effect, the chain validation against the eigen
theory, the detector's bias and the dumped snapshot (docs/liggghts.md)."""

from __future__ import annotations

import json
import os
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import pandas as pd

from ..physics.amplification import AmplificationMaps
from ..physics.bonds import GluedBondModel
from ..physics.fiber import Fiber
from ..physics.fiber3d import FAMILIES, critical_steps
from ..physics.material import Material
from ..physics.reference_steps import fork_reference_step
from ..study.settings import BisectionSettings, FiberSetup
from .bisection import BisectionResult, RunFailed, RunResult, Trial, bisect_critical_step
from .capi import LIBRARY_VARIABLE, LiggghtsNotFound, source_built_library
from .deck import FIBER_STYLE_BONDS, Case, run_request
from .worker import Worker, check_steps

#: The mode families each collision can excite. Head-on fibers stay on
#: their common axis (forces and velocities along x only), so only axial
#: modes move; the other collisions move every family.
GEOMETRY_FAMILIES = {"head_on": ("axial",), "crosswise": FAMILIES, "oblique": FAMILIES}
#: The family a chain perturbation excites.
PERTURBATION_FAMILY = {"axial": "axial", "lateral": "bending", "twist": "twist"}


def excited_families(case: Case) -> tuple[str, ...]:
    """The mode families ``case`` moves: its geometry's, or the family of a
    chain's perturbation."""
    if case.geometry == "chain":
        return (PERTURBATION_FAMILY[case.perturbation],)
    return GEOMETRY_FAMILIES[case.geometry]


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
    "predicted_mode",
    "dt_axial",
    "dt_sqrt_me_k",
    "cpu_s",
    "bond",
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
    "perturbation",
    "family",
    "bond",
]


def predicted_step(
    maps: AmplificationMaps, fiber: Fiber, families=FAMILIES, model: GluedBondModel | None = None, bond: str = "composite"
) -> tuple[float, str]:
    """The exact step (s) of the 3D fiber of ``bond``'s eigen model (the
    composite one with the glued composition ``model``) over the mode
    ``families`` a case excites, and the family that sets it."""
    return binding_step(critical_steps(maps, fiber, bond, glued=model), families)


def binding_step(steps, families) -> tuple[float, str]:
    """The smallest of a fiber's family ``steps`` over ``families``, and its family."""
    step, family = min((getattr(steps, f), f) for f in families)
    return step, family


#: A snapshot run stops only on a blow-up (the kinetic energy doubled): it
#: is drawn, not judged, and must run its whole length.
SNAPSHOT_KE_TOLERANCE = 1.0


def snapshot(worker: Worker, case: Case, dt: float, steps: int, *, every: int, chunk: int) -> RunResult:
    """Run ``case`` in the worker for ``steps`` after contact at step ``dt``
    (s), dumping positions every ``every`` steps into the worker's directory
    (:data:`fiberdt.liggghts.dump.DUMP_FILE`); a RuntimeError if it does not
    run its whole length stably."""
    request = run_request(case, dt, steps, chunk=chunk, ke_tolerance=SNAPSHOT_KE_TOLERANCE, dump_every=every)
    result = worker.run(request)
    if not result.stable or result.steps != request["steps"]:
        raise RuntimeError(f"the snapshot run at dt = {dt:g} s ended {result.verdict} after {result.steps} steps: {result.reason}")
    return result


def history_json(result: BisectionResult) -> str:
    """Every run of a bisection as compact JSON: step, verdict, steps, reason."""
    return json.dumps(
        [{"dt": t.dt, "stable": t.stable, "steps": t.steps, "reason": t.reason} for t in result.trials],
        separators=(",", ":"),
    )


@dataclass
class Experiment:
    """What every LIGGGHTS experiment of a study shares: the worker, the
    ``vv`` maps of the prediction, the material, the fibers and the
    bisection settings."""

    worker: Worker
    maps: AmplificationMaps
    material: Material
    setup: FiberSetup
    settings: BisectionSettings
    _predictions: dict = field(default_factory=dict, init=False, repr=False)

    def __post_init__(self) -> None:
        if self.setup.bond in FIBER_STYLE_BONDS and not os.environ.get(LIBRARY_VARIABLE):
            # bond_style fiber is only in the library built from source: use
            # this checkout's build, so that a bare `snakemake` runs the
            # default study as `make reproduce` does (the worker inherits it).
            built = source_built_library()
            if built is not None:
                os.environ[LIBRARY_VARIABLE] = built
        if self.setup.bond in FIBER_STYLE_BONDS and not os.environ.get(LIBRARY_VARIABLE):
            raise LiggghtsNotFound(
                f"the {self.setup.bond} bond (bond_style fiber) needs LIGGGHTS built from source: run `make setup`, then "
                f"export {LIBRARY_VARIABLE}=$(src/liggghts/build.sh --print-library) (make reproduce and make test do)"
            )

    def fiber(self, youngs_modulus: float, beta: float, damping_mass: str) -> Fiber:
        """One fiber of the study."""
        return self.setup.fiber(self.material, youngs_modulus, beta, damping_mass)

    def schedule(self, case: Case) -> dict:
        """The energy checks of a run of ``case`` (:func:`.worker.check_steps`
        arguments). Undamped fibers keep the constant schedule: at ``beta =
        0`` energy errors as contacts open and close trip the tolerance now
        and then (docs/liggghts.md, the detector), so when the energy is
        sampled is part of what the verdict there means."""
        s = self.settings
        growing = case.fiber.beta > 0
        return {"chunk": s.chunk, "chunk_growth": s.chunk_growth if growing else 1.0, "chunk_max": s.chunk_max if growing else None}

    def run(self, case: Case, dt: float, steps: int | None = None) -> RunResult:
        """One run, ``steps`` after contact (default: the settings'); a run
        that times out is tried once more in a fresh worker."""
        s = self.settings
        steps = s.steps_at(dt) if steps is None else steps
        request = run_request(case, dt, steps, ke_tolerance=s.ke_tolerance, energy=s.energy, **self.schedule(case))
        result = self.worker.run(request)
        if result.verdict == "timeout":
            result = self.worker.run(request)
        return result

    def _bisect_with(self, verdict: Callable[[float], RunResult], guess: float) -> BisectionResult:
        s = self.settings
        return bisect_critical_step(
            verdict,
            guess if s.start == "bracketed" else s.blind_first_guess,
            start=s.start,
            tolerance=s.tolerance,
            bracket=s.bracket,
            max_runs=s.max_runs,
        )

    def bisect(self, case: Case, guess: float) -> BisectionResult:
        """Bisect the critical step of ``case`` from the prediction ``guess``
        (s), each run as long as ``settings.run_length`` says."""
        if self.settings.run_length == "full":
            return self._bisect_with(lambda dt: self.run(case, dt), guess)
        return self._bisect_model_length(case, guess)

    def _bisect_model_length(self, case: Case, guess: float) -> BisectionResult:
        """The bisection with run lengths from the model (``run_length =
        model``; docs/liggghts.md, "Run lengths"), whose result is the
        full-length bisection's.

        A run at a step where the model's every excited mode decays (a
        damped fiber below the predicted step ``guess``, the model's exact
        step over the families the case excites: the least stable mode stops
        decaying there, ``tests/test_run_length.py`` checks the spectral
        radius) runs ``decaying_steps`` after contact, any other its full
        length; each ends on one of the full run's energy checks, so it is
        checked at a prefix of them and its ``unstable`` is the full run's.
        Its ``stable`` is provisional: if the bisection ends with one as its
        lower bracket, that step runs at full length, and should it fail
        there, the bisection is replayed with full-length runs only (every
        unstable verdict and full-length stable one reused). For a verdict
        monotone in the step, every provisional stable verdict below a
        confirmed lower bracket is right, so the result is the full-length
        bisection's whatever the model says; the model sets only the cost."""
        s = self.settings
        damped = case.fiber.beta > 0  # undamped modes are marginal at every step: never decaying
        schedule = self.schedule(case)
        trials: list[Trial] = []
        known: dict[float, RunResult] = {}  # full-length verdicts, and every unstable one
        provisional: set[float] = set()

        def length(dt: float) -> int:
            """Steps after contact of the run at ``dt``."""
            full = s.steps_at(dt)
            if not (damped and dt < guess) or s.decaying_steps >= full:
                return full
            approach = case.approach_steps(dt)
            checks = check_steps(approach + full, schedule["chunk"], schedule["chunk_growth"], schedule["chunk_max"])
            return next(c for c in checks if c >= approach + s.decaying_steps) - approach

        def record(dt: float, steps: int) -> RunResult:
            result = self.run(case, dt, steps)
            trials.append(Trial(dt, result.stable, result.steps, result.reason, result.wall_s, result.cpu_s))
            return result

        def shortened(dt: float) -> RunResult:
            if dt in known:
                return known[dt]
            steps = length(dt)
            result = record(dt, steps)
            if result.stable and steps < s.steps_at(dt):
                provisional.add(dt)
            else:
                known[dt] = result
            return result

        def full_only(dt: float) -> RunResult:
            if dt not in known:
                known[dt] = record(dt, s.steps_at(dt))
            return known[dt]

        result = self._bisect_with(shortened, guess)
        if result.dt_stable in provisional:
            confirmed = full_only(result.dt_stable)
            if confirmed.verdict in ("error", "timeout"):
                raise RunFailed(f"run at dt = {result.dt_stable:g} s ended in {confirmed.verdict}: {confirmed.reason}")
            if not confirmed.stable:
                result = self._bisect_with(full_only, guess)
        return BisectionResult(result.dt_stable, result.dt_unstable, trials)

    def predicted(self, fiber: Fiber, families) -> tuple[float, str]:
        """:func:`predicted_step` of ``fiber`` with this setup's bond: the
        fiber's steps solved once and kept (a DOE point asks for two
        family sets, and every velocity and geometry of a fiber for them)."""
        steps = self._predictions.get(fiber)
        if steps is None:
            steps = self._predictions[fiber] = critical_steps(self.maps, fiber, self.setup.bond, glued=self.setup.model)
        return binding_step(steps, families)

    def run_points(
        self,
        damping_mass: str,
        points: list[tuple[float, float, float, str]],
        progress: Callable[[str], None] | None = None,
    ) -> pd.DataFrame:
        """Bisect every (E, beta, velocity, geometry) point; one row each (:data:`DOE_COLUMNS`)."""
        rows = []
        for number, (youngs_modulus, beta, velocity, geometry) in enumerate(points, start=1):
            start = time.perf_counter()
            restarts = self.worker.restarts
            fiber = self.fiber(youngs_modulus, beta, damping_mass)
            guess, mode = self.predicted(fiber, GEOMETRY_FAMILIES[geometry])
            result = self.bisect(Case.of(self.setup, fiber, velocity, geometry), guess)
            rows.append(
                {
                    "youngs_modulus": youngs_modulus,
                    "beta": beta,
                    "velocity": velocity,
                    "geometry": geometry,
                    "dt_crit": result.dt_stable,
                    "dt_guo": fiber.guo_step,
                    "runs": result.runs,
                    "steps": result.steps,
                    "wall_s": time.perf_counter() - start,
                    "verdict_history": history_json(result),
                    "dt_ratio": result.dt_stable / fiber.guo_step,
                    "dt_predicted": guess,
                    "dt_unstable": result.dt_unstable,
                    "damping_mass": damping_mass,
                    "start": self.settings.start,
                    "worker_restarts": self.worker.restarts - restarts,
                    "predicted_mode": mode,
                    "dt_axial": self.predicted(fiber, ("axial",))[0],
                    "dt_sqrt_me_k": fork_reference_step(self.material, youngs_modulus),
                    "cpu_s": result.cpu_s,
                    "bond": self.setup.bond,
                }
            )
            if progress:
                progress(
                    f"point {number}/{len(points)}: {geometry} E={youngs_modulus:.4g} beta={beta:.4g} v={velocity:g} "
                    f"dt_crit={result.dt_stable:.6g} s ({result.dt_stable / guess:.4f} x prediction), "
                    f"{result.runs} runs, {rows[-1]['wall_s']:.2f} s"
                )
        return pd.DataFrame(rows, columns=DOE_COLUMNS)

    def chain_validation(
        self,
        damping_mass: str,
        youngs_modulus: float,
        betas,
        perturbations,
        velocity: float,
        progress: Callable[[str], None] | None = None,
    ) -> pd.DataFrame:
        """A single straight chain, one mode family perturbed at a time
        (random velocities of RMS ``velocity`` m/s; angular velocities of RMS
        ``velocity / r`` for ``twist``): the measured critical step against
        the step of that family of the 3D model of the setup's bond, for the
        same N, stiffness and damping convention (:data:`VALIDATION_COLUMNS`)."""
        rows = []
        for perturbation in perturbations:
            family = PERTURBATION_FAMILY[perturbation]
            rms = velocity / self.material.radius if perturbation == "twist" else velocity
            for beta in betas:
                fiber = self.fiber(youngs_modulus, float(beta), damping_mass)
                predicted, _ = self.predicted(fiber, (family,))
                case = Case.of(self.setup, fiber, rms, "chain", perturbation=perturbation)
                result = self.bisect(case, predicted)
                rows.append(
                    {
                        "n_particles": self.setup.spheres,
                        "beta": float(beta),
                        "damping_mass": damping_mass,
                        "youngs_modulus": youngs_modulus,
                        "dt_guo": fiber.guo_step,
                        "dt_measured": result.dt_stable,
                        "dt_predicted": predicted,
                        "rel_error": result.dt_stable / predicted - 1.0,
                        "dt_unstable": result.dt_unstable,
                        "runs": result.runs,
                        "perturbation": perturbation,
                        "family": family,
                        "bond": self.setup.bond,
                    }
                )
                if progress:
                    progress(
                        f"chain, {perturbation} perturbation, beta={beta:g}: measured {result.dt_stable:.6g} s, "
                        f"predicted {predicted:.6g} s ({rows[-1]['rel_error']:+.3%})"
                    )
        return pd.DataFrame(rows, columns=VALIDATION_COLUMNS)


DETECTOR_COLUMNS = [
    "case",
    "beta",
    "damping_mass",
    "steps",
    "ke_tolerance",
    "dt_measured",
    "dt_unstable",
    "dt_predicted",
    "rel_error",
    "bias",
    "runs",
]


def detector_bias(
    experiment: Experiment,
    damping_mass: str,
    youngs_modulus: float,
    betas,
    steps_levels,
    tolerances,
    default_steps: int,
    default_tolerance: float,
    bisection_tolerance: float,
    fast_velocity: float = 100.0,
    progress: Callable[[str], None] | None = None,
) -> pd.DataFrame:
    """The measured critical step against run length and KE tolerance.

    Three cases: the validation chain (axial perturbation), a crosswise
    collision at 1 m/s and an oblique one at ``fast_velocity`` (the study's
    largest: there the unstable mode needs the most growth to show), each
    against the composite 3D prediction of the families it excites. Run lengths vary at ``default_tolerance``, KE
    tolerances at ``default_steps`` (the default pair is always run); every
    run full length, each bisection to ``bisection_tolerance`` (finer than
    the DOE's, so that a bias below the DOE's tolerance shows). One row per
    bisection (:data:`DETECTOR_COLUMNS`): ``rel_error`` the measured step
    over the prediction, minus 1; ``bias`` the measured step over the one
    the longest runs measure (at ``default_tolerance``), minus 1: how far
    above the long-run boundary a run length puts the step.
    """
    from dataclasses import replace

    rows = []
    steps_levels = sorted(set(steps_levels) | {default_steps})
    grid = [(s, default_tolerance) for s in steps_levels] + [(default_steps, t) for t in tolerances if t != default_tolerance]
    for case_name, geometry, families, velocity in (
        ("chain", "chain", ("axial",), 1e-3),
        ("crosswise collision", "crosswise", FAMILIES, 1.0),
        ("oblique collision", "oblique", FAMILIES, fast_velocity),
    ):
        for beta in betas:
            fiber = experiment.fiber(youngs_modulus, float(beta), damping_mass)
            predicted, _ = experiment.predicted(fiber, families)
            case = Case.of(experiment.setup, fiber, velocity, geometry)
            for steps, tolerance in grid:
                # every run full length: the run length is what is measured
                settings = replace(
                    experiment.settings,
                    steps=int(steps),
                    time=None,
                    ke_tolerance=float(tolerance),
                    tolerance=bisection_tolerance,
                    run_length="full",
                )
                result = replace(experiment, settings=settings).bisect(case, predicted)
                rows.append(
                    {
                        "case": case_name,
                        "beta": float(beta),
                        "damping_mass": damping_mass,
                        "steps": int(steps),
                        "ke_tolerance": float(tolerance),
                        "dt_measured": result.dt_stable,
                        "dt_unstable": result.dt_unstable,
                        "dt_predicted": predicted,
                        "rel_error": result.dt_stable / predicted - 1.0,
                        "runs": result.runs,
                    }
                )
                if progress:
                    progress(f"{case_name} beta={beta:g} steps={steps} tol={tolerance:g}: {rows[-1]['rel_error']:+.4%}")
    frame = pd.DataFrame(rows)
    frame["bias"] = long_run_bias(frame, default_tolerance)
    return frame[DETECTOR_COLUMNS]


def long_run_bias(table: pd.DataFrame, default_tolerance: float) -> pd.Series:
    """Each row's measured step over the one of the longest runs of its case
    and beta at ``default_tolerance``, minus 1 (the ``bias`` column of
    :func:`detector_bias`)."""
    at_default = table[table.ke_tolerance == default_tolerance]
    longest = at_default.loc[at_default.groupby(["case", "beta"]).steps.idxmax()].set_index(["case", "beta"]).dt_measured
    reference = pd.Series([longest[(c, b)] for c, b in zip(table.case, table.beta, strict=True)], index=table.index)
    return table.dt_measured / reference - 1.0
