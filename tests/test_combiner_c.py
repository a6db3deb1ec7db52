"""The C side of period combiner code: parse_c on GL's initial state, the printed C
(gl_calls, c_source) compiling and reading back, the real-code conveniences, and the
hostile inputs of issue 20 (each reproducer and one more variant), with the reader's
time linear in its input."""

from __future__ import annotations

import math
import random
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from bumpdemo.combiners import (
    ALPHA,
    BLUE,
    CONSTANT_COLOR0,
    DISCARD,
    EXPAND_NORMAL,
    FOG,
    GEFORCE3,
    GEFORCE256,
    PRIMARY_COLOR,
    RGB,
    SECONDARY_COLOR,
    SPARE0,
    SPARE1,
    TEXTURE0,
    TEXTURE1,
    UNSIGNED_IDENTITY,
    UNSIGNED_INVERT,
    ZERO,
    A,
    B,
    C,
    CombinerError,
    CombinerSetup,
    D,
    G,
    Mapping,
    Scale,
    c_source,
    evaluate,
    gl_calls,
)
from bumpdemo.errors import BumpdemoError, clip
from bumpdemo.maps.assets import asset_path
from bumpdemo.readers import CSourceError, initial_state, parse_c, parse_rc, read_c

from .helpers import c_compiler, gl_initial_setup

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))
import fuzz_inputs  # noqa: E402

EXAMPLES = sorted(p.name for p in asset_path("combiners").iterdir())


def example(name: str):  # noqa: ANN201
    text = asset_path(f"combiners/{name}").read_text()
    profile = GEFORCE256 if name.startswith("dot3.") else GEFORCE3
    return parse_rc(text, profile=profile) if name.endswith(".rc") else \
        parse_c(text, profile=profile)


def random_config(rng: random.Random, profile=GEFORCE3):  # noqa: ANN001, ANN201
    """A random valid configuration, built call by call (invalid calls are skipped)."""
    regs = [ZERO, CONSTANT_COLOR0, FOG, PRIMARY_COLOR, SECONDARY_COLOR, TEXTURE0, TEXTURE1,
            SPARE0, SPARE1]
    outs = [SPARE0, SPARE1, TEXTURE0, TEXTURE1, PRIMARY_COLOR]
    setup = CombinerSetup(profile)
    stages = rng.randrange(1, profile.general_combiners + 1)
    setup.num_general_combiners(stages)
    if profile.per_stage_constants and rng.random() < 0.3:
        setup.per_stage_constants(True)
        for s in range(stages):
            setup.stage_constant(s, rng.randrange(2), [rng.random() for _ in range(4)])
    setup.constant_color(0, [rng.choice([0.0, 1.0, rng.random()]) for _ in range(4)])
    for s in range(stages):
        for portion in (RGB, ALPHA):
            for v in (A, B, C, D):
                usage = rng.choice([RGB, ALPHA] if portion is RGB else [ALPHA, BLUE])
                try:
                    setup.input(s, portion, v, rng.choice(regs), rng.choice(list(Mapping)),
                                usage)
                except CombinerError:
                    pass
            try:
                picks = rng.sample(outs, 3)
                setup.output(s, portion, ab=rng.choice([picks[0], SPARE0]),
                             cd=rng.choice([picks[1], DISCARD]), sum=DISCARD,
                             scale=rng.choice(list(Scale)), ab_dot=portion is RGB and
                             rng.random() < 0.3)
            except CombinerError:
                pass
    for v in (A, B, C, D, G):
        try:
            setup.final_input(v, rng.choice(regs), rng.choice([UNSIGNED_IDENTITY,
                                                                 UNSIGNED_INVERT]),
                              ALPHA if v is G else rng.choice([RGB, ALPHA]))
        except CombinerError:
            pass
    setup.color_sum_clamp(rng.random() < 0.5)
    return setup.build()


RANDOM = [random_config(random.Random(seed), (GEFORCE3, GEFORCE256)[seed % 2])
          for seed in range(24)]


# --------------------------------------------------- issue 19.1: GL's initial state


def test_an_empty_block_is_gl_s_initial_state_as_the_spec_tables_give_it():
    assert parse_c("") == gl_initial_setup().build()
    assert parse_c("", profile=GEFORCE256) == gl_initial_setup(GEFORCE256).build()
    state = initial_state(GEFORCE3)
    assert state.num_stages == 1 and state.color_sum_clamp and not state.per_stage_constants
    assert state.constant_colors == ((0.0,) * 4, (0.0,) * 4)
    assert len(state.stages) == 8 and all(s == state.stages[0] for s in state.stages)
    assert state.stages[0].alpha.output.sum is SPARE0


def test_failure_1_alpha_portions_left_at_gl_s_defaults_pass_the_primary_alpha():
    """Issue 19, failure 1: a block programming the RGB portions of two stages leaves
    their alpha portions at GL's defaults: SPARE0.a = primary alpha, and G = SPARE0.a."""
    text = """
    glCombinerParameteriNV(GL_NUM_GENERAL_COMBINERS_NV, 2);
    glCombinerInputNV(GL_COMBINER0_NV, GL_RGB, GL_VARIABLE_A_NV, GL_TEXTURE0_ARB,
                      GL_EXPAND_NORMAL_NV, GL_RGB);
    glCombinerInputNV(GL_COMBINER0_NV, GL_RGB, GL_VARIABLE_B_NV, GL_TEXTURE1_ARB,
                      GL_EXPAND_NORMAL_NV, GL_RGB);
    glCombinerOutputNV(GL_COMBINER0_NV, GL_RGB, GL_SPARE0_NV, GL_DISCARD_NV, GL_DISCARD_NV,
                       GL_NONE, GL_NONE, GL_TRUE, GL_FALSE, GL_FALSE);
    glCombinerInputNV(GL_COMBINER1_NV, GL_RGB, GL_VARIABLE_A_NV, GL_SPARE0_NV,
                      GL_UNSIGNED_IDENTITY_NV, GL_RGB);
    glCombinerInputNV(GL_COMBINER1_NV, GL_RGB, GL_VARIABLE_B_NV, GL_TEXTURE0_ARB,
                      GL_UNSIGNED_IDENTITY_NV, GL_ALPHA);
    glCombinerOutputNV(GL_COMBINER1_NV, GL_RGB, GL_SPARE1_NV, GL_DISCARD_NV, GL_DISCARD_NV,
                       GL_NONE, GL_NONE, GL_FALSE, GL_FALSE, GL_FALSE);
    glFinalCombinerInputNV(GL_VARIABLE_A_NV, GL_ZERO, GL_UNSIGNED_IDENTITY_NV, GL_RGB);
    glFinalCombinerInputNV(GL_VARIABLE_C_NV, GL_ZERO, GL_UNSIGNED_IDENTITY_NV, GL_RGB);
    glFinalCombinerInputNV(GL_VARIABLE_D_NV, GL_SPARE1_NV, GL_UNSIGNED_IDENTITY_NV, GL_RGB);
    """
    rng = np.random.default_rng(3)
    regs = {r: rng.random((16, 4)) for r in (TEXTURE0, TEXTURE1, PRIMARY_COLOR,
                                             SECONDARY_COLOR, FOG)}
    out = evaluate(parse_c(text), regs)
    # Independent arithmetic: stage 0 rgb = expand(t0).expand(t1); stage 1 rgb = that
    # clamped to [0, 1] times t0.a; alpha of both stages: primary.a * 1 -> SPARE0.a.
    dot = np.sum((2 * regs[TEXTURE0][:, :3] - 1) * (2 * regs[TEXTURE1][:, :3] - 1), axis=1)
    spare1 = np.clip(dot, -1, 1)[:, None] * np.ones(3)
    spare1 = np.clip(spare1, 0, 1) * regs[TEXTURE0][:, 3:4]
    np.testing.assert_allclose(out[:, :3], np.minimum(spare1, 1.0), atol=1e-12)
    np.testing.assert_allclose(out[:, 3], regs[PRIMARY_COLOR][:, 3], atol=1e-12)


def test_failure_1_a_final_combiner_only_block_reads_fog_and_the_colour_sum():
    """Issue 19, failure 1: a block that sets only the final combiner's D reads what GL
    had in A, B, C: rgb = fog.a * (spare0 + secondary) + (1 - fog.a) * fog.rgb + D, where
    stage 0 passes the primary colour into SPARE0; alpha = SPARE0.a = primary.a."""
    text = "glFinalCombinerInputNV(GL_VARIABLE_D_NV, GL_TEXTURE0_ARB, " \
           "GL_UNSIGNED_IDENTITY_NV, GL_RGB);"
    rng = np.random.default_rng(4)
    regs = {r: rng.random((32, 4)) * 0.5 for r in (TEXTURE0, PRIMARY_COLOR, SECONDARY_COLOR,
                                                   FOG)}
    out = evaluate(parse_c(text), regs)
    f = regs[FOG][:, 3:4]
    color_sum = np.clip(regs[PRIMARY_COLOR][:, :3] + regs[SECONDARY_COLOR][:, :3], 0, 1)
    rgb = f * color_sum + (1 - f) * regs[FOG][:, :3] + regs[TEXTURE0][:, :3]
    np.testing.assert_allclose(out[:, :3], np.minimum(rgb, 1), atol=1e-12)
    np.testing.assert_allclose(out[:, 3], regs[PRIMARY_COLOR][:, 3], atol=1e-12)


def test_parse_c_continues_from_a_given_state():
    """Engines set combiners up in several functions: the second continues the first."""
    first = ("glCombinerParameteriNV(GL_NUM_GENERAL_COMBINERS_NV, 2);\n"
             "glCombinerInputNV(GL_COMBINER1_NV, GL_RGB, GL_VARIABLE_C_NV, GL_TEXTURE1_ARB, "
             "GL_UNSIGNED_IDENTITY_NV, GL_RGB);\n"
             "glCombinerOutputNV(GL_COMBINER1_NV, GL_RGB, GL_SPARE1_NV, GL_DISCARD_NV, "
             "GL_DISCARD_NV, GL_NONE, GL_NONE, GL_FALSE, GL_FALSE, GL_FALSE);\n")
    second = ("glCombinerOutputNV(GL_COMBINER1_NV, GL_RGB, GL_DISCARD_NV, GL_DISCARD_NV, "
              "GL_SPARE1_NV, GL_NONE, GL_NONE, GL_FALSE, GL_FALSE, GL_FALSE);\n"
              "glFinalCombinerInputNV(GL_VARIABLE_D_NV, GL_SPARE1_NV, "
              "GL_UNSIGNED_IDENTITY_NV, GL_RGB);\n")
    whole = parse_c(first + second)
    # The exact GL state keeps stage 1's C input, which the first configuration does not
    # need (its sum is discarded) and so does not hold:
    assert parse_c(second, state=read_c(first).state) == whole
    assert parse_c(second, state=read_c(first)) == whole
    assert whole.stages[1].rgb.input(C).reg is TEXTURE1
    from_config = parse_c(second, state=parse_c(first))
    assert from_config.stages[1].rgb.input(C).reg is ZERO  # canonical: unread, dropped
    assert parse_c("", state=whole) == whole
    with pytest.raises(CSourceError, match="state is for GeForce3, profile is GeForce 256"):
        parse_c("", state=whole, profile=GEFORCE256)


def test_a_stage_configured_beyond_the_initial_stage_count_is_refused():
    text = ("glCombinerOutputNV(GL_COMBINER1_NV, GL_RGB, GL_SPARE0_NV, GL_DISCARD_NV, "
            "GL_DISCARD_NV, GL_NONE, GL_NONE, GL_FALSE, GL_FALSE, GL_FALSE);")
    with pytest.raises(CSourceError, match=r"GL_NUM_GENERAL_COMBINERS_NV is 1 \(GL's "
                                           r"initial value\), so GL would skip it"):
        parse_c(text)


# ---------------------------------------- printing: the exact inverse, and it compiles


@pytest.mark.parametrize("name", EXAMPLES)
def test_printed_examples_read_back_from_the_initial_state(name):
    config = example(name)
    assert parse_c("\n".join(gl_calls(config)), profile=config.profile) == config
    assert parse_c(c_source(config), profile=config.profile) == config


def test_printed_random_configurations_read_back():
    for config in RANDOM:
        assert parse_c("\n".join(gl_calls(config)), profile=config.profile) == config
        assert parse_c(c_source(config, "f"), profile=config.profile) == config
    assert len({c.num_stages for c in RANDOM}) > 3  # the sample is varied


def test_colours_print_as_valid_float_literals():
    """Issue 19, failure 3: gcc rejected the brace list argument and `1f`."""
    config = example("dot3.c")
    calls = "\n".join(gl_calls(config))
    assert "{0.12f, 0.12f, 0.12f, 1.0f}" in calls and "1f}" not in calls
    assert "(const GLfloat[4]){" in calls  # a compound literal, valid C99
    text = c_source(config, "setup_dot3")
    assert "static const GLfloat constant_color1[4] = {0.12f, 0.12f, 0.12f, 1.0f};" in text
    assert "glCombinerParameterfvNV(GL_CONSTANT_COLOR1_NV, constant_color1);" in text
    assert "void setup_dot3(void)" in text
    with pytest.raises(CSourceError, match="not a C name"):
        c_source(config, "no good")


def _compiler() -> str:
    return c_compiler()


def test_printed_c_compiles(tmp_path):
    """Every shipped example's and every test configuration's printed C compiles with the
    system compiler against the GL headers (and so does each gl_calls line in a body).
    The shipped examples compile as printed; the random ones share one file (renamed
    arrays), so that the headers are parsed a few times only."""
    cc = _compiler()
    prelude = "#define GL_GLEXT_PROTOTYPES\n#include <GL/gl.h>\n#include <GL/glext.h>\n"
    files = []
    for i, name in enumerate(EXAMPLES):
        path = tmp_path / f"example{i}.c"
        path.write_text(c_source(example(name), f"setup{i}"))
        files.append(path)
    shared = [prelude]
    for i, config in enumerate(RANDOM):
        text = c_source(config, f"random{i}").split("#include <GL/glext.h>\n", 1)[1]
        shared.append(re.sub(r"\b(constant_color\d|stage\d+_constant\d)\b", rf"r{i}_\1", text))
        shared.append(f"void calls{i}(void)\n{{\n" + "\n".join(gl_calls(config)) + "\n}\n")
    (tmp_path / "random.c").write_text("\n".join(shared))
    files.append(tmp_path / "random.c")
    run = subprocess.run([cc, "-std=c99", "-fsyntax-only", "-Werror=implicit-function-"
                          "declaration", "-Werror=int-conversion", *map(str, files)],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr[:2000]
    broken = tmp_path / "broken.c"  # the check itself catches what gcc rejected before
    broken.write_text(prelude + "void f(void) { glCombinerParameterfvNV(GL_CONSTANT_COLOR1_NV, "
                      "{0.12f, 0.12f, 0.12f, 1f}); }\n")
    assert subprocess.run([cc, "-fsyntax-only", str(broken)], capture_output=True).returncode


# ------------------------------------------------------ issue 19.4: conveniences


def test_call_aliases_and_wrappers():
    text = """
    rc::parameter(GL_CONSTANT_COLOR0_NV, tint);
    GLCALL(glFinalCombinerInputNV, GL_VARIABLE_A_NV, GL_CONSTANT_COLOR0_NV,
           GL_UNSIGNED_IDENTITY_NV, GL_RGB);
    CHECK_GL(qglFinalCombinerInputNV(GL_VARIABLE_B_NV, GL_TEXTURE0_ARB,
                                     GL_UNSIGNED_IDENTITY_NV, GL_RGB));
    r->SetFinal(GL_VARIABLE_C_NV, GL_ZERO, GL_UNSIGNED_IDENTITY_NV, GL_RGB);
    """
    config = parse_c(text, {"tint": (0.5, 0.25, 1, 1)},
                     aliases={"rc::parameter": "glCombinerParameterfvNV",
                              "SetFinal": "glFinalCombinerInputNV"})
    expected = (gl_initial_setup().constant_color(0, (0.5, 0.25, 1, 1))
                .final_input(A, CONSTANT_COLOR0).final_input(B, TEXTURE0)
                .final_input(C, ZERO).build())
    assert config == expected
    # Without the aliases the two wrapped names are skipped statements, not calls.
    parsed = read_c(text, {"tint": (0, 0, 0, 0)})
    assert [s.line for s in parsed.ignored] == [2, 7]
    with pytest.raises(CSourceError, match="aliases\\['x'\\] is 'glBogus', not one of"):
        parse_c("", aliases={"x": "glBogus"})


def test_define_constants_are_expanded():
    text = """
    #define STAGE GL_COMBINER0_NV
    #define NORMAL_MAP GL_TEXTURE0_ARB
    #define TWO 1 + 1
    #define INPUT qglCombinerInputNV
    #define UNUSED(x) ((void)(x))
    glCombinerParameteriNV(GL_NUM_GENERAL_COMBINERS_NV, TWO * 1);   /* 1 + 1*1 = 2 */
    INPUT(STAGE, GL_RGB, GL_VARIABLE_A_NV, NORMAL_MAP, GL_EXPAND_NORMAL_NV, GL_RGB);
    #undef NORMAL_MAP
    #define NORMAL_MAP GL_TEXTURE1_ARB
    INPUT(STAGE, GL_RGB, GL_VARIABLE_B_NV, NORMAL_MAP, GL_EXPAND_NORMAL_NV, GL_RGB);
    glCombinerOutputNV(STAGE, GL_RGB, GL_SPARE0_NV, GL_DISCARD_NV, GL_DISCARD_NV,
                       GL_NONE, GL_NONE, GL_TRUE, GL_FALSE, GL_FALSE);
    """
    config = parse_c(text)
    assert config.num_stages == 2  # C's textual expansion: 1 + 1 * 1
    assert config.stages[0].rgb.input(A) == config.stages[0].rgb.input(A).__class__(
        TEXTURE0, EXPAND_NORMAL, RGB)
    assert config.stages[0].rgb.input(B).reg is TEXTURE1
    with pytest.raises(CSourceError, match="#define expansion grows beyond"):
        parse_c("#define A0 1\n" + "".join(f"#define A{i} A{i - 1} A{i - 1}\n"
                                            for i in range(1, 30)) + "glEnable(A29);")


def test_if_else_on_given_variables_follows_the_taken_branch():
    text = """
    void setup(int specularPower) {
        if (specularPower > 8) {
            glFinalCombinerInputNV(GL_VARIABLE_D_NV, GL_TEXTURE0_ARB,
                                   GL_UNSIGNED_IDENTITY_NV, GL_RGB);
        } else if (useFog)
            glFinalCombinerInputNV(GL_VARIABLE_D_NV, GL_FOG, GL_UNSIGNED_IDENTITY_NV, GL_RGB);
        else
            glFinalCombinerInputNV(GL_VARIABLE_D_NV, GL_TEXTURE1_ARB,
                                   GL_UNSIGNED_IDENTITY_NV, GL_RGB);
        if (!useFog) glFinalCombinerInputNV(GL_VARIABLE_C_NV, GL_ZERO,
                                            GL_UNSIGNED_IDENTITY_NV, GL_RGB);
    }
    """
    def final(**variables: float) -> tuple:
        config = parse_c(text, variables=variables)
        return config.final.input(D).reg, config.final.input(C).reg

    assert final(specularPower=10, useFog=1) == (TEXTURE0, FOG)
    assert final(specularPower=4, useFog=1) == (FOG, FOG)
    assert final(specularPower=4, useFog=0) == (TEXTURE1, ZERO)
    with pytest.raises(CSourceError) as info:
        parse_c(text, variables={"specularPower": 4})
    assert str(info.value).startswith("line 6: if (useFog): 'useFog' has no value; give it "
                                      "(variables={'useFog': …}, or --define useFog=VALUE")


NUM2 = "glCombinerParameteriNV(GL_NUM_GENERAL_COMBINERS_NV, 2);"


@pytest.mark.parametrize(("text", "line", "what"), [
    ("int i;\nfor (i = 0; i < 2; i++) " + NUM2, 2, "a for loop"),
    ("while (x) { glEnable(GL_PER_STAGE_CONSTANTS_NV); }", 1, "a while loop"),
    ("\n\ndo { r->glCombinerInputNV(a, b, c, d, e, f); } while (0);", 3, "a do loop"),
    ("switch (q) { case 1: " + NUM2 + " break; }", 1, "a switch"),
    (NUM2 + "\ngoto done;", 2, "a goto"),
])
def test_other_control_flow_is_an_error_naming_the_line(text, line, what):
    with pytest.raises(CSourceError) as info:
        parse_c(text)
    assert str(info.value).startswith(f"line {line}: {what}: this reader replays")


def test_control_flow_without_combiner_calls_is_skipped_and_listed():
    """Loops, switches and ifs on unknown names that hold no combiner call change nothing
    the reader follows (an engine file, or one with nvparse strings, has many)."""
    text = ("void init(void) {\n  int i;\n  for (i = 0; i < 4; i++) { glEnable(GL_TEXTURE_2D); "
            "}\n  if (!hasExtension) return;\n  while (pending) flush();\n  " + NUM2 + "\n}")
    parsed = read_c(text)
    assert parsed.config.num_stages == 2
    assert [(s.line, s.text[:12]) for s in parsed.ignored] == [
        (1, "void init(vo"), (2, "int i"), (3, "for (i = 0; "), (4, "if (!hasExte"),
        (5, "while (pendi")]


def test_untaken_branches_may_hold_any_code():
    text = ("if (0) { for (;;) { glBogus(1/0); } } else if (1) do " + NUM2 + " while (0);\n"
            "glCombinerParameteriNV(GL_NUM_GENERAL_COMBINERS_NV, 2);")
    with pytest.raises(CSourceError, match="line 1: a do loop"):
        parse_c(text)
    assert parse_c(text.replace("else if (1)", "else if (0)")).num_stages == 2


def test_preprocessor_conditionals():
    calls = "glCombinerParameteriNV(GL_NUM_GENERAL_COMBINERS_NV, 2);\n"
    assert parse_c("#if 0\nglEnable(1/0);\n#else\n" + calls + "#endif").num_stages == 2
    assert parse_c("#ifdef GL_NV_register_combiners2\n" + calls + "#endif").num_stages == 2
    assert parse_c("#define FAST 1\n#if FAST && defined(FAST)\n#elif 1\nglEnable(1/0);\n"
                   "#endif\n" + calls).num_stages == 2
    # An #ifdef this reader cannot decide is fine around code without combiner calls …
    assert parse_c("#ifdef _WIN32\n#include <windows.h>\n#endif\n" + calls).num_stages == 2
    # … and an error around a combiner call, unless its value is given.
    text = "#ifdef _WIN32\n" + calls + "#endif\n"
    with pytest.raises(CSourceError, match=r"line 2: glCombinerParameteriNV lies under "
                                           r"#ifdef _WIN32 \(line 1\)"):
        parse_c(text)
    assert parse_c(text, variables={"_WIN32": 1}).num_stages == 2
    assert parse_c(text, variables={"_WIN32": 0}).num_stages == 1


# ------------------------------------------------ issue 20 A: one guarded evaluator

HOSTILE = [
    # (reproducer or variant, what the one-line message says, line, column)
    ("glEnable(1/0);", "a division by zero", 1, 11),
    ("\nglEnable(GL_REGISTER_COMBINERS_NV % 0);", "a division by zero", 2, 35),  # variant
    ("static const GLfloat c[4] = {1/0, 0, 0, 1};", "a division by zero", 1, 31),
    ("glCombinerParameterfvNV(GL_CONSTANT_COLOR0_NV, (GLfloat[]){1/0, 0, 0, 1});",
     "a division by zero", 1, 61),
    ("glCombinerParameterfvNV(GL_CONSTANT_COLOR0_NV, {0, 0, 1.0f/(2-2), 1});",  # variant
     "a division by zero", 1, 59),
    ("glCombinerInputNV(1e999, GL_RGB, GL_VARIABLE_A_NV, GL_ZERO, GL_UNSIGNED_IDENTITY_NV, "
     "GL_RGB);", "too large for a float", 1, 19),
    ("glCombinerParameteriNV(GL_NUM_GENERAL_COMBINERS_NV, 1e999);", "too large for a float",
     1, 53),
    ("glCombinerParameteriNV(GL_NUM_GENERAL_COMBINERS_NV, 1e308 * 10);",  # variant
     "too large for a float", 1, 59),
    ("glCombinerParameteriNV(GL_NUM_GENERAL_COMBINERS_NV, 1e999*0);", "too large", 1, 53),
    ("glCombinerParameteriNV(GL_NUM_GENERAL_COMBINERS_NV, 1e200*1e200 - 1e200*1e200);",
     "too large for a float", 1, 58),  # variant: inf - inf would be NaN
    ("GLint c[] = {" + "9" * 400 + ", 0, 0, 1};\n"
     "glCombinerParameterivNV(GL_CONSTANT_COLOR0_NV, c);", "beyond ±2**64", 1, 14),
    ("glCombinerParameterivNV(GL_CONSTANT_COLOR0_NV, (GLint[]){0x" + "F" * 30 + ", 0, 0, 1});",
     "beyond ±2**64", 1, 58),  # variant
    ("glEnable(" + "(" * 1000 + "1" + ")" * 1000 + ");", "more than 32 nested", 1, 43),
    ("if (" + "(" * 1000 + "1" + ")" * 1000 + ") {}", "more than 32 nested", 1, 38),  # variant
    ("glEnable(" + "- " * 1000 + "1);", "more than 32 nested", 1, 76),
    ("glEnable(" + "(GLenum)" * 1000 + "1);", "more than 32 nested", 1, 274),  # variant
    ("glCombinerParameteriNV(GL_NUM_GENERAL_COMBINERS_NV, 0xFFFFFFFF * 0xFFFFFFFF * "
     "0xFFFFFFFF);", "beyond ±2**64", 1, 77),  # at the second '*'

    ("glCombinerParameteriNV(GL_NUM_GENERAL_COMBINERS_NV, 1 << 70);", "a shift by 70", 1, 55),
    ("glCombinerParameterfvNV(GL_CONSTANT_COLOR1_NV, (GLfloat[]){0.12f, 0.12f, 0.12f, 1f});",
     "'1f' is not a C number", 1, 81),
]


@pytest.mark.parametrize(("text", "message", "line", "column"), HOSTILE)
def test_arithmetic_in_c_is_a_one_line_error_with_line_and_column(text, message, line, column):
    with pytest.raises(CSourceError) as info:
        parse_c(text)
    text_of = str(info.value)
    assert isinstance(info.value, BumpdemoError)
    assert text_of.startswith(f"line {line}, column {column}: "), text_of
    assert message in text_of and "\n" not in text_of and len(text_of) < 300


def test_the_evaluator_follows_c():
    calls = "glCombinerParameteriNV(GL_NUM_GENERAL_COMBINERS_NV, {});"
    for expr, stages in [("7 / 2", 3), ("-7 / -2", 3), ("7 % 4", 3), ("010 - 4", 4),
                         ("(GLint)2.9f", 2), ("1 << 2", 4), ("2 > 1 && 1 ? 5 : 0", None),
                         ("!0 + 1", 2), ("0x5 & 3 | 4", 5), ("- -3", 3)]:
        if stages is None:
            with pytest.raises(CSourceError, match="unexpected '\\?'"):
                parse_c(calls.format(expr))
        else:
            assert parse_c(calls.format(expr)).num_stages == stages, expr


# --------------------------------------------------------------- issue 20 G: the API


@pytest.mark.parametrize(("constants", "kind", "message"), [
    ({"k": "abcd"}, TypeError, "constants['k'] must be 1 to 4 numbers"),
    ({"k": "1234"}, TypeError, "constants['k'] must be 1 to 4 numbers"),
    ({"k": None}, TypeError, "constants['k'] must be 1 to 4 numbers"),
    ({"k": 5}, TypeError, "constants['k'] must be 1 to 4 numbers"),
    ({"k": [10**400, 0, 0, 1]}, ValueError, "constants['k'][0] is an integer beyond ±2**64"),
    (5, TypeError, "constants must map names to (r, g, b, a), not int"),
    ({"k": [float("nan"), 0, 0, 1]}, ValueError, "constants['k'][0] is nan"),
    ({"k": [0, float("inf"), 0, 1]}, ValueError, "constants['k'][1] is inf"),
    ({"k": range(10**12)}, ValueError, "must hold 1 to 4 numbers (r, g, b, a), got more"),
    ({"k": ["0.5", 0, 0, 1]}, TypeError, "constants['k'][0] must be a number"),  # variant
    ({3: (0, 0, 0, 1)}, ValueError, "constants: 3 is not a C name"),  # variant
])
def test_constants_misuse_is_a_one_line_bumpdemo_error(constants, kind, message):
    with pytest.raises(CSourceError) as info:
        parse_c("glCombinerParameterfvNV(GL_CONSTANT_COLOR0_NV, k);", constants)
    assert isinstance(info.value, kind) and isinstance(info.value, BumpdemoError)
    assert message in str(info.value) and "\n" not in str(info.value)


def test_nan_and_infinity_never_become_colours():
    for literal in ("1e999", "-1e999", "1e999 * 0"):
        with pytest.raises(CSourceError):
            parse_c(f"glCombinerParameterfvNV(GL_CONSTANT_COLOR0_NV, "
                    f"(GLfloat[]){{{literal}, 0, 0, 1}});")
    for bad in ({"x": float("nan")}, {"x": 10**400}, 7, {"x": "1"}):
        with pytest.raises(CSourceError):
            parse_c("", variables=bad)
    for bad in (3, {"": "glEnable"}, {"a b": "glEnable"}):
        with pytest.raises(CSourceError):
            parse_c("", aliases=bad)
    with pytest.raises(TypeError):
        parse_c("", state=5)
    with pytest.raises(CSourceError, match="text must be a str"):
        parse_c(b"glEnable(1);")


# ------------------------------------------- issue 20 B: linear time, bounded messages


def _seconds(text: str, repeat: int = 1) -> float:
    best = math.inf
    for _ in range(repeat):
        started = time.process_time()  # CPU time: the machine may be shared
        try:
            read_c(text)
        except CSourceError:
            pass
        best = min(best, time.process_time() - started)
    return best


def _engine_file(size: int) -> str:
    """A realistic engine file of about ``size`` characters: functions, comments,
    declarations, other GL calls and combiner calls."""
    block = asset_path("combiners/mappings.c").read_text().replace(
        "void R_SetupMappings", "void R_Setup{}")
    parts = []
    i = 0
    while sum(map(len, parts)) < size:
        parts.append(block.replace("{}", str(i)) + f"\nstatic int counter{i} = 0; /* x */\n")
        i += 1
    return "".join(parts)


def test_the_reader_is_linear_in_its_input():
    """CPU-time bounds, generous for a loaded 2-core machine."""
    small = _engine_file(40_000)
    big = small * 4
    t_small, t_big = _seconds(small, 3), _seconds(big, 3)
    assert t_big < 2.5, t_big
    # Four times the text: about 4x linear, 16x quadratic. A bound of 8 leaves room for
    # timing noise on tens of milliseconds (a 2x step with a bound of 3 failed once).
    assert t_big / t_small < 8.0, (t_small, t_big)
    statements = "x = 1;\n" * 50_000  # 50,000 statements (100,000: 30 s before)
    assert _seconds(statements) < 5.0


@pytest.mark.parametrize("text", [
    '"\\' * 20_000,  # _strip_comments took 43-67 s on 40 KB of "\ pairs
    "/*/" * 20_000,  # variant: unterminated comments
    "glCombinerParameteriNV(GL_NUM_GENERAL_COMBINERS_NV, " + "0xFFFFFFFF * " * 80_000 + "1);",
    "glEnable(" + "1 + " * 100_000 + "1);",  # variant: a long sum, no overflow
    "{" * 200_000,  # variant: unbalanced blocks
    " \u00a0" * 20_000,  # the lexer's blank run took 9.4 s on these 40 KB: quadratic
])
def test_hostile_texts_answer_fast_with_one_short_line(text):
    started = time.process_time()
    try:
        read_c(text)
    except CSourceError as exc:
        assert "\n" not in str(exc) and len(str(exc)) < 400, str(exc)[:400]
    assert time.process_time() - started < 5.0


def test_notes_and_messages_are_bounded():
    parsed = read_c("x = 1;\n" * 5000)
    assert parsed.ignored_lines(limit=5) == "1, 2, 3, 4, 5 and 4995 more"
    assert all(len(s.text) <= 120 for s in read_c("int v = " + "1 + " * 50_000 + "1;").ignored)
    with pytest.raises(CSourceError) as info:
        parse_c("glCombinerInputNV(GL_COMBINER0_NV, GL_RGB, GL_VARIABLE_A_NV, " + "x" * 100_000
                + ", GL_UNSIGNED_IDENTITY_NV, GL_RGB);")
    assert len(str(info.value)) < 400 and "(100000 characters)" in str(info.value)
    assert clip("a\nb") == "a b" and clip("y" * 500).endswith("… (500 characters)")


# ---------------------------------------------------------- issue 20.4: the fuzz sample


def test_a_seeded_sample_of_the_c_fuzzer_keeps_the_promise():
    figures = fuzz_inputs.run_c_cases(250, seed=20)
    assert not figures.broken, figures.broken[:3]
    assert figures.outcomes["ok"] > 10 and figures.outcomes["error"] > 100
    assert figures.seconds < 10



# ------------------------------------------------- issue 31: the front end takes any calls


def test_the_c_front_end_names_no_combiner_call():
    """c_tokens, c_preprocessor, c_expressions and c_replay import of the combiners only
    their error module: the calls and their enumerants are the call table's."""
    import ast

    folder = Path(__file__).resolve().parents[1] / "bumpdemo" / "readers"
    for name in ("c_tokens", "c_preprocessor", "c_expressions", "c_replay"):
        tree = ast.parse((folder / f"{name}.py").read_text(encoding="utf-8"))
        imported = {node.module for node in ast.walk(tree)
                    if isinstance(node, ast.ImportFrom) and node.level and node.module}
        assert imported <= {"combiners.error", "errors", "c_tokens", "c_preprocessor",
                            "c_expressions"}, (name, imported)
        assert "glCombiner" not in (folder / f"{name}.py").read_text(encoding="utf-8")


def test_another_call_table_plugs_into_the_c_front_end():
    """A second extension's calls (here a toy glTexEnvi table) reuse the preprocessor,
    the expressions, if/else on known variables and aliases, with no combiner in sight."""
    from bumpdemo.readers.c_replay import Call, Replay

    class TexEnvCall(Call):
        def replay(self) -> None:
            self.reader.seen.append((self.name, *(self.value(i) for i in range(3))))

    class TexEnvReplay(Replay):
        names = {"GL_TEXTURE_SHADER_NV": 0x86DE, "GL_SHADER_OPERATION_NV": 0x86DF,
                 "GL_TEXTURE_2D": 0x0DE1}
        name_of = {v: k for k, v in names.items()}
        call_names = ("glTexEnvi",)
        signatures = {"glTexEnvi": ("target", "pname", "param")}
        call_type = TexEnvCall

        def __init__(self, text: str, variables: dict[str, float]) -> None:
            super().__init__(text, {}, variables, {"ts::env": "glTexEnvi"})
            self.seen: list[tuple[object, ...]] = []

    text = """#define OP GL_TEXTURE_2D
    /* set up */ qglTexEnvi(GL_TEXTURE_SHADER_NV, GL_SHADER_OPERATION_NV, OP);
    if (fancy) { ts::env(GL_TEXTURE_SHADER_NV, GL_SHADER_OPERATION_NV, OP + 1); }
    glBindTexture(GL_TEXTURE_2D, 3);"""
    replay = TexEnvReplay(text, {"fancy": 1})
    replay.run()
    assert replay.seen == [("glTexEnvi", 0x86DE, 0x86DF, 0x0DE1),
                           ("glTexEnvi", 0x86DE, 0x86DF, 0x0DE2)]
    assert [s.line for s in replay.ignored] == [4]
    with pytest.raises(CSourceError, match="line 1: glTexEnvi: takes 3 arguments"):
        TexEnvReplay("glTexEnvi(GL_TEXTURE_2D);", {}).run()


def test_rows_of_two_dimensional_constant_arrays():
    # Issue 34: period engines keep colours in GLfloat[2][4] tables and pass a row.
    text = """static const GLfloat lightSpecularColor[2][4] = {
                  {0.1f, 0.2f, 0.3f, 1.0f}, {0.5f, 0.6f, 0.7f, 0.8f}};
              GLfloat flat[][4] = {1, 0, 0, 1,  0, 0.25f};  /* C fills the rest with 0 */
              glCombinerParameterfvNV(GL_CONSTANT_COLOR0_NV, lightSpecularColor[1]);
              glCombinerParameterfvNV(GL_CONSTANT_COLOR1_NV, &flat[1][0]);
              glFinalCombinerInputNV(GL_VARIABLE_A_NV, GL_CONSTANT_COLOR0_NV,
                                     GL_UNSIGNED_IDENTITY_NV, GL_RGB);
              glFinalCombinerInputNV(GL_VARIABLE_B_NV, GL_CONSTANT_COLOR1_NV,
                                     GL_UNSIGNED_IDENTITY_NV, GL_RGB);"""
    parsed = read_c(text)
    assert parsed.config.constant_color0 == (0.5, 0.6, 0.7, 0.8)
    assert parsed.config.constant_color1 == (0.0, 0.25, 0.0, 0.0)
    assert not parsed.ignored  # both declarations were read, not skipped
    row0 = parse_c(text.replace("lightSpecularColor[1]", "lightSpecularColor[ROW]"),
                   variables={"ROW": 0})
    assert row0.constant_color0 == (0.1, 0.2, 0.3, 1.0)
    with pytest.raises(CSourceError, match=r"line 4, column \d+: glCombinerParameterfvNV: "
                                           r"row 2 of lightSpecularColor, which has 2 rows"):
        parse_c(text.replace("lightSpecularColor[1]", "lightSpecularColor[2]"))
    with pytest.raises(CSourceError, match=r"row index 'k' of lightSpecularColor has no value"):
        parse_c(text.replace("lightSpecularColor[1]", "lightSpecularColor[k]"))
