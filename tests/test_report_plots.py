"""The report's three plots read right: on the committed full run's numbers
(``docs/report/report.csv``) and on synthetic ones, no point label, value label or
legend overlaps another or leaves the axes, no text leaves the figure, log axes are
labelled in plain numbers, and the tessellation ring marks only a mesh where the
technique really stops being mesh-limited. Label boxes come from matplotlib's own
renderer (``get_window_extent``), leader lines from its drawn arrow paths, as drawn into
the PNG; the budget's bars add up to 100 % of each chain's MSE."""

from __future__ import annotations

import itertools
import re
from pathlib import Path

import numpy as np
import pytest

from bumpdemo.report.analysis import MESH_LIMITED, Rows, mesh_of, sweep_finding, tessellation
from bumpdemo.report.cases import tessellation_sweep
from bumpdemo.report.measure import Measurement
from bumpdemo.report.plots import budget_figure, error_time_figure, sweep_figure
from bumpdemo.report.text import sweep_markdown
from tests.helpers import check_layout, check_plain_ticks, summaries_from_csv

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def plt():
    pytest.importorskip("matplotlib")
    from bumpdemo.report.plots import _pyplot

    return _pyplot()


@pytest.fixture(scope="module")
def real():
    return summaries_from_csv()


@pytest.mark.parametrize("make", [error_time_figure, sweep_figure])
def test_plots_of_the_committed_run_have_no_clashing_labels(plt, real, make):
    fig = make(plt, real, "bumpdemo: a title as long as the report's (384×384, llvmpipe "
                          "(LLVM 15.0.6, 256 bits))")
    try:
        check_layout(fig)
        check_plain_ticks(fig)
    finally:
        plt.close(fig)


#: Shares of the MSE as a full run at 384×384 gave them (GeForce 256: some negative).
FULL_SHARES = {"dot3 GeForce3": [8.738, 0.013, 0.694, 0.080, 0.0, 0.178],
               "dot3 naive mipmaps": [8.692, 0.013, 0.790, 0.322, 0.076, 0.0, 0.187],
               "dot3 GeForce 256": [8.290, -0.738, -0.592, 1.246, 89.075, 0.475, 0.937],
               "emboss": [7.385, 15.564, 0.111, 90.520, 0.161],
               "lut Blinn": [9.232, 5.073, 6.616, -0.010, 0.053, 0.0],
               "lut Cook-Torrance": [9.928, 5.477, 6.920, 13.647, 2.036, -0.169, 0.0],
               "reflect": [98.37, 155.47, 1.89, -0.12, 0.0],
               "reflect const eye": [80.75, 175.50, 3.21, 0.17, 93.12],
               "embm": [13.1, 398.5, 1173.4, 216.7, 15.3, 180.8]}


def _budgets():
    from bumpdemo.report.cases import BUDGET
    from bumpdemo.report.shares import ChainShares, StepShare

    out = []
    for chain in BUDGET:
        shares = FULL_SHARES[chain.name]
        mses = list(itertools.accumulate(shares))
        out.append(ChainShares(chain, tuple(
            StepShare(step.source, step.config, m ** 0.5, m, m, share)
            for step, m, share in zip(chain.steps, mses, shares, strict=True))))
    return tuple(out)


def test_budget_bars_add_up_to_100_percent_and_their_labels_fit(plt):
    budgets = _budgets()
    fig = budget_figure(plt, budgets, "bumpdemo: error budget (384×384, llvmpipe (LLVM "
                                      "15.0.6, 256 bits))")
    try:
        check_layout(fig)
        ax = fig.axes[0]
        bars = [p for p in ax.patches if p.get_width() > 0]
        # Every share is a bar; per row, positive minus negative widths make 100 %.
        assert len(bars) == sum(1 for b in budgets for st in b.steps if st.share != 0)
        rows = {}
        for p in bars:
            sign = -1 if p.get_hatch() else 1
            row = round(p.get_y() + p.get_height() / 2)
            rows[row] = rows.get(row, 0.0) + sign * p.get_width()
        assert sorted(rows.values()) == pytest.approx([100.0] * len(budgets))
        texts = [t.get_text() for t in ax.texts]
        assert any(f"MSE {budgets[0].mse:.2f}" in t for t in texts)
        assert ax.get_xlim()[0] < 0  # room for the negative shares
    finally:
        plt.close(fig)


def _sweep(errors: dict[str, list[float]], ms: list[float]) -> list[Measurement]:
    configs = tessellation_sweep(quick=False)
    out = []
    for technique, values in errors.items():
        mine = [c for c in configs if c.technique == technique]
        out += [Measurement("all", c, e, e, None, 1, t, 0, 0)
                for c, e, t in zip(mine, values, ms, strict=True)]
    return out


#: Three techniques whose coarse meshes are (nearly) equal in error and time: the
#: labels "8×4" and "16×8" of each line fall on each other unless placed apart.
CROWDED = _sweep({"perpixel": [31.4, 19.0, 7.8, 2.8, 1.09, 0.52, 0.28],
                  "dot3": [31.9, 19.2, 7.9, 3.0, 1.49, 1.12, 1.04],
                  "emboss": [31.2, 18.8, 12.1, 10.64, 10.48, 10.46, 10.45]},
                 [2.4, 2.8, 3.9, 5.9, 9.5, 19.5, 54.5])


def test_crowded_sweep_labels_are_apart(plt):
    fig = sweep_figure(plt, CROWDED, "t")
    try:
        check_layout(fig)
        check_plain_ticks(fig)
    finally:
        plt.close(fig)


def test_the_ring_marks_only_where_the_mesh_stops_limiting(plt):
    lines = {line.technique: line for line in tessellation(CROWDED)}
    # emboss: 10.64 at 64×32 is within 5 % of 10.45; perpixel and dot3 still gain more
    # than 5 % on their last refinement (0.52 → 0.28, 1.12 → 1.04): no knee.
    assert mesh_of(lines["emboss"].knee) == "64×32"
    assert lines["perpixel"].knee is None and lines["dot3"].knee is None
    assert lines["dot3"].last_gain == pytest.approx(1 - 1.04 / 1.12)
    assert lines["dot3"].last_gain > MESH_LIMITED
    fig = sweep_figure(plt, CROWDED, "t")
    try:
        ax = fig.axes[0]
        legend = [t.get_text() for t in ax.get_legend().get_texts()]
        assert any(t.startswith("ring: mesh stops limiting") for t in legend)
        assert any(t.startswith("still mesh-limited at the finest") for t in legend)
        rings = [c for c in ax.collections if c.get_sizes().size and c.get_sizes()[0] == 160
                 and len(c.get_offsets())]
        assert [tuple(c.get_offsets()[0]) for c in rings] == [(5.9, 10.64)]
    finally:
        plt.close(fig)


def test_findings_and_table_say_what_the_ring_says():
    from bumpdemo.report.cases import Plan, View
    from bumpdemo.report.measure import Report

    report = Report(Plan((View("front", "f"),), (), (64, 64), 3), (), {})
    sentence = sweep_finding(Rows(report, CROWDED))
    assert "perpixel is still mesh-limited at 512×256" in sentence
    assert "by 46%" in sentence  # 0.52 → 0.28
    assert "emboss stops at 64×32" in sentence
    table = "\n".join(sweep_markdown(CROWDED, plot=False))
    bold = re.findall(r"\*\*([\d.]+)\*\*", table)
    assert bold == ["10.64"]  # only emboss has a knee


def test_labels_crowding_the_legend_corner_move_the_legend_out():
    """Measured times can pile points into the legend's corner, where no offset keeps a
    label clear of it (the quick report did, now and then): the legend then moves out
    of the axes and every label is placed again, clear of everything."""
    from bumpdemo.report.labels import PlotLabel, place_labels
    from bumpdemo.report.plots import _pyplot

    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(4, 3), dpi=100)
    try:
        xs = [9.0 + 0.08 * i for i in range(12)]
        ys = [9.0 - 0.05 * i for i in range(12)]
        ax.scatter(xs, ys, label="many points in the corner")
        ax.scatter([1, 2], [1, 2], label="two more")
        ax.set_xlim(0, 10)
        ax.set_ylim(0, 10)
        ax.legend(loc="upper right", fontsize=8)
        fig.tight_layout()
        place_labels(fig, ax, [PlotLabel(x, y, f"case {i}") for i, (x, y)
                               in enumerate(zip(xs, ys, strict=True))])
        check_layout(fig)
        fig.canvas.draw()
        renderer = fig.canvas.get_renderer()
        assert ax.get_legend().get_window_extent(renderer).x0 >= \
            ax.get_window_extent(renderer).x1  # moved out, to the right
    finally:
        plt.close(fig)


def _small_figure(plt, title: str):  # noqa: ANN001, ANN202
    fig, ax = plt.subplots(figsize=(2, 1.5), dpi=50)
    ax.plot([1, 2, 3], [3, 1, 2], marker="o")
    ax.set_title(title)
    return fig


def test_the_png_path_skips_only_a_draw_that_changes_no_pixel(plt):
    """``_png`` drops the placeholder layout engine ``tight_layout`` leaves (savefig would
    draw the figure once more for it): the PNG is byte for byte matplotlib's own savefig
    of the same figure, a figure laid out as the report's are (tight layout, a legend in
    a corner, annotations placed by measuring their text)."""
    import io

    from bumpdemo.report.labels import PlotLabel, place_labels
    from bumpdemo.report.plots import _png

    def figure():  # noqa: ANN202
        fig = _small_figure(plt, "laid out")
        ax = fig.axes[0]
        ax.set_yscale("log")
        ax.legend(["line"], loc="upper right", fontsize=6)
        fig.tight_layout()
        place_labels(fig, ax, [PlotLabel(2, 1, "low"), PlotLabel(1, 3, "high", True)])
        return fig

    ours, theirs = figure(), figure()
    try:
        assert ours.get_layout_engine() is not None  # what tight_layout leaves behind
        buf = io.BytesIO()
        theirs.savefig(buf, format="png")
        assert _png(ours) == buf.getvalue()
    finally:
        plt.close(ours)
        plt.close(theirs)


# ---- the error-vs-time plot's labels ------------------------------------------------------
def _leaders(fig, ax):  # noqa: ANN001, ANN202
    """(label text, its box, its drawn leader segment or None) of every annotation, in
    display pixels, from matplotlib's renderer after a full draw."""
    from matplotlib.text import Annotation, Text

    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    out = []
    for t in ax.texts:
        if not isinstance(t, Annotation):
            continue
        box = Text.get_window_extent(t, renderer)
        seg = None
        if t.arrow_patch is not None:
            v = t.arrow_patch.get_path().vertices  # display pixels once drawn
            seg = (*v[0], *v[-1])
        out.append((t.get_text(), box, seg))
    return out


def _through_box(seg, box) -> bool:  # noqa: ANN001
    """Whether the segment has a point inside the box: 400 samples along it."""
    t = np.linspace(0.0, 1.0, 400)
    x = seg[0] + t * (seg[2] - seg[0])
    y = seg[1] + t * (seg[3] - seg[1])
    return bool(((x > box[0]) & (x < box[2]) & (y > box[1]) & (y < box[3])).any())


def _cross(a, b) -> bool:  # noqa: ANN001
    """Whether two segments meet strictly inside both: solve a0 + s·da = b0 + t·db."""
    da = np.subtract(a[2:], a[:2])
    db = np.subtract(b[2:], b[:2])
    m = np.array([da, -db]).T
    if abs(np.linalg.det(m)) < 1e-9:
        return False
    s, t = np.linalg.solve(m, np.subtract(b[:2], a[:2]))
    return bool(0 < s < 1 and 0 < t < 1)


def _check_leaders(fig, ax) -> None:  # noqa: ANN001
    """No leader line runs through another label's text or crosses another leader."""
    found = _leaders(fig, ax)
    for i, (text, _box, seg) in enumerate(found):
        if seg is None:
            continue
        for j, (other, box_j, seg_j) in enumerate(found):
            if i == j:
                continue
            shrunk = (box_j.x0 + 1, box_j.y0 + 1, box_j.x1 - 1, box_j.y1 - 1)
            assert not _through_box(seg, shrunk), f"{text!r}'s leader crosses {other!r}"
            if seg_j is not None:
                assert not _cross(seg, seg_j), f"leaders of {text!r} and {other!r} cross"


def test_committed_run_labels_say_the_field_and_leaders_cross_nothing(plt, real):
    fig = error_time_figure(plt, real, "t")
    try:
        ax = fig.axes[0]
        check_layout(fig)
        _check_leaders(fig, ax)
        texts = " ".join(t.get_text() for t in ax.texts)
        assert "emboss_strength=0.01" in texts and "shininess=8" in texts
        assert not re.search(r"(^|[ ,])[kn]=", texts), texts
    finally:
        plt.close(fig)


def test_crowded_points_get_labels_apart_and_leaders_that_cross_nothing(plt):
    """Twelve points in a corner of the axes, some on top of one another (as the cube
    sizes near RMSE 3): coincident ones share a label, and no label overlaps another
    or a marker, none leaves the axes, no leader crosses a label or another leader."""
    from bumpdemo.report.labels import PlotLabel, merge_close, place_labels

    xs = [5.0, 5.2, 5.6, 5.6, 5.62, 5.9, 6.0, 6.9, 4.4, 4.0, 5.2, 4.8]
    ys = [3.0, 3.01, 3.02, 3.01, 3.01, 3.05, 3.0, 3.0, 3.1, 3.08, 2.83, 2.81]
    labels = [PlotLabel(x, y, f"case={k}", k % 5 == 0) for k, (x, y)
              in enumerate(zip(xs, ys, strict=True))]
    fig, ax = plt.subplots(figsize=(6, 4), dpi=110)
    try:
        ax.scatter(xs, ys, s=38)
        ax.scatter([2, 15], [20, 2], s=38)
        ax.set_yscale("log")
        ax.legend(["points"], loc="upper right", fontsize=8)
        fig.tight_layout()
        texts = place_labels(fig, ax, labels, merge_px=7.0)
        shown = [t.get_text() for t in texts]
        assert sorted(p for t in shown for p in t.split(", ")) == sorted(
            lab.text for lab in labels)  # every label said once
        check_layout(fig)
        _check_leaders(fig, ax)
        renderer = fig.canvas.get_renderer()
        from matplotlib.text import Text
        points = ax.transData.transform(list(zip(xs, ys, strict=True)))
        for t in texts:
            box = Text.get_window_extent(t, renderer)
            mine = [k for k, lab in enumerate(labels) if lab.text in t.get_text().split(", ")]
            for k, (x, y) in enumerate(points):
                if k not in mine:
                    assert not box.overlaps(type(box).from_extents(x - 3, y - 3, x + 3, y + 3)), \
                        f"{t.get_text()!r} covers the point of {labels[k].text!r}"
    finally:
        plt.close(fig)
    # The merge: points within 7 px, and only of equal weight (case=2 and 3 and 4 are
    # on one spot; case=5 is bold, so it stays apart from a light one beside it).
    grouped = merge_close(labels, [(x * 100, y * 100) for x, y in zip(xs, ys, strict=True)],
                          7.0)
    assert [lab.text for lab, _ in grouped].count("case=2, case=3, case=4") == 1


def test_point_labels_spell_the_scene_fields():
    from dataclasses import fields

    from bumpdemo.report.labels import LABEL_FIELDS, point_label
    from bumpdemo.scene import Scene

    names = {f.name for f in fields(Scene)}
    assert set(LABEL_FIELDS.values()) <= names
    assert point_label("k=0.01") == "emboss_strength=0.01"
    assert point_label("geforce3 n=8") == "geforce3 shininess=8"
    assert point_label("cube=off mesh=16x8") == "cube=off mesh=16x8"


def test_every_technique_has_its_own_plot_colour():
    """Two techniques of one colour are one in the plot's legend (embm and lut were)."""
    from bumpdemo.report.plots import plot_colors

    colors = plot_colors()
    assert len(set(colors.values())) == len(colors), colors
