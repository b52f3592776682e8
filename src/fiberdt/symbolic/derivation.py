"""Symbolic derivation of each scheme's amplification matrix (docs/method.md, sections 4-5).

The derivation runs the update equations of :mod:`fiberdt.physics.schemes` on
non-commuting symbols ``W``, ``B`` (stiffness and damping per unit mass) and
state blocks ``X``, ``Y``, so that one derivation serves every chain length and
every linear system. From the block matrix it derives the per-mode 2x2 matrix
(``W -> -omega^2``, ``B -> -2 zeta omega``; with ``x = omega dt`` it depends on
``x`` and ``zeta`` only), its characteristic polynomial, and the Schur-Cohn
(Jury) conditions for both roots to lie in the closed unit disc.

:func:`derive_scheme` returns a :class:`Derivation`; :func:`to_json` writes the
machine-readable form the numeric stage loads (:mod:`fiberdt.physics.amplification`),
:func:`to_latex` the form the paper includes.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from fractions import Fraction

import sympy as sp

from ..physics.amplification import FORMAT_VERSION, AmplificationMaps, maps_from_dict
from ..physics.schemes import get_scheme

W, B = sp.symbols("W B", commutative=False)
X, Y = sp.symbols("X Y", commutative=False)
IDENTITY = sp.Symbol("I", commutative=False)
DT = sp.Symbol("Delta_t", positive=True)
#: Dimensionless step ``x = omega dt`` and mode damping ratio ``zeta``.
OMEGA_DT = sp.Symbol("x", nonnegative=True)
ZETA = sp.Symbol("zeta", nonnegative=True)

#: Closed unit disc conditions for ``lambda^2 + a1 lambda + a0``: both roots
#: satisfy ``|lambda| <= 1`` exactly when all four are ``>= 0``.
CONDITION_NAMES = ("1 - a0", "1 + a0", "1 + a1 + a0", "1 - a1 + a0")


@dataclass(frozen=True)
class Term:
    """``coefficient * dt**dt_power * word``, ``word`` a product of W and B
    read left to right (the empty word is the identity)."""

    coefficient: Fraction
    dt_power: int
    word: str


@dataclass(frozen=True)
class Derivation:
    """What the derivation of one scheme found (see :func:`derive_scheme`)."""

    scheme: str
    title: str
    state: tuple[str, str]
    #: block matrix entries as non-commutative sympy expressions in W, B, dt
    blocks: tuple[tuple[sp.Expr, sp.Expr], tuple[sp.Expr, sp.Expr]]
    #: the per-mode matrix in x = omega dt and zeta
    mode_matrix: sp.Matrix
    a1: sp.Expr
    a0: sp.Expr
    #: the four closed-disc conditions, each ``>= 0`` where the mode is stable
    conditions: tuple[sp.Expr, ...]

    def block_terms(self) -> list[list[list[Term]]]:
        """The block entries as sorted :class:`Term` lists."""
        return [[_terms(entry) for entry in row] for row in self.blocks]


def _linear_coefficients(expr: sp.Expr, state: tuple[sp.Symbol, ...]) -> list[sp.Expr]:
    """Coefficients ``C_j`` in ``expr = sum_j C_j state_j`` (matrix products,
    so each coefficient multiplies its state block from the left)."""
    coefficients = {s: sp.Integer(0) for s in state}
    for term in sp.Add.make_args(sp.expand(expr)):
        commutative, factors = term.args_cnc()
        if not factors or factors[-1] not in coefficients:
            raise ValueError(f"update is not linear in the state: term {term}")
        if any(f in coefficients for f in factors[:-1]):
            raise ValueError(f"update is not linear in the state: term {term}")
        coefficients[factors[-1]] += sp.Mul(*commutative) * sp.Mul(*factors[:-1])
    return [sp.expand(coefficients[s]) for s in state]


def _terms(entry: sp.Expr) -> list[Term]:
    terms = []
    for term in sp.Add.make_args(sp.expand(entry)):
        if term == 0:
            continue
        commutative, factors = term.args_cnc()
        scalar = sp.Mul(*commutative)
        power = sp.degree(scalar, DT) if scalar.has(DT) else 0
        coefficient = sp.Rational(sp.simplify(scalar / DT**power))
        word = ""
        for factor in factors:
            base, exponent = factor.as_base_exp()
            if base not in (W, B):
                raise ValueError(f"unexpected factor {factor} in {entry}")
            word += str(base) * int(exponent)
        terms.append(Term(Fraction(int(coefficient.p), int(coefficient.q)), int(power), word))
    return sorted(terms, key=lambda t: (t.dt_power, len(t.word), t.word))


def _mode_value(term: Term) -> sp.Expr:
    # Per mode with omega = 1 (a similarity scaling of the velocity block by
    # omega leaves eigenvalues unchanged): W -> -1, B -> -2 zeta, dt -> x.
    value = sp.Rational(term.coefficient.numerator, term.coefficient.denominator)
    value *= OMEGA_DT**term.dt_power
    for letter in term.word:
        value *= -1 if letter == "W" else -2 * ZETA
    return value


def derive_scheme(name: str) -> Derivation:
    """Run the update equations of scheme ``name`` on non-commuting symbols.

    Returns
    -------
    Derivation
        The block matrix, the per-mode 2x2 matrix in ``x = omega dt`` and
        ``zeta``, its characteristic polynomial and the four closed-disc
        conditions.
    """
    scheme = get_scheme(name)

    def force(x, v):
        return W * x + B * v

    new_state = scheme.step(X, Y, force, DT)
    blocks = tuple(tuple(_linear_coefficients(e, (X, Y))) for e in new_state)
    terms = [[_terms(entry) for entry in row] for row in blocks]
    mode_matrix = sp.Matrix(2, 2, lambda i, j: sp.expand(sum((_mode_value(t) for t in terms[i][j]), sp.Integer(0))))
    a1 = sp.expand(-mode_matrix.trace())
    a0 = sp.expand(mode_matrix.det())
    conditions = tuple(sp.expand(c) for c in (1 - a0, 1 + a0, 1 + a1 + a0, 1 - a1 + a0))
    return Derivation(name, scheme.title, scheme.state, blocks, mode_matrix, a1, a0, conditions)


def _polynomial_terms(expr: sp.Expr) -> list[list]:
    """``[[coefficient, x_power, zeta_power], ...]`` of a polynomial in x, zeta."""
    poly = sp.Poly(expr, OMEGA_DT, ZETA)
    return [[str(c), int(px), int(pz)] for (px, pz), c in sorted(poly.terms())]


def factored_conditions(derivation: Derivation) -> list[dict]:
    """Each condition as ``constant * prod factor**multiplicity``; factors free
    of x (powers of zeta) are kept apart, as they only decide where the
    condition vanishes identically."""
    result = []
    for name, condition in zip(CONDITION_NAMES, derivation.conditions, strict=True):
        if condition == 0:
            result.append({"name": name, "identically_zero": True, "constant": "0", "factors": []})
            continue
        constant, factors = sp.factor_list(condition, OMEGA_DT, ZETA)
        result.append(
            {
                "name": name,
                "identically_zero": False,
                "constant": str(constant),
                "factors": [{"multiplicity": int(m), "terms": _polynomial_terms(f)} for f, m in factors],
            }
        )
    return result


def closed_form_bounds(derivation: Derivation) -> list[sp.Expr]:
    """Roots in x of the x-dependent factors of degree <= 2 of odd
    multiplicity: the candidate closed-form stability bounds ``omega dt_c``."""
    roots = []
    for condition in derivation.conditions:
        if condition == 0:
            continue
        _, factors = sp.factor_list(condition, OMEGA_DT, ZETA)
        for factor, multiplicity in factors:
            degree = sp.degree(factor, OMEGA_DT)
            if multiplicity % 2 == 1 and 1 <= degree <= 2:
                roots.extend(r for r in sp.solve(factor, OMEGA_DT) if r != 0)
    return roots


def to_json(derivation: Derivation) -> str:
    """The machine-readable form :mod:`fiberdt.physics.amplification` loads."""
    data = {
        "format_version": FORMAT_VERSION,
        "scheme": derivation.scheme,
        "title": derivation.title,
        "state": list(derivation.state),
        "sympy_version": sp.__version__,
        "blocks": [
            [[{"coefficient": str(t.coefficient), "dt_power": t.dt_power, "word": t.word} for t in entry] for entry in row]
            for row in derivation.block_terms()
        ],
        "mode_matrix": [[_polynomial_terms(derivation.mode_matrix[i, j]) for j in range(2)] for i in range(2)],
        "characteristic_polynomial": {
            "a1": _polynomial_terms(derivation.a1),
            "a0": _polynomial_terms(derivation.a0),
        },
        "stability_conditions": factored_conditions(derivation),
    }
    return json.dumps(data, indent=1, sort_keys=True) + "\n"


def _word_latex(word: str) -> str:
    """``"BBW"`` -> ``B^{2} W``; the empty word is the identity."""
    if not word:
        return "I"
    runs: list[list] = []
    for letter in word:
        if runs and runs[-1][0] == letter:
            runs[-1][1] += 1
        else:
            runs.append([letter, 1])
    return " ".join(letter if count == 1 else f"{letter}^{{{count}}}" for letter, count in runs)


def _block_latex(terms: list[Term]) -> str:
    pieces = []
    for t in terms:
        coefficient = sp.Rational(t.coefficient.numerator, t.coefficient.denominator)
        scalar = coefficient * sp.Symbol(r"\Delta t") ** t.dt_power
        word = _word_latex(t.word)
        scalar_tex = sp.latex(scalar)
        if scalar == 1:
            piece = word
        elif scalar == -1:
            piece = "-" + word
        else:
            piece = f"{scalar_tex}\\, {word}"
        pieces.append(piece)
    text = " + ".join(pieces) if pieces else "0"
    return text.replace("+ -", "- ")


def to_latex(derivation: Derivation) -> str:
    """A LaTeX fragment: the block amplification matrix, the per-mode matrix,
    and the factored stability conditions. Generated, never edited."""
    name = get_scheme(derivation.scheme).label.replace(" ", r"\ ")  # as the tables name it: VV closure
    lines = [
        f"% Generated by fiberdt.symbolic.derivation from the update equations of scheme {derivation.scheme}.",
        f"% sympy {sp.__version__}. Do not edit.",
        "\\begin{align}",
    ]
    terms = derivation.block_terms()
    for i in range(2):
        for j in range(2):
            end = r" \\" if (i, j) != (1, 1) else ""
            lines.append(f"A^{{\\mathrm{{{name}}}}}_{{{i + 1}{j + 1}}} &= {_block_latex(terms[i][j])}{end}")
    lines.append("\\end{align}")
    mode = derivation.mode_matrix
    lines += [
        "Per mode ($W \\to -\\omega^2$, $B \\to -2\\zeta\\omega$, velocity scaled by $\\omega$, $x = \\omega \\Delta t$):",
        "\\begin{equation}",
        f"M^{{\\mathrm{{{name}}}}} = {sp.latex(mode)}",
        "\\end{equation}",
        "With $\\det(\\lambda I - M) = \\lambda^2 + a_1\\lambda + a_0$ its characteristic polynomial, stable "
        "(spectral radius at most 1) exactly where",
        "\\begin{align}",
    ]
    rows = []
    for label, condition in zip(CONDITION_NAMES, derivation.conditions, strict=True):
        body = sp.latex(sp.factor(condition)) if condition != 0 else "0"
        rows.append(f"{label.replace('a0', 'a_0').replace('a1', 'a_1')} &= {body} \\geq 0")
    lines.append(" \\\\\n".join(rows))
    lines.append("\\end{align}")
    # only roots that are positive somewhere can bound a step
    roots = sorted(
        {sp.simplify(r) for r in closed_form_bounds(derivation) if any(complex(r.subs(ZETA, z)).real > 0 for z in (0.25, 0.5, 2.0, 8.0))},
        key=sp.default_sort_key,
    )
    if roots:
        listed = ", ".join(f"${sp.latex(r)}$" for r in roots)
        lines.append(
            "The critical $x_c = \\omega\\Delta t_c$ is the first $x > 0$ at which a condition turns "
            f"negative; the factors of degree at most two vanish at {listed}."
        )
    return "\n".join(lines) + "\n"


def derived_maps(scheme: str) -> AmplificationMaps:
    """Derive in process (tests, interactive use); the workflow loads the file."""
    return maps_from_dict(json.loads(to_json(derive_scheme(scheme))))


def chain_system_matrix(n_particles: int) -> sp.Matrix:
    """The continuous system ``d/dt [X; V] = J [X; V]`` of the axial chain
    with full-mass damping, ``J = [[0, I], [W, B]]``, ``W = -w^2 L``,
    ``B = -2 beta w L``, built from the chain's Laplacian (symbols ``w``, ``beta``)."""
    w, beta = sp.symbols("w beta", positive=True)
    laplacian = sp.zeros(n_particles, n_particles)
    for i in range(n_particles - 1):
        for a, b, value in ((i, i, 1), (i + 1, i + 1, 1), (i, i + 1, -1), (i + 1, i, -1)):
            laplacian[a, b] += value
    stiffness = -(w**2) * laplacian
    damping = -2 * beta * w * laplacian
    top = sp.zeros(n_particles, n_particles).row_join(sp.eye(n_particles))
    return top.col_join(stiffness.row_join(damping))


def chain_system_latex(n_particles: int = 3) -> str:
    """The study's ``J`` for ``n_particles`` spheres, as a LaTeX equation."""
    matrix = chain_system_matrix(n_particles)
    return (
        f"% Generated by fiberdt.symbolic.derivation (chain of {n_particles} spheres, full-mass damping). Do not edit.\n"
        "\\begin{equation}\n"
        f"J = {sp.latex(matrix, mat_delim='[')}\n"
        "\\end{equation}\n"
    )
