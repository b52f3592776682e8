"""The velocity effect of the LIGGGHTS DOE: how much the measured critical
step moves between impact velocities (an analysis of the DOE table)."""

from __future__ import annotations

import numpy as np
import pandas as pd


def velocity_effect(doe: pd.DataFrame) -> pd.DataFrame:
    """Per (E, beta, geometry, damping mass): the percent difference of the
    critical step at each velocity level against the lowest level,
    ``100 (dt / dt_ref - 1)`` (NaN where ``dt_ref`` is 0)."""
    keys = ["youngs_modulus", "beta", "geometry", "damping_mass"]
    rows = []
    for key, group in doe.groupby(keys, sort=True):
        group = group.sort_values("velocity")
        reference = group.iloc[0]
        for _, other in group.iloc[1:].iterrows():
            rows.append(
                {
                    **dict(zip(keys, key, strict=True)),
                    "velocity_ref": reference.velocity,
                    "velocity": other.velocity,
                    "dt_ref": reference.dt_crit,
                    "dt": other.dt_crit,
                    "percent_difference": 100.0 * (other.dt_crit / reference.dt_crit - 1.0) if reference.dt_crit > 0 else np.nan,
                }
            )
    return pd.DataFrame(rows, columns=[*keys, "velocity_ref", "velocity", "dt_ref", "dt", "percent_difference"])


#: How the largest differences print, damped and undamped (the figure's box and the paper's macros).
DIFFERENCE_FORMATS = ("{:.2g}", "{:.3g}")


def largest_differences(effect: pd.DataFrame) -> tuple[float | None, float | None]:
    """The largest |percent difference| of a :func:`velocity_effect` table at
    beta > 0 and at beta = 0 (None where it has no such row)."""
    values = effect.dropna(subset=["percent_difference"])
    damped = values[values.beta > 0].percent_difference.abs()
    undamped = values[values.beta == 0].percent_difference.abs()
    return (float(damped.max()) if len(damped) else None, float(undamped.max()) if len(undamped) else None)
