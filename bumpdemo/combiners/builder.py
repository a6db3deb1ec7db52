"""The extension's calls: :class:`CombinerSetup`, a builder that reads like the C.

It mirrors ``glCombinerInputNV``, ``glCombinerOutputNV``, ``glFinalCombinerInputNV`` and
``glCombinerParameter{fv,i}NV``, checks each call when made (:mod:`.validation`), and
builds a canonical :class:`~.config.CombinerConfig`: state that nothing reads is left at
its default, so equal arithmetic means equal configurations.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace

from .config import CombinerConfig, validate
from .profiles import HardwareProfile
from .records import (
    RGBA,
    ZERO_RGBA,
    CombinerInput,
    CombinerOutput,
    FinalCombiner,
    GeneralStage,
    PortionState,
)
from .registers import (
    ALPHA,
    DISCARD,
    FINAL_VARIABLES,
    GENERAL_VARIABLES,
    RGB,
    SPARE0_PLUS_SECONDARY_COLOR,
    UNSIGNED_IDENTITY,
    Bias,
    Component,
    G,
    Mapping,
    Register,
    Scale,
    Variable,
)
from .validation import (
    CombinerError,
    check_final_input,
    check_input,
    check_output,
    check_stage_index,
    clamp_color,
)


class CombinerSetup:
    """A mutable builder with the extension's calls; :meth:`build` freezes it.

    Errors are raised by the call that causes them, as GL would record them::

        cfg = CombinerSetup(GEFORCE256)
        cfg.input(stage=0, portion=RGB, variable=A, reg=TEXTURE0, mapping=EXPAND_NORMAL,
                  usage=RGB)
        cfg.output(stage=0, portion=RGB, ab=SPARE0, ab_dot=True)
        cfg.final_input(variable=A, reg=SPARE0, mapping=UNSIGNED_IDENTITY, usage=RGB)
        config = cfg.build()                      # an immutable CombinerConfig
    """

    def __init__(self, profile: HardwareProfile) -> None:
        self.profile = profile
        self._stages: dict[int, GeneralStage] = {}
        self._final = FinalCombiner()
        self._constants: list[RGBA] = [(0.0, 0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 0.0)]
        self._num_stages: int | None = None
        self._per_stage = False
        self._stage_constants: dict[tuple[int, int], RGBA] = {}

    def _stage(self, stage: int) -> GeneralStage:
        check_stage_index(stage, self.profile)
        return self._stages.get(stage, GeneralStage())

    def input(
        self, stage: int, portion: Component, variable: Variable, reg: Register,
        mapping: Mapping = UNSIGNED_IDENTITY, usage: Component | None = None,
    ) -> CombinerSetup:
        """glCombinerInputNV(GL_COMBINER<stage>_NV, portion, variable, reg, mapping, usage).

        ``usage`` defaults to RGB in the RGB portion and ALPHA in the alpha portion.
        """
        if usage is None:
            usage = RGB if portion is RGB else ALPHA
        inp = CombinerInput(reg, mapping, usage)
        check_input(stage, portion, variable, inp, self.profile)
        state = self._stage(stage).portion(portion)
        inputs = list(state.inputs)
        inputs[GENERAL_VARIABLES.index(variable)] = inp
        self._set_portion(stage, portion, replace(state, inputs=tuple(inputs)))
        return self

    def output(
        self, stage: int, portion: Component, ab: Register = DISCARD, cd: Register = DISCARD,
        sum: Register = DISCARD, scale: Scale = Scale.NONE, bias: Bias = Bias.NONE,
        ab_dot: bool = False, cd_dot: bool = False, mux: bool = False,
    ) -> CombinerSetup:
        """glCombinerOutputNV(GL_COMBINER<stage>_NV, portion, ab, cd, sum, scale, bias, …)."""
        out = CombinerOutput(ab, cd, sum, Scale(scale), Bias(bias), ab_dot, cd_dot, mux)
        check_output(stage, portion, out, self.profile)
        state = self._stage(stage).portion(portion)
        self._set_portion(stage, portion, replace(state, output=out))
        return self

    def _set_portion(self, stage: int, portion: Component, state: PortionState) -> None:
        current = self._stage(stage)
        key = "rgb" if portion is RGB else "alpha"
        self._stages[stage] = replace(current, **{key: state})

    def final_input(
        self, variable: Variable, reg: Register, mapping: Mapping = UNSIGNED_IDENTITY,
        usage: Component | None = None,
    ) -> CombinerSetup:
        """glFinalCombinerInputNV(variable, reg, mapping, usage); usage defaults RGB (G: ALPHA)."""
        if usage is None:
            usage = ALPHA if variable is G else RGB
        inp = CombinerInput(reg, mapping, usage)
        check_final_input(variable, inp, self.profile)
        inputs = list(self._final.inputs)
        inputs[FINAL_VARIABLES.index(variable)] = inp
        self._final = replace(self._final, inputs=tuple(inputs))
        return self

    def constant_color(self, index: int, rgba: Sequence[float]) -> CombinerSetup:
        """glCombinerParameterfvNV(GL_CONSTANT_COLOR<index>_NV, rgba): clamped to [0, 1]."""
        if index not in (0, 1):
            raise CombinerError(f"there are constant colours 0 and 1, not {index}")
        self._constants[index] = clamp_color(rgba)
        return self

    def stage_constant(self, stage: int, index: int, rgba: Sequence[float]) -> CombinerSetup:
        """glCombinerStageParameterfvNV(GL_COMBINER<stage>_NV, GL_CONSTANT_COLOR<index>_NV, rgba).

        Read by that stage only while per-stage constants are enabled
        (:meth:`per_stage_constants`); NV_register_combiners2, clamped to [0, 1].
        """
        self._require_combiners2("glCombinerStageParameterfvNV")
        check_stage_index(stage, self.profile)
        if index not in (0, 1):
            raise CombinerError(f"there are constant colours 0 and 1, not {index}")
        self._stage_constants[(stage, index)] = clamp_color(rgba)
        return self

    def per_stage_constants(self, enabled: bool) -> CombinerSetup:
        """glEnable / glDisable(GL_PER_STAGE_CONSTANTS_NV)."""
        if enabled:
            self._require_combiners2("GL_PER_STAGE_CONSTANTS_NV")
        self._per_stage = bool(enabled)
        return self

    def _require_combiners2(self, what: str) -> None:
        if not self.profile.per_stage_constants:
            raise CombinerError(f"{what} is NV_register_combiners2, which {self.profile.name} "
                                "lacks (use the GeForce3 profile)")

    def color_sum_clamp(self, enabled: bool) -> CombinerSetup:
        """glCombinerParameteriNV(GL_COLOR_SUM_CLAMP_NV, enabled)."""
        self._final = replace(self._final, color_sum_clamp=bool(enabled))
        return self

    def num_general_combiners(self, count: int) -> CombinerSetup:
        """glCombinerParameteriNV(GL_NUM_GENERAL_COMBINERS_NV, count)."""
        if not 1 <= count <= self.profile.general_combiners:
            raise CombinerError(
                f"GL_NUM_GENERAL_COMBINERS_NV = {count}: {self.profile.name} allows 1.."
                f"{self.profile.general_combiners}"
            )
        self._num_stages = count
        return self

    def build(self) -> CombinerConfig:
        highest = max(self._stages, default=0) + 1
        count = self._num_stages if self._num_stages is not None else highest
        if count < highest:
            raise CombinerError(
                f"general combiner stage {highest - 1} is configured but "
                f"GL_NUM_GENERAL_COMBINERS_NV is {count}"
            )
        stages = tuple(_canonical(self._stages.get(i, GeneralStage())) for i in range(count))
        if self._per_stage:  # while disabled nothing reads them: the configuration holds zeros
            stages = tuple(replace(stage, constants=tuple(  # type: ignore[arg-type]
                self._stage_constants.get((i, j), ZERO_RGBA) for j in (0, 1)))
                for i, stage in enumerate(stages))
        final = self._final
        unread = [v for v in FINAL_VARIABLES if v not in final.needed_variables]
        final = replace(final, inputs=tuple(
            CombinerInput(usage=RGB) if v in unread else inp
            for v, inp in zip(FINAL_VARIABLES, final.inputs, strict=True)))
        if not any(inp.reg is SPARE0_PLUS_SECONDARY_COLOR for inp in final.inputs):
            final = replace(final, color_sum_clamp=True)  # unread: the one canonical value
        config = CombinerConfig(
            self.profile, stages, final, self._constants[0], self._constants[1],
            self._per_stage,
        )
        validate(config)
        return config


def _canonical(stage: GeneralStage) -> GeneralStage:
    """Inputs that reach no output back to their defaults: nothing reads them."""
    portions = {}
    for key, portion in (("rgb", RGB), ("alpha", ALPHA)):
        state = stage.portion(portion)
        default = PortionState.default(portion).inputs
        portions[key] = replace(state, inputs=tuple(
            inp if v in state.needed_variables else default[i]
            for i, (v, inp) in enumerate(zip(GENERAL_VARIABLES, state.inputs, strict=True))))
    return replace(stage, **portions)


def as_config(config: CombinerConfig | CombinerSetup) -> CombinerConfig:
    """Accept a builder wherever a configuration is expected."""
    return config.build() if isinstance(config, CombinerSetup) else config
