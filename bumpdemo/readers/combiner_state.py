"""GL's register-combiner state: :func:`initial_state` as the specifications' tables give
it, :class:`GLState` (everything the calls set, not canonical), and the conversions to
and from a :class:`~bumpdemo.combiners.config.CombinerConfig`.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..combiners.builder import CombinerSetup
from ..combiners.config import CombinerConfig
from ..combiners.profiles import GEFORCE3, HardwareProfile
from ..combiners.records import (
    RGBA,
    ZERO_RGBA,
    CombinerInput,
    CombinerOutput,
    GeneralStage,
    PortionState,
)
from ..combiners.registers import (
    ALPHA,
    FINAL_VARIABLES,
    FOG,
    GENERAL_VARIABLES,
    PRIMARY_COLOR,
    RGB,
    SPARE0,
    SPARE0_PLUS_SECONDARY_COLOR,
    UNSIGNED_IDENTITY,
    UNSIGNED_INVERT,
    ZERO,
    Component,
)


def _initial_portion(portion: Component) -> PortionState:
    # NV_register_combiners, Table NV_register_combiners.5 (initial general combiner state):
    #   Portion  Variable  Input             Component Usage  Mapping
    #   RGB      A         PRIMARY_COLOR_NV  RGB              UNSIGNED_IDENTITY_NV
    #   RGB      B         ZERO              RGB              UNSIGNED_INVERT_NV
    #   RGB      C         ZERO              RGB              UNSIGNED_IDENTITY_NV
    #   RGB      D         ZERO              RGB              UNSIGNED_IDENTITY_NV
    #   alpha    A..D      the same, with component usage ALPHA
    # and its New State table: COMBINER_AB_DOT_PRODUCT_NV, COMBINER_CD_DOT_PRODUCT_NV,
    # COMBINER_MUX_SUM_NV False; COMBINER_SCALE_NV, COMBINER_BIAS_NV NONE;
    # COMBINER_AB_OUTPUT_NV, COMBINER_CD_OUTPUT_NV DISCARD_NV; COMBINER_SUM_OUTPUT_NV SPARE0_NV.
    usage = RGB if portion is RGB else ALPHA
    return PortionState(
        (CombinerInput(PRIMARY_COLOR, UNSIGNED_IDENTITY, usage),
         CombinerInput(ZERO, UNSIGNED_INVERT, usage),
         CombinerInput(ZERO, UNSIGNED_IDENTITY, usage),
         CombinerInput(ZERO, UNSIGNED_IDENTITY, usage)),
        CombinerOutput(sum=SPARE0))


INITIAL_FINAL_INPUTS: tuple[CombinerInput, ...] = (
    # NV_register_combiners, Table NV_register_combiners.6 (initial final combiner state):
    #   Variable  Input                           Component Usage  Mapping
    CombinerInput(FOG, UNSIGNED_IDENTITY, ALPHA),  # A  FOG            ALPHA  UNSIGNED_IDENTITY_NV
    CombinerInput(SPARE0_PLUS_SECONDARY_COLOR),    # B  SPARE0_PLUS_SECONDARY_COLOR_NV  RGB
    CombinerInput(FOG),                            # C  FOG            RGB    UNSIGNED_IDENTITY_NV
    CombinerInput(ZERO),                           # D  ZERO           RGB    UNSIGNED_IDENTITY_NV
    CombinerInput(ZERO),                           # E  ZERO           RGB    UNSIGNED_IDENTITY_NV
    CombinerInput(ZERO),                           # F  ZERO           RGB    UNSIGNED_IDENTITY_NV
    CombinerInput(SPARE0, UNSIGNED_IDENTITY, ALPHA),  # G  SPARE0_NV   ALPHA  UNSIGNED_IDENTITY_NV
)
"""The final combiner's seven inputs in a fresh GL context (the standard colour sum and fog)."""


@dataclass(frozen=True)
class GLState:
    """The whole register-combiner state of a GL context, as calls leave it.

    Unlike a :class:`~.config.CombinerConfig` it is not canonical: it keeps every stage
    the profile has (also those beyond ``num_stages``), inputs nothing reads, per-stage
    constants while disabled, so that code continued in another function
    (``parse_c(text, state=read_c(first).state)``) sees exactly what GL kept.
    """

    profile: HardwareProfile
    stages: tuple[GeneralStage, ...]  # all profile.general_combiners stages
    final_inputs: tuple[CombinerInput, ...] = INITIAL_FINAL_INPUTS
    # NV_register_combiners New State: NUM_GENERAL_COMBINERS_NV  Z+  GetIntegerv  1
    num_stages: int = 1
    # NV_register_combiners New State: COLOR_SUM_CLAMP_NV  B  GetBooleanv  True
    color_sum_clamp: bool = True
    # NV_register_combiners New State: CONSTANT_COLOR0_NV, CONSTANT_COLOR1_NV  C  0,0,0,0
    constant_colors: tuple[RGBA, RGBA] = (ZERO_RGBA, ZERO_RGBA)
    # NV_register_combiners2 New State: PER_STAGE_CONSTANTS_NV  B  IsEnabled  False, and
    # the per-stage CONSTANT_COLOR0_NV, CONSTANT_COLOR1_NV  Cx#  0,0,0,0 (GeneralStage.constants)
    per_stage_constants: bool = False


def initial_state(profile: HardwareProfile = GEFORCE3) -> GLState:
    """The register-combiner state of a fresh GL context on ``profile`` (the spec's tables)."""
    stage = GeneralStage(_initial_portion(RGB), _initial_portion(ALPHA), (ZERO_RGBA, ZERO_RGBA))
    return GLState(profile, (stage,) * profile.general_combiners)


def state_of(config: CombinerConfig) -> GLState:
    """A configuration as GL state: its stages, then GL's initial state for the others."""
    fresh = initial_state(config.profile)
    return GLState(config.profile, config.stages + fresh.stages[config.num_stages:],
                   config.final.inputs, config.num_stages, config.final.color_sum_clamp,
                   (config.constant_color0, config.constant_color1),
                   config.per_stage_constants)


def config_of(state: GLState) -> CombinerConfig:
    """The configuration GL computes with in ``state`` (canonical, validated)."""
    setup = CombinerSetup(state.profile).num_general_combiners(state.num_stages)
    for index in range(state.num_stages):
        stage = state.stages[index]
        for portion in (RGB, ALPHA):
            part = stage.portion(portion)
            for variable, inp in zip(GENERAL_VARIABLES, part.inputs, strict=True):
                setup.input(index, portion, variable, inp.reg, inp.mapping, inp.usage)
            out = part.output
            setup.output(index, portion, out.ab, out.cd, out.sum, out.scale, out.bias,
                         out.ab_dot, out.cd_dot, out.mux)
        if state.per_stage_constants:
            for j, color in enumerate(stage.constants):
                setup.stage_constant(index, j, color)
    for variable, inp in zip(FINAL_VARIABLES, state.final_inputs, strict=True):
        setup.final_input(variable, inp.reg, inp.mapping, inp.usage)
    for index, color in enumerate(state.constant_colors):
        setup.constant_color(index, color)
    setup.per_stage_constants(state.per_stage_constants)
    setup.color_sum_clamp(state.color_sum_clamp)
    return setup.build()
