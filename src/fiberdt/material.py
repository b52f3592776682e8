"""Spheres and the parallel bond between two of them (SPEC.md section 1).

All quantities are SI. A bond joins two equal spheres whose centres sit one
bond length ``l_b = 2 r`` apart; its cross-section has radius ``r_b``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

#: How the tangential stiffness follows from the normal one. The slides print
#: ``K_t = K_n / (2 (1 - nu))``; the shear-modulus form ``G = E / (2 (1 + nu))``
#: is the one used in practice and is the default.
SHEAR_FORMS = ("one_plus_nu", "one_minus_nu")

#: Which mass enters a bond dashpot ``2 beta sqrt(M K)``: the particle mass
#: (``full``, the slides' eigen system) or the reduced mass of the two bonded
#: spheres (``effective``, the author's LIGGGHTS bond fork).
DAMPING_MASSES = ("full", "effective")


@dataclass(frozen=True)
class Material:
    """Spheres of one material, and the geometry of the bonds between them."""

    radius: float
    density: float
    poisson: float
    bond_radius_ratio: float = 1.0
    shear_form: str = "one_plus_nu"

    def __post_init__(self) -> None:
        for name in ("radius", "density", "bond_radius_ratio"):
            if not getattr(self, name) > 0:
                raise ValueError(f"material.{name} must be > 0, got {getattr(self, name)!r}")
        if not -1.0 < self.poisson < 0.5:
            raise ValueError(f"material.poisson must lie in (-1, 0.5), got {self.poisson!r}")
        if self.shear_form not in SHEAR_FORMS:
            raise ValueError(f"material.shear_form must be one of {SHEAR_FORMS}, got {self.shear_form!r}")

    @property
    def mass(self) -> float:
        return 4.0 / 3.0 * math.pi * self.radius**3 * self.density

    @property
    def moment_of_inertia(self) -> float:
        """Of a solid sphere about its centre, ``J_s = 2/5 m r^2``."""
        return 0.4 * self.mass * self.radius**2

    @property
    def bond_length(self) -> float:
        return 2.0 * self.radius

    @property
    def bond_radius(self) -> float:
        return self.bond_radius_ratio * self.radius

    @property
    def bond_area(self) -> float:
        return math.pi * self.bond_radius**2

    @property
    def bond_inertia(self) -> float:
        """Second moment of the bond section, ``I = pi r_b^4 / 4``."""
        return math.pi * self.bond_radius**4 / 4.0

    @property
    def bond_polar_inertia(self) -> float:
        return 2.0 * self.bond_inertia

    def shear_modulus(self, youngs_modulus: float) -> float:
        """``G = E / (2 (1 + nu))``, the material's shear modulus (Rayleigh step)."""
        return youngs_modulus / (2.0 * (1.0 + self.poisson))

    def bond_stiffness(self, youngs_modulus: float) -> BondStiffness:
        normal = youngs_modulus / self.bond_length
        if self.shear_form == "one_plus_nu":
            tangential = normal / (2.0 * (1.0 + self.poisson))
        else:
            tangential = normal / (2.0 * (1.0 - self.poisson))
        return BondStiffness(
            normal=normal,
            tangential=tangential,
            axial=normal * self.bond_area,
            shear=tangential * self.bond_area,
            bending=normal * self.bond_inertia,
            twisting=tangential * self.bond_polar_inertia,
        )

    def bond_frequency(self, youngs_modulus: float) -> float:
        """Natural frequency ``w = sqrt(K_n A_b / m)`` of the axial bond, rad/s."""
        return math.sqrt(self.bond_stiffness(youngs_modulus).axial / self.mass)


@dataclass(frozen=True)
class BondStiffness:
    """Stiffness per unit area (``normal``, ``tangential``, Pa/m) and the
    resulting spring constants of one bond: forces in N/m, moments in N m/rad."""

    normal: float
    tangential: float
    axial: float
    shear: float
    bending: float
    twisting: float


def dashpot_mass_ratio(damping_mass: str) -> float:
    """Ratio of the dashpot mass to the particle mass.

    The bond dashpot is ``2 beta sqrt(M K)``; per unit particle mass this is
    ``2 beta w sqrt(M / m)``, so the damping ratio of a chain mode scales with
    ``sqrt(M / m)``: 1 for ``full``, ``1/sqrt(2)`` for ``effective``
    (``M = m m / (m + m) = m / 2``).
    """
    if damping_mass == "full":
        return 1.0
    if damping_mass == "effective":
        return 0.5
    raise ValueError(f"damping_mass must be one of {DAMPING_MASSES}, got {damping_mass!r}")
