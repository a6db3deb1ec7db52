"""Measuring the stiff cases (:mod:`.stiff_cases`): per case and technique the frame, its
NaN count, its speckles and its error against the exact ``reference``, and whether what
must hold holds. The definitions are in docs/limits.md, "The stiff cases"; nothing here
words or writes the results (:mod:`.stiff_text` does).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from ..rendering import Renderer
from ..scene import Scene
from ..techniques import counterpart_scene, technique_names
from .measure import error_stats
from .stiff_cases import CASES, SPECKLE_LEVELS, StiffCase


@dataclass(frozen=True)
class Outcome:
    """One technique on one case: its frame and what was measured of it.

    ``rmse``, ``p99`` and ``max_error`` are against ``reference`` over the pixels either
    covers (None where not compared); ``rmse_bound`` and ``speckle_bound`` are the case's.
    """

    technique: str
    image: np.ndarray  # (h, w, 3) uint8, row 0 on top
    covered: int
    nans: int
    speckles: int
    rmse: float | None
    p99: float | None
    max_error: int | None
    rmse_bound: float | None
    speckle_bound: int

    def failures(self) -> list[str]:
        """What does not hold, one phrase each (empty: it passes)."""
        out = []
        if self.nans:
            out.append(f"{self.nans} NaN pixels")
        if self.speckles > self.speckle_bound:
            out.append(f"{self.speckles} speckles (allowed {self.speckle_bound})")
        if self.rmse_bound is not None and self.rmse is not None and self.rmse > self.rmse_bound:
            out.append(f"RMSE {self.rmse:.2f} > {self.rmse_bound:g}")
        if self.technique != "wireframe" and self.covered == 0 and self.nans == 0:
            out.append("drew nothing")
        return out

    @property
    def passed(self) -> bool:
        return not self.failures()


@dataclass(frozen=True)
class CaseResult:
    """A case's outcomes, one per technique in the registry's order, and its time."""

    case: StiffCase
    outcomes: tuple[Outcome, ...]
    seconds: float

    @property
    def passed(self) -> bool:
        return all(o.passed for o in self.outcomes)


def stiff_techniques() -> tuple[str, ...]:
    """The techniques the section draws: those registered for the report, read now."""
    return technique_names(where="in_report")


def speckle_mask(image: np.ndarray, covered: np.ndarray, levels: int = SPECKLE_LEVELS
                 ) -> np.ndarray:
    """Pixels whose 8 neighbours are all covered and whose brightest channel is more than
    ``levels`` below the second-darkest of theirs: a dark dot of one or two pixels inside
    the surface (a NaN written as black, a hole in the coverage, a collapsed
    normalisation), where a dark line has two dark neighbours. Border pixels never."""
    value = image.max(axis=-1).astype(np.int16)
    h, w = value.shape
    out = np.zeros((h, w), bool)
    if h < 3 or w < 3:
        return out
    top = np.iinfo(np.int16).max
    darkest = np.full((h - 2, w - 2), top, np.int16)
    second = darkest.copy()
    around = np.ones((h - 2, w - 2), bool)
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            if dy or dx:
                window = (slice(1 + dy, h - 1 + dy), slice(1 + dx, w - 1 + dx))
                second = np.minimum(second, np.maximum(darkest, value[window]))
                darkest = np.minimum(darkest, value[window])
                around &= covered[window]
    out[1:-1, 1:-1] = around & (value[1:-1, 1:-1] < second - levels)
    return out


class FloatTarget:
    """A float32 colour + depth framebuffer of one size: it keeps the NaN and infinity a
    technique writes, which an 8-bit target turns into some colour."""

    def __init__(self, renderer: Renderer, size: tuple[int, int]) -> None:
        ctx = renderer.ctx
        self.renderer, self.size = renderer, size
        self.color = ctx.texture(size, 4, dtype="f4")
        self.depth = ctx.depth_renderbuffer(size)
        self.fbo = ctx.framebuffer(color_attachments=[self.color], depth_attachment=self.depth)

    def nan_count(self, scene: Scene, technique: str) -> int:
        """Pixels where ``technique`` writes a colour or a depth that is not finite."""
        self.renderer.draw(scene, technique, self.fbo, self.size)
        rgba = np.frombuffer(self.fbo.read(components=4, dtype="f4", alignment=1),
                             np.float32)
        z = np.frombuffer(self.fbo.read(components=1, attachment=-1, dtype="f4",
                                        alignment=1), np.float32)
        if np.isfinite(rgba).all() and np.isfinite(z).all():
            return 0
        return int((~np.isfinite(rgba.reshape(-1, 4)).all(axis=1) | ~np.isfinite(z)).sum())

    def release(self) -> None:
        for obj in (self.fbo, self.color, self.depth):
            obj.release()


def measure_case(renderer: Renderer, case: StiffCase,
                 techniques: Sequence[str] | None = None) -> CaseResult:
    """Draw ``case`` with every technique and measure each (module docstring)."""
    started = time.perf_counter()
    names = tuple(stiff_techniques() if techniques is None else techniques)
    exact = renderer.render(case.scene, "reference", case.size)
    exact_covered = renderer.target.read_coverage()
    target = FloatTarget(renderer, case.size)
    outcomes = []
    # each technique's exact counterpart, by mode (the case's own scene draws its mode)
    truths = {case.scene.reference_mode: (exact, exact_covered)}
    try:
        for name in names:
            if name == "reference":
                image, covered = exact, exact_covered
            else:
                image = renderer.render(case.scene, name, case.size)
                covered = renderer.target.read_coverage()
            bound = case.rmse_bound(name)
            rmse = p99 = top = None
            if name != "reference" and bound is not None:
                exact_scene = counterpart_scene(case.scene, name)
                mode = exact_scene.reference_mode
                if mode not in truths:
                    truths[mode] = (renderer.render(exact_scene, "reference", case.size),
                                    renderer.target.read_coverage())
                truth, truth_covered = truths[mode]
                both = covered | truth_covered
                rmse, p99 = error_stats(truth, image, both)
                diff = np.abs(truth.astype(np.int16) - image.astype(np.int16))[both]
                top = int(diff.max()) if diff.size else 0
            speckles = 0 if name == "wireframe" else int(speckle_mask(image, covered).sum())
            outcomes.append(Outcome(name, image, int(covered.sum()),
                                    target.nan_count(case.scene, name), speckles, rmse, p99,
                                    top, bound, case.speckle_bound(name)))
    finally:
        target.release()
    return CaseResult(case, tuple(outcomes), time.perf_counter() - started)


CaseDone = Callable[[int, int, CaseResult], None]


def measure_stiff(renderer: Renderer, cases: Sequence[StiffCase] = CASES,
                  on_case: CaseDone | None = None) -> list[CaseResult]:
    """Every case measured in turn; ``on_case(index, count, result)`` after each."""
    results = []
    for k, case in enumerate(cases, 1):
        results.append(measure_case(renderer, case))
        if on_case is not None:
            on_case(k, len(cases), results[-1])
    return results
