"""Where the error is: the report's heat maps and its split of each baseline's squared
error into silhouette, mip transitions, texture edges and interior; with them the error
budget's renders (:func:`.stages.measure_budget`), the other pictures taken after timing.

The regions are defined in docs/report/method.md. It renders with the renderer that
measured; it writes no file (the command does).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass

import moderngl
import numpy as np
from PIL import Image, ImageDraw

from ..compare import (
    SILHOUETTE_BAND,
    Stats,
    color_bar,
    dilate,
    heat_map,
    measure,
    silhouette_band,
    wrap_text,
)
from ..gl.programs import load_program
from ..gl.scene_cache import SceneResources
from ..maps.fonts import load_font
from ..maps.images import encode_png
from ..rendering import Renderer
from ..scene import Scene
from ..techniques.base import Frame, Technique, set_uniforms, texcoord_defines
from .analysis import MissingRow
from .budget import with_budget
from .cases import DOT3, EMBOSS, PERPIXEL, Config, Plan
from .measure import using
from .plots import budget_title
from .shares import ChainShares
from .stages import measure_budget

#: The techniques given a heat map, each by the sweep row that is its baseline.
TECHNIQUES: tuple[Config, ...] = (DOT3, EMBOSS, PERPIXEL)
REGIONS = ("silhouette", "mip transitions", "texture edges", "interior")
BAND_PX = SILHOUETTE_BAND
CONTOUR_JUMP = 0.5  # × minor_radius: a jump in eye distance that is an occlusion contour
EDGE_LEVELS = 16
MIP_PASS = "report:mip-level"
BACKGROUND = (18, 20, 24)
TEXT = (224, 226, 230)
TITLE = (255, 214, 120)


def heatmap_name(technique: str) -> str:
    """The file name of ``technique``'s heat-map grid in the report folder."""
    return f"heatmap_{technique}.png"


HEATMAP_FILES = tuple(heatmap_name(c.technique) for c in TECHNIQUES)


# ---- the helper pass: the normal map's mip level per pixel ------------------------------
class MipLevel(Technique):
    """Draws the mesh with each pixel's normal-map mip level (red = level / 255)."""

    name = MIP_PASS

    def __init__(self, ctx: moderngl.Context, resources: SceneResources) -> None:
        super().__init__(ctx, resources)
        self.prog = self.program(load_program(
            ctx, "dot3/dot3.vert", "report/mip_level.frag",
            defines={**texcoord_defines(("uv",)), "NEED_L": False, "NEED_H": False,
                     "NEED_PRIMARY": False, "NEED_SECONDARY": False}))

    def draw(self, frame: Frame) -> None:
        scene = frame.scene
        nmap = self.resources.normal_map(scene)
        w, h = nmap.size
        set_uniforms(self.prog, u_mvp=frame.mvp, u_texels=(float(w), float(h)),
                     u_max_level=float(max(0, int(math.log2(max(w, h))))))
        self.ctx.enable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        self.vao(self.prog, self.resources.mesh(scene)).render(moderngl.TRIANGLES)


def install(renderer: Renderer) -> None:
    if not renderer.has_technique(MIP_PASS):
        renderer.add_technique(MipLevel)  # compiled on the renderer's own context


# ---- regions (NumPy) ------------------------------------------------------------------
def neighbour_differs(values: np.ndarray, differs: object) -> np.ndarray:
    """(h, w) bool: pixels for which ``differs(a, b)`` holds against their right or lower
    neighbour, marked on both sides of the pair."""
    out = np.zeros(values.shape[:2], bool)
    for a, b, ia, ib in ((values[:, :-1], values[:, 1:], np.s_[:, :-1], np.s_[:, 1:]),
                         (values[:-1], values[1:], np.s_[:-1], np.s_[1:])):
        d = differs(a, b)  # type: ignore[operator]
        out[ia] |= d
        out[ib] |= d
    return out


def eye_distance(depth: np.ndarray, scene: Scene) -> np.ndarray:
    """Window depth (0..1, perspective) → distance along the view axis, scene units."""
    near, far = scene.clip_planes()
    return near * far / (far - depth.astype(np.float64) * (far - near))


@dataclass(frozen=True)
class Frames:
    """One view of one technique: both pictures and what the regions need."""

    reference: np.ndarray  # (h, w, 3) uint8
    candidate: np.ndarray
    covered_ref: np.ndarray  # (h, w) bool
    covered_cand: np.ndarray
    depth_ref: np.ndarray  # (h, w) float32 window depth of the reference
    mip_level: np.ndarray  # (h, w) uint8, the candidate mesh's normal-map level

    @property
    def covered(self) -> np.ndarray:
        return self.covered_ref | self.covered_cand


def regions(frames: Frames, scene: Scene) -> dict[str, np.ndarray]:
    """The four regions of :data:`REGIONS` (a partition of the covered pixels)."""
    covered = frames.covered
    distance = eye_distance(frames.depth_ref, scene)
    jump = CONTOUR_JUMP * scene.minor_radius
    on_torus = np.where(frames.covered_ref, distance, np.nan)  # NaN: never a contour
    contour = neighbour_differs(on_torus, lambda a, b: np.abs(a - b) > jump)
    silhouette = silhouette_band(frames.covered_ref, frames.covered_cand, BAND_PX, contour)
    level = frames.mip_level.astype(np.int16)
    mip = covered & frames.covered_cand & neighbour_differs(
        np.where(frames.covered_cand, level, -1), lambda a, b: (a != b) & (a >= 0) & (b >= 0))
    ref = frames.reference.astype(np.int16)
    texture = covered & neighbour_differs(
        ref, lambda a, b: np.abs(a - b).max(axis=-1) > EDGE_LEVELS)
    out = {"silhouette": silhouette}
    taken = silhouette.copy()
    for name, mask in (("mip transitions", mip), ("texture edges", texture)):
        out[name] = mask & ~taken
        taken |= mask
    out["interior"] = covered & ~taken
    return out


@dataclass(frozen=True)
class Split:
    """One technique's squared error by region, pooled over the views, and each
    region's largest pixel error (8-bit levels) over them."""

    technique: str
    label: str
    sum_squares: dict[str, int]  # by region
    pixels: dict[str, int]
    total_squares: int
    total_pixels: int
    worst: dict[str, int] = dataclasses.field(default_factory=dict)  # max, by region

    def share(self, region: str) -> float:
        """The region's part (0..1) of the technique's squared error."""
        return self.sum_squares[region] / self.total_squares if self.total_squares else 0.0

    def pixel_share(self, region: str) -> float:
        return self.pixels[region] / self.total_pixels if self.total_pixels else 0.0

    def rmse(self, region: str) -> float:
        """The RMSE over the region's pixels (their three channels), pooled over views."""
        n = 3 * self.pixels[region]
        return math.sqrt(self.sum_squares[region] / n) if n else 0.0

    def largest(self) -> str:
        return max(REGIONS, key=self.share)


def region_stats(frames: Frames, scene: Scene) -> dict[str, Stats]:
    """:func:`~bumpdemo.compare.measure` over each region of one view."""
    return {name: measure(frames.reference, frames.candidate, mask)
            for name, mask in regions(frames, scene).items()}


def split_error(technique: str, label: str,
                measured: Sequence[tuple[Frames, Scene]]) -> Split:
    """Pool the squared error of ``technique`` over its views by region."""
    squares = dict.fromkeys(REGIONS, 0)
    pixels = dict.fromkeys(REGIONS, 0)
    worst = dict.fromkeys(REGIONS, 0)
    total_sq = total_px = 0
    for frames, scene in measured:
        total = measure(frames.reference, frames.candidate, frames.covered)
        total_sq += total.sum_squares
        total_px += total.pixels
        for name, part in region_stats(frames, scene).items():
            squares[name] += part.sum_squares
            pixels[name] += part.pixels
            worst[name] = max(worst[name], part.max)
    return Split(technique, label, squares, pixels, total_sq, total_px, worst)


# ---- rendering -----------------------------------------------------------------------
def _read_depth(renderer: Renderer) -> np.ndarray:
    target = renderer.target
    assert target.fbo is not None and target.size is not None
    w, h = target.size
    data = target.fbo.read(components=1, attachment=-1, dtype="f4", alignment=1)
    return np.frombuffer(data, np.float32).reshape(h, w)[::-1].copy()


def render_frames(renderer: Renderer, config: Config, scene_of: Scene, ref_scene: Scene,
                  size: tuple[int, int]) -> Frames:
    """The reference and the candidate of one view, and the candidate's mip levels."""
    reference = renderer.render(ref_scene, "reference", size)
    covered_ref = renderer.target.read_coverage()
    depth = _read_depth(renderer)
    candidate = renderer.render(scene_of, config.technique, size)
    covered_cand = renderer.target.read_coverage()
    level = renderer.render(scene_of, MIP_PASS, size)[..., 0]
    return Frames(reference, candidate, covered_ref, covered_cand, depth, level)


def grid_image(technique: str, tiles: Sequence[tuple[str, np.ndarray]], caption: str
               ) -> np.ndarray:
    """The heat maps of one technique, one tile per view (named, with its figures), at
    most three to a row, the colour bar and ``caption`` below (its first line is the
    title). A label wider than its tile (the quick report's 128-pixel tiles) wraps at
    its " · ", a caption line wider than the image at its ", " (the title at its ": "):
    no text runs into a neighbour or off the image."""
    h, w = tiles[0][1].shape[:2]
    columns = min(3, len(tiles))
    rows = -(-len(tiles) // columns)
    gap, text_px = max(4, w // 48), max(10, w // 26)
    line = round(text_px * 1.35)
    bar = color_bar(columns * w + (columns - 1) * gap, text_px=text_px)
    width = columns * w + (columns + 1) * gap
    font, title_font = load_font(text_px), load_font(round(text_px * 1.3))
    probe = ImageDraw.Draw(Image.new("RGB", (1, 1)))
    title = _wrapped(probe, caption.split("\n")[0], title_font, width - 2 * gap, (": ", " "))
    title_h = len(title) * round(text_px * 1.8) + gap
    labels = [_wrapped(probe, label, font, w - 4, (" · ", " ")) for label, _ in tiles]
    label_h = line * max(map(len, labels))
    below = [piece for text in caption.split("\n")[1:]
             for piece in _wrapped(probe, text, font, width - 2 * gap, (", ", " "))]
    height = title_h + rows * (h + label_h + gap) + gap + bar.shape[0] + len(below) * line + gap
    sheet = Image.new("RGB", (width, height), BACKGROUND)
    draw = ImageDraw.Draw(sheet)
    for j, text in enumerate(title):
        draw.text((gap, gap + j * round(text_px * 1.8)), text, fill=TITLE, font=title_font)
    for k, ((_, image), lines) in enumerate(zip(tiles, labels, strict=True)):
        x = gap + (k % columns) * (w + gap)
        y = title_h + (k // columns) * (h + label_h + gap)
        sheet.paste(Image.fromarray(image), (x, y))
        for j, text in enumerate(lines):
            draw.text((x + 2, y + h + 2 + j * line), text, fill=TEXT, font=font)
    y = title_h + rows * (h + label_h + gap) + gap
    sheet.paste(Image.fromarray(bar), (gap, y))
    y += bar.shape[0] + line // 3
    for text in below:
        draw.text((gap, y), text, fill=TEXT, font=font)
        y += line
    return np.asarray(sheet)


def _wrapped(draw: ImageDraw.ImageDraw, text: str, font: object, width: int,
             separators: tuple[str, str]) -> list[str]:
    """``text`` in lines of at most ``width`` pixels: broken at the first separator, and
    a piece still too wide at the second (a single word wider than that stays whole)."""
    return [piece for part in wrap_text(draw, text, font, width, separators[:1])
            for piece in (wrap_text(draw, part, font, width, separators[1:])
                          if draw.textlength(part, font=font) > width else [part])]


@dataclass(frozen=True)
class WhereResult:
    """The heat-map grids (PNG-ready arrays, by file name), the error splits, and the
    error budget's shares with its plot's title."""

    images: dict[str, np.ndarray]
    splits: tuple[Split, ...]
    budgets: tuple[ChainShares, ...] = ()
    budget_title: str = ""


def find_config(plan: Plan, baseline: Config) -> Config:
    """The plan's row with ``baseline``'s key; MissingRow, naming it, if it has none."""
    found = next((c for c in plan.configs if c.key == baseline.key), None)
    if found is None:
        raise MissingRow(f"the heat maps need the row {baseline.name!r} and the plan has "
                         "none: add it to the sweep in bumpdemo/report/cases.py")
    return found


def measure_where(plan: Plan, backend: str = "auto", renderer: Renderer | None = None
                  ) -> WhereResult:
    """Render every technique of :data:`TECHNIQUES` on the plan's views: heat maps and
    the error split, and the error budget's steps; in ``renderer`` if given (the one
    that measured: :func:`~.measure.using`)."""
    images, splits = {}, []
    with using(renderer, backend) as renderer:
        install(renderer)
        for baseline in TECHNIQUES:
            config = find_config(plan, baseline)
            technique, label = config.technique, config.label
            measured, tiles = [], []
            for view in plan.views:
                scene = config.candidate_scene(view)
                frames = render_frames(renderer, config, scene, config.reference_scene(view),
                                       plan.size)
                measured.append((frames, scene))
                stats = measure(frames.reference, frames.candidate, frames.covered)
                parts = region_stats(frames, scene)
                tiles.append((f"{view.name}: RMSE {stats.rmse:.2f} · p99 {stats.p99} · "
                              f"max {stats.max} · {_rmse_max('silhouette', parts)} · "
                              f"{_rmse_max('interior', parts)}",
                              heat_map(frames.reference, frames.candidate, frames.covered)))
            split = split_error(technique, label, measured)
            splits.append(split)
            caption = (f"{technique} ({label}) against reference: where the error is\n"
                       + split_text(split) + "\nper pixel the largest channel difference, "
                       "8-bit levels; black: neither frame drew the torus")
            images[heatmap_name(technique)] = grid_image(technique, tiles, caption)
        budgets = measure_budget(plan, renderer)
        title = budget_title(plan.size, str(renderer.ctx.info.get("GL_RENDERER", "?")))
    return WhereResult(images, tuple(splits), budgets, title)


def _rmse_max(region: str, parts: dict[str, Stats]) -> str:
    return f"{region}: RMSE {parts[region].rmse:.2f}, max {parts[region].max}"


# ---- text ------------------------------------------------------------------------------
def split_text(split: Split) -> str:
    """One line: each region's share of the squared error (and of the pixels)."""
    return "squared error: " + ", ".join(
        f"{name} {split.share(name):.0%} ({split.pixel_share(name):.1%} of pixels)"
        for name in REGIONS)


def finding(splits: Sequence[Split]) -> str | None:
    """The findings sentence: each technique's regions, largest share of the error
    first, each with the share of the pixels it covers."""
    if not splits:
        return None
    parts = []
    for s in splits:
        order = sorted(REGIONS, key=s.share, reverse=True)
        first, *rest = order
        parts.append(f"{s.technique}'s error is {s.share(first):.0%} {_where(first)} "
                     f"({s.pixel_share(first):.1%} of its pixels), then "
                     + ", ".join(f"{s.share(r):.0%} {_where(r)} ({s.pixel_share(r):.1%})"
                                 for r in rest))
    return ("Where the error is (each technique's squared error by region over the views; "
            "heat maps in `heatmap_*.png`, regions defined in report.md): "
            + "; ".join(parts) + ".")


def _where(region: str) -> str:
    return {"silhouette": "on the silhouette", "mip transitions": "at mip-level transitions",
            "texture edges": "on texture edges", "interior": "in the interior"}[region]


def markdown_section(splits: Sequence[Split]) -> str:
    """The report's section: the table of the split and links to the heat maps."""
    if not splits:
        return ""
    lines = ["## Where the error is", "",
             "Each technique's squared error (sum over the covered pixels of the squared "
             "per-channel differences) split into regions of the covered pixels, pooled "
             "over the views; a partition, taken in this order: **silhouette** — within "
             f"{BAND_PX} px of the coverage edge of either frame or of an occlusion contour "
             f"of the reference (eye distance jumping by more than {CONTOUR_JUMP:g} × the "
             "tube radius between neighbours); **mip transitions** — where the normal map's "
             "mip level (floor of λ, the log2 of a texel's screen-space size from the "
             "texture coordinates' derivatives on the technique's mesh) changes between "
             "4-neighbours; **texture edges** — where a channel of the reference differs "
             f"from a 4-neighbour's by more than {EDGE_LEVELS} levels; **interior** — the "
             "rest. Cells: share of the squared error (share of the pixels).", "",
             "| technique | " + " | ".join(REGIONS) + " |",
             "|---|" + "---:|" * len(REGIONS)]
    for s in splits:
        lines.append(f"| {s.technique} ({s.label}) | " + " | ".join(
            f"{s.share(r):.0%} ({s.pixel_share(r):.1%})" for r in REGIONS) + " |")
    lines += ["", "Each region's own figures, 8-bit levels: RMSE over its pixels' channels, "
              "pooled over the views, and the largest pixel error (max) in it on any view: "
              "a technique's max is usually the silhouette's, where a polygonal outline "
              "puts the largest errors on few pixels.", "",
              "| technique | " + " | ".join(REGIONS) + " |",
              "|---|" + "---:|" * len(REGIONS)]
    for s in splits:
        lines.append(f"| {s.technique} ({s.label}) | " + " | ".join(
            f"RMSE {s.rmse(r):.2f}, max {s.worst.get(r, 0)}" for r in REGIONS) + " |")
    lines.append("")
    for s in splits:
        lines += [f"![{s.technique}: heat maps over the views]({heatmap_name(s.technique)})",
                  ""]
    return "\n".join(lines)


def with_where(files: dict[str, bytes], findings: Sequence[str], where: WhereResult
               ) -> tuple[dict[str, bytes], tuple[str, ...]]:
    """The report's files and findings with the heat maps, the split's section in
    ``report.md`` (before "All configurations"), the error budget
    (:func:`.budget.with_budget`), and their sentences added to the findings (to
    report.md's numbered list and to ``findings.md``)."""
    out, sentences = with_budget(files, findings, where.budgets, where.budget_title)
    for name, image in where.images.items():
        out[name] = encode_png(image, flip=False)
    sentence = finding(where.splits)
    if sentence:
        sentences = (*sentences, sentence)
    section = markdown_section(where.splits)
    if "report.md" in out:
        text = out["report.md"].decode()
        added = sentences[len(findings):]
        if added:  # the findings list is numbered: the new sentences go last
            anchor = f"{len(findings)}. {findings[-1]}\n" if findings else "## Findings\n\n"
            numbered = "".join(f"{k}. {s}\n" for k, s in
                               enumerate(added, start=len(findings) + 1))
            text = text.replace(anchor, anchor + numbered, 1)
        marker = "## All configurations"
        if section:
            text = text.replace(marker, section + "\n" + marker, 1) if marker in text \
                else text + "\n" + section
        out["report.md"] = text.encode()
    if "findings.md" in out:
        out["findings.md"] = ("\n\n".join(sentences) + "\n").encode()
    return out, sentences


__all__ = ["HEATMAP_FILES", "REGIONS", "TECHNIQUES", "Frames", "Split", "WhereResult",
           "dilate", "finding", "markdown_section", "measure_where", "regions",
           "split_error", "with_where"]
