"""Comparing two pictures: error statistics, a tolerance to check them against, heat maps.

NumPy arrays only (no GL, no files): RGB ``(h, w, 3)`` (or RGBA ``(h, w, 4)``) uint8
images and an optional ``(h, w)`` bool mask of the pixels that count. The pixel error
is the largest channel difference in 8-bit levels (:class:`Stats`); the golden rule is
:data:`GOLDEN_TOLERANCE`; heat maps go through one lookup table (:func:`heat_lut`).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field

import numpy as np
from PIL import Image, ImageDraw, ImageFont

from .errors import BumpdemoError

__all__ = ["DEFAULT_SCALE", "DEFAULT_THRESHOLD", "GOLDEN_TOLERANCE", "HEAT_RAMP",
           "SILHOUETTE_BAND", "UNCOVERED", "CompareError", "EdgeSplit", "Stats",
           "Tolerance", "amplified_diff", "check_images", "color_bar", "dilate",
           "heat_lut", "heat_map", "heat_map_figure", "measure", "measure_edges",
           "parse_tolerance", "pixel_error", "rmse", "silhouette_band", "stats_of_errors"]

#: Levels a pixel error may reach and still count as "the same" (the share ``over``).
DEFAULT_THRESHOLD = 2
#: The error (levels) at the top of the heat map's colour bar; larger errors saturate.
DEFAULT_SCALE = 32
#: Colour ramp of the heat map: (position 0..1 along the scale, RGB) stops, linearly
#: interpolated. Viridis' five main stops: dark violet (no error) → yellow (the scale
#: or more); perceptually ordered and readable with colour-blindness.
HEAT_RAMP: tuple[tuple[float, tuple[int, int, int]], ...] = (
    (0.00, (68, 1, 84)),
    (0.25, (59, 82, 139)),
    (0.50, (33, 145, 140)),
    (0.75, (94, 201, 98)),
    (1.00, (253, 231, 37)),
)
#: Heat-map colour of pixels outside the mask (not counted): black, below the ramp.
UNCOVERED = (0, 0, 0)

_LEVELS = 256


class CompareError(BumpdemoError, ValueError):
    """Two pictures (or a picture and its mask) that cannot be compared; one line."""


def _size(shape: tuple[int, ...]) -> str:
    return f"{shape[1]}x{shape[0]}" if len(shape) >= 2 else str(shape)


def _check(expected: np.ndarray, actual: np.ndarray, mask: np.ndarray | None
           ) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    expected, actual = np.asarray(expected), np.asarray(actual)
    for what, img in (("expected", expected), ("actual", actual)):
        if img.dtype != np.uint8 or img.ndim != 3 or img.shape[2] not in (3, 4):
            raise CompareError(f"the {what} picture must be RGB uint8 (h, w, 3) or RGBA "
                               f"(h, w, 4), got {img.dtype} {img.shape}")
    if expected.shape != actual.shape:
        raise CompareError(f"sizes differ: expected is {_size(expected.shape)}, actual is "
                           f"{_size(actual.shape)}; compare pictures of one size")
    if mask is not None:
        mask = np.asarray(mask)
        if mask.dtype != np.bool_ or mask.shape != expected.shape[:2]:
            raise CompareError(f"the mask must be bool {_size(expected.shape)}, got "
                               f"{mask.dtype} {_size(mask.shape)}")
    return expected, actual, mask


# ---------------------------------------------------------------------------- statistics
def pixel_error(expected: np.ndarray, actual: np.ndarray) -> np.ndarray:
    """Per pixel, the largest channel difference in levels: (h, w) uint8."""
    expected, actual, _ = _check(expected, actual, None)
    return _largest(_abs_diff(expected, actual)).astype(np.uint8)


def _abs_diff(expected: np.ndarray, actual: np.ndarray) -> np.ndarray:
    """|expected − actual| per channel, uint8 (no overflow: max − min of each pair)."""
    return np.maximum(expected, actual) - np.minimum(expected, actual)


def _largest(diff: np.ndarray) -> np.ndarray:
    """The largest of the last axis' channels (faster than ``max(axis=-1)``)."""
    out = np.maximum(np.maximum(diff[..., 0], diff[..., 1]), diff[..., 2])
    return np.maximum(out, diff[..., 3]) if diff.shape[-1] == 4 else out


@dataclass(frozen=True)
class Stats:
    """Error statistics of one comparison, in 8-bit levels (0..255).

    The *pixel error* is, per pixel, ``max(|Δr|, |Δg|, |Δb|)`` (and ``|Δa|`` for RGBA
    pictures): a pixel is "within t" when every channel is. ``mean``, ``p99`` (an
    actual pixel's error, NumPy's ``method="higher"``), ``max`` and ``over`` are
    statistics of that one number per counted pixel; ``rmse`` is over the per-channel
    differences (a square a channel), the figure the report and the sheet quote.

    ``pixels`` counted (the mask's); ``mean``, ``p99``, ``max`` of the pixel error;
    ``over``: the share (0..1) of counted pixels whose error is above ``threshold``;
    ``rmse`` of the per-channel differences. ``sum_squares`` (of the per-channel
    differences) and ``histogram`` (``histogram[e]``: counted pixels with error ``e``)
    keep everything else derivable: :meth:`share_over` any threshold, :meth:`quantile`,
    the part of the squared error in a region (``region.sum_squares / all.sum_squares``).
    No counted pixel gives all zeros.
    """

    pixels: int
    mean: float
    p99: int
    max: int
    over: float
    threshold: int
    rmse: float
    sum_squares: int = field(repr=False)
    histogram: tuple[int, ...] = field(repr=False)

    def share_over(self, threshold: int) -> float:
        """Share (0..1) of counted pixels whose error is above ``threshold`` levels."""
        if self.pixels == 0:
            return 0.0
        t = max(-1, min(int(threshold), _LEVELS - 1))
        return sum(self.histogram[t + 1:]) / self.pixels

    def quantile(self, q: float) -> int:
        """The pixel error that a share ``q`` (0..1) of counted pixels is within: an actual
        pixel's value, as ``np.percentile(errors, 100 q, method="higher")``."""
        return _quantile(np.asarray(self.histogram, np.int64), self.pixels, q)

    def summary(self) -> str:
        """One line of ASCII: the figures, with their unit."""
        return (f"mean {self.mean:.2f}, p99 {self.p99}, max {self.max}, "
                f"{self.over:.2%} of pixels over {self.threshold}, RMSE {self.rmse:.2f} "
                f"(8-bit levels, {self.pixels} pixels)")

    def as_dict(self) -> dict[str, float | int]:
        """The figures as plain numbers (for JSON)."""
        return {"pixels": self.pixels, "mean": self.mean, "p99": self.p99, "max": self.max,
                "over": self.over, "threshold": self.threshold, "rmse": self.rmse}


def _quantile(histogram: np.ndarray, n: int, q: float) -> int:
    if n == 0:
        return 0
    k = min(n - 1, int(math.ceil((n - 1) * q)))  # NumPy's "higher" index
    return int(np.searchsorted(np.cumsum(histogram), k, side="right"))


def stats_of_errors(errors: np.ndarray, sum_squares: int, mask: np.ndarray | None = None,
                    threshold: int = DEFAULT_THRESHOLD, channels: int = 3) -> Stats:
    """:class:`Stats` from a pixel-error array (:func:`pixel_error`, (h, w) integers
    0..255) and the sum of squared per-channel differences over the same counted pixels
    (for the RMSE; ``channels`` per pixel). For callers that have the errors already (a
    GPU read-back, a grey or RGBA picture)."""
    errors = np.asarray(errors)
    counted = errors[mask] if mask is not None else errors.ravel()
    n = int(counted.size)
    hist = np.bincount(counted.astype(np.intp, copy=False), minlength=_LEVELS)[:_LEVELS]
    if n == 0:
        return Stats(0, 0.0, 0, 0, 0.0, int(threshold), 0.0, 0, tuple([0] * _LEVELS))
    levels = np.arange(_LEVELS)
    t = max(-1, min(int(threshold), _LEVELS - 1))
    return Stats(
        pixels=n,
        mean=float(hist @ levels) / n,
        p99=_quantile(hist, n, 0.99),
        max=int(np.flatnonzero(hist)[-1]),
        over=float(hist[t + 1:].sum()) / n,
        threshold=int(threshold),
        rmse=math.sqrt(sum_squares / (channels * n)),
        sum_squares=int(sum_squares),
        histogram=tuple(int(c) for c in hist),
    )


def measure(expected: np.ndarray, actual: np.ndarray, mask: np.ndarray | None = None,
            threshold: int = DEFAULT_THRESHOLD) -> Stats:
    """Compare two RGB (or two RGBA) uint8 pictures over ``mask`` (None: every pixel).

    Raises :class:`CompareError` (one line, both sizes) when the sizes differ."""
    expected, actual, mask = _check(expected, actual, mask)
    diff = _abs_diff(expected, actual)
    return stats_of_errors(_largest(diff), _sum_squares(diff, mask), mask, threshold,
                           channels=diff.shape[-1])


def _sum_squares(diff: np.ndarray, mask: np.ndarray | None) -> int:
    """The sum of the squared per-channel differences over the counted pixels, exactly."""
    if mask is None:
        flat = diff.ravel().astype(np.float64)
        return int(flat @ flat)  # exact: integers below 2**53
    d = diff.astype(np.float32)  # squares and their sum of four exact in float32
    per_pixel = d[..., 0] * d[..., 0] + d[..., 1] * d[..., 1] + d[..., 2] * d[..., 2]
    if d.shape[-1] == 4:
        per_pixel += d[..., 3] * d[..., 3]
    return int(per_pixel[mask].sum(dtype=np.float64))


def rmse(expected: np.ndarray, actual: np.ndarray, mask: np.ndarray | None = None) -> float:
    """Root mean square of the per-channel differences, 8-bit levels, over ``mask``
    (None: every pixel; no counted pixel: 0). The one RMSE the report, the sheet and
    ``bumpdemo compare`` quote (``measure(...).rmse`` is the same number)."""
    expected, actual, mask = _check(expected, actual, mask)
    pixels = expected.shape[0] * expected.shape[1] if mask is None else int(mask.sum())
    if pixels == 0:
        return 0.0
    squares = _sum_squares(_abs_diff(expected, actual), mask)
    return math.sqrt(squares / (pixels * expected.shape[2]))


# ---------------------------------------------------------------------------- silhouette
#: Pixels within this many of a silhouette (square neighbourhood) are the silhouette's:
#: a polygonal or shifted outline puts the largest errors there, on a few pixels.
SILHOUETTE_BAND = 2


def dilate(mask: np.ndarray, radius: int) -> np.ndarray:
    """``mask`` grown by ``radius`` pixels in the square (Chebyshev) neighbourhood."""
    out = mask.copy()
    for axis in (0, 1):
        grown = out.copy()
        for k in range(1, radius + 1):
            grown[(slice(k, None),) if axis == 0 else (slice(None), slice(k, None))] |= \
                out[(slice(None, -k),) if axis == 0 else (slice(None), slice(None, -k))]
            grown[(slice(None, -k),) if axis == 0 else (slice(None), slice(None, -k))] |= \
                out[(slice(k, None),) if axis == 0 else (slice(None), slice(k, None))]
        out = grown
    return out


def silhouette_band(covered_a: np.ndarray, covered_b: np.ndarray,
                    band: int = SILHOUETTE_BAND, contour: np.ndarray | None = None
                    ) -> np.ndarray:
    """(h, w) bool: the pixels either frame covers that lie within ``band`` pixels of
    one that not both cover (both silhouettes and what lies between them) or of
    ``contour`` (an occlusion contour inside the outline, where the caller knows one)."""
    edge = ~(covered_a & covered_b)
    if contour is not None:
        edge = edge | contour
    return (covered_a | covered_b) & dilate(edge, band)


@dataclass(frozen=True)
class EdgeSplit:
    """One comparison's :class:`Stats` over every counted pixel, over the silhouette
    band (:func:`silhouette_band`) and over the rest, *inside* the outline."""

    all: Stats
    silhouette: Stats
    inside: Stats

    def summary(self) -> str:
        """One line: the inside's figures, then the silhouette's."""
        return (f"inside the silhouette RMSE {self.inside.rmse:.2f}, p99 {self.inside.p99}, "
                f"max {self.inside.max} ({self.inside.pixels} pixels); on it (within "
                f"{SILHOUETTE_BAND} px) RMSE {self.silhouette.rmse:.2f}, max "
                f"{self.silhouette.max} ({self.silhouette.pixels} pixels)")


def measure_edges(expected: np.ndarray, actual: np.ndarray, covered_expected: np.ndarray,
                  covered_actual: np.ndarray, band: int = SILHOUETTE_BAND,
                  contour: np.ndarray | None = None,
                  threshold: int = DEFAULT_THRESHOLD) -> EdgeSplit:
    """:func:`measure` over the pixels either frame covers, over its silhouette band,
    and inside it."""
    covered = covered_expected | covered_actual
    edge = silhouette_band(covered_expected, covered_actual, band, contour)
    return EdgeSplit(measure(expected, actual, covered, threshold),
                     measure(expected, actual, edge, threshold),
                     measure(expected, actual, covered & ~edge, threshold))


# ---------------------------------------------------------------------------- tolerance
@dataclass(frozen=True)
class Tolerance:
    """Limits on :class:`Stats` (None: no limit). ``over`` is the largest share (0..1) of
    counted pixels allowed above ``threshold`` levels. Limits are inclusive."""

    mean: float | None = None
    p99: float | None = None
    max: float | None = None
    rmse: float | None = None
    over: float | None = None
    threshold: int = DEFAULT_THRESHOLD

    def failures(self, stats: Stats) -> tuple[str, ...]:
        """What is outside the tolerance, one short phrase each (empty: within)."""
        out = []
        for name in ("mean", "p99", "max", "rmse"):
            limit, value = getattr(self, name), getattr(stats, name)
            if limit is not None and value > limit:
                out.append(f"{name} {_num(value)} > {_num(limit)}")
        if self.over is not None:
            share = stats.share_over(self.threshold)
            if share > self.over:
                out.append(f"{share:.2%} of pixels over {self.threshold} > {self.over:.2%}")
        return tuple(out)

    def accepts(self, stats: Stats) -> bool:
        return not self.failures(stats)

    def __str__(self) -> str:
        """The ``parse_tolerance`` syntax: ``max=32,over=0.1%,threshold=2``."""
        parts = [f"{n}={_num(getattr(self, n))}" for n in ("mean", "p99", "max", "rmse")
                 if getattr(self, n) is not None]
        if self.over is not None:
            parts.append(f"over={_num(self.over * 100)}%")
        if self.over is not None or self.threshold != DEFAULT_THRESHOLD:
            parts.append(f"threshold={self.threshold}")
        return ",".join(parts) or "none"


def _num(x: float) -> str:
    return f"{x:.6g}" if isinstance(x, float) else str(x)


#: The golden images' rule: ≥ 99.9 % of pixels within 2/255 per channel, none beyond 32
#: (written ``"max=32,over=0.1%,threshold=2"``).
GOLDEN_TOLERANCE = Tolerance(max=32, over=0.001, threshold=2)

_TOLERANCE_KEYS = ("mean", "p99", "max", "rmse", "over", "threshold")
_NUMBER = re.compile(r"[0-9]+(\.[0-9]*)?|\.[0-9]+")


def parse_tolerance(text: str) -> Tolerance:
    """``"mean=M,p99=P,max=X"`` (any of ``mean p99 max rmse over threshold``, comma
    separated, each once) → :class:`Tolerance`. ``over`` is a share, ``0.001`` or
    ``0.1%``; ``threshold`` whole levels 0..255 (default 2). One-line errors."""
    hint = "e.g. --tolerance mean=1,p99=4,max=32 or max=32,over=0.1%"
    values: dict[str, float | int] = {}
    if not text.strip():
        raise CompareError(f"empty tolerance; {hint}")
    for item in text.split(","):
        key, sep, value = (s.strip() for s in item.partition("="))
        if not sep or key not in _TOLERANCE_KEYS:
            raise CompareError(f"tolerance {text!r}: {item.strip()!r} is not KEY=NUMBER with "
                               f"KEY one of {', '.join(_TOLERANCE_KEYS)}; {hint}")
        if key in values:
            raise CompareError(f"tolerance {text!r}: {key} given twice; {hint}")
        percent = key == "over" and value.endswith("%")
        number = value[:-1] if percent else value
        if not _NUMBER.fullmatch(number):
            raise CompareError(f"tolerance {text!r}: {key}={value!r} is not a number >= 0; "
                               f"{hint}")
        x = float(number) / (100 if percent else 1)
        if key == "threshold":
            if not number.isdigit() or not 0 <= int(number) <= 255:
                raise CompareError(f"tolerance {text!r}: threshold must be whole levels "
                                   f"0..255, got {value!r}")
            values[key] = int(number)
        elif key == "over" and x > 1:
            raise CompareError(f"tolerance {text!r}: over is a share 0..1 (or 0..100%), got "
                               f"{value!r}")
        else:
            values[key] = x
    return Tolerance(**values)  # type: ignore[arg-type]


def check_images(expected: np.ndarray, actual: np.ndarray, tolerance: Tolerance,
                 mask: np.ndarray | None = None) -> tuple[Stats, tuple[str, ...]]:
    """:func:`measure` (at the tolerance's threshold) and the tolerance's failures."""
    stats = measure(expected, actual, mask, tolerance.threshold)
    return stats, tolerance.failures(stats)


# ---------------------------------------------------------------------------- pictures
def amplified_diff(expected: np.ndarray, actual: np.ndarray, gain: int = 8) -> np.ndarray:
    """|expected − actual| per channel times ``gain``, clipped: a picture to look at (any
    uint8 shape)."""
    expected, actual = np.asarray(expected), np.asarray(actual)
    if expected.shape != actual.shape:
        raise CompareError(f"sizes differ: expected is {_size(expected.shape)}, actual is "
                           f"{_size(actual.shape)}; compare pictures of one size")
    diff = np.abs(actual.astype(np.int16) - expected.astype(np.int16)) * gain
    return np.clip(diff, 0, 255).astype(np.uint8)


def heat_lut(scale: int = DEFAULT_SCALE) -> np.ndarray:
    """(256, 3) uint8: the heat-map colour of pixel error 0..255 levels. Errors from 0 to
    ``scale`` run along :data:`HEAT_RAMP`; larger ones saturate at its last colour.
    Uploaded as a 256×1 texture and read with ``texelFetch(lut, ivec2(error, 0), 0)`` it
    gives a GPU heat map equal to :func:`heat_map` bit for bit."""
    if not 1 <= scale <= 255:
        raise CompareError(f"heat-map scale must be 1..255 levels, got {scale}")
    pos = np.minimum(np.arange(_LEVELS, dtype=np.float64) / scale, 1.0)
    stops = np.array([s for s, _ in HEAT_RAMP])
    colors = np.array([c for _, c in HEAT_RAMP], np.float64)
    lut = np.stack([np.interp(pos, stops, colors[:, k]) for k in range(3)], axis=1)
    return np.rint(lut).astype(np.uint8)


def heat_map(expected: np.ndarray, actual: np.ndarray, mask: np.ndarray | None = None,
             scale: int = DEFAULT_SCALE) -> np.ndarray:
    """(h, w, 3) uint8: each pixel's error coloured by :func:`heat_lut`; pixels outside
    ``mask`` are :data:`UNCOVERED`."""
    expected, actual, mask = _check(expected, actual, mask)
    image = heat_lut(scale)[pixel_error(expected, actual)]
    if mask is not None:
        image[~mask] = UNCOVERED
    return image


def _font(px: int) -> ImageFont.ImageFont | ImageFont.FreeTypeFont:
    try:
        return ImageFont.load_default(px)
    except (OSError, TypeError, ValueError):  # no FreeType: the fixed bitmap font
        return ImageFont.load_default()


def _ticks(scale: int) -> list[int]:
    step = next(s for s in (1, 2, 4, 5, 8, 10, 16, 20, 25, 32, 50, 64) if scale / s <= 5)
    return list(range(0, scale, step)) + [scale]


BAR_TEXT = (224, 226, 230)
BAR_BACKGROUND = (18, 20, 24)


def color_bar(width: int, scale: int = DEFAULT_SCALE, text_px: int | None = None
              ) -> np.ndarray:
    """(h, width, 3) uint8: the heat map's colour bar, 0 to ``scale`` levels left to right,
    ticks labelled in levels (the last ">= scale"), and a line saying what the colour is.
    Text ``text_px`` high (default: scaled with ``width``)."""
    text_px = text_px or max(9, round(width / 40))
    gap = max(2, text_px // 3)
    bar_h = max(6, text_px)
    height = gap + bar_h + gap // 2 + 2 * round(text_px * 1.3) + gap
    img = Image.new("RGB", (width, height), BAR_BACKGROUND)
    draw = ImageDraw.Draw(img)
    font = _font(text_px)
    margin = max(gap, round(text_px * 1.2))
    x0, x1 = margin, max(margin + 2, width - margin)
    lut = heat_lut(scale)
    levels = np.clip(np.rint(np.linspace(0, scale, x1 - x0)), 0, 255).astype(np.intp)
    strip = np.repeat(lut[levels][None], bar_h, axis=0)
    img.paste(Image.fromarray(strip), (x0, gap))
    y = gap + bar_h + gap // 2
    for t in _ticks(scale):
        x = x0 + round(t / scale * (x1 - x0 - 1))
        draw.line([(x, gap + bar_h), (x, y)], fill=BAR_TEXT)
        label = f">={t}" if t == scale else str(t)
        tw = draw.textlength(label, font=font)
        draw.text((min(max(0, x - tw / 2), width - tw), y), label, fill=BAR_TEXT, font=font)
    y += round(text_px * 1.3)
    draw.text((x0, y), "pixel error: largest channel |difference|, 8-bit levels",
              fill=BAR_TEXT, font=font)
    return np.asarray(img)


def wrap_text(draw: ImageDraw.ImageDraw, text: str, font: object, width: int,
              separators: tuple[str, ...] = (" ",)) -> list[str]:
    """``text`` broken into lines no wider than ``width`` pixels, at the first of
    ``separators`` it contains (the last one is always used otherwise)."""
    sep = next((s for s in separators if s in text), separators[-1])
    words = text.split(sep)
    lines: list[str] = []
    line = ""
    for word in words:
        trial = f"{line}{sep}{word}" if line else word
        if line and draw.textlength(trial, font=font) > width:
            lines.append(line)
            line = word
        else:
            line = trial
    return [*lines, line] if line else lines


def heat_map_figure(expected: np.ndarray, actual: np.ndarray,
                    mask: np.ndarray | None = None, scale: int = DEFAULT_SCALE,
                    caption: str | None = None) -> np.ndarray:
    """The heat map with its colour bar and a caption under it (default: the
    statistics line of :meth:`Stats.summary`): (h + strip, w, 3) uint8. The top
    (h, w) is exactly :func:`heat_map`."""
    heat = heat_map(expected, actual, mask, scale)
    if caption is None:
        caption = measure(expected, actual, mask).summary()
    w = heat.shape[1]
    bar = color_bar(w, scale)
    text_px = max(9, round(w / 36))
    font = _font(text_px)
    probe = ImageDraw.Draw(Image.new("RGB", (1, 1)))
    margin = max(2, round(text_px * 1.2))
    lines = wrap_text(probe, caption, font, w - 2 * margin)
    line_h = round(text_px * 1.3)
    text = Image.new("RGB", (w, line_h * len(lines) + margin // 2), BAR_BACKGROUND)
    draw = ImageDraw.Draw(text)
    for k, line in enumerate(lines):
        draw.text((margin, k * line_h), line, fill=BAR_TEXT, font=font)
    return np.concatenate([heat, bar, np.asarray(text)], axis=0)
