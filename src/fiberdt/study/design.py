"""Picking levels and points of a factorial design (numpy only: figures and
the plan both use them)."""

from __future__ import annotations

import numpy as np


def reference_level(values) -> float:
    """The level figures fix a factor at: the middle level of the DOE."""
    values = np.unique(np.asarray(values, dtype=float))
    return float(values[len(values) // 2])


def spread_indices(count: int, size: int) -> list[int]:
    """``count`` indices spread evenly over ``range(size)`` (all if fewer)."""
    if count >= size:
        return list(range(size))
    return sorted(set(np.linspace(0, size - 1, count).round().astype(int).tolist()))


#: Two levels of a factor closer than this (relative to the largest level)
#: are the same design point to the result tables (:func:`fiberdt.study.grid.check_grid`).
LEVEL_RTOL = 1e-9


def _level_scale(levels: np.ndarray) -> float:
    """The largest finite level's size: what the absolute tolerance is relative to."""
    finite = levels[np.isfinite(levels)]
    return float(np.max(np.abs(finite))) if len(finite) else 1.0


def same_levels(have, wanted, scale: float | None = None) -> np.ndarray:
    """``(len(have), len(wanted))``: which levels the tables take for the
    same (:data:`LEVEL_RTOL`; infinite levels, the infinite fiber, match only
    themselves). ``scale`` is the largest finite level of ``wanted`` unless given."""
    have = np.asarray(have, dtype=float)
    wanted = np.asarray(wanted, dtype=float)
    scale = _level_scale(wanted) if scale is None else scale
    return np.isclose(have[:, None], wanted[None, :], rtol=LEVEL_RTOL, atol=1e-12 * scale)


def distinct_levels(values) -> bool:
    """Whether the tables can tell every level of ``values`` from the others
    (no two match by :func:`same_levels`, either way round). Only the levels
    sorted within twice the tolerance of each other are compared: the whole
    matrix of 10000 levels (the schema's limit) took 1.7 s and 800 MB."""
    values = np.sort(np.asarray(values, dtype=float))
    scale = _level_scale(values)
    reach = np.searchsorted(values, values + 2 * (LEVEL_RTOL * np.abs(values) + 1e-12 * scale), side="right")
    for i in np.flatnonzero(reach > np.arange(values.size) + 1):
        near = values[i + 1 : reach[i]]
        if same_levels(values[i : i + 1], near, scale).any() or same_levels(near, values[i : i + 1], scale).any():
            return False
    return True
