"""The 3D fiber (docs/method.md, section 9): a straight fiber of N spheres
along x, six degrees of freedom each, its bonds linearised about the
straight state.

Every bond contributes one spring and one dashpot per term (:data:`TERMS`),
each acting on a kinematic quantity (a vector over the degrees of freedom
of the two spheres): the axial extension, the shear in each plane, the
bending in each plane and the twist. Stiffness and damping matrices are
assembled from these terms in code, never typed. Axial, twist and the two
bending planes touch disjoint degrees of freedom, so the assembled system
falls into independent blocks (:data:`BLOCKS`); the two bending planes are
mirror images and share their spectrum.

Per unit mass, ``W = -M^-1 K`` and ``B = -M^-1 C``; in mass-scaled
coordinates (``M^(1/2)`` times the state, a similarity of every
amplification matrix) both are symmetric, and the derived block maps of
:mod:`fiberdt.physics.amplification` apply unchanged. In a bending plane ``K`` and
``C`` are not proportional, so the modal shortcut of the axial chain does
not apply there; three solvers do:

* dense, any scheme: :class:`fiberdt.physics.stability.DenseSolver` on the block;
* exact velocity Verlet (``vv``), O(N) per evaluation: the scheme's map has
  an eigenvalue on the unit circle only at ``-1`` (for ``beta > 0``), where
  its determinant vanishes exactly when ``dt^2 K~ + 2 dt C~`` has the
  eigenvalue 4. That matrix grows with ``dt``, so the critical step is the
  one root of ``lambda_max(dt^2 K~ + 2 dt C~) = 4``, found on the banded
  matrix (docs/method.md, section 9, gives the proof; the tests compare it
  with the dense solve);
* explicit Euler: its map is ``I + dt J``, so its eigenvalues are
  ``1 + dt s`` for the eigenvalues ``s`` of the continuous system, and the
  critical step is ``min_s -2 Re(s) / |s|^2``: one eigen solve instead of
  one per bisection step.

For an infinitely long fiber, plane waves of wavenumber ``q`` give a 2x2
(1x1 for axial and twist) problem per ``q``; the worst ``q`` bounds the
fiber. For ``vv`` that bound is below the critical step of every finite N
(the Rayleigh quotient of a finite free fiber never exceeds the infinite
fiber's band, docs/method.md, section 9), so it is the conservative step
for any length.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .amplification import AmplificationMaps
from .banded import Banded, GeneralBanded
from .bonds import BondTerms, bond_kinematics
from .chain import Chain
from .fiber import Fiber
from .stability import DenseSolver, _rigid_complement, bisect_boundary, chain_critical_time_step, mode_critical_omega_dt

#: Degrees of freedom of one sphere: translations, then rotations about x, y, z.
DOFS = ("x", "y", "z", "rx", "ry", "rz")
#: The independent blocks and the degrees of freedom each holds.
BLOCKS = {"axial": ("x",), "twist": ("rx",), "bending": ("y", "rz"), "bending_z": ("z", "ry")}
#: The mode families reported (the second bending plane mirrors the first).
FAMILIES = ("axial", "twist", "bending")
SOLVERS = ("structured", "dense")
#: Above this many spheres the fork's Verlet bending solver starts from the
#: infinite fiber's step (its roots crowd; vv_critical_step_unsymmetric).
LONG_FIBER = 200


def assemble(
    terms: BondTerms, spheres: int, dofs: tuple[str, ...] = DOFS, clamped: tuple[int, ...] = ()
) -> tuple[Banded, Banded | GeneralBanded, np.ndarray]:
    """Stiffness ``K``, damping ``C`` (banded) and the diagonal of the mass
    matrix of the fiber, over the degrees of freedom ``dofs`` of every
    sphere (ordered sphere by sphere, so a bond couples rows less than
    ``2 len(dofs)`` apart). A term that would couple ``dofs`` with a degree
    of freedom outside them is an error: blocks must be closed.

    Each term adds ``k a a^T`` to ``K`` and ``c d a^T`` to ``C``, with ``a``
    the kinematic quantity it acts on (:func:`fiberdt.physics.bonds.bond_kinematics`)
    and ``d`` where its dashpot pushes (:meth:`BondTerms.dashpot_coefficients`:
    ``a`` itself, or only its translations for the fork's shear dashpot, which
    makes ``C`` unsymmetric: a :class:`GeneralBanded`). The spheres in
    ``clamped`` (indices) are held fixed, as ``fix freeze`` holds an atom:
    their rows and columns are left out.
    """
    width = len(dofs)
    bandwidth = 2 * width - 1
    size = spheres * width
    stiffness = np.zeros((bandwidth + 1, size))
    damping = np.zeros((2 * bandwidth + 1, size))  # general band storage; folded to symmetric when it is
    first = np.arange(spheres - 1) * width
    for name, coefficients in bond_kinematics(terms.lever):
        inside = [d in dofs for _, d in coefficients]
        if not any(inside):
            continue
        if not all(inside):
            raise ValueError(f"the {name} term couples {sorted({d for _, d in coefficients})} with degrees of freedom outside {dofs}")
        k, c = getattr(terms, name)
        local = [(sphere * width + dofs.index(dof), value) for (sphere, dof), value in coefficients.items()]
        pushed = [
            (sphere * width + dofs.index(dof), value) for (sphere, dof), value in terms.dashpot_coefficients(name, coefficients).items()
        ]
        for row, a in local:
            for col, b in local:
                if row <= col:
                    stiffness[bandwidth + row - col, first + col] += k * a * b
        for row, a in pushed:
            for col, b in local:
                damping[bandwidth + row - col, first + col] += c * a * b
    mass = np.array([terms.dof_mass(d) for _ in range(spheres) for d in dofs])
    k_band, c_band = Banded(stiffness), GeneralBanded(damping)
    if terms.shear_dashpot_moment:
        c_band = c_band.upper()  # symmetric by construction: d = a for every term
    if clamped:
        keep = np.array([i for i in range(size) if i // width not in set(clamped)])
        return _restricted(k_band, keep), _restricted(c_band, keep), mass[keep]
    return k_band, c_band, mass


def _restricted(matrix: Banded | GeneralBanded, keep: np.ndarray) -> Banded | GeneralBanded:
    """The rows and columns ``keep`` (sorted) of a banded matrix, banded
    again (removing whole spheres keeps the band)."""
    general = matrix if isinstance(matrix, GeneralBanded) else GeneralBanded.of_symmetric(matrix)
    dense = general.dense()[np.ix_(keep, keep)]
    w = general.bandwidth
    band = np.zeros((2 * w + 1, keep.size))
    for offset in range(-w, w + 1):
        diagonal = np.diagonal(dense, offset)
        if offset >= 0:
            band[w - offset, offset:] = diagonal
        else:
            band[w - offset, : keep.size + offset] = diagonal
    result = GeneralBanded(band)
    return result.symmetric_part() if isinstance(matrix, Banded) else result


def mass_scaled(stiffness: Banded, damping: Banded | GeneralBanded, mass: np.ndarray) -> tuple[Banded, Banded | GeneralBanded]:
    """``K~ = M^-1/2 K M^-1/2`` and ``C~ = M^-1/2 C M^-1/2``, a similarity of
    every amplification matrix (per unit mass ``W~ = -K~``, ``B~ = -C~``);
    ``K~`` is symmetric and positive semidefinite, ``C~`` too for a bond whose
    dashpots carry their moments."""
    scale = 1.0 / np.sqrt(mass)
    return stiffness.scaled(scale), damping.scaled(scale)


def _chain(terms: BondTerms, family: str, spheres: int) -> Chain:
    """The axial or twist block as a chain: one body per sphere."""
    k, c = getattr(terms, family)
    body = terms.mass if family == "axial" else terms.inertia
    return Chain(spheres, math.sqrt(k / body), c / (2.0 * math.sqrt(k * body)), "full")


# ------------------------------------------------------------ bending solvers


def vv_critical_step(stiffness, damping, rtol: float = 1e-14):
    """Critical step (s) of the exact velocity-Verlet map for the mass-scaled
    ``K~ = stiffness``, ``C~ = damping`` (symmetric, positive semidefinite):
    the root of ``lambda_max(dt^2 K~ + 2 dt C~) = 4``.

    ``4 I - dt^2 K~ - 2 dt C~`` is positive definite exactly below the root
    and loses definiteness above it (it decreases with ``dt``), so the root
    is bisected on its definiteness: for :class:`Banded` matrices by whether
    their Cholesky factor exists (:meth:`Banded.positive_definite`, O(N) per
    step);
    for a stack of small dense matrices (shape ``(..., n, n)``, one problem
    each) by their eigenvalues, all problems at once.
    """
    if isinstance(stiffness, Banded):
        identity = np.zeros_like(stiffness.band)
        identity[stiffness.bandwidth] = 4.0

        def stable(dt):
            return Banded(identity - dt * dt * stiffness.band - 2.0 * dt * damping.band).positive_definite()

        k_max, c_max = stiffness.gershgorin(), damping.gershgorin()
        return float(_bisect_definite(stable, np.float64(k_max), np.float64(c_max), rtol))

    stiffness, damping = np.asarray(stiffness, dtype=float), np.asarray(damping, dtype=float)
    n = stiffness.shape[-1]
    identity = 4.0 * np.eye(n)

    def stable(dt):
        matrix = identity - (dt * dt)[..., None, None] * stiffness - (2.0 * dt)[..., None, None] * damping
        return np.linalg.eigvalsh(matrix)[..., 0] > 0.0

    k_max = np.abs(stiffness).sum(axis=-1).max(axis=-1)
    c_max = np.abs(damping).sum(axis=-1).max(axis=-1)
    result = _bisect_definite(stable, k_max, c_max, rtol)
    return float(result) if np.ndim(result) == 0 else result


def _bisect_definite(stable, k_max, c_max, rtol):
    """The first ``dt`` where ``stable(dt)`` turns false, to ``rtol``, for
    one problem or an array of them; ``k_max``, ``c_max`` bound the
    matrices' largest eigenvalues (Gershgorin)."""
    k_max, c_max = np.asarray(k_max, dtype=float), np.asarray(c_max, dtype=float)
    with np.errstate(divide="ignore"):
        # below this step even the bounds keep the matrix definite
        low = np.where((k_max > 0) | (c_max > 0), 4.0 / (c_max + np.sqrt(c_max * c_max + 4.0 * k_max)), np.inf)
    finite = np.isfinite(low)
    low = np.where(finite, low, 1.0)
    for _ in range(200):
        ok = stable(low) | ~finite
        if np.all(ok):
            break
        low = np.where(ok, low, low / 2.0)
    high = 2.0 * low
    for _ in range(200):
        grow = stable(high) & finite
        if not np.any(grow):
            break
        low, high = np.where(grow, high, low), np.where(grow, 2.0 * high, high)
    low, high = bisect_boundary(stable, low, high, rtol, active=finite)
    return np.where(finite, high, np.inf)


def sparse_congruence(basis: np.ndarray, matrix: np.ndarray) -> np.ndarray:
    """``basis.T @ matrix @ basis`` for a basis with a few entries per
    column (a mirror basis has one or two): O(entries x n) instead of two
    dense products (a fifth of the 3D Euler DOE's time at N = 500)."""
    rows, columns = np.nonzero(basis)
    values = basis[rows, columns]
    left = np.zeros((basis.shape[1], matrix.shape[1]))
    np.add.at(left, columns, values[:, None] * matrix[rows])
    out = np.zeros((basis.shape[1], basis.shape[1]))
    np.add.at(out.T, columns, values[:, None] * left[:, rows].T)
    return out


def reflection_bases(spheres: int, dofs: tuple[str, ...]) -> tuple[np.ndarray, np.ndarray]:
    """Orthonormal bases of the even and odd subspaces of the mirror that
    maps sphere i to sphere N-1-i (translations along the fiber and
    rotations about it, x and rx, and rotations about y and z change sign;
    y and z do not). Every bond term is mirror-symmetric, so the assembled
    matrices commute with the mirror and split into the two subspaces."""
    width = len(dofs)
    even, odd = [], []
    for i in range((spheres + 1) // 2):
        j = spheres - 1 - i
        for k, dof in enumerate(dofs):
            sign = 1.0 if dof in ("y", "z") else -1.0
            a, b = i * width + k, j * width + k
            if a == b:
                (even if sign > 0 else odd).append({a: 1.0})
            else:
                even.append({a: math.sqrt(0.5), b: sign * math.sqrt(0.5)})
                odd.append({a: math.sqrt(0.5), b: -sign * math.sqrt(0.5)})
    bases = []
    for vectors in (even, odd):
        basis = np.zeros((spheres * width, len(vectors)))
        for column, entries in enumerate(vectors):
            for row, value in entries.items():
                basis[row, column] = value
        bases.append(basis)
    return bases[0], bases[1]


def euler_critical_step(stiffness: np.ndarray, damping: np.ndarray):
    """Critical step (s) of explicit Euler for the mass-scaled ``K~``, ``C~``
    (rigid modes already removed; or a stack of such problems, shape
    ``(..., n, n)``): ``min_s -2 Re(s) / |s|^2`` over the eigenvalues ``s``
    of the continuous system ``s^2 + C~ s + K~ = 0``."""
    stiffness, damping = np.asarray(stiffness, dtype=float), np.asarray(damping, dtype=float)
    n = stiffness.shape[-1]
    zeros = np.zeros_like(stiffness)
    identity = np.broadcast_to(np.eye(n), stiffness.shape)
    system = np.concatenate([np.concatenate([zeros, identity], axis=-1), np.concatenate([-stiffness, -damping], axis=-1)], axis=-2)
    s = np.linalg.eigvals(system)
    with np.errstate(divide="ignore", invalid="ignore"):
        bound = np.where(np.abs(s) > 0, np.maximum(-2.0 * s.real, 0.0) / (np.abs(s) ** 2), np.inf)
    result = bound.min(axis=-1)
    return float(result) if np.ndim(result) == 0 else result


def _is_scheme(maps: AmplificationMaps, expected) -> bool:
    """Whether the derived maps are the block form ``expected(W, B, dt)`` the
    structured solver's proof assumes (checked on a random system)."""
    # generic fixed matrices (numpy.random would cost a CLI run 16 ms of imports)
    a, b = np.sin(np.arange(1.0, 10.0)).reshape(3, 3), np.cos(np.arange(2.0, 11.0)).reshape(3, 3)
    w, c, dt = -(a @ a.T), -(b @ b.T), 0.37
    return bool(np.allclose(maps.block_matrix(w, c, dt), expected(w, c, dt), rtol=1e-13, atol=1e-13))


def _leapfrog(w, b, dt):
    identity = np.eye(w.shape[0])
    return np.block([[identity + dt**2 * w, dt * identity + dt**2 * b], [dt * w, identity + dt * b]])


def _euler(w, b, dt):
    identity = np.eye(w.shape[0])
    return np.block([[identity, dt * identity], [dt * w, identity + dt * b]])


def structured_scheme(maps: AmplificationMaps) -> str | None:
    """``vv`` or ``euler`` when the derived maps are those a structured
    solver applies to, else None (the dense solver serves)."""
    if _is_scheme(maps, _leapfrog):
        return "vv"
    if _is_scheme(maps, _euler):
        return "euler"
    return None


def vv_critical_step_unsymmetric(stiffness: Banded, damping: GeneralBanded, rtol: float = 1e-14, estimate: float | None = None) -> float:
    """Critical step (s) of the exact velocity-Verlet map when the
    mass-scaled damping ``C~`` is not symmetric (the fork's bond): the first
    ``dt`` at which ``-1`` is an eigenvalue of the map, i.e. the smallest
    real root of ``det(dt^2 K~ + 2 dt C~ - 4 I) = 0`` (docs/method.md,
    section 10). O(N) per fiber, no N x N matrix:

    * a lower bound: every eigenvalue ``mu`` of ``dt^2 K~ + 2 dt C~`` has
      ``Re mu <= lambda_max(dt^2 K~ + 2 dt C~_s)`` with ``C~_s`` the
      symmetric part (Bendixson), so no real root lies below the root of
      ``lambda_max(...) = 4``, found on banded Cholesky factors;
    * the roots nearest that bound: the quadratic eigenvalue problem
      linearised as ``A z = dt B z``, ``A = [[0, I], [4 I, -2 C~]]``,
      ``B = [[I, 0], [0, K~]]``, by shift-invert Arnoldi (a sparse LU of
      ``A - sigma B``). The smallest real root found is the smallest of all
      when a root farther from the shift was found too (any root between
      would be nearer, hence found); otherwise more roots are asked for;
    * polished by bisection on the sign of the banded LU determinant, which
      changes at an isolated root.

    A long fiber's roots crowd together (its band edge), and Arnoldi
    separates them slowly from a shift 2 % below them. ``estimate``, a step
    known to lie just below the smallest root (the infinite fiber's, which
    the tests show is below every finite fork fiber's), moves the shift there;
    then roots between the Bendixson bound and the shift are excluded by the
    determinant's sign, which is the same at both (an even number of roots
    between them, and none found by the tests).

    That the map turns unstable at ``-1`` first (and not at a complex point
    of the unit circle, which the unsymmetric damping would allow) is not
    proven for this bond: the tests compare this step with the spectral
    radius of the whole map and with direct stepping.
    """
    from scipy.sparse import bmat, identity
    from scipy.sparse.linalg import LinearOperator, eigs, splu

    lower = vv_critical_step(stiffness, damping.symmetric_part(), rtol)
    if not math.isfinite(lower):
        return math.inf
    sigma = lower * (1.0 - 1e-9)
    if estimate is not None and estimate * (1.0 - 1e-7) > sigma:
        shifted = estimate * (1.0 - 1e-7)
        if _determinant_sign(stiffness, damping, sigma) == _determinant_sign(stiffness, damping, shifted):
            sigma = shifted
    n = stiffness.size
    k, c, eye = stiffness.sparse(), damping.sparse(), identity(n, format="csc")
    a = bmat([[None, eye], [4.0 * eye, -2.0 * c]], format="csc")
    b = bmat([[eye, None], [None, k]], format="csc")
    factor = splu((a - sigma * b).tocsc())
    operator = LinearOperator((2 * n, 2 * n), matvec=lambda z: factor.solve(b @ z), dtype=float)
    wanted = min(12, 2 * n - 2)
    # ARPACK starts from a random vector unless given one: a fixed one makes
    # the step the same number on every run (a seeded draw, not a constant:
    # a mirror-symmetric start would miss the odd modes)
    start = np.random.default_rng(0).standard_normal(2 * n)
    while True:
        # clustered roots (a long fiber's band edge) converge slowly to full
        # precision; the bisection below polishes the one that matters
        nu = eigs(
            operator,
            k=wanted,
            ncv=min(2 * n, 4 * wanted + 1),
            which="LM",
            return_eigenvectors=False,
            tol=1e-9,
            maxiter=100 * n + 1000,
            v0=start,
        )
        with np.errstate(divide="ignore"):
            roots = sigma + 1.0 / nu
        real = np.isfinite(roots) & (np.abs(roots.imag) <= 1e-9 * np.abs(roots)) & (roots.real >= sigma)
        farthest = float(np.max(np.abs(roots[np.isfinite(roots)] - sigma)))
        if np.any(real) and float(np.min(roots.real[real])) - sigma < farthest:
            root = float(np.min(roots.real[real]))
            break
        if wanted >= 2 * n - 2:
            raise ArithmeticError("no real root of the velocity-Verlet stability boundary found")
        wanted = min(2 * wanted, 2 * n - 2)
    return _polish_determinant_root(stiffness, damping, root, rtol)


def _determinant_sign(stiffness: Banded, damping: GeneralBanded, dt: float) -> float:
    """The sign of ``det(4 I - dt^2 K~ - 2 dt C~)`` from a banded LU factor
    (0 where it is singular)."""
    from scipy.linalg.lapack import dgbtrf

    w, n = damping.bandwidth, damping.size
    matrix = -(dt * dt) * GeneralBanded.of_symmetric(stiffness).band - (2.0 * dt) * damping.band
    matrix[w] += 4.0
    lu, pivots, info = dgbtrf(np.vstack([np.zeros((w, n)), matrix]), w, w)
    if info > 0:
        return 0.0
    swaps = np.count_nonzero(pivots != np.arange(n))
    return float(np.prod(np.sign(lu[2 * w]))) * (-1.0) ** swaps


def _polish_determinant_root(stiffness: Banded, damping: GeneralBanded, root: float, rtol: float) -> float:
    """``root`` refined by bisection on the sign of ``det(4 I - dt^2 K~ -
    2 dt C~)`` (banded LU) where that sign changes across it; else as given."""

    def sign(dt):
        return _determinant_sign(stiffness, damping, dt)

    low, high = root * (1.0 - 1e-7), root * (1.0 + 1e-7)
    s_low, s_high = sign(low), sign(high)
    if s_low == 0.0 or s_high == 0.0 or s_low == s_high:
        return root
    low, high = bisect_boundary(lambda dt: np.asarray(sign(float(dt)) == s_low), low, high, rtol)
    return float(high)


def block_critical_step(
    maps: AmplificationMaps,
    stiffness: Banded,
    damping: Banded | GeneralBanded,
    mass: np.ndarray,
    dofs: tuple[str, ...],
    solver: str,
    mirror: bool = True,
    estimate: float | None = None,
) -> float:
    """Critical step (s) of one assembled block (over ``dofs`` of every
    sphere) under a scheme. ``mirror``: the block is symmetric under the
    fiber's mirror (free ends), so the dense Euler route may split it.
    ``estimate``: a step just below the block's (the unsymmetric Verlet
    solver starts its search there; :func:`vv_critical_step_unsymmetric`)."""
    k, c = mass_scaled(stiffness, damping, mass)
    kind = structured_scheme(maps) if solver == "structured" else None
    if kind == "vv":
        return vv_critical_step(k, c) if isinstance(c, Banded) else vv_critical_step_unsymmetric(k, c, estimate=estimate)
    if kind == "euler" and not c.any_nonzero():
        # undamped: the continuous eigenvalues are imaginary, |1 + dt s| > 1 for every dt > 0
        return 0.0
    w, b = -k.dense(), -c.dense()
    if kind == "euler":
        # the continuous spectrum of each mirror half separately: a quarter of the cost
        halves = reflection_bases(mass.size // len(dofs), dofs) if mirror else (np.eye(mass.size),)
        steps = []
        for half in halves:
            hw, hb = sparse_congruence(half, w), sparse_congruence(half, b)
            basis = _rigid_complement(hw, hb)
            if basis.shape[1]:
                steps.append(euler_critical_step(-(basis.T @ hw @ basis), -(basis.T @ hb @ basis)))
        return min(steps)
    return DenseSolver(maps, w, b).critical_time_step()


def stacked_critical_steps(
    maps: AmplificationMaps, stiffness: np.ndarray, damping: np.ndarray, rtol: float = 1e-12, minimum_only: bool = False
) -> np.ndarray:
    """Critical steps (s) of a stack of small mass-scaled problems ``K~``,
    ``C~`` (shape ``(m, n, n)``, damping symmetric or not) under any scheme:
    the first ``dt`` at which the spectral radius of the scheme's map
    exceeds 1, bisected for all problems at once (one stacked eigenvalue
    solve per step, over the problems still open). As
    :class:`fiberdt.physics.stability.DenseSolver`: a spectral radius up to
    ``1 + 1e-10`` counts as stable while marginal modes sit at 1 (undamped),
    the crossing of exactly 1 is taken where every mode is damped below it,
    and a problem unstable at ``1e-3`` of ``2 / rate`` has step 0 (unstable
    at every step). ``minimum_only``: only the smallest step is wanted;
    problems whose bracket lies above another's are dropped and reported as
    ``inf``."""
    stiffness, damping = np.asarray(stiffness, dtype=float), np.asarray(damping, dtype=float)
    m, n = stiffness.shape[0], stiffness.shape[-1]
    tolerance = 1e-10
    rate = np.maximum(np.sqrt(np.abs(np.linalg.eigvals(stiffness)).max(axis=-1)), np.abs(np.linalg.eigvals(damping)).max(axis=-1))
    rate = np.where(rate > 0, rate, 1.0)
    letters = {"W": -stiffness, "B": -damping}
    products = {"": np.broadcast_to(np.eye(n), (m, n, n))}
    for word in sorted(maps.words, key=len):
        for length in range(1, len(word) + 1):
            if word[:length] not in products:
                products[word[:length]] = products[word[: length - 1]] @ letters[word[length - 1]]

    def radius(dt: np.ndarray, rows: np.ndarray) -> np.ndarray:
        matrix = np.zeros((rows.size, 2 * n, 2 * n))
        for i, row in enumerate(maps.blocks):
            for j, entry in enumerate(row):
                for coefficient, power, word in entry:
                    matrix[:, i * n : (i + 1) * n, j * n : (j + 1) * n] += (coefficient * dt**power)[:, None, None] * products[word][rows]
        return np.abs(np.linalg.eigvals(matrix)).max(axis=-1)

    every = np.arange(m)
    # a stable step to start from: 1 / rate, halved while unstable, down to
    # the floor 1e-3 * 2 / rate, below which the problem counts as unstable
    # at every step
    floor = 1e-3 * 2.0 / rate
    low = 1.0 / rate
    never = np.zeros(m, dtype=bool)
    shrinking = every
    while shrinking.size:
        unstable = radius(low[shrinking], shrinking) > 1.0 + tolerance
        shrinking = shrinking[unstable]
        below = low[shrinking] / 2.0 < floor[shrinking]
        never[shrinking[below]] = True
        shrinking = shrinking[~below]
        low[shrinking] /= 2.0
    if minimum_only and np.any(never):
        return np.where(never, 0.0, np.inf)
    high = 2.0 * low
    growing = every[~never]
    bracketed = np.zeros(m, dtype=bool)
    for _ in range(60):
        if minimum_only and np.any(bracketed):
            # a problem still stable above another's bracket cannot be the smallest
            growing = growing[low[growing] <= np.min(high[bracketed])]
        if not growing.size:
            break
        stable = radius(high[growing], growing) <= 1.0 + tolerance
        bracketed[growing[~stable]] = True
        grown = growing[stable]
        low[grown], high[grown] = high[grown], 2.0 * high[grown]
        growing = grown
    live = every[bracketed] if minimum_only else every[~never]
    offset = np.ones(m)
    offset[live] = np.where(radius(low[live], live) < 1.0 - tolerance, 1.0, 1.0 + tolerance)
    for _ in range(200):
        if minimum_only:
            live = live[low[live] <= np.min(high[live])]
        open_ = live[high[live] - low[live] > rtol * low[live]]
        if not open_.size:
            break
        middle = 0.5 * (low[open_] + high[open_])
        stable = radius(middle, open_) <= offset[open_]
        low[open_[stable]], high[open_[~stable]] = middle[stable], middle[~stable]
    result = np.where(never, 0.0, high)
    if minimum_only:
        result = np.where(np.isin(every, live) | never, result, np.inf)
    return result


# -------------------------------------------------------------- the fiber


@dataclass(frozen=True)
class Fiber3DStep:
    """Critical steps (s) of each mode family, the fiber's (their minimum)
    and the family that binds."""

    axial: float
    twist: float
    bending: float

    @property
    def dt_crit(self) -> float:
        """The fiber's critical step, s."""
        return min(self.axial, self.twist, self.bending)

    @property
    def binding_mode(self) -> str:
        """The family whose modes limit the step (ties: axial, twist, bending)."""
        steps = {"axial": self.axial, "twist": self.twist, "bending": self.bending}
        return min(steps, key=lambda family: (steps[family], FAMILIES.index(family)))


def critical_steps(
    maps: AmplificationMaps,
    fiber: Fiber,
    model: str = "guo",
    solver: str = "structured",
    glued=None,
    clamped: tuple[int, ...] = (),
) -> Fiber3DStep:
    """Critical step of each mode family of a finite 3D fiber.

    Parameters
    ----------
    maps : AmplificationMaps
        The scheme.
    fiber : Fiber
        Material, modulus, damping and ``spheres`` (finite; see
        :func:`infinite_fiber_steps` for ``None``).
    model : str
        One of :data:`fiberdt.physics.bonds.BOND_MODELS`: ``guo`` (Guo's
        bond), ``composite`` (the LIGGGHTS fiber as built) or ``fork`` (the
        author's LIGGGHTS fork as its code computes it).
    solver : str
        ``structured`` (modal chains, exact fast bending solvers where they
        apply, dense otherwise) or ``dense`` (every block densely: the oracle).
    glued : GluedBondModel, optional
        The composite bond's composition (default: the study's defaults).
    clamped : tuple of int
        Spheres held fixed (``fix freeze``), e.g. ``(0,)`` for a cantilever.
    """
    if solver not in SOLVERS:
        raise ValueError(f"unknown 3D solver {solver!r}; known: {', '.join(SOLVERS)}")
    if fiber.spheres is None:
        if clamped:
            raise ValueError("an infinite fiber has no end to clamp")
        return infinite_fiber_steps(maps, fiber, model, glued)
    clamped = tuple(sorted(set(clamped)))
    if any(not 0 <= i < fiber.spheres for i in clamped) or len(clamped) == fiber.spheres:
        raise ValueError(f"clamped spheres {clamped} must be some, not all, of 0 .. {fiber.spheres - 1}")
    terms = BondTerms.of(fiber, model, glued)
    steps = {}
    for family in ("axial", "twist", "bending"):
        dofs = BLOCKS[family]
        if family != "bending" and solver == "structured" and not clamped:
            steps[family] = chain_critical_time_step(maps, _chain(terms, family, fiber.spheres), "modal")
        else:
            block = assemble(terms, fiber.spheres, dofs, clamped)
            estimate = None
            if family == "bending" and not terms.shear_dashpot_moment and not clamped and fiber.spheres > LONG_FIBER:
                estimate = infinite_bending_step(maps, terms)[0]
            steps[family] = block_critical_step(maps, *block, dofs, solver, mirror=not clamped, estimate=estimate)
    return Fiber3DStep(**steps)


class SpectralRadius:
    """The largest spectral radius, per step, of the amplification matrices
    of a finite fiber's mode ``families`` at step ``dt``: the growth factor
    per step of its least stable mode (rigid-body modes removed; below 1
    every mode decays, 1 is marginal, above 1 one grows). Dense, so any
    scheme; a few milliseconds per step for the LIGGGHTS fibers (the
    oracle of the LIGGGHTS run lengths, which test the predicted step)."""

    def __init__(self, maps: AmplificationMaps, fiber: Fiber, families: tuple[str, ...], model: str = "composite", glued=None) -> None:
        if fiber.spheres is None:
            raise ValueError("the spectral radius needs a finite number of spheres")
        unknown = [f for f in families if f not in FAMILIES]
        if unknown or not families:
            raise ValueError(f"unknown mode families {unknown or families!r}; known: {', '.join(FAMILIES)}")
        terms = BondTerms.of(fiber, model, glued)
        self._solvers = []
        for family in families:
            k, c = mass_scaled(*assemble(terms, fiber.spheres, BLOCKS[family]))
            self._solvers.append(DenseSolver(maps, -k.dense(), -c.dense()))

    def __call__(self, dt: float) -> float:
        """Largest spectral radius over the families at step ``dt`` (s)."""
        return max(solver.spectral_radius(dt) for solver in self._solvers)


# -------------------------------------------------------- the infinite fiber


def bending_symbol(terms: BondTerms, q) -> tuple[np.ndarray, np.ndarray]:
    """Mass-scaled 2x2 stiffness (symmetric) and damping of the plane waves
    of a bending plane, for every wavenumber of ``q`` (shape ``(len(q), 2,
    2)``), real.

    For ``(y, theta)_j = (Y, Theta) exp(i q j)`` the shear strain of a bond
    is ``exp(i q (j + 1/2)) 2 i (sin(q/2) Y - l cos(q/2) (-i Theta))`` and its
    bending ``exp(i q (j + 1/2)) 2 i sin(q/2) (-i Theta)``: in the variables
    ``(Y, -i Theta)`` (a unitary change, which keeps every eigenvalue of
    every scheme's map) both are real vectors times a common phase, which
    drops out of the matrices ``conj(d) a^T``. The damping is symmetric too,
    except for a shear dashpot without moment (the fork's), which pushes
    the ``y`` row only.
    """
    half = np.atleast_1d(np.asarray(q, dtype=float)) / 2.0
    scale = 1.0 / np.sqrt(np.array([terms.mass, terms.inertia]))
    sine, cosine = np.sin(half), np.cos(half)
    shear = 2.0 * np.stack([sine, -terms.lever * cosine], axis=-1) * scale
    bending = 2.0 * np.stack([np.zeros_like(sine), sine], axis=-1) * scale
    pushed_shear = shear if terms.shear_dashpot_moment else shear * np.array([1.0, 0.0])
    stiffness = np.zeros((half.size, 2, 2))
    damping = np.zeros((half.size, 2, 2))
    for vector, pushed, (k, c) in ((shear, pushed_shear, terms.shear), (bending, bending, terms.bending)):
        stiffness += k * vector[:, :, None] * vector[:, None, :]
        damping += c * pushed[:, :, None] * vector[:, None, :]
    return stiffness, damping


def _steps_of(
    maps: AmplificationMaps, stiffness: np.ndarray, damping: np.ndarray, rtol: float = 1e-12, minimum_only: bool = False
) -> np.ndarray:
    """Critical steps (s) of a stack of small mass-scaled problems ``K~``,
    ``C~``: the structured criteria where they hold (velocity Verlet with
    symmetric damping, explicit Euler; full precision), the stacked
    spectral radius else (to ``rtol``; ``minimum_only``: steps above the
    smallest may be reported as ``inf``)."""
    if _structured_stack(maps, damping):
        if structured_scheme(maps) == "vv":
            return np.atleast_1d(vv_critical_step(stiffness, damping))
        return np.atleast_1d(euler_critical_step(stiffness, damping))
    return stacked_critical_steps(maps, stiffness, damping, rtol, minimum_only)


def _structured_stack(maps: AmplificationMaps, damping: np.ndarray) -> bool:
    """Whether :func:`_steps_of` solves this stack by a structured criterion."""
    kind = structured_scheme(maps)
    if kind == "euler":
        return True
    symmetric = np.allclose(damping, np.swapaxes(damping, -1, -2), rtol=0, atol=1e-14 * max(1.0, float(np.abs(damping).max())))
    return kind == "vv" and symmetric


def _bending_steps_at(maps: AmplificationMaps, terms: BondTerms, qs: np.ndarray, rtol: float = 1e-12) -> np.ndarray:
    return _steps_of(maps, *bending_symbol(terms, qs), rtol, minimum_only=True)


def long_wave_modes(terms: BondTerms) -> tuple[tuple[float, float], tuple[float, float]]:
    """Mass-scaled ``(stiffness, damping)`` of the two bending branches as
    ``q -> 0``, where the symbol loses them to round-off (the acoustic
    branch's terms vanish like ``q^4`` beside the optical branch's).

    The optical branch tends to the pure shear mode at ``q = 0``: the
    spheres turn together against the shear springs, ``K~ = 4 l^2 k_s / J``,
    damped by the shear dashpot's moment ``C~ = 4 l^2 c_s / J`` (undamped for
    the fork's bond, whose shear dashpot puts no moment on the spheres).
    The acoustic branch tends to pure bending, its shear strain vanishing
    faster than its curvature: its frequency tends to zero (``omega = q^2
    sqrt(k_b / (4 l^2 m))``) and its damping-to-stiffness ratio to the
    bending term's ``c_b / k_b``; for the fork's bond to ``c_b / k_b + c_s /
    k_s``, as its shear dashpot, acting on the spheres' centres only, damps
    the long waves' transverse motion (docs/method.md, section 10, derives
    both). It is returned as a scalar mode of that ratio, slow (``K~`` at
    most 1e-8 of the optical branch's) and deeply underdamped (``C~^2 <=
    1e-4 K~``), as long waves are. Under explicit Euler its step ``C~/K~`` is
    the limit; under velocity Verlet it is far above every other mode's.
    """
    scale = 4.0 * terms.lever**2 / terms.inertia
    optical = (scale * terms.shear[0], scale * terms.shear[1] if terms.shear_dashpot_moment else 0.0)
    k_b, c_b = terms.bending
    ratio = c_b / k_b if terms.shear_dashpot_moment else c_b / k_b + terms.shear[1] / terms.shear[0]
    stiffness = 1e-8 * (optical[0] or k_b / terms.inertia)
    if ratio * math.sqrt(stiffness) > 1e-2:  # C~^2 = ratio^2 K~^2 <= 1e-4 K~
        stiffness = (1e-2 / ratio) ** 2
    acoustic = (stiffness, stiffness * ratio)
    return optical, acoustic


def infinite_bending_step(maps: AmplificationMaps, terms: BondTerms, grid: int = 257, refinements: int = 3) -> tuple[float, float]:
    """The smallest critical step (s) over the wavenumbers ``q`` in [0, pi]
    of a bending plane of an infinite fiber, and the ``q`` where it is: a
    grid, refined ``refinements`` times around its smallest value, and the
    long-wave limits (:func:`long_wave_modes`), where the step of a
    damped fiber is often smallest. Where the step comes from the stacked
    spectral radius (no structured criterion), only each grid's smallest
    step is solved for, to 1e-7, and it and its neighbours again to full
    precision."""
    low, high = math.pi / grid, math.pi
    smallest = low  # below it the symbol's acoustic branch is round-off; the limits stand in
    modes = np.array(long_wave_modes(terms))
    limits = _steps_of(maps, modes[:, 0, None, None], modes[:, 1, None, None])
    best_step, best_q = float(np.min(limits)), 0.0
    structured = _structured_stack(maps, bending_symbol(terms, [math.pi / 2])[1])
    coarse = 1e-12 if structured else 1e-7
    # the stacked spectral radius bisects every point of a grid that is
    # nearly flat around its minimum: finer zooms of fewer points instead
    zooms = [grid] * (refinements + 1) if structured else [grid] + [17] * (2 * refinements)
    tried_q, tried_step = [], []
    for points in zooms:
        qs = np.linspace(low, high, points)
        steps = _bending_steps_at(maps, terms, qs, coarse)
        tried_q.append(qs)
        tried_step.append(steps)
        k = int(np.argmin(steps))
        if steps[k] < best_step:
            best_step, best_q = float(steps[k]), float(qs[k])
        spacing = qs[1] - qs[0]
        low, high = max(qs[k] - spacing, smallest), min(qs[k] + spacing, math.pi)
    if not structured:
        # each grid's smallest step and its neighbours, to full precision
        near = np.unique(
            np.concatenate(
                [qs[max(int(np.argmin(st)) - 1, 0) : int(np.argmin(st)) + 2] for qs, st in zip(tried_q, tried_step, strict=True)]
            )
        )
        precise = _bending_steps_at(maps, terms, near)
        k = int(np.argmin(precise))
        best_step, best_q = (float(precise[k]), float(near[k])) if precise[k] < float(np.min(limits)) else (float(np.min(limits)), 0.0)
    return best_step, best_q


def _infinite_chain_step(maps: AmplificationMaps, chain_like: Chain, grid: int = 2049) -> float:
    """The worst plane wave of an infinite chain: ``mu = 4 sin^2(q/2)`` over (0, 4]."""
    mu = 4.0 * np.sin(np.linspace(math.pi / grid, math.pi, grid) / 2.0) ** 2
    root = np.sqrt(mu)
    omega_dt = mode_critical_omega_dt(maps, chain_like.damping_scale * root) / root
    return float(np.min(omega_dt)) / chain_like.bond_frequency


def infinite_fiber_steps(maps: AmplificationMaps, fiber: Fiber, model: str = "guo", glued=None) -> Fiber3DStep:
    """Critical step of each mode family of an infinitely long fiber: the
    worst wavenumber of each. For ``vv`` and a bond whose dashpots carry
    their moments the step is below that of every finite fiber of the same
    bond (docs/method.md, section 9); for the fork's bond the tests check it."""
    terms = BondTerms.of(fiber, model, glued)
    chains = {family: _chain(terms, family, 2) for family in ("axial", "twist")}
    return Fiber3DStep(
        axial=_infinite_chain_step(maps, chains["axial"]),
        twist=_infinite_chain_step(maps, chains["twist"]),
        bending=infinite_bending_step(maps, terms)[0],
    )
