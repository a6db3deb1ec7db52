"""The two textures of emboss bump mapping: the bump map and the inverted bump map.

The article's three-pass emboss technique approximates the diffuse term by
``F_d + m``, with the slope ``m`` taken as the difference between the height H0 at the
pixel and the height H1 a little way toward the light. Pass 1 draws the bump texture
(H) with the original texture coordinates, pass 2 *adds* (``glBlendFunc(GL_ONE,
GL_ONE)``) the inverted bump texture (1 − H) with shifted coordinates, pass 3
multiplies in the lit colour with ``GL_DST_COLOR, GL_SRC_COLOR`` (= 2·src·dst).

The article's text calls the slope ``m = H1 − H0``, but its passes add H0 and 1 − H1,
i.e. compute ``H0 − H1`` — and that is the right sign: where the surface rises toward
the light (H1 > H0) it faces away from the light and must get darker.

Written literally, passes 1 + 2 give ``1 + H0 − H1``, which the 8-bit framebuffer
clamps at 1 — every slope facing the light is lost. NeHe's lesson 22 (the period
reference; docs/techniques.md, "Emboss bump mapping") therefore stores both textures
at **half intensity**: pass 1 writes H0/2, pass 2 adds (1 − H1)/2, the sum
``½ + (H0 − H1)/2`` never clamps, and pass 3's doubling restores
``lit colour · (1 + H0 − H1)``. That is the default here.

Bytes: ``bump = round(255·H/2)`` (0..128, round half up) and ``inverted = 128 − bump``,
so ``bump + inverted`` is exactly 128 (≈ ½) for every texel. Rounding H/2 and
(1 − H)/2 separately would make flat areas (H0 = H1) alternate between 127 and 128
with the height — a ±1/255 ripple, doubled by pass 3. With ``half_intensity=False``:
``bump = round(255·H)``, ``inverted = 255 − bump``.

Both are uint8 (h, w) single-channel (grey) textures in GL row order; upload them
with :func:`bumpdemo.gl.textures.upload_mipmapped_2d` and ``swizzle="RRR1"``, which
makes them read as (L, L, L, 1) like the period's ``GL_LUMINANCE`` textures.
"""

from __future__ import annotations

import numpy as np


def emboss_maps(height: np.ndarray, half_intensity: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """(bump, inverted) uint8 (h, w) textures from a float height field in [0, 1].

    See the module docstring for the half-intensity scheme and the exact bytes.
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
