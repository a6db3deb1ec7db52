"""What a configuration reads as written: the registers entering the combiners.

The syntactic view, per component group: every input that feeds a non-DISCARD output
counts, unless a general stage wrote the register first (SPARE0's alpha enters as
TEXTURE0's). :func:`~.interpreter.evaluate` requires exactly these inputs; the GLSL
compiler's narrower view (dead writes dropped) is :mod:`.dataflow`.
"""

from __future__ import annotations

from dataclasses import dataclass

from .config import CombinerConfig
from .records import FinalCombiner, GeneralStage
from .registers import (
    ALPHA,
    DISCARD,
    E_TIMES_F,
    SECONDARY_COLOR,
    SPARE0,
    SPARE0_PLUS_SECONDARY_COLOR,
    TEXTURE0,
    ZERO,
    Component,
    Register,
)

Key = tuple[Register, str]  # (register, "rgb" | "a"): the unit a portion writes


@dataclass(frozen=True)
class InitialReads:
    """Which register values entering the combiners a configuration reads, as written.

    ``registers`` holds every register whose *initial* value some input reads before
    the configuration overwrites it (per component group: rgb and alpha are written
    separately), counting every input that feeds a non-DISCARD output. SPARE0's
    initial alpha is TEXTURE0's alpha, so reading it adds TEXTURE0 and sets
    ``spare0_alpha``. This is the syntactic view (what the interpreter requires); the
    GLSL compiler's :func:`~.dataflow.analyse` also drops reads whose results are dead or
    multiplied by a known zero, and only that narrower set is declared in a shader.
    """

    registers: frozenset[Register]
    spare0_alpha: bool


def usage_group(usage: Component) -> str:
    return "a" if usage is ALPHA else "rgb"  # BLUE belongs to the rgb group


def stage_reads(stage: GeneralStage) -> set[Key]:
    """(register, "rgb"|"a") pairs one stage reads (only inputs that reach an output)."""
    reads: set[Key] = set()
    for portion in (stage.rgb, stage.alpha):
        for variable in portion.needed_variables:
            inp = portion.input(variable)
            if inp.reg is not ZERO:
                reads.add((inp.reg, usage_group(inp.usage)))
        if portion.output.mux and portion.output.sum is not DISCARD:
            reads.add((SPARE0, "a"))
    return reads


def stage_writes(stage: GeneralStage) -> set[Key]:
    writes = {(reg, "rgb") for _, reg in stage.rgb.output.writes}
    return writes | {(reg, "a") for _, reg in stage.alpha.output.writes}


def final_reads(final: FinalCombiner) -> set[Key]:
    reads: set[Key] = set()
    for variable in final.needed_variables:
        inp = final.input(variable)
        if inp.reg is SPARE0_PLUS_SECONDARY_COLOR:
            reads |= {(SPARE0, "rgb"), (SECONDARY_COLOR, "rgb")}
        elif inp.reg not in (ZERO, E_TIMES_F):
            reads.add((inp.reg, usage_group(inp.usage)))
    return reads


def initial_reads(config: CombinerConfig) -> InitialReads:
    written: set[Key] = set()
    needed: set[Key] = set()
    for stage in config.stages:
        needed |= stage_reads(stage) - written
        written |= stage_writes(stage)
    needed |= final_reads(config.final) - written
    registers = {reg for reg, _ in needed}
    spare0_alpha = (SPARE0, "a") in needed
    if spare0_alpha:
        registers.add(TEXTURE0)
    return InitialReads(frozenset(registers), spare0_alpha)


def referenced_registers(config: CombinerConfig) -> frozenset[Register]:
    """Every register a configuration reads or writes anywhere (final-only ones excluded)."""
    regs: set[Register] = set()
    for stage in config.stages:
        regs |= {reg for reg, _ in stage_reads(stage) | stage_writes(stage)}
    regs |= {reg for reg, _ in final_reads(config.final)}
    return frozenset(regs - {ZERO})


def reads_color_sum(config: CombinerConfig) -> bool:
    """Whether the final combiner reads SPARE0_PLUS_SECONDARY_COLOR (the clamp matters)."""
    return any(inp.reg is SPARE0_PLUS_SECONDARY_COLOR for inp in config.final.inputs)
