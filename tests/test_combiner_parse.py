"""Reading period register-combiner code: C calls (parse_c) and nvparse !!RC1.0 (parse_rc).

Round trips over every configuration the combiner tests build, and agreement of the
compiled GLSL with NumPy on parsed setups, are in test_combiner_glsl.py; here: each
piece of the two grammars, the shipped examples, NV_register_combiners2's arithmetic,
and one broken text per error (each error is one line naming where).
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from bumpdemo.combiners import (
    ALPHA,
    BLUE,
    CONSTANT_COLOR0,
    CONSTANT_COLOR1,
    E_TIMES_F,
    EXPAND_NEGATE,
    EXPAND_NORMAL,
    FOG,
    GEFORCE3,
    GEFORCE256,
    HALF_BIAS_NEGATE,
    HALF_BIAS_NORMAL,
    PRIMARY_COLOR,
    RGB,
    SCALE_BY_TWO,
    SECONDARY_COLOR,
    SIGNED_IDENTITY,
    SIGNED_NEGATE,
    SPARE0,
    SPARE0_PLUS_SECONDARY_COLOR,
    SPARE1,
    TEXTURE0,
    TEXTURE1,
    TEXTURE2,
    UNSIGNED_IDENTITY,
    UNSIGNED_INVERT,
    ZERO,
    A,
    B,
    C,
    CombinerError,
    CombinerSetup,
    D,
    E,
    F,
    G,
    Mapping,
    compile_glsl,
    evaluate,
    gl_calls,
    rc_source,
    uniform_values,
)
from bumpdemo.maps.assets import asset_path
from bumpdemo.readers import (
    CSourceError,
    RCSourceError,
    embedded_scripts,
    is_rc,
    parse_c,
    parse_rc,
    read_c,
)
from bumpdemo.techniques.dot3.program import build_passes

from .helpers import gl_initial_setup


def shipped(name: str) -> str:
    return asset_path(f"combiners/{name}").read_text()


def modulate() -> CombinerSetup:
    """final rgb = tex0 * primary (the smallest useful setup)."""
    return CombinerSetup(GEFORCE3).final_input(A, TEXTURE0).final_input(B, PRIMARY_COLOR)


# ---------------------------------------------------------------------- C source


def test_c_as_engines_wrote_it():
    text = """
    // a renderer backend
    static GLfloat warm[] = { 1.0f, 0.5f, 0.25f, 1.0f };
    void setup(renderer_t *r) {
        int i = 0;                     /* not a combiner call */
        qglEnable(GL_REGISTER_COMBINERS_NV);
        pglCombinerParameteriNV(GL_NUM_GENERAL_COMBINERS_NV, 1);
        r->glCombinerParameterfvNV(GL_CONSTANT_COLOR0_NV, warm);
        obj.glCombinerParameterfvNV(GL_CONSTANT_COLOR1_NV, (GLfloat[]){0.5f, 0, 0, 1});
        glCombinerInputNV(GL_COMBINER0_NV + 0, GL_RGB, GL_VARIABLE_A_NV,
                          GL_TEXTURE0,                  /* the core name */
                          GL_EXPAND_NORMAL_NV, GL_RGB);
        glCombinerInputNV(GL_COMBINER0_NV, GL_RGB, GL_VARIABLE_B_NV, GL_TEXTURE0_ARB + 1,
                          GL_EXPAND_NORMAL_NV, (GLenum) GL_RGB);
        glBindTexture(GL_TEXTURE_2D, tex);
        glCombinerOutputNV(GL_COMBINER0_NV, GL_RGB, GL_SPARE0_NV, GL_DISCARD_NV,
                           GL_DISCARD_NV, GL_NONE, GL_NONE, GL_TRUE, GL_FALSE, GL_FALSE);
        glFinalCombinerInputNV(GL_VARIABLE_A_NV, GL_SPARE0_NV, GL_UNSIGNED_IDENTITY_NV,
                               GL_RGB);
        glFinalCombinerInputNV(GL_VARIABLE_B_NV, GL_CONSTANT_COLOR0_NV,
                               0x8536, GL_RGB);   // GL_UNSIGNED_IDENTITY_NV by value
        glFinalCombinerInputNV(GL_VARIABLE_D_NV, GL_CONSTANT_COLOR1_NV,
                               GL_UNSIGNED_IDENTITY_NV, GL_RGB);
    }
    """
    # On GL's initial state: stage 0's alpha portion still passes the primary alpha into
    # SPARE0, and the final combiner's C (FOG) and G (SPARE0 alpha) stay as GL set them.
    expected = (gl_initial_setup().constant_color(0, (1, 0.5, 0.25, 1))
                .constant_color(1, (0.5, 0, 0, 1))
                .input(0, RGB, A, TEXTURE0, EXPAND_NORMAL)
                .input(0, RGB, B, TEXTURE1, EXPAND_NORMAL)
                .output(0, RGB, ab=SPARE0, ab_dot=True)
                .final_input(A, SPARE0).final_input(B, CONSTANT_COLOR0)
                .final_input(D, CONSTANT_COLOR1).build())
    parsed = read_c(text)
    assert parsed.config == expected
    assert [s.text for s in parsed.ignored] == [
        "void setup(renderer_t *r)", "int i = 0", "glBindTexture(GL_TEXTURE_2D, tex)"]
    assert [s.line for s in parsed.ignored] == [4, 5, 15]


def test_c_named_constants_and_the_other_parameter_calls():
    text = """glCombinerParameterfvNV(GL_CONSTANT_COLOR0_NV, &light[0]);
              glCombinerParameterfNV(GL_NUM_GENERAL_COMBINERS_NV, 2.0f);
              glCombinerParameterivNV(GL_COLOR_SUM_CLAMP_NV, {1});
              glFinalCombinerInputNV(GL_VARIABLE_B_NV, GL_SPARE0_PLUS_SECONDARY_COLOR_NV,
                                     GL_UNSIGNED_IDENTITY_NV, GL_RGB);
              glFinalCombinerInputNV(GL_VARIABLE_A_NV, GL_CONSTANT_COLOR0_NV,
                                     GL_UNSIGNED_IDENTITY_NV, GL_RGB);"""
    config = parse_c(text, {"light": (0.25, 0.5, 0.75, 1.0)})
    assert config.constant_color0 == (0.25, 0.5, 0.75, 1.0)
    assert config.num_stages == 2 and config.final.color_sum_clamp
    unclamped = parse_c(text.replace("{1}", "{0}"), {"light": (0, 0, 0, 0)})
    assert not unclamped.final.color_sum_clamp
    # Without the clamp call, GL's initial COLOR_SUM_CLAMP_NV applies: True (the spec's
    # New State table).
    lines = [line for line in text.splitlines() if "CLAMP" not in line]
    assert parse_c("\n".join(lines), {"light": (0, 0, 0, 0)}).final.color_sum_clamp


def test_c_enable_and_disable():
    # COLOR_SUM_CLAMP_NV is a combiner parameter, not a glEnable capability: GL raises
    # INVALID_ENUM and changes nothing, so the reader refuses it instead of guessing.
    with pytest.raises(CSourceError, match="not a glEnable capability"):
        parse_c("glDisable(GL_COLOR_SUM_CLAMP_NV);")
    text = ("glEnable(GL_PER_STAGE_CONSTANTS_NV);\nglCombinerStageParameterfvNV(GL_COMBINER0_NV,"
            " GL_CONSTANT_COLOR1_NV, c);\n")
    config = parse_c(text, {"c": (0.5, 0.5, 0.5, 0.5)})
    assert config.per_stage_constants and config.stages[0].constants[1] == (0.5,) * 4
    disabled = parse_c(text + "glDisable(GL_PER_STAGE_CONSTANTS_NV);", {"c": (1, 1, 1, 1)})
    assert not disabled.per_stage_constants and disabled.stages[0].constants[1] == (0,) * 4


@pytest.mark.parametrize(("text", "message"), [
    ("glCombinerInputNV(GL_COMBINER0_NV, GL_RGB, GL_VARIABLE_A_NV, myTexture, "
     "GL_EXPAND_NORMAL_NV, GL_RGB);",
     "line 1: glCombinerInputNV: argument 4 (input) is 'myTexture', a variable"),
    ("\n\nglCombinerParameterfvNV(GL_CONSTANT_COLOR0_NV, lightColor);",
     "line 3: glCombinerParameterfvNV: argument 2 (params) is 'lightColor', a variable; "
     "pass its value as constants={'lightColor': (r, g, b, a)}"),
    ("glCombinerInputNV(GL_COMBINER0_NV, GL_RGB, GL_VARIABLE_A_NV);",
     "line 1: glCombinerInputNV: takes 6 arguments"),
    ("glCombinerInputNV(GL_COMBINER0_NV, GL_RGB, GL_VARIABLE_E_NV, GL_ZERO, "
     "GL_UNSIGNED_IDENTITY_NV, GL_RGB);",
     "argument 3 (variable) is GL_VARIABLE_E_NV, not GL_VARIABLE_A_NV..GL_VARIABLE_D_NV"),
    ("glCombinerInputNV(GL_COMBINER0_NV + 9, GL_RGB, GL_VARIABLE_A_NV, GL_ZERO, "
     "GL_UNSIGNED_IDENTITY_NV, GL_RGB);", "is not GL_COMBINER0_NV..GL_COMBINER7_NV"),
    ("glCombinerOutputNV(GL_COMBINER0_NV, GL_RGB, GL_SPARE0_NV, GL_DISCARD_NV, GL_DISCARD_NV, "
     "GL_NONE, GL_NONE, 2, GL_FALSE, GL_FALSE);", "argument 8 (abDotProduct) must be GL_TRUE"),
    ("glCombinerInputNV(GL_COMBINER0_NV, GL_RGB, GL_VARIABLE_A_NV, GL_TEXTURE0_ARB, "
     "GL_EXPAND_NORMAL_NV, GL_BLUE);",
     "line 1: glCombinerInputNV: general combiner stage 0, RGB portion, variable A: "
     "component usage BLUE"),
    ("glCombinerInputNV(GL_COMBINER2_NV, GL_RGB, GL_VARIABLE_A_NV, GL_TEXTURE0_ARB, "
     "GL_EXPAND_NORMAL_NV, GL_RGB);", "general combiner stage 2 does not exist: GeForce 256"),
    ("glCombinerInputNV(GL_COMBINER0_NV, GL_RGB, GL_VARIABLE_A_NV, GL_TEXTURE2_ARB, "
     "GL_EXPAND_NORMAL_NV, GL_RGB);", "TEXTURE2 needs texture unit 2"),
    ("glEnable(GL_PER_STAGE_CONSTANTS_NV);", "NV_register_combiners2, which GeForce 256"),
    ("glCombinerParameteriNV(GL_NUM_GENERAL_COMBINERS_NV, 1);\nglCombinerOutputNV("
     "GL_COMBINER1_NV, GL_RGB, GL_SPARE0_NV, GL_DISCARD_NV, GL_DISCARD_NV, GL_NONE, GL_NONE, "
     "GL_FALSE, GL_FALSE, GL_FALSE);",
     "after the last call (line 2): general combiner stage 1 is configured but"),
    ("glCombinerParameteriNV(GL_CONSTANT_COLOR0_NV, 1);",
     "a constant colour is set with glCombinerParameterfvNV"),
    ("glCombinerParameteriNV(GL_FOG, 1);", "must be GL_NUM_GENERAL_COMBINERS_NV"),
    ("glFinalCombinerInputNV(GL_VARIABLE_A_NV, GL_SPARE0_NV, GL_EXPAND_NORMAL_NV, GL_RGB);",
     "accepts only UNSIGNED_IDENTITY or UNSIGNED_INVERT"),
    ("glCombinerInputNV(GL_COMBINER0_NV, GL_RGB, GL_VARIABLE_A_NV, GL_ZERO + , "
     "GL_UNSIGNED_IDENTITY_NV, GL_RGB);", "line 1, column 70: glCombinerInputNV: argument 4 "
     "(input) 'GL_ZERO +': an expression that ends too early"),
])
def test_broken_c_names_the_call_and_its_line(text, message):
    with pytest.raises(CSourceError) as info:
        parse_c(text, profile=GEFORCE256)
    assert message in str(info.value)
    assert "\n" not in str(info.value)
    assert isinstance(info.value, CombinerError)


# ---------------------------------------------------------------------- RC1.0


def test_rc_grammar_pieces():
    text = """!!RC1.0
    # nvparse comments: hash, // and /* */
    const0 = (0.5, 0.25, 1, 1);
    {
        rgb {
            spare0 = -expand(tex0) * half_bias(col0.a);   /* AB */
            spare1 = -half_bias(tex1) . unsigned_invert(const0);   // CD, a dot product
            bias_by_negative_one_half_scale_by_two();
        }
        alpha {
            discard = tex0.b * -col1.a;
            discard = unsigned(fog.b) * -spare0;
            spare0.a = mux();
            scale_by_one_half();
        }
    }
    {
        rgb { tex2 = spare0 * spare1; }
    }
    final_product = col0 * unsigned_invert(tex2.a);
    clamp_color_sum();
    out.rgb = lerp(final_product, color_sum, unsigned_invert(spare1)) + const0;
    out.a = unsigned_invert(tex2.b);
    """
    expected = (CombinerSetup(GEFORCE3).constant_color(0, (0.5, 0.25, 1, 1))
                .input(0, RGB, A, TEXTURE0, EXPAND_NEGATE)
                .input(0, RGB, B, PRIMARY_COLOR, HALF_BIAS_NORMAL, ALPHA)
                .input(0, RGB, C, TEXTURE1, HALF_BIAS_NEGATE)
                .input(0, RGB, D, CONSTANT_COLOR0, UNSIGNED_INVERT)
                .output(0, RGB, ab=SPARE0, cd=SPARE1, cd_dot=True, scale=SCALE_BY_TWO,
                        bias=-0.5)
                .input(0, ALPHA, A, TEXTURE0, SIGNED_IDENTITY, BLUE)
                .input(0, ALPHA, B, SECONDARY_COLOR, SIGNED_NEGATE, ALPHA)
                .input(0, ALPHA, C, FOG, UNSIGNED_IDENTITY, BLUE)
                .input(0, ALPHA, D, SPARE0, SIGNED_NEGATE, ALPHA)
                .output(0, ALPHA, sum=SPARE0, mux=True, scale=0.5)
                .input(1, RGB, A, SPARE0, SIGNED_IDENTITY).input(1, RGB, B, SPARE1,
                                                                 SIGNED_IDENTITY)
                .output(1, RGB, ab=TEXTURE2)
                .final_input(E, PRIMARY_COLOR).final_input(F, TEXTURE2, UNSIGNED_INVERT, ALPHA)
                .final_input(A, E_TIMES_F).final_input(B, SPARE0_PLUS_SECONDARY_COLOR)
                .final_input(C, SPARE1, UNSIGNED_INVERT).final_input(D, CONSTANT_COLOR0)
                .final_input(G, TEXTURE2, UNSIGNED_INVERT, BLUE).color_sum_clamp(True).build())
    assert parse_rc(text) == expected
    assert is_rc(text) and not is_rc("glEnable(GL_REGISTER_COMBINERS_NV);")


def test_rc_final_forms():
    def final(rgb: str) -> list:
        config = parse_rc(f"!!RC1.0\nout.rgb = {rgb};\nout.a = zero;")
        return [(i.reg, i.mapping) for i in config.final.inputs[:4]]

    ui, inv = UNSIGNED_IDENTITY, UNSIGNED_INVERT
    zero = (ZERO, ui)
    assert final("tex0") == [zero, zero, zero, (TEXTURE0, ui)]
    assert final("tex0 * col0") == [(TEXTURE0, ui), (PRIMARY_COLOR, ui), zero, zero]
    assert final("tex0 + col0") == [(TEXTURE0, ui), (ZERO, inv), zero, (PRIMARY_COLOR, ui)]
    assert final("lerp(tex0, col0, unsigned(col1))") == [
        (TEXTURE0, ui), (PRIMARY_COLOR, ui), (SECONDARY_COLOR, ui), zero]
    # Without clamp_color_sum() a read colour sum is not clamped (GL's initial state).
    assert not parse_rc("!!RC1.0\nout.rgb = color_sum;\nout.a = zero;").final.color_sum_clamp


@pytest.mark.parametrize(("text", "where", "message"), [
    ("const0 = (1, 1, 1, 1);", "line 1, column 1", "starts with !!RC1.0"),
    ("!!RC1.0\nconst0 = (1, 1, 1);", "line 2, column 1", "needs 4 values"),
    ("!!RC1.0\n{ rgb { spare0 = tex0 * col0 } }", "line 2, column 30", "expected ';'"),
    ("!!RC1.0\n{ rgb { spare0 = tex9 * col0; } }", "line 2, column 18", "expected a register"),
    ("!!RC1.0\n{ rgb { spare0 = -unsigned(tex0) * col0; } }", "line 2, column 19",
     "unsigned() cannot be negated"),
    ("!!RC1.0\n{ rgb { spare0 = tex0 . col0; spare1 = sum(); } }", "line 2, column 31",
     "sum() needs two products"),
    ("!!RC1.0\n{ rgb { spare0 = tex0 . col0; discard = col1 * col0; spare1 = sum(); } }",
     "line 2, column 54", "not a dot product"),
    ("!!RC1.0\n{ alpha { spare0.a = tex0 . col0; } }", "line 2, column 11",
     "dot used in alpha portion"),
    ("!!RC1.0\n{ alpha { spare0.rgb = tex0 * col0; } }", "line 2, column 11",
     "rgb register used in alpha portion"),
    ("!!RC1.0\n{ rgb { spare0 = tex0.b * col0; } }", "line 2, column 18",
     "blue register used in rgb portion"),
    ("!!RC1.0\n{ rgb { const0 = tex0 * col0; } }", "line 2, column 9",
     "writing to a read-only register"),
    ("!!RC1.0\n{ rgb { spare0 = final_product * col0; } }", "line 2, column 18",
     "exists only in the final combiner"),
    ("!!RC1.0\n{ rgb { spare0 = tex0 * col0; } rgb { discard = zero; } }",
     "line 2, column 33", "portion declared twice"),
    ("!!RC1.0\n{ rgb { discard = zero; scale_by_two(); scale_by_four(); } }",
     "line 2, column 41", "one bias/scale per portion"),
    ("!!RC1.0\n{ rgb { scale_by_two(); } }", "line 2, column 9", "expected a register"),
    ("!!RC1.0\n{ rgb { spare0 = tex3 * col0; } }", "line 2, column 18",
     "TEXTURE3 needs texture unit 3"),
    ("!!RC1.0\n{ const0 = (1, 0, 0, 1); rgb { discard = zero; } }\nout.a = zero;",
     "line 2, column 3", "NV_register_combiners2"),
    ("!!RC1.0\n{ const0 = (1, 0, 0, 1); }", "line 2, column 26", "expected an rgb"),
    ("!!RC1.0\n{rgb{discard=zero;}}\n{rgb{discard=zero;}}\n{rgb{discard=zero;}}",
     "line 4, column 1", "GeForce 256 / GeForce2 allows 1..2"),
    ("!!RC1.0\nout.rgb = expand(tex0);", "line 2, column 11",
     "takes only unsigned() or unsigned_invert()"),
    ("!!RC1.0\nout.rgb = -tex0;", "line 2, column 11", "has no negation"),
    ("!!RC1.0\nout.a = tex0.rgb;", "line 2, column 9", "G is the alpha result"),
    ("!!RC1.0\nout.rgb = tex0;\n{ }", "line 3, column 1", "stages come before the final"),
    ("!!RC1.0\nout.rgb = tex0 @ col0;", "line 2, column 16", "unexpected character '@'"),
])
def test_broken_rc_names_line_and_column(text, where, message):
    with pytest.raises(RCSourceError) as info:
        parse_rc(text, profile=GEFORCE256)
    assert str(info.value).startswith(where + ": "), str(info.value)
    assert message in str(info.value)
    assert "\n" not in str(info.value)


# ----------------------------------------------------------- the shipped examples


def test_the_dot3_example_as_c_and_as_rc_is_one_configuration():
    c = parse_c(shipped("dot3.c"), profile=GEFORCE256)
    rc = parse_rc(shipped("dot3.rc"), profile=GEFORCE256)
    assert c == rc
    built = build_passes(GEFORCE256)[0].config  # the program's own diffuse pass
    assert c == replace(built, constant_color1=(0.12, 0.12, 0.12, 1.0))
    assert parse_rc(rc_source(c), profile=GEFORCE256) == c
    assert parse_c("\n".join(gl_calls(c)), profile=GEFORCE256) == c


def test_the_one_pass_example_is_the_programs_geforce3_pass():
    config = parse_rc(shipped("dot3_onepass.rc"))
    built = build_passes(GEFORCE3, exponent=32)[0].config
    assert config == replace(built, constant_color0=(1.0, 1.0, 1.0, 1.0),
                             constant_color1=(0.12, 0.12, 0.12, 1.0))


def test_the_mappings_example_uses_every_mapping():
    config = parse_c(shipped("mappings.c"))
    used = {inp.mapping for stage in config.stages for portion in (stage.rgb, stage.alpha)
            for v in portion.needed_variables for inp in [portion.input(v)]}
    assert used == set(Mapping)
    assert len(read_c(shipped("mappings.c")).ignored) == 2  # the function and `int unused`


# ------------------------------------------------------ NV_register_combiners2


def test_per_stage_constants_are_read_by_their_stage_and_the_final_reads_the_global():
    cfg = (CombinerSetup(GEFORCE3).per_stage_constants(True)
           .constant_color(0, (0.9, 0.9, 0.9, 0.9))
           .stage_constant(0, 0, (0.25, 0.5, 0.75, 1.0))
           .stage_constant(1, 0, (0.5, 0.5, 0.5, 0.5))
           .input(0, RGB, A, CONSTANT_COLOR0, SIGNED_IDENTITY)
           .input(0, RGB, B, ZERO, UNSIGNED_INVERT).output(0, RGB, ab=SPARE0)
           .input(1, RGB, A, SPARE0, SIGNED_IDENTITY).input(1, RGB, B, CONSTANT_COLOR0,
                                                            SIGNED_IDENTITY)
           .output(1, RGB, ab=SPARE1)
           .final_input(A, SPARE1).final_input(B, ZERO, UNSIGNED_INVERT)
           .final_input(D, CONSTANT_COLOR0, UNSIGNED_IDENTITY, ALPHA).build())
    rgb = evaluate(cfg, {})[:3]
    # stage 0: (0.25, 0.5, 0.75); stage 1: × 0.5; final: + global alpha 0.9, min 1.
    np.testing.assert_allclose(rgb, np.minimum(np.array([0.125, 0.25, 0.375]) + 0.9, 1.0))
    glsl = compile_glsl(cfg)
    assert "uniform vec4 u_stage0_constant0;" in glsl and "u_stage1_constant0" in glsl
    assert "u_stage0_constant1" not in glsl and "uniform vec4 u_constant0;" in glsl
    assert uniform_values(cfg) == {"u_constant0": (0.9,) * 4,
                                   "u_stage0_constant0": (0.25, 0.5, 0.75, 1.0),
                                   "u_stage1_constant0": (0.5,) * 4}
    off = replace(cfg, per_stage_constants=False,
                  stages=tuple(replace(s, constants=((0.0,) * 4,) * 2) for s in cfg.stages))
    np.testing.assert_allclose(evaluate(off, {})[:3], [1.0, 1.0, 1.0])  # 0.9·0.9 + 0.9
    assert "u_stage" not in compile_glsl(off)
    text = rc_source(cfg)
    assert text.count("const0 = ") == 3 and parse_rc(text) == cfg
    assert parse_c("\n".join(gl_calls(cfg))) == cfg


def test_per_stage_constants_need_the_geforce3():
    with pytest.raises(CombinerError, match="NV_register_combiners2"):
        CombinerSetup(GEFORCE256).stage_constant(0, 0, (1, 1, 1, 1))
    config = modulate().per_stage_constants(True).build()
    with pytest.raises(CombinerError, match="NV_register_combiners2"):
        config.retarget(GEFORCE256)


def test_scripts_embedded_in_c_strings():
    text = ('void init() {\n  nvparse(\n    "!!RC1.0\\n"   // the header\n'
            '    "out.rgb = \\"tex0\\";"\n  );\n  nvparse("!!RC1.0 out.a = tex0;");\n'
            '  printf("not a script");\n}\n')
    scripts = embedded_scripts(text)
    assert scripts == [(3, '!!RC1.0\nout.rgb = "tex0";'), (6, "!!RC1.0 out.a = tex0;")]
    assert parse_rc(scripts[1][1]).final.input(G).reg is TEXTURE0


def test_the_readme_shows_the_shipped_script():
    readme = (Path(__file__).resolve().parents[1] / "README.md").read_text()
    section = readme[readme.index("## Period combiner code"):readme.index("## The viewer")]
    block = section[section.index("```text\n") + 8:section.index("```\n\n`bumpdemo combiners")]
    assert parse_rc(block, profile=GEFORCE256) == parse_rc(shipped("dot3.rc"), profile=GEFORCE256)
