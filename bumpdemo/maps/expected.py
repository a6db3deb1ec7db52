"""What each kept map must be, given what defines it: dtype, every level's shape, values.

One declaration per map kind, the test a value loaded from the disk store must pass
before it is used (maps/cached.py); each states what its builder guarantees. Pure
NumPy checks on arrays: no I/O, no building, never raises for a wrong value.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .mipmaps import mip_level_shapes

_F32 = np.float32
Size = tuple[int, int]


def _are(arrays: Sequence[np.ndarray], dtype: type, shapes: Sequence[tuple[int, ...]]
         ) -> bool:
    """Exactly ``len(shapes)`` C-contiguous ndarrays of the native ``dtype``, in order."""
    return len(arrays) == len(shapes) and all(
        isinstance(a, np.ndarray) and a.dtype == np.dtype(dtype) and a.dtype.isnative
        and a.shape == tuple(s) and a.flags.c_contiguous
        for a, s in zip(arrays, shapes, strict=True))


def _within(a: np.ndarray, lo: float, hi: float) -> bool:
    """Every value finite and in [lo, hi] (NaN fails every comparison)."""
    return a.size > 0 and bool(lo <= a.min()) and bool(a.max() <= hi)


def chain_shapes(size: Size, tail: tuple[int, ...] = ()) -> list[tuple[int, ...]]:
    """The shapes of a whole mip chain from ``size`` (rows, columns) down to 1×1."""
    return [(*s, *tail) for s in mip_level_shapes(*size)]


def height_field(arrays: Sequence[np.ndarray], size: Size) -> bool:
    """load_heightfield: float32 ``size``, finite, in [0, 1]."""
    return _are(arrays, np.float32, [size]) and _within(arrays[0], 0.0, 1.0)


def color_texture(arrays: Sequence[np.ndarray], size: Size) -> bool:
    """load_color_texture: uint8 (*size, 3); every byte is a colour."""
    return _are(arrays, np.uint8, [(*size, 3)])


def normal_chain(levels: Sequence[np.ndarray], size: Size, mode: str) -> bool:
    """normal_map_mip_chain(normal_map_rgba(h), mode): uint8 RGBA levels down to 1×1
    (level 0 alone for "none"); encoded vectors never hold byte 0 (encode_normals clips
    to [1, 255]), level 0's mag is 255."""
    shapes = chain_shapes(size, (4,))
    if not _are(levels, np.uint8, shapes[:1] if mode == "none" else shapes):
        return False
    texels = levels[0].view(np.dtype("<u4"))  # (…, 1): mag is the top byte
    return (int(levels[0].min()) >= 1 and int(texels.min()) >= 0xFF000000
            and all(int(lv[..., :3].min()) >= 1 for lv in levels[1:]))


def float_normal_chain(levels: Sequence[np.ndarray], size: Size) -> bool:
    """float_mip_chain(normal_map(h).vectors): float32 (…, 3) levels down to 1×1, means
    of unit vectors, so finite components in [-1, 1] (and a float32 rounding)."""
    return _are(levels, np.float32, chain_shapes(size, (3,))) and all(
        _within(lv, -1.0 - 1e-5, 1.0 + 1e-5) for lv in levels)


def normals(arrays: Sequence[np.ndarray], size: Size) -> bool:
    """normals_of_file: float32 (*size, 3) unit vectors (a float32 rounding) with z > 0."""
    if not _are(arrays, np.float32, [(*size, 3)]) or not _within(arrays[0], -1.0, 1.0):
        return False
    length = np.sqrt(np.einsum("...i,...i->...", arrays[0], arrays[0]))
    return bool(np.abs(length - 1.0).max() <= 1e-5) and bool(arrays[0][..., 2].min() > 0)


def integrated_heights(arrays: Sequence[np.ndarray], size: Size) -> bool:
    """file_heights: float32 ``size`` heights in [0, 1], then three finite figures
    (relief ≥ 0, RMS and max angle in [0°, 180°])."""
    return (len(arrays) == 2 and height_field(arrays[:1], size)
            and _are(arrays[1:], np.float64, [(3,)]) and _within(arrays[1], 0.0, 1e300)
            and bool(arrays[1][1:].max() <= 180.0))


def cube_map(arrays: Sequence[np.ndarray], size: int) -> bool:
    """normalization_cubemap: uint8 (6, size, size, 3), each texel an encoded unit
    vector (bytes 1..255, decoded length 1 within the 8-bit rounding, ≤ √3·0.5/127)
    pointing out of its face (+X, −X, +Y, −Y, +Z, −Z: that axis at least 1/√3)."""
    if not _are(arrays, np.uint8, [(6, size, size, 3)]) or int(arrays[0].min()) < 1:
        return False
    v = arrays[0].astype(_F32)
    v -= 128.0
    v /= 127.0
    length = np.sqrt(np.einsum("...i,...i->...", v, v))
    axes = v[np.arange(6), ..., np.arange(6) // 2]  # (6, size, size): each face's axis
    out = axes * np.array([1, -1] * 3, _F32)[:, None, None]
    return bool(np.abs(length - 1.0).max() <= 0.01) and bool(out.min() >= 0.57)


def emboss_chains(levels: Sequence[np.ndarray], size: Size, half_intensity: bool,
                  quantized: bool) -> bool:
    """emboss_mip_chains, bump levels then inverted ones, each a whole chain of (h, w):
    quantized, uint8 with ``bump ≤ top`` and ``bump + inverted == top`` (128 at half
    intensity, else 255); else float32 bump in [0, 127.5/255], ``bump + inverted`` =
    128/255."""
    shapes = chain_shapes(size)
    n = len(shapes)
    if not _are(levels, np.uint8 if quantized else np.float32, shapes + shapes):
        return False
    pairs = zip(levels[:n], levels[n:], strict=True)
    if quantized:
        top = 128 if half_intensity else 255
        return all(int(b.max()) <= top and bool((np.add(b, i, dtype=np.uint16) == top).all())
                   for b, i in pairs)
    half = 128.0 / 255.0
    return all(_within(b, 0.0, 127.5 / 255.0 + 1e-6)
               and bool(np.abs(b + i - _F32(half)).max() <= 1e-6) for b, i in pairs)
