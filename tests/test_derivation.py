"""The symbolic stage against its oracles: the slides' printed vv_paper
matrix, and one step of direct numerical integration of each scheme."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
import sympy as sp

from fiberdt.symbolic.derivation import DT, OMEGA_DT, ZETA, B, W, closed_form_bounds, derive_scheme, to_latex


def test_vv_paper_equals_the_printed_matrix():
    """docs/method.md, section 4, typed from the slides (one -> 1, products in order)."""
    dt, one = DT, sp.Integer(1)
    a11 = one + dt**2 / 2 * (W - dt / 2 * B * W)
    a12 = dt * (one + dt / 2 * B * (one - dt / 2 * B))
    a21 = dt / 2 * (W * (one + dt**2 / 2 * (W - dt / 2 * B * W)) + dt / 2 * B * (W - dt / 2 * B * W)) + dt / 2 * (W - dt / 2 * B * W)
    a22 = (
        one
        + dt / 2 * (B * (one + dt / 2 * B * (one - dt / 2 * B)) + dt * W * (one + dt / 2 * B * (one - dt / 2 * B)))
        + dt / 2 * B * (one - dt / 2 * B)
    )
    derived = derive_scheme("vv_paper").blocks
    for got, printed in zip([derived[0][0], derived[0][1], derived[1][0], derived[1][1]], [a11, a12, a21, a22], strict=True):
        assert sp.expand(got - printed) == 0


def test_the_exact_vv_map_differs_from_the_closure():
    assert sp.expand(derive_scheme("vv").blocks[0][0] - derive_scheme("vv_paper").blocks[0][0]) != 0


def _random_system(rng, n):
    a = rng.normal(size=(n, n))
    b = rng.normal(size=(n, n))
    return -(a @ a.T), -(b @ b.T) * 0.3


# Direct numerical integration, written out here independently of the
# library's update equations.
def _euler_step(w, b, x, v, dt):
    return x + dt * v, v + dt * (w @ x + b @ v)


def _liggghts_vv(w, b, x, v, force, dt, steps):
    """Velocity Verlet with the force of the previous step carried over, as
    LIGGGHTS runs it; returns the trajectory of (x, v, v_half)."""
    out = []
    for _ in range(steps):
        v_half = v + dt / 2 * force
        x = x + dt * v_half
        force = w @ x + b @ v_half
        v = v_half + dt / 2 * force
        out.append((x, v, v_half))
    return out


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_derived_maps_equal_one_step_of_direct_integration(maps, seed):
    rng = np.random.default_rng(seed)
    n = 4
    w, b = _random_system(rng, n)
    dt = 0.05
    x, v = rng.normal(size=n), rng.normal(size=n)

    # Euler on (X, V)
    x1, v1 = _euler_step(w, b, x, v, dt)
    a = maps["euler"].block_matrix(w, b, dt)
    np.testing.assert_allclose(a @ np.r_[x, v], np.r_[x1, v1], rtol=1e-13, atol=1e-13)

    # vv_paper on (X, V): one VV step whose carried-over force used the closure
    u = v - dt / 2 * (w @ x + b @ v)
    ((x1, v1, _),) = _liggghts_vv(w, b, x, v, w @ x + b @ u, dt, 1)
    a = maps["vv_paper"].block_matrix(w, b, dt)
    np.testing.assert_allclose(a @ np.r_[x, v], np.r_[x1, v1], rtol=1e-13, atol=1e-13)

    # vv on (X^n, V^{n-1/2}): run the integrator, then check that the derived
    # map carries the augmented state of step k to that of step k + 1
    trajectory = _liggghts_vv(w, b, x, v, w @ x + b @ v, dt, 5)
    a = maps["vv"].block_matrix(w, b, dt)
    for (xk, _, uk), (xk1, _, uk1) in itertools.pairwise(trajectory):
        np.testing.assert_allclose(a @ np.r_[xk, uk], np.r_[xk1, uk1], rtol=1e-12, atol=1e-12)


def test_mode_matrix_is_the_block_matrix_of_one_mode(maps):
    """Substituting scalars (W = -omega^2, B = -2 zeta omega) into the block
    matrix gives the per-mode matrix, up to the velocity scaling by omega."""
    omega, zeta, dt = 3.0, 0.4, 0.2
    for scheme_maps in maps.values():
        block = scheme_maps.block_matrix(np.array([[-(omega**2)]]), np.array([[-2 * zeta * omega]]), dt)
        scale = np.diag([1.0, 1.0 / omega])
        np.testing.assert_allclose(scale @ block @ np.linalg.inv(scale), scheme_maps.mode_matrix(omega * dt, zeta), rtol=1e-13)


def test_vv_closed_form_bound_is_derived():
    roots = [sp.simplify(r) for r in closed_form_bounds(derive_scheme("vv"))]
    expected = 2 * (sp.sqrt(1 + ZETA**2) - ZETA)
    assert any(sp.simplify(r - expected) == 0 for r in roots)


def test_euler_closed_form_bounds_are_derived():
    roots = closed_form_bounds(derive_scheme("euler"))
    assert any(sp.simplify(r - 2 * ZETA) == 0 for r in roots)
    assert any(sp.simplify(r - 2 * (ZETA - sp.sqrt(ZETA**2 - 1))) == 0 for r in roots)


def test_characteristic_polynomial_matches_mode_matrix():
    d = derive_scheme("vv_paper")
    lam = sp.Symbol("lam")
    assert sp.expand(d.mode_matrix.charpoly(lam).as_expr() - (lam**2 + d.a1 * lam + d.a0)) == 0
    assert d.mode_matrix.free_symbols <= {OMEGA_DT, ZETA}


def test_latex_export_has_every_block():
    text = to_latex(derive_scheme("vv"))
    for i in (1, 2):
        for j in (1, 2):
            assert f"_{{{i}{j}}}" in text
    assert r"\geq 0" in text
    assert r"\det(\lambda I - M) = \lambda^2 + a_1\lambda + a_0" in text  # a_0 and a_1 defined where they are used


@pytest.mark.parametrize("scheme", ["euler", "vv_paper", "vv"])
def test_the_matrices_are_named_as_the_tables_name_the_scheme(scheme):
    """A^{VV closure}, not the config key A^{vv_paper}."""
    from fiberdt.physics.schemes import SCHEMES

    text = to_latex(derive_scheme(scheme))
    name = SCHEMES[scheme].label.replace(" ", r"\ ")
    assert f"A^{{\\mathrm{{{name}}}}}_{{11}}" in text and f"M^{{\\mathrm{{{name}}}}} =" in text
    assert r"\_" not in text.split("\n", 2)[2]  # past the two comment lines, which name the scheme by its key


def test_the_chain_system_of_three_spheres_is_the_slides_matrix():
    """The rows of [W B] printed on the slides (docs/method.md, section 3)."""
    from fiberdt.symbolic.derivation import chain_system_latex, chain_system_matrix

    j = chain_system_matrix(3)
    w, b = sp.symbols("w beta", positive=True)
    w2, bw = w**2, b * w
    slides = sp.Matrix(
        [
            [-w2, w2, 0, -2 * bw, 2 * bw, 0],
            [w2, -2 * w2, w2, 2 * bw, -4 * bw, 2 * bw],
            [0, w2, -w2, 0, 2 * bw, -2 * bw],
        ]
    )
    assert sp.simplify(j[3:, :] - slides) == sp.zeros(3, 6)
    assert j[:3, :] == sp.zeros(3, 3).row_join(sp.eye(3))
    assert r"\begin{equation}" in chain_system_latex(3)
