"""A texture as the texture shaders see it: target, internal format, mip levels of stored
component values, filters, wrap modes and border values; the twin samples it and the GL
layer uploads it. :func:`texture_problem` is GL's texture consistency (completeness).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from .formats import InternalFormat
from .gl_enum import GLEnum


class Target(GLEnum):
    """Texture targets: (C spelling, enum value, image dimensions)."""

    TEXTURE_1D = ("GL_TEXTURE_1D", 0x0DE0, 1)
    TEXTURE_2D = ("GL_TEXTURE_2D", 0x0DE1, 2)
    TEXTURE_RECTANGLE = ("GL_TEXTURE_RECTANGLE_NV", 0x84F5, 2)
    TEXTURE_3D = ("GL_TEXTURE_3D", 0x806F, 3)
    TEXTURE_CUBE_MAP = ("GL_TEXTURE_CUBE_MAP_ARB", 0x8513, 2)

    @property
    def dimensions(self) -> int:
        return self.value[2]


class Filter(GLEnum):
    """``GL_TEXTURE_MIN_FILTER`` / ``GL_TEXTURE_MAG_FILTER`` values (C spelling, enum)."""

    NEAREST = ("GL_NEAREST", 0x2600)
    LINEAR = ("GL_LINEAR", 0x2601)
    NEAREST_MIPMAP_NEAREST = ("GL_NEAREST_MIPMAP_NEAREST", 0x2700)
    LINEAR_MIPMAP_NEAREST = ("GL_LINEAR_MIPMAP_NEAREST", 0x2701)
    NEAREST_MIPMAP_LINEAR = ("GL_NEAREST_MIPMAP_LINEAR", 0x2702)
    LINEAR_MIPMAP_LINEAR = ("GL_LINEAR_MIPMAP_LINEAR", 0x2703)

    @property
    def mipmapped(self) -> bool:
        return "MIPMAP" in self.name

    @property
    def linear_within_level(self) -> bool:
        """LINEAR, or the level's filter of a mipmapped mode (the first word)."""
        return self.name.startswith("LINEAR")

    @property
    def linear_between_levels(self) -> bool:
        return self.name.endswith("MIPMAP_LINEAR")


class Wrap(GLEnum):
    """``GL_TEXTURE_WRAP_S/T/R`` values (C spelling, enum)."""

    REPEAT = ("GL_REPEAT", 0x2901)
    CLAMP = ("GL_CLAMP", 0x2900)
    CLAMP_TO_EDGE = ("GL_CLAMP_TO_EDGE", 0x812F)
    CLAMP_TO_BORDER = ("GL_CLAMP_TO_BORDER_ARB", 0x812D)
    MIRRORED_REPEAT = ("GL_MIRRORED_REPEAT_ARB", 0x8370)


#: Cube faces in GL's order (+X, -X, +Y, -Y, +Z, -Z): index 0-5 of a cube level's axis 0.
CUBE_FACES: tuple[str, ...] = (
    "GL_TEXTURE_CUBE_MAP_POSITIVE_X_ARB", "GL_TEXTURE_CUBE_MAP_NEGATIVE_X_ARB",
    "GL_TEXTURE_CUBE_MAP_POSITIVE_Y_ARB", "GL_TEXTURE_CUBE_MAP_NEGATIVE_Y_ARB",
    "GL_TEXTURE_CUBE_MAP_POSITIVE_Z_ARB", "GL_TEXTURE_CUBE_MAP_NEGATIVE_Z_ARB")

RGBA4 = tuple[float, float, float, float]


def _level_array(level: object, texture: Texture) -> np.ndarray:
    a = np.array(level, dtype=np.float64)  # a copy, made read-only below
    n = len(texture.internal_format.components)
    dims = texture.target.dimensions + (texture.target is Target.TEXTURE_CUBE_MAP)
    if a.ndim == dims and n == 1:
        a = a[..., None]
    if a.ndim != dims + 1 or a.shape[-1] != n or min(a.shape) < 1:
        raise ValueError(f"a {texture.target.gl_name} level of {texture.internal_format.gl_name}"
                         f" is an array of {dims} sizes and {n} components, not {a.shape}")
    if texture.target is Target.TEXTURE_CUBE_MAP and a.shape[0] != 6:
        raise ValueError(f"a cube-map level holds 6 faces (+X,-X,+Y,-Y,+Z,-Z), not {a.shape[0]}")
    if not np.isfinite(a).all():
        raise ValueError("texture values must be finite")
    # Section 3.8.1: "Each R, G, B, A, HI, LO, DS, DT, and MAG value so generated is clamped
    # to [0,1] if the corresponding component is unsigned, or ... is clamped to [-1,1]."
    low, high = texture.internal_format.clamp_range()
    a = np.clip(a, low, high)
    a.flags.writeable = False
    return a


@dataclass(frozen=True, eq=False)
class Texture:
    """One texture object. ``levels[k]`` holds mip level k's stored component values
    (float64, in ``internal_format.components`` order, clamped to each component's range
    on construction as TexImage does): shape (w, c) for 1D, (h, w, c) for 2D and
    rectangle, (d, h, w, c) for 3D, (6, s, s, c) for a cube map (faces in
    :data:`CUBE_FACES` order); index [..., j, i, :] is texel (i, j), row j the t index
    (GL's upload order, row 0 at t = 0). Wrap modes left ``None``
    take GL's initial value for the target (REPEAT; CLAMP_TO_EDGE for a rectangle)."""

    target: Target
    internal_format: InternalFormat
    levels: tuple[np.ndarray, ...]
    min_filter: Filter = Filter.LINEAR
    mag_filter: Filter = Filter.LINEAR
    wrap_s: Wrap | None = None
    wrap_t: Wrap | None = None
    wrap_r: Wrap | None = None
    border_values: RGBA4 = (0.0, 0.0, 0.0, 0.0)  # TEXTURE_BORDER_VALUES_NV
    name: str = field(default="", compare=False)

    def __post_init__(self) -> None:
        if not isinstance(self.target, Target) or not isinstance(self.internal_format,
                                                                  InternalFormat):
            raise TypeError("a Texture needs a Target and an InternalFormat")
        levels = self.levels
        if isinstance(levels, np.ndarray) or not isinstance(levels, Sequence) or not levels:
            raise ValueError("levels must be a non-empty sequence of arrays (level 0 first)")
        object.__setattr__(self, "levels", tuple(_level_array(lv, self) for lv in levels))
        default = Wrap.CLAMP_TO_EDGE if self.target is Target.TEXTURE_RECTANGLE else Wrap.REPEAT
        for name in ("wrap_s", "wrap_t", "wrap_r"):
            if getattr(self, name) is None:
                object.__setattr__(self, name, default)
        if len(self.border_values) != 4:
            raise ValueError("border_values are four floats")
        if self.mag_filter.mipmapped:
            raise ValueError(f"{self.mag_filter.gl_name} is no magnification filter")

    @property
    def size(self) -> tuple[int, ...]:
        """Level 0's (width[, height[, depth]]) in GL's order."""
        return level_size(self.target, self.levels[0])

    @property
    def border(self) -> np.ndarray:
        """The border texel: TEXTURE_BORDER_VALUES "interpreted as ... to match the
        texture's internal format" (RGBA picked per component; HILO the first two; offset
        groups ds, dt, mag, vib) and "clamped appropriately depending on the signedness"."""
        values = np.asarray(self.border_values, dtype=np.float64)
        pick = {"R": 0, "G": 1, "B": 2, "A": 3, "L": 0, "I": 0,
                "HI": 0, "LO": 1, "DS": 0, "DT": 1, "MAG": 2}
        comps = self.internal_format.components
        # DSDT_MAG_INTENSITY's fourth is vib (the fourth value), not red.
        index = [3 if (c == "I" and len(comps) == 4) else pick[c] for c in comps]
        low, high = self.internal_format.clamp_range()
        return np.clip(values[index], low, high)


def level_size(target: Target, level: np.ndarray) -> tuple[int, ...]:
    """A level array's (width[, height[, depth]]) in GL's order."""
    shape = level.shape[:-1]
    if target is Target.TEXTURE_CUBE_MAP:
        shape = shape[1:]
    return tuple(reversed(shape))


def _power_of_two(n: int) -> bool:
    return n > 0 and n & (n - 1) == 0


def texture_problem(texture: Texture | None, target: Target) -> str | None:
    """Why ``texture`` is not a consistent ``target`` texture (None: it is). GL's rules:
    a unit's texture object for the target exists with an image; 1D/2D/3D/cube sizes are
    powers of two (GL 1.2); cube faces are square; a mipmap min filter needs the whole
    pyramid down to 1×1, each level half the previous; rectangles have no mipmaps."""
    if texture is None:
        return f"no {target.gl_name} texture is bound"
    if texture.target is not target:
        return f"the bound texture is {texture.target.gl_name}, not {target.gl_name}"
    size = texture.size
    if target is Target.TEXTURE_RECTANGLE:
        if texture.min_filter.mipmapped:
            return f"a rectangle texture cannot use {texture.min_filter.gl_name}"
        if any(w in (Wrap.REPEAT, Wrap.MIRRORED_REPEAT)
               for w in (texture.wrap_s, texture.wrap_t)):
            return "a rectangle texture cannot use REPEAT or MIRRORED_REPEAT wrap modes"
        return None
    if not all(_power_of_two(n) for n in size):
        return f"its size {size} is not a power of two in every dimension (GL 1.2)"
    if target is Target.TEXTURE_CUBE_MAP and size[0] != size[1]:
        return f"its cube faces are {size[0]}x{size[1]}, not square"
    if texture.min_filter.mipmapped:
        expected = size
        for k, level in enumerate(texture.levels):
            got = level_size(texture.target, level)
            if got != expected:
                return f"mip level {k} is {got}, the pyramid needs {expected}"
            if all(n == 1 for n in expected):
                return None
            expected = tuple(max(1, n // 2) for n in expected)
        return f"the mipmap pyramid stops before 1x1 ({len(texture.levels)} levels) while the " \
               f"min filter is {texture.min_filter.gl_name}"
    return None

