"""A combiner configuration as C: :func:`gl_calls` (the calls from GL's initial state)
and :func:`c_source` (a complete C file). Printing only; reading C is
:mod:`bumpdemo.readers`' part, and ``parse_c(c_source(cfg), profile=cfg.profile) == cfg``.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Sequence

from ..errors import clip
from .config import CombinerConfig
from .error import CArgumentError
from .reads import initial_reads, referenced_registers, stage_reads
from .records import RGBA
from .registers import (
    ALPHA,
    CONSTANTS,
    FINAL_VARIABLES,
    RGB,
    SPARE0_PLUS_SECONDARY_COLOR,
)


def _float(x: float) -> str:
    """A C float literal that reads back as ``x``: ``1.0f``, ``0.12f``, ``1e-05f``."""
    return repr(float(x)) + "f"


def _initialiser(rgba: Sequence[float]) -> str:
    return "{" + ", ".join(_float(x) for x in rgba) + "}"


def _gl_bool(flag: bool) -> str:
    return "GL_TRUE" if flag else "GL_FALSE"


def _calls(config: CombinerConfig, color: Callable[[str, RGBA], str]) -> list[str]:
    """The calls from GL's initial state; ``color(key, rgba)`` spells a colour argument."""
    calls = [f"glCombinerParameteriNV(GL_NUM_GENERAL_COMBINERS_NV, {config.num_stages});"]
    used = referenced_registers(config) | initial_reads(config).registers
    for index, reg in enumerate(CONSTANTS):
        rgba = config.constant_color(index)
        if reg in used or any(rgba):
            calls.append(f"glCombinerParameterfvNV({reg.gl_name}, "
                         f"{color(f'constant_color{index}', rgba)});")
    if config.per_stage_constants:
        calls.append("glEnable(GL_PER_STAGE_CONSTANTS_NV);")
        for stage_index, stage in enumerate(config.stages):
            reads = {reg for reg, _ in stage_reads(stage)}
            for j, (reg, rgba) in enumerate(zip(CONSTANTS, stage.constants, strict=True)):
                if reg in reads or any(rgba):
                    arg = color(f"stage{stage_index}_constant{j}", rgba)
                    calls.append(f"glCombinerStageParameterfvNV(GL_COMBINER{stage_index}_NV, "
                                 f"{reg.gl_name}, {arg});")
    if any(inp.reg is SPARE0_PLUS_SECONDARY_COLOR for inp in config.final.inputs):
        calls.append(f"glCombinerParameteriNV(GL_COLOR_SUM_CLAMP_NV, "
                     f"{_gl_bool(config.final.color_sum_clamp)});")
    for index, stage in enumerate(config.stages):
        for portion in (RGB, ALPHA):
            state = stage.portion(portion)
            for variable in state.needed_variables:
                inp = state.input(variable)
                calls.append(
                    f"glCombinerInputNV(GL_COMBINER{index}_NV, {portion.gl_name}, "
                    f"{variable.gl_name}, {inp.reg.gl_name}, {inp.mapping.gl_name}, "
                    f"{inp.usage.gl_name});")
            out = state.output
            calls.append(
                f"glCombinerOutputNV(GL_COMBINER{index}_NV, {portion.gl_name}, "
                f"{out.ab.gl_name}, {out.cd.gl_name}, {out.sum.gl_name}, {out.scale.gl_name}, "
                f"{out.bias.gl_name}, {_gl_bool(out.ab_dot)}, {_gl_bool(out.cd_dot)}, "
                f"{_gl_bool(out.mux)});")
    for variable, inp in zip(FINAL_VARIABLES, config.final.inputs, strict=True):
        calls.append(f"glFinalCombinerInputNV({variable.gl_name}, {inp.reg.gl_name}, "
                     f"{inp.mapping.gl_name}, {inp.usage.gl_name});")
    return calls


def gl_calls(config: CombinerConfig,
             constant_names: Sequence[str | None] = (None, None)) -> list[str]:
    """The configuration as the C calls that set it up from GL's initial state.

    Prints every call needed: the stage count, used or non-zero constant colours (by
    name if ``constant_names`` gives one, else as a compound literal
    ``(const GLfloat[4]){…}``), per-stage constants, the colour-sum clamp where it is
    read, the inputs of every variable that reaches an output, both portions' outputs
    for every stage (GL's initial outputs are not all DISCARD), and all seven final
    combiner inputs. Each line is valid C; :func:`~bumpdemo.readers.parse_c` reads them
    back to the same configuration, and :func:`c_source` wraps them into a complete
    function.
    """
    def color(key: str, rgba: RGBA) -> str:
        if key.startswith("constant_color") and constant_names[int(key[-1])]:
            return str(constant_names[int(key[-1])])
        return f"(const GLfloat[4]){_initialiser(rgba)}"

    return _calls(config, color)


def c_source(config: CombinerConfig, function: str = "setup_combiners",
             constant_names: Sequence[str | None] = (None, None)) -> str:
    """The configuration as a complete C file: the GL headers, each colour as a named
    ``static const GLfloat name[4]`` array, and ``void function(void)`` enabling the
    combiners and making every call from GL's initial state. It compiles against
    ``<GL/glext.h>``, and :func:`~bumpdemo.readers.parse_c` reads it back to the same
    configuration."""
    if not re.fullmatch(r"[A-Za-z_]\w*", function):
        raise CArgumentError(f"function {clip(repr(function), 40)} is not a C name")
    arrays: list[str] = []

    def color(key: str, rgba: RGBA) -> str:
        name = key
        if key.startswith("constant_color") and constant_names[int(key[-1])]:
            name = str(constant_names[int(key[-1])])
        arrays.append(f"static const GLfloat {name}[4] = {_initialiser(rgba)};")
        return name

    calls = _calls(config, color)
    lines = [f"/* Register-combiner setup for {config.profile.name}, written by bumpdemo: "
             "every call from GL's initial state. */",
             "#define GL_GLEXT_PROTOTYPES", "#include <GL/gl.h>", "#include <GL/glext.h>", ""]
    lines += arrays + ([""] if arrays else [])
    lines += [f"void {function}(void)", "{", "    glEnable(GL_REGISTER_COMBINERS_NV);"]
    lines += [f"    {call}" for call in calls]
    lines += ["}", ""]
    return "\n".join(lines)
