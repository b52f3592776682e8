"""The study's figures, drawn from result tables.

Every function takes data frames (as the rules read them) and returns a
matplotlib figure; :func:`save` writes PNG and PDF byte-stable for the same
data (no dates in the metadata, fixed size and resolution). Any method may
be missing (``None`` or empty): a study without LIGGGHTS still gets its
figures. Series that can coincide get distinct marker shapes and sizes
(the larger, open marker drawn first), so every legend entry stays
visible; :func:`hidden_legend_entries` checks that on the drawn artists.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.colors import to_rgb
from matplotlib.lines import Line2D
from matplotlib.markers import MarkerStyle
from matplotlib.patches import Circle
from matplotlib.path import Path as MplPath
from matplotlib.transforms import Affine2D, offset_copy

from ..physics.reference_steps import model_ratio
from ..physics.schemes import SCHEMES
from ..study.alphas import FIT_NAMES, alpha_row, alpha_value, identified
from ..study.atomic import atomic_path
from ..study.counts import count_name
from ..study.design import reference_level
from ..study.labels import LIGGGHTS_BOND_LABELS
from ..study.plan import LIGGGHTS_METHOD_BONDS
from ..study.scaling import exponent_phrase, youngs_modulus_exponents
from ..study.velocity_effect import DIFFERENCE_FORMATS, largest_differences
from .tables import tex_number

#: Marker shapes of series that may coincide, in drawing order.
SERIES_MARKERS = ("o", "s", "D", "^", "v", "P")
#: One colour, label and marker per method, kept across figures. Sizes
#: differ where series can coincide (damped Euler and exact VV do).
STYLE = {
    "euler": {"color": "#0072B2", "label": SCHEMES["euler"].label, "marker": "o", "size": 7.0, "fill": "none"},
    "vv_paper": {"color": "#E69F00", "label": SCHEMES["vv_paper"].label, "marker": "s", "size": 4.0, "fill": "full"},
    "vv": {"color": "#009E73", "label": SCHEMES["vv"].label, "marker": "^", "size": 3.5, "fill": "full"},
    "liggghts": {"color": "#CC79A7", "label": "LIGGGHTS", "marker": "D", "size": 4.0, "fill": "full"},
    "fiber3d_guo": {"color": "0.15", "label": "3D fiber, Guo's bond (VV exact)", "marker": "v", "size": 5.0, "fill": "none"},
    "fiber3d_composite": {"color": "0.45", "label": "3D fiber, composite bond (VV exact)", "marker": "P", "size": 3.0, "fill": "full"},
    "fiber3d_fork": {"color": "#D55E00", "label": "3D fiber, the fork's bond (VV exact)", "marker": "X", "size": 3.0, "fill": "full"},
}
#: Per LIGGGHTS geometry: colour and marker.
GEOMETRY_STYLE = {
    "head_on": {"color": "#CC79A7", "marker": "D", "label": "head-on"},
    "crosswise": {"color": "#D55E00", "marker": "v", "label": "crosswise"},
    # a circle: the filled plus ("P") looked the same open and filled at 3 pt
    "oblique": {"color": "#56B4E9", "marker": "o", "label": "oblique"},
}
#: Per 3D bond model: line style of its exact curve.
MODEL_STYLE = {
    "guo": {"color": "0.15", "linestyle": "-", "label": "3D fiber, Guo's bond"},
    "composite": {"color": "0.15", "linestyle": "--", "label": "3D fiber, composite bond"},
    "fork": {"color": "#D55E00", "linestyle": ":", "label": "3D fiber, the fork's bond"},
}
#: The families of the 3D fiber: marker per binding mode.
MODE_STYLE = {
    "axial": {"marker": "s", "color": "#0072B2"},
    "twist": {"marker": "X", "color": "#E69F00"},
    "bending": {"marker": "o", "color": "#009E73"},
}
#: The reference steps: hues of their own (the 3D fiber's curves are grey
#: and share the line styles).
REFERENCE_STYLE = {
    "dt_guo": {"color": "#AA3377", "linestyle": "-", "label": "Guo"},
    "dt_rayleigh": {"color": "#228833", "linestyle": "--", "label": "Rayleigh"},
    "dt_hertz": {"color": "#4477AA", "linestyle": ":", "label": "Hertz"},
}
#: Sideways shift (points) between neighbouring series that often coincide
#: (LIGGGHTS geometries and velocities, the detector's cases).
DODGE = 3.0
#: Marker size (points) of the Euler chain in the alpha figure: a ring
#: around the 6-point VV exact triangle it coincides with.
CHAIN_RING = 9.5
#: Marker size (points) of the LIGGGHTS series: at :data:`DODGE` apart,
#: neighbours of one DOE point stand side by side.
LIGGGHTS_MARKER = 3.0
#: Edge width (points) of the LIGGGHTS series' open markers: at 3 pt a
#: thicker ring leaves no hole, and open looks filled.
OPEN_EDGE = 0.8
#: Marker size (points) of the LIGGGHTS alphas against N, and their
#: sideways step: one marker apart.
ALPHA_MARKER = 4.5
#: The top of the time-step rules' linear panels: the rules near the exact step.
RULES_ZOOM = 2.0
#: The widest the dodged series of one axes may spread (points): with many
#: series (17 rules) a fixed step drew a beta = 0 marker near beta = 25.
DODGE_SPAN = 16.0
#: The share of the gap between levels that dodged series spread over on a
#: linear axis (:func:`_dodged`'s ``spacing``): neighbouring levels' groups
#: stay apart.
DODGE_SHARE = 0.9
COLUMN_WIDTH = 3.4  # inches, one column of a two-column paper
RC = {
    "font.size": 8,
    "axes.titlesize": 8,
    "axes.labelsize": 8,
    "legend.fontsize": 6.5,
    "xtick.labelsize": 7,
    "ytick.labelsize": 7,
    "lines.linewidth": 1.2,
    "lines.markersize": 3.5,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "savefig.dpi": 200,
    "pdf.fonttype": 42,
    "svg.hashsalt": "fiberdt",
    "path.simplify": False,
}


def save(fig: plt.Figure, png: str | Path, pdf: str | Path) -> None:
    """PNG and PDF, atomically, without creation dates (byte-stable)."""
    os.environ.setdefault("SOURCE_DATE_EPOCH", "0")
    with atomic_path(png) as tmp:
        fig.savefig(tmp, format="png", dpi=RC["savefig.dpi"], metadata={"Software": None})
    with atomic_path(pdf) as tmp:
        fig.savefig(tmp, format="pdf", metadata={"CreationDate": None, "ModDate": None, "Producer": None, "Creator": None})
    plt.close(fig)


def _figure(height: float = 2.6, ncols: int = 1, width: float = COLUMN_WIDTH, **kwargs):
    with plt.rc_context(RC):
        fig, axes = plt.subplots(1, ncols, figsize=(width, height), constrained_layout=True, squeeze=False, **kwargs)
    return fig, axes[0]


def _legend_below(fig: plt.Figure, axes, ncol: int = 2) -> None:
    """One legend under the axes, outside the data, with every labelled artist."""
    handles, labels = [], []
    for ax in np.atleast_1d(axes):
        for handle, label in zip(*ax.get_legend_handles_labels(), strict=True):
            if label not in labels:
                handles.append(handle)
                labels.append(label)
    # as many columns as fit the figure's width (a long entry pushed Fig. 1's
    # three columns past both edges, and the saved figure cut them)
    if not handles:
        return
    for columns in range(ncol, 0, -1):
        legend = fig.legend(handles, labels, loc="outside lower center", ncol=columns, frameon=False)
        if columns == 1 or legend.get_window_extent(fig.canvas.get_renderer()).width <= fig.bbox.width:
            return
        legend.remove()


def _rc(function):
    def wrapper(*args, **kwargs):
        with plt.rc_context(RC):
            return function(*args, **kwargs)

    wrapper.__doc__ = function.__doc__
    wrapper.__name__ = function.__name__
    return wrapper


def _points(line) -> np.ndarray:
    """A line's data as an (n, 2) float array (pandas columns may come as objects)."""
    return np.column_stack([np.asarray(line.get_xdata(), dtype=float), np.asarray(line.get_ydata(), dtype=float)])


#: A legend entry is hidden when more than this share of its markers'
#: footprint lies under artists drawn after it.
COVERED_SHARE = 0.5
#: Two entries in one panel whose colours (RGB, 0-1) are closer than this,
#: with the same marker, fill and line style and near-equal sizes, cannot be
#: told apart (the greys 0.15 and 0.2 are 0.09 apart; 0.15 and 0.45, 0.52).
COLOUR_DISTANCE = 0.25
#: Sizes (marker size or line width) within this ratio count as equal.
SIZE_RATIO = 1.4


def _has_marker(line: Line2D) -> bool:
    return line.get_marker() not in (None, "None", "none", "", " ")


def _has_line(line: Line2D) -> bool:
    return line.get_linestyle() not in ("None", "none", "", " ") and line.get_linewidth() > 0


def _is_open(line: Line2D) -> bool:
    """Whether a marker is drawn as an outline only."""
    style = MarkerStyle(line.get_marker(), line.get_fillstyle())
    face = line.get_markerfacecolor()
    return not style.is_filled() or line.get_fillstyle() == "none" or (isinstance(face, str) and face.lower() == "none")


def _marker_outline(line: Line2D) -> list[np.ndarray]:
    """The marker's outline polygons in points, centred on 0."""
    style = MarkerStyle(line.get_marker(), line.get_fillstyle())
    path = style.get_path().transformed(style.get_transform())
    return [poly * line.get_markersize() for poly in path.to_polygons(closed_only=False) if len(poly) > 1]


def _distance_to_segments(points: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distance of each point to the nearest of the segments ``a[k]``-``b[k]``."""
    ab = b - a
    length = np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-300)
    ap = points[:, None, :] - a[None]
    t = np.clip(np.einsum("pij,ij->pi", ap, ab) / length, 0.0, 1.0)
    nearest = a[None] + t[..., None] * ab[None]
    return np.min(np.linalg.norm(points[:, None, :] - nearest, axis=2), axis=1)


def _distance_to_polylines(points: np.ndarray, polylines: list[np.ndarray]) -> np.ndarray:
    """Distance of each point to the nearest segment of ``polylines``."""
    best = np.full(len(points), np.inf)
    for poly in polylines:
        best = np.minimum(best, _distance_to_segments(points, poly[:-1], poly[1:]))
    return best


#: Sample points per block of a vectorised coverage test (bounds the
#: memory of points x outline segments).
COVERAGE_BLOCK = 20000


def _inside(points: np.ndarray, polylines: list[np.ndarray]) -> np.ndarray:
    inside = np.zeros(len(points), dtype=bool)
    for poly in polylines:
        inside |= MplPath(poly).contains_points(points)
    return inside


class _Drawn:
    """One line of an axes as drawn: its marker footprint (sample points in
    points, relative to a marker's centre), its marker and line positions in
    points, and which points of the plane it covers."""

    def __init__(self, ax, line: Line2D, order: int):
        self.line, self.order = line, order
        scale = 72.0 / ax.figure.dpi
        xy = _points(line)
        xy = xy[np.all(np.isfinite(xy), axis=1)]
        # the line's own transform: data, plus any offset a dodged series has
        self.positions = line.get_transform().transform(xy) * scale if len(xy) else np.zeros((0, 2))
        self.positions = self.positions[np.all(np.isfinite(self.positions), axis=1)]
        self.marker = _has_marker(line) and len(self.positions) > 0
        self.stroke = line.get_markeredgewidth() / 2 if self.marker else 0.0
        self.outline = _marker_outline(line) if self.marker else []
        self.open = _is_open(line) if self.marker else True
        self.radius = (line.get_markersize() / 2 + self.stroke) if self.marker else 0.0
        # no point farther than this from a marker's centre is inked (the
        # nearest point of the outline is no farther than its farthest vertex)
        vertices = max((float(np.linalg.norm(poly, axis=1).max()) for poly in self.outline), default=0.0)
        self.extent = (vertices + max(self.stroke, 1e-9)) * (1 + 1e-9) + 1e-9
        self.path_width = line.get_linewidth() / 2 if _has_line(line) else 0.0

    def footprint(self) -> np.ndarray:
        """Sample points (relative to a marker's centre) of what one marker inks."""
        step = max(min(self.radius / 10, self.stroke / 1.5 if self.stroke else np.inf), 0.05)
        axis = np.arange(-self.radius, self.radius + step / 2, step)
        grid = np.stack(np.meshgrid(axis, axis), axis=-1).reshape(-1, 2)
        return grid[self.covers_relative(grid)]

    def covers_relative(self, points: np.ndarray) -> np.ndarray:
        """Whether a marker of this line centred on 0 inks each point: within
        half the stroke of its outline, or inside it if filled. Only points
        within :attr:`extent` can be, and of a filled marker's only those
        outside need the distances."""
        covered = np.zeros(len(points), dtype=bool)
        candidates = np.flatnonzero(np.einsum("ij,ij->i", points, points) <= self.extent**2)
        if not self.open:
            inside = _inside(points[candidates], self.outline)
            covered[candidates[inside]] = True
            candidates = candidates[~inside]
        near = _distance_to_polylines(points[candidates], self.outline) <= max(self.stroke, 1e-9)
        covered[candidates[near]] = True
        return covered

    def covers(self, footprint: np.ndarray, centres: np.ndarray, reach: float) -> np.ndarray:
        """Whether this line (its markers and its path) inks each sample
        ``footprint + centre`` (shape: centres x footprint); the footprint
        lies within ``reach`` of 0. Every marker near a centre is tested on
        the whole footprint at once (the checks of a figure took 25 s one
        marker at a time)."""
        covered = np.zeros((len(centres), len(footprint)), dtype=bool)
        if self.marker:
            distance = np.linalg.norm(centres[:, None, :] - self.positions[None, :, :], axis=2)
            pairs = np.argwhere(distance <= reach + self.radius)  # (centre, marker) pairs that can touch
            per_block = max(1, COVERAGE_BLOCK // max(len(footprint), 1))
            for start in range(0, len(pairs), per_block):
                block = pairs[start : start + per_block]
                samples = footprint[None, :, :] + centres[block[:, 0]][:, None, :]
                relative = samples - self.positions[block[:, 1]][:, None, :]
                inked = self.covers_relative(relative.reshape(-1, 2)).reshape(len(block), len(footprint))
                np.logical_or.at(covered, block[:, 0], inked)
        if self.path_width and len(self.positions) > 1:
            for k, centre in enumerate(centres):
                a, b = self._segments_near(centre, reach + self.path_width)
                if len(a):
                    covered[k] |= _distance_to_segments(footprint + centre, a, b) <= self.path_width
        return covered

    def _segments_near(self, centre: np.ndarray, reach: float) -> tuple[np.ndarray, np.ndarray]:
        """The ends ``a``, ``b`` of the segments of the line's path whose
        bounding box comes within ``reach`` of ``centre``."""
        a, b = self.positions[:-1], self.positions[1:]
        low, high = np.minimum(a, b) - reach, np.maximum(a, b) + reach
        near = np.all((low <= centre) & (centre <= high), axis=1)
        return a[near], b[near]


def _covered_share(mine: _Drawn, later: list[_Drawn]) -> float:
    """The share of ``mine``'s marker footprint that artists drawn after it ink."""
    footprint = mine.footprint()
    if not len(footprint):
        return 0.0
    hit = np.zeros((len(mine.positions), len(footprint)), dtype=bool)
    for other in later:
        hit |= other.covers(footprint, mine.positions, mine.radius)
    return int(hit.sum()) / hit.size


def _style(line: Line2D) -> tuple:
    """What tells a legend entry apart: marker, open or filled, line style,
    colour, size."""
    marker = line.get_marker() if _has_marker(line) else None
    linestyle = line.get_linestyle() if _has_line(line) else None
    if marker is not None:
        colour = line.get_markeredgecolor() if _is_open(line) else line.get_markerfacecolor()
        size = line.get_markersize()
    else:
        colour, size = line.get_color(), line.get_linewidth()
    return (marker, _is_open(line) if marker else None, linestyle), np.asarray(to_rgb(colour)), size


def _alike(a: Line2D, b: Line2D) -> bool:
    """Whether two legend entries look the same (:data:`COLOUR_DISTANCE`, :data:`SIZE_RATIO`)."""
    (shape_a, colour_a, size_a), (shape_b, colour_b, size_b) = _style(a), _style(b)
    if shape_a != shape_b or np.linalg.norm(colour_a - colour_b) >= COLOUR_DISTANCE:
        return False
    return max(size_a, size_b) <= SIZE_RATIO * max(min(size_a, size_b), 1e-9)


#: The key of :func:`legend_problems` for a legend box over the data.
LEGEND_BOX = "(legend box)"
#: The key of :func:`legend_problems` for titles and axis labels that run
#: past the figure's edge (Fig. 6's y label printed "... log beyo").
CUT_TEXT = "(cut text)"


def _cut_texts(fig: plt.Figure) -> list[str]:
    """The axis labels and titles of ``fig`` that do not lie inside it."""
    renderer = fig.canvas.get_renderer()
    inside = fig.bbox.padded(0.5)
    cut = []
    for ax in fig.axes:
        texts = [ax.xaxis.label, ax.yaxis.label, ax.title, ax._left_title, ax._right_title]
        for text in texts:
            if not text.get_visible() or not text.get_text():
                continue
            box = text.get_window_extent(renderer)
            if box.x0 < inside.x0 or box.x1 > inside.x1 or box.y0 < inside.y0 or box.y1 > inside.y1:
                cut.append(repr(text.get_text()))
    return cut


def _under_legends(fig: plt.Figure) -> int:
    """How many markers, line vertices and patches of the axes lie under a
    legend box (display coordinates, after layout)."""
    boxes = [legend.get_window_extent() for legend in fig.legends]
    boxes += [ax.get_legend().get_window_extent() for ax in fig.axes if ax.get_legend() is not None]
    count = 0
    for box in boxes:
        for ax in fig.axes:
            for patch in ax.patches:
                count += bool(box.overlaps(patch.get_window_extent()))
            for line in ax.get_lines():
                xy = _points(line)
                xy = xy[np.all(np.isfinite(xy), axis=1)]
                if len(xy):
                    shown = line.get_transform().transform(xy)
                    count += int(np.sum([box.contains(*point) for point in shown]))
    return count


def legend_problems(fig: plt.Figure) -> dict[str, str]:
    """Legend entries a reader cannot find in the figure, each with why, from
    the drawn artists (their data, marker shapes, sizes and draw order; not
    pixels):

    * marker series more than :data:`COVERED_SHARE` of whose markers' ink
      lies under markers and lines drawn after them (matplotlib draws by
      z-order, then in the order of plotting);
    * entries whose styles cannot be told apart from another entry's in the
      same legend (same marker, fill and line style, colours closer than
      :data:`COLOUR_DISTANCE`, sizes within :data:`SIZE_RATIO`): the
      entries of one panel, or of every panel where one figure legend
      gathers them (Fig. 1's composite fiber at N = 500, left, and N = 11,
      right, were two entries of one style in its shared legend);
    * a legend box over drawn data, or a figure legend wider than the
      figure (key :data:`LEGEND_BOX`).
    """
    fig.draw_without_rendering()  # the final layout and limits place the markers
    problems: dict[str, str] = {}
    covered = _under_legends(fig)
    if covered:
        problems[LEGEND_BOX] = f"covers {covered} drawn points or patches"
    for legend in fig.legends:
        box = legend.get_window_extent()
        if box.x0 < fig.bbox.x0 - 0.5 or box.x1 > fig.bbox.x1 + 0.5:
            problems[LEGEND_BOX] = f"wider than the figure ({box.width:.0f} of {fig.bbox.width:.0f} px): cut at the edges"
    cut = _cut_texts(fig)
    if cut:
        problems[CUT_TEXT] = "; ".join(cut)
    panels = []
    for ax in fig.axes:
        lines = sorted(enumerate(ax.get_lines()), key=lambda item: (item[1].get_zorder(), item[0]))
        drawn = [_Drawn(ax, line, k) for k, (_, line) in enumerate(lines)]
        panels.append((drawn, [d for d in drawn if not d.line.get_label().startswith("_") and len(d.positions)]))
    shared = [d for _, labelled in panels for d in labelled] if fig.legends else None
    for drawn, labelled in panels:
        for d in labelled:
            label = d.line.get_label()
            share = _covered_share(d, [o for o in drawn if o.order > d.order]) if d.marker else 0.0
            alike = [o.line.get_label() for o in (shared or labelled) if o.line.get_label() != label and _alike(d.line, o.line)]
            if share > COVERED_SHARE:
                problems.setdefault(label, f"{100 * share:.0f} % of its markers lie under later artists")
            elif alike:
                problems.setdefault(label, f"drawn like {', '.join(dict.fromkeys(alike))}")
    return problems


def hidden_legend_entries(fig: plt.Figure) -> list[str]:
    """Labels of :func:`legend_problems`: entries a reader cannot find."""
    return list(legend_problems(fig))


#: The reference step every fitted curve of the figures is drawn against.
FITTED_REFERENCE = "dt_guo"
#: The fit every fitted curve draws.
FITTED_FIT = "linearized"


def _alpha(alpha_table: pd.DataFrame | None, method: str, scheme: str, n: int, damping_mass: str, system: str | None = None):
    """The alpha row (linearised, against dt_Guo) of one case in one damping
    convention, the one a fitted curve draws, or None (no row, or a design
    that cannot identify alpha: :func:`fiberdt.study.alphas.alpha_value`)."""
    row = alpha_row(alpha_table, method, scheme, n, FITTED_FIT, damping_mass, system=system, reference_step=FITTED_REFERENCE)
    return None if alpha_value(row) is None else row


def _fit_gid(row) -> str:
    """The id a fitted curve carries: the key of its alpha row, so that a
    check can find the row each drawn curve claims to be."""
    return "fit|" + "|".join(str(row[c]) for c in FIT_KEY)


#: The columns of an alpha row that a fitted curve's id names.
FIT_KEY = ("method", "system", "scheme", "n_particles", "damping_mass", "reference_step", "fit")


def fitted_curves(fig: plt.Figure) -> list[tuple[dict, Line2D]]:
    """Every fitted curve of a figure with the key of the alpha row it draws
    (strings, as in the id)."""
    out = []
    for ax in fig.axes:
        for line in ax.get_lines():
            gid = line.get_gid() or ""
            if gid.startswith("fit|"):
                out.append((dict(zip(FIT_KEY, gid.split("|")[1:], strict=True)), line))
    return out


def _only(frame: pd.DataFrame, column: str):
    """The one value of ``column`` in ``frame`` (a frame mixing several is refused)."""
    values = frame[column].unique()
    if len(values) != 1:
        raise ValueError(f"expected one {column} in the drawn rows, found {', '.join(map(str, values))}")
    return values[0]


def _nearest(values, target: float) -> float:
    values = np.unique(np.asarray(values, dtype=float))
    return float(values[np.argmin(np.abs(values - target))])


def _marker_style(style: dict) -> dict:
    """``plot`` keywords of a marker style (``marker, color``, optional ``size, fill, edge``)."""
    keywords = {
        "marker": style["marker"],
        "color": style["color"],
        "markersize": style.get("size", 3.5),
        "fillstyle": style.get("fill", "full"),
    }
    if "edge" in style:
        keywords["markeredgewidth"] = style["edge"]
    return keywords


def _marker(ax, x, y, style: dict, label: str, **kwargs):
    ax.plot(x, y, linestyle="none", label=label, **_marker_style(style), **kwargs)


def _fitted_curve(ax, data: pd.DataFrame, row, color: str, linestyle: str = "-") -> None:
    """The fitted ``dt_Guo / (1 + alpha beta)`` of alpha row ``row`` over the
    beta range of ``data`` (rows at one E), tagged with the row's key."""
    if row is None:
        return
    beta = np.linspace(data.beta.min(), data.beta.max(), 200)
    ax.plot(
        beta,
        _only(data, "dt_guo") * model_ratio(float(row.alpha), beta),
        color=color,
        linewidth=0.8,
        linestyle=linestyle,
        gid=_fit_gid(row),
    )


def _references(ax, references: pd.DataFrame | pd.Series | None, x: str | None, hertz_velocity: float | None) -> None:
    if references is None:
        return
    for column, style in REFERENCE_STYLE.items():
        if column not in references or not np.all(pd.notna(references[column])):
            continue
        style = dict(style)
        if column == "dt_hertz" and hertz_velocity is not None:
            style["label"] = f"Hertz ($v_{{max}}$ = {hertz_velocity:g} m/s)"
        if x is None:
            ax.axhline(float(np.atleast_1d(references[column])[0]), linewidth=0.9, **style)
        else:
            ax.plot(references[x] / 1e9, references[column], linewidth=0.9, **style)


def _dodged(ax, k: int, count: int, step: float = DODGE, spacing: float | None = None):
    """The data transform of series ``k`` of ``count`` that may coincide,
    shifted sideways by its own multiple of ``step`` points (centred;
    a smaller step where ``count`` series would spread wider than
    :data:`DODGE_SPAN`): each point is drawn at its data value, beside the
    others' markers. The drawn data stay the table's (``get_xdata``); only
    the ink moves.

    ``spacing``: the gap between neighbouring levels on a linear x axis
    (data units). Then the series spread over :data:`DODGE_SHARE` of it, in
    data units, whatever the print size: in points, 12 series at 15 beta
    levels spread wider than the gap, and beta = 0 markers stood among
    beta = 14.3's."""
    if spacing is not None:
        shift = DODGE_SHARE * spacing * (k - (count - 1) / 2) / (count - 1) if count > 1 else 0.0
        return Affine2D().translate(shift, 0.0) + ax.transData
    step = min(step, DODGE_SPAN / (count - 1)) if count > 1 else 0.0
    return offset_copy(ax.transData, fig=ax.figure, x=step * (k - (count - 1) / 2), y=0.0, units="points")


def level_spacing(values) -> float | None:
    """The smallest gap between the distinct ``values`` (None for fewer than two)."""
    levels = np.unique(np.asarray(values, dtype=float))
    return float(np.min(np.diff(levels))) if len(levels) > 1 else None


def _within_limits(ax, x, y) -> None:
    """Count a :func:`_dodged` series in the axes' data limits: matplotlib
    leaves an artist whose transform is not the data transform out of
    autoscaling, and the axes then showed none of the series."""
    points = np.column_stack([np.asarray(x, dtype=float), np.asarray(y, dtype=float)])
    points = points[np.isfinite(points).all(axis=1)]
    if len(points):
        ax.update_datalim(points)
        ax.autoscale_view()


def _liggghts_points(ax, liggghts: pd.DataFrame, x: str, scale: float = 1.0) -> None:
    """LIGGGHTS critical steps against ``x``: one marker shape and colour per
    geometry, the lowest velocity open, higher ones filled. The bisections
    of the geometries and velocities often land on the same step: each
    series is drawn at its data, shifted sideways by its own
    :data:`DODGE` points (the same at every point), so coinciding
    markers stand side by side instead of on top of each other."""
    velocities = sorted(liggghts.velocity.unique())
    geometries = [g for g in GEOMETRY_STYLE if g in set(liggghts.geometry)]
    series = [(g, v) for g in geometries for v in velocities]
    # against beta (a linear axis) the series of a level spread over part of its gap
    spacing = level_spacing(liggghts[x] * scale) if x == "beta" else None
    for k, (geometry, velocity) in enumerate(series):
        style = GEOMETRY_STYLE[geometry]
        data = liggghts[(liggghts.geometry == geometry) & (liggghts.velocity == velocity)].sort_values(x)
        data = data[data.dt_crit > 0]
        open_marker = velocity == velocities[0]
        _marker(
            ax,
            data[x] * scale,
            data.dt_crit,
            {
                "marker": style["marker"],
                "color": style["color"],
                "size": LIGGGHTS_MARKER,
                "fill": "none" if open_marker else "full",
                **({"edge": OPEN_EDGE} if open_marker else {}),
            },
            f"LIGGGHTS {style['label']}, {velocity:g} m/s",
            transform=_dodged(ax, k, len(series), spacing=spacing),
            # outlines over the filled markers beside them: a filled marker
            # drawn later covered most of its open neighbour's ring
            zorder=2.6 if open_marker else 2.5,
        )
        _within_limits(ax, data[x] * scale, data.dt_crit)


def _euler_zero_note(ax, frame: pd.DataFrame) -> None:
    """Undamped Euler has no stable step: say so where its point would be."""
    if (frame.beta == 0).any() and (frame[frame.beta == 0].dt_crit == 0).all():
        ax.annotate(
            "Euler, $\\beta$ = 0: $\\Delta t_c$ = 0\n(unstable at every step; off the log axis)",
            xy=(0.0, 0.0),
            xycoords=("data", "axes fraction"),
            xytext=(0.12, 0.05),
            textcoords="axes fraction",
            fontsize=6,
            color=STYLE["euler"]["color"],
            arrowprops={"arrowstyle": "->", "color": STYLE["euler"]["color"], "linewidth": 0.6},
        )


def _damped(frame: pd.DataFrame) -> pd.DataFrame:
    """The rows at beta > 0: a line through the DOE's levels drawn from beta = 0
    would join the undamped step to the first damped one by a straight segment
    (on the log axis a drop by more than ten times at the default levels), which no
    data support; the fitted curves show that stretch."""
    return frame[frame.beta > 0]


def _bond_phrase(liggghts: pd.DataFrame) -> str:
    """The bond a LIGGGHTS DOE ran (its ``bond`` column) as a title's
    phrase, such as ", composite bond"; empty without one (the legend
    entries did not say which bond the points are)."""
    bonds = set(liggghts.bond) if "bond" in liggghts else set()
    return f", {LIGGGHTS_BOND_LABELS[bonds.pop()]}" if len(bonds) == 1 else ""


#: A drawn step series within this of another at every shared level lies on it.
ON_CURVE_TOLERANCE = 1e-3


def _on_curve(series: pd.DataFrame, other: pd.DataFrame) -> bool:
    """Whether the steps of ``series`` equal those of ``other`` to
    :data:`ON_CURVE_TOLERANCE` at every beta both have (at least two)."""
    merged = series[["beta", "dt_crit"]].merge(other[["beta", "dt_crit"]], on="beta", suffixes=("", "_other"))
    merged = merged[merged.dt_crit_other > 0]
    return len(merged) >= 2 and bool((np.abs(merged.dt_crit / merged.dt_crit_other - 1.0) <= ON_CURVE_TOLERANCE).all())


@_rc
def dt_vs_beta(
    eigen: Mapping[tuple[str, int], pd.DataFrame],
    fiber3d: Mapping[tuple[str, str, int], pd.DataFrame] | None,
    liggghts: pd.DataFrame | None,
    alpha_table: pd.DataFrame | None,
    youngs_modulus: float,
    hertz_velocity: float,
    liggghts_particles: int | None = None,
) -> plt.Figure:
    """Critical step against beta at one E.

    Left: each eigen scheme on the axial chain (``eigen`` maps (scheme, N)
    to its DOE) with its fitted curve, and the exact step of the 3D fiber
    (``fiber3d`` maps (model, scheme, N) to its DOE; vv drawn). Right:
    LIGGGHTS per geometry and velocity, with the 3D composite fiber's step
    at its N. Both: Guo, Rayleigh and Hertz steps.
    """
    panels = 2 if liggghts is not None and len(liggghts) else 1
    fig, axes = _figure(3.9, ncols=panels, width=panels * COLUMN_WIDTH, sharey=True)
    ax = axes[0]
    references = None
    n_chain = None
    for (scheme, n), frame in sorted(eigen.items(), key=lambda item: list(STYLE).index(item[0][0])):
        data = frame[frame.youngs_modulus == _nearest(frame.youngs_modulus, youngs_modulus)].sort_values("beta")
        style = STYLE[scheme]
        positive = data[data.dt_crit > 0]
        _marker(ax, positive.beta, positive.dt_crit, style, f"{style['label']}, chain N={n}")
        _fitted_curve(ax, data, _alpha(alpha_table, "eigen", scheme, n, _only(data, "damping_mass")), style["color"])
        if scheme == "euler":
            _euler_zero_note(ax, data)
        references, n_chain = data, n
    for (model, scheme, n), frame in sorted((fiber3d or {}).items()):
        if scheme != "vv" or n != n_chain:
            continue
        data = _damped(frame[frame.youngs_modulus == _nearest(frame.youngs_modulus, youngs_modulus)].sort_values("beta"))
        # drawn over the chain's markers (the fork's bond, axial-bound, lies on
        # the chain's curve, and its entry says so); no dots at the DOE levels:
        # they lay under the LIGGGHTS markers and the hidden-legend check flagged them
        label = f"{MODEL_STYLE[model]['label']} (VV exact), N={n}"
        chain = eigen.get(("vv", n))
        if chain is not None and _on_curve(data, chain[chain.youngs_modulus == _nearest(chain.youngs_modulus, youngs_modulus)]):
            label += ", on the chain's VV exact"
        ax.plot(data.beta, data.dt_crit, linewidth=0.9, zorder=3.0, **{**MODEL_STYLE[model], "label": label})
        references = data if references is None else references
    _references(ax, references.iloc[0] if references is not None else None, None, hertz_velocity)
    ax.set_title(f"eigen methods, E = {youngs_modulus / 1e9:.3g} GPa; thin lines: fitted", fontsize=7)
    if panels == 2:
        right = axes[1]
        data = liggghts[liggghts.youngs_modulus == _nearest(liggghts.youngs_modulus, youngs_modulus)]
        _liggghts_points(right, data, "beta")
        prediction = _damped(data.sort_values("beta").drop_duplicates("beta"))
        right.plot(
            prediction.beta,
            prediction.dt_axial,
            color="0.5",
            linewidth=0.8,
            linestyle="-.",
            label=f"axial chain (VV exact), N={liggghts_particles}",
        )
        for (model, scheme, n), frame in sorted((fiber3d or {}).items()):
            if model == "composite" and scheme == "vv" and n == liggghts_particles:
                ref = _damped(frame[frame.youngs_modulus == _nearest(frame.youngs_modulus, youngs_modulus)].sort_values("beta"))
                # thicker than the left panel's N = 500 line: one legend holds both
                right.plot(
                    ref.beta,
                    ref.dt_crit,
                    linewidth=1.6,
                    **{**MODEL_STYLE["composite"], "label": f"{MODEL_STYLE['composite']['label']} (VV exact), N={n}"},
                )
        _references(right, references.iloc[0] if references is not None else data.iloc[0], None, hertz_velocity)
        right.set_title(f"LIGGGHTS bisection{_bond_phrase(liggghts)}, N = {liggghts_particles} per fiber", fontsize=7)
    for a in axes:
        a.set_yscale("log")
        a.set_xlabel(r"bond damping coefficient $\beta$ (-)")
    axes[0].set_ylabel(r"critical time step $\Delta t_c$ (s)")
    _legend_below(fig, axes, ncol=2 if panels == 1 else 3)
    return fig


@_rc
def dt_vs_youngs_modulus(
    eigen: Mapping[tuple[str, int], pd.DataFrame],
    liggghts: pd.DataFrame | None,
    beta: float,
    hertz_velocity: float,
) -> plt.Figure:
    """Critical step against E at one beta. Left: the eigen schemes on the
    axial chain; right (when there is a LIGGGHTS DOE): LIGGGHTS by geometry
    and velocity, on its own panel because its fiber has its own N. Both:
    the reference steps."""
    panels = 2 if liggghts is not None and len(liggghts) else 1
    fig, axes = _figure(3.9, ncols=panels, width=panels * COLUMN_WIDTH, sharey=True)
    references = None
    for (scheme, n), frame in sorted(eigen.items(), key=lambda item: list(STYLE).index(item[0][0])):
        data = frame[frame.beta == _nearest(frame.beta, beta)].sort_values("youngs_modulus")
        style = STYLE[scheme]
        positive = data[data.dt_crit > 0]
        _marker(axes[0], positive.youngs_modulus / 1e9, positive.dt_crit, style, f"{style['label']}, chain N={n}")
        references = data
    axes[0].set_title("eigen methods, axial chain", fontsize=7)
    if panels == 2:
        data = liggghts[liggghts.beta == _nearest(liggghts.beta, beta)]
        _liggghts_points(axes[1], data, "youngs_modulus", scale=1e-9)
        axes[1].set_title(f"LIGGGHTS bisection{_bond_phrase(liggghts)}", fontsize=7)
        if references is None:
            references = data.sort_values("youngs_modulus").drop_duplicates("youngs_modulus")
    for ax in axes:
        _references(ax, references, "youngs_modulus", hertz_velocity)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("bond Young's modulus E (GPa)")
    axes[0].set_ylabel(r"critical time step $\Delta t_c$ (s)")
    # what the drawn series show, computed from the same rows
    exponents = youngs_modulus_exponents(
        {STYLE[scheme]["label"]: frame for (scheme, _), frame in sorted(eigen.items(), key=lambda item: list(STYLE).index(item[0][0]))},
        liggghts if panels == 2 else None,
        beta,
    )
    fig.suptitle(rf"$\beta$ = {beta:.4g}; $\Delta t_c \propto$ " + exponent_phrase(exponents), fontsize=7)
    _legend_below(fig, axes, ncol=2 if panels == 1 else 3)
    return fig


@_rc
def alpha_vs_particles(
    alpha_table: pd.DataFrame, published: pd.DataFrame | None, damping_mass: str, reference_step: str = "dt_guo"
) -> plt.Figure:
    """Linearised alpha against particle count: each eigen scheme on the axial
    chain, the 3D fiber (vv; N from 2 to the sweep's largest, the infinite
    fiber as a horizontal line), LIGGGHTS per geometry at its fiber length,
    and the published values of this convention (marked stated or inferred)."""
    fig, (ax,) = _figure(3.9, width=1.3 * COLUMN_WIDTH)
    table = identified(alpha_table)
    table = table[(table.damping_mass == damping_mass) & (table.fit == "linearized") & (table.reference_step == reference_step)]
    for scheme in [s for s in STYLE if s in set(table[table.method == "eigen"].scheme)]:
        rows = table[(table.method == "eigen") & (table.scheme == scheme)].sort_values("n_particles")
        # the chain's markers open and larger than the 3D fiber's points:
        # where the chain and a 3D fiber of the same N agree, both show.
        # Damped Euler's chain alpha is VV exact's to 1e-5: its ring is drawn
        # wide enough to hold VV exact's triangle (corners at 0.71 x its size)
        size = CHAIN_RING if scheme == "euler" else max(STYLE[scheme].get("size", 3.5), 6.0)
        style = {**STYLE[scheme], "size": size, "fill": "none"}
        ax.plot(rows.n_particles, rows.alpha, linewidth=0.8, label=f"{style['label']}, axial chain", **_marker_style(style))
    for model, style in MODEL_STYLE.items():
        rows = table[(table.method == "fiber3d") & (table.system == model) & (table.scheme == "vv")]
        rows = rows.drop_duplicates("n_particles").sort_values("n_particles")
        infinite_rows = np.isinf(rows.n_particles.astype(float))
        finite, infinite = rows[~infinite_rows], rows[infinite_rows]
        if len(finite):
            ax.plot(
                finite.n_particles,
                finite.alpha,
                marker=".",
                color=style["color"],
                linestyle=style["linestyle"],
                linewidth=0.9,
                label=f"{style['label']} (VV exact)",
            )
        if len(infinite):
            ax.axhline(
                float(infinite.alpha.iloc[0]),
                color="0.55",
                linestyle=style["linestyle"],
                linewidth=0.7,
                label=f"{style['label']}, infinite fiber",
            )
    geometries = [g for g in GEOMETRY_STYLE if g in set(table[table.method == "liggghts"].system)]
    for k, geometry in enumerate(geometries):
        rows = table[(table.method == "liggghts") & (table.system == geometry)]
        style = GEOMETRY_STYLE[geometry]
        # side by side at the same N, a few points apart (a 6 % offset in N
        # was less than a marker: crosswise lay under oblique), over the
        # chain's rings at N = 10 and 11 (zorder)
        ax.errorbar(
            rows.n_particles,
            rows.alpha,
            yerr=[rows.alpha - rows.ci_low, rows.ci_high - rows.alpha],
            marker=style["marker"],
            color=style["color"],
            linestyle="none",
            markersize=ALPHA_MARKER,
            capsize=2,
            zorder=4.0,
            transform=_dodged(ax, k, len(geometries), step=ALPHA_MARKER),
            # the bond of the "liggghts" method (the other bonds' methods are not drawn)
            label=f"LIGGGHTS {style['label']}, {LIGGGHTS_BOND_LABELS[LIGGGHTS_METHOD_BONDS['liggghts']]}",
        )
        _within_limits(ax, rows.n_particles, rows.alpha)
    if published is not None and len(published):
        pub = published[(published.damping_mass == damping_mass) & (published.reference_step == reference_step)]
        for source, marker in (("stated", "x"), ("inferred", "+")):
            rows = pub[pub.convention_source == source]
            if len(rows):
                ax.plot(
                    rows.n_particles,
                    rows.alpha,
                    marker=marker,
                    color="k",
                    linestyle="none",
                    markersize=7,
                    label=f"published ({source} convention)",
                )
    ax.set_xscale("log")
    ax.set_xlabel("particles in the chain (fiber) N")
    ax.set_ylabel(r"fitted $\alpha$ (linearised, -)")
    reference = r"$\Delta t_{Guo}$" if reference_step == "dt_guo" else r"$\sqrt{M_e/K}$"
    ax.set_title(f"damping mass: {damping_mass}; against {reference}; bars: 95% interval")
    _legend_below(fig, ax)
    return fig


def _residual_order(item) -> tuple:
    """Eigen schemes first, in STYLE's order (large open markers first: their
    residuals nearly coincide), then LIGGGHTS."""
    method, _, scheme, _ = item[0]
    return (method != "eigen", list(STYLE).index(scheme) if method == "eigen" else 0, item[0])


def residual_rows(table: pd.DataFrame, scheme: str, n) -> pd.DataFrame:
    """The rows of one (scheme, N) of a residual table: a group's file holds
    every scheme and N of its method and system, a series draws one."""
    keep = np.ones(len(table), dtype=bool)
    if "scheme" in table:
        keep &= (table.scheme == scheme).to_numpy()
    if "n_particles" in table:
        keep &= (table.n_particles.astype(float) == float(n)).to_numpy()
    return table[keep]


@_rc
def residuals(fits: Mapping[tuple[str, str, str, int], pd.DataFrame]) -> plt.Figure:
    """Relative residuals of dt/dt_Guo against beta, per fit: ``fits`` maps
    (method, system, scheme, n) to a residual table; each series draws the
    rows of its own scheme and N (:func:`residual_rows`)."""
    fig, axes = _figure(2.9, ncols=2, width=2 * COLUMN_WIDTH, sharey=True)
    for ax, fit in zip(axes, FIT_NAMES, strict=True):
        ordered = sorted(fits.items(), key=_residual_order)
        spacing = level_spacing(np.concatenate([t.beta.to_numpy(dtype=float) for _, t in ordered])) if ordered else None
        for k, ((method, system, scheme, n), table) in enumerate(ordered):
            if method.startswith("liggghts"):  # a LIGGGHTS method of any bond: the system is the geometry
                style = {**GEOMETRY_STYLE[system], "size": 3.5, "fill": "full"}
                label = f"LIGGGHTS {GEOMETRY_STYLE[system]['label']}, N={n}"
            else:
                style, label = STYLE[scheme], f"{STYLE[scheme]['label']}, chain N={n}"
            rows = residual_rows(table, scheme, n)
            rows = rows[(rows.fit == fit) & rows.used]
            if "reference_step" in rows:
                rows = rows[rows.reference_step == "dt_guo"]
            relative = 100 * rows.residual / rows.observed
            # residuals of the schemes and N nearly coincide: each series a few points aside (_dodged)
            transform = _dodged(ax, k, len(ordered), spacing=spacing)
            _marker(ax, rows.beta, relative, style, label, alpha=0.8, transform=transform)
            _within_limits(ax, rows.beta, relative)
        ax.axhline(0.0, color="0.3", linewidth=0.8)
        ax.set_yscale("symlog", linthresh=1.0)
        ax.set_xlabel(r"bond damping coefficient $\beta$ (-)")
        ax.set_title(f"{fit} fit (axis linear within $\\pm$1 %, log beyond)")
    axes[0].set_ylabel("(observed $-$ fitted) / observed (%)\nbelow 0: fitted step unsafe")
    _legend_below(fig, axes, ncol=4)
    return fig


@_rc
def velocity_effect(effect: pd.DataFrame) -> plt.Figure:
    """Percent difference of the LIGGGHTS step between velocity levels, per
    DOE point against beta (a strip per beta level), per geometry."""
    fig, (ax,) = _figure(2.8)
    data = effect.dropna(subset=["percent_difference"])
    geometries = [g for g in GEOMETRY_STYLE if g in set(data.geometry)]
    betas = np.unique(data.beta)
    spacing = np.min(np.diff(betas)) if len(betas) > 1 else 1.0
    for k, geometry in enumerate(geometries):
        rows = data[data.geometry == geometry]
        offset = spacing * 0.25 * (k - (len(geometries) - 1) / 2)
        style = GEOMETRY_STYLE[geometry]
        _marker(ax, rows.beta + offset, rows.percent_difference, {**style, "size": 3.0}, style["label"], alpha=0.8)
    if len(data):
        pairs = ", ".join(f"{b:g} vs {a:g} m/s" for a, b in sorted(set(zip(data.velocity_ref, data.velocity, strict=True))))
        # the numbers and digits of the text's VelocityMaxDamped and VelocityMaxUndamped (10.5, not 11)
        (damped, undamped), (damped_fmt, undamped_fmt) = largest_differences(data), DIFFERENCE_FORMATS
        text = f"$\\beta$ > 0: max |diff| {damped_fmt.format(damped)}%" if damped is not None else ""
        if undamped is not None:
            text += f"\n$\\beta$ = 0: max |diff| {undamped_fmt.format(undamped)}%"
        ax.text(
            0.97,
            0.95,
            text.strip(),
            transform=ax.transAxes,
            va="top",
            ha="right",
            fontsize=6.5,
            bbox={"facecolor": "white", "edgecolor": "0.7"},
        )
        ax.set_title(f"LIGGGHTS, {pairs}")
    ax.axhline(0.0, color="0.3", linewidth=0.8)
    ax.set_yscale("symlog", linthresh=1.0)
    ax.set_xlabel(r"bond damping coefficient $\beta$ (-)")
    ax.set_ylabel("difference of $\\Delta t_c$ (%)\nlinear within $\\pm$1, log beyond")
    _legend_below(fig, ax, ncol=3)
    return fig


def history_point(doe: pd.DataFrame, damping_mass: str, geometry: str | None = None) -> pd.Series:
    """The DOE point whose bisection is drawn: middle E, middle beta, lowest
    velocity, the given geometry (default: the first in the table)."""
    doe = doe[doe.damping_mass == damping_mass]
    geometry = geometry or doe.geometry.iloc[0]
    doe = doe[doe.geometry == geometry]
    e = reference_level(doe.youngs_modulus)
    b = reference_level(doe.beta)
    rows = doe[(doe.youngs_modulus == e) & (doe.beta == b)].sort_values("velocity")
    return rows.iloc[0]


@_rc
def history_title(row) -> str:
    """The title of one DOE point's bisection history, in the paper's symbols."""
    return (
        f"{row.geometry.replace('_', '-')}: $E$ = {row.youngs_modulus / 1e9:.3g} GPa, $\\beta$ = {row.beta:.4g}, "
        f"$v$ = {row.velocity:g} m/s\n({row.damping_mass} damping mass)"
    )


@_rc
def bisection_history(history: list[dict], title: str, prediction: float | None = None) -> plt.Figure:
    """Step tried against run number, stable or not, for one DOE point."""
    fig, (ax,) = _figure(2.4)
    runs = np.arange(1, len(history) + 1)
    dts = np.array([h["dt"] for h in history])
    stable = np.array([h["stable"] for h in history])
    ax.plot(runs, dts, color="0.6", linewidth=0.8, zorder=1)
    ax.plot(runs[stable], dts[stable], "o", color="#009E73", label="stable", zorder=2)
    ax.plot(runs[~stable], dts[~stable], "x", color="#D55E00", label="unstable", zorder=2, markersize=5)
    if prediction is not None:
        ax.axhline(prediction, color="0.3", linestyle="--", linewidth=0.8, label="3D composite prediction")
    ax.ticklabel_format(axis="y", style="sci", scilimits=(0, 0), useMathText=True)
    ax.set_xlabel("LIGGGHTS run")
    ax.set_ylabel(r"time step tried $\Delta t$ (s)")
    ax.set_title(title, fontsize=7)
    # below the axes: inside, the box covered the last runs' points once the title took more width
    _legend_below(fig, ax, ncol=2)
    return fig


@_rc
def binding_modes(table: pd.DataFrame, models: Sequence[str] | None = None) -> plt.Figure:
    """Which family limits the 3D fiber's step (vv), against beta and N, and
    how far below the axial chain's step it is: one panel per bond model, in
    the order of ``models`` (default: the table's). ``table``: the rows of
    one damping convention of :func:`fiberdt.study.binding.binding_families`."""
    models = list(models) if models is not None else list(dict.fromkeys(table.model))
    # at most the text's width: three column-wide panels printed at 0.64 of
    # their size, ticks and legend at about 4.5 pt
    fig, axes = _figure(3.2, ncols=len(models), width=min(max(len(models), 1), 2) * COLUMN_WIDTH, sharey=True)
    colors = plt.get_cmap("viridis")
    image = None
    # the colour scale spans the data (0.5 clipped Guo's bond at N = 2, 0.461), and at least 0.5 to 1
    low = min(0.5, float(np.floor(20 * table.crit_over_axial.min()) / 20)) if len(table) else 0.5
    # finite fibers by size, the infinite fiber (N = inf) last; one row per N in every panel
    position = {n: k for k, n in enumerate(sorted(set(table.n_particles)))}
    for ax, model in zip(axes, models, strict=True):
        data = table[table.model == model]
        for mode, style in MODE_STYLE.items():
            rows = data[data.binding_mode == mode]
            if not len(rows):
                continue
            image = ax.scatter(
                rows.beta,
                [position[n] for n in rows.n_particles],
                c=rows.crit_over_axial,
                cmap=colors,
                vmin=low,
                vmax=max(1.0, float(table.crit_over_axial.max())),
                marker=style["marker"],
                s=22,
                edgecolors="k",
                linewidths=0.3,
            )
            ax.plot([], [], style["marker"], color="0.5", label=f"binding: {mode}")
        # the infinite fiber as the symbol, not its file name "inf"
        ticks = [r"$\infty$" if count_name(n) == count_name(np.inf) else count_name(n) for n in sorted(position, key=position.get)]
        ax.set_yticks(range(len(position)), ticks)
        ax.set_xlabel(r"bond damping coefficient $\beta$ (-)")
        ax.set_title(f"{MODEL_STYLE[model]['label']}", fontsize=7)
    axes[0].set_ylabel("spheres in the fiber N")
    if image is not None:
        fig.colorbar(image, ax=list(axes), label=r"$\Delta t_c$(3D) / $\Delta t_c$(axial chain)", shrink=0.9)
    _legend_below(fig, axes, ncol=3)
    return fig


@_rc
def detector(table: pd.DataFrame, tolerance: float, default_steps: int, default_ke_tolerance: float) -> plt.Figure:
    """The detector's bias (``bias``: the measured LIGGGHTS step over the
    one the longest runs measure, minus 1) against run length (at the
    default KE tolerance) and against the KE tolerance (at the default run
    length), per case and beta; the band is the DOE's bisection tolerance."""
    fig, axes = _figure(2.8, ncols=2, width=2 * COLUMN_WIDTH, sharey=True)
    # Bisections on the same relative bracket often land on the same
    # fraction: series coincide. Each gets its own shape and colour and is
    # shifted sideways by its own few points (_dodged), so coinciding
    # markers stand side by side; the lines joining them lie under every marker.
    series = list(table.groupby(["case", "beta"]))
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for k, ((case, beta), rows) in enumerate(series):
        color = colors[k % len(colors)]
        style = {
            "marker": SERIES_MARKERS[k % len(SERIES_MARKERS)],
            "markersize": 4.0,
            "fillstyle": "none",
            "linestyle": "none",
            "color": color,
            "zorder": 2.5,
        }
        by_steps = rows[rows.ke_tolerance == default_ke_tolerance].sort_values("steps")
        by_tolerance = rows[rows.steps == default_steps].sort_values("ke_tolerance")
        for ax, x, data, label in (
            (axes[0], by_steps.steps, by_steps, f"{case}, $\\beta$ = {beta:g}"),
            (axes[1], by_tolerance.ke_tolerance, by_tolerance, "_nolegend_"),
        ):
            transform = _dodged(ax, k, len(series))
            ax.plot(x, 100 * data.bias, color=color, linewidth=0.8, zorder=2.0, transform=transform)
            ax.plot(x, 100 * data.bias, label=label, transform=transform, **style)
            _within_limits(ax, x, 100 * data.bias)
    for ax in axes:
        ax.axhspan(-100 * tolerance, 100 * tolerance, color="0.88", zorder=0)
        ax.axhline(0.0, color="0.3", linewidth=0.8)
        ax.set_xscale("log")
    axes[0].axvline(default_steps, color="0.5", linestyle=":", linewidth=0.8)
    axes[1].axvline(default_ke_tolerance, color="0.5", linestyle=":", linewidth=0.8)
    axes[0].set_xlabel("steps simulated after contact")
    axes[1].set_xlabel("kinetic energy tolerance")
    axes[0].set_ylabel("measured / longest runs' $-$ 1 (%)")
    axes[0].set_title(f"kinetic-energy tolerance {tex_number(default_ke_tolerance)}; band: bisection tolerance", fontsize=7)
    # the run length and KE tolerance are this pipeline's settings (config), not the slides'
    axes[1].set_title(f"{default_steps} steps; dotted: this pipeline's settings", fontsize=7)
    _legend_below(fig, axes, ncol=3)
    return fig


def impact_frame(frames: list[tuple[int, pd.DataFrame]]) -> int:
    """Index of the frame of deepest fiber-fiber overlap (the impact)."""
    best, best_gap = 0, np.inf
    for k, (_, atoms) in enumerate(frames):
        a = atoms[atoms.mol == 1][["x", "y", "z"]].to_numpy()
        b = atoms[atoms.mol == 2][["x", "y", "z"]].to_numpy()
        radius = atoms.radius.to_numpy()
        gap = np.min(np.linalg.norm(a[:, None] - b[None], axis=2)) - 2 * radius.max()
        if gap < best_gap:
            best, best_gap = k, gap
    return best


def _nice_factor(value: float) -> float:
    """The largest of 1, 2, 5 times a power of ten not above ``value`` (at least 1)."""
    if value <= 1:
        return 1.0
    power = 10 ** np.floor(np.log10(value))
    return float(max(f * power for f in (1, 2, 5) if f * power <= value))


def _deformation(start: pd.DataFrame, now: pd.DataFrame, axes: tuple[str, str]) -> np.ndarray:
    """Displacement of each sphere from its start, each fiber's rigid
    translation removed, in the plane ``axes``."""
    out = np.zeros((len(now), 2))
    for mol in now.mol.unique():
        mine = (now.mol == mol).to_numpy()
        moved = now.loc[mine, list(axes)].to_numpy() - start.loc[mine, list(axes)].to_numpy()
        out[mine] = moved - moved.mean(axis=0)
    return out


@_rc
def fibers(frames: list[tuple[int, pd.DataFrame]], meta: Mapping) -> plt.Figure:
    """The two fibers at the start, to scale, and their deformation at the
    impact: each sphere's displacement (rigid motion of each fiber removed),
    magnified so that it shows, with the magnification stated."""
    impact = impact_frame(frames)
    geometry = meta["geometry"]
    plane = ("x", "z") if geometry == "crosswise" else ("x", "y")
    start, now = frames[0][1], frames[impact][1]
    radius = start.radius.max()
    displacement = _deformation(start, now, plane)
    largest = float(np.abs(displacement).max())
    magnify = _nice_factor(radius / largest) if largest > 0 else 1.0
    with plt.rc_context(RC):
        fig, axes = plt.subplots(2, 1, figsize=(2 * COLUMN_WIDTH, 3.6), constrained_layout=True)
    colors = {1: STYLE["vv"]["color"], 2: STYLE["euler"]["color"]}
    rest = start[list(plane)].to_numpy()
    at_impact = f"at impact (step {frames[impact][0]}): displacement $\\times$ {magnify:g}; outlines: start"
    for ax, positions, title in ((axes[0], rest, "start, to scale"), (axes[1], rest + magnify * displacement, at_impact)):
        if ax is axes[1]:
            for u, v in rest:
                ax.add_patch(Circle((u * 1e3, v * 1e3), radius * 1e3, fill=False, edgecolor="0.6", linewidth=0.5, linestyle=":"))
        for (u, v), mol in zip(positions, start.mol, strict=True):
            ax.add_patch(Circle((u * 1e3, v * 1e3), radius * 1e3, facecolor=colors[int(mol)], edgecolor="k", linewidth=0.4, alpha=0.75))
        ax.set_xlim((positions[:, 0].min() - 2 * radius) * 1e3, (positions[:, 0].max() + 2 * radius) * 1e3)
        ax.set_ylim((positions[:, 1].min() - 2 * radius) * 1e3, (positions[:, 1].max() + 2 * radius) * 1e3)
        ax.set_aspect("equal")
        ax.set_xlabel(f"{plane[0]} (mm)")
        ax.set_ylabel(f"{plane[1]} (mm)")
        ax.set_title(title, fontsize=7)
    fig.suptitle(
        f"{geometry.replace('_', '-')} collision, $E$ = {meta['youngs_modulus'] / 1e9:.3g} GPa, $\\beta$ = {meta['beta']:g}, "
        f"$v$ = {meta['velocity']:g} m/s, $\\Delta t$ = {tex_number(meta['dt'])} s{_step_fraction(meta)}; largest displacement "
        f"{largest * 1e6:.3g} $\\mu$m",
        fontsize=7,
    )
    for mol, color in colors.items():
        axes[0].plot([], [], "o", color=color, label=f"fiber {'A' if mol == 1 else 'B'}")
    _legend_below(fig, axes)  # outside the axes: a box inside covered fiber B's last spheres
    return fig


def _step_fraction(meta: dict) -> str:
    """`` (0.1 x the predicted step)`` where the snapshot says what fraction
    of the 3D prediction it ran at, so that nobody reads its step as the DOE's."""
    fraction = meta.get("dt_over_predicted")
    return "" if fraction is None else f" ({fraction:g} $\\times$ the predicted step)"


@_rc
def method_ratios(curves: pd.DataFrame, alpha_table: pd.DataFrame | None, n_particles: int, damping_mass: str) -> plt.Figure:
    """The notebook's comparison of methods at one N: ``dt_Guo/dt_c - 1``
    (the linearised fit's form, slope alpha) and ``dt_c/dt_Guo`` (log) per
    method of ``curves`` (:func:`fiberdt.study.safety.ratio_curves`), with the
    linearised fit of each eigen scheme at ``n_particles`` and
    ``damping_mass`` as a line (tagged with its alpha row's key)."""
    fig, axes = _figure(2.9, ncols=2, width=2 * COLUMN_WIDTH)
    for method in [m for m in STYLE if m in set(curves.method)]:
        rows = curves[curves.method == method]
        positive = rows[rows.dt_ratio > 0]
        marker = _marker_style(STYLE[method]) | {"linestyle": "none", "label": STYLE[method]["label"]}
        axes[0].plot(positive.beta, 1 / positive.dt_ratio - 1, **marker)
        axes[1].plot(positive.beta, positive.dt_ratio, **marker)
        row = _alpha(alpha_table, "eigen", method, n_particles, damping_mass) if method in SCHEMES else None
        if row is not None:
            beta = np.linspace(0, rows.beta.max(), 300)
            line = {"color": STYLE[method]["color"], "linewidth": 0.8, "gid": _fit_gid(row)}
            axes[0].plot(beta, float(row.alpha) * beta, **line)
            axes[1].plot(beta, model_ratio(float(row.alpha), beta), **line)
    axes[1].set_yscale("log")
    for ax in axes:
        ax.set_xlabel(r"bond damping coefficient $\beta$ (-)")
    axes[0].set_ylabel(r"$\Delta t_{Guo} / \Delta t_c - 1$ (-)")
    axes[1].set_ylabel(r"$\Delta t_c / \Delta t_{Guo}$ (-)")
    axes[0].set_title(r"linearised: the slope is $\alpha$")
    axes[1].set_title("the model, log scale")
    _legend_below(fig, axes, ncol=3)
    return fig


@_rc
def safety_ratios(verdicts: pd.DataFrame, tolerance: float) -> plt.Figure:
    """Each method's step over the reference step against beta
    (:func:`fiberdt.study.safety.safety`). Left: every ratio (undamped
    Euler's zero step included). Right: the same around 1, in per cent,
    where the band of agreement (``tolerance``) can be seen; ratios beyond
    the panel are marked at its edge."""
    fig, axes = _figure(2.9, ncols=2, width=2 * COLUMN_WIDTH)
    zoom = 5.0 * 100 * tolerance
    for method in [m for m in STYLE if m in set(verdicts.method)]:
        rows = verdicts[verdicts.method == method].sort_values("beta")
        marker = _marker_style(STYLE[method])
        axes[0].plot(rows.beta, rows.ratio, linewidth=0.8, label=STYLE[method]["label"], **marker)
        percent = 100 * (rows.ratio - 1)
        inside = percent.abs() <= zoom
        axes[1].plot(rows.beta[inside], percent[inside], linewidth=0.8, **marker)
        for side, shape in ((1, "^"), (-1, "v")):
            beyond = side * percent > zoom
            axes[1].plot(rows.beta[beyond], np.full(beyond.sum(), side * zoom), shape, color=STYLE[method]["color"], markersize=3)
    axes[0].set_ylim(bottom=0.0)
    axes[0].axhline(1.0, color="0.3", linewidth=0.8)
    axes[1].axhspan(-100 * tolerance, 100 * tolerance, color="0.85", label=f"agrees (within {tolerance:.0%})", zorder=0)
    axes[1].axhline(0.0, color="0.3", linewidth=0.8)
    axes[1].set_ylim(-zoom * 1.1, zoom * 1.1)
    reference = STYLE[verdicts.reference.iloc[0]]["label"] if len(verdicts) else "reference"
    axes[0].set_ylabel(f"step / {reference} step (-)")
    axes[1].set_ylabel("the same ratio $-$ 1 (%)")
    axes[0].set_title("every ratio; 0: no stable step", fontsize=7)
    axes[1].set_title(f"around 1; triangles: beyond $\\pm${zoom:g} %", fontsize=7)
    for ax in axes:
        ax.set_xlabel(r"bond damping coefficient $\beta$ (-)")
    _legend_below(fig, axes, ncol=3)
    return fig


def legend_handles(fig: plt.Figure) -> list[Line2D]:
    """Every labelled line of a figure (for tests and checks)."""
    return [line for ax in fig.axes for line in ax.get_lines() if not line.get_label().startswith("_")]


#: Marker shapes of the time-step rules, cycled; every rule's markers are
#: open and each later series is smaller, so coinciding rules nest.
RULE_MARKERS = ("o", "s", "D", "^", "v", "<", ">", "p", "h", "X", "P", "*", "d", "8", "H")


def rule_style(name: str) -> dict:
    """Colour, marker and size of one time-step rule, fixed by its place in the registry."""
    from ..physics.rules import RULES

    index = list(RULES).index(name)
    colors = plt.get_cmap("tab20")
    return {
        "color": colors(index % 20),
        "marker": RULE_MARKERS[index % len(RULE_MARKERS)],
        "markersize": 6.5 - 4.0 * index / max(len(RULES) - 1, 1),
        "fillstyle": "none",
        "label": RULES[name].label,
    }


def _coinciding(rows: pd.DataFrame, names: list[str]) -> list[list[str]]:
    """``names`` (rules of ``rows``) grouped where their worst ratios agree
    at every beta (NaN with NaN), in the order of ``names``."""
    groups: list[tuple[np.ndarray, np.ndarray, list[str]]] = []
    for name in names:
        series = rows[rows.rule == name].sort_values("beta")
        beta, ratio = series.beta.to_numpy(dtype=float), series.worst_ratio.to_numpy(dtype=float)
        for other_beta, other_ratio, members in groups:
            if np.array_equal(beta, other_beta) and np.array_equal(ratio, other_ratio, equal_nan=True):
                members.append(name)
                break
        else:
            groups.append((beta, ratio, [name]))
    return [members for _, _, members in groups]


#: The longest line (characters) of a legend entry that names several series.
LABEL_LINE = 48


def _joined_label(labels: list[str]) -> str:
    """One legend entry for series drawn as one ("a = b = c"), broken into
    lines of at most :data:`LABEL_LINE` characters at the "=": with every
    rule on one curve a single line ran past both edges of the figure."""
    lines = [labels[0]]
    for label in labels[1:]:
        if len(lines[-1]) + 3 + len(label) <= LABEL_LINE:
            lines[-1] += " = " + label
        else:
            lines.append("= " + label)
    return "\n".join(lines)


@_rc
def time_step_rules(curves: pd.DataFrame) -> plt.Figure:
    """Each time-step rule's step over the exact one against beta, the worst
    over every E and N of the DOE (:func:`fiberdt.study.rule_doe.worst_by_beta`
    of one damping convention), one column per bond model: on a log scale
    (top) and, where the rules that matter crowd, linear from 0 to
    :data:`RULES_ZOOM` (bottom, shaded above 1, where the rule is unstable).
    The width of the paper's text (it was three columns wide, its legend
    printed at 4 pt)."""
    from ..physics.bonds import BOND_MODELS
    from ..physics.rules import RULES

    models = [m for m in BOND_MODELS if m in set(curves.model)] + sorted(set(curves.model) - set(BOND_MODELS))
    ncols = max(len(models), 1)
    with plt.rc_context(RC):
        fig, grid = plt.subplots(
            2, ncols, figsize=(2 * COLUMN_WIDTH, 6.4), constrained_layout=True, squeeze=False, sharex=True, sharey="row",
            height_ratios=[3, 2],
        )  # fmt: skip
    for column, model in enumerate(models):
        rows = curves[curves.model == model]
        # Rules giving the same step at every beta would hide each other:
        # each such group is one series whose entry names them all.
        groups = _coinciding(rows, [r for r in RULES if r in set(rows.rule)])
        for ax in grid[:, column]:
            for k, names in enumerate(groups):
                series = rows[rows.rule == names[0]].sort_values("beta")
                style = rule_style(names[0])
                label = _joined_label([rule_style(name)["label"] for name in names])
                style.pop("label")
                if not series.worst_ratio.notna().any():
                    label += " (no step)"
                label = label if ax is grid[0, column] else None  # one legend entry per group
                # rules that agree at some beta only: each group a few points aside (_dodged)
                transform = _dodged(ax, k, len(groups))
                ax.plot(series.beta, series.worst_ratio, linewidth=0.6, color=style["color"], zorder=2.0, transform=transform)
                ax.plot(series.beta, series.worst_ratio, linestyle="none", label=label, zorder=2.5, transform=transform, **style)
                _within_limits(ax, series.beta, series.worst_ratio)
            ax.axhline(1.0, color="k", linewidth=1.0, label="exact step" if ax is grid[0, column] else None)
        top, bottom = grid[:, column]
        top.set_yscale("log")
        top.set_title(MODEL_STYLE.get(model, {"label": model})["label"] + " (VV exact)", fontsize=7)
        bottom.set_ylim(0.0, RULES_ZOOM)
        bottom.axhspan(1.0, RULES_ZOOM, color="#fbe3e3", zorder=0.5)
        bottom.set_xlabel(r"bond damping coefficient $\beta$ (-)")
    grid[0, 0].set_ylabel("rule's step / exact step\nworst over E and N (-)")
    grid[1, 0].set_ylabel(f"the same, 0 to {RULES_ZOOM:g}\n(shaded: unstable)")
    _legend_below(fig, grid[0], ncol=2)
    return fig
