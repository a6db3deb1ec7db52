"""The texture-shader readers: nvparse's ``!!TS1.0`` (every instruction, its quirks and
refusals), the C calls beside the combiner calls, setups read in order, and the printers
reading back. Expected values are written out from nvparse's ts1.0_inst.cpp and the
NV_texture_shader text, not computed by the code under test."""

from __future__ import annotations

import random
import subprocess

import pytest

from bumpdemo.combiners import EXPAND_NORMAL, UNSIGNED_IDENTITY, CombinerError
from bumpdemo.combiners.error import CSourceError
from bumpdemo.readers import (
    SetupError,
    TSSourceError,
    parse_ts,
    read_pipeline_c,
    read_setup,
)
from bumpdemo.readers.ts10_parser import INSTRUCTIONS
from bumpdemo.texture_shaders import CullMode, Operation, TextureShaderState, initial_state
from bumpdemo.texture_shaders.pipeline import Pipeline
from bumpdemo.texture_shaders.state import INITIAL_STAGE, StageState
from bumpdemo.texture_shaders.ts_printer import (
    effective,
    pipeline_c_source,
    ts_gl_calls,
    ts_source,
)

Op = Operation
DP = Op.DOT_PRODUCT
LESS, GEQUAL = CullMode.LESS, CullMode.GEQUAL


def ops(text: str) -> tuple[Operation, ...]:
    return parse_ts(text).state.operations


# ------------------------------------------------------------ every instruction

SINGLE = {  # instruction: (script after !!TS1.0, the operations of units 0..3)
    "nop": ("nop();", (Op.NONE,) * 4),
    "texture_1d": ("texture_1d();", (Op.TEXTURE_1D, Op.NONE, Op.NONE, Op.NONE)),
    "texture_2d": ("texture_2d();", (Op.TEXTURE_2D, Op.NONE, Op.NONE, Op.NONE)),
    "texture_rectangle": ("texture_rectangle();", (Op.TEXTURE_RECTANGLE,) + (Op.NONE,) * 3),
    "texture_3d": ("texture_3d();", (Op.TEXTURE_3D,) + (Op.NONE,) * 3),
    "texture_cube_map": ("texture_cube_map();", (Op.TEXTURE_CUBE_MAP,) + (Op.NONE,) * 3),
    "pass_through": ("pass_through();", (Op.PASS_THROUGH,) + (Op.NONE,) * 3),
    "cull_fragment": ("cull_fragment(LESS_THAN_ZERO, GEQUAL_TO_ZERO, GEQUAL_TO_ZERO, "
                      "LESS_THAN_ZERO);", (Op.CULL_FRAGMENT,) + (Op.NONE,) * 3),
    "dependent_ar": ("texture_2d(); dependent_ar(tex0);",
                     (Op.TEXTURE_2D, Op.DEPENDENT_AR_TEXTURE_2D, Op.NONE, Op.NONE)),
    "dependent_gb": ("texture_2d(); dependent_gb(tex0);",
                     (Op.TEXTURE_2D, Op.DEPENDENT_GB_TEXTURE_2D, Op.NONE, Op.NONE)),
    "offset_2d": ("texture_2d(); offset_2d(tex0, 0.5, -0.25, 0.125, 2);",
                  (Op.TEXTURE_2D, Op.OFFSET_TEXTURE_2D, Op.NONE, Op.NONE)),
    "offset_2d_scale": ("texture_2d(); offset_2d_scale(tex0, 1, 0, 0, 1, 4.0, -.5);",
                        (Op.TEXTURE_2D, Op.OFFSET_TEXTURE_2D_SCALE, Op.NONE, Op.NONE)),
    "offset_rectangle": ("texture_2d(); offset_rectangle(tex0, 2, 0, 0, 2);",
                         (Op.TEXTURE_2D, Op.OFFSET_TEXTURE_RECTANGLE, Op.NONE, Op.NONE)),
    "offset_rectangle_scale": ("texture_2d(); offset_rectangle_scale(tex0, 1, 0, 0, 1, 1, 0);",
                               (Op.TEXTURE_2D, Op.OFFSET_TEXTURE_RECTANGLE_SCALE, Op.NONE,
                                Op.NONE)),
}
# The dot-product groups, each on units 1.. after a texture_2d on unit 0, with the
# operations ts1.0_inst.cpp's Invoke sets on those units.
GROUPS = {
    "dot_product_2d": (Op.DOT_PRODUCT, Op.DOT_PRODUCT_TEXTURE_2D),
    "dot_product_rectangle": (DP, Op.DOT_PRODUCT_TEXTURE_RECTANGLE),
    "dot_product_depth_replace": (DP, Op.DOT_PRODUCT_DEPTH_REPLACE),
    "dot_product_3d": (DP, DP, Op.DOT_PRODUCT_TEXTURE_2D),  # sic: nvparse
    "dot_product_cube_map": (DP, DP, Op.DOT_PRODUCT_TEXTURE_CUBE_MAP),
    "dot_product_reflect_cube_map_eye_from_qs": (DP, DP, Op.DOT_PRODUCT_REFLECT_CUBE_MAP),
    "dot_product_reflect_cube_map_const_eye": (DP, DP, Op.DOT_PRODUCT_CONST_EYE_REFLECT_CUBE_MAP),
    "dot_product_cube_map_and_reflect_cube_map_eye_from_qs":
        (DP, Op.DOT_PRODUCT_DIFFUSE_CUBE_MAP, Op.DOT_PRODUCT_REFLECT_CUBE_MAP),
    "dot_product_cube_map_and_reflect_cube_map_const_eye":
        (DP, Op.DOT_PRODUCT_DIFFUSE_CUBE_MAP, Op.DOT_PRODUCT_CONST_EYE_REFLECT_CUBE_MAP),
}


def group_script(stem: str, expand: bool = True) -> str:
    size = len(GROUPS[stem])
    arg = "expand(tex0)" if expand else "tex0"
    lines = []
    for k in range(1, size + 1):
        extra = ", 0.25, 0.5, -1" if k == 1 and "const_eye" in stem else ""
        lines.append(f"{stem}_{k}of{size}({arg}{extra});")
    return "!!TS1.0\ntexture_2d();\n" + "\n".join(lines) + "\n"


def test_the_table_holds_nvparse_s_38_instructions():
    names = set(SINGLE) | {f"{stem}_{k}of{len(g)}" for stem, g in GROUPS.items()
                           for k in range(1, len(g) + 1)}
    assert len(names) == 38 and names == set(INSTRUCTIONS)


@pytest.mark.parametrize("name", sorted(SINGLE))
def test_each_single_instruction_sets_its_operation(name):
    script, expected = SINGLE[name]
    assert ops("!!TS1.0\n" + script) == expected


@pytest.mark.parametrize("stem", sorted(GROUPS))
@pytest.mark.parametrize("expand", [True, False])
def test_each_dot_product_group(stem, expand):
    read = parse_ts(group_script(stem, expand))
    expected = (Op.TEXTURE_2D, *GROUPS[stem]) + (Op.NONE,) * (3 - len(GROUPS[stem]))
    assert read.state.operations == expected
    mapping = EXPAND_NORMAL if expand else UNSIGNED_IDENTITY
    for unit in range(1, 1 + len(GROUPS[stem])):
        stage = read.state.stages[unit]
        assert stage.previous_texture_input == 0
        assert stage.rgba_unsigned_dot_product_mapping is mapping
    assert read.state.stages[0].rgba_unsigned_dot_product_mapping is UNSIGNED_IDENTITY


def test_parameters_the_instructions_set():
    state = parse_ts("!!TS1.0\n" + SINGLE["offset_2d_scale"][0]).state
    stage = state.stages[1]
    assert stage.previous_texture_input == 0
    assert stage.offset_texture_matrix == ((1.0, 0.0), (0.0, 1.0))
    assert (stage.offset_texture_scale, stage.offset_texture_bias) == (4.0, -0.5)
    # glTexEnvfv(GL_OFFSET_TEXTURE_MATRIX_NV, &args[1]): a1 a2 a3 a4 in the given order
    stage = parse_ts("!!TS1.0\n" + SINGLE["offset_2d"][0]).state.stages[1]
    assert stage.offset_texture_matrix == ((0.5, -0.25), (0.125, 2.0))
    cull = parse_ts("!!TS1.0\n" + SINGLE["cull_fragment"][0]).state.stages[0]
    assert cull.cull_modes == (LESS, GEQUAL, GEQUAL, LESS)


def test_parameters_an_instruction_does_not_set_keep_their_values():
    # offset_2d sets no scale or bias; nop sets only the operation (ts1.0_inst.cpp).
    start = initial_state().with_stage(1, offset_texture_scale=3.0, offset_texture_bias=0.25)
    start = start.with_stage(2, rgba_unsigned_dot_product_mapping=EXPAND_NORMAL,
                             operation=Op.TEXTURE_2D)
    state = parse_ts("!!TS1.0 texture_2d(); offset_2d(tex0, 1, 0, 0, 1);", start).state
    assert (state.stages[1].offset_texture_scale, state.stages[1].offset_texture_bias) == \
        (3.0, 0.25)
    assert state.stages[2].operation is Op.NONE  # the units after the last: nop
    assert state.stages[2].rgba_unsigned_dot_product_mapping is EXPAND_NORMAL


def test_lexer_comments_header_and_numbers():
    text = ("// a period script\n!!TS1.0\n/* unit 0 */ texture_2d(); # nvparse's # comment\n"
            "offset_2d_scale(tex0, +1., .5, -0, 1.5, 2, 0);\n")
    state = parse_ts(text).state
    assert state.stages[1].offset_texture_matrix == ((1.0, 0.5), (-0.0, 1.5))


# ------------------------------------------------------------ nvparse's behaviours


def test_dot_product_3d_3of3_sets_texture_2d_and_says_so():
    read = parse_ts(group_script("dot_product_3d"))
    assert read.state.stages[3].operation is Op.DOT_PRODUCT_TEXTURE_2D
    assert any("GL_DOT_PRODUCT_TEXTURE_2D_NV, as nvparse does" in w for w in read.warnings)


@pytest.mark.parametrize("stem", ["dot_product_reflect_cube_map_const_eye",
                                  "dot_product_cube_map_and_reflect_cube_map_const_eye"])
def test_const_eye_forms_set_a_zero_eye(stem):
    read = parse_ts(group_script(stem))
    assert all(stage.const_eye == (0.0, 0.0, 0.0) for stage in read.state.stages)
    assert any("ignores the eye (0.25, 0.5, -1)" in w for w in read.warnings)


def test_nvparse_never_enables_the_texture_shaders():
    read = parse_ts("!!TS1.0 texture_2d();")
    assert not read.state.enabled
    assert any("never enables GL_TEXTURE_SHADER_NV" in w for w in read.warnings)
    on = TextureShaderState(True, initial_state().stages)
    assert parse_ts("!!TS1.0 texture_2d();", on).state.enabled  # left as it was


def test_errors_nvparse_reports_but_applies_are_applied_with_a_warning():
    # "stage mismatch": a 2of2 after another group's 1of2; applied as nvparse applies it
    read = parse_ts("!!TS1.0 texture_2d(); dot_product_rectangle_1of2(tex0); "
                    "dot_product_2d_2of2(tex0);")
    assert read.state.operations[1:3] == (DP, Op.DOT_PRODUCT_TEXTURE_2D)
    assert any("stage mismatch" in w for w in read.warnings)
    # "no output on referenced texture": reading a cull_fragment unit
    read = parse_ts("!!TS1.0 cull_fragment(GEQUAL_TO_ZERO, GEQUAL_TO_ZERO, GEQUAL_TO_ZERO, "
                    "GEQUAL_TO_ZERO); dependent_ar(tex0);")
    assert read.state.operations[1] is Op.DEPENDENT_AR_TEXTURE_2D
    assert any("no output on referenced texture" in w for w in read.warnings)


def test_a_call_gl_refuses_changes_nothing():
    # A lone 1of2 on the last unit: GL refuses DOT_PRODUCT_NV there (INVALID_OPERATION),
    # so unit 3 keeps the operation it had.
    start = initial_state().with_stage(3, operation=Op.TEXTURE_CUBE_MAP)
    read = parse_ts("!!TS1.0 texture_2d(); texture_2d(); texture_2d(); "
                    "dot_product_2d_1of2(tex0);", start)
    assert read.state.operations[3] is Op.TEXTURE_CUBE_MAP
    assert read.state.stages[3].previous_texture_input == 0
    assert any("GL refuses a call nvparse makes" in w and "GL_INVALID_OPERATION" in w
               for w in read.warnings)


BAD_SCRIPTS = [
    ("!!TS1.0 texture_2d(); bump_map();", r"line 1, column 23: unknown instruction 'bump_map'"),
    ("!!TS1.0 texture_2dd();", r"unknown instruction 'texture_2dd'; did you mean texture_2d\?"),
    ("!!TS1.0 texture_2d(); offset_2d(tex1, 1, 0, 0, 1);", r"reads tex1, itself"),
    ("!!TS1.0 texture_2d(); dependent_ar(tex2);", r"reads tex2, a later unit"),
    ("!!TS1.0 nop(); nop(); nop(); dependent_gb(tex3);", r"knows no tex3"),
    ("!!TS1.0 texture_2d(); dot_product_2d_2of2(tex0);", r"its own group"),
    ("!!TS1.0 dot_product_cube_map_2of3(tex0);", r"prior stage missing"),
    ("!!TS1.0 nop(); nop(); nop(); nop(); nop();", r"too many instructions"),
    ("!!TS1.0 texture_2d()", r"expected ';' after texture_2d"),
    ("!!TS1.0 offset_2d(tex0, 1, 0, 0);", r"expected ',' between offset_2d's arguments"),
    ("!!TS1.0 texture_2d(); offset_2d(tex0, 1, 0, 0, a);", r"takes a number here, not 'a'"),
    ("!!TS1.0 cull_fragment(LESS, LESS, LESS, LESS);", r"GEQUAL_TO_ZERO or LESS_THAN_ZERO"),
    ("!!TS1.0 texture_2d(); dependent_ar(expand(tex0));", r"reads tex0, tex1 or tex2, not"),
    ("!!TS1.0 texture_2d(); /* never closed", r"never closed"),
    ("!!TS1.0 texture_2d(); {", r"unexpected character '\{'"),
    ("!!TS1.0\n// nothing\n", r"holds no instruction"),
    ("texture_2d();", r"starts with !!TS1.0"),
]


@pytest.mark.parametrize(("text", "message"), BAD_SCRIPTS, ids=[m for _, m in BAD_SCRIPTS])
def test_bad_scripts_are_one_clear_error(text, message):
    with pytest.raises(TSSourceError, match=message) as info:
        parse_ts(text)
    assert "\n" not in str(info.value)


# ------------------------------------------------------------ C calls

C_BLOCK = """
#define BUMP_UNIT GL_TEXTURE1_ARB
static const GLfloat bumpMatrix[4] = {0.5f, 0.0f, 0.0f, 0.5f};
void setupEMBM(int useCombiners)
{
    glActiveTextureARB(GL_TEXTURE0_ARB);
    glTexEnvi(GL_TEXTURE_SHADER_NV, GL_SHADER_OPERATION_NV, GL_TEXTURE_2D);
    glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);
    glActiveTextureARB(BUMP_UNIT);
    glTexEnvi(GL_TEXTURE_SHADER_NV, GL_SHADER_OPERATION_NV, GL_OFFSET_TEXTURE_2D_SCALE_NV);
    glTexEnvi(GL_TEXTURE_SHADER_NV, GL_PREVIOUS_TEXTURE_INPUT_NV, GL_TEXTURE0_ARB);
    glTexEnvfv(GL_TEXTURE_SHADER_NV, GL_OFFSET_TEXTURE_MATRIX_NV, bumpMatrix);
    glTexEnvf(GL_TEXTURE_SHADER_NV, GL_OFFSET_TEXTURE_2D_SCALE_NV, 2.0f);
    glTexEnvf(GL_TEXTURE_SHADER_NV, GL_OFFSET_TEXTURE_2D_BIAS_NV, 0.25f);
    glActiveTextureARB(GL_TEXTURE2_ARB);
    glTexEnvi(GL_TEXTURE_SHADER_NV, GL_SHADER_OPERATION_NV, GL_NONE);
    glActiveTextureARB(GL_TEXTURE3_ARB);
    glTexEnvi(GL_TEXTURE_SHADER_NV, GL_SHADER_OPERATION_NV, GL_NONE);
    glActiveTextureARB(GL_TEXTURE0_ARB);
    glEnable(GL_TEXTURE_SHADER_NV);
    if (useCombiners) {
        glCombinerParameteriNV(GL_NUM_GENERAL_COMBINERS_NV, 1);
        glCombinerInputNV(GL_COMBINER0_NV, GL_RGB, GL_VARIABLE_A_NV, GL_TEXTURE1_ARB,
                          GL_UNSIGNED_IDENTITY_NV, GL_RGB);
        glFinalCombinerInputNV(GL_VARIABLE_B_NV, GL_SPARE0_NV, GL_UNSIGNED_IDENTITY_NV, GL_RGB);
        glEnable(GL_REGISTER_COMBINERS_NV);
    }
}
"""


def test_c_block_mixing_texture_shader_and_combiner_calls():
    read = read_pipeline_c(C_BLOCK, variables={"useCombiners": 1})
    ts = read.texture_shaders
    assert ts.enabled and read.active_unit == 0
    assert ts.operations == (Op.TEXTURE_2D, Op.OFFSET_TEXTURE_2D_SCALE, Op.NONE, Op.NONE)
    stage = ts.stages[1]
    assert stage.offset_texture_matrix == ((0.5, 0.0), (0.0, 0.5))
    assert (stage.offset_texture_scale, stage.offset_texture_bias) == (2.0, 0.25)
    assert read.combiners.calls == 4 and read.combiners.config.num_stages == 1
    assert "glTexEnvi(GL_TEXTURE_ENV, …)" in [s.text for s in read.combiners.ignored]
    without = read_pipeline_c(C_BLOCK, variables={"useCombiners": 0})
    assert without.combiners.calls == 0 and without.texture_shaders == ts


def test_c_reads_every_parameter_and_its_forms():
    text = """glActiveTexture(GL_TEXTURE1);
        glTexEnvi(GL_TEXTURE_SHADER_NV, GL_SHADER_OPERATION_NV, GL_CULL_FRAGMENT_NV);
        GLint modes[4] = {GL_LESS, GL_GEQUAL, GL_LESS, GL_GEQUAL};
        glTexEnviv(GL_TEXTURE_SHADER_NV, GL_CULL_MODES_NV, modes);
        glTexEnvi(GL_TEXTURE_SHADER_NV, GL_RGBA_UNSIGNED_DOT_PRODUCT_MAPPING_NV,
                  GL_EXPAND_NORMAL_NV);
        glTexEnvfv(GL_TEXTURE_SHADER_NV, GL_CONST_EYE_NV, (GLfloat[]){0.0f, 1.0f, 0.0f});
        glTexEnvf(GL_TEXTURE_SHADER_NV, GL_OFFSET_TEXTURE_SCALE_NV, 0.5);
        qglTexEnvfv(GL_TEXTURE_SHADER_NV, GL_OFFSET_TEXTURE_BIAS_NV, (GLfloat[]){-1.0f});"""
    stage = read_pipeline_c(text).texture_shaders.stages[1]
    assert stage.operation is Op.CULL_FRAGMENT
    assert stage.cull_modes == (LESS, GEQUAL, LESS, GEQUAL)
    assert stage.rgba_unsigned_dot_product_mapping is EXPAND_NORMAL
    assert (stage.offset_texture_scale, stage.offset_texture_bias) == (0.5, -1.0)
    # The constant eye is one vector in GL ("a vector of three floating-point values for
    # the constant eye vector", Required State): every stage holds it.
    state = read_pipeline_c(text).texture_shaders
    assert {s.const_eye for s in state.stages} == {(0.0, 1.0, 0.0)}


C_ERRORS = [  # one per NV_texture_shader TexEnv error, and the enums a call does not take
    ("glActiveTextureARB(GL_TEXTURE1_ARB);\nglTexEnvi(GL_TEXTURE_SHADER_NV, "
     "GL_PREVIOUS_TEXTURE_INPUT_NV, GL_TEXTURE1_ARB);", r"line 2: .*names itself.*INVALID_OP"),
    ("glTexEnvi(GL_TEXTURE_SHADER_NV, GL_SHADER_OPERATION_NV, GL_OFFSET_TEXTURE_2D_NV);",
     r"GL refuses GL_OFFSET_TEXTURE_2D_NV on texture unit 0 .*GL_INVALID_OPERATION"),
    ("glActiveTextureARB(GL_TEXTURE1_ARB);\nglTexEnvi(GL_TEXTURE_SHADER_NV, "
     "GL_SHADER_OPERATION_NV, GL_DOT_PRODUCT_TEXTURE_2D_NV);",
     r"GL refuses GL_DOT_PRODUCT_TEXTURE_2D_NV on texture unit 1 .*GL_INVALID_OPERATION"),
    ("glActiveTextureARB(GL_TEXTURE2_ARB);\nglTexEnvi(GL_TEXTURE_SHADER_NV, "
     "GL_SHADER_OPERATION_NV, GL_DOT_PRODUCT_REFLECT_CUBE_MAP_NV);",
     r"on texture unit 2 \(it needs three previous results.*GL_INVALID_OPERATION"),
    ("glActiveTextureARB(GL_TEXTURE3_ARB);\nglTexEnvi(GL_TEXTURE_SHADER_NV, "
     "GL_SHADER_OPERATION_NV, GL_DOT_PRODUCT_DIFFUSE_CUBE_MAP_NV);",
     r"GL refuses GL_DOT_PRODUCT_DIFFUSE_CUBE_MAP_NV on texture unit 3.*GL_INVALID_OPERATION"),
    ("glActiveTextureARB(GL_TEXTURE3_ARB);\nglTexEnvi(GL_TEXTURE_SHADER_NV, "
     "GL_SHADER_OPERATION_NV, GL_DOT_PRODUCT_NV);",
     r"GL refuses GL_DOT_PRODUCT_NV on texture unit 3"),
    ("glTexEnvi(GL_TEXTURE_SHADER_NV, GL_SHADER_OPERATION_NV, GL_MODULATE_X);",
     r"'GL_MODULATE_X', a variable or a name"),
    ("glTexEnvi(GL_TEXTURE_SHADER_NV, GL_SHADER_OPERATION_NV, GL_RGB);",
     r"is GL_RGB, not a texture shader operation \(GL_INVALID_ENUM\)"),
    ("glTexEnvi(GL_TEXTURE_SHADER_NV, GL_RGBA_UNSIGNED_DOT_PRODUCT_MAPPING_NV, "
     "GL_SIGNED_IDENTITY_NV);", r"not GL_UNSIGNED_IDENTITY_NV or GL_EXPAND_NORMAL_NV"),
    ("glTexEnvi(GL_TEXTURE_SHADER_NV, GL_SHADER_CONSISTENT_NV, 1);",
     r"not a texture shader parameter this call sets \(GL_INVALID_ENUM\)"),
    ("glTexEnvf(GL_TEXTURE_SHADER_NV, GL_OFFSET_TEXTURE_MATRIX_NV, 1.0f);",
     r"takes 4 values; set it with glTexEnvfv"),
    ("glActiveTextureARB(GL_TEXTURE4_ARB);", r"not GL_TEXTURE0_ARB..GL_TEXTURE3_ARB"),
]


@pytest.mark.parametrize(("text", "message"), C_ERRORS, ids=[m[:40] for _, m in C_ERRORS])
def test_c_errors_gl_raises_are_refused(text, message):
    with pytest.raises(CSourceError, match=message):
        read_pipeline_c(text)


def test_c_branches_and_aliases_as_for_the_combiner_calls():
    text = """if (hasTextureShader) {
                  SetEnv(GL_TEXTURE_SHADER_NV, GL_SHADER_OPERATION_NV, GL_TEXTURE_CUBE_MAP_ARB);
                  glEnable(GL_TEXTURE_SHADER_NV);
              } else {
                  glDisable(GL_TEXTURE_SHADER_NV);
              }"""
    on = read_pipeline_c(text, variables={"hasTextureShader": 1},
                         aliases={"SetEnv": "glTexEnvi"}).texture_shaders
    assert on.enabled and on.operations[0] is Op.TEXTURE_CUBE_MAP
    off = read_pipeline_c(text, variables={"hasTextureShader": 0},
                          aliases={"SetEnv": "glTexEnvi"}).texture_shaders
    assert not off.enabled and off.operations[0] is Op.NONE
    with pytest.raises(CSourceError, match="if"):
        read_pipeline_c(text, aliases={"SetEnv": "glTexEnvi"})
    # A loop that only sets texture environments of GL_TEXTURE_ENV changes nothing here.
    plain = "for (i = 0; i < 4; i++) glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);"
    assert read_pipeline_c(plain).texture_shaders == initial_state()


# ------------------------------------------------------------ setups in order

RC = "!!RC1.0\nout.rgb = tex1;\nout.a = tex1;\n"


def test_read_setup_applies_texts_in_order():
    read = read_setup([("bump.ts", "!!TS1.0 texture_2d(); offset_2d(tex0, 1, 0, 0, 1);"),
                       ("bump.rc", RC)])
    assert read.kinds == ("TS1.0", "RC1.0")
    assert read.pipeline.texture_shaders.operations[:2] == (Op.TEXTURE_2D, Op.OFFSET_TEXTURE_2D)
    assert read.pipeline.texture_shaders.enabled  # as the program around nvparse enables it
    assert any("as the program around nvparse does" in n for n in read.notes)
    assert any(w.startswith("bump.ts: ") for w in read.warnings)
    assert read.pipeline.combiners is not None
    # A C block after the script continues from its state: unit 1's matrix changes only.
    later = read_setup(["!!TS1.0 texture_2d(); offset_2d(tex0, 1, 0, 0, 1);",
                        "glActiveTextureARB(GL_TEXTURE1_ARB);\nglTexEnvfv(GL_TEXTURE_SHADER_NV,"
                        " GL_OFFSET_TEXTURE_MATRIX_NV, (GLfloat[]){2, 0, 0, 2});"])
    stage = later.pipeline.texture_shaders.stages[1]
    assert stage.operation is Op.OFFSET_TEXTURE_2D and stage.offset_texture_matrix == \
        ((2.0, 0.0), (0.0, 2.0))
    assert later.pipeline.combiners is None


def test_read_setup_reads_nvparse_strings_in_c_and_names_the_text():
    text = ('void init(void) {\n  nvparse("!!TS1.0\\n"\n          "texture_2d();\\n"\n'
            '          "dependent_ar(tex0);\\n");\n  nvparse("' + RC.replace("\n", "\\n") +
            '");\n}\n')
    read = read_setup([("demo.cpp", text)])
    assert read.kinds == ("RC1.0 and TS1.0 in C strings",)
    assert read.pipeline.texture_shaders.operations[1] is Op.DEPENDENT_AR_TEXTURE_2D
    with pytest.raises(SetupError, match=r"^second\.ts: line 1, column 9: unknown instruction"):
        read_setup([("first.rc", RC), ("second.ts", "!!TS1.0 bump();")])
    with pytest.raises(SetupError, match="no texture-shader or register-combiner calls"):
        read_setup([("empty.c", "int x = 1;")])


# ------------------------------------------------------------ printers


def random_state(rng: random.Random) -> TextureShaderState:
    """Any GL-legal state (each stage's operation allowed on its unit)."""
    from bumpdemo.readers.ts_texenv import check_operation

    stages = []
    for unit in range(4):
        while True:
            op = rng.choice(list(Op))
            try:
                check_operation(unit, op)
                break
            except CombinerError:
                continue
        stages.append(StageState(
            op, tuple(rng.choice([LESS, GEQUAL]) for _ in range(4)),
            rng.choice([UNSIGNED_IDENTITY, EXPAND_NORMAL]),
            rng.randrange(unit) if unit else 0,
            ((rng.uniform(-2, 2), rng.choice([0.0, 0.5])), (1e-5, rng.uniform(-1, 1))),
            rng.choice([1.0, 0.25, 3.0]), rng.choice([0.0, -0.5]), INITIAL_STAGE.const_eye))
    eye = rng.choice([(0.0, 0.0, -1.0), (0.0, 0.0, 0.0), (0.5, -0.25, 1.0)])
    return TextureShaderState(rng.random() < 0.5,
                              tuple(StageState(**{**s.__dict__, "const_eye": eye})
                                    for s in stages))


@pytest.mark.parametrize("seed", range(40))
def test_printed_c_reads_back_to_the_same_state(seed):
    state = random_state(random.Random(seed))
    read = read_pipeline_c("\n".join(ts_gl_calls(state)))
    assert read.texture_shaders == state and read.active_unit == 0


@pytest.mark.parametrize("seed", range(40))
def test_printed_ts_reads_back_to_what_ts_can_say(seed):
    state = random_state(random.Random(seed))
    try:
        text = ts_source(state)
    except CombinerError as exc:  # what TS1.0 cannot say is refused in one line
        assert "\n" not in str(exc)
        return
    assert effective(parse_ts(text).state) == effective(TextureShaderState(False, state.stages))


@pytest.mark.parametrize("stem", sorted(GROUPS))
def test_printed_ts_of_each_group_reads_back(stem):
    state = parse_ts(group_script(stem)).state
    if stem == "dot_product_3d":  # DP, DP, DOT_PRODUCT_TEXTURE_2D: printed as 1of2 + a 2d pair
        assert "dot_product_2d_1of2(expand(tex0));\ndot_product_2d_1of2" in ts_source(state)
    assert effective(parse_ts(ts_source(state)).state) == effective(state)


def test_ts_printer_refuses_what_ts_cannot_say():
    state = initial_state().with_stage(0, operation=Op.TEXTURE_2D)
    state = state.with_stage(1, operation=DP).with_stage(2, operation=DP)
    with pytest.raises(CombinerError, match="no TS1.0 instruction sets"):
        ts_source(state.with_stage(3, operation=Op.DOT_PRODUCT_TEXTURE_3D))
    eye = parse_ts(group_script("dot_product_reflect_cube_map_const_eye")).state
    for unit in range(4):
        eye = eye.with_stage(unit, const_eye=(0.0, 0.0, -1.0))
    with pytest.raises(CombinerError, match="const_eye instructions set"):
        ts_source(eye)


def test_printed_pipeline_c_compiles_and_reads_back(tmp_path):
    from tests.helpers import c_compiler, random_config

    cc = c_compiler()
    files = []
    for seed in range(6):
        state = random_state(random.Random(seed))
        config = random_config(seed)
        source = pipeline_c_source(Pipeline(state, config), f"setup{seed}")
        read = read_pipeline_c(source, profile=config.profile)
        assert read.texture_shaders == state and read.combiners.config == config
        files.append(tmp_path / f"p{seed}.c")
        files[-1].write_text(source)
    run = subprocess.run([cc, "-std=c99", "-fsyntax-only", "-Werror=implicit-function-"
                          "declaration", "-Werror=int-conversion", *map(str, files)],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr[:2000]


def test_engine_wrappers_taking_the_unit_number_and_array_offsets():
    # DarkPlaces' GL_ActiveTexture(1) takes the unit's number; a Quake II engine passes
    # &args[1], the four values after the array's first.
    text = """float args[5] = {9.0f, 0.05f, 0.0f, 0.0f, 0.04f};
              GL_ActiveTexture(0);
              qglTexEnvi(GL_TEXTURE_SHADER_NV, GL_SHADER_OPERATION_NV, GL_TEXTURE_2D);
              GL_ActiveTexture(1);
              qglTexEnvi(GL_TEXTURE_SHADER_NV, GL_SHADER_OPERATION_NV, GL_OFFSET_TEXTURE_2D_NV);
              qglTexEnvfv(GL_TEXTURE_SHADER_NV, GL_OFFSET_TEXTURE_MATRIX_NV, &args[1]);"""
    read = read_pipeline_c(text, aliases={"GL_ActiveTexture": "glActiveTextureIndex"})
    assert read.active_unit == 1
    assert read.texture_shaders.stages[1].offset_texture_matrix == ((0.05, 0.0), (0.0, 0.04))
    with pytest.raises(CSourceError, match=r"'4' is not 0\.\.3"):
        read_pipeline_c("GL_ActiveTexture(4);",
                        aliases={"GL_ActiveTexture": "glActiveTextureIndex"})


def test_a_file_holding_a_ts_and_an_rc_script_reads_both():
    read = read_setup([("water.txt", "!!TS1.0\ntexture_2d();\nnop();\n\n" + RC)])
    assert read.kinds == ("TS1.0 and RC1.0",)
    assert read.pipeline.texture_shaders.operations[0] is Op.TEXTURE_2D
    assert read.pipeline.combiners is not None
    with pytest.raises(SetupError, match=r"^water\.txt: the RC1\.0 script at line 3: "):
        read_setup([("water.txt", "!!TS1.0\nnop();\n!!RC1.0\nout.rgb = bogus;\n")])
