"""The labelled comparison sheet (``bumpdemo shot --technique all``).

A grid of every technique's frame of one scene, each with a caption scaled to the
tile: the technique, the settings it reads (its switches, with the values in effect)
and its RMSE against ``reference``. The RMSE is measured in 8-bit levels over the
torus' pixels (where either frame drew geometry), as a legend under the grid says.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from PIL import Image, ImageDraw

from ..compare import (
    SILHOUETTE_BAND,
    EdgeSplit,
    color_bar,
    heat_map,
    heat_map_figure,
    measure_edges,
    rmse,
    wrap_text,
)
from ..errors import BumpdemoError
from ..maps.fonts import load_font
from ..maps.images import MAX_PIXELS
from ..rendering import Renderer
from ..scene import Scene
from ..techniques import REFERENCE, counterpart_scene, effective_settings, technique_names

SHEET_FILL = (18, 20, 24)  # the sheet's paper between the frames
#: Captions break between settings (" · ") first, else between words.
SEPARATORS = (" · ", " ")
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
    score: str | None = None  # the score lines instead of "RMSE …" (a heat map's figures)


def settings_text(scene: Scene, technique: str) -> str:
    """The switches ``technique`` reads, with the values it draws ``scene`` with (one
    line, from :func:`~bumpdemo.techniques.effective_settings`, as the viewer's HUD)."""
    parts = [s.text() for s in effective_settings(scene, technique)]
    return " · ".join(parts) or "no technique switches"


def sheet_tiles(renderer: Renderer, scene: Scene, size: tuple[int, int]) -> list[Tile]:
    """Render every technique registered for the sheet and measure it against
    ``reference``."""
    frames, covers = {}, {}
    for name in technique_names(where="in_sheet"):
        frames[name] = renderer.render(scene, name, size)
        covers[name] = renderer.target.read_coverage()
    reference = frames.get(REFERENCE)
    tiles = []
    for name, image in frames.items():
        error = None
        if reference is not None and name != REFERENCE:
            exact, exact_cover = reference, covers[REFERENCE]
            if counterpart_scene(scene, name) is not scene:  # its own exact answer
                exact, exact_cover = frame_and_coverage(renderer, counterpart_scene(
                    scene, name), REFERENCE, size)
            error = rmse(exact, image, covers[name] | exact_cover)
        tiles.append(Tile(name, image, settings_text(scene, name), error))
    return tiles


@dataclass(frozen=True)
class Layout:
    """Where the parts of a sheet go: the grid, the text sizes, the caption height."""

    columns: int
    rows: int
    gap: int
    title_px: int
    text_px: int
    line: int
    caption: int
    legend: int
    width: int
    height: int


def layout(count: int, size: tuple[int, int], caption_lines: int, legend_lines: int
           ) -> Layout:
    """The layout of ``count`` tiles of ``size`` (w, h) whose captions wrap to at most
    ``caption_lines`` setting lines and whose legend takes ``legend_lines``."""
    w, h = size
    columns = min(count, MAX_COLUMNS)
    rows = math.ceil(count / columns)
    title_px, text_px, gap = max(10, round(w / 16)), max(9, round(w / 28)), max(4, w // 40)
    line = round(text_px * 1.3)
    caption = round(title_px * 1.4) + line * (caption_lines + 1) + gap
    legend = line * legend_lines + 2 * gap
    width = columns * w + (columns + 1) * gap
    height = rows * (h + caption) + (rows + 1) * gap + legend
    return Layout(columns, rows, gap, title_px, text_px, line, caption, legend, width, height)


#: Caption and legend lines assumed before the captions are known (a sheet's settings
#: wrap to three lines at most at any tile size; the legend to two).
MAX_CAPTION_LINES, MAX_LEGEND_LINES = 4, 3


def sheet_box(count: int, size: tuple[int, int]) -> Layout:
    """The largest layout a sheet of ``count`` frames of ``size`` can have (its
    ``width`` and ``height`` bound the picture before anything is rendered)."""
    return layout(count, size, MAX_CAPTION_LINES, MAX_LEGEND_LINES)


def check_sheet_size(count: int, size: tuple[int, int], footer: int = 0) -> None:
    """Refuse, before rendering, a sheet bumpdemo could not read back (pixel limit);
    ``footer``: the height of a picture under the grid (a colour bar)."""
    box = sheet_box(count, size)
    height = box.height + footer + (box.gap if footer else 0)
    if box.width * height > MAX_PIXELS:
        side = int(size[0] * (MAX_PIXELS / (box.width * height)) ** 0.5 * 0.98)
        raise BumpdemoError(f"a sheet of {count} frames of {size[0]}x{size[1]} would be "
                            f"about {box.width}x{height}, above the {MAX_PIXELS} pixel "
                            f"limit bumpdemo reads; use --size {side}x{side} or less, or "
                            "one --technique")


def compose_sheet(tiles: list[Tile], legend_text: str = LEGEND,
                  footer: np.ndarray | None = None) -> np.ndarray:
    """The tiles in a grid (at most :data:`MAX_COLUMNS` wide), captions under each frame
    and the legend at the bottom (above it ``footer``, a picture such as a colour bar);
    text scales with the tile."""
    h, w = tiles[0].image.shape[:2]
    probe = ImageDraw.Draw(Image.new("RGB", (1, 1)))
    first = layout(len(tiles), (w, h), 0, 0)
    title_font, text_font = load_font(first.title_px), load_font(first.text_px)
    gap, columns = first.gap, first.columns
    wrapped = [wrap_text(probe, t.settings, text_font, w - 2 * gap, SEPARATORS) for t in tiles]
    scores = [[piece for part in score_text(t).split("\n")
               for piece in wrap_text(probe, part, text_font, w - 2 * gap, ("; ", " · ", " "))]
              for t in tiles]
    legend_lines = wrap_text(probe, legend_text, text_font, columns * (w + gap) - 2 * gap,
                             SEPARATORS)
    box = layout(len(tiles), (w, h), max(len(a) + len(b) - 1 for a, b in
                                          zip(wrapped, scores, strict=True)),
                 len(legend_lines))
    title_px, line, caption = box.title_px, box.line, box.caption
    extra = 0 if footer is None else footer.shape[0] + gap
    legend, width, height = box.legend + extra, box.width, box.height + extra
    sheet = Image.new("RGB", (width, height), SHEET_FILL)
    draw = ImageDraw.Draw(sheet)
    for k, (tile, lines, score) in enumerate(zip(tiles, wrapped, scores, strict=True)):
        x = gap + (k % columns) * (w + gap)
        y = gap + (k // columns) * (h + caption + gap)
        sheet.paste(Image.fromarray(tile.image), (x, y))
        ty = y + h + gap // 2
        draw.text((x + gap, ty), tile.name, fill=TITLE_COLOR, font=title_font)
        ty += round(title_px * 1.4)
        for text, color in (*((t, TEXT_COLOR) for t in score),
                            *((t, DIM_COLOR) for t in lines)):
            draw.text((x + gap, ty), text, fill=color, font=text_font)
            ty += line
    ly = height - legend + gap
    if footer is not None:
        sheet.paste(Image.fromarray(footer), (gap, ly))
        ly += extra
    for text in legend_lines:
        draw.text((gap * 2, ly), text, fill=DIM_COLOR, font=text_font)
        ly += line
    return np.asarray(sheet)


def score_text(tile: Tile) -> str:
    """What a tile's caption says under its name, lines apart by "\\n"."""
    return tile.score or ("the reference" if tile.rmse is None else f"RMSE {tile.rmse:.2f}")


def render_sheet(renderer: Renderer, scene: Scene, size: tuple[int, int]) -> np.ndarray:
    """The whole comparison sheet of ``scene``, each frame ``size`` (w, h)."""
    return compose_sheet(sheet_tiles(renderer, scene, size))


# ---- heat maps (``shot --diff``) ------------------------------------------------------
def frame_and_coverage(renderer: Renderer, scene: Scene, name: str, size: tuple[int, int]
                       ) -> tuple[np.ndarray, np.ndarray]:
    """One frame (h, w, 3) uint8 and where it drew geometry (h, w) bool (the depth
    buffer, as the report measures coverage), both row 0 at the top."""
    image = renderer.render(scene, name, size)
    return image, renderer.target.read_coverage()


def diff_line(name: str, base: str, split: EdgeSplit) -> str:
    """The caption of a heat map: what is compared, and the figures over the torus'
    pixels, inside the silhouette and on it."""
    return (f"{name} against {base}, over the torus' pixels: {split.all.summary()}; "
            f"{split.summary()}")


def diff_score(split: EdgeSplit) -> str:
    """A heat-map tile's two score lines: every pixel's figures, then the inside's and
    the silhouette's (so that a max from the outline is seen to be the outline's)."""
    return (f"RMSE {split.all.rmse:.2f} · p99 {split.all.p99} · max {split.all.max}\n"
            f"inside RMSE {split.inside.rmse:.2f}, max {split.inside.max}; "
            f"silhouette RMSE {split.silhouette.rmse:.2f}, max {split.silhouette.max}")


def render_diff(renderer: Renderer, scene: Scene, name: str, base: str,
                size: tuple[int, int]) -> np.ndarray:
    """The heat map of ``name`` against ``base`` over the torus' pixels (where either
    frame drew geometry), with its colour bar and the statistics under it."""
    exact = counterpart_scene(scene, name) if base == REFERENCE else scene
    expected, covered = frame_and_coverage(renderer, exact, base, size)
    actual, drawn = frame_and_coverage(renderer, scene, name, size)
    caption = diff_line(name, base, measure_edges(expected, actual, covered, drawn))
    return heat_map_figure(expected, actual, covered | drawn, caption=caption)


def diff_legend(base: str) -> str:
    return (f"Heat maps against {base}: per pixel the largest channel difference, in 8-bit "
            "levels (colour bar above), over the torus' pixels (black: neither frame drew "
            "the torus); RMSE per channel, p99 and max per pixel; silhouette: the torus' "
            f"pixels within {SILHOUETTE_BAND} px of its outline in either frame; inside: "
            "the rest")


def diff_tiles(renderer: Renderer, scene: Scene, base: str, size: tuple[int, int]
               ) -> list[Tile]:
    """The heat map of every other technique against ``base``, with its figures."""
    expected, covered = frame_and_coverage(renderer, scene, base, size)
    tiles = []
    for name in technique_names(where="in_sheet"):
        if name == base:
            continue
        actual, drawn = frame_and_coverage(renderer, scene, name, size)
        exact, exact_cover = expected, covered
        if base == REFERENCE and counterpart_scene(scene, name) is not scene:
            exact, exact_cover = frame_and_coverage(renderer, counterpart_scene(scene, name),
                                                    base, size)
        split = measure_edges(exact, actual, exact_cover, drawn)
        tiles.append(Tile(name, heat_map(exact, actual, exact_cover | drawn),
                          settings_text(scene, name), split.all.rmse, diff_score(split)))
    return tiles


def render_diff_sheet(renderer: Renderer, scene: Scene, base: str,
                      size: tuple[int, int]) -> np.ndarray:
    """The sheet of heat maps of every other technique against ``base``."""
    return compose_sheet(diff_tiles(renderer, scene, base, size), diff_legend(base),
                         diff_sheet_bar(size))


def diff_sheet_bar(size: tuple[int, int]) -> np.ndarray:
    """The colour bar under a sheet of heat maps: a tile wide, text as the captions'."""
    return color_bar(size[0], text_px=layout(1, size, 0, 0).text_px)


def diff_sheet_count() -> int:
    """How many tiles a sheet of heat maps has (every technique but the base)."""
    return len(technique_names(where="in_sheet")) - 1
