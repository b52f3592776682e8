"""The energy a LIGGGHTS run is judged by (docs/liggghts.md, "The energy
criterion").

A run is unstable when an energy grows past ``(1 + ke_tolerance)`` times
the kinetic energy the run starts with (the impact's, or the chain's
perturbation). Two criteria (:data:`fiberdt.study.settings.ENERGY_CRITERIA`):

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
when a growing mode passes the threshold. (The names of the criteria:
:data:`fiberdt.study.settings.ENERGY_CRITERIA`.)
"""

from __future__ import annotations

import numpy as np


class VibrationMeter:
    """The vibration energy of fixed spheres (masses, moments, fibers given
    once): the kinetic energy less, per fiber, ``M V^2 / 2`` of its centre
    of mass and ``L^T I^-1 L / 2`` of its angular momentum ``L`` about the
    centre of mass (spheres' spin included) with its inertia tensor ``I``
    (spheres as points about the centre, plus each sphere's own moment).
    Zero for fibers that move as rigid bodies, all of the kinetic energy for
    a mode with neither momentum nor angular momentum.

    Read at every energy check of a run where the library has no ``compute
    fiber/vibration`` (Debian's; the build from source does this sum in C++,
    ``src/liggghts/styles/compute_fiber_vibration.*``), so written for 22 spheres: one pass
    of plain float sums per fiber (mass-weighted moments of x and v about
    the origin, shifted to the centre of mass afterwards) and a 3 x 3 solve
    by cofactors; with numpy per call a check cost half a millisecond, a
    third of a run."""

    @classmethod
    def of_spheres(cls, mass, radius, fiber) -> VibrationMeter:
        """The meter of solid spheres of these masses and radii, each moment
        ``0.4 m (r r)`` grouped as LIGGGHTS' ``compute fiber/vibration``
        groups it (so that both give the same number to the last bit)."""
        return cls(mass, [0.4 * m * (r * r) for m, r in zip(mass, radius, strict=True)], fiber)

    def __init__(self, mass, inertia, fiber) -> None:
        mass, inertia, fiber = list(map(float, mass)), list(map(float, inertia)), list(fiber)
        self.groups = [
            [(k, mass[k], inertia[k]) for k in range(len(fiber)) if fiber[k] == label] for label in sorted(set(fiber), key=fiber.index)
        ]

    def __call__(self, position: np.ndarray, velocity: np.ndarray, omega: np.ndarray) -> float:
        """The vibration energy (J) of the spheres at ``position`` moving at
        ``velocity`` and ``omega`` (rows in atom-ID order)."""
        x_all, v_all, w_all = position.tolist(), velocity.tolist(), omega.tolist()
        vibration = 0.0
        for group in self.groups:
            big_m = kinetic = sj = 0.0
            mx = [0.0, 0.0, 0.0]
            mv = [0.0, 0.0, 0.0]
            angular = [0.0, 0.0, 0.0]  # sum m x cross v + J w, about the origin
            second = [0.0] * 6  # sum m x_a x_b: xx, yy, zz, xy, xz, yz
            for k, m, j in group:
                x0, x1, x2 = x_all[k]
                v0, v1, v2 = v_all[k]
                w0, w1, w2 = w_all[k]
                big_m += m
                sj += j
                kinetic += m * (v0 * v0 + v1 * v1 + v2 * v2) + j * (w0 * w0 + w1 * w1 + w2 * w2)
                mx[0] += m * x0
                mx[1] += m * x1
                mx[2] += m * x2
                mv[0] += m * v0
                mv[1] += m * v1
                mv[2] += m * v2
                angular[0] += m * (x1 * v2 - x2 * v1) + j * w0
                angular[1] += m * (x2 * v0 - x0 * v2) + j * w1
                angular[2] += m * (x0 * v1 - x1 * v0) + j * w2
                second[0] += m * x0 * x0
                second[1] += m * x1 * x1
                second[2] += m * x2 * x2
                second[3] += m * x0 * x1
                second[4] += m * x0 * x2
                second[5] += m * x1 * x2
            c = [q / big_m for q in mx]
            d = [q / big_m for q in mv]
            # about the centre of mass: L_c = L_0 - M c x V; S_c = S_0 - M c c^T
            lx = angular[0] - big_m * (c[1] * d[2] - c[2] * d[1])
            ly = angular[1] - big_m * (c[2] * d[0] - c[0] * d[2])
            lz = angular[2] - big_m * (c[0] * d[1] - c[1] * d[0])
            sxx, syy, szz = (second[a] - big_m * c[a] * c[a] for a in range(3))
            sxy, sxz, syz = second[3] - big_m * c[0] * c[1], second[4] - big_m * c[0] * c[2], second[5] - big_m * c[1] * c[2]
            trace = sxx + syy + szz + sj
            a, b, e = trace - sxx, trace - syy, trace - szz  # the inertia tensor: trace 1 - S + sum J 1
            f, g, h = -sxy, -sxz, -syz  # off-diagonal (xy, xz, yz)
            # L^T I^-1 L by cofactors of the symmetric [[a f g] [f b h] [g h e]]
            c00, c11, c22 = b * e - h * h, a * e - g * g, a * b - f * f
            c01, c02, c12 = g * h - f * e, f * h - b * g, f * g - a * h
            determinant = a * c00 + f * c01 + g * c02
            quadratic = (
                c00 * lx * lx + c11 * ly * ly + c22 * lz * lz + 2.0 * (c01 * lx * ly + c02 * lx * lz + c12 * ly * lz)
            ) / determinant
            vibration += 0.5 * (kinetic - big_m * (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) - quadratic)
        return vibration
