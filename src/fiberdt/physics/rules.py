"""The time-step rules DEM users rely on, each as its source computes it,
applied to a straight fiber of any bond model (docs/method.md, section 11).

Every rule is a function of one :class:`RuleCase` (the fiber, its bond
model, the contact modulus, the impact speed of the Hertz rules and the
fitted alpha) that returns a :class:`RuleStep`: the step (s), or None with
the reason the rule gives no step. :data:`RULES` is the registry (name ->
:class:`Rule`: function, formula, source, whether it knows damping) that the
study config selects from and the ``fiberdt timestep`` command prints.

The particle rules (Rayleigh, Hertz, P-wave) see the particle material
only: the contact modulus (by default the bond's) and the sphere. The
stiffness rules (YADE's global stiffness stepper, MercuryDPM, Gershgorin,
the damped single mode) read the bond model's springs and dashpots
(:class:`fiberdt.physics.bonds.BondTerms`), so they follow any model of
:data:`fiberdt.physics.bonds.BOND_MODELS`. Sources are cited file@commit:line
in docs/method.md, section 11, which also says what could not be verified.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from .banded import Banded, GeneralBanded
from .bonds import BondTerms
from .fiber import Fiber
from .fiber3d import BLOCKS, DOFS, assemble, bending_symbol, mass_scaled
from .limits import LIMITS
from .material import Material
from .reference_steps import fork_examples_step, fork_getmindt_step, hertz_step, model_ratio, rayleigh_step
from .stability import bisect_boundary

# --------------------------------------------------------------- constants

#: LIGGGHTS' tutorial inputs and doc example: ``check/timestep/gran 1000 0.1 0.1``.
LIGGGHTS_FRACTION = 0.1
#: EDEM's recommendation: 20 % of the Rayleigh time at coordination >= 4, 40 % below.
EDEM_FRACTION_HIGH = 0.2
EDEM_FRACTION_LOW = 0.4
#: YADE's documentation (formulation.rst): "about 0.3 of the p-wave step".
YADE_PWAVE_FACTOR = 0.3
#: YADE GlobalStiffnessTimeStepper: ``timestepSafetyCoefficient`` default and
#: its ``1.41044`` (the code's value of sqrt(2), 0.27 % below it).
YADE_SAFETY = 0.8
YADE_SQRT2 = 1.41044
#: MercuryDPM ``computeTimeStep``: ``0.02 * pi / sqrt(...)``, the collision time over 50.
MERCURY_FRACTION = 0.02
#: Hertz's elastic impact: T = 2.87 (m*^2 / (R* E*^2 V))^(1/5).
HERTZ_CONSTANT = 2.87
#: A fiber of this many spheres holds every row an infinite fiber's rows are
#: made of (an interior sphere with both its bonds).
INTERIOR_SPHERES = 3
#: Above this many spheres the highest mode is the infinite fiber's, which a
#: finite fiber's approaches from below (3e-7 apart at N = 2000): ``fiberdt
#: sweep`` evaluates the rules at every point.
FINITE_MODE_LIMIT = 2000
#: Wavenumbers of the infinite fiber's bending plane searched for its highest mode.
HIGHEST_MODE_GRID = 2049
#: The highest mode: its eigenvalue to this relative precision; its shape by
#: inverse iteration this far above it (relative), this many times. The
#: highest modes of a long fiber come in near-degenerate mirror pairs (1e-8
#: apart at N = 500) whose damping agrees to 1e-4: the vector may mix them.
EIGEN_RTOL = 1e-14
INVERSE_SHIFT = 1e-12
INVERSE_ITERATIONS = 4
#: Relative size below which MercuryDPM's radicand is round-off of a critically damped contact.
ROUND_OFF = 1e-12


# ------------------------------------------------------------------- cases


@dataclass(frozen=True)
class RuleCase:
    """What a rule may read: the fiber, the name of its bond model, the
    particles' contact Young's modulus (Pa; None: the bond's), the speed of
    the Hertz rules (m/s), the composite bond's composition and the fitted
    alpha of the ``fitted`` rule (None: not available)."""

    fiber: Fiber
    bond: str = "guo"
    contact_modulus: float | None = None
    velocity: float = 1.0
    glued: object = None
    alpha: float | None = None
    contact_poisson: float | None = None

    def __post_init__(self) -> None:
        LIMITS["velocity"].check("velocity", self.velocity)
        if self.contact_modulus is not None:
            LIMITS["youngs_modulus"].check("contact_modulus", self.contact_modulus)
        if self.contact_poisson is not None:
            LIMITS["poisson"].check("contact_poisson", self.contact_poisson)

    @property
    def contact_youngs_modulus(self) -> float:
        """The particles' Young's modulus, Pa: the contact's, else the bond's."""
        return self.fiber.youngs_modulus if self.contact_modulus is None else self.contact_modulus

    @property
    def contact_material(self) -> Material:
        """The spheres with the contact's Poisson ratio (else the material's): what the particle rules read."""
        material = self.fiber.material
        return material if self.contact_poisson is None else dataclasses.replace(material, poisson=self.contact_poisson)

    @cached_property
    def terms(self) -> BondTerms:
        """The bond model's springs and dashpots."""
        return BondTerms.of(self.fiber, self.bond, self.glued)

    @property
    def spheres(self) -> int:
        """Spheres of the fiber the stiffness rules assemble (an infinite fiber: its interior rows)."""
        return self.fiber.spheres if self.fiber.spheres is not None else INTERIOR_SPHERES

    @property
    def long(self) -> bool:
        """Whether the highest mode is the infinite fiber's (no spheres, or more than :data:`FINITE_MODE_LIMIT`)."""
        return self.fiber.spheres is None or self.fiber.spheres > FINITE_MODE_LIMIT


@dataclass(frozen=True)
class RuleStep:
    """A rule's step (s), or None and why there is none."""

    dt: float | None
    note: str = ""


@dataclass(frozen=True)
class Rule:
    """One rule: how it is computed, what it says, where it is from,
    whether bond damping enters it, and whether its step scales with the
    modulus as ``dt_Guo`` does (``E^-1/2`` at fixed beta, the contact modulus
    following the bond's: every spring is proportional to ``E``, every
    dashpot to ``sqrt(E)``), so that a DOE may solve one modulus per beta."""

    name: str
    label: str
    formula: str
    source: str
    knows_damping: bool
    function: Callable[[RuleCase], RuleStep]
    scales_with_guo: bool = True

    def __call__(self, case: RuleCase) -> RuleStep:
        """The rule's step for ``case``."""
        return self.function(case)


# ------------------------------------------------------- particle rules


def rayleigh_time(case: RuleCase) -> float:
    """LIGGGHTS ``fix check/timestep/gran``'s Rayleigh time of the fiber's
    spheres, ``pi r sqrt(rho / G) / (0.1631 nu + 0.8766)``, from the
    particles' (contact) modulus: every sphere is alike, so the minimum over
    particles is any one's."""
    return rayleigh_step(case.contact_material, case.contact_youngs_modulus)


def hertz_slides(case: RuleCase) -> RuleStep:
    """Hertz's impact duration with the reduced mass ``m/2``, ``R* = r/2`` and
    ``E*`` of two equal spheres, at the impact speed ``V = velocity``."""
    return RuleStep(hertz_step(case.contact_material, case.contact_youngs_modulus, case.velocity))


def hertz_liggghts(case: RuleCase) -> RuleStep:
    """Hertz's time as ``fix check/timestep/gran`` evaluates it: the FULL
    particle mass, ``r/2``, ``E* = 1 / (2 (1 - nu^2) / E)`` and
    ``v_rel = 2 v_max``, with ``v_max = velocity`` the largest particle speed
    (no moving mesh)."""
    material = case.contact_material
    modulus = 1.0 / (2.0 * (1.0 - material.poisson**2) / case.contact_youngs_modulus)
    relative_speed = 2.0 * case.velocity
    value = material.mass**2 / ((material.radius / 2.0) * modulus**2 * relative_speed)
    return RuleStep(HERTZ_CONSTANT * value**0.2)


def pwave(case: RuleCase) -> RuleStep:
    """YADE ``PWaveTimeStep``: ``r / sqrt(E / rho)`` of the particle material, no factor."""
    material = case.contact_material
    return RuleStep(material.radius / math.sqrt(case.contact_youngs_modulus / material.density))


def _fraction(function: Callable[[RuleCase], RuleStep], fraction: float) -> Callable[[RuleCase], RuleStep]:
    def scaled(case: RuleCase) -> RuleStep:
        step = function(case)
        return RuleStep(None if step.dt is None else fraction * step.dt, step.note)

    return scaled


def _rayleigh(case: RuleCase) -> RuleStep:
    return RuleStep(rayleigh_time(case))


# ------------------------------------------------------ stiffness rules


def _bonds_per_sphere(case: RuleCase) -> int:
    """Bonds of the sphere with the most: two in a fiber of three or more."""
    return 1 if case.spheres == 2 else 2


def yade_stiffness_sums(case: RuleCase, normal=(1.0, 0.0, 0.0)) -> tuple[np.ndarray, np.ndarray]:
    """YADE GlobalStiffnessTimeStepper's diagonal stiffness sums of the
    sphere with the most bonds (``computeStiffnesses``): per bond of normal
    ``n``, ``(kn - ks) n^2 + ks`` (translation) and ``ks R^2 (1 - n^2) +
    (ktw - kr) n^2 + kr`` (rotation), with YADE's ``kn, ks, kr, ktw`` the
    bond model's axial, shear, bending and twist stiffnesses and ``R`` the
    sphere's radius (``refR``). Every bond is assumed to carry a force
    (YADE skips an interaction whose normal force is exactly zero)."""
    n2 = np.asarray(normal, dtype=float) ** 2
    kn, ks, kr, ktw = (getattr(case.terms, name)[0] for name in ("axial", "shear", "bending", "twist"))
    radius = case.fiber.material.radius
    translational = (kn - ks) * n2 + ks
    rotational = ks * (n2.sum() - n2) * radius**2 + (ktw - kr) * n2 + kr
    bonds = _bonds_per_sphere(case)
    return bonds * translational, bonds * rotational


def _yade_elastic(case: RuleCase) -> float:
    """``1.41044 * 0.8 * sqrt(min(m / max K_t, J / K_R per axis))`` (``findTimeStepFromBody``)."""
    translational, rotational = yade_stiffness_sums(case)
    squared = min(case.terms.mass / translational.max(), *(case.terms.inertia / k for k in rotational if k != 0))
    return YADE_SQRT2 * YADE_SAFETY * math.sqrt(squared)


def yade_gsts(case: RuleCase) -> RuleStep:
    """YADE GlobalStiffnessTimeStepper with its defaults (safety 0.8, ``viscEl`` off)."""
    return RuleStep(_yade_elastic(case))


def yade_gsts_viscous(case: RuleCase) -> RuleStep:
    """The same with ``viscEl``: also ``2 * 0.8 * min(m / max c_t, J / c_R)``,
    the dashpots summed like the springs (``cn``, ``cs`` the axial and shear
    dashpots; rotation ``cs R^2`` only, YADE sums no moment dashpot), and the
    smaller step of the two."""
    c_n, c_s = case.terms.axial[1], case.terms.shear[1]
    n2 = np.array([1.0, 0.0, 0.0])
    bonds = _bonds_per_sphere(case)
    viscosity = bonds * ((c_n - c_s) * n2 + c_s)
    rotational = bonds * c_s * (n2.sum() - n2) * case.fiber.material.radius**2
    limits = [case.terms.mass / viscosity.max()] if viscosity.max() > 0 else []
    limits += [case.terms.inertia / c for c in rotational if c > 0]
    viscous = 2.0 * YADE_SAFETY * min(limits) if limits else math.inf
    return RuleStep(min(_yade_elastic(case), viscous))


def mercury_collision_time(case: RuleCase) -> float | None:
    """MercuryDPM ``LinearViscoelasticNormalSpecies::getCollisionTime(m)``
    of the bond's axial spring and dashpot: ``pi / sqrt(k / (m/2) - (c/m)^2)``
    (two copies of a particle of mass ``m``); None where it is overdamped."""
    k, c = case.terms.axial
    m = case.terms.mass
    radicand = k / (0.5 * m) - (c / m) ** 2
    # at critical damping the two terms cancel to round-off, not to zero
    return math.pi / math.sqrt(radicand) if radicand > ROUND_OFF * k / (0.5 * m) else None


def mercury(case: RuleCase) -> RuleStep:
    """MercuryDPM's ``computeTimeStep``: the collision time over 50."""
    collision = mercury_collision_time(case)
    if collision is None:
        return RuleStep(None, "critically damped or overdamped: MercuryDPM has no collision time and stops with an error")
    return RuleStep(MERCURY_FRACTION * collision)


def gershgorin(case: RuleCase) -> RuleStep:
    """``2 / sqrt(max row sum of |K~|)``: Gershgorin's bound on the largest
    eigenvalue of the mass-scaled stiffness ``M^-1/2 K M^-1/2`` of the whole
    fiber, rotations included, dashpots ignored."""
    # every row of a longer fiber is one of these (its bonds are alike)
    stiffness, damping, mass = assemble(case.terms, min(case.spheres, INTERIOR_SPHERES), DOFS)
    scaled, _ = mass_scaled(stiffness, damping, mass)
    return RuleStep(2.0 / math.sqrt(scaled.gershgorin()))


def _quadratic_form(matrix, vector: np.ndarray) -> float:
    """``Re(v^H A v)`` for a symmetric banded or a dense ``A`` (of a
    nonsymmetric one, the symmetric part's)."""
    if isinstance(matrix, GeneralBanded):  # the fork's unsymmetric damping: v^T C v = v^T sym(C) v
        matrix = matrix.symmetric_part()
    if isinstance(matrix, Banded):
        return float(vector @ matrix.matvec(vector))
    return float(np.real(np.conj(vector) @ np.asarray(matrix) @ vector))


def _top_eigenpair(matrix: Banded) -> tuple[float, np.ndarray]:
    """Largest eigenvalue and unit eigenvector of a symmetric positive
    semidefinite banded matrix, in O(N): the eigenvalue bisected on whether
    ``sigma I - K~`` has a banded Cholesky factor (as the exact Verlet step
    is, :func:`fiberdt.physics.fiber3d.vv_critical_step`), between the
    largest diagonal entry and Gershgorin's bound; the vector by inverse
    iteration just above it (the Cholesky factor again)."""
    w = matrix.bandwidth

    def shifted(sigma):
        band = -matrix.band
        band[w] += sigma
        return Banded(band)

    def below_top(sigma):  # sigma below the largest eigenvalue: sigma I - K~ is not positive definite
        return not shifted(float(sigma)).positive_definite()

    low = float(matrix.band[w].max()) * (1.0 - EIGEN_RTOL)
    _, high = bisect_boundary(below_top, low, matrix.gershgorin() * (1.0 + EIGEN_RTOL), EIGEN_RTOL)
    value = float(high)
    band = shifted(value * (1.0 + INVERSE_SHIFT))
    vector = np.ones(matrix.size) / math.sqrt(matrix.size)
    for _ in range(INVERSE_ITERATIONS):
        vector = band.solve(vector)
        vector /= np.linalg.norm(vector)
    return value, vector


def _highest_finite_mode(case: RuleCase) -> tuple[float, float]:
    """``(omega^2, v^T C~ v)`` of the highest undamped mode of the finite
    fiber: the largest eigenpair of ``K~`` over every block."""
    best = (-math.inf, 0.0)
    for block in ("axial", "twist", "bending"):
        stiffness, damping, mass = assemble(case.terms, case.spheres, BLOCKS[block])
        k, c = mass_scaled(stiffness, damping, mass)
        value, vector = _top_eigenpair(k)
        if value > best[0]:
            best = (value, _quadratic_form(c, vector))
    return best


def _highest_infinite_mode(case: RuleCase) -> tuple[float, float]:
    """The same for the infinite fiber: the axial and twist chains' highest
    mode (``q = pi``: ``4 k / m``, ``4 c / m``) and the bending plane's, its
    plane-wave symbol searched over ``q`` in ``[0, pi]``."""
    terms = case.terms
    candidates = [
        (4.0 * terms.axial[0] / terms.mass, 4.0 * terms.axial[1] / terms.mass),
        (4.0 * terms.twist[0] / terms.inertia, 4.0 * terms.twist[1] / terms.inertia),
    ]
    stiffness, damping = bending_symbol(terms, np.linspace(0.0, math.pi, HIGHEST_MODE_GRID))
    values, vectors = np.linalg.eigh(stiffness)
    k = int(np.argmax(values[:, -1]))
    candidates.append((float(values[k, -1]), _quadratic_form(damping[k], vectors[k, :, -1])))
    return max(candidates, key=lambda pair: pair[0])


def highest_mode(case: RuleCase) -> tuple[float, float]:
    """Circular frequency (rad/s) and damping ratio of the fiber's highest
    undamped mode, ``xi = v^T C~ v / (2 omega)`` for its unit eigenvector ``v``
    (above :data:`FINITE_MODE_LIMIT` spheres the infinite fiber's, which a
    finite fiber's approaches from below)."""
    omega2, damping = _highest_infinite_mode(case) if case.long else _highest_finite_mode(case)
    omega = math.sqrt(omega2)
    return omega, damping / (2.0 * omega)


def damped_mode(case: RuleCase) -> RuleStep:
    """The central-difference bound of one damped oscillator,
    ``(2 / omega) (sqrt(1 + xi^2) - xi)``, at the fiber's highest mode."""
    omega, xi = highest_mode(case)
    return RuleStep(2.0 / omega * (math.sqrt(1.0 + xi * xi) - xi))


# ------------------------------------------------------------ bond rules


def guo(case: RuleCase) -> RuleStep:
    """Guo's undamped bonded step ``sqrt(m / (K_n A_b))`` (the slides' ``dt_Guo``)."""
    return RuleStep(case.fiber.guo_step)


def fitted(case: RuleCase) -> RuleStep:
    """The pipeline's fitted formula ``dt_Guo / (1 + alpha beta)``."""
    if case.alpha is None:
        return RuleStep(None, "no fitted alpha for this bond model, scheme, damping mass and N")
    return RuleStep(case.fiber.guo_step * float(model_ratio(case.alpha, case.fiber.beta)))


def fork_getmindt(case: RuleCase) -> RuleStep:
    """The fork's ``BondGran::getMinDt`` (:func:`~.reference_steps.fork_getmindt_step`)."""
    fiber = case.fiber
    return RuleStep(fork_getmindt_step(fiber.material, fiber.youngs_modulus, fiber.beta))


def fork_examples(case: RuleCase) -> RuleStep:
    """The step the fork's example decks set (:func:`~.reference_steps.fork_examples_step`)."""
    fiber = case.fiber
    return RuleStep(fork_examples_step(fiber.material, fiber.youngs_modulus, fiber.beta))


# ---------------------------------------------------------------- registry

LIGGGHTS_GRAN = "CFDEMproject/LIGGGHTS-PUBLIC src/fix_check_timestep_gran.cpp@3d5c00f2"
EDEM = "Altair EDEM help, 'Estimate Simulation Time' (help.altair.com/edem/topics/appendix/estimate_simulation_time_c.htm)"
YADE = "yade (copy c61292558/yade4deepin@f1486c0f)"
GSTS = f"{YADE} pkg/dem/GlobalStiffnessTimeStepper.cpp"
MERCURY = "MercuryDPM (copy kuwt/MercuryDPM_fork@fb0ebf1d) Kernel/Species/NormalForceSpecies/LinearViscoelasticNormalSpecies"
FORK = "schrummy14/LIGGGHTS_Flexible_Fibers"

_RULES = (
    Rule("rayleigh", "Rayleigh time", "pi r sqrt(rho/G) / (0.1631 nu + 0.8766)", f"{LIGGGHTS_GRAN}:261-262", False, _rayleigh),
    Rule(
        "rayleigh_10",
        "10 % Rayleigh (LIGGGHTS examples)",
        "0.1 T_R",
        f"{LIGGGHTS_GRAN}:194 with fraction 0.1 (doc/fix_check_timestep_gran.txt:30, Tutorials_public)",
        False,
        _fraction(_rayleigh, LIGGGHTS_FRACTION),
    ),
    Rule(
        "rayleigh_20",
        "20 % Rayleigh (EDEM, 4+ contacts)",
        "0.2 T_R",
        EDEM,
        False,
        _fraction(_rayleigh, EDEM_FRACTION_HIGH),
    ),
    Rule(
        "rayleigh_40",
        "40 % Rayleigh (EDEM, under 4 contacts)",
        "0.4 T_R",
        EDEM,
        False,
        _fraction(_rayleigh, EDEM_FRACTION_LOW),
    ),
    Rule(
        "hertz_slides",
        "Hertz, reduced mass (slides)",
        "2.87 (m*^2 / (R* E*^2 V))^(1/5), m* = m/2, R* = r/2",
        f"Hertz impact time; {EDEM}",
        False,
        hertz_slides,
        scales_with_guo=False,
    ),
    Rule(
        "hertz_liggghts",
        "Hertz as LIGGGHTS evaluates it",
        "2.87 (m^2 / ((r/2) E*^2 2 v_max))^(1/5), full m",
        f"{LIGGGHTS_GRAN}:318,340-348; src/global_properties.cpp@3d5c00f2:432",
        False,
        hertz_liggghts,
        scales_with_guo=False,
    ),
    Rule("pwave", "YADE PWaveTimeStep", "r sqrt(rho/E)", f"{YADE} preprocessing/dem/Shop_01.cpp:472-511", False, pwave),
    Rule(
        "pwave_03",
        "0.3 PWaveTimeStep (YADE docs)",
        "0.3 r sqrt(rho/E)",
        f"{YADE} doc/sphinx/formulation.rst:851",
        False,
        _fraction(pwave, YADE_PWAVE_FACTOR),
    ),
    Rule(
        "yade_gsts",
        "YADE GlobalStiffnessTimeStepper",
        "1.41044 * 0.8 sqrt(min(m / max K_t, J / K_R))",
        f"{GSTS}:81-106,242-288; .hpp:47",
        False,
        yade_gsts,
    ),
    Rule(
        "yade_gsts_viscous",
        "YADE GlobalStiffnessTimeStepper, viscEl",
        "min(elastic, 2 * 0.8 min(m / max c_t, J / c_R))",
        f"{GSTS}:110-145,290-312",
        True,
        yade_gsts_viscous,
    ),
    Rule(
        "mercury",
        "MercuryDPM collision time / 50",
        "0.02 pi / sqrt(k/(m/2) - (c/m)^2)",
        f"{MERCURY}.cc:137-165, .h:115-119",
        True,
        mercury,
    ),
    Rule(
        "gershgorin",
        "Gershgorin bound (undamped)",
        "2 / sqrt(max_i sum_j |K~_ij|), K~ = M^-1/2 K M^-1/2 with rotations",
        "O'Sullivan and Bray, Eng. Comput. 21 (2004), approach; rows assembled by fiberdt",
        False,
        gershgorin,
    ),
    Rule(
        "damped_mode",
        "damped single mode (highest)",
        "(2/omega)(sqrt(1 + xi^2) - xi), omega and xi of the highest mode",
        "Abaqus Theory Guide, 'Explicit dynamic analysis'",
        True,
        damped_mode,
    ),
    Rule("guo", "Guo (undamped)", "sqrt(m / (K_n A_b))", "Guo et al., Powder Technol. 249 (2013); the slides", False, guo),
    Rule(
        "fitted",
        "fitted alpha (this pipeline)",
        "dt_Guo / (1 + alpha beta)",
        "this pipeline's fit (results/tables/alpha_fiber3d.csv)",
        True,
        fitted,
    ),
    Rule(
        "fork_getmindt",
        "fork getMinDt",
        "sqrt(Me/K) / (1 + 2.93 beta), Me = m/2",
        f"{FORK} src/bond_gran.cpp@0fc7c5b0:1169-1180 (2.93 since efb8907f, 2020-03-05)",
        True,
        fork_getmindt,
    ),
    Rule(
        "fork_examples",
        "fork examples",
        "0.95 / ((1 + 2.9392 beta) sqrt(K/m)), K = E pi r^2 / d, full m",
        f"{FORK} examples/BondPackage/Tutorials/Single_Tests/cantilever_beam/in.liggghts@0fc7c5b0:31-36",
        True,
        fork_examples,
    ),
)

#: Every rule by name, in the order tables and figures list them.
RULES: dict[str, Rule] = {rule.name: rule for rule in _RULES}


def rule_steps(case: RuleCase, names=None) -> dict[str, RuleStep]:
    """The step of each rule of ``names`` (default: every rule) for ``case``."""
    names = list(RULES) if names is None else list(names)
    unknown = [n for n in names if n not in RULES]
    if unknown:
        raise ValueError(f"unknown time-step rule {unknown[0]!r}; known: {', '.join(RULES)}")
    return {name: RULES[name](case) for name in names}


def rule_table(case: RuleCase, dt_exact: float | None, names=None) -> dict[str, dict]:
    """Each rule's step (s), its ratio to ``dt_exact`` ("x exact"; above 1
    the step is unstable; None without a step or an exact step) and its
    note, by rule name."""
    table = {}
    for name, step in rule_steps(case, names).items():
        ratio = None if step.dt is None or dt_exact is None else step.dt / dt_exact
        table[name] = {"dt": step.dt, "x_exact": ratio, "note": step.note}
    return table


def timestep_rules(step) -> dict[str, dict]:
    """The rule table of ``fiberdt timestep`` for the fiber of ``step`` (a
    :class:`fiberdt.physics.timestep.TimeStep`, whose inputs hold it): its
    bond model (Guo's for the axial chain, which has none), impact speed,
    contact modulus and Poisson ratio, and its shipped fitted alpha for the
    ``fitted`` rule; ratios to its exact step."""
    inputs = step.inputs
    material = Material(
        radius=inputs["radius"],
        density=inputs["density"],
        poisson=inputs["poisson"],
        bond_radius_ratio=inputs["bond_radius_ratio"],
        shear_form=inputs["shear_form"],
    )
    fiber = Fiber(material, inputs["youngs_modulus"], inputs["beta"], inputs["damping_mass"], inputs["spheres"])
    case = RuleCase(
        fiber,
        step.bond or "guo",
        contact_modulus=inputs["contact_youngs_modulus"],
        velocity=inputs["velocity"],
        alpha=step.alpha.value if step.alpha else None,
        contact_poisson=inputs["contact_poisson"],
    )
    return rule_table(case, step.dt_exact)


def rules_text(table: dict[str, dict]) -> str:
    """The rule table as the lines ``fiberdt timestep`` prints."""
    lines = ["  time-step rules (x exact: the rule's step over the exact one; above 1 is unstable)"]
    for name, row in table.items():
        label = RULES[name].label
        if row["dt"] is None:
            lines.append(f"    {name:<18} {'none':>12}   {'':>17}   {label}: {row['note']}")
        elif row["x_exact"] is None:
            lines.append(f"    {name:<18} {row['dt']:>12.6g} s {'(no exact)':>17}   {label}")
        else:
            lines.append(f"    {name:<18} {row['dt']:>12.6g} s {row['x_exact']:>9.3g} x exact   {label}")
    return "\n".join(lines)
