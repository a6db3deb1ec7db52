"""Texture internal formats for texture shaders: GL's base formats and the ones that
NV_texture_shader adds (signed colours, HILO, texture offset groups), defined once.

Each :class:`InternalFormat` knows its base format, format type (RGBA, HILO, texture
offset group), stored components with their signedness and bits (the spec's tables
3.15 and 3.16); docs/texture-shaders.md, "Formats", says how each becomes a colour.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

import numpy as np

from .gl_enum import GLEnum


class FormatType(Enum):
    """Table 3.15's "Format Type" column."""

    RGBA = "RGBA"
    HILO = "HILO"
    OFFSET = "texture offset group"


class BaseFormat(GLEnum):
    """Base internal formats: (C spelling, enum value, format type, stored components)."""

    ALPHA = ("GL_ALPHA", 0x1906, FormatType.RGBA, ("A",))
    LUMINANCE = ("GL_LUMINANCE", 0x1909, FormatType.RGBA, ("L",))
    LUMINANCE_ALPHA = ("GL_LUMINANCE_ALPHA", 0x190A, FormatType.RGBA, ("L", "A"))
    INTENSITY = ("GL_INTENSITY", 0x8049, FormatType.RGBA, ("I",))
    RGB = ("GL_RGB", 0x1907, FormatType.RGBA, ("R", "G", "B"))
    RGBA = ("GL_RGBA", 0x1908, FormatType.RGBA, ("R", "G", "B", "A"))
    HILO = ("GL_HILO_NV", 0x86F4, FormatType.HILO, ("HI", "LO"))
    DSDT = ("GL_DSDT_NV", 0x86F5, FormatType.OFFSET, ("DS", "DT"))
    DSDT_MAG = ("GL_DSDT_MAG_NV", 0x86F6, FormatType.OFFSET, ("DS", "DT", "MAG"))
    # "RGBA/texture offset group": offsets for a later stage, its intensity as a colour.
    DSDT_MAG_INTENSITY = ("GL_DSDT_MAG_INTENSITY_NV", 0x86DC, FormatType.OFFSET,
                          ("DS", "DT", "MAG", "I"))

    @property
    def format_type(self) -> FormatType:
        return self.value[2]

    @property
    def components(self) -> tuple[str, ...]:
        """The internal components, in the order a texel array stores them."""
        return self.value[3]


@dataclass(frozen=True)
class FormatInfo:
    """One internal format: its base, which components are signed, their bits."""

    gl_name: str
    gl_enum: int
    base: BaseFormat
    signed: tuple[bool, ...]  # per component of base.components
    bits: tuple[int, ...]  # per component; an unsized format gets its sized twin's


def _f(name: str, enum: int, base: BaseFormat, signed: str, bits: int) -> FormatInfo:
    """``signed``: one letter per component, "s" signed, "u" unsigned."""
    return FormatInfo(name, enum, base, tuple(c == "s" for c in signed), (bits,) * len(signed))


_B = BaseFormat


class InternalFormat(Enum):
    """The internal formats a texture may have (tables 3.15 and 3.16; 8-bit colours)."""

    ALPHA = _f("GL_ALPHA", 0x1906, _B.ALPHA, "u", 8)
    ALPHA8 = _f("GL_ALPHA8", 0x803C, _B.ALPHA, "u", 8)
    LUMINANCE = _f("GL_LUMINANCE", 0x1909, _B.LUMINANCE, "u", 8)
    LUMINANCE8 = _f("GL_LUMINANCE8", 0x8040, _B.LUMINANCE, "u", 8)
    LUMINANCE_ALPHA = _f("GL_LUMINANCE_ALPHA", 0x190A, _B.LUMINANCE_ALPHA, "uu", 8)
    LUMINANCE8_ALPHA8 = _f("GL_LUMINANCE8_ALPHA8", 0x8045, _B.LUMINANCE_ALPHA, "uu", 8)
    INTENSITY = _f("GL_INTENSITY", 0x8049, _B.INTENSITY, "u", 8)
    INTENSITY8 = _f("GL_INTENSITY8", 0x804B, _B.INTENSITY, "u", 8)
    RGB = _f("GL_RGB", 0x1907, _B.RGB, "uuu", 8)
    RGB8 = _f("GL_RGB8", 0x8051, _B.RGB, "uuu", 8)
    RGBA = _f("GL_RGBA", 0x1908, _B.RGBA, "uuuu", 8)
    RGBA8 = _f("GL_RGBA8", 0x8058, _B.RGBA, "uuuu", 8)
    SIGNED_RGBA = _f("GL_SIGNED_RGBA_NV", 0x86FB, _B.RGBA, "ssss", 8)
    SIGNED_RGBA8 = _f("GL_SIGNED_RGBA8_NV", 0x86FC, _B.RGBA, "ssss", 8)
    SIGNED_RGB = _f("GL_SIGNED_RGB_NV", 0x86FE, _B.RGB, "sss", 8)
    SIGNED_RGB8 = _f("GL_SIGNED_RGB8_NV", 0x86FF, _B.RGB, "sss", 8)
    SIGNED_LUMINANCE = _f("GL_SIGNED_LUMINANCE_NV", 0x8701, _B.LUMINANCE, "s", 8)
    SIGNED_LUMINANCE8 = _f("GL_SIGNED_LUMINANCE8_NV", 0x8702, _B.LUMINANCE, "s", 8)
    SIGNED_LUMINANCE_ALPHA = _f("GL_SIGNED_LUMINANCE_ALPHA_NV", 0x8703, _B.LUMINANCE_ALPHA,
                                "ss", 8)
    SIGNED_LUMINANCE8_ALPHA8 = _f("GL_SIGNED_LUMINANCE8_ALPHA8_NV", 0x8704,
                                  _B.LUMINANCE_ALPHA, "ss", 8)
    SIGNED_ALPHA = _f("GL_SIGNED_ALPHA_NV", 0x8705, _B.ALPHA, "s", 8)
    SIGNED_ALPHA8 = _f("GL_SIGNED_ALPHA8_NV", 0x8706, _B.ALPHA, "s", 8)
    SIGNED_INTENSITY = _f("GL_SIGNED_INTENSITY_NV", 0x8707, _B.INTENSITY, "s", 8)
    SIGNED_INTENSITY8 = _f("GL_SIGNED_INTENSITY8_NV", 0x8708, _B.INTENSITY, "s", 8)
    SIGNED_RGB_UNSIGNED_ALPHA = _f("GL_SIGNED_RGB_UNSIGNED_ALPHA_NV", 0x870C, _B.RGBA,
                                   "sssu", 8)
    SIGNED_RGB8_UNSIGNED_ALPHA8 = _f("GL_SIGNED_RGB8_UNSIGNED_ALPHA8_NV", 0x870D, _B.RGBA,
                                     "sssu", 8)
    HILO = _f("GL_HILO_NV", 0x86F4, _B.HILO, "uu", 16)
    HILO16 = _f("GL_HILO16_NV", 0x86F8, _B.HILO, "uu", 16)
    SIGNED_HILO = _f("GL_SIGNED_HILO_NV", 0x86F9, _B.HILO, "ss", 16)
    SIGNED_HILO16 = _f("GL_SIGNED_HILO16_NV", 0x86FA, _B.HILO, "ss", 16)
    DSDT = _f("GL_DSDT_NV", 0x86F5, _B.DSDT, "ss", 8)
    DSDT8 = _f("GL_DSDT8_NV", 0x8709, _B.DSDT, "ss", 8)
    DSDT_MAG = _f("GL_DSDT_MAG_NV", 0x86F6, _B.DSDT_MAG, "ssu", 8)
    DSDT8_MAG8 = _f("GL_DSDT8_MAG8_NV", 0x870A, _B.DSDT_MAG, "ssu", 8)
    DSDT_MAG_INTENSITY = _f("GL_DSDT_MAG_INTENSITY_NV", 0x86DC, _B.DSDT_MAG_INTENSITY,
                            "ssuu", 8)
    DSDT8_MAG8_INTENSITY8 = _f("GL_DSDT8_MAG8_INTENSITY8_NV", 0x870B,
                               _B.DSDT_MAG_INTENSITY, "ssuu", 8)

    @property
    def info(self) -> FormatInfo:
        return self.value

    @property
    def gl_name(self) -> str:
        return self.value.gl_name

    @property
    def gl_enum(self) -> int:
        return self.value.gl_enum

    @property
    def base(self) -> BaseFormat:
        return self.value.base

    @property
    def format_type(self) -> FormatType:
        return self.value.base.format_type

    @property
    def components(self) -> tuple[str, ...]:
        return self.value.base.components

    @property
    def signed(self) -> tuple[bool, ...]:
        return self.value.signed

    @property
    def bits(self) -> tuple[int, ...]:
        return self.value.bits

    @property
    def any_signed(self) -> bool:
        return any(self.value.signed)

    @property
    def all_signed(self) -> bool:
        return all(self.value.signed)

    @property
    def mixed_signedness(self) -> bool:
        """"the SIGNED_RGB_UNSIGNED_ALPHA_NV base internal format has mixed signedness"."""
        return self.any_signed and not self.all_signed

    def clamp_range(self) -> tuple[tuple[float, ...], tuple[float, ...]]:
        """(lows, highs) per component: "Unsigned components are clamped to [0,1]; signed
        components are clamped to [-1,1]" (section 3.8.1)."""
        return (tuple(-1.0 if s else 0.0 for s in self.signed), (1.0,) * len(self.signed))


FORMATS_BY_GL_NAME: dict[str, InternalFormat] = {f.gl_name: f for f in InternalFormat}
FORMATS_BY_ENUM: dict[int, InternalFormat] = {f.gl_enum: f for f in InternalFormat}

#: The four external formats the spec adds (New Tokens) → the internal formats each may
#: be uploaded to (section 3.8.1's INVALID_OPERATION rules).
EXTERNAL_FORMATS: dict[str, tuple[int, tuple[InternalFormat, ...]]] = {
    "GL_HILO_NV": (0x86F4, (InternalFormat.HILO, InternalFormat.HILO16,
                            InternalFormat.SIGNED_HILO, InternalFormat.SIGNED_HILO16)),
    "GL_DSDT_NV": (0x86F5, (InternalFormat.DSDT, InternalFormat.DSDT8)),
    "GL_DSDT_MAG_NV": (0x86F6, (InternalFormat.DSDT_MAG, InternalFormat.DSDT8_MAG8)),
    "GL_DSDT_MAG_VIB_NV": (0x86F7, (InternalFormat.DSDT_MAG_INTENSITY,
                                    InternalFormat.DSDT8_MAG8_INTENSITY8)),
}


def quantize(fmt: InternalFormat, values: object) -> np.ndarray:
    """``values`` (..., components) rounded to what ``fmt`` stores with today's GL
    conversions: unsigned n bits c/(2^n - 1), signed n bits max(c/(2^(n-1) - 1), -1)
    (SNORM, what a GL 4.5 upload keeps; NVIDIA's GeForce3 stored signed 8 bits as c/128,
    the spec's table, docs/texture-shaders.md "Formats"). Values are clamped first."""
    a = np.asarray(values, dtype=np.float64)
    low, high = fmt.clamp_range()
    a = np.clip(a, low, high)
    signed = np.asarray(fmt.signed)
    bits = np.asarray(fmt.bits)
    steps = np.where(signed, 2.0 ** (bits - 1) - 1.0, 2.0 ** bits - 1.0)
    return np.maximum(np.round(a * steps) / steps, np.asarray(low))
