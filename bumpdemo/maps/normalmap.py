"""Dot3 normal maps from a height field: the article's ``normalmapgen height.tga bump.tga``.

The tool, plus the one encode/decode pair every part of bumpdemo uses
(:func:`encode_normals`, :func:`decode_normals`). Tangent space: +z out of the surface,
+x along +s, +y along +t, brighter is further out; arrays in GL row order. ``scale``
is in texel widths per full height step (:func:`normal_map`). No GL here.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: The differencing schemes. "forward" is what NVIDIA's sample code did.
METHODS: tuple[str, ...] = ("forward", "central", "sobel")

#: The most accurate scheme against analytic height fields (tests/test_normalmap.py
#: measures the ranking: central < sobel < forward in mean and max angular error).
#: Forward differences are exact half a texel away from where they are stored, so
#: their error is first order; central differences are second order and symmetric.
DEFAULT_METHOD: str = "central"

#: A bump strength that suits the shipped 256² assets (the unit: texel widths per full
#: 0→1 height step; see normal_map).
DEFAULT_SCALE: float = 4.0

_F32 = np.float32


@dataclass(frozen=True)
class NormalMap:
    """Level 0 of a Dot3 normal map.

    ``vectors`` are the float32 (h, w, 3) unit normals before quantisation (the exact
    reference for the renderers); ``rgba`` is the uint8 (h, w, 4) texture: the encoded
    (x, y, z) and mag = 255.
    """

    vectors: np.ndarray
    rgba: np.ndarray
    scale: float
    method: str
    wrap: bool

    @property
    def rgb(self) -> np.ndarray:
        """The (h, w, 3) encoded vectors, what ``normalmapgen`` writes to a file."""
        return self.rgba[..., :3]

    @property
    def shape(self) -> tuple[int, int]:
        return self.rgba.shape[:2]  # type: ignore[return-value]


# --------------------------------------------------------------------------- encoding


def encode_normals(vectors: np.ndarray) -> np.ndarray:
    """uint8 (..., 3) bytes ``round(128 + 127·n)`` clipped to [1, 255] (round half up).

    Accepts any finite (..., 3) array; components outside [-1, 1] clip. 0 is never
    produced, which keeps the code symmetric: byte 1 is −1 and byte 255 is +1.
    """
    v = np.asarray(vectors)
    if v.shape[-1:] != (3,):
        raise ValueError(f"encode_normals needs (..., 3) vectors, got shape {v.shape}")
    t = v.astype(_F32, copy=True)
    t *= 127.0
    t += 128.5  # + 0.5 then truncation below = round half up
    np.clip(t, 1.0, 255.0, out=t)
    return t.astype(np.uint8)


def decode_normals(encoded: np.ndarray) -> np.ndarray:
    """float32 (..., 3) vectors ``(byte − 128)/127`` from (..., 3) or (..., 4) bytes.

    The article decodes with ``x/127 − 1``, which does not invert ``128 + 127·n``: it
    maps a flat 128 to +0.0079 instead of 0 (and in C integer arithmetic, where
    ``x/127`` is 0, 1 or 2, it is far worse). We use the matching inverse.
    """
    e = np.asarray(encoded)
    if e.dtype != np.uint8 or e.shape[-1] not in (3, 4):
        raise ValueError(f"decode_normals needs uint8 (..., 3|4) data, got {e.dtype} {e.shape}")
    v = e[..., :3].astype(_F32)
    v -= 128.0
    v /= 127.0  # true division: 127/127 is exactly 1
    return v


def with_magnitude(encoded_rgb: np.ndarray, mag: int | np.ndarray = 255) -> np.ndarray:
    """(h, w, 4) RGBA = (x, y, z, mag) from encoded (h, w, 3) bytes.

    mag = 255 at level 0 is the length the signed mipmaps shrink. The article's
    ``struct DOT3NORMAL { uchar nz, ny, nx, mag; }`` holds the same bytes in BGRA order.
    """
    rgb = np.asarray(encoded_rgb, dtype=np.uint8)
    out = np.empty((*rgb.shape[:-1], 4), dtype=np.uint8)
    out[..., :3] = rgb
    out[..., 3] = mag
    return out


# ------------------------------------------------------------------------ derivatives
# Speed matters (a 1024² map should take a few ms), and on this kind of machine the cost
# is memory traffic and the page faults of fresh full-size temporaries, not arithmetic.
# So the work runs in bands of rows whose temporaries (~256 KiB) stay in cache and are
# recycled by the allocator; only the outputs are full size. Column differences use
# slicing with explicit border columns (no np.roll / np.pad / np.gradient copies); row
# differences pick their two neighbour rows through small index tables.

_BAND_ELEMENTS = 64 * 1024


def _pairs(n: int, kind: str, wrap: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Index tables (a, b) and factors f with ``d[i] = (x[a_i] − x[b_i])·f_i``, for a
    dimension of n texels (rows use a and b; columns only need f, see ``_col_diff``).

    forward: (i+1, i); clamped, the last row uses the backward difference (n−1, n−2).
    central: (i+1, i−1)/2; clamped, the border rows use one-sided differences (f = 1).
    A dimension of one texel has no slope (f = 0).
    """
    i = np.arange(n)
    if kind == "forward":
        if wrap:
            a, b = (i + 1) % n, i
        else:
            a = np.minimum(i + 1, n - 1)
            b = np.maximum(a - 1, 0)
        f = np.ones(n, dtype=_F32)
    else:
        if wrap:
            a, b = (i + 1) % n, (i - 1) % n
            f = np.full(n, 0.5, dtype=_F32)
        else:
            a, b = np.minimum(i + 1, n - 1), np.maximum(i - 1, 0)
            f = (1.0 / np.maximum(a - b, 1)).astype(_F32)
    if n == 1:
        f[:] = 0.0
    return a, b, f


def _smooth_rows(n: int, wrap: bool) -> tuple[np.ndarray, np.ndarray]:
    """Neighbour rows (previous, next) for the Sobel [1, 2, 1] smoothing: wrapped, or
    the edge row repeated."""
    i = np.arange(n)
    if wrap:
        return (i - 1) % n, (i + 1) % n
    return np.maximum(i - 1, 0), np.minimum(i + 1, n - 1)


def _col_diff(x: np.ndarray, kind: str, wrap: bool, out: np.ndarray) -> np.ndarray:
    """Unscaled column differences of a band (the factors come from :func:`_pairs`)."""
    w = x.shape[1]
    if w == 1:
        out.fill(0.0)
    elif kind == "forward":
        np.subtract(x[:, 1:], x[:, :-1], out=out[:, :-1])
        if wrap:
            np.subtract(x[:, 0], x[:, -1], out=out[:, -1])
        else:
            out[:, -1] = out[:, -2]
    else:
        np.subtract(x[:, 2:], x[:, :-2], out=out[:, 1:-1])
        if wrap:
            np.subtract(x[:, 1], x[:, -1], out=out[:, 0])
            np.subtract(x[:, 0], x[:, -2], out=out[:, -1])
        else:
            np.subtract(x[:, 1], x[:, 0], out=out[:, 0])
            np.subtract(x[:, -1], x[:, -2], out=out[:, -1])
    return out


def _smooth_cols(d: np.ndarray, wrap: bool) -> np.ndarray:
    """(d[j−1] + 2·d[j] + d[j+1])/4 along the columns of a band; borders wrap or repeat."""
    w = d.shape[1]
    if w == 1:
        return d
    out = np.add(d, d)
    out[:, 1:-1] += d[:, :-2]
    out[:, 1:-1] += d[:, 2:]
    out[:, 0] += d[:, -1] if wrap else d[:, 0]
    out[:, 0] += d[:, 1]
    out[:, -1] += d[:, -2]
    out[:, -1] += d[:, 0] if wrap else d[:, -1]
    out *= 0.25
    return out


def _take_rows(h: np.ndarray, idx: np.ndarray) -> np.ndarray:
    """h[idx] as a view when idx is a run of consecutive rows, else a (band-size) copy."""
    if idx.size and idx[-1] - idx[0] == idx.size - 1 and np.all(np.diff(idx) == 1):
        return h[idx[0] : idx[-1] + 1]
    return h[idx]


class _Gradient:
    """Per-texel slopes of one height field, computed band by band."""

    def __init__(self, height: np.ndarray, method: str, wrap: bool) -> None:
        if method not in METHODS:
            raise ValueError(f"unknown method {method!r}; use one of {', '.join(METHODS)}")
        h = np.asarray(height, dtype=_F32)
        if h.ndim != 2 or h.size == 0:
            raise ValueError(f"height must be a non-empty 2-D array, got shape {h.shape}")
        if not np.isfinite(np.sum(h, dtype=np.float64)):  # one pass, no temporary
            raise ValueError("height contains NaN or infinity")
        self.h, self.method, self.wrap = h, method, wrap
        kind = "forward" if method == "forward" else "central"
        self.kind = kind
        rows, cols = h.shape
        self.ra, self.rb, self.rf = _pairs(rows, kind, wrap)
        self.cf = _pairs(cols, kind, wrap)[2]
        self.sp, self.sn = _smooth_rows(rows, wrap)
        self.band = max(1, _BAND_ELEMENTS // cols)

    def bands(self):  # noqa: ANN201 - iterator of (r0, r1)
        rows = self.h.shape[0]
        for r0 in range(0, rows, self.band):
            yield r0, min(rows, r0 + self.band)

    def slopes(self, r0: int, r1: int, factor: float) -> tuple[np.ndarray, np.ndarray]:
        """``factor``·(∂h/∂s, ∂h/∂t) for rows r0..r1 (new band-size arrays)."""
        h, kind, wrap = self.h, self.kind, self.wrap
        band = h[r0:r1]
        ds = _col_diff(band, kind, wrap, np.empty_like(band))
        if self.method == "sobel":
            ds += ds
            ds += _col_diff(_take_rows(h, self.sp[r0:r1]), kind, wrap, np.empty_like(band))
            ds += _col_diff(_take_rows(h, self.sn[r0:r1]), kind, wrap, np.empty_like(band))
            ds *= self.cf * (0.25 * factor)
        else:
            ds *= self.cf * factor
        dt = np.subtract(_take_rows(h, self.ra[r0:r1]), _take_rows(h, self.rb[r0:r1]))
        dt *= (self.rf[r0:r1] * factor)[:, None]
        if self.method == "sobel":
            dt = _smooth_cols(dt, wrap)
        return ds, dt


def height_gradient(
    height: np.ndarray, *, method: str = DEFAULT_METHOD, wrap: bool = True
) -> tuple[np.ndarray, np.ndarray]:
    """Per-texel (∂h/∂s, ∂h/∂t) as two float32 (h, w) arrays.

    * "forward": ``h[j+1] − h[j]`` (NVIDIA's sample): cheap, first order, and exact half
      a texel away from where it is stored, so the lighting shifts by half a texel.
    * "central": ``(h[j+1] − h[j−1])/2``: second order and centred.
    * "sobel": central differences smoothed ``[1, 2, 1]/4`` across the other axis (the
      3×3 Sobel kernel divided by 8, so still a per-texel slope): less noise on noisy
      heights, a little blur.

    ``wrap=True`` treats the map as tiling (the torus wraps); ``wrap=False`` uses
    one-sided differences on the borders instead.
    """
    g = _Gradient(height, method, wrap)
    ds, dt = np.empty_like(g.h), np.empty_like(g.h)
    for r0, r1 in g.bands():
        ds[r0:r1], dt[r0:r1] = g.slopes(r0, r1, 1.0)
    return ds, dt


# ------------------------------------------------------------------------- normal map


def _normals(
    height: np.ndarray, scale: float, wrap: bool, method: str, want_vectors: bool
) -> tuple[np.ndarray | None, np.ndarray]:
    scale = float(scale)
    if not np.isfinite(scale):
        raise ValueError(f"scale must be finite, got {scale}")
    # Beyond 1e30 the slopes would overflow float32; the normals are horizontal to
    # float precision long before (z = 1/|slope|), so nothing visible is lost.
    scale = min(max(scale, -1e30), 1e30)
    g = _Gradient(height, method, wrap)
    rows, cols = g.h.shape
    vectors = np.empty((rows, cols, 3), dtype=_F32) if want_vectors else None
    rgba = np.empty((rows, cols, 4), dtype=np.uint8)
    rgba[..., 3] = 255
    for r0, r1 in g.bands():
        gx, gy = g.slopes(r0, r1, -scale)
        with np.errstate(over="ignore"):  # checked right below
            inv = gx * gx
            inv += gy * gy
        inv += 1.0
        if not np.isfinite(inv.max()):  # a slope beyond ~1e19 (huge scale): gx² overflowed
            gx, gy, inv = _steep_normals(gx, gy)
        else:
            np.sqrt(inv, out=inv)
            np.divide(1.0, inv, out=inv)
            gx *= inv
            gy *= inv  # gx, gy, inv are now the unit normal's x, y, z
        for c, comp in enumerate((gx, gy, inv)):
            if vectors is not None:
                vectors[r0:r1, :, c] = comp
            # Encoding without a clip: |comp| ≤ 1 (up to rounding), so 128.5 + 127·comp
            # lies in [1.5, 255.5] and truncation gives round-half-up bytes in [1, 255].
            comp *= 127.0
            comp += 128.5
            rgba[r0:r1, :, c] = comp
    return vectors, rgba


def _steep_normals(gx: np.ndarray, gy: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """normalize(gx, gy, 1) without squaring the slopes (which overflow float32 beyond
    ~1e19): each vector is divided by its largest component first."""
    v = np.stack([gx, gy, np.ones_like(gx)], axis=-1)
    biggest = np.max(np.abs(v), axis=-1, keepdims=True)  # >= 1
    v /= biggest
    v /= np.sqrt(np.sum(v * v, axis=-1, keepdims=True))
    return v[..., 0], v[..., 1], v[..., 2]


def normal_vectors(
    height: np.ndarray, scale: float, *, wrap: bool = True, method: str = DEFAULT_METHOD
) -> np.ndarray:
    """float32 (h, w, 3) unit normals ``normalize(−scale·∂h/∂s, −scale·∂h/∂t, 1)``."""
    vectors, _ = _normals(height, scale, wrap, method, want_vectors=True)
    assert vectors is not None
    return vectors


def normal_map(
    height: np.ndarray,
    scale: float = DEFAULT_SCALE,
    wrap: bool = True,
    method: str = DEFAULT_METHOD,
) -> NormalMap:
    """The Dot3 normal map (unit vectors and their RGBA encoding, mag = 255) of ``height``.

    ``height`` is a float (h, w) array in [0, 1], GL row order (see
    :func:`bumpdemo.maps.heightfield.load_heightfield`). ``rgba`` equals
    ``with_magnitude(encode_normals(vectors))`` bit for bit; it is produced in the same
    pass for speed.

    ``N = normalize(−scale·∂h/∂s, −scale·∂h/∂t, 1)``, derivatives measured **per texel**
    on heights in [0, 1]: ``scale`` is the height of a full black-to-white step in texel
    widths (with 4, a ramp from 0 to 1 over four texels leans at 45°), so the same scale
    gives steeper normals on a coarser map of the same picture, like NVIDIA's tool. A
    height rising toward +s tilts the normal toward −x.
    """
    vectors, rgba = _normals(height, scale, wrap, method, want_vectors=True)
    assert vectors is not None
    return NormalMap(vectors=vectors, rgba=rgba, scale=float(scale), method=method, wrap=wrap)


def normal_map_rgba(
    height: np.ndarray,
    scale: float = DEFAULT_SCALE,
    wrap: bool = True,
    method: str = DEFAULT_METHOD,
) -> np.ndarray:
    """Only the uint8 (h, w, 4) texture of :func:`normal_map` (no float vectors kept)."""
    return _normals(height, scale, wrap, method, want_vectors=False)[1]
