"""What a texture shader stage hands on: its shader result (RGBA, HILO, texture offset
group, float or invalid) with the fetched format's signedness, and how a fetched texel
becomes the unit's RGBA colour (NV_texture_shader tables 3.D and 3.E).
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

import numpy as np

from .formats import BaseFormat, FormatType, InternalFormat

Array = np.ndarray


class ResultType(Enum):
    """"The texture shader result may be one of four types: an RGBA color value, a HILO
    value, a texture offset group value, or a floating-point value" — or invalid."""

    RGBA = "RGBA"
    HILO = "HILO"
    OFFSET = "texture offset group"
    FLOAT = "float"
    INVALID = "invalid"


@dataclass(frozen=True)
class ResultKind:
    """A shader result's type and, for fetched texels, the texture's base format and the
    signedness of its components (what the consistency rules look at)."""

    type: ResultType
    base: BaseFormat | None = None
    signed: tuple[bool, ...] = ()

    @property
    def any_signed(self) -> bool:
        return any(self.signed)

    @property
    def all_signed(self) -> bool:
        return bool(self.signed) and all(self.signed)

    @property
    def mixed_signedness(self) -> bool:
        return self.any_signed and not self.all_signed

    def describe(self) -> str:
        if self.base is None:
            return self.type.value
        sign = ("signed" if self.all_signed else "mixed-signedness" if self.any_signed
                else "unsigned")
        return f"{sign} {self.type.value} ({self.base.gl_name})"


INVALID = ResultKind(ResultType.INVALID)
FLOAT = ResultKind(ResultType.FLOAT)
UNSIGNED_RGBA = ResultKind(ResultType.RGBA, None, (False,) * 4)


def fetched_kind(fmt: InternalFormat) -> ResultKind:
    """"The type of the shader result depends on the format type of the accessed texture";
    DSDT_MAG_INTENSITY "does not count as an RGBA format type" (an offset group)."""
    kind = {FormatType.RGBA: ResultType.RGBA, FormatType.HILO: ResultType.HILO,
            FormatType.OFFSET: ResultType.OFFSET}[fmt.format_type]
    return ResultKind(kind, fmt.base, fmt.signed)


@dataclass(frozen=True, eq=False)
class ShaderResult:
    """One stage's shader result for N fragments. ``values``: (N, 4) RGBA; (N, 2) hi, lo;
    (N, 4) ds, dt, mag, vib (0 where the format lacks one); (N,) float; None if invalid."""

    kind: ResultKind
    values: Array | None = None

    @property
    def type(self) -> ResultType:
        return self.kind.type


def texel_rgba(base: BaseFormat, texels: Array) -> Array:
    """(N, 4): table 3.E (ALPHA → 1,1,1,A; LUMINANCE → L,L,L,1; INTENSITY → I,I,I,I;
    LUMINANCE_ALPHA → L,L,L,A; RGB → R,G,B,1; RGBA as is) for colour formats. HILO, DSDT and
    DSDT_MAG give "Always ... the value (0,0,0,0)"; DSDT_MAG_INTENSITY gives its intensity
    as INTENSITY does ("using the vibrance component as the intensity value")."""
    n = texels.shape[0]
    one = np.ones((n, 1))
    c = texels
    table = {
        BaseFormat.ALPHA: lambda: np.hstack([one, one, one, c[:, :1]]),
        BaseFormat.LUMINANCE: lambda: np.hstack([c[:, :1]] * 3 + [one]),
        BaseFormat.INTENSITY: lambda: np.repeat(c[:, :1], 4, axis=1),
        BaseFormat.LUMINANCE_ALPHA: lambda: np.hstack([c[:, :1]] * 3 + [c[:, 1:2]]),
        BaseFormat.RGB: lambda: np.hstack([c[:, :3], one]),
        BaseFormat.RGBA: lambda: c[:, :4].copy(),
        BaseFormat.DSDT_MAG_INTENSITY: lambda: np.repeat(c[:, 3:4], 4, axis=1),
    }
    return table[base]() if base in table else np.zeros((n, 4))


def texel_result(fmt: InternalFormat, texels: Array) -> ShaderResult:
    """The shader result of a fetch: "the filtered ... target texel" in its own type."""
    kind = fetched_kind(fmt)
    if kind.type is ResultType.RGBA:
        return ShaderResult(kind, texel_rgba(fmt.base, texels))
    if kind.type is ResultType.HILO:
        return ShaderResult(kind, texels[:, :2].copy())
    offsets = np.zeros((texels.shape[0], 4))
    offsets[:, :texels.shape[1]] = texels
    return ShaderResult(kind, offsets)
