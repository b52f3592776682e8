"""The ``fiberdt`` command and the Python API, every output against
independent values: closed forms of the axial chain and the published
formulas, direct numerical stepping of a small 3D fiber, and the fork's
formula typed from its source."""

from __future__ import annotations

import doctest
import json
import math
import subprocess
import sys

import numpy as np
import pytest
from stepping import growth_rate

from fiberdt.cli import main
from fiberdt.physics.bonds import BondTerms
from fiberdt.physics.fiber import Fiber
from fiberdt.physics.fiber3d import DOFS, assemble, mass_scaled
from fiberdt.physics.material import Material
from fiberdt.physics.timestep import FITTED_ALPHA, STEP_KEYS, critical_time_step, fitted_alphas

GLASS = dict(youngs="5e9", radius="1e-3", density="2500")
R, RHO, NU, E = 1e-3, 2500.0, 0.3, 5e9


def run(*args, capsys=None):
    code = main([str(a) for a in args])
    out = capsys.readouterr() if capsys else None
    return code, out


def timestep_json(capsys, **options):
    args = ["timestep", "--json"]
    for key, value in {**GLASS, **options}.items():
        args += [f"--{key.replace('_', '-')}", value]
    code, out = run(*args, capsys=capsys)
    assert code == 0
    data = json.loads(out.out)
    return {**data["inputs"], **data["result"]}


def test_json_has_every_key_and_the_published_formulas(capsys):
    glass = [word for key, value in GLASS.items() for word in (f"--{key}", value)]
    code, out = run("timestep", "--json", *glass, "--beta", 10, "--spheres", 11, capsys=capsys)
    assert code == 0
    nested = json.loads(out.out)
    assert list(nested) == ["inputs", "bond_model", "safety", "alpha", "warnings", "result", "rules"]
    assert list(nested["result"]) == [*STEP_KEYS, "binding_mode", "unstable_reason", "note"]
    assert (nested["bond_model"], nested["safety"], nested["warnings"]) == ("guo", 0.9, [])
    data = timestep_json(capsys, beta=10, spheres=11)
    mass = 4 / 3 * math.pi * R**3 * RHO
    shear = E / (2 * (1 + NU))
    assert data["dt_rayleigh"] == pytest.approx(math.pi * R * math.sqrt(RHO / shear) / (0.1631 * NU + 0.8766), rel=1e-12)
    e_eff = E / (2 * (1 - NU**2))
    assert data["dt_hertz"] == pytest.approx(2.87 * ((mass / 2) ** 2 / (R / 2 * e_eff**2 * 1.0)) ** 0.2, rel=1e-12)
    assert data["dt_guo"] == pytest.approx(0.8165 * 2 * R * math.sqrt(RHO / E), rel=1e-4)
    assert data["dt_recommended"] == pytest.approx(0.9 * data["dt_exact"], rel=1e-15)
    assert (data["model"], data["scheme"], data["damping_mass"], data["spheres"]) == ("fiber3d", "vv", "full", 11)


def test_the_fork_formula_typed_from_its_source(capsys):
    """bond_gran.cpp, getMinDt: sqrt(Me / K) / (1.0 + 2.93 * damp), Me = m1 m2 / (m1 + m2), K = Sn A / l."""
    data = timestep_json(capsys, beta=10, spheres=11)
    m = 4 / 3 * math.pi * R**3 * RHO
    me = m * m / (m + m)
    k = E * math.pi * R**2 / (2 * R)
    assert data["dt_fork"] == pytest.approx(math.sqrt(me / k) / (1.0 + 2.93 * 10), rel=1e-12)


@pytest.mark.parametrize("damping_mass", ["full", "effective"])
def test_axial_model_is_the_chains_closed_form(capsys, damping_mass):
    data = timestep_json(capsys, beta=3, spheres=20, model="axial", damping_mass=damping_mass)
    w = math.sqrt(E / (2 * R) * math.pi * R**2 / (4 / 3 * math.pi * R**3 * RHO))
    mu = 4 * np.sin(np.arange(1, 20) * np.pi / 40) ** 2
    zeta = 3 * math.sqrt(1.0 if damping_mass == "full" else 0.5) * np.sqrt(mu)
    expected = np.min(2 * (np.sqrt(1 + zeta**2) - zeta) / (w * np.sqrt(mu)))
    assert data["dt_exact"] == pytest.approx(expected, rel=1e-12)
    assert data["binding_mode"] == "axial"


@pytest.mark.parametrize("scheme", ["vv", "euler", "vv_paper"])
def test_the_exact_step_of_a_small_3d_fiber_by_direct_stepping(scheme):
    """Stable at 0.99 x the reported step, unstable at 1.01 x, stepping all 6N
    degrees of freedom of the assembled fiber."""
    fiber = Fiber(Material(R, RHO, NU), E, 1.5, "effective", 4)
    step = critical_time_step(fiber, scheme=scheme)
    k, c = mass_scaled(*assemble(BondTerms.guo(fiber), 4, DOFS))
    w, b = -k.dense(), -c.dense()
    assert growth_rate(scheme, w, b, 0.99 * step.dt_exact) <= 1 + 1e-9
    assert growth_rate(scheme, w, b, 1.01 * step.dt_exact) > 1 + 1e-4
    assert step.binding_mode in ("axial", "twist", "bending")


def test_without_spheres_the_infinite_fiber_bounds_every_length(capsys):
    infinite = timestep_json(capsys, beta=10)
    assert infinite["spheres"] is None
    for n in (2, 11, 200):
        assert infinite["dt_exact"] <= timestep_json(capsys, beta=10, spheres=n)["dt_exact"] * (1 + 1e-12)


def test_huge_fibers_take_the_infinite_bound(capsys):
    huge = timestep_json(capsys, beta=10, spheres=1000000)
    infinite = timestep_json(capsys, beta=10)
    assert huge["dt_exact"] == infinite["dt_exact"]


def test_fitted_step_uses_the_shipped_alpha(capsys):
    rows = fitted_alphas()
    assert rows, f"{FITTED_ALPHA} is missing: run `make package-alpha`"
    data = timestep_json(capsys, beta=10, spheres=11)
    alpha = next(
        float(r["alpha"])
        for r in rows
        if (r["model"], r["scheme"], r["damping_mass"], r["n_particles"]) == ("fiber3d_guo", "vv", "full", "11")
    )
    assert data["dt_fitted"] == pytest.approx(data["dt_guo"] / (1 + alpha * 10), rel=1e-12)


def test_the_shipped_alpha_is_the_pipelines_fit(maps):
    """Recompute two shipped rows from the library at the default DOE."""
    from fiberdt.study.config import validate_config
    from fiberdt.study.eigen_doe import eigen_doe
    from fiberdt.study.fiber3d_doe import fiber3d_doe
    from fiberdt.study.plan import Study
    from fiberdt.study.regression import fit_linearized

    rows = {(r["model"], r["scheme"], r["damping_mass"], float(r["n_particles"])): float(r["alpha"]) for r in fitted_alphas()}
    betas = Study(validate_config({})).betas
    material = Material(R, RHO, NU)
    infinite = fiber3d_doe(maps["vv"], material, None, "full", [1e9], betas)
    assert rows["fiber3d_guo", "vv", "full", math.inf] == pytest.approx(fit_linearized(infinite.beta, infinite.dt_ratio).alpha, rel=1e-9)
    chain = eigen_doe(maps["euler"], material, 500, "effective", [1e9], betas, hertz_velocity=100.0)
    assert rows["axial", "euler", "effective", 500] == pytest.approx(fit_linearized(chain.beta, chain.dt_ratio).alpha, rel=1e-9)


def test_sweep_writes_one_row_per_point(capsys):
    code, out = run("sweep", "--youngs", "1e9:1e10:3", "--radius", R, "--density", RHO, "--beta", "0:200:5", "--spheres", 11, capsys=capsys)
    assert code == 0
    lines = out.out.strip().splitlines()
    assert lines[0].split(",")[:3] == ["youngs_modulus", "beta", "dt_rayleigh"]
    assert len(lines) == 1 + 15
    ratios = {}
    for line in lines[1:]:
        cells = line.split(",")
        beta, exact, guo = float(cells[1]), float(cells[7]), float(cells[4])
        ratios.setdefault(beta, set()).add(round(exact / guo, 10))
    assert all(len(v) == 1 for v in ratios.values())  # dt / dt_Guo does not depend on E


@pytest.mark.parametrize("suffix", [".yaml", ".json"])
def test_check_exits_zero_when_stable_and_one_when_not(tmp_path, capsys, suffix):
    exact = critical_time_step(Fiber(Material(R, RHO, NU), E, 10.0, "full", 11)).dt_exact
    for factor, expected in ((0.95, 0), (1.05, 1)):
        data = {**{k: float(v) for k, v in GLASS.items()}, "beta": 10.0, "spheres": 11, "dt": factor * exact}
        path = tmp_path / f"fiber{suffix}"
        path.write_text(json.dumps(data))
        code, out = run("check", path, capsys=capsys)
        assert code == expected
        assert ("unstable" in out.out) == (expected == 1) and "bending" in out.out


BAD = [
    (["--beta", "nan"], "--beta"),
    (["--beta", "inf"], "--beta"),
    (["--beta", "-1"], "--beta"),
    (["--youngs", "1e308"], "--youngs"),
    (["--youngs=-5e9"], "--youngs"),
    (["--youngs", "0"], "--youngs"),
    (["--radius", "abc"], "--radius"),
    (["--spheres", "1"], "--spheres"),
    (["--spheres", "1.5"], "--spheres"),
    (["--spheres", "nan"], "--spheres"),
    (["--scheme", "rk4"], "--scheme"),
    (["--model", "beam"], "--model"),
    (["--bond", "glue"], "--bond"),
    (["--damping-mass", "half"], "--damping-mass"),
    (["--safety", "1.5"], "--safety"),
    (["--poisson", "0.5"], "--poisson"),
    (["--velocity", "0"], "--velocity"),
]


@pytest.mark.parametrize(("extra", "option"), BAD)
def test_bad_values_name_the_option_and_exit_2(extra, option):
    args = [sys.executable, "-m", "fiberdt", "timestep", "--youngs", "5e9", "--radius", "1e-3", "--density", "2500", "--beta", "1"]
    result = subprocess.run([*args, *extra], capture_output=True, text=True)
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and option in lines[0], result.stderr
    assert "Traceback" not in result.stderr


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("youngs: 5.0e+9\nyoungs: 6.0e+9\n", "duplicate key"),
        ("base: &b 1.0\nyoungs: *b\n", "aliases"),
        ("youngs: 5.0e+9\n", "missing key"),
        ("youngs: 5.0e+9\nradius: 1.0e-3\ndensity: 2500\nbeta: 1\ndt: 0\n", "dt must be"),
        ("youngs: 5.0e+9\nradius: 1.0e-3\ndensity: 2500\nbeta: 1\ndt: 1.0e-9\ncolour: red\n", "unknown key"),
    ],
)
def test_check_refuses_bad_files_with_exit_2(tmp_path, capsys, text, message):
    path = tmp_path / "fiber.yaml"
    path.write_text(text)
    with pytest.raises(SystemExit) as stop:
        main(["check", "--json", str(path)])
    assert stop.value.code == 2
    assert message in capsys.readouterr().err


def test_the_command_line_path_imports_no_sympy():
    argv = ["timestep", "--youngs", "5e9", "--radius", "1e-3", "--density", "2500", "--beta", "1", "--spheres", "50"]
    program = f"import sys; from fiberdt.cli import main; main({argv!r}); print('sympy' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", program], capture_output=True, text=True, check=True).stdout
    assert out.strip().splitlines()[-1] == "False"


def test_a_short_fiber_s_step_imports_no_scipy_linalg():
    """The light path of ``fiberdt timestep`` (issue 18's 0.3 s): a fiber up
    to the dense order factors with numpy's LAPACK, so importing
    ``scipy.linalg`` (0.2 s, most of a run) is never paid."""
    argv = ["timestep", "--youngs", "5e9", "--radius", "1e-3", "--density", "2500", "--beta", "10", "--spheres", "11"]
    program = (
        f"import sys; from fiberdt.cli import main; main({argv!r}); "
        "print(sorted(m for m in sys.modules if m.split('.')[:2] == ['scipy', 'linalg'] or m in ('numpy.random', 'numpy.ma')))"
    )
    out = subprocess.run([sys.executable, "-c", program], capture_output=True, text=True, check=True).stdout
    assert out.strip().splitlines()[-1] == "[]"


def test_console_script_and_module_agree():
    args = ["timestep", "--youngs", "5e9", "--radius", "1e-3", "--density", "2500", "--beta", "2", "--json"]
    script = subprocess.run(
        [str(__import__("pathlib").Path(sys.executable).parent / "fiberdt"), *args], capture_output=True, text=True, check=True
    )
    module = subprocess.run([sys.executable, "-m", "fiberdt", *args], capture_output=True, text=True, check=True)
    assert json.loads(script.stdout) == json.loads(module.stdout)


def test_the_worked_examples_run(repo):
    import fiberdt.physics.timestep

    module = doctest.testmod(fiberdt.physics.timestep)
    readme = doctest.testfile(str(repo / "README.md"), module_relative=False)
    assert module.attempted >= 3 and module.failed == 0
    assert readme.attempted >= 3 and readme.failed == 0
