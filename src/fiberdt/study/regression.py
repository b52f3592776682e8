"""The study's regression ``dt = dt_Guo / (1 + alpha beta)`` (docs/method.md, section 8).

Two fits, both with statsmodels:

* ``linearized``: ``dt_Guo / dt - 1 = alpha beta``, OLS without intercept;
* ``nonlinear``: least squares on ``dt / dt_Guo = 1 / (1 + alpha beta)`` by
  Gauss-Newton, each step an OLS of the residual on the model's derivative;
  at convergence that OLS gives the usual asymptotic standard error of alpha.

Points with ``dt = 0`` (undamped Euler, unstable at any step) contradict the
model's ``dt = dt_Guo`` at ``beta = 0``, cannot enter the linearised fit, and
carry no information on alpha in the nonlinear one (the model's derivative
vanishes at ``beta = 0``): both fits leave them out and count them in
``n_excluded``. Adjusted R^2 follows statsmodels' convention for models
without intercept (uncentered) in both fits, so the two are comparable.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np
import pandas as pd
from scipy import stats

# the OLS class alone: statsmodels.api imports every submodule (time series,
# graphics, datasets), 1 s of each fit job's start on this machine
from statsmodels.regression.linear_model import OLS

from ..physics.reference_steps import model_ratio
from .alphas import ALPHA_COLUMNS, FIT_NAMES, REFERENCE_STEPS
from .counts import INFINITE, is_infinite
from .identifiability import SOLVER_RESOLUTION, identifiability


@dataclass(frozen=True)
class AlphaFit:
    """One fit of alpha: estimate, standard error, interval, the two
    adjusted R^2, the worst unsafe residual, points used and points left
    out (``dt = 0``).

    ``adj_r2`` is statsmodels' uncentered one of the fit's own regression;
    ``adj_r2_centered`` is the centered one of the model
    ``dt / dt_ref = 1 / (1 + alpha beta)`` on the ratio itself, the same for
    both fits and the one comparable with the study's. On deterministic
    eigen data both measure misfit of the model, not noise.
    ``worst_unsafe_residual`` is the most negative ``(observed - fitted) /
    observed``: where the fitted step exceeds the true one by that
    fraction, the formula is unsafe (0 when it never does).
    """

    fit: str
    alpha: float
    se: float
    ci_low: float
    ci_high: float
    adj_r2: float
    adj_r2_centered: float
    worst_unsafe_residual: float
    n_points: int
    n_excluded: int


def _usable(beta, ratio) -> tuple[np.ndarray, np.ndarray, int]:
    beta = np.asarray(beta, dtype=float)
    ratio = np.asarray(ratio, dtype=float)
    keep = np.isfinite(ratio) & (ratio > 0)
    return beta[keep], ratio[keep], int((~keep).sum())


def _uncentered_adj_r2(observed: np.ndarray, residual: np.ndarray, n_params: int = 1) -> float:
    n = observed.size
    r2 = 1.0 - float(residual @ residual) / float(observed @ observed)
    return 1.0 - (n / (n - n_params)) * (1.0 - r2)


def centered_adj_r2(observed: np.ndarray, fitted: np.ndarray, n_params: int = 1) -> float:
    """``1 - (1 - R^2) (n - 1) / (n - p)`` with ``R^2 = 1 - SSR / sum (y - mean y)^2``."""
    observed = np.asarray(observed, dtype=float)
    residual = observed - np.asarray(fitted, dtype=float)
    centered = observed - observed.mean()
    n = observed.size
    r2 = 1.0 - float(residual @ residual) / float(centered @ centered)
    return 1.0 - (1.0 - r2) * (n - 1) / (n - n_params)


def worst_unsafe_residual(observed: np.ndarray, fitted: np.ndarray) -> float:
    """Most negative ``(observed - fitted) / observed`` (0 if none is negative)."""
    relative = (np.asarray(observed, dtype=float) - np.asarray(fitted, dtype=float)) / np.asarray(observed, dtype=float)
    return float(min(relative.min(), 0.0))


def _model_quality(beta: np.ndarray, ratio: np.ndarray, alpha: float) -> tuple[float, float]:
    fitted = model_ratio(alpha, beta)
    return centered_adj_r2(ratio, fitted), worst_unsafe_residual(ratio, fitted)


def _interval(alpha: float, se: float, df: int, confidence: float) -> tuple[float, float]:
    t = stats.t.ppf(0.5 + confidence / 2.0, df)
    return alpha - t * se, alpha + t * se


def fit_linearized(beta, ratio, confidence: float = 0.95) -> AlphaFit:
    """OLS of ``1 / ratio - 1`` on ``beta`` without intercept (``ratio = dt / dt_Guo``)."""
    beta, ratio, excluded = _usable(beta, ratio)
    _require_points(beta)
    y = 1.0 / ratio - 1.0
    result = OLS(y, beta[:, None], hasconst=False).fit()
    alpha, se = float(result.params[0]), float(result.bse[0])
    low, high = result.conf_int(alpha=1.0 - confidence)[0]
    centered, unsafe = _model_quality(beta, ratio, alpha)
    return AlphaFit("linearized", alpha, se, float(low), float(high), float(result.rsquared_adj), centered, unsafe, beta.size, excluded)


def fit_nonlinear(beta, ratio, confidence: float = 0.95, *, max_iterations: int = 100) -> AlphaFit:
    """Least squares of ``ratio = 1 / (1 + alpha beta)`` by Gauss-Newton."""
    beta, ratio, excluded = _usable(beta, ratio)
    _require_points(beta)
    alpha = max(fit_linearized(beta, ratio).alpha, 0.0)
    for _ in range(max_iterations):
        predicted = model_ratio(alpha, beta)
        jacobian = -beta * predicted**2
        step = OLS(ratio - predicted, jacobian[:, None], hasconst=False).fit()
        delta = float(step.params[0])
        alpha += delta
        if abs(delta) <= 1e-13 * max(abs(alpha), 1e-300):
            break
    else:
        raise RuntimeError(f"nonlinear fit did not converge in {max_iterations} iterations")
    predicted = model_ratio(alpha, beta)
    residual = ratio - predicted
    jacobian = -beta * predicted**2
    final = OLS(residual, jacobian[:, None], hasconst=False).fit()
    se = float(final.bse[0])
    low, high = _interval(alpha, se, beta.size - 1, confidence)
    centered, unsafe = _model_quality(beta, ratio, alpha)
    return AlphaFit("nonlinear", alpha, se, low, high, _uncentered_adj_r2(ratio, residual), centered, unsafe, beta.size, excluded)


def _require_points(beta: np.ndarray) -> None:
    if beta.size < 2 or not np.any(beta > 0):
        raise ValueError("the alpha fit needs at least two points with dt > 0, one of them with beta > 0")


#: The two fits of the study, by the name the tables give them.
FITS = dict(zip(FIT_NAMES, (fit_linearized, fit_nonlinear), strict=True))


def fit_alpha(beta, ratio, confidence: float = 0.95) -> list[AlphaFit]:
    """Both fits (:data:`FITS`) of ``ratio = dt / dt_Guo`` against ``beta``."""
    return [fit(beta, ratio, confidence) for fit in FITS.values()]


def alpha_rows(fits: list[AlphaFit], **labels) -> pd.DataFrame:
    """Fits as rows of the alpha table, labelled with method, scheme, ..."""
    frame = pd.DataFrame([{**labels, **asdict(f)} for f in fits])
    return frame[[c for c in ALPHA_COLUMNS if c in frame.columns]]


def residual_table(beta, ratio, fits: list[AlphaFit]) -> pd.DataFrame:
    """Observed and fitted ``dt / dt_Guo`` per point and fit (points left out
    of the fits have no fitted value)."""
    beta = np.asarray(beta, dtype=float)
    ratio = np.asarray(ratio, dtype=float)
    used = np.isfinite(ratio) & (ratio > 0)
    frames = []
    for f in fits:
        fitted = model_ratio(f.alpha, beta)
        frames.append(
            pd.DataFrame(
                {
                    "fit": f.fit,
                    "beta": beta,
                    "observed": ratio,
                    "fitted": np.where(used, fitted, np.nan),
                    "residual": np.where(used, ratio - fitted, np.nan),
                    "used": used,
                }
            )
        )
    return pd.concat(frames, ignore_index=True)


def fit_doe(
    doe: pd.DataFrame, *, method: str, system: str, damping_mass: str, confidence: float = 0.95, resolution: float = SOLVER_RESOLUTION
):
    """Both fits against both reference steps (:data:`REFERENCE_STEPS`) for
    every (scheme, n_particles) of a DOE table of one damping convention,
    each marked with whether its design identifies alpha
    (:func:`fiberdt.study.identifiability.identifiability`, ``dt_crit``
    resolved to the relative ``resolution``: round-off, or the bisection's
    tolerance).

    Returns
    -------
    (pandas.DataFrame, pandas.DataFrame)
        The alpha rows (:data:`ALPHA_COLUMNS`) and the residuals, labelled
        with scheme, particle count and reference step.
    """
    tables, residuals = [], []
    for (scheme, n), group in doe.groupby(["scheme", "n_particles"], sort=True):
        group = group.reset_index(drop=True)
        count = INFINITE if is_infinite(n) else int(n)
        for reference, column in REFERENCE_STEPS.items():
            ratio = group.dt_crit / group[column]
            fits = fit_alpha(group.beta, ratio, confidence)
            labels = dict(method=method, system=system, scheme=scheme, n_particles=count, damping_mass=damping_mass)
            found = identifiability(group.beta, ratio, resolution)
            rows = alpha_rows(fits, **labels, reference_step=reference)
            tables.append(rows.assign(signal_to_noise=found.ratio, identifiable=found.identifiable)[ALPHA_COLUMNS])
            table = residual_table(group.beta, ratio, fits)
            for i, factor in enumerate(c for c in ("youngs_modulus", "velocity") if c in group):
                table.insert(1 + i, factor, pd.concat([group[factor]] * len(fits), ignore_index=True))
            residuals.append(table.assign(scheme=scheme, n_particles=count, reference_step=reference))
    return pd.concat(tables, ignore_index=True), pd.concat(residuals, ignore_index=True)
