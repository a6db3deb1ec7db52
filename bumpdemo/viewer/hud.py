"""The viewer's heads-up display: status text rasterised by Pillow, drawn as a quad.

:func:`hud_lines` is pure text (technique, the switches it reads, light, FPS, keys);
:func:`layout` keeps the key table beside the frame, never over the torus. :class:`Hud`
re-rasterises only when the text changes, never per frame. A line may hold one tab:
the text before it is a left column, aligned across lines (the font is proportional).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import moderngl
import numpy as np
from PIL import Image, ImageDraw

from ..gl.programs import load_program
from ..maps.fonts import load_font
from ..scene import Scene, value_key
from ..techniques import effective_settings, registry
from .controls import ViewState, help_rows

FONT_SIZE = 12  # pixels at content scale 1
MARGIN = 8  # pixels from the window's corner, at scale 1
PADDING = 6
PANEL_FILL = (10, 12, 16, 170)  # the HUD panel behind the text (not the frame's BACKGROUND)
FOREGROUND = (235, 237, 240, 255)
ACCENT = (255, 214, 120, 255)  # the first line: the technique
MARKER_SIZE = 15  # pixels at scale 1: the light's ring
SWITCHES_PER_LINE = 3
Rect = tuple[int, int, int, int]  # x, y from the top left, width, height


def _source_name(source: object) -> str:
    if source is None:
        return "default"
    if isinstance(source, np.ndarray):
        return f"array {source.shape[1]}x{source.shape[0]}"
    if isinstance(source, Path):
        return source.name
    return Path(str(source)).name


#: switch_lines' results by (registry entry, its switches' values): the viewer asks every
#: frame, and the text changes only when a switch does. The entry is kept in the value,
#: so its id stays its own.
_SWITCH_LINES: dict[tuple[object, ...], tuple[object, list[str]]] = {}


def switch_lines(state: ViewState) -> list[str]:
    """The switches the current technique reads, as it draws them
    (:func:`~bumpdemo.techniques.effective_settings`), a few to a line (none: no line)."""
    info = registry().get(state.technique)
    if info is None:  # a technique only this viewer knows
        return []
    key = (id(info), *(getattr(state.scene, name) for name in info.switches),
           *(value_key(getattr(state.scene, name)) for names in info.chosen_switches.values()
             for name in names))
    held = _SWITCH_LINES.get(key)
    if held is None:
        items = [s.text() for s in effective_settings(state.scene, state.technique)]
        if len(_SWITCH_LINES) >= 256:
            _SWITCH_LINES.clear()
        held = _SWITCH_LINES[key] = (info, ["   ".join(items[k:k + SWITCHES_PER_LINE])
                                            for k in range(0, len(items), SWITCHES_PER_LINE)])
    return list(held[1])


def in_effect_comment(state: ViewState) -> str | None:
    """The shell comment the viewer prints under its ``bumpdemo shot`` command: the
    switches as the technique draws them (None: it reads none). The command keeps the
    scene's own values, so it remakes the view and the state for every technique."""
    if state.technique not in registry():
        return None
    items = [s.text() for s in effective_settings(state.scene, state.technique)]
    return f"# in effect for {state.technique}: {', '.join(items)}" if items else None


def hud_lines(state: ViewState, fps: float | None = None) -> tuple[str, ...]:
    """The HUD's text for ``state`` (empty when the HUD is off). ``fps`` None: not measured."""
    if state.hud == "off":
        return ()
    scene = state.scene
    if state.animate:
        light = "light animating" + (f"   {fps:.0f} fps, {1000 / fps:.1f} ms a frame"
                                     if fps else "")
    else:
        light = "light paused (P), drawing on demand"
    if state.hud != "help":
        light += "      F1 / ? : keys"
    surface = (f"height field {_source_name(scene.heightfield)}" if scene.normalmap is None
               else f"normal map {_source_name(scene.normalmap)}")
    lines = [f"{state.technique}   -   {surface}",
             *switch_lines(state), light]
    if state.message:
        lines.append(state.message)
    if state.hud == "help":
        lines.append("")
        lines.extend(f"{keys}\t{what}" for keys, what in help_rows())
    return tuple(lines)


def layout(size: tuple[int, int], hud_size: tuple[int, int], mode: str, scale: int = 1
           ) -> tuple[Rect, Rect]:
    """(where the frame goes, where the HUD goes) in a window framebuffer of ``size``.

    Status: the frame fills the window, the HUD sits in the top-left corner. Help: the
    HUD is a panel on the left and the frame, at the window's aspect (so the torus is
    whole, only smaller), fills the rest, centred; where the window is too narrow for
    that, the frame fills the window as in the status mode.
    """
    w, h = size
    m = MARGIN * scale
    hud = (m, m, *hud_size)
    panel = hud_size[0] + 2 * m
    if mode == "help" and w - panel >= w // 3:
        vw = w - panel
        vh = max(1, min(h, round(vw * h / w)))
        return (panel, (h - vh) // 2, vw, vh), hud
    return (0, 0, w, h), hud


def light_marker(scene: Scene, size: tuple[int, int], inset: float = 0.0
                 ) -> tuple[float, float] | None:
    """Where the light is in a frame of ``size`` (pixels from the top left).

    A light outside the frame (or behind the camera) is shown on the frame's edge, in
    its direction, ``inset`` pixels in; None only where it has no direction (on the
    camera's axis, behind it).
    """
    w, h = size
    clip = scene.projection_matrix(w / max(h, 1)) @ scene.view_matrix() @ np.append(
        scene.light, 1.0)
    if clip[3] > 1e-9 * max(1.0, float(abs(clip[:3]).max())):
        x, y = clip[0] / clip[3], clip[1] / clip[3]
    else:  # behind the camera: (clip x, clip y) is still its direction on the screen
        x, y = clip[0], clip[1]
    reach = max(abs(x), abs(y))
    if reach > 1.0 or clip[3] <= 0:
        if not (reach > 0 and math.isfinite(reach)):
            return None
        x, y = x / reach, y / reach  # onto the frame's edge
    hx, hy = max(0.0, 0.5 * w - inset), max(0.0, 0.5 * h - inset)
    return 0.5 * w + x * hx, 0.5 * h - y * hy


def marker_image(scale: int = 1) -> np.ndarray:
    """The light's marker: a yellow ring with a dark rim and a dot, RGBA."""
    n = MARKER_SIZE * scale
    image = Image.new("RGBA", (n, n), (0, 0, 0, 0))
    draw = ImageDraw.Draw(image)
    draw.ellipse((0, 0, n - 1, n - 1), outline=(0, 0, 0, 200), width=max(1, 3 * scale))
    draw.ellipse((scale, scale, n - 1 - scale, n - 1 - scale), outline=ACCENT,
                 width=max(1, 2 * scale) - (scale > 1))
    c = n // 2
    draw.ellipse((c - scale, c - scale, c + scale, c + scale), fill=ACCENT)
    return np.asarray(image)


def rasterise(lines: Sequence[str], scale: int = 1) -> np.ndarray:
    """``lines`` as an RGBA (h, w, 4) uint8 picture, row 0 at the top: text on a dark box."""
    font = load_font(FONT_SIZE * scale)
    probe = ImageDraw.Draw(Image.new("RGBA", (1, 1)))
    line_height = int(round(FONT_SIZE * 1.35 * scale))
    pad = PADDING * scale
    gap = 3 * FONT_SIZE * scale // 4

    def width(text: str) -> int:
        return int(probe.textlength(text, font=font)) if text else 0

    lefts = [line.split("\t", 1)[0] for line in lines if "\t" in line]
    column = max((width(t) for t in lefts), default=0) + gap
    widths = [column + width(line.split("\t", 1)[1]) if "\t" in line else width(line)
              for line in lines]
    w = max(widths, default=0) + 2 * pad
    h = len(lines) * line_height + 2 * pad
    image = Image.new("RGBA", (max(w, 1), max(h, 1)), PANEL_FILL)
    draw = ImageDraw.Draw(image)
    for k, line in enumerate(lines):
        y = pad + k * line_height
        fill = ACCENT if k == 0 else FOREGROUND
        if "\t" in line:
            left, right = line.split("\t", 1)
            draw.text((pad, y), left, font=font, fill=ACCENT)
            draw.text((pad + column, y), right, font=font, fill=fill)
        else:
            draw.text((pad, y), line, font=font, fill=fill)
    return np.asarray(image)


class TexturedQuad:
    """Draws a texture as a screen rectangle in pixels (one program, no vertex buffer)."""

    def __init__(self, ctx: moderngl.Context) -> None:
        self.ctx = ctx
        self.program = load_program(ctx, "hud/quad.vert", "hud/quad.frag")
        self.vao = ctx.vertex_array(self.program, [])
        self.program["u_image"].value = 0
        # The uniforms, looked up once (this is drawn twice a frame).
        self._viewport, self._rect, self._flip_y, self._opaque = (
            self.program[name] for name in ("u_viewport", "u_rect", "u_flip_y", "u_opaque"))

    def draw(self, texture: moderngl.Texture, rect: tuple[float, float, float, float],
             viewport: tuple[int, int], *, flip_y: bool, blend: bool) -> None:
        """Draw ``texture`` over ``rect`` (x, y from the top left, w, h), bound framebuffer."""
        ctx = self.ctx
        ctx.disable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        if blend:
            ctx.enable(moderngl.BLEND)
            ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA
        else:
            ctx.disable(moderngl.BLEND)
        self._viewport.value = (float(viewport[0]), float(viewport[1]))
        x, y, w, h = rect
        self._rect.value = (float(x), float(y), float(w), float(h))
        self._flip_y.value = flip_y
        self._opaque.value = not blend
        texture.use(location=0)
        self.vao.render(moderngl.TRIANGLE_STRIP, vertices=4)

    def release(self) -> None:
        self.vao.release()
        self.program.release()


class Hud:
    """The HUD texture: rasterised again only when its lines or scale change."""

    def __init__(self, ctx: moderngl.Context, quad: TexturedQuad) -> None:
        self.ctx = ctx
        self.quad = quad
        self.texture: moderngl.Texture | None = None
        self._key: tuple[tuple[str, ...], int] | None = None
        #: How often the text was rasterised (tests and the benchmark read it).
        self.rasterisations = 0
        self._marker: moderngl.Texture | None = None
        self._marker_scale = 0

    def update(self, lines: tuple[str, ...], scale: int = 1) -> None:
        """Set the text; does nothing if it is what the texture already shows."""
        key = (lines, scale)
        if key == self._key:
            return
        self._key = key
        if not lines:
            return
        image = rasterise(lines, scale)
        self.rasterisations += 1
        size = (image.shape[1], image.shape[0])
        if self.texture is not None and self.texture.size == size:
            self.texture.write(image.tobytes())
            return
        if self.texture is not None:
            self.texture.release()
        self.texture = self.ctx.texture(size, 4, image.tobytes())
        self.texture.filter = moderngl.NEAREST, moderngl.NEAREST

    @property
    def size(self) -> tuple[int, int]:
        """The HUD's size in pixels ((0, 0) when it shows nothing)."""
        if self.texture is None or not self._key or not self._key[0]:
            return 0, 0
        return self.texture.size

    def draw(self, viewport: tuple[int, int], scale: int = 1,
             rect: Rect | None = None) -> None:
        """Blend the HUD into ``rect`` (default: the top-left corner) of the framebuffer."""
        if self.texture is None or not self._key or not self._key[0]:
            return
        w, h = self.texture.size
        m = MARGIN * scale
        self.quad.draw(self.texture, rect or (m, m, w, h), viewport, flip_y=False, blend=True)

    def draw_marker(self, at: tuple[float, float], viewport: tuple[int, int],
                    scale: int = 1) -> None:
        """Blend the light's ring centred on ``at`` (pixels from the top left)."""
        if self._marker is None or self._marker_scale != scale:
            if self._marker is not None:
                self._marker.release()
            image = marker_image(scale)
            self._marker = self.ctx.texture((image.shape[1], image.shape[0]), 4,
                                            image.tobytes())
            self._marker_scale = scale
        n = self._marker.size[0]
        self.quad.draw(self._marker, (round(at[0] - n / 2), round(at[1] - n / 2), n, n),
                       viewport, flip_y=False, blend=True)

    def release(self) -> None:
        for texture in (self.texture, self._marker):
            if texture is not None:
                texture.release()
        self.texture = self._marker = None
        self._key = None


__all__ = ["Hud", "TexturedQuad", "hud_lines", "in_effect_comment", "layout", "light_marker",
           "rasterise"]
