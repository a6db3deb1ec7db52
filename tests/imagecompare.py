"""The one place that compares images (golden tests, backend agreement, the viewer).

The golden tolerance is stated once, here. It is pinned to Mesa's llvmpipe (EGL and
OSMesa give the same rasteriser): a correct change of rendering code reproduces a
golden to within rounding, so the bound is tight — per channel |Δ| ≤ 2/255 on at
least 99.9 % of pixels, and no pixel beyond 32/255. The 0.1 % / 32 allowance is for
edge pixels whose coverage flips with the last bit of a vertex position (different
LLVM versions, vectorisation widths); a real bug (a wrong sign, a missing pass, a
shifted texture) moves far more than 0.1 % of the pixels.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Tolerance:
    per_channel: int = 2  # |Δ| in 8-bit units that counts as "the same"
    fraction: float = 0.999  # share of pixels that must be within per_channel
    max_channel: int = 32  # no pixel may differ by more than this


GOLDEN_TOLERANCE = Tolerance()


@dataclass(frozen=True)
class Comparison:
    ok: bool
    within: float  # share of pixels within per_channel
    max_diff: int
    summary: str


def compare_images(actual: np.ndarray, expected: np.ndarray,
                   tol: Tolerance = GOLDEN_TOLERANCE) -> Comparison:
    """Compare two uint8 images of the same shape under ``tol``."""
    if actual.shape != expected.shape:
        return Comparison(False, 0.0, 255, f"shape {actual.shape} != expected {expected.shape}")
    diff = np.abs(actual.astype(np.int16) - expected.astype(np.int16))
    per_pixel = diff.max(axis=-1) if diff.ndim == 3 else diff
    within = float(np.mean(per_pixel <= tol.per_channel))
    max_diff = int(per_pixel.max(initial=0))
    ok = within >= tol.fraction and max_diff <= tol.max_channel
    summary = (f"{within:.4%} of pixels within {tol.per_channel}/255 (need {tol.fraction:.1%}), "
               f"max |Δ| {max_diff}/255 (allowed {tol.max_channel})")
    return Comparison(ok, within, max_diff, summary)


def diff_image(actual: np.ndarray, expected: np.ndarray, gain: int = 8) -> np.ndarray:
    """An amplified |actual − expected| picture, for a person to look at."""
    diff = np.abs(actual.astype(np.int16) - expected.astype(np.int16)) * gain
    return np.clip(diff, 0, 255).astype(np.uint8)
