"""The LIGGGHTS experiment logic that needs no LIGGGHTS: the velocity effect
(the DOE points and shards are the plan's: tests/test_plan.py)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from fiberdt.liggghts.experiments import long_run_bias
from fiberdt.study.velocity_effect import velocity_effect


def test_velocity_effect_is_the_percent_difference_against_the_lowest_velocity():
    rows = []
    for beta, dt_slow, dt_fast in ((0.0, 2.0e-7, 1.9e-7), (10.0, 1.0e-8, 1.01e-8)):
        for velocity, dt in ((1.0, dt_slow), (100.0, dt_fast)):
            rows.append(
                {"youngs_modulus": 1e9, "beta": beta, "geometry": "head_on", "damping_mass": "full", "velocity": velocity, "dt_crit": dt}
            )
    effect = velocity_effect(pd.DataFrame(rows).iloc[::-1]).set_index("beta")
    assert effect.loc[0.0, "percent_difference"] == pytest.approx(-5.0)
    assert effect.loc[10.0, "percent_difference"] == pytest.approx(1.0)
    assert (effect.velocity_ref == 1.0).all() and (effect.velocity == 100.0).all()


def test_velocity_effect_of_a_zero_step_is_undefined():
    rows = [
        {"youngs_modulus": 1e9, "beta": 0.0, "geometry": "head_on", "damping_mass": "full", "velocity": v, "dt_crit": dt}
        for v, dt in ((1.0, 0.0), (100.0, 1e-8))
    ]
    assert np.isnan(velocity_effect(pd.DataFrame(rows)).percent_difference.iloc[0])


def test_long_run_bias_is_against_the_longest_runs_at_the_default_tolerance():
    rows = []
    for case, base in (("chain", 1.0e-7), ("crosswise collision", 2.0e-8)):
        for steps, tol, factor in ((1000, 1e-6, 1.01), (8000, 1e-6, 1.002), (32000, 1e-6, 1.0), (8000, 1e-3, 1.003), (32000, 1e-3, 0.9)):
            rows.append({"case": case, "beta": 2.0, "steps": steps, "ke_tolerance": tol, "dt_measured": base * factor})
    table = pd.DataFrame(rows).iloc[::-1]
    bias = long_run_bias(table, 1e-6)
    expected = [f - 1.0 for f in (1.01, 1.002, 1.0, 1.003, 0.9)] * 2
    np.testing.assert_allclose(bias.to_numpy(), expected[::-1], atol=1e-15)


@pytest.mark.parametrize("built", ["/opt/liggghts/libliggghts.so", None])
def test_a_fiber_style_bond_finds_the_checkouts_build(monkeypatch, built):
    """A bare `snakemake` (no FIBERDT_LIGGGHTS_LIBRARY) runs the fork bond
    through this checkout's build from source; without one it stops with
    the instruction."""
    from fiberdt.liggghts import experiments
    from fiberdt.liggghts.capi import LIBRARY_VARIABLE, LiggghtsNotFound
    from fiberdt.physics.amplification import packaged_maps
    from fiberdt.physics.material import Material
    from fiberdt.study.settings import BisectionSettings, FiberSetup

    # setenv first: monkeypatch then restores the variable (or its absence) after the test, also the
    # value Experiment writes into os.environ (unset before, it had leaked into every later test)
    monkeypatch.setenv(LIBRARY_VARIABLE, "")
    monkeypatch.delenv(LIBRARY_VARIABLE)
    monkeypatch.setattr(experiments, "source_built_library", lambda: built)
    glass = Material(radius=1e-3, density=2500.0, poisson=0.25)
    make = lambda: experiments.Experiment(None, packaged_maps("vv"), glass, FiberSetup(bond="fork"), BisectionSettings())  # noqa: E731
    if built is None:
        with pytest.raises(LiggghtsNotFound, match="make setup"):
            make()
    else:
        make()
        assert experiments.os.environ[LIBRARY_VARIABLE] == built


def test_a_fiber_s_prediction_is_solved_once_and_is_the_model_s_step(monkeypatch):
    """Every velocity and geometry of a fiber asks for its prediction (a shard
    holds all of them): solved once, the same numbers as a fresh solve."""
    from fiberdt.liggghts import experiments
    from fiberdt.physics.amplification import packaged_maps
    from fiberdt.physics.material import Material
    from fiberdt.study.settings import BisectionSettings, FiberSetup

    glass = Material(radius=1e-3, density=2500.0, poisson=0.25)
    setup = FiberSetup(bond="composite")
    experiment = experiments.Experiment(None, packaged_maps("vv"), glass, setup, BisectionSettings())
    solves = []
    solve = experiments.critical_steps
    monkeypatch.setattr(experiments, "critical_steps", lambda *a, **k: solves.append(a[1]) or solve(*a, **k))
    fiber = experiment.fiber(5e9, 50.0, "full")
    for families in (experiments.GEOMETRY_FAMILIES["oblique"], ("axial",), experiments.GEOMETRY_FAMILIES["head_on"]):
        got = experiment.predicted(experiment.fiber(5e9, 50.0, "full"), families)
        assert got == experiments.predicted_step(packaged_maps("vv"), fiber, families, setup.model, setup.bond)
    assert len(solves) == 1 + 3  # the experiment's one solve, then the three fresh ones compared with
    experiment.predicted(experiment.fiber(5e9, 50.0, "effective"), ("axial",))
    assert len(solves) == 5  # another fiber is solved anew
