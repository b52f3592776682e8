"""The bonded chain of the eigen analysis (SPEC.md section 3).

``N`` equal spheres on a line, bonded neighbour to neighbour, free ends, axial
motion only. Per unit mass the equations of motion are
``dV/dt = W X + B V`` with ``W = -w^2 L`` and ``B = -2 beta w sqrt(M/m) L``,
``L`` the free-free path-graph Laplacian and ``M`` the dashpot mass.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .material import dashpot_mass_ratio


def path_laplacian(n_particles: int) -> np.ndarray:
    """Free-free Laplacian of a path of ``n_particles`` nodes."""
    if n_particles < 2:
        raise ValueError(f"a chain needs at least 2 particles, got {n_particles}")
    laplacian = np.zeros((n_particles, n_particles))
    idx = np.arange(n_particles - 1)
    laplacian[idx, idx] += 1.0
    laplacian[idx + 1, idx + 1] += 1.0
    laplacian[idx, idx + 1] = -1.0
    laplacian[idx + 1, idx] = -1.0
    return laplacian


def path_laplacian_eigenvalues(n_particles: int) -> np.ndarray:
    """``mu_k = 4 sin^2(k pi / (2 N))`` for ``k = 1 .. N-1``: the rigid
    translation ``k = 0`` (``mu_0 = 0``) is left out on purpose."""
    if n_particles < 2:
        raise ValueError(f"a chain needs at least 2 particles, got {n_particles}")
    k = np.arange(1, n_particles)
    return 4.0 * np.sin(k * np.pi / (2.0 * n_particles)) ** 2


@dataclass(frozen=True)
class Chain:
    """An axial chain: ``bond_frequency`` is ``w = sqrt(K_n A_b / m)`` in rad/s,
    ``beta`` the local bond damping coefficient."""

    n_particles: int
    bond_frequency: float
    beta: float
    damping_mass: str = "full"

    def __post_init__(self) -> None:
        if self.n_particles < 2:
            raise ValueError(f"a chain needs at least 2 particles, got {self.n_particles}")
        if not self.bond_frequency > 0:
            raise ValueError(f"bond frequency must be > 0, got {self.bond_frequency}")
        if self.beta < 0:
            raise ValueError(f"beta must be >= 0, got {self.beta}")

    @property
    def damping_scale(self) -> float:
        """``zeta_k / sqrt(mu_k)``: ``beta`` (full) or ``beta / sqrt(2)`` (effective)."""
        return self.beta * math.sqrt(dashpot_mass_ratio(self.damping_mass))

    def stiffness_matrix(self) -> np.ndarray:
        """``W = -w^2 L`` (per unit mass)."""
        return -(self.bond_frequency**2) * path_laplacian(self.n_particles)

    def damping_matrix(self) -> np.ndarray:
        """``B = -2 beta w sqrt(M/m) L`` (per unit mass)."""
        return -2.0 * self.damping_scale * self.bond_frequency * path_laplacian(self.n_particles)

    def mode_frequencies(self) -> np.ndarray:
        """``omega_k = w sqrt(mu_k)`` of the elastic modes ``k = 1 .. N-1``."""
        return self.bond_frequency * np.sqrt(path_laplacian_eigenvalues(self.n_particles))

    def mode_damping_ratios(self) -> np.ndarray:
        """``zeta_k = beta sqrt(M/m) sqrt(mu_k)`` of the elastic modes."""
        return self.damping_scale * np.sqrt(path_laplacian_eigenvalues(self.n_particles))
