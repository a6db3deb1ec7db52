"""Placing a plot's point labels: each beside its point or out on a leader line, apart
from every other label, leader, point and the legend, deterministically (left to
right, a fixed list of offsets), measured with matplotlib's own renderer; and the
labels' text (a row's one-letter setting names spelled as scene fields).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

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
                        95, -95, 110, -110, 130, -130)
    for dx in (5, -5, 30, -30, 60, -60, 90, -90)]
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
    fixed = Placed([], [])  # the legend
    legend = ax.get_legend()  # at a fixed corner: "best" could move it on a redraw
    if legend is not None:
        e = legend.get_window_extent(renderer)
        fixed.boxes.append((e.x0, e.y0, e.x1, e.y1))
    soft_boxes = [(x - 2, y - 2, x + 2, y + 2)
                  for x, y in (ax.transData.transform(list(soft)) if soft else [])]

    def attempt(order: Sequence[tuple[PlotLabel, int]]) -> tuple[list[Any], float]:
        """The labels placed in ``order``, and their summed collision cost."""
        placed = Placed(list(fixed.boxes), [])
        texts, total = [], 0.0
        for lab, i in order:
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
            total += best[0]
        return texts, total

    # Left to right first; where that leaves a collision, the other orders in turn
    # (right to left, top down, bottom up): the first without one, else the least.
    orders = (todo, todo[::-1], sorted(todo, key=lambda item: -item[0].y),
              sorted(todo, key=lambda item: item[0].y))
    texts: list[Any] = []
    best_order, best_total = orders[0], math.inf
    for order in orders:
        for text in texts:
            text.remove()
        texts, total = attempt(order)
        if total < best_total:
            best_order, best_total = order, total
        if total == 0:
            break
    if total != best_total:
        for text in texts:
            text.remove()
        texts, total = attempt(best_order)
    crowded = total > 0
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
