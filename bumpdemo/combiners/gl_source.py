"""A configuration printed back as the C calls that set it up on the real card.

The article lists its register-combiner setups as ``glCombinerParameteriNV``,
``glCombinerParameterfvNV``, ``glCombinerInputNV``, ``glCombinerOutputNV`` and
``glFinalCombinerInputNV`` calls; :func:`gl_calls` writes any configuration that
way, starting from GL's initial state, so that a setup can be compared with the
article line by line (``bumpdemo.techniques.dot3.program.describe`` prints whole passes).
"""

from __future__ import annotations

from collections.abc import Sequence

from .config import CombinerConfig
from .reads import initial_reads, referenced_registers, stage_reads
from .registers import (
    ALPHA,
    CONSTANTS,
    FINAL_VARIABLES,
    RGB,
    SPARE0_PLUS_SECONDARY_COLOR,
)


def _gl_bool(flag: bool) -> str:
    return "GL_TRUE" if flag else "GL_FALSE"


def _color(rgba: Sequence[float]) -> str:
    return "{" + ", ".join(f"{x:g}f" for x in rgba) + "}"


def gl_calls(
    config: CombinerConfig, constant_names: Sequence[str | None] = (None, None)
) -> list[str]:
    """The configuration as the C calls that set it up on the real card.

    Prints every call needed from GL's initial state: the stage count, used or
    non-zero constant colours (by name if ``constant_names`` gives one), per-stage
    constants, the colour-sum clamp where it is read, the inputs of every variable that
    reaches an output, both portions' outputs for every stage (GL's initial outputs are
    not all DISCARD), and all seven final combiner inputs. :func:`~.c_source.parse_c`
    reads it back to the same configuration.
    """
    calls = [f"glCombinerParameteriNV(GL_NUM_GENERAL_COMBINERS_NV, {config.num_stages});"]
    used = referenced_registers(config) | initial_reads(config).registers
    for index, reg in enumerate(CONSTANTS):
        if reg in used or any(config.constant_color(index)):
            name = constant_names[index] or _color(config.constant_color(index))
            calls.append(f"glCombinerParameterfvNV({reg.gl_name}, {name});")
    if config.per_stage_constants:
        calls.append("glEnable(GL_PER_STAGE_CONSTANTS_NV);")
        for stage_index, stage in enumerate(config.stages):
            reads = {reg for reg, _ in stage_reads(stage)}
            for reg, color in zip(CONSTANTS, stage.constants, strict=True):
                if reg in reads or any(color):
                    calls.append(f"glCombinerStageParameterfvNV(GL_COMBINER{stage_index}_NV, "
                                 f"{reg.gl_name}, {_color(color)});")
    if any(inp.reg is SPARE0_PLUS_SECONDARY_COLOR for inp in config.final.inputs):
        calls.append(
            f"glCombinerParameteriNV(GL_COLOR_SUM_CLAMP_NV, "
            f"{_gl_bool(config.final.color_sum_clamp)});"
        )
    for index, stage in enumerate(config.stages):
        for portion in (RGB, ALPHA):
            state = stage.portion(portion)
            for variable in state.needed_variables:
                inp = state.input(variable)
                calls.append(
                    f"glCombinerInputNV(GL_COMBINER{index}_NV, {portion.gl_name}, "
                    f"{variable.gl_name}, {inp.reg.gl_name}, {inp.mapping.gl_name}, "
                    f"{inp.usage.gl_name});"
                )
            out = state.output
            calls.append(
                f"glCombinerOutputNV(GL_COMBINER{index}_NV, {portion.gl_name}, "
                f"{out.ab.gl_name}, {out.cd.gl_name}, {out.sum.gl_name}, {out.scale.gl_name}, "
                f"{out.bias.gl_name}, {_gl_bool(out.ab_dot)}, {_gl_bool(out.cd_dot)}, "
                f"{_gl_bool(out.mux)});"
            )
    for variable, inp in zip(FINAL_VARIABLES, config.final.inputs, strict=True):
        calls.append(
            f"glFinalCombinerInputNV({variable.gl_name}, {inp.reg.gl_name}, "
            f"{inp.mapping.gl_name}, {inp.usage.gl_name});"
        )
    return calls
