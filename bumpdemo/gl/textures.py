"""Uploading bumpdemo's NumPy maps as OpenGL textures (thin moderngl glue).

The article's custom mipmaps are "handed to OpenGL level by level with
``glTexImage2D``" instead of letting ``gluBuild2DMipmaps`` average signed vectors as
colours. :func:`upload_mipmapped_2d` does exactly that. Colour and grey textures may
use the driver's box filter (``build_mipmaps``), which is right for them.

All arrays are uploaded **as they are**, in GL row order (row 0 = t = 0): no flips
here. Textures that tile (normal maps, colour, emboss maps on the wrapping torus)
repeat; the cube map clamps.

The cube map filters seamlessly across face edges, unlike 2001 hardware
(docs/techniques.md, "Cube-map seams" says why).
"""

from __future__ import annotations

from collections.abc import Sequence

import moderngl
import numpy as np

from ..maps.mipmaps import mip_level_shapes

GL_TEXTURE_CUBE_MAP_SEAMLESS = 0x884F

LINEAR_MIPMAP = (moderngl.LINEAR_MIPMAP_LINEAR, moderngl.LINEAR)
LINEAR = (moderngl.LINEAR, moderngl.LINEAR)
NEAREST = (moderngl.NEAREST, moderngl.NEAREST)


_DTYPES = {np.dtype(np.uint8): "f1", np.dtype(np.float32): "f4"}


def _image(arr: np.ndarray, what: str) -> tuple[np.ndarray, int, str]:
    """A contiguous (h, w, c) view of a (h, w) or (h, w, c) uint8 or float32 array,
    its channel count and moderngl's dtype name ("f1" or "f4")."""
    a = np.asarray(arr)
    if a.dtype not in _DTYPES:
        raise ValueError(f"{what} must be uint8 or float32, got {a.dtype}")
    if a.ndim == 2:
        a = a[..., None]
    if a.ndim != 3 or not 1 <= a.shape[2] <= 4 or a.shape[0] == 0 or a.shape[1] == 0:
        raise ValueError(f"{what} must be (h, w) or (h, w, 1..4), got shape {np.shape(arr)}")
    return np.ascontiguousarray(a), a.shape[2], _DTYPES[a.dtype]


def upload_mipmapped_2d(
    ctx: moderngl.Context,
    levels: Sequence[np.ndarray],
    *,
    filter: tuple[int, int] = LINEAR_MIPMAP,  # noqa: A002 - moderngl's own name for it
    repeat: bool = True,
    swizzle: str | None = None,
) -> moderngl.Texture:
    """A 2-D texture whose every mip level is the given array, uploaded explicitly.

    ``swizzle="RRR1"`` makes a one-channel map read as (L, L, L, 1), like the period's
    ``GL_LUMINANCE`` textures (the emboss bump maps).

    Levels are uint8 (normal maps: RGBA = x, y, z, mag) or float32 (the exact float
    reference chain of :func:`bumpdemo.maps.mipmaps.float_mip_chain`), all of one dtype.

    ``levels[i]`` must have OpenGL's size for level i (``max(1, w >> i)`` ×
    ``max(1, h >> i)``); a chain may stop before 1×1 (the texture's max level is then
    ``len(levels) − 1``). moderngl 5.13 cannot allocate a level without generating it
    and refuses ``write(level=i)`` beyond the levels it knows, so ``build_mipmaps`` is
    called once purely to allocate storage — every level it produced is then
    overwritten by ours (the readback test checks this byte for byte).
    """
    if len(levels) == 0:
        raise ValueError("upload_mipmapped_2d needs at least one level")
    first, comps, dtype = _image(levels[0], "level 0")
    h, w = first.shape[:2]
    shapes = mip_level_shapes(h, w)
    if len(levels) > len(shapes):
        raise ValueError(f"{len(levels)} levels given; a {w}x{h} texture has {len(shapes)}")
    data = [first]
    for i, lvl in enumerate(levels[1:], start=1):
        a, c, dt = _image(lvl, f"level {i}")
        if a.shape[:2] != shapes[i] or c != comps or dt != dtype:
            raise ValueError(
                f"level {i} is {a.dtype} {a.shape}, expected {first.dtype} {(*shapes[i], comps)}"
            )
        data.append(a)
    tex = ctx.texture((w, h), comps, first, dtype=dtype)
    if len(data) > 1:
        tex.build_mipmaps(0, len(data) - 1)  # allocation only; overwritten below
        for i, a in enumerate(data[1:], start=1):
            tex.write(a, level=i)
    tex.filter = filter if len(data) > 1 else (filter[1], filter[1])
    tex.repeat_x = tex.repeat_y = repeat
    if swizzle is not None:
        tex.swizzle = swizzle
    return tex


def upload_color(
    ctx: moderngl.Context, rgb: np.ndarray, mipmaps: bool = True, *, repeat: bool = True,
    swizzle: str | None = None,
) -> moderngl.Texture:
    """A colour (or grey) texture; its mipmaps come from the driver's box filter (right
    for colour and for heights). ``swizzle`` as for :func:`upload_mipmapped_2d`."""
    a, comps, dtype = _image(rgb, "colour texture")
    tex = ctx.texture((a.shape[1], a.shape[0]), comps, a, dtype=dtype)
    if mipmaps:
        tex.build_mipmaps()
        tex.filter = LINEAR_MIPMAP
    else:
        tex.filter = LINEAR
    tex.repeat_x = tex.repeat_y = repeat
    if swizzle is not None:
        tex.swizzle = swizzle
    return tex


def upload_cubemap(
    ctx: moderngl.Context,
    faces: np.ndarray,
    *,
    filter: tuple[int, int] = LINEAR,  # noqa: A002
    seamless: bool = True,
) -> moderngl.TextureCube:
    """A cube map from uint8 (6, size, size, 1..4) faces in GL order +X, −X, +Y, −Y, +Z, −Z.

    ``seamless=True`` enables ``GL_TEXTURE_CUBE_MAP_SEAMLESS`` on ``ctx`` (context-wide;
    see the module docstring for why it is the default).
    """
    f = np.asarray(faces)
    if f.dtype != np.uint8 or f.ndim != 4 or f.shape[0] != 6 or f.shape[1] != f.shape[2]:
        raise ValueError(
            f"cube map faces must be uint8 (6, size, size, c), got {f.dtype} {f.shape}"
        )
    if not 1 <= f.shape[3] <= 4 or f.shape[1] == 0:
        raise ValueError(f"cube map faces must have 1..4 channels, got shape {f.shape}")
    size = f.shape[1]
    tex = ctx.texture_cube((size, size), f.shape[3], np.ascontiguousarray(f))
    tex.filter = filter
    if seamless:
        ctx.enable_direct(GL_TEXTURE_CUBE_MAP_SEAMLESS)
    return tex
