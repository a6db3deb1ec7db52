"""The NumPy combiner interpreter against hand-computed values.

Each known emulator deviation (docs/techniques.md, "Register combiners") has a test
that the deviation would fail: the old mux sense, the bias applied twice,
UNSIGNED_IDENTITY as a saturate.
"""

from __future__ import annotations

import numpy as np
import pytest

from bumpdemo.combiners import (
    ALPHA,
    BIAS_BY_NEGATIVE_ONE_HALF,
    BLUE,
    CONSTANT_COLOR0,
    E_TIMES_F,
    EXPAND_NEGATE,
    EXPAND_NORMAL,
    FOG,
    GEFORCE3,
    HALF_BIAS_NEGATE,
    HALF_BIAS_NORMAL,
    MAPPINGS,
    PRIMARY_COLOR,
    RGB,
    SCALE_BY_FOUR,
    SCALE_BY_ONE_HALF,
    SCALE_BY_TWO,
    SECONDARY_COLOR,
    SIGNED_IDENTITY,
    SIGNED_NEGATE,
    SPARE0,
    SPARE0_PLUS_SECONDARY_COLOR,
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
    E,
    F,
    G,
    Mapping,
    evaluate,
)
from bumpdemo.combiners.precision import quantize_signed9, quantize_unsigned8
from tests.helpers import observe


def rgba(*values: float) -> np.ndarray:
    return np.array(values, dtype=np.float64)




def signed_result(config, registers, **kwargs) -> np.ndarray:
    return 2.0 * evaluate(config, registers, **kwargs) - 1.0


@pytest.mark.parametrize(
    ("mapping", "expected"),
    [
        (UNSIGNED_IDENTITY, [0.0, 0.0, 0.25, 1.5]),  # max(0, e): 1.5 stays 1.5 (no saturate)
        (UNSIGNED_INVERT, [1.0, 1.0, 0.75, 0.0]),
        (EXPAND_NORMAL, [-1.0, -1.0, -0.5, 2.0]),
        (EXPAND_NEGATE, [1.0, 1.0, 0.5, -2.0]),
        (HALF_BIAS_NORMAL, [-0.5, -0.5, -0.25, 1.0]),
        (HALF_BIAS_NEGATE, [0.5, 0.5, 0.25, -1.0]),
        (SIGNED_IDENTITY, [-1.5, 0.0, 0.25, 1.5]),
        (SIGNED_NEGATE, [1.5, -0.0, -0.25, -1.5]),
    ],
)
def test_mappings(mapping: Mapping, expected):
    np.testing.assert_allclose(MAPPINGS[mapping](rgba(-1.5, 0.0, 0.25, 1.5)), expected)


@pytest.mark.parametrize("mapping", list(Mapping))
def test_mapping_through_a_stage(mapping: Mapping):
    cfg = CombinerSetup(GEFORCE3)
    cfg.input(0, RGB, A, TEXTURE0, mapping, RGB)
    cfg.input(0, RGB, B, ZERO, UNSIGNED_INVERT, RGB)
    cfg.output(0, RGB, ab=SPARE0)
    cfg.input(0, ALPHA, A, TEXTURE0, mapping, ALPHA)
    cfg.input(0, ALPHA, B, ZERO, UNSIGNED_INVERT, ALPHA)
    cfg.output(0, ALPHA, ab=SPARE0)
    observe(cfg, 1)
    tex = rgba(0.1, 0.6, 0.9, 0.3)
    expected = np.clip(MAPPINGS[mapping](tex), -1.0, 1.0)
    np.testing.assert_allclose(signed_result(cfg, {TEXTURE0: tex}), expected, atol=1e-12)
    assert MAPPINGS[mapping].of_zero == MAPPINGS[mapping](np.zeros(1))[0]


VALID_SCALE_BIAS = [(1.0, 0.0), (2.0, 0.0), (4.0, 0.0), (0.5, 0.0), (1.0, -0.5), (2.0, -0.5)]
"""Every (scale, bias) the specification allows (−½ not with ½ or 4)."""


@pytest.mark.parametrize(("scale", "bias"), VALID_SCALE_BIAS)
def test_scale_and_bias_apply_once_in_that_order(scale: float, bias: float):
    cfg = CombinerSetup(GEFORCE3)
    cfg.input(0, RGB, A, TEXTURE0, SIGNED_IDENTITY)
    cfg.input(0, RGB, B, ZERO, UNSIGNED_INVERT)
    cfg.output(0, RGB, ab=SPARE0, scale=scale, bias=bias)
    observe(cfg, 1)
    x = rgba(0.75, 0.3, -0.2, 0.0)
    got = signed_result(cfg, {TEXTURE0: x})[:3]
    np.testing.assert_allclose(got, np.clip((x[:3] + bias) * scale, -1, 1), atol=1e-12)
    if bias and scale == 2.0:  # bias applied twice would give (0.75 − 1)·2 = −0.5
        assert got[0] == pytest.approx(0.5)


@pytest.mark.parametrize(("spare0_alpha", "picks"), [(0.75, "CD"), (0.5, "CD"), (0.25, "AB"),
                                                      (-0.9, "AB")])
def test_mux_selects_cd_when_spare0_alpha_is_at_least_half(spare0_alpha: float, picks: str):
    cfg = CombinerSetup(GEFORCE3)
    # Stage 0 puts the selector in spare0.a; stage 1 muxes AB = 0.2 against CD = 0.8.
    cfg.input(0, ALPHA, A, TEXTURE1, SIGNED_IDENTITY, ALPHA)
    cfg.input(0, ALPHA, B, ZERO, UNSIGNED_INVERT, ALPHA)
    cfg.output(0, ALPHA, ab=SPARE0)
    for portion, usage in ((RGB, RGB), (ALPHA, ALPHA)):
        cfg.input(1, portion, A, TEXTURE0, SIGNED_IDENTITY, usage)
        cfg.input(1, portion, B, ZERO, UNSIGNED_INVERT, usage)
        cfg.input(1, portion, C, PRIMARY_COLOR, SIGNED_IDENTITY, usage)
        cfg.input(1, portion, D, ZERO, UNSIGNED_INVERT, usage)
        cfg.output(1, portion, sum=SPARE0, mux=True)  # writes spare0.a: mux uses the old one
    cfg.final_input(A, SPARE0)
    cfg.final_input(B, ZERO, UNSIGNED_INVERT)
    cfg.final_input(G, SPARE0)
    out = evaluate(cfg, {TEXTURE0: rgba(0.2, 0.2, 0.2, 0.2), TEXTURE1: rgba(0, 0, 0, spare0_alpha),
                         PRIMARY_COLOR: rgba(0.8, 0.8, 0.8, 0.8)})
    np.testing.assert_allclose(out, 0.8 if picks == "CD" else 0.2)


def test_mux_in_stage_0_uses_texture0_alpha():
    cfg = CombinerSetup(GEFORCE3)
    cfg.input(0, RGB, A, ZERO, UNSIGNED_INVERT)
    cfg.input(0, RGB, B, ZERO, HALF_BIAS_NEGATE)  # AB = 0.5
    cfg.input(0, RGB, C, ZERO, UNSIGNED_INVERT)
    cfg.input(0, RGB, D, ZERO, UNSIGNED_INVERT)  # CD = 1
    cfg.output(0, RGB, sum=SPARE0, mux=True)
    cfg.final_input(A, SPARE0)
    cfg.final_input(B, ZERO, UNSIGNED_INVERT)
    tex0 = np.array([[0, 0, 0, 0.7], [0, 0, 0, 0.3]])
    np.testing.assert_allclose(evaluate(cfg, {TEXTURE0: tex0})[:, 0], [1.0, 0.5])


def test_dot_products_and_sum():
    cfg = CombinerSetup(GEFORCE3)
    cfg.input(0, RGB, A, TEXTURE0, EXPAND_NORMAL)
    cfg.input(0, RGB, B, TEXTURE1, EXPAND_NORMAL)
    cfg.input(0, RGB, C, TEXTURE0, SIGNED_IDENTITY)
    cfg.input(0, RGB, D, TEXTURE1, SIGNED_IDENTITY)
    cfg.output(0, RGB, ab=SPARE0, cd=SPARE1, ab_dot=True)  # CD stays a per-channel product
    cfg.input(1, RGB, A, SPARE0, SIGNED_IDENTITY)
    cfg.input(1, RGB, B, ZERO, UNSIGNED_INVERT)
    cfg.input(1, RGB, C, SPARE1, SIGNED_IDENTITY)
    cfg.input(1, RGB, D, ZERO, EXPAND_NEGATE)  # 1
    cfg.output(1, RGB, sum=SPARE0, scale=SCALE_BY_ONE_HALF)
    cfg.final_input(A, SPARE0)
    cfg.final_input(B, ZERO, UNSIGNED_INVERT)
    t0, t1 = rgba(0.9, 0.5, 0.6, 1), rgba(0.7, 0.2, 0.8, 1)
    dot = np.dot(2 * t0[:3] - 1, 2 * t1[:3] - 1)
    expected = (dot + t0[:3] * t1[:3]) * 0.5
    np.testing.assert_allclose(evaluate(cfg, {TEXTURE0: t0, TEXTURE1: t1})[:3], expected)


def test_outputs_clamp_to_minus_one_one():
    cfg = CombinerSetup(GEFORCE3)
    cfg.input(0, RGB, A, TEXTURE0, EXPAND_NORMAL)
    cfg.input(0, RGB, B, TEXTURE1, EXPAND_NORMAL)
    cfg.output(0, RGB, ab=SPARE0, ab_dot=True, scale=SCALE_BY_FOUR)
    observe(cfg, 1)
    out = signed_result(cfg, {TEXTURE0: np.array([[1, 1, 1, 0], [0, 0, 0, 0], [1, .5, .5, 0]]),
                              TEXTURE1: np.array([[1, 1, 1, 0], [1, 1, 1, 0], [.5, .5, .5, 0]])})
    np.testing.assert_allclose(out[:, 0], [1.0, -1.0, 0.0], atol=1e-12)


def test_both_portions_read_the_registers_from_before_the_stage():
    cfg = CombinerSetup(GEFORCE3)
    # RGB: swap spare0 and spare1 (ab → spare1 from spare0, cd → spare0 from spare1).
    cfg.input(0, RGB, A, TEXTURE0)
    cfg.input(0, RGB, B, ZERO, UNSIGNED_INVERT)
    cfg.output(0, RGB, ab=SPARE0)
    cfg.input(0, RGB, C, TEXTURE1)
    cfg.input(0, RGB, D, ZERO, UNSIGNED_INVERT)
    cfg.output(0, RGB, ab=SPARE0, cd=SPARE1)
    cfg.input(1, RGB, A, SPARE0, SIGNED_IDENTITY)
    cfg.input(1, RGB, B, ZERO, UNSIGNED_INVERT)
    cfg.input(1, RGB, C, SPARE1, SIGNED_IDENTITY)
    cfg.input(1, RGB, D, ZERO, UNSIGNED_INVERT)
    cfg.output(1, RGB, ab=SPARE1, cd=SPARE0)
    # Alpha portion of stage 1 reads spare0.b, which the RGB portion rewrites.
    cfg.input(1, ALPHA, A, SPARE0, SIGNED_IDENTITY, BLUE)
    cfg.input(1, ALPHA, B, ZERO, UNSIGNED_INVERT, ALPHA)
    cfg.output(1, ALPHA, ab=SPARE1)
    cfg.final_input(A, SPARE0)
    cfg.final_input(B, ZERO, UNSIGNED_INVERT)
    cfg.final_input(G, SPARE1)
    cfg.final_input(D, SPARE1)
    out = evaluate(cfg, {TEXTURE0: rgba(0.1, 0.2, 0.3, 0), TEXTURE1: rgba(0.4, 0.5, 0.6, 0)})
    # rgb = spare0 + spare1 = t1 + t0 (swapped, not duplicated); alpha = old spare0.b = 0.3
    np.testing.assert_allclose(out, [0.5, 0.7, 0.9, 0.3])


def test_spare0_alpha_starts_as_texture0_alpha():
    cfg = CombinerSetup(GEFORCE3).final_input(G, SPARE0)
    assert evaluate(cfg, {TEXTURE0: rgba(0, 0, 0, 0.625)})[3] == 0.625


def test_final_combiner_lerp_and_clamp():
    cfg = CombinerSetup(GEFORCE3)
    cfg.final_input(A, TEXTURE0)
    cfg.final_input(B, TEXTURE1)
    cfg.final_input(C, PRIMARY_COLOR)
    cfg.final_input(D, SECONDARY_COLOR)
    cfg.final_input(G, TEXTURE1, usage=BLUE)
    regs = {TEXTURE0: rgba(0.25, 0.5, 1, 0), TEXTURE1: rgba(0.8, 0.4, 0.2, 0),
            PRIMARY_COLOR: rgba(0.4, 0.6, 0.9, 0), SECONDARY_COLOR: rgba(0.1, 0.9, 0.5, 0)}
    expected = [min(0.25 * 0.8 + 0.75 * 0.4 + 0.1, 1), min(0.5 * 0.4 + 0.5 * 0.6 + 0.9, 1),
                min(0.2 + 0.5, 1), 0.2]
    np.testing.assert_allclose(evaluate(cfg, regs), expected)


def test_final_special_inputs():
    cfg = CombinerSetup(GEFORCE3)
    cfg.final_input(E, TEXTURE0)
    cfg.final_input(F, TEXTURE1, usage=ALPHA)
    cfg.final_input(A, E_TIMES_F)
    cfg.final_input(B, SPARE0_PLUS_SECONDARY_COLOR)
    cfg.final_input(G, TEXTURE0, UNSIGNED_INVERT, ALPHA)
    cfg.input(0, RGB, A, TEXTURE1)
    cfg.input(0, RGB, B, ZERO, UNSIGNED_INVERT)
    cfg.output(0, RGB, ab=SPARE0)
    regs = {TEXTURE0: rgba(0.5, 1.0, 0.2, 0.25), TEXTURE1: rgba(0.6, 0.3, 0.9, 0.5),
            SECONDARY_COLOR: rgba(0.7, 0.1, 0.05, 0)}
    ef = regs[TEXTURE0][:3] * 0.5
    color_sum = np.minimum(regs[TEXTURE1][:3] + regs[SECONDARY_COLOR][:3], 1.0)
    np.testing.assert_allclose(evaluate(cfg, regs), [*(ef * color_sum), 0.75])
    # Without COLOR_SUM_CLAMP the sum exceeds 1, and UNSIGNED_IDENTITY keeps it (max(0, ·),
    # not a saturate): red = 0.25 · 1.3 instead of 0.25 · 1.
    cfg.color_sum_clamp(False)
    out = evaluate(cfg, regs)
    assert out[0] == pytest.approx(0.25 * 1.3)


def test_constants_clamp_and_fog_is_a_register():
    cfg = CombinerSetup(GEFORCE3).constant_color(0, (0.5, 0.5, 0.5, 1.0))
    cfg.final_input(A, CONSTANT_COLOR0)
    cfg.final_input(B, FOG)
    cfg.final_input(G, FOG, usage=ALPHA)
    fog = rgba(0.8, 0.4, 0.2, 0.9)
    np.testing.assert_allclose(evaluate(cfg, {FOG: fog}), [0.4, 0.2, 0.1, 0.9])
    given = evaluate(cfg, {FOG: fog, CONSTANT_COLOR0: rgba(1.7, -1, 0.5, 0)})
    np.testing.assert_allclose(given, [0.8, 0.0, 0.1, 0.9])  # clamped like glCombinerParameter


def test_missing_registers_are_named():
    cfg = CombinerSetup(GEFORCE3).final_input(A, TEXTURE1).final_input(B, PRIMARY_COLOR)
    with pytest.raises(CombinerError, match="PRIMARY_COLOR, TEXTURE1"):
        evaluate(cfg, {})
    with pytest.raises(CombinerError, match=r"shape \(\.\.\., 4\)"):
        evaluate(cfg, {TEXTURE1: np.zeros(3), PRIMARY_COLOR: np.zeros(4)})


def test_broadcasting_and_shape():
    cfg = CombinerSetup(GEFORCE3).final_input(A, TEXTURE0).final_input(B, CONSTANT_COLOR0)
    cfg.constant_color(0, (1, 0.5, 0.25, 1)).final_input(G, TEXTURE0)
    tex = np.random.default_rng(0).uniform(size=(5, 7, 4))
    out = evaluate(cfg, {TEXTURE0: tex})
    assert out.shape == (5, 7, 4)
    np.testing.assert_allclose(out[..., :3], tex[..., :3] * [1, 0.5, 0.25])


def test_geforce_precision_quantises_inputs_and_registers():
    assert quantize_unsigned8(np.array([-0.2, 0.5, 1.3])).tolist() == [0.0, 128 / 255, 1.0]
    # Halves round up (the hardware's rounding mode is undocumented): −127.5 → −127.
    assert quantize_signed9(np.array([-1.0, -0.5, 1.0])).tolist() == [-1.0, -127 / 255, 1.0]
    assert quantize_signed9(np.array([-2.0]))[0] == -256 / 255  # the 9-bit range
    cfg = CombinerSetup(GEFORCE3)
    cfg.input(0, RGB, A, TEXTURE0, EXPAND_NORMAL)
    cfg.input(0, RGB, B, ZERO, UNSIGNED_INVERT)
    cfg.output(0, RGB, ab=SPARE0, scale=SCALE_BY_ONE_HALF)  # (2x − 1)/2
    observe(cfg, 1)
    tex = rgba(0.3, 0.5, 0.7, 0.1)
    out = evaluate(cfg, {TEXTURE0: tex}, precision="geforce")
    assert np.all(np.abs(out * 255 - np.round(out * 255)) < 1e-9)  # 8-bit results
    float_out = evaluate(cfg, {TEXTURE0: tex})
    assert np.abs(out - float_out).max() <= 2 / 255
    assert np.abs(out - float_out).max() > 0
    with pytest.raises(CombinerError, match="unknown precision"):
        evaluate(cfg, {TEXTURE0: tex}, precision="double")


def test_scale_by_two_with_bias_is_the_signed_idiom():
    # EXPAND via the output: (x − ½)·2 maps a [0, 1] colour to [−1, 1].
    cfg = CombinerSetup(GEFORCE3)
    cfg.input(0, RGB, A, TEXTURE0)
    cfg.input(0, RGB, B, ZERO, UNSIGNED_INVERT)
    cfg.output(0, RGB, ab=SPARE0, scale=SCALE_BY_TWO, bias=BIAS_BY_NEGATIVE_ONE_HALF)
    observe(cfg, 1)
    out = signed_result(cfg, {TEXTURE0: rgba(0.0, 0.5, 1.0, 0)})
    np.testing.assert_allclose(out[:3], [-1.0, 0.0, 1.0], atol=1e-12)
    cfg2 = CombinerSetup(GEFORCE3).final_input(A, SPARE1).final_input(B, ZERO, UNSIGNED_INVERT)
    assert evaluate(cfg2, {}).tolist() == [0.0, 0.0, 0.0, 0.0]  # SPARE1 starts at zero
