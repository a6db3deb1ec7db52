"""The register-combiner state: defaults, builder calls and the specification's errors."""

from __future__ import annotations

import pytest

from bumpdemo.combiners import (
    ALPHA,
    BIAS_BY_NEGATIVE_ONE_HALF,
    BLUE,
    CONSTANT_COLOR0,
    CONSTANT_COLOR1,
    DISCARD,
    E_TIMES_F,
    EXPAND_NORMAL,
    FOG,
    GEFORCE3,
    GEFORCE256,
    PRIMARY_COLOR,
    RGB,
    SCALE_BY_FOUR,
    SCALE_BY_ONE_HALF,
    SCALE_BY_TWO,
    SECONDARY_COLOR,
    SIGNED_IDENTITY,
    SPARE0,
    SPARE0_PLUS_SECONDARY_COLOR,
    SPARE1,
    TEXTURE0,
    TEXTURE1,
    TEXTURE2,
    TEXTURE3,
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
    gl_calls,
    initial_reads,
    validate,
)
from bumpdemo.combiners.registers import Scale
from bumpdemo.errors import BumpdemoError


def setup(profile=GEFORCE3) -> CombinerSetup:
    return CombinerSetup(profile)


def test_defaults_are_zero_inputs_and_discarded_outputs():
    config = setup().build()
    assert config.num_stages == 1  # GL needs at least one general combiner
    stage = config.stages[0]
    for portion, usage in ((stage.rgb, RGB), (stage.alpha, ALPHA)):
        assert all(i.reg is ZERO and i.mapping is UNSIGNED_IDENTITY and i.usage is usage
                   for i in portion.inputs)
        assert portion.output.writes == ()
    assert config.active_stages == ()
    assert config.final.color_sum_clamp
    assert config.final.input(G).usage is ALPHA


def test_calls_read_like_the_original():
    cfg = setup(GEFORCE256)
    cfg.input(stage=0, portion=RGB, variable=A, reg=TEXTURE0, mapping=EXPAND_NORMAL, usage=RGB)
    cfg.input(stage=0, portion=RGB, variable=B, reg=TEXTURE1, mapping=EXPAND_NORMAL, usage=RGB)
    cfg.output(stage=0, portion=RGB, ab=SPARE0, cd=DISCARD, sum=DISCARD, scale=Scale.NONE,
               ab_dot=True, cd_dot=False, mux=False)
    cfg.final_input(variable=A, reg=SPARE0, mapping=UNSIGNED_IDENTITY, usage=RGB)
    config = cfg.build()
    calls = gl_calls(config)
    assert ("glCombinerInputNV(GL_COMBINER0_NV, GL_RGB, GL_VARIABLE_A_NV, GL_TEXTURE0_ARB, "
            "GL_EXPAND_NORMAL_NV, GL_RGB);") in calls
    assert ("glCombinerOutputNV(GL_COMBINER0_NV, GL_RGB, GL_SPARE0_NV, GL_DISCARD_NV, "
            "GL_DISCARD_NV, GL_NONE, GL_NONE, GL_TRUE, GL_FALSE, GL_FALSE);") in calls
    # GL's initial alpha output is SUM → SPARE0, so the printout discards it explicitly.
    assert any("GL_COMBINER0_NV, GL_ALPHA, GL_DISCARD_NV, GL_DISCARD_NV, GL_DISCARD_NV" in c
               for c in calls)
    assert sum(c.startswith("glFinalCombinerInputNV") for c in calls) == 7
    assert calls[0] == "glCombinerParameteriNV(GL_NUM_GENERAL_COMBINERS_NV, 1);"


def test_stage_count_follows_the_highest_stage():
    cfg = setup()
    cfg.input(3, RGB, A, TEXTURE0)
    cfg.output(3, RGB, ab=SPARE0)
    assert cfg.build().num_stages == 4
    cfg.num_general_combiners(6)
    assert cfg.build().num_stages == 6
    cfg.num_general_combiners(2)
    with pytest.raises(CombinerError, match="stage 3 is configured"):
        cfg.build()


def test_constant_colours_are_clamped_when_set():
    cfg = setup().constant_color(0, (1.5, -0.5, 0.25, 2.0)).constant_color(1, (0, 0, 0, 1))
    config = cfg.build()
    assert config.constant_color0 == (1.0, 0.0, 0.25, 1.0)
    assert config.constant_color1 == (0.0, 0.0, 0.0, 1.0)


def test_combiner_error_is_a_bumpdemo_error():
    assert issubclass(CombinerError, BumpdemoError)


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda c: c.input(0, RGB, A, TEXTURE0, usage=BLUE),
         r"stage 0, RGB portion, variable A: component usage BLUE"),
        (lambda c: c.input(1, ALPHA, C, TEXTURE0, usage=RGB),
         r"stage 1, ALPHA portion, variable C: component usage RGB"),
        (lambda c: c.input(0, ALPHA, B, FOG, usage=ALPHA), r"variable B: FOG alpha"),
        (lambda c: c.input(0, RGB, D, E_TIMES_F), r"variable D: E_TIMES_F exists only"),
        (lambda c: c.input(0, RGB, A, SPARE0_PLUS_SECONDARY_COLOR), r"only in the final"),
        (lambda c: c.input(0, RGB, A, DISCARD), r"DISCARD .* cannot be read"),
        (lambda c: c.input(0, RGB, E, TEXTURE0), r"variables A–D only"),
        (lambda c: c.input(0, BLUE, A, TEXTURE0), r"portion must be RGB or ALPHA"),
        (lambda c: c.output(2, ALPHA, ab=SPARE0, ab_dot=True),
         r"stage 2, ALPHA portion: dot products exist only in the RGB portion"),
        (lambda c: c.output(0, RGB, ab=SPARE0, sum=SPARE1, ab_dot=True),
         r"sum/mux output must be DISCARD"),
        (lambda c: c.output(0, RGB, cd=SPARE0, sum=SPARE1, cd_dot=True, mux=True),
         r"sum/mux output must be DISCARD"),
        (lambda c: c.output(0, RGB, sum=SPARE0, scale=SCALE_BY_ONE_HALF,
                            bias=BIAS_BY_NEGATIVE_ONE_HALF), r"SCALE_BY_ONE_HALF"),
        (lambda c: c.output(0, RGB, sum=SPARE0, scale=SCALE_BY_FOUR,
                            bias=BIAS_BY_NEGATIVE_ONE_HALF), r"SCALE_BY_FOUR"),
        (lambda c: c.output(0, RGB, ab=SPARE0, cd=SPARE0), r"two outputs write the same"),
        (lambda c: c.output(0, ALPHA, ab=SPARE1, sum=SPARE1), r"two outputs write the same"),
        (lambda c: c.output(0, RGB, ab=ZERO), r"ab output to ZERO, a read-only register"),
        (lambda c: c.output(0, RGB, cd=CONSTANT_COLOR0), r"cd output to CONSTANT_COLOR0"),
        (lambda c: c.output(0, RGB, sum=FOG), r"sum output to FOG"),
        (lambda c: c.output(0, RGB, sum=E_TIMES_F), r"read-only"),
        (lambda c: c.output(8, RGB, sum=SPARE0), r"stage 8 does not exist: GeForce3 has 8"),
        (lambda c: c.final_input(A, TEXTURE0, mapping=EXPAND_NORMAL),
         r"final combiner, variable A: .*UNSIGNED_IDENTITY or UNSIGNED_INVERT"),
        (lambda c: c.final_input(C, TEXTURE0, mapping=SIGNED_IDENTITY), r"variable C"),
        (lambda c: c.final_input(G, TEXTURE0, usage=RGB), r"variable G: .*ALPHA or BLUE"),
        (lambda c: c.final_input(B, TEXTURE0, usage=BLUE), r"variable B: usage BLUE"),
        (lambda c: c.final_input(G, E_TIMES_F, usage=ALPHA), r"variable G: E_TIMES_F has RGB"),
        (lambda c: c.final_input(A, SPARE0_PLUS_SECONDARY_COLOR, usage=ALPHA), r"RGB only"),
        (lambda c: c.final_input(E, E_TIMES_F), r"variable E: E_TIMES_F cannot be read by E"),
        (lambda c: c.final_input(D, DISCARD), r"cannot be read"),
        (lambda c: c.constant_color(2, (0, 0, 0, 0)), r"constant colours 0 and 1"),
        (lambda c: c.constant_color(0, (0, 0, 0)), r"4 values"),
        (lambda c: c.num_general_combiners(0), r"allows 1..8"),
    ],
)
def test_specification_errors(call, message):
    with pytest.raises(CombinerError, match=message):
        call(setup())


def test_legal_corner_cases():
    cfg = setup()
    cfg.input(0, ALPHA, A, FOG, usage=BLUE)  # fog colour blue is fine in a general stage
    cfg.input(0, RGB, A, TEXTURE3, usage=ALPHA)
    cfg.output(0, RGB, ab=PRIMARY_COLOR, cd=SECONDARY_COLOR, sum=TEXTURE2,
               scale=SCALE_BY_TWO, bias=BIAS_BY_NEGATIVE_ONE_HALF)
    cfg.output(0, ALPHA, ab=SPARE0, mux=True, sum=SPARE1)  # alpha may write what rgb writes
    cfg.final_input(G, FOG, usage=ALPHA)  # the fog factor: final combiner only
    cfg.final_input(D, SPARE0_PLUS_SECONDARY_COLOR)
    cfg.final_input(A, E_TIMES_F, mapping=UNSIGNED_INVERT)
    cfg.final_input(G, TEXTURE1, usage=BLUE)
    validate(cfg.build())


def test_texture_unit_limit_of_the_profile():
    with pytest.raises(CombinerError, match=r"TEXTURE2 needs texture unit 2, but GeForce 256 "
                                            r"/ GeForce2 has 2 texture units"):
        setup(GEFORCE256).input(0, RGB, A, TEXTURE2)
    with pytest.raises(CombinerError, match=r"ab output: TEXTURE3 needs texture unit 3"):
        setup(GEFORCE256).output(0, RGB, ab=TEXTURE3)
    with pytest.raises(CombinerError, match=r"final combiner, variable B: TEXTURE2"):
        setup(GEFORCE256).final_input(B, TEXTURE2)


def test_stage_limit_of_the_profile_and_retarget():
    cfg = setup(GEFORCE3)
    cfg.input(2, RGB, A, TEXTURE0)
    cfg.output(2, RGB, ab=SPARE0)
    config = cfg.build()
    with pytest.raises(CombinerError, match=r"uses 3 general combiner stages .* GeForce 256 "
                                            r"/ GeForce2 has 2"):
        config.retarget(GEFORCE256)
    with pytest.raises(CombinerError, match=r"stage 2 does not exist"):
        setup(GEFORCE256).input(2, RGB, A, TEXTURE0)
    small = setup(GEFORCE3).input(0, RGB, A, TEXTURE1).output(0, RGB, ab=SPARE0).build()
    assert small.retarget(GEFORCE256).profile is GEFORCE256


def test_validate_catches_hand_built_configs():
    from dataclasses import replace

    config = setup().build()
    bad_output = replace(config.stages[0].alpha.output, ab_dot=True, ab=SPARE0)
    stage = replace(config.stages[0], alpha=replace(config.stages[0].alpha, output=bad_output))
    with pytest.raises(CombinerError, match="stage 0, ALPHA portion: dot products"):
        validate(replace(config, stages=(stage,)))
    with pytest.raises(CombinerError, match="CONSTANT_COLOR1 .* outside"):
        validate(replace(config, constant_color1=(2.0, 0.0, 0.0, 0.0)))


def test_initial_reads_follow_the_data_flow():
    cfg = setup()
    # stage 0: spare1.rgb = tex1·primary; spare0.a (initial = tex0.a) muxes.
    cfg.input(0, RGB, A, TEXTURE1)
    cfg.input(0, RGB, B, PRIMARY_COLOR)
    cfg.input(0, RGB, C, TEXTURE2)  # C·D is not written: TEXTURE2 is not read
    cfg.output(0, RGB, ab=SPARE1)
    cfg.input(0, ALPHA, A, TEXTURE3, usage=BLUE)
    cfg.output(0, ALPHA, sum=SECONDARY_COLOR, mux=True)
    # The final combiner reads SECONDARY alpha, written by stage 0: not an initial read.
    cfg.final_input(G, SECONDARY_COLOR)
    cfg.final_input(A, SPARE1)
    cfg.final_input(E, CONSTANT_COLOR1)  # E×F unused: E is not read
    reads = initial_reads(cfg.build())
    assert reads.registers == {TEXTURE1, PRIMARY_COLOR, TEXTURE3, SPARE0, TEXTURE0}
    assert reads.spare0_alpha
    assert CONSTANT_COLOR1 not in reads.registers


def test_color_sum_reads_spare0_and_secondary():
    cfg = setup().final_input(D, SPARE0_PLUS_SECONDARY_COLOR)
    reads = initial_reads(cfg.build())
    assert reads.registers == {SPARE0, SECONDARY_COLOR}
    assert not reads.spare0_alpha
    assert "GL_COLOR_SUM_CLAMP_NV, GL_TRUE" in "\n".join(gl_calls(cfg.build()))
    assert any("GL_CONSTANT_COLOR1_NV" in c for c in gl_calls(
        setup().final_input(F, CONSTANT_COLOR1).final_input(A, E_TIMES_F).build()))
