"""The compiler's data flow: constant propagation forwards, liveness backwards.

:func:`analyse` finds what :func:`~.glsl.compile_glsl` may leave out: outputs nothing
reads, products with a known-zero factor, muxes with a known selector, and registers,
samplers, varyings and uniforms no remaining code reads. Its arithmetic is the
extension's (:mod:`.interpreter`), applied to constants only.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .config import CombinerConfig
from .mappings import MAPPINGS
from .precision import quantize_signed9
from .reads import Key, usage_group
from .records import CombinerInput, FinalCombiner, PortionState
from .registers import (
    ALPHA,
    CONSTANTS,
    DISCARD,
    E_TIMES_F,
    RGB,
    SECONDARY_COLOR,
    SPARE0,
    SPARE0_PLUS_SECONDARY_COLOR,
    SPARE1,
    TEXTURE0,
    ZERO,
    A,
    B,
    C,
    Component,
    D,
    E,
    F,
    G,
    Register,
    Variable,
)


@dataclass
class PortionFlow:
    """Constants known in one portion (None = varies per pixel) and its live outputs."""

    values: dict[Variable, float | None]
    ab: float | None
    cd: float | None
    sum: float | None
    mux_picks_cd: bool | None  # a mux whose selector is known: which product it takes
    outputs: dict[str, float | None]
    live: tuple[str, ...] = ()

    def product_variables(self, name: str) -> set[Variable]:
        if (self.ab if name == "ab" else self.cd) is not None:
            return set()
        pair = (A, B) if name == "ab" else (C, D)
        return {v for v in pair if self.values[v] is None}

    def needed(self, mux: bool) -> tuple[set[Variable], bool]:
        """Per-pixel variables the live outputs read, and whether spare0.a is read."""
        variables: set[Variable] = set()
        reads_selector = False
        for name in self.live:
            if name != "sum":
                variables |= self.product_variables(name)
            elif mux and self.mux_picks_cd is not None:
                variables |= self.product_variables("cd" if self.mux_picks_cd else "ab")
            else:
                variables |= self.product_variables("ab") | self.product_variables("cd")
                reads_selector = reads_selector or mux
        return variables, reads_selector


@dataclass
class FinalFlow:
    values: dict[Variable, float | None]
    color_sum_parts: tuple[float | None, float | None]  # known spare0.rgb, secondary.rgb
    needed: set[Variable]  # per-pixel variables whose values reach the result
    reads: set[Key]
    uses_color_sum: bool
    uses_ef: bool


@dataclass
class Flow:
    portions: dict[tuple[int, Component], PortionFlow]
    final: FinalFlow
    initial: set[Key] = field(default_factory=set)  # register values read on entry
    stage_constants: set[tuple[int, int]] = field(default_factory=set)  # (stage, i) read

    @property
    def spare0_alpha(self) -> bool:
        return (SPARE0, "a") in self.initial

    @property
    def inputs(self) -> set[Register]:
        """Registers whose entering value is read (TEXTURE0 for SPARE0's initial alpha)."""
        regs = {reg for reg, _ in self.initial} - {SPARE0}
        return regs | ({TEXTURE0} if self.spare0_alpha else set())


def _mapped(inp: CombinerInput, known: dict[Key, float | None],
            specials: dict[Register, float | None] | None = None) -> float | None:
    """The input's value after usage and mapping if it is a known constant, else None."""
    if specials is not None and inp.reg in specials:
        source = specials[inp.reg]
    else:
        source = known.get((inp.reg, usage_group(inp.usage)))
    if source is None:
        return None
    return float(MAPPINGS[inp.mapping](np.float64(source)))


def _times(x: float | None, y: float | None, factor: float = 1.0) -> float | None:
    if x == 0.0 or y == 0.0:
        return 0.0
    return None if x is None or y is None else x * y * factor


def _forward_portion(state: PortionState, known: dict[Key, float | None],
                     geforce: bool) -> PortionFlow:
    out = state.output
    values = {v: _mapped(state.input(v), known) for v in state.needed_variables}
    ab = _times(values.get(A), values.get(B), 3.0 if out.ab_dot else 1.0) \
        if state.needs_ab else None
    cd = _times(values.get(C), values.get(D), 3.0 if out.cd_dot else 1.0) \
        if state.needs_cd else None
    total, picks_cd = None, None
    if out.sum is not DISCARD:
        selector = known.get((SPARE0, "a"))
        if out.mux and selector is not None:
            picks_cd = selector >= 0.5
            total = cd if picks_cd else ab
        elif not out.mux and ab is not None and cd is not None:
            total = ab + cd
    results = {"ab": ab, "cd": cd, "sum": total}
    outputs: dict[str, float | None] = {}
    for name, _ in out.writes:
        value = results[name]
        if value is not None:
            value = min(1.0, max(-1.0, (value + out.bias.value) * out.scale.value))
            value = float(quantize_signed9(np.float64(value))) if geforce else value
        outputs[name] = value
    return PortionFlow(values, ab, cd, total, picks_cd, outputs)


def _forward_final(final: FinalCombiner, known: dict[Key, float | None]) -> FinalFlow:
    spare0, secondary = known.get((SPARE0, "rgb")), known.get((SECONDARY_COLOR, "rgb"))
    color_sum = None
    if spare0 is not None and secondary is not None:
        color_sum = max(spare0, 0.0) + max(secondary, 0.0)  # both UNSIGNED_IDENTITY
        color_sum = min(1.0, max(0.0, color_sum)) if final.color_sum_clamp else color_sum
    specials: dict[Register, float | None] = {SPARE0_PLUS_SECONDARY_COLOR: color_sum}
    values: dict[Variable, float | None] = {}
    if E in final.needed_variables:
        values[E] = _mapped(final.input(E), known, specials)
        values[F] = _mapped(final.input(F), known, specials)
        specials[E_TIMES_F] = _times(values[E], values[F])
    for variable in (A, B, C, D, G):
        values[variable] = _mapped(final.input(variable), known, specials)
    a, b, c = values[A], values[B], values[C]
    needed = {v for v, used in ((A, b != 0.0 or c != 0.0), (B, a != 0.0), (C, a != 1.0),
                                (D, True), (G, True)) if used and values[v] is None}
    uses_ef = any(final.input(v).reg is E_TIMES_F for v in needed)
    if uses_ef:
        needed |= {v for v in (E, F) if values[v] is None}
    reads: set[Key] = set()
    uses_color_sum = False
    for variable in needed:
        inp = final.input(variable)
        if inp.reg is SPARE0_PLUS_SECONDARY_COLOR:
            uses_color_sum = True
            reads |= {key for key, value in (((SPARE0, "rgb"), spare0),
                                             ((SECONDARY_COLOR, "rgb"), secondary))
                      if value is None}
        elif inp.reg is not E_TIMES_F:
            reads.add((inp.reg, usage_group(inp.usage)))
    return FinalFlow(values, (spare0, secondary), needed, reads, uses_color_sum, uses_ef)


def analyse(config: CombinerConfig, geforce: bool = False) -> Flow:
    """Constant propagation forwards, then liveness backwards from the final combiner."""
    known: dict[Key, float | None] = {
        (ZERO, "rgb"): 0.0, (ZERO, "a"): 0.0, (SPARE0, "rgb"): 0.0,
        (SPARE1, "rgb"): 0.0, (SPARE1, "a"): 0.0,
    }
    portions: dict[tuple[int, Component], PortionFlow] = {}
    for index, stage in enumerate(config.stages):
        writes: list[tuple[Key, float | None]] = []
        for portion in (RGB, ALPHA):
            state = stage.portion(portion)
            if state.active:
                flow = _forward_portion(state, known, geforce)
                portions[(index, portion)] = flow
                group = "rgb" if portion is RGB else "a"
                writes += [((reg, group), flow.outputs[name]) for name, reg in state.output.writes]
        known.update(writes)  # after both portions: they read the pre-stage registers
    final = _forward_final(config.final, known)
    live = set(final.reads)
    stage_constants: set[tuple[int, int]] = set()
    for index in reversed(range(config.num_stages)):
        stage = config.stages[index]
        kills: set[Key] = set()
        reads: set[Key] = set()
        for portion in (RGB, ALPHA):
            flow = portions.get((index, portion))
            if flow is None:
                continue
            state = stage.portion(portion)
            group = "rgb" if portion is RGB else "a"
            flow.live = tuple(name for name, reg in state.output.writes
                              if (reg, group) in live and flow.outputs[name] is None)
            kills |= {(reg, group) for _, reg in state.output.writes}
            variables, selector = flow.needed(state.output.mux)
            reads |= {(state.input(v).reg, usage_group(state.input(v).usage)) for v in variables}
            if selector:
                reads.add((SPARE0, "a"))
        if config.per_stage_constants:  # the stage's own constants, not entering values
            constants = {key for key in reads if key[0] in CONSTANTS}
            reads -= constants
            stage_constants |= {(index, CONSTANTS.index(reg)) for reg, _ in constants}
        live = (live - kills) | reads
    return Flow(portions, final, live, stage_constants)


def live_writes(config: CombinerConfig, flow: Flow) -> set[Register]:
    return {reg for (stage, portion), pflow in flow.portions.items()
            for name, reg in config.stages[stage].portion(portion).output.writes
            if name in pflow.live}
