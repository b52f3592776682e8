"""The plan of a study: one typed :class:`Study`, built once from the
validated config, the only code that reads the raw config's keys (the
checks of :mod:`fiberdt.study.config` aside).

It holds what the config means: the material, the DOE levels, the damping
conventions, each stage's cases, the method registry (:class:`Method`: DOE
grid, systems, fit groups, table files), the figures, the derived values
(Hertz velocity, reference E and beta, whether there is a fork verdict), the
result paths (through :mod:`fiberdt.study.paths`) and every rule's params.
Params are plain values (numbers, strings, lists, dicts), because Snakemake
reruns a job when they change and ignores any other kind of object; each
rule gets only what its results depend on, so that changing anything else
reruns nothing.
"""

from __future__ import annotations

import copy
import itertools
from collections.abc import Callable
from dataclasses import asdict, dataclass, replace

import numpy as np

from ..physics.bonds import GluedBondModel, ImpactContact
from ..physics.material import Material
from ..physics.schemes import SCHEMES
from . import paths
from .counts import INFINITE, parse_count
from .design import reference_level, spread_indices
from .identifiability import SOLVER_RESOLUTION
from .settings import BisectionSettings, FiberSetup

#: The criterion of the blind sample: the study's own procedure, its blind
#: first guess with its criterion, the total kinetic energy.
BLIND_ENERGY = "total"

#: The LIGGGHTS bond laws (:data:`fiberdt.liggghts.deck.BONDS`), each its own method.
LIGGGHTS_BONDS = ("composite", "fork", "guo")
#: The bond models the fork's formulas are judged against: its own bond, and
#: Guo's (what a consistent Guo bond would need).
VERDICT_MODELS = ("fork", "guo")
#: The rotation (rad) of every sphere of the released free fiber: a small
#: shear of every bond (the linear model scales with it).
FREE_FIBER_SHEAR_ANGLE = 1e-3


def liggghts_method(bond: str) -> str:
    """The method name of the LIGGGHTS fibers of one bond law: ``liggghts``
    for the composite bond (the pipeline's LIGGGHTS method from the start),
    ``liggghts_<bond>`` for the others."""
    if bond not in LIGGGHTS_BONDS:
        raise ValueError(f"unknown LIGGGHTS bond {bond!r}; known: {', '.join(LIGGGHTS_BONDS)}")
    return "liggghts" if bond == "composite" else f"liggghts_{bond}"


#: The bond law of each LIGGGHTS method.
LIGGGHTS_METHOD_BONDS = {liggghts_method(bond): bond for bond in LIGGGHTS_BONDS}
#: The methods whose fits make an alpha table, in table order.
METHODS = ("eigen", "fiber3d", "fiber3d_sweep", *LIGGGHTS_METHOD_BONDS)
#: The collision the fiber picture shows, first choice first: one that bends the fibers.
SNAPSHOT_GEOMETRIES = ("oblique", "crosswise")
#: DOE points of the solver sample (spread over beta).
SOLVER_SAMPLE_POINTS = 5
#: Largest chain of the solver sample (the dense solver is O(N^3)).
SOLVER_SAMPLE_MAX_N = 100


def levels(spec: dict) -> np.ndarray:
    """The DOE levels of one factor (a ``range`` of the schema)."""
    if spec["spacing"] == "log":
        return np.geomspace(spec["start"], spec["stop"], spec["levels"])
    return np.linspace(spec["start"], spec["stop"], spec["levels"])


@dataclass(frozen=True)
class Range:
    """One factor of the DOE: its ends, number of levels, spacing and levels."""

    start: float
    stop: float
    count: int
    spacing: str
    values: tuple[float, ...]


@dataclass(frozen=True)
class EigenStage:
    """The eigen method on the axial chain."""

    enabled: bool
    particles: tuple[int, ...]
    schemes: tuple[str, ...]
    solver: str


@dataclass(frozen=True)
class Fiber3DStage:
    """The 3D fiber: its DOE (particles x schemes x bond models) and the sweep of N."""

    enabled: bool
    particles: tuple[int, ...]
    schemes: tuple[str, ...]
    models: tuple[str, ...]
    solver: str
    #: particle counts of the sweep (:data:`fiberdt.study.paths.INFINITE`: the infinite fiber)
    sweep: tuple[int | float, ...]


@dataclass(frozen=True)
class ValidationStage:
    """The LIGGGHTS chain against the 3D model, one family at a time."""

    enabled: bool
    betas: tuple[float, ...]
    perturbations: tuple[str, ...]
    youngs_modulus: float
    perturbation: float
    steps: int


@dataclass(frozen=True)
class DetectorStage:
    """The detector's bias against run length and KE tolerance."""

    enabled: bool
    steps: tuple[int, ...]
    ke_tolerances: tuple[float, ...]
    betas: tuple[float, ...]
    tolerance: float


@dataclass(frozen=True)
class LiggghtsStage:
    """The bisection method on LIGGGHTS."""

    enabled: bool
    geometries: tuple[str, ...]
    velocities: tuple[float, ...]
    setup: FiberSetup
    bisection: BisectionSettings
    shards: int
    timeout: float
    blind_sample: int
    validation: ValidationStage
    detector: DetectorStage
    #: the bond laws the experiments run, each in turn; the first is the primary
    bonds: tuple[str, ...] = ("composite",)

    @property
    def spheres(self) -> int:
        """Spheres per LIGGGHTS fiber."""
        return self.setup.spheres

    @property
    def primary_bond(self) -> str:
        """The bond of the detector, the snapshot and the LIGGGHTS figures: the first."""
        return self.bonds[0]

    def setup_of(self, bond: str) -> FiberSetup:
        """The fibers with ``bond``'s law."""
        if bond not in self.bonds:
            raise ValueError(f"the study runs no LIGGGHTS fibers with the {bond} bond; it runs {', '.join(self.bonds)}")
        return replace(self.setup, bond=bond)


@dataclass(frozen=True)
class TimeStepRulesStage:
    """The time-step rules against the exact 3D step (vv): which rules
    (:data:`fiberdt.physics.rules.RULES` names)."""

    enabled: bool
    names: tuple[str, ...]


@dataclass(frozen=True)
class Method:
    """One method of the registry: how its alpha rows call it (``fitted_as``),
    the design one of its DOE tables holds (``grid``: column -> levels), and
    its fit groups ((system, damping mass) -> the DOE files that fit reads)."""

    name: str
    fitted_as: str
    grid: dict[str, list]
    groups: dict[tuple[str, str], list[str]]

    @property
    def systems(self) -> list[str]:
        """The systems (chain, bond models, geometries) of its fits."""
        return list(dict.fromkeys(system for system, _ in self.groups))

    @property
    def fit_files(self) -> list[str]:
        """The per-group fits its alpha table collects."""
        return [paths.fit(self.name, system, dm) for system, dm in self.groups]

    @property
    def table(self) -> str:
        """Its alpha table."""
        return paths.alpha_table(self.name)


@dataclass(frozen=True)
class Figure:
    """One figure: drawn per damping convention or once, its inputs for a
    convention (None when drawn once), and its params (a figure drawn per
    convention also takes the convention)."""

    name: str
    per_damping_mass: bool
    inputs: Callable[[str | None], dict]
    params: dict

    def stems(self, damping_masses) -> list[str]:
        """The file names (no extension) the study makes of it."""
        return [f"{self.name}_{dm}" for dm in damping_masses] if self.per_damping_mass else [self.name]


class Study:
    """The plan of one study, from a config the schema validated (defaults
    filled) and :func:`fiberdt.study.config.check_study` accepted."""

    def __init__(self, config: dict) -> None:
        #: The validated config itself: provenance records it, nothing else reads it.
        self.config = copy.deepcopy(config)
        self.material_params = dict(config["material"])
        self.material = Material(**self.material_params)
        self.youngs_modulus_range = _range(config["doe"]["youngs_modulus"])
        self.damping_range = _range(config["doe"]["damping"])
        value = config["damping_mass"]
        self.damping_masses: tuple[str, ...] = (value,) if isinstance(value, str) else tuple(value)
        eigen, fiber3d, lig = config["eigen"], config["fiber3d"], config["liggghts"]
        self.eigen = EigenStage(eigen["enabled"], tuple(eigen["particles"]), tuple(eigen["schemes"]), eigen["solver"])
        self.fiber3d = Fiber3DStage(
            fiber3d["enabled"],
            tuple(fiber3d["particles"]),
            tuple(fiber3d["schemes"]),
            tuple(fiber3d["models"]),
            fiber3d["solver"],
            tuple(parse_count(n) for n in fiber3d["sweep"]),
        )
        bis, val, det = lig["bisection"], lig["validation"], lig["detector"]
        bonds = (lig["bond"],) if isinstance(lig["bond"], str) else tuple(lig["bond"])
        self.liggghts = LiggghtsStage(
            enabled=lig["enabled"],
            geometries=tuple(lig["geometries"]),
            velocities=tuple(float(v) for v in lig["velocities"]),
            setup=FiberSetup(
                spheres=lig["spheres_per_fiber"],
                gap=lig["gap"],
                model=GluedBondModel(**lig["model"]),
                impact=ImpactContact(**lig["impact"]),
                oblique_angle=lig["oblique"]["angle"],
                oblique_offset=lig["oblique"]["offset"],
            ),
            bisection=BisectionSettings(
                steps=lig["steps"],
                time=lig["time"],
                chunk=lig["chunk_steps"],
                ke_tolerance=lig["ke_tolerance"],
                tolerance=bis["tolerance"],
                start=bis["start"],
                bracket=bis["bracket"],
                blind_first_guess=bis["first_guess"],
                max_runs=bis["max_runs"],
                chunk_growth=lig["chunk_growth"],
                chunk_max=lig["chunk_max"],
                run_length=bis["run_length"],
                decaying_steps=bis["decaying_steps"],
                energy=lig["energy"],
            ),
            shards=lig["shards"],
            timeout=lig["timeout"],
            blind_sample=bis["blind_sample"],
            validation=ValidationStage(
                val["enabled"], tuple(val["betas"]), tuple(val["perturbations"]), val["youngs_modulus"], val["perturbation"], val["steps"]
            ),
            detector=DetectorStage(det["enabled"], tuple(det["steps"]), tuple(det["ke_tolerances"]), tuple(det["betas"]), det["tolerance"]),
            bonds=bonds,
        )
        rules = config["time_step_rules"]
        self.time_step_rules = TimeStepRulesStage(rules["enabled"], tuple(rules["names"]))
        self.fit_confidence: float = config["fit"]["confidence"]
        self.published_values: str = config["published_values"]
        self.fork_examples: str = config["fork_examples"]

    # ------------------------------------------------------ derived values

    @property
    def youngs_moduli(self) -> tuple[float, ...]:
        """The DOE levels of E, Pa."""
        return self.youngs_modulus_range.values

    @property
    def betas(self) -> tuple[float, ...]:
        """The DOE levels of beta."""
        return self.damping_range.values

    @property
    def primary_damping_mass(self) -> str:
        """The convention the paper and the single-convention figures show: the first."""
        return self.damping_masses[0]

    @property
    def hertz_velocity(self) -> float:
        """Velocity (m/s) for the Hertz reference step of the eigen tables: the
        largest impact velocity of the study, which gives the smallest, most
        conservative Hertz step."""
        return max(self.liggghts.velocities)

    @property
    def reference_youngs_modulus(self) -> float:
        """The E at which figures draw dt against beta: the middle level."""
        return reference_level(self.youngs_moduli)

    @property
    def reference_beta(self) -> float:
        """The beta at which figures draw dt against E: the middle level."""
        return reference_level(self.betas)

    @property
    def has_sweep(self) -> bool:
        """Whether the study sweeps the 3D fiber's N."""
        return self.fiber3d.enabled and bool(self.fiber3d.sweep)

    @property
    def sweep_models(self) -> list[str]:
        """The bond models swept over N."""
        return list(self.fiber3d.models) if self.has_sweep else []

    @property
    def has_fork_verdict(self) -> bool:
        """Whether the study judges the fork's formulas: against the sweep of the fork's or Guo's bond."""
        return bool(self.fork_verdict_models)

    @property
    def fork_verdict_models(self) -> list[str]:
        """The swept bond models the fork's formulas are judged against."""
        return [m for m in VERDICT_MODELS if m in self.sweep_models]

    @property
    def has_fork_model(self) -> bool:
        """Whether the study models the fork's bond in 3D: the released free
        fiber and the fork's example decks need it."""
        return self.fiber3d.enabled and "fork" in self.fiber3d.models

    @property
    def has_time_step_rules(self) -> bool:
        """Whether the study compares the time-step rules (with the 3D fiber's exact step)."""
        return self.time_step_rules.enabled and self.fiber3d.enabled

    @property
    def snapshot_geometry(self) -> str:
        """The collision the fiber picture shows: one that bends the fibers."""
        return next((g for g in SNAPSHOT_GEOMETRIES if g in self.liggghts.geometries), self.liggghts.geometries[0])

    @property
    def derived_schemes(self) -> list[str]:
        """Schemes the eigen and 3D stages use (vv for the sweep)."""
        schemes = set(self.eigen.schemes if self.eigen.enabled else ())
        schemes |= set(self.fiber3d.schemes if self.fiber3d.enabled else ())
        if self.has_sweep:
            schemes.add("vv")
        return sorted(schemes, key=list(SCHEMES).index)

    @property
    def fitted_schemes(self) -> list[str]:
        """Schemes some alpha fit of the study uses (LIGGGHTS runs velocity Verlet)."""
        schemes = set(self.derived_schemes) | ({"vv"} if self.liggghts.enabled else set())
        return sorted(schemes, key=list(SCHEMES).index)

    @property
    def fitted_counts(self) -> list[int | float]:
        """Fiber lengths (spheres; :data:`INFINITE` for the infinite fiber) some alpha fit of the study uses."""
        counts = list(self.eigen.particles if self.eigen.enabled else ())
        counts += [*self.fiber3d.particles, *self.fiber3d.sweep] if self.fiber3d.enabled else []
        counts += [self.liggghts.spheres] if self.liggghts.enabled else []
        return sorted(set(counts))

    # ------------------------------------------------------------- cases

    def eigen_cases(self) -> list[tuple[str, str, int]]:
        """(damping_mass, scheme, n) of every eigen DOE."""
        if not self.eigen.enabled:
            return []
        return list(itertools.product(self.damping_masses, self.eigen.schemes, self.eigen.particles))

    def eigen_files(self) -> list[str]:
        """Every eigen DOE table."""
        return [paths.eigen_doe(*case) for case in self.eigen_cases()]

    def largest_eigen_cases(self) -> list[tuple[str, int]]:
        """(scheme, N) of the figures and the paper: every scheme at the largest N."""
        if not self.eigen.enabled:
            return []
        return [(scheme, max(self.eigen.particles)) for scheme in self.eigen.schemes]

    def largest_eigen_files(self, damping_mass: str) -> list[str]:
        """The eigen DOE of each :meth:`largest_eigen_cases` in one convention."""
        return [paths.eigen_doe(damping_mass, s, n) for s, n in self.largest_eigen_cases()]

    def fiber3d_cases(self) -> list[tuple[str, str, str, int]]:
        """(model, damping_mass, scheme, n) of every 3D DOE."""
        if not self.fiber3d.enabled:
            return []
        f = self.fiber3d
        return list(itertools.product(f.models, self.damping_masses, f.schemes, f.particles))

    def fiber3d_files(self) -> list[str]:
        """Every 3D DOE table."""
        return [paths.fiber3d_doe(*case) for case in self.fiber3d_cases()]

    def fiber3d_counts(self) -> list[int | float]:
        """Every N a 3D DOE table may be made for (the infinite fiber included)."""
        return sorted(set(self.fiber3d.particles) | {INFINITE})

    def sweep_files(self, damping_mass: str | None = None) -> list[str]:
        """The sweep tables (of one convention, when given)."""
        conventions = self.damping_masses if damping_mass is None else (damping_mass,)
        return [paths.fiber3d_sweep(m, dm) for m in self.sweep_models for dm in conventions]

    def fork_sweep_files(self) -> list[str]:
        """The sweeps the fork verdict reads: of the fork's and Guo's bond."""
        return [paths.fiber3d_sweep(m, dm) for m in self.fork_verdict_models for dm in self.damping_masses]

    def time_step_rule_cases(self) -> list[tuple[str, str, int]]:
        """(model, damping_mass, n) of every rules table: each 3D DOE under vv."""
        if not self.has_time_step_rules:
            return []
        return list(itertools.product(self.fiber3d.models, self.damping_masses, self.fiber3d.particles))

    def time_step_rule_files(self) -> list[str]:
        """Every rules table."""
        return [paths.time_step_rules(*case) for case in self.time_step_rule_cases()]

    def time_step_rule_summary(self) -> list[str]:
        """The rules' summary table (CSV, LaTeX, Markdown) and the figure's rows; none without the stage."""
        if not self.has_time_step_rules:
            return []
        return [paths.table("time_step_rules", ext) for ext in ("csv", "tex", "md")] + [paths.time_step_rule_curves()]

    def liggghts_points(self) -> list[tuple[float, float, float, str]]:
        """(E, beta, velocity, geometry) of the LIGGGHTS DOE, in a fixed order."""
        product = itertools.product(self.youngs_moduli, self.betas, self.liggghts.velocities, self.liggghts.geometries)
        return [(float(e), float(b), float(v), str(g)) for e, b, v, g in product]

    def shard_points(self, shard: int) -> list[tuple[float, float, float, str]]:
        """The points of one shard: every (velocity, geometry) of a fiber (E,
        beta) goes to one shard, so that the shard computes the fiber's
        prediction once (a fork prediction costs 27 ms); the fibers are
        interleaved, so that neighbours (similar cost) go to different shards."""
        if not 0 <= shard < self.liggghts.shards:
            raise ValueError(f"shard index {shard} outside 0..{self.liggghts.shards - 1}")
        per_fiber = len(self.liggghts.velocities) * len(self.liggghts.geometries)
        points = self.liggghts_points()
        fibers = range(shard, len(points) // per_fiber, self.liggghts.shards)
        return [point for f in fibers for point in points[f * per_fiber : (f + 1) * per_fiber]]

    def blind_points(self) -> list[tuple[float, float, float, str]]:
        """The DOE points also bisected from the blind start (in every damping
        convention, with every bond): spread over the DOE."""
        points = self.liggghts_points()
        return [points[i] for i in spread_indices(self.liggghts.blind_sample, len(points))]

    @property
    def has_blind_sample(self) -> bool:
        """Whether the study bisects a sample from the blind start."""
        return self.liggghts.enabled and bool(self.liggghts.blind_sample)

    def blind_alpha_inputs(self) -> dict:
        """What the blind sample's alpha table reads: each bond's blind sample and DOE, the published values."""
        return {
            "blind": [paths.liggghts("blind_sample", b) for b in self.liggghts_bonds],
            "doe": [paths.liggghts("doe", b) for b in self.liggghts_bonds],
            "published": self.published_values,
        }

    def liggghts_shard_files(self, bond: str) -> list[str]:
        """Every shard of the LIGGGHTS DOE of one bond law."""
        shards = self.liggghts.shards
        return [paths.liggghts_shard(bond, dm, k, shards) for dm in self.damping_masses for k in range(shards)]

    @property
    def liggghts_bonds(self) -> tuple[str, ...]:
        """The bond laws the study runs LIGGGHTS with (none without the stage)."""
        return self.liggghts.bonds if self.liggghts.enabled else ()

    def liggghts_methods(self) -> list[str]:
        """The LIGGGHTS methods (one per bond law) the study fits."""
        return [liggghts_method(bond) for bond in self.liggghts_bonds]

    def primary_liggghts_doe(self) -> dict[str, str]:
        """``{"liggghts": the DOE of the primary bond}`` as an input, or nothing without the stage."""
        return {"liggghts": paths.liggghts("doe", self.liggghts.primary_bond)} if self.liggghts.enabled else {}

    @staticmethod
    def is_liggghts(method: str) -> bool:
        """Whether ``method`` is a LIGGGHTS method (its systems are geometries)."""
        return method in LIGGGHTS_METHOD_BONDS

    def solver_sample_betas(self) -> list[float]:
        """The beta levels of the solver sample."""
        return [self.betas[i] for i in spread_indices(SOLVER_SAMPLE_POINTS, len(self.betas))]

    # ------------------------------------------------------------ methods

    def doe_grid(self, method: str) -> dict[str, list]:
        """The factorial design one DOE table of ``method`` holds, column -> levels:
        one table per (scheme, N, damping convention) for ``eigen`` and
        ``fiber3d``; per (model, convention) for ``fiber3d_sweep`` (first E only,
        as dt / dt_Guo does not depend on E); per (geometry, convention) for
        ``liggghts``. Rules that read a DOE check it against this grid."""
        youngs, betas = list(self.youngs_moduli), list(self.betas)
        if method in ("eigen", "fiber3d"):
            return {"youngs_modulus": youngs, "beta": betas}
        if method == "fiber3d_sweep":
            return {"youngs_modulus": youngs[:1], "beta": betas, "n_particles": list(self.fiber3d.sweep)}
        if self.is_liggghts(method):
            return {"youngs_modulus": youngs, "beta": betas, "velocity": list(self.liggghts.velocities)}
        raise ValueError(f"unknown method {method!r}")

    def _groups(self, method: str) -> dict[tuple[str, str], list[str]]:
        groups: dict[tuple[str, str], list[str]] = {}
        if method == "eigen":
            for dm, scheme, n in self.eigen_cases():
                groups.setdefault(("axial", dm), []).append(paths.eigen_doe(dm, scheme, n))
        elif method == "fiber3d":
            for case in self.fiber3d_cases():
                groups.setdefault((case[0], case[1]), []).append(paths.fiber3d_doe(*case))
        elif method == "fiber3d_sweep":
            for model in self.sweep_models:
                for dm in self.damping_masses:
                    groups[(model, dm)] = [paths.fiber3d_sweep(model, dm)]
        elif self.is_liggghts(method) and LIGGGHTS_METHOD_BONDS[method] in self.liggghts_bonds:
            for geometry in self.liggghts.geometries:
                for dm in self.damping_masses:
                    groups[(geometry, dm)] = [paths.liggghts("doe", LIGGGHTS_METHOD_BONDS[method])]
        return groups

    def method(self, name: str) -> Method:
        """One method of the registry (its groups empty where the study does not run it)."""
        if name not in METHODS:
            raise ValueError(f"unknown method {name!r}; known: {', '.join(METHODS)}")
        fitted_as = "fiber3d" if name == "fiber3d_sweep" else name
        return Method(name, fitted_as, self.doe_grid(name), self._groups(name))

    @property
    def methods(self) -> dict[str, Method]:
        """The methods the study fits alpha for, in table order."""
        present = {"eigen": self.eigen.enabled, "fiber3d": self.fiber3d.enabled, "fiber3d_sweep": self.has_sweep}
        present |= {name: bond in self.liggghts_bonds for name, bond in LIGGGHTS_METHOD_BONDS.items()}
        return {name: self.method(name) for name in METHODS if present[name]}

    def fit_inputs(self, method: str, system: str) -> dict[str, list[str]]:
        """The DOE tables the fits of one method and system read, per damping
        convention (one fit job fits every convention: the job's start-up,
        statsmodels' imports, costs more than a fit); a system the study does
        not fit is refused."""
        groups = self.method(method).groups
        if not any(fitted == system for fitted, _ in groups):
            raise ValueError(f"the study has no {method} fit for system {system}")
        return {dm: groups[(system, dm)] for dm in self.damping_masses}

    def fit_input_files(self, method: str, system: str) -> list[str]:
        """Every DOE table of :meth:`fit_inputs`, once each (the fit job's inputs)."""
        return sorted({f for files in self.fit_inputs(method, system).values() for f in files})

    def alpha_table_files(self) -> list[str]:
        """The alpha tables of the study."""
        return [m.table for m in self.methods.values()]

    def residual_keys(self) -> list[tuple[str, str, str, int]]:
        """(method, system, scheme, n) of the residual figure: every eigen scheme
        at the largest N, and every LIGGGHTS geometry (of the primary bond)."""
        keys = [("eigen", "axial", s, n) for s, n in self.largest_eigen_cases()]
        if self.liggghts.enabled:
            method = liggghts_method(self.liggghts.primary_bond)
            keys += [(method, g, "vv", self.liggghts.spheres) for g in self.liggghts.geometries]
        return keys

    def residual_files(self, damping_mass: str) -> list[str]:
        """The residual tables of :meth:`residual_keys` in one convention."""
        return [paths.residuals(method, system, damping_mass) for method, system, _, _ in self.residual_keys()]

    # ------------------------------------------------------------ params

    def _liggghts_run(self, bisection: BisectionSettings | None = None) -> dict:
        """What a LIGGGHTS rule's runs depend on, but the fibers: a rule with a
        ``bond`` wildcard takes those from :meth:`liggghts_setup` (so that
        adding a bond reruns no job of another)."""
        lig = self.liggghts
        return {
            "material": dict(self.material_params),
            "bisection": (bisection or lig.bisection).as_params(),
            "timeout": lig.timeout,
        }

    def liggghts_setup(self, bond: str) -> dict:
        """The fibers of one bond law as plain values (the ``setup`` param of a
        rule with a ``bond`` wildcard)."""
        return self.liggghts.setup_of(bond).as_params()

    def params(self, rule: str) -> dict:
        """The params of one rule, plain values only (what depends on a job's
        wildcards is a method of its own: :meth:`shard_points`, :meth:`doe_grid`)."""
        return getattr(self, f"_params_{rule}")()

    def _params_eigen_doe(self) -> dict:
        return {
            "material": dict(self.material_params),
            "youngs_moduli": list(self.youngs_moduli),
            "betas": list(self.betas),
            "hertz_velocity": self.hertz_velocity,
            "solver": self.eigen.solver,
        }

    def _params_eigen_solver_sample(self) -> dict:
        return {
            "material": dict(self.material_params),
            "youngs_modulus": self.youngs_moduli[0],
            "betas": self.solver_sample_betas(),
            "n": min(max(self.eigen.particles), SOLVER_SAMPLE_MAX_N),
            "damping_mass": self.primary_damping_mass,
        }

    def _params_fiber3d_doe(self) -> dict:
        return {
            "material": dict(self.material_params),
            "youngs_moduli": list(self.youngs_moduli),
            "betas": list(self.betas),
            "solver": self.fiber3d.solver,
            "glued": asdict(self.liggghts.setup.model),
        }

    def _params_fiber3d_sweep(self) -> dict:
        return {
            "material": dict(self.material_params),
            "youngs_moduli": list(self.youngs_moduli[:1]),  # dt / dt_Guo does not depend on E
            "betas": list(self.betas),
            "particles": list(self.fiber3d.sweep),
            "glued": asdict(self.liggghts.setup.model),
        }

    def _params_blind_alpha(self) -> dict:
        return self._params_liggghts_doe()

    def _params_fork_verdict(self) -> dict:
        return {"material": dict(self.material_params)}

    def _params_free_fiber(self) -> dict:
        return {
            "material": dict(self.material_params),
            "spheres": self.liggghts.spheres,
            "youngs_modulus": self.reference_youngs_modulus,
            "betas": [b for b in self.betas if b > 0],
            "damping_masses": list(self.damping_masses),
            "models": list(self.fiber3d.models),
            "shear_angle": FREE_FIBER_SHEAR_ANGLE,
        }

    def _params_liggghts_shard(self) -> dict:
        return self._liggghts_run()

    def _params_liggghts_doe(self) -> dict:
        return {
            "grid": self.doe_grid("liggghts"),
            "geometries": list(self.liggghts.geometries),
            "damping_masses": list(self.damping_masses),
        }

    def _params_liggghts_validation(self) -> dict:
        val = self.liggghts.validation
        return {
            **self._liggghts_run(replace(self.liggghts.bisection, steps=val.steps)),
            "youngs_modulus": val.youngs_modulus,
            "betas": list(val.betas),
            "perturbations": list(val.perturbations),
            "perturbation": val.perturbation,
            "damping_masses": list(self.damping_masses),
        }

    def _params_liggghts_snapshot(self) -> dict:
        return {
            "material": dict(self.material_params),
            "setup": self.liggghts_setup(self.liggghts.primary_bond),
            "chunk": self.liggghts.bisection.chunk,
            "timeout": self.liggghts.timeout,
            "youngs_modulus": self.youngs_moduli[0],
            "velocity": max(self.liggghts.velocities),
            "damping_mass": self.primary_damping_mass,
            "geometry": self.snapshot_geometry,
        }

    def _params_liggghts_detector(self) -> dict:
        det, bis = self.liggghts.detector, self.liggghts.bisection
        return {
            **self._liggghts_run(),
            "setup": self.liggghts_setup(self.liggghts.primary_bond),
            "youngs_modulus": self.liggghts.validation.youngs_modulus,
            "betas": list(det.betas),
            "steps": list(det.steps),
            "ke_tolerances": list(det.ke_tolerances),
            "default_steps": bis.steps,
            "default_ke_tolerance": bis.ke_tolerance,
            "bisection_tolerance": det.tolerance,
            "fast_velocity": max(self.liggghts.velocities),
            "damping_mass": self.primary_damping_mass,
        }

    def _params_liggghts_blind(self) -> dict:
        return {
            # the study's own procedure: its blind first guess and its criterion
            **self._liggghts_run(replace(self.liggghts.bisection, start="blind", energy=BLIND_ENERGY)),
            "points": self.blind_points(),
            "damping_masses": list(self.damping_masses),
        }

    def _params_time_step_rules(self) -> dict:
        return {
            "material": dict(self.material_params),
            "grid": self.doe_grid("fiber3d"),
            "names": list(self.time_step_rules.names),
            "velocity": self.hertz_velocity,
            "glued": asdict(self.liggghts.setup.model),
        }

    def _params_time_step_rules_paper(self) -> dict:
        return {"damping_mass": self.primary_damping_mass}

    def _params_fit(self) -> dict:
        return {"confidence": self.fit_confidence, "liggghts_particles": self.liggghts.spheres}

    def dt_resolution(self, method: str) -> float:
        """Relative resolution of ``dt_crit`` in ``method``'s DOE tables: the
        bisection's tolerance for LIGGGHTS, round-off for the solvers."""
        return self.liggghts.bisection.tolerance if self.is_liggghts(method) else SOLVER_RESOLUTION

    def _params_published_comparison(self) -> dict:
        return {
            "damping_masses": list(self.damping_masses),
            "geometries": list(self.liggghts.geometries) if self.liggghts.enabled else [],
            "liggghts_methods": self.liggghts_methods(),
        }

    # ----------------------------------------------------------- figures

    def figure_fiber3d_cases(self) -> list[tuple[str, str, int]]:
        """(model, scheme, n) of the 3D curves in dt_vs_beta: vv at the largest
        eigen N and at the LIGGGHTS fiber's N, where the study computes them."""
        wanted = {max(self.eigen.particles) if self.eigen.enabled else None}
        if self.liggghts.enabled:
            wanted.add(self.liggghts.spheres)
        return sorted({(m, s, n) for m, _, s, n in self.fiber3d_cases() if s == "vv" and n in wanted})

    def figures(self) -> dict[str, Figure]:
        """Every figure the study can draw (:meth:`figure_names`: those it draws)."""
        lig, eigen_cases = self.liggghts, [list(c) for c in self.largest_eigen_cases()]
        primary = lig.primary_bond
        with_doe = {"liggghts": paths.liggghts("doe", primary)} if lig.enabled else {}
        fiber3d_cases = [list(c) for c in self.figure_fiber3d_cases()]

        def dt_vs_beta_inputs(dm):
            fiber3d = [paths.fiber3d_doe(m, dm, s, n) for m, s, n in self.figure_fiber3d_cases()]
            return {**with_doe, "eigen": self.largest_eigen_files(dm), "fiber3d": fiber3d, "alpha": self.alpha_table_files()}

        specs = [
            (
                "dt_vs_beta",
                True,
                dt_vs_beta_inputs,
                {
                    "eigen_cases": eigen_cases,
                    "fiber3d_cases": fiber3d_cases,
                    "youngs_modulus": self.reference_youngs_modulus,
                    "hertz_velocity": self.hertz_velocity,
                    "liggghts_particles": lig.spheres,
                },
            ),
            (
                "dt_vs_youngs_modulus",
                True,
                lambda dm: {**with_doe, "eigen": self.largest_eigen_files(dm)},
                {"eigen_cases": eigen_cases, "beta": self.reference_beta, "hertz_velocity": self.hertz_velocity},
            ),
            ("alpha_vs_particles", True, lambda dm: {"alpha": self.alpha_table_files(), "published": self.published_values}, {}),
            ("residuals", True, lambda dm: {"residuals": self.residual_files(dm)}, {"fit_keys": [list(k) for k in self.residual_keys()]}),
            ("binding_modes", True, lambda dm: {"binding": paths.table("binding_families")}, {"models": self.sweep_models}),
            ("velocity_effect", False, lambda dm: {"effect": paths.liggghts("velocity_effect", primary)}, {}),
            (
                "bisection_history",
                False,
                lambda dm: {"doe": paths.liggghts("doe", primary)},
                {"damping_mass": self.primary_damping_mass, "geometry": self.snapshot_geometry},
            ),
            (
                "detector",
                False,
                lambda dm: {"detector": paths.liggghts("detector", primary)},
                {"tolerance": lig.bisection.tolerance, "steps": lig.bisection.steps, "ke_tolerance": lig.bisection.ke_tolerance},
            ),
            ("fibers", False, lambda dm: {"dump": paths.snapshot("dump.fibers"), "meta": paths.snapshot("case.yaml")}, {}),
            ("time_step_rules", True, lambda dm: {"curves": paths.time_step_rule_curves()}, {}),
        ]
        return {name: Figure(name, per_dm, inputs, params) for name, per_dm, inputs, params in specs}

    def figure_present(self, name: str) -> bool:
        """Whether the study draws this figure."""
        lig = self.liggghts
        present = {
            "dt_vs_beta": self.eigen.enabled or lig.enabled,
            "dt_vs_youngs_modulus": self.eigen.enabled or lig.enabled,
            "alpha_vs_particles": bool(self.methods),
            "residuals": bool(self.residual_keys()),
            "binding_modes": bool(self.sweep_models),
            "velocity_effect": lig.enabled and len(lig.velocities) > 1,
            "bisection_history": lig.enabled,
            "detector": lig.enabled and lig.detector.enabled,
            "fibers": lig.enabled,
            "time_step_rules": self.has_time_step_rules,
        }
        return present[name]

    def figure_names(self) -> list[str]:
        """Every figure file the study draws, without extension."""
        return [stem for f in self.figures().values() if self.figure_present(f.name) for stem in f.stems(self.damping_masses)]

    def figure_files(self) -> list[str]:
        """PNG and PDF of every figure."""
        return [paths.figure(n, ext) for n in self.figure_names() for ext in ("png", "pdf")]

    # --------------------------------------------------------- notebooks

    def notebook_counts(self) -> list[int]:
        """Particle counts with a comparison notebook."""
        if self.eigen.enabled:
            return list(self.eigen.particles)
        return [self.liggghts.spheres] if self.liggghts.enabled else []

    def notebook_files(self) -> list[str]:
        """Every executed notebook and its HTML rendering."""
        return [paths.notebook(dm, n, ext) for dm in self.damping_masses for n in self.notebook_counts() for ext in ("ipynb", "html")]

    def notebook_eigen_does(self, damping_mass: str, n: int) -> dict[str, str]:
        """The eigen DOE of each scheme a notebook compares, by scheme."""
        schemes = self.eigen.schemes if self.eigen.enabled else ()
        return {s: paths.eigen_doe(damping_mass, s, n) for s in schemes}

    def notebook_fiber3d_does(self, damping_mass: str, n: int) -> dict[str, str]:
        """The 3D DOE (vv) of each bond model at the notebook's N, where computed."""
        return {m: paths.fiber3d_doe(m, dm, s, k) for m, dm, s, k in self.fiber3d_cases() if dm == damping_mass and s == "vv" and k == n}

    def notebook_parameters(self, damping_mass: str, n: int) -> dict:
        """The papermill parameters of one notebook; ``siblings`` are the
        other notebooks the study makes, the only ones a notebook links to."""
        own = paths.notebook(damping_mass, n, "html").rsplit("/", 1)[1]
        htmls = [f.rsplit("/", 1)[1] for f in self.notebook_files() if f.endswith(".html")]
        return {
            "n_particles": int(n),
            "damping_mass": damping_mass,
            "alpha_tables": self.alpha_table_files(),
            "eigen_does": self.notebook_eigen_does(damping_mass, n),
            "fiber3d_does": self.notebook_fiber3d_does(damping_mass, n),
            "liggghts_doe": paths.liggghts("doe", self.liggghts.primary_bond) if self.liggghts.enabled else "",
            "liggghts_particles": self.liggghts.spheres,
            "reconciliation": paths.table("published_comparison"),
            "siblings": [name for name in htmls if name != own],
        }

    # ------------------------------------------------------------- paper

    def paper_figures(self) -> dict[str, str]:
        """Figure PDFs the paper includes, by the name it includes them under;
        the paper leaves out the figures a study does not have."""
        figures = {}
        for figure in self.figures().values():
            if self.figure_present(figure.name):
                suffix = f"_{self.primary_damping_mass}" if figure.per_damping_mass else ""
                figures[f"fig_{figure.name}"] = paths.figure(f"{figure.name}{suffix}", "pdf")
        return figures

    def paper_fiber3d_cases(self) -> list[tuple[str, str, int]]:
        """(model, scheme, n) of the 3D DOE tables the paper quotes: vv (and
        Euler, which the paper sets against it) at the largest N."""
        if not self.fiber3d.enabled or "vv" not in self.fiber3d.schemes:
            return []
        schemes = [s for s in ("vv", "euler") if s in self.fiber3d.schemes]
        return [(m, s, max(self.fiber3d.particles)) for m in self.fiber3d.models for s in schemes]

    def paper_fiber3d_files(self) -> list[str]:
        """The 3D DOE tables of :meth:`paper_fiber3d_cases` (the primary convention)."""
        return [paths.fiber3d_doe(m, self.primary_damping_mass, s, n) for m, s, n in self.paper_fiber3d_cases()]

    def paper_optional_inputs(self) -> dict[str, str]:
        """The paper's inputs that only some studies make."""
        lig = self.liggghts
        primary = lig.primary_bond
        entries = {
            "liggghts": (paths.liggghts("doe", primary), lig.enabled),
            "velocity_effect": (paths.liggghts("velocity_effect", primary), lig.enabled),
            "validation": (paths.liggghts("chain_validation", primary), lig.enabled and lig.validation.enabled),
            "detector": (paths.liggghts("detector", primary), lig.enabled and lig.detector.enabled),
            "fork": (paths.table("fork_verdict"), self.has_fork_verdict),
            "free_fiber": (paths.table("free_fiber"), self.has_fork_model),
            "fork_examples": (paths.table("fork_examples"), self.has_fork_model),
            "blind_alpha": (paths.table("blind_alpha"), self.has_blind_sample),
        }
        return {key: path for key, (path, present) in entries.items() if present}

    def paper_bond_inputs(self) -> dict[str, list[str]]:
        """The per-bond tables the paper sets side by side: each bond's DOE
        and chain validation, in the order of :attr:`liggghts_bonds`."""
        validated = self.liggghts.validation.enabled
        return {
            "bond_does": [paths.liggghts("doe", b) for b in self.liggghts_bonds],
            "bond_validations": [paths.liggghts("chain_validation", b) for b in self.liggghts_bonds] if validated else [],
        }

    # ----------------------------------------------------------- targets

    def method_cost_inputs(self) -> dict:
        """What the method costs table reads: the DOEs, their benchmarks, the samples."""
        lig = self.liggghts
        optional = {
            "sample": (paths.solver_sample(), self.eigen.enabled),
        }
        # every bond's DOE and blind sample, the first bond first (its rows are the ones the text quotes)
        for bond in self.liggghts_bonds if lig.enabled else ():
            optional[f"liggghts_{bond}"] = (paths.liggghts("doe", bond), True)
            optional[f"blind_{bond}"] = (paths.liggghts("blind_sample", bond), bool(lig.blind_sample))
        return {
            **{key: path for key, (path, present) in optional.items() if present},
            "eigen": self.eigen_files(),
            "eigen_benchmarks": [paths.eigen_benchmark(*c) for c in self.eigen_cases()],
            "fiber3d": self.fiber3d_files(),
            "fiber3d_benchmarks": [paths.fiber3d_benchmark(*c) for c in self.fiber3d_cases()],
        }

    def targets(self) -> list[str]:
        """Every result of the study (``rule all``)."""
        lig = self.liggghts
        outputs = [paths.provenance()]
        if self.eigen.enabled or self.fiber3d.enabled:
            outputs += [paths.derivation(s, ext) for s in self.derived_schemes for ext in ("json", "tex")]
        outputs += self.eigen_files() + self.fiber3d_files() + self.sweep_files()
        if self.has_sweep:
            outputs.append(paths.table("binding_families"))
        outputs += [paths.alpha_table(m, ext) for m in self.methods for ext in ("csv", "tex", "md")]
        for bond in self.liggghts_bonds:
            outputs += [paths.liggghts("doe", bond), paths.liggghts("velocity_effect", bond)]
            if lig.validation.enabled:
                outputs.append(paths.liggghts("chain_validation", bond))
            if self.has_blind_sample:
                outputs.append(paths.liggghts("blind_sample", bond))
        if self.has_blind_sample:
            outputs += [paths.table("blind_alpha", ext) for ext in ("csv", "tex", "md")]
        if lig.enabled and lig.detector.enabled:
            outputs.append(paths.liggghts("detector", lig.primary_bond))
        outputs += [paths.table(t, ext) for t in ("published_comparison", "method_costs") for ext in ("csv", "tex", "md")]
        if self.eigen.enabled:
            outputs.append(paths.solver_sample())
        outputs.append(paths.table("fitted_alpha"))
        if self.has_fork_verdict:
            outputs.append(paths.table("fork_verdict"))
        if self.has_fork_model:
            outputs += [paths.table("free_fiber"), paths.table("fork_examples")]
        outputs += self.time_step_rule_files() + self.time_step_rule_summary()
        outputs += self.figure_files() + self.notebook_files() + [paths.paper()]
        return list(dict.fromkeys(outputs))


def _range(spec: dict) -> Range:
    return Range(spec["start"], spec["stop"], spec["levels"], spec["spacing"], tuple(levels(spec).tolist()))
