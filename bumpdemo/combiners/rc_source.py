"""nvparse ``!!RC1.0`` scripts: :func:`parse_rc` reads one, :func:`rc_source` writes one.

RC1.0 was nvparse's little language for register combiners: constants, one ``{ … }``
block per general stage with ``rgb { … }`` and ``alpha { … }`` portions, then the
final combiner as ``out.rgb = …; out.a = …;``. This reader is our own, written from
the language as scripts used it; every error names its line and column. The grammar
covered is in docs/combiners.md.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass, replace

from .builder import CombinerSetup
from .config import CombinerConfig
from .mappings import MAPPINGS
from .profiles import GEFORCE3, HardwareProfile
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
from .validation import CombinerError

RC_NAMES: dict[Register, str] = {
    Register.ZERO: "zero", Register.CONSTANT_COLOR0: "const0",
    Register.CONSTANT_COLOR1: "const1", Register.FOG: "fog", Register.PRIMARY_COLOR: "col0",
    Register.SECONDARY_COLOR: "col1", **{reg: f"tex{i}" for i, reg in enumerate(TEXTURES)},
    Register.SPARE0: "spare0", Register.SPARE1: "spare1", Register.DISCARD: "discard",
    Register.E_TIMES_F: "final_product", Register.SPARE0_PLUS_SECONDARY_COLOR: "color_sum",
}
"""Each register's RC1.0 name."""
_REGISTERS = {name: reg for reg, name in RC_NAMES.items()}
_MASKS = {"rgb": RGB, "a": ALPHA, "b": BLUE}
_MASK_NAMES = {RGB: "rgb", ALPHA: "a", BLUE: "b"}
_FUNCTIONS = {"unsigned": Mapping.UNSIGNED_IDENTITY, "unsigned_invert": Mapping.UNSIGNED_INVERT,
              "expand": Mapping.EXPAND_NORMAL, "half_bias": Mapping.HALF_BIAS_NORMAL}
_NEGATED = {Mapping.EXPAND_NORMAL: Mapping.EXPAND_NEGATE,
            Mapping.HALF_BIAS_NORMAL: Mapping.HALF_BIAS_NEGATE,
            Mapping.SIGNED_IDENTITY: Mapping.SIGNED_NEGATE}
_SCALES = {"scale_by_two": Scale.BY_TWO, "scale_by_four": Scale.BY_FOUR,
           "scale_by_one_half": Scale.BY_ONE_HALF}
HEADER = "!!RC1.0"


class RCSourceError(CombinerError):
    """An RC1.0 script that cannot be read (names line and column)."""


# ----------------------------------------------------------------------- printing


def _reg_text(inp: CombinerInput, default_usage: Component) -> str:
    name = RC_NAMES[inp.reg]
    return name if inp.usage is default_usage else f"{name}.{_MASK_NAMES[inp.usage]}"


def _general_input(inp: CombinerInput, portion: Component) -> str:
    return MAPPINGS[inp.mapping].rc.format(x=_reg_text(inp, RGB if portion is RGB else ALPHA))


def _final_input(inp: CombinerInput, variable: Variable) -> str:
    text = _reg_text(inp, ALPHA if variable is G else RGB)
    return f"unsigned_invert({text})" if inp.mapping is Mapping.UNSIGNED_INVERT else text


def _color(rgba: tuple[float, ...]) -> str:
    return "(" + ", ".join(f"{x:g}" for x in rgba) + ")"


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
    if out.bias is Bias.BY_NEGATIVE_ONE_HALF:
        lines.append("bias_by_negative_one_half();")
    if out.scale is not Scale.NONE:
        lines.append(f"scale_by_{out.scale.name.removeprefix('BY_').lower()}();")
    return lines


def rc_source(config: CombinerConfig) -> str:
    """``config`` as an nvparse ``!!RC1.0`` script; :func:`parse_rc` reads it back."""
    lines = [HEADER]
    used = {inp.reg for inp in config.final.inputs}  # the global constants' readers
    if not config.per_stage_constants:
        used |= {reg for stage in config.stages for reg, _ in stage_reads(stage)}
    for index, reg in enumerate(CONSTANTS):
        color = config.constant_color(index)
        if any(color) or reg in used:
            lines.append(f"{RC_NAMES[reg]} = {_color(color)};")
    for index, stage in enumerate(config.stages):
        lines.append(f"{{  // general combiner stage {index}")
        if config.per_stage_constants:
            reads = {reg for reg, _ in stage_reads(stage)}
            for j, (reg, color) in enumerate(zip(CONSTANTS, stage.constants, strict=True)):
                if reg in reads or any(color) or (index == 0 and j == 0):
                    lines.append(f"    {RC_NAMES[reg]} = {_color(color)};")
        for portion, name in ((RGB, "rgb"), (ALPHA, "alpha")):
            body = _portion_lines(stage.portion(portion), portion)
            if body:
                lines += [f"    {name} {{", *(f"        {line}" for line in body), "    }"]
        lines.append("}")
    final = config.final
    fin = {v: _final_input(final.input(v), v) for v in FINAL_VARIABLES}
    default = {v: CombinerInput(usage=ALPHA if v is G else RGB) for v in FINAL_VARIABLES}
    if final.input(E) != default[E] or final.input(F) != default[F]:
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


# ------------------------------------------------------------------------ reading

_TOKEN = re.compile(r"""
    (?P<space>\s+|//[^\n]*|\#[^\n]*|/\*.*?\*/)
  | (?P<header>!!RC1\.0)
  | (?P<number>(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)
  | (?P<name>[A-Za-z_]\w*)
  | (?P<punct>[=;(){},*+.\-])
""", re.S | re.X)


@dataclass(frozen=True)
class Token:
    kind: str
    text: str
    line: int
    column: int


def tokens(text: str) -> list[Token]:
    result: list[Token] = []
    pos, line, line_start = 0, 1, 0
    while pos < len(text):
        match = _TOKEN.match(text, pos)
        if match is None:
            raise RCSourceError(f"line {line}, column {pos - line_start + 1}: unexpected "
                                f"character {text[pos]!r}")
        kind = match.lastgroup or ""
        if kind != "space":
            result.append(Token(kind, match.group(), line, pos - line_start + 1))
        newlines = match.group().count("\n")
        if newlines:
            line += newlines
            line_start = match.start() + match.group().rindex("\n") + 1
        pos = match.end()
    result.append(Token("end", "end of script", line, pos - line_start + 1))
    return result


@dataclass
class _Input:
    reg: Register
    usage: Component | None  # None: no mask written
    mapping: Mapping | None  # None: no function written
    negated: bool
    token: Token


class _Reader:
    def __init__(self, text: str, profile: HardwareProfile) -> None:
        self.tokens = tokens(text)
        self.pos = 0
        self.setup = CombinerSetup(profile)
        self.stage = -1
        self.clamp = False

    # ---- tokens
    @property
    def here(self) -> Token:
        return self.tokens[self.pos]

    def fail(self, message: str, token: Token | None = None) -> None:
        token = token or self.here
        raise RCSourceError(f"line {token.line}, column {token.column}: {message}")

    def take(self, *expected: str) -> Token:
        token = self.here
        if expected and token.text not in expected:
            wanted = " or ".join(repr(e) for e in expected)
            self.fail(f"expected {wanted}, found {token.text!r}")
        self.pos += 1
        return token

    def at(self, *texts: str) -> bool:
        return self.here.text in texts

    def semantic(self, token: Token, action: Callable[[], object]) -> None:
        """Run a builder call; its CombinerError gets the token's position."""
        try:
            action()
        except RCSourceError:
            raise
        except CombinerError as exc:
            self.fail(str(exc), token)

    # ---- grammar
    def program(self) -> CombinerConfig:
        if self.here.kind != "header":
            self.fail(f"an RC1.0 script starts with {HEADER}")
        self.take()
        while self.at("const0", "const1"):
            self.constant(per_stage=False)
        while self.at("{"):
            self.general_stage()
        while self.here.kind != "end":
            self.final_statement()
        count = max(1, self.stage + 1)
        self.semantic(self.here, lambda: self.setup.num_general_combiners(count))
        try:
            config = self.setup.build()
        except CombinerError as exc:
            self.fail(str(exc))
        if not self.clamp and reads_color_sum(config):
            config = replace(config, final=replace(config.final, color_sum_clamp=False))
        return config

    def number(self) -> float:
        sign = -1.0 if self.at("-") and self.take() else 1.0
        token = self.here
        if token.kind != "number":
            self.fail(f"expected a number, found {token.text!r}")
        self.take()
        return sign * float(token.text)

    def constant(self, per_stage: bool) -> None:
        name = self.take()
        self.take("=")
        self.take("(")
        values = [self.number()]
        while self.at(","):
            self.take()
            values.append(self.number())
        self.take(")")
        self.take(";")
        index = int(name.text[-1])
        if len(values) != 4:
            self.fail(f"{name.text} needs 4 values (r, g, b, a), got {len(values)}", name)
        if per_stage:
            stage = self.stage
            self.semantic(name, lambda: (self.setup.per_stage_constants(True),
                                         self.setup.stage_constant(stage, index, values)))
        else:
            self.semantic(name, lambda: self.setup.constant_color(index, values))

    def general_stage(self) -> None:
        brace = self.take("{")
        self.stage += 1
        self.semantic(brace, lambda: self.setup.num_general_combiners(self.stage + 1))
        seen: set[str] = set()
        while not self.at("}"):
            if self.at("const0", "const1"):
                self.constant(per_stage=True)
            elif self.at("rgb", "alpha"):
                token = self.take()
                if token.text in seen:
                    self.fail(f"a second {token.text} portion in this stage", token)
                seen.add(token.text)
                self.portion(RGB if token.text == "rgb" else ALPHA, token)
            else:
                self.fail(f"expected rgb {{…}}, alpha {{…}}, const0/const1 or '}}', found "
                          f"{self.here.text!r}")
        self.take("}")

    def register(self, final: bool) -> tuple[Register, Component | None, Token]:
        token = self.here
        if token.kind != "name" or token.text not in _REGISTERS:
            self.fail(f"expected a register (tex0-tex3, col0, col1, spare0, spare1, const0, "
                      f"const1, fog, zero), found {token.text!r}")
        self.take()
        reg = _REGISTERS[token.text]
        if reg in (E_TIMES_F, SPARE0_PLUS_SECONDARY_COLOR) and not final:
            self.fail(f"{token.text} exists only in the final combiner", token)
        usage = None
        if self.at(".") and self.tokens[self.pos + 1].text in _MASKS:
            self.take()
            usage = _MASKS[self.take().text]
        return reg, usage, token

    def input(self, final: bool) -> _Input:
        start = self.here
        negated = bool(self.at("-") and self.take())
        mapping = None
        if self.here.text in _FUNCTIONS:
            mapping = _FUNCTIONS[self.take().text]
            self.take("(")
            reg, usage, _ = self.register(final)
            self.take(")")
        else:
            reg, usage, _ = self.register(final)
        return _Input(reg, usage, mapping, negated, start)

    def general_mapping(self, inp: _Input) -> Mapping:
        mapping = inp.mapping or Mapping.SIGNED_IDENTITY
        if inp.negated:
            if mapping not in _NEGATED:
                self.fail(f"{mapping.name.lower()}() cannot be negated", inp.token)
            mapping = _NEGATED[mapping]
        return mapping

    def usage(self, inp: _Input, default: Component) -> Component:
        return inp.usage or default

    def portion(self, portion: Component, keyword: Token) -> None:
        self.take("{")
        products: list[tuple[Register, _Input, _Input, bool, Token]] = []
        sum_out: Register = DISCARD
        mux = False
        scale, bias = Scale.NONE, Bias.NONE
        done_sum = False
        while not self.at("}"):
            token = self.here
            if token.text in _SCALES or token.text == "bias_by_negative_one_half":
                self.take()
                self.take("(")
                self.take(")")
                self.take(";")
                if token.text == "bias_by_negative_one_half":
                    bias = Bias.BY_NEGATIVE_ONE_HALF
                elif scale is not Scale.NONE:
                    self.fail("a second output scale in this portion", token)
                else:
                    scale = _SCALES[token.text]
                continue
            dest = self.destination(portion)
            self.take("=")
            if self.at("sum", "mux"):
                which = self.take()
                self.take("(")
                self.take(")")
                self.take(";")
                if done_sum:
                    self.fail("a second sum()/mux() in this portion", which)
                if len(products) != 2:
                    self.fail(f"{which.text}() needs two products before it (A·B, then C·D)",
                              which)
                sum_out, mux, done_sum = dest, which.text == "mux", True
                continue
            if done_sum or len(products) == 2:
                self.fail("a portion has two products (A·B, C·D) and then sum() or mux()",
                          token)
            x = self.input(final=False)
            op = self.take("*", ".")
            y = self.input(final=False)
            self.take(";")
            products.append((dest, x, y, op.text == ".", token))
        self.take("}")
        default = RGB if portion is RGB else ALPHA
        stage = self.stage
        outputs = {"ab": DISCARD, "cd": DISCARD}
        dots = {"ab": False, "cd": False}
        for (dest, x, y, dot, _token), name, (vx, vy) in zip(
                products, ("ab", "cd"), ((A, B), (C, D)), strict=False):
            for variable, inp in ((vx, x), (vy, y)):
                mapping, usage = self.general_mapping(inp), self.usage(inp, default)
                self.semantic(inp.token, lambda v=variable, i=inp, m=mapping, u=usage:
                              self.setup.input(stage, portion, v, i.reg, m, u))
            outputs[name], dots[name] = dest, dot
        anchor = products[0][4] if products else keyword
        self.semantic(anchor, lambda: self.setup.output(
            stage, portion, ab=outputs["ab"], cd=outputs["cd"], sum=sum_out, scale=scale,
            bias=bias, ab_dot=dots["ab"], cd_dot=dots["cd"], mux=mux))

    def destination(self, portion: Component) -> Register:
        token = self.here
        if token.text == "discard":
            self.take()
            return DISCARD
        reg, usage, _ = self.register(final=False)
        wanted = RGB if portion is RGB else ALPHA
        if usage is not None and usage is not wanted:
            self.fail(f"the {'rgb' if portion is RGB else 'alpha'} portion writes "
                      f"{RC_NAMES[reg]}.{_MASK_NAMES[wanted]}, not .{_MASK_NAMES[usage]}",
                      token)
        return reg

    # ---- final combiner
    def final_input(self, variable: Variable, inp: _Input) -> None:
        if inp.negated:
            self.fail("the final combiner has no negation", inp.token)
        mapping = inp.mapping or Mapping.UNSIGNED_IDENTITY
        if mapping not in (Mapping.UNSIGNED_IDENTITY, Mapping.UNSIGNED_INVERT):
            self.fail("the final combiner takes only unsigned() or unsigned_invert()",
                      inp.token)
        usage = self.usage(inp, ALPHA if variable is G else RGB)
        self.semantic(inp.token, lambda: self.setup.final_input(variable, inp.reg, mapping,
                                                                usage))

    def final_statement(self) -> None:
        token = self.here
        if token.text == "final_product":
            self.take()
            self.take("=")
            e = self.input(final=True)
            self.take("*")
            f = self.input(final=True)
            self.take(";")
            self.final_input(E, e)
            self.final_input(F, f)
        elif token.text == "clamp_color_sum":
            self.take()
            self.take("(")
            self.take(")")
            self.take(";")
            self.clamp = True
            self.semantic(token, lambda: self.setup.color_sum_clamp(True))
        elif token.text == "out":
            self.take()
            self.take(".")
            which = self.take("rgb", "a")
            self.take("=")
            if which.text == "a":
                self.final_input(G, self.input(final=True))
            else:
                self.final_rgb()
            self.take(";")
        elif token.text == "{":
            self.fail("general combiner stages come before the final combiner")
        else:
            self.fail(f"expected final_product, clamp_color_sum(), out.rgb or out.a, found "
                      f"{token.text!r}")

    def final_rgb(self) -> None:
        if self.at("lerp"):
            self.take()
            self.take("(")
            a = self.input(final=True)
            self.take(",")
            b = self.input(final=True)
            self.take(",")
            c = self.input(final=True)
            self.take(")")
            terms = {A: a, B: b, C: c}
        else:
            first = self.input(final=True)
            if self.at("*"):
                self.take()
                terms = {A: first, B: self.input(final=True)}
            elif self.at("+"):  # X + Y: A·B with B = 1, then + D
                one = _Input(Register.ZERO, None, Mapping.UNSIGNED_INVERT, False, first.token)
                terms = {A: first, B: one}
            else:
                terms = {D: first}
        if self.at("+"):
            self.take()
            terms[D] = self.input(final=True)
        for variable, inp in terms.items():
            self.final_input(variable, inp)


def parse_rc(text: str, *, profile: HardwareProfile = GEFORCE3) -> CombinerConfig:
    """The configuration an nvparse ``!!RC1.0`` script sets up, on ``profile``.

    The stages are the script's ``{ … }`` blocks (at least one); a constant inside a
    block is that stage's own (and enables per-stage constants, as nvparse did).
    Unwritten state is :class:`~.builder.CombinerSetup`'s default. Raises
    :class:`RCSourceError` naming line and column.
    """
    return _Reader(text, profile).program()


def is_rc(text: str) -> bool:
    """Whether ``text`` is an RC1.0 script (its first token is ``!!RC1.0``)."""
    stripped = re.sub(r"\s+|//[^\n]*|/\*.*?\*/|#[^\n]*", "", text[:4096], flags=re.S)
    return stripped.startswith(HEADER)


_STRING = re.compile(r'"((?:\\.|[^"\\\n])*)"')
_BETWEEN = re.compile(r"(?:\s|//[^\n]*|/\*.*?\*/)*", re.S)
_ESCAPES = {"n": "\n", "t": "\t", "r": "\r", '"': '"', "\\": "\\", "'": "'", "0": ""}


def embedded_scripts(text: str) -> list[tuple[int, str]]:
    """RC1.0 scripts held in C string literals (``nvparse("!!RC1.0\\n" "{ …")``), with the
    line each starts on; adjacent literals are joined as the C compiler joins them."""
    scripts: list[tuple[int, str]] = []
    pos = 0
    while (match := _STRING.search(text, pos)) is not None:
        start, parts, end = match.start(), [match.group(1)], match.end()
        while (following := _STRING.match(text, _BETWEEN.match(text, end).end())) is not None:
            parts.append(following.group(1))
            end = following.end()
        value = re.sub(r"\\(.)", lambda m: _ESCAPES.get(m.group(1), m.group(1)), "".join(parts))
        if value.lstrip().startswith(HEADER):
            scripts.append((text.count("\n", 0, start) + 1, value))
        pos = end
    return scripts
