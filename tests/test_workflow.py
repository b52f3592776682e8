"""The smoke study end to end through Snakemake, in a scratch copy."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from workflow_helpers import SMOKE, planned_jobs, snakemake

from fiberdt.liggghts.experiments import VALIDATION_COLUMNS
from fiberdt.study.alphas import ALPHA_COLUMNS
from fiberdt.study.config import load_config

pytestmark = [pytest.mark.slow, pytest.mark.liggghts]


def test_smoke_study_builds_the_eigen_results(smoke_run):
    config = load_config(smoke_run / "config" / "smoke.yaml")
    table = pd.read_csv(smoke_run / "results" / "tables" / "alpha_eigen.csv")
    assert list(table.columns) == ALPHA_COLUMNS
    cases = len(config["eigen"]["schemes"]) * len(config["eigen"]["particles"]) * 2
    assert len(table) == 2 * 2 * cases  # two fits, two reference steps
    assert set(table.fit) == {"linearized", "nonlinear"}
    assert set(table.reference_step) == {"dt_guo", "sqrt_me_k"}
    for name in ("alpha_eigen.tex", "alpha_eigen.md"):
        assert (smoke_run / "results" / "tables" / name).stat().st_size > 0
    provenance = (smoke_run / "results" / "provenance.yaml").read_text()
    assert "config_sha256" in provenance and "statsmodels" in provenance
    for rule in ("derive", "eigen_doe", "fiber3d_doe", "fiber3d_sweep", "fit", "alpha_table", "liggghts_shard", "liggghts_validation"):
        assert any((smoke_run / "results" / "logs").rglob(f"{rule}*")), rule
        assert any((smoke_run / "results" / "benchmarks").rglob(f"{rule}*")), rule


def vv_closed_form(zeta):
    """docs/method.md, section 5: omega dt_c = 2 (sqrt(1 + zeta^2) - zeta), rationalised."""
    return 2 / (np.sqrt(1 + zeta**2) + zeta)


def test_eigen_csv_matches_the_closed_forms(smoke_run):
    """The workflow's numbers against formulas typed here from the method
    description, not against the library function the rule called."""
    config = load_config(smoke_run / "config" / "smoke.yaml")
    r, rho, nu = (config["material"][k] for k in ("radius", "density", "poisson"))
    n = 20
    for damping_mass, dashpot_ratio in (("full", 1.0), ("effective", 0.5)):
        frame = pd.read_csv(smoke_run / "results" / "eigen" / damping_mass / f"vv_n{n}.csv")
        assert len(frame) == 3 * 5
        e = frame.youngs_modulus.to_numpy()
        mass = 4 / 3 * np.pi * r**3 * rho
        w = np.sqrt(e / (2 * r) * np.pi * r**2 / mass)
        np.testing.assert_allclose(frame.dt_guo, 0.8165 * 2 * r * np.sqrt(rho / e), rtol=1e-4)
        mu = 4 * np.sin(np.arange(1, n) * np.pi / (2 * n)) ** 2
        for (_, row), wi in zip(frame.iterrows(), w, strict=True):
            zeta = row.beta * np.sqrt(dashpot_ratio) * np.sqrt(mu)
            expected = np.min(vv_closed_form(zeta) / (wi * np.sqrt(mu)))
            assert row.dt_crit == pytest.approx(expected, rel=1e-12)
        # Hertz at the study's largest impact velocity (the smallest step)
        v_max = max(config["liggghts"]["velocities"])
        e_eff = e / (2 * (1 - nu**2))
        hertz = 2.87 * ((mass / 2) ** 2 / (r / 2 * e_eff**2 * v_max)) ** 0.2
        np.testing.assert_allclose(frame.dt_hertz, hertz, rtol=1e-12)
        shear = e / (2 * (1 + nu))
        np.testing.assert_allclose(frame.dt_rayleigh, np.pi * r * np.sqrt(rho / shear) / (0.1631 * nu + 0.8766), rtol=1e-12)
        # dt / dt_Guo does not depend on E (docs/method.md, section 6)
        spread = frame.groupby("beta").dt_ratio.agg(lambda x: x.max() / x.min() - 1)
        assert spread.max() < 1e-12


def test_alpha_table_holds_the_fits_of_the_eigen_csv(smoke_run):
    frame = pd.read_csv(smoke_run / "results" / "eigen" / "effective" / "vv_paper_n20.csv")
    table = pd.read_csv(smoke_run / "results" / "tables" / "alpha_eigen.csv")
    rows = table[(table.scheme == "vv_paper") & (table.n_particles == 20) & (table.damping_mass == "effective")]
    beta, ratio = frame.beta.to_numpy(), frame.dt_ratio.to_numpy()
    keep = ratio > 0
    # the linearised fit in closed form: alpha = sum(beta y) / sum(beta^2), y = 1/ratio - 1
    y = 1 / ratio[keep] - 1
    alpha = float(beta[keep] @ y / (beta[keep] @ beta[keep]))
    assert rows[rows.fit == "linearized"].alpha.iloc[0] == pytest.approx(alpha, rel=1e-12)
    assert set(rows.fit) == {"linearized", "nonlinear"}


def test_smoke_study_builds_the_liggghts_results(smoke_run):
    config = load_config(smoke_run / "config" / "smoke.yaml")
    doe = pd.read_csv(smoke_run / "results" / "liggghts" / "composite" / "doe.csv")
    geometries = config["liggghts"]["geometries"]
    points = 3 * 5 * len(config["liggghts"]["velocities"]) * len(geometries) * 2  # E x beta x v x geometry x convention
    assert len(doe) == points
    assert set(doe.geometry) == set(geometries)
    for column in ("youngs_modulus", "beta", "velocity", "geometry", "dt_crit", "dt_guo", "runs", "steps", "wall_s", "verdict_history"):
        assert column in doe.columns
    assert (doe.dt_crit > 0).all() and (doe.runs >= 3).all()
    assert not doe.duplicated(["youngs_modulus", "beta", "velocity", "geometry", "damping_mass"]).any()
    # at beta > 0 every geometry measures its 3D prediction (short runs: within the detector's bias)
    damped = doe[doe.beta > 0]
    assert (damped.dt_crit / damped.dt_predicted).between(0.98, 1.05).all()
    table = pd.read_csv(smoke_run / "results" / "tables" / "alpha_liggghts.csv")
    assert list(table.columns) == ALPHA_COLUMNS
    assert set(table.method) == {"liggghts"} and set(table.damping_mass) == {"full", "effective"}
    assert set(table.system) == set(geometries)
    effect = pd.read_csv(smoke_run / "results" / "liggghts" / "composite" / "velocity_effect.csv")
    assert len(effect) == points // 2
    validation = pd.read_csv(smoke_run / "results" / "liggghts" / "composite" / "chain_validation.csv")
    assert list(validation.columns) == VALIDATION_COLUMNS
    assert (validation.rel_error.abs() < 0.02).all()
    log = (smoke_run / "results" / "logs" / "liggghts_shard" / "composite" / "full" / "shard0of2.log").read_text()
    # shard 0 of 2 holds every velocity and geometry of fibers 0, 2, 4, ... of the 3 x 5 (E, beta)
    per_fiber = len(config["liggghts"]["velocities"]) * len(geometries)
    assert log.count("INFO fiberdt: point ") == len(range(0, 3 * 5, 2)) * per_fiber


def test_smoke_study_builds_the_3d_fiber_and_the_comparisons(smoke_run):
    results = smoke_run / "results"
    frame = pd.read_csv(results / "fiber3d" / "composite" / "effective" / "vv_n20.csv")
    assert list(frame.columns[:7]) == ["youngs_modulus", "beta", "dt_crit", "dt_guo", "dt_ratio", "dt_axial", "binding_mode"]
    assert len(frame) == 15 and set(frame.binding_mode) <= {"axial", "twist", "bending"}
    assert (frame.dt_crit <= frame.dt_axial * (1 + 1e-12)).all()
    sweep = pd.read_csv(results / "fiber3d" / "guo" / "full" / "vv_sweep.csv")
    assert sorted(sweep.n_particles.unique()) == [2, 5, 50, math.inf]  # inf: the infinite fiber
    assert (results / "fiber3d" / "guo" / "full" / "vv_sweep.csv").read_text().count(",inf,") == 5  # its 5 betas
    table = pd.read_csv(results / "tables" / "alpha_fiber3d.csv")
    assert set(table.method) == {"fiber3d"} and set(table.system) == {"guo", "composite", "fork"}
    comparison = pd.read_csv(results / "tables" / "published_comparison.csv")
    assert {"published_alpha", "convention_source", "alpha_axial", "alpha_fiber3d_guo", "alpha_liggghts_oblique"} <= set(comparison.columns)
    # one candidate convention per published value, two for the LIGGGHTS value
    assert comparison.published_convention.sum() == 4
    fork = pd.read_csv(results / "tables" / "fork_verdict.csv")
    assert {"model", "formula", "formula_over_exact", "safe"} <= set(fork.columns)
    assert set(fork.model) == {"fork", "guo"} and set(fork.formula) == {"getmindt", "examples"}
    costs = pd.read_csv(results / "tables" / "method_costs.csv")
    assert {"eigen, modal solver", "eigen, dense solver", "LIGGGHTS, bracketed start", "LIGGGHTS, blind start"} <= set(costs.method)
    detector = pd.read_csv(results / "liggghts" / "composite" / "detector.csv")
    assert set(detector.case) == {"chain", "crosswise collision", "oblique collision"}


def test_rerun_does_nothing(smoke_run):
    result = snakemake(smoke_run, *SMOKE, "-n")
    assert "Nothing to be done" in result.stdout + result.stderr


def test_new_particle_count_recomputes_only_that_count(smoke_copy):
    extra = smoke_copy / "config" / "more.yaml"
    study = (smoke_copy / "config" / "smoke.yaml").read_text()
    extra.write_text(study.replace("eigen:\n  particles: [5, 20]", "eigen:\n  particles: [5, 20, 7]"))
    jobs = planned_jobs(snakemake(smoke_copy, "--configfile", str(extra), "-n"))
    assert jobs["eigen_doe"] == 6  # 3 schemes x 2 damping conventions, N = 7 only
    assert jobs["fit"] == 1  # the axial chain's fit (every damping convention) holds every (scheme, N)
    assert "derive" not in jobs and "liggghts_shard" not in jobs and "fiber3d_doe" not in jobs


def test_bad_config_fails_with_the_key_and_keeps_results(smoke_copy):
    table = smoke_copy / "results" / "tables" / "alpha_eigen.csv"
    before = table.read_bytes(), table.stat().st_mtime_ns
    bad = smoke_copy / "config" / "bad.yaml"
    bad.write_text("eigen:\n  particles: [1, 20]\n")
    result = snakemake(smoke_copy, *SMOKE, "--configfile", str(bad), check=False)
    assert result.returncode != 0
    errors = [line for line in result.stderr.splitlines() if line.startswith("error:")]
    assert errors == ["error: config key eigen.particles[0]: 1 is less than the minimum of 2"]
    assert (table.read_bytes(), table.stat().st_mtime_ns) == before


def test_lint_and_format_are_clean(smoke_run):
    import subprocess
    import sys

    lint = snakemake(smoke_run, "--lint", check=False)
    assert lint.returncode == 0, lint.stdout + lint.stderr
    fmt = subprocess.run(
        [sys.executable, "-m", "snakefmt", "--check", "Snakefile", "workflow"],
        cwd=smoke_run,
        capture_output=True,
        text=True,
    )
    assert fmt.returncode == 0, fmt.stdout + fmt.stderr


def test_slurm_profile_plans_the_study(smoke_run):
    result = snakemake(smoke_run, "--profile", "workflow/profiles/slurm", "-n", check=False)
    assert result.returncode == 0, result.stdout + result.stderr
    assert planned_jobs(result)["eigen_doe"] == 3 * 4 * 2  # default study: schemes x N x conventions
