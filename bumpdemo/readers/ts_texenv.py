"""What ``glTexEnv*(GL_TEXTURE_SHADER_NV, …)`` does to the texture-shader state, and
what GL refuses (NV_texture_shader's "Errors"): one place that both readers, the C calls
and nvparse's ``!!TS1.0``, apply their calls through. :class:`TSError` names the GL error.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

from ..combiners.error import CombinerError
from ..combiners.registers import Mapping
from ..texture_shaders.consistency import restriction_error
from ..texture_shaders.state import (
    DOT_PRODUCT_MAPPINGS,
    NUM_UNITS,
    CullMode,
    Operation,
    TextureShaderState,
)


class TSError(CombinerError):
    """A texture-shader call or script that GL (or nvparse) refuses; names the rule."""


class TSSourceError(TSError):
    """Text that cannot be read as texture-shader calls or a ``!!TS1.0`` script (names
    the line)."""


def check_unit(unit: int) -> None:
    if not 0 <= unit < NUM_UNITS:
        raise TSError(f"texture unit {unit}: the GeForce3 has {NUM_UNITS} texture shader "
                      f"stages (GL_TEXTURE0_ARB..GL_TEXTURE{NUM_UNITS - 1}_ARB)")


def check_operation(unit: int, op: Operation) -> None:
    """The SHADER_OPERATION_NV errors of NV_texture_shader for texture unit ``unit`` (the
    model's table of them, :func:`~bumpdemo.texture_shaders.consistency.restriction_error`)."""
    check_unit(unit)
    error = restriction_error(unit, op)
    if error:
        raise TSError(f"{error} (GL_INVALID_OPERATION)")


def check_previous(unit: int, previous: int) -> None:
    """"INVALID_OPERATION is generated when TexEnv is called and the
    PREVIOUS_TEXTURE_INPUT_NV parameter for texture unit i is assigned the value
    TEXTUREi_ARB where i is greater than or equal to the current active texture unit.\""""
    check_unit(unit)
    if not 0 <= previous < unit:
        later = "itself" if previous == unit else "a later unit" if previous > unit else "no unit"
        raise TSError(f"texture unit {unit}: GL_PREVIOUS_TEXTURE_INPUT_NV = "
                      f"GL_TEXTURE{previous}_ARB names {later}; a stage reads only earlier "
                      "units (GL_INVALID_OPERATION)")


def set_operation(state: TextureShaderState, unit: int, op: Operation) -> TextureShaderState:
    check_operation(unit, op)
    return state.with_stage(unit, operation=op)


def set_previous(state: TextureShaderState, unit: int, previous: int) -> TextureShaderState:
    check_previous(unit, previous)
    return state.with_stage(unit, previous_texture_input=previous)


def set_mapping(state: TextureShaderState, unit: int, mapping: Mapping) -> TextureShaderState:
    check_unit(unit)
    if mapping not in DOT_PRODUCT_MAPPINGS:
        raise TSError(f"GL_RGBA_UNSIGNED_DOT_PRODUCT_MAPPING_NV takes GL_UNSIGNED_IDENTITY_NV "
                      f"or GL_EXPAND_NORMAL_NV, not {mapping.gl_name} (GL_INVALID_ENUM)")
    return state.with_stage(unit, rgba_unsigned_dot_product_mapping=mapping)


def set_cull_modes(state: TextureShaderState, unit: int,
                   modes: Sequence[CullMode]) -> TextureShaderState:
    check_unit(unit)
    if len(modes) != 4:
        raise TSError(f"GL_CULL_MODES_NV takes 4 values (s, t, r, q), got {len(modes)}")
    return state.with_stage(unit, cull_modes=tuple(modes))


def set_matrix(state: TextureShaderState, unit: int,
               values: Sequence[float]) -> TextureShaderState:
    """GL_OFFSET_TEXTURE_MATRIX_NV: a1, a2, a3, a4 in glTexEnvfv's order."""
    check_unit(unit)
    if len(values) != 4:
        raise TSError(f"GL_OFFSET_TEXTURE_MATRIX_NV takes 4 values, got {len(values)}")
    a1, a2, a3, a4 = (float(v) for v in values)
    return state.with_stage(unit, offset_texture_matrix=((a1, a2), (a3, a4)))


def set_scale(state: TextureShaderState, unit: int, value: float) -> TextureShaderState:
    check_unit(unit)
    return state.with_stage(unit, offset_texture_scale=float(value))


def set_bias(state: TextureShaderState, unit: int, value: float) -> TextureShaderState:
    check_unit(unit)
    return state.with_stage(unit, offset_texture_bias=float(value))


def set_const_eye(state: TextureShaderState, unit: int,
                  values: Sequence[float]) -> TextureShaderState:
    """GL_CONST_EYE_NV. The spec's required state holds "a vector of three floating-point
    values for the constant eye vector", one for all units: every stage gets it."""
    check_unit(unit)
    if len(values) != 3:
        raise TSError(f"GL_CONST_EYE_NV takes 3 values (x, y, z), got {len(values)}")
    eye = tuple(float(v) for v in values)
    for index in range(NUM_UNITS):
        state = state.with_stage(index, const_eye=eye)
    return state


def nvparse_call(state: TextureShaderState, unit: int, where: str, warnings: list[str],
                 change: Callable[..., TextureShaderState], *values: object
                 ) -> TextureShaderState:
    """One glTexEnv call that nvparse makes (``change``, one of the set_* above); one that
    GL refuses changes nothing and leaves a warning naming ``where``."""
    try:
        return change(state, unit, *values)
    except TSError as exc:
        warnings.append(f"{where}: GL refuses a call nvparse makes: {exc}; that call "
                        "changes nothing")
        return state
