"""The settings of the LIGGGHTS experiments a study describes: its fibers
and how each DOE point is bisected. Built by the study's plan
(:mod:`fiberdt.study.plan`), which hands them to a rule as plain values
(:meth:`as_params`; Snakemake reruns on those), and read by the LIGGGHTS
layer (:mod:`fiberdt.liggghts`)."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field

from ..physics.bonds import GluedBondModel, ImpactContact
from ..physics.fiber import Fiber
from ..physics.material import Material

#: How long each run of a bisection is: ``full`` (every run ``steps`` long)
#: or ``model`` (shorter where the model says every mode decays, the result
#: still the full-length one: docs/liggghts.md, "Run lengths").
RUN_LENGTHS = ("full", "model")
#: The energy a run is judged by: ``vibration`` (the kinetic energy less each
#: fiber's rigid motion) or ``total`` (the study's; docs/liggghts.md, "The
#: energy criterion"; :mod:`fiberdt.liggghts.energy`, or LIGGGHTS' ``compute fiber/vibration``
#: in the build from source).
ENERGY_CRITERIA = ("vibration", "total")


@dataclass(frozen=True)
class BisectionSettings:
    """How one DOE point is bisected: steps (or simulated time, s) after
    contact per run, the energy checks (after ``chunk`` steps, then chunks
    growing by ``chunk_growth`` up to ``chunk_max`` steps), the KE
    tolerance and the energy it bounds (``energy``:
    :data:`ENERGY_CRITERIA`, computed by :mod:`fiberdt.liggghts.energy`), the bisection's start,
    bracket and tolerance, and the run lengths (``run_length``;
    ``decaying_steps`` after contact for a run the model says decays)."""

    steps: int = 4000
    time: float | None = None
    chunk: int = 10
    ke_tolerance: float = 1e-6
    tolerance: float = 1e-3
    start: str = "bracketed"
    bracket: float = 1.1
    blind_first_guess: float = 1e-6
    max_runs: int = 80
    chunk_growth: float = 1.0
    chunk_max: int | None = None
    run_length: str = "full"
    decaying_steps: int = 500
    energy: str = "vibration"

    def __post_init__(self) -> None:
        if self.run_length not in RUN_LENGTHS:
            raise ValueError(f"unknown run length {self.run_length!r}; known: {', '.join(RUN_LENGTHS)}")
        if self.energy not in ENERGY_CRITERIA:
            raise ValueError(f"unknown energy criterion {self.energy!r}; known: {', '.join(ENERGY_CRITERIA)}")

    def as_params(self) -> dict:
        """The settings as plain values (``BisectionSettings(**params)`` rebuilds them)."""
        return asdict(self)

    def steps_at(self, dt: float) -> int:
        """Steps after contact of one run at step ``dt`` (s)."""
        return self.steps if self.time is None else math.ceil(self.time / dt)


@dataclass(frozen=True)
class FiberSetup:
    """The LIGGGHTS fibers of a study: spheres per fiber, gap (radii), the
    glued-bond composition, the impact contact, the oblique geometry and
    the bond law (:data:`fiberdt.liggghts.deck.BONDS`: ``composite``,
    ``fork``, ``guo``; also the 3D eigen model that predicts its step)."""

    spheres: int = 11
    gap: float = 0.001
    model: GluedBondModel = field(default_factory=GluedBondModel)
    impact: ImpactContact = field(default_factory=ImpactContact)
    oblique_angle: float = 30.0
    oblique_offset: float = 0.5
    bond: str = "composite"

    def as_params(self) -> dict:
        """The setup as plain values (:meth:`from_params` rebuilds it)."""
        return asdict(self)

    @classmethod
    def from_params(cls, params: dict) -> FiberSetup:
        """The setup :meth:`as_params` describes."""
        return cls(**{**params, "model": GluedBondModel(**params["model"]), "impact": ImpactContact(**params["impact"])})

    def fiber(self, material: Material, youngs_modulus: float, beta: float, damping_mass: str) -> Fiber:
        """One fiber of this setup."""
        return Fiber(material, youngs_modulus, beta, damping_mass, self.spheres)
