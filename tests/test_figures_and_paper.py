"""Figure functions, the comparison logic and the paper macros: on small
synthetic tables where the answer is known, and on library DOEs where the
paper's derived statements can be checked against the data."""

from __future__ import annotations

import json
import math
import re
from dataclasses import replace
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import pytest
from matplotlib.patches import Circle

from fiberdt.physics.amplification import PACKAGED_MAPS, packaged_maps
from fiberdt.physics.material import Material
from fiberdt.physics.reference_steps import model_ratio
from fiberdt.physics.schemes import SCHEMES
from fiberdt.presentation import figures
from fiberdt.presentation.paper import NOT_COMPUTED, PaperData, closure_ratio, euler_over_vv, numbers, steps_enough, value_range
from fiberdt.study.alphas import ALPHA_COLUMNS
from fiberdt.study.config import validate_config
from fiberdt.study.eigen_doe import eigen_doe as library_eigen_doe
from fiberdt.study.fork_verdict import fork_verdict
from fiberdt.study.plan import Study
from fiberdt.study.reconciliation import reconciliation
from fiberdt.study.safety import ratio_curves, safety, safety_summary
from fiberdt.symbolic.derivation import derive_scheme, to_json


def eigen_doe(scheme, alpha, n=10):
    rows = []
    for e in (1e9, 4e9):
        for b in (0.0, 50.0, 100.0):
            guo = 2.6e-6 * (1e9 / e) ** 0.5
            ratio = 0.0 if (scheme == "euler" and b == 0) else float(model_ratio(alpha, b))
            rows.append(
                {
                    "youngs_modulus": e,
                    "beta": b,
                    "dt_crit": ratio * guo,
                    "dt_guo": guo,
                    "dt_rayleigh": 3 * guo,
                    "dt_hertz": 5 * guo,
                    "dt_ratio": ratio,
                    "scheme": scheme,
                    "n_particles": n,
                    "damping_mass": "full",
                }
            )
    return pd.DataFrame(rows)


def alpha_table(entries, reference_step="dt_guo", damping_mass="full"):
    rows = []
    for method, scheme, n, alpha in entries:
        for fit in ("linearized", "nonlinear"):
            values = [method, "axial", scheme, n, damping_mass, reference_step, fit, alpha, 1e-3, alpha - 0.01, alpha + 0.01]
            values += [0.999, 0.99, -0.01, 6, 0, 1e3, True]
            rows.append(dict(zip(ALPHA_COLUMNS, values, strict=True)))
    return pd.DataFrame(rows)


@pytest.mark.slow  # draws every figure twice
def test_figures_are_byte_stable(tmp_path):
    eigen = {("vv", 10): eigen_doe("vv", 4.0), ("euler", 10): eigen_doe("euler", 4.0)}
    alphas = alpha_table([("eigen", "vv", 10, 4.0), ("eigen", "euler", 10, 4.0)])
    for k in range(2):
        fig = figures.dt_vs_beta(eigen, None, None, alphas, 1e9, 100.0)
        figures.save(fig, tmp_path / f"a{k}.png", tmp_path / f"a{k}.pdf")
    assert (tmp_path / "a0.png").read_bytes() == (tmp_path / "a1.png").read_bytes()
    assert (tmp_path / "a0.pdf").read_bytes() == (tmp_path / "a1.pdf").read_bytes()
    assert b"CreationDate" not in (tmp_path / "a0.pdf").read_bytes()


def test_figures_without_liggghts(tmp_path):
    eigen = {("vv_paper", 10): eigen_doe("vv_paper", 2.8)}
    alphas = alpha_table([("eigen", "vv_paper", 10, 2.8)])
    for fig in (
        figures.dt_vs_beta(eigen, None, None, alphas, 2e9, 100.0),
        figures.dt_vs_youngs_modulus(eigen, None, 50.0, 100.0),
        figures.alpha_vs_particles(alphas, None, "full"),
    ):
        assert fig.axes and fig.axes[0].lines
        figures.save(fig, tmp_path / "f.png", tmp_path / "f.pdf")


def test_coinciding_series_stay_visible():
    """Damped Euler and exact VV give the same steps: Euler's larger open
    marker is drawn first, so both legend entries can be seen."""
    same = eigen_doe("vv", 4.0)
    eigen = {("vv", 10): same, ("euler", 10): same.assign(scheme="euler")}
    fig = figures.dt_vs_beta(eigen, None, None, alpha_table([("eigen", "vv", 10, 4.0)]), 1e9, 100.0)
    assert figures.hidden_legend_entries(fig) == []
    labels = {line.get_label() for line in figures.legend_handles(fig)}
    assert {"Euler, chain N=10", "VV exact, chain N=10"} <= labels
    plt.close(fig)


def test_a_hidden_series_is_found():
    fig, ax = plt.subplots()
    ax.plot([1, 2, 3], [1, 2, 3], "o", markersize=3, label="under")
    ax.plot([1, 2, 3], [1, 2, 3], "o", markersize=6, label="over")
    ax.plot([1, 2], [5, 6], "s", markersize=4, label="apart")
    assert figures.hidden_legend_entries(fig) == ["under"]
    plt.close(fig)


def alpha_table_with_decoys(entries):
    """The alpha rows of ``entries`` (full mass, dt_Guo) after rows of the same
    cases in the other convention, against the other reference step and with
    the other fit, each with another alpha: a lookup that leaves any of
    them open draws a decoy."""
    decoys = [
        alpha_table([(m, s, n, a / 1.4) for m, s, n, a in entries], damping_mass="effective"),
        alpha_table([(m, s, n, a / 1.2) for m, s, n, a in entries], reference_step="sqrt_me_k"),
    ]
    table = pd.concat([*decoys, alpha_table(entries)], ignore_index=True)
    nonlinear = (table.fit == "nonlinear") & (table.damping_mass == "full") & (table.reference_step == "dt_guo")
    table.loc[nonlinear, "alpha"] *= 1.1
    return table


def drawn_alpha_row(table, key):
    """The one row of ``table`` a fitted curve's key names."""
    keep = np.ones(len(table), dtype=bool)
    for column, value in key.items():
        keep &= table[column].astype(str).to_numpy() == value
    rows = table[keep]
    assert len(rows) == 1, key
    return rows.iloc[0]


def test_every_fitted_curve_draws_the_alpha_row_of_its_own_case():
    """Fig. 1 drew the effective-mass alpha on the full-mass figure (issue 20:
    2.821 instead of 3.99 at N = 500, the first row of the scheme and N).
    Every fitted curve names the alpha row it draws; that row is of its
    scheme, N, the drawn DOE's damping mass, dt_Guo and the linearised fit,
    and the curve is dt_Guo / (1 + alpha beta) with that row's alpha."""
    eigen = {("vv", 10): eigen_doe("vv", 4.0), ("euler", 10): eigen_doe("euler", 3.0), ("vv_paper", 10): eigen_doe("vv_paper", 2.8)}
    table = alpha_table_with_decoys([("eigen", "vv", 10, 4.0), ("eigen", "euler", 10, 3.0), ("eigen", "vv_paper", 10, 2.8)])
    fig = figures.dt_vs_beta(eigen, None, None, table, 1e9, 100.0)
    curves = figures.fitted_curves(fig)
    assert sorted((key["scheme"], int(key["n_particles"])) for key, _ in curves) == sorted(eigen)
    for key, line in curves:
        assert (key["damping_mass"], key["reference_step"], key["fit"]) == ("full", "dt_guo", "linearized")
        row = drawn_alpha_row(table, key)
        doe = eigen[(key["scheme"], int(key["n_particles"]))]
        guo = doe[doe.youngs_modulus == 1e9].dt_guo.iloc[0]
        beta = np.asarray(line.get_xdata())
        np.testing.assert_allclose(line.get_ydata(), guo / (1 + row.alpha * beta), rtol=1e-12)
    # no other curve is drawn without saying which fit it is
    untagged = [ln for ln in fig.axes[0].lines if ln.get_label().startswith("_") and not (ln.get_gid() or "").startswith("fit|")]
    assert untagged == []
    plt.close(fig)


def test_a_figure_of_a_convention_without_its_alpha_draws_no_fitted_curve():
    eigen = {("vv", 10): eigen_doe("vv", 4.0)}
    fig = figures.dt_vs_beta(eigen, None, None, alpha_table([("eigen", "vv", 10, 2.8)], damping_mass="effective"), 1e9, 100.0)
    assert figures.fitted_curves(fig) == []
    plt.close(fig)


def test_safety_verdicts():
    curves = ratio_curves({"vv": eigen_doe("vv", 4.0), "vv_paper": eigen_doe("vv_paper", 2.8), "euler": eigen_doe("euler", 4.0)})
    table = safety(curves, tolerance=0.01)
    assert set(table.reference) == {"vv"}
    closure = table[table.method == "vv_paper"].set_index("beta")
    assert closure.loc[0.0, "verdict"] == "agrees"
    assert (closure.loc[[50.0, 100.0], "verdict"] == "unsafe").all()
    euler = table[table.method == "euler"].set_index("beta")
    assert euler.loc[0.0, "verdict"] == "conservative" and euler.loc[50.0, "verdict"] == "agrees"
    summary = safety_summary(table).set_index("method")
    assert summary.loc["vv_paper", "unsafe"] == 2


def test_the_reference_is_liggghts_then_the_3d_fiber():
    lig = eigen_doe("vv", 3.0).assign(velocity=1.0)
    assert set(safety(ratio_curves({"vv": eigen_doe("vv", 4.0)}, lig)).reference) == {"liggghts"}
    table = safety(ratio_curves({"vv": eigen_doe("vv", 4.0)}, None, {"guo": eigen_doe("vv", 6.0)}))
    assert set(table.reference) == {"fiber3d_guo"}
    assert (table[table.beta > 0].verdict == "unsafe").all()


def test_reconciliation_marks_the_published_convention():
    published = pd.DataFrame(
        [
            {
                "method": "eigen",
                "scheme": "vv_paper",
                "system": "chain",
                "n_particles": 100,
                "alpha": 2.82,
                "adj_r2": 0.999,
                "damping_mass": "full",
                "reference_step": "dt_guo",
                "convention_source": "stated",
            },
        ]
    )
    alpha = pd.concat([alpha_table([("eigen", "vv_paper", 100, 2.8205)]), alpha_table([("eigen", "vv_paper", 100, 1.5)], "sqrt_me_k")])
    table = reconciliation(published, alpha, ["full"], ["head_on"])
    assert len(table) == 2
    mine = table[table.published_convention].iloc[0]
    assert (mine.reference_step, mine.alpha_axial, mine.convention_source) == ("dt_guo", 2.8205, "stated")
    assert table[~table.published_convention].alpha_axial.iloc[0] == 1.5
    assert table.alpha_liggghts_head_on.isna().all()


def test_a_value_with_two_candidate_conventions_marks_both(repo, tmp_path):
    """The shipped LIGGGHTS value has two candidates (the fork's getMinDt and
    its example decks): the reconciliation marks both rows, each with its
    source; a file that repeats a value's convention is refused."""
    from fiberdt.study.reconciliation import read_published

    published = read_published(repo / "config" / "published_values.csv")
    liggghts = published[published.method == "liggghts"]
    assert {(r.damping_mass, r.reference_step) for r in liggghts.itertuples()} == {("effective", "sqrt_me_k"), ("effective", "dt_guo")}
    alpha = alpha_table([("eigen", "vv", 11, 2.0)])
    table = reconciliation(published, alpha, ["full", "effective"], ["head_on"])
    rows = table[table.method == "liggghts"]
    assert len(rows) == 4 and rows.published_convention.sum() == 2
    marked = rows[rows.published_convention].set_index("reference_step").convention_path
    assert "bond_gran.cpp" in marked["sqrt_me_k"] and "in.liggghts" in marked["dt_guo"]
    text = (repo / "config" / "published_values.csv").read_text()
    last = text.strip().splitlines()[-1]
    (tmp_path / "twice.csv").write_text(text + last + "\n")
    with pytest.raises(ValueError, match="repeats the convention"):
        read_published(tmp_path / "twice.csv")


def test_fork_verdict_is_each_formula_over_the_exact_step():
    """Both of the fork's formulas against closed forms: getMinDt with the
    effective mass and the bond's stiffness, the decks' with the full mass and
    K = E pi r^2 / d (a bond half as wide as the sphere: the two K differ)."""
    material = Material(radius=1e-3, density=2500.0, poisson=0.25, bond_radius_ratio=0.5)
    youngs = 2e9
    sweep = pd.DataFrame(
        {
            "model": ["fork", "fork"],
            "youngs_modulus": [youngs, youngs],
            "n_particles": [11, 11],
            "beta": [0.0, 10.0],
            "damping_mass": ["effective"] * 2,
            "dt_crit": [1.0e-6, 2.0e-8],
            "binding_mode": ["axial", "bending"],
        }
    )
    table = fork_verdict([sweep], material).set_index(["formula", "beta"])
    mass = 4 / 3 * math.pi * material.radius**3 * material.density
    bond_stiffness = youngs * math.pi * (0.5 * material.radius) ** 2 / (2 * material.radius)
    getmindt = math.sqrt(mass / 2 / bond_stiffness) / (1 + 2.93 * 10.0)
    examples = 0.95 * math.sqrt(mass / (youngs * math.pi * material.radius / 2)) / (1 + 2.9392 * 10.0)
    assert table.loc[("getmindt", 10.0), "formula_over_exact"] == pytest.approx(getmindt / 2.0e-8, rel=1e-12)
    assert table.loc[("examples", 10.0), "formula_over_exact"] == pytest.approx(examples / 2.0e-8, rel=1e-12)
    assert (table.safe == (table.formula_over_exact <= 1)).all() and set(table.model) == {"fork"}
    assert len(table) == 4


def test_ranges_print_one_value_when_both_ends_round_alike():
    assert value_range([41.41, 41.43], "{:.1f}") == "41.4"
    assert value_range([41.2, 41.6], "{:.1f}") == "41.2--41.6"
    assert value_range([], "{:.1f}") == NOT_COMPUTED


def macros_of(text):
    return dict(re.findall(r"\\newcommand\{\\([A-Za-z]+)\}\{(.*)\}", text))


def test_paper_macros_cover_missing_methods():
    config = validate_config(
        {"liggghts": {"enabled": False}, "eigen": {"particles": [10], "schemes": ["vv"]}, "fiber3d": {"enabled": False}}
    )
    published = pd.DataFrame(
        [
            {
                "method": "eigen",
                "scheme": "euler",
                "system": "chain",
                "n_particles": 500,
                "alpha": 3.993,
                "adj_r2": 0.999,
                "damping_mass": "full",
                "reference_step": "dt_guo",
                "convention_source": "stated",
            }
        ]
    )
    data = PaperData(
        study=Study(config), alpha=alpha_table([("eigen", "vv", 10, 3.9)]), published=published, eigen={"vv": eigen_doe("vv", 3.9)}
    )
    text = numbers(data)
    macros = macros_of(text)
    assert macros["AlphaLinVV"] == "3.9000"
    assert macros["AlphaLinEuler"] == NOT_COMPUTED
    assert macros["OursAtPubEuler"] == NOT_COMPUTED
    assert macros["AlphaLiggghtsCrosswise"] == NOT_COMPUTED
    assert "\\liggghtsfalse" in text and "\\eigentrue" in text and "\\schemevvtrue" in text
    assert len(macros) == len(re.findall(r"\\newcommand", text))


def test_closure_excess_and_euler_ratio_are_the_derived_roots(maps):
    """The paper's statements against the library's own eigen DOE at N = 100:
    the closure's excess is sqrt(2) (sqrt(1 + z^2) + z) / (2 z) - 1 at the
    highest mode, and damped Euler over exact VV is the ratio of their roots."""
    config = validate_config({"liggghts": {"enabled": False}, "fiber3d": {"enabled": False}, "eigen": {"particles": [100]}})
    material = Material(1e-3, 2500.0, 0.3)
    e_levels = [1e9, 1e10]
    betas = np.linspace(0, 200, 15)
    eigen = {s: library_eigen_doe(maps[s], material, 100, "full", e_levels, betas, hertz_velocity=100.0) for s in maps}
    macros = macros_of(
        numbers(PaperData(study=Study(config), alpha=alpha_table([]), published=pd.DataFrame(columns=ALPHA_COLUMNS), eigen=eigen))
    )
    ratio = eigen["vv_paper"].groupby("beta").dt_ratio.mean() / eigen["vv"].groupby("beta").dt_ratio.mean()
    zeta = 2 * betas[1:] * math.sin(99 * math.pi / 200)
    np.testing.assert_allclose(ratio[ratio.index > 0].to_numpy(), [closure_ratio(z) for z in zeta], rtol=1e-9)
    assert macros["ClosureExcess"] == macros["ClosureExcessDerived"] == "41.42--41.46"
    assert macros["ClosureExcessLimit"] == "41.42"
    euler = eigen["euler"].groupby("beta").dt_ratio.mean() / eigen["vv"].groupby("beta").dt_ratio.mean()
    np.testing.assert_allclose(euler[euler.index > 0].to_numpy(), [euler_over_vv(z) for z in zeta], rtol=1e-9)
    assert macros["EulerOverVV"] == macros["EulerOverVVDerived"]
    assert "--" in macros["EulerOverVV"] or macros["EulerOverVV"].startswith("1.000")


@pytest.mark.parametrize("scheme", sorted(SCHEMES))
def test_the_packaged_maps_are_a_fresh_derivation(scheme, maps):
    """The maps the package ships (src/fiberdt/data/derivation, which the
    fiberdt command loads without sympy) are what sympy derives today, entry
    for entry; and the tests' maps fixture is that same derivation."""
    fresh = json.loads(to_json(derive_scheme(scheme)))
    shipped = json.loads((PACKAGED_MAPS / f"{scheme}.json").read_text())
    fresh.pop("sympy_version"), shipped.pop("sympy_version")  # the pin allows patch releases
    assert shipped == fresh
    loaded, fixture = packaged_maps(scheme), maps[scheme]
    assert (loaded.scheme, loaded.state, loaded.blocks) == (fixture.scheme, fixture.state, fixture.blocks)
    assert [(c.name, c.constant, c.identically_zero) for c in loaded.conditions] == [
        (c.name, c.constant, c.identically_zero) for c in fixture.conditions
    ]
    for mine, theirs in zip(loaded.conditions, fixture.conditions, strict=True):
        for a, b in zip(mine.factors, theirs.factors, strict=True):
            assert a.multiplicity == b.multiplicity and np.array_equal(a.coefficients, b.coefficients)


def test_coinciding_detector_series_stay_visible():
    """Bisections on the same bracket land on the same fraction: four series
    with identical values must all remain visible."""
    rows = []
    for case in ("chain", "crosswise collision"):
        for beta in (2.0, 50.0):
            for steps in (1000, 8000):
                for tol in (1e-9, 1e-6):
                    rows.append({"case": case, "beta": beta, "steps": steps, "ke_tolerance": tol, "bias": 1e-3 / steps})
    fig = figures.detector(pd.DataFrame(rows), 2e-3, 8000, 1e-6)
    assert len(figures.legend_handles(fig)) == 4
    assert figures.hidden_legend_entries(fig) == []
    plt.close(fig)


def detector_table(biases, tolerances=(1e-6,)):
    """A detector sweep: per case and beta, a bias per run length (the longest 0)."""
    rows = []
    for case in ("chain", "crosswise collision", "oblique collision"):
        for beta in (2.0, 50.0):
            for tol in tolerances:
                for steps, bias in biases.items():
                    rows.append({"case": case, "beta": beta, "steps": steps, "ke_tolerance": tol, "bias": bias, "rel_error": bias - 1e-3})
    return pd.DataFrame(rows)


def test_detector_figure_draws_the_bias_of_the_table():
    table = detector_table({1000: 0.01, 8000: 0.0015, 32000: 0.0}, tolerances=(1e-9, 1e-6))
    fig = figures.detector(table, 2e-3, 8000, 1e-6)

    def series(ax):
        return [line for line in ax.lines if line.get_marker() not in ("None", "", None)]

    by_steps = series(fig.axes[0])
    assert len(by_steps) == 6
    for line in by_steps:
        np.testing.assert_allclose(line.get_xdata(), [1000, 8000, 32000])
        np.testing.assert_allclose(line.get_ydata(), [1.0, 0.15, 0.0])
    by_tolerance = series(fig.axes[1])
    assert len(by_tolerance) == 6
    for line in by_tolerance:
        np.testing.assert_allclose(line.get_ydata(), [0.15, 0.15])
    assert figures.hidden_legend_entries(fig) == []
    plt.close(fig)


def test_steps_enough_is_where_the_bias_stays_within_the_tolerance():
    assert steps_enough(detector_table({1000: 0.01, 4000: 0.0019, 8000: 0.0025, 16000: 0.001, 32000: 0.0}), 2e-3) == 16000
    assert steps_enough(detector_table({1000: 0.01, 4000: 0.0019, 8000: 0.0015, 32000: 0.0}), 2e-3) == 4000
    assert steps_enough(detector_table({1000: 0.01, 16000: 0.003, 32000: 0.0}), 2e-3) is None
    worst = detector_table({1000: 0.01, 8000: 0.001, 32000: 0.0})
    worst.loc[(worst.case == "chain") & (worst.steps == 8000), "bias"] = -0.0021
    assert steps_enough(worst, 2e-3) is None


def test_paper_states_the_detector_bias_of_the_table():
    config = validate_config({"eigen": {"particles": [10], "schemes": ["vv"]}, "fiber3d": {"enabled": False}})
    data = PaperData(
        study=Study(config),
        alpha=alpha_table([]),
        published=pd.DataFrame(columns=ALPHA_COLUMNS),
        detector=detector_table({1000: 0.01, 4000: 0.0019, 8000: 0.0025, 16000: 0.001, 32000: 0.0}),
    )
    macros = macros_of(numbers(data))
    assert macros["DetectorBiasDefault"] == "+0.25"
    assert macros["DetectorDefaultVerdict"] == "0 of 6 cases lie below"
    assert macros["DetectorEnough"] == "the bias of every case stays below that tolerance from 16000 steps on"
    assert macros["DetectorWorst"] == "the chain at $\\beta = 2$"
    assert macros["DetectorStepsLongest"] == "32000"
    assert macros["DetectorLongestOverPredicted"] == "-0.10"
    assert macros["DetectorTolerancePercent"] == "0.02"
    assert "below the predicted step) runs 500 steps" in macros["LiggghtsRunLengths"]
    # one case above the tolerance up to the longest runs: counted, and named with its bias just short of them
    table = detector_table({1000: 0.01, 8000: 0.001, 16000: 0.0005, 32000: 0.0})
    late = (table.case == "oblique collision") & (table.beta == 50.0)
    table.loc[late & (table.steps == 8000), "bias"] = 0.0046
    table.loc[late & (table.steps == 16000), "bias"] = 0.003
    macros = macros_of(numbers(replace(data, detector=table)))
    assert macros["DetectorDefaultVerdict"] == "5 of 6 cases lie below"
    assert macros["DetectorWorst"] == "the oblique collision at $\\beta = 50$"
    assert macros["DetectorEnough"].startswith("the bias of the oblique collision at $\\beta = 50$ stays above it")
    assert "(+0.30\\,\\% at 16000 steps)" in macros["DetectorEnough"]


def test_liggghts_velocities_on_the_same_step_stay_visible_at_the_default_e_levels():
    """The default study's E figure: 15 log-spaced E levels, where both
    velocities of each geometry bisect to the same step and the geometries
    to nearly the same one. Its 1 m/s (open) markers lay 51-56 % under the
    100 m/s ones drawn after them."""
    levels = np.geomspace(1e9, 1e10, 15)
    step = {"head_on": 1.3, "crosswise": 1.0, "oblique": 1.02}
    rows = [
        {
            "geometry": g,
            "velocity": v,
            "beta": 100.0,
            "youngs_modulus": e,
            "dt_crit": step[g] * 1e-9 * (1e10 / e) ** 0.5,
            # the reference steps, three decades above, set the figure's y range
            "dt_guo": 8e-7 * (1e10 / e) ** 0.5,
            "dt_rayleigh": 2.7e-6 * (1e10 / e) ** 0.5,
            "dt_hertz": 5e-6 * (1e10 / e) ** 0.4,
        }
        for g in step
        for v in (1.0, 100.0)
        for e in levels
    ]
    fig = figures.dt_vs_youngs_modulus({}, pd.DataFrame(rows), 100.0, 100.0)
    assert figures.legend_problems(fig) == {}
    plt.close(fig)


def test_the_euler_chain_stays_visible_where_it_coincides_with_vv_exact():
    """Damped Euler's axial-chain alpha equals VV exact's to 1e-5: its
    markers lay 54-56 % under VV exact's in the default alpha figure."""
    rows = []
    for scheme, alpha in (("euler", 3.9), ("vv", 3.9), ("vv_paper", 2.8)):
        for n in (10, 11, 100, 500):
            rows.append(
                {
                    "method": "eigen",
                    "system": "axial",
                    "scheme": scheme,
                    "n_particles": n,
                    "alpha": alpha + 1e-3 * np.log(n),
                    "ci_low": alpha - 0.01,
                    "ci_high": alpha + 0.01,
                    "damping_mass": "full",
                    "fit": "linearized",
                    "reference_step": "dt_guo",
                    "identifiable": True,
                }
            )
    # the 3D fibers: Guo's bond above; the fork's on the axial chain's values (its axial modes bind), dots at every N
    for n in (2, 5, 10, 11, 20, 50, 100, 200, 500, 1000):
        rows.append({**rows[0], "method": "fiber3d", "system": "guo", "scheme": "vv", "n_particles": n, "alpha": 6.2})
        rows.append({**rows[0], "method": "fiber3d", "system": "fork", "scheme": "vv", "n_particles": n, "alpha": 3.9 + 1e-3 * np.log(n)})
    for geometry in ("head_on", "crosswise", "oblique"):  # the fork's bond in LIGGGHTS, on the chain's value at N = 11
        rows.append(
            {**rows[0], "method": "liggghts", "system": geometry, "scheme": "vv", "n_particles": 11, "alpha": 3.9 + 1e-3 * np.log(11)}
        )
    fig = figures.alpha_vs_particles(pd.DataFrame(rows), None, "full")
    assert figures.legend_problems(fig) == {}
    # the three geometries on one value: drawn at the table's N, their centres a marker apart
    fig.canvas.draw()
    points = [c.lines[0] for c in fig.axes[0].containers if c.get_label().startswith("LIGGGHTS")]  # errorbars' data lines
    assert len(points) == 3 and all(np.asarray(p.get_xdata(), dtype=float).tolist() == [11.0] for p in points)
    # each entry names the bond its alphas are (the "liggghts" method's: the composite bond)
    assert sorted(c.get_label() for c in fig.axes[0].containers if c.get_label().startswith("LIGGGHTS")) == [
        f"LIGGGHTS {g}, composite bond" for g in ("crosswise", "head-on", "oblique")
    ]
    centres = np.array([p.get_transform().transform(np.column_stack([p.get_xdata(), p.get_ydata()]).astype(float))[0] for p in points])
    apart = np.diff(np.sort(centres[:, 0])) * 72 / fig.dpi
    assert (apart >= figures.ALPHA_MARKER - 1e-6).all(), apart
    plt.close(fig)


def test_coinciding_liggghts_geometries_stay_visible():
    rows = [
        {"geometry": g, "velocity": v, "beta": b, "dt_crit": 1e-8 / (1 + b)}
        for g in ("head_on", "crosswise", "oblique")
        for v in (1.0, 100.0)
        for b in (1.0, 2.0, 3.0)
    ]
    fig, ax = plt.subplots()
    figures._liggghts_points(ax, pd.DataFrame(rows), "beta")
    ax.set_yscale("log")
    assert figures.hidden_legend_entries(fig) == []
    plt.close(fig)


def test_particle_counts_and_agreement_phrases():
    from fiberdt.presentation.paper import particle_count_label

    assert particle_count_label(math.inf) == "infinite" and particle_count_label(math.inf, math=True) == "\\infty"
    assert particle_count_label(11.0) == "11"


def validation_rows(low, high):
    """Chain-validation rows whose final brackets end at ``low`` and ``high`` (relative to the prediction)."""
    predicted = np.array([2.6e-6, 1.1e-6, 3.2e-7])
    return pd.DataFrame(
        {"n_particles": 11, "youngs_modulus": 1e9, "perturbation": "axial", "beta": [0.0, 0.5, 2.0], "damping_mass": "full"}
        | {"dt_predicted": predicted}
        | {"dt_measured": predicted * (1 + np.asarray(low)), "dt_unstable": predicted * (1 + np.asarray(high))}
        | {"rel_error": np.asarray(low)}
    )


def test_chain_validation_reports_the_bracket_not_its_grid():
    """Every row measured -0.06217 % (the bisection's stable end, its grid),
    each unstable end +0.1245 %: "within 0.062 %" read as an error. The text
    states the bracket that contains the prediction and its width."""
    from fiberdt.presentation.paper import _validation_agreement, validation_table

    rows = validation_rows([-6.217e-4] * 3, [1.245e-3] * 3)
    text = _validation_agreement(rows)
    assert "inside the final bracket at every point" in text
    assert "stable end -0.062\\,\\%" in text and "unstable end +0.12" in text and "spans 0.19\\,\\%" in text
    assert "within" not in text
    outside = validation_rows([-6.217e-4, 1e-3, -6.217e-4], [1.245e-3, 3e-3, 1.245e-3])
    assert "inside the final bracket at 2 of 3 point" in _validation_agreement(outside)
    tex = validation_table(rows)
    assert tex.count("-0.062") == 3 and tex.count("+0.12") == 3
    assert "\\_" not in tex  # no raw column keys (damping\_mass) in the paper's table
    # which chain (N, E), and steps in LaTeX (it printed 2.60854e-06 and no N or E)
    assert "& N & E (Pa) &" in tex and tex.count("& 11 & $1\\times 10^{9}$ &") == 3
    assert "$2.6\\times 10^{-6}$" in tex and not re.search(r"\de[+-]\d", tex)
    assert "\\begin{tabular}{lrrrlrrr}" in tex


def test_the_validation_caption_names_the_bond_it_measured():
    """Table 4's caption said "the composite 3D prediction" whatever bond
    the chain ran: the bond is a macro from the table's own rows."""
    config = validate_config({"eigen": {"particles": [10], "schemes": ["vv"]}, "fiber3d": {"enabled": False}})
    for bond, label in (("composite", "the composite bond"), ("fork", "the fork's bond")):
        rows = validation_rows([-6.217e-4] * 3, [1.245e-3] * 3).assign(bond=bond)
        data = PaperData(study=Study(config), alpha=alpha_table([]), published=pd.DataFrame(columns=ALPHA_COLUMNS), validation=rows)
        assert macros_of(numbers(data))["ValidationBond"] == label
    template = (Path(__file__).resolve().parents[1] / "paper" / "paper.tex").read_text()
    caption = template[template.index("\\caption{LIGGGHTS chain") : template.index("\\label{tab:validation}")]
    assert "\\ValidationBond" in caption and "composite" not in caption and "\\LiggghtsSteps" in caption


def test_the_safety_band_is_visible_around_one():
    """The agreement band gets its own axis around 1: it spans at least a
    tenth of that panel, whatever the largest ratio."""
    curves = ratio_curves({"vv": eigen_doe("vv", 4.0), "vv_paper": eigen_doe("vv_paper", 2.8), "euler": eigen_doe("euler", 4.0)})
    fig = figures.safety_ratios(safety(curves, tolerance=0.01), 0.01)
    zoom = fig.axes[1]
    low, high = zoom.get_ylim()
    assert 2 * 1.0 / (high - low) >= 0.1
    assert figures.hidden_legend_entries(fig) == []
    labels = {line.get_label() for line in figures.legend_handles(fig)}
    assert {"Euler", "VV closure"} <= labels
    plt.close(fig)


def test_method_ratios_draw_the_tables_alpha():
    """The notebook's fitted lines: each the alpha row of its scheme, N and
    the notebook's damping mass (not the first row of the scheme and N)."""
    curves = ratio_curves({"vv": eigen_doe("vv", 4.0), "euler": eigen_doe("euler", 3.0)})
    table = alpha_table_with_decoys([("eigen", "vv", 10, 4.0), ("eigen", "euler", 10, 3.0)])
    fig = figures.method_ratios(curves, table, 10, "full")
    drawn = figures.fitted_curves(fig)
    assert sorted(key["scheme"] for key, _ in drawn) == ["euler", "euler", "vv", "vv"]
    for key, line in drawn:
        assert key["damping_mass"] == "full" and key["reference_step"] == "dt_guo"
        alpha = drawn_alpha_row(table, key).alpha
        beta = np.asarray(line.get_xdata())
        expected = alpha * beta if line.axes is fig.axes[0] else model_ratio(alpha, beta)
        np.testing.assert_allclose(line.get_ydata(), expected, rtol=1e-12)
    plt.close(fig)


def test_the_nearest_published_value_is_named_with_its_convention():
    from fiberdt.presentation.paper import nearest_to_published

    table = pd.DataFrame(
        [
            {"method": "liggghts", "n_particles": 11, "published_alpha": 2.93, "damping_mass": "full", "reference_step": "dt_guo"}
            | {"alpha_axial": 3.9},
            {
                "method": "liggghts",
                "n_particles": 11,
                "published_alpha": 2.93,
                "damping_mass": "effective",
                "reference_step": "sqrt_me_k",
                "alpha_axial": 1.95,
                "alpha_fiber3d_guo": 3.0857,
            },
        ]
    )
    sentence = nearest_to_published(table, "liggghts")
    assert "3D fiber with Guo's bond" in sentence and "effective" in sentence and "3.0857" in sentence
    assert "+5.3" in sentence and sentence.endswith(".")
    # the reconciliation compares at the published value's N only (a sweep's N = 3 lies nearer): say so
    assert "at the published value's $N = 11$" in sentence
    assert nearest_to_published(table, "eigen") == ""  # no stray "n/a." after the sentence that says why
    # the reconciliation holds linearised alphas: the sentence says so (a nonlinear fit lay nearer)
    assert sentence.startswith("Of this pipeline's linearised alphas")
    # alphas that print alike are named together (the axial chain and the fork's 3D fiber tie at 2.7639)
    tie = table.assign(alpha_axial=[3.9, 2.763924], alpha_fiber3d_fork=[np.nan, 2.7639241], alpha_fiber3d_guo=np.nan)
    assert "is the axial chain and the 3D fiber with the fork's bond with the effective" in nearest_to_published(tie, "liggghts")


def test_the_3d_alpha_table_prints_each_fit_once():
    from fiberdt.presentation.paper import alpha_table as paper_alpha_table

    rows = []
    for n, points in ((11, 225), (11, 15), (math.inf, 15), (5, 15)):
        rows.append(
            {c: 0.5 for c in ALPHA_COLUMNS}
            | {"method": "fiber3d", "system": "guo", "scheme": "vv", "n_particles": n, "damping_mass": "full"}
            | {"reference_step": "dt_guo", "fit": "linearized", "n_points": points, "alpha": 6.0 + points / 1000}
        )
    tex = paper_alpha_table(pd.DataFrame(rows), "fiber3d", "full", particles=[11])
    assert tex.count(" 11 ") == 1 and "6.2250" in tex and "infinite" in tex
    assert " 5 " not in tex


def test_the_paper_s_alpha_tables_name_schemes_and_systems_as_the_text_does():
    """Raw keys (vv\\_paper, head\\_on, guo) were the cells of the paper's alpha tables."""
    from fiberdt.presentation.paper import alpha_table as paper_alpha_table

    rows = [
        {c: 0.5 for c in ALPHA_COLUMNS}
        | {"method": method, "system": system, "scheme": scheme, "n_particles": 11, "damping_mass": "full"}
        | {"reference_step": "dt_guo", "fit": "linearized", "n_points": 225, "alpha": 3.0}
        for method, system, scheme in (("eigen", "axial", "vv_paper"), ("liggghts", "head_on", "vv"), ("fiber3d", "guo", "euler"))
    ]
    table = pd.DataFrame(rows)
    text = "".join(paper_alpha_table(table, m, "full") for m in ("eigen", "liggghts", "fiber3d"))
    assert "\\_" not in text
    for label in ("VV closure", "VV exact", "Euler", "head-on", "Guo's"):
        assert label in text


def test_the_paper_sets_the_bonds_side_by_side():
    """The LIGGGHTS bonds' macros and table come from their alpha rows, DOEs,
    validations and blind sample, in the published value's convention."""
    from fiberdt.presentation.paper import bonds_table

    config = validate_config({"eigen": {"particles": [10], "schemes": ["vv"]}, "fiber3d": {"enabled": False}})
    study = Study(config)
    assert study.liggghts_bonds == ("composite", "fork")
    published = pd.DataFrame(
        [
            {
                "method": "liggghts",
                "scheme": "vv",
                "system": "fibers",
                "n_particles": 11,
                "alpha": 2.93,
                "adj_r2": 0.999,
                "damping_mass": "effective",
                "reference_step": "sqrt_me_k",
                "convention_source": "inferred",
            }
        ]
    )
    rows = []
    for method, alpha in (("liggghts", 1.25), ("liggghts_fork", 2.5)):
        for geometry, shift in (("head_on", 0.0), ("crosswise", 0.125), ("oblique", 0.25)):
            for dm in ("full", "effective"):
                for reference, scale in (("dt_guo", 1.0), ("sqrt_me_k", 2.0)):
                    table = alpha_table([(method, "vv", 11, scale * (alpha + shift) + (dm == "effective"))], reference)
                    rows.append(table.assign(system=geometry, damping_mass=dm))
    alpha = pd.concat(rows, ignore_index=True)
    doe = pd.DataFrame({"beta": [0.0, 2.0, 50.0], "velocity": 1.0, "dt_crit": [1.0, 1.001, 0.999], "dt_predicted": [0.9, 1.0, 1.0]})
    doe = doe.assign(youngs_modulus=1e9, geometry="oblique")
    # the other convention's points are not the primary convention's measurement (p. 10 had mixed them)
    other = doe.assign(dt_crit=[1.0, 1.5, 1.5], damping_mass="effective")
    doe = pd.concat([doe.assign(damping_mass=study.primary_damping_mass), other], ignore_index=True)
    validation = validation_rows([-6.217e-4] * 3, [1.245e-3] * 3)
    blind = pd.DataFrame(
        [
            {"bond": "fork", "published_convention": True, "alpha_blind": 6.1, "alpha_bracketed": 6.0, "blind_over_bracketed": 0.1 / 6.0}
            | {"blind_over_published": 6.1 / 2.93 - 1, "max_dt_difference": 0.0125, "points": 12}
            | {"damping_mass": "effective", "reference_step": "sqrt_me_k"},
            {"bond": "fork", "published_convention": False, "alpha_blind": 9.0, "alpha_bracketed": 9.0, "blind_over_bracketed": 0.0}
            | {"blind_over_published": 0.0, "max_dt_difference": 0.0, "points": 12}
            | {"damping_mass": "full", "reference_step": "dt_guo"},
        ]
    )
    data = PaperData(
        study=study,
        alpha=alpha,
        published=published,
        eigen={"vv": eigen_doe("vv", 3.9)},
        bond_does={"composite": doe.assign(dt_crit=doe.dt_crit * 1.01), "fork": doe},
        bond_validations={"composite": validation_rows([-1.24e-3] * 3, [6.2e-4] * 3), "fork": validation},
        blind_alpha=blind,
    )
    macros = macros_of(numbers(data))
    # effective mass, sqrt(Me/K): 2 x alpha + 1
    assert macros["AlphaPubForkHeadOn"] == "6.0000" and macros["AlphaPubForkOblique"] == "6.5000"
    assert macros["AlphaPubCompositeCrosswise"] == "3.7500"
    assert macros["AlphaPubGuoHeadOn"] == NOT_COMPUTED  # the study does not run it
    assert macros["MeasuredOverPredictedFork"] == "0.9990--1.0010"  # beta > 0 only
    assert macros["MeasuredOverPredictedComposite"] == "1.0090--1.0110"
    assert macros["UndampedByVelocityFork"] == "1.111 at 1\\,m/s" and macros["UndampedByVelocityGuo"] == NOT_COMPUTED
    # the bracket, not "within 0.062 %" (the bisection's grid; the referee read it as an error)
    assert macros["ValidationBracketFork"] == (
        "inside the final bisection bracket at every point (stable end -0.062\\,\\%, unstable end +0.124\\,\\% of it)"
    )
    assert macros["ValidationBracketComposite"].startswith("inside the final bisection bracket at every point (stable end -0.124")
    assert macros["BlindAlphaFork"] == "6.1000" and macros["BlindBracketedAlphaFork"] == "6.0000"
    assert macros["BlindOverBracketedFork"] == "+1.67" and macros["BlindOverPublishedFork"] == f"{100 * (6.1 / 2.93 - 1):+.1f}"
    assert macros["BlindPointsFork"] == "12" and macros["BlindMaxStepDifferenceFork"] == "1.25"
    assert macros["BlindAlphaComposite"] == NOT_COMPUTED
    assert macros["LiggghtsBonds"] == "the composite bond and the fork's bond"
    assert macros["BlindFirstGuess"] == "$1\\times 10^{-6}$"
    assert "\\forkbondtrue" in numbers(data)
    table = bonds_table(data)
    body = [line for line in table.splitlines() if line.startswith(("head-on", "crosswise", "oblique"))]
    assert len(body) == 3 * 2 * 2
    # head-on, full, dt_guo: composite 1.25, fork 2.5
    assert re.split(r"\s*&\s*|\s*\\\\", body[0])[:5] == ["head-on", "full", r"$\Delta t_{\mathrm{Guo}}$", "1.2500", "2.5000"]


def test_reconciliation_has_a_column_per_liggghts_bond_and_geometry():
    """published_comparison: each LIGGGHTS bond's alpha per geometry, for each
    convention, from that bond's own alpha rows."""
    published = pd.DataFrame(
        [
            {
                "method": "liggghts",
                "scheme": "vv",
                "system": "fibers",
                "n_particles": 11,
                "alpha": 2.93,
                "adj_r2": 0.999,
                "damping_mass": "effective",
                "reference_step": "sqrt_me_k",
                "convention_source": "inferred",
            }
        ]
    )
    rows = []
    for method, alpha in (("liggghts", 1.5), ("liggghts_fork", 2.5)):
        for dm, shift in (("full", 0.0), ("effective", 1.0)):
            for reference, scale in (("dt_guo", 1.0), ("sqrt_me_k", 2.0)):
                rows.append(alpha_table([(method, "vv", 11, scale * alpha + shift)], reference).assign(system="oblique", damping_mass=dm))
    table = reconciliation(published, pd.concat(rows), ["full", "effective"], ["oblique"], liggghts_methods=["liggghts", "liggghts_fork"])
    assert len(table) == 2 * 2
    assert {"alpha_liggghts_oblique", "alpha_liggghts_fork_oblique"} <= set(table.columns)
    mine = table[table.published_convention].iloc[0]
    assert (mine.damping_mass, mine.reference_step) == ("effective", "sqrt_me_k")
    assert (mine.alpha_liggghts_oblique, mine.alpha_liggghts_fork_oblique) == (4.0, 6.0)
    full = table[(table.damping_mass == "full") & (table.reference_step == "dt_guo")].iloc[0]
    assert (full.alpha_liggghts_oblique, full.alpha_liggghts_fork_oblique) == (1.5, 2.5)


def liggghts_doe_rows(alpha=4.0):
    """A LIGGGHTS DOE whose geometries and velocities all land on the same steps."""
    rows = []
    for g in ("head_on", "crosswise", "oblique"):
        for v in (1.0, 100.0):
            for row in eigen_doe("vv", alpha, n=5).itertuples():
                rows.append(
                    {"geometry": g, "velocity": v, "youngs_modulus": row.youngs_modulus, "beta": row.beta}
                    | {"dt_crit": row.dt_crit, "dt_axial": row.dt_crit, "dt_guo": row.dt_guo}
                    | {"dt_rayleigh": row.dt_rayleigh, "dt_hertz": row.dt_hertz}
                )
    return pd.DataFrame(rows)


def test_fig1_every_legend_entry_can_be_found():
    """Fig. 1 with every part: the 3D fibers' exact curves (grey, solid and
    dashed) beside the reference steps, LIGGGHTS geometries and velocities
    on the same steps: no entry is drawn like another or mostly covered
    (Guo and "3D fiber, Guo's bond" were both solid near-equal greys; the
    crosswise markers lay under the oblique ones)."""
    eigen = {("vv", 10): eigen_doe("vv", 4.0), ("euler", 10): eigen_doe("euler", 4.0)}
    fiber3d = {(m, "vv", n): eigen_doe("vv", a, n) for m, a in (("guo", 6.0), ("composite", 5.0)) for n in (10, 5)}
    # the fork's bond, axial-bound, on the chain's curve: its entry says so (it was hidden on it)
    fiber3d[("fork", "vv", 10)] = eigen_doe("vv", 4.0, 10)
    doe = liggghts_doe_rows().assign(bond="composite")
    fig = figures.dt_vs_beta(eigen, fiber3d, doe, alpha_table([("eigen", "vv", 10, 4.0)]), 1e9, 100.0, 5)
    assert fig.axes[1].get_title() == "LIGGGHTS bisection, composite bond, N = 5 per fiber"  # the bond its points are
    labels = {line.get_label() for line in figures.legend_handles(fig)}
    assert {"Guo", "3D fiber, Guo's bond (VV exact), N=10", "LIGGGHTS crosswise, 1 m/s", "LIGGGHTS oblique, 100 m/s"} <= labels
    assert "3D fiber, the fork's bond (VV exact), N=10, on the chain's VV exact" in labels
    assert "3D fiber, Guo's bond (VV exact), N=10" in labels  # not on the chain's curve: no such note
    # composite at N = 10 (left) and N = 5 (right) share the figure's one legend: drawn apart
    assert figures.legend_problems(fig) == {}
    # the dodge moves ink only: the drawn data are the table's
    for line in figures.legend_handles(fig):
        if line.get_label().startswith("LIGGGHTS"):
            np.testing.assert_allclose(np.asarray(line.get_xdata(), dtype=float), [0.0, 50.0, 100.0])
    # the lines through the DOE's levels (3D fibers, the axial prediction) are
    # the table's damped rows: no straight segment from the undamped step down
    lines = [line for line in figures.legend_handles(fig) if line.get_label().startswith(("3D fiber", "axial chain"))]
    assert len(lines) == 5  # Guo's, the composite and the fork's bond at N = 10 (left), the axial chain and composite at N = 5 (right)
    for line in lines:
        np.testing.assert_allclose(np.asarray(line.get_xdata(), dtype=float), [50.0, 100.0])
    plt.close(fig)


def test_entries_drawn_alike_are_found():
    fig, ax = plt.subplots()
    ax.plot([1, 2, 3], [1, 2, 3], color="0.15", label="a")
    ax.plot([1, 2, 3], [3, 2, 1], color="0.2", label="b")
    ax.plot([1, 2, 3], [2, 2, 2], color="0.2", linestyle="--", label="c")
    assert figures.legend_problems(fig).keys() == {"a", "b"}
    plt.close(fig)


def test_entries_drawn_alike_in_two_panels_of_one_legend_are_found():
    """Fig. 1's composite fiber at N = 500 (left) and N = 11 (right) were one
    style in the figure's shared legend; per-panel legends keep them apart."""
    fig, (left, right) = plt.subplots(ncols=2)
    left.plot([1, 2, 3], [1, 2, 3], color="0.15", linestyle="--", label="N=500")
    right.plot([1, 2, 3], [3, 2, 1], color="0.15", linestyle="--", label="N=11")
    left.legend()
    right.legend()
    assert figures.legend_problems(fig) == {}
    left.get_legend().remove()
    right.get_legend().remove()
    fig.legend()
    assert figures.legend_problems(fig).keys() == {"N=500", "N=11"}
    plt.close(fig)


def residual_table(groups):
    """One group's residual file: rows of every (scheme, N) in ``groups``
    (scheme, N, residual), both fits, against dt_Guo."""
    rows = []
    for scheme, n, residual in groups:
        for fit in ("linearized", "nonlinear"):
            for beta in (10.0, 50.0, 100.0):
                rows.append(
                    {"fit": fit, "youngs_modulus": 1e9, "beta": beta, "observed": 0.5, "fitted": 0.5 - residual}
                    | {"residual": residual, "used": True, "scheme": scheme, "n_particles": n, "reference_step": "dt_guo"}
                )
    return pd.DataFrame(rows)


def test_residual_series_draw_their_own_scheme_and_n():
    """Fig. 7: the group's file holds every (scheme, N); the series labelled
    "VV exact, chain N=500" draws the rows of vv at N = 500 only (each
    label drew all of them)."""
    table = residual_table([("vv", 10, 0.001), ("vv", 500, 0.002), ("euler", 10, 0.003), ("euler", 500, 0.004)])
    keys = [("eigen", "axial", s, n) for s in ("euler", "vv") for n in (10, 500)]
    fig = figures.residuals({key: table for key in keys})
    for ax in fig.axes[:2]:
        drawn = {line.get_label(): line for line in ax.get_lines() if not line.get_label().startswith("_")}
        assert len(drawn) == 4
        for _, _, scheme, n in keys:
            line = drawn[f"{figures.STYLE[scheme]['label']}, chain N={n}"]
            residual = table[(table.scheme == scheme) & (table.n_particles == n)].residual.iloc[0]
            np.testing.assert_allclose(np.asarray(line.get_ydata(), dtype=float), [100 * residual / 0.5] * 3)
    plt.close(fig)


def test_fig2_title_states_the_exponents_of_the_drawn_data():
    """Fig. 2 said "every method scales as E^-1/2" whatever the data; Hertz
    goes as E^-0.4. The title states each drawn series' log-log slope."""
    from fiberdt.study.scaling import log_slope

    frame = eigen_doe("vv", 4.0)
    frame["dt_hertz"] = 5e-6 * (frame.youngs_modulus / 1e9) ** -0.4
    fig = figures.dt_vs_youngs_modulus({("vv", 10): frame}, None, 50.0, 100.0)
    title = fig._suptitle.get_text()
    at = frame[frame.beta == 50.0]
    assert f"{log_slope(at.youngs_modulus, at.dt_hertz):.2f}" == "-0.40"
    assert title.endswith("$E^{-0.40}$: Hertz")
    assert "$E^{-0.50}$: VV exact, Guo, Rayleigh;" in title
    assert "-1/2" not in title
    plt.close(fig)


def test_paper_states_the_youngs_modulus_exponents_of_the_data(repo):
    """Fig. 2's caption said "every method scales as E^-1/2"; it now quotes
    the slopes the data give (Hertz here as E^-0.40)."""
    config = validate_config({"eigen": {"particles": [10], "schemes": ["vv"]}, "fiber3d": {"enabled": False}})
    frame = eigen_doe("vv", 4.0)
    frame["dt_hertz"] = 5e-6 * (frame.youngs_modulus / 1e9) ** -0.4
    data = PaperData(study=Study(config), alpha=alpha_table([]), published=pd.DataFrame(columns=ALPHA_COLUMNS), eigen={"vv": frame})
    phrase = macros_of(numbers(data))["YoungsExponents"]
    assert phrase == "$E^{-0.50}$: VV exact, Guo, Rayleigh; $E^{-0.40}$: Hertz"
    tex = (repo / "paper" / "paper.tex").read_text()
    assert "\\YoungsExponents" in tex and "scales as $E^{-1/2}$" not in tex


def fiber_frames(spheres=11, radius=1e-4):
    """Two straight fibers of ``spheres`` touching spheres, fiber B across
    fiber A's end (x-z plane: a crosswise collision), before and at impact."""

    def frame(gap):
        rows = [{"id": k + 1, "mol": 1, "x": 2 * radius * k, "y": 0.0, "z": 0.0, "radius": radius} for k in range(spheres)]
        rows += [
            {"id": spheres + k + 1, "mol": 2, "x": 2 * radius * (spheres - 1), "y": 0.0, "z": 2 * radius * (k + 1) + gap, "radius": radius}
            for k in range(spheres)
        ]
        return pd.DataFrame(rows)

    return [(0, frame(4 * radius)), (10, frame(-0.01 * radius))]


def test_fig6_legend_covers_no_sphere():
    """The legend box sat over fiber B's last spheres (upper right)."""
    meta = {"dt": 1e-9, "geometry": "crosswise", "youngs_modulus": 5e9, "beta": 10.0, "velocity": 100.0}
    fig = figures.fibers(fiber_frames(), meta)
    assert figures.LEGEND_BOX not in figures.legend_problems(fig)
    assert {line.get_label() for line in figures.legend_handles(fig)} == {"fiber A", "fiber B"}
    # no fraction of the prediction recorded: none claimed
    assert "predicted step" not in fig.get_suptitle()
    plt.close(fig)


def test_fig6_says_the_snapshot_ran_at_a_fraction_of_the_predicted_step():
    """The title gave the snapshot's step (a tenth of the prediction) with
    nothing to tell it from the DOE's step at that point."""
    meta = {"dt": 1e-9, "dt_over_predicted": 0.1, "geometry": "crosswise", "youngs_modulus": 5e9, "beta": 0.0, "velocity": 100.0}
    fig = figures.fibers(fiber_frames(), meta)
    assert "$\\Delta t$ = $1\\times 10^{-9}$ s (0.1 $\\times$ the predicted step)" in fig.get_suptitle()
    plt.close(fig)


def test_a_legend_over_the_data_is_found():
    fig, ax = plt.subplots()
    ax.plot([0, 1, 2], [0, 1, 2], "o", label="data")
    ax.add_patch(Circle((1.8, 1.8), 0.1))
    ax.legend(loc="upper right")
    assert figures.LEGEND_BOX in figures.legend_problems(fig)
    plt.close(fig)


def test_fig5_says_whose_settings_the_dotted_lines_are():
    """8000 steps and KE tolerance 1e-6 are this pipeline's settings; the
    slides give neither (the title called them "the study's defaults")."""
    fig = figures.detector(detector_table({1000: 0.01, 8000: 0.0015, 32000: 0.0}, tolerances=(1e-9, 1e-6)), 2e-3, 8000, 1e-6)
    titles = " ".join(ax.get_title() for ax in fig.axes)
    assert "8000 steps; dotted: this pipeline's settings" in titles and "default" not in titles
    plt.close(fig)


def test_the_unsafe_excess_is_the_worst_over_every_n():
    """ "Exceeds the true step by up to 1.19 %" was the N = 500 row; Table 1
    had -1.22 % at N = 10 and 11. The macro is the worst over every N and
    names where it occurs."""
    table = alpha_table([("eigen", "vv", n, 3.9) for n in (10, 11, 100, 500)])
    worst = {10: -0.0122, 11: -0.0122, 100: -0.0119, 500: -0.0119}
    table["worst_unsafe_residual"] = table.n_particles.map(worst)
    config = validate_config({"eigen": {"particles": [10, 11, 100, 500], "schemes": ["vv"]}, "fiber3d": {"enabled": False}})
    data = PaperData(study=Study(config), alpha=table, published=pd.DataFrame(columns=ALPHA_COLUMNS))
    macros = macros_of(numbers(data))
    assert macros["UnsafeNonlinVV"] == "1.22" and macros["UnsafeWhereNonlinVV"] == "at $N$ = 10 and 11"
    assert macros["UnsafeLinVV"] == "1.22"


def test_the_conclusions_give_the_unsafe_excess_of_every_convention():
    """The conclusions' "up to 0.06 % ... 1.22 %" held for full mass against
    dt_Guo only (effective mass: 1.71 %; against sqrt(Me/K): 2.44 %) and did
    not say so: they name the convention and give the worst over all."""
    rows = []
    for dm, ref, worst in (("full", "dt_guo", -0.0122), ("effective", "dt_guo", -0.0171), ("effective", "sqrt_me_k", -0.0244)):
        table = alpha_table([("eigen", "vv", n, 3.9) for n in (10, 500)], reference_step=ref, damping_mass=dm)
        rows.append(table.assign(worst_unsafe_residual=worst))
    table = pd.concat(rows, ignore_index=True)
    config = validate_config({"eigen": {"particles": [10, 500], "schemes": ["vv"]}, "fiber3d": {"enabled": False}})
    macros = macros_of(numbers(PaperData(study=Study(config), alpha=table, published=pd.DataFrame(columns=ALPHA_COLUMNS))))
    assert macros["UnsafeNonlinVV"] == "1.22"
    assert macros["UnsafeAnyNonlinVV"] == "2.44" and macros["UnsafeAnyWhereNonlinVV"] == "effective mass against $\\sqrt{M_e/K}$"
    template = (Path(__file__).resolve().parents[1] / "paper" / "paper.tex").read_text()
    conclusions = template[template.index("\\section{Conclusions}") :]
    assert "\\UnsafeAnyNonlinVV" in conclusions and "with damping mass \\DampingMass{} against" in conclusions


def test_captions_explain_n_i_exactly_where_a_table_prints_it():
    """Each alpha table's caption, and the published table's pointer to the
    3D table, say "n.i." only where the table of the same rows prints it."""
    from fiberdt.presentation.paper import NOT_IDENTIFIED_NOTE, NOT_IDENTIFIED_PUBLISHED, paper_alpha_particles, paper_alpha_rows
    from fiberdt.presentation.paper import alpha_table as paper_table

    config = validate_config({"eigen": {"particles": [10, 500], "schemes": ["vv"]}, "fiber3d": {"enabled": False}})
    study = Study(config)
    for unidentified in (False, True):
        table = alpha_table([("eigen", "vv", n, 3.9) for n in (10, 500)] + [("fiber3d", "vv", n, 5.3) for n in (11, 500)])
        table.loc[(table.method == "fiber3d") & (table.n_particles == 500), "identifiable"] = not unidentified
        macros = macros_of(numbers(PaperData(study=study, alpha=table, published=pd.DataFrame(columns=ALPHA_COLUMNS))))
        printed = paper_table(table, "fiber3d", "full", particles=paper_alpha_particles(study, "fiber3d"))
        assert ("n.i." in printed) == unidentified
        assert len(paper_alpha_rows(table, "fiber3d", "full", particles=paper_alpha_particles(study, "fiber3d"))) == 4
        assert macros["NotIdentifiedNoteFiberthreed"] == (NOT_IDENTIFIED_NOTE if unidentified else "")
        assert macros["NotIdentifiedClausePublished"] == (NOT_IDENTIFIED_PUBLISHED if unidentified else "")
        assert macros["NotIdentifiedNoteEigen"] == "" and "n.i." not in paper_table(table, "eigen", "full")
    template = (Path(__file__).resolve().parents[1] / "paper" / "paper.tex").read_text()
    assert "n.i." not in template  # every "n.i." of a caption comes from a macro


def test_costs_give_one_figure_per_method_with_its_clock():
    """Section 10 quoted "modal solver 0.002 s/point" against the table's
    0.00562 (two rows of one method, two definitions), labelled LIGGGHTS'
    wall time "CPU", and typed "the bisection by far the slowest". One row
    per method, its clock named, the text printed from that row."""
    from fiberdt.presentation.paper import cost_ranking
    from fiberdt.presentation.tables import costs_table, tex_number
    from fiberdt.study.method_costs import method_costs

    sample = pd.DataFrame({"n_particles": [100, 100], "cpu_modal_s": [0.002, 0.003], "cpu_dense_s": [1.0, 1.02]})
    liggghts = pd.DataFrame(
        {"youngs_modulus": [1e9, 2e9], "beta": 1.0, "velocity": 1.0, "geometry": "head_on", "damping_mass": "full"}
        | {"wall_s": [0.9, 1.06], "runs": [5, 5]}
    )
    history = '[{"dt":2e-06,"stable":true,"steps":8001,"reason":"stable"}]'
    blind = liggghts.iloc[:1].assign(wall_s=3.0, runs=18, verdict_history=history)
    bonds = {"composite bond": liggghts, "fork's bond": liggghts.assign(wall_s=[2.0, 2.2])}
    blinds = {"composite bond": blind, "fork's bond": blind.assign(wall_s=6.0)}

    def costs_of(bonds, blinds):
        """The cost table of these LIGGGHTS bonds beside the same eigen and 3D costs."""
        return method_costs(pd.DataFrame({"cpu_time": [30.0]}), 5400, sample, pd.DataFrame({"cpu_time": [170.0]}), 5400, bonds, blinds)

    costs = costs_of(bonds, blinds)
    assert costs.method.is_unique
    # one figure per method: the eigen jobs' benchmark (job start-up included) was a second modal-solver row
    assert costs.method.str.contains("modal solver").sum() == 1 and not costs.method.str.contains("DOE jobs \\(modal").any()
    # every bond its rows: the first bond's as the text quotes them, the others by name (the fork's were missing)
    fork = costs[costs.method.str.startswith("LIGGGHTS, fork's bond, ")].set_index("method")
    assert list(fork.index) == [
        f"LIGGGHTS, fork's bond, {r}" for r in ("bracketed start", "bracketed start, blind-sample points", "blind start")
    ]
    assert fork.seconds_per_point.tolist() == pytest.approx([2.1, 2.0, 6.0])
    # the blind start's first guess as the runs took it (was typed: "(1e-6 s)")
    # ... and the criterion it was judged by (the bracketed start's is another)
    blind_detail = costs[costs.method == "LIGGGHTS, blind start"].detail.iloc[0]
    assert blind_detail.startswith("first guess 2e-06 s, total kinetic energy as the criterion; ")
    assert "crashed" not in blind_detail
    # the crashed runs it restarted the worker for are part of its wall time: said where there are any
    crashed = costs_of(bonds, {"fork's bond": blind.assign(worker_restarts=3)})
    assert (
        "; 3 runs crashed the worker (each restarted, its run unstable); "
        in crashed.set_index("method").detail["LIGGGHTS, fork's bond, blind start"]
    )
    # the blind sample's points are counted as the paper counts them (per convention), not as rows
    both = pd.concat([blind, blind.assign(damping_mass="effective")], ignore_index=True)
    twice = costs_of({"composite bond": liggghts}, {"composite bond": both})
    assert (twice.detail.str.contains("1 DOE points x 2 conventions")).sum() == 2
    assert set(costs[costs.method.str.startswith("LIGGGHTS")].clock) == {"wall"}
    assert set(costs[~costs.method.str.startswith("LIGGGHTS")].clock) == {"CPU"}
    config = validate_config({"eigen": {"particles": [10], "schemes": ["vv"]}, "fiber3d": {"enabled": False}})
    data = PaperData(study=Study(config), alpha=alpha_table([]), published=pd.DataFrame(columns=ALPHA_COLUMNS), costs=costs)
    macros = macros_of(numbers(data))
    # the energy criterion's tolerance in LaTeX too (the text printed "more than 1e-06 (relative)")
    assert macros["LiggghtsKeTolerance"] == "$1\\times 10^{-6}$"
    tex = costs_table(costs)
    assert "CPU per point" not in tex
    # seconds with LaTeX exponents (the table printed 5.29e+03)
    assert not re.search(r"\de[+-]\d", tex), tex
    for total in costs.seconds_total:
        assert tex_number(total, 3) in tex
    assert any("\\times 10^{3}" in tex_number(total, 3) for total in costs.seconds_total)
    for macro, method in (
        ("CostModal", "eigen, modal solver"),
        ("CostDense", "eigen, dense solver"),
        ("CostLiggghts", "LIGGGHTS, bracketed start"),
        # the blind start's own points, bracketed: the like-for-like figure the text sets beside the blind start's
        ("CostLiggghtsSample", "LIGGGHTS, bracketed start, blind-sample points"),
    ):
        printed = tex_number(costs[costs.method == method].seconds_per_point.iloc[0], 3)
        assert macros[macro] == printed and printed in tex
    # the text prints a cost as the table does: "0.17 s" stood beside the table's 0.170
    from fiberdt.presentation.tables import cost_seconds

    assert cost_seconds(0.17004) == "0.170" and cost_seconds(0.98) == "0.98"
    assert macros["CostModal"] == "0.0025" and macros["CostLiggghts"] == "0.98"
    # one ranking per clock: CPU and wall times ranked in one list compared what differs
    ranking = macros["CostRanking"]
    assert ranking == cost_ranking(costs)
    cpu, wall = ranking.split(". By wall time: ")
    assert cpu.startswith("by CPU time: ") and cpu.index("dense solver") < cpu.index("modal solver")
    assert "LIGGGHTS" not in cpu and "solver" not in wall
    assert wall.index("LIGGGHTS, blind start") < wall.index("LIGGGHTS, bracketed start ")
    assert macros["CostSampleN"] == "100"  # the chain the solver sample times (the text says so)


def test_the_fork_verdict_says_where_it_is_unsafe():
    """ "Unsafe at 87 %" was 13 of 15 N values, a property of the grid: the
    text says for which N the fork's step is unsafe and where it is safe."""
    from fiberdt.presentation.paper import fork_verdict_phrase

    counts = [2, 3, 5, 8, 11, 100, math.inf]
    rows = pd.DataFrame(
        [{"n_particles": n, "beta": b, "safe": n < 5, "fork_over_exact": 0.9 if n < 5 else 1.05} for n in counts for b in (1.0, 10.0)]
    )
    phrase = fork_verdict_phrase(rows)
    assert phrase == ("unsafe at every damped point for $N \\ge 5$ (the infinite fiber included), safe at every one for $N$ = 2 and 3")
    rows.loc[(rows.n_particles == 8) & (rows.beta == 1.0), "safe"] = True
    assert fork_verdict_phrase(rows) == (
        "unsafe at every damped point for $N$ = 5, 11, 100 and infinite, unsafe at 1 of 2 for $N$ = 8, safe at every one for $N$ = 2 and 3"
    )


def test_the_published_liggghts_value_not_reproduced_is_said_plainly():
    """No pipeline measurement gives 2.93: the text says so, with the range
    per convention, before the nearest value."""
    from fiberdt.presentation.paper import liggghts_reproduction

    rows = []
    for dm, ref, base in (("full", "dt_guo", 3.9), ("effective", "sqrt_me_k", 2.6)):
        rows.append(
            {"method": "liggghts", "published_alpha": 2.93, "damping_mass": dm, "reference_step": ref}
            | {"alpha_liggghts_head_on": base, "alpha_liggghts_crosswise": base + 0.05, "alpha_liggghts_oblique": base + 0.04}
        )
    table = pd.DataFrame(rows)
    text = liggghts_reproduction(table)
    assert text.startswith("No LIGGGHTS measurement of this pipeline reproduces the published 2.93")
    assert "3.9000--3.9500 (full mass" in text and "2.6000--2.6500 (effective mass" in text
    table.loc[1, "alpha_liggghts_oblique"] = 2.9304
    assert liggghts_reproduction(table).startswith("The published 2.93 is reproduced by LIGGGHTS oblique (effective mass")


def test_the_published_verlet_value_names_every_map_that_gives_it():
    """2.82 at N = 100: the closure (full mass) and the exact map with the
    effective mass both give 2.8205; the text names both."""
    from fiberdt.presentation.paper import published_matches

    table = pd.concat(
        [
            alpha_table([("eigen", "vv_paper", 100, 2.8205), ("eigen", "vv", 100, 3.99)]),
            alpha_table([("eigen", "vv", 100, 2.8205), ("eigen", "vv_paper", 100, 1.99)], damping_mass="effective"),
        ],
        ignore_index=True,
    )
    text = published_matches(table, 2.82, 100)
    assert "VV closure with the full damping mass" in text and "VV exact with the effective damping mass" in text
    assert text.count("2.8205") == 2 and "poor fit" not in text
    # a match whose fit misses the steps says so (VV exact, full mass against sqrt(Me/K): centered R^2 0.907)
    table.loc[(table.scheme == "vv") & (table.damping_mass == "effective"), "adj_r2_centered"] = 0.907
    assert "VV exact with the effective damping mass against $\\Delta t_{\\mathrm{Guo}}$ (2.8205, a poor fit: centered $R^2$ 0.907)" in (
        published_matches(table, 2.82, 100)
    )


def test_the_build_refuses_an_overfull_box_above_a_few_points():
    """The Hertz formula ran 23.5 pt into the margin and the build passed."""
    from fiberdt.presentation.latex_log import layout_errors, overfull_boxes

    log = (
        "Overfull \\hbox (23.49564pt too wide) in paragraph at lines 58--64\n"
        "[]\\OT1/cmr/m/n/10.95 The Rayleigh step\n"
        "Overfull \\hbox (0.8pt too wide) in paragraph at lines 70--71\n"
        "Underfull \\hbox (badness 10000) in paragraph at lines 80--81\n"
    )
    assert overfull_boxes(log) == [(23.49564, "in paragraph at lines 58--64"), (0.8, "in paragraph at lines 70--71")]
    assert layout_errors(log) == ["overfull box 23.5 pt in paragraph at lines 58--64"]
    assert layout_errors("Underfull \\hbox (badness 10000)\n") == []


def test_tables_are_never_shrunk_and_floats_stay_in_their_sections(repo):
    """Tables 5 and 7 were shrunk to about 5 pt (adjustbox max width);
    floats fell after the bibliography."""
    import re

    tex = (repo / "paper" / "paper.tex").read_text()
    assert "adjustbox" not in tex and "resizebox" not in tex and "\\scalebox" not in tex
    assert "\\documentclass[11pt" in tex  # \scriptsize is 8 pt in an 11 pt paper
    tables = re.findall(r"\\begin\{table\}\[[^]]*\]\\centering\\(\w+)", tex)
    assert tables and set(tables) <= {"scriptsize", "footnotesize", "small"}
    assert "\\errmessage{generated table" in tex
    assert "\\usepackage[section]{placeins}" in tex
    build = (repo / "workflow" / "scripts" / "build_paper.py").read_text()
    assert "layout_errors(" in build


def test_the_wide_tables_are_split_or_wrapped_to_fit_at_8pt():
    """Tables 5 (published, 14 columns) and 7 (costs, long text cells) were
    shrunk to about 5 pt; the published table is now two tabulars (models;
    LIGGGHTS geometries) and the costs' text columns wrap."""
    import re

    from fiberdt.presentation.paper import published_table
    from fiberdt.presentation.tables import costs_table

    row = {"method": "liggghts", "system": "x", "n_particles": 11, "published_alpha": 2.93, "damping_mass": "full"}
    row |= {"reference_step": "dt_guo", "convention_source": "inferred", "published_convention": True}
    row |= {f"alpha_{c}": 3.0 for c in ("axial", "fiber3d_guo", "fiber3d_composite")}
    measured = {f"alpha_liggghts_{b}{g}": v for b, v in (("", 2.5), ("fork_", 2.75)) for g in ("head_on", "crosswise", "oblique")}
    eigen = row | {"method": "eigen"} | dict.fromkeys(measured, np.nan)
    tex = published_table(pd.DataFrame([row | measured, eigen]))
    inner = re.findall(r"\\begin\{tabular\}\{([a-z]+)\}", tex)
    # the measurements: a row per bond and convention, a column per geometry (12 columns had made it 626 pt wide)
    assert inner == ["lrrlllrrr", "llllrrr"]
    assert tex.count("3D Guo") == 1 and "3D guo" not in tex and tex.count("crosswise") == 1
    lines = [line for line in tex.splitlines() if line.startswith(("composite bond", "fork's bond"))]
    cells = [c.strip() for c in lines[0].removesuffix("\\\\").split("&")]
    assert cells == ["composite bond", "full", r"$\Delta t_{\mathrm{Guo}}$", "inferred", "2.500", "2.500", "2.500"]
    assert lines[1].startswith("fork's bond") and lines[1].count("2.750") == 3 and len(lines) == 2
    costs = pd.DataFrame(
        [
            {"method": "eigen, modal solver", "detail": "a long description " * 4, "points": 10, "clock": "CPU"}
            | {"seconds_per_point": 0.002, "seconds_total": 0.02, "runs_per_point": np.nan, "source": "measured sample"}
        ]
    )
    assert "\\begin{tabular}{p{2.3cm}p{3.6cm}rlrrrp{1.9cm}}" in costs_table(costs)


def test_coinciding_residual_series_stay_visible():
    """Fig. 7: the schemes' residuals nearly coincide (the smoke study hid
    VV closure and VV exact under later series); each series is dodged."""
    table = residual_table([("vv", 500, 0.002), ("vv_paper", 500, 0.002), ("euler", 500, 0.002)])
    fig = figures.residuals({("eigen", "axial", s, 500): table for s in ("euler", "vv_paper", "vv")})
    assert figures.legend_problems(fig) == {}
    plt.close(fig)


def _verdict_rows(model, formula, damping_mass, ratios, modes=None):
    """Verdict rows at N = 5 and 11, beta = 0 and the betas of ``ratios``."""
    rows = []
    for n in (5, 11):
        case = {"model": model, "formula": formula, "damping_mass": damping_mass, "n_particles": n}
        rows.append(case | {"beta": 0.0, "formula_over_exact": 0.7})
        for i, ratio in enumerate(ratios):
            mode = modes[i] if modes else "axial"
            rows.append(case | {"beta": 10.0 * (i + 1), "formula_over_exact": ratio, "binding_mode": mode})
    frame = pd.DataFrame(rows)
    frame["safe"] = frame.formula_over_exact <= 1.0
    return frame


def test_the_fork_conclusion_follows_each_models_verdict():
    from fiberdt.presentation.paper import fork_conclusion, fork_convention, fork_other_convention

    fork = pd.concat(
        [
            _verdict_rows("fork", "getmindt", "effective", [0.6, 0.68]),
            _verdict_rows("fork", "examples", "effective", [0.8, 0.91]),
            _verdict_rows("guo", "getmindt", "effective", [0.98, 1.057], modes=["bending", "bending"]),
            _verdict_rows("guo", "examples", "effective", [1.3, 1.41], modes=["bending", "bending"]),
            _verdict_rows("fork", "getmindt", "full", [0.9, 0.96]),
            _verdict_rows("guo", "getmindt", "full", [1.2, 1.49]),
        ]
    )
    assert fork_convention(fork) == "effective"
    text = fork_conclusion(fork, "effective")
    own, guo, why = text.split(". ")[:3]
    assert (
        "fork's own bond" in own
        and "\\texttt{getMinDt} is safe at every damped point (at most 0.680 times" in own
        and "step is safe at every damped point (at most 0.910 times" in own
    )
    # where it is unsafe by N, not a share of the points (a property of the grid of N)
    assert "Guo's bond" in guo and "unsafe at 1 of 2 for $N$ = 5, unsafe at 1 of 2 for $N$ = 11; at worst it is 1.06 times" in guo
    assert "of the damped points" not in text
    assert why.startswith("The verdicts differ by one term") and "100\\,\\% of these points for Guo's bond and at 0\\,\\%" in text
    # both unsafe: no sentence on why they differ
    unsafe = fork.copy()
    unsafe.loc[unsafe.model == "fork", "formula_over_exact"] *= 2
    unsafe["safe"] = unsafe.formula_over_exact <= 1
    assert "differ" not in fork_conclusion(unsafe, "effective")
    # the other convention where it turns a verdict of the fork's bond: full-mass decks' steps unsafe
    assert "-mass dashpots, for the fork's own bond" not in text
    turned = pd.concat([fork, _verdict_rows("fork", "examples", "full", [1.1, 1.29])])
    assert fork_conclusion(turned, "effective").endswith(
        "With full-mass dashpots, for the fork's own bond the example decks' step is unsafe at every damped point "
        "for $N$ = 5 and 11; at worst it is 1.29 times the exact step."
    )
    other = fork_other_convention(fork, "effective")
    assert other == "With full-mass dashpots: \\texttt{getMinDt} at most 0.960 (the fork's bond) and 1.49 (Guo's) times the exact step."
    assert fork_convention(fork[fork.damping_mass == "full"]) == "full" and fork_convention(None) is None


def test_the_fork_table_is_the_verdict_rows():
    from fiberdt.presentation.paper import fork_table

    fork = pd.concat([_verdict_rows("guo", "getmindt", "full", [0.98, 1.057]), _verdict_rows("fork", "examples", "full", [0.8, 0.91])])
    lines = [line for line in fork_table(fork).splitlines() if "&" in line and "bond" not in line]
    # the fork's bond first, then Guo's; undamped max, damped min and max, unsafe share
    assert lines == [
        "fork's & examples & full & 0.700 & 0.800 & 0.910 & 0 \\\\",
        "Guo's & getMinDt & full & 0.700 & 0.980 & 1.057 & 50 \\\\",
    ]


def test_where_bending_binds_is_said_from_the_levels():
    from fiberdt.presentation.paper import binding_betas_phrase

    betas = [0.0, 10.0, 20.0, 30.0, 40.0]
    assert binding_betas_phrase(betas, [10.0, 20.0, 30.0, 40.0]) == "from $\\beta = 10$ on"
    assert binding_betas_phrase(betas, betas) == "at every $\\beta$ of the DOE"
    assert binding_betas_phrase(betas, []) == "at no $\\beta$ of the DOE"
    assert binding_betas_phrase(betas, [0.0]) == "at $\\beta$ = 0 only"
    assert binding_betas_phrase(betas, [0.0, 10.0, 30.0, 40.0]) == "at 4 of 5 $\\beta$ levels, from 0 to 40"


def test_an_at_most_bound_is_rounded_up():
    """The default study's free fiber: 3.04e-16 printed "at most 3e-16"."""
    from fiberdt.presentation.paper import rounded_up, within_percent

    assert rounded_up(3.0444e-16, 2) == pytest.approx(3.1e-16) and rounded_up(3e-16, 2) == pytest.approx(3e-16)
    assert rounded_up(0.68101, 3) == pytest.approx(0.682) and rounded_up(0.681, 3) == pytest.approx(0.681)
    assert within_percent([1.0119, 0.99]) == "1.2" and within_percent([1.0]) == "0"


def test_the_free_fiber_and_fork_example_sentences_follow_their_tables():
    from fiberdt.presentation.paper import fork_examples_sentence, free_fiber_sentence

    rows = []
    for model, momentum in (("fork", -2e-6), ("guo", 1e-21), ("composite", -3e-22)):
        for beta, spin in ((10.0, -0.5), (100.0, -4.0)):
            rows.append(
                {"model": model, "damping_mass": "effective", "n_particles": 11, "beta": beta, "shear_angle": 1e-3}
                | {"angular_momentum": momentum * beta, "predicted": momentum * beta * (1 + 1e-7) if model == "fork" else 0.0}
                | {"spin_per_guo_step": spin if model == "fork" else 0.0, "spin_energy_ratio": beta / 2 if model == "fork" else 0.0}
            )
    text = free_fiber_sentence(pd.DataFrame(rows))
    assert text.startswith("With effective-mass dashpots (the fork's convention; every number of this paragraph")
    full_only = free_fiber_sentence(pd.DataFrame(rows).assign(damping_mass="full"))
    assert full_only.startswith("With full-mass dashpots (the study has no run in the fork's, effective mass;")
    assert "a free fiber of 11 spheres keeps zero angular momentum with Guo's bond and the LIGGGHTS (composite) bond" in text
    assert "(at most $5\\times 10^{-16}$ of the fork's largest)" in text and "up to 4 times that angle" in text and "$\\beta = 100$" in text
    assert "as the closed form $g^T C x_0$ says ($g$ a small rigid rotation of the fiber, $C$ its damping matrix, " in text
    assert "$x_0$ the released state; to $1.0\\times 10^{-7}$, relative)" in text and "effective damping mass" in text
    assert "is 5 to 50 times the strain energy" in text and text.endswith("the dashpots do work on the fiber")
    decks = pd.DataFrame(
        [
            {"example": "cantilever_beam", "status": "judged", "script_over_exact": 0.91, "script_over_guo": 1.41},
            {"example": "box", "status": "judged", "script_over_exact": 0.69, "script_over_guo": 0.75},
            {"example": "drum", "status": "nonlinear bond damping", "script_over_exact": math.nan, "script_over_guo": math.nan},
        ]
    )
    text = fork_examples_sentence(decks)
    assert text.startswith("Of the fork's 3 example decks, 2 build fibers the linear model judges (the other 1: nonlinear bond damping)")
    assert "under the fork's bond every deck's step is stable (at most 0.910 times the exact step, cantilever beam)" in text
    assert "under Guo's bond 1 of 2 decks' steps are unstable (at most 1.41 times the exact step, cantilever beam)" in text


def test_the_decks_table_is_its_rows_under_both_bonds():
    """fork_examples.tex: one line per judged deck with its ratio (above 1:
    unsafe) and binding family under the fork's bond and under Guo's, from
    the table."""
    from fiberdt.presentation.paper import fork_examples_table

    decks = pd.DataFrame(
        [
            {"example": "beam", "n_particles": 54, "ends": "clamped_one", "beta": 50.0, "dt_script": 2e-7, "dt_exact": 2.2e-7}
            | {"script_over_exact": 0.907, "safe": True, "binding_mode": "axial", "script_over_guo": 1.408}
            | {"safe_guo": False, "binding_mode_guo": "bending", "status": "judged"},
            {"example": "drum", "n_particles": 20, "ends": "free", "beta": 1.0, "dt_script": 1e-7, "status": "nonlinear bond damping"},
        ]
    )
    tex = fork_examples_table(decks)
    header = next(line for line in tex.splitlines() if line.startswith("deck"))
    assert "Guo ratio" in header and "Guo binds" in header
    body = [line for line in tex.splitlines() if line.startswith(("beam", "drum"))]
    assert len(body) == 1
    cells = [c.strip() for c in body[0].removesuffix("\\\\").split("&")]
    assert cells[1:3] == ["54", "one clamped"] and cells[5:] == ["0.907", "axial", "1.408", "bending"]
    # a deck on support rods is judged free (the rods push only): the table says so (it printed "supported")
    supported = fork_examples_table(decks.assign(ends="supported"))
    assert "free (rods left out)" in supported and "& supported &" not in supported


def test_each_candidate_convention_is_read_with_its_fits_r2(repo):
    """The LIGGGHTS value's candidates, each with the fork's 3D alpha and the
    R^2 of the LIGGGHTS fits in it; fits far below 0.999 make a weak candidate."""
    from fiberdt.presentation.paper import candidate_conventions_sentence, nearest_to_published, weak_candidates
    from fiberdt.study.reconciliation import read_published

    study = Study(validate_config({}))
    published = read_published(repo / "config" / "published_values.csv")
    rows = []
    for reference, r2 in (("sqrt_me_k", 0.998), ("dt_guo", 0.91)):
        fits = alpha_table([("liggghts", "vv", 11, 2.5), ("liggghts_fork", "vv", 11, 2.6)], reference, "effective")
        rows.append(fits.assign(adj_r2_centered=r2, system="oblique"))
        rows.append(
            alpha_table([("fiber3d", "vv", 11, 3.1 if reference == "dt_guo" else 2.2)], reference, "effective").assign(system="fork")
        )
    alpha = pd.concat(rows, ignore_index=True)
    compared = reconciliation(published, alpha, ["effective"], ["oblique"], liggghts_methods=("liggghts", "liggghts_fork"))
    # the undamped points are why a convention's fits are weak: the text says so from the DOE
    undamped = pd.DataFrame({"beta": [0.0, 0.0, 50.0], "damping_mass": "effective", "dt_crit": [1.4, 1.38, 0.01]})
    undamped = undamped.assign(dt_guo=1.0, dt_sqrt_me_k=1.0 / np.sqrt(2.0))
    data = PaperData(study=study, alpha=alpha, published=published, reconciliation=compared, bond_does={"composite": undamped})
    text = candidate_conventions_sentence(data)
    first, second = text.split(": ", 1)[1].split("; ")
    assert first.startswith("effective mass against $\\sqrt{M_e/K}$ (its getMinDt, dashpots with Me)")
    assert "the fork's 3D fiber 2.2000" in first and "$R^2$ 0.998 beside the published 0.999" in first and "weak" not in first
    assert second.startswith("effective mass against $\\Delta t_{\\mathrm{Guo}}$ (its example decks' step")
    assert "the fork's 3D fiber 3.1000" in second and "$R^2$ 0.910 beside the published 0.999, a weak candidate" in second
    assert second.endswith(
        ": at $\\beta = 0$ the measured step is 1.38--1.40 times $\\Delta t_{\\mathrm{Guo}}$, where the formula gives 1, "
        "so the published $R^2$ rules it out if the study's fit held its undamped points, as this design's does"
    )
    assert "nearest" not in text  # the nearest values are the next sentence's, each with its convention
    # the nearest of all lay in the weak candidate and read as the answer: each candidate's nearest, weak said
    nearest = nearest_to_published(compared, "liggghts", weak_candidates(data))
    assert "is the 3D fiber with the fork's bond with the effective damping mass against $\\Delta t_{\\mathrm{Guo}}$, 3.1000" in nearest
    assert "(+5.8\\,\\%, a weak candidate convention)" in nearest
    assert nearest.endswith(
        "; in the other candidate convention the nearest is LIGGGHTS oblique with the fork's bond 2.6000 (-11.3\\,\\%) "
        "with the effective damping mass against $\\sqrt{M_e/K}$."
    )
    # the paper says that no measurement reproduces the value before any nearest one
    template = (Path(__file__).resolve().parents[1] / "paper" / "paper.tex").read_text()
    assert template.index("\\PubReproducedLiggghts") < template.index("\\PubLiggghtsCandidates") < template.index("\\PubNearestLiggghts")


def test_dodged_series_are_inside_the_axes():
    """Series drawn beside each other (an offset transform) count in the
    axes' limits: matplotlib's autoscaling left them out and the rules
    figure showed an empty beta range of -0.05 .. 0.05."""
    curves = pd.DataFrame(
        [
            {"rule": rule, "model": "guo", "damping_mass": "full", "beta": beta, "worst_ratio": ratio * (1 + beta)}
            for rule, ratio in (("rayleigh", 3.0), ("guo", 0.5))
            for beta in (0.0, 50.0, 200.0)
        ]
    )
    fig = figures.time_step_rules(curves)
    ax = fig.axes[0]
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    assert x0 <= 0.0 and x1 >= 200.0 and y0 <= 0.5 and y1 >= 3.0 * 201
    plt.close(fig)


def test_many_dodged_series_stay_near_their_data():
    """Seventeen rules drawn beside each other spread at most DODGE_SPAN
    points in all: a fixed step per series drew a beta = 0 marker near 25."""
    fig, ax = plt.subplots()
    offsets = [figures._dodged(ax, k, 17).transform((0.0, 0.0))[0] - ax.transData.transform((0.0, 0.0))[0] for k in range(17)]
    spread_points = (max(offsets) - min(offsets)) * 72.0 / fig.dpi
    assert spread_points == pytest.approx(figures.DODGE_SPAN)
    few = [figures._dodged(ax, k, 3).transform((0.0, 0.0))[0] for k in range(3)]
    assert (few[1] - few[0]) * 72.0 / fig.dpi == pytest.approx(figures.DODGE)  # few series keep the full step
    plt.close(fig)


def test_a_published_value_without_its_n_gets_no_verdict():
    """A study without the published N (the smoke study) says so instead of
    'no scheme gives 2.82' or 'no measurement reproduces 2.93'."""
    from fiberdt.presentation.paper import liggghts_reproduction, published_matches

    alpha = alpha_table([("eigen", "vv_paper", 20, 2.8)])
    assert published_matches(alpha, 2.82, 100) == "this study fits no eigen chain of $N = 100$"
    rows = pd.DataFrame(
        [{"method": "liggghts", "published_alpha": 2.93, "n_particles": 11, "damping_mass": "full", "reference_step": "dt_guo"}]
    ).assign(alpha_liggghts_head_on=math.nan)
    assert liggghts_reproduction(rows) == "No LIGGGHTS fiber of this study has the published value's 11 spheres"


def test_the_euler_conclusion_follows_each_bond_models_tables():
    """Euler equals Verlet on Guo's bond but not on the fork's (whose Euler
    step falls with bending binding): the conclusion says each from its rows,
    not 'Euler gives the same step' for every fiber."""
    from fiberdt.presentation.paper import euler_conclusion

    betas = [0.0, 10.0, 100.0]
    vv = pd.DataFrame({"youngs_modulus": 1e9, "beta": betas, "dt_crit": [1e-6, 1e-8, 1e-9], "binding_mode": "bending"})
    guo = vv.assign(dt_crit=vv.dt_crit * 1.0003)
    fork = vv.assign(dt_crit=[0.0, 2e-10, 1e-9], binding_mode=["axial", "bending", "axial"])
    tables = {("guo", "vv", 500): vv, ("guo", "euler", 500): guo, ("fork", "vv", 500): vv, ("fork", "euler", 500): fork}
    text = euler_conclusion(tables, 500)
    assert text.startswith("On the 3D fibers of Guo's bond at $N = 500$ damped Euler's step is 1.0003 times exact Verlet's")
    assert "with the fork's bond Euler's step falls to 0.02 times Verlet's at $N = 500$ (bending binds it at 1 of 2 damped points" in text
    assert euler_conclusion({("guo", "vv", 500): vv}, 500) == ""
    assert text.endswith("damped points, its long waves hardly damped).")  # no convention in the tables: none said
    # the tables' one damping convention is named (the fork's ratio is 0.0233 with full mass, 0.0117 with effective)
    full = {key: frame.assign(damping_mass="full") for key, frame in tables.items()}
    assert euler_conclusion(full, 500).endswith("its long waves hardly damped) (damping mass full).")


def test_the_undamped_liggghts_steps_are_given_per_impact_velocity():
    """At beta = 0 the measured step falls short of the prediction at the fast
    impact only: said per velocity, not as a non-monotone verdict."""
    from fiberdt.presentation.paper import undamped_by_velocity

    undamped = pd.DataFrame(
        {"velocity": [1.0, 1.0, 100.0, 100.0], "dt_crit": [0.9994, 0.9994, 0.894, 0.975], "dt_predicted": [1.0, 1.0, 1.0, 1.0]}
    )
    assert undamped_by_velocity(undamped) == "0.999 at 1\\,m/s and 0.894--0.975 at 100\\,m/s"


def test_the_text_refers_to_every_figure_and_table(repo):
    """A float the text never cites (Figs. 1, 2 and 7 and the LIGGGHTS alpha
    table were not) leaves the reader to guess what it supports."""
    tex = (repo / "paper" / "paper.tex").read_text()
    labels = set(re.findall(r"\\label\{((?:fig|tab):[^}]+)\}", tex))
    cited = set(re.findall(r"\\ref\{((?:fig|tab):[^}]+)\}", tex))
    assert labels and labels <= cited, sorted(labels - cited)


@pytest.mark.parametrize("geometry", ["head_on", "crosswise", "oblique"])
def test_open_and_filled_liggghts_markers_look_different(geometry):
    """Open (lowest velocity) and filled markers of one geometry: the open
    one inks at most 0.8 of the filled one's footprint. The oblique collision's
    filled plus ("P") inked 0.97 open at 3 pt: the two velocities looked alike."""
    style = figures.GEOMETRY_STYLE[geometry]
    fig, ax = plt.subplots()
    rows = pd.DataFrame([{"geometry": geometry, "velocity": v, "beta": 1.0, "dt_crit": 1e-8} for v in (1.0, 100.0)])
    figures._liggghts_points(ax, rows, "beta")
    fig.draw_without_rendering()
    drawn = {line.get_fillstyle(): figures._Drawn(ax, line, k) for k, line in enumerate(ax.get_lines())}
    assert drawn.keys() == {"none", "full"} and style["marker"] == drawn["full"].line.get_marker()
    assert len(drawn["none"].footprint()) <= 0.8 * len(drawn["full"].footprint())
    plt.close(fig)


def test_the_bisections_cost_is_given_per_bond():
    """'5.1 runs per point, 13897 runs for 2700 points' was the composite
    bond's DOE alone; the fork's DOE (13764 runs) went unmentioned."""
    from fiberdt.presentation.paper import runs_by_bond

    does = {"composite": pd.DataFrame({"runs": [5, 6, 5, 5]}), "fork": pd.DataFrame({"runs": [5, 5, 4]})}
    assert runs_by_bond(does) == (
        "5.2 runs per point with the composite bond (21 runs for 4 points) and 4.7 with the fork's bond (14 for 3)"
    )


def test_fits_the_model_does_not_describe_are_named():
    """Table 2 gave the fork's Euler fit at N = 100 as 3.9951 [3.981, 4.009]
    with a centered R^2 of 0.386 and no word of warning."""
    from fiberdt.presentation.paper import poor_fits

    rows = []
    for scheme, n, r2, identified in (("euler", 100, 0.385661, True), ("euler", 500, -59.5, False), ("vv", 100, 0.9999, True)):
        rows.append(
            {c: 0.5 for c in ALPHA_COLUMNS}
            | {"method": "fiber3d", "system": "fork", "scheme": scheme, "n_particles": n, "damping_mass": "full"}
            | {"reference_step": "dt_guo", "fit": "linearized", "adj_r2_centered": r2, "identifiable": identified}
        )
    text = poor_fits(pd.DataFrame(rows), "fiber3d", "full")
    assert "(the fork's bond under Euler at $N = 100$: 0.386)" in text and "500" not in text and "VV exact" not in text
    assert poor_fits(pd.DataFrame(rows), "fiber3d", "effective") == ""


def test_the_bisection_history_title_is_in_symbols():
    """It read "E = 5.5 GPa, beta = 100, v = 1 m/s (full)": ASCII beta and a raw key."""
    row = pd.Series({"geometry": "head_on", "youngs_modulus": 5.5e9, "beta": 100.0, "velocity": 1.0, "damping_mass": "full"})
    title = figures.history_title(row)
    assert title == "head-on: $E$ = 5.5 GPa, $\\beta$ = 100, $v$ = 1 m/s\n(full damping mass)"


def test_the_velocity_effect_is_given_per_bond():
    """ "Up to 10.5 % at beta = 0" was the composite bond's; the fork's bond
    reached 19.3 %. Each bond's spread comes from its own DOE."""
    from fiberdt.study.velocity_effect import velocity_effect

    study = Study(validate_config({}))
    does = {}
    for bond, undamped in (("composite", 0.105), ("fork", 0.193)):
        rows = []
        for beta, change in ((0.0, undamped), (50.0, 0.004)):
            for velocity, factor in ((1.0, 1.0), (100.0, 1.0 - change)):
                rows.append({"youngs_modulus": 1e9, "beta": beta, "geometry": "oblique", "damping_mass": "full"} | {"velocity": velocity})
                rows[-1] |= {"dt_crit": 1e-7 * factor, "dt_predicted": 1e-7, "dt_axial": 1.1e-7, "dt_guo": 1e-7, "bond": bond}
        frame = pd.DataFrame(rows)
        filler = {"runs": 5, "steps": 1000, "wall_s": 1.0, "verdict_history": "[]", "start": "bracketed", "worker_restarts": 0}
        filler |= {"predicted_mode": "axial", "dt_sqrt_me_k": 1e-7, "cpu_s": 1.0, "dt_unstable": 1.01e-7}
        does[bond] = frame.assign(**filler, dt_ratio=frame.dt_crit / frame.dt_guo)
    data = PaperData(
        study=study,
        alpha=alpha_table([]),
        published=pd.DataFrame(columns=ALPHA_COLUMNS),
        liggghts=does["composite"],
        velocity_effect=velocity_effect(does["composite"]),
        bond_does=does,
    )
    macros = macros_of(numbers(data))
    assert macros["VelocityMaxUndamped"] == macros["VelocityMaxUndampedComposite"] == "10.5"
    assert macros["VelocityMaxUndampedFork"] == "19.3" and macros["VelocityMaxDampedFork"] == "0.4"
    template = (Path(__file__).resolve().parents[1] / "paper" / "paper.tex").read_text()
    assert "the step of \\LiggghtsFirstBond{} differs by at most \\VelocityMaxDamped" in template
    assert "\\VelocityMaxUndampedFork" in template


def test_a_figure_legend_fits_the_figure():
    """Fig. 1's legend grew past both edges of the figure with one long
    entry and the saved PNG cut it: the legend takes fewer columns, and a
    legend wider than the figure is a legend problem."""
    fig, ax = plt.subplots(figsize=(3.0, 2.0), layout="constrained")
    for k in range(6):
        ax.plot([0, 1], [k, k], color=f"C{k}", label=f"legend entry number {k}")
    fig.legend(loc="outside lower center", ncol=3)
    assert figures.LEGEND_BOX in figures.legend_problems(fig)
    plt.close(fig)
    fig, ax = plt.subplots(figsize=(3.0, 2.0), layout="constrained")
    for k in range(6):
        ax.plot([0, 1], [k, k], color=f"C{k}", label=f"legend entry number {k}")
    figures._legend_below(fig, ax, ncol=3)
    assert len(fig.legends) == 1 and fig.legends[0]._ncols < 3
    assert figures.LEGEND_BOX not in figures.legend_problems(fig)
    plt.close(fig)


def test_an_axis_label_past_the_figure_edge_is_found():
    """Fig. 6's y label ran past the figure's top and printed "... log beyo"."""
    effect = pd.DataFrame(
        [
            {"youngs_modulus": 1e9, "beta": beta, "geometry": g, "damping_mass": "full", "velocity_ref": 1.0, "velocity": 100.0}
            | {"dt_ref": 1e-7, "dt": 1e-7 * (1 + d), "percent_difference": 100 * d}
            for beta, d in ((0.0, -0.105), (50.0, 0.004), (100.0, -0.002))
            for g in ("head_on", "crosswise", "oblique")
        ]
    )
    fig = figures.velocity_effect(effect)
    assert figures.CUT_TEXT not in figures.legend_problems(fig)
    fig.axes[0].set_ylabel("difference of $\\Delta t_c$ (%; linear within $\\pm$1, log beyond)")  # the old label
    assert figures.CUT_TEXT in figures.legend_problems(fig)
    plt.close(fig)


def test_the_paper_cites_in_brackets():
    """With numeric citations \\citealp prints a bare number ("40 % for
    fewer; 2)"): the paper cites with \\citep or \\citet only."""
    template = (Path(__file__).resolve().parents[1] / "paper" / "paper.tex").read_text()
    assert not re.search(r"\\\\cite(alp|alt|num)\\b", template)
