"""Critical time steps against the oracles of docs/method.md, section 5: closed
forms, the dense eigen solver, and direct numerical stepping."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from fiberdt.physics.chain import Chain, path_laplacian, path_laplacian_eigenvalues
from fiberdt.physics.stability import DenseSolver, chain_critical_time_step, modal_critical_time_step, mode_critical_omega_dt


# docs/method.md, section 5, rationalised: 2 (sqrt(1 + z^2) - z) = 2 / (sqrt(1 + z^2) + z)
# avoids the cancellation that costs the printed form digits at large zeta.
def vv_closed_form(zeta):
    return 2 / (np.sqrt(1 + zeta**2) + zeta)


def euler_closed_form(zeta):
    zeta = np.asarray(zeta, dtype=float)
    overdamped = 2 / (np.maximum(zeta, 1) + np.sqrt(np.maximum(zeta**2 - 1, 0)))
    return np.where(zeta <= 1, 2 * zeta, overdamped)


ZETAS = np.r_[0.0, np.geomspace(1e-4, 1e3, 400), 1.0, np.sqrt(2)]


def test_vv_mode_bound_equals_closed_form(maps):
    np.testing.assert_allclose(mode_critical_omega_dt(maps["vv"], ZETAS), vv_closed_form(ZETAS), rtol=1e-12)


def test_euler_mode_bound_equals_closed_form(maps):
    np.testing.assert_allclose(mode_critical_omega_dt(maps["euler"], ZETAS), euler_closed_form(ZETAS), rtol=1e-12)


def test_undamped_euler_is_unstable_at_every_step(maps):
    chain = Chain(10, 1e4, 0.0)
    assert mode_critical_omega_dt(maps["euler"], [0.0])[0] == 0.0
    assert chain_critical_time_step(maps["euler"], chain, "modal") == 0.0
    assert chain_critical_time_step(maps["euler"], chain, "dense") == 0.0


@pytest.mark.parametrize("damping_mass", ["full", "effective"])
@pytest.mark.parametrize("beta", [0.0, 0.5, 30.0])
def test_chain_step_is_the_minimum_over_modes(maps, beta, damping_mass):
    chain = Chain(17, 2.5e5, beta, damping_mass)
    omega, zeta = chain.mode_frequencies(), chain.mode_damping_ratios()
    expected_vv = np.min(vv_closed_form(zeta) / omega)
    expected_euler = np.min(euler_closed_form(zeta) / omega)
    assert modal_critical_time_step(maps["vv"], chain) == pytest.approx(expected_vv, rel=1e-12)
    assert modal_critical_time_step(maps["euler"], chain) == pytest.approx(expected_euler, rel=1e-12)


def test_undamped_vv_of_a_long_chain_tends_to_guo(maps):
    """The highest mode has mu -> 4, omega -> 2 w: dt_c -> 1 / w = dt_Guo."""
    w = 1e5
    step = modal_critical_time_step(maps["vv"], Chain(2000, w, 0.0))
    assert step == pytest.approx(1 / w, rel=1e-6)
    assert step > 1 / w


def test_laplacian_spectrum_matches_closed_form():
    for n in (2, 3, 10, 31):
        eig = np.linalg.eigvalsh(path_laplacian(n))
        np.testing.assert_allclose(eig[1:], path_laplacian_eigenvalues(n), atol=1e-12)
        assert abs(eig[0]) < 1e-12


def test_rigid_mode_is_excluded(maps):
    """The rigid translation has eigenvalue exactly 1 in a Jordan block: a
    naive spectral radius of the full matrix sees round-off above 1 even at a
    clearly stable step. The solvers exclude it and find the true crossing."""
    chain = Chain(30, 1e4, 20.0)
    dt_c = modal_critical_time_step(maps["vv"], chain)
    dense = DenseSolver(maps["vv"], chain.stiffness_matrix(), chain.damping_matrix())
    assert dense.spectral_radius(0.5 * dt_c) < 1.0
    full = maps["vv"].block_matrix(chain.stiffness_matrix(), chain.damping_matrix(), 0.5 * dt_c)
    assert np.abs(np.linalg.eigvals(full)).max() >= 1.0 - 1e-15
    assert dense.critical_time_step() == pytest.approx(dt_c, rel=1e-9)


def _growth_rate(maps, chain, dt, steps=4000, seed=0):
    """Spectral radius measured by stepping the chain: ||s_K|| ^ (1/K) from a
    random zero-mean start (no rigid component)."""
    rng = np.random.default_rng(seed)
    a = maps.block_matrix(chain.stiffness_matrix(), chain.damping_matrix(), dt)
    n = chain.n_particles
    state = rng.normal(size=2 * n)
    state[:n] -= state[:n].mean()
    state[n:] -= state[n:].mean()
    log_norm = 0.0
    for _ in range(steps):
        state = a @ state
        norm = np.linalg.norm(state)
        log_norm += np.log(norm)
        state /= norm
    return np.exp(log_norm / steps)


@pytest.mark.parametrize("scheme", ["euler", "vv_paper", "vv"])
def test_direct_stepping_is_stable_below_and_unstable_above(maps, scheme):
    chain = Chain(8, 1e3, 2.0, "effective")
    dt_c = modal_critical_time_step(maps[scheme], chain)
    assert _growth_rate(maps[scheme], chain, 0.97 * dt_c) <= 1.0 + 1e-9
    assert _growth_rate(maps[scheme], chain, 1.03 * dt_c) > 1.0 + 1e-4


@given(
    n=st.integers(2, 25),
    beta=st.one_of(st.just(0.0), st.floats(0.1, 200.0)),
    frequency=st.floats(1e2, 1e6),
    damping_mass=st.sampled_from(["full", "effective"]),
    scheme=st.sampled_from(["euler", "vv_paper", "vv"]),
)
def test_dense_and_modal_solvers_agree(maps, n, beta, frequency, damping_mass, scheme):
    """On random chains, to 1e-9 relative. Weaker damping than beta = 0.1
    makes the crossing of weakly damped low modes too flat for any spectral
    radius from a dense eigen solve to resolve at that precision."""
    chain = Chain(n, frequency, beta, damping_mass)
    modal = chain_critical_time_step(maps[scheme], chain, "modal")
    dense = chain_critical_time_step(maps[scheme], chain, "dense")
    if modal == 0.0:
        assert dense == 0.0
    else:
        assert dense == pytest.approx(modal, rel=1e-9)


def test_dense_solver_serves_systems_that_do_not_split(maps):
    """A chain with one heavy end does not split into Laplacian modes; the
    dense solver still finds a crossing, confirmed by direct stepping."""
    n = 6
    mass = np.ones(n)
    mass[-1] = 5.0
    w = -np.diag(1 / np.sqrt(mass)) @ path_laplacian(n) @ np.diag(1 / np.sqrt(mass)) * 1e6
    b = -np.diag(1 / np.sqrt(mass)) @ path_laplacian(n) @ np.diag(1 / np.sqrt(mass)) * 2e3 * 0.5
    solver = DenseSolver(maps["vv"], w, b)
    dt_c = solver.critical_time_step()
    assert 0 < dt_c < np.inf
    assert solver.spectral_radius(0.99 * dt_c) <= 1.0
    assert solver.spectral_radius(1.01 * dt_c) > 1.0


def test_unknown_solver_is_an_error(maps):
    with pytest.raises(ValueError, match="known solvers: modal, dense"):
        chain_critical_time_step(maps["vv"], Chain(3, 1.0, 0.0), "qr")


def _first_crossing_by_scan(mode_maps, zeta, x_max=4.0, points=4000):
    """Oracle: scan the spectral radius of the 2x2 mode matrix on a fine
    grid, then bisect the first crossing of 1 + 1e-12."""
    xs = np.linspace(x_max / points, x_max, points)
    rho = [np.abs(np.linalg.eigvals(mode_maps.mode_matrix(x, zeta))).max() for x in xs]
    first = next(i for i, r in enumerate(rho) if r > 1 + 1e-12)
    lo, hi = (xs[first - 1] if first else 0.0), xs[first]
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if np.abs(np.linalg.eigvals(mode_maps.mode_matrix(mid, zeta))).max() > 1 + 1e-12:
            hi = mid
        else:
            lo = mid
    return hi


# a second each: `make test-fast` scans an under- and an over-damped mode, `make test` all seven
@pytest.mark.parametrize("zeta", [*(pytest.param(z, marks=pytest.mark.slow) for z in (0.0, 0.05, 0.7, 1.0, 8.0)), 0.3, 2.5])
def test_vv_paper_mode_bound_equals_spectral_radius_scan(maps, zeta):
    """The slides' closure has no closed form here: its bound (roots of the
    derived cubic and quartic conditions, pruned by Descartes' rule) against
    a direct scan of the spectral radius."""
    bound = mode_critical_omega_dt(maps["vv_paper"], [zeta])[0]
    assert bound == pytest.approx(_first_crossing_by_scan(maps["vv_paper"], zeta), rel=1e-6)


def test_the_bisection_fallback_finds_a_crossing_through_noise():
    from fiberdt.physics.stability import bisect_boundary

    rng = np.random.default_rng(1)
    low, high = bisect_boundary(lambda x: x - 0.3 + 1e-13 * rng.normal() <= 0, 0.0, 1.0, rtol=1e-15)
    crossing = 0.5 * (low + high)
    assert crossing == pytest.approx(0.3, abs=1e-12)


def _stacked_svd_complement(stiffness, damping):
    """The rigid complement as the stacked SVD of [W; B] gives it (the oracle)."""
    _, singular, vt = np.linalg.svd(np.vstack([stiffness, damping]))
    return vt[: int((singular > 1e-10 * singular[0]).sum())].T


@pytest.mark.parametrize("beta", [0.0, 1.0, 100.0])
@pytest.mark.parametrize("model", ["guo", "fork"])
@pytest.mark.parametrize("spheres", [100, pytest.param(500, marks=pytest.mark.slow)])
def test_the_rigid_complement_is_the_stacked_svds(beta, model, spheres):
    """The complement of the common null space of W and B from W's
    eigensolve and a small SVD spans what the SVD of [W; B] spans: on each
    mirror half of a long fiber's bending block, whose softest
    bending modes lie within a few orders of the tolerance, undamped,
    damped, and with the fork's unsymmetric damping (N = 100 in the fast
    tests)."""
    from fiberdt.physics.bonds import BondTerms
    from fiberdt.physics.fiber import Fiber
    from fiberdt.physics.fiber3d import BLOCKS, assemble, euler_critical_step, mass_scaled, reflection_bases, sparse_congruence
    from fiberdt.physics.material import Material
    from fiberdt.physics.stability import _rigid_complement

    fiber = Fiber(Material(radius=1e-3, density=2500.0, poisson=0.3), 1e9, beta, "full", spheres)
    k, c = mass_scaled(*assemble(BondTerms.of(fiber, model), spheres, BLOCKS["bending"]))
    w, b = -k.dense(), -c.dense()
    for half in reflection_bases(spheres, BLOCKS["bending"]):
        hw, hb = sparse_congruence(half, w), sparse_congruence(half, b)
        np.testing.assert_allclose(hw, half.T @ w @ half, rtol=0, atol=1e-12 * np.abs(w).max())
        basis, oracle = _rigid_complement(hw, hb), _stacked_svd_complement(hw, hb)
        assert basis.shape == oracle.shape and basis.shape[1] < hw.shape[0]  # as many rigid motions removed
        np.testing.assert_allclose(basis.T @ basis, np.eye(basis.shape[1]), atol=1e-12)
        # what is removed is rigid: [W; B] vanishes on it (to round-off of the largest entries)
        removed = np.eye(hw.shape[0]) - basis @ basis.T
        scale = max(np.abs(hw).max(), np.abs(hb).max(), 1.0)
        assert np.abs(np.vstack([hw, hb]) @ removed).max() <= 1e-12 * scale * hw.shape[0]
        # and the step it gives is the oracle's (the soft modes make both null spaces exact to ~1e-8 only)
        if beta > 0:
            steps = [euler_critical_step(-(q.T @ hw @ q), -(q.T @ hb @ q)) for q in (basis, oracle)]
            assert steps[0] == pytest.approx(steps[1], rel=1e-10)
