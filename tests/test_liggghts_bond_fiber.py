"""``bond_style fiber`` (src/liggghts/styles) in LIGGGHTS built from Debian's
source (src/liggghts/build.sh; docs/liggghts.md states the law).

Oracles: the bond law linearised for two spheres (each spring and dashpot
acting on its kinematic quantity, assembled below, stepped by the same
velocity Verlet as ``fix nve/sphere``: dashpots see the half-step
velocities), angular momentum (conserved by ``model guo`` only), and runs
of the same case that must agree: one run against chunks, a killed run
continued from its restart file, sorted against unsorted atoms, a fiber
across a periodic boundary against the same fiber inside the box.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from liggghts_library import DATA_FILE, required_built_library, run

pytestmark = [pytest.mark.liggghts, pytest.mark.slow]

DENSITY = 2500.0
E = 1e9
G = E / 2.6
DT = 1e-7
NAMES = ("vx", "vy", "vz", "omegax", "omegay", "omegaz")
DOFS = ("x", "y", "z", "rx", "ry", "rz")
#: Ghost atoms up to 3 mm away: a bond across a periodic boundary needs its partner's image.
COMMUNICATE = "communicate single vel yes cutoff 0.003"


@pytest.fixture(scope="module")
def library():
    """The library of the current sources (``make setup`` builds it)."""
    return required_built_library()


# --------------------------------------------------------------- the decks


def data_file(spheres: list[tuple[int, float, float]], box: tuple[float, float]) -> str:
    """A data file of spheres (ID, x, radius) on the x axis, written in the
    order given, each bonded to its neighbours along x."""
    lines = ["bond_style fiber test", "", f"{len(spheres)} atoms", "1 atom types", f"{len(spheres) - 1} bonds", "1 bond types", ""]
    lines += [f"{box[0]:.17g} {box[1]:.17g} xlo xhi", "-0.01 0.01 ylo yhi", "-0.01 0.01 zlo zhi", "", "Atoms", ""]
    lines += [f"{i} 1 {x:.17g} 0 0 {2 * r:.17g} {DENSITY:.17g} 1" for i, x, r in spheres]
    lines += ["", "Bonds", ""]
    along = sorted(spheres, key=lambda sphere: sphere[1])
    lines += [f"{k} 1 {a[0]} {b[0]}" for k, (a, b) in enumerate(itertools.pairwise(along), start=1)]
    return "\n".join(lines) + "\n"


def deck(
    model: str, mass: str, coefficients: str, velocities: dict[int, np.ndarray], *, boundary="f f f", sort="0 0.0", integrate=True
) -> list[str]:
    """The commands up to (not including) ``run``; ``velocities``: atom ID ->
    (vx, vy, vz, wx, wy, wz); without ``integrate`` nothing moves the atoms."""
    commands = [
        "units si",
        "atom_style hybrid granular molecular",
        f"atom_modify map array sort {sort}",
        f"boundary {boundary}",
        "newton off",
        COMMUNICATE,
        f"read_data {DATA_FILE}",
        "neighbor 1e-4 nsq",
        f"bond_style fiber model {model} damping_mass {mass}",
        f"bond_coeff 1 {coefficients}",
        f"timestep {DT:.17g}",
        *(["fix integrate all nve/sphere"] if integrate else []),
    ]
    for atom, values in velocities.items():
        commands += [f"set atom {atom} {name} {value:.17g}" for name, value in zip(NAMES, values, strict=True)]
    return commands


def state(result: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Velocities (v, omega) and loads (f, torque) per atom ID."""
    return {"velocity": np.hstack([result["v"], result["omega"]]), "load": np.hstack([result["f"], result["torque"]])}


KINDS = (slice(0, 3), slice(3, 6))  # translational and rotational columns


def relative_difference(a: np.ndarray, b: np.ndarray, scale: tuple[float, float] | None = None) -> float:
    """Largest difference of translational and of rotational columns, each
    relative to its ``scale`` (default: the largest value of its kind in ``b``)."""
    scale = scale or tuple(np.abs(b[:, kind]).max() for kind in KINDS)
    return max(np.abs(a[:, kind] - b[:, kind]).max() / size for kind, size in zip(KINDS, scale, strict=True))


# ------------------------------------------------ the linearised two-sphere law


class Pair:
    """Two spheres on the x axis: sphere 0 at x = 0, sphere 1 at x = length,
    bonded by the law of docs/liggghts.md, linearised about that state.

    Each term is a spring and a dashpot acting on one kinematic quantity
    ``g . q`` of the 12 degrees of freedom q = (x, y, z, rx, ry, rz) of
    sphere 0 then sphere 1: the axial extension, the shear of the points
    facing each other in each plane (lever arms R0, R1), bending about y and
    z, and twist. A term's generalised force is ``-(K g.q + c g.qdot) g``,
    except the shear dashpot of ``model fork``, which acts on the centres
    only: its vector keeps just the translational entries of g.
    """

    def __init__(self, radii, gap, ratios, beta, model, mass):
        self.radii, self.length = radii, radii[0] + radii[1] + gap
        r0, r1 = radii
        self.mass = np.array([4.0 / 3.0 * math.pi * r**3 * DENSITY for r in radii])
        self.inertia = 0.4 * self.mass * np.array(radii) ** 2
        outer, inner = (ratio * min(radii) for ratio in ratios)
        area = math.pi * (outer**2 - inner**2)
        polar = math.pi * (outer**4 - inner**4) / 2
        kn, kt, ktor, kben = E * area / self.length, G * area / self.length, G * polar / self.length, E * polar / 2 / self.length
        factor = {"effective": 1.0, "full": 2.0}[mass]
        dashpot_mass = factor * self.mass.prod() / self.mass.sum()
        dashpot_inertia = factor * self.inertia.prod() / self.inertia.sum()

        def quantity(**entries):
            g = np.zeros(12)
            for key, c in entries.items():
                g[6 * int(key[-1]) + DOFS.index(key[:-1])] = c
            return g

        terms = [
            ("axial", kn, dashpot_mass, quantity(x1=1, x0=-1)),
            ("shear", kt, dashpot_mass, quantity(y1=1, y0=-1, rz1=-r1, rz0=-r0)),
            ("shear", kt, dashpot_mass, quantity(z1=1, z0=-1, ry1=r1, ry0=r0)),
            ("bending", kben, dashpot_inertia, quantity(ry1=1, ry0=-1)),
            ("bending", kben, dashpot_inertia, quantity(rz1=1, rz0=-1)),
            ("twist", ktor, dashpot_inertia, quantity(rx1=1, rx0=-1)),
        ]
        translational = np.array([1.0, 1, 1, 0, 0, 0] * 2)
        self.stiffness = sum(k * np.outer(g, g) for _, k, _, g in terms)
        self.damping = sum(
            2 * beta * math.sqrt(m * k) * np.outer(g * translational if term == "shear" and model == "fork" else g, g)
            for term, k, m, g in terms
        )
        self.dof_mass = np.concatenate([[self.mass[s]] * 3 + [self.inertia[s]] * 3 for s in (0, 1)])

    def step(self, velocity: np.ndarray, steps: int):
        """:func:`verlet` of this pair."""
        return verlet(self.stiffness, self.damping, self.dof_mass, velocity, steps)


def verlet(stiffness, damping, dof_mass, velocity: np.ndarray, steps: int):
    """Velocities and loads (2 x 6) after ``steps`` velocity Verlet steps of
    two spheres from the rest state with ``velocity`` (the bond is created
    at step 0), dashpots on the velocity at each force computation; and the
    largest load of each kind on the way (the scale to judge loads by: at a
    given step a mode may pass its node)."""
    q, v = np.zeros(12), velocity.copy()
    load = -damping @ v
    largest = np.abs(load.reshape(2, 6))
    for _ in range(steps):
        half = v + 0.5 * DT * load / dof_mass
        q = q + DT * half
        load = -stiffness @ q - damping @ half
        v = half + 0.5 * DT * load / dof_mass
        largest = np.maximum(largest, np.abs(load.reshape(2, 6)))
    return v.reshape(2, 6), load.reshape(2, 6), tuple(largest[:, kind].max() for kind in KINDS)


def pair_velocity(radii, amplitude, seed=1):
    """Random velocities of both spheres: ``amplitude`` m/s, angular ones
    ``amplitude / R`` rad/s."""
    rng = np.random.default_rng(seed)
    v = rng.normal(size=(2, 6)) * amplitude
    v[:, 3:] /= np.array(radii)[:, None]
    return v


def run_pair(library, tmp_path, pair, velocity, model, mass, ratios, beta, steps, first_at_origin):
    """LIGGGHTS on ``pair``; rows in the pair's sphere order. The atom with ID
    1 is sphere 0 if ``first_at_origin``, else sphere 1."""
    ids = (1, 2) if first_at_origin else (2, 1)
    spheres = sorted([(ids[0], 0.0, pair.radii[0]), (ids[1], pair.length, pair.radii[1])])
    coefficients = f"{ratios[0]} {ratios[1]} {E:.17g} {G:.17g} {beta}"
    commands = [*deck(model, mass, coefficients, {ids[s]: velocity[s] for s in (0, 1)}), f"run {steps}"]
    result = state(run(library, tmp_path, commands, data_file(spheres, (-0.01, 0.01))))
    order = [ids[0] - 1, ids[1] - 1]
    return result["velocity"][order], result["load"][order]


# ------------------------------------------------------------------- tests

RADII = (1.0e-3, 1.3e-3)
GAP = 0.2e-3
RATIOS = (0.8, 0.1)
BETA = 0.3


@pytest.mark.parametrize("first_at_origin", [True, False], ids=["id1-at-0", "id1-at-l"])
@pytest.mark.parametrize("mass", ["effective", "full"])
@pytest.mark.parametrize("model", ["fork", "guo"])
@pytest.mark.parametrize("steps", [1, 300])
def test_a_bent_twisted_sheared_pair_follows_the_linearised_law(library, tmp_path, model, mass, first_at_origin, steps):
    """Unequal spheres with a gap, a hollow bond, every degree of freedom
    moving (strains below 1e-6): after one step (springs from the first
    increment, dashpots on the half-step velocities) loads within 1e-7 of
    the linearised law (relative to the largest load of each kind on the
    way); after 300 (history accumulated and turned with the bond each step,
    about a period of the axial mode) within 2e-6, where the law's
    second-order terms show. Velocities within 2e-7."""
    pair = Pair(RADII, GAP, RATIOS, BETA, model, mass)
    velocity = pair_velocity(RADII, 3e-5)
    expected_velocity, expected_load, load_scale = pair.step(velocity.reshape(12), steps)
    got_velocity, got_load = run_pair(library, tmp_path, pair, velocity, model, mass, RATIOS, BETA, steps, first_at_origin)
    assert relative_difference(got_load, expected_load, load_scale) < (1e-7 if steps == 1 else 2e-6)
    assert relative_difference(got_velocity, expected_velocity) < 2e-7


@pytest.mark.parametrize("mass", ["effective", "full"])
@pytest.mark.parametrize("model", ["fork", "guo"])
@pytest.mark.parametrize("steps", [1, 300])
def test_the_style_steps_as_the_projects_eigen_model_of_the_same_bond(library, tmp_path, model, mass, steps):
    """The study's fiber of two equal touching spheres: the 3D eigen model's
    bond (fiberdt.physics.bonds, ``fork`` or ``guo``, assembled by
    fiber3d.assemble) stepped as fix nve/sphere steps it, against LIGGGHTS
    with bond_style fiber given the same E, G = E / (2 (1 + nu)), bond
    radius, beta and damping mass: the tolerances of the two-sphere law."""
    from fiberdt.physics.bonds import BondTerms
    from fiberdt.physics.fiber import Fiber
    from fiberdt.physics.fiber3d import assemble
    from fiberdt.physics.material import Material

    material = Material(RADIUS, DENSITY, 0.3, bond_radius_ratio=0.8)
    fiber = Fiber(material, E, BETA, mass, 2)
    stiffness, damping, dof_mass = assemble(BondTerms.of(fiber, model), 2)
    velocity = pair_velocity((RADIUS, RADIUS), 3e-5)
    expected_velocity, expected_load, load_scale = verlet(stiffness.dense(), damping.dense(), dof_mass, velocity.reshape(12), steps)

    shear = material.shear_modulus(E)
    coefficients = f"0.8 0.0 {E:.17g} {shear:.17g} {BETA}"
    spheres = [(1, 0.0, RADIUS), (2, material.bond_length, RADIUS)]
    commands = [*deck(model, mass, coefficients, {1: velocity[0], 2: velocity[1]}), f"run {steps}"]
    got = state(run(library, tmp_path, commands, data_file(spheres, (-0.01, 0.01))))
    assert relative_difference(got["load"], expected_load, load_scale) < (1e-7 if steps == 1 else 2e-6)
    assert relative_difference(got["velocity"], expected_velocity) < 2e-7


def test_the_two_models_differ_by_the_moment_of_the_shear_dashpot(library, tmp_path):
    """The oracle test above would pass for both models if the switch did
    nothing: at the bond's first computation (``run 0``: dashpots only) the
    torques of fork and guo differ, their forces do not."""
    pair = {model: Pair(RADII, GAP, RATIOS, BETA, model, "effective") for model in ("fork", "guo")}
    velocity = pair_velocity(RADII, 1e-4)
    loads = {m: run_pair(library, tmp_path / m, pair[m], velocity, m, "effective", RATIOS, BETA, 0, True)[1] for m in pair}
    forces, torques = ({m: loads[m][:, s] for m in loads} for s in (slice(0, 3), slice(3, 6)))
    assert np.abs(forces["fork"] - forces["guo"]).max() <= 1e-14 * np.abs(forces["guo"]).max()
    assert np.abs(torques["fork"] - torques["guo"]).max() > 0.1 * np.abs(torques["guo"]).max()


# ------------------------------------------------------------- fibers

RADIUS = 1.0e-3
CHAIN_COEFFICIENTS = f"1.0 0.0 {E:.17g} {G:.17g} 0.4"


def chain(n: int, x0: float = 0.0, ids=None) -> list[tuple[int, float, float]]:
    """n touching spheres of radius RADIUS from x0 along x, IDs 1..n unless given."""
    ids = ids or list(range(1, n + 1))
    return [(i, x0 + 2 * RADIUS * k, RADIUS) for k, i in enumerate(ids)]


def chain_velocities(n: int, amplitude: float = 1e-2, seed: int = 2) -> dict[int, np.ndarray]:
    """Random velocities of atoms 1..n (angular: amplitude / RADIUS)."""
    rng = np.random.default_rng(seed)
    v = rng.normal(size=(n, 6)) * amplitude
    v[:, 3:] /= RADIUS
    return {i + 1: v[i] for i in range(n)}


def angular_momentum(result: dict[str, np.ndarray]) -> np.ndarray:
    """Total angular momentum about the origin of equal spheres."""
    mass = 4.0 / 3.0 * math.pi * RADIUS**3 * DENSITY
    return mass * np.cross(result["x"], result["v"]).sum(axis=0) + 0.4 * mass * RADIUS**2 * result["omega"].sum(axis=0)


def test_only_the_guo_model_conserves_angular_momentum(library, tmp_path):
    """A free fiber of touching spheres. Every load of the guo model is
    moment-balanced up to the shear spring's arm (R per sphere against the
    current half length: second order), so velocity Verlet changes the
    angular momentum by a fraction proportional to the amplitude; the fork's
    shear dashpot has no moment and changes it by a fraction that does not
    shrink with the amplitude (docs/liggghts.md)."""
    n, steps = 5, 400
    change = {}
    for amplitude in (1e-3, 1e-4):
        velocities = chain_velocities(n, amplitude)
        for model in ("fork", "guo"):
            commands = deck(model, "effective", CHAIN_COEFFICIENTS, velocities)
            data = data_file(chain(n), (-0.01, 0.02))
            before = run(library, tmp_path / model, [*commands, "run 0"], data)
            after = run(library, tmp_path / model, [*commands, f"run {steps}"], data)
            scale = np.abs(angular_momentum(before)).max()
            change[model, amplitude] = np.abs(angular_momentum(after) - angular_momentum(before)).max() / scale
    assert change["guo", 1e-3] < 1e-7
    assert change["guo", 1e-3] / change["guo", 1e-4] == pytest.approx(10, rel=0.05)
    assert change["fork", 1e-3] > 1e-3
    assert change["fork", 1e-3] == pytest.approx(change["fork", 1e-4], rel=1e-3)


def test_the_springs_turn_with_the_bond(library, tmp_path):
    """Shear, bending and twist springs loaded by one step of relative
    motion, then the pair turned rigidly by 90 degrees about z in steps of
    one degree (displace_atoms between single steps, nothing integrated, no
    damping): each step's history turns with the bond at its magnitude, so
    the loads are the first loads turned by 90 degrees."""
    spheres = [(1, 0.0, RADIUS), (2, 2 * RADIUS, RADIUS)]
    commands = deck("fork", "effective", f"1.0 0.0 {E:.17g} {G:.17g} 0.0", {}, integrate=False)
    motion = {"vy": 0.01, "omegax": 10.0, "omegaz": 30.0}
    commands += ["run 0", *[f"set atom 2 {k} {v}" for k, v in motion.items()], "run 1", *[f"set atom 2 {k} 0" for k in motion], "run 0"]
    data = data_file(spheres, (-0.01, 0.01))
    loaded = state(run(library, tmp_path / "loaded", commands, data))["load"]
    turn = ["displace_atoms all rotate 0 0 0 0 0 1 1 units box", "run 1"] * 90
    turned = state(run(library, tmp_path / "turned", [*commands, *turn], data))["load"]
    quarter = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    expected = np.hstack([loaded[:, :3] @ quarter.T, loaded[:, 3:] @ quarter.T])
    assert np.abs(loaded[:, 1]).max() > 0 and np.abs(loaded[:, 3]).max() > 0 and np.abs(loaded[:, 5]).max() > 0
    # 90 rotations of the coordinates change the length by ~1e-17 m: an axial force of 1e-8 of the shear
    assert relative_difference(turned, expected) < 1e-7


def test_a_run_split_into_chunks_follows_the_same_trajectory(library, tmp_path):
    """Each run command computes the forces again at its start (unless
    ``pre no``: LIGGGHTS 3.8 then skips the setup); the history advances
    once per step, so 30 run commands of 10 steps equal one run of 300."""
    n = 5
    commands = deck("fork", "effective", CHAIN_COEFFICIENTS, chain_velocities(n))
    data = data_file(chain(n), (-0.01, 0.02))
    whole = state(run(library, tmp_path / "whole", [*commands, "run 300"], data))
    chunks = state(run(library, tmp_path / "chunks", [*commands, "run 0", *["run 10"] * 30], data))
    for key in whole:
        assert relative_difference(chunks[key], whole[key]) < 1e-13


def test_a_killed_run_continued_from_its_restart_file_keeps_the_bond_history(library, tmp_path):
    """Run 150 steps, write a restart file, be killed (SIGKILL); a new
    process reads the file and runs 150 more: the same state as 300 steps
    in one run. Without the history (the history fix removed between two
    runs, so the bonds start afresh) the state differs: the test can fail."""
    n = 5
    commands = deck("fork", "effective", CHAIN_COEFFICIENTS, chain_velocities(n))
    data = data_file(chain(n), (-0.01, 0.02))
    whole = state(run(library, tmp_path / "whole", [*commands, "run 300"], data))

    killed = tmp_path / "killed"
    run(library, killed, [*commands, "run 150", "write_restart fiber.restart"], data, kill=True)
    assert (killed / "fiber.restart").exists()
    # what a restart file of this LIGGGHTS does not keep: sorting, neighbour
    # and communication settings, the time step (it comes back as 1e-8 s), fixes
    again = [
        "read_restart fiber.restart",
        "atom_modify sort 0 0.0",
        "neighbor 1e-4 nsq",
        COMMUNICATE,
        f"timestep {DT:.17g}",
        "fix integrate all nve/sphere",
        "run 150",
    ]
    continued = state(run(library, killed, again))
    for key in whole:
        assert relative_difference(continued[key], whole[key]) < 1e-13

    forgotten = state(run(library, tmp_path / "forgotten", [*commands, "run 150", "unfix BOND_FIBER_HISTORY", "run 150"], data))
    assert relative_difference(forgotten["load"], whole["load"]) > 1e-3


def test_the_history_follows_the_atoms_when_they_are_sorted(library, tmp_path):
    """IDs scrambled along the fiber and atoms listed by ID; after 150 steps
    the atoms are sorted in space (at the setup of the next run), which
    reorders them in memory, so some bonds are then computed from their
    other atom, with that atom's copy of the history: the same trajectory
    as without sorting."""
    ids = [4, 1, 6, 3, 5, 2]
    commands = deck("guo", "full", CHAIN_COEFFICIENTS, chain_velocities(len(ids)))
    data = data_file(sorted(chain(len(ids), ids=ids)), (-0.01, 0.02))
    unsorted = state(run(library, tmp_path / "unsorted", [*commands, "run 150", "run 150"], data))
    sort = [*commands, "run 150", f"atom_modify sort 1 {RADIUS:.17g}", "run 150"]
    sorted_ = state(run(library, tmp_path / "sorted", sort, data))
    for key in ("velocity", "load"):
        assert relative_difference(sorted_[key], unsorted[key]) < 1e-12


def test_a_fiber_across_a_periodic_boundary_moves_as_inside_the_box(library, tmp_path):
    """A bond whose atoms sit on both sides of a periodic boundary is
    computed from each side (newton off), each with its own copy of the
    history: the same motion as the fiber inside a closed box, to the
    round-off that moving the fiber within the closed box gives (other
    coordinates)."""
    n = 4
    velocities = chain_velocities(n)
    inside = deck("fork", "effective", CHAIN_COEFFICIENTS, velocities)
    across = deck("fork", "effective", CHAIN_COEFFICIENTS, velocities, boundary="p f f")
    moved = {
        x0: state(run(library, tmp_path / f"inside{x0}", [*inside, "run 300"], data_file(chain(n, x0=x0), (-0.01, 0.01))))
        for x0 in (-0.003, 0.0021)
    }
    periodic = state(run(library, tmp_path / "across", [*across, "run 300"], data_file(chain(n, x0=0.002), (-0.005, 0.005))))
    for key in ("velocity", "load"):
        round_off = max(relative_difference(moved[0.0021][key], moved[-0.003][key]), 1e-12)
        assert relative_difference(periodic[key], moved[-0.003][key]) < 10 * round_off
        assert round_off < 1e-8


def test_the_build_runs_the_composite_fiber_as_debians_library_does(library, tmp_path):
    """The project's composite deck (glued contacts and harmonic bonds, no
    fiber style) through this build and through Debian's libliggghts.so.3:
    the same trajectory, bit for bit."""
    from fiberdt.liggghts.deck import Case, setup_commands
    from fiberdt.liggghts.deck import data_file as composite_data
    from fiberdt.physics.fiber import Fiber
    from fiberdt.physics.material import Material

    case = Case("chain", Fiber(Material(1e-3, 2500.0, 0.3), 1e9, 0.5, "full", 11), 1e-3, perturbation="lateral")
    commands = [*setup_commands(case, 1e-8, DATA_FILE), "run 3000"]
    built = run(library, tmp_path / "built", commands, composite_data(case))
    debian = run("libliggghts.so.3", tmp_path / "debian", commands, composite_data(case))
    for name in built:
        assert np.array_equal(built[name], debian[name]), name


def test_the_binding_loads_the_library_the_environment_names(library, tmp_path):
    """FIBERDT_LIGGGHTS_LIBRARY makes fiberdt.liggghts.capi load the build
    (which knows bond_style fiber) instead of Debian's; a missing file is
    reported with the hint to build it."""
    spheres = [(1, 0.0, RADIUS), (2, 2 * RADIUS, RADIUS)]
    commands = [*deck("fork", "effective", CHAIN_COEFFICIENTS, {}), "run 1"]
    result = run(None, tmp_path / "named", commands, data_file(spheres, (-0.01, 0.01)), env={"FIBERDT_LIGGGHTS_LIBRARY": library})
    assert result["x"].shape == (2, 3)
    with pytest.raises(RuntimeError, match=r"cannot load the LIGGGHTS library .*make setup"):
        run(None, tmp_path / "missing", commands, env={"FIBERDT_LIGGGHTS_LIBRARY": str(tmp_path / "libnone.so")})


def test_the_vibration_compute_refuses_atom_ids_with_a_gap(library, tmp_path):
    """``compute fiber/vibration`` sums over atom IDs 1..N: with IDs 1, 2, 4
    it would leave a sphere out, so the run stops with an error saying so."""
    commands = [*deck("fork", "effective", CHAIN_COEFFICIENTS, {}), "compute vibration all fiber/vibration", "run 0"]
    with pytest.raises(RuntimeError, match="needs consecutive atom IDs"):
        run(library, tmp_path, commands, data_file(chain(3, ids=[1, 2, 4]), (-0.01, 0.02)), scalars=("vibration",))


@pytest.mark.parametrize("bond", ["composite", "fork"])
def test_the_vibration_compute_is_the_python_meter_bit_for_bit(library, tmp_path, bond):
    """``compute fiber/vibration`` (the worker's energy check in this build)
    against :class:`fiberdt.liggghts.energy.VibrationMeter` with the
    masses and radii LIGGGHTS holds and the request's fibers (as the worker
    builds it for Debian's library), on the same spheres of an oblique
    collision at 100 m/s, at 0.9 x its step: equal to the last bit before
    contact (where the fibers move rigidly and it is round-off next to their
    kinetic energy), at contact and well after."""
    from dataclasses import replace as with_bond

    from fiberdt.liggghts.deck import Case, run_request, setup_commands
    from fiberdt.liggghts.deck import data_file as collision_data
    from fiberdt.liggghts.energy import VibrationMeter
    from fiberdt.liggghts.experiments import predicted_step
    from fiberdt.physics.amplification import packaged_maps
    from fiberdt.physics.fiber3d import FAMILIES
    from fiberdt.physics.material import Material
    from fiberdt.study.settings import FiberSetup

    setup = with_bond(FiberSetup(), bond=bond)
    fiber = setup.fiber(Material(1e-3, 2500.0, 0.3), 1e9, 50.0, "full")
    case = Case.of(setup, fiber, 100.0, "oblique")
    dt = 0.9 * predicted_step(packaged_maps("vv"), fiber, FAMILIES, setup.model, bond)[0]
    request = run_request(case, dt, 0, chunk=1, ke_tolerance=1e-6)
    commands = [*setup_commands(case, dt, DATA_FILE), "compute vibration all fiber/vibration"]
    contact = case.approach_steps(dt)
    for steps in (0, contact, contact + 600):
        result = run(library, tmp_path / str(steps), [*commands, f"run {steps}"], collision_data(case), scalars=("vibration", "ke", "rke"))
        masses, radii = list(result["rmass"]), list(result["radius"])
        meter = VibrationMeter.of_spheres(masses, radii, request["fibers"])
        measured = float(result["vibration"])
        assert measured == meter(result["x"], result["v"], result["omega"]), steps
        kinetic = float(result["ke"] + result["rke"])
        if steps == 0:
            assert abs(measured) < 1e-12 * kinetic
        else:
            assert 0.0 < measured < kinetic
