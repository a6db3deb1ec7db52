"""The report's outputs: ``report.csv``, ``report.md``, three plots, ``findings.md``.

* **report.csv** — one row per (view, configuration), then one aggregate row per
  configuration with ``view = all``: errors are the *mean* over the views, the frame
  time the mean of the per-view medians, memory the largest. The ``settings``
  column spells out every scene setting (``key=value;...``) so a script can check
  what was measured; ``pareto`` is 1 on the aggregate rows on the Pareto front.
  Rows of every kind — the main sweep, the error budget's steps, the tessellation
  sweep — are the same record (:class:`~.measure.Measurement`); ``group`` tells them
  apart.
* **report.md** — the main table grouped by technique, Pareto rows in bold; the
  error budget per chain; the tessellation sweep; the per-view RMSE; how it was
  measured; the findings.
* **error_vs_time.png** — RMSE against frame time, one colour per technique, the
  Pareto front drawn; **error_budget.png** — the budget as stacked bars;
  **tessellation.png** — error against frame time over the tessellation sweep.
  They need matplotlib (``pip install 'bumpdemo[report]'``); without it the other
  files are still written.
* **findings.md** — sentences computed from the numbers (:func:`findings`).

The Pareto front is taken over the main table's *approximations* of the full look:
``reference`` (error 0 by definition — it is the target), ``wireframe`` (not a
shading method), the diffuse-target rows (measured against a diffuse-only
reference: an easier question) and the budget's intermediate steps (not
techniques a user picks) are left out of it. Wireframe is also left out of the
plot, whose error axis it would flatten; diffuse-target rows are drawn hollow. A
row is on the front when no other row is at least as fast *and* at least as
accurate (compared at the tables' precision), and strictly better in one. Frame
times vary from run to run, so the front may too; the error columns do not.

The budget's share of a step is the RMSE after it minus the RMSE before it (RMSE
does not add up exactly, and a step can lower the error: then its share is
negative, shown in the table and left out of the bars). The tessellation sweep marks,
per technique, the coarsest mesh whose RMSE is within :data:`MESH_LIMITED` (5 %) of
the finest mesh's: refining beyond it gains less than that, so the technique has
stopped being limited by the mesh there. When only the finest mesh itself qualifies
(its last refinement still lowered the error by more than 5 %), the sweep has not
shown where the mesh stops limiting: the technique is *still mesh-limited* at the
finest mesh, and nothing is marked as its knee (the RMSE columns are deterministic,
so the 5 % is a threshold on the gain, not a noise margin).
"""

from __future__ import annotations

import csv
import dataclasses
import io
import itertools
import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..files.outputs import write_files
from ..scene import Scene
from ..techniques import registry
from .cases import (
    BUDGET,
    BUDGET_GROUP,
    SWEEP_GROUP,
    SWEEP_TECHNIQUES,
    Chain,
    Config,
    Plan,
    tessellation_sweep,
)
from .measure import Measurement, Report

#: Techniques outside the Pareto front (see module docstring).
NOT_ON_FRONT = frozenset({"reference", "wireframe"})
NOT_PLOTTED = frozenset({"wireframe"})
#: The group of rows measured against a diffuse-only reference (specular off).
DIFFUSE_TARGET = "diffuse target"


def plot_colors() -> dict[str, str]:
    """Each technique's plot colour, from its registry entry (the shipped ones use
    colour-blind-safe Okabe–Ito hues)."""
    return {name: info.plot_color for name, info in registry().items()}


PLOT_NAME = "error_vs_time.png"
BUDGET_PLOT = "error_budget.png"
SWEEP_PLOT = "tessellation.png"
PLOT_HINT = (f"{PLOT_NAME}, {BUDGET_PLOT} and {SWEEP_PLOT} not written: matplotlib is "
             "not installed; pip install 'bumpdemo[report]' for the plots")
#: A technique has stopped being mesh-limited at the coarsest mesh within this
#: fraction of its finest mesh's RMSE (module docstring).
MESH_LIMITED = 0.05
#: A cube map is "enough" within this many levels of RMSE of the best one: against
#: the exact torus the mesh's faceting dominates, so a relative margin would hide it.
CUBE_ENOUGH = 0.05

CSV_COLUMNS = ("view", "technique", "setting", "group", "settings", "rmse", "p99", "flip",
               "covered_px", "frame_ms", "texture_bytes", "buffer_bytes", "gl_bytes",
               "pareto", "width", "height", "frames")


# ---- aggregation ------------------------------------------------------------------------
def summarise(results: Sequence[Measurement]) -> list[Measurement]:
    """One aggregate (``view="all"``) per configuration, in the order first measured,
    front marked."""
    by_config: dict[str, list[Measurement]] = {}
    for r in results:
        by_config.setdefault(r.config.name, []).append(r)
    rows = []
    for group in by_config.values():
        flips = [r.flip for r in group if r.flip is not None]
        rows.append(Measurement(
            view="all", config=group[0].config,
            rmse=float(np.mean([r.rmse for r in group])),
            p99=float(np.mean([r.p99 for r in group])),
            flip=float(np.mean(flips)) if len(flips) == len(group) else None,
            covered=sum(r.covered for r in group),
            frame_ms=float(np.mean([r.frame_ms for r in group])),
            texture_bytes=max(r.texture_bytes for r in group),
            buffer_bytes=max(r.buffer_bytes for r in group),
            frames=min(r.frames for r in group),
        ))
    eligible = [i for i, s in enumerate(rows) if on_front_eligible(s.config)]
    # Compared at the precision the tables show, so noise in the fourth digit of an
    # RMSE does not keep an otherwise dominated row on the front.
    front = pareto_front([(round(rows[i].frame_ms, 2), round(rows[i].rmse, 2))
                          for i in eligible])
    on_front = {eligible[k] for k in front}
    return [dataclasses.replace(s, pareto=i in on_front) for i, s in enumerate(rows)]


def on_front_eligible(config: Config) -> bool:
    """Whether a configuration competes for the Pareto front: an approximation of the
    full (diffuse + specular) target. Diffuse-target rows answer an easier question
    against another reference, so they are shown but never on the front."""
    return (config.technique not in NOT_ON_FRONT and in_main_table(config)
            and config.group != DIFFUSE_TARGET)


def in_main_table(config: Config) -> bool:
    """Rows of the main sweep (not only of the budget or the tessellation sweep)."""
    return config.group not in (BUDGET_GROUP, SWEEP_GROUP)


def pareto_front(points: Sequence[tuple[float, float]]) -> list[int]:
    """Indices of the points (cost, error) that no other point dominates (both lower)."""
    if not points:
        return []
    p = np.asarray(points, dtype=float)
    no_worse = (p[None, :, 0] <= p[:, None, 0]) & (p[None, :, 1] <= p[:, None, 1])
    better = (p[None, :, 0] < p[:, None, 0]) | (p[None, :, 1] < p[:, None, 1])
    dominated = (no_worse & better).any(axis=1)  # [i, j]: j dominates i
    return [int(i) for i in np.flatnonzero(~dominated)]


# ---- error budget and tessellation sweep -------------------------------------------------
@dataclass(frozen=True)
class BudgetStep:
    """One measured step of a budget chain: the aggregate after it, and its share."""

    source: str
    measured: Measurement
    share: float  # RMSE after this step − RMSE before it


def budget(summaries: Sequence[Measurement], chains: Sequence[Chain] = BUDGET
           ) -> list[tuple[Chain, list[BudgetStep]]]:
    """Every chain whose steps were all measured, with each step's share."""
    by_name = {s.config.name: s for s in summaries}
    out = []
    for chain in chains:
        if not all(step.config.name in by_name for step in chain.steps):
            continue
        steps, before = [], 0.0
        for step in chain.steps:
            m = by_name[step.config.name]
            steps.append(BudgetStep(step.source, m, m.rmse - before))
            before = m.rmse
        out.append((chain, steps))
    return out


@dataclass(frozen=True)
class SweepLine:
    """One technique over the tessellation sweep, coarse to fine, and where it stops
    being mesh-limited: ``knee`` is None while it is still mesh-limited at the finest
    mesh (module docstring)."""

    technique: str
    points: tuple[Measurement, ...]
    knee: Measurement | None

    @property
    def last_gain(self) -> float:
        """How much the last refinement lowered the RMSE, as a fraction (0.46: by 46 %)."""
        before, finest = self.points[-2].rmse, self.points[-1].rmse
        return 1.0 - finest / before if before > 0 else 0.0


def mesh(m: Measurement) -> tuple[int, int]:
    """(rings, sides) a configuration draws (the Scene default where it does not say)."""
    default = Scene()
    return (int(m.config.settings.get("rings", default.rings)),
            int(m.config.settings.get("sides", default.sides)))


def mesh_of(m: Measurement) -> str:
    rings, sides = mesh(m)
    return f"{rings}×{sides}"


#: The names of every tessellation-sweep configuration. Some are also main-table rows
#: (``perpixel mesh=64x32``, ``dot3 mesh=16x8``), measured once under the main group.
SWEEP_NAMES = frozenset(c.name for c in tessellation_sweep(quick=False))


def tessellation(summaries: Sequence[Measurement]) -> list[SweepLine]:
    """The sweep's lines, one per technique that has at least two meshes measured."""
    lines = []
    for technique in SWEEP_TECHNIQUES:
        pts = sorted((s for s in summaries if s.config.name in SWEEP_NAMES
                      and s.config.technique == technique),
                     key=lambda s: mesh(s)[0] * mesh(s)[1])
        if len(pts) < 2:
            continue
        finest = pts[-1].rmse
        knee = next(p for p in pts if p.rmse <= (1.0 + MESH_LIMITED) * finest)
        lines.append(SweepLine(technique, tuple(pts), None if knee is pts[-1] else knee))
    return lines


# ---- CSV ----------------------------------------------------------------------------------
def _num(value: float | None, digits: int) -> str:
    return "" if value is None else f"{value:.{digits}f}"


def csv_text(report: Report, summaries: Sequence[Measurement]) -> str:
    """The CSV (see the module docstring for its two kinds of row)."""
    w, h = report.plan.size
    buf = io.StringIO()
    out = csv.writer(buf, lineterminator="\n")
    out.writerow(CSV_COLUMNS)

    def row(m: Measurement, pareto: str) -> list[object]:
        c = m.config
        return [m.view, c.technique, c.label, c.group, c.settings_text(), _num(m.rmse, 4),
                _num(m.p99, 2), _num(m.flip, 5), m.covered, _num(m.frame_ms, 4),
                m.texture_bytes, m.buffer_bytes, m.gl_bytes, pareto, w, h,
                m.frames or report.plan.frames]

    for r in report.results:
        out.writerow(row(r, ""))
    for s in summaries:
        out.writerow(row(s, str(int(s.pareto))))
    return buf.getvalue()


# ---- findings -----------------------------------------------------------------------------
def _find(summaries: Iterable[Measurement], technique: str, label: str) -> Measurement | None:
    return next((s for s in summaries if s.config.technique == technique
                 and s.config.label == label), None)


def _times(a: float, b: float) -> str:
    """'3.1× lower' style ratio text for a < b (or 'higher' for a > b)."""
    if a == b:
        return "equal"
    lo, hi = sorted((a, b))
    ratio = hi / lo if lo > 0 else math.inf
    return f"{ratio:.1f}× {'lower' if a < b else 'higher'}"


def findings(report: Report, summaries: Sequence[Measurement]) -> list[str]:
    """Five sentences, every number taken from this run (fewer if a row is missing).

    1. the techniques against the exact torus, and how much of dot3's error is the
    mesh's; 2. how large a cube map has to be, and what no cube map costs; 3. signed
    vs naive mipmaps on the minified view, and what the GeForce 256 (its exponent in
    particular) costs; 4. the error budgets; 5. where each technique stops being
    limited by the mesh.
    """
    out: list[str] = []
    n_views = len(report.plan.views)
    dot3, emboss = _find(summaries, "dot3", "cube=64"), _find(summaries, "emboss", "k=0.01")
    textured, ref = _find(summaries, "textured", "no bumps"), _find(summaries, "reference",
                                                                    "self")
    perpixel = _find(summaries, "perpixel", "mesh=64x32")
    if dot3 and emboss and textured and ref and perpixel:
        out.append(
            f"Against the exact, ray-cast torus and averaged over {n_views} views, GeForce3 "
            f"Dot3 has {_times(dot3.rmse, emboss.rmse)} error than three-pass emboss (RMSE "
            f"{dot3.rmse:.1f} vs {emboss.rmse:.1f} 8-bit levels; textured without bumps "
            f"{textured.rmse:.1f}), but the exact formula per pixel on the same 64×32 mesh "
            f"(`perpixel`) already scores {perpixel.rmse:.2f}: the mesh's faceting is "
            f"{perpixel.rmse / dot3.rmse:.0%} of Dot3's error. Frame times: Dot3 "
            f"{dot3.frame_ms:.1f}, emboss {emboss.frame_ms:.1f}, perpixel "
            f"{perpixel.frame_ms:.1f} ms, the ray-cast reference {ref.frame_ms:.1f} ms on "
            f"{report.machine.get('gl_renderer', 'this GL')}."
        )
    cubes = sorted((s for s in summaries if s.config.group == "cube map size"),
                   key=lambda s: s.config.settings["cube_size"])
    off = _find(summaries, "dot3", "cube=off")
    off_coarse, coarse = (_find(summaries, "dot3", "cube=off mesh=16x8"),
                          _find(summaries, "dot3", "mesh=16x8"))
    if len(cubes) >= 2 and off and dot3:
        best = min(s.rmse for s in cubes)
        enough = next(s for s in cubes if s.rmse <= best + CUBE_ENOUGH)
        text = (f"A normalisation cube map of {enough.config.settings['cube_size']} texels "
                f"per face is within {CUBE_ENOUGH} levels of the best (RMSE "
                f"{enough.rmse:.2f} vs {best:.2f}; {cubes[0].config.settings['cube_size']} "
                f"texels: {cubes[0].rmse:.2f}), and replacing it by the interpolated, "
                f"unnormalised L changes RMSE by {off.rmse - dot3.rmse:+.2f} on the 64×32 "
                "torus")
        if off_coarse and coarse:
            delta = off_coarse.rmse - coarse.rmse
            joint = "but" if abs(delta) > 2 * abs(off.rmse - dot3.rmse) else "and"
            text += (f" {joint} by {delta:+.2f} on a 16×8 one (RMSE {off_coarse.rmse:.2f} "
                     f"vs {coarse.rmse:.2f})")
        out.append(text + ".")
    far = {r.config.name: r for r in report.results if r.view == "far"}
    signed, naive, none = (far.get(f"dot3 {x}") for x in ("cube=64", "mip=naive", "mip=none"))
    gf256, n8 = _find(summaries, "dot3", "geforce256"), _find(summaries, "dot3", "geforce3 n=8")
    if signed and naive and gf256 and n8 and dot3:
        none_text = f" and {none.rmse:.1f} without mipmaps" if none else ""
        share = (n8.rmse - dot3.rmse) / (gf256.rmse - dot3.rmse) \
            if gf256.rmse > dot3.rmse else 0.0
        cause = (f"all of it: a GeForce3 held to exponent 8 scores {n8.rmse:.1f} too, so "
                 "the exponent, not the three-pass arithmetic, is the difference"
                 if share >= 0.95 else f"{max(share, 0.0):.0%} of the difference")
        out.append(
            f"On the far, minified torus the article's signed mipmaps give RMSE "
            f"{signed.rmse:.1f} against {naive.rmse:.1f} for naive colour-averaged ones"
            f"{none_text}; the GeForce 256 profile scores RMSE {gf256.rmse:.1f} against "
            f"{dot3.rmse:.1f} for the GeForce3's single pass, and its specular exponent 8 "
            f"(instead of 32) explains {cause}."
        )
    chains = {chain.name: steps for chain, steps in budget(summaries)}
    parts = []
    for name in ("dot3 GeForce3", "emboss"):
        steps = chains.get(name)
        if steps:
            shares = ", ".join(f"{st.source} {st.share:+.2f}" for st in steps)
            parts.append(f"{name} (RMSE {steps[-1].measured.rmse:.2f}): {shares}")
    if parts:
        out.append("Error budget, each approximation switched on in turn and measured: "
                   + "; ".join(parts) + ".")
    lines = tessellation(summaries)
    if lines:
        first, last = mesh_of(lines[0].points[0]), mesh_of(lines[0].points[-1])

        def knee(line: SweepLine) -> str:
            if line.knee is None:
                finest = line.points[-1]
                return (f"{line.technique} is still mesh-limited at {last} (its last "
                        f"refinement, from {mesh_of(line.points[-2])}, still lowered RMSE "
                        f"by {line.last_gain:.0%}, to {finest.rmse:.2f} at "
                        f"{finest.frame_ms:.1f} ms; {first}: {line.points[0].rmse:.1f})")
            return (f"{line.technique} stops at {mesh_of(line.knee)} (RMSE "
                    f"{line.knee.rmse:.2f}, {line.knee.frame_ms:.1f} ms; {first}: "
                    f"{line.points[0].rmse:.1f})")

        out.append(f"Over tori of {first} to {last} quads, refining the mesh helps each "
                   f"technique until its error is within {MESH_LIMITED:.0%} of its {last} "
                   f"error: " + ", ".join(knee(line) for line in lines) + ".")
    return out


# ---- Markdown --------------------------------------------------------------------------------
def _mib(n: int) -> str:
    return f"{n / 2**20:.2f}"


def _software(machine: dict[str, str]) -> bool:
    renderer = machine.get("gl_renderer", "").lower()
    return any(name in renderer for name in ("llvmpipe", "softpipe", "swrast", "lavapipe"))


def markdown_text(report: Report, summaries: Sequence[Measurement], command: str,
                  sentences: Sequence[str], plot: bool = False) -> str:
    """The readable report (see the module docstring); ``plot``: link the PNG."""
    plan, m = report.plan, report.machine
    has_flip = any(s.flip is not None for s in summaries)
    lines = [
        "# bumpdemo report: error against time",
        "",
        f"Generated by `{command}`: {len(plan.configs)} configurations × "
        f"{len(plan.views)} views at {plan.size[0]}×{plan.size[1]}, frame time the median "
        f"of {timing_text(plan)}.",
        "",
        f"Machine: {m['platform']}, {m['cpu_count']} CPUs ({m['cpu']}), Python "
        f"{m['python']}; GL: {m['gl_renderer']}, {m['gl_version']}. "
        + ("A software rasteriser, running" if _software(m) else "The GPU runs")
        + " the register combiners as generated GLSL: the times rank the techniques on "
        "this machine, not on 2001 hardware.",
        "",
        *([f"![error against frame time]({PLOT_NAME})", ""] if plot else []),
        "## Findings",
        "",
        *[f"{i}. {s}" for i, s in enumerate(sentences, start=1)],
        "",
        "## All configurations (mean over the views)",
        "",
        "Error in 8-bit levels against `reference` rendered with the same settings; "
        "**bold** rows are Pareto-optimal (no other approximation of the full look is "
        "both faster and more accurate; diffuse-target rows, measured against a "
        "diffuse-only reference, are never on the front). × ref time: frame time "
        "relative to the exact reference in the same run, steadier than the absolute "
        "times when the machine is busy. GL memory: the textures and buffers the "
        "technique reads.",
        "",
    ]
    ref = next((s for s in summaries if s.config.technique == "reference"), None)
    header = ["setting", "axis", "RMSE", "P99", *(["FLIP"] if has_flip else []),
              "ms/frame", *(["× ref time"] if ref else []), "GL MiB"]
    main = [s for s in summaries if in_main_table(s.config)]
    order: list[str] = []
    for s in main:
        if s.config.technique not in order:
            order.append(s.config.technique)
    for technique in order:
        lines += [f"### {technique}", "", "| " + " | ".join(header) + " |",
                  "|" + "|".join(["---"] * 2 + ["---:"] * (len(header) - 2)) + "|"]
        for s in (s for s in main if s.config.technique == technique):
            cells = [s.config.label, s.config.group, f"{s.rmse:.2f}", f"{s.p99:.1f}",
                     *([f"{s.flip:.4f}" if s.flip is not None else ""] if has_flip else []),
                     f"{s.frame_ms:.2f}",
                     *([f"{s.frame_ms / ref.frame_ms:.2f}"] if ref else []), _mib(s.gl_bytes)]
            if s.pareto:
                cells = [f"**{c}**" for c in cells]
            lines.append("| " + " | ".join(cells) + " |")
        lines.append("")
    lines += budget_markdown(summaries, plot=plot)
    lines += sweep_markdown(summaries, plot=plot)
    view_names = [v.name for v in plan.views]
    per_view = {(r.config.name, r.view): r for r in report.results}
    lines += ["## RMSE per view", "",
              "| configuration | " + " | ".join(view_names) + " |",
              "|---|" + "---:|" * len(view_names)]
    for s in main:
        lines.append(f"| {s.config.name} | " + " | ".join(
            f"{per_view[(s.config.name, v)].rmse:.2f}" for v in view_names) + " |")
    lines += [
        "", "## Views", "",
        *[f"- `{v.name}`: {v.description}" for v in plan.views],
        "", "## How it was measured", "",
        "- Reference: the `reference` technique — the analytic torus ray-cast per pixel, "
        "the article's formula in float at the exact hit — on the same scene (the same "
        "specular on/off; it does not read the tessellation), so every error includes "
        "the mesh's faceting and polygonal silhouette. Shininess 32: the "
        "GeForce3 profile reaches it exactly, the GeForce 256's two stages stop at 8. "
        "`geforce3 n=8` asks the GeForce3 for exponent 8 against the 32 target.",
        "- Covered pixels: where either picture has depth < 1. RMSE over their "
        "channels; P99: the 99th percentile of each pixel's largest channel error."
        + (" FLIP: mean over covered pixels (flip_evaluator)." if has_flip else ""),
        "- Time: median wall time per frame, draw to `ctx.finish()`, the frames collected "
        "in rounds over the whole sweep so that a busy phase of the machine hits every "
        "configuration alike; a case's first frame (its error's capture) and the first "
        "of each later round are not timed, so resource building and shader compilation "
        "are excluded. Per-frame Python work (matrices, uniforms) is included. The CSV's "
        "`frames` column says how many frames each median took.",
        "- Memory: logical bytes of the textures (× full mip chain where mipmapped, × 6 "
        "for cube maps) and buffers the technique reads; framebuffer not counted.",
        "- `report.csv` has every number; rows with `view = all` are these means.",
        "",
    ]
    return "\n".join(lines)


def timing_text(plan: Plan) -> str:
    """How many frames each time is the median of, and the rule that chose it."""
    if plan.first_frames >= plan.frames:
        return (f"{plan.frames} frames collected in {plan.rounds} round"
                f"{'s' if plan.rounds > 1 else ''} over the sweep")
    return (f"{plan.first_frames} to {plan.frames} frames per case, collected in up to "
            f"{plan.rounds} rounds over the sweep: each case is timed until the "
            f"{100 * plan.confidence:g} % confidence interval of its median (order "
            f"statistics) is within ±{100 * plan.tolerance:g} % of it, or {plan.frames} "
            f"frames, or {plan.case_seconds:g} s of timed frames after the first "
            f"{plan.first_frames}")


def budget_markdown(summaries: Sequence[Measurement], plot: bool) -> list[str]:
    """The error budget section: one table per chain."""
    chains = budget(summaries)
    if not chains:
        return []
    lines = ["## Error budget", "",
             "Each chain starts at the exact picture (error 0) and switches on one more "
             "approximation per step, in this fixed order; every step is rendered and "
             "measured (RMSE, mean over the views, against `reference`). Share: the RMSE "
             "after the step minus the RMSE before it. `step:*` rows are the report's "
             "intermediate techniques (`bumpdemo/report/stages.py`).", ""]
    if plot:
        lines += [f"![error budget]({BUDGET_PLOT})", ""]
    for chain, steps in chains:
        lines += [f"### {chain.name}", "", "| step | approximation switched on | measured as "
                  "| RMSE after | share |", "|---:|---|---|---:|---:|"]
        for k, st in enumerate(steps, start=1):
            lines.append(f"| {k} | {st.source} | `{st.measured.config.name}` | "
                         f"{st.measured.rmse:.2f} | {st.share:+.2f} |")
        lines.append("")
    return lines


def sweep_markdown(summaries: Sequence[Measurement], plot: bool) -> list[str]:
    """The tessellation sweep section: RMSE and frame time per mesh and technique."""
    lines_ = tessellation(summaries)
    if not lines_:
        return []
    out = ["## Tessellation sweep", "",
           f"RMSE against `reference` and ms per frame (means over the views); **bold**: "
           f"the coarsest mesh within {MESH_LIMITED:.0%} of the technique's finest-mesh "
           "error, where it stops being limited by the mesh. A technique with no bold "
           f"mesh is still mesh-limited at the finest one: its last refinement still "
           f"lowered the error by more than {MESH_LIMITED:.0%}.", ""]
    if plot:
        out += [f"![error against frame time over the tessellation sweep]({SWEEP_PLOT})", ""]
    out += ["| mesh | " + " | ".join(f"{line.technique} RMSE | {line.technique} ms"
                                      for line in lines_) + " |",
            "|---|" + "---:|---:|" * len(lines_)]
    meshes = sorted({mesh(p) for line in lines_ for p in line.points},
                    key=lambda m: m[0] * m[1])
    for m in meshes:
        cells = [f"{m[0]}×{m[1]}"]
        for line in lines_:
            pt = next((p for p in line.points if mesh(p) == m), None)
            if pt is None:
                cells += ["", ""]
                continue
            mark = "**" if pt is line.knee else ""
            cells += [f"{mark}{pt.rmse:.2f}{mark}", f"{pt.frame_ms:.2f}"]
        out.append("| " + " | ".join(cells) + " |")
    return out + [""]


# ---- plot ------------------------------------------------------------------------------------
def _pyplot() -> Any:
    """matplotlib's pyplot on the Agg backend, or None without matplotlib."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        from matplotlib import pyplot as plt
    except ImportError:
        return None
    return plt


def prepare_plots() -> None:
    """Import matplotlib and draw a throwaway figure with the report's kinds of parts (log
    axis, markers, text, legend), so that its figures start warm: the font cache read,
    Agg and the text layout set up. :mod:`.plot_workers` runs it at idle priority while
    frames are timed; what it leaves (caches of fonts and text sizes) changes no pixel."""
    plt = _pyplot()
    if plt is None:
        return
    fig, ax = plt.subplots(figsize=(3, 2), dpi=110)
    try:
        ax.plot([1, 10], [2, 20], marker="o", label="warm")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.annotate("warm", (1, 2), xytext=(4, 4), textcoords="offset points")
        ax.set_title("warm")
        ax.legend()
        fig.tight_layout()
        _png(fig)
    finally:
        plt.close(fig)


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


def budget_png(summaries: Sequence[Measurement], title: str) -> bytes | None:
    """The error budget as PNG bytes (:func:`budget_figure`)."""
    return _figure_png(budget_figure, summaries, title)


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
    (dx, dy) for dy in (15, -15, 25, -25, 35, -35, 45, -45, 55, -55, 65, -65)
    for dx in (5, -5, 30, -30)]


def place_labels(fig: Any, ax: Any, labels: Sequence[PlotLabel],
                 soft: Sequence[tuple[float, float]] = (), _moved: bool = False) -> list[Any]:
    """Annotate each label's point at the first offset whose text stays inside the axes
    and overlaps no earlier label, no labelled point and not the legend; given a choice,
    also clear of ``soft`` (data points of lines, sampled: better not covered, but not
    forbidden). Returns the annotations. If some label finds no such offset (measured
    times can crowd a corner), the legend moves out to the right of the axes and every
    label is placed again; only then is the offset overlapping least taken. ``fig`` must
    be laid out already (``fig.tight_layout()``): the labels are measured where it is."""
    from matplotlib.text import Text
    from matplotlib.transforms import Bbox

    # The figure is laid out (``tight_layout``, which the callers run first, fixed the
    # limits and transforms): extents need only a renderer, not another draw (0.15 s).
    renderer = fig.canvas.get_renderer()
    inside = ax.get_window_extent(renderer).padded(-2)
    centres = ax.transData.transform([(lab.x, lab.y) for lab in labels]) if labels else []
    hard = [Bbox.from_extents(x - 4, y - 4, x + 4, y + 4) for x, y in centres]
    legend = ax.get_legend()  # at a fixed corner: "best" could move it on a redraw
    if legend is not None:
        hard.append(legend.get_window_extent(renderer))
    soft_boxes = [Bbox.from_extents(x - 2, y - 2, x + 2, y + 2)
                  for x, y in (ax.transData.transform(list(soft)) if soft else [])]

    def area(a: Any, b: Any) -> float:
        w = min(a.x1, b.x1) - max(a.x0, b.x0)
        h = min(a.y1, b.y1) - max(a.y0, b.y0)
        return max(w, 0.0) * max(h, 0.0)

    placed, crowded = [], False
    order = sorted(range(len(labels)), key=lambda i: (labels[i].x, -labels[i].y))
    for i in order:
        lab = labels[i]
        best: tuple[float, Any, Any] | None = None
        for dx, dy in _LABEL_OFFSETS:
            text = ax.annotate(
                lab.text, (lab.x, lab.y), xytext=(dx, dy), textcoords="offset points",
                fontsize=6.5, color="#222222", ha="left" if dx > 0 else "right",
                va="center", fontweight="bold" if lab.bold else "normal", zorder=5,
                arrowprops=({"arrowstyle": "-", "color": "#999999", "linewidth": 0.5,
                             "shrinkA": 0, "shrinkB": 3} if abs(dy) > 10 else None))
            text.update_positions(renderer)
            # The text's own box: Annotation's includes the leader line to the point.
            box = Text.get_window_extent(text, renderer).expanded(1.0, 1.15)
            outside = 0.0 if inside.containsx(box.x0) and inside.containsx(box.x1) \
                and inside.containsy(box.y0) and inside.containsy(box.y1) else 1e6
            clash = outside + sum(area(box, b) for b in hard)
            clear = clash == 0 and not any(box.overlaps(b) for b in soft_boxes)
            if best is None or clash < best[0] or clear:
                if best is not None:
                    best[1].remove()
                best = (clash, text, box)
            else:
                text.remove()
            if clear:
                break
        assert best is not None
        hard.append(best[2])
        placed.append(best[1])
        crowded = crowded or best[0] > 0
    if crowded and legend is not None and not _moved:
        for text in placed:
            text.remove()
        _legend_outside(ax, legend)
        fig.tight_layout()
        return place_labels(fig, ax, labels, soft, _moved=True)
    return placed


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
    its frame time; wireframe is left out (see the module docstring). Labels are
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
        full = [s for s in pts if s.config.group != DIFFUSE_TARGET]
        diffuse = [s for s in pts if s.config.group == DIFFUSE_TARGET]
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
    place_labels(fig, ax, [PlotLabel(s.frame_ms, s.rmse, s.config.label, s.pareto)
                           for s in shown])
    return fig


def budget_figure(plt: Any, summaries: Sequence[Measurement], title: str) -> Any:
    """The error budget as horizontal stacked bars (None without a complete chain).
    Negative shares are left out of the bars (module docstring); each bar ends at its
    technique's RMSE, written beside it, inside the axes (the axis is widened to fit)."""
    chains = budget(summaries)
    if not chains:
        return None
    sources = list(dict.fromkeys(st.source for _, steps in chains for st in steps))
    palette = plt.get_cmap("tab20").colors  # 20 distinct colours, one per source
    colors = {src: palette[k % len(palette)] for k, src in enumerate(sources)}
    rows = -(-len(sources) // 3)  # legend rows below the axes
    fig, ax = plt.subplots(figsize=(9.5, 1.5 + 0.6 * len(chains) + 0.2 * rows), dpi=110)
    totals = []
    for row, (_, steps) in enumerate(reversed(chains)):
        left = 0.0
        for st in steps:
            if st.share > 0:
                ax.barh(row, st.share, left=left, color=colors[st.source],
                        edgecolor="white", linewidth=0.6)
                left += st.share
        totals.append(ax.text(left, row, f" {steps[-1].measured.rmse:.2f}", va="center",
                              fontsize=8))
    ax.set_yticks(range(len(chains)), [c.name for c, _ in reversed(chains)], fontsize=8)
    from matplotlib.patches import Patch

    handles = [Patch(color=colors[src], label=src) for src in sources]
    ax.set_xlabel("RMSE against the exact reference, 8-bit levels (mean over views); "
                  "segment = the step's share")
    ax.set_title(title, fontsize=10)
    legend = fig.legend(handles=handles, fontsize=7, ncol=3, loc="lower center",
                        bbox_to_anchor=(0.5, 0.01), frameon=False)
    ax.grid(True, axis="x", color="#e4e4e4", linewidth=0.5)
    ax.set_xlim(0, None)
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


# ---- writing ------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Written:
    """What :func:`write_report` wrote, and the findings it computed."""

    paths: tuple[Path, ...]
    findings: tuple[str, ...]
    plot_missing: bool


#: Every file the report may write into its folder (checked before measuring).
REPORT_FILES = ("report.csv", "report.md", "findings.md", PLOT_NAME, BUDGET_PLOT, SWEEP_PLOT)


def plot_jobs(report: Report) -> list[tuple[str, Any, tuple[Any, ...]]]:
    """The report's plots as (file name, drawing function, arguments): the error-vs-time
    scatter first, then the budget and the sweep (:mod:`.plot_workers` draws them)."""
    summaries = summarise(report.results)
    w, h = report.plan.size
    where = f"{w}×{h}, {report.machine.get('gl_renderer', '')}"
    return [(PLOT_NAME, plot_png, (summaries, f"bumpdemo: error vs frame time ({where})")),
            (BUDGET_PLOT, budget_png, (summaries, f"bumpdemo: error budget ({where})")),
            (SWEEP_PLOT, sweep_png, (summaries, f"bumpdemo: tessellation sweep ({where})"))]


def report_files(report: Report, command: str,
                 plots: Mapping[str, bytes | None] | None = None
                 ) -> tuple[dict[str, bytes], tuple[str, ...], bool]:
    """Every output's name and bytes, the findings, and whether the plot is missing.

    ``plots``: the PNGs of :func:`plot_jobs`, drawn elsewhere (None: drawn now). Without
    the error-vs-time plot (no matplotlib) no plot is written.
    """
    summaries = summarise(report.results)
    sentences = findings(report, summaries)
    if plots is None:
        plots = {name: draw(*args) for name, draw, args in plot_jobs(report)}
    png = plots.get(PLOT_NAME)
    files = {
        "report.csv": csv_text(report, summaries).encode(),
        "report.md": markdown_text(report, summaries, command, sentences,
                                   plot=png is not None).encode(),
        "findings.md": ("\n\n".join(sentences) + "\n").encode(),
    }
    if png is not None:
        files[PLOT_NAME] = png
        for name in (BUDGET_PLOT, SWEEP_PLOT):
            data = plots.get(name)
            if data is not None:
                files[name] = data
    return files, tuple(sentences), png is None


def write_report(report: Report, out_dir: Path, command: str) -> Written:
    """Write every output into ``out_dir`` (created if missing), all or nothing: each
    file is written aside and they are swapped in together (:func:`write_files`)."""
    files, sentences, plot_missing = report_files(report, command)
    paths = write_files({out_dir / name: data for name, data in files.items()},
                        make_folders=[out_dir])
    return Written(tuple(paths), sentences, plot_missing)
