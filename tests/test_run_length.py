"""Run lengths from the model (``bisection.run_length: model``) against
full-length bisection, with a fake worker whose verdict follows the
detector's law: a step ``d`` (relative) above the true boundary fails after
``L / (2 d)`` steps (docs/liggghts.md, "Run lengths"), checked on the run's
own energy-check schedule. The true boundary is put where the model's is
not, from 2 % below the prediction to 1 % above it."""

from __future__ import annotations

import itertools
import math
import re
from dataclasses import replace

import pytest

from fiberdt.liggghts.bisection import RunResult
from fiberdt.liggghts.deck import BONDS, Case
from fiberdt.liggghts.experiments import Experiment, excited_families, predicted_step
from fiberdt.liggghts.worker import check_steps
from fiberdt.physics.amplification import packaged_maps
from fiberdt.physics.fiber3d import SpectralRadius
from fiberdt.physics.material import Material
from fiberdt.study.settings import BisectionSettings, FiberSetup

GLASS = Material(1e-3, 2500.0, 0.3)
#: log-amplitude gain the detector needs (the DOE's unstable runs: 22-34)
GAIN = 23.0


def dt_of(request: dict) -> float:
    """The time step of a run request, s."""
    return float(next(re.match(r"timestep (\S+)", c).group(1) for c in request["commands"] if c.startswith("timestep ")))


class DetectorLaw:
    """Fake worker: a run fails at the first energy check at or after the
    failure step of its dt, ``GAIN / (2 (dt / boundary - 1))``."""

    def __init__(self, boundary: float) -> None:
        self.boundary = boundary
        self.steps_run = 0
        self.requests: list[dict] = []

    def run(self, request: dict) -> RunResult:
        self.requests.append(request)
        dt = dt_of(request)
        steps = int(request["steps"])
        checks = check_steps(steps, int(request["chunk"]), float(request["chunk_growth"]), request["chunk_max"])
        excess = dt / self.boundary - 1.0
        fails_at = GAIN / (2.0 * excess) if excess > 0 else math.inf
        seen = next((c for c in checks if c >= fails_at), None)
        self.steps_run += seen if seen is not None else steps
        if seen is None:
            return RunResult("stable", steps, 1.0, "stable", 0.0)
        return RunResult("unstable", seen, 2.0, f"kinetic energy 2 x initial at step {seen}", 0.0)


@pytest.fixture(scope="module")
def maps():
    return packaged_maps("vv")


SETTINGS = BisectionSettings(steps=8000, chunk=20, tolerance=2e-3, bracket=1.01, chunk_growth=1.1, chunk_max=1000)


def bisect(maps, case, offset, run_length, settings=SETTINGS):
    """(dt_stable, dt_unstable, steps run, requests) with the true boundary ``offset`` from the prediction."""
    settings = replace(settings, run_length=run_length)
    probe = Experiment(None, maps, GLASS, FiberSetup(), settings)
    guess, _ = probe.predicted(case.fiber, excited_families(case))
    worker = DetectorLaw(guess * (1.0 + offset))
    result = Experiment(worker, maps, GLASS, FiberSetup(), settings).bisect(case, guess)
    assert result.steps == worker.steps_run
    return result.dt_stable, result.dt_unstable, worker.steps_run, worker.requests


@pytest.mark.parametrize("offset", [-0.02, -0.004, -0.0005, 0.0, 0.0002, 0.002, 0.006, 0.01])
@pytest.mark.parametrize("geometry", ["head_on", "crosswise"])
def test_model_run_lengths_give_the_full_length_result(maps, offset, geometry):
    """Wherever the true boundary lies, the result is the full-length
    bisection's; it costs less where the model is right (the damped DOE's
    boundaries lie 0 to +0.6 % above the prediction), and never more when
    the boundary is above the prediction."""
    case = Case.of(FiberSetup(), FiberSetup().fiber(GLASS, 2e9, 50.0, "full"), 1.0, geometry)
    full = bisect(maps, case, offset, "full")
    model = bisect(maps, case, offset, "model")
    assert model[:2] == full[:2]
    if 0 <= offset <= 0.002:
        assert model[2] < 0.75 * full[2]
    if offset >= 0:
        assert model[2] <= full[2]


def test_a_failed_confirmation_replays_the_bisection_at_full_length(maps):
    """A true boundary well below the model's: the provisional lower bracket
    fails its full-length run and the bisection is replayed."""
    case = Case.of(FiberSetup(), FiberSetup().fiber(GLASS, 2e9, 50.0, "full"), 1.0, "crosswise")
    dt_stable, _, _, requests = bisect(maps, case, -0.004, "model")
    lengths = {}
    for request in requests:
        lengths.setdefault(dt_of(request), []).append(request["steps"])
    assert any(len(steps) == 2 and steps[0] < steps[1] for steps in lengths.values()), "no step was run short, then at full length"
    assert dt_stable > 0


def test_undamped_and_growing_runs_are_full_length(maps):
    """beta = 0 (marginal modes) and steps above the model's boundary run
    their whole length; below it, a damped run is shortened to a check of
    the full run's schedule."""
    setup = FiberSetup()
    undamped = Case.of(setup, setup.fiber(GLASS, 2e9, 0.0, "full"), 1.0, "head_on")
    *_, requests = bisect(maps, undamped, 0.001, "model")
    assert {r["steps"] - undamped.approach_steps(dt_of(r)) for r in requests} == {8000}

    damped = Case.of(setup, setup.fiber(GLASS, 2e9, 50.0, "full"), 1.0, "head_on")
    *_, requests = bisect(maps, damped, 0.001, "model")
    radius = SpectralRadius(maps, damped.fiber, ("axial",), glued=setup.model)
    for request in requests:
        dt = dt_of(request)
        full = damped.approach_steps(dt) + 8000
        if radius(dt) < 1.0:
            assert request["steps"] < full
            assert request["steps"] in check_steps(full, 20, 1.1, 1000)
        else:
            assert request["steps"] == full


def test_a_shortened_run_is_checked_at_a_prefix_of_the_full_runs_checks():
    full = check_steps(8105, 20, 1.1, 1000)
    for steps in (1, 105, 605, 3000, 8105):
        short = check_steps(next(c for c in full if c >= steps), 20, 1.1, 1000)
        assert short == full[: len(short)]


def test_check_schedule_grows_in_whole_chunks_up_to_its_cap():
    checks = check_steps(50_000, 20, 1.5, 1000)
    chunks = [b - a for a, b in itertools.pairwise([0, *checks])]
    assert chunks[0] == 20 and max(chunks) == 1000
    assert all(c % 20 == 0 for c in chunks[:-1])
    assert all(b >= a for a, b in itertools.pairwise(chunks[:-1]))
    assert check_steps(100, 20) == [20, 40, 60, 80, 100]
    assert check_steps(105, 20, 1.0, 1000) == [20, 40, 60, 80, 100, 105]
    with pytest.raises(ValueError, match="growth >= 1"):
        check_steps(100, 20, 0.5)


@pytest.mark.parametrize("bond", BONDS)
@pytest.mark.parametrize("geometry", ["head_on", "crosswise"])
@pytest.mark.parametrize("beta", [0.5, 14.3, 200.0])
def test_every_excited_mode_decays_below_the_predicted_step(maps, bond, geometry, beta):
    """What the run lengths rely on: for a damped fiber of every bond, the
    predicted step is where the least stable excited mode stops decaying,
    so every step below it decays (the spectral radius of the dense
    amplification matrices, the oracle, below 1 at every step tried)."""
    setup = replace(FiberSetup(), bond=bond)
    fiber = setup.fiber(GLASS, 3e9, beta, "effective")
    case = Case.of(setup, fiber, 1.0, geometry)
    # the step the bisection is handed (Experiment.predicted), without an
    # Experiment: that would look for the LIGGGHTS build the fork's bond needs
    guess, _ = predicted_step(maps, fiber, excited_families(case), setup.model, bond)
    radius = SpectralRadius(maps, fiber, excited_families(case), bond, glued=setup.model)
    below = [radius(f * guess) for f in (0.01, 0.1, 0.3, 0.5, 0.7, 0.8, 0.9, 0.95, 0.99, 0.999, 0.9999)]
    assert max(below) < 1.0
    assert radius(1.001 * guess) > 1.0


def test_spectral_radius_crosses_one_at_the_predicted_step(maps):
    """Below the composite model's step every excited mode decays, above it one grows."""
    setup = FiberSetup()
    fiber = setup.fiber(GLASS, 2e9, 50.0, "full")
    case = Case.of(setup, fiber, 1.0, "crosswise")
    probe = Experiment(None, maps, GLASS, setup, SETTINGS)
    guess, _ = probe.predicted(fiber, excited_families(case))
    radius = SpectralRadius(maps, fiber, excited_families(case), glued=setup.model)
    assert radius(0.999 * guess) < 1.0 < radius(1.001 * guess)
    # ln rho = 2 d above the boundary for beta >= 2 (the detector's law above)
    assert math.log(radius(1.002 * guess)) == pytest.approx(2 * 0.002, rel=0.2)
