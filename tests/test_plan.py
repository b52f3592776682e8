"""The plan of a study (fiberdt.study.plan.Study), without Snakemake: its
cases, paths, derived values, and the params of each rule, which must
change exactly when the results they feed can."""

from __future__ import annotations

import copy
import math
import re
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fiberdt.study import paths
from fiberdt.study.config import validate_config
from fiberdt.study.counts import count_name, parse_count
from fiberdt.study.plan import LIGGGHTS_BONDS, METHODS, Study, liggghts_method

REPO = Path(__file__).resolve().parents[1]


def study(**sections) -> Study:
    return Study(validate_config(copy.deepcopy(sections)))


def test_shards_partition_the_liggghts_points():
    plan = study(doe={"youngs_modulus": {"start": 1e9, "stop": 2e9, "levels": 2}, "damping": {"start": 0.0, "stop": 2.0, "levels": 3}})
    points = plan.liggghts_points()
    # E x beta x velocity x geometry, E slowest
    assert len(points) == 2 * 3 * 2 * 3 == len(set(points))
    assert points[0] == (1e9, 0.0, 1.0, "head_on") and points[-1] == (2e9, 2.0, 100.0, "oblique")
    shards = [plan.shard_points(k) for k in range(plan.liggghts.shards)]
    assert sorted(p for s in shards for p in s) == sorted(points)
    # every velocity and geometry of a fiber (E, beta) in one shard (its prediction is solved once), fibers dealt out evenly
    fibers = [{(e, b) for e, b, _, _ in s} for s in shards]
    assert sum(map(len, fibers)) == 2 * 3 and max(map(len, fibers)) - min(map(len, fibers)) <= 1
    assert all(len(s) == 2 * 3 * len(f) for s, f in zip(shards, fibers, strict=True))
    with pytest.raises(ValueError, match="outside"):
        plan.shard_points(plan.liggghts.shards)


def test_the_blind_sample_is_spread_over_the_doe():
    plan = study(liggghts={"bisection": {"blind_sample": 3}})
    points = plan.liggghts_points()
    assert plan.blind_points() == [points[0], points[round((len(points) - 1) / 2)], points[-1]]
    small = study(
        doe={"youngs_modulus": {"start": 1e9, "stop": 2e9, "levels": 2}, "damping": {"start": 0.0, "stop": 2.0, "levels": 2}},
        liggghts={"bisection": {"blind_sample": 1000}},
    )
    assert small.blind_points() == small.liggghts_points()  # a sample as large as the DOE is the DOE


def test_derived_values():
    plan = study(liggghts={"velocities": [1.0, 100.0, 10.0]}, doe={"damping": {"start": 0.0, "stop": 4.0, "levels": 5}})
    assert plan.hertz_velocity == 100.0  # the largest: the smallest, most conservative Hertz step
    assert plan.reference_beta == 2.0
    assert plan.primary_damping_mass == "full"
    assert plan.snapshot_geometry == "oblique"
    assert study(liggghts={"geometries": ["head_on", "crosswise"]}).snapshot_geometry == "crosswise"
    assert study(liggghts={"geometries": ["head_on"]}).snapshot_geometry == "head_on"


@pytest.mark.parametrize(
    ("fiber3d", "verdict"),
    [
        ({}, ("fork", "guo")),
        ({"models": ["composite", "guo"]}, ("guo",)),
        ({"models": ["fork"]}, ("fork",)),
        ({"models": ["composite"]}, ()),
        ({"sweep": []}, ()),
        ({"enabled": False}, ()),
    ],
)
def test_a_fork_verdict_needs_the_sweep_of_the_forks_or_guos_bond(fiber3d, verdict):
    plan = study(fiber3d=fiber3d)
    assert plan.has_fork_verdict is bool(verdict)
    assert (paths.table("fork_verdict") in plan.targets()) is bool(verdict)
    assert plan.fork_sweep_files() == [paths.fiber3d_sweep(m, dm) for m in verdict for dm in plan.damping_masses]


def test_the_infinite_fiber_is_named_inf():
    plan = study()
    assert plan.fiber3d.sweep[-1] == math.inf
    assert paths.fiber3d_doe("guo", "full", "vv", math.inf).endswith("/vv_ninf.csv")
    assert count_name(math.inf) == "inf" and parse_count("inf") == math.inf and parse_count("11") == 11
    assert "inf" in {count_name(n) for n in plan.fiber3d_counts()}
    assert plan.doe_grid("fiber3d_sweep")["n_particles"][-1] == math.inf


def test_the_method_registry():
    plan = study()
    # the default study runs LIGGGHTS with the composite and the fork bond
    assert list(plan.methods) == [m for m in METHODS if m != "liggghts_guo"]
    eigen = plan.methods["eigen"]
    # every eigen DOE table is read by exactly one fit, of its own convention
    read = [f for files in eigen.groups.values() for f in files]
    assert sorted(read) == sorted(plan.eigen_files())
    for (system, dm), files in eigen.groups.items():
        assert system == "axial" and all(f"/eigen/{dm}/" in f for f in files)
    sweep = plan.methods["fiber3d_sweep"]
    assert sweep.fitted_as == "fiber3d" and sweep.systems == ["guo", "composite", "fork"]
    assert plan.methods["liggghts"].groups[("oblique", "effective")] == [paths.liggghts("doe", "composite")]
    assert plan.methods["liggghts_fork"].groups[("oblique", "effective")] == [paths.liggghts("doe", "fork")]
    assert plan.alpha_table_files() == [paths.alpha_table(m) for m in plan.methods]
    assert list(study(liggghts={"enabled": False}, fiber3d={"sweep": []}).methods) == ["eigen", "fiber3d"]
    assert plan.fit_inputs("liggghts", "oblique") == {dm: [paths.liggghts("doe", "composite")] for dm in plan.damping_masses}
    assert plan.fit_input_files("liggghts", "oblique") == [paths.liggghts("doe", "composite")]  # one table, both conventions
    assert list(plan.fit_inputs("eigen", "axial")) == list(plan.damping_masses)
    with pytest.raises(ValueError, match="no eigen fit"):
        plan.fit_inputs("eigen", "oblique")


def test_the_targets_of_the_default_study():
    plan = study()
    targets = plan.targets()
    assert len(targets) == len(set(targets))
    assert len(plan.eigen_files()) == 2 * 3 * 4 and len(plan.fiber3d_files()) == 3 * 2 * 2 * 3
    assert set(plan.eigen_files() + plan.fiber3d_files() + plan.sweep_files()) <= set(targets)
    assert paths.paper() in targets and paths.provenance() in targets
    assert len(plan.figure_names()) == 6 * 2 + 4
    assert set(plan.time_step_rule_files()) <= set(targets) and len(plan.time_step_rule_files()) == 3 * 2 * 3
    without = study(liggghts={"enabled": False}).targets()
    assert not [t for t in without if "/liggghts/" in t or "fibers.png" in t]


@pytest.mark.parametrize(
    ("bond", "bonds"),
    [("fork", ("fork",)), (["guo", "composite"], ("guo", "composite")), (None, ("composite", "fork"))],
)
def test_the_liggghts_bonds_each_run_the_experiments(bond, bonds):
    """liggghts.bond (a string or a list; default composite and fork): each
    bond its own DOE, shards, chain validation, blind sample, method and
    alpha table; the detector and the figures on the first bond only."""
    plan = study(liggghts={} if bond is None else {"bond": bond})
    assert plan.liggghts.bonds == bonds and plan.liggghts.primary_bond == bonds[0]
    targets = set(plan.targets())
    for b in bonds:
        method = liggghts_method(b)
        assert {paths.liggghts(name, b) for name in ("doe", "velocity_effect", "chain_validation", "blind_sample")} <= targets
        assert paths.alpha_table(method) in targets
        assert plan.liggghts_setup(b)["bond"] == b
        assert plan.method(method).fit_files == [paths.fit(method, g, dm) for g in plan.liggghts.geometries for dm in plan.damping_masses]
        assert all(f"/liggghts/{b}/shards/" in f for f in plan.liggghts_shard_files(b))
    others = [b for b in LIGGGHTS_BONDS if b not in bonds]
    assert not [t for t in targets for b in others if f"/liggghts/{b}/" in t or t.endswith(f"alpha_{liggghts_method(b)}.csv")]
    assert [t for t in targets if t.endswith("/detector.csv")] == [paths.liggghts("detector", bonds[0])]
    assert plan.params("liggghts_detector")["setup"]["bond"] == plan.params("liggghts_snapshot")["setup"]["bond"] == bonds[0]
    assert plan.figures()["bisection_history"].inputs(None) == {"doe": paths.liggghts("doe", bonds[0])}
    assert plan.params("published_comparison")["liggghts_methods"] == [liggghts_method(b) for b in bonds]
    for other in others:
        with pytest.raises(ValueError, match=f"no LIGGGHTS fibers with the {other} bond"):
            plan.liggghts_setup(other)


def test_the_bond_runs_of_one_bond_do_not_depend_on_the_others():
    """Adding a bond changes no param of another bond's LIGGGHTS jobs (the
    fibers come per job, from the bond wildcard)."""
    one, two = study(liggghts={"bond": "composite"}), study(liggghts={"bond": ["composite", "guo"]})
    for rule in ("liggghts_shard", "liggghts_validation", "liggghts_blind", "liggghts_detector", "liggghts_snapshot"):
        assert one.params(rule) == two.params(rule), rule
    assert one.liggghts_setup("composite") == two.liggghts_setup("composite")
    assert two.liggghts_setup("guo") == {**two.liggghts_setup("composite"), "bond": "guo"}


def plain(value) -> bool:
    """Whether a value is made of what Snakemake compares to decide a rerun."""
    if isinstance(value, dict):
        return all(isinstance(k, str) and plain(v) for k, v in value.items())
    if isinstance(value, list | tuple):
        return all(plain(v) for v in value)
    return value is None or isinstance(value, bool | int | float | str)


RULES = [name.removeprefix("_params_") for name in dir(Study) if name.startswith("_params_")]


@pytest.mark.parametrize("rule", RULES)
def test_params_are_plain_values(rule):
    """Snakemake ignores a param it cannot repr as a builtin: such a param would never rerun a job."""
    assert plain(study().params(rule)), rule


#: Per rule: config edits that must leave its params alone, and one that must change them.
INDEPENDENT = {
    "eigen_doe": ({"fiber3d": {"sweep": [2, "inf"]}}, {"liggghts": {"steps": 10}}, {"eigen": {"particles": [5]}}),
    "fiber3d_doe": ({"eigen": {"solver": "dense"}}, {"liggghts": {"velocities": [2.0]}}, {"fiber3d": {"sweep": [3]}}),
    "fiber3d_sweep": ({"fiber3d": {"particles": [7]}}, {"liggghts": {"steps": 10}}),
    "liggghts_shard": (
        {"liggghts": {"validation": {"steps": 7}}},
        {"liggghts": {"bisection": {"blind_sample": 3}}},
        {"eigen": {"solver": "dense"}},
    ),
    "liggghts_validation": ({"doe": {"damping": {"start": 0.0, "stop": 7.0}}}, {"liggghts": {"velocities": [3.0]}}),
    "liggghts_detector": ({"liggghts": {"validation": {"steps": 7}}}, {"liggghts": {"shards": 2}}),
    "liggghts_blind": ({"liggghts": {"validation": {"steps": 7}}}, {"liggghts": {"detector": {"betas": [1.0]}}}),
    "liggghts_snapshot": ({"doe": {"damping": {"start": 0.0, "stop": 7.0}}}, {"liggghts": {"shards": 2}}),
    "fit": ({"liggghts": {"steps": 10}}, {"eigen": {"particles": [5]}}),
    "time_step_rules": ({"liggghts": {"steps": 10}}, {"eigen": {"particles": [5]}}, {"fiber3d": {"particles": [7]}}),
}
DEPENDENT = {
    "eigen_doe": {"doe": {"damping": {"start": 0.0, "stop": 7.0}}},
    "fiber3d_doe": {"liggghts": {"model": {"overlap": 0.1}}},
    "fiber3d_sweep": {"fiber3d": {"sweep": [3]}},
    "liggghts_shard": {"liggghts": {"steps": 10}},
    "liggghts_validation": {"liggghts": {"validation": {"steps": 7}}},
    "liggghts_detector": {"liggghts": {"detector": {"betas": [1.0]}}},
    "liggghts_blind": {"liggghts": {"bisection": {"blind_sample": 3}}},
    "liggghts_snapshot": {"liggghts": {"geometries": ["crosswise"]}},
    "fit": {"fit": {"confidence": 0.9}},
    "time_step_rules": {"time_step_rules": {"names": ["guo"]}},
}


@pytest.mark.parametrize("rule", sorted(INDEPENDENT))
def test_params_change_exactly_with_what_the_results_depend_on(rule):
    base = study().params(rule)
    for edit in INDEPENDENT[rule]:
        assert study(**edit).params(rule) == base, (rule, edit)
    assert study(**DEPENDENT[rule]).params(rule) != base, rule


def test_shard_points_follow_only_the_doe():
    base = [study().shard_points(k) for k in range(4)]
    assert [study(liggghts={"steps": 10}).shard_points(k) for k in range(4)] == base
    assert study(liggghts={"velocities": [2.0]}).shard_points(0) != base[0]


#: Raw config lookups: ``config["..."]``, ``lig["..."]`` and the like.
RAW_LOOKUP = re.compile(r"""\b(?:config|study|lig|bis|EIGEN|FIBER3D|LIGGGHTS)\s*(?:\[\s*["']|\.get\(\s*["'])""")


def test_only_the_plan_and_the_checks_read_the_raw_config():
    readers = set()
    for path in [*(REPO / "src").rglob("*.py"), *(REPO / "workflow").rglob("*.smk"), *(REPO / "workflow" / "scripts").glob("*.py")]:
        if RAW_LOOKUP.search(path.read_text()):
            readers.add(str(path.relative_to(REPO)))
    for path in (REPO / "benchmarks").glob("*.py"):
        if RAW_LOOKUP.search(path.read_text()):
            readers.add(str(path.relative_to(REPO)))
    assert readers == {"src/fiberdt/study/plan.py", "src/fiberdt/study/config.py"}


@settings(deadline=None)
@given(
    base=st.lists(st.floats(0.0, 1e10), min_size=1, max_size=30),
    nudges=st.lists(st.sampled_from([0.0, 1e-12, 5e-10, 1e-9, 2e-9, 1e-6]), min_size=1, max_size=30),
    infinite=st.integers(0, 2),
)
def test_distinct_levels_is_the_whole_matrix_of_same_levels(base, nudges, infinite):
    """The neighbours-only check against its definition: no two levels the
    same by same_levels (every pair, both ways), here with levels nudged to
    within the tolerance, on it and past it, and infinite ones."""
    import numpy as np

    from fiberdt.study.design import distinct_levels, same_levels

    values = np.array([*base, *(b * (1 + n) for b, n in zip(base, nudges, strict=False)), *[math.inf] * infinite])
    rng = np.random.default_rng(len(values))
    values = rng.permutation(values)
    whole = int(same_levels(values, values).sum()) == values.size
    assert distinct_levels(values) == whole


def test_distinct_levels_of_the_schemas_largest_factor():
    """10000 levels (the schema's limit): the whole matrix was 800 MB."""
    import numpy as np

    from fiberdt.study.design import distinct_levels

    assert distinct_levels(np.linspace(0.0, 200.0, 10000))
    assert not distinct_levels(np.r_[np.linspace(1.0, 200.0, 9999), 200.0 * (1 + 1e-10)])
