"""Real LIGGGHTS runs (small: short runs, few points)."""

from __future__ import annotations

import math
import os
import shutil
import signal
import subprocess
import threading

import pytest

from fiberdt.amplification import derived_maps
from fiberdt.liggghts.deck import Case, write_case
from fiberdt.liggghts.doe import BisectionSettings, FiberSetup, bisect_case, predicted_step, run_points
from fiberdt.liggghts.library import LiggghtsNotFound, require_liggghts_binary
from fiberdt.liggghts.worker import Worker, run_request
from fiberdt.material import Material

pytestmark = [pytest.mark.liggghts, pytest.mark.slow]

GLASS = Material(1e-3, 2500.0, 0.3)
E = 1e9


@pytest.fixture(scope="module")
def worker(tmp_path_factory):
    with Worker(tmp_path_factory.mktemp("worker")) as w:
        yield w


@pytest.fixture(scope="module")
def vv():
    return derived_maps("vv")


def _request(case, dt, steps=2000):
    return run_request(case, dt, steps, chunk=10, ke_tolerance=1e-6)


@pytest.mark.parametrize("geometry", ["head_on", "chain"])
def test_clearly_stable_passes_and_clearly_unstable_fails(worker, vv, geometry):
    case = Case(geometry, 11, GLASS, E, 0.5, "full", 1.0 if geometry != "chain" else 1e-3)
    prediction = predicted_step(vv, GLASS, E, 0.5, "full", 11)
    stable = worker.run(_request(case, 0.5 * prediction))
    assert stable.stable and stable.steps == case.approach_steps(0.5 * prediction) + 2000
    assert stable.max_energy_ratio <= 1 + 1e-6
    unstable = worker.run(_request(case, 2.0 * prediction))
    assert not unstable.stable
    assert "kinetic energy" in unstable.reason
    assert unstable.steps < 2000


def test_bisection_on_the_chain_matches_the_vv_prediction(worker, vv):
    """The validation case: one axial chain, where the eigen theory is exact."""
    case = Case("chain", 11, GLASS, E, 2.0, "effective", 1e-3)
    prediction = predicted_step(vv, GLASS, E, 2.0, "effective", 11)
    settings = BisectionSettings(steps=10000, tolerance=1e-3)
    result = bisect_case(worker, case, prediction, settings)
    assert result.dt_unstable / result.dt_stable - 1 <= 1e-3
    assert result.dt_stable == pytest.approx(prediction, rel=0.02)
    assert any(t.stable for t in result.trials) and any(not t.stable for t in result.trials)


def test_killed_worker_is_replaced_and_the_point_recorded(tmp_path, vv):
    case = Case("head_on", 11, GLASS, E, 0.0, "full", 1.0)
    prediction = predicted_step(vv, GLASS, E, 0.0, "full", 11)
    with Worker(tmp_path / "w") as worker:
        assert worker.run(_request(case, 0.5 * prediction, 100)).stable
        victim = worker.pid
        killer = threading.Timer(0.5, os.kill, (victim, signal.SIGKILL))
        killer.start()
        result = worker.run(_request(case, 0.5 * prediction, 50_000_000))
        killer.join()
        assert not result.stable
        assert "SIGKILL" in result.reason
        assert worker.restarts == 1
        # the next run gets a fresh worker and works
        again = worker.run(_request(case, 0.5 * prediction, 100))
        assert again.stable and worker.pid != victim


def test_liggghts_error_is_recorded_as_unstable(tmp_path):
    """A step so large that bonded atoms fly apart within one chunk:
    LIGGGHTS aborts its host; the run is unstable with LIGGGHTS' error."""
    case = Case("head_on", 11, GLASS, E, 0.0, "full", 100.0)
    with Worker(tmp_path / "w") as worker:
        result = worker.run(run_request(case, 2e-5, 1000, chunk=1000, ke_tolerance=1e-6))
        assert not result.stable
        assert "ERROR" in result.reason and "exit status 1" in result.reason
        assert worker.restarts == 1


def test_doe_points_through_one_worker(worker, vv):
    setup = FiberSetup(geometry="crosswise", spheres=5)
    frame = run_points(worker, vv, GLASS, setup, BisectionSettings(steps=500), "full", [(E, 0.0, 1.0), (E, 20.0, 1.0)])
    assert list(frame.beta) == [0.0, 20.0]
    assert (frame.dt_crit > 0).all() and (frame.dt_unstable > frame.dt_crit).all()
    assert frame.dt_crit[1] < frame.dt_crit[0]


def test_written_deck_runs_by_hand(tmp_path):
    liggghts = require_liggghts_binary()
    case = Case("crosswise", 11, GLASS, E, 1.0, "full", 1.0)
    script = write_case(case, tmp_path, 1e-8, 200)
    result = subprocess.run([liggghts, "-in", script.name, "-log", "none"], cwd=tmp_path, capture_output=True, text=True)
    assert result.returncode == 0, result.stdout[-2000:]
    assert "Loop time" in result.stdout


def test_missing_liggghts_gives_the_install_hint(monkeypatch, tmp_path):
    monkeypatch.setenv("PATH", str(tmp_path))
    with pytest.raises(LiggghtsNotFound, match="apt-get install -y --no-install-recommends liggghts"):
        require_liggghts_binary()
    with pytest.raises(LiggghtsNotFound, match="not on PATH"):
        Worker(tmp_path / "w")
    monkeypatch.setattr("fiberdt.liggghts.library.LIBRARY_NAMES", ("libnot-liggghts.so.9",))
    from fiberdt.liggghts.library import load_library

    with pytest.raises(LiggghtsNotFound, match="cannot load the LIGGGHTS library"):
        load_library()


def test_liggghts_is_installed():
    assert shutil.which("liggghts"), "make setup installs Debian's liggghts"


def test_simulated_time_replaces_steps(worker, vv):
    case = Case("chain", 5, GLASS, E, 1.0, "full", 1e-3)
    prediction = predicted_step(vv, GLASS, E, 1.0, "full", 5)
    settings = BisectionSettings(time=300 * prediction, tolerance=1e-2)
    result = bisect_case(worker, case, prediction, settings)
    stable = [t for t in result.trials if t.stable]
    assert stable and all(t.steps == math.ceil(settings.time / t.dt) for t in stable)


def test_dump_of_a_crosswise_impact_is_drawn(tmp_path, vv):
    from fiberdt import figures

    liggghts = require_liggghts_binary()
    case = Case("crosswise", 7, GLASS, E, 0.0, "full", 100.0)
    dt = 0.1 * predicted_step(vv, GLASS, E, 0.0, "full", 7)
    write_case(case, tmp_path, dt, 300, dump_every=5)
    subprocess.run([liggghts, "-in", "in.fibers", "-log", "none"], cwd=tmp_path, capture_output=True, check=True)
    frames = figures.read_dump(tmp_path / "dump.fibers")
    assert len(frames) > 10 and len(frames[0][1]) == 14
    impact = figures.impact_frame(frames)
    assert 0 < impact < len(frames) - 1
    fig = figures.fibers(frames, dt, "crosswise")
    figures.save(fig, tmp_path / "f.png", tmp_path / "f.pdf")
    assert (tmp_path / "f.png").stat().st_size > 1000
