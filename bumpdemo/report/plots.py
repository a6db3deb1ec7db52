"""The report's three plots (error vs time, error budget, tessellation sweep) as PNG
bytes, drawn with matplotlib on the Agg backend; None where matplotlib is missing.

Figures only: the numbers come from :mod:`.analysis`; nothing here measures, renders
with GL or writes a file.
"""

from __future__ import annotations

import dataclasses
import io
import itertools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import interruption
from ..techniques import registry
from .analysis import (
    MESH_LIMITED,
    NOT_PLOTTED,
    in_main_table,
    mesh_of,
    summarise,
    tessellation,
)
from .cases import DIFFUSE_GROUP
from .measure import Measurement, Report
from .shares import ChainShares

#: A plot: its file name, the function drawing it (PNG bytes or None) and its arguments.
PlotJob = tuple[str, Callable[..., "bytes | None"], tuple[Any, ...]]


def plot_colors() -> dict[str, str]:
    """Each technique's plot colour, from its registry entry (the shipped ones use
    colour-blind-safe Okabe–Ito hues)."""
    return {name: info.plot_color for name, info in registry().items()}


PLOT_NAME = "error_vs_time.png"
BUDGET_PLOT = "error_budget.png"
SWEEP_PLOT = "tessellation.png"
PLOT_HINT = (f"{PLOT_NAME}, {BUDGET_PLOT} and {SWEEP_PLOT} not written: matplotlib is "
             "not installed; pip install 'bumpdemo[report]' for the plots")
# ---- plot ------------------------------------------------------------------------------------
def _pyplot() -> Any:
    """matplotlib's pyplot on the Agg backend, or None without matplotlib."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        from matplotlib import pyplot as plt
    except ImportError as exc:
        if interruption(exc) is not None:  # a Ctrl-C in its import: not a missing package
            raise
        return None
    return plt


def _png(fig: Any, **savefig: Any) -> bytes:
    """A matplotlib figure as PNG bytes."""
    from matplotlib.layout_engine import PlaceHolderLayoutEngine

    # ``fig.tight_layout()`` leaves a placeholder layout engine behind, and with any
    # engine set savefig draws the whole figure once more, unrendered, before drawing it
    # (for engines that lay out at draw time). Ours are laid out by now: that draw only
    # cost 0.1-0.15 s a plot. (The pixels are the same: tests/test_report_plots.py.)
    if isinstance(fig.get_layout_engine(), PlaceHolderLayoutEngine):
        fig.set_layout_engine(None)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", **savefig)
    return buf.getvalue()


def _figure_png(make: Any, *args: Any) -> bytes | None:
    """PNG bytes of the figure ``make(plt, *args)`` builds (None: no matplotlib, or
    nothing to plot), the figure closed afterwards."""
    plt = _pyplot()
    if plt is None:
        return None
    fig = make(plt, *args)
    if fig is None:
        return None
    try:
        return _png(fig)
    finally:
        plt.close(fig)


def plot_png(summaries: Sequence[Measurement], title: str) -> bytes | None:
    """The error-vs-time scatter as PNG bytes, or None without matplotlib
    (:func:`error_time_figure`)."""
    return _figure_png(error_time_figure, summaries, title)


def budget_png(budgets: Sequence[ChainShares], title: str) -> bytes | None:
    """The error budget as PNG bytes (:func:`budget_figure`)."""
    return _figure_png(budget_figure, budgets, title)


def sweep_png(summaries: Sequence[Measurement], title: str) -> bytes | None:
    """The tessellation sweep as PNG bytes (:func:`sweep_figure`)."""
    return _figure_png(sweep_figure, summaries, title)


def _mantissa(value: float) -> float:
    """``value`` / the power of ten below it (2.0 for 0.2, 20 and 2000)."""
    return value / 10.0 ** math.floor(math.log10(value) + 1e-9)


def plain_log_ticks(axis: Any) -> None:
    """Plain numbers on a log axis ("0.5", "2", "20"), never "2×10⁰". Every power of ten
    is labelled; the minor ticks at 2, 3 and 5 × a power of ten too on an axis
    spanning about a decade, at 2 and 5 up to three decades, none beyond (they would
    crowd). Call once the limits are set."""
    from matplotlib.ticker import FuncFormatter, NullFormatter

    lo, hi = sorted(axis.get_view_interval())

    def plain(value: float, _pos: object = None) -> str:
        return f"{value:g}" if value > 0 else ""

    def some(value: float, _pos: object = None) -> str:
        if value <= 0:
            return ""
        m = _mantissa(value)
        return plain(value) if any(abs(m - k) < 1e-6 for k in mantissas) else ""

    decades = math.log10(hi / lo)
    mantissas = (2.0, 3.0, 5.0) if decades < 1.3 else (2.0, 5.0)
    axis.set_major_formatter(FuncFormatter(plain))
    axis.set_minor_formatter(FuncFormatter(some) if decades < 3 else NullFormatter())


#: The one-letter names the report's row labels use (``k=0.01``, ``geforce3 n=8``),
#: and the scene fields they stand for: a plot says the field's name.
LABEL_FIELDS = {"k": "emboss_strength", "n": "shininess"}


def point_label(label: str) -> str:
    """A row's label as a plot writes it: each ``x=…`` whose ``x`` is a letter of
    :data:`LABEL_FIELDS` spelled as the scene field (``k=0.01`` →
    ``emboss_strength=0.01``)."""
    words = []
    for word in label.split(" "):
        key, sep, value = word.partition("=")
        words.append(f"{LABEL_FIELDS[key]}={value}" if sep and key in LABEL_FIELDS else word)
    return " ".join(words)


@dataclass(frozen=True)
class PlotLabel:
    """A text to place beside a data point (``bold``: a Pareto row)."""

    x: float
    y: float
    text: str
    bold: bool = False


#: Label offsets (points) tried in turn: beside the point, then further out with a
#: leader line, in growing rings.
_LABEL_OFFSETS = [(5, 6), (5, -6), (-5, 6), (-5, -6)] + [
    (dx, dy) for dy in (15, -15, 25, -25, 35, -35, 45, -45, 55, -55, 65, -65, 80, -80,
                        95, -95)
    for dx in (5, -5, 30, -30, 60, -60)]
#: Points of the error-vs-time plot this close (pixels) share one label: their markers
#: overlap, so no leader could tell them apart.
MERGE_PX = 7.0
#: Offsets with |dy| above this draw a leader line from the label to its point.
_LEADER_DY = 10

Box = tuple[float, float, float, float]  # x0, y0, x1, y1, display pixels
Segment = tuple[float, float, float, float]  # x0, y0, x1, y1


def overlap_area(a: Box, b: Box) -> float:
    """The area two boxes share (0 when apart or only touching)."""
    return (max(min(a[2], b[2]) - max(a[0], b[0]), 0.0)
            * max(min(a[3], b[3]) - max(a[1], b[1]), 0.0))


def segment_hits_box(seg: Segment, box: Box) -> bool:
    """Whether the segment passes through the box's inside (Liang–Barsky clipping)."""
    x0, y0, x1, y1 = seg
    dx, dy = x1 - x0, y1 - y0
    lo, hi = 0.0, 1.0
    for p, q in ((-dx, x0 - box[0]), (dx, box[2] - x0), (-dy, y0 - box[1]),
                 (dy, box[3] - y0)):
        if p == 0:
            if q <= 0:
                return False
            continue
        t = q / p
        if p < 0:
            lo = max(lo, t)
        else:
            hi = min(hi, t)
        if lo >= hi:
            return False
    return True


def segments_cross(a: Segment, b: Segment) -> bool:
    """Whether two segments cross at a point inside both (touching ends do not)."""
    def side(px: float, py: float, qx: float, qy: float, rx: float, ry: float) -> float:
        return (qx - px) * (ry - py) - (qy - py) * (rx - px)

    d1 = side(b[0], b[1], b[2], b[3], a[0], a[1])
    d2 = side(b[0], b[1], b[2], b[3], a[2], a[3])
    d3 = side(a[0], a[1], a[2], a[3], b[0], b[1])
    d4 = side(a[0], a[1], a[2], a[3], b[2], b[3])
    return d1 * d2 < 0 and d3 * d4 < 0


@dataclass
class Placed:
    """What the labels placed so far occupy: their boxes and their leader lines."""

    boxes: list[Box]
    leaders: list[Segment]


def clash(box: Box, leader: Segment | None, placed: Placed, markers: Sequence[Box]) -> float:
    """How much a candidate label collides (0: not at all): the area its box shares
    with placed labels and with markers, plus a penalty for each crossing of its leader
    with a placed label or a placed leader, and for each placed leader under its box.
    A square pixel of overlap weighs two crossings."""
    cost = 100.0 * sum(overlap_area(box, b) for b in (*placed.boxes, *markers))
    crossings = sum(segment_hits_box(seg, box) for seg in placed.leaders)
    if leader is not None:
        crossings += sum(segment_hits_box(leader, b) for b in placed.boxes)
        crossings += sum(segments_cross(leader, seg) for seg in placed.leaders)
    return cost + 50.0 * crossings


def crosses_points(leader: Segment | None, markers: Sequence[Box], own: int) -> bool:
    """Whether a leader runs over a marker apart from its own point's (``own``; one
    that overlaps it cannot be avoided): better not, but allowed in a crowd."""
    return leader is not None and any(
        segment_hits_box(leader, b) for b in markers if overlap_area(b, markers[own]) == 0)


def merge_close(labels: Sequence[PlotLabel], positions: Sequence[tuple[float, float]],
                within: float) -> list[tuple[PlotLabel, int]]:
    """Labels whose points lie within ``within`` pixels of a group's first point (their
    markers overlap), alike in weight, as one label "a, b" (in the order given) at that
    point, left to right; each with the index of its point in ``labels``."""
    groups: list[tuple[int, list[int]]] = []
    for i in sorted(range(len(labels)), key=lambda i: (positions[i][0], -positions[i][1])):
        home = next((g for g in groups if labels[g[0]].bold == labels[i].bold
                     and math.dist(positions[g[0]], positions[i]) <= within), None)
        if home is None:
            groups.append((i, [i]))
        else:
            home[1].append(i)
    return [(dataclasses.replace(labels[first],
                                 text=", ".join(labels[k].text for k in sorted(members))),
             first)
            for first, members in groups]


def place_labels(fig: Any, ax: Any, labels: Sequence[PlotLabel],
                 soft: Sequence[tuple[float, float]] = (), _moved: bool = False,
                 merge_px: float = 0.0) -> list[Any]:
    """Annotate each label's point at the first offset whose text stays inside the axes
    and collides with nothing (:func:`clash`: no earlier label or leader line, no
    labelled point, not the legend; its own leader crossing none of them); given a
    choice, also with a leader over no other point and clear of ``soft`` (data points
    of lines, sampled: better not covered, but not forbidden). Deterministic: points
    are taken left to right, offsets in the order of :data:`_LABEL_OFFSETS`. Returns
    the annotations. If some label finds no such offset (measured times can crowd a
    corner), the legend moves out to the right of the axes and every label is placed
    again; only then is the offset colliding least taken. ``merge_px`` > 0: labels of
    points that close are one label (:func:`merge_close`). ``fig`` must be laid out
    already (``fig.tight_layout()``): the labels are measured where it is."""
    from matplotlib.text import Text

    # The figure is laid out (``tight_layout``, which the callers run first, fixed the
    # limits and transforms): extents need only a renderer, not another draw (0.15 s).
    renderer = fig.canvas.get_renderer()
    inside = ax.get_window_extent(renderer).padded(-2)
    centres = ax.transData.transform([(lab.x, lab.y) for lab in labels]) if labels else []
    markers: list[Box] = [(x - 4, y - 4, x + 4, y + 4) for x, y in centres]
    todo = (merge_close(labels, [tuple(c) for c in centres], merge_px) if merge_px > 0
            else sorted(((lab, i) for i, lab in enumerate(labels)),
                        key=lambda item: (item[0].x, -item[0].y)))
    placed = Placed([], [])
    legend = ax.get_legend()  # at a fixed corner: "best" could move it on a redraw
    if legend is not None:
        e = legend.get_window_extent(renderer)
        placed.boxes.append((e.x0, e.y0, e.x1, e.y1))
    soft_boxes = [(x - 2, y - 2, x + 2, y + 2)
                  for x, y in (ax.transData.transform(list(soft)) if soft else [])]

    texts, crowded = [], False
    for lab, i in todo:
        style = {"fontsize": 6.5, "color": "#222222", "va": "center", "zorder": 5,
                 "fontweight": "bold" if lab.bold else "normal"}
        # The text measured once per alignment: an offset only moves it, by offset
        # points at the figure's dpi (a text per offset took most of a crowded plot's
        # time). The chosen offset is then drawn.
        measured = {}
        for ha in ("left", "right"):
            probe = ax.annotate(lab.text, (lab.x, lab.y), xytext=(0, 0), ha=ha,
                                textcoords="offset points", **style)
            probe.update_positions(renderer)
            e = Text.get_window_extent(probe, renderer).expanded(1.0, 1.15)
            measured[ha] = (e.x0, e.y0, e.x1, e.y1)
            probe.remove()
        px_per_point = fig.dpi / 72.0
        best: tuple[float, tuple[int, int], Box, Segment | None] | None = None
        for dx, dy in _LABEL_OFFSETS:
            x0, y0, x1, y1 = measured["left" if dx > 0 else "right"]
            sx, sy = dx * px_per_point, dy * px_per_point
            box = (x0 + sx, y0 + sy, x1 + sx, y1 + sy)
            px, py = centres[i]
            leader = ((px, py, (box[0] + box[2]) / 2, (box[1] + box[3]) / 2)
                      if abs(dy) > _LEADER_DY else None)
            outside = 0.0 if inside.containsx(box[0]) and inside.containsx(box[2]) \
                and inside.containsy(box[1]) and inside.containsy(box[3]) else 1e6
            cost = outside + clash(box, leader, placed, markers)
            clear = cost == 0 and not crosses_points(leader, markers, i) and not any(
                overlap_area(box, b) > 0 for b in soft_boxes)
            if best is None or cost < best[0] or clear:
                best = (cost, (dx, dy), box, leader)
            if clear:
                break
        assert best is not None
        (dx, dy) = best[1]
        texts.append(ax.annotate(
            lab.text, (lab.x, lab.y), xytext=(dx, dy), textcoords="offset points",
            ha="left" if dx > 0 else "right", **style,
            arrowprops=({"arrowstyle": "-", "color": "#999999", "linewidth": 0.5,
                         "shrinkA": 0, "shrinkB": 3} if abs(dy) > _LEADER_DY else None)))
        placed.boxes.append(best[2])
        if best[3] is not None:
            placed.leaders.append(best[3])
        crowded = crowded or best[0] > 0
    if crowded and legend is not None and not _moved:
        for text in texts:
            text.remove()
        _legend_outside(ax, legend)
        fig.tight_layout()
        return place_labels(fig, ax, labels, soft, _moved=True, merge_px=merge_px)
    return texts


def _legend_outside(ax: Any, legend: Any) -> None:
    """The axes' legend again, to the right of the axes (same entries, same size)."""
    handles = getattr(legend, "legend_handles", None) or legend.legendHandles
    texts = [t.get_text() for t in legend.get_texts()]
    size = legend.get_texts()[0].get_fontsize() if texts else 8
    legend.remove()
    ax.legend(handles, texts, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0,
              fontsize=size, framealpha=0.9)


def error_time_figure(plt: Any, summaries: Sequence[Measurement], title: str) -> Any:
    """The error-vs-time scatter (a matplotlib figure).

    Log error axis (the errors span two decades), labelled in plain numbers; the
    exact reference, whose error is 0 by definition, is drawn as a vertical line at
    its frame time; wireframe is left out (docs/report/method.md). Labels are
    placed apart so the clustered cube-map sizes stay readable; Pareto rows are
    labelled in bold.
    """
    main = [s for s in summaries if in_main_table(s.config)]
    shown = [s for s in main if s.config.technique not in NOT_PLOTTED | {"reference"}]
    references = [s for s in main if s.config.technique == "reference"]
    fig, ax = plt.subplots(figsize=(9.5, 6.2), dpi=110)
    for technique in dict.fromkeys(s.config.technique for s in shown):
        color = plot_colors().get(technique)
        pts = [s for s in shown if s.config.technique == technique]
        full = [s for s in pts if s.config.group != DIFFUSE_GROUP]
        diffuse = [s for s in pts if s.config.group == DIFFUSE_GROUP]
        ax.scatter([s.frame_ms for s in full], [s.rmse for s in full], s=38,
                   color=color, label=technique, zorder=3, edgecolors="white",
                   linewidths=0.6)
        ax.scatter([s.frame_ms for s in diffuse], [s.rmse for s in diffuse], s=34,
                   facecolors="none", edgecolors=color, linewidths=1.2, zorder=3)
    ax.scatter([], [], s=34, facecolors="none", edgecolors="#555555",
               label="hollow: vs diffuse-only reference")
    front = sorted((s for s in shown if s.pareto), key=lambda s: s.frame_ms)
    if front:
        ax.step([s.frame_ms for s in front], [s.rmse for s in front], where="post",
                color="black", linestyle="--", linewidth=0.9, alpha=0.7,
                label="Pareto front", zorder=2)
    for ref in references:
        ax.axvline(ref.frame_ms, color=plot_colors()["reference"], linestyle=":", linewidth=1.2,
                   label=f"exact reference (error 0): {ref.frame_ms:.1f} ms", zorder=1)
    ax.set_yscale("log")
    ax.margins(x=0.06, y=0.08)
    ax.autoscale_view()
    plain_log_ticks(ax.yaxis)
    ax.set_xlabel("frame time, ms (median; mean over views)")
    ax.set_ylabel("RMSE against the exact reference, 8-bit levels (mean over views)")
    ax.set_title(title, fontsize=10)
    ax.grid(True, which="both", color="#e4e4e4", linewidth=0.5)
    ax.legend(loc="upper right", fontsize=8, framealpha=0.9)  # the slow, inaccurate
    fig.tight_layout()                                            # corner stays empty
    place_labels(fig, ax, [PlotLabel(s.frame_ms, s.rmse, point_label(s.config.label),
                                     s.pareto) for s in shown], merge_px=MERGE_PX)
    return fig


def budget_figure(plt: Any, budgets: Sequence[ChainShares], title: str) -> Any:
    """The error budget as horizontal stacked bars, one per chain, each step's share of
    the chain's mean squared error in percent (None without a chain): positive shares
    stack to the right of 0, negative ones to its left, so a bar's parts add up to
    100 %. Each bar's MSE and RMSE are written beside it, inside the axes (the axis is
    widened to fit)."""
    if not budgets:
        return None
    sources = list(dict.fromkeys(st.source for b in budgets for st in b.steps))
    palette = plt.get_cmap("tab20").colors  # 20 distinct colours, one per source
    colors = {src: palette[k % len(palette)] for k, src in enumerate(sources)}
    rows = -(-len(sources) // 3)  # legend rows below the axes
    fig, ax = plt.subplots(figsize=(9.5, 1.5 + 0.6 * len(budgets) + 0.2 * rows), dpi=110)
    totals = []
    for row, found in enumerate(reversed(budgets)):
        right = left = 0.0
        for st in found.steps:
            width = 100.0 * found.fraction(st)
            if width > 0:
                ax.barh(row, width, left=right, color=colors[st.source],
                        edgecolor="white", linewidth=0.6)
                right += width
            elif width < 0:
                left += width
                ax.barh(row, -width, left=left, color=colors[st.source],
                        edgecolor="white", linewidth=0.6, hatch="///")
        totals.append(ax.text(right, row, f" MSE {found.mse:.2f} (RMSE "
                              f"{found.steps[-1].rmse:.2f})", va="center", fontsize=8))
    ax.set_yticks(range(len(budgets)), [b.chain.name for b in reversed(budgets)],
                  fontsize=8)
    from matplotlib.patches import Patch

    handles = [Patch(color=colors[src], label=src) for src in sources]
    ax.set_xlabel("share of the mean squared error against the exact reference, % "
                  "(Shapley value over the steps; hatched, left of 0: negative shares)")
    ax.set_title(title, fontsize=10)
    legend = fig.legend(handles=handles, fontsize=7, ncol=3, loc="lower center",
                        bbox_to_anchor=(0.5, 0.01), frameon=False)
    ax.grid(True, axis="x", color="#e4e4e4", linewidth=0.5)
    ax.axvline(0.0, color="#555555", linewidth=0.6)
    lowest = min(0.0, *(100.0 * sum(min(b.fraction(st), 0.0) for st in b.steps)
                        for b in budgets))
    ax.set_xlim(lowest - 2.0 if lowest < 0 else 0.0, None)
    below = legend.get_window_extent(fig.canvas.get_renderer()).y1 / fig.bbox.height
    fig.tight_layout(rect=(0, below + 0.01, 1, 1))
    _fit_texts_right(fig, ax, totals)
    return fig


def _fit_texts_right(fig: Any, ax: Any, texts: Sequence[Any], pad_px: float = 6) -> None:
    """Widen the x axis until every text in ``texts`` ends inside the axes."""
    for k in range(4):
        if k:
            fig.draw_without_rendering()
        renderer = fig.canvas.get_renderer()
        right = ax.get_window_extent(renderer).x1 - pad_px
        over = max(t.get_window_extent(renderer).x1 for t in texts) - right
        if over <= 0:
            return
        x0, x1 = ax.get_xlim()
        width_px = ax.get_window_extent(renderer).width
        ax.set_xlim(x0, x1 + (over + pad_px) * (x1 - x0) / width_px)


def sweep_figure(plt: Any, summaries: Sequence[Measurement], title: str) -> Any:
    """Error against frame time over the tessellation sweep, one line per technique,
    each point labelled with its mesh (None without a sweep). A ring marks where a
    technique stops being mesh-limited (its knee, :func:`tessellation`); a technique
    still mesh-limited at the finest mesh gets a downward triangle there instead."""
    lines = tessellation(summaries)
    if not lines:
        return None
    fig, ax = plt.subplots(figsize=(9.5, 6.0), dpi=110)
    labels, soft = [], []
    for line in lines:
        color = plot_colors().get(line.technique)
        xs = [p.frame_ms for p in line.points]
        ys = [p.rmse for p in line.points]
        ax.plot(xs, ys, "-o", color=color, label=line.technique, markersize=4)
        labels += [PlotLabel(p.frame_ms, p.rmse, mesh_of(p)) for p in line.points]
        for (x0, y0), (x1, y1) in itertools.pairwise(zip(xs, ys, strict=True)):
            soft += [(x0 * (x1 / x0) ** t, y0 * (y1 / y0) ** t)  # along the log-log line
                     for t in np.linspace(0.1, 0.9, 9)]
        if line.knee is not None:
            ax.scatter([line.knee.frame_ms], [line.knee.rmse], s=160, facecolors="none",
                       edgecolors=color, linewidths=1.5, zorder=4)
        else:
            finest = line.points[-1]
            ax.scatter([finest.frame_ms], [finest.rmse], s=90, marker="v",
                       facecolors="none", edgecolors=color, linewidths=1.5, zorder=4)
    ax.scatter([], [], s=120, facecolors="none", edgecolors="#555555",
               label=f"ring: mesh stops limiting (finer meshes gain < {MESH_LIMITED:.0%})")
    if any(line.knee is None for line in lines):
        ax.scatter([], [], s=70, marker="v", facecolors="none", edgecolors="#555555",
                   label=f"still mesh-limited at the finest mesh (its last refinement "
                         f"gained > {MESH_LIMITED:.0%})")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.margins(x=0.08, y=0.08)
    ax.autoscale_view()
    plain_log_ticks(ax.xaxis)
    plain_log_ticks(ax.yaxis)
    ax.set_xlabel("frame time, ms (median; mean over views)")
    ax.set_ylabel("RMSE against the exact reference, 8-bit levels")
    ax.set_title(title, fontsize=10)
    ax.grid(True, which="both", color="#e4e4e4", linewidth=0.5)
    ax.legend(fontsize=8, loc="upper right")
    fig.tight_layout()
    place_labels(fig, ax, labels, soft=soft)
    return fig


def plot_place(size: tuple[int, int], gl_renderer: str) -> str:
    """What every plot's title says in brackets: the frame size and the GL renderer."""
    return f"{size[0]}×{size[1]}, {gl_renderer}"


def budget_title(size: tuple[int, int], gl_renderer: str) -> str:
    return f"bumpdemo: error budget ({plot_place(size, gl_renderer)})"


def plot_jobs(report: Report) -> list[PlotJob]:
    """The report's plots drawn from its rows as (file name, drawing function, arguments):
    the error-vs-time scatter first, then the sweep (:func:`draw_plots` draws them; the
    budget's plot needs its renders, :func:`.budget.with_budget`)."""
    summaries = summarise(report.results)
    where = plot_place(report.plan.size, report.machine.get("gl_renderer", ""))
    return [(PLOT_NAME, plot_png, (summaries, f"bumpdemo: error vs frame time ({where})")),
            (SWEEP_PLOT, sweep_png, (summaries, f"bumpdemo: tessellation sweep ({where})"))]




def draw_plots(jobs: Sequence[PlotJob]) -> dict[str, bytes | None]:
    """Every job's PNG bytes (None: no matplotlib, or nothing to plot), in job order."""
    return {name: draw(*args) for name, draw, args in jobs}
