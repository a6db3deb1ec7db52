"""The two textures of emboss bump mapping: the bump map and the inverted bump map.

Pass 1 draws the bump texture H, pass 2 adds the inverted one (1 − H) at coordinates
shifted toward the light, pass 3 doubles in the lit colour: ``colour·(1 + H0 − H1)``.
Both are stored at half intensity by default (NeHe lesson 22), so the sum never
clamps. uint8 (h, w) grey textures in GL row order. No GL here.
"""

from __future__ import annotations

import numpy as np


def emboss_maps(height: np.ndarray, half_intensity: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """(bump, inverted) uint8 (h, w) textures from a float height field in [0, 1].

    Half intensity: pass 1 writes H0/2, pass 2 adds (1 − H1)/2, the sum
    ``½ + (H0 − H1)/2`` never clamps in an 8-bit framebuffer, and pass 3's doubling
    restores ``lit colour · (1 + H0 − H1)``. Bytes: ``bump = round(255·H/2)`` (0..128,
    round half up) and ``inverted = 128 − bump``, so the two always sum to exactly 128
    (rounding both halves separately would ripple flat areas by ±1/255). With
    ``half_intensity=False``: ``bump = round(255·H)``, ``inverted = 255 − bump``. Upload
    with ``swizzle="RRR1"`` to read them as the period's ``GL_LUMINANCE`` textures.
    """
    h = np.asarray(height)
    if h.ndim != 2 or h.size == 0:
        raise ValueError(f"height must be a non-empty 2-D array, got shape {h.shape}")
    if not np.issubdtype(h.dtype, np.floating):
        raise ValueError(f"height must be float in [0, 1] (see load_heightfield), got {h.dtype}")
    if not np.all(np.isfinite(h)):
        raise ValueError("height contains NaN or infinity")
    top = 128 if half_intensity else 255
    b = np.clip(h, 0.0, 1.0).astype(np.float32)
    b *= 255.0 / 2.0 if half_intensity else 255.0
    b += 0.5
    bump = np.minimum(b, top).astype(np.uint8)
    inverted = (top - bump).astype(np.uint8)
    return bump, inverted


def emboss_maps_float(height: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The half-intensity (bump, inverted) maps unquantised, float32 in [0, 128/255]:
    what the report's error budget uses to measure the 8-bit heights on their own."""
    bump = (np.clip(np.asarray(height, dtype=np.float32), 0.0, 1.0)
            * np.float32(127.5 / 255.0))
    return bump, (np.float32(128.0 / 255.0) - bump).astype(np.float32)


def emboss_mip_chains(
    height: np.ndarray, half_intensity: bool = True, *, quantized: bool = True
) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """Mip chains of (bump, inverted) that stay complementary at *every* level.

    A box filter that rounds each level of each texture on its own (the driver's
    ``build_mipmaps``, or :func:`~bumpdemo.maps.mipmaps.color_mip_chain`) lets those
    roundings pile up level by level: measured on llvmpipe, bump + inverted
    drifted up to 136/255 instead of 128 at the smaller levels, which shows as a
    brightening of minified emboss regions even with no shift at all. Here the
    *heights* are box-averaged in float and each level is encoded with
    :func:`emboss_maps`, so ``bump + inverted`` is exactly 128 (or 255) everywhere.
    ``quantized=False`` encodes with :func:`emboss_maps_float` instead (half intensity).
    """
    level = np.asarray(height, dtype=np.float32)
    bumps, inverted = [], []
    while True:
        b, i = emboss_maps(level, half_intensity) if quantized else emboss_maps_float(level)
        bumps.append(b)
        inverted.append(i)
        if level.shape == (1, 1):
            return bumps, inverted
        if level.shape[0] > 1:
            level = 0.5 * (level[0::2] + level[1::2])
        if level.shape[1] > 1:
            level = 0.5 * (level[:, 0::2] + level[:, 1::2])
