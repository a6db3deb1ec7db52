"""Every error of NV_register_combiners' "Errors" list, one test each, read from C.

Each case is the call that the spec's sentence (quoted) makes an error; the reader must
refuse it with the GL error name and the reason. Two more pin defect 1 of issue 34: the
final combiner's SPARE0_PLUS_SECONDARY_COLOR maps both summands UNSIGNED_IDENTITY.
"""

from __future__ import annotations

import numpy as np
import pytest

from bumpdemo.combiners import (
    EXPAND_NORMAL,
    GEFORCE3,
    RGB,
    SECONDARY_COLOR,
    SPARE0,
    SPARE0_PLUS_SECONDARY_COLOR,
    TEXTURE0,
    UNSIGNED_INVERT,
    ZERO,
    A,
    B,
    CombinerError,
    CombinerSetup,
    D,
    E,
    F,
    G,
    evaluate,
)
from bumpdemo.combiners.error import CSourceError
from bumpdemo.readers import parse_c

FINAL = "glFinalCombinerInputNV(GL_VARIABLE_{v}_NV, GL_{reg}, GL_UNSIGNED_IDENTITY_NV, GL_{u});"
INPUT = ("glCombinerInputNV(GL_COMBINER0_NV, GL_{p}, GL_VARIABLE_A_NV, GL_{reg}, "
         "GL_SIGNED_IDENTITY_NV, GL_{u});")
OUTPUT = ("glCombinerOutputNV(GL_COMBINER0_NV, GL_{p}, GL_{ab}, GL_{cd}, GL_{sum}, GL_{scale}, "
          "GL_{bias}, {abdot}, {cddot}, GL_FALSE);")


def output(p="RGB", ab="SPARE0_NV", cd="DISCARD_NV", sum="DISCARD_NV",  # noqa: A002
           scale="NONE", bias="NONE", abdot="GL_FALSE", cddot="GL_FALSE") -> str:
    return OUTPUT.format(p=p, ab=ab, cd=cd, sum=sum, scale=scale, bias=bias, abdot=abdot,
                         cddot=cddot)


SPEC_ERRORS = [
    # "INVALID_VALUE is generated when CombinerParameterfvNV or CombinerParameterivNV is
    # called with <pname> set to NUM_GENERAL_COMBINERS and the value ... is less than one
    # or greater [than] MAX_GENERAL_COMBINERS_NV" (3.8.12.1 says "greater than").
    ("ngc<1", "glCombinerParameteriNV(GL_NUM_GENERAL_COMBINERS_NV, 0);",
     r"GL_NUM_GENERAL_COMBINERS_NV = 0: .*1\.\.8 \(GL_INVALID_VALUE\)"),
    ("ngc>max", "glCombinerParameterivNV(GL_NUM_GENERAL_COMBINERS_NV, {9});",
     r"allows 1\.\.8 \(GL_INVALID_VALUE\)"),
    # "... CombinerInputNV is called with a <componentUsage> parameter of RGB and a
    # <portion> parameter of ALPHA."
    ("input-alpha-rgb", INPUT.format(p="ALPHA", reg="TEXTURE0_ARB", u="RGB"),
     r"usage RGB is not allowed in the ALPHA portion \(GL_INVALID_OPERATION\)"),
    # "... <componentUsage> parameter of BLUE and a <portion> parameter of RGB."
    ("input-rgb-blue", INPUT.format(p="RGB", reg="TEXTURE0_ARB", u="BLUE"),
     r"usage BLUE is allowed only in the ALPHA portion \(GL_INVALID_OPERATION\)"),
    # "... CombinerInputNV is called with a <componentUsage> parameter of ALPHA and an
    # <input> parameter of FOG."
    ("input-fog-alpha", INPUT.format(p="RGB", reg="FOG", u="ALPHA"),
     r"FOG alpha .* only by the final combiner \(GL_INVALID_OPERATION\)"),
    ("input-fog-alpha-in-alpha", INPUT.format(p="ALPHA", reg="FOG", u="ALPHA"),
     r"FOG alpha .*\(GL_INVALID_OPERATION\)"),
    # "INVALID_VALUE ... CombinerOutputNV is called with a <portion> parameter of ALPHA, but
    # a non-FALSE value for either of the parameters <abDotProduct> or <cdDotProduct>."
    ("output-alpha-abdot", output(p="ALPHA", abdot="GL_TRUE"),
     r"dot products exist only in the RGB portion \(GL_INVALID_VALUE\)"),
    ("output-alpha-cddot", output(p="ALPHA", ab="DISCARD_NV", cd="SPARE1_NV", cddot="GL_TRUE"),
     r"dot products exist only in the RGB portion \(GL_INVALID_VALUE\)"),
    # "... <scale> of either SCALE_BY_ONE_HALF_NV or SCALE_BY_FOUR_NV and a <bias> of
    # BIAS_BY_NEGATIVE_ONE_HALF_NV."
    ("output-half-bias", output(scale="SCALE_BY_ONE_HALF_NV", bias="BIAS_BY_NEGATIVE_ONE_HALF_NV"),
     r"cannot be combined with GL_SCALE_BY_ONE_HALF_NV \(GL_INVALID_OPERATION\)"),
    ("output-four-bias", output(scale="SCALE_BY_FOUR_NV", bias="BIAS_BY_NEGATIVE_ONE_HALF_NV"),
     r"cannot be combined with GL_SCALE_BY_FOUR_NV \(GL_INVALID_OPERATION\)"),
    # "... <abOutput>, <cdOutput>, and <sumOutput> do not all name unique register names"
    ("output-same", output(ab="SPARE0_NV", sum="SPARE0_NV"),
     r"two outputs write the same register .*GL_INVALID_OPERATION"),
    # "... FinalCombinerInputNV is called where <variable> is one of VARIABLE_E_NV,
    # VARIABLE_F_NV, or VARIABLE_G_NV and <input> is E_TIMES_F_NV or
    # SPARE0_PLUS_SECONDARY_COLOR_NV."
    *[(f"final-{v}-{reg}", FINAL.format(v=v, reg=f"{reg}_NV", u="RGB" if v != "G" else "ALPHA"),
       rf"variable {v}: {reg}.*GL_INVALID_OPERATION")
      for v in "EFG" for reg in ("E_TIMES_F", "SPARE0_PLUS_SECONDARY_COLOR")],
    # "... where <variable> is VARIABLE_A_NV and <input> is SPARE0_PLUS_SECONDARY_COLOR_NV."
    ("final-A-color-sum", FINAL.format(v="A", reg="SPARE0_PLUS_SECONDARY_COLOR_NV", u="RGB"),
     r"variable A: SPARE0_PLUS_SECONDARY_COLOR cannot be read by A \(GL_INVALID_OPERATION"),
    # "... with VARIABLE_G_NV for <variable> and RGB for <componentUsage>."
    ("final-G-rgb", FINAL.format(v="G", reg="TEXTURE0_ARB", u="RGB"),
     r"variable G: .*ALPHA or BLUE \(GL_INVALID_OPERATION\)"),
    # "... with a value other than VARIABLE_G_NV for <variable> and BLUE for
    # <componentUsage>."
    ("final-D-blue", FINAL.format(v="D", reg="TEXTURE0_ARB", u="BLUE"),
     r"variable D: usage BLUE is allowed only for variable G \(GL_INVALID_OPERATION\)"),
    # "... where the <input> parameter is either E_TIMES_F_NV or
    # SPARE0_PLUS_SECONDARY_COLOR_NV and the <componentUsage> parameter is ALPHA."
    # (3.8.12.3 says "ALPHA or BLUE"; BLUE outside G is refused by the rule above.)
    *[(f"final-{v}-{reg}-alpha", FINAL.format(v=v, reg=f"{reg}_NV", u="ALPHA"),
       rf"variable {v}: {reg} has RGB only; usage ALPHA is GL_INVALID_OPERATION")
      for v in "BCD" for reg in ("E_TIMES_F", "SPARE0_PLUS_SECONDARY_COLOR")],
    ("final-G-ef-blue", FINAL.format(v="G", reg="E_TIMES_F_NV", u="BLUE"),
     r"variable G: E_TIMES_F has RGB only; usage BLUE is GL_INVALID_OPERATION"),
    # The tokens a call does not take (GL_INVALID_ENUM): table NV_register_combiners.1
    # lists the general stages' inputs, without the two final-only pseudo-registers.
    ("input-ef", INPUT.format(p="RGB", reg="E_TIMES_F_NV", u="RGB"),
     r"E_TIMES_F exists only in the final combiner \(GL_INVALID_ENUM\)"),
    ("input-color-sum", INPUT.format(p="RGB", reg="SPARE0_PLUS_SECONDARY_COLOR_NV", u="RGB"),
     r"only in the final combiner \(GL_INVALID_ENUM\)"),
    ("input-discard", INPUT.format(p="RGB", reg="DISCARD_NV", u="RGB"),
     r"DISCARD is an output name .*\(GL_INVALID_ENUM\)"),
    # "The mapping may be either UNSIGNED_IDENTITY_NV or UNSIGNED_INVERT_NV" (final).
    ("final-mapping", "glFinalCombinerInputNV(GL_VARIABLE_B_NV, GL_TEXTURE0_ARB, "
                      "GL_EXPAND_NORMAL_NV, GL_RGB);",
     r"only UNSIGNED_IDENTITY or UNSIGNED_INVERT mappings, not EXPAND_NORMAL \(GL_INVALID_ENUM"),
    # Outputs "must be either DISCARD_NV or one of the register names ... read/write".
    ("output-read-only", output(ab="CONSTANT_COLOR0_NV"),
     r"ab output to CONSTANT_COLOR0, a read-only register \(GL_INVALID_ENUM\)"),
]


@pytest.mark.parametrize(("name", "call", "message"), SPEC_ERRORS,
                         ids=[case[0] for case in SPEC_ERRORS])
def test_each_specification_error_is_refused_with_its_reason(name, call, message):
    with pytest.raises(CSourceError, match=r"line 1: gl\w+NV: .*" + message):
        parse_c(call)


@pytest.mark.parametrize("variable", [A, E, F, G])
def test_builder_refuses_the_colour_sum_where_the_spec_does(variable):
    with pytest.raises(CombinerError, match="GL_INVALID_OPERATION"):
        CombinerSetup(GEFORCE3).final_input(variable, SPARE0_PLUS_SECONDARY_COLOR)


def _signed_spare0(clamp: bool) -> CombinerSetup:
    """spare0 = expand(tex0)·1 (negative where tex0 < ½); final rgb = min(D, 1), D = the sum."""
    cfg = CombinerSetup(GEFORCE3).color_sum_clamp(clamp)
    cfg.input(0, RGB, A, TEXTURE0, EXPAND_NORMAL).input(0, RGB, B, ZERO, UNSIGNED_INVERT)
    cfg.output(0, RGB, ab=SPARE0)
    return cfg.final_input(D, SPARE0_PLUS_SECONDARY_COLOR)


@pytest.mark.parametrize("clamp", [True, False])
def test_color_sum_maps_spare0_and_secondary_unsigned_identity(clamp):
    # "The value of SPARE0_PLUS_SECONDARY_COLOR_NV is the value the SPARE0_NV register
    # mapped using the UNSIGNED_IDENITY_NV input mapping plus the value of the
    # SECONDARY_COLOR_NV register mapped using the UNSIGNED_IDENTITY_NV input mapping.
    # If csc ... is non-FALSE, the value ... is first clamped to the range [0,1]."
    tex0 = np.array([[0.1, 0.5, 0.9, 1.0], [0.0, 0.3, 1.0, 1.0]])
    secondary = np.array([[0.6, 0.2, 0.7, 0.0], [0.05, 0.9, 0.4, 0.0]])
    out = evaluate(_signed_spare0(clamp).build(),
                   {TEXTURE0: tex0, SECONDARY_COLOR: secondary})
    spare0 = 2.0 * tex0[:, :3] - 1.0  # expand, in [-1, 1]
    color_sum = np.maximum(spare0, 0.0) + np.maximum(secondary[:, :3], 0.0)
    if clamp:
        color_sum = np.clip(color_sum, 0.0, 1.0)
    np.testing.assert_allclose(out[:, :3], np.minimum(color_sum, 1.0), atol=1e-12)
    # The old rule (signed spare0) would darken where spare0 < 0: tex0 red 0.1 → -0.8.
    assert out[0, 0] == pytest.approx(0.6)
