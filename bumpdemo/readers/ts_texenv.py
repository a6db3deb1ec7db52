"""What ``glTexEnv*(GL_TEXTURE_SHADER_NV, …)`` does to the texture-shader state, and
what GL refuses (NV_texture_shader's "Errors"): one place that both readers, the C calls
and nvparse's ``!!TS1.0``, apply their calls through. :class:`TSError` names the GL error.
"""

from __future__ import annotations

from collections.abc import Sequence

from ..combiners.error import CombinerError
from ..combiners.registers import Mapping
from ..texture_shaders.state import (
    DOT_PRODUCT_MAPPINGS,
    NUM_UNITS,
    CullMode,
    Operation,
    TextureShaderState,
)

Op = Operation


class TSError(CombinerError):
    """A texture-shader call or script that GL (or nvparse) refuses; names the rule."""


class TSSourceError(TSError):
    """Text that cannot be read as texture-shader calls or a ``!!TS1.0`` script (names
    the line)."""


#: "INVALID_OPERATION is generated when TexEnv is called and the SHADER_OPERATION_NV
#: parameter for texture unit 0 [1, 2, n-1] is assigned one of …" (Errors). The
#: NV_texture_shader2 operation DOT_PRODUCT_TEXTURE_3D needs two previous dot products,
#: as DOT_PRODUCT_TEXTURE_CUBE_MAP does.
_NEEDS_PREVIOUS = frozenset({
    Op.OFFSET_TEXTURE_2D, Op.OFFSET_TEXTURE_2D_SCALE, Op.OFFSET_TEXTURE_RECTANGLE,
    Op.OFFSET_TEXTURE_RECTANGLE_SCALE, Op.DEPENDENT_AR_TEXTURE_2D, Op.DEPENDENT_GB_TEXTURE_2D,
    Op.DOT_PRODUCT, Op.DOT_PRODUCT_DEPTH_REPLACE, Op.DOT_PRODUCT_TEXTURE_2D,
    Op.DOT_PRODUCT_TEXTURE_RECTANGLE, Op.DOT_PRODUCT_TEXTURE_3D, Op.DOT_PRODUCT_TEXTURE_CUBE_MAP,
    Op.DOT_PRODUCT_DIFFUSE_CUBE_MAP, Op.DOT_PRODUCT_REFLECT_CUBE_MAP,
    Op.DOT_PRODUCT_CONST_EYE_REFLECT_CUBE_MAP})
_NEEDS_TWO = frozenset({
    Op.DOT_PRODUCT_DEPTH_REPLACE, Op.DOT_PRODUCT_TEXTURE_2D, Op.DOT_PRODUCT_TEXTURE_RECTANGLE,
    Op.DOT_PRODUCT_TEXTURE_3D, Op.DOT_PRODUCT_TEXTURE_CUBE_MAP, Op.DOT_PRODUCT_DIFFUSE_CUBE_MAP,
    Op.DOT_PRODUCT_REFLECT_CUBE_MAP, Op.DOT_PRODUCT_CONST_EYE_REFLECT_CUBE_MAP})
_NEEDS_THREE = frozenset({
    Op.DOT_PRODUCT_TEXTURE_CUBE_MAP, Op.DOT_PRODUCT_REFLECT_CUBE_MAP,
    Op.DOT_PRODUCT_CONST_EYE_REFLECT_CUBE_MAP})
_NOT_LAST = frozenset({Op.DOT_PRODUCT, Op.DOT_PRODUCT_DIFFUSE_CUBE_MAP})


def check_unit(unit: int) -> None:
    if not 0 <= unit < NUM_UNITS:
        raise TSError(f"texture unit {unit}: the GeForce3 has {NUM_UNITS} texture shader "
                      f"stages (GL_TEXTURE0_ARB..GL_TEXTURE{NUM_UNITS - 1}_ARB)")


def check_operation(unit: int, op: Operation) -> None:
    """The SHADER_OPERATION_NV errors of NV_texture_shader for texture unit ``unit``."""
    check_unit(unit)
    reason = None
    if unit == 0 and op in _NEEDS_PREVIOUS:
        reason = "it reads a previous stage's result, which unit 0 has none of"
    elif unit == 1 and op in _NEEDS_TWO:
        reason = "it needs two previous results or a dot product that unit 0 cannot make"
    elif unit == 2 and op in _NEEDS_THREE:
        reason = "it needs three previous results"
    elif unit == NUM_UNITS - 1 and op in _NOT_LAST:
        reason = ("only a later stage can use it" if op is Op.DOT_PRODUCT
                  else "it must be followed by a reflect cube map stage")
    if reason:
        raise TSError(f"texture unit {unit} cannot run {op.gl_name}: {reason} "
                      "(GL_INVALID_OPERATION)")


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
