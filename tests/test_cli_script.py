"""``fiberdt check`` on LIGGGHTS input scripts: the formula evaluator
against Python's arithmetic and LIGGGHTS' rules, scripts in the author's
fork's syntax (written here from the facts of its examples: a clamped beam
on a lattice in a cylinder, a three-point bend, multisphere templates), and
this project's decks for Debian's LIGGGHTS read back into the fiber that
wrote them."""

from __future__ import annotations

import json
import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis_profiles import examples

from fiberdt import Fiber, Material, critical_time_step
from fiberdt.cli import main
from fiberdt.cli.evaluator import FormulaError, evaluate, parse_number
from fiberdt.cli.script import SCRIPT_BONDS, ScriptError, read_script
from fiberdt.liggghts.deck import Case, write_case
from fiberdt.physics.bonds import BOND_MODELS

# -- the evaluator -------------------------------------------------------------------


@pytest.mark.parametrize(
    ("formula", "value"),
    [
        ("1+2*3", 7.0),
        ("(1+2)*3", 9.0),
        ("2^3^2", 64.0),  # left to right, as LIGGGHTS
        ("-2^2", 4.0),  # unary minus binds tighter than ^
        ("2^-1", 0.5),
        ("7%3", 1.0),
        ("-7%3", -1.0),  # fmod
        ("1<2 && 3>=3", 1.0),
        ("1==2 || 2!=2", 0.0),
        ("!0", 1.0),
        ("sqrt(16)+abs(-2)+exp(0)+ln(1)+log(100)", 9.0),
        ("atan2(1,1)*4", math.pi),
        ("round(2.5)+round(-2.5)+floor(1.7)+ceil(1.2)", 3.0 - 2.0 + 1.0 + 2.0),
        ("PI", math.pi),
        ("1.0e+9/2.83E-3", 1.0e9 / 2.83e-3),
        (".5*4.", 2.0),
    ],
)
def test_formulas_as_liggghts_evaluates_them(formula, value):
    assert evaluate(formula, {}.__getitem__) == pytest.approx(value, rel=1e-15, abs=1e-15)


@pytest.mark.parametrize(
    ("formula", "message"),
    [
        ("1/0", "divide by 0"),
        ("1%0", "modulo 0"),
        ("2^0", "power by 0"),
        ("sqrt(-1)", "square root of a negative"),
        ("ln(0)", "log of a zero"),
        ("asin(2)", "arcsin"),
        ("c_ke+1", "computes and fixes"),
        ("step*2", "thermo keyword"),
        ("random(0,1,5)", "needs a running simulation"),
        ("v_x[2]", "per-atom"),
        ("frobnicate(1)", "unknown function"),
        ("atan2(1)", "takes 2 arguments"),
        ("1+", "ends too early"),
        ("(1", "ends too early"),
        ("1 2", "unexpected"),
        ("1e999*1", "overflow"),
        ("", "empty"),
        ("__import__('os')", "cannot read"),
        ("__import__(1)", "unknown function"),
        ("1;2", "cannot read"),
    ],
)
def test_what_the_evaluator_refuses(formula, message):
    with pytest.raises(FormulaError, match=message):
        evaluate(formula, {"x": 1.0}.__getitem__)


def test_variables_are_looked_up_by_name():
    seen = []

    def variable(name):
        seen.append(name)
        return {"a": 2.0, "b_c": 3.0}[name]

    assert evaluate("v_a*v_b_c+v_a", variable) == 8.0
    assert seen == ["a", "b_c", "a"]


# trees of + - * / over small integers: the evaluator against Python's own arithmetic


def _combine(left, op, right):
    (a, x), (b, y) = left, right
    if op == "/" and y == 0:
        return left
    value = {"+": lambda: x + y, "-": lambda: x - y, "*": lambda: x * y, "/": lambda: x / y}[op]()
    return f"({a}{op}{b})", value


TREES = st.recursive(
    st.integers(min_value=0, max_value=99).map(lambda n: (str(n), float(n))),
    lambda inner: st.builds(_combine, inner, st.sampled_from("+-*/"), inner),
    max_leaves=20,
)


@settings(max_examples=examples(300), deadline=None)
@given(TREES)
def test_random_formulas_agree_with_python(tree):
    text, value = tree
    assert evaluate(text, {}.__getitem__) == value


@pytest.mark.parametrize(("text", "value"), [("1", 1.0), ("-2.5e-3", -2.5e-3), ("+.5", 0.5), ("1.0E+09", 1e9)])
def test_command_arguments_are_plain_numbers(text, value):
    assert parse_number(text) == value


@pytest.mark.parametrize("text", ["1+1", "v_a", "", "nan", "inf", "1e999", "0x10", "1_000"])
def test_command_arguments_that_are_not_numbers(text):
    assert parse_number(text) is None


# -- the author's fork's syntax -----------------------------------------------------------

# A clamped beam of bonded spheres on a lattice, in the fork's syntax. The
# facts are those of the fork's cantilever examples (docs: /work/notes are not
# cited here): 2.83 mm spheres, a cylinder of 0.150 m, linear damping style 1.
BEAM = """\
# clamped beam, fork syntax
variable sphere_d equal 2.83e-3
variable beta equal 50.0     # bond damping
variable rho equal 420
variable E_contact equal 1.0e9
variable E_bond equal 1.0e9
variable nu equal 0.3
variable R equal 0.5*${sphere_d}
variable G_bond equal ${E_bond}/(2.0*(1.0+${nu}))
variable r2 equal ${R}*${R}
variable r3 equal ${r2}*${R}
variable K equal ${E_bond}*PI*${r2}/${sphere_d}
variable m equal 4.0*PI*${r3}*${rho}/3.0
variable w equal sqrt($K/$m)
variable dt equal 0.95/((1.0+2.9392*${beta})*$w)
units si
atom_style hybrid granular bond/gran n_bondtypes 1 bonds_per_atom 6
boundary f f f
region domain block -0.01 0.16 -0.01 0.01 -0.02 0.01 units box
create_box 1 domain
fix m1 all property/global youngsModulus peratomtype ${E_contact}
fix m2 all property/global poissonsRatio peratomtype ${nu}
bond_style gran
bond_coeff 1 1.0 0.0 ${E_bond} ${G_bond} 1 ${beta} 0 1.0e32
lattice sc ${sphere_d}
region fiber cylinder x 0.0 0.0 ${R} 0.0 0.150 units box
create_atoms 1 region fiber
set group all density ${rho} diameter ${sphere_d}
fix bonds all bond/create/gran 1 1 1 $(1.001*v_sphere_d) 1 6
timestep ${dt}
run 1
"""


def beam_step(beta=50.0, rho=420.0, e=1.0e9, d=2.83e-3) -> float:
    """The beam's dt as its formula gives it (the oracle, typed here)."""
    r = d / 2
    k = e * math.pi * r**2 / d
    m = 4.0 * math.pi * r**3 * rho / 3.0
    return 0.95 / ((1.0 + 2.9392 * beta) * math.sqrt(k / m))


def write(tmp_path, text, name="in.liggghts"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_the_beam_reads_as_written(tmp_path):
    fiber = read_script(write(tmp_path, BEAM))
    values = {key: value.value for key, value in fiber.values.items()}
    assert fiber.syntax == "fork" and fiber.bond == SCRIPT_BONDS["fork"] == "fork"
    assert values["youngs"] == 1.0e9 and values["contact_youngs"] == 1.0e9
    assert values["beta"] == 50.0 and values["bond_radius_ratio"] == 1.0
    assert values["radius"] == pytest.approx(1.415e-3, rel=1e-15) and values["density"] == 420.0
    assert values["poisson"] == pytest.approx(0.3, rel=1e-12) and values["contact_poisson"] == 0.3
    assert values["damping_mass"] == "effective"
    # x_i = i d within [0, 0.150], both ends included: 53 d = 0.14999 m, so 54 spheres
    assert values["spheres"] == 54
    assert [t.value for t in fiber.timesteps] == [pytest.approx(beam_step(), rel=1e-13)]


def test_every_value_says_its_line(tmp_path):
    fiber = read_script(write(tmp_path, BEAM))
    lines = BEAM.splitlines()
    for key, line_text in (("youngs", "bond_coeff"), ("beta", "bond_coeff"), ("radius", "set group"), ("contact_youngs", "youngsModulus")):
        value = fiber.values[key]
        assert line_text in lines[value.line.number - 1], key
    beta = fiber.values["beta"]
    assert [(name, line.number) for name, line in beta.via] == [("beta", 3)]
    (step,) = fiber.timesteps
    assert step.line.number == 30 and [(n, line.number) for n, line in step.via] == [("dt", 15)]
    assert step.source() == "line 30 of in.liggghts (timestep): ${dt} from line 15"


def test_check_of_a_fork_script_uses_the_fork_bond(tmp_path, capsys):
    path = write(tmp_path, BEAM)
    code = main(["check", str(path), "--json"])
    data = json.loads(capsys.readouterr().out)
    assert data["bond_model"] == "fork" and data["inputs"]["damping_mass"] == "effective"
    fiber = Fiber(Material(1.415e-3, 420.0, 0.3), 1e9, 50.0, "effective", 54)
    exact = critical_time_step(fiber, bond="fork").dt_exact
    assert data["result"]["dt_exact"] == pytest.approx(exact, rel=1e-9)
    assert code == (0 if beam_step() <= exact else 1)


@pytest.mark.parametrize("bond", BOND_MODELS)
def test_check_of_the_beam_against_the_api(tmp_path, capsys, bond):
    """The verdict and margin are those of critical_time_step for the fiber the script describes."""
    path = write(tmp_path, BEAM)
    code = main(["check", str(path), "--json", "--bond", bond])
    data = json.loads(capsys.readouterr().out)
    fiber = Fiber(Material(1.415e-3, 420.0, 0.3), 1e9, 50.0, "effective", 54)
    exact = critical_time_step(fiber, bond=bond).dt_exact
    assert data["result"]["dt_exact"] == pytest.approx(exact, rel=1e-9)
    (verdict,) = data["result"]["timesteps"]
    assert verdict["margin"] == pytest.approx(exact / beam_step() - 1, rel=1e-9)
    assert code == (0 if beam_step() <= exact else 1) == (0 if verdict["stable"] else 1)
    assert data["file"]["values"]["spheres"]["value"] == 54


@pytest.mark.parametrize(("factor", "code"), [(0.99, 0), (1.01, 1)])
def test_dt_beside_the_critical_step(tmp_path, factor, code):
    fiber = Fiber(Material(1.415e-3, 420.0, 0.3), 1e9, 50.0, "effective", 54)
    exact = critical_time_step(fiber).dt_exact
    assert main(["check", str(write(tmp_path, BEAM)), "--bond", "guo", "--dt", repr(factor * exact)]) == code


# A three-point bend: a lattice block in lattice units, parameters in an
# included file, one overridden from the command line as liggghts -var does.
BEND = """\
units si
include params.in
variable d index 2.83e-3
variable G equal ${E}/(2*(1+${nu}))
bond_style gran
lattice sc ${d}
region box block 0 30 -1 1 -1 1
create_box 1 box
region rod block -0.1 19.1 -0.1 0.1 -0.1 0.1
create_atoms 1 region rod
set type 1 density ${rho} &
    diameter ${d}
fix m1 all property/global youngsModulus peratomtype 1e7 180e9
fix m2 all property/global poissonsRatio peratomtype 0.3 0.25
bond_coeff * 1.0 0.0 ${E} ${G} 1 ${beta} 0 1.05
label again
if "${beta} > 1" then "print big"
timestep 5e-6
jump SELF again
"""
PARAMS = "variable beta index 0.5\nvariable rho equal 1000\nvariable E equal 1.0e7\nvariable nu equal 0.3\n"


def test_includes_lattice_units_continuations_and_var(tmp_path):
    write(tmp_path, PARAMS, "params.in")
    fiber = read_script(write(tmp_path, BEND), {"beta": "2.0"})
    values = {key: value.value for key, value in fiber.values.items()}
    assert values["beta"] == 2.0  # --var wins over the index variable of the include
    assert fiber.values["beta"].via == (("beta", None),)
    assert values["spheres"] == 20 and values["density"] == 1000.0 and values["radius"] == 2.83e-3 / 2
    assert values["contact_youngs"] == 1e7 and values["contact_poisson"] == 0.3  # the fiber's type, 1
    assert fiber.values["density"].line.number == 11  # a continued command keeps its first line
    assert any("`jump` not followed" in note for note in fiber.notes)
    assert any("`if` not followed" in note for note in fiber.notes)
    assert read_script(tmp_path / "in.liggghts").values["beta"].value == 0.5


TEMPLATE = """\
units si
bond_style gran
fix pts all particletemplate/multiplespheres 15485863 atom_type 1 density constant 2500 nspheres 21 ntry 1000000 &
    spheres file fiber.txt scale 1.0 bonded yes
fix m1 all property/global youngsModulus peratomtype 1.4e7
set group all diameter 2.83e-3
bond_coeff 1 1.0 0.0 1.4e7 5.384615385e6 0 0.0 0 1.0e32
timestep 1.0e-6
"""


def test_a_multisphere_template_gives_the_spheres_and_no_damping(tmp_path):
    fiber = read_script(write(tmp_path, TEMPLATE))
    values = {key: value.value for key, value in fiber.values.items()}
    assert values["spheres"] == 21 and values["density"] == 2500.0 and values["beta"] == 0.0
    assert values["poisson"] == pytest.approx(1.4e7 / (2 * 5.384615385e6) - 1, rel=1e-15)


def test_no_spheres_found_means_the_infinite_fiber(tmp_path, capsys):
    text = TEMPLATE.replace("nspheres 21", "nspheresX 21")
    code = main(["check", str(write(tmp_path, text)), "--bond", "guo"])
    out = capsys.readouterr().out
    assert "spheres            any length (the infinite fiber's bound): none found; give --spheres" in out
    assert code == 0
    assert main(["check", str(tmp_path / "in.liggghts"), "--bond", "guo", "--spheres", "21", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["inputs"]["spheres"] == 21


@pytest.mark.parametrize(
    ("edit", "line", "message"),
    [
        (("1 ${beta} 0 1.0e32", "2 0.0 ${beta} 0.0 0 1.0e32"), 24, "non-linear damping"),
        (("bond_coeff 1 1.0 0.0", "bond_coeff 1 1.0 0.2"), 24, "hollow bond"),
        (("bond_coeff 1 1.0 0.0", "bond_coeff 1 0.0 0.0"), 24, "ro must be greater than ri"),
        (("1 ${beta} 0 1.0e32", "7 ${beta} 0 1.0e32"), 24, "damping style 7"),
        (("${dt}", "${dtt}"), 30, "variable dtt is not defined"),
        # an equal-style variable is evaluated where it is substituted: w's
        # formula (line 14) where dt is defined (line 15), as LIGGGHTS does
        (("sqrt($K/$m)", "sqrt(c_ke/$m)"), 15, "computes and fixes"),
        (("sqrt($K/$m)", "sqrt(-$K/$m)"), 15, "square root of a negative"),
        (("4.0*PI*", "4.0/0*PI*"), 14, "divide by 0"),
        (("units si", "units lj"), 16, "SI scripts"),
        (("bond_style gran", "bond_style harmonic"), 23, "bond_style harmonic"),
        (("cylinder x 0.0 0.0 ${R} 0.0 0.150 units box", "cylinder x 0.0 0.0 ${R} 0.0 0.150 units box\nlattice sc 3e-3"), 28, "touching"),
        (
            ("set group all density ${rho} diameter", "set group all density ${rho} diameter 1e-3\nset type 1 diameter"),
            29,
            "several sphere diameters",
        ),
        (("timestep ${dt}", "timestep 1/2"), 30, "is not a number"),
        (("variable rho equal 420", "variable rho equal 4 20"), 4, "takes one value"),
        # quoted: not substituted, so the formula holds a $ that no formula can
        (("variable rho equal 420", 'variable rho equal "4*${rho}"'), 13, "cannot read"),
    ],
)
def test_what_cannot_be_resolved_is_refused_with_its_line(tmp_path, capsys, edit, line, message):
    text = BEAM.replace(*edit)
    assert text != BEAM
    path = write(tmp_path, text)
    with pytest.raises(ScriptError, match=message) as error:
        read_script(path)
    assert f"{path}:{line}" in str(error.value) or f"line {line} " in str(error.value)
    with pytest.raises(SystemExit) as stop:
        main(["check", str(path)])
    assert stop.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0]


def test_a_script_without_a_timestep_asks_for_dt(tmp_path, capsys):
    path = write(tmp_path, BEAM.replace("timestep ${dt}\n", ""))
    with pytest.raises(SystemExit):
        main(["check", str(path), "--bond", "guo"])
    assert "no time step" in capsys.readouterr().err
    assert main(["check", str(path), "--bond", "guo", "--dt", "1e-9"]) == 0


def test_a_variable_that_refers_to_itself_is_refused(tmp_path):
    path = write(tmp_path, "variable a equal v_b+1\nvariable b equal v_a*2\ntimestep ${a}\n")
    with pytest.raises(ScriptError, match=r"refers to itself \(a -> b -> a\)"):
        read_script(path)


def test_quotes_protect_from_substitution_and_comments(tmp_path):
    path = write(tmp_path, BEAM.replace("units si", 'units si # ${undefined}\nprint "$x # ${also_undefined}"'))
    assert read_script(path).values["beta"].value == 50.0


def test_includes_nested_too_deep_are_refused(tmp_path):
    write(tmp_path, "include in.loop\n", "in.loop")
    with pytest.raises(ScriptError, match="includes nested more than 8 deep"):
        read_script(tmp_path / "in.loop")


# -- this project's decks for Debian's LIGGGHTS ---------------------------------------------------------


@pytest.mark.parametrize(
    ("damping_mass", "ratio", "poisson", "beta", "geometry"),
    [("full", 1.0, 0.3, 10.0, "head_on"), ("effective", 0.8, 0.25, 2.0, "crosswise"), ("full", 1.0, 0.3, 0.0, "chain")],
)
def test_a_deck_this_project_writes_reads_back_as_its_fiber(tmp_path, capsys, damping_mass, ratio, poisson, beta, geometry):
    fiber = Fiber(Material(1e-3, 2500.0, poisson, bond_radius_ratio=ratio), 5e9, beta, damping_mass, 11)
    script = write_case(Case(geometry, fiber, 1.0), tmp_path, 2.0e-8, 10)
    read = read_script(script)
    values = {key: value.value for key, value in read.values.items()}
    assert read.syntax == "fiberdt" and read.bond == "composite"
    assert values["youngs"] == pytest.approx(5e9, rel=1e-12)
    assert values["bond_radius_ratio"] == pytest.approx(ratio, rel=1e-12)
    assert values["poisson"] == pytest.approx(poisson, rel=1e-12)
    # the same dashpots in the particle-mass convention
    assert values["beta"] == pytest.approx(beta * math.sqrt(0.5 if damping_mass == "effective" else 1.0), rel=1e-12, abs=1e-300)
    assert values["spheres"] == 11 and values["radius"] == 1e-3 and values["density"] == 2500.0
    assert [t.value for t in read.timesteps] == [2.0e-8]
    exact = critical_time_step(fiber, bond="composite").dt_exact
    code = main(["check", str(script), "--json"])
    data = json.loads(capsys.readouterr().out)
    assert data["bond_model"] == "composite"
    assert data["result"]["dt_exact"] == pytest.approx(exact, rel=1e-9)
    assert code == (0 if exact >= 2.0e-8 else 1)


def test_a_fork_script_with_a_data_file(tmp_path):
    """Spheres, diameter and density from ``read_data`` (hybrid granular bond/gran columns)."""
    atoms = "\n".join(f"{i + 1} 1 {i * 2.83e-3!r} 0 0 2.83e-3 1000 1" for i in range(5))
    bonds = "\n".join(f"{i + 1} 1 {i + 1} {i + 2}" for i in range(4))
    header = "a fiber\n\n5 atoms\n4 bonds\n1 atom types\n1 bond types\n\n-1 1 xlo xhi\n-1 1 ylo yhi\n-1 1 zlo zhi\n"
    data = f"{header}\nAtoms\n\n{atoms}\n\nBonds\n\n{bonds}\n"
    write(tmp_path, data, "fiber.data")
    script = (
        "units si\natom_style hybrid granular bond/gran n_bondtypes 1 bonds_per_atom 6\nread_data fiber.data\n"
        "bond_style gran\nbond_coeff 1 1.0 0.0 1e7 3.846153846e6 1 0.5 0 1.05\ntimestep 5e-6\n"
    )
    fiber = read_script(write(tmp_path, script))
    values = {key: value.value for key, value in fiber.values.items()}
    assert (values["spheres"], values["radius"], values["density"], values["beta"]) == (5, 2.83e-3 / 2, 1000.0, 0.5)
    assert fiber.values["spheres"].line.number == 3 and fiber.values["density"].line.file.endswith("fiber.data")
    write(tmp_path, data.replace("4 1 4 5\n", ""), "fiber.data")  # fibers of 4 spheres and a lone sphere: still one length
    assert read_script(tmp_path / "in.liggghts").values["spheres"].value == 4
    write(tmp_path, data.replace("2 1 2 3\n", ""), "fiber.data")  # fibers of 2 and 3 spheres: which?
    fiber = read_script(tmp_path / "in.liggghts")
    assert "spheres" not in fiber.values and any("fibers of 2, 3 spheres" in note for note in fiber.notes)
