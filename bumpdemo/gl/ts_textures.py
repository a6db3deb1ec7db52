"""Uploading texture-shader :class:`~bumpdemo.texture_shaders.Texture` records to GL.

Every format is stored as RGBA32F holding the record's stored components in order (the
GLSL of :mod:`bumpdemo.texture_shaders.glsl` maps them), so the GPU filters the twin's
exact values. moderngl has no 1D or rectangle target: 1D is a one-row 2-D texture and a
rectangle a 2-D texture read at (s/w, t/h); GL_CLAMP is :func:`wrap_enum`'s.
"""

from __future__ import annotations

import ctypes
from collections.abc import Iterable

import moderngl
import numpy as np

from ..errors import BumpdemoError
from ..texture_shaders.texture import Filter, Target, Texture, Wrap

GL_TEXTURE_2D, GL_TEXTURE_3D, GL_TEXTURE_CUBE_MAP = 0x0DE1, 0x806F, 0x8513
GL_TEXTURE0 = 0x84C0
GL_TEXTURE_WRAP = (0x2802, 0x2803, 0x8072)  # S, T, R
GL_TEXTURE_BORDER_COLOR = 0x1004
GL_TEXTURE_MIN_FILTER, GL_TEXTURE_MAG_FILTER = 0x2801, 0x2800
GL_NEAREST, GL_LINEAR = 0x2600, 0x2601
_WRAP_ENUMS = {Wrap.REPEAT: 0x2901, Wrap.CLAMP_TO_EDGE: 0x812F, Wrap.MIRRORED_REPEAT: 0x8370,
               Wrap.CLAMP_TO_BORDER: 0x812D}

AnyTexture = moderngl.Texture | moderngl.Texture3D | moderngl.TextureCube


def level_filter(texture: Texture) -> Filter:
    """The filter a base-level read uses: level of detail 0 is magnification (GL picks the
    magnification filter when λ ≤ 0), as the twin's base-level reads."""
    return texture.mag_filter


def wrap_enum(wrap: Wrap, filter_mode: int) -> int:
    """The core-GL wrap mode: GL_CLAMP (not in core GL) is CLAMP_TO_EDGE under NEAREST
    (the clamped coordinate never reaches the border) and CLAMP_TO_BORDER under LINEAR,
    after the GLSL's clamp of the coordinate to [0, 1]."""
    if wrap is Wrap.CLAMP:
        wrap = Wrap.CLAMP_TO_BORDER if filter_mode == GL_LINEAR else Wrap.CLAMP_TO_EDGE
    return _WRAP_ENUMS[wrap]


class _Raw:
    """glTexParameteri/fv and binding, from the context's own loader (moderngl sets wrap
    modes only as repeat or clamp-to-edge, and no per-axis border)."""

    def __init__(self, ctx: moderngl.Context) -> None:
        loader = getattr(ctx.mglo, "_context", None)
        load = getattr(loader, "load_opengl_function", None) or loader.load
        u, i, p = ctypes.c_uint, ctypes.c_int, ctypes.POINTER(ctypes.c_float)
        self.active = ctypes.CFUNCTYPE(None, u)(load("glActiveTexture"))
        self.bind = ctypes.CFUNCTYPE(None, u, u)(load("glBindTexture"))
        self.parameteri = ctypes.CFUNCTYPE(None, u, u, i)(load("glTexParameteri"))
        self.parameterfv = ctypes.CFUNCTYPE(None, u, u, p)(load("glTexParameterfv"))
        self.error = ctypes.CFUNCTYPE(u)(load("glGetError"))


def _rgba32f(level: np.ndarray) -> np.ndarray:
    """A level's stored components padded with zeros to four channels, float32."""
    a = np.asarray(level, dtype=np.float32)
    pad = np.zeros((*a.shape[:-1], 4 - a.shape[-1]), np.float32)
    return np.ascontiguousarray(np.concatenate([a, pad], axis=-1))


def upload_texture(ctx: moderngl.Context, texture: Texture) -> AnyTexture:
    """``texture``'s base level as an RGBA32F GL texture with its filter, wraps, border."""
    data = _rgba32f(texture.levels[0])
    target = texture.target
    if target is Target.TEXTURE_1D:
        tex: AnyTexture = ctx.texture((data.shape[0], 1), 4, data, dtype="f4")
        gl_target, axes = GL_TEXTURE_2D, 1
    elif target in (Target.TEXTURE_2D, Target.TEXTURE_RECTANGLE):
        tex = ctx.texture((data.shape[1], data.shape[0]), 4, data, dtype="f4")
        gl_target, axes = GL_TEXTURE_2D, 2
    elif target is Target.TEXTURE_3D:
        tex = ctx.texture3d((data.shape[2], data.shape[1], data.shape[0]), 4, data, dtype="f4")
        gl_target, axes = GL_TEXTURE_3D, 3
    else:
        tex = ctx.texture_cube((data.shape[2], data.shape[1]), 4, data, dtype="f4")
        gl_target, axes = GL_TEXTURE_CUBE_MAP, 0
    mode = GL_LINEAR if level_filter(texture).linear_within_level else GL_NEAREST
    try:
        raw = _Raw(ctx)
    except (AttributeError, TypeError, LookupError):  # no loader to ask: moderngl's own
        _moderngl_parameters(tex, texture, mode, axes)
        return tex
    for _ in range(8):  # errors left from before are not this upload's
        if not raw.error():
            break
    raw.active(GL_TEXTURE0 + ctx.default_texture_unit)
    raw.bind(gl_target, tex.glo)
    raw.parameteri(gl_target, GL_TEXTURE_MIN_FILTER, mode)
    raw.parameteri(gl_target, GL_TEXTURE_MAG_FILTER, mode)
    wraps = (texture.wrap_s, texture.wrap_t, texture.wrap_r)
    for axis in range(axes):
        raw.parameteri(gl_target, GL_TEXTURE_WRAP[axis], wrap_enum(wraps[axis], mode))
    if axes == 1:  # the one row is read at its centre; t's wrap never matters
        raw.parameteri(gl_target, GL_TEXTURE_WRAP[1], _WRAP_ENUMS[Wrap.CLAMP_TO_EDGE])
    if axes == 0:
        for axis in range(3):
            raw.parameteri(gl_target, GL_TEXTURE_WRAP[axis], _WRAP_ENUMS[Wrap.CLAMP_TO_EDGE])
    border = np.zeros(4, np.float32)
    values = np.asarray(texture.border, np.float32)
    border[:values.size] = values
    raw.parameterfv(gl_target, GL_TEXTURE_BORDER_COLOR,
                    border.ctypes.data_as(ctypes.POINTER(ctypes.c_float)))
    error = raw.error()
    if error:
        tex.release()
        raise moderngl.Error(f"setting up a {target.gl_name} texture failed "
                             f"(GL error 0x{error:04x})")
    return tex


def _moderngl_parameters(tex: AnyTexture, texture: Texture, mode: int, axes: int) -> None:
    """Filter and wraps through moderngl, which knows only REPEAT and CLAMP_TO_EDGE."""
    wraps = [wrap_enum(w, mode) for w in (texture.wrap_s, texture.wrap_t, texture.wrap_r)]
    kept = {_WRAP_ENUMS[Wrap.REPEAT], _WRAP_ENUMS[Wrap.CLAMP_TO_EDGE]}
    if any(w not in kept for w in wraps[:axes]):
        tex.release()
        raise BumpdemoError(f"{texture.name or 'a texture'}: its wrap modes need "
                            "glTexParameteri, which this GL context's loader does not give; "
                            "use REPEAT or CLAMP_TO_EDGE")
    f = moderngl.LINEAR if mode == GL_LINEAR else moderngl.NEAREST
    tex.filter = (f, f)
    for axis, name in enumerate(("repeat_x", "repeat_y", "repeat_z")[:max(axes, 1)]):
        if hasattr(tex, name):
            setattr(tex, name, axes > 0 and wraps[axis] == _WRAP_ENUMS[Wrap.REPEAT])


class TextureUploads:
    """The GL textures of :class:`Texture` records, each uploaded once (by identity)."""

    def __init__(self, ctx: moderngl.Context) -> None:
        self.ctx = ctx
        self._held: dict[int, tuple[Texture, AnyTexture]] = {}

    def get(self, texture: Texture) -> AnyTexture:
        held = self._held.get(id(texture))
        if held is None or held[0] is not texture:
            held = (texture, upload_texture(self.ctx, texture))
            self._held[id(texture)] = held
        return held[1]

    def keep_only(self, textures: Iterable[Texture]) -> None:
        """Release every upload but those of ``textures``."""
        keep = {id(t) for t in textures}
        for key in [k for k in self._held if k not in keep]:
            self._held.pop(key)[1].release()

    def release(self) -> None:
        self.keep_only(())
