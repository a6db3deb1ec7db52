"""Texture-shader state as period text: :func:`ts_source` (an nvparse ``!!TS1.0``
script), :func:`ts_gl_calls` (the C calls from GL's initial state) and
:func:`pipeline_c_source` (a C file setting up texture shaders and combiners). Printing
only; ``bumpdemo.readers`` reads each back to the same state.
"""

from __future__ import annotations

import re
from dataclasses import fields, replace

import numpy as np

from ..combiners.c_printer import gl_calls
from ..combiners.error import CombinerError
from ..combiners.registers import EXPAND_NORMAL
from .pipeline import Pipeline
from .state import INITIAL_STAGE, NUM_UNITS, Operation, StageState, TextureShaderState

Op = Operation
HEADER = "!!TS1.0"

#: The stage parameters each operation reads (the spec's per-operation sections).
_READS: dict[Operation, tuple[str, ...]] = {
    Op.CULL_FRAGMENT: ("cull_modes",),
    Op.OFFSET_TEXTURE_2D: ("previous_texture_input", "offset_texture_matrix"),
    Op.OFFSET_TEXTURE_RECTANGLE: ("previous_texture_input", "offset_texture_matrix"),
    Op.OFFSET_TEXTURE_2D_SCALE: ("previous_texture_input", "offset_texture_matrix",
                                 "offset_texture_scale", "offset_texture_bias"),
    Op.OFFSET_TEXTURE_RECTANGLE_SCALE: ("previous_texture_input", "offset_texture_matrix",
                                        "offset_texture_scale", "offset_texture_bias"),
    Op.DEPENDENT_AR_TEXTURE_2D: ("previous_texture_input",),
    Op.DEPENDENT_GB_TEXTURE_2D: ("previous_texture_input",),
    **{op: ("previous_texture_input", "rgba_unsigned_dot_product_mapping")
       for op in Op if op.name.startswith("DOT_PRODUCT")},
    Op.DOT_PRODUCT_CONST_EYE_REFLECT_CUBE_MAP: (
        "previous_texture_input", "rgba_unsigned_dot_product_mapping", "const_eye"),
}


def effective(state: TextureShaderState) -> TextureShaderState:
    """``state`` with every stage parameter its operation does not read at GL's initial
    value: what a TS1.0 script can say (nvparse sets only what an instruction uses)."""
    stages = []
    for stage in state.stages:
        used = _READS.get(stage.operation, ())
        stages.append(replace(INITIAL_STAGE, operation=stage.operation,
                              **{name: getattr(stage, name) for name in used}))
    return TextureShaderState(state.enabled, tuple(stages))


def _number(x: float) -> str:
    """A number nvparse's lexer reads back exactly: positional, no exponent."""
    text = np.format_float_positional(float(x), trim="-")
    return text if re.fullmatch(r"[+-]?[0-9]+(\.[0-9]*)?", text) else f"{float(x):.17f}"


_SIMPLE = {Op.NONE: "nop", Op.TEXTURE_1D: "texture_1d", Op.TEXTURE_2D: "texture_2d",
           Op.TEXTURE_RECTANGLE: "texture_rectangle", Op.TEXTURE_3D: "texture_3d",
           Op.TEXTURE_CUBE_MAP: "texture_cube_map", Op.PASS_THROUGH: "pass_through"}
_DEPENDENT = {Op.DEPENDENT_AR_TEXTURE_2D: "dependent_ar",
              Op.DEPENDENT_GB_TEXTURE_2D: "dependent_gb",
              Op.OFFSET_TEXTURE_2D: "offset_2d", Op.OFFSET_TEXTURE_2D_SCALE: "offset_2d_scale",
              Op.OFFSET_TEXTURE_RECTANGLE: "offset_rectangle",
              Op.OFFSET_TEXTURE_RECTANGLE_SCALE: "offset_rectangle_scale"}
DP = Op.DOT_PRODUCT
#: nvparse's dot-product groups: the operations they set, and the instruction stem.
_GROUPS: tuple[tuple[tuple[Operation, ...], str], ...] = (
    ((DP, DP, Op.DOT_PRODUCT_TEXTURE_CUBE_MAP), "dot_product_cube_map"),
    ((DP, DP, Op.DOT_PRODUCT_REFLECT_CUBE_MAP), "dot_product_reflect_cube_map_eye_from_qs"),
    ((DP, DP, Op.DOT_PRODUCT_CONST_EYE_REFLECT_CUBE_MAP),
     "dot_product_reflect_cube_map_const_eye"),
    ((DP, Op.DOT_PRODUCT_DIFFUSE_CUBE_MAP, Op.DOT_PRODUCT_REFLECT_CUBE_MAP),
     "dot_product_cube_map_and_reflect_cube_map_eye_from_qs"),
    ((DP, Op.DOT_PRODUCT_DIFFUSE_CUBE_MAP, Op.DOT_PRODUCT_CONST_EYE_REFLECT_CUBE_MAP),
     "dot_product_cube_map_and_reflect_cube_map_const_eye"),
    ((DP, Op.DOT_PRODUCT_TEXTURE_2D), "dot_product_2d"),
    ((DP, Op.DOT_PRODUCT_TEXTURE_RECTANGLE), "dot_product_rectangle"),
    ((DP, Op.DOT_PRODUCT_DEPTH_REPLACE), "dot_product_depth_replace"),
    ((DP,), "dot_product_2d"),  # a lone DOT_PRODUCT: a 2d group's first half
)


def _tex(unit: int, stage: StageState, first: int) -> str:
    previous = stage.previous_texture_input
    if not 0 <= previous < first or previous > 2:
        raise CombinerError(
            f"texture unit {unit} reads GL_TEXTURE{previous}_ARB; a TS1.0 instruction on "
            f"unit {unit} reads tex0..tex{min(first, 3) - 1} only (print it as C)")
    return f"tex{previous}"


def _instructions(state: TextureShaderState) -> list[str]:
    stages, lines, unit = state.stages, [], 0
    while unit < NUM_UNITS:
        stage = stages[unit]
        op = stage.operation
        if op in _SIMPLE:
            lines.append(f"{_SIMPLE[op]}();")
        elif op is Op.CULL_FRAGMENT:
            modes = ", ".join("LESS_THAN_ZERO" if m.name == "LESS" else "GEQUAL_TO_ZERO"
                              for m in stage.cull_modes)
            lines.append(f"cull_fragment({modes});")
        elif op in _DEPENDENT:
            args = [_tex(unit, stage, unit)]
            if op.name.startswith("OFFSET"):
                (a1, a2), (a3, a4) = stage.offset_texture_matrix
                args += [_number(v) for v in (a1, a2, a3, a4)]
            if op.name.endswith("SCALE"):
                args += [_number(stage.offset_texture_scale), _number(stage.offset_texture_bias)]
            lines.append(f"{_DEPENDENT[op]}({', '.join(args)});")
        else:
            ops = tuple(s.operation for s in stages[unit:])
            match = next(((group, stem) for group, stem in _GROUPS
                          if ops[:len(group)] == group), None)
            if match is None:
                raise CombinerError(
                    f"texture unit {unit} runs {op.gl_name} without the DOT_PRODUCT_NV "
                    "stages a TS1.0 group sets before it (print it as C)")
            group, stem = match
            size = 2 if len(group) == 1 else len(group)
            for position in range(len(group)):
                member = stages[unit + position]
                if member.operation is Op.DOT_PRODUCT_CONST_EYE_REFLECT_CUBE_MAP and \
                        tuple(member.const_eye) != (0.0, 0.0, 0.0):
                    raise CombinerError(
                        f"texture unit {unit + position}: GL_CONST_EYE_NV is "
                        f"{tuple(member.const_eye)}, but nvparse's const_eye instructions set "
                        "(0, 0, 0) (print it as C)")
                tex = _tex(unit + position, member, unit)
                if member.rgba_unsigned_dot_product_mapping is EXPAND_NORMAL:
                    tex = f"expand({tex})"
                if position == 0 and "const_eye" in stem:
                    tex += ", 0, 0, 0"
                lines.append(f"{stem}_{position + 1}of{size}({tex});")
            unit += len(group)
            continue
        unit += 1
    while lines and lines[-1] == "nop();":
        lines.pop()  # nvparse fills the units after the last instruction with nop()
    return lines or ["nop();"]


def ts_source(state: TextureShaderState) -> str:
    """``state`` as an nvparse ``!!TS1.0`` script: one instruction per unit (trailing
    ``nop()`` left out, as nvparse fills them in). What TS1.0 cannot say raises
    :class:`CombinerError` (DOT_PRODUCT_TEXTURE_3D, which nvparse's dot_product_3d_3of3
    never sets; a constant eye other than (0, 0, 0); a unit reading one a script cannot
    name). Parameters an operation does not read are not printed: reading the script back
    gives :func:`effective` of ``state`` (the enable aside: nvparse never sets it)."""
    if Op.DOT_PRODUCT_TEXTURE_3D in state.operations:
        unit = state.operations.index(Op.DOT_PRODUCT_TEXTURE_3D)
        raise CombinerError(f"texture unit {unit} runs GL_DOT_PRODUCT_TEXTURE_3D_NV, which no "
                            "TS1.0 instruction sets (nvparse's dot_product_3d_3of3 sets "
                            "GL_DOT_PRODUCT_TEXTURE_2D_NV); print it as C")
    enabled = "enabled" if state.enabled else "disabled"
    lines = [HEADER, f"// GL_TEXTURE_SHADER_NV is {enabled} by the program (nvparse never "
             "sets it)"]
    lines += _instructions(state)
    return "\n".join(lines) + "\n"


def _float(x: float) -> str:
    return repr(float(x)) + "f"


def ts_gl_calls(state: TextureShaderState) -> list[str]:
    """The C calls that set ``state`` up from GL's initial state: per unit whose stage
    differs, ``glActiveTextureARB`` and a ``glTexEnv*`` per changed parameter; then unit
    0 active again and ``glEnable(GL_TEXTURE_SHADER_NV)`` if enabled. The constant eye
    is one vector in GL: a state whose stages hold different eyes prints each unit's."""
    calls: list[str] = []
    env = "glTexEnvi(GL_TEXTURE_SHADER_NV, "
    eyes = {tuple(stage.const_eye) for stage in state.stages}
    one_eye = len(eyes) == 1  # as GL holds it: printed once, after the units
    for unit, stage in enumerate(state.stages):
        changed = [f.name for f in fields(StageState)
                   if getattr(stage, f.name) != getattr(INITIAL_STAGE, f.name)
                   and not (one_eye and f.name == "const_eye")]
        if not changed:
            continue
        calls.append(f"glActiveTextureARB(GL_TEXTURE{unit}_ARB);")
        for name in changed:
            if name == "operation":
                calls.append(f"{env}GL_SHADER_OPERATION_NV, {stage.operation.gl_name});")
            elif name == "cull_modes":
                modes = ", ".join(m.gl_name for m in stage.cull_modes)
                calls.append(f"glTexEnviv(GL_TEXTURE_SHADER_NV, GL_CULL_MODES_NV, "
                             f"(const GLint[4]){{{modes}}});")
            elif name == "rgba_unsigned_dot_product_mapping":
                calls.append(f"{env}GL_RGBA_UNSIGNED_DOT_PRODUCT_MAPPING_NV, "
                             f"{stage.rgba_unsigned_dot_product_mapping.gl_name});")
            elif name == "previous_texture_input":
                calls.append(f"{env}GL_PREVIOUS_TEXTURE_INPUT_NV, "
                             f"GL_TEXTURE{stage.previous_texture_input}_ARB);")
            elif name == "offset_texture_matrix":
                (a1, a2), (a3, a4) = stage.offset_texture_matrix
                values = ", ".join(_float(v) for v in (a1, a2, a3, a4))
                calls.append(f"glTexEnvfv(GL_TEXTURE_SHADER_NV, GL_OFFSET_TEXTURE_MATRIX_NV, "
                             f"(const GLfloat[4]){{{values}}});")
            elif name in ("offset_texture_scale", "offset_texture_bias"):
                pname = "SCALE" if name.endswith("scale") else "BIAS"
                calls.append(f"glTexEnvf(GL_TEXTURE_SHADER_NV, GL_OFFSET_TEXTURE_{pname}_NV, "
                             f"{_float(getattr(stage, name))});")
            elif name == "const_eye":
                values = ", ".join(_float(v) for v in stage.const_eye)
                calls.append(f"glTexEnvfv(GL_TEXTURE_SHADER_NV, GL_CONST_EYE_NV, "
                             f"(const GLfloat[3]){{{values}}});")
    if one_eye and eyes != {tuple(INITIAL_STAGE.const_eye)}:
        values = ", ".join(_float(v) for v in state.stages[0].const_eye)
        calls.append(f"glTexEnvfv(GL_TEXTURE_SHADER_NV, GL_CONST_EYE_NV, "
                     f"(const GLfloat[3]){{{values}}});")
    if calls:
        calls.append("glActiveTextureARB(GL_TEXTURE0_ARB);")
    if state.enabled:
        calls.append("glEnable(GL_TEXTURE_SHADER_NV);")
    return calls


def pipeline_c_source(pipeline: Pipeline, function: str = "setup_pipeline") -> str:
    """The pipeline as a complete C file: the GL headers and ``void function(void)`` making
    the texture-shader calls (:func:`ts_gl_calls`) and, when the pipeline has combiners,
    enabling them and making their calls (:func:`~bumpdemo.combiners.gl_calls`). It
    compiles against ``<GL/glext.h>``; ``bumpdemo.readers.read_pipeline_c`` reads it back
    to the same texture-shader state and combiner configuration."""
    if not re.fullmatch(r"[A-Za-z_]\w*", function):
        raise CombinerError(f"function {function[:40]!r} is not a C name")
    lines = ["/* Texture-shader and register-combiner setup, written by bumpdemo: every call "
             "from GL's initial state. */",
             "#define GL_GLEXT_PROTOTYPES", "#include <GL/gl.h>", "#include <GL/glext.h>", "",
             f"void {function}(void)", "{"]
    lines += [f"    {call}" for call in ts_gl_calls(pipeline.texture_shaders)]
    if pipeline.combiners is not None:
        lines.append("    glEnable(GL_REGISTER_COMBINERS_NV);")
        lines += [f"    {call}" for call in gl_calls(pipeline.combiners)]
    lines += ["}", ""]
    return "\n".join(lines)
