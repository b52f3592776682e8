"""The author's LIGGGHTS fork's own example decks as test cases: the step
each deck sets against the exact critical step (velocity Verlet) of its
fiber under the fork's bond, ends held as the deck holds them
(docs/method.md, section 10). The decks' facts are data
(``config/fork_examples.csv``, each value with its source line)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd

from ..physics.amplification import AmplificationMaps
from ..physics.fiber import Fiber
from ..physics.fiber3d import critical_steps
from ..physics.material import Material

#: The columns the rule reads (the file carries its sources beside them).
EXAMPLE_COLUMNS = (
    "example",
    "source_path",
    "n_particles",
    "youngs_modulus",
    "density",
    "diameter",
    "bond_diameter",
    "bond_inner_diameter",
    "poisson",
    "beta",
    "damping_style",
    "ends",
    "dt_script",
)
#: How a deck holds its fiber -> the spheres held fixed (``fix freeze``
#: zeroes force and torque: the sphere is clamped). ``supported``: rods under
#: the fiber, contacts that push only, left out of the linear model.
ENDS = {"free": lambda n: (), "supported": lambda n: (), "clamped_one": lambda n: (0,), "clamped_both": lambda n: (0, n - 1)}
DAMPING_STYLES = ("linear", "nonlinear")

FORK_EXAMPLE_COLUMNS = [
    "example",
    "n_particles",
    "ends",
    "youngs_modulus",
    "beta",
    "dt_script",
    "dt_exact",
    "script_over_exact",
    "safe",
    "binding_mode",
    "dt_exact_guo",
    "script_over_guo",
    "safe_guo",
    "binding_mode_guo",
    "status",
]


def read_fork_examples(path: str | Path) -> pd.DataFrame:
    """The fork's example decks (one row each); a file the rule cannot use is
    refused with one line naming it, the row and the column."""
    try:
        frame = pd.read_csv(path, comment="#")
    except (OSError, pd.errors.ParserError, UnicodeDecodeError) as error:
        raise ValueError(f"fork examples {path}: not a readable CSV table ({error})") from None
    missing = [c for c in EXAMPLE_COLUMNS if c not in frame.columns]
    if missing:
        raise ValueError(f"fork examples {path}: missing column(s) {', '.join(missing)}")
    if not len(frame):
        raise ValueError(f"fork examples {path}: no rows")
    for column, known in (("ends", ENDS), ("damping_style", DAMPING_STYLES)):
        bad = ~frame[column].isin(list(known))
        if bad.any():
            row = int(np.flatnonzero(bad.to_numpy())[0])
            raise ValueError(f"fork examples {path}: {column} {frame[column].iloc[row]!r} in row {row + 1}; known: {', '.join(known)}")
    if frame.example.duplicated().any():
        raise ValueError(f"fork examples {path}: example {frame.example[frame.example.duplicated()].iloc[0]!r} twice")
    for column in ("n_particles", "dt_script", "density", "diameter", "bond_diameter"):
        values = pd.to_numeric(frame[column], errors="coerce")
        bad = ~(values > 0) | ~np.isfinite(values)
        if bad.any():
            row = int(np.flatnonzero(bad.to_numpy())[0])
            raise ValueError(f"fork examples {path}: {column} {str(frame[column].iloc[row])!r} in row {row + 1} is not a positive number")
    return frame


def example_fiber(row) -> tuple[Fiber, tuple[int, ...]] | str:
    """The fiber a deck builds (the fork's effective damping mass) and its
    clamped spheres, or why the linear fork model cannot judge its step."""
    if row.damping_style != "linear":
        return "nonlinear bond damping (style 2): not the linear law modelled"
    if not (row.bond_inner_diameter == 0 or pd.isna(row.bond_inner_diameter)):
        return "hollow bond: not modelled"
    if any(pd.isna(getattr(row, c)) for c in ("youngs_modulus", "beta", "poisson")):
        return "E, beta or the Poisson ratio is not set by the deck"
    try:
        material = Material(
            radius=row.diameter / 2.0, density=row.density, poisson=row.poisson, bond_radius_ratio=row.bond_diameter / row.diameter
        )
        fiber = Fiber(material, float(row.youngs_modulus), float(row.beta), "effective", int(row.n_particles))
    except ValueError as error:
        return f"outside the model: {error}"
    return fiber, ENDS[row.ends](int(row.n_particles))


def fork_example_steps(examples: pd.DataFrame, maps: AmplificationMaps) -> pd.DataFrame:
    """Each deck's step against the exact step of its fiber under the fork's
    bond (and, for comparison, Guo's), ends held as the deck holds them:
    ``script_over_exact`` above 1 is unstable. A deck the model cannot judge
    keeps its row, with the reason in ``status``."""
    rows = []
    for row in examples.itertuples(index=False):
        record = {c: getattr(row, c) for c in ("example", "n_particles", "ends", "youngs_modulus", "beta", "dt_script")}
        judged = example_fiber(row)
        if isinstance(judged, str):
            rows.append(record | {"status": judged})
            continue
        fiber, clamped = judged
        fork = critical_steps(maps, fiber, "fork", "structured", clamped=clamped)
        guo = critical_steps(maps, fiber, "guo", "structured", clamped=clamped)
        rows.append(
            record
            | {
                "dt_exact": fork.dt_crit,
                "script_over_exact": row.dt_script / fork.dt_crit if fork.dt_crit > 0 else math.inf,
                "safe": bool(row.dt_script <= fork.dt_crit),
                "binding_mode": fork.binding_mode,
                "dt_exact_guo": guo.dt_crit,
                "script_over_guo": row.dt_script / guo.dt_crit if guo.dt_crit > 0 else math.inf,
                "safe_guo": bool(row.dt_script <= guo.dt_crit),
                "binding_mode_guo": guo.binding_mode,
                "status": "judged",
            }
        )
    return pd.DataFrame(rows, columns=FORK_EXAMPLE_COLUMNS)
