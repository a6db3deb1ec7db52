"""The errors of NV_register_combiners: what the extension refuses, and where.

What GL calls ``INVALID_OPERATION`` (or an enumerant a call does not take) raises a
:class:`CombinerError` naming stage, portion and variable, from the call that causes
it (:func:`check_input`, :func:`check_output`, :func:`check_final_input`). A stage or
texture unit the profile lacks is an error too, never ignored.
"""

from __future__ import annotations

from collections.abc import Sequence

from .error import CombinerError
from .profiles import HardwareProfile
from .records import RGBA, CombinerInput, CombinerOutput
from .registers import (
    ALPHA,
    BLUE,
    DISCARD,
    FINAL_ONLY,
    FINAL_VARIABLES,
    FOG,
    GENERAL_VARIABLES,
    READ_ONLY,
    RGB,
    SPARE0_PLUS_SECONDARY_COLOR,
    A,
    Bias,
    Component,
    E,
    F,
    G,
    Register,
    Scale,
    Variable,
)


def clamp_color(rgba: Sequence[float]) -> RGBA:
    """A constant colour as the extension stores it: four values clamped to [0, 1]."""
    values = tuple(float(x) for x in rgba)
    if len(values) != 4:
        raise CombinerError(f"a constant colour needs 4 values (RGBA), got {len(values)}")
    return tuple(min(1.0, max(0.0, x)) for x in values)  # type: ignore[return-value]


def _where(stage: int | None, portion: Component | None, variable: Variable | None) -> str:
    parts = ["final combiner" if stage is None else f"general combiner stage {stage}"]
    if portion is not None:
        parts.append(f"{portion.name} portion")
    if variable is not None:
        parts.append(f"variable {variable.name}")
    return ", ".join(parts)


def _check_texture(reg: Register, profile: HardwareProfile, where: str) -> None:
    unit = reg.texture_unit
    if unit is not None and unit >= profile.texture_units:
        raise CombinerError(
            f"{where}: {reg.name} needs texture unit {unit}, but {profile.name} has "
            f"{profile.texture_units} texture units (TEXTURE0..{profile.texture_units - 1})"
        )


def check_stage_index(stage: int, profile: HardwareProfile) -> None:
    if not 0 <= stage < profile.general_combiners:
        raise CombinerError(
            f"general combiner stage {stage} does not exist: {profile.name} has "
            f"{profile.general_combiners} general combiner stages "
            f"(GL_MAX_GENERAL_COMBINERS_NV = {profile.general_combiners})"
        )


def check_input(
    stage: int, portion: Component, variable: Variable, inp: CombinerInput,
    profile: HardwareProfile,
) -> None:
    """The glCombinerInputNV errors for one general-stage input."""
    check_stage_index(stage, profile)
    if portion not in (RGB, ALPHA):
        raise CombinerError(f"general combiner stage {stage}: portion must be RGB or ALPHA "
                            "(GL_INVALID_ENUM)")
    where = _where(stage, portion, variable)
    if variable not in GENERAL_VARIABLES:
        raise CombinerError(f"{where}: general stages have variables A–D only "
                            "(GL_INVALID_ENUM)")
    if inp.reg is DISCARD:
        raise CombinerError(f"{where}: DISCARD is an output name and cannot be read "
                            "(GL_INVALID_ENUM)")
    if inp.reg in FINAL_ONLY:
        raise CombinerError(f"{where}: {inp.reg.name} exists only in the final combiner "
                            "(GL_INVALID_ENUM)")
    if portion is RGB and inp.usage is BLUE:
        raise CombinerError(f"{where}: component usage BLUE is allowed only in the ALPHA portion "
                            "(GL_INVALID_OPERATION)")
    if portion is ALPHA and inp.usage is RGB:
        raise CombinerError(f"{where}: component usage RGB is not allowed in the ALPHA portion "
                            "(GL_INVALID_OPERATION)")
    if inp.reg is FOG and inp.usage is ALPHA:
        raise CombinerError(f"{where}: FOG alpha (the fog factor) is readable only by the "
                            "final combiner (GL_INVALID_OPERATION)")
    _check_texture(inp.reg, profile, where)


def check_output(
    stage: int, portion: Component, out: CombinerOutput, profile: HardwareProfile
) -> None:
    """The glCombinerOutputNV errors for one portion."""
    check_stage_index(stage, profile)
    if portion not in (RGB, ALPHA):
        raise CombinerError(f"general combiner stage {stage}: portion must be RGB or ALPHA "
                            "(GL_INVALID_ENUM)")
    where = _where(stage, portion, None)
    if portion is ALPHA and (out.ab_dot or out.cd_dot):
        raise CombinerError(f"{where}: dot products exist only in the RGB portion "
                            "(GL_INVALID_VALUE)")
    if (out.ab_dot or out.cd_dot) and out.sum is not DISCARD:
        raise CombinerError(f"{where}: with a dot product the sum/mux output must be DISCARD")
    if out.bias is Bias.BY_NEGATIVE_ONE_HALF and out.scale in (Scale.BY_ONE_HALF, Scale.BY_FOUR):
        raise CombinerError(
            f"{where}: BIAS_BY_NEGATIVE_ONE_HALF cannot be combined with {out.scale.gl_name} "
            "(GL_INVALID_OPERATION)"
        )
    for name, reg in out.writes:
        if reg in READ_ONLY or reg in FINAL_ONLY:
            raise CombinerError(f"{where}: {name} output to {reg.name}, a read-only register "
                                "(GL_INVALID_ENUM)")
        _check_texture(reg, profile, f"{where}, {name} output")
    targets = [reg for _, reg in out.writes]
    if len(set(targets)) != len(targets):
        names = ", ".join(f"{n}→{r.name}" for n, r in out.writes)
        raise CombinerError(f"{where}: two outputs write the same register ({names}; "
                             "GL_INVALID_OPERATION)")


def check_final_input(variable: Variable, inp: CombinerInput, profile: HardwareProfile) -> None:
    """The glFinalCombinerInputNV errors."""
    where = _where(None, None, variable)
    if variable not in FINAL_VARIABLES:
        raise CombinerError(f"{where}: not a final combiner variable")
    if not inp.mapping.is_unsigned:
        raise CombinerError(
            f"{where}: the final combiner accepts only UNSIGNED_IDENTITY or UNSIGNED_INVERT "
            f"mappings, not {inp.mapping.name} (GL_INVALID_ENUM)"
        )
    if inp.reg is DISCARD:
        raise CombinerError(f"{where}: DISCARD is an output name and cannot be read "
                            "(GL_INVALID_ENUM)")
    if variable is G and inp.usage is RGB:
        raise CombinerError(f"{where}: G is the alpha result; its usage must be ALPHA or BLUE "
                            "(GL_INVALID_OPERATION)")
    if variable is not G and inp.usage is BLUE:
        raise CombinerError(f"{where}: usage BLUE is allowed only for variable G "
                            "(GL_INVALID_OPERATION)")
    if inp.reg in FINAL_ONLY and inp.usage is not RGB:
        raise CombinerError(
            f"{where}: {inp.reg.name} has RGB only; usage {inp.usage.name} is "
            "GL_INVALID_OPERATION (its alpha is always zero)")
    if inp.reg in FINAL_ONLY and variable in (E, F, G):
        raise CombinerError(
            f"{where}: {inp.reg.name} cannot be read by E, F or G (GL_INVALID_OPERATION: "
            "E_TIMES_F is E·F, and neither pseudo-register has an alpha)")
    if inp.reg is SPARE0_PLUS_SECONDARY_COLOR and variable is A:
        raise CombinerError(
            f"{where}: SPARE0_PLUS_SECONDARY_COLOR cannot be read by A (GL_INVALID_OPERATION; "
            "read it in B, C or D)")
    _check_texture(inp.reg, profile, where)
