"""LIGGGHTS input decks, generated from a :class:`Case`.

Geometries (docs/liggghts.md):

* ``head_on``: two straight fibers on the x axis, end to end, approaching
  along their axis; only axial modes move;
* ``crosswise``: fiber A along x, fiber B along y above A's middle sphere,
  approaching along z (the impact bends both);
* ``oblique``: fiber B beyond A's end, its axis turned by ``oblique_angle``
  (degrees) in the x-y plane and its first sphere offset sideways by
  ``oblique_offset`` radii, approaching along x: an off-axis end impact that
  excites axial and bending modes of both fibers;
* ``chain``: one straight fiber with random velocities of one mode family
  (``perturbation``: ``axial`` velocities; ``lateral`` velocities and
  rotations in the x-y plane; ``twist`` angular velocities about the axis),
  rigid motion removed, and the degrees of freedom of the other families
  held still (``fix setforce``): the validation case, whose critical step
  the 3D eigen model gives for that family alone. Held still, because the
  preload of the glued bond balances only up to round-off: the tiny axial
  force left over would otherwise grow into an axial instability whenever
  the step exceeds the axial limit, whatever family was perturbed.

The impact velocity is the closing speed: each fiber moves at half of it.
:func:`write_case` writes a deck a user can run by hand: ``liggghts -in in.fibers``.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..physics.bonds import BONDED_FRICTION, BondParameters, GluedBondModel, ImpactContact, bond_parameters
from ..physics.fiber import Fiber
from ..study.settings import ENERGY_CRITERIA
from .dump import dump_command

#: The bond laws a deck can build a fiber with: ``composite`` (Guo's bond as
#: Debian's LIGGGHTS can compose it: harmonic bond plus glued contact) and
#: the project's ``bond_style fiber`` (src/liggghts/styles, docs/liggghts.md)
#: as ``model fork`` (the author's fork as its code computes it) or ``model
#: guo`` (the shear dashpot with its moment). Each is the 3D eigen model of
#: the same name (:data:`fiberdt.physics.bonds.BOND_MODELS`).
BONDS = ("composite", "fork", "guo")
#: The bonds of ``bond_style fiber``, which only the library built from
#: source (src/liggghts/build.sh) has.
FIBER_STYLE_BONDS = ("fork", "guo")
COLLISIONS = ("head_on", "crosswise", "oblique")
GEOMETRIES = (*COLLISIONS, "chain")
PERTURBATIONS = ("axial", "lateral", "twist")
DATA_FILE = "fibers.data"


@dataclass(frozen=True)
class Case:
    """One LIGGGHTS case: the fibers, how they meet, and the contact laws.

    ``fiber`` gives the material, bond modulus, damping and spheres per
    fiber; ``velocity`` is the closing speed (m/s) of a collision, or the RMS
    velocity (m/s; rad/s for ``twist``) of a chain's perturbation; ``gap``
    is the initial gap between the fibers in radii.
    """

    geometry: str
    fiber: Fiber
    velocity: float
    gap: float = 0.001
    model: GluedBondModel = field(default_factory=GluedBondModel)
    impact: ImpactContact = field(default_factory=ImpactContact)
    seed: int = 0
    perturbation: str = "axial"
    oblique_angle: float = 30.0
    oblique_offset: float = 0.5
    bond_law: str = "composite"

    def __post_init__(self) -> None:
        if self.bond_law not in BONDS:
            raise ValueError(f"unknown bond {self.bond_law!r}; known: {', '.join(BONDS)}")
        if self.geometry not in GEOMETRIES:
            raise ValueError(f"unknown geometry {self.geometry!r}; known: {', '.join(GEOMETRIES)}")
        if self.fiber.spheres is None:
            raise ValueError("a LIGGGHTS fiber needs a finite number of spheres")
        if not (math.isfinite(self.velocity) and self.velocity > 0):
            raise ValueError(f"velocity must be finite and > 0, got {self.velocity}")
        if self.perturbation not in PERTURBATIONS:
            raise ValueError(f"unknown perturbation {self.perturbation!r}; known: {', '.join(PERTURBATIONS)}")
        if not 0 <= self.oblique_offset < 2:
            raise ValueError(f"the oblique offset must lie in [0, 2) radii, got {self.oblique_offset}")

    @classmethod
    def of(cls, setup, fiber: Fiber, velocity: float, geometry: str, **kwargs) -> Case:
        """The case of a study's fibers (a :class:`fiberdt.study.settings.FiberSetup`)
        for ``fiber`` at ``velocity`` (m/s) in ``geometry``."""
        return cls(
            geometry=geometry,
            fiber=fiber,
            velocity=velocity,
            gap=setup.gap,
            model=setup.model,
            impact=setup.impact,
            oblique_angle=setup.oblique_angle,
            oblique_offset=setup.oblique_offset,
            bond_law=setup.bond,
            **kwargs,
        )

    @property
    def spheres(self) -> int:
        """Spheres per fiber."""
        return self.fiber.spheres

    @property
    def bond(self) -> BondParameters:
        """The composite bond's LIGGGHTS coefficients for these fibers."""
        return bond_parameters(self.fiber, self.model)

    @property
    def spacing(self) -> float:
        """Centre distance of bonded neighbours at rest, m: the composite
        bond's glued overlap, or touching spheres (``bond_style fiber``, whose
        rest length is the data file's distance, as the eigen model's 2 r)."""
        return self.bond.spacing if self.bond_law == "composite" else self.fiber.material.bond_length

    @property
    def n_fibers(self) -> int:
        """1 for the chain, 2 for a collision."""
        return 1 if self.geometry == "chain" else 2

    def approach_steps(self, dt: float) -> int:
        """Steps until the fibers touch (0 for the chain)."""
        if self.geometry == "chain":
            return 0
        return math.ceil(self.gap * self.fiber.material.radius / (self.velocity * dt))

    def chain_motion(self) -> list[tuple[str, np.ndarray]]:
        """The chain's initial velocities of its perturbed family, as
        (``set`` keyword, values per sphere): random, zero momentum and
        angular momentum, RMS over all values ``velocity``."""
        rng = np.random.default_rng(self.seed)
        keywords = {"axial": ("vx",), "lateral": ("vy", "omegaz"), "twist": ("omegax",)}[self.perturbation]
        values = []
        for keyword in keywords:
            v = rng.normal(size=self.spheres)
            v -= v.mean()
            if keyword == "vy":
                # no rotation of the whole chain: orthogonal to x_i as well
                x = np.arange(self.spheres) - (self.spheres - 1) / 2
                v -= x * (x @ v) / (x @ x)
            values.append(v)
        scale = self.velocity / np.sqrt(np.mean(np.concatenate(values) ** 2))
        return [(keyword, scale * v) for keyword, v in zip(keywords, values, strict=True)]


#: Forces held at zero per chain perturbation: the other families stay still.
HELD_STILL = {"axial": None, "lateral": "0.0 NULL NULL", "twist": "0.0 0.0 0.0"}


#: Cases whose spheres and data file are kept: a bisection runs one case at
#: several steps, and neither depends on the step.
CASES_KEPT = 64


@functools.lru_cache(maxsize=CASES_KEPT)
def _positions(case: Case) -> tuple[tuple[int, int, float, float, float], ...]:
    """(fiber, type, x, y, z) of every sphere."""
    r = case.fiber.material.radius
    d = case.spacing
    n = case.spheres
    length = (n - 1) * d
    fiber_a = tuple((1, 1, i * d, 0.0, 0.0) for i in range(n))
    if case.geometry == "chain":
        return fiber_a
    contact = 2 * r + case.gap * r
    if case.geometry == "head_on":
        return fiber_a + tuple((2, 2, length + contact + i * d, 0.0, 0.0) for i in range(n))
    if case.geometry == "crosswise":
        # B along y, centred over A's middle, one diameter plus gap above
        middle = (n // 2) * d
        return fiber_a + tuple((2, 2, middle, i * d - length / 2, contact) for i in range(n))
    # oblique: B's first sphere ahead of A's last, offset sideways, B's axis turned
    lateral = case.oblique_offset * r
    start = np.array([length + math.sqrt(contact**2 - lateral**2), lateral, 0.0])
    angle = math.radians(case.oblique_angle)
    axis = np.array([math.cos(angle), math.sin(angle), 0.0])
    return fiber_a + tuple((2, 2, *(float(c) for c in start + i * d * axis)) for i in range(n))


@functools.lru_cache(maxsize=CASES_KEPT)
def data_file(case: Case) -> str:
    """A ``read_data`` file: atoms (hybrid granular molecular) and bonds."""
    atoms = _positions(case)
    r = case.fiber.material.radius
    coordinates = np.array([a[2:] for a in atoms])
    margin = 4 * r
    low, high = coordinates.min(axis=0) - margin, coordinates.max(axis=0) + margin
    lines = [
        f"LIGGGHTS data file: {case.geometry}, {case.n_fibers} x {case.spheres} bonded spheres",
        "",
        f"{len(atoms)} atoms",
        f"{case.n_fibers} atom types",
        f"{case.n_fibers * (case.spheres - 1)} bonds",
        "1 bond types",
        "",
    ]
    for axis, lo, hi in zip("xyz", low, high, strict=True):
        lines.append(f"{lo:.17g} {hi:.17g} {axis}lo {axis}hi")
    lines += ["", "Atoms", ""]
    # atom-ID type x y z diameter density molecule-ID
    density = case.fiber.material.density
    for index, (fiber, atom_type, x, y, z) in enumerate(atoms, start=1):
        lines.append(f"{index} {atom_type} {x:.17g} {y:.17g} {z:.17g} {2 * r:.17g} {density:.17g} {fiber}")
    lines += ["", "Bonds", ""]
    bond_id = 0
    for index in range(1, len(atoms)):
        if atoms[index][0] == atoms[index - 1][0]:
            bond_id += 1
            lines.append(f"{bond_id} 1 {index} {index + 1}")
    return "\n".join(lines) + "\n"


def _pair_matrix(n_types: int, bonded: float, impact: float) -> str:
    """Per-type-pair values: ``bonded`` within a fiber, ``impact`` between."""
    values = [bonded if i == j else impact for i in range(n_types) for j in range(n_types)]
    return f"peratomtypepair {n_types} " + " ".join(f"{v:.17g}" for v in values)


def _initial_motion(case: Case) -> list[str]:
    if case.geometry == "chain":
        commands = [f"set atom {i} {keyword} {v:.17g}" for keyword, values in case.chain_motion() for i, v in enumerate(values, start=1)]
        if HELD_STILL[case.perturbation]:
            commands.append(f"fix hold all setforce {HELD_STILL[case.perturbation]}")
        return commands
    half = case.velocity / 2
    along = (half, 0, 0) if case.geometry in ("head_on", "oblique") else (0, 0, half)
    return [
        "group B molecule 2",
        "velocity A set {:.17g} {:.17g} {:.17g}".format(*along),
        "velocity B set {:.17g} {:.17g} {:.17g}".format(*(-c for c in along)),
    ]


#: The neighbor skin in radii (``neighbor``): bonded spheres never leave
#: their neighbours, so only the fibers' contact needs a rebuild.
SKIN_RADII = 0.5


@dataclass(frozen=True)
class BondSection:
    """What a bond law writes into the deck: its commands (``bond_style``,
    ``bond_coeff``, ...) and the contact between bonded neighbours of one
    fiber, as the per-type-pair values of the granular pair style (a law
    with no contact of its own gives it no stiffness); ``shear_ratio`` is
    the tangential over the normal stiffness the impact contact between the
    fibers takes."""

    commands: tuple[str, ...]
    kn: float
    kt: float
    gamman: float
    gammat: float
    friction: float
    rolling_friction: float
    rolling_damping: float
    rolling_stiffness: float
    shear_ratio: float


def bond_section(case: Case) -> BondSection:
    """The section of the case's bond law: :func:`composite_section` or
    :func:`fiber_style_section`."""
    return composite_section(case) if case.bond_law == "composite" else fiber_style_section(case)


def composite_section(case: Case) -> BondSection:
    """The composite bond (Guo's bond as harmonic bond plus glued contact,
    :func:`fiberdt.physics.bonds.bond_parameters`)."""
    bond = case.bond
    return BondSection(
        commands=("bond_style harmonic", f"bond_coeff 1 {bond.harmonic_k:.17g} {bond.harmonic_r0:.17g}"),
        kn=bond.contact_kn,
        kt=bond.contact_kt,
        gamman=bond.contact_gamman,
        gammat=bond.contact_gammat,
        friction=BONDED_FRICTION,
        rolling_friction=bond.rolling_friction,
        rolling_damping=bond.rolling_damping,
        rolling_stiffness=bond.rolling_stiffness,
        shear_ratio=bond.contact_kt / bond.contact_kn,
    )


def fiber_style_section(case: Case) -> BondSection:
    """The project's ``bond_style fiber`` (docs/liggghts.md, "The bond law")
    with ``model fork`` or ``model guo`` and the fiber's damping mass: the
    bond's section is the study's (``ro`` the bond radius ratio, ``ri`` 0),
    E the fiber's, G the material's shear modulus, beta the fiber's. The
    bonded neighbours touch, so their granular contact carries no load: it
    gets no stiffness, damping, friction or rolling resistance, and the
    spheres of one fiber are left out of each other's neighbour lists (its
    zero-force contacts, made and broken as the bonds vibrate, took a third
    of a head-on run; the forces, and so every trajectory, are the same)."""
    fiber, material = case.fiber, case.fiber.material
    e = fiber.youngs_modulus
    stiffness = fiber.stiffness
    return BondSection(
        commands=(
            f"bond_style fiber model {case.bond_law} damping_mass {fiber.damping_mass}",
            f"bond_coeff 1 {material.bond_radius_ratio:.17g} 0 {e:.17g} {material.shear_modulus(e):.17g} {fiber.beta:.17g}",
            FIBER_PAIR_EXCLUSION,
        ),
        kn=0.0,
        kt=0.0,
        gamman=0.0,
        gammat=0.0,
        friction=0.0,
        rolling_friction=0.0,
        rolling_damping=0.0,
        rolling_stiffness=ROLLING_STIFFNESS_UNUSED,
        shear_ratio=stiffness.shear / stiffness.axial,
    )


#: Pairs of spheres of one fiber (molecule) in no neighbour list: a fiber
#: of a fiber-style deck meets another fiber only (no self-contact).
FIBER_PAIR_EXCLUSION = "neigh_modify exclude molecule all"

#: ``rollingStiffness`` is one global value; with no rolling friction
#: between any pair (``bond_style fiber`` decks) it moves nothing.
ROLLING_STIFFNESS_UNUSED = 1.0


def setup_commands(case: Case, dt: float, data_path: str = DATA_FILE, *, neighbor_every: int = 1) -> list[str]:
    """Every command of the deck before ``run``, at time step ``dt`` (s);
    the neighbor list checked every ``neighbor_every`` steps
    (:func:`neighbor_check_interval`)."""
    bonded = bond_section(case)
    m = case.fiber.material
    n_types = case.n_fibers
    e = case.fiber.youngs_modulus
    impact_kn = case.impact.stiffness_ratio * case.fiber.stiffness.axial
    impact_kt = impact_kn * bonded.shear_ratio
    return [
        "units si",
        "atom_style hybrid granular molecular",
        # no sorting, nsq neighbours: fibers flying apart in a shrink-wrapped box
        "atom_modify map array sort 0 0.0",
        "boundary m m m",
        "newton off",
        "communicate single vel yes",
        f"read_data {data_path}",
        f"neighbor {SKIN_RADII * m.radius:.17g} nsq",
        "neigh_modify delay 0" + (f" every {neighbor_every} check yes" if neighbor_every > 1 else ""),
        *bonded.commands,
        "hard_particles yes",
        f"fix m1 all property/global youngsModulus peratomtype {' '.join([f'{e:.17g}'] * n_types)}",
        f"fix m2 all property/global poissonsRatio peratomtype {' '.join([f'{m.poisson:.17g}'] * n_types)}",
        f"fix m3 all property/global kn {_pair_matrix(n_types, bonded.kn, impact_kn)}",
        f"fix m4 all property/global kt {_pair_matrix(n_types, bonded.kt, impact_kt)}",
        f"fix m5 all property/global gamman_abs {_pair_matrix(n_types, bonded.gamman, case.impact.damping)}",
        f"fix m6 all property/global gammat_abs {_pair_matrix(n_types, bonded.gammat, case.impact.damping)}",
        f"fix m7 all property/global coefficientFriction {_pair_matrix(n_types, bonded.friction, case.impact.friction)}",
        f"fix m8 all property/global coefficientRollingFriction {_pair_matrix(n_types, bonded.rolling_friction, 0.0)}",
        f"fix m9 all property/global coefficientRollingViscousDamping {_pair_matrix(n_types, bonded.rolling_damping, 0.0)}",
        f"fix m10 all property/global rollingStiffness scalar {bonded.rolling_stiffness:.17g}",
        "pair_style gran model hooke/stiffness tangential history rolling_friction epsd3 absolute_damping on torsionTorque on",
        "pair_coeff * *",
        f"timestep {dt:.17g}",
        "fix integrate all nve/sphere",
        "group A molecule 1",
        *_initial_motion(case),
        "compute ke all ke",
        "compute rke all erotate/sphere",
        "variable energy equal c_ke+c_rke",
    ]


def neighbor_check_interval(case: Case, dt: float, steps: int, ke_tolerance: float) -> int:
    """Steps between neighbor-list checks of a run of ``steps`` steps in all
    (approach included) at step ``dt`` (s): ``steps`` (no check during the
    run) where no sphere can move half the skin over the whole run, else 1
    (LIGGGHTS' default, every step).

    Why this is safe: LIGGGHTS rebuilds the list (at a check) once a sphere
    has moved half the skin since the last build; the list of the start then
    holds every pair that can come into contact for as long as no sphere
    has (two spheres each within half the skin of where they were close by
    at most a skin). A collision's fibers carry the kinetic energy ``KE0``
    of their closing speed; while a run is judged at all its energy stays
    below ``(1 + ke_tolerance) KE0``, so no sphere is faster than with all
    of it (``sqrt(n (1 + tol)) v / 2`` for ``n`` spheres), and no sphere
    moves farther than that speed times the run's time. Where that is below
    half the skin, the run with and without checks builds its list once, at
    the start, and computes the same forces. A shorter interval that is not
    the whole run is never safe by this argument: a sphere just short of
    half the skin at one check may travel on for the whole interval, which
    is why an interval from the speed alone is not used. The chain (random
    velocities of one family) is checked every step."""
    if case.geometry == "chain":
        return 1
    spheres = case.n_fibers * case.spheres
    fastest = math.sqrt(spheres * (1.0 + ke_tolerance)) * case.velocity / 2.0
    half_skin = 0.5 * SKIN_RADII * case.fiber.material.radius
    return max(1, steps) if fastest * steps * dt <= half_skin else 1


def run_request(
    case: Case,
    dt: float,
    steps: int,
    *,
    chunk: int,
    ke_tolerance: float,
    chunk_growth: float = 1.0,
    chunk_max: int | None = None,
    dump_every: int = 0,
    energy: str = "vibration",
) -> dict:
    """The worker request of one run of ``case`` at step ``dt`` (s):
    ``steps`` after contact, the energy checked after ``chunk`` steps and
    then on chunks growing by ``chunk_growth`` up to ``chunk_max`` steps
    (:func:`fiberdt.liggghts.worker.check_steps`; growth 1: every ``chunk``
    steps), the neighbor list checked as :func:`neighbor_check_interval`
    allows, the positions dumped every ``dump_every`` steps (0: none) into
    the worker's directory (:data:`fiberdt.liggghts.dump.DUMP_FILE`), judged
    by the kinetic energy ``energy`` (:data:`fiberdt.study.settings.ENERGY_CRITERIA`;
    ``vibration`` carries each sphere's fiber; masses and radii are LIGGGHTS')."""
    if energy not in ENERGY_CRITERIA:
        raise ValueError(f"unknown energy criterion {energy!r}; known: {', '.join(ENERGY_CRITERIA)}")
    total = case.approach_steps(dt) + steps
    dump = [dump_command(dump_every)] if dump_every else []
    every = neighbor_check_interval(case, dt, total, ke_tolerance)
    return {
        "data_name": DATA_FILE,
        "data": data_file(case),
        "commands": [*setup_commands(case, dt, DATA_FILE, neighbor_every=every), *dump],
        "steps": total,
        "chunk": chunk,
        "chunk_growth": chunk_growth,
        "chunk_max": chunk_max,
        "ke_tolerance": ke_tolerance,
        "energy": energy,
        **(_spheres(case) if energy == "vibration" else {}),
    }


def _spheres(case: Case) -> dict:
    """Each sphere's fiber (molecule ID), in the order of the data file's
    atom IDs (the order the worker gathers in)."""
    return {"fibers": [fiber for fiber, *_ in _positions(case)]}


def input_script(case: Case, dt: float, steps: int, *, thermo_every: int = 100, dump_every: int = 0) -> str:
    """A whole deck (``in.fibers``) that runs the case for ``steps`` after contact."""
    fiber = case.fiber
    lines = [
        f"# {case.geometry}: E = {fiber.youngs_modulus:g} Pa, beta = {fiber.beta:g}, "
        f"damping mass {fiber.damping_mass}, v = {case.velocity:g} m/s, dt = {dt:g} s",
        "# Generated by fiberdt.liggghts.deck; run with: liggghts -in in.fibers",
        *setup_commands(case, dt),
        "thermo_style custom step c_ke c_rke v_energy",
        f"thermo {thermo_every}",
    ]
    if dump_every:
        lines.append(dump_command(dump_every))
    lines.append(f"run {case.approach_steps(dt) + steps}")
    return "\n".join(lines) + "\n"


def write_case(case: Case, directory: str | Path, dt: float, steps: int, **kwargs) -> Path:
    """Write ``in.fibers`` and the data file into ``directory``; returns the script's path."""
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    (directory / DATA_FILE).write_text(data_file(case))
    script = directory / "in.fibers"
    script.write_text(input_script(case, dt, steps, **kwargs))
    return script
