"""Offset (DSDT) maps for environment-mapped bump mapping: the height field's slopes.

``ds, dt`` = −(∂h/∂s, ∂h/∂t) per texel, divided by the map's steepest slope so that they
fill the signed range [−1, 1] of a DSDT8 texture; the offset matrix carries that slope
and the bump scale back (techniques/embm). MAG is the bumped normal's z, the luminance of
the scale form. A normal map given instead has its own tilts. No GL here.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .normalmap import height_gradient, normal_vectors

#: A flat height field still gets a unit of slope (its DSDT is 0 everywhere anyway).
MIN_SLOPE = 1e-12


@dataclass(frozen=True)
class DsdtMap:
    """Level 0 of an offset map: ``dsdt`` float64 (h, w, 2) in [−1, 1] (GL row order),
    ``slope`` the steepest |∂h/∂s| or |∂h/∂t| per texel it was divided by."""

    dsdt: np.ndarray
    slope: float


def dsdt_map(height: np.ndarray) -> DsdtMap:
    """The normalised slopes of ``height`` (float (h, w) in [0, 1], a tiling map), central
    differences as the normal maps: ``scale·slope·dsdt`` is −scale·∇h, the tangent-plane
    tilt (x/z, y/z) of the normal map of the same scale."""
    gs, gt = height_gradient(np.asarray(height, np.float32))
    d = -np.stack([gs, gt], axis=-1).astype(np.float64)
    slope = max(float(np.abs(d).max(initial=0.0)), MIN_SLOPE)
    return DsdtMap(d / slope, slope)


def dsdt_of_normals(normals: np.ndarray) -> DsdtMap:
    """The normalised tilts (x/z, y/z) of unit ``normals`` (h, w, 3), for a normal map
    given instead of a height field: ``slope·dsdt`` is its tangent-plane tilt (z kept
    above 1e-3, a normal 89.9° from the surface's)."""
    n = np.asarray(normals, np.float64)
    d = n[..., :2] / np.maximum(n[..., 2:], 1e-3)
    slope = max(float(np.abs(d).max(initial=0.0)), MIN_SLOPE)
    return DsdtMap(d / slope, slope)


def magnitude_map(height: np.ndarray, scale: float) -> np.ndarray:
    """float64 (h, w) in [0, 1]: the z of the unit normal of bump scale ``scale`` (1 where
    flat, smaller on slopes), the MAG of the luminance-scaled form."""
    return normal_vectors(np.asarray(height, np.float32), scale)[..., 2].astype(np.float64)


def quantize_signed8(values: np.ndarray) -> np.ndarray:
    """Signed 8-bit storage as a GL upload keeps it: round(127·v)/127, clamped to ±1."""
    return np.clip(np.round(np.asarray(values, np.float64) * 127.0), -127.0, 127.0) / 127.0


def quantize_unsigned8(values: np.ndarray) -> np.ndarray:
    """Unsigned 8-bit storage: round(255·v)/255 in [0, 1]."""
    return np.clip(np.round(np.asarray(values, np.float64) * 255.0), 0.0, 255.0) / 255.0
