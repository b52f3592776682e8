"""The fork's example decks as test cases (study.fork_examples): the data
file as the rule reads it, each deck's step against the exact step of its
fiber (structured against the dense solve, clamped ends included)."""

from __future__ import annotations

import pandas as pd
import pytest

from fiberdt.physics.amplification import packaged_maps
from fiberdt.physics.fiber3d import critical_steps
from fiberdt.study.fork_examples import EXAMPLE_COLUMNS, example_fiber, fork_example_steps, read_fork_examples


@pytest.fixture(scope="module")
def examples(repo):
    return read_fork_examples(repo / "config" / "fork_examples.csv")


def test_the_shipped_decks_are_read_with_their_sources(examples):
    assert set(EXAMPLE_COLUMNS) <= set(examples.columns)
    assert examples.source_path.str.startswith("examples/BondPackage/").all()
    assert {"cantilever_beam", "3_point_bending"} <= set(examples.example)
    # the two decks whose formula the rules reproduce (tests/test_rules.py)
    beam = examples.set_index("example").loc["cantilever_beam"]
    assert (beam.n_particles, beam.ends, beam.beta) == (54, "clamped_one", 50.0)


@pytest.mark.slow
def test_each_judged_deck_is_its_fibers_exact_step(examples):
    vv = packaged_maps("vv")
    table = fork_example_steps(examples, vv).set_index("example")
    judged = table[table.status == "judged"]
    assert len(judged) >= 5 and (table.status != "judged").sum() == (examples.damping_style != "linear").sum()
    for row in examples.itertuples(index=False):
        fiber = example_fiber(row)
        if isinstance(fiber, str):
            continue
        fiber, clamped = fiber
        dense = critical_steps(vv, fiber, "fork", "dense", clamped=clamped)
        assert judged.loc[row.example, "dt_exact"] == pytest.approx(dense.dt_crit, rel=1e-8), row.example
        assert judged.loc[row.example, "script_over_exact"] == pytest.approx(row.dt_script / dense.dt_crit, rel=1e-8)
        assert judged.loc[row.example, "safe"] == (row.dt_script <= dense.dt_crit)
        guo = critical_steps(vv, fiber, "guo", "dense", clamped=clamped)
        assert judged.loc[row.example, "dt_exact_guo"] == pytest.approx(guo.dt_crit, rel=1e-8), row.example
        assert judged.loc[row.example, "safe_guo"] == (row.dt_script <= guo.dt_crit)


def test_a_clamped_deck_holds_its_first_sphere(examples):
    beam = next(r for r in examples.itertuples(index=False) if r.example == "cantilever_beam")
    fiber, clamped = example_fiber(beam)
    assert clamped == (0,) and fiber.spheres == 54 and fiber.damping_mass == "effective"
    supported = next(r for r in examples.itertuples(index=False) if r.example == "3_point_bending")
    assert example_fiber(supported)[1] == ()


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (lambda f: f.drop(columns=["ends"]), "missing column(s) ends"),
        (lambda f: f.assign(ends=["welded", *list(f.ends[1:])]), "ends 'welded' in row 1"),
        (lambda f: f.assign(dt_script=[-1.0, *list(f.dt_script[1:])]), "dt_script '-1.0' in row 1"),
        (lambda f: pd.concat([f, f.iloc[:1]]), "twice"),
        (lambda f: f.iloc[:0], "no rows"),
    ],
)
def test_a_broken_decks_file_is_refused_in_one_line(examples, tmp_path, edit, message):
    path = tmp_path / "decks.csv"
    edit(examples).to_csv(path, index=False)
    with pytest.raises(ValueError, match="fork examples") as error:
        read_fork_examples(path)
    assert message in str(error.value) and "\n" not in str(error.value)
