"""LIGGGHTS input decks, generated from a :class:`Case`.

Geometries:

* ``head_on``: two straight fibers on the x axis, end to end, approaching
  along their axis;
* ``crosswise``: fiber A along x, fiber B along y above A's middle sphere,
  approaching along z (the impact bends both);
* ``chain``: one straight fiber with random zero-mean axial velocities (the
  validation case whose critical step the eigen theory gives exactly).

The impact velocity is the closing speed: each fiber moves at half of it.
:func:`write_case` writes a deck a user can run by hand: ``liggghts -in in.fibers``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..material import Material
from .model import BONDED_FRICTION, BondParameters, GluedBondModel, ImpactContact, bond_parameters

GEOMETRIES = ("head_on", "crosswise", "chain")
DATA_FILE = "fibers.data"


@dataclass(frozen=True)
class Case:
    geometry: str
    spheres: int
    material: Material
    youngs_modulus: float
    beta: float
    damping_mass: str
    velocity: float
    gap: float = 0.001  # initial gap between the fibers, in radii
    model: GluedBondModel = field(default_factory=GluedBondModel)
    impact: ImpactContact = field(default_factory=ImpactContact)
    seed: int = 0

    def __post_init__(self) -> None:
        if self.geometry not in GEOMETRIES:
            raise ValueError(f"unknown geometry {self.geometry!r}; known: {', '.join(GEOMETRIES)}")
        if self.spheres < 2:
            raise ValueError(f"a fiber needs at least 2 spheres, got {self.spheres}")
        if not self.velocity > 0:
            raise ValueError(f"velocity must be > 0, got {self.velocity}")

    @property
    def bond(self) -> BondParameters:
        return bond_parameters(self.material, self.youngs_modulus, self.beta, self.damping_mass, self.model)

    @property
    def n_fibers(self) -> int:
        return 1 if self.geometry == "chain" else 2

    def approach_steps(self, dt: float) -> int:
        """Steps until the fibers touch."""
        if self.geometry == "chain":
            return 0
        return math.ceil(self.gap * self.material.radius / (self.velocity * dt))

    def chain_velocities(self) -> np.ndarray:
        """Axial velocities of the chain: random, zero mean (no rigid motion),
        RMS equal to ``velocity``; every mode is excited."""
        rng = np.random.default_rng(self.seed)
        v = rng.normal(size=self.spheres)
        v -= v.mean()
        return self.velocity * v / np.sqrt(np.mean(v**2))


def _positions(case: Case) -> list[tuple[int, int, float, float, float]]:
    """(fiber, type, x, y, z) of every sphere."""
    r = case.material.radius
    d = case.bond.spacing
    n = case.spheres
    length = (n - 1) * d
    if case.geometry == "chain":
        return [(1, 1, i * d, 0.0, 0.0) for i in range(n)]
    if case.geometry == "head_on":
        start_b = length + 2 * r + case.gap * r
        return [(1, 1, i * d, 0.0, 0.0) for i in range(n)] + [
            (2, 2, start_b + i * d, 0.0, 0.0) for i in range(n)
        ]
    # crosswise: B along y, centred over A's middle, one diameter plus gap above
    middle = (n // 2) * d
    height = 2 * r + case.gap * r
    return [(1, 1, i * d, 0.0, 0.0) for i in range(n)] + [
        (2, 2, middle, i * d - length / 2, height) for i in range(n)
    ]


def data_file(case: Case) -> str:
    """A ``read_data`` file: atoms (hybrid granular molecular) and bonds."""
    atoms = _positions(case)
    r = case.material.radius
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
    for index, (fiber, atom_type, x, y, z) in enumerate(atoms, start=1):
        lines.append(f"{index} {atom_type} {x:.17g} {y:.17g} {z:.17g} {2 * r:.17g} {case.material.density:.17g} {fiber}")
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


def setup_commands(case: Case, dt: float, data_path: str = DATA_FILE) -> list[str]:
    """Every command of the deck before ``run``."""
    bond = case.bond
    m = case.material
    n_types = case.n_fibers
    e = case.youngs_modulus
    impact_kn = case.impact.stiffness_ratio * bond.axial_stiffness
    impact_kt = impact_kn * bond.contact_kt / bond.contact_kn
    commands = [
        "units si",
        "atom_style hybrid granular molecular",
        # no sorting, nsq neighbours: fibers flying apart in a shrink-wrapped box
        "atom_modify map array sort 0 0.0",
        "boundary m m m",
        "newton off",
        "communicate single vel yes",
        f"read_data {data_path}",
        f"neighbor {0.5 * m.radius:.17g} nsq",
        "neigh_modify delay 0",
        "bond_style harmonic",
        f"bond_coeff 1 {bond.harmonic_k:.17g} {bond.harmonic_r0:.17g}",
        "hard_particles yes",
        f"fix m1 all property/global youngsModulus peratomtype {' '.join([f'{e:.17g}'] * n_types)}",
        f"fix m2 all property/global poissonsRatio peratomtype {' '.join([f'{m.poisson:.17g}'] * n_types)}",
        f"fix m3 all property/global kn {_pair_matrix(n_types, bond.contact_kn, impact_kn)}",
        f"fix m4 all property/global kt {_pair_matrix(n_types, bond.contact_kt, impact_kt)}",
        f"fix m5 all property/global gamman_abs {_pair_matrix(n_types, bond.contact_gamman, case.impact.damping)}",
        f"fix m6 all property/global gammat_abs {_pair_matrix(n_types, bond.contact_gammat, case.impact.damping)}",
        f"fix m7 all property/global coefficientFriction {_pair_matrix(n_types, BONDED_FRICTION, case.impact.friction)}",
        f"fix m8 all property/global coefficientRollingFriction {_pair_matrix(n_types, bond.rolling_friction, 0.0)}",
        f"fix m9 all property/global coefficientRollingViscousDamping {_pair_matrix(n_types, bond.rolling_damping, 0.0)}",
        f"fix m10 all property/global rollingStiffness scalar {bond.rolling_stiffness:.17g}",
        "pair_style gran model hooke/stiffness tangential history rolling_friction epsd3 "
        "absolute_damping on torsionTorque on",
        "pair_coeff * *",
        f"timestep {dt:.17g}",
        "fix integrate all nve/sphere",
        "group A molecule 1",
    ]
    if case.geometry == "chain":
        for index, v in enumerate(case.chain_velocities(), start=1):
            commands.append(f"set atom {index} vx {v:.17g}")
    else:
        half = case.velocity / 2
        commands.append("group B molecule 2")
        if case.geometry == "head_on":
            commands += [f"velocity A set {half:.17g} 0 0", f"velocity B set {-half:.17g} 0 0"]
        else:
            commands += [f"velocity A set 0 0 {half:.17g}", f"velocity B set 0 0 {-half:.17g}"]
    commands += [
        "compute ke all ke",
        "compute rke all erotate/sphere",
        "variable energy equal c_ke+c_rke",
    ]
    return commands


def input_script(case: Case, dt: float, steps: int, *, thermo_every: int = 100, dump_every: int = 0) -> str:
    lines = [
        f"# {case.geometry}: E = {case.youngs_modulus:g} Pa, beta = {case.beta:g}, "
        f"damping mass {case.damping_mass}, v = {case.velocity:g} m/s, dt = {dt:g} s",
        "# Generated by fiberdt.liggghts.deck; run with: liggghts -in in.fibers",
        *setup_commands(case, dt),
        "thermo_style custom step c_ke c_rke v_energy",
        f"thermo {thermo_every}",
    ]
    if dump_every:
        lines.append(f"dump positions all custom {dump_every} dump.fibers id mol x y z radius")
    lines.append(f"run {case.approach_steps(dt) + steps}")
    return "\n".join(lines) + "\n"


def write_case(case: Case, directory: str | Path, dt: float, steps: int, **kwargs) -> Path:
    """Write ``in.fibers`` and the data file into ``directory``."""
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    (directory / DATA_FILE).write_text(data_file(case))
    script = directory / "in.fibers"
    script.write_text(input_script(case, dt, steps, **kwargs))
    return script


def main(argv=None) -> None:
    """Write one case of a study as a deck to run by hand with ``liggghts``."""
    import argparse

    from ..amplification import derived_maps
    from ..config import load_config
    from ..config import material as study_material
    from .doe import predicted_step, settings_from_config

    parser = argparse.ArgumentParser(
        prog="python -m fiberdt.liggghts.deck",
        description="Write one LIGGGHTS case of a study (in.fibers + fibers.data); run it with: liggghts -in in.fibers",
    )
    parser.add_argument("--config", default="config/config.yaml")
    parser.add_argument("--youngs-modulus", type=float, default=1e9, help="Pa")
    parser.add_argument("--beta", type=float, default=0.0)
    parser.add_argument("--velocity", type=float, default=1.0, help="impact (closing) speed, m/s")
    parser.add_argument("--damping-mass", choices=["full", "effective"], default=None)
    parser.add_argument("--geometry", choices=GEOMETRIES, default=None)
    parser.add_argument("--dt", type=float, default=None, help="s; default 0.9 x the vv prediction")
    parser.add_argument("--steps", type=int, default=None, help="after contact; default from the config")
    parser.add_argument("--dump-every", type=int, default=0)
    parser.add_argument("--out", default="liggghts-case")
    args = parser.parse_args(argv)
    study = load_config(args.config)
    setup, settings = settings_from_config(study)
    mat = study_material(study)
    damping_mass = args.damping_mass or (study["damping_mass"] if isinstance(study["damping_mass"], str) else study["damping_mass"][0])
    case = setup.case(mat, args.youngs_modulus, args.beta, damping_mass, args.velocity, geometry=args.geometry)
    prediction = predicted_step(derived_maps("vv"), mat, args.youngs_modulus, args.beta, damping_mass, setup.spheres)
    dt = args.dt if args.dt is not None else 0.9 * prediction
    script = write_case(case, args.out, dt, args.steps or settings.steps, dump_every=args.dump_every)
    print(f"wrote {script} (dt = {dt:.6g} s; vv prediction {prediction:.6g} s); run: cd {args.out} && liggghts -in in.fibers")


if __name__ == "__main__":
    main()
