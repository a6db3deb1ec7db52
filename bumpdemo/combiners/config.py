"""One complete register-combiner setup, :class:`CombinerConfig`, and :func:`validate`.

A setup is the general combiner stages, the final combiner and the two constant
colours, for one hardware profile. It is built with :class:`~.builder.CombinerSetup`
(or parsed from C or RC1.0 text) and never changed afterwards; docs/combiners.md lists
the modelling choices.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

from .profiles import HardwareProfile
from .records import RGBA, ZERO_RGBA, FinalCombiner, GeneralStage
from .registers import ALPHA, FINAL_VARIABLES, GENERAL_VARIABLES, RGB
from .validation import CombinerError, check_final_input, check_input, check_output, clamp_color


@dataclass(frozen=True)
class CombinerConfig:
    """A complete, validated register-combiner setup for one hardware profile."""

    profile: HardwareProfile
    stages: tuple[GeneralStage, ...]  # len == NUM_GENERAL_COMBINERS (at least 1)
    final: FinalCombiner = field(default_factory=FinalCombiner)
    constant_color0: RGBA = (0.0, 0.0, 0.0, 0.0)
    constant_color1: RGBA = (0.0, 0.0, 0.0, 0.0)
    per_stage_constants: bool = False  # GL_PER_STAGE_CONSTANTS_NV (NV_register_combiners2)

    @property
    def num_stages(self) -> int:
        """GL_NUM_GENERAL_COMBINERS_NV."""
        return len(self.stages)

    @property
    def active_stages(self) -> tuple[int, ...]:
        """Indices of the stages that write anything (the ones that cost code)."""
        return tuple(
            i for i, s in enumerate(self.stages) if s.rgb.active or s.alpha.active
        )

    def constant_color(self, index: int) -> RGBA:
        return (self.constant_color0, self.constant_color1)[index]

    def stage_constant(self, stage: int, index: int) -> RGBA:
        """CONSTANT_COLOR<index> as general stage ``stage`` reads it."""
        if self.per_stage_constants:
            return self.stages[stage].constants[index]
        return self.constant_color(index)

    def retarget(self, profile: HardwareProfile) -> CombinerConfig:
        """The same setup on another card; raises CombinerError if it does not fit."""
        config = replace(self, profile=profile)
        validate(config)
        return config


def validate(config: CombinerConfig, profile: HardwareProfile | None = None) -> None:
    """Check a whole configuration (against ``profile`` if given, else its own)."""
    profile = profile or config.profile
    if not 1 <= config.num_stages <= profile.general_combiners:
        raise CombinerError(
            f"the configuration uses {config.num_stages} general combiner stages "
            f"(GL_NUM_GENERAL_COMBINERS_NV), but {profile.name} has "
            f"{profile.general_combiners} (GL_MAX_GENERAL_COMBINERS_NV)"
        )
    for index, stage in enumerate(config.stages):
        for portion in (RGB, ALPHA):
            state = stage.portion(portion)
            for variable, inp in zip(GENERAL_VARIABLES, state.inputs, strict=True):
                check_input(index, portion, variable, inp, profile)
            check_output(index, portion, state.output, profile)
    for variable, inp in zip(FINAL_VARIABLES, config.final.inputs, strict=True):
        check_final_input(variable, inp, profile)
    for index, color in enumerate((config.constant_color0, config.constant_color1)):
        if clamp_color(color) != tuple(color):
            raise CombinerError(f"CONSTANT_COLOR{index} {color} is outside [0, 1]")
    if config.per_stage_constants and not profile.per_stage_constants:
        raise CombinerError(f"per-stage constants (GL_PER_STAGE_CONSTANTS_NV) need "
                            f"NV_register_combiners2, which {profile.name} lacks")
    for index, stage in enumerate(config.stages):
        for j, color in enumerate(stage.constants):
            if not config.per_stage_constants and tuple(color) != ZERO_RGBA:
                raise CombinerError(f"general combiner stage {index}: a per-stage CONSTANT_COLOR"
                                    f"{j} is set but GL_PER_STAGE_CONSTANTS_NV is disabled")
            if clamp_color(color) != tuple(color):
                raise CombinerError(f"general combiner stage {index}: per-stage CONSTANT_COLOR"
                                    f"{j} {color} is outside [0, 1]")
