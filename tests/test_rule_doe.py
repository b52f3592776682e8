"""The rules against the exact step over a DOE (fiberdt.study.rule_doe)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from fiberdt.physics.bonds import BOND_MODELS
from fiberdt.physics.fiber import Fiber
from fiberdt.physics.material import Material
from fiberdt.physics.rules import RULES, RuleCase
from fiberdt.study.rule_doe import RULE_DOE_COLUMNS, rule_doe, rule_summary, worst_by_beta

GLASS = Material(radius=1e-3, density=2500.0, poisson=0.3)


def exact_table(youngs, betas, dt_crit):
    return pd.DataFrame([{"youngs_modulus": e, "beta": b, "dt_crit": dt_crit(e, b)} for e in youngs for b in betas])


@pytest.mark.parametrize("model", BOND_MODELS)
def test_every_point_is_each_rule_evaluated_there(model):
    """The DOE solves the rules that scale like dt_Guo once per beta: the
    result must be the rule evaluated at each point."""
    youngs, betas = [1e9, 3e9, 1e10], [0.0, 0.6, 40.0]
    exact = exact_table(youngs, betas, lambda e, b: 1e-7 * (1e9 / e) ** 0.5 / (1 + b))
    doe = rule_doe(exact, GLASS, model, "effective", 7, velocity=30.0, alpha=2.5)
    assert list(doe.columns) == RULE_DOE_COLUMNS
    assert len(doe) == len(exact) * len(RULES)
    for row in doe.itertuples():
        case = RuleCase(Fiber(GLASS, row.youngs_modulus, row.beta, "effective", 7), model, velocity=30.0, alpha=2.5)
        step = RULES[row.rule](case)
        dt_exact = 1e-7 * (1e9 / row.youngs_modulus) ** 0.5 / (1 + row.beta)
        if step.dt is None:
            assert np.isnan(row.ratio) and not row.safe and row.note == step.note
        else:
            assert row.dt_rule == pytest.approx(step.dt, rel=1e-12), row.rule
            assert row.ratio == pytest.approx(step.dt / dt_exact, rel=1e-12)
            assert row.safe == (step.dt <= dt_exact)


def test_a_selection_keeps_its_rules_only():
    exact = exact_table([1e9], [0.0, 1.0], lambda e, b: 1e-7)
    doe = rule_doe(exact, GLASS, "guo", "full", 5, names=["mercury", "guo"])
    assert list(dict.fromkeys(doe.rule)) == ["mercury", "guo"]


def long_frame():
    """Two rules over four points: ratios typed here."""
    rows = []
    for rule, ratios in (("guo", [0.5, 2.0, 0.9, 3.0]), ("mercury", [0.1, np.nan, np.nan, 0.2])):
        for (beta, n), ratio in zip([(0.0, 5), (1.0, 5), (0.0, 50), (2.0, 50)], ratios, strict=True):
            rows.append(
                {
                    "rule": rule,
                    "model": "guo",
                    "damping_mass": "full",
                    "n_particles": n,
                    "youngs_modulus": 1e9,
                    "beta": beta,
                    "ratio": ratio,
                    "safe": bool(ratio <= 1.0),
                }
            )
    return pd.DataFrame(rows)


def test_summary_worst_best_and_safe_share():
    summary = rule_summary(long_frame()).set_index("rule")
    guo, mercury = summary.loc["guo"], summary.loc["mercury"]
    assert (guo.worst_ratio, guo.worst_beta, guo.worst_n, guo.best_ratio) == (3.0, 2.0, 50, 0.5)
    assert guo.safe_fraction == 0.5 and guo.unsafe_fraction == 0.5 and (guo.unsafe_beta_min, guo.unsafe_beta_max) == (1.0, 2.0)
    # a point without a step is neither safe nor unsafe
    assert mercury.no_step == 2 and mercury.safe_fraction == 0.5 and mercury.unsafe_fraction == 0.0 and mercury.worst_ratio == 0.2
    assert np.isnan(mercury.unsafe_beta_min) and (mercury.no_step_beta_min, mercury.no_step_beta_max) == (0.0, 1.0)


def test_the_figures_rows_give_the_tables_worst():
    frame = long_frame()
    curves = worst_by_beta(frame)
    summary = rule_summary(frame).set_index("rule")
    for rule, rows in curves.groupby("rule"):
        assert rows.worst_ratio.max() == summary.loc[rule, "worst_ratio"]
    assert curves[curves.rule == "guo"].set_index("beta").worst_ratio.to_dict() == {0.0: 0.9, 1.0: 2.0, 2.0: 3.0}


def test_the_figure_draws_the_tables_rows_and_hides_no_rule():
    """Every rule of every model panel is drawn from its rows of the
    curves table; rules that coincide (here all of them, at every beta)
    still each show."""
    from fiberdt.presentation import figures
    from fiberdt.presentation.figures import hidden_legend_entries, time_step_rules

    betas = [0.0, 1.0, 50.0]
    curves = pd.DataFrame(
        [
            {"rule": rule, "model": model, "damping_mass": "full", "beta": beta, "worst_ratio": 0.5 + beta}
            for model in ("guo", "composite")
            for rule in RULES
            for beta in betas
        ]
    )
    curves.loc[curves.rule == "mercury", "worst_ratio"] = np.nan
    fig = time_step_rules(curves)
    assert hidden_legend_entries(fig) == []
    panels = [ax for ax in fig.axes if ax.get_title()]
    assert len(panels) == 2
    for ax, model in zip(panels, ("guo", "composite"), strict=True):
        lines = {line.get_label(): line for line in ax.get_lines()}
        # rules drawn alike share one entry: "A = B = ..." (the one without a step stays apart)
        # (a long entry breaks its lines at the "=": all rules on one curve ran past the figure's edges)
        named = {
            name: line for label, line in lines.items() for name in label.removesuffix(" (no step)").replace("\n= ", " = ").split(" = ")
        }
        assert all(len(row) <= figures.LABEL_LINE + 2 for label in lines for row in label.splitlines())
        assert lines[RULES["mercury"].label + " (no step)"] is named[RULES["mercury"].label]
        assert len([label for label in lines if not label.startswith("_") and label != "exact step"]) == 2
        for rule in RULES:
            drawn = np.asarray(named[RULES[rule].label].get_ydata(), dtype=float)
            expected = curves[(curves.model == model) & (curves.rule == rule)].sort_values("beta").worst_ratio.to_numpy()
            np.testing.assert_array_equal(drawn, expected)
        assert "exact step" in lines
    # under each panel the same series, linear near the exact step (the rules that matter crowd there)
    zooms = [ax for ax in fig.axes if not ax.get_title()]
    assert len(zooms) == 2
    for top, zoom in zip(panels, zooms, strict=True):
        assert zoom.get_yscale() == "linear" and zoom.get_ylim() == (0.0, figures.RULES_ZOOM)
        drawn = [np.asarray(line.get_ydata(), dtype=float) for line in top.get_lines()]
        again = [np.asarray(line.get_ydata(), dtype=float) for line in zoom.get_lines()]
        assert len(drawn) == len(again) and all(np.array_equal(a, b, equal_nan=True) for a, b in zip(drawn, again, strict=True))


def test_rules_that_differ_keep_their_own_entries():
    from fiberdt.presentation.figures import legend_handles, time_step_rules

    curves = pd.DataFrame(
        [
            {"rule": rule, "model": "guo", "damping_mass": "full", "beta": beta, "worst_ratio": (1 + k) * (0.5 + beta)}
            for k, rule in enumerate(RULES)
            for beta in (0.0, 1.0, 50.0)
        ]
    )
    fig = time_step_rules(curves)
    labels = [line.get_label() for line in legend_handles(fig)]
    assert sorted(labels) == sorted([RULES[r].label for r in RULES] + ["exact step"])


def test_the_papers_rule_macros_exist_with_and_without_the_stage(repo):
    """Every \\Rule... macro paper.tex uses is defined, by the stage's summary
    and by the placeholder of a study without it; labels are escaped."""
    import re

    from fiberdt.presentation.paper import rule_macros, rules_table

    used = set(re.findall(r"\\(Rules?[A-Z][A-Za-z]*)", (repo / "paper" / "paper.tex").read_text()))
    frame = long_frame().assign(note="")
    frame.loc[frame.rule == "guo", "rule"] = "rayleigh_10"
    summary = rule_summary(frame)
    for text in (rule_macros(summary, "full"), rule_macros(None, "full")):
        defined = set(re.findall(r"\\newcommand\{\\([A-Za-z]+)\}", text))
        assert used <= defined | {"RulesList"} and "RulesList" in defined
    text = rule_macros(summary, "full")
    assert "\\rulestrue" in text and "\\rulesfalse" in rule_macros(None, "full")
    assert "\\newcommand{\\RuleWorstRayleighTenGuo}{3.00}" in text
    assert "10 \\% Rayleigh" in text and "10 % Rayleigh" not in text
    assert "up to 3.00 times the exact step" in text
    assert "no step at $\\beta$ from 0 to 1 (50\\,\\% of the points), safe where it gives one" in text
    # "never unsafe" of a rule that gives few steps says how few (MercuryDPM gives none at beta > 0 in the default study)
    assert "MercuryDPM collision time / 50 (where it gives a step: 50\\,\\% of the points) is never unsafe" in text
    assert "10 \\% Rayleigh" in rules_table(summary, "full")
    # one row per rule and bond model, six columns (a column group per
    # model made the default study's table 1.5 text widths wide)
    table = rules_table(summary, "full")
    body = [line for line in table.splitlines() if line.endswith("\\\\") and "worst" not in line]
    assert len(body) == summary[summary.damping_mass == "full"].groupby(["rule", "model"]).ngroups
    assert all(line.count("&") == 5 for line in body)


def test_a_ratio_just_above_one_is_not_printed_as_one():
    from fiberdt.presentation.paper import ratio_text

    assert [ratio_text(v) for v in (1.0004, 0.99996, 1.0, 1234.5, 0.04443)] == ["1.0004", "0.99996", "1", "1230", "0.0444"]
    assert [ratio_text(v) for v in (416.3, 100.2, 7794.0)] == ["416", "100", "7790"]  # not "416." or "7.79e+03"


def test_the_fork_formulas_are_also_read_in_the_other_convention():
    """The rules section reads one damping convention; the fork's formulas,
    whose verdict turns with it, are also said in the other, from its rows."""
    from fiberdt.presentation.paper import ratio_text, rules_other_convention

    frame = long_frame().assign(note="")
    frame.loc[frame.rule == "guo", "rule"] = "fork_getmindt"
    effective = frame.assign(damping_mass="effective", ratio=frame.ratio / 4)
    summary = rule_summary(pd.concat([frame, effective], ignore_index=True))
    text = rules_other_convention(summary, "full")
    row = summary[(summary.damping_mass == "effective") & (summary.rule == "fork_getmindt")].iloc[0]
    assert text.startswith("With effective-mass dashpots instead, fork getMinDt is safe at")
    assert f"safe at {100 * row.safe_fraction:.0f}\\,\\% of the points with Guo's bond (worst {ratio_text(row.worst_ratio)})" in text
    assert "mercury" not in text.lower()  # a rule the convention does not turn is not repeated
    assert rules_other_convention(summary[summary.damping_mass == "full"], "full") == ""
