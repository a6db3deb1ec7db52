"""Compiling a register-combiner configuration to a GLSL 330 core fragment shader.

Straight-line code a reader can hold next to the ``glCombinerInputNV`` calls: one
commented block per stage and portion, then the final combiner, with the semantics of
:mod:`.interpreter`. Only what live code reads is emitted or declared (:mod:`.dataflow`);
the interface with the vertex shaders is fixed (:func:`compile_glsl`).
"""

from __future__ import annotations

from .builder import CombinerSetup, as_config
from .config import CombinerConfig
from .dataflow import FinalFlow, Flow, PortionFlow, analyse, live_writes
from .mappings import MAPPINGS
from .precision import GLSL_HELPERS, check_precision
from .records import CombinerInput, FinalCombiner, PortionState
from .registers import (
    ALPHA,
    BLUE,
    CONSTANT_COLOR0,
    CONSTANT_COLOR1,
    CONSTANTS,
    E_TIMES_F,
    FOG,
    PRIMARY_COLOR,
    RGB,
    SECONDARY_COLOR,
    SPARE0,
    SPARE0_PLUS_SECONDARY_COLOR,
    SPARE1,
    TEXTURES,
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
from .shader_inputs import UNIFORMS, Targets, check_targets, shader_resources, stage_uniform

_LOCAL: dict[Register, str] = {
    CONSTANT_COLOR0: "const0", CONSTANT_COLOR1: "const1", FOG: "fog",
    PRIMARY_COLOR: "primary", SECONDARY_COLOR: "secondary", SPARE0: "spare0", SPARE1: "spare1",
    **{reg: f"tex{i}" for i, reg in enumerate(TEXTURES)},
}
"""The GLSL local that holds each register."""


# ---------------------------------------------------------------------- expressions


def _literal(x: float, vec3: bool = False) -> str:
    text = f"{x:.1f}" if x * 2 == int(x * 2) else repr(float(x))
    return f"vec3({text})" if vec3 else text


def _source(inp: CombinerInput, vec3: bool, specials: dict[Register, str],
            locals_: dict[Register, str] | None = None) -> str:
    if inp.reg in specials:
        return specials[inp.reg]
    local = (locals_ or _LOCAL).get(inp.reg) or _LOCAL[inp.reg]
    if vec3:
        return f"{local}.rgb" if inp.usage is RGB else f"vec3({local}.a)"
    return f"{local}.b" if inp.usage is BLUE else f"{local}.a"


def _describe_input(variable: Variable, inp: CombinerInput) -> str:
    usage = {RGB: "rgb", ALPHA: "a", BLUE: "b"}[inp.usage]
    reg = inp.reg.name if inp.reg in (ZERO, E_TIMES_F, SPARE0_PLUS_SECONDARY_COLOR) \
        else f"{inp.reg.name}.{usage}"
    return f"{variable.name} = {inp.mapping.name}({reg})"


# --------------------------------------------------------------------- code emitters


def _register_setup(config: CombinerConfig, flow: Flow, targets: tuple[str | None, ...],
                    geforce: bool) -> list[str]:
    inputs = flow.inputs
    order = list(Register)
    declared = sorted(inputs | live_writes(config, flow) | ({SPARE0} if flow.spare0_alpha
                                                             else set()), key=order.index)
    q = (lambda code: f"q8({code})") if geforce else (lambda code: code)
    lines = ["    // Registers entering the combiners"]
    for reg in declared:
        local, unit = _LOCAL[reg], reg.texture_unit
        if reg in (SPARE0, SPARE1):
            continue
        if reg not in inputs:
            lines.append(f"    vec4 {local} = vec4(0.0);  // {reg.name}: written before read")
        elif unit is not None:
            coords = "xy" if targets[unit] == "2d" else "xyz"
            sample = q(f"texture(u_texture{unit}, v_texcoord{unit}.{coords})")
            lines.append(f"    vec4 {local} = {sample};  // {reg.name}: unit {unit}, "
                         f"{targets[unit]}")
        elif reg in (PRIMARY_COLOR, SECONDARY_COLOR):
            name = "v_primary" if reg is PRIMARY_COLOR else "v_secondary"
            lines.append(f"    vec4 {local} = {q(name)};  // {reg.name}")
        elif reg is FOG:
            lines.append(f"    vec4 fog = {q('u_fog')};  // FOG: rgb colour, a factor")
        else:
            code = q(UNIFORMS[reg]) if geforce else f"clamp({UNIFORMS[reg]}, 0.0, 1.0)"
            lines.append(f"    vec4 {local} = {code};  // {reg.name}: clamped to [0, 1] "
                         "as when set")
    for stage, index in sorted(flow.stage_constants):
        name = stage_uniform(stage, index)
        code = q(name) if geforce else f"clamp({name}, 0.0, 1.0)"
        lines.append(f"    vec4 {_stage_local(stage, index)} = {code};  // stage {stage}'s own "
                     f"CONSTANT_COLOR{index} (per-stage constants)")
    if SPARE0 in declared:
        if flow.spare0_alpha:
            lines.append("    vec4 spare0 = vec4(0.0, 0.0, 0.0, tex0.a);  // SPARE0 alpha starts"
                         " as TEXTURE0 alpha")
        else:
            lines.append("    vec4 spare0 = vec4(0.0);  // SPARE0 (written before read)")
    if SPARE1 in declared:
        lines.append("    vec4 spare1 = vec4(0.0);  // SPARE1 (undefined in GL; zero here)")
    return lines


def _stage_local(stage: int, index: int) -> str:
    return f"s{stage}_const{index}"


def _shown_constants(flow: PortionFlow, writes: list[tuple[str, Register]],
                     mux: bool) -> list[Variable]:
    """Constant inputs of the products that the live outputs compute (for comments)."""
    products: set[str] = set()
    for name, _ in writes:
        if name != "sum":
            products.add(name)
        elif mux and flow.mux_picks_cd is not None:
            products.add("cd" if flow.mux_picks_cd else "ab")
        else:
            products |= {"ab", "cd"}
    pairs = [v for name in ("ab", "cd") if name in products
             and (flow.ab if name == "ab" else flow.cd) is None
             for v in ((A, B) if name == "ab" else (C, D))]
    return [v for v in pairs if flow.values[v] is not None]


def _portion_code(index: int, portion: Component, state: PortionState, flow: PortionFlow,
                  geforce: bool, per_stage: bool) -> tuple[list[str], list[str]]:
    """(computation lines, write lines) of one portion's live outputs."""
    locals_ = {reg: _stage_local(index, i) for i, reg in enumerate(CONSTANTS)} if per_stage \
        else None
    out = state.output
    writes = [(name, reg) for name, reg in out.writes if name in flow.live]
    if not writes:
        return [], []
    vec3 = portion is RGB
    kind, tag, comp = ("vec3", "rgb", ".rgb") if vec3 else ("float", "a", ".a")
    prefix = f"s{index}_{tag}_"
    ops = {"ab": "A·B" + (" (dot)" if out.ab_dot else ""),
           "cd": "C·D" + (" (dot)" if out.cd_dot else ""),
           "sum": "(spare0.a >= 0.5 ? C·D : A·B)" if out.mux else "A·B + C·D"}
    summary = "; ".join(f"{_LOCAL[reg]}{comp} = {ops[name]}" for name, reg in writes)
    if out.bias.value or out.scale.value != 1:
        x = "(x − ½)" if out.bias.value else "x"
        summary += f"; outputs {x}·{out.scale.value:g}"
    lines = [f"    // stage {index}, {portion.name} portion: {summary}"]
    variables, selector = flow.needed(out.mux)
    for variable in sorted(variables, key=lambda v: v.name):
        inp = state.input(variable)
        code = MAPPINGS[inp.mapping].glsl.format(x=_source(inp, vec3, {}, locals_))
        lines.append(f"    {kind} {prefix}{variable.name} = {code};"
                     f"  // {_describe_input(variable, inp)}")
    for variable in _shown_constants(flow, writes, out.mux):
        lines.append(f"    // {_describe_input(variable, state.input(variable))} = "
                     f"{_literal(flow.values[variable])} (constant)")

    def term(variable: Variable) -> str:
        value = flow.values[variable]
        return _literal(value, vec3) if value is not None else f"{prefix}{variable.name}"

    def product(name: str) -> str:
        value = flow.ab if name == "ab" else flow.cd
        if value is not None:
            return _literal(value, vec3)
        (x, y), dot = ((A, B), out.ab_dot) if name == "ab" else ((C, D), out.cd_dot)
        return f"vec3(dot({term(x)}, {term(y)}))" if dot else f"{term(x)} * {term(y)}"

    names = {name for name, _ in writes}
    if "sum" in names:
        if out.mux and flow.mux_picks_cd is not None:
            chosen = "cd" if flow.mux_picks_cd else "ab"
            names.add(chosen)
            sum_code = f"{prefix}{chosen.upper()}"
            note = f"  // MUX with a known selector: always {chosen.upper()}"
        else:
            names |= {"ab", "cd"}
            sum_code = (f"(spare0.a >= 0.5) ? {prefix}CD : {prefix}AB" if selector
                        else f"{prefix}AB + {prefix}CD")
            note = "  // MUX: pre-stage spare0.a" if selector else ""
    for name in ("ab", "cd"):
        if name in names:
            lines.append(f"    {kind} {prefix}{name.upper()} = {product(name)};")
    if "sum" in names:
        lines.append(f"    {kind} {prefix}SUM = {sum_code};{note}")
    code_writes = []
    for name, reg in writes:
        value = f"{prefix}{name.upper()}"
        if out.bias.value:
            value = f"({value} - 0.5)"
        if out.scale.value != 1:
            value = f"{value} * {_literal(out.scale.value)}"
        value = f"clamp({value}, -1.0, 1.0)"
        code_writes.append(f"    {_LOCAL[reg]}{comp} = {f'q9({value})' if geforce else value};")
    return lines, code_writes


def _final_code(final: FinalCombiner, flow: FinalFlow, geforce: bool) -> list[str]:
    lines = ["    // ---- final combiner: rgb = min(A·B + (1 − A)·C + D, 1), alpha = G ----"]
    specials: dict[Register, str] = {}
    if flow.uses_color_sum:  # read by a per-pixel variable, so the sum is per pixel too
        code = " + ".join(
            _literal(max(known, 0.0), True) if known is not None else f"max({local}.rgb, 0.0)"
            for known, local in zip(flow.color_sum_parts, ("spare0", "secondary"), strict=True)
        )
        code = f"clamp({code}, 0.0, 1.0)" if final.color_sum_clamp else code
        lines.append(f"    vec3 fin_sum = {code};  // SPARE0_PLUS_SECONDARY_COLOR")
        specials[SPARE0_PLUS_SECONDARY_COLOR] = "fin_sum"

    def term(variable: Variable) -> str:
        value = flow.values[variable]
        if value is not None:
            return _literal(value, variable is not G)
        return f"fin_{variable.name}"

    def declare(variable: Variable) -> None:
        inp = final.input(variable)
        code = MAPPINGS[inp.mapping].glsl.format(x=_source(inp, variable is not G, specials))
        lines.append(f"    {'float' if variable is G else 'vec3'} fin_{variable.name} = {code};"
                     f"  // {_describe_input(variable, inp)}")

    if flow.uses_ef:
        for variable in (E, F):
            if variable in flow.needed:
                declare(variable)
        lines.append(f"    vec3 fin_EF = {term(E)} * {term(F)};  // E_TIMES_F")
        specials[E_TIMES_F] = "fin_EF"
    for variable in (A, B, C, D, G):
        if variable in flow.needed:
            declare(variable)
    a, b, c, d = (flow.values[v] for v in (A, B, C, D))
    terms = []
    if a != 0.0 and b != 0.0:
        terms.append(f"{term(A)} * {term(B)}")
    if c != 0.0 and a != 1.0:
        one_minus_a = _literal(1.0 - a, True) if a is not None else "(1.0 - fin_A)"
        terms.append(f"{one_minus_a} * {term(C)}")
    if d != 0.0:
        terms.append(term(D))
    result = f"vec4(min({' + '.join(terms) or 'vec3(0.0)'}, 1.0), {term(G)})"
    lines.append(f"    frag_color = {f'q8({result})' if geforce else result};")
    return lines


def compile_glsl(
    config: CombinerConfig | CombinerSetup,
    texture_targets: Targets = (),
    *,
    precision: str = "float",
) -> str:
    """A GLSL 330 core fragment shader computing ``config``.

    Interface with the vertex shaders (fixed): ``in vec4 v_texcoord<i>`` (unit *i*'s
    coordinates: ``.xy`` for a ``"2d"`` unit, ``.xyz`` for ``"cube"``); ``in vec4
    v_primary``, ``v_secondary``; ``uniform sampler2D|samplerCube u_texture<i>``;
    ``uniform vec4 u_constant0, u_constant1`` and ``u_stage<i>_constant<j>`` (clamped to
    [0, 1] in the shader, as the extension clamps them when set), ``uniform vec4 u_fog``;
    ``out vec4 frag_color``.

    ``texture_targets`` gives each texture unit's target, ``"2d"``, ``"cube"`` or None;
    a unit the shader reads must have one. ``precision="geforce"`` adds the GeForce's
    quantisation (:mod:`bumpdemo.combiners.precision`).
    """
    config = as_config(config)
    geforce = check_precision(precision) == "geforce"
    flow = analyse(config, geforce)
    targets = check_targets(flow, texture_targets)
    resources = shader_resources(flow)
    head = [
        "#version 330 core",
        "// NV_register_combiners setup compiled by bumpdemo.combiners.glsl",
        f"// profile: {config.profile.name}; GL_NUM_GENERAL_COMBINERS_NV = {config.num_stages}"
        f"; precision: {precision}",
        "",
        *(f"in vec4 {name};" for name in resources.varyings),
    ]
    for name in resources.samplers:
        unit = int(name.removeprefix("u_texture"))
        head.append(f"uniform {'sampler2D' if targets[unit] == '2d' else 'samplerCube'} {name};")
    head += [f"uniform vec4 {name};" for name in resources.uniforms]
    head += ["out vec4 frag_color;", ""] + ([GLSL_HELPERS] if geforce else [])
    body = ["void main() {", *_register_setup(config, flow, targets, geforce)]
    for index, stage in enumerate(config.stages):
        code = [_portion_code(index, portion, stage.portion(portion), flow.portions[key], geforce,
                              config.per_stage_constants)
                for portion in (RGB, ALPHA) if (key := (index, portion)) in flow.portions]
        if any(lines for lines, _ in code):
            body += ["", f"    // ---- general combiner stage {index} (GL_COMBINER{index}_NV) ----"]
            body += [line for lines, _ in code for line in lines]
            body.append(f"    // stage {index} writes: both portions read the registers as they "
                        "were before the stage")
            body += [line for _, writes in code for line in writes]
    body += ["", *_final_code(config.final, flow.final, geforce), "}", ""]
    return "\n".join(head + body)
