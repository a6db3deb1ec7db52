"""The texture-shader vocabulary and GL's initial state, against the spec's tables."""

from __future__ import annotations

import pytest

from bumpdemo.combiners import EXPAND_NORMAL, UNSIGNED_IDENTITY
from bumpdemo.texture_shaders import (
    FORMATS_BY_GL_NAME,
    OPERATIONS_BY_ENUM,
    OPERATIONS_BY_GL_NAME,
    CullMode,
    InternalFormat,
    Operation,
    StageState,
    TextureShaderState,
    initial_state,
    stages,
)

# NV_texture_shader, "New State", table 6.TextureShaders (initial values), and 3.8.13.3.
SPEC_INITIAL = {
    "operation": Operation.NONE,
    "cull_modes": (CullMode.GEQUAL,) * 4,
    "rgba_unsigned_dot_product_mapping": UNSIGNED_IDENTITY,
    "previous_texture_input": 0,  # TEXTURE0_ARB
    "const_eye": (0.0, 0.0, -1.0),
    "offset_texture_matrix": ((1.0, 0.0), (0.0, 1.0)),  # (1,0,0,1)
    "offset_texture_scale": 1.0,
    "offset_texture_bias": 0.0,
}

# "New Tokens" (and NV_texture_shader2 for the 3D ones), written out here independently.
SPEC_ENUMS = {
    "GL_NONE": 0, "GL_TEXTURE_1D": 0x0DE0, "GL_TEXTURE_2D": 0x0DE1,
    "GL_TEXTURE_RECTANGLE_NV": 0x84F5, "GL_TEXTURE_CUBE_MAP_ARB": 0x8513,
    "GL_TEXTURE_3D": 0x806F, "GL_PASS_THROUGH_NV": 0x86E6, "GL_CULL_FRAGMENT_NV": 0x86E7,
    "GL_OFFSET_TEXTURE_2D_NV": 0x86E8, "GL_OFFSET_TEXTURE_2D_SCALE_NV": 0x86E2,
    "GL_OFFSET_TEXTURE_RECTANGLE_NV": 0x864C, "GL_OFFSET_TEXTURE_RECTANGLE_SCALE_NV": 0x864D,
    "GL_DEPENDENT_AR_TEXTURE_2D_NV": 0x86E9, "GL_DEPENDENT_GB_TEXTURE_2D_NV": 0x86EA,
    "GL_DOT_PRODUCT_NV": 0x86EC, "GL_DOT_PRODUCT_DEPTH_REPLACE_NV": 0x86ED,
    "GL_DOT_PRODUCT_TEXTURE_2D_NV": 0x86EE, "GL_DOT_PRODUCT_TEXTURE_RECTANGLE_NV": 0x864E,
    "GL_DOT_PRODUCT_TEXTURE_3D_NV": 0x86EF, "GL_DOT_PRODUCT_TEXTURE_CUBE_MAP_NV": 0x86F0,
    "GL_DOT_PRODUCT_DIFFUSE_CUBE_MAP_NV": 0x86F1, "GL_DOT_PRODUCT_REFLECT_CUBE_MAP_NV": 0x86F2,
    "GL_DOT_PRODUCT_CONST_EYE_REFLECT_CUBE_MAP_NV": 0x86F3,
}


def test_initial_state_is_the_spec_table():
    state = initial_state()
    assert state.enabled is False  # TEXTURE_SHADER_NV  B  IsEnabled  False
    assert len(state.stages) == 4
    for stage in state.stages:
        assert {name: getattr(stage, name) for name in SPEC_INITIAL} == SPEC_INITIAL


def test_the_23_operations_and_their_enums():
    assert len(Operation) == 23
    assert {op.gl_name: op.gl_enum for op in Operation} == SPEC_ENUMS
    assert OPERATIONS_BY_ENUM[0x86F3] is Operation.DOT_PRODUCT_CONST_EYE_REFLECT_CUBE_MAP
    assert OPERATIONS_BY_GL_NAME["GL_DOT_PRODUCT_NV"] is Operation.DOT_PRODUCT
    assert (CullMode.LESS.gl_enum, CullMode.GEQUAL.gl_enum) == (0x0201, 0x0206)


def test_formats_table_316_signedness_and_bits():
    f = FORMATS_BY_GL_NAME
    assert f["GL_SIGNED_RGB8_UNSIGNED_ALPHA8_NV"].signed == (True, True, True, False)
    assert f["GL_SIGNED_RGB8_UNSIGNED_ALPHA8_NV"].mixed_signedness
    assert f["GL_SIGNED_HILO16_NV"].bits == (16, 16) and f["GL_SIGNED_HILO16_NV"].all_signed
    assert f["GL_HILO16_NV"].gl_enum == 0x86F8 and not f["GL_HILO16_NV"].any_signed
    assert f["GL_DSDT8_MAG8_INTENSITY8_NV"].components == ("DS", "DT", "MAG", "I")
    assert f["GL_DSDT8_MAG8_INTENSITY8_NV"].signed == (True, True, False, False)
    assert f["GL_DSDT_MAG_INTENSITY_NV"].gl_enum == 0x86DC
    assert InternalFormat.SIGNED_INTENSITY8.gl_enum == 0x8708
    assert len({fmt.gl_enum for fmt in InternalFormat}) == len(InternalFormat)


def test_stage_records_check_their_fields():
    with pytest.raises(ValueError, match="EXPAND_NORMAL"):
        StageState(rgba_unsigned_dot_product_mapping=UNSIGNED_IDENTITY.__class__.SIGNED_IDENTITY)
    with pytest.raises(ValueError, match="texture unit"):
        StageState(previous_texture_input=8)
    with pytest.raises(ValueError, match="4 stages"):
        TextureShaderState(True, (StageState(),))
    s = stages(Operation.TEXTURE_2D, Operation.DOT_PRODUCT,
               rgba_unsigned_dot_product_mapping=EXPAND_NORMAL)
    assert s.enabled and s.operations[:2] == (Operation.TEXTURE_2D, Operation.DOT_PRODUCT)
    assert s.operations[2:] == (Operation.NONE,) * 2
    assert s.with_stage(3, previous_texture_input=2).stages[3].previous_texture_input == 2


def test_records_normalise_lists_and_compare_by_value():
    a = StageState(cull_modes=[CullMode.LESS] * 4, offset_texture_matrix=[[1, 0], [0, 2]],
                   const_eye=[0, 1, 0], offset_texture_scale=2)
    b = StageState(cull_modes=(CullMode.LESS,) * 4,
                   offset_texture_matrix=((1.0, 0.0), (0.0, 2.0)), const_eye=(0.0, 1.0, 0.0),
                   offset_texture_scale=2.0)
    assert a == b and hash(a) == hash(b)
    assert TextureShaderState(True, [a] * 4) == TextureShaderState(True, (b,) * 4)
    with pytest.raises(ValueError, match="three floats"):
        StageState(const_eye=(0.0, 1.0))
