"""The energy a LIGGGHTS run is judged by (docs/liggghts.md, "The energy
criterion").

A run is unstable when an energy grows past ``(1 + ke_tolerance)`` times
the kinetic energy the run starts with (the impact's, or the chain's
perturbation). Two criteria (:data:`ENERGY_CRITERIA`):

``total``
    the whole kinetic energy, translational and rotational (LIGGGHTS'
    ``ke`` + ``rke``): the study's criterion.
``vibration``
    the kinetic energy left after each fiber's rigid motion is taken away:
    its centre-of-mass translation and its rigid rotation (the angular
    momentum about its centre of mass, spheres' own spin included, through
    the fiber's inertia tensor). A numerical instability grows in the
    vibration; a fiber that spins up does not.

Why both: the fork's shear dashpot acts without its moment, so a fiber of
the fork's bond gains angular momentum from nothing as its bonds relax
(docs/method.md, section 10). After an oblique collision the two fibers fly
apart spinning faster and faster; their total kinetic energy passes the
impact's at a fixed *time* after contact (about 11 us at the default
study's beta 157, E 5.5 GPa), whatever the step. A run of a fixed number
of steps then fails at every step above that time over the run's length,
so the total criterion's "critical step" is that ratio, not a stability
boundary. The vibration criterion is blind to the spin and finds the
boundary the eigen model predicts. For bonds that conserve angular
momentum the rigid part does not grow: the two criteria differ only by
when a growing mode passes the threshold.
"""

from __future__ import annotations

import numpy as np

from ..study.settings import ENERGY_CRITERIA

__all__ = ["ENERGY_CRITERIA", "kinetic_energy", "rigid_energy", "vibration_energy"]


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
