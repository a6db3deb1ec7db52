"""Mipmaps for normal maps: the article's "custom mipmaps" versus ``gluBuild2DMipmaps``.

Averaging a normal map's bytes as colours shortens the vectors wrongly; the article's
fix, :func:`signed_mip_chain`, sums weighted decoded neighbours and stores the
normalised sum with its length as mag. Also the colour and float chains. Levels are
exact integer arithmetic, GL row order, RGBA = (x, y, z, mag). No GL here.
"""

from __future__ import annotations

import numpy as np

#: How a Dot3 normal map's mip levels are made: the article's signed chain, the
#: colour average ``gluBuild2DMipmaps`` would give (for comparison), or level 0 alone.
MIPMAP_MODES: tuple[str, ...] = ("signed", "naive", "none")

_F32 = np.float32
_BAND_TEXELS = 64 * 1024  # output texels per band: temporaries of ~0.5 MiB, cache-sized


def is_power_of_two(n: int) -> bool:
    """Whether ``n`` is 1, 2, 4, …: what GL 1.x textures and halving mip chains need."""
    return n >= 1 and n & (n - 1) == 0


def next_power_of_two(n: int) -> int:
    """The smallest power of two ≥ n (n ≥ 1): the size a map is resampled to."""
    if n < 1:
        raise ValueError(f"size must be at least 1, got {n}")
    return 1 << (int(n) - 1).bit_length()


def mip_level_shapes(height: int, width: int) -> list[tuple[int, int]]:
    """(rows, cols) of every level down to 1×1, as OpenGL sizes them."""
    shapes = [(height, width)]
    while shapes[-1] != (1, 1):
        h, w = shapes[-1]
        shapes.append((max(1, h // 2), max(1, w // 2)))
    return shapes


def _check_level0(rgba: np.ndarray, channels: tuple[int, ...], what: str) -> np.ndarray:
    a = np.asarray(rgba)
    if a.ndim != 3 or a.shape[2] not in channels or a.size == 0:
        raise ValueError(f"{what} needs an (h, w, {'|'.join(map(str, channels))}) array, "
                         f"got shape {a.shape}")
    h, w = a.shape[:2]
    if not (is_power_of_two(h) and is_power_of_two(w)):
        raise ValueError(
            f"{what} needs power-of-two sides, got {w}x{h}; load maps with "
            "bumpdemo.maps.heightfield, which resamples to powers of two"
        )
    return a


def _signed_level(src: np.ndarray) -> np.ndarray:
    """One level of the article's signed mipmap from the level above (uint8 RGBA).

    Works channel by channel on 2-D planes: NumPy loops over an innermost axis of
    length 3 one short run at a time, which made the interleaved version ten times
    slower.
    """
    h, w = src.shape[:2]
    fh, fw = (2 if h > 1 else 1), (2 if w > 1 else 1)
    children = fh * fw
    h2, w2 = h // fh, w // fw
    out = np.empty((h2, w2, 4), dtype=np.uint8)
    band = max(1, _BAND_TEXELS // w2)
    for o0 in range(0, h2, band):
        o1 = min(h2, o0 + band)
        block = src[o0 * fh : o1 * fh]
        mag = block[..., 3].astype(np.int16)
        sums = []
        for c in range(3):
            # (byte − 128)·mag = 127·255 · (decoded·mag/255), exactly, in integers:
            # |(byte − 128)·mag| ≤ 127·255 = 32385 fits int16; the sums need int32.
            v = np.subtract(block[..., c], 128, dtype=np.int16)
            v *= mag
            if fh == 2:
                v = np.add(v[0::2], v[1::2], dtype=np.int32)
            if fw == 2:
                v = np.add(v[:, 0::2], v[:, 1::2], dtype=np.int32)
            sums.append(v.astype(_F32))  # the weighted sum, times 127·255
        sx, sy, sz = sums
        l2 = sx * sx
        l2 += sy * sy
        l2 += sz * sz
        length = np.sqrt(l2)
        zero = l2 == 0.0
        inv = np.divide(127.0, length, out=np.zeros_like(length), where=~zero)
        ob = out[o0:o1]
        for c, (comp, flat) in enumerate(zip(sums, (128.5, 128.5, 255.5), strict=True)):
            comp *= inv
            comp += 128.5  # unit vector: bytes in [1, 255] after truncation, no clip needed
            comp[zero] = flat  # a cancelled sum becomes flat (0, 0, 1) ...
            ob[..., c] = comp
        # mag = 255·|sum/children| rounded = |scaled sum|/(127·children) rounded; 0 if zero.
        length *= 1.0 / (127.0 * children)
        length += 0.5
        np.minimum(length, 255.0, out=length)
        ob[..., 3] = length
    return out


def signed_mip_chain(rgba_level0: np.ndarray) -> list[np.ndarray]:
    """The article's normal-map mipmaps: every level from level 0 down to 1×1.

    ``rgba_level0`` is a uint8 (h, w, 4) map (x, y, z, mag) with power-of-two sides;
    the result starts with (a copy of) it.

    Each level from the one above: decode the 2×2 neighbours to [-1, 1]³, weight each by
    its ``mag/255``, sum; store ``normalize(sum)`` as ``128 + 127·n`` and
    ``mag = min(255, 255·|sum|/4)``. Once one side is 1 the other keeps halving (GL's
    ``max(1, w >> i)``) from 2 neighbours, ``mag = min(255, 255·|sum|/2)``: mag is always
    255 × the length of the mean weighted vector, so a flat region keeps 255. A sum of
    zero (opposite normals) stores (0, 0, 1) with mag 0: defined, and contributing
    nothing. ``(x − 128)·mag`` fits 16 bits and four of them 32, so a sum is zero exactly
    when the vectors cancel. The article's code decodes with ``x/127 − 1`` (we use
    ``(x − 128)/127``), and its ``min(255, 255*1*0.25)`` is a misprint of
    ``255*l*0.25`` with ``l = |sum|``.
    """
    a = _check_level0(rgba_level0, (4,), "signed_mip_chain")
    if a.dtype != np.uint8:
        raise ValueError(f"signed_mip_chain needs uint8 data, got {a.dtype}")
    levels = [np.array(a, copy=True)]
    while levels[-1].shape[:2] != (1, 1):
        levels.append(_signed_level(levels[-1]))
    return levels


def _box(x: np.ndarray) -> tuple[np.ndarray, int]:
    """Sum of each texel's 2×2 (or 2×1 / 1×2) children and how many there are."""
    h, w = x.shape[:2]
    n = 1
    if h > 1:
        x = x[0::2] + x[1::2]
        n *= 2
    if w > 1:
        x = x[:, 0::2] + x[:, 1::2]
        n *= 2
    return x, n


def naive_mip_chain(rgba_level0: np.ndarray) -> list[np.ndarray]:
    """What ``gluBuild2DMipmaps`` makes of a normal map: per-channel box averages of the
    bytes, rounded like GLU's ``halveImage`` (``(a + b + c + d + 2)/4``).

    Kept as the article's counter-example: the vectors come out neither unit length nor
    shortened consistently, and alpha (mag) is averaged too, so it stays 255.
    Works on any number of channels.
    """
    a = _check_level0(rgba_level0, (1, 2, 3, 4), "naive_mip_chain")
    if a.dtype != np.uint8:
        raise ValueError(f"naive_mip_chain needs uint8 data, got {a.dtype}")
    levels = [np.array(a, copy=True)]
    while levels[-1].shape[:2] != (1, 1):
        s, n = _box(levels[-1].astype(np.uint16))
        s += n // 2
        s //= n
        levels.append(s.astype(np.uint8))
    return levels


def color_mip_chain(rgb_level0: np.ndarray) -> list[np.ndarray]:
    """A colour (or grey) texture's box-filtered mip chain, down to 1×1, in uint8.

    Each level halves the one above along x, then along y, each halving taking the mean
    of two texels rounded half up: ``(a + b + 1) >> 1``. That is a box filter with
    llvmpipe's rounding (its ``glGenerateMipmap`` is two such lerps; this gives its
    levels bit for bit), made here so that the levels are the same on every driver and
    the driver compiles no mipmap generator for them.
    """
    a = _check_level0(rgb_level0, (1, 2, 3, 4), "color_mip_chain")
    if a.dtype != np.uint8:
        raise ValueError(f"color_mip_chain needs uint8 data, got {a.dtype}")
    level = a.astype(np.uint16)
    levels = [np.ascontiguousarray(a)]
    while level.shape[:2] != (1, 1):
        if level.shape[1] > 1:
            level = (level[:, 0::2] + level[:, 1::2] + 1) >> 1
        if level.shape[0] > 1:
            level = (level[0::2] + level[1::2] + 1) >> 1
        levels.append(level.astype(np.uint8))
    return levels


def float_mip_chain(vectors: np.ndarray) -> list[np.ndarray]:
    """Exact reference: plain means of the float vectors, *not* renormalised.

    Level k holds the mean of the level-0 normals under each texel, so its direction is
    what the signed chain stores in RGB and its length what it stores in mag (up to 8-bit
    rounding): ``decode(signed[k])·mag/255 ≈ float[k]``. Useful for a trilinear exact
    reference renderer and for testing :func:`signed_mip_chain`.
    """
    a = _check_level0(vectors, (3,), "float_mip_chain")
    levels = [np.asarray(a, dtype=_F32).copy()]
    while levels[-1].shape[:2] != (1, 1):
        s, n = _box(levels[-1])
        s *= 1.0 / n
        levels.append(s)
    return levels


def normal_map_mip_chain(rgba_level0: np.ndarray, mode: str) -> list[np.ndarray]:
    """The levels of a Dot3 normal map for ``mode`` (one of :data:`MIPMAP_MODES`)."""
    if mode == "signed":
        return signed_mip_chain(rgba_level0)
    if mode == "naive":
        return naive_mip_chain(rgba_level0)
    if mode == "none":
        return [np.asarray(rgba_level0)]
    raise ValueError(f"mipmaps must be one of {', '.join(MIPMAP_MODES)}, got {mode!r}")
