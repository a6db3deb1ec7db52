"""The report's three plots (error vs time, error budget, tessellation sweep) as PNG
bytes, drawn with matplotlib on the Agg backend; None where matplotlib is missing.

Figures only: the numbers come from :mod:`.analysis`; nothing here measures, renders
with GL or writes a file.
"""

from __future__ import annotations

import io
import itertools
import math
from collections.abc import Callable, Sequence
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
from .labels import MERGE_PX, PlotLabel, place_labels, point_label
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
