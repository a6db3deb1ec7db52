"""A combiner configuration as an nvparse ``!!RC1.0`` script: :func:`rc_source` writes
nvparse's productions only, and refuses the few setups its grammar cannot say. Printing
only; reading RC1.0 is :mod:`bumpdemo.readers`' part.
"""

from __future__ import annotations

from decimal import Decimal

from .config import CombinerConfig
from .error import CombinerError
from .mappings import MAPPINGS
from .reads import reads_color_sum, stage_reads
from .records import CombinerInput, PortionState
from .registers import (
    ALPHA,
    BLUE,
    CONSTANTS,
    DISCARD,
    E_TIMES_F,
    FINAL_VARIABLES,
    RGB,
    SPARE0_PLUS_SECONDARY_COLOR,
    TEXTURES,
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

RC_NAMES: dict[Register, str] = {
    Register.ZERO: "zero", Register.CONSTANT_COLOR0: "const0",
    Register.CONSTANT_COLOR1: "const1", Register.FOG: "fog", Register.PRIMARY_COLOR: "col0",
    Register.SECONDARY_COLOR: "col1", **{reg: f"tex{i}" for i, reg in enumerate(TEXTURES)},
    Register.SPARE0: "spare0", Register.SPARE1: "spare1", Register.DISCARD: "discard",
    Register.E_TIMES_F: "final_product", Register.SPARE0_PLUS_SECONDARY_COLOR: "color_sum",
}
"""Each register's RC1.0 name."""
_MASK_NAMES = {RGB: "rgb", ALPHA: "a", BLUE: "b"}
HEADER = "!!RC1.0"


def _reg_text(inp: CombinerInput, default_usage: Component) -> str:
    name = RC_NAMES[inp.reg]
    return name if inp.usage is default_usage else f"{name}.{_MASK_NAMES[inp.usage]}"


def _general_input(inp: CombinerInput, portion: Component) -> str:
    return MAPPINGS[inp.mapping].rc.format(x=_reg_text(inp, RGB if portion is RGB else ALPHA))


def _final_input(inp: CombinerInput, variable: Variable) -> str:
    text = _reg_text(inp, ALPHA if variable is G else RGB)
    return f"unsigned_invert({text})" if inp.mapping is Mapping.UNSIGNED_INVERT else text


def _number(x: float) -> str:
    """A float as nvparse's lexer reads it: digits and a point, never an exponent."""
    text = repr(float(x))
    if "e" in text or "E" in text:
        text = format(Decimal(text), "f")
    return text.removesuffix(".0")


def _color(rgba: tuple[float, ...]) -> str:
    return "(" + ", ".join(_number(x) for x in rgba) + ")"


def _portion_lines(state: PortionState, portion: Component) -> list[str]:
    out = state.output
    suffix = "" if portion is RGB else ".a"

    def dest(reg: Register) -> str:
        return "discard" if reg is DISCARD else RC_NAMES[reg] + suffix

    def product(x: Variable, y: Variable, dot: bool) -> str:
        op = "." if dot else "*"
        return f"{_general_input(state.input(x), portion)} {op} " \
               f"{_general_input(state.input(y), portion)}"

    lines = []
    show_cd = state.needs_cd or out.cd_dot or out.mux
    if state.needs_ab or show_cd or out.ab_dot:
        lines.append(f"{dest(out.ab)} = {product(A, B, out.ab_dot)};")
    if show_cd:
        lines.append(f"{dest(out.cd)} = {product(C, D, out.cd_dot)};")
    if out.sum is not DISCARD or out.mux:
        lines.append(f"{dest(out.sum)} = {'mux' if out.mux else 'sum'}();")
    scale = f"scale_by_{out.scale.name.removeprefix('BY_').lower()}"
    if out.bias is Bias.BY_NEGATIVE_ONE_HALF:  # nvparse takes one bias/scale per portion
        lines.append("bias_by_negative_one_half_scale_by_two();" if out.scale is Scale.BY_TWO
                     else "bias_by_negative_one_half();")
    elif out.scale is not Scale.NONE:
        lines.append(f"{scale}();")
    if lines and not any("=" in line for line in lines):  # a bias/scale needs a function
        lines.insert(0, "discard = zero;")
    return lines


def _check_expressible(config: CombinerConfig) -> None:
    """Refuse what nvparse's grammar cannot say (GL takes it, nvparse never makes it)."""
    for index, stage in enumerate(config.stages):
        for portion in (RGB, ALPHA):
            out = stage.portion(portion).output
            if out.mux and (out.ab_dot or out.cd_dot):
                raise CombinerError(
                    f"general combiner stage {index}, {portion.name} portion: a dot product "
                    "with the mux flag set has no RC1.0 form (nvparse sets it only with two "
                    "products and mux())")
    final = config.final
    if final.input(A).reg is SPARE0_PLUS_SECONDARY_COLOR:
        raise CombinerError("final combiner: SPARE0_PLUS_SECONDARY_COLOR in variable A has no "
                            "RC1.0 form (nvparse moves the colour sum off A)")
    for variable in (E, F):
        if variable in final.needed_variables and \
                final.input(variable).reg is SPARE0_PLUS_SECONDARY_COLOR:
            raise CombinerError(f"final combiner: SPARE0_PLUS_SECONDARY_COLOR in variable "
                                f"{variable.name} has no RC1.0 form (nvparse refuses it in "
                                "final_product)")


def rc_source(config: CombinerConfig) -> str:
    """``config`` as an nvparse ``!!RC1.0`` script; :func:`~bumpdemo.readers.parse_rc`
    reads it back.

    Raises :class:`CombinerError` for the few setups GL takes that nvparse's grammar has
    no form for (a dot product with the mux flag, the colour sum in A, E or F)."""
    _check_expressible(config)
    lines = [HEADER]
    used = {inp.reg for inp in config.final.inputs}  # the global constants' readers
    if not config.per_stage_constants:
        used |= {reg for stage in config.stages for reg, _ in stage_reads(stage)}
    for index, reg in enumerate(CONSTANTS):
        color = config.constant_color(index)
        if any(color) or reg in used:
            lines.append(f"{RC_NAMES[reg]} = {_color(color)};")
    # nvparse gives a stage the global constant it does not set itself: a stage's own is
    # written where it differs (and one at least, which turns per-stage constants on).
    local = [[j for j in (0, 1) if stage.constants[j] != config.constant_color(j)]
             for stage in config.stages] if config.per_stage_constants else []
    if local and not any(local):
        local[0] = [0]
    for index, stage in enumerate(config.stages):
        lines.append(f"{{  // general combiner stage {index}")
        for j in local[index] if local else ():
            lines.append(f"    {RC_NAMES[CONSTANTS[j]]} = {_color(stage.constants[j])};")
        written = False
        for portion, name in ((RGB, "rgb"), (ALPHA, "alpha")):
            body = _portion_lines(stage.portion(portion), portion)
            if body or (portion is ALPHA and not written):  # a stage has a portion
                body = body or ["discard = zero;"]
                written = True
                lines += [f"    {name} {{", *(f"        {line}" for line in body), "    }"]
        lines.append("}")
    final = config.final
    fin = {v: _final_input(final.input(v), v) for v in FINAL_VARIABLES}
    default = {v: CombinerInput(usage=ALPHA if v is G else RGB) for v in FINAL_VARIABLES}
    if final.input(E) != default[E] or final.input(F) != default[F] or \
            any(final.input(v).reg is E_TIMES_F for v in (A, B, C, D)):
        lines.append(f"final_product = {fin[E]} * {fin[F]};")
    if final.color_sum_clamp and reads_color_sum(config):
        lines.append("clamp_color_sum();")
    is_default = {v: final.input(v) == default[v] for v in (A, B, C, D)}
    if is_default[A] and is_default[B] and is_default[C]:
        rgb = fin[D]
    else:
        first = f"{fin[A]} * {fin[B]}" if is_default[C] else \
            f"lerp({fin[A]}, {fin[B]}, {fin[C]})"
        rgb = first if is_default[D] else f"{first} + {fin[D]}"
    lines += [f"out.rgb = {rgb};", f"out.a = {fin[G]};"]
    return "\n".join(lines) + "\n"
