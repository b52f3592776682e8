"""Which family binds the 3D fiber (the binding-families table and the
figure drawn from it), on sweeps the library computes."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import pytest

from fiberdt.physics.fiber import Fiber
from fiberdt.physics.fiber3d import critical_steps
from fiberdt.physics.material import Material
from fiberdt.presentation import figures
from fiberdt.study.binding import BINDING_COLUMNS, binding_families, binding_summary
from fiberdt.study.counts import INFINITE
from fiberdt.study.fiber3d_doe import fiber3d_doe

GLASS = Material(1e-3, 2500.0, 0.3)
BETAS = [0.0, 1.0, 50.0]
COUNTS = [2, 11, None]


@pytest.fixture(scope="module")
def sweeps(maps):
    frames = []
    for model in ("guo", "fork"):
        frames.append(
            pd.concat([fiber3d_doe(maps["vv"], GLASS, n, "effective", [1e9, 2e9], BETAS, model=model) for n in COUNTS], ignore_index=True)
        )
    return frames


def test_each_row_is_the_families_steps_of_that_fiber(maps, sweeps):
    table = binding_families(sweeps)
    assert list(table.columns) == BINDING_COLUMNS
    assert len(table) == 2 * len(COUNTS) * len(BETAS)  # one E kept
    assert set(table.n_particles) == {2, 11, INFINITE}
    row = table[(table.model == "fork") & (table.n_particles == 11) & (table.beta == 50.0)].iloc[0]
    steps = critical_steps(maps["vv"], Fiber(GLASS, 1e9, 50.0, "effective", 11), "fork")
    assert (row.dt_axial, row.dt_twist, row.dt_bending) == pytest.approx((steps.axial, steps.twist, steps.bending), rel=1e-12)
    assert row.binding_mode == steps.binding_mode
    assert row.bending_over_axial == pytest.approx(steps.bending / steps.axial)
    assert row.crit_over_axial == pytest.approx(min(steps.axial, steps.twist, steps.bending) / steps.axial)
    # the fiber's step is its binding family's
    for _, r in table.iterrows():
        assert r.dt_crit == r[f"dt_{r.binding_mode}"]


def test_the_summary_counts_where_bending_binds(sweeps):
    table = binding_families(sweeps)
    summary = binding_summary(table).set_index(["model", "n_particles"])
    for (model, n), row in summary.iterrows():
        damped = table[(table.model == model) & (table.n_particles == n) & (table.beta > 0)]
        bending = damped[damped.binding_mode == "bending"]
        assert row.bending_share == len(bending) / len(damped)
        assert (np.isnan(row.bending_from_beta) and not len(bending)) or row.bending_from_beta == bending.beta.min()


def test_the_figure_draws_the_tables_rows(sweeps):
    table = binding_families(sweeps)
    fig = figures.binding_modes(table, ["guo", "fork"])
    fig.canvas.draw()  # tick labels are texts once drawn
    position = {n: k for k, n in enumerate(sorted(set(table.n_particles)))}
    for ax, model in zip(fig.axes, ["guo", "fork"], strict=False):
        assert ax.get_title() == figures.MODEL_STYLE[model]["label"]
        drawn = []
        for collection in ax.collections:
            drawn += [(x, y, c) for (x, y), c in zip(collection.get_offsets(), collection.get_array(), strict=True)]
        rows = table[table.model == model]
        expected = sorted(zip(rows.beta, [position[n] for n in rows.n_particles], rows.crit_over_axial, strict=True))
        np.testing.assert_allclose(np.array(sorted(drawn), dtype=float), np.array(expected, dtype=float), rtol=1e-12)
        # every ratio inside the colour scale (0.5 had clipped Guo's bond at N = 2, 0.461)
        for collection in ax.collections:
            low, high = collection.get_clim()
            assert low <= table.crit_over_axial.min() and table.crit_over_axial.max() <= high
    # the infinite fiber's row is labelled with the symbol, every finite one with its N (the first
    # panel: the others share its y axis and hide their labels)
    labels = [t.get_text() for t in fig.axes[0].get_yticklabels()]
    assert labels == [r"$\infty$" if np.isinf(n) else str(int(n)) for n in sorted(position)]
    plt.close(fig)


def test_three_panels_are_drawn_at_the_text_width(sweeps):
    """The paper sets the figure at the text width: three column-wide
    panels (10.2 in) printed at 0.64 of their size, ticks at about 4.5 pt."""
    table = binding_families(sweeps)
    table = pd.concat([table, table[table.model == "guo"].assign(model="composite")], ignore_index=True)
    fig = figures.binding_modes(table, ["guo", "composite", "fork"])
    assert fig.get_figwidth() <= 2 * figures.COLUMN_WIDTH
    assert figures.legend_problems(fig) == {}
    figures.plt.close(fig)
