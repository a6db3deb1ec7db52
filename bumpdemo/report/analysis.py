"""The report's analysis: aggregates, Pareto front, tessellation knees and the
findings' sentences, computed from the measured rows (the budget's from its shares).

Rows are looked up by the constants of :mod:`.cases` that define them (``Config.key``),
never by label text; a finding whose row is missing raises :class:`MissingRow`.
Nothing here renders, writes files or imports matplotlib.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from ..scene import Scene
from .cases import (
    BUDGET_GROUP,
    CUBE_GROUP,
    DIFFUSE_GROUP,
    DOT3,
    DOT3_COARSE,
    DOT3_EXPONENT_8,
    DOT3_GEFORCE256,
    DOT3_NAIVE_MIPS,
    DOT3_NO_CUBE,
    DOT3_NO_CUBE_COARSE,
    DOT3_NO_MIPS,
    EMBOSS,
    FAR,
    PERPIXEL,
    REFERENCE,
    SWEEP_GROUP,
    SWEEP_TECHNIQUES,
    TEXTURED,
    Config,
    tessellation_sweep,
)
from .measure import Measurement, Report
from .speed import speed_sentence

#: Techniques outside the Pareto front (docs/report/method.md).
NOT_ON_FRONT = frozenset({"reference", "wireframe"})
NOT_PLOTTED = frozenset({"wireframe"})
#: A technique has stopped being mesh-limited at the coarsest mesh within this
#: fraction of its finest mesh's RMSE (docs/report/method.md).
MESH_LIMITED = 0.05
#: A cube map is "enough" within this many levels of RMSE of the best one: against
#: the exact torus the mesh's faceting dominates, so a relative margin would hide it.
CUBE_ENOUGH = 0.05


# ---- aggregation ------------------------------------------------------------------------
def summarise(results: Sequence[Measurement]) -> list[Measurement]:
    """One aggregate (``view="all"``) per configuration, in the order first measured,
    front marked."""
    by_config: dict[tuple[object, ...], list[Measurement]] = {}
    for r in results:
        by_config.setdefault(r.config.key, []).append(r)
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
            and config.group != DIFFUSE_GROUP)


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


# ---- tessellation sweep -------------------------------------------------------------------
@dataclass(frozen=True)
class SweepLine:
    """One technique over the tessellation sweep, coarse to fine, and where it stops
    being mesh-limited: ``knee`` is None while it is still mesh-limited at the finest
    mesh (docs/report/method.md)."""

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


#: The keys of every tessellation-sweep configuration. Some are also main-table rows
#: (``perpixel mesh=64x32``, ``dot3 mesh=16x8``), measured once under the main group.
SWEEP_KEYS = frozenset(c.key for c in tessellation_sweep(quick=False))


def tessellation(summaries: Sequence[Measurement]) -> list[SweepLine]:
    """The sweep's lines, one per technique that has at least two meshes measured."""
    lines = []
    for technique in SWEEP_TECHNIQUES:
        pts = sorted((s for s in summaries if s.config.key in SWEEP_KEYS
                      and s.config.technique == technique),
                     key=lambda s: mesh(s)[0] * mesh(s)[1])
        if len(pts) < 2:
            continue
        finest = pts[-1].rmse
        knee = next(p for p in pts if p.rmse <= (1.0 + MESH_LIMITED) * finest)
        lines.append(SweepLine(technique, tuple(pts), None if knee is pts[-1] else knee))
    return lines


# ---- findings -----------------------------------------------------------------------------
class MissingRow(LookupError):
    """A finding asked for a row this report did not measure (a programming error: the
    plan in :mod:`.cases` no longer has a row a finding in this module names)."""


@dataclass(frozen=True)
class Rows:
    """One report's measured rows, looked up by the :class:`~.cases.Config` constants
    that define them (their ``key``), never by label text."""

    report: Report
    summaries: Sequence[Measurement]

    def __call__(self, config: Config, view: str = "all") -> Measurement:
        """``config``'s aggregate row, or its row on the view named ``view``."""
        pool = self.summaries if view == "all" else [
            r for r in self.report.results if r.view == view]
        found = next((m for m in pool if m.config.key == config.key), None)
        if found is None:
            raise MissingRow(
                f"the findings need the row {config.name!r} ({config.technique}: "
                f"{config.settings_text() or 'default settings'}) on view {view!r}, and "
                "this report has none: add it to the sweep in bumpdemo/report/cases.py, "
                "or drop the finding that names it in bumpdemo/report/analysis.py")
        return found

    def mse(self, config: Config) -> float:
        """``config``'s mean squared error: the mean over the views of each view's
        (RMSE²), the figure the error budget splits; MissingRow where a view lacks it."""
        views = [v.name for v in self.report.plan.views]
        return float(np.mean([self(config, view).rmse ** 2 for view in views]))

    def group(self, group: str) -> list[Measurement]:
        """The aggregate rows of the main table's axis ``group`` (at least two)."""
        found = [s for s in self.summaries if s.config.group == group]
        if len(found) < 2:
            raise MissingRow(f"the findings need at least two rows of the group {group!r}, "
                             f"and this report has {len(found)}: see the sweep in "
                             "bumpdemo/report/cases.py")
        return found


#: The findings, in the order report.md numbers them: every function marked @finding.
FINDINGS: list[Callable[[Rows], str]] = []


def finding(words: Callable[[Rows], str]) -> Callable[[Rows], str]:
    """Mark ``words`` (rows → one sentence) as a finding: it is appended to FINDINGS."""
    FINDINGS.append(words)
    return words


def _times(a: float, b: float) -> str:
    """'3.1× lower' style ratio text for a < b (or 'higher' for a > b)."""
    if a == b:
        return "equal"
    lo, hi = sorted((a, b))
    ratio = hi / lo if lo > 0 else math.inf
    return f"{ratio:.1f}× {'lower' if a < b else 'higher'}"


@finding
def techniques_finding(rows: Rows) -> str:
    """The techniques against the exact torus, and how much of dot3's error is the mesh's."""
    report = rows.report
    dot3, emboss, textured = rows(DOT3), rows(EMBOSS), rows(TEXTURED)
    perpixel = rows(PERPIXEL)
    rows(REFERENCE)  # the speed sentence quotes it: raises MissingRow, naming it
    return (
        f"Against the exact, ray-cast torus and averaged over {len(report.plan.views)} "
        f"views, GeForce3 Dot3 has {_times(dot3.rmse, emboss.rmse)} error than three-pass "
        f"emboss (RMSE {dot3.rmse:.1f} vs {emboss.rmse:.1f} 8-bit levels; textured without "
        f"bumps {textured.rmse:.1f}), but the exact formula per pixel on the same 64×32 "
        f"mesh (`perpixel`) already scores {perpixel.rmse:.2f}: its mean squared error is "
        f"{rows.mse(PERPIXEL) / rows.mse(DOT3):.0%} of Dot3's. "
        + speed_sentence(report, rows.summaries)  # the figures of README and docs/speed.md
    )


@finding
def cube_map_finding(rows: Rows) -> str:
    """How large a cube map has to be, and what no cube map costs."""
    cubes = sorted(rows.group(CUBE_GROUP), key=lambda s: s.config.settings["cube_size"])
    dot3, off = rows(DOT3), rows(DOT3_NO_CUBE)
    off_coarse, coarse = rows(DOT3_NO_CUBE_COARSE), rows(DOT3_COARSE)
    best = min(s.rmse for s in cubes)
    enough = next(s for s in cubes if s.rmse <= best + CUBE_ENOUGH)
    delta = off_coarse.rmse - coarse.rmse
    joint = "but" if abs(delta) > 2 * abs(off.rmse - dot3.rmse) else "and"
    return (f"A normalisation cube map of {enough.config.settings['cube_size']} texels "
            f"per face is within {CUBE_ENOUGH} levels of the best (RMSE "
            f"{enough.rmse:.2f} vs {best:.2f}; {cubes[0].config.settings['cube_size']} "
            f"texels: {cubes[0].rmse:.2f}), and replacing it by the interpolated, "
            f"unnormalised L changes RMSE by {off.rmse - dot3.rmse:+.2f} on the 64×32 "
            f"torus {joint} by {delta:+.2f} on a 16×8 one (RMSE {off_coarse.rmse:.2f} "
            f"vs {coarse.rmse:.2f}).")


@finding
def mipmap_finding(rows: Rows) -> str:
    """Signed vs naive mipmaps on the minified view, and what the GeForce 256 (its
    exponent in particular) costs."""
    signed, naive, none = (rows(c, FAR.name) for c in (DOT3, DOT3_NAIVE_MIPS, DOT3_NO_MIPS))
    dot3, gf256, n8 = rows(DOT3), rows(DOT3_GEFORCE256), rows(DOT3_EXPONENT_8)
    share = (n8.rmse - dot3.rmse) / (gf256.rmse - dot3.rmse) \
        if gf256.rmse > dot3.rmse else 0.0
    cause = (f"all of it: a GeForce3 held to exponent 8 scores {n8.rmse:.1f} too, so "
             "the exponent, not the three-pass arithmetic, is the difference"
             if share >= 0.95 else f"{max(share, 0.0):.0%} of the difference")
    return (f"On the far, minified torus the article's signed mipmaps give RMSE "
            f"{signed.rmse:.1f} against {naive.rmse:.1f} for naive colour-averaged ones "
            f"and {none.rmse:.1f} without mipmaps; the GeForce 256 profile scores RMSE "
            f"{gf256.rmse:.1f} against {dot3.rmse:.1f} for the GeForce3's single pass, and "
            f"its specular exponent 8 (instead of 32) explains {cause}.")


@finding
def sweep_finding(rows: Rows) -> str:
    """Where each technique stops being limited by the mesh."""
    lines = tessellation(rows.summaries)
    if not lines:
        raise MissingRow("the findings need the tessellation sweep (two meshes or more of "
                         "a technique of SWEEP_TECHNIQUES in bumpdemo/report/cases.py), "
                         "and this report has none")
    first, last = mesh_of(lines[0].points[0]), mesh_of(lines[0].points[-1])
    indicative = rows.report.plan.indicative  # a quick run's times: speed left out

    def knee(line: SweepLine) -> str:
        if line.knee is None:
            finest = line.points[-1]
            return (f"{line.technique} is still mesh-limited at {last} (its last "
                    f"refinement, from {mesh_of(line.points[-2])}, still lowered RMSE "
                    f"by {line.last_gain:.0%}, to {finest.rmse:.2f}"
                    + ("" if indicative else f" at {finest.frame_ms:.1f} ms")
                    + f"; {first}: {line.points[0].rmse:.1f})")
        return (f"{line.technique} stops at {mesh_of(line.knee)} (RMSE "
                f"{line.knee.rmse:.2f}"
                + ("" if indicative else f", {line.knee.frame_ms:.1f} ms")
                + f"; {first}: {line.points[0].rmse:.1f})")

    return (f"Over tori of {first} to {last} quads, refining the mesh helps each "
            f"technique until its error is within {MESH_LIMITED:.0%} of its {last} "
            f"error: " + ", ".join(knee(line) for line in lines) + ".")


def findings(report: Report, summaries: Sequence[Measurement]) -> list[str]:
    """One sentence per :data:`FINDINGS`, every number taken from this run; raises
    :class:`MissingRow`, naming it, where a row a finding names was not measured."""
    rows = Rows(report, summaries)
    return [words(rows) for words in FINDINGS]
