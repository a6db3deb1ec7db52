"""The viewer's difference view (D) and split view (W), drawn on the GPU.

Both draw the technique and ``reference`` offscreen, each with a depth texture, then
one full-screen pass composes the heat map (equal to :func:`bumpdemo.compare.heat_map`
bit for bit, over the covered pixels) or the split picture. Screenshots are the
composed picture, without HUD, colour bar or divider (:class:`DiffView`).
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import moderngl
import numpy as np

from ..compare import UNCOVERED, Stats, color_bar, heat_lut, measure
from ..gl.programs import load_program
from ..gl.target import OffscreenTarget
from ..rendering import Renderer
from ..scene import Scene
from ..techniques import counterpart_scene
from .controls import COMPARE_MODES
from .hud import FONT_SIZE, TexturedQuad

REFERENCE = "reference"
#: Seconds between two read-backs for the HUD's figures while the picture changes.
STATS_INTERVAL = 0.25
#: How close (framebuffer pixels) a left press must be to the divider to grab it.
GRAB_PIXELS = 6
DIVIDER_COLOR = (255, 214, 120, 255)  # the HUD's accent
Rect = tuple[int, int, int, int]


@dataclass(frozen=True)
class Figures:
    """The HUD's figures and what they were measured on."""

    technique: str
    stats: Stats
    size: tuple[int, int]


def divider_column(divider: float, width: int) -> int:
    """The first frame column (0..width) that shows the reference, for a divider at
    ``divider`` (0..1 of the frame's width)."""
    return min(max(round(divider * width), 0), width)


def divider_at(x: float, view: Rect) -> float:
    """The divider (0..1) for framebuffer x ``x`` over the frame drawn at ``view``."""
    return min(max((x - view[0]) / max(view[2], 1), 0.0), 1.0)


def divider_screen_x(divider: float, view: Rect, frame_width: int) -> float:
    """Where the divider is drawn in the window (framebuffer x), for a frame of
    ``frame_width`` columns stretched over ``view``."""
    column = divider_column(divider, frame_width)
    return view[0] + column * view[2] / max(frame_width, 1)


def figures_line(figures: Figures | None) -> str:
    """The live error figures (8-bit levels), or that they are being measured."""
    if figures is None:
        return "measuring ..."
    s = figures.stats
    return f"RMSE {s.rmse:.2f}   p99 {s.p99}   max {s.max}"


def mode_lines(mode: str, figures: Figures | None) -> tuple[str, ...]:
    """The HUD line a compare mode adds (none when off)."""
    if mode == "diff":
        return (f"heat map vs reference:  {figures_line(figures)}",)
    if mode == "split":
        return (f"split | reference:  {figures_line(figures)}",)
    return ()


def diff_command(command: str) -> str:
    """A ``bumpdemo shot`` command line turned into its ``--diff reference`` one."""
    line, sep, comment = command.partition("  # ")
    return f"{line} --diff {REFERENCE}{sep}{comment}"


class DiffView:
    """The two frames, the compositing pass, the colour bar and the live figures.

    The reference frame is redrawn only when the scene or the size changes; the HUD's
    figures are :func:`bumpdemo.compare.measure` of the frames read back, at most every
    :data:`STATS_INTERVAL` seconds (a read-back stalls the pipeline). The frame targets
    exist only while a mode is on; the program and the two small textures are made on
    first use and kept.
    """

    def __init__(self, ctx: moderngl.Context, quad: TexturedQuad) -> None:
        self.ctx = ctx
        self.quad = quad
        self.actual = OffscreenTarget(ctx, depth="texture")
        self.expected = OffscreenTarget(ctx, depth="texture")
        self.composed = OffscreenTarget(ctx, depth=None)
        self.program: moderngl.Program | None = None
        self.vao: moderngl.VertexArray | None = None
        self.lut: moderngl.Texture | None = None
        self.solid: moderngl.Texture | None = None  # 1×1, the divider line
        self.bar: moderngl.Texture | None = None
        self._bar_key: tuple[int, int] | None = None
        self.figures: Figures | None = None
        self._figures_key: tuple | None = None
        self._figures_time = -1e9
        self.pending = False  # the picture changed since the figures were measured
        #: The scene (by identity: Scene values are frozen) and size the reference frame
        #: shows; the ray-cast reference is the dear frame, redrawn only when they change.
        self._expected_for: tuple[Scene, tuple[int, int], str] | None = None
        #: Read-backs done (tests and the interactive-speed check read it).
        self.measurements = 0

    # ---- GL objects -----------------------------------------------------------------
    def _ensure_program(self) -> None:
        if self.program is not None:
            return
        self.program = load_program(self.ctx, "hud/quad.vert", "diffview/compose.frag")
        self.vao = self.ctx.vertex_array(self.program, [])
        for unit, name in enumerate(("u_actual", "u_expected", "u_actual_depth",
                                     "u_expected_depth", "u_lut")):
            self.program[name].value = unit
        self.program["u_uncovered"].value = tuple(c / 255 for c in UNCOVERED)
        lut = np.ascontiguousarray(heat_lut()[None])  # (1, 256, 3)
        self.lut = self.ctx.texture((256, 1), 3, lut.tobytes(), alignment=1)
        self.lut.filter = moderngl.NEAREST, moderngl.NEAREST
        self.solid = self.ctx.texture((1, 1), 4, bytes(DIVIDER_COLOR))

    def release_frames(self) -> None:
        """Free the three frame targets (both modes off); program and LUT are kept."""
        for target in (self.actual, self.expected, self.composed):
            target.release()
        self.figures, self._figures_key = None, None
        self.pending = False
        self._expected_for = None

    def release(self) -> None:
        self.release_frames()
        for obj in (self.vao, self.program, self.lut, self.solid, self.bar):
            if obj is not None:
                obj.release()
        self.vao = self.program = self.lut = self.solid = self.bar = None
        self._bar_key = None

    # ---- frames ---------------------------------------------------------------------
    def render(self, renderer: Renderer, scene: Scene, technique: str, mode: str,
               divider: float, size: tuple[int, int]) -> moderngl.Texture:
        """Draw both frames and compose them (``mode`` "diff" or "split"); the composed
        colour texture (GL row order)."""
        self._ensure_program()
        assert self.program is not None and self.vao is not None and self.lut is not None
        renderer.draw(scene, technique, self.actual.ensure(size), size)
        fresh = self._expected_for
        if fresh is None or fresh[0] is not scene or fresh[1:] != (size, technique):
            renderer.draw(counterpart_scene(scene, technique), REFERENCE,
                          self.expected.ensure(size), size)  # the technique's exact answer
            self._expected_for = (scene, size, technique)
        fbo = self.composed.ensure(size)
        fbo.use()
        ctx = self.ctx
        ctx.viewport = (0, 0, *size)
        ctx.disable(moderngl.DEPTH_TEST | moderngl.CULL_FACE | moderngl.BLEND)
        self.program["u_mode"].value = 1 if mode == "split" else 0
        self.program["u_divider"].value = divider_column(divider, size[0])
        self.program["u_viewport"].value = (float(size[0]), float(size[1]))
        self.program["u_rect"].value = (0.0, 0.0, float(size[0]), float(size[1]))
        for unit, tex in enumerate((self.actual.color, self.expected.color,
                                    self.actual.depth, self.expected.depth, self.lut)):
            assert tex is not None
            tex.use(location=unit)
        self.vao.render(moderngl.TRIANGLE_STRIP, vertices=4)
        ctx.enable(moderngl.DEPTH_TEST)
        assert self.composed.color is not None
        return self.composed.color

    def frames(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The last frames read back: (reference, technique, coverage of either)."""
        mask = self.expected.read_coverage() | self.actual.read_coverage()
        return self.expected.read(), self.actual.read(), mask

    def update_figures(self, scene: Scene, technique: str, size: tuple[int, int],
                       now: float | None = None) -> bool:
        """Measure the frames just rendered if they changed, at most every
        :data:`STATS_INTERVAL` s; True if the figures changed. Sets :attr:`pending` when
        a measurement is owed."""
        now = time.perf_counter() if now is None else now
        key = (scene, technique, size)
        if key == self._figures_key:
            self.pending = False
            return False
        if now - self._figures_time < STATS_INTERVAL and self.figures is not None:
            self.pending = True
            return False
        expected, actual, mask = self.frames()
        self.figures = Figures(technique, measure(expected, actual, mask), size)
        self._figures_key, self._figures_time = key, now
        self.measurements += 1
        self.pending = False
        return True

    def due_in(self, now: float) -> float:
        """Seconds until an owed measurement may be taken (0: now)."""
        return max(0.0, STATS_INTERVAL - (now - self._figures_time))

    # ---- overlays -------------------------------------------------------------------
    def draw_bar(self, view: Rect, viewport: tuple[int, int], scale: int = 1) -> None:
        """The heat map's colour bar along the bottom of the frame (the window only)."""
        width = min(view[2], 480 * scale)
        if width < 64:
            return
        key = (width, scale)
        if self.bar is None or self._bar_key != key:
            if self.bar is not None:
                self.bar.release()
            text_px = max(8, min(FONT_SIZE * scale, width // 26))  # the legend fits
            image = np.ascontiguousarray(color_bar(width, text_px=text_px))
            rgba = np.concatenate([image, np.full((*image.shape[:2], 1), 255, np.uint8)],
                                  axis=2)
            self.bar = self.ctx.texture((width, image.shape[0]), 4, rgba.tobytes())
            self.bar.filter = moderngl.NEAREST, moderngl.NEAREST
            self._bar_key = key
        w, h = self.bar.size
        if h > view[3] // 2:
            return
        self.quad.draw(self.bar, (view[0], view[1] + view[3] - h, w, h), viewport,
                       flip_y=False, blend=False)

    def draw_divider(self, divider: float, view: Rect, frame_width: int,
                     viewport: tuple[int, int], scale: int = 1) -> None:
        """The divider line over the split view (the window only)."""
        if self.solid is None:
            return
        x = divider_screen_x(divider, view, frame_width)
        width = 2 * scale
        self.quad.draw(self.solid, (round(x - width / 2), view[1], width, view[3]),
                       viewport, flip_y=False, blend=False)


__all__ = ["COMPARE_MODES", "DiffView", "Figures", "diff_command",
           "divider_at", "divider_column", "divider_screen_x", "mode_lines"]
