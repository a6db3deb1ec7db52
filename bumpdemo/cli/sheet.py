"""The labelled comparison sheet (``bumpdemo shot --technique all``).

A grid of every technique's frame of one scene, each with a caption scaled to the
tile: the technique, the settings it reads (its switches) and its RMSE against
``reference``. The RMSE is measured in 8-bit levels over the torus' pixels (where
either frame drew geometry), as a legend under the grid says.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from PIL import Image, ImageDraw, ImageFont

from ..gl.renderer import Renderer
from ..scene import FIELDS_BY_NAME, Scene
from ..techniques import TECHNIQUES, technique_class

REFERENCE = "reference"
BACKGROUND = (18, 20, 24)
TITLE_COLOR = (255, 214, 120)
TEXT_COLOR = (222, 225, 230)
DIM_COLOR = (150, 155, 165)
MAX_COLUMNS = 3
LEGEND = ("RMSE: root mean square difference from reference, in 8-bit levels (0-255), "
          "over the torus' pixels")


@dataclass(frozen=True)
class Tile:
    """One technique's frame and what its caption says."""

    name: str
    image: np.ndarray  # (h, w, 3) uint8
    settings: str
    rmse: float | None  # None: this is the reference


def rmse_levels(reference: np.ndarray, image: np.ndarray, covered: np.ndarray) -> float:
    """Root mean square of the per-channel differences, 8-bit levels, over ``covered``."""
    if not covered.any():
        return 0.0
    diff = reference.astype(np.float64)[covered] - image.astype(np.float64)[covered]
    return float(np.sqrt(np.mean(diff * diff)))


def settings_text(scene: Scene, technique: str) -> str:
    """The switches ``technique`` reads, as they are set in ``scene`` (one line)."""
    parts = []
    for name in technique_class(technique).switches:
        value = getattr(scene, name)
        f = FIELDS_BY_NAME[name]
        text = f"{value:g}" if f.kind == "number" else f.format(value)
        parts.append(f"{name.replace('_', ' ')} {text}")
    return " · ".join(parts) or "no technique switches"


def sheet_tiles(renderer: Renderer, scene: Scene, size: tuple[int, int]) -> list[Tile]:
    """Render every technique of :data:`TECHNIQUES` and measure it against ``reference``."""
    frames, covers = {}, {}
    for name in TECHNIQUES:
        frames[name] = renderer.render(scene, name, size)
        covers[name] = renderer.target.read_coverage()
    reference = frames.get(REFERENCE)
    tiles = []
    for name, image in frames.items():
        rmse = None
        if reference is not None and name != REFERENCE:
            rmse = rmse_levels(reference, image, covers[name] | covers[REFERENCE])
        tiles.append(Tile(name, image, settings_text(scene, name), rmse))
    return tiles


def _font(size: int) -> ImageFont.ImageFont | ImageFont.FreeTypeFont:
    try:
        return ImageFont.load_default(size=size)
    except (TypeError, ImportError, OSError):  # Pillow < 10.1, or no FreeType
        return ImageFont.load_default()


def _wrap(draw: ImageDraw.ImageDraw, text: str, font: object, width: int) -> list[str]:
    """``text`` broken at " · " (else at spaces) into lines no wider than ``width``."""
    lines: list[str] = []
    for sep in (" · ", " "):
        if sep in text or sep == " ":
            words = text.split(sep)
            break
    line = ""
    for word in words:
        trial = f"{line}{sep}{word}" if line else word
        if line and draw.textlength(trial, font=font) > width:
            lines.append(line)
            line = word
        else:
            line = trial
    return [*lines, line] if line else lines


def compose_sheet(tiles: list[Tile]) -> np.ndarray:
    """The tiles in a grid (at most :data:`MAX_COLUMNS` wide), captions under each frame
    and the RMSE legend at the bottom; text scales with the tile."""
    h, w = tiles[0].image.shape[:2]
    columns = min(len(tiles), MAX_COLUMNS)
    rows = math.ceil(len(tiles) / columns)
    title_px = max(10, round(w / 16))
    text_px = max(9, round(w / 28))
    gap = max(4, w // 40)
    title_font, text_font = _font(title_px), _font(text_px)
    probe = ImageDraw.Draw(Image.new("RGB", (1, 1)))
    wrapped = [_wrap(probe, t.settings, text_font, w - 2 * gap) for t in tiles]
    line = round(text_px * 1.3)
    caption = round(title_px * 1.4) + line * (max(map(len, wrapped)) + 1) + gap
    legend_lines = _wrap(probe, LEGEND, text_font, columns * (w + gap) - 2 * gap)
    legend = line * len(legend_lines) + 2 * gap
    width = columns * w + (columns + 1) * gap
    height = rows * (h + caption) + (rows + 1) * gap + legend
    sheet = Image.new("RGB", (width, height), BACKGROUND)
    draw = ImageDraw.Draw(sheet)
    for k, (tile, lines) in enumerate(zip(tiles, wrapped, strict=True)):
        x = gap + (k % columns) * (w + gap)
        y = gap + (k // columns) * (h + caption + gap)
        sheet.paste(Image.fromarray(tile.image), (x, y))
        ty = y + h + gap // 2
        draw.text((x + gap, ty), tile.name, fill=TITLE_COLOR, font=title_font)
        ty += round(title_px * 1.4)
        score = "the reference" if tile.rmse is None else f"RMSE {tile.rmse:.2f}"
        for text, color in ((score, TEXT_COLOR), *((t, DIM_COLOR) for t in lines)):
            draw.text((x + gap, ty), text, fill=color, font=text_font)
            ty += line
    ly = height - legend + gap
    for text in legend_lines:
        draw.text((gap * 2, ly), text, fill=DIM_COLOR, font=text_font)
        ly += line
    return np.asarray(sheet)


def render_sheet(renderer: Renderer, scene: Scene, size: tuple[int, int]) -> np.ndarray:
    """The whole comparison sheet of ``scene``, each frame ``size`` (w, h)."""
    return compose_sheet(sheet_tiles(renderer, scene, size))
