"""nvparse's RC1.0 grammar, production by production (``rc1.0_grammar.y``).

Each production of the grammar has one test, named ``test_production_<Rule>_<form>``,
that reads a script using it and compares the configuration with one built by hand
with the builder calls nvparse's actions make (rc1.0_general.cpp, rc1.0_final.cpp,
rc1.0_register.h): the implied operands of the short forms, the zeroed final
function a script leaves out, the colour-sum clamp nvparse always sets, and the
per-stage constants a constant inside a stage turns on. The table below is the
grammar's list of productions, copied from the file (token names as there); the test
at the end checks that every one of them has its test. After it: the checks nvparse's
Validate() makes, each rejected with line and column.

Productions (87):

    WholeEnchilada      : Combiners
    Combiners           : ConstColor GeneralCombiners FinalCombiner
                        | ConstColor ConstColor GeneralCombiners FinalCombiner
                        | GeneralCombiners FinalCombiner
                        | ConstColor FinalCombiner
                        | ConstColor ConstColor FinalCombiner
                        | FinalCombiner
    ConstColor          : constVariable equals openParen floatValue comma floatValue comma
                          floatValue comma floatValue closeParen semicolon
    GeneralCombiners    : GeneralCombiners GeneralCombiner
                        | GeneralCombiner
    GeneralCombiner     : openBracket GeneralPortion GeneralPortion closeBracket
                        | openBracket ConstColor GeneralPortion GeneralPortion closeBracket
                        | openBracket ConstColor ConstColor GeneralPortion GeneralPortion
                          closeBracket
                        | openBracket GeneralPortion closeBracket
                        | openBracket ConstColor GeneralPortion closeBracket
                        | openBracket ConstColor ConstColor GeneralPortion closeBracket
    GeneralPortion      : PortionDesignator openBracket GeneralFunction BiasScale closeBracket
                        | PortionDesignator openBracket GeneralFunction closeBracket
    PortionDesignator   : rgb_portion
                        | alpha_portion
    GeneralMappedRegister : Register
                        | minus Register
                        | expandString openParen Register closeParen
                        | minus expandString openParen Register closeParen
                        | halfBiasString openParen Register closeParen
                        | minus halfBiasString openParen Register closeParen
                        | unsignedString openParen Register closeParen
                        | unsignedInvertString openParen Register closeParen
    GeneralFunction     : Dot Dot | Dot Mul | Mul Dot | Dot | Mul Mul | Mul Mul Mux
                        | Mul Mul Sum | Mul
    Dot                 : Register equals GeneralMappedRegister dot GeneralMappedRegister
                          semicolon
    Mul                 : Register equals GeneralMappedRegister times GeneralMappedRegister
                          semicolon
                        | Register equals GeneralMappedRegister semicolon
    Mux                 : Register equals muxString openParen closeParen semicolon
    Sum                 : Register equals sumString openParen closeParen semicolon
    BiasScale           : bias_by_negative_one_half_scale_by_two openParen closeParen semicolon
                        | bias_by_negative_one_half openParen closeParen semicolon
                        | scale_by_one_half openParen closeParen semicolon
                        | scale_by_two openParen closeParen semicolon
                        | scale_by_four openParen closeParen semicolon
    FinalMappedRegister : Register
                        | unsignedString openParen Register closeParen
                        | unsignedInvertString openParen Register closeParen
                        | color_sum
                        | unsignedString openParen color_sum closeParen
                        | unsignedInvertString openParen color_sum closeParen
                        | final_product
                        | unsignedString openParen final_product closeParen
                        | unsignedInvertString openParen final_product closeParen
    FinalCombiner       : FinalAlphaFunction FinalRgbFunction
                        | ClampColorSum FinalAlphaFunction FinalRgbFunction
                        | FinalProduct FinalAlphaFunction FinalRgbFunction
                        | ClampColorSum FinalProduct FinalAlphaFunction FinalRgbFunction
                        | FinalProduct ClampColorSum FinalAlphaFunction FinalRgbFunction
                        | FinalRgbFunction FinalAlphaFunction
                        | ClampColorSum FinalRgbFunction FinalAlphaFunction
                        | FinalProduct FinalRgbFunction FinalAlphaFunction
                        | ClampColorSum FinalProduct FinalRgbFunction FinalAlphaFunction
                        | FinalProduct ClampColorSum FinalRgbFunction FinalAlphaFunction
                        | FinalRgbFunction
                        | ClampColorSum FinalRgbFunction
                        | FinalProduct FinalRgbFunction
                        | ClampColorSum FinalProduct FinalRgbFunction
                        | FinalProduct ClampColorSum FinalRgbFunction
                        | FinalAlphaFunction
                        | ClampColorSum FinalAlphaFunction
                        | FinalProduct FinalAlphaFunction
                        | ClampColorSum FinalProduct FinalAlphaFunction
                        | FinalProduct ClampColorSum FinalAlphaFunction
    ClampColorSum       : clamp_color_sum openParen closeParen semicolon
    FinalProduct        : final_product equals FinalMappedRegister times FinalMappedRegister
                          semicolon
    FinalRgbFunction    : fragment_rgb equals lerp openParen FinalMappedRegister comma
                          FinalMappedRegister comma FinalMappedRegister closeParen plus
                          FinalMappedRegister semicolon
                        | fragment_rgb equals FinalMappedRegister plus lerp openParen
                          FinalMappedRegister comma FinalMappedRegister comma
                          FinalMappedRegister closeParen semicolon
                        | fragment_rgb equals lerp openParen FinalMappedRegister comma
                          FinalMappedRegister comma FinalMappedRegister closeParen semicolon
                        | fragment_rgb equals FinalMappedRegister times FinalMappedRegister
                          semicolon
                        | fragment_rgb equals FinalMappedRegister times FinalMappedRegister
                          plus FinalMappedRegister semicolon
                        | fragment_rgb equals FinalMappedRegister semicolon
                        | fragment_rgb equals FinalMappedRegister plus FinalMappedRegister
                          semicolon
    FinalAlphaFunction  : fragment_alpha equals FinalMappedRegister semicolon
    Register            : constVariable
                        | regVariable
"""

from __future__ import annotations

from collections.abc import Callable

import pytest

from bumpdemo.combiners import (
    ALPHA,
    BLUE,
    CONSTANT_COLOR0,
    CONSTANT_COLOR1,
    DISCARD,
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
    Bias,
    C,
    CombinerConfig,
    CombinerSetup,
    D,
    E,
    F,
    G,
    Scale,
    rc_source,
)
from bumpdemo.readers import RCSourceError, parse_rc

UI, INV, SI = UNSIGNED_IDENTITY, UNSIGNED_INVERT, SIGNED_IDENTITY
CS, EF = SPARE0_PLUS_SECONDARY_COLOR, E_TIMES_F

# ------------------------------------------------------- the hand-built expectations


def final(s: CombinerSetup, a=(ZERO, UI, RGB), b=(ZERO, UI, RGB), c=(ZERO, UI, RGB),
          d=(ZERO, UI, RGB), e=(ZERO, UI, RGB), f=(ZERO, UI, RGB), g=(ZERO, UI, ALPHA),
          clamp: bool = False) -> CombinerSetup:
    """FinalCombinerStruct::Invoke: all seven inputs and the clamp, every time."""
    for variable, (reg, mapping, usage) in zip((A, B, C, D, E, F, G), (a, b, c, d, e, f, g),
                                               strict=True):
        s.final_input(variable, reg, mapping, usage)
    return s.color_sum_clamp(clamp)


def portion(s: CombinerSetup, stage: int, which, a=(ZERO, UI, None), b=(ZERO, UI, None),
            c=(ZERO, UI, None), d=(ZERO, UI, None), **output) -> CombinerSetup:
    """GeneralFunctionStruct::Invoke: four inputs (usage None: the portion's) and the
    output, every time."""
    for variable, (reg, mapping, usage) in zip((A, B, C, D), (a, b, c, d), strict=True):
        s.input(stage, which, variable, reg, mapping, usage)
    return s.output(stage, which, **output)


def setup() -> CombinerSetup:
    return CombinerSetup(GEFORCE3)


def modulate_stage(s: CombinerSetup, stage: int = 0) -> CombinerSetup:
    """``{ rgb { spare0 = tex0 * col0; } }``."""
    return portion(s, stage, RGB, (TEXTURE0, SI, RGB), (PRIMARY_COLOR, SI, RGB), ab=SPARE0)


def read_spare0(s: CombinerSetup) -> CombinerSetup:
    """``out.rgb = spare0;``: A, B, C zero; the alpha zeroed."""
    return final(s, d=(SPARE0, UI, RGB))


STAGE = "{ rgb { spare0 = tex0 * col0; } }"
OUT = "out.rgb = spare0;"


def rgb_body(body: str, expected: Callable[[CombinerSetup], CombinerSetup],
             which: str = "rgb") -> tuple[str, Callable[[], CombinerSetup]]:
    """A script with one stage whose ``which`` portion is ``body``."""
    return (f"!!RC1.0\n{{ {which} {{ {body} }} }}\n{OUT}",
            lambda: read_spare0(expected(setup())))


def out_rgb(text: str, a=(ZERO, UI, RGB), b=(ZERO, UI, RGB), c=(ZERO, UI, RGB),
            d=(ZERO, UI, RGB), product: str = "", e=(ZERO, UI, RGB), f=(ZERO, UI, RGB)
            ) -> tuple[str, Callable[[], CombinerSetup]]:
    """A script that is only a final combiner: ``[product] out.rgb = text;``."""
    return (f"!!RC1.0\n{product}\nout.rgb = {text};",
            lambda: final(setup(), a, b, c, d, e, f))


# ------------------------------------------------------------------- the productions

PRODUCTIONS: dict[str, tuple[str, Callable[[], CombinerSetup]]] = {}

PRODUCTIONS["WholeEnchilada_Combiners"] = (
    "!!RC1.0\nout.a = tex0;", lambda: final(setup(), g=(TEXTURE0, UI, ALPHA)))

# Combiners: up to two global constants, the stages, the final combiner (no stage:
# GeneralCombinersStruct::Validate sets up a "fake" zeroed stage 0).
PRODUCTIONS["Combiners_ConstColor_GeneralCombiners_FinalCombiner"] = (
    f"!!RC1.0\nconst0 = (0.5, 0.25, 1, 1);\n{STAGE}\n{OUT}",
    lambda: read_spare0(modulate_stage(setup().constant_color(0, (0.5, 0.25, 1, 1)))))
PRODUCTIONS["Combiners_ConstColor_ConstColor_GeneralCombiners_FinalCombiner"] = (
    f"!!RC1.0\nconst1 = (1, 1, 0, 0);\nconst0 = (0, 0.5, 0, 1);\n{STAGE}\n{OUT}",
    lambda: read_spare0(modulate_stage(setup().constant_color(1, (1, 1, 0, 0))
                                       .constant_color(0, (0, 0.5, 0, 1)))))
PRODUCTIONS["Combiners_GeneralCombiners_FinalCombiner"] = (
    f"!!RC1.0\n{STAGE}\n{OUT}", lambda: read_spare0(modulate_stage(setup())))
PRODUCTIONS["Combiners_ConstColor_FinalCombiner"] = (
    "!!RC1.0\nconst1 = (0.25, 0.25, 0.25, 1);\nout.rgb = const1;",
    lambda: final(setup().constant_color(1, (0.25, 0.25, 0.25, 1))
                  .num_general_combiners(1), d=(CONSTANT_COLOR1, UI, RGB)))
PRODUCTIONS["Combiners_ConstColor_ConstColor_FinalCombiner"] = (
    "!!RC1.0\nconst0 = (1, 0, 0, 1);\nconst1 = (0, 0, 1, 1);\nout.rgb = const0 + const1;",
    lambda: final(setup().constant_color(0, (1, 0, 0, 1)).constant_color(1, (0, 0, 1, 1)),
                  a=(CONSTANT_COLOR0, UI, RGB), b=(ZERO, INV, RGB),
                  d=(CONSTANT_COLOR1, UI, RGB)))
PRODUCTIONS["Combiners_FinalCombiner"] = (
    "!!RC1.0\nout.rgb = tex0;",
    lambda: final(setup().num_general_combiners(1), d=(TEXTURE0, UI, RGB)))

# ConstColor: four numbers, clamped to [0, 1] by GL; signs and no-exponent forms.
PRODUCTIONS["ConstColor"] = (
    "!!RC1.0\nconst0 = (-0.5, 1.5, .25, 1.);\nout.rgb = const0;",
    lambda: final(setup().constant_color(0, (0, 1, 0.25, 1)), d=(CONSTANT_COLOR0, UI, RGB)))

PRODUCTIONS["GeneralCombiners_GeneralCombiners_GeneralCombiner"] = (
    f"!!RC1.0\n{STAGE}\n{{ rgb {{ spare1 = spare0 * tex1; }} }}\nout.rgb = spare1;",
    lambda: final(portion(modulate_stage(setup()), 1, RGB, (SPARE0, SI, RGB),
                          (TEXTURE1, SI, RGB), ab=SPARE1), d=(SPARE1, UI, RGB)))
PRODUCTIONS["GeneralCombiners_GeneralCombiner"] = PRODUCTIONS[
    "Combiners_GeneralCombiners_FinalCombiner"]

# GeneralCombiner: a stage's own constants turn per-stage constants on; a stage gets
# the global constants it does not set (GeneralCombinerStruct::SetUnusedLocalConsts).
ALPHA_PART = "alpha { spare0.a = tex0 * col0; }"


def alpha_part(s: CombinerSetup, stage: int = 0) -> CombinerSetup:
    return portion(s, stage, ALPHA, (TEXTURE0, SI, ALPHA), (PRIMARY_COLOR, SI, ALPHA),
                   ab=SPARE0)


PRODUCTIONS["GeneralCombiner_GeneralPortion_GeneralPortion"] = (
    f"!!RC1.0\n{{ {ALPHA_PART} rgb {{ spare0 = tex0 * col0; }} }}\n{OUT}",
    lambda: read_spare0(modulate_stage(alpha_part(setup()))))
PRODUCTIONS["GeneralCombiner_ConstColor_GeneralPortion_GeneralPortion"] = (
    "!!RC1.0\nconst1 = (0.5, 0.5, 0.5, 0.5);\n"
    f"{{ const0 = (1, 0, 0, 1); rgb {{ spare0 = tex0 * col0; }} {ALPHA_PART} }}\n{OUT}",
    lambda: read_spare0(alpha_part(modulate_stage(
        setup().constant_color(1, (0.5,) * 4).per_stage_constants(True)
        .stage_constant(0, 0, (1, 0, 0, 1)).stage_constant(0, 1, (0.5,) * 4)))))
PRODUCTIONS["GeneralCombiner_ConstColor_ConstColor_GeneralPortion_GeneralPortion"] = (
    "!!RC1.0\n{ const1 = (0, 1, 0, 1); const0 = (1, 0, 0, 1);\n"
    f"  rgb {{ spare0 = tex0 * col0; }} {ALPHA_PART} }}\n{OUT}",
    lambda: read_spare0(alpha_part(modulate_stage(
        setup().per_stage_constants(True).stage_constant(0, 0, (1, 0, 0, 1))
        .stage_constant(0, 1, (0, 1, 0, 1))))))
PRODUCTIONS["GeneralCombiner_GeneralPortion"] = (
    f"!!RC1.0\n{{ {ALPHA_PART} }}\nout.a = spare0;",
    lambda: final(alpha_part(setup()), g=(SPARE0, UI, ALPHA)))
PRODUCTIONS["GeneralCombiner_ConstColor_GeneralPortion"] = (
    "!!RC1.0\nconst0 = (0.5, 0.5, 0.5, 1);\n"
    f"{{ const1 = (0, 0, 1, 1); rgb {{ spare0 = tex0 * const1; }} }}\n{STAGE}\n{OUT}",
    lambda: read_spare0(modulate_stage(portion(
        setup().constant_color(0, (0.5, 0.5, 0.5, 1)).per_stage_constants(True)
        .stage_constant(0, 1, (0, 0, 1, 1)).stage_constant(0, 0, (0.5, 0.5, 0.5, 1))
        .stage_constant(1, 0, (0.5, 0.5, 0.5, 1)),  # stage 1 too gets the global const0
        0, RGB, (TEXTURE0, SI, RGB), (CONSTANT_COLOR1, SI, RGB), ab=SPARE0), 1)))
PRODUCTIONS["GeneralCombiner_ConstColor_ConstColor_GeneralPortion"] = (
    "!!RC1.0\n{ const0 = (1, 0, 0, 1); const1 = (0, 0, 1, 1);\n"
    "  rgb { spare0 = const0 * const1; } }\nout.rgb = spare0;",
    lambda: read_spare0(portion(
        setup().per_stage_constants(True).stage_constant(0, 0, (1, 0, 0, 1))
        .stage_constant(0, 1, (0, 0, 1, 1)),
        0, RGB, (CONSTANT_COLOR0, SI, RGB), (CONSTANT_COLOR1, SI, RGB), ab=SPARE0)))

PRODUCTIONS["GeneralPortion_GeneralFunction_BiasScale"] = rgb_body(
    "spare0 = tex0 * col0; scale_by_two();",
    lambda s: portion(s, 0, RGB, (TEXTURE0, SI, RGB), (PRIMARY_COLOR, SI, RGB), ab=SPARE0,
                      scale=Scale.BY_TWO))
PRODUCTIONS["GeneralPortion_GeneralFunction"] = PRODUCTIONS[
    "Combiners_GeneralCombiners_FinalCombiner"]
PRODUCTIONS["PortionDesignator_rgb_portion"] = PRODUCTIONS["GeneralPortion_GeneralFunction"]
PRODUCTIONS["PortionDesignator_alpha_portion"] = PRODUCTIONS["GeneralCombiner_GeneralPortion"]

# GeneralMappedRegister: a plain register is SIGNED_IDENTITY in a general stage.
for name, text, mapping in [
        ("Register", "tex0", SIGNED_IDENTITY), ("minus_Register", "-tex0", SIGNED_NEGATE),
        ("expandString", "expand(tex0)", EXPAND_NORMAL),
        ("minus_expandString", "-expand(tex0)", EXPAND_NEGATE),
        ("halfBiasString", "half_bias(tex0)", HALF_BIAS_NORMAL),
        ("minus_halfBiasString", "-half_bias(tex0)", HALF_BIAS_NEGATE),
        ("unsignedString", "unsigned(tex0)", UNSIGNED_IDENTITY),
        ("unsignedInvertString", "unsigned_invert(tex0)", UNSIGNED_INVERT)]:
    PRODUCTIONS[f"GeneralMappedRegister_{name}"] = rgb_body(
        f"spare0 = {text} * col0.a;",
        lambda s, m=mapping: portion(s, 0, RGB, (TEXTURE0, m, RGB), (PRIMARY_COLOR, SI, ALPHA),
                                     ab=SPARE0))

# GeneralFunction: one op is A*B (C, D zero, CD and the sum discarded); two are A*B and
# C*D; the third is the sum or the mux of the two products.
DOT1 = "spare0 = expand(tex0) . expand(tex1);"
DOT2 = "spare1 = tex0 . col0;"
MUL1 = "spare0 = tex0 * col0;"
MUL2 = "discard = tex1 * col1;"
AB_DOT = {"a": (TEXTURE0, EXPAND_NORMAL, RGB), "b": (TEXTURE1, EXPAND_NORMAL, RGB)}
CD_DOT = {"c": (TEXTURE0, SI, RGB), "d": (PRIMARY_COLOR, SI, RGB)}
AB_MUL = {"a": (TEXTURE0, SI, RGB), "b": (PRIMARY_COLOR, SI, RGB)}
CD_MUL = {"c": (TEXTURE1, SI, RGB), "d": (SECONDARY_COLOR, SI, RGB)}
PRODUCTIONS["GeneralFunction_Dot_Dot"] = rgb_body(
    DOT1 + DOT2, lambda s: portion(s, 0, RGB, **AB_DOT, **CD_DOT, ab=SPARE0, cd=SPARE1,
                                   ab_dot=True, cd_dot=True))
PRODUCTIONS["GeneralFunction_Dot_Mul"] = rgb_body(
    DOT1 + MUL2.replace("discard", "spare1"),
    lambda s: portion(s, 0, RGB, **AB_DOT, **CD_MUL, ab=SPARE0, cd=SPARE1, ab_dot=True))
PRODUCTIONS["GeneralFunction_Mul_Dot"] = rgb_body(
    MUL1 + DOT2, lambda s: portion(s, 0, RGB, **AB_MUL, **CD_DOT, ab=SPARE0, cd=SPARE1,
                                   cd_dot=True))
PRODUCTIONS["GeneralFunction_Dot"] = rgb_body(
    DOT1, lambda s: portion(s, 0, RGB, **AB_DOT, ab=SPARE0, ab_dot=True))
PRODUCTIONS["GeneralFunction_Mul_Mul"] = rgb_body(
    MUL1 + MUL2.replace("discard", "tex2"),
    lambda s: portion(s, 0, RGB, **AB_MUL, **CD_MUL, ab=SPARE0, cd=TEXTURE2))
PRODUCTIONS["GeneralFunction_Mul_Mul_Mux"] = rgb_body(
    "discard = tex0 * col0;" + MUL2 + "spare1 = mux();",
    lambda s: portion(s, 0, RGB, **AB_MUL, **CD_MUL, sum=SPARE1, mux=True))
PRODUCTIONS["GeneralFunction_Mul_Mul_Sum"] = rgb_body(
    MUL1 + MUL2 + "spare1 = sum();",
    lambda s: portion(s, 0, RGB, **AB_MUL, **CD_MUL, ab=SPARE0, sum=SPARE1))
PRODUCTIONS["GeneralFunction_Mul"] = rgb_body(
    MUL1, lambda s: portion(s, 0, RGB, **AB_MUL, ab=SPARE0))
PRODUCTIONS["Dot"] = PRODUCTIONS["GeneralFunction_Dot"]
PRODUCTIONS["Mul_times"] = PRODUCTIONS["GeneralFunction_Mul"]
# The one-operand product: B is unsigned_invert(zero), i.e. 1.
PRODUCTIONS["Mul_one_operand"] = rgb_body(
    "discard = tex2.rgb; discard = col0; spare0 = sum();",
    lambda s: portion(s, 0, RGB, (TEXTURE2, SI, RGB), (ZERO, INV, RGB),
                      (PRIMARY_COLOR, SI, RGB), (ZERO, INV, RGB), sum=SPARE0))
PRODUCTIONS["Mux"] = PRODUCTIONS["GeneralFunction_Mul_Mul_Mux"]
PRODUCTIONS["Sum"] = PRODUCTIONS["GeneralFunction_Mul_Mul_Sum"]

for name, bias, scale in [
        ("bias_by_negative_one_half_scale_by_two", Bias.BY_NEGATIVE_ONE_HALF, Scale.BY_TWO),
        ("bias_by_negative_one_half", Bias.BY_NEGATIVE_ONE_HALF, Scale.NONE),
        ("scale_by_one_half", Bias.NONE, Scale.BY_ONE_HALF),
        ("scale_by_two", Bias.NONE, Scale.BY_TWO), ("scale_by_four", Bias.NONE, Scale.BY_FOUR)]:
    PRODUCTIONS[f"BiasScale_{name}"] = rgb_body(
        f"spare0.a = tex0 * col0; {name}();",
        lambda s, b=bias, c=scale: portion(s, 0, ALPHA, (TEXTURE0, SI, ALPHA),
                                           (PRIMARY_COLOR, SI, ALPHA), ab=SPARE0, bias=b,
                                           scale=c), which="alpha")

# FinalMappedRegister: a plain register is UNSIGNED_IDENTITY in the final combiner.
PRODUCT = "final_product = tex0 * tex1.a;"
EF_INPUTS = {"e": (TEXTURE0, UI, RGB), "f": (TEXTURE1, UI, ALPHA)}
for name, text, reg, mapping in [
        ("Register", "tex2", TEXTURE2, UI),
        ("unsignedString_Register", "unsigned(tex2)", TEXTURE2, UI),
        ("unsignedInvertString_Register", "unsigned_invert(tex2)", TEXTURE2, INV),
        ("color_sum", "color_sum", CS, UI),
        ("unsignedString_color_sum", "unsigned(color_sum)", CS, UI),
        ("unsignedInvertString_color_sum", "unsigned_invert(color_sum)", CS, INV),
        ("final_product", "final_product", EF, UI),
        ("unsignedString_final_product", "unsigned(final_product)", EF, UI),
        ("unsignedInvertString_final_product", "unsigned_invert(final_product)", EF, INV)]:
    PRODUCTIONS[f"FinalMappedRegister_{name}"] = out_rgb(
        f"col0 * {text}", a=(PRIMARY_COLOR, UI, RGB), b=(reg, mapping, RGB),
        product=PRODUCT, **EF_INPUTS)

# FinalCombiner: the clamp and the product first (either order), then the rgb and
# alpha functions (either order); the one left out is zeroed.
PIECES = {"ClampColorSum": "clamp_color_sum();", "FinalProduct": PRODUCT,
          "FinalRgbFunction": "out.rgb = tex2 * color_sum;",
          "FinalAlphaFunction": "out.a = tex1.b;"}


def final_combiner(parts: tuple[str, ...]) -> Callable[[], CombinerSetup]:
    def build() -> CombinerSetup:
        inputs: dict = {}
        if "FinalProduct" in parts:
            inputs.update(EF_INPUTS)
        if "FinalRgbFunction" in parts:
            inputs.update(a=(TEXTURE2, UI, RGB), b=(CS, UI, RGB))
        if "FinalAlphaFunction" in parts:
            inputs.update(g=(TEXTURE1, UI, BLUE))
        return final(setup(), clamp="ClampColorSum" in parts, **inputs)
    return build


for first in [(), ("ClampColorSum",), ("FinalProduct",), ("ClampColorSum", "FinalProduct"),
              ("FinalProduct", "ClampColorSum")]:
    for functions in [("FinalAlphaFunction", "FinalRgbFunction"),
                      ("FinalRgbFunction", "FinalAlphaFunction"), ("FinalRgbFunction",),
                      ("FinalAlphaFunction",)]:
        parts = first + functions
        PRODUCTIONS["FinalCombiner_" + "_".join(parts)] = (
            "!!RC1.0\n" + "\n".join(PIECES[p] for p in parts), final_combiner(parts))

PRODUCTIONS["ClampColorSum"] = PRODUCTIONS["FinalCombiner_ClampColorSum_FinalRgbFunction"]
PRODUCTIONS["FinalProduct"] = PRODUCTIONS["FinalMappedRegister_final_product"]

# FinalRgbFunction: rgb = A·B + (1 − A)·C + D, with nvparse's implied operands.
L = {"a": (TEXTURE0, UI, RGB), "b": (PRIMARY_COLOR, UI, RGB), "c": (SECONDARY_COLOR, INV, RGB)}
PRODUCTIONS["FinalRgbFunction_lerp_plus"] = out_rgb(
    "lerp(tex0, col0, unsigned_invert(col1)) + spare0", **L, d=(SPARE0, UI, RGB))
PRODUCTIONS["FinalRgbFunction_plus_lerp"] = out_rgb(
    "spare0 + lerp(tex0, col0, unsigned_invert(col1))", **L, d=(SPARE0, UI, RGB))
PRODUCTIONS["FinalRgbFunction_lerp"] = out_rgb("lerp(tex0, col0, unsigned_invert(col1))", **L)
PRODUCTIONS["FinalRgbFunction_times"] = out_rgb(
    "tex0 * col0.a", a=(TEXTURE0, UI, RGB), b=(PRIMARY_COLOR, UI, ALPHA))
PRODUCTIONS["FinalRgbFunction_times_plus"] = out_rgb(
    "tex0 * col0 + fog", a=(TEXTURE0, UI, RGB), b=(PRIMARY_COLOR, UI, RGB), d=(FOG, UI, RGB))
PRODUCTIONS["FinalRgbFunction_register"] = out_rgb("unsigned_invert(tex0)",
                                                   d=(TEXTURE0, INV, RGB))
PRODUCTIONS["FinalRgbFunction_plus"] = out_rgb(
    "tex0 + col1", a=(TEXTURE0, UI, RGB), b=(ZERO, INV, RGB), d=(SECONDARY_COLOR, UI, RGB))
PRODUCTIONS["FinalAlphaFunction"] = PRODUCTIONS["WholeEnchilada_Combiners"]
PRODUCTIONS["Register_constVariable"] = (
    "!!RC1.0\nconst0 = (1, 0.5, 0, 1);\nout.a = const0;",
    lambda: final(setup().constant_color(0, (1, 0.5, 0, 1)), g=(CONSTANT_COLOR0, UI, ALPHA)))
PRODUCTIONS["Register_regVariable"] = PRODUCTIONS["FinalMappedRegister_Register"]


def _production_test(name: str) -> Callable[[], None]:
    text, expected = PRODUCTIONS[name]

    def test() -> None:
        config = parse_rc(text)
        assert config == expected().build(), text
        assert parse_rc(rc_source(config)) == config  # and it prints back to itself

    test.__name__ = f"test_production_{name}"
    test.__doc__ = f"{name}:\n{text}"
    return test


for _name in PRODUCTIONS:
    globals()[f"test_production_{_name}"] = _production_test(_name)


def test_every_production_of_the_grammar_has_its_test():
    listed = __doc__.split("Productions (87):")[1]
    rules = [line.split(":")[0].strip() for line in listed.splitlines()
             if ":" in line and not line.startswith(" " * 24)]
    counted = sum(line.count("|") + (":" in line and not line.startswith(" " * 24))
                  for line in listed.splitlines())
    assert counted == 87
    names = {name.split("_")[0] for name in PRODUCTIONS}
    assert names == set(rules)
    per_rule = {rule: sum(1 for n in PRODUCTIONS if n.split("_")[0] == rule) for rule in rules}
    assert sum(per_rule.values()) == 87 and len(PRODUCTIONS) == 87
    assert per_rule == {
        "WholeEnchilada": 1, "Combiners": 6, "ConstColor": 1, "GeneralCombiners": 2,
        "GeneralCombiner": 6, "GeneralPortion": 2, "PortionDesignator": 2,
        "GeneralMappedRegister": 8, "GeneralFunction": 8, "Dot": 1, "Mul": 2, "Mux": 1,
        "Sum": 1, "BiasScale": 5, "FinalMappedRegister": 9, "FinalCombiner": 20,
        "ClampColorSum": 1, "FinalProduct": 1, "FinalRgbFunction": 7,
        "FinalAlphaFunction": 1, "Register": 2}


# ------------------------------------------------ the meanings nvparse's actions add


def test_the_colour_sum_moves_off_A_as_nvparse_moves_it():
    """FinalCombinerStruct::Validate: GL forbids the colour sum in A, so nvparse swaps
    it with B when C is zero: ``color_sum * x`` and also ``color_sum + x`` (A = 1), whose
    swap runs first, so that the A-with-D swap after it never gets its turn."""
    assert parse_rc("!!RC1.0\nout.rgb = color_sum * tex0;") == final(
        setup(), a=(TEXTURE0, UI, RGB), b=(CS, UI, RGB)).build()
    assert parse_rc("!!RC1.0\nout.rgb = color_sum + tex0;") == final(
        setup(), a=(ZERO, INV, RGB), b=(CS, UI, RGB), d=(TEXTURE0, UI, RGB)).build()


def test_the_register_one_is_zero_through_the_inverse_mapping():
    """MappedRegisterStruct::Init: ``one`` read through each mapping is ZERO read through
    the mapping that gives the same constant (1, 0, −1 or ±½)."""
    config = parse_rc("!!RC1.0\n{ rgb { discard = one * -one; discard = half_bias(one) * "
                      "-expand(one); spare0 = sum(); } }\nout.rgb = unsigned_invert(one);")
    assert config == final(portion(
        setup(), 0, RGB, (ZERO, INV, RGB), (ZERO, EXPAND_NORMAL, RGB),
        (ZERO, HALF_BIAS_NEGATE, RGB), (ZERO, EXPAND_NORMAL, RGB), sum=SPARE0),
        d=(ZERO, UI, RGB)).build()


def test_no_clamp_flag_means_an_unclamped_colour_sum():
    """FinalCombinerStruct::Invoke always sets GL_COLOR_SUM_CLAMP_NV: off unless
    clamp_color_sum() is given."""
    assert not parse_rc("!!RC1.0\nout.rgb = color_sum;").final.color_sum_clamp
    assert parse_rc("!!RC1.0\nclamp_color_sum();\nout.rgb = color_sum;").final.color_sum_clamp


def test_a_byte_order_mark_and_later_headers_are_skipped():
    assert parse_rc("\ufeff!!RC1.0\nout.a = tex0;") == parse_rc("!!RC1.0\nout.a = tex0;")
    assert parse_rc("!!RC1.0\n!!RC1.0 out.a = tex0;") == parse_rc("!!RC1.0\nout.a = tex0;")


def test_the_geforce256_gets_no_stage_constants_and_at_most_two_stages():
    with pytest.raises(RCSourceError, match="line 2, column 3: .*NV_register_combiners2"):
        parse_rc("!!RC1.0\n{ const0 = (1, 1, 1, 1); rgb { discard = zero; } }\nout.a = zero;",
                 profile=GEFORCE256)


# --------------------------------------------- what nvparse rejects, line and column

S = "!!RC1.0\n"


@pytest.mark.parametrize(("text", "where", "message"), [
    # CombinersStruct / GeneralCombinerStruct / GeneralFunctionStruct::Validate
    (S + "const0 = (1, 1, 1, 1);\nconst0 = (0, 0, 0, 0);\nout.a = zero;", "3:1",
     "global constant set twice"),
    (S + "{ const1 = (1, 1, 1, 1); const1 = (0, 0, 0, 1); rgb { discard = zero; } }\n"
     "out.a = zero;", "2:26", "local constant set twice"),
    (S + "{ alpha { discard = zero; } alpha { discard = zero; } }\nout.a = zero;", "2:29",
     "portion declared twice"),
    (S + "{ rgb { spare0 = tex0; spare0 = tex1; } }\nout.a = zero;", "2:24",
     "writing to same register twice"),
    (S + "{ rgb { spare0 = tex0; spare1 = tex1; spare0 = sum(); } }\nout.a = zero;", "2:39",
     "writing to same register twice"),
    (S + "{ rgb { const0 = tex0; } }\nout.a = zero;", "2:9", "writing to a read-only register"),
    (S + "{ rgb { one = tex0; } }\nout.a = zero;", "2:9", "writing to a read-only register"),
    (S + "{ rgb { fog = tex0; } }\nout.a = zero;", "2:9", "writing to a read-only register"),
    (S + "{ alpha { spare0 = tex0 . tex1; } }\nout.a = zero;", "2:11",
     "dot used in alpha portion"),
    (S + "{ rgb { spare0 = fog.a; } }\nout.a = zero;", "2:18",
     "final register used in general combiner"),
    (S + "{ alpha { spare0 = fog; } }\nout.a = zero;", "2:20",
     "final register used in general combiner"),
    (S + "{ rgb { spare0 = tex0.b; } }\nout.a = zero;", "2:18",
     "blue register used in rgb portion"),
    (S + "{ alpha { spare0 = tex0.rgb; } }\nout.a = zero;", "2:20",
     "rgb register used in alpha portion"),
    (S + "{ rgb { spare0 = discard; } }\nout.a = zero;", "2:18", "reading from discard"),
    # FinalCombinerStruct::Validate
    (S + "final_product = color_sum * tex0;\nout.rgb = final_product;", "2:17",
     "invalid input register for final_product"),
    (S + "final_product = tex0.b * tex0;\nout.rgb = final_product;", "2:17",
     "blue register used in final_product"),
    (S + "out.a = color_sum;", "2:9", "invalid input register for final alpha"),
    (S + "out.a = tex0.rgb;", "2:9", "rgb register used in final alpha"),
    (S + "out.rgb = lerp(color_sum, tex0, tex1);", "2:16",
     "invalid input register for final rgb"),
    (S + "out.rgb = tex0 * discard;", "2:18", "invalid input register for final rgb"),
    (S + "out.rgb = tex0.b;", "2:11", "blue register used in final rgb"),
    (S + "out.rgb = final_product;", "2:11", "final_product used but not set"),
    (S + "{ rgb { discard = zero; } }\n" * 9 + "out.a = zero;", "10:1",
     "GeForce3 allows 1..8"),
    # the grammar itself: the first token that does not fit
    ("  !!RC1.0\nout.a = zero;", "1:1", "very first characters"),
    ("!!VP1.0\nEND", "1:1", "starts with !!RC1.0"),
    (S + "{ rgb { discard = tex0 * col0; discard = tex1 . col1; spare0 = sum(); } }", "2:55",
     "not a dot product"),
    (S + "{ rgb { spare0 = sum(); } }", "2:9", "sum() needs two products"),
    (S + "{ rgb { discard = zero; discard = zero; discard = zero; } }", "2:51",
     "after two products comes sum() or mux()"),
    (S + "{ rgb { discard = zero; bias_by_negative_one_half(); scale_by_two(); } }", "2:54",
     "one bias/scale per portion"),
    (S + "{ }", "2:3", "expected an rgb"),
    (S + "{ rgb { } }", "2:9", "expected a register"),
    (S + "{ rgb { spare0 = -unsigned_invert(tex0); } }", "2:19", "cannot be negated"),
    (S + "{ rgb { spare0 = tex0 .rgb; } }", "2:24", "expected a register"),
    (S + "{ rgb { discard = zero; } }\nconst0 = (1, 1, 1, 1);\nout.a = zero;", "3:1",
     "global constants come first"),
    (S + "{ rgb { discard = zero; } }", "2:28", "expected the final combiner"),
    (S + "clamp_color_sum();", "2:19", "expected out.rgb or out.a"),
    (S + "out.a = zero;\nclamp_color_sum();", "3:1", "comes once, before out.rgb"),
    (S + "out.a = zero;\nout.a = tex0;", "3:1", "out.a is set twice"),
    (S + "out.rgb = tex0 + tex1 * col0;", "2:23", "expected ';'"),
    (S + "out.rgb = expand(tex0);", "2:11", "only unsigned() or unsigned_invert()"),
    (S + "out.rgb = -tex0;", "2:11", "has no negation"),
    (S + "const0 = (1, 1, 1);\nout.a = zero;", "2:1", "needs 4 values"),
    (S + "const0 = (1, 1, 1, 1, 1);\nout.a = zero;", "2:1", "needs 4 values"),
    (S + "const0 = (1e5, 1, 1, 1);\nout.a = zero;", "2:11", "expected a number"),
    (S + "out.a = zero; /* never closed", "2:15", "a /* comment is never closed"),
    (S + "out.a = zero @", "2:14", "unexpected character '@'"),
    (S + "out.a = " + "x" * 5000 + ";", "2:9", "(5000 characters)"),
])
def test_nvparse_rejects(text, where, message):
    line, column = where.split(":")
    with pytest.raises(RCSourceError) as info:
        parse_rc(text)
    assert str(info.value).startswith(f"line {line}, column {column}: "), str(info.value)
    assert message in str(info.value)
    assert "\n" not in str(info.value) and len(str(info.value)) < 300


def test_printed_scripts_are_nvparse_scripts():
    """rc_source writes only nvparse's productions: one bias/scale call, numbers without
    exponents, a portion in every stage, final_product whenever it is read."""
    cfg = (setup().constant_color(0, (1e-5, 0.5, 0.25, 1))
           .input(0, RGB, A, TEXTURE0, EXPAND_NORMAL).input(0, RGB, B, ZERO, INV)
           .output(0, RGB, ab=SPARE0, bias=Bias.BY_NEGATIVE_ONE_HALF, scale=Scale.BY_TWO)
           .output(1, ALPHA, scale=Scale.BY_FOUR)
           .final_input(A, E_TIMES_F).final_input(B, SPARE0).build())
    text = rc_source(cfg)
    assert "bias_by_negative_one_half_scale_by_two();" in text and "e-" not in text
    assert "final_product = zero * zero;" in text
    assert parse_rc(text) == cfg
    assert isinstance(cfg, CombinerConfig) and DISCARD is not SPARE1
