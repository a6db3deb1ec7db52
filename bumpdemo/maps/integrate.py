"""Heights from a normal map, for emboss (which needs heights): Frankot–Chellappa.

The least-squares surface whose central-difference slopes are the normals' (the
slopes :mod:`.normalmap` differentiates with), solved in one FFT as for a tiling map.
A map bumpdemo made from a height field gives that field back up to a constant (and
the checkerboard central differences cannot see). Figures: docs/normal-maps.md. No GL.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .normalmap import decode_normals, normal_map

_F32 = np.float32
#: Normals flatter than this z are taken as this steep (slopes at most ~1000 per texel).
MIN_Z = 1e-3


def slopes(normals: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(∂h/∂s, ∂h/∂t) per texel, float64: a normal ``(x, y, z)`` leans as
    ``normalize(−∂h/∂s, −∂h/∂t, 1)`` (:func:`~bumpdemo.maps.normalmap.normal_map`)."""
    n = np.asarray(normals, dtype=np.float64)
    z = np.maximum(n[..., 2], MIN_Z)
    return -n[..., 0] / z, -n[..., 1] / z


def _symbols(rows: int, cols: int) -> tuple[np.ndarray, np.ndarray]:
    """The Fourier symbols ``i·sin ω`` of the wrapped central difference along s, t."""
    ds = 1j * np.sin(2 * np.pi * np.fft.fftfreq(cols))[None, :]
    dt = 1j * np.sin(2 * np.pi * np.fft.fftfreq(rows))[:, None]
    return ds, dt


def integrate_slopes(gs: np.ndarray, gt: np.ndarray) -> np.ndarray:
    """float64 heights h (mean 0, in texel widths) minimising
    ``Σ (D_s h − gs)² + (D_t h − gt)²`` over tiling maps, D the central differences:
    ``ĥ = (conj(D̂_s)·ĝs + conj(D̂_t)·ĝt) / (|D̂_s|² + |D̂_t|²)``, 0 where that is 0/0."""
    rows, cols = gs.shape
    ds, dt = _symbols(rows, cols)
    denominator = (ds * ds.conj()).real + (dt * dt.conj()).real
    numerator = ds.conj() * np.fft.fft2(gs) + dt.conj() * np.fft.fft2(gt)
    blind = denominator < 1e-12  # the mean, and the checkerboards D cannot see
    spectrum = np.where(blind, 0.0, numerator / np.where(blind, 1.0, denominator))
    return np.fft.ifft2(spectrum).real


def central_slopes(h: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Wrapped central differences (∂h/∂s, ∂h/∂t) of a float64 height field."""
    return ((np.roll(h, -1, axis=1) - np.roll(h, 1, axis=1)) / 2,
            (np.roll(h, -1, axis=0) - np.roll(h, 1, axis=0)) / 2)


@dataclass(frozen=True)
class Integration:
    """Heights integrated from normals, and how well they explain them.

    ``heights``: float32 in [0, 1] (the relief stretched to the full range, as emboss
    wants a height field); ``relief``: the range before that, in texel widths;
    ``rms_degrees`` / ``max_degrees``: the angle between the file's normals and those
    of the integrated surface (0 for a field's own normals; what a map that is no
    surface's gradient, or does not tile, costs).
    """

    heights: np.ndarray
    relief: float
    rms_degrees: float
    max_degrees: float


def integrate_normals(normals: np.ndarray) -> Integration:
    """:class:`Integration` of float (h, w, 3) unit normals, GL row order."""
    gs, gt = slopes(normals)
    h = integrate_slopes(gs, gt)
    lo, hi = float(h.min()), float(h.max())
    relief = hi - lo
    unit = (h - lo) / relief if relief > 0 else np.zeros_like(h)
    ps, pt = central_slopes(h)
    dot = (ps * gs + pt * gt + 1.0) / np.sqrt((ps * ps + pt * pt + 1.0)
                                             * (gs * gs + gt * gt + 1.0))
    angle = np.degrees(np.arccos(np.clip(dot, -1.0, 1.0)))
    return Integration(heights=np.clip(unit, 0.0, 1.0).astype(_F32), relief=relief,
                       rms_degrees=float(np.sqrt(np.mean(angle * angle))),
                       max_degrees=float(angle.max()))


def round_trip_error(height: np.ndarray, scale: float) -> tuple[float, float]:
    """RMS and largest error, in the height field's units (its range is [0, 1]), of the
    heights integrated from ``height``'s 8-bit normal map at ``scale``, up to a constant
    (the figure the error budget states for emboss with a normal map)."""
    h = np.asarray(height, dtype=np.float64)
    found = integrate_normals(decode_normals(normal_map(h, scale).rgb))
    back = found.heights * (found.relief / scale)
    error = (back - back.mean()) - (h - h.mean())
    return float(np.sqrt(np.mean(error * error))), float(np.abs(error).max())
