"""Critical time step: the first ``dt > 0`` at which the spectral radius of a
scheme's amplification matrix, rigid modes excluded, exceeds 1 (docs/method.md, section 5).

Two interchangeable solvers:

* :class:`DenseSolver` is general: it builds the full amplification matrix of
  any linear system ``dV/dt = W X + B V`` with symmetric ``W``, ``B``, removes
  the rigid subspace (the common null space of ``W`` and ``B``, whose
  eigenvalue 1 is a Jordan block that round-off would push above 1), and finds
  the crossing of the spectral radius by bracketing and Brent's method.
  Cost O(n^3) per evaluation.
* the modal solver (:func:`mode_critical_omega_dt`, :func:`modal_critical_time_step`)
  uses that the chain splits into independent damped oscillators. For each
  mode it takes the derived closed-disc conditions (polynomials in
  ``x = omega dt``) and returns the first ``x > 0`` where one of them turns
  negative: an exact bound, no tolerance on the spectral radius. O(n).
"""

from __future__ import annotations

import math

import numpy as np

from .amplification import AmplificationMaps, Condition, word_products
from .chain import Chain, path_laplacian_eigenvalues

# --------------------------------------------------------------------- modal


def _trim_leading_zeros(coefficients: np.ndarray) -> np.ndarray:
    """Effective degree per row (index of the highest non-zero coefficient)."""
    nonzero = coefficients != 0
    degree = coefficients.shape[1] - 1 - np.argmax(nonzero[:, ::-1], axis=1)
    return np.where(nonzero.any(axis=1), degree, -1)


def _no_root_below(coefficients: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """Rows that certainly have no root in ``(0, upper)``: Descartes' rule of
    signs on ``(1 + y)^d p(upper / (1 + y))``, whose positive roots are the
    roots of ``p`` in ``(0, upper)``. No sign change means none."""
    d = coefficients.shape[1] - 1
    finite = np.isfinite(upper)
    scale = np.where(finite, upper, 1.0)[:, None] ** np.arange(d + 1)
    binomial = np.array([[math.comb(d - i, k) for k in range(d + 1)] for i in range(d + 1)], dtype=float)
    transformed = (coefficients * scale) @ binomial
    signs = np.sign(transformed)
    changes = np.zeros(len(coefficients), dtype=int)
    previous = np.zeros(len(coefficients))
    for k in range(d + 1):
        current = signs[:, k]
        changes += (current != 0) & (previous != 0) & (current != previous)
        previous = np.where(current != 0, current, previous)
    return finite & (changes == 0)


def _smallest_positive_real_root(coefficients: np.ndarray, upper: np.ndarray | None = None) -> np.ndarray:
    """Per row of ``coefficients`` (lowest power first), the smallest real root
    ``> 0``, or ``inf``. Roots at exactly 0 are divided out first. Rows with
    no root below ``upper`` (when given) may report ``inf`` without a solve:
    the caller only needs roots below its current bound."""
    result = np.full(coefficients.shape[0], np.inf)
    # Exact zeros at x = 0 come from exact zero coefficients: divide them out
    # so that round-off cannot turn a root at 0 into a tiny positive one.
    coefficients = coefficients.copy()
    lowest = np.argmax(coefficients != 0, axis=1)
    # sorted(set()), not np.unique: its first call imports numpy.ma (16 ms of a CLI run)
    for k in sorted(set(lowest[lowest > 0].tolist())):
        shift = lowest == k
        coefficients[shift] = np.concatenate([coefficients[shift, k:], np.zeros((shift.sum(), k))], axis=1)
    degree = _trim_leading_zeros(coefficients)
    for d in sorted(set(degree.tolist())):
        if d <= 0:
            continue
        idx = np.flatnonzero(degree == d)
        c = coefficients[idx, : d + 1]
        if d == 1:
            with np.errstate(over="ignore"):  # a root beyond the float range is no root
                roots = (-c[:, 0] / c[:, 1])[:, None]
        elif d == 2:
            a, b, cc = c[:, 2], c[:, 1], c[:, 0]
            disc = b * b - 4 * a * cc
            sq = np.sqrt(np.where(disc >= 0, disc, np.nan))
            # q = -(b + sign(b) sqrt(disc)) / 2 avoids cancellation
            q = -0.5 * (b + np.where(b >= 0, 1.0, -1.0) * sq)
            with np.errstate(divide="ignore", invalid="ignore"):
                roots = np.stack([q / a, cc / q], axis=1)
        else:
            if upper is not None:
                # eigen solves are the cost of the modal path: skip rows that
                # cannot lower the bound
                keep = ~_no_root_below(c, upper[idx])
                idx, c = idx[keep], c[keep]
                if not len(idx):
                    continue
            monic = c[:, :-1] / c[:, -1:]
            companion = np.zeros((len(idx), d, d))
            companion[:, 1:, :-1] = np.eye(d - 1)
            companion[:, :, -1] = -monic
            complex_roots = np.linalg.eigvals(companion)
            real = np.abs(complex_roots.imag) <= 1e-9 * np.maximum(1.0, np.abs(complex_roots))
            roots = np.where(real, complex_roots.real, np.nan)
            roots = _newton_polish(c, roots)
        roots = np.where(roots > 0, roots, np.inf)
        roots = np.where(np.isnan(roots), np.inf, roots)
        result[idx] = roots.min(axis=1)
    return result


def _newton_polish(coefficients: np.ndarray, roots: np.ndarray, steps: int = 2) -> np.ndarray:
    powers = np.arange(coefficients.shape[1])
    derivative = coefficients[:, 1:] * powers[1:]
    for _ in range(steps):
        r = roots[:, :, None]
        value = (coefficients[:, None, :] * r**powers).sum(axis=2)
        slope = (derivative[:, None, :] * r ** powers[:-1]).sum(axis=2)
        with np.errstate(divide="ignore", invalid="ignore"):
            step = np.where(slope != 0, value / slope, 0.0)
        roots = roots - np.where(np.isfinite(step), step, 0.0)
    return roots


def _condition_first_negative(condition: Condition, zeta: np.ndarray, upper: np.ndarray | None = None) -> np.ndarray:
    """First ``x > 0`` at which ``condition(x, zeta)`` turns negative (rows
    where that is at or above ``upper`` may report ``inf``)."""
    sign_after_zero = np.full(zeta.shape, math.copysign(1.0, condition.constant))
    vanishes = np.zeros(zeta.shape, dtype=bool)
    first_root = np.full(zeta.shape, np.inf)
    for factor in condition.factors:
        coefficients = factor.x_coefficients(zeta)
        nonzero = coefficients != 0
        vanishes |= ~nonzero.any(axis=1)
        lowest = coefficients[np.arange(len(zeta)), np.argmax(nonzero, axis=1)]
        sign_after_zero *= np.sign(lowest) ** factor.multiplicity
        if factor.multiplicity % 2 == 1 and coefficients.shape[1] > 1:
            first_root = np.minimum(first_root, _smallest_positive_real_root(coefficients, upper))
    return np.where(vanishes, np.inf, np.where(sign_after_zero < 0, 0.0, first_root))


def mode_critical_omega_dt(maps: AmplificationMaps, zeta) -> np.ndarray:
    """Exact ``omega dt_c`` of a damped oscillator with damping ratio ``zeta``
    under the scheme: the first ``x`` at which a closed-disc condition fails
    (0 if the scheme is unstable at every step, ``inf`` if at none)."""
    zeta = np.atleast_1d(np.asarray(zeta, dtype=float))
    result = np.full(zeta.shape, np.inf)
    # cheap (low degree) conditions first: their bound prunes the eigen
    # solves of the cubic and quartic ones
    conditions = sorted(
        (c for c in maps.conditions if not c.identically_zero),
        key=lambda c: max((f.coefficients.shape[0] for f in c.factors), default=0),
    )
    for condition in conditions:
        result = np.minimum(result, _condition_first_negative(condition, zeta, result))
    return result


def modal_critical_time_step(maps: AmplificationMaps, chain: Chain) -> float:
    """Exact critical step of a chain, s: the minimum over its elastic modes
    of the per-mode bound ``x_c(zeta_k) / omega_k``. O(N)."""
    return float(modal_step_ratios(maps, chain.n_particles, [chain.damping_scale])[0]) / chain.bond_frequency


def modal_step_ratios(maps: AmplificationMaps, n_particles: int, damping_scales) -> np.ndarray:
    """``omega dt_c`` of the chain of ``n_particles`` (its critical step over
    ``1 / omega``, dt_Guo on the axial chain) at each damping scale
    (:attr:`Chain.damping_scale`), in one vectorised pass over every mode."""
    root_mu = np.sqrt(path_laplacian_eigenvalues(n_particles))
    scales = np.asarray(damping_scales, dtype=float)
    omega_dt = mode_critical_omega_dt(maps, (scales[:, None] * root_mu[None, :]).ravel()).reshape(scales.size, root_mu.size)
    return np.min(omega_dt / root_mu[None, :], axis=1)


# --------------------------------------------------------------------- dense


class DenseSolver:
    """Critical step of ``dV/dt = W X + B V`` from the full amplification matrix
    (``W`` symmetric; ``B`` symmetric or not).

    ``rho_tolerance``: a spectral radius up to ``1 + rho_tolerance`` counts as
    stable while bracketing (round-off of undamped, marginal modes). ``floor``:
    the smallest step tried, as a fraction of ``2 / rate``, ``rate`` the
    larger of the highest frequency and the highest damping rate (heavy
    damping shrinks the step like ``1 / rate``, not ``1 / omega``); a scheme
    unstable there is reported with critical step 0 (undamped Euler).
    """

    def __init__(
        self,
        maps: AmplificationMaps,
        stiffness: np.ndarray,
        damping: np.ndarray,
        *,
        rho_tolerance: float = 1e-10,
        floor: float = 1e-3,
    ) -> None:
        if not np.allclose(stiffness, stiffness.T, rtol=0, atol=1e-12 * max(1.0, np.abs(stiffness).max())):
            raise ValueError("the dense solver needs a symmetric stiffness matrix")
        symmetric_damping = np.allclose(damping, damping.T, rtol=0, atol=1e-12 * max(1.0, np.abs(damping).max()))
        # The rigid motions (common right null space of W and B) span an
        # invariant subspace of every map; the maps restricted to its
        # orthogonal complement carry every other eigenvalue, whether or not
        # B is symmetric (the fork's bond).
        basis = _rigid_complement(stiffness, damping)
        reduced_w = basis.T @ stiffness @ basis
        reduced_b = basis.T @ damping @ basis
        omega_max = math.sqrt(np.abs(np.linalg.eigvalsh(reduced_w)).max())
        damping_eigenvalues = np.linalg.eigvalsh(reduced_b) if symmetric_damping else np.linalg.eigvals(reduced_b)
        rate = max(omega_max, float(np.abs(damping_eigenvalues).max()))
        # Work in time units of 1/rate: W / rate^2, B / rate, rate dt.
        # This is a similarity transform of every block matrix (velocity
        # scaled by rate), so eigenvalues are unchanged, but it balances the
        # blocks and keeps the eigen solve accurate near the crossing.
        self._time_unit = 1.0 / rate if rate > 0 else 1.0
        self._products = word_products(maps.words, reduced_w * self._time_unit**2, reduced_b * self._time_unit)
        self.maps = maps
        self.rho_tolerance = rho_tolerance
        self.reference_step = 2.0 * self._time_unit
        self.floor = floor
        self.evaluations = 0

    def spectral_radius(self, dt: float) -> float:
        """Largest modulus of the amplification matrix's eigenvalues at step ``dt`` (s)."""
        from scipy.linalg import eigvals  # the dense path only: keeps the modal path light

        self.evaluations += 1
        matrix = self.maps.block_matrix_from_words(self._products, dt / self._time_unit)
        return float(np.abs(eigvals(matrix, overwrite_a=True, check_finite=False)).max())

    def critical_time_step(self, max_doublings: int = 60) -> float:
        """First step (s) at which the spectral radius crosses 1; 0 when the
        scheme is unstable at the floor step, ``inf`` when no crossing is
        found within ``max_doublings`` doublings."""
        stable_limit = 1.0 + self.rho_tolerance
        lo = self.floor * self.reference_step
        if self.spectral_radius(lo) > stable_limit:
            return 0.0
        hi = 2.0 * lo
        for _ in range(max_doublings):
            if self.spectral_radius(hi) > stable_limit:
                break
            lo, hi = hi, 2.0 * hi
        else:
            return math.inf
        # Damped systems have rho(lo) < 1 and the crossing of exactly 1 is
        # wanted; marginal ones (rho == 1 up to round-off below the crossing,
        # undamped Verlet) take the crossing of 1 + tolerance, where rho rises
        # like sqrt(dt - dt_c), so the two differ only at O(tol^2).
        from scipy.optimize import brentq

        offset = 1.0 if self.spectral_radius(lo) < 1.0 - self.rho_tolerance else stable_limit

        def excess(dt):
            return self.spectral_radius(dt) - offset

        try:
            return brentq(excess, lo, hi, xtol=1e-300, rtol=1e-15)
        except RuntimeError:
            # A spectral radius that hovers at the threshold (a slow, nearly
            # marginal mode's round-off, e.g. the longest bending waves) can
            # stall Brent's method; bisection always converges.
            low, high = bisect_boundary(lambda dt: excess(float(dt)) <= 0.0, lo, hi, rtol=1e-15)
            return float(0.5 * (low + high))


def bisect_boundary(stable, low, high, rtol: float, active=True):
    """Shrink brackets ``[low, high]`` (``stable`` true at ``low``, false at
    ``high``) until ``high - low <= rtol * low``; one problem or an array of
    them at once (``stable`` takes and returns arrays), brackets where
    ``active`` is false left as they are. Returns ``(low, high)``."""
    low, high = np.asarray(low, dtype=float), np.asarray(high, dtype=float)
    while np.any((high - low > rtol * low) & active):
        middle = 0.5 * (low + high)
        ok = stable(middle)
        low, high = np.where(ok, middle, low), np.where(ok, high, middle)
    return low, high


#: A singular value of ``[W; B]`` below this times the largest is a rigid motion.
RIGID_TOLERANCE = 1e-10


def _rigid_complement(stiffness: np.ndarray, damping: np.ndarray) -> np.ndarray:
    """Orthonormal basis of the complement of the common null space of W
    (symmetric) and B: every vector ``v`` with ``sqrt(|W v|^2 + |B v|^2)``
    below :data:`RIGID_TOLERANCE` times the largest singular value of
    ``[W; B]`` is a rigid motion.

    The common null space lies in W's: the eigenvectors of W whose
    eigenvalue is below the tolerance (the rigid motions and, for long
    fibers, the softest bending modes). Only that subspace is tested
    against ``[W; B]`` (a small SVD), and the complement is W's other
    eigenvectors plus the part of that subspace that is not rigid: one
    symmetric eigensolve instead of the SVD of the stacked 2n x n matrix
    (a tenth of the time at n = 500, the 3D Euler DOE's halves)."""
    if not stiffness.size:
        return np.zeros((stiffness.shape[0], 0))
    values, vectors = np.linalg.eigh(stiffness)
    # |B|_2 <= sqrt(|B|_1 |B|_inf): a bound of B's largest singular value without its SVD
    bound = math.sqrt(float(np.abs(damping).sum(axis=0).max()) * float(np.abs(damping).sum(axis=1).max()))
    scale = max(float(np.abs(values).max()), bound)
    if scale == 0.0:
        return np.zeros((stiffness.shape[0], 0))
    soft = np.abs(values) <= RIGID_TOLERANCE * scale
    candidates = vectors[:, soft]
    if not candidates.shape[1]:
        return vectors
    _, singular, vt = np.linalg.svd(np.vstack([stiffness @ candidates, damping @ candidates]))
    moving = int((singular > RIGID_TOLERANCE * scale).sum())
    return np.hstack([vectors[:, ~soft], candidates @ vt[:moving].T])


def dense_critical_time_step(maps: AmplificationMaps, chain: Chain) -> float:
    """Critical step of a chain (s) from its full amplification matrix. O(N^3) per evaluation."""
    return DenseSolver(maps, chain.stiffness_matrix(), chain.damping_matrix()).critical_time_step()


#: The chain solvers by name (config key ``eigen.solver``); each is the test
#: oracle of the other.
SOLVERS = {"modal": modal_critical_time_step, "dense": dense_critical_time_step}


def chain_critical_time_step(maps: AmplificationMaps, chain: Chain, solver: str = "modal") -> float:
    """Critical step of a chain under a scheme (s), by the solver named ``solver``."""
    try:
        solve = SOLVERS[solver]
    except KeyError:
        raise ValueError(f"unknown solver {solver!r}; known solvers: {', '.join(SOLVERS)}") from None
    return solve(maps, chain)
