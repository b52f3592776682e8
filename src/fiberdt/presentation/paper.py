"""Generated LaTeX for the paper: every number its text quotes, as macros,
the sentences whose wording depends on those numbers, and the tables.

The paper (``paper/paper.tex``) types no number: it uses the macros written
here from the result tables, so a new config yields a consistent paper.
Ranges print as one value when both ends round alike (no "41--41 %").
"""

from __future__ import annotations

import itertools
import math
import re
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from ..physics.chain import path_laplacian_eigenvalues
from ..physics.material import dashpot_mass_ratio
from ..physics.schemes import SCHEMES
from ..study.alphas import NOT_IDENTIFIABLE, alpha_row, is_identified
from ..study.counts import INFINITE, is_infinite
from ..study.labels import LIGGGHTS_BOND_LABELS
from ..study.method_costs import COST_FORMATS
from ..study.plan import Study, liggghts_method
from ..study.scaling import exponent_phrase, youngs_modulus_exponents
from ..study.velocity_effect import DIFFERENCE_FORMATS, largest_differences, velocity_effect
from .tables import ALPHA_FORMATS, TexMath, _tex_escape, alpha_cells, cost_seconds, tex_number, to_latex

SCHEME_MACRO = {"euler": "Euler", "vv_paper": "VVpaper", "vv": "VV"}
GEOMETRY_MACRO = {"head_on": "HeadOn", "crosswise": "Crosswise", "oblique": "Oblique"}
MODEL_MACRO = {"guo": "Guo", "composite": "Composite", "fork": "Fork"}
BOND_MACRO = {"composite": "Composite", "fork": "Fork", "guo": "Guo"}
BOND_LABEL = {"composite": "the composite bond", "fork": "the fork's bond", "guo": "Guo's bond (fiber style)"}
NOT_COMPUTED = r"\textit{n/a}"


def _macro(name: str, value) -> str:
    if not re.fullmatch(r"[A-Za-z]+", name):
        raise ValueError(f"LaTeX macro names are letters only: {name!r}")
    return f"\\newcommand{{\\{name}}}{{{value}}}"


def _flag(name: str, on: bool) -> list[str]:
    return [f"\\newif\\if{name}", f"\\{name}{'true' if on else 'false'}"]


def _alpha_fmt(row, fmt: str = "{:.4f}") -> str:
    """An alpha row's alpha as the paper prints it: the value, n/a without a
    row, "not identifiable" where its design cannot identify alpha."""
    if row is not None and not is_identified(row):
        return rf"\textit{{{NOT_IDENTIFIABLE}}}"
    return _fmt(row.alpha if row is not None else None, fmt)


def _fmt(value, fmt: str) -> str:
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return NOT_COMPUTED
    return fmt.format(value)


def undamped_by_velocity(undamped: pd.DataFrame) -> str:
    """The undamped points' measured over predicted step per impact
    velocity: ``0.9994 at 1 m/s and 0.894--0.975 at 100 m/s``."""
    if not len(undamped):
        return NOT_COMPUTED
    parts = [
        f"{value_range(rows.dt_crit / rows.dt_predicted, '{:.3f}')} at {velocity:g}\\,m/s"
        for velocity, rows in undamped.groupby("velocity", sort=True)
    ]
    return _list(parts, "{}")


def within_percent(ratios) -> str:
    """The bound "within X %" of ``ratios`` about 1: the largest
    ``|ratio - 1|`` in per cent, rounded *up* to two significant digits, so
    that the sentence it ends holds for every ratio."""
    deviations = [abs(r - 1) * 100 for r in np.atleast_1d(np.asarray(ratios, dtype=float)) if math.isfinite(r)]
    if not deviations:
        return NOT_COMPUTED
    largest = max(deviations)
    return "0" if largest == 0 else f"{rounded_up(largest, 2):.2g}"


def rounded_up(value: float, digits: int) -> float:
    """A positive ``value`` rounded *up* to ``digits`` significant digits: the
    number an "at most" or "within" may print (3.04e-16 is at most 3.1e-16,
    not 3e-16)."""
    scale = 10.0 ** (math.floor(math.log10(value)) - (digits - 1))
    return math.ceil(round(value / scale, 9)) * scale


def value_range(values, fmt: str, dash: str = "--") -> str:
    """``lo--hi`` in ``fmt``, or one value when both ends print alike."""
    values = [v for v in np.atleast_1d(np.asarray(values, dtype=float)) if math.isfinite(v)]
    if not values:
        return NOT_COMPUTED
    low, high = fmt.format(min(values)), fmt.format(max(values))
    return low if low == high else f"{low}{dash}{high}"


def run_lengths_sentence(bisection) -> str:
    """What the paper says about the run lengths of the study's bisections."""
    if bisection.run_length == "full":
        return ""
    return (
        "A run at a step where the bond's model says every excited mode decays (a damped fiber below the predicted step) "
        f"runs {bisection.decaying_steps} steps; "
        "its stable verdict is provisional, the final lower bracket is confirmed at full length and a failed "
        "confirmation replays the bisection at full length, so each result is the full-length bisection's."
    )


def steps_enough(detector: pd.DataFrame, tolerance: float) -> int | None:
    """The shortest run length of the detector's sweep (rows at one KE
    tolerance) from which on, at every longer one too, the bias of every
    case stays within ``tolerance`` (None if at none but the longest, whose
    bias is 0 by definition, or at none at all)."""
    worst = detector.groupby("steps").bias.apply(lambda b: b.abs().max()).sort_index()
    lengths = list(worst.index)
    enough = None
    for steps in reversed(lengths[:-1]):
        if worst[steps] > tolerance:
            break
        enough = int(steps)
    return enough


def particle_count_label(n, math: bool = False) -> str:
    r"""How a table or sentence names a particle count: ``inf`` is the
    infinite fiber (``\infty`` in math mode)."""
    if is_infinite(n):
        return "\\infty" if math else "infinite"
    return str(int(n))


def validation_brackets(validation: pd.DataFrame) -> pd.DataFrame:
    """Each chain-validation row's final bisection bracket relative to the
    prediction: ``low`` = stable end / predicted - 1, ``high`` = unstable end
    / predicted - 1, ``contains``: whether the prediction lies inside."""
    low = validation.dt_measured / validation.dt_predicted - 1.0
    high = validation.dt_unstable / validation.dt_predicted - 1.0
    return pd.DataFrame({"low": low, "high": high, "width": high - low, "contains": (low <= 0) & (high >= 0)})


def runs_by_bond(does: Mapping[str, pd.DataFrame]) -> str:
    """The bisections' cost per bond: ``5.1 runs per point with the
    composite bond (13897 runs for 2700 points) and 5.1 with the fork's bond
    (13764 for 2700)`` (the first bond's figure alone read as the whole DOE's)."""
    parts = []
    for bond, doe in does.items():
        if not _present(doe):
            continue
        runs, points = int(doe.runs.sum()), len(doe)
        if not parts:
            parts.append(f"{doe.runs.mean():.1f} runs per point with {BOND_LABEL[bond]} ({runs} runs for {points} points)")
        else:
            parts.append(f"{doe.runs.mean():.1f} with {BOND_LABEL[bond]} ({runs} for {points})")
    return _list(parts, "{}") if parts else NOT_COMPUTED


def _bracket_summary(validation: pd.DataFrame) -> tuple[pd.DataFrame, str, str]:
    """The chain validation's brackets (:func:`validation_brackets`), where
    they contain the prediction (``every point``, ``2 of 3 points``) and
    their ends relative to it (``stable end -0.062 %, unstable end +0.124 %``)."""
    brackets = validation_brackets(validation)
    inside = int(brackets.contains.sum())
    where = "every point" if inside == len(brackets) else f"{inside} of {len(brackets)} points"
    ends = (
        f"stable end {value_range(100 * brackets.low, '{:+.3f}', dash=' to ')}\\,\\%, "
        f"unstable end {value_range(100 * brackets.high, '{:+.3f}', dash=' to ')}\\,\\%"
    )
    return brackets, where, ends


def validation_bracket(validation: pd.DataFrame) -> str:
    """Where the chain validation's prediction lies, in short: inside the
    final bisection bracket at every point (or at k of n), with the
    bracket's ends relative to it (its offsets are the bisection's grid,
    not an error: "within 0.062 %" read as one)."""
    _, where, ends = _bracket_summary(validation)
    return f"inside the final bisection bracket at {where} ({ends} of it)"


def _validation_agreement(validation: pd.DataFrame) -> str:
    """What the chain validation shows: whether the final bisection bracket
    (stable end, unstable end) contains the 3D prediction, and where its ends
    lie relative to it. The measured step is the bracket's stable end, so
    its offset is the bisection's grid, not an error of the prediction."""
    brackets, where, ends = _bracket_summary(validation)
    return (
        f"to the bisection's resolution: the prediction lies inside the final bracket at {where} ({ends} of the prediction; "
        f"the bracket spans {value_range(100 * brackets.width, '{:.2f}', dash=' to ')}\\,\\% of the step), so the chain "
        "confirms the prediction to that width and no finer"
    )


def _list(values, fmt="{:g}") -> str:
    values = [fmt.format(v) for v in values]
    if not values:
        return NOT_COMPUTED
    return values[0] if len(values) == 1 else ", ".join(values[:-1]) + " and " + values[-1]


def closure_ratio(zeta: float) -> float:
    """Step of the slides' closure over the exact Verlet step for a mode whose
    binding conditions are the derived roots ``sqrt(2) / zeta`` (closure) and
    ``2 (sqrt(1 + zeta^2) - zeta)`` (exact): ``sqrt(2) (sqrt(1 + zeta^2) + zeta) / (2 zeta)``."""
    return math.sqrt(2.0) * (math.sqrt(1.0 + zeta * zeta) + zeta) / (2.0 * zeta)


def euler_over_vv(zeta: float) -> float:
    """Damped Euler's step over the exact Verlet step for one mode:
    ``2 zeta`` or ``2 (zeta - sqrt(zeta^2 - 1))`` over ``2 (sqrt(1 + zeta^2) - zeta)``."""
    euler = 2.0 * zeta if zeta <= 1.0 else 2.0 * (zeta - math.sqrt(zeta * zeta - 1.0))
    return euler / (2.0 * (math.sqrt(1.0 + zeta * zeta) - zeta))


def highest_mode_zeta(beta: float, n: int, damping_mass: str) -> float:
    """Damping ratio of the chain's highest mode, the one that binds."""
    return beta * math.sqrt(dashpot_mass_ratio(damping_mass)) * math.sqrt(path_laplacian_eigenvalues(n)[-1])


@dataclass
class PaperData:
    """The study's plan and every table the paper quotes (missing methods: None or empty)."""

    study: Study
    alpha: pd.DataFrame
    published: pd.DataFrame
    eigen: Mapping[str, pd.DataFrame] = field(default_factory=dict)
    sweeps: Mapping[str, pd.DataFrame] = field(default_factory=dict)
    fiber3d: Mapping[tuple[str, str, int], pd.DataFrame] = field(default_factory=dict)
    liggghts: pd.DataFrame | None = None
    velocity_effect: pd.DataFrame | None = None
    validation: pd.DataFrame | None = None
    detector: pd.DataFrame | None = None
    reconciliation: pd.DataFrame | None = None
    fork: pd.DataFrame | None = None
    costs: pd.DataFrame | None = None
    provenance: Mapping = field(default_factory=dict)
    #: per bond law the study runs: its DOE and its chain validation
    bond_does: Mapping[str, pd.DataFrame] = field(default_factory=dict)
    bond_validations: Mapping[str, pd.DataFrame] = field(default_factory=dict)
    blind_alpha: pd.DataFrame | None = None
    free_fiber: pd.DataFrame | None = None
    fork_examples: pd.DataFrame | None = None


def _present(frame) -> bool:
    return frame is not None and len(frame) > 0


def _of_convention(frame: pd.DataFrame | None, dm: str) -> pd.DataFrame | None:
    if frame is None or "damping_mass" not in frame:
        return frame
    return frame[frame.damping_mass == dm]


def youngs_exponents_phrase(data: PaperData, dm: str) -> str:
    """Fig. 2's caption: the exponent of dt ~ E^p of each series it draws
    (:func:`fiberdt.study.scaling.youngs_modulus_exponents`), at the
    figure's beta, in damping convention ``dm``."""
    eigen = {SCHEMES[s].label: _of_convention(f, dm) for s, f in data.eigen.items()} if data.study.eigen.enabled else {}
    liggghts = _of_convention(data.liggghts, dm) if _present(data.liggghts) else None
    exponents = youngs_modulus_exponents(eigen, liggghts, data.study.reference_beta)
    return exponent_phrase(exponents) if exponents.exponent.notna().any() else NOT_COMPUTED


def worst_unsafe(
    alpha: pd.DataFrame, scheme: str, fit: str, dm: str, method: str = "eigen", reference_step: str = "dt_guo"
) -> tuple[float | None, str]:
    """By how much (%) the fitted step of ``scheme`` and ``fit`` exceeds the
    exact one at worst over every N of the alpha table (damping mass ``dm``,
    against ``reference_step``; 0 where it never does), and at which N: ``at
    N = 10 and 11`` (every N whose worst prints as the largest), or
    NOT_COMPUTED."""
    if alpha is None or alpha.empty:
        return None, NOT_COMPUTED
    rows = alpha[(alpha.method == method) & (alpha.scheme == scheme) & (alpha.fit == fit) & (alpha.damping_mass == dm)]
    if "reference_step" in rows:
        rows = rows[rows.reference_step == reference_step]
    rows = rows[[is_identified(r) for _, r in rows.iterrows()]] if len(rows) else rows
    if not len(rows):
        return None, NOT_COMPUTED
    unsafe = (-100 * rows.worst_unsafe_residual).clip(lower=0.0)
    printed = unsafe.map("{:.2f}".format)
    worst = printed[unsafe.idxmax()]
    at = sorted(rows.n_particles[printed == worst])
    return float(unsafe.max()), "at $N$ = " + _list(at, "{:g}")


def worst_unsafe_any_convention(alpha: pd.DataFrame, scheme: str, fit: str, method: str = "eigen") -> tuple[float | None, str]:
    """:func:`worst_unsafe` over every damping mass and reference step of
    the alpha table, and the convention it comes from ("effective mass
    against sqrt(Me/K)"): the conclusions quoted the full-mass, dt_Guo
    figure as if it held for both conventions."""
    if alpha is None or alpha.empty or "reference_step" not in alpha:
        return None, NOT_COMPUTED
    worst = None
    for dm in sorted(set(alpha.damping_mass)):
        for reference in sorted(set(alpha.reference_step)):
            unsafe, _ = worst_unsafe(alpha, scheme, fit, dm, method, reference)
            if unsafe is not None and (worst is None or unsafe > worst[0]):
                worst = (unsafe, f"{dm} mass against {REFERENCE_LABELS[reference]}")
    return worst if worst is not None else (None, NOT_COMPUTED)


def _alpha_macros(data: PaperData, dm: str) -> list[str]:
    lines = []
    eigen_on = data.study.eigen.enabled
    largest = max(data.study.eigen.particles)
    smallest = min(data.study.eigen.particles)
    for scheme, macro in SCHEME_MACRO.items():
        for fit, short in (("linearized", "Lin"), ("nonlinear", "Nonlin")):
            row = alpha_row(data.alpha, "eigen", scheme, largest, fit, dm) if eigen_on else None
            lines.append(_macro(f"Alpha{short}{macro}", _alpha_fmt(row)))
            lines.append(_macro(f"AdjR{short}{macro}", _fmt(row.adj_r2 if row is not None else None, "{:.5f}")))
            lines.append(_macro(f"AdjRCentered{short}{macro}", _fmt(row.adj_r2_centered if row is not None else None, "{:.4f}")))
            # by how much the fitted step exceeds the exact one at worst over every N (0 when it never does)
            unsafe, where = worst_unsafe(data.alpha, scheme, fit, dm) if eigen_on else (None, NOT_COMPUTED)
            lines.append(_macro(f"Unsafe{short}{macro}", _fmt(unsafe, "{:.2f}")))
            lines.append(_macro(f"UnsafeWhere{short}{macro}", where))
            unsafe, convention = worst_unsafe_any_convention(data.alpha, scheme, fit) if eigen_on else (None, NOT_COMPUTED)
            lines.append(_macro(f"UnsafeAny{short}{macro}", _fmt(unsafe, "{:.2f}")))
            lines.append(_macro(f"UnsafeAnyWhere{short}{macro}", convention))
        row = alpha_row(data.alpha, "eigen", scheme, smallest, "linearized", dm) if eigen_on else None
        lines.append(_macro(f"AlphaSmallN{macro}", _alpha_fmt(row)))
    row = alpha_row(data.alpha, "eigen", "euler", largest, "linearized", dm) if eigen_on else None
    lines.append(_macro("ExcludedEuler", _fmt(int(row.n_excluded) if row is not None else None, "{:d}")))
    return lines


def _eigen_comparison_macros(data: PaperData, dm: str) -> list[str]:
    """The closure's excess over the exact map and damped Euler against it,
    from the data and from the derived roots at the binding mode."""
    largest = max(data.study.eigen.particles)
    betas = [b for b in data.study.betas if b > 0]
    lines = []
    eigen = data.eigen
    zeta = highest_mode_zeta(min(betas), largest, dm) if betas else float("nan")
    if {"vv", "vv_paper"} <= set(eigen) and betas:
        ratio = _ratio_by_beta(eigen["vv_paper"], eigen["vv"])
        excess = 100 * (ratio[ratio.index > 0] - 1)
        derived = [100 * (closure_ratio(highest_mode_zeta(b, largest, dm)) - 1) for b in excess.index]
        lines += [
            _macro("ClosureExcess", value_range(excess, "{:.2f}")),
            _macro("ClosureExcessDerived", value_range(derived, "{:.2f}")),
            _macro("ClosureExcessLimit", f"{100 * (math.sqrt(2.0) - 1.0):.2f}"),
            _macro("ClosureDeviation", f"{np.max(np.abs(excess.to_numpy() - np.array(derived))):.1e}"),
        ]
    else:
        lines += [_macro(m, NOT_COMPUTED) for m in ("ClosureExcess", "ClosureExcessDerived", "ClosureExcessLimit", "ClosureDeviation")]
    if {"vv", "euler"} <= set(eigen) and betas:
        ratio = _ratio_by_beta(eigen["euler"], eigen["vv"])
        damped = ratio[ratio.index > 0]
        derived = [euler_over_vv(highest_mode_zeta(b, largest, dm)) for b in damped.index]
        lines += [
            _macro("EulerOverVV", value_range(damped, "{:.4f}")),
            _macro("EulerOverVVDerived", value_range(derived, "{:.4f}")),
        ]
    else:
        lines += [_macro(m, NOT_COMPUTED) for m in ("EulerOverVV", "EulerOverVVDerived")]
    lines.append(_macro("BindingZeta", _fmt(zeta, "{:.3g}")))
    return lines


def _ratio_by_beta(numerator: pd.DataFrame, denominator: pd.DataFrame) -> pd.Series:
    top = numerator.groupby("beta").dt_ratio.mean()
    bottom = denominator.groupby("beta").dt_ratio.mean()
    return (top / bottom.where(bottom > 0)).dropna()


def _fiber3d_macros(data: PaperData, dm: str) -> list[str]:
    lines = []
    spheres = data.study.liggghts.spheres
    largest = max(data.study.fiber3d.particles)
    for model, macro in MODEL_MACRO.items():
        for n, suffix in ((spheres, "Fiber"), (largest, "Largest"), (INFINITE, "Inf")):
            row = alpha_row(data.alpha, "fiber3d", "vv", n, "linearized", dm, system=model)
            lines.append(_macro(f"AlphaThreeD{macro}{suffix}", _alpha_fmt(row)))
    lines.append(_macro("ThreeDLargestN", largest))
    # every model's sweep has the same N
    swept = sorted({n for sweep in data.sweeps.values() if _present(sweep) for n in sweep.n_particles if not is_infinite(n)})
    lines += [
        _macro("SweepNmin", particle_count_label(swept[0]) if swept else NOT_COMPUTED),
        _macro("SweepNmax", particle_count_label(swept[-1]) if swept else NOT_COMPUTED),
    ]
    for model, macro in MODEL_MACRO.items():
        lines += _fiber3d_model_macros(data.fiber3d.get((model, "vv", largest)), data.sweeps.get(model), macro)
    lines.append(_macro("EulerConclusion", euler_conclusion(data.fiber3d, largest)))
    lines.append(_macro("PoorFitsThreeD", poor_fits(data.alpha, "fiber3d", dm)))
    return lines


#: Below this centered adjusted R^2 the model 1/(1 + alpha beta) does not
#: describe a fit's steps: its alpha and interval summarise steps it misses.
POOR_FIT_R2 = 0.9


def poor_fits(alpha: pd.DataFrame, method: str, damping_mass: str) -> str:
    """The sentence (with its full stop) on the identified linearised fits
    of ``method`` (against dt_Guo) whose centered adjusted R^2 is below
    :data:`POOR_FIT_R2`; empty when there are none. A narrow interval on
    such a fit (the fork's Euler fit at N = 100: centered R^2 0.386) read as
    precision."""
    if not _present(alpha) or "adj_r2_centered" not in alpha:
        return ""
    rows = alpha[(alpha.method == method) & (alpha.fit == "linearized") & (alpha.reference_step == "dt_guo")]
    rows = rows[(rows.damping_mass == damping_mass) & (rows.adj_r2_centered < POOR_FIT_R2)]
    rows = rows[[is_identified(r) for _, r in rows.iterrows()]]
    if not len(rows):
        return ""
    cases = [
        f"the {system_label(r.system)} bond under {SCHEMES[r.scheme].label} at $N = {particle_count_label(r.n_particles)}$: "
        f"{r.adj_r2_centered:.3f}"
        for _, r in rows.sort_values(["system", "scheme", "n_particles"]).iterrows()
    ]
    return (
        f"The model does not describe every fit: where the linearised fit's centered $R^2$ is below {POOR_FIT_R2:g} "
        f"({_list(cases, '{}')}), $\\alpha$ and its interval summarise steps the formula misses, and give no safe step."
    )


def euler_conclusion(fiber3d: Mapping[tuple[str, str, int], pd.DataFrame], n: int) -> str:
    """Whether damped Euler's step is exact Verlet's on the 3D fibers at ``n``
    (beta > 0), per bond model, from their DOE tables: the models where the
    two agree to 1 % at every point, and each other model with its smallest
    ratio and where bending binds for Euler. Empty without Euler tables."""
    same, differ = [], []
    for model in MODEL_MACRO:
        euler, vv = fiber3d.get((model, "euler", n)), fiber3d.get((model, "vv", n))
        if not (_present(euler) and _present(vv)):
            continue
        both = euler.merge(vv, on=["youngs_modulus", "beta"], suffixes=("_euler", "_vv"))
        damped = both[both.beta > 0]
        ratio = damped.dt_crit_euler / damped.dt_crit_vv
        if ratio.min() >= 0.99:
            same.append((model, ratio))
        else:
            bending = int((damped.binding_mode_euler == "bending").sum())
            differ.append(
                f"with {_model_label(model)} Euler's step falls to {ratio.min():.3g} times Verlet's at $N = {n}$ "
                f"(bending binds it at {bending} of {len(damped)} damped points, its long waves hardly damped)"
            )
    if not same and not differ:
        return ""
    parts = []
    if same:
        low = min(float(r.min()) for _, r in same)
        high = max(float(r.max()) for _, r in same)
        parts.append(
            f"On the 3D fibers of {_list([_model_label(m) for m, _ in same], '{}')} at $N = {n}$ damped Euler's step is "
            f"{value_range([low, high], '{:.4f}')} times exact Verlet's at every $\\beta > 0$"
        )
    parts += differ
    # the tables' one damping convention: the ratios differ in the other (fork: 0.0117 with effective mass)
    masses = {str(m) for frame in fiber3d.values() if _present(frame) and "damping_mass" in frame for m in frame.damping_mass.unique()}
    return "; ".join(parts) + (f" (damping mass {masses.pop()})" if len(masses) == 1 else "") + "."


def _fiber3d_model_macros(doe: pd.DataFrame | None, sweep: pd.DataFrame | None, macro: str) -> list[str]:
    """One bond model's 3D macros (names end in ``macro``): its step over the
    axial chain's at the largest N, the beta from which bending binds, and
    over the sweep the share of damped points where bending binds and whether
    the infinite fiber's step is below every finite one's."""
    lines = []
    if _present(doe):
        damped = doe[doe.beta > 0]
        bending = doe[doe.binding_mode == "bending"]
        lines += [
            _macro(f"ThreeDOverAxial{macro}", value_range(damped.dt_crit / damped.dt_axial, "{:.3f}")),
            _macro(f"BendingBinds{macro}", binding_betas_phrase(sorted(set(doe.beta)), sorted(set(bending.beta)))),
        ]
    else:
        lines += [_macro(f"{m}{macro}", NOT_COMPUTED) for m in ("ThreeDOverAxial", "BendingBinds")]
    if _present(sweep):
        finite = sorted(n for n in set(sweep.n_particles) if not is_infinite(n))
        modes = sweep[sweep.beta > 0].binding_mode.value_counts()
        lines.append(_macro(f"SweepBendingShare{macro}", f"{100 * modes.get('bending', 0) / max(modes.sum(), 1):.0f}"))
        conservative = True
        if INFINITE in set(sweep.n_particles):
            infinite = sweep[sweep.n_particles == INFINITE].set_index("beta").dt_ratio
            for n in finite:
                finite_ratio = sweep[sweep.n_particles == n].set_index("beta").dt_ratio
                conservative &= bool((infinite <= finite_ratio * (1 + 1e-9)).all())
        lines.append(_macro(f"InfiniteConservative{macro}", "below" if conservative else "not always below"))
    else:
        lines += [_macro(f"{m}{macro}", NOT_COMPUTED) for m in ("SweepBendingShare", "InfiniteConservative")]
    return lines


def binding_betas_phrase(betas: list[float], binding: list[float]) -> str:
    r"""Where a family binds among the DOE's beta levels: ``from $\beta = 14.29$
    on`` (every level from there), ``at no $\beta$ of the DOE``, or the
    levels themselves (``at $\beta$ = 0 only``; ``at 5 of 15 $\beta$ levels,
    from 0 to 28.57``)."""
    if not binding:
        return "at no $\\beta$ of the DOE"
    if binding == betas[betas.index(binding[0]) :]:
        return f"from $\\beta = {binding[0]:.4g}$ on" if len(binding) < len(betas) else "at every $\\beta$ of the DOE"
    if len(binding) <= 3:
        return f"at $\\beta$ = {_list(binding, '{:.4g}')} only"
    return f"at {len(binding)} of {len(betas)} $\\beta$ levels, from {binding[0]:.4g} to {binding[-1]:.4g}"


#: The energy a LIGGGHTS run is judged by, as the paper names it.
ENERGY_CRITERION_TEXT = {
    "vibration": "the kinetic energy less each fiber's rigid translation and rotation (its vibration)",
    "total": "the total kinetic energy",
}


def velocity_spread(effect: pd.DataFrame) -> tuple[str, str]:
    """The largest step difference between impact velocities (%, a velocity
    effect table) at beta > 0 and at beta = 0, as printed (as Fig. 6's box prints them)."""
    return tuple(_fmt(value, fmt) for value, fmt in zip(largest_differences(effect), DIFFERENCE_FORMATS, strict=True))


def _liggghts_macros(data: PaperData, dm: str) -> list[str]:
    lig = data.study.liggghts
    bisection = lig.bisection
    lines = []
    doe = data.liggghts[data.liggghts.damping_mass == dm] if _present(data.liggghts) else None
    n = lig.spheres
    for geometry, macro in GEOMETRY_MACRO.items():
        row = alpha_row(data.alpha, "liggghts", "vv", n, "linearized", dm, system=geometry)
        lines.append(_macro(f"AlphaLiggghts{macro}", _alpha_fmt(row)))
        rows = doe[(doe.geometry == geometry)] if doe is not None else None
        if _present(rows):
            damped = rows[rows.beta > 0]
            lines += [
                _macro(f"MeasuredOverPredicted{macro}", value_range(damped.dt_crit / damped.dt_predicted, "{:.4f}")),
                _macro(f"MeasuredOverAxial{macro}", value_range(damped.dt_crit / damped.dt_axial, "{:.3f}")),
                _macro(f"RunsMean{macro}", f"{rows.runs.mean():.1f}"),
            ]
        else:
            lines += [_macro(f"{m}{macro}", NOT_COMPUTED) for m in ("MeasuredOverPredicted", "MeasuredOverAxial", "RunsMean")]
    if _present(doe):
        undamped, damped = doe[doe.beta == 0], doe[doe.beta > 0]
        lines += [
            _macro("LiggghtsRuns", runs_by_bond(data.bond_does)),
            _macro("UndampedByVelocity", undamped_by_velocity(undamped)),
            _macro("MeasuredOffPredictedAll", within_percent(damped.dt_crit / damped.dt_predicted)),
        ]
        # every damping convention's damped points: the abstract's "within 0.63 %" was the full mass's,
        # and one effective-mass point measured 0.9975 of the prediction
        every = data.liggghts[data.liggghts.beta > 0]
        lines += [
            _macro("MeasuredOverPredictedEveryMass", value_range(every.dt_crit / every.dt_predicted, "{:.4f}")),
            _macro("MeasuredOffPredictedEveryMass", within_percent(every.dt_crit / every.dt_predicted)),
        ]
    else:
        lines += [
            _macro(m, NOT_COMPUTED)
            for m in (
                "LiggghtsRuns",
                "UndampedByVelocity",
                "MeasuredOffPredictedAll",
                "MeasuredOverPredictedEveryMass",
                "MeasuredOffPredictedEveryMass",
            )
        ]
    lines += [
        _macro("LiggghtsSpheres", n),
        _macro("LiggghtsGeometries", _list([g.replace("_", "-") for g in lig.geometries], "{}")),
        _macro("LiggghtsSteps", bisection.steps),
        _macro("LiggghtsKeTolerance", tex_number(bisection.ke_tolerance)),
        _macro("LiggghtsEnergyCriterion", ENERGY_CRITERION_TEXT[bisection.energy]),
        _macro("LiggghtsTolerance", f"{bisection.tolerance:g}"),
        _macro("LiggghtsTolerancePercent", f"{100 * bisection.tolerance:g}"),
        _macro("LiggghtsBracket", f"{bisection.bracket:g}"),
        _macro("LiggghtsRunLengths", run_lengths_sentence(bisection)),
        _macro("LiggghtsStart", bisection.start),
        _macro("ObliqueAngle", f"{lig.setup.oblique_angle:g}"),
        _macro("ObliqueOffset", f"{lig.setup.oblique_offset:g}"),
    ]
    effect = data.velocity_effect
    if _present(effect):
        values = effect.dropna(subset=["percent_difference"])
        damped, undamped = velocity_spread(effect)
        lines += [
            _macro("VelocityWithinOne", f"{(values.percent_difference.abs() < 1).mean() * 100:.0f}"),
            _macro("VelocityMaxDamped", damped),
            _macro("VelocityMaxUndamped", undamped),
        ]
    else:
        lines += [_macro(m, NOT_COMPUTED) for m in ("VelocityWithinOne", "VelocityMaxDamped", "VelocityMaxUndamped")]
    validation = data.validation
    if _present(validation):
        lines += [
            _macro("ValidationAgreement", _validation_agreement(validation)),
            _macro("ValidationBetas", _list(sorted(validation.beta.unique()))),
            _macro("ValidationFamilies", _list(list(dict.fromkeys(validation.perturbation)), "{}")),
            # Table 4's caption names the bond it measured (it said "the composite 3D prediction" whatever ran)
            _macro("ValidationBond", _list([BOND_LABEL[b] for b in dict.fromkeys(validation.bond)], "{}")),
        ]
    else:
        lines += [_macro(m, NOT_COMPUTED) for m in ("ValidationAgreement", "ValidationBetas", "ValidationFamilies", "ValidationBond")]
    detector = data.detector
    names = (
        "DetectorBiasDefault",
        "DetectorDefaultVerdict",
        "DetectorWorst",
        "DetectorEnough",
        "DetectorStepsLongest",
        "DetectorLongestOverPredicted",
        "DetectorTolerancePercent",
    )
    if _present(detector):
        tolerance = bisection.tolerance
        default_tolerance = detector[detector.ke_tolerance == bisection.ke_tolerance]
        at_default = default_tolerance[default_tolerance.steps == bisection.steps]
        longest = default_tolerance[default_tolerance.steps == default_tolerance.steps.max()]
        enough = steps_enough(default_tolerance, tolerance)
        worst = at_default.loc[at_default.bias.abs().idxmax()] if len(at_default) else None
        cases = at_default.groupby(["case", "beta"]).bias.apply(lambda b: b.abs().max())
        under = int((cases <= tolerance).sum())
        below_text = "every case lies below" if under == len(cases) else f"{under} of {len(cases)} cases lie below"
        shorter = sorted(set(default_tolerance.steps))[:-1]
        if enough is not None:
            enough_text = f"the bias of every case stays below that tolerance from {enough} steps on"
        elif shorter and worst is not None:
            # the longest runs are the reference (bias 0 by definition): say where the worst case is just short of them
            last = default_tolerance[(default_tolerance.steps == shorter[-1])]
            at_last = last.loc[last.bias.abs().idxmax()]
            enough_text = (
                f"the bias of the {at_last.case} at $\\beta = {at_last.beta:g}$ stays above it at every run length short of the "
                f"longest runs' ({100 * at_last.bias:+.2f}\\,\\% at {int(shorter[-1])} steps), so its reference may not have converged"
            )
        else:
            enough_text = NOT_COMPUTED
        lines += [
            _macro("DetectorBiasDefault", value_range(100 * at_default.bias, "{:+.2f}", dash=" to ")),
            _macro(
                "DetectorDefaultVerdict",
                below_text if len(cases) else NOT_COMPUTED,
            ),
            _macro("DetectorWorst", f"the {worst.case} at $\\beta = {worst.beta:g}$" if worst is not None else NOT_COMPUTED),
            _macro("DetectorEnough", enough_text),
            _macro("DetectorStepsLongest", int(longest.steps.max())),
            _macro("DetectorLongestOverPredicted", value_range(100 * longest.rel_error, "{:+.2f}", dash=" to ")),
            _macro("DetectorTolerancePercent", f"{100 * lig.detector.tolerance:g}"),
        ]
    else:
        lines += [_macro(m, NOT_COMPUTED) for m in names]
    return lines


def _published_convention(data: PaperData) -> tuple[str, str] | None:
    """(damping mass, reference step) of the published LIGGGHTS value, if any."""
    pub = data.published[data.published.method == "liggghts"]
    return (pub.damping_mass.iloc[0], pub.reference_step.iloc[0]) if len(pub) else None


def _bond_macros(data: PaperData) -> list[str]:
    """The LIGGGHTS bonds side by side: per bond (macro ``<Bond>`` of
    :data:`BOND_MACRO`) its linearised alpha per geometry in the published
    value's convention, its measured over predicted steps at beta > 0, its
    chain validation's worst error, and the blind sample's alpha against
    the bracketed and the published ones (that convention)."""
    bonds = data.study.liggghts_bonds
    lines = [_macro("LiggghtsBonds", _list([BOND_LABEL[b] for b in bonds], "{}")) if bonds else _macro("LiggghtsBonds", NOT_COMPUTED)]
    lines += _flag("forkbond", "fork" in bonds)
    lines.append(_macro("LiggghtsFirstBond", BOND_LABEL[bonds[0]] if bonds else NOT_COMPUTED))
    lines.append(_macro("BlindFirstGuess", tex_number(data.study.liggghts.bisection.blind_first_guess)))
    convention = _published_convention(data)
    n = data.study.liggghts.spheres
    blind = data.blind_alpha if _present(data.blind_alpha) else None
    for bond, macro in BOND_MACRO.items():
        for geometry, gmacro in GEOMETRY_MACRO.items():
            row = None
            if convention is not None and bond in data.study.liggghts_bonds:
                dm, reference = convention
                row = alpha_row(data.alpha, liggghts_method(bond), "vv", n, "linearized", dm, system=geometry, reference_step=reference)
            lines.append(_macro(f"AlphaPub{macro}{gmacro}", _alpha_fmt(row)))
        doe = data.bond_does.get(bond)
        damped = doe[(doe.beta > 0) & (doe.damping_mass == data.study.primary_damping_mass)] if _present(doe) else None
        measured = value_range(damped.dt_crit / damped.dt_predicted, "{:.4f}") if _present(damped) else NOT_COMPUTED
        lines.append(_macro(f"MeasuredOverPredicted{macro}", measured))
        # undamped per velocity, per bond: the fork's oblique impact at 100 m/s (0.807) went unreported
        undamped = doe[(doe.beta == 0) & (doe.damping_mass == data.study.primary_damping_mass)] if _present(doe) else None
        lines.append(_macro(f"UndampedByVelocity{macro}", undamped_by_velocity(undamped) if _present(undamped) else NOT_COMPUTED))
        # the velocity effect per bond: the text gave the composite bond's 10.5 % as the study's (the fork's: 19.3 %)
        spread = velocity_spread(velocity_effect(doe)) if _present(doe) else (NOT_COMPUTED, NOT_COMPUTED)
        lines.append(_macro(f"VelocityMaxDamped{macro}", spread[0]))
        lines.append(_macro(f"VelocityMaxUndamped{macro}", spread[1]))
        validation = data.bond_validations.get(bond)
        lines.append(_macro(f"ValidationBracket{macro}", validation_bracket(validation) if _present(validation) else NOT_COMPUTED))
        rows = blind[(blind.bond == bond) & blind.published_convention] if blind is not None else pd.DataFrame()
        if convention is not None and len(rows):  # the first candidate convention
            rows = rows[(rows.damping_mass == convention[0]) & (rows.reference_step == convention[1])]
        values = {
            "BlindAlpha": ("alpha_blind", "{:.4f}", 1),
            "BlindBracketedAlpha": ("alpha_bracketed", "{:.4f}", 1),
            "BlindOverBracketed": ("blind_over_bracketed", "{:+.2f}", 100),
            "BlindOverPublished": ("blind_over_published", "{:+.1f}", 100),
            "BlindMaxStepDifference": ("max_dt_difference", "{:.2f}", 100),
            "BlindPoints": ("points", "{:d}", 1),
        }
        for name, (column, fmt, scale) in values.items():
            value = rows[column].iloc[0] * scale if len(rows) else None
            lines.append(_macro(f"{name}{macro}", _fmt(int(value) if column == "points" and value is not None else value, fmt)))
    return lines


def bonds_table(data: PaperData) -> str:
    """``bonds.tex``: the linearised alpha of each LIGGGHTS bond side by
    side, one row per geometry, damping convention and reference step."""
    study, rows = data.study, []
    for geometry, dm, reference in itertools.product(study.liggghts.geometries, study.damping_masses, ("dt_guo", "sqrt_me_k")):
        row = {"geometry": geometry.replace("_", "-"), "damping mass": dm, "reference": REFERENCE_CELLS[reference]}
        for bond in study.liggghts_bonds:
            method = liggghts_method(bond)
            found = alpha_row(data.alpha, method, "vv", study.liggghts.spheres, "linearized", dm, system=geometry, reference_step=reference)
            row[BOND_HEADERS[bond]] = _alpha_fmt(found)
        rows.append(row)
    return to_latex(pd.DataFrame(rows))


RECONCILED_LABELS = {
    "alpha_axial": "the axial chain",
    "alpha_fiber3d_guo": "the 3D fiber with Guo's bond",
    "alpha_fiber3d_composite": "the 3D fiber with the composite bond",
    "alpha_fiber3d_fork": "the 3D fiber with the fork's bond",
    "alpha_liggghts_head_on": "LIGGGHTS head-on",
    "alpha_liggghts_crosswise": "LIGGGHTS crosswise",
    "alpha_liggghts_oblique": "LIGGGHTS oblique",
    "alpha_liggghts_fork_head_on": "LIGGGHTS head-on with the fork's bond",
    "alpha_liggghts_fork_crosswise": "LIGGGHTS crosswise with the fork's bond",
    "alpha_liggghts_fork_oblique": "LIGGGHTS oblique with the fork's bond",
    "alpha_liggghts_guo_head_on": "LIGGGHTS head-on with Guo's bond",
    "alpha_liggghts_guo_crosswise": "LIGGGHTS crosswise with Guo's bond",
    "alpha_liggghts_guo_oblique": "LIGGGHTS oblique with Guo's bond",
}
REFERENCE_LABELS = {"dt_guo": "$\\Delta t_{\\mathrm{Guo}}$", "sqrt_me_k": "$\\sqrt{M_e/K}$"}
#: The reference steps as table cells: the same symbols, which to_latex keeps unescaped.
REFERENCE_CELLS = {key: TexMath(label) for key, label in REFERENCE_LABELS.items()}
#: The alpha tables' headers in symbols (the captions say unc./cent.).
ALPHA_HEADER = TexMath(r"$\alpha$")
R2_UNCENTERED = TexMath(r"$R^2$ unc.")
R2_CENTERED = TexMath(r"$R^2$ cent.")
#: The LIGGGHTS bonds as table headers.
BOND_HEADERS = LIGGGHTS_BOND_LABELS


def _nearest_alpha(rows: pd.DataFrame):
    """``(gap, label, value, row)`` of the pipeline alpha in ``rows`` (of the
    reconciliation) nearest its row's published value, or None."""
    best = None
    for _, row in rows.iterrows():
        for column, label in RECONCILED_LABELS.items():
            if column in row and pd.notna(row[column]):
                gap = float(row[column]) / float(row.published_alpha) - 1.0
                if best is None or abs(gap) < abs(best[0]):
                    best = (gap, label, float(row[column]), row)
    if best is None:
        return None
    gap, _, value, row = best
    # every alpha of that row that prints alike is named (the axial chain and the fork's 3D fiber tie)
    tied = [
        label
        for column, label in RECONCILED_LABELS.items()
        if column in row and pd.notna(row[column]) and f"{row[column]:.4f}" == f"{value:.4f}"
    ]
    return gap, _list(tied, "{}"), value, row


def nearest_to_published(reconciliation: pd.DataFrame, method: str, weak=frozenset()) -> str:
    """The sentence (with its full stop) naming which of this pipeline's
    alphas, in any convention, lies nearest a published one, and by how
    much; then, where the published value has other candidate conventions
    (``published_convention`` rows), the nearest in each of them, so that
    a nearest value in one candidate does not read as the answer. ``weak``:
    the ``(damping_mass, reference_step)`` of weak candidates, said as such
    (the nearest of all lay in a convention whose fits reach R^2 0.9). Empty
    when the study computes none to compare (the sentence before it says
    so)."""
    rows = reconciliation[reconciliation.method == method] if len(reconciliation) else reconciliation
    best = _nearest_alpha(rows)
    if best is None:
        return ""
    gap, label, value, row = best

    def weak_text(r) -> str:
        return ", a weak candidate convention" if (r.damping_mass, r.reference_step) in weak else ""

    text = (
        f"Of this pipeline's linearised alphas at the published value's $N = {particle_count_label(row.n_particles)}$ (models and "
        "measurements, every convention) the nearest to the published "
        f"{float(row.published_alpha):g} is {label} with the "
        f"{row.damping_mass} damping mass against {REFERENCE_LABELS[row.reference_step]}, {value:.4f} "
        f"({100 * gap:+.1f}\\,\\%{weak_text(row)})"
    )
    others = []
    if "published_convention" in rows:
        for _, candidate in rows[rows.published_convention.astype(bool)].iterrows():
            if (candidate.damping_mass, candidate.reference_step) == (row.damping_mass, row.reference_step):
                continue
            nearest = _nearest_alpha(candidate.to_frame().T)
            if nearest is not None:
                g, lab, val, _ = nearest
                others.append(
                    f"{lab} {val:.4f} ({100 * g:+.1f}\\,\\%{weak_text(candidate)}) with the {candidate.damping_mass} damping mass "
                    f"against {REFERENCE_LABELS[candidate.reference_step]}"
                )
    if others:
        text += "; in the other candidate convention" + ("s" if len(others) > 1 else "") + " the nearest is " + _list(others, "{}")
    return text + "."


def _decimals(value: float) -> int:
    """The decimals a published value is given to (``2.93`` -> 2)."""
    text = f"{value:g}"
    return len(text.split(".")[1]) if "." in text else 0


def reproduces(value: float, published: float) -> bool:
    """Whether ``value`` rounds to ``published`` at the published precision."""
    return round(float(value), _decimals(published)) == round(float(published), _decimals(published))


def liggghts_reproduction(reconciliation: pd.DataFrame) -> str:
    """Whether any LIGGGHTS measurement of this pipeline reproduces the
    published LIGGGHTS alpha (rounds to it), with the measured range over
    the geometries per convention: said before any nearest value."""
    rows = reconciliation[reconciliation.method == "liggghts"] if len(reconciliation) else reconciliation
    columns = [c for c in RECONCILED_LABELS if c.startswith("alpha_liggghts_") and c in rows]
    if not len(rows) or not columns:
        return NOT_COMPUTED
    published = float(rows.published_alpha.iloc[0])
    if not rows[columns].notna().any().any():
        return f"No LIGGGHTS fiber of this study has the published value's {int(rows.n_particles.iloc[0])} spheres"
    ranges, hits = [], []
    for row in rows.itertuples():
        values = [float(getattr(row, c)) for c in columns if pd.notna(getattr(row, c))]
        convention = f"{row.damping_mass} mass against {REFERENCE_LABELS[row.reference_step]}"
        ranges.append(f"{value_range(values, '{:.4f}')} ({convention})")
        hits += [
            f"{RECONCILED_LABELS[c]} ({convention})"
            for c in columns
            if pd.notna(getattr(row, c)) and reproduces(getattr(row, c), published)
        ]
    measured = "; ".join(ranges)
    if hits:
        return f"The published {published:g} is reproduced by {_list(hits, '{}')}; the LIGGGHTS geometries give {measured}"
    return f"No LIGGGHTS measurement of this pipeline reproduces the published {published:g}: over the geometries it gives {measured}"


#: Below this centered adjusted R^2 a convention's fits describe the measured
#: steps too poorly for the published 0.999 to be theirs.
WEAK_FIT_R2 = 0.99


def _liggghts_fits(data: PaperData, damping_mass: str, reference_step: str, n: int) -> pd.DataFrame:
    """The linearised LIGGGHTS fits (every bond and geometry) of one convention at ``n`` spheres."""
    alpha = data.alpha
    return alpha[
        alpha.method.isin(data.study.liggghts_methods())
        & (alpha.fit == "linearized")
        & (alpha.damping_mass == damping_mass)
        & (alpha.reference_step == reference_step)
        & (alpha.n_particles == n)
    ]


#: The DOE column of each reference step.
REFERENCE_COLUMNS = {"dt_guo": "dt_guo", "sqrt_me_k": "dt_sqrt_me_k"}


def _undamped_misfit(data: PaperData, damping_mass: str, reference_step: str) -> str:
    """Why a convention's fits are weak, where the undamped points say it:
    at beta = 0 the measured step over the reference (every LIGGGHTS bond
    and geometry), which the formula sets to 1, and whether this
    design holds beta = 0. A referee read the low R^2 as the reference's
    fault, not the data's: it is the undamped points', and whether the
    published fit held them the slides do not record."""
    column = REFERENCE_COLUMNS[reference_step]
    ratios = []
    for doe in data.bond_does.values():
        undamped = doe[(doe.beta == 0) & (doe.damping_mass == damping_mass)] if column in doe else doe.iloc[:0]
        if len(undamped):
            ratios.append(undamped.dt_crit / undamped[column])
    betas = list(data.study.betas)
    if not ratios or not betas or min(betas) > 0:
        return ""
    measured = value_range(pd.concat(ratios), "{:.2f}")
    return (
        f": at $\\beta = 0$ the measured step is {measured} times {REFERENCE_LABELS[reference_step]}, where the formula gives 1, "
        "so the published $R^2$ rules it out if the study's fit held its undamped points, as this design's does"
    )


def weak_candidates(data: PaperData) -> frozenset:
    """The ``(damping_mass, reference_step)`` of the published LIGGGHTS
    value's candidate conventions whose LIGGGHTS fits all reach a centered
    adjusted R^2 below :data:`WEAK_FIT_R2`."""
    pub = data.published[data.published.method == "liggghts"]
    if not len(pub) or data.alpha is None or data.alpha.empty:
        return frozenset()
    weak = set()
    for row in pub.itertuples():
        fits = _liggghts_fits(data, row.damping_mass, row.reference_step, int(row.n_particles))
        if len(fits) and fits.adj_r2_centered.astype(float).max() < WEAK_FIT_R2:
            weak.add((row.damping_mass, row.reference_step))
    return frozenset(weak)


def candidate_conventions_sentence(data: PaperData) -> str:
    """Each candidate convention of the published LIGGGHTS value (its rows in
    the published values, with where each is read): this pipeline's
    linearised alpha of the 3D fiber of the fork's bond and the centered
    adjusted R^2 of the LIGGGHTS fits (every bond and geometry) in it,
    beside the published R^2; a convention whose fits reach less than
    :data:`WEAK_FIT_R2` is a weak candidate."""
    pub = data.published[data.published.method == "liggghts"]
    if not len(pub) or data.alpha is None or data.alpha.empty:
        return ""
    n = int(pub.n_particles.iloc[0])
    weak = weak_candidates(data)
    parts = []
    for row in pub.itertuples():
        fits = _liggghts_fits(data, row.damping_mass, row.reference_step, n)
        fork = alpha_row(data.alpha, "fiber3d", "vv", n, "linearized", row.damping_mass, system="fork", reference_step=row.reference_step)
        # the source's own words at the end of its path, "(its getMinDt, ...)"
        label = re.search(r"\(([^()]*)\)\s*$", str(getattr(row, "convention_path", "")))
        source = f" ({_tex_escape(label.group(1))})" if label else ""
        text = f"{row.damping_mass} mass against {REFERENCE_LABELS[row.reference_step]}{source}: "
        text += f"the fork's 3D fiber {_alpha_fmt(fork)}"
        if len(fits):
            r2 = fits.adj_r2_centered.astype(float)
            text += f", the LIGGGHTS fits' centered adjusted $R^2$ {value_range(r2, '{:.3f}')} beside the published {row.adj_r2:g}"
            if (row.damping_mass, row.reference_step) in weak:
                text += ", a weak candidate" + _undamped_misfit(data, row.damping_mass, row.reference_step)
        parts.append(text)
    count = {2: "two", 3: "three", 4: "four"}.get(len(parts), str(len(parts)))
    lead = "Its candidate convention" if len(parts) == 1 else f"Its {count} candidate conventions"
    return f"{lead} (\\texttt{{config/published\\_values.csv}} cites the files): " + "; ".join(parts)


def published_matches(alpha: pd.DataFrame, published: float, n) -> str:
    """Every eigen scheme and convention whose linearised alpha at ``n``
    rounds to ``published``: the published value names all of them, not one."""
    if alpha is None or alpha.empty:
        return NOT_COMPUTED
    rows = alpha[(alpha.method == "eigen") & (alpha.n_particles == n) & (alpha.fit == "linearized")]
    if not len(rows):
        return f"this study fits no eigen chain of $N = {particle_count_label(n)}$"
    rows = rows[[is_identified(r) and reproduces(r.alpha, published) for _, r in rows.iterrows()]]
    if not len(rows):
        return f"no eigen scheme or convention at $N = {particle_count_label(n)}$ gives {published:g}"
    # a match whose fit misses the steps (centered R^2 below the weak-candidate bar) is said to be one
    parts = [
        f"{SCHEMES[r.scheme].label} with the {r.damping_mass} damping mass against {REFERENCE_LABELS[r.reference_step]} ({r.alpha:.4f}"
        + (f", a poor fit: centered $R^2$ {r.adj_r2_centered:.3f}" if r.adj_r2_centered < WEAK_FIT_R2 else "")
        + ")"
        for r in rows.sort_values(["scheme", "damping_mass", "reference_step"]).itertuples()
    ]
    return f"at $N = {particle_count_label(n)}$ the published {published:g} is given by " + _list(parts, "{}")


def _published_macros(data: PaperData) -> list[str]:
    lines = []
    table = data.reconciliation if _present(data.reconciliation) else pd.DataFrame()
    for (method, scheme), macro in {("eigen", "euler"): "Euler", ("eigen", "vv_paper"): "VVpaper", ("liggghts", "vv"): "Liggghts"}.items():
        pub = data.published[(data.published.method == method) & (data.published.scheme == scheme)]
        lines.append(_macro(f"PubAlpha{macro}", _fmt(float(pub.alpha.iloc[0]) if len(pub) else None, "{:g}")))
        lines.append(_macro(f"PubN{macro}", _fmt(int(pub.n_particles.iloc[0]) if len(pub) else None, "{:d}")))
        lines.append(_macro(f"PubConvention{macro}", pub.convention_source.iloc[0] if len(pub) else NOT_COMPUTED))
        lines.append(_macro(f"PubDampingMass{macro}", pub.damping_mass.iloc[0] if len(pub) else NOT_COMPUTED))
        lines.append(_macro(f"PubReference{macro}", REFERENCE_LABELS[pub.reference_step.iloc[0]] if len(pub) else NOT_COMPUTED))
        row = (
            table[(table.method == method) & (table.n_particles == int(pub.n_particles.iloc[0])) & table.published_convention]
            if len(pub) and len(table)
            else pd.DataFrame()
        )
        # a value with several candidate conventions: the first candidate's row
        if len(row):
            row = row[(row.damping_mass == pub.damping_mass.iloc[0]) & (row.reference_step == pub.reference_step.iloc[0])]
        if method == "eigen":
            value = float(row.alpha_axial.iloc[0]) if len(row) else None
            lines.append(_macro(f"OursAtPub{macro}", _fmt(value, "{:.4f}")))
        else:
            for column, suffix in (
                ("alpha_fiber3d_guo", "Guo"),
                ("alpha_fiber3d_composite", "Composite"),
                ("alpha_fiber3d_fork", "Fork"),
                ("alpha_axial", "Axial"),
            ):
                value = float(row[column].iloc[0]) if len(row) and column in row else None
                lines.append(_macro(f"OursAtPub{macro}{suffix}", _fmt(value, "{:.4f}")))
            for geometry, gmacro in GEOMETRY_MACRO.items():
                column = f"alpha_liggghts_{geometry}"
                value = float(row[column].iloc[0]) if len(row) and column in row else None
                lines.append(_macro(f"OursAtPub{macro}{gmacro}", _fmt(value, "{:.4f}")))
    lines.append(_macro("PubNearestLiggghts", nearest_to_published(table, "liggghts", weak_candidates(data))))
    lines.append(_macro("PubLiggghtsCandidates", candidate_conventions_sentence(data)))
    lines.append(_macro("PubReproducedLiggghts", liggghts_reproduction(table)))
    verlet = data.published[(data.published.method == "eigen") & (data.published.scheme == "vv_paper")]
    lines.append(
        _macro(
            "PubMatchesVVpaper",
            published_matches(data.alpha, float(verlet.alpha.iloc[0]), int(verlet.n_particles.iloc[0])) if len(verlet) else NOT_COMPUTED,
        )
    )
    lines += fork_verdict_macros(data.fork)
    return lines


def _counts_phrase(counts: list, every: list) -> str:
    r"""``counts`` (a subset of the sorted ``every``) in words: ``$N \ge 5$``
    where they are every count from one on, else a list (the infinite fiber named)."""
    counts = sorted(counts)
    if len(counts) > 2 and counts == every[every.index(counts[0]) :]:
        return f"$N \\ge {particle_count_label(counts[0])}$" + (" (the infinite fiber included)" if is_infinite(counts[-1]) else "")
    return "$N$ = " + _list([particle_count_label(n) for n in counts], "{}")


def fork_verdict_phrase(rows: pd.DataFrame) -> str:
    r"""Where the fork's step is unsafe, from its verdict rows of one damping
    convention at beta > 0, per N: ``unsafe at every damped point for
    $N \ge 5$, safe at every one for $N$ = 2 and 3`` (an N with both:
    ``unsafe at k of m points for ...``)."""
    by_n = rows.groupby("n_particles").safe.agg(["sum", "count"])
    every = sorted(by_n.index)
    unsafe = [n for n in every if by_n.loc[n, "sum"] == 0]
    safe = [n for n in every if by_n.loc[n, "sum"] == by_n.loc[n, "count"]]
    parts = []
    if unsafe:
        parts.append(f"unsafe at every damped point for {_counts_phrase(unsafe, every)}")
    for n in [n for n in every if n not in unsafe and n not in safe]:
        parts.append(
            f"unsafe at {int(by_n.loc[n, 'count'] - by_n.loc[n, 'sum'])} of {int(by_n.loc[n, 'count'])} for $N$ = {particle_count_label(n)}"
        )
    if safe:
        parts.append(f"safe at every {'one' if parts else 'damped point'} for {_counts_phrase(safe, every)}")
    return ", ".join(parts)


#: The fork's formulas and the bond models of its verdict, as macro letters.
FORK_FORMULA_MACRO = {"getmindt": "GetMinDt", "examples": "Examples"}
FORK_FORMULA_LABEL = {"getmindt": "getMinDt", "examples": "examples"}
FORK_MODEL_MACRO = {"fork": "Fork", "guo": "Guo"}
FORK_METRICS = ("Worst", "WorstN", "WorstBeta", "UnsafeShare", "Best", "Verdict", "Undamped")


def fork_convention(fork: pd.DataFrame | None) -> str | None:
    """The damping convention the paper judges the fork's formulas in: the
    fork's own (effective mass) where the study has it, else the one it has."""
    if not _present(fork):
        return None
    conventions = set(fork.damping_mass)
    return "effective" if "effective" in conventions else sorted(conventions)[0]


def fork_verdict_macros(fork: pd.DataFrame | None) -> list[str]:
    r"""``\Fork<metric><formula><model>`` for each of the fork's formulas
    against each bond model in :func:`fork_convention` (``\ForkDampingMass``):
    the worst and best ratio to the exact step at beta > 0 (and where the
    worst is), the share of damped points where it is unsafe, where it is
    unsafe (per N) and the largest ratio undamped; ``\ForkOtherConvention``
    the worst ratios in the other convention (empty without it);
    ``\ForkConclusion``; the formulas' alpha as ``\ForkAlpha`` and
    ``\ForkExamplesAlpha``."""
    from ..physics.reference_steps import FORK_EXAMPLES_ALPHA, FORK_GETMINDT_ALPHA

    convention = fork_convention(fork)
    lines = [
        _macro("ForkAlpha", f"{FORK_GETMINDT_ALPHA:g}"),
        _macro("ForkExamplesAlpha", f"{FORK_EXAMPLES_ALPHA:g}"),
        _macro("ForkDampingMass", convention or NOT_COMPUTED),
        _macro("ForkConclusion", fork_conclusion(fork, convention) if convention else ""),
        _macro("ForkOtherConvention", fork_other_convention(fork, convention) if convention else ""),
    ]
    for formula, fmacro in FORK_FORMULA_MACRO.items():
        for model, mmacro in FORK_MODEL_MACRO.items():
            name = f"{fmacro}{mmacro}"
            rows = _verdict_rows(fork, formula, model, convention) if convention else None
            damped = rows[rows.beta > 0] if rows is not None else None
            if damped is None or not len(damped):
                lines += [_macro(f"Fork{m}{name}", NOT_COMPUTED) for m in FORK_METRICS]
                continue
            worst = damped.loc[damped.formula_over_exact.idxmax()]
            undamped = rows[rows.beta == 0]
            lines += [
                _macro(f"ForkWorst{name}", f"{worst.formula_over_exact:.3f}"),
                _macro(f"ForkWorstN{name}", particle_count_label(worst.n_particles, math=True)),
                _macro(f"ForkWorstBeta{name}", f"{worst.beta:.4g}"),
                _macro(f"ForkUnsafeShare{name}", f"{100 * (~damped.safe).mean():.0f}"),
                _macro(f"ForkBest{name}", f"{damped.formula_over_exact.min():.3f}"),
                _macro(f"ForkVerdict{name}", fork_verdict_phrase(damped)),
                _macro(f"ForkUndamped{name}", f"{undamped.formula_over_exact.max():.3f}" if len(undamped) else NOT_COMPUTED),
            ]
    return lines


def _verdict_rows(fork: pd.DataFrame, formula: str, model: str, damping_mass: str) -> pd.DataFrame:
    return fork[(fork.formula == formula) & (fork.model == model) & (fork.damping_mass == damping_mass)]


def fork_other_convention(fork: pd.DataFrame, convention: str) -> str:
    """The worst ratio at beta > 0 of each formula and bond model in the
    conventions other than ``convention``, as a sentence ("" without any)."""
    sentences = []
    for dm in sorted(set(fork.damping_mass) - {convention}):
        parts = []
        for formula in FORK_FORMULA_MACRO:
            worst = []
            for model, label in (("fork", "the fork's bond"), ("guo", "Guo's")):
                rows = _verdict_rows(fork, formula, model, dm)
                rows = rows[rows.beta > 0]
                if len(rows):
                    worst.append(f"{ratio_text(float(rows.formula_over_exact.max()))} ({label})")
            if worst:
                name = "\\texttt{getMinDt}" if formula == "getmindt" else "the decks' step"
                parts.append(f"{name} at most {' and '.join(worst)}")
        if parts:
            sentences.append(f"With {dm}-mass dashpots: {'; '.join(parts)} times the exact step.")
    return " ".join(sentences)


def _safety_clause(rows: pd.DataFrame) -> str:
    r"""``safe (at most 0.681 times the exact step)`` or ``unsafe at every
    damped point for $N \ge 5$, safe at every one for $N$ = 2 and 3 (up to
    1.057 times the exact step)``, of damped rows: where it is unsafe by N
    (:func:`fork_verdict_phrase`; a share of the points is a property of
    the grid of N, not of the formula)."""
    worst = ratio_text(float(rows.formula_over_exact.max()))
    if rows.safe.all():
        return f"safe at every damped point (at most {worst} times the exact step)"
    # the worst ratio belongs to the unsafe points, not to the last clause of the phrase (a referee read it so)
    return f"{fork_verdict_phrase(rows)}; at worst it is {worst} times the exact step"


def fork_conclusion(fork: pd.DataFrame | None, damping_mass: str) -> str:
    """The conclusion on the fork's formulas, from the verdict rows at beta > 0
    with the fork's own damping mass: for the fork's bond, then for Guo's,
    and, where the two verdicts differ, the term that makes them differ."""
    if not _present(fork):
        return ""
    damped = fork[fork.beta > 0]
    sentences, verdicts = [], {}
    for model, label in (("fork", "the fork's own bond"), ("guo", "Guo's bond")):
        getmindt = _verdict_rows(damped, "getmindt", model, damping_mass)
        examples = _verdict_rows(damped, "examples", model, damping_mass)
        if not len(getmindt):
            continue
        verdicts[model] = bool(getmindt.safe.all())
        text = f"For {label} ({damping_mass} damping mass, every $N$ swept) the fork's \\texttt{{getMinDt}} is {_safety_clause(getmindt)}"
        if len(examples):
            text += f" and its example decks' step is {_safety_clause(examples)}"
        sentences.append(text + ".")
    if len(set(verdicts.values())) == 2:
        bending = {model: _verdict_rows(damped, "getmindt", model, damping_mass).binding_mode == "bending" for model in verdicts}
        shares = {model: 100 * binds.mean() for model, binds in bending.items()}
        sentences.append(
            "The verdicts differ by one term: Guo's bond gives the shear dashpot its moment, the fork's code applies "
            f"the dashpot's force without it. Bending binds at {shares['guo']:.0f}\\,\\% of these points for Guo's bond "
            f"and at {shares['fork']:.0f}\\,\\% for the fork's."
        )
    # the other damping convention, where it turns a formula's verdict for the fork's bond (a
    # referee read "the decks' step is safe" as holding for both; with full-mass dashpots it is not)
    for other in sorted(set(damped.damping_mass) - {damping_mass}):
        for formula, name in (("getmindt", "\\texttt{getMinDt}"), ("examples", "the example decks' step")):
            mine, theirs = _verdict_rows(damped, formula, "fork", damping_mass), _verdict_rows(damped, formula, "fork", other)
            if len(mine) and len(theirs) and bool(mine.safe.all()) != bool(theirs.safe.all()):
                sentences.append(f"With {other}-mass dashpots, for the fork's own bond {name} is {_safety_clause(theirs)}.")
    return " ".join(sentences)


def free_fiber_sentence(table: pd.DataFrame) -> str:
    """What the released free fiber ends with in :func:`fork_convention`, per bond model: the largest
    angular momentum of each model that conserves it (against the fork's),
    and the fork's largest spin with where it is, and how close stepping
    came to the closed form."""
    first = table.iloc[0]
    # in the fork's own damping convention where the study has it
    convention = fork_convention(table)
    table = table[table.damping_mass == convention]
    fork = table[table.model == "fork"]
    if not len(fork):
        return ""
    scale = float(fork.angular_momentum.abs().max())
    worst = fork.loc[fork.spin_per_guo_step.abs().idxmax()]
    closed = float(((fork.angular_momentum - fork.predicted).abs() / fork.predicted.abs()).max())
    energy = fork.spin_energy_ratio
    others = table[table.model != "fork"]
    # fork_convention falls back to the convention the study has: then it is not the fork's
    whose = "the fork's convention" if convention == "effective" else "the study has no run in the fork's, effective mass"
    kept_text = ""
    if len(others):
        labels = _list([_model_label(m) for m in dict.fromkeys(others.model)], "{}")
        ratio = float(others.angular_momentum.abs().max()) / scale
        kept_text = f"keeps zero angular momentum with {labels} (at most {tex_number(rounded_up(ratio, 2), 2)} of the fork's largest); "
    return (
        f"With {convention}-mass dashpots ({whose}; every number of this paragraph, the other in "
        f"\\texttt{{results/tables/free\\_fiber.csv}}), released at rest with every sphere turned by "
        f"{first.shear_angle:g}\\,rad (every bond sheared), a free fiber of "
        f"{int(first.n_particles)} spheres {kept_text}with the fork's bond it ends turning at up to "
        f"{abs(worst.spin_per_guo_step):.3g} times that angle per $\\Delta t_{{\\mathrm{{Guo}}}}$ ($\\beta = {worst.beta:.4g}$, "
        f"{worst.damping_mass} damping mass), as the closed form $g^T C x_0$ says ($g$ a small rigid rotation of the fiber, $C$ its "
        f"damping matrix, $x_0$ the released state; to {tex_number(closed, 2)}, relative). "
        f"The kinetic energy of that spin is {tex_number(energy.min())} to {tex_number(energy.max())} times "
        f"the strain energy the fiber was released with over the damped $\\beta$ levels"
        + (": the dashpots do work on the fiber" if fork.spin_energy_ratio.max() > 1 else "")
    )


def deck_name(example: str) -> str:
    """A fork example deck as the text names it: ``cantilever_beam`` (its
    folder) as "cantilever beam", ``3_point_bending`` as "3 point bending"."""
    return _tex_escape(str(example).replace("_", " "))


def fork_examples_sentence(table: pd.DataFrame) -> str:
    """The fork's example decks against the exact step: how many are judged,
    whether each is safe under the fork's bond and under Guo's, the largest
    ratios and where."""
    judged = table[table.status == "judged"]
    others = table[table.status != "judged"]
    parts = [f"Of the fork's {len(table)} example decks, {len(judged)} build fibers the linear model judges"]
    if len(others):
        reasons = sorted(set(others.status))
        parts[0] += f" (the other {len(others)}: {'; '.join(_tex_escape(r) for r in reasons)})"
    if not len(judged):
        return parts[0] + "."
    for column, label in (("script_over_exact", "the fork's bond"), ("script_over_guo", "Guo's bond")):
        worst = judged.loc[judged[column].idxmax()]
        unsafe = int((judged[column] > 1).sum())
        verdict = "every deck's step is stable" if not unsafe else f"{unsafe} of {len(judged)} decks' steps are unstable"
        parts.append(
            f"under {label} {verdict} (at most {ratio_text(float(worst[column]))} times the exact step, {deck_name(worst.example)})"
        )
    return parts[0] + "; " + "; ".join(parts[1:]) + "."


#: How Table 7 prints a deck's ends: as the linear model holds them.
ENDS_AS_MODELLED = {"clamped_one": "one clamped", "clamped_both": "both clamped", "supported": "free (rods left out)"}


def fork_examples_table(table: pd.DataFrame) -> str:
    """``fork_examples.tex``: each judged deck's step against the exact one."""
    judged = table[table.status == "judged"]
    frame = pd.DataFrame(
        {
            "deck": judged.example.map(deck_name),
            "N": judged.n_particles.astype(int),
            # as modelled: a deck's support rods push only and are left out (it read "supported", judged free)
            "ends": judged.ends.map(ENDS_AS_MODELLED).fillna(judged.ends),
            "beta": judged.beta,
            "dt (s)": judged.dt_script,
            # the exact steps are dt over these ratios, and a ratio above 1 is
            # unsafe (results/tables/fork_examples.csv has both, and safe, safe_guo)
            "ratio": judged.script_over_exact,
            "binds": judged.binding_mode,
            "Guo ratio": judged.script_over_guo,
            "Guo binds": judged.binding_mode_guo,
        }
    )
    formats = {"beta": "{:g}", "dt (s)": "{:.2e}", "ratio": "{:.3f}", "Guo ratio": "{:.3f}"}
    return to_latex(frame, formats)


#: The methods the cost sentence names, with its macro.
COST_MACROS = {
    "CostModal": "eigen, modal solver",
    "CostDense": "eigen, dense solver",
    "CostLiggghts": "LIGGGHTS, bracketed start",
    "CostBlind": "LIGGGHTS, blind start",
    # the blind start's points bracketed: the like-for-like figure beside the blind start's
    "CostLiggghtsSample": "LIGGGHTS, bracketed start, blind-sample points",
}


def _cost(costs: pd.DataFrame | None, method: str, column: str = "seconds_per_point"):
    """The one value of ``column`` of ``method`` in the cost table (its one row), or None."""
    rows = costs[costs.method == method] if _present(costs) else pd.DataFrame()
    if len(rows) > 1:
        raise ValueError(f"costs: {len(rows)} rows of method {method!r}; the table gives one figure per method")
    return float(rows[column].iloc[0]) if len(rows) else None


def cost_ranking(costs: pd.DataFrame) -> str:
    """The methods by cost per point, most expensive first, each with its
    figure as the table prints it: one ranking per clock (CPU and wall
    times ranked in one list compared what differs, the fork's blind
    LIGGGHTS runs' 0.78 s of wall time with 0.19 s of CPU)."""
    parts = []
    for clock, rows in costs.groupby("clock", sort=True):
        order = rows.sort_values("seconds_per_point", ascending=False)
        ranked = "; ".join(f"{_tex_escape(row.method)} {cost_seconds(row.seconds_per_point)}\\,s" for row in order.itertuples())
        parts.append(f"by {clock} time: {ranked}")
    # "Per point \\CostRanking.": the first ranking continues the sentence, each next one starts its own
    return ". ".join([parts[0], *(part[0].upper() + part[1:] for part in parts[1:])]) if parts else NOT_COMPUTED


def _cost_macros(costs: pd.DataFrame | None) -> list[str]:
    lines = []
    for macro, method in COST_MACROS.items():
        value = _cost(costs, method)
        lines.append(_macro(macro, cost_seconds(value) if value is not None and math.isfinite(value) else NOT_COMPUTED))
        if method.startswith("LIGGGHTS"):
            lines.append(_macro(f"{macro}Runs", _fmt(_cost(costs, method, "runs_per_point"), COST_FORMATS["runs_per_point"])))
    lines.append(_macro("CostRanking", cost_ranking(costs) if _present(costs) else NOT_COMPUTED))
    # the fibre the in-process solver sample times (its per-point cost is extrapolated from it)
    sample = costs[costs.method == COST_MACROS["CostModal"]] if _present(costs) else pd.DataFrame()
    found = re.search(r"chain N = (\d+)", str(sample.detail.iloc[0])) if len(sample) else None
    lines.append(_macro("CostSampleN", found.group(1) if found else NOT_COMPUTED))
    return lines


def numbers(data: PaperData) -> str:
    """``numbers.tex``: the macros of the paper."""
    study = data.study
    eigen_on, fiber3d_on = study.eigen.enabled, study.fiber3d.enabled
    liggghts_on = _present(data.liggghts)
    dm = study.primary_damping_mass
    youngs, damping, mat = study.youngs_modulus_range, study.damping_range, study.material
    betas = np.asarray(study.betas)
    lines = ["% Generated by fiberdt.presentation.paper from the result tables. Do not edit."]
    lines += _flag("eigen", eigen_on) + _flag("fiberthreed", fiber3d_on) + _flag("liggghts", liggghts_on)
    lines += _flag("validation", _present(data.validation)) + _flag("detector", _present(data.detector))
    lines += _flag("fork", _present(data.fork)) + _flag("costs", _present(data.costs))
    lines += _flag("freefiber", _present(data.free_fiber)) + _flag("forkexamples", _present(data.fork_examples))
    lines += [
        _macro("FreeFiberSentence", free_fiber_sentence(data.free_fiber) if _present(data.free_fiber) else ""),
        _macro("ForkExamplesSentence", fork_examples_sentence(data.fork_examples) if _present(data.fork_examples) else ""),
    ]
    lines += _flag("sweep", bool(data.sweeps))
    for method, suffix in PAPER_ALPHA_TABLES.items():
        rows = paper_alpha_rows(data.alpha, method, dm, particles=paper_alpha_particles(study, method))
        note = not_identified_note(rows)
        lines.append(_macro(f"NotIdentifiedNote{suffix}", note))
        if method == "fiber3d":  # the published table's dashes point to the 3D table's n.i.
            lines.append(_macro("NotIdentifiedClausePublished", NOT_IDENTIFIED_PUBLISHED if note else ""))
    for scheme, macro in SCHEME_MACRO.items():
        lines += _flag(f"scheme{macro.lower()}", eigen_on and scheme in study.eigen.schemes)
    lines += [
        _macro("Radius", f"{mat.radius * 1e3:g}"),
        _macro("Density", f"{mat.density:g}"),
        _macro("Poisson", f"{mat.poisson:g}"),
        _macro("ShearFormKey", mat.shear_form.replace("_", r"\_")),
        _macro("Emin", f"{youngs.start / 1e9:g}"),
        _macro("Emax", f"{youngs.stop / 1e9:g}"),
        _macro("Elevels", youngs.count),
        _macro("Betamin", f"{damping.start:g}"),
        _macro("Betamax", f"{damping.stop:g}"),
        _macro("Betalevels", damping.count),
        _macro("BetaFirstDamped", _fmt(float(min(b for b in betas if b > 0)) if any(betas > 0) else None, "{:.4g}")),
        _macro("Velocities", _list(study.liggghts.velocities)),
        _macro("HertzVelocity", f"{study.hertz_velocity:g}"),
        _macro("FitConfidencePercent", f"{100 * study.fit_confidence:g}"),
        _macro("ParticleCounts", _list(study.eigen.particles, "{:d}")),
        _macro("ThreeDParticleCounts", _list(study.fiber3d.particles, "{:d}")),
        # the published table's dashes: the schemes the 3D DOE runs (the closure is not one by default)
        _macro("ThreeDSchemes", _list([SCHEMES[s].label for s in study.fiber3d.schemes], "{}")),
        _macro("DampingMass", dm),
        _macro("DampingMasses", _list(study.damping_masses, "{}")),
        _macro("Solver", study.eigen.solver),
        _macro("Nlargest", max(study.eigen.particles)),
        _macro("Nsmallest", min(study.eigen.particles)),
    ]
    lines.append(_macro("YoungsExponents", youngs_exponents_phrase(data, dm)))
    lines += _alpha_macros(data, dm)
    lines += _eigen_comparison_macros(data, dm)
    lines += _fiber3d_macros(data, dm)
    lines += _liggghts_macros(data, dm)
    lines += _bond_macros(data)
    lines += _published_macros(data)
    lines += _cost_macros(data.costs)
    packages = data.provenance.get("packages", {})
    lines += [
        _macro("ConfigHash", str(data.provenance.get("config_sha256", "unknown"))[:12]),
        _macro("SympyVersion", packages.get("sympy", "unknown")),
        _macro("StatsmodelsVersion", packages.get("statsmodels", "unknown")),
        _macro("SnakemakeVersion", packages.get("snakemake", "unknown")),
        _macro("LiggghtsVersion", str(data.provenance.get("liggghts", "unknown")).replace("_", r"\_").replace("~", "-")),
    ]
    return "\n".join(lines) + "\n"


def derivations(schemes: list[str]) -> str:
    """``derivations.tex``: a subsection per derived scheme, input from the
    derivation stage's LaTeX."""
    lines = ["% Generated by fiberdt.presentation.paper. Do not edit."]
    for scheme in schemes:
        lines += [f"\\subsection*{{{SCHEMES[scheme].title}}}", f"\\input{{derivation_{scheme}.tex}}"]
    return "\n".join(lines) + "\n"


ALPHA_PAPER_COLUMNS = [
    "system",
    "scheme",
    "n_particles",
    "fit",
    "alpha",
    "ci_low",
    "ci_high",
    "adj_r2",
    "adj_r2_centered",
    "worst_unsafe_residual",
]


#: The fits' names in the paper's alpha tables (their captions spell them out).
FIT_ABBREVIATIONS = {"linearized": "lin.", "nonlinear": "nonlin."}
#: The bond models' and geometries' names in the paper's tables (the
#: tables keep the keys: ``guo``, ``head_on``).
SYSTEM_LABELS = {"guo": "Guo's", "composite": "composite", "fork": "fork's", "axial": "axial", "head_on": "head-on"}


def system_label(system: str) -> str:
    """A system key (bond model, geometry, chain) as the paper names it."""
    return SYSTEM_LABELS.get(system, system.replace("_", " "))


#: The methods with an alpha table in the paper, and the macro suffix of each.
PAPER_ALPHA_TABLES = {"eigen": "Eigen", "fiber3d": "Fiberthreed", "liggghts": "Liggghts"}
#: What an alpha table's caption says of "n.i." where the table prints it.
NOT_IDENTIFIED_NOTE = r"n.i.: the design does not identify $\alpha$, and no CI, $R^2$ or worst unsafe residual is given; "
#: What the published table's caption says of the 3D table's "n.i.", where that table prints it.
NOT_IDENTIFIED_PUBLISHED = r"; where its design does not identify $\alpha$, Table~\ref{tab:fiber3d} prints n.i."


def paper_alpha_particles(study: Study, method: str) -> tuple[int, ...] | None:
    """The particle counts of ``method``'s alpha table in the paper: the 3D
    DOE's (the sweep's every N is Fig. alpha's), every count otherwise."""
    return tuple(study.fiber3d.particles) if method == "fiber3d" else None


def paper_alpha_rows(
    alpha: pd.DataFrame, method: str, damping_mass: str, reference_step: str = "dt_guo", particles: Iterable[int] | None = None
) -> pd.DataFrame:
    """The rows of :func:`alpha_table`: one method, convention and reference
    step; with ``particles``, only those particle counts and the infinite
    fiber, and each N's fit with the most points."""
    if alpha is None or "method" not in alpha:
        return pd.DataFrame()
    rows = alpha[(alpha.method == method) & (alpha.damping_mass == damping_mass) & (alpha.reference_step == reference_step)]
    if particles is not None:
        rows = rows[rows.n_particles.isin([*particles, INFINITE])]
        # an N both in the DOE and in the sweep: the fit with more points (the DOE's)
        key = ["system", "scheme", "n_particles", "fit"]
        rows = rows.sort_values("n_points", ascending=False, kind="stable").drop_duplicates(key).sort_index()
    return rows


def not_identified_note(rows: pd.DataFrame) -> str:
    """:data:`NOT_IDENTIFIED_NOTE` where the table of ``rows`` prints "n.i."
    (a fit whose design does not identify alpha), else nothing: a caption
    explains only what its table shows."""
    if rows.empty or "alpha" not in rows:
        return ""
    return NOT_IDENTIFIED_NOTE if (alpha_cells(rows).alpha.astype(object) == NOT_IDENTIFIABLE).any() else ""


def alpha_table(
    alpha: pd.DataFrame, method: str, damping_mass: str, reference_step: str = "dt_guo", particles: Iterable[int] | None = None
) -> str:
    """One method's alpha table for the paper: one convention and reference
    step; with ``particles``, only those particle counts and the infinite
    fiber (a long N sweep belongs in a figure, not on a page)."""
    rows = paper_alpha_rows(alpha, method, damping_mass, reference_step, particles)
    frame = (
        alpha_cells(rows)[ALPHA_PAPER_COLUMNS]
        .assign(
            n_particles=rows.n_particles.map(particle_count_label),
            scheme=rows.scheme.map(lambda k: SCHEMES[k].label),
            system=rows.system.map(system_label),
        )
        # short fit names (the captions say them): with three bond models the
        # 3D table ran 6 pt past the text width
        .replace({"fit": FIT_ABBREVIATIONS, "alpha": {NOT_IDENTIFIABLE: "n.i."}})
        .rename(
            columns={
                "n_particles": "N",
                # short headers: the table fits the text width at 8 pt
                "ci_low": "CI low",
                "ci_high": "CI high",
                # adjusted R^2, uncentered and centered (the captions say it)
                "adj_r2": R2_UNCENTERED,
                "adj_r2_centered": R2_CENTERED,
                "worst_unsafe_residual": "worst unsafe",
                "alpha": ALPHA_HEADER,
            }
        )
    )
    formats = {ALPHA_HEADER: ALPHA_FORMATS["alpha"], "CI low": ALPHA_FORMATS["ci_low"], "CI high": ALPHA_FORMATS["ci_high"]}
    formats |= {R2_UNCENTERED: "{:.5f}", R2_CENTERED: "{:.4f}", "worst unsafe": ALPHA_FORMATS["worst_unsafe_residual"]}
    return to_latex(frame.reset_index(drop=True), formats)


#: The 3D models as the reconciliation's short headers.
PUBLISHED_MODEL_HEADERS = {"guo": "3D Guo", "composite": "3D comp.", "fork": "3D fork"}


def published_column(column: str) -> str:
    """A reconciliation column as a short header: ``alpha_fiber3d_guo`` as
    "3D Guo", ``alpha_liggghts_fork_head_on`` as "L. fork head-on" (the
    caption spells out L. and comp.), never a raw key."""
    name = column.removeprefix("alpha_")
    if name.startswith("fiber3d_"):
        model = name.removeprefix("fiber3d_")
        return PUBLISHED_MODEL_HEADERS.get(model, f"3D {model}")
    if name.startswith("liggghts_"):
        return "L. " + name.removeprefix("liggghts_").replace("_", " ").replace("head on", "head-on")
    return name


def published_table(reconciliation: pd.DataFrame) -> str:
    """``published.tex``: the reconciliation, one row per published value,
    damping convention and reference step."""
    columns = [c for c in reconciliation.columns if c.startswith("alpha_")]
    frame = reconciliation[
        ["method", "n_particles", "published_alpha", "damping_mass", "reference_step", "published_convention", *columns]
    ].copy()
    frame["published_convention"] = np.where(frame.published_convention, reconciliation.convention_source, "")
    frame["reference_step"] = frame.reference_step.map(REFERENCE_CELLS)
    frame["method"] = frame.method.map(lambda m: "LIGGGHTS" if m == "liggghts" else m)
    names = {
        "published_alpha": "published",
        "published_convention": "its conv.",
        "reference_step": "reference",
        "n_particles": "N",
        "damping_mass": "damping mass",
    }
    names |= {c: published_column(c) for c in columns}
    formats = {names[c]: "{:.3f}" for c in columns} | {"published": "{:g}"}
    frame = frame.rename(columns=names)
    # split (models; then the LIGGGHTS measurements, one row per bond and
    # convention, a column per geometry) so that each fits the text width at 8 pt
    key = ["method", "N", "published", "damping mass", "reference", "its conv."]
    models = [names[c] for c in columns if not c.startswith("alpha_liggghts_")]
    parts = [to_latex(frame[key + models], formats)]
    measured = _measured_by_bond(frame, [c for c in columns if c.startswith("alpha_liggghts_")], names)
    if len(measured):
        parts.append(to_latex(measured, {g.replace("_", "-"): "{:.3f}" for g in GEOMETRY_MACRO}))
    return stacked_tabulars(parts)


def _measured_by_bond(frame: pd.DataFrame, columns: list[str], names: dict[str, str]) -> pd.DataFrame:
    """The LIGGGHTS columns of the reconciliation (``alpha_liggghts_<geometry>``
    of the composite bond, ``alpha_liggghts_<bond>_<geometry>`` of the
    others) as one row per bond and convention of the rows that have them,
    a column per geometry (method, N and published value are the caption's)."""
    bonds = [b for b in BOND_MACRO if b != "composite"]
    records = []
    for bond in BOND_MACRO:
        mine = {}
        for column in columns:
            rest = column.removeprefix("alpha_liggghts_")
            owner = next((b for b in bonds if rest.startswith(b + "_")), "composite")
            if owner == bond:
                mine[rest.removeprefix(bond + "_") if owner != "composite" else rest] = names[column]
        if not mine:
            continue
        for _, row in frame[frame[list(mine.values())].notna().any(axis=1)].iterrows():
            record = {"bond": BOND_HEADERS[bond], "damping mass": row["damping mass"], "reference": row["reference"]}
            record |= {"its conv.": row["its conv."]}
            record |= {geometry.replace("_", "-"): row[label] for geometry, label in mine.items()}
            records.append(record)
    return pd.DataFrame(records)


def stacked_tabulars(parts: list[str]) -> str:
    """Tabulars one under the other in one box (a table split to fit the width)."""
    if len(parts) == 1:
        return parts[0]
    return "\\begin{tabular}{@{}c@{}}\n" + "\\\\[1.5ex]\n".join(parts) + "\\end{tabular}\n"


def validation_table(validation: pd.DataFrame) -> str:
    """``validation.tex``: the LIGGGHTS chain per family against the 3D
    prediction: the ends of the final bisection bracket relative to it."""
    # each row's fiber (N spheres, E) as well: the table did not say which chain it measured
    fiber = [c for c in ("n_particles", "youngs_modulus") if c in validation]
    frame = validation[["perturbation", *fiber, "beta", "damping_mass", "dt_predicted"]].copy()
    brackets = validation_brackets(validation)
    frame["stable end (%)"] = 100 * brackets.low
    frame["unstable end (%)"] = 100 * brackets.high
    # steps and moduli with LaTeX exponents (it printed 2.60854e-06)
    frame["dt_predicted"] = [TexMath(tex_number(v, 6)) for v in validation.dt_predicted]
    if "youngs_modulus" in frame:
        frame["youngs_modulus"] = [TexMath(tex_number(v, 3)) for v in validation.youngs_modulus]
    names = {"damping_mass": "damping mass", "dt_predicted": "predicted (s)", "n_particles": "N", "youngs_modulus": "E (Pa)"}
    # numeric columns stay right-aligned, typeset or not
    align = "".join("r" if pd.api.types.is_numeric_dtype(validation[c]) else "l" for c in frame.columns[:-2]) + "rr"
    return to_latex(frame.rename(columns=names), {"beta": "{:g}", "stable end (%)": "{:+.3f}", "unstable end (%)": "{:+.3f}"}, align)


def fork_table(fork: pd.DataFrame) -> str:
    """``fork.tex``: per bond model, formula and damping convention, each
    formula's step over the exact one undamped (largest over N) and at
    beta > 0 (smallest, largest, and the share of damped points unsafe)."""
    rows = []
    order = {**{m: i for i, m in enumerate(FORK_MODEL_MACRO)}, **{f: i for i, f in enumerate(FORK_FORMULA_MACRO)}}
    keys = sorted(fork.groupby(["model", "formula", "damping_mass"]).groups, key=lambda k: (order.get(k[0], 9), order.get(k[1], 9), k[2]))
    for model, formula, dm in keys:
        group = _verdict_rows(fork, formula, model, dm)
        damped, undamped = group[group.beta > 0], group[group.beta == 0]
        rows.append(
            {
                "bond": system_label(model),
                "formula": FORK_FORMULA_LABEL.get(formula, formula),
                "damping mass": dm,
                "undamped, max": undamped.formula_over_exact.max() if len(undamped) else float("nan"),
                "damped, min": damped.formula_over_exact.min(),
                "max": damped.formula_over_exact.max(),
                "unsafe (%)": 100 * (~damped.safe).mean(),
            }
        )
    frame = pd.DataFrame(rows)
    return to_latex(frame, {"undamped, max": "{:.3f}", "damped, min": "{:.3f}", "max": "{:.3f}", "unsafe (%)": "{:.0f}"})


# ------------------------------------------------------------ time-step rules

_DIGITS = ("Zero", "One", "Two", "Three", "Four", "Five", "Six", "Seven", "Eight", "Nine")
_NUMBERS = {"10": "Ten", "20": "Twenty", "40": "Forty", "03": "PointThree"}


def macro_letters(name: str) -> str:
    """A rule's or bond model's name as LaTeX macro letters: ``rayleigh_10`` -> ``RayleighTen``."""
    parts = []
    for part in name.split("_"):
        if part.isdigit():
            parts.append(_NUMBERS.get(part) or "".join(_DIGITS[int(d)] for d in part))
        else:
            parts.append(part.capitalize())
    return "".join(parts)


def _beta_range(low: float, high: float) -> str:
    if not math.isfinite(low):
        return "nowhere"
    return f"$\\beta = {low:.4g}$" if low == high else f"$\\beta$ from {low:.4g} to {high:.4g}"


def ratio_text(value: float) -> str:
    """A ratio to the exact step in three significant digits, trailing zeros
    kept (2.001 is "2.00", a ratio, not the count "2"), more where those
    would print a ratio other than 1 as 1 (1.0004 is unsafe)."""
    if not math.isfinite(value):
        return NOT_COMPUTED
    if value == 1.0:
        return "1"
    if abs(value) >= 100:  # 416, 1660: "416." and "1.66e+03" read as typos
        return f"{round(value, 2 - math.floor(math.log10(abs(value)))):.0f}"
    for digits in range(3, 10):
        text = f"{value:#.{digits}g}"
        if float(text) != 1.0:
            return text
    return f"{value:.10g}"


def _model_label(model: str) -> str:
    return {"guo": "Guo's bond", "composite": "the LIGGGHTS (composite) bond", "fork": "the fork's bond"}.get(model, f"the {model} bond")


def _share(fraction: float) -> str:
    return f"{100 * fraction:.0f}\\,\\% of the points"


def rules_list(summary: pd.DataFrame, damping_mass: str) -> str:
    """Per bond model: the rules unsafe somewhere in the DOE, each with its
    worst ratio to the exact step, where the worst is, the beta range and
    share of its unsafe points; the rules that give no step somewhere (and
    are safe where they give one); the rules safe at every point."""
    from ..physics.rules import RULES

    rows = summary[summary.damping_mass == damping_mass]
    items = []
    for model, group in rows.groupby("model", sort=False):
        unsafe, partial, safe = [], [], []
        for row in group.itertuples():
            label = _tex_escape(RULES[row.rule].label)
            if row.unsafe_fraction > 0:
                at = f"N = ${particle_count_label(row.worst_n, math=True)}$, $\\beta = {row.worst_beta:.4g}$"
                where = _beta_range(row.unsafe_beta_min, row.unsafe_beta_max)
                unsafe.append(
                    f"{label}: up to {ratio_text(row.worst_ratio)} times the exact step ({at}); "
                    f"unsafe at {where}, {_share(row.unsafe_fraction)}"
                )
            elif row.no_step:
                where = _beta_range(row.no_step_beta_min, row.no_step_beta_max)
                partial.append(f"{label}: no step at {where} ({_share(row.no_step / row.points)}), safe where it gives one")
            else:
                safe.append(label)
        label = _model_label(model)
        text = f"\\item {label[0].upper() + label[1:]}. Unsafe: " + ("; ".join(unsafe) if unsafe else "none") + "."
        if partial:
            text += " " + "; ".join(partial) + "."
        text += " Safe at every point: " + (", ".join(safe) if safe else "none") + "."
        items.append(text)
    return "\\begin{itemize}\n" + "\n".join(items) + "\n\\end{itemize}" if items else NOT_COMPUTED


def rules_by_damping(summary: pd.DataFrame, damping_mass: str) -> tuple[str, str]:
    """Two sentences: whether the rules that ignore bond damping are
    unsafe, with the most cautious one's worst ratio; and which of the
    rules that know damping are never unsafe for any bond model (and which
    give no step somewhere), the others with their worst ratio."""
    from ..physics.rules import RULES

    rows = summary[summary.damping_mass == damping_mass]
    worst = rows.groupby("rule", sort=False).worst_ratio.max()
    unsafe = rows.groupby("rule", sort=False).unsafe_fraction.max() > 0
    gaps = rows.groupby("rule", sort=False).no_step.max() > 0
    # the share of the DOE where a rule gives a step at all (the least over the bond models)
    stepped = (1.0 - rows.no_step / rows.points).groupby(rows.rule, sort=False).min()
    blind = [r for r in worst.index if not RULES[r].knows_damping]
    aware = [r for r in worst.index if RULES[r].knows_damping]
    if blind:
        bad = [r for r in blind if unsafe[r]]
        sentence = f"{len(bad)} of the {len(blind)} rules that ignore bond damping are unsafe somewhere in the DOE"
        if bad:
            cautious = min(bad, key=lambda r: worst[r])
            label = _tex_escape(RULES[cautious].label)
            sentence += f"; the most cautious of them, {label}, allows up to {ratio_text(worst[cautious])} times the exact step"
        if len(bad) < len(blind):
            sentence += "; never unsafe: " + ", ".join(_tex_escape(RULES[r].label) for r in blind if not unsafe[r])
    else:
        sentence = "No rule that ignores damping is compared"
    if aware:
        good = [
            _tex_escape(RULES[r].label) + (f" (where it gives a step: {100 * stepped[r]:.0f}\\,\\% of the points)" if gaps[r] else "")
            for r in aware
            if not unsafe[r]
        ]
        bad = [f"{_tex_escape(RULES[r].label)} (up to {ratio_text(worst[r])})" for r in aware if unsafe[r]]
        damped = "Of the rules that know damping, " + (", ".join(good) if good else "none") + " "
        damped += ("is" if len(good) == 1 else "are") + " never unsafe"
        if bad:
            damped += "; unsafe somewhere: " + ", ".join(bad)
    else:
        damped = "No rule that knows damping is compared"
    return sentence + ".", damped + "."


#: The rules whose verdict depends on the damping convention they are read in
#: (the fork's formulas: the fork's own dashpots use the effective mass).
CONVENTION_RULES = tuple(f"fork_{formula}" for formula in FORK_FORMULA_MACRO)


def rules_other_convention(summary: pd.DataFrame, damping_mass: str) -> str:
    """The fork's formulas judged in each damping convention of the summary
    other than the section's (``damping_mass``): per rule and bond model the
    share of points where it is safe and its worst ratio. The section reads
    one convention; the fork's paragraph reads the fork's own; this says
    both, so that "safe" there and "unsafe" here do not meet unexplained."""
    from ..physics.rules import RULES

    sentences = []
    for other in sorted(set(summary.damping_mass) - {damping_mass}):
        rows = summary[(summary.damping_mass == other) & summary.rule.isin(CONVENTION_RULES)]
        clauses = []
        for rule, group in rows.groupby("rule", sort=False):
            verdicts = [
                f"safe at {100 * row.safe_fraction:.0f}\\,\\% of the points with {_model_label(row.model)} "
                f"(worst {ratio_text(row.worst_ratio)})"
                for row in group.itertuples()
            ]
            clauses.append(f"{_tex_escape(RULES[rule].label)} is {_list(verdicts, '{}')}")
        if clauses:
            sentences.append(f"With {other}-mass dashpots instead, " + "; ".join(clauses) + ".")
    return " ".join(sentences)


def rule_macros(summary: pd.DataFrame | None, damping_mass: str) -> str:
    r"""``rules_numbers.tex``: the flag ``\ifrules``, the list of unsafe
    rules (``\RulesList``) and, per rule and bond model, its worst and best
    ratio, safe share (%) and unsafe beta range (``\RuleWorst<Rule><Model>``,
    ``\RuleBest...``, ``\RuleSafe...``, ``\RuleUnsafeBeta...``)."""
    present = _present(summary)
    lines = ["% Generated by fiberdt.presentation.paper from the rules' summary. Do not edit."]
    lines += _flag("rules", present)
    if not present:
        missing = ("RulesList", "RulesCount", "RulesBlindSentence", "RulesDampedSentence", "RulesOtherConvention")
        return "\n".join([*lines, *(_macro(m, NOT_COMPUTED) for m in missing)]) + "\n"
    rows = summary[summary.damping_mass == damping_mass]
    lines.append(_macro("RulesCount", rows.rule.nunique()))
    lines.append(_macro("RulesList", rules_list(summary, damping_mass)))
    blind, aware = rules_by_damping(summary, damping_mass)
    lines += [_macro("RulesBlindSentence", blind), _macro("RulesDampedSentence", aware)]
    lines.append(_macro("RulesOtherConvention", rules_other_convention(summary, damping_mass)))
    for row in rows.itertuples():
        key = macro_letters(row.rule) + macro_letters(row.model)
        lines += [
            _macro(f"RuleWorst{key}", ratio_text(row.worst_ratio)),
            _macro(f"RuleBest{key}", ratio_text(row.best_ratio)),
            _macro(f"RuleSafe{key}", f"{100 * row.safe_fraction:.0f}"),
            _macro(f"RuleUnsafeBeta{key}", _beta_range(row.unsafe_beta_min, row.unsafe_beta_max)),
        ]
    return "\n".join(lines) + "\n"


def rules_table(summary: pd.DataFrame, damping_mass: str) -> str:
    """``rules.tex``: per rule, whether it knows damping and, per bond
    model (one row each: a column per model made the table 1.5 text widths
    wide), its worst and best ratio to the exact step and the share of the
    DOE where it is safe. The rule's name stands on its first row."""
    from ..physics.rules import RULES

    rows = summary[summary.damping_mass == damping_mass]
    models = list(dict.fromkeys(rows.model))
    records = []
    for rule in dict.fromkeys(rows.rule):
        for k, model in enumerate(models):
            row = rows[(rows.rule == rule) & (rows.model == model)].iloc[0]
            records.append(
                {
                    "rule": RULES[rule].label if k == 0 else "",
                    "damping": ("yes" if RULES[rule].knows_damping else "no") if k == 0 else "",
                    "bond model": LIGGGHTS_BOND_LABELS.get(model, model),
                    "worst": ratio_text(row.worst_ratio),
                    "best": ratio_text(row.best_ratio),
                    "safe %": 100 * row.safe_fraction,
                }
            )
    return to_latex(pd.DataFrame(records), {"safe %": "{:.0f}"})
