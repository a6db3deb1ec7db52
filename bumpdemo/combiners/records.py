"""The parts of a register-combiner state: inputs, outputs, portions, stages, final combiner.

Immutable records of what ``glCombinerInputNV``, ``glCombinerOutputNV`` and
``glFinalCombinerInputNV`` set; :class:`~.config.CombinerConfig` assembles them into
one setup. Unset inputs are ``ZERO`` / ``UNSIGNED_IDENTITY`` and unset outputs
``DISCARD`` (docs/combiners.md lists where this differs from GL's initial state).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from .registers import (
    ALPHA,
    DISCARD,
    E_TIMES_F,
    FINAL_VARIABLES,
    GENERAL_VARIABLES,
    RGB,
    UNSIGNED_IDENTITY,
    ZERO,
    A,
    B,
    Bias,
    C,
    Component,
    D,
    E,
    F,
    G,
    Mapping,
    Register,
    Scale,
    Variable,
)

RGBA = tuple[float, float, float, float]
ZERO_RGBA: RGBA = (0.0, 0.0, 0.0, 0.0)

@dataclass(frozen=True)
class CombinerInput:
    """One variable's input: register, mapping, component usage (glCombinerInputNV)."""

    reg: Register = ZERO
    mapping: Mapping = UNSIGNED_IDENTITY
    usage: Component = RGB


@dataclass(frozen=True)
class CombinerOutput:
    """One portion's outputs (glCombinerOutputNV). ``mux`` False means SUM."""

    ab: Register = DISCARD
    cd: Register = DISCARD
    sum: Register = DISCARD
    scale: Scale = Scale.NONE
    bias: Bias = Bias.NONE
    ab_dot: bool = False
    cd_dot: bool = False
    mux: bool = False

    @property
    def writes(self) -> tuple[tuple[str, Register], ...]:
        """The (``"ab"|"cd"|"sum"``, register) pairs that are not discarded."""
        pairs = (("ab", self.ab), ("cd", self.cd), ("sum", self.sum))
        return tuple((name, reg) for name, reg in pairs if reg is not DISCARD)


def _default_inputs(portion: Component) -> tuple[CombinerInput, ...]:
    usage = RGB if portion is RGB else ALPHA
    return tuple(CombinerInput(usage=usage) for _ in GENERAL_VARIABLES)


@dataclass(frozen=True)
class PortionState:
    """The RGB or the alpha portion of one general stage."""

    inputs: tuple[CombinerInput, ...]  # A, B, C, D
    output: CombinerOutput = CombinerOutput()

    @classmethod
    def default(cls, portion: Component) -> PortionState:
        return cls(_default_inputs(portion))

    def input(self, variable: Variable) -> CombinerInput:
        return self.inputs[GENERAL_VARIABLES.index(variable)]

    @property
    def active(self) -> bool:
        """Whether any output is written (an all-DISCARD portion computes nothing)."""
        return bool(self.output.writes)

    @property
    def needs_ab(self) -> bool:
        return self.output.ab is not DISCARD or self.output.sum is not DISCARD

    @property
    def needs_cd(self) -> bool:
        return self.output.cd is not DISCARD or self.output.sum is not DISCARD

    @property
    def needed_variables(self) -> tuple[Variable, ...]:
        """The variables whose values reach a written output."""
        return (A, B) * self.needs_ab + (C, D) * self.needs_cd


@dataclass(frozen=True)
class GeneralStage:
    """One general combiner stage: ``GL_COMBINERi_NV``.

    ``constants`` are its own CONSTANT_COLOR0/1 (NV_register_combiners2,
    ``glCombinerStageParameterfvNV``), read instead of the global ones while
    ``GL_PER_STAGE_CONSTANTS_NV`` is enabled; zero otherwise.
    """

    rgb: PortionState = field(default_factory=lambda: PortionState.default(RGB))
    alpha: PortionState = field(default_factory=lambda: PortionState.default(ALPHA))
    constants: tuple[RGBA, RGBA] = (ZERO_RGBA, ZERO_RGBA)

    def portion(self, portion: Component) -> PortionState:
        return self.rgb if portion is RGB else self.alpha


def _default_final_inputs() -> tuple[CombinerInput, ...]:
    return tuple(CombinerInput(usage=ALPHA if v is G else RGB) for v in FINAL_VARIABLES)


@dataclass(frozen=True)
class FinalCombiner:
    """The final combiner: rgb = min(A·B + (1−A)·C + D, 1), alpha = G."""

    inputs: tuple[CombinerInput, ...] = field(default_factory=_default_final_inputs)
    color_sum_clamp: bool = True  # GL_COLOR_SUM_CLAMP_NV

    def input(self, variable: Variable) -> CombinerInput:
        return self.inputs[FINAL_VARIABLES.index(variable)]

    @property
    def needed_variables(self) -> tuple[Variable, ...]:
        """A–D and G always; E and F only when A–D read E_TIMES_F."""
        uses_ef = any(self.input(v).reg is E_TIMES_F for v in (A, B, C, D))
        return (A, B, C, D) + ((E, F) if uses_ef else ()) + (G,)
