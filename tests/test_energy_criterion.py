"""The energy a LIGGGHTS run is judged by (fiberdt.liggghts.energy): the
kinetic energy less each fiber's rigid motion, against hand-built motions,
and on a real run of the fork's bond, whose spin-up the total criterion
took for an instability."""

from __future__ import annotations

import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from fiberdt.liggghts.energy import VibrationMeter

# ---------------------------------------------------- an independent oracle
# The same energies written plainly with numpy (the worker's meter is a
# hand-unrolled version of these, tested against them below).


def kinetic_energy(velocity: np.ndarray, omega: np.ndarray, mass: np.ndarray, inertia: np.ndarray) -> float:
    """Translational plus rotational kinetic energy of spheres (J): rows of
    ``velocity`` and ``omega`` (m/s, rad/s) per sphere, ``mass`` (kg) and
    ``inertia`` (the sphere's moment, kg m^2) per sphere."""
    return float(0.5 * (mass @ np.einsum("ij,ij->i", velocity, velocity)) + 0.5 * (inertia @ np.einsum("ij,ij->i", omega, omega)))


def rigid_energy(
    position: np.ndarray, velocity: np.ndarray, omega: np.ndarray, mass: np.ndarray, inertia: np.ndarray, fiber: np.ndarray
) -> float:
    """Kinetic energy of each fiber's rigid motion, summed over the fibers
    (J): ``M V^2 / 2`` of its centre of mass plus ``L^T I^-1 L / 2`` of its
    angular momentum ``L`` about the centre of mass (spheres' spin
    included) with the fiber's inertia tensor ``I`` (spheres as points
    about the centre, plus each sphere's own moment). ``fiber`` labels the
    spheres of each fiber (LIGGGHTS' molecule IDs)."""
    total = 0.0
    for label in np.unique(fiber):
        mine = fiber == label
        m, j = mass[mine], inertia[mine]
        big_m = m.sum()
        centre = m @ position[mine] / big_m
        drift = m @ velocity[mine] / big_m
        r, u = position[mine] - centre, velocity[mine] - drift
        momentum = (m[:, None] * np.cross(r, u)).sum(axis=0) + (j[:, None] * omega[mine]).sum(axis=0)
        tensor = (m * np.einsum("ij,ij->i", r, r)).sum() * np.eye(3) - (m[:, None] * r).T @ r + j.sum() * np.eye(3)
        total += 0.5 * big_m * drift @ drift + 0.5 * momentum @ np.linalg.solve(tensor, momentum)
    return float(total)


def vibration_energy(
    position: np.ndarray, velocity: np.ndarray, omega: np.ndarray, mass: np.ndarray, inertia: np.ndarray, fiber: np.ndarray
) -> float:
    """Kinetic energy less each fiber's rigid motion (:func:`rigid_energy`), J: zero for
    fibers that translate and turn as rigid bodies, all of it for a mode with
    neither momentum nor angular momentum."""
    return kinetic_energy(velocity, omega, mass, inertia) - rigid_energy(position, velocity, omega, mass, inertia, fiber)


def fiber(n=11, spacing=2e-3, mass=4e-6, inertia=1.6e-12, offset=(0.0, 0.0, 0.0), axis=(1.0, 0.0, 0.0)):
    axis = np.asarray(axis) / np.linalg.norm(axis)
    x = np.asarray(offset) + np.outer(np.arange(n) * spacing, axis)
    return x, np.full(n, mass), np.full(n, inertia)


def test_a_rigidly_moving_pair_of_fibers_has_no_vibration_energy():
    """Translation plus rotation about any axis (spheres spinning with the
    fiber): all of the kinetic energy is rigid."""
    xa, m, j = fiber()
    xb, _, _ = fiber(offset=(0.03, 0.01, 0.0), axis=(1.0, 1.0, 0.3))
    x = np.vstack([xa, xb])
    mass, inertia, label = np.concatenate([m, m]), np.concatenate([j, j]), np.repeat([1, 2], len(m))
    rng = np.random.default_rng(3)
    v, omega = np.zeros_like(x), np.zeros_like(x)
    for k in (1, 2):
        mine = label == k
        spin, drift = rng.normal(size=3) * 1e3, rng.normal(size=3)
        centre = x[mine].mean(axis=0)
        v[mine] = drift + np.cross(spin, x[mine] - centre)
        omega[mine] = spin
    total = kinetic_energy(v, omega, mass, inertia)
    assert total > 0
    assert rigid_energy(x, v, omega, mass, inertia, label) == pytest.approx(total, rel=1e-12)
    assert abs(VibrationMeter(mass, inertia, label)(x, v, omega)) < 1e-12 * total


def test_a_mode_without_momentum_is_all_vibration():
    """The highest axial mode (alternating, zero net momentum, no moment) and
    a bending shape orthogonal to rigid translation and rotation."""
    x, m, j = fiber()
    n = len(m)
    v = np.zeros_like(x)
    v[:, 0] = (-1.0) ** np.arange(n) - np.mean((-1.0) ** np.arange(n))
    s = np.arange(n) - (n - 1) / 2
    bend = s**2 - np.mean(s**2)
    bend -= s * (s @ bend) / (s @ s)
    v[:, 1] = bend
    omega = np.zeros_like(x)
    label = np.ones(n, dtype=int)
    total = kinetic_energy(v, omega, m, j)
    assert VibrationMeter(m, j, label)(x, v, omega) == pytest.approx(total, rel=1e-12)


def test_the_rigid_part_is_the_energy_of_the_fibers_angular_momentum():
    """Hand-worked: two point-like spheres 2a apart turning about their
    middle at w, each spinning at s about the same axis: L = (2 m a^2 + 2 J)
    w-equivalent; the rigid energy L^2 / (2 I) with I = 2 m a^2 + 2 J."""
    a, m, j, w, s = 1e-3, 2e-6, 3e-13, 40.0, 25.0
    x = np.array([[-a, 0.0, 0.0], [a, 0.0, 0.0]])
    v = np.array([[0.0, -w * a, 0.0], [0.0, w * a, 0.0]])
    omega = np.array([[0.0, 0.0, s], [0.0, 0.0, s]])
    mass, inertia = np.array([m, m]), np.array([j, j])
    momentum = 2 * m * a * a * w + 2 * j * s
    expected = momentum**2 / (2 * (2 * m * a * a + 2 * j))
    assert rigid_energy(x, v, omega, mass, inertia, np.array([1, 1])) == pytest.approx(expected, rel=1e-12)
    kinetic = kinetic_energy(v, omega, mass, inertia)
    assert kinetic - VibrationMeter(mass, inertia, [1, 1])(x, v, omega) == pytest.approx(expected, rel=1e-12)


@pytest.fixture(scope="module")
def fork_oblique(tmp_path_factory):
    """The default study's oblique collision with the fork's bond at
    beta 157 (E 5.5 GPa, effective mass, 100 m/s), a worker on the library
    built from source, and the fork's 3D step of that fiber."""
    from liggghts_library import required_built_library

    from fiberdt.liggghts.deck import Case
    from fiberdt.liggghts.experiments import predicted_step
    from fiberdt.liggghts.worker import Worker
    from fiberdt.study.config import load_study
    from fiberdt.symbolic.derivation import derived_maps

    path = required_built_library()
    repo = Path(__file__).resolve().parents[1]
    study = load_study(repo / "config" / "config.yaml", repo)
    setup = replace(study.liggghts.setup, bond="fork")
    fiber = setup.fiber(study.material, 5.5e9, 1100.0 / 7.0, "effective")
    case = Case.of(setup, fiber, 100.0, "oblique")
    dt = predicted_step(derived_maps("vv"), fiber, ("axial", "bending", "twist"), bond="fork")[0]
    with pytest.MonkeyPatch.context() as patch:
        patch.setenv("FIBERDT_LIGGGHTS_LIBRARY", path)
        with Worker(tmp_path_factory.mktemp("worker")) as worker:
            yield worker, case, dt


@pytest.mark.liggghts
@pytest.mark.slow
def test_the_fork_fibers_spin_up_fails_the_total_criterion_not_the_vibration_one(fork_oblique):
    """After an oblique collision the fork's fibers spin up: their total
    kinetic energy passes the impact's some 11 us after contact at any step,
    so a run of 8000 steps at 0.9 x the fork's exact step fails by the total
    criterion; the vibration energy stays below and fails only above the
    step, where the highest mode grows."""
    from fiberdt.liggghts.deck import run_request

    worker, case, dt = fork_oblique
    request = {"chunk": 20, "ke_tolerance": 1e-6, "chunk_growth": 1.1, "chunk_max": 1000}
    total = worker.run(run_request(case, 0.9 * dt, 8000, energy="total", **request))
    vibration = worker.run(run_request(case, 0.9 * dt, 8000, energy="vibration", **request))
    above = worker.run(run_request(case, 1.05 * dt, 8000, energy="vibration", **request))
    assert total.verdict == "unstable" and "kinetic energy" in total.reason, total
    assert vibration.verdict == "stable" and vibration.max_energy_ratio < 0.1, vibration
    assert above.verdict == "unstable" and "vibration energy" in above.reason, above


def test_the_worker_meter_is_the_general_function():
    """VibrationMeter (the worker's per-check reader) against vibration_energy
    on random states of two fibers."""
    xa, m, j = fiber()
    xb, _, _ = fiber(offset=(0.03, 0.01, 0.0), axis=(1.0, 1.0, 0.3))
    x = np.vstack([xa, xb])
    mass, inertia, label = np.concatenate([m, m * 1.5]), np.concatenate([j, j * 2.0]), np.repeat([1, 2], len(m))
    meter = VibrationMeter(mass, inertia, label)
    rng = np.random.default_rng(7)
    for _ in range(5):
        v, omega = rng.normal(size=x.shape), rng.normal(size=x.shape) * 1e3
        expected = vibration_energy(x, v, omega, mass, inertia, label)
        assert meter(x, v, omega) == pytest.approx(expected, rel=1e-10)


@pytest.mark.liggghts
@pytest.mark.slow
@pytest.mark.parametrize("geometry", ["head_on", "oblique"])
def test_leaving_a_fiber_s_own_pairs_out_of_the_neighbour_lists_changes_no_run(fork_oblique, geometry):
    """The spheres of a fiber-style fiber touch their bonded neighbours with
    a contact of zero stiffness, damping and friction: excluding those pairs
    from the neighbour lists (the deck's FIBER_PAIR_EXCLUSION, a third faster
    in head-on runs) leaves every run the same, to the last bit of its
    largest energy ratio, stable or not."""
    from fiberdt.liggghts.deck import FIBER_PAIR_EXCLUSION, run_request

    worker, case, dt = fork_oblique
    case = replace(case, geometry=geometry)
    request = {"chunk": 20, "ke_tolerance": 1e-6, "chunk_growth": 1.1, "chunk_max": 1000}
    for factor in (0.9, 1.05):
        excluded = run_request(case, factor * dt, 3000, **request)
        assert FIBER_PAIR_EXCLUSION in excluded["commands"]
        included = {**excluded, "commands": [c for c in excluded["commands"] if c != FIBER_PAIR_EXCLUSION]}
        a, b = worker.run(excluded), worker.run(included)
        assert (a.verdict, a.steps, a.max_energy_ratio) == (b.verdict, b.steps, b.max_energy_ratio), (a, b)


@pytest.mark.liggghts
@pytest.mark.slow
def test_the_worker_judges_alike_through_the_compute_and_the_python_meter(tmp_path, monkeypatch):
    """The worker reads the vibration energy through ``compute
    fiber/vibration`` in the library built from source and through
    VibrationMeter in Debian's, which has no such style: the composite
    fiber's crosswise collision below and above its step ends alike in both,
    verdict, steps and largest energy ratio to the last bit."""
    from liggghts_library import required_built_library

    from fiberdt.liggghts.capi import LIBRARY_NAMES, LIBRARY_VARIABLE
    from fiberdt.liggghts.deck import Case, run_request
    from fiberdt.liggghts.experiments import predicted_step
    from fiberdt.liggghts.worker import Worker
    from fiberdt.physics.material import Material
    from fiberdt.study.settings import FiberSetup
    from fiberdt.symbolic.derivation import derived_maps

    built = required_built_library()
    # the build has the compute and Debian's library has not (asked in a
    # child: a LIGGGHTS library is never loaded into the test process)
    probe = "import sys; from fiberdt.liggghts.capi import load_library, project_styles; print(project_styles(load_library(sys.argv[1])))"
    answers = [
        subprocess.run([sys.executable, "-c", probe, path], capture_output=True, text=True, check=True).stdout.strip()
        for path in (built, LIBRARY_NAMES[0])
    ]
    assert answers == ["True", "False"]
    setup = FiberSetup()
    fiber = setup.fiber(Material(1e-3, 2500.0, 0.3), 2e9, 50.0, "full")
    case = Case.of(setup, fiber, 1.0, "crosswise")
    dt = predicted_step(derived_maps("vv"), fiber, ("axial", "bending", "twist"), setup.model)[0]
    requests = [run_request(case, f * dt, 3000, chunk=20, ke_tolerance=1e-6, chunk_growth=1.1, chunk_max=1000) for f in (0.99, 1.03)]
    ends = {}
    for name, library in (("built", built), ("debian", None)):
        if library:
            monkeypatch.setenv(LIBRARY_VARIABLE, library)
        else:
            monkeypatch.delenv(LIBRARY_VARIABLE, raising=False)
        with Worker(tmp_path / name) as worker:
            ends[name] = [(r.verdict, r.steps, r.max_energy_ratio) for r in map(worker.run, requests)]
    assert [verdict for verdict, *_ in ends["built"]] == ["stable", "unstable"], ends
    assert ends["built"] == ends["debian"]
