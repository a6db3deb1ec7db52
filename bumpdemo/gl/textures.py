"""Uploading bumpdemo's NumPy maps as OpenGL textures (thin moderngl glue).

Every mip level is handed to GL explicitly (:func:`upload_mipmapped_2d`,
:func:`upload_color`), as the article's custom mipmaps are; only float grey textures
keep the driver's filter. Arrays are uploaded as they are, in GL row order (no flips
here); tiling textures repeat, the cube map clamps and filters seamlessly.
"""

from __future__ import annotations

import ctypes
import weakref
from collections.abc import Sequence

import moderngl
import numpy as np

from ..errors import BumpdemoError
from ..maps.mipmaps import color_mip_chain, is_power_of_two, mip_level_shapes
from .context import make_current

GL_TEXTURE_CUBE_MAP_SEAMLESS = 0x884F

LINEAR_MIPMAP = (moderngl.LINEAR_MIPMAP_LINEAR, moderngl.LINEAR)
LINEAR = (moderngl.LINEAR, moderngl.LINEAR)
NEAREST = (moderngl.NEAREST, moderngl.NEAREST)


_DTYPES = {np.dtype(np.uint8): "f1", np.dtype(np.float32): "f4"}

GL_TEXTURE_2D = 0x0DE1
GL_TEXTURE0 = 0x84C0
GL_TEXTURE_MAX_LEVEL = 0x813D
GL_TEXTURE_INTERNAL_FORMAT, GL_TEXTURE_WIDTH = 0x1003, 0x1000
GL_UNPACK_ALIGNMENT, GL_PACK_ALIGNMENT = 0x0CF5, 0x0D05
_FORMATS = {1: 0x1903, 2: 0x8227, 3: 0x1907, 4: 0x1908}  # GL_RED, GL_RG, GL_RGB, GL_RGBA
_TYPES = {"f1": 0x1401, "f4": 0x1406}  # GL_UNSIGNED_BYTE, GL_FLOAT

_u, _i, _p = ctypes.c_uint, ctypes.c_int, ctypes.c_void_p
_SIGNATURES = {  # name: (result, arguments)
    "glActiveTexture": (None, (_u,)),
    "glBindTexture": (None, (_u, _u)),
    "glPixelStorei": (None, (_u, _i)),
    "glTexParameteri": (None, (_u, _u, _i)),
    "glGetTexLevelParameteriv": (None, (_u, _i, _u, ctypes.POINTER(_i))),
    "glTexImage2D": (None, (_u, _i, _i, _i, _i, _i, _u, _u, _p)),
    "glGetTexImage": (None, (_u, _i, _u, _u, _p)),
    "glGetError": (_u, ()),
}


class _RawGL:
    """The handful of GL 1.x entry points moderngl 5.13 does not expose, from the
    context's own loader (the one moderngl loaded everything else with)."""

    def __init__(self, load) -> None:  # noqa: ANN001 - glcontext's load(name) -> address
        for name, (result, args) in _SIGNATURES.items():
            address = load(name)
            if not address:
                raise LookupError(name)
            setattr(self, name[2:], ctypes.CFUNCTYPE(result, *args)(address))

    def bind(self, ctx: moderngl.Context, tex: moderngl.Texture) -> None:
        """Bind ``tex`` on moderngl's scratch unit (which moderngl rebinds before use),
        with no GL error left over from before."""
        for _ in range(8):  # glGetError hands one flag a call; a lost context repeats
            if not self.GetError():
                break
        self.ActiveTexture(GL_TEXTURE0 + ctx.default_texture_unit)
        self.BindTexture(GL_TEXTURE_2D, tex.glo)

    def check(self, what: str) -> None:
        """Raise moderngl.Error (what moderngl raises for its own calls) if GL failed."""
        error = self.GetError()
        if error:
            raise moderngl.Error(f"{what} failed (GL error 0x{error:04x})")


#: Per context (weakly: a released context's entry goes with it, and a new context
#: never finds another's, possibly another library's, function pointers).
_RAW: weakref.WeakKeyDictionary[moderngl.Context, _RawGL | None] = weakref.WeakKeyDictionary()


def _raw_gl(ctx: moderngl.Context) -> _RawGL | None:
    """The raw entry points for ``ctx``, or None where its loader cannot give them."""
    if ctx not in _RAW:
        loader = getattr(ctx.mglo, "_context", None)
        # moderngl asks its loaders for load_opengl_function (glcontext's also have load)
        load = getattr(loader, "load_opengl_function", None) or getattr(loader, "load", None)
        try:
            _RAW[ctx] = _RawGL(load)
        except (AttributeError, LookupError, TypeError):
            _RAW[ctx] = None
    return _RAW[ctx]


def _write_levels(ctx: moderngl.Context, tex: moderngl.Texture, data: list[np.ndarray]
                  ) -> None:
    """Levels 1.. of ``tex`` (level 0 is already there) set to ``data[1:]``; a level GL
    cannot take is one line (BumpdemoError), as a frame it cannot allocate is."""
    raw = _raw_gl(ctx)
    if raw is None:
        tex.build_mipmaps(0, len(data) - 1)  # allocation only; overwritten below
        for i, a in enumerate(data[1:], start=1):
            tex.write(a, level=i)
        return
    raw.bind(ctx, tex)
    internal = ctypes.c_int()
    raw.GetTexLevelParameteriv(GL_TEXTURE_2D, 0, GL_TEXTURE_INTERNAL_FORMAT,
                               ctypes.byref(internal))
    raw.PixelStorei(GL_UNPACK_ALIGNMENT, 1)
    for i, a in enumerate(data[1:], start=1):
        raw.TexImage2D(GL_TEXTURE_2D, i, internal.value, a.shape[1], a.shape[0], 0,
                       _FORMATS[a.shape[2]], _TYPES[tex.dtype], a.ctypes.data)
    raw.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, len(data) - 1)
    try:
        raw.check(f"uploading {len(data) - 1} mip levels")
    except moderngl.Error as exc:
        tex.release()
        raise BumpdemoError(f"cannot make a {tex.width}x{tex.height} texture ({exc}); out of "
                            "GL memory? use smaller maps") from None


def read_level(ctx: moderngl.Context, tex: moderngl.Texture, level: int) -> np.ndarray:
    """Level ``level`` of a 2-D texture made here, as a (h, w, components) array of its
    dtype, whether or not moderngl knows the level exists (``ctx`` made current first)."""
    make_current(ctx)
    dtype = np.dtype(np.uint8 if tex.dtype == "f1" else np.float32)
    w, h = max(1, tex.width >> level), max(1, tex.height >> level)
    raw = _raw_gl(ctx)
    if raw is None:
        data = tex.read(level=level, alignment=1)
        return np.frombuffer(data, dtype).reshape(h, w, tex.components).copy()
    raw.bind(ctx, tex)
    width = ctypes.c_int()
    raw.GetTexLevelParameteriv(GL_TEXTURE_2D, level, GL_TEXTURE_WIDTH, ctypes.byref(width))
    raw.check(f"reading mip level {level}")
    if width.value != w:  # 0: a level the chain does not have
        raise moderngl.Error(f"reading mip level {level}: the texture has no such level")
    out = np.empty((h, w, tex.components), dtype)
    raw.PixelStorei(GL_PACK_ALIGNMENT, 1)
    raw.GetTexImage(GL_TEXTURE_2D, level, _FORMATS[tex.components], _TYPES[tex.dtype],
                    out.ctypes.data)
    raw.check(f"reading mip level {level}")
    return out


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
    ``len(levels) − 1``). Levels past 0 go through ``glTexImage2D`` itself, loaded from
    the context's GL loader (:class:`_RawGL`: moderngl 5.13 cannot allocate a level
    without generating it); without such a loader every level is written over
    ``build_mipmaps``' (the read-back test checks every level byte for byte).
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
        _write_levels(ctx, tex, data)
    tex.filter = filter if len(data) > 1 else (filter[1], filter[1])
    tex.repeat_x = tex.repeat_y = repeat
    if swizzle is not None:
        tex.swizzle = swizzle
    return tex


def upload_color(
    ctx: moderngl.Context, rgb: np.ndarray, mipmaps: bool = True, *, repeat: bool = True,
    swizzle: str | None = None,
) -> moderngl.Texture:
    """A colour (or grey) texture with box-filtered mipmaps (right for colour and for
    heights): :func:`~bumpdemo.maps.mipmaps.color_mip_chain` for 8-bit data with
    power-of-two sides, the driver's filter otherwise. ``swizzle`` as for
    :func:`upload_mipmapped_2d`."""
    a, comps, dtype = _image(rgb, "colour texture")
    if mipmaps and dtype == "f1" and all(map(is_power_of_two, a.shape[:2])):
        return upload_mipmapped_2d(ctx, color_mip_chain(a), repeat=repeat, swizzle=swizzle)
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
    docs/techniques.md, "Cube-map seams", says why it is the default).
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
