"""The ``fork`` bond model (the author's LIGGGHTS fork as its code computes
it: the shear dashpot pushes the spheres but puts no moment on them)
against its oracles: the fork's linearised force law written out here by
hand, direct stepping of the assembled 6N system, the dense solve of the
whole fiber, high-precision plane waves."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis_profiles import examples
from stepping import growth_rate

from fiberdt.physics.banded import Banded, GeneralBanded
from fiberdt.physics.bonds import BOND_MODELS, BondTerms
from fiberdt.physics.fiber import Fiber
from fiberdt.physics.fiber3d import (
    BLOCKS,
    DOFS,
    assemble,
    bending_symbol,
    critical_steps,
    infinite_fiber_steps,
    long_wave_modes,
    mass_scaled,
    reflection_bases,
)
from fiberdt.physics.material import Material
from fiberdt.physics.stability import DenseSolver

GLASS = Material(1e-3, 2500.0, 0.3)
#: direct-stepping run length: long enough for the fork's non-normal transients to pass
STEPS = 20000


def fiber(beta, n, damping_mass="effective", e=5e9):
    return Fiber(GLASS, e, beta, damping_mass, n)


def full_system(f, model="fork", clamped=()):
    """Mass-scaled W~, B~ of all 6N degrees of freedom, dense."""
    k, c = mass_scaled(*assemble(BondTerms.of(f, model), f.spheres, DOFS, clamped))
    return -k.dense(), -c.dense()


def hand_written_pair(f):
    """K and C (unscaled, 12 x 12, sphere 0 then sphere 1, DOFS order) of one
    bond of the fork, from its linearised law read in its source
    (bond_gran.cpp, docs/method.md section 10): with s_y = (y1 - y0) -
    (R0 th_z0 + R1 th_z1), s_z = (z1 - z0) + (R0 th_y0 + R1 th_y1),

        F0x = +Kn (x1 - x0) + cn d/dt(x1 - x0),   F1x = -F0x
        F0y = +Kt s_y + ct d/dt s_y,              F1y = -F0y
        T0z = +R0 Kt s_y,  T1z = +R1 Kt s_y       (spring only: no dashpot moment)
        F0z = +Kt s_z + ct d/dt s_z,              F1z = -F0z
        T0y = -R0 Kt s_z,  T1y = -R1 Kt s_z
        T0 = +Kb (th1 - th0) + cb d/dt (th1 - th0), T1 = -T0 (bending about y, z)
        T0x = +Kr (thx1 - thx0) + cr d/dt(...),    T1x = -T0x

    Returns K and C with the generalised force -K q - C dq/dt."""
    k = GLASS.bond_stiffness(f.youngs_modulus)
    beta, m_e, j_e = f.beta, f.dashpot_mass, f.dashpot_inertia
    kn, kt, kb, kr = k.axial, k.shear, k.bending, k.twisting
    cn, ct = 2 * beta * math.sqrt(m_e * kn), 2 * beta * math.sqrt(m_e * kt)
    cb, cr = 2 * beta * math.sqrt(j_e * kb), 2 * beta * math.sqrt(j_e * kr)
    r0 = r1 = GLASS.radius
    index = {(s, d): 6 * s + DOFS.index(d) for s in (0, 1) for d in DOFS}
    stiff, damp = np.zeros((12, 12)), np.zeros((12, 12))

    def add(matrix, row, coefficients, value):
        """A force ``+value * quantity`` on ``row``: ``-value * d quantity / dq`` in K (or C)."""
        for key, a in coefficients.items():
            matrix[index[row], index[key]] -= value * a

    axial = {(1, "x"): 1.0, (0, "x"): -1.0}
    s_y = {(1, "y"): 1.0, (0, "y"): -1.0, (0, "rz"): -r0, (1, "rz"): -r1}
    s_z = {(1, "z"): 1.0, (0, "z"): -1.0, (0, "ry"): r0, (1, "ry"): r1}
    for rotation in ("ry", "rz"):
        bend = {(1, rotation): 1.0, (0, rotation): -1.0}
        add(stiff, (0, rotation), bend, kb), add(stiff, (1, rotation), bend, -kb)
        add(damp, (0, rotation), bend, cb), add(damp, (1, rotation), bend, -cb)
    twist = {(1, "rx"): 1.0, (0, "rx"): -1.0}
    add(stiff, (0, "rx"), twist, kr), add(stiff, (1, "rx"), twist, -kr)
    add(damp, (0, "rx"), twist, cr), add(damp, (1, "rx"), twist, -cr)
    add(stiff, (0, "x"), axial, kn), add(stiff, (1, "x"), axial, -kn)
    add(damp, (0, "x"), axial, cn), add(damp, (1, "x"), axial, -cn)
    for shear, force, torque_sign in ((s_y, "y", 1.0), (s_z, "z", -1.0)):
        add(stiff, (0, force), shear, kt), add(stiff, (1, force), shear, -kt)
        add(damp, (0, force), shear, ct), add(damp, (1, force), shear, -ct)
        rotation = "rz" if force == "y" else "ry"
        add(stiff, (0, rotation), shear, torque_sign * r0 * kt), add(stiff, (1, rotation), shear, torque_sign * r1 * kt)
    return stiff, damp


@pytest.mark.parametrize("damping_mass", ["full", "effective"])
def test_the_assembled_pair_is_the_forks_force_law(damping_mass):
    f = fiber(3.0, 2, damping_mass)
    k, c, _ = assemble(BondTerms.fork(f), 2, DOFS)
    k_hand, c_hand = hand_written_pair(f)
    np.testing.assert_allclose(k.dense(), k_hand, rtol=1e-12, atol=1e-12 * np.abs(k_hand).max())
    np.testing.assert_allclose(c.dense(), c_hand, rtol=1e-12, atol=1e-12 * np.abs(c_hand).max())


def test_the_fork_differs_from_guo_only_by_the_shear_dashpots_moment():
    f = fiber(2.0, 5)
    kf, cf, _ = assemble(BondTerms.fork(f), 5, DOFS)
    kg, cg, _ = assemble(BondTerms.guo(f), 5, DOFS)
    np.testing.assert_array_equal(kf.dense(), kg.dense())
    cf, cg = cf.dense(), cg.dense()
    translations = [i for i in range(30) if DOFS[i % 6] in ("x", "y", "z")]
    rotations = [i for i in range(30) if i not in translations]
    np.testing.assert_allclose(cf[translations], cg[translations], rtol=1e-14)
    assert not np.allclose(cf, cf.T)  # the damping of the fork is not symmetric
    # the rows of the rotations lose exactly the moment of the shear dashpot
    bend_only = assemble(BondTerms.guo(fiber(2.0, 5)), 5, DOFS)[1].dense()
    missing = bend_only[rotations] - cf[rotations]
    assert np.abs(missing).max() > 0
    assert np.abs(missing[:, [i for i in range(30) if DOFS[i % 6] in ("x", "rx")]]).max() == 0.0
    assert isinstance(assemble(BondTerms.fork(f), 5, BLOCKS["bending"])[1], GeneralBanded)
    assert isinstance(assemble(BondTerms.fork(f), 5, BLOCKS["axial"])[1], GeneralBanded)


def test_the_fork_is_a_bond_model_of_the_library():
    assert "fork" in BOND_MODELS
    terms = BondTerms.of(fiber(1.0, 3), "fork")
    assert terms.model == "fork" and not terms.shear_dashpot_moment
    assert terms.lever == GLASS.radius


# 20000 steps each: `make test-fast` steps the 3-sphere fiber with the fork's
# effective-mass dashpots, `make test` every size and damping mass
@pytest.mark.parametrize("n", [pytest.param(2, marks=pytest.mark.slow), 3, pytest.param(11, marks=pytest.mark.slow)])
@pytest.mark.parametrize("damping_mass", [pytest.param("full", marks=pytest.mark.slow), "effective"])
@pytest.mark.parametrize("scheme", ["euler", "vv_paper", "vv"])
def test_direct_stepping_of_the_whole_fork_fiber(maps, n, damping_mass, scheme):
    """Stable at 0.99 and unstable at 1.01 times the step. The binding mode
    may be lightly damped (Euler on the fork's optical shear mode), so that
    1 % above the step it grows by only some 1e-5 per step: the threshold
    sits well above round-off, not at a fixed 1e-4. The unsymmetric damping
    makes the map far from normal, with transients that grow for thousands
    of steps before they decay: the runs are long."""
    f = fiber(1.5, n, damping_mass)
    dt_c = critical_steps(maps[scheme], f, "fork").dt_crit
    w, b = full_system(f)
    assert growth_rate(scheme, w, b, 0.99 * dt_c, steps=STEPS) <= 1.0 + 1e-9
    assert growth_rate(scheme, w, b, 1.01 * dt_c, steps=STEPS) > 1.0 + 2e-6


@pytest.mark.parametrize("n", [2, 3, 11])
@pytest.mark.parametrize("damping_mass", ["full", "effective"])
@pytest.mark.parametrize("scheme", ["euler", "vv_paper", "vv"])
def test_each_block_is_the_dense_solve_of_the_whole_fork_fiber(maps, n, damping_mass, scheme):
    f = fiber(0.8, n, damping_mass)
    whole = DenseSolver(maps[scheme], *full_system(f)).critical_time_step()
    for solver in ("structured", "dense"):
        assert critical_steps(maps[scheme], f, "fork", solver).dt_crit == pytest.approx(whole, rel=1e-9), solver


@settings(deadline=None)
@given(
    n=st.integers(2, 30),
    beta=st.one_of(st.just(0.0), st.floats(0.1, 200.0)),
    damping_mass=st.sampled_from(["full", "effective"]),
    scheme=st.sampled_from(["euler", "vv"]),
)
def test_structured_fork_solvers_equal_the_dense_solve(maps, n, beta, damping_mass, scheme):
    """For vv this checks the proof's gap too: that the fork's map turns
    unstable at -1 first (the dense solver takes the whole spectral radius).
    Beta in {0} and [0.1, 200]: below, damped Euler steps fall under the
    dense solver's floor (1e-3 of 2 / omega_max), which reports them as 0."""
    f = fiber(beta, n, damping_mass)
    structured = critical_steps(maps[scheme], f, "fork", "structured")
    dense = critical_steps(maps[scheme], f, "fork", "dense")
    for family in ("axial", "twist", "bending"):
        a, b = getattr(structured, family), getattr(dense, family)
        if b == 0.0:
            assert a == 0.0
        else:
            assert a == pytest.approx(b, rel=1e-9), family


@pytest.mark.parametrize("beta", [0.01, 1.0, 100.0])
def test_without_its_moment_the_shear_dashpot_damps_bending_less(maps, beta):
    """The fork's bending step is larger than the consistent bond's: the
    shear dashpot no longer damps the spheres' rotations."""
    for n in (11, 100):
        fork = critical_steps(maps["vv"], fiber(beta, n), "fork")
        guo = critical_steps(maps["vv"], fiber(beta, n), "guo")
        assert fork.bending > guo.bending
        assert fork.axial == guo.axial and fork.twist == guo.twist


@settings(max_examples=examples(25), deadline=None)
@given(n=st.integers(2, 40), beta=st.floats(0.0, 200.0), damping_mass=st.sampled_from(["full", "effective"]))
def test_the_infinite_fork_fiber_bounds_every_finite_one_for_vv(maps, n, beta, damping_mass):
    finite = critical_steps(maps["vv"], fiber(beta, n, damping_mass), "fork").dt_crit
    infinite = infinite_fiber_steps(maps["vv"], fiber(beta, None, damping_mass), "fork").dt_crit
    assert infinite <= finite * (1 + 1e-9)


@pytest.mark.parametrize("beta", [pytest.param(0.1, marks=pytest.mark.slow), 1.0, pytest.param(10.0, marks=pytest.mark.slow)])
def test_the_infinite_fork_fiber_bounds_long_ones_and_they_approach_it(maps, beta):
    infinite = infinite_fiber_steps(maps["vv"], fiber(beta, None), "fork").dt_crit
    for n in (1000, 10000):
        finite = critical_steps(maps["vv"], fiber(beta, n), "fork").dt_crit
        assert infinite <= finite * (1 + 1e-12)
        assert finite == pytest.approx(infinite, rel=1e-4)


def test_euler_on_long_fork_fibers_tends_to_unstable_at_every_step(maps):
    """The optical shear mode (spheres turning together against the shear
    springs) is undamped at q = 0 without the dashpot's moment; its Euler
    step vanishes like 1/N^2, and the infinite fiber's is 0."""
    steps = [critical_steps(maps["euler"], fiber(0.1, n), "fork").bending for n in (20, 40, 80)]
    assert steps[0] > steps[1] > steps[2] > 0
    assert steps[1] / steps[2] == pytest.approx(4.0, rel=0.1)
    assert infinite_fiber_steps(maps["euler"], fiber(0.1, None), "fork").bending == 0.0
    assert infinite_fiber_steps(maps["euler"], fiber(0.1, None), "guo").bending > 0.0


def _plane_wave_roots(terms, q, digits=60):
    """The continuous eigenvalues s of one bending plane wave, in
    ``digits``-digit arithmetic, from the fork's force law in the variables
    (Y, Theta) (not the library's symbol)."""
    import mpmath as mp

    with mp.workdps(digits):
        q = mp.mpf(q)
        z, zi = mp.exp(1j * q), mp.exp(-1j * q)
        m, j, lever = (mp.mpf(v) for v in (terms.mass, terms.inertia, terms.lever))
        (k_s, c_s), (k_b, c_b) = ((mp.mpf(v) for v in pair) for pair in (terms.shear, terms.bending))
        # bond (j, j+1): S = (z - 1) Y - lever (1 + z) Theta; the sphere's force (1 - zi)(k_s + s c_s) S,
        # its torque lever (1 + zi) k_s S (no dashpot moment) - 4 sin^2(q/2) (k_b + s c_b) Theta
        a, b = z - 1, -lever * (1 + z)
        four_sin2 = 4 * mp.sin(q / 2) ** 2
        # s^2 M X + s C X + K X = 0 with X = (Y, Theta)
        mass = mp.matrix([[m, 0], [0, j]])
        stiff = mp.matrix(
            [[-k_s * (1 - zi) * a, -k_s * (1 - zi) * b], [-k_s * lever * (1 + zi) * a, -k_s * lever * (1 + zi) * b + four_sin2 * k_b]]
        )
        damp = mp.matrix([[-c_s * (1 - zi) * a, -c_s * (1 - zi) * b], [0, four_sin2 * c_b]])
        system = mp.zeros(4)
        inverse = mass**-1
        kk, cc = inverse * stiff, inverse * damp
        for i in range(2):
            system[i, i + 2] = 1
            for col in range(2):
                system[2 + i, col], system[2 + i, 2 + col] = -kk[i, col], -cc[i, col]
        return mp.eig(system, left=False, right=False)


@pytest.mark.parametrize("damping_mass", ["full", "effective"])
@pytest.mark.parametrize("beta", [0.1, 10.0])
def test_the_forks_long_wave_limits_are_the_high_precision_ones(damping_mass, beta):
    """Optical branch at q -> 0: undamped, K~ = 4 l^2 k_s / J; acoustic
    branch: Euler's -2 Re s / |s|^2 tends to c_b/k_b + c_s/k_s."""
    import mpmath as mp

    terms = BondTerms.fork(fiber(beta, None, damping_mass))
    (k_opt, c_opt), (k_ac, c_ac) = long_wave_modes(terms)
    assert c_opt == 0.0
    assert k_opt == pytest.approx(4 * terms.lever**2 * terms.shear[0] / terms.inertia, rel=1e-14)
    roots = _plane_wave_roots(terms, 1e-6)
    acoustic = [s for s in roots if abs(s) < 1e-3 * math.sqrt(k_opt)]
    optical = [s for s in roots if abs(s) >= 1e-3 * math.sqrt(k_opt)]
    assert float(max(abs(s) for s in optical) ** 2) == pytest.approx(k_opt, rel=1e-8)
    euler = [float(-2 * mp.re(s) / abs(s) ** 2) for s in acoustic]
    assert min(euler) == pytest.approx(c_ac / k_ac, rel=1e-6)
    assert c_ac / k_ac == pytest.approx(terms.bending[1] / terms.bending[0] + terms.shear[1] / terms.shear[0], rel=1e-12)


def test_the_plane_wave_symbol_is_the_assembled_fiber_in_fourier_space():
    """A long periodic-looking fiber: the symbol's damping times a plane wave
    equals the assembled C applied to it, away from the ends."""
    f = fiber(2.0, 40)
    terms = BondTerms.fork(f)
    k, c = mass_scaled(*assemble(terms, 40, BLOCKS["bending"]))
    q = 2 * math.pi * 5 / 40
    wave = np.exp(1j * q * np.arange(40))
    for column in range(2):
        symbol_k, symbol_c = bending_symbol(terms, [q])
        # back from the variables (Y, -i Theta) of the real symbol
        u = np.diag([1.0, 1j])
        vector = np.zeros(80, complex)
        vector[column::2] = wave
        for matrix, symbol in ((k, symbol_k[0]), (c, symbol_c[0])):
            applied = matrix.dense() @ vector
            expected = np.kron(wave, (u @ symbol @ np.conj(u).T)[:, column])
            np.testing.assert_allclose(applied[10:70], expected[10:70], rtol=1e-10, atol=1e-10 * np.abs(expected).max())


def test_the_mirror_still_splits_the_forks_bending_block():
    even, odd = reflection_bases(6, BLOCKS["bending"])
    _, c = mass_scaled(*assemble(BondTerms.fork(fiber(1.0, 6)), 6, BLOCKS["bending"]))
    b = c.dense()
    assert np.abs(even.T @ b @ odd).max() < 1e-12 * np.abs(b).max()
    assert np.abs(odd.T @ b @ even).max() < 1e-12 * np.abs(b).max()


@pytest.mark.parametrize("model", [pytest.param("guo", marks=pytest.mark.slow), "fork"])  # 20000 steps each
@pytest.mark.parametrize("scheme", ["euler", "vv"])
def test_a_clamped_end_is_the_fixed_sphere_of_direct_stepping(maps, model, scheme):
    """A cantilever (sphere 0 held, as `fix freeze` holds it): every family
    against the dense solve and direct stepping of the clamped system."""
    f = fiber(0.5, 6)
    clamped = critical_steps(maps[scheme], f, model, clamped=(0,))
    dense = critical_steps(maps[scheme], f, model, "dense", clamped=(0,))
    assert clamped.dt_crit == pytest.approx(dense.dt_crit, rel=1e-9)
    w, b = full_system(f, model, clamped=(0,))
    assert w.shape == (30, 30)
    assert growth_rate(scheme, w, b, 0.99 * clamped.dt_crit, steps=STEPS) <= 1.0 + 1e-9
    assert growth_rate(scheme, w, b, 1.01 * clamped.dt_crit, steps=STEPS) > 1.0 + 2e-6


def test_a_clamp_must_leave_a_sphere_free(maps):
    with pytest.raises(ValueError, match="clamped"):
        critical_steps(maps["vv"], fiber(1.0, 2), "fork", clamped=(0, 1))
    with pytest.raises(ValueError, match="clamp"):
        critical_steps(maps["vv"], fiber(1.0, None), "fork", clamped=(0,))


def test_general_band_storage_round_trips():
    rng = np.random.default_rng(3)
    n, w = 9, 3
    dense = np.zeros((n, n))
    for i in range(n):
        for j in range(max(0, i - w), min(n, i + w + 1)):
            dense[i, j] = rng.normal()
    band = np.zeros((2 * w + 1, n))
    for i in range(n):
        for j in range(max(0, i - w), min(n, i + w + 1)):
            band[w + i - j, j] = dense[i, j]
    general = GeneralBanded(band)
    np.testing.assert_array_equal(general.dense(), dense)
    np.testing.assert_array_equal(general.sparse().toarray(), dense)
    scale = rng.uniform(0.5, 2.0, n)
    np.testing.assert_allclose(general.scaled(scale).dense(), np.diag(scale) @ dense @ np.diag(scale), rtol=1e-14)
    np.testing.assert_allclose(general.symmetric_part().dense(), 0.5 * (dense + dense.T), rtol=1e-14)
    sym = general.symmetric_part()
    assert isinstance(sym, Banded)
    np.testing.assert_allclose(GeneralBanded.of_symmetric(sym).dense(), sym.dense())
    assert not general.is_symmetric and GeneralBanded.of_symmetric(sym).is_symmetric
    assert general.gershgorin() == pytest.approx(np.abs(dense).sum(axis=1).max())


def test_the_unsymmetric_solver_gives_the_same_step_every_time(maps):
    """ARPACK's start vector is fixed: the same fiber gives the same number,
    call after call (the SLURM and local builds of the smoke study differed
    in the fork's bending steps before)."""
    steps = {critical_steps(maps["vv"], fiber(100.0, n), "fork").bending for n in (20, 20, 20)}
    assert len(steps) == 1
    long = {critical_steps(maps["vv"], fiber(50.0, 300), "fork").bending for _ in range(2)}
    assert len(long) == 1


@pytest.mark.parametrize("n", [9, 200])  # the dense path (numpy) and the banded one (LAPACK's band routines)
def test_symmetric_band_factor_solve_and_product_match_the_dense_matrix(n):
    from fiberdt.physics.banded import DENSE_ORDER

    assert (n <= DENSE_ORDER) == (n == 9)
    rng = np.random.default_rng(n)
    w = 3
    band = rng.normal(size=(w + 1, n))
    for offset in range(1, w + 1):
        band[w - offset, :offset] = 0.0  # unused corner of the storage
    matrix = Banded(band)
    dense = matrix.dense()
    gram = Banded(band.copy())
    gram.band[w] += np.abs(dense).sum(axis=1) + 1.0  # diagonally dominant: positive definite
    vector = rng.normal(size=n)
    np.testing.assert_allclose(matrix.matvec(vector), dense @ vector, rtol=1e-13, atol=1e-13)
    np.testing.assert_allclose(gram.solve(vector), np.linalg.solve(gram.dense(), vector), rtol=1e-12)
    assert gram.positive_definite()
    assert np.linalg.eigvalsh(dense)[0] < 0 and not matrix.positive_definite()
    shifted = Banded(gram.band.copy())
    shifted.band[w] -= np.linalg.eigvalsh(gram.dense())[0] * (1 + 1e-9)  # just past semidefinite
    assert not shifted.positive_definite()
