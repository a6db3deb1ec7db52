"""nvparse's ``!!RC1.0`` grammar (``rc1.0_grammar.y``), production by production, with
the defaults its actions fill in: :func:`parse_rc` reads a script into a combiner
configuration, one token ahead, and stops at the first token that does not fit.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import NoReturn

from ..combiners.builder import CombinerSetup
from ..combiners.config import CombinerConfig
from ..combiners.error import CombinerError
from ..combiners.profiles import GEFORCE3, HardwareProfile
from ..combiners.rc_printer import HEADER
from ..combiners.registers import (
    ALPHA,
    BLUE,
    DISCARD,
    E_TIMES_F,
    RGB,
    SPARE0_PLUS_SECONDARY_COLOR,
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
from .rc10_tokens import REGISTER_WORDS, REGISTERS, RCSourceError, Token, fail_at, shown, tokens

_MASKS = {"rgb": RGB, "a": ALPHA, "b": BLUE}
_FUNCTIONS = {"unsigned": Mapping.UNSIGNED_IDENTITY, "unsigned_invert": Mapping.UNSIGNED_INVERT,
              "expand": Mapping.EXPAND_NORMAL, "half_bias": Mapping.HALF_BIAS_NORMAL}


@dataclass(frozen=True)
class _Reg:
    """A register as written: its name, its mask (None: none written), where."""

    reg: Register
    usage: Component | None
    token: Token
    one: bool = False  # nvparse's ``one``: ZERO read through an inverting mapping


@dataclass(frozen=True)
class _Mapped:
    """nvparse's MappedRegisterStruct: a register and the mapping it is read through."""

    reg: Register
    usage: Component | None
    mapping: Mapping
    token: Token


#: MappedRegisterStruct::Init (rc1.0_register.h): ``one`` read through a mapping is ZERO
#: read through the mapping that gives the same constant.
_ONE_AS_ZERO = {
    Mapping.UNSIGNED_IDENTITY: Mapping.UNSIGNED_INVERT,
    Mapping.UNSIGNED_INVERT: Mapping.UNSIGNED_IDENTITY,
    Mapping.EXPAND_NORMAL: Mapping.UNSIGNED_INVERT,
    Mapping.EXPAND_NEGATE: Mapping.EXPAND_NORMAL,
    Mapping.HALF_BIAS_NORMAL: Mapping.HALF_BIAS_NEGATE,
    Mapping.HALF_BIAS_NEGATE: Mapping.HALF_BIAS_NORMAL,
    Mapping.SIGNED_IDENTITY: Mapping.UNSIGNED_INVERT,
    Mapping.SIGNED_NEGATE: Mapping.EXPAND_NORMAL,
}


def _mapped(reg: _Reg, mapping: Mapping) -> _Mapped:
    if reg.one:
        return _Mapped(Register.ZERO, reg.usage, _ONE_AS_ZERO[mapping], reg.token)
    return _Mapped(reg.reg, reg.usage, mapping, reg.token)


_GENERAL_FUNCTIONS = {"expand": (Mapping.EXPAND_NORMAL, Mapping.EXPAND_NEGATE),
                      "half_bias": (Mapping.HALF_BIAS_NORMAL, Mapping.HALF_BIAS_NEGATE),
                      "unsigned": (Mapping.UNSIGNED_IDENTITY, None),
                      "unsigned_invert": (Mapping.UNSIGNED_INVERT, None)}
_BIAS_SCALES = {
    "bias_by_negative_one_half_scale_by_two": (Bias.BY_NEGATIVE_ONE_HALF, Scale.BY_TWO),
    "bias_by_negative_one_half": (Bias.BY_NEGATIVE_ONE_HALF, Scale.NONE),
    "scale_by_one_half": (Bias.NONE, Scale.BY_ONE_HALF),
    "scale_by_two": (Bias.NONE, Scale.BY_TWO),
    "scale_by_four": (Bias.NONE, Scale.BY_FOUR),
}
_READ_ONLY_WRITES = frozenset({Register.ZERO, Register.CONSTANT_COLOR0,
                               Register.CONSTANT_COLOR1, Register.FOG})


@dataclass
class _Op:
    """OpStruct: ``dest = x * y;`` (mul), ``x . y`` (dot), ``sum()`` or ``mux()``."""

    kind: str  # "mul" | "dot" | "sum" | "mux"
    dest: _Reg
    x: _Mapped | None = None
    y: _Mapped | None = None


@dataclass
class _Portion:
    designator: Token
    ops: list[_Op]
    bias: Bias
    scale: Scale


class _Reader:
    """nvparse's grammar, one token ahead; its actions' defaults on a CombinerSetup."""

    def __init__(self, text: str, profile: HardwareProfile) -> None:
        if text.startswith("\ufeff"):  # a UTF-8 byte order mark is not part of the script
            text = text[1:]
        if not text.startswith(HEADER):
            stripped = text.lstrip()
            where = "" if not stripped.startswith(HEADER) else \
                " (nvparse requires it as the very first characters, not after spaces)"
            raise fail_at(1, 1, f"an RC1.0 script starts with {HEADER}{where}")
        self.stream = tokens(text, len(HEADER))
        self.here = next(self.stream)
        self.profile = profile
        self.setup = CombinerSetup(profile)
        self.stages = 0
        self.globals: dict[int, tuple[float, ...]] = {}
        self.locals: list[dict[int, tuple[float, ...]]] = []
        self.first_local: Token | None = None

    # ---- tokens
    def fail(self, message: str, token: Token | None = None) -> NoReturn:
        token = token or self.here
        raise fail_at(token.line, token.column, message)

    def take(self, *expected: str) -> Token:
        token = self.here
        if expected and token.text not in expected:
            wanted = " or ".join(repr(e) for e in expected)
            self.fail(f"expected {wanted}, found {shown(token.text)}")
        if token.kind != "end":
            self.here = next(self.stream)
        return token

    def at(self, *texts: str) -> bool:
        return self.here.kind != "end" and self.here.text in texts

    def call(self, name: Token) -> None:
        """``( ) ;`` after a bias/scale, sum, mux or clamp_color_sum."""
        self.take("(")
        self.take(")")
        self.take(";")

    def semantic(self, token: Token, action: Callable[[], object]) -> None:
        """Run a builder call; its CombinerError gets the token's position."""
        try:
            action()
        except RCSourceError:
            raise
        except CombinerError as exc:
            self.fail(str(exc), token)

    # ---- WholeEnchilada / Combiners
    def program(self) -> CombinerConfig:
        while self.at("const0", "const1"):  # ConstColor [ConstColor]
            if self._const_index() in self.globals:  # a third is a second of one name
                self.fail("global constant set twice")
            index, values = self.const_color()
            self.globals[index] = values
            self.semantic(self.here, lambda i=index, v=values: self.setup.constant_color(i, v))
        while self.at("{"):  # GeneralCombiners
            self.general_combiner()
        self.final_combiner()
        if self.here.kind != "end":
            if self.at("{"):
                self.fail("general combiner stages come before the final combiner")
            if self.at("const0", "const1"):
                self.fail("global constants come first, before the general combiner stages "
                          "and the final combiner")
            self.fail(f"expected the end of the script, found {shown(self.here.text)}")
        return self.finish()

    def _const_index(self) -> int:
        return int(self.here.text[-1])

    def const_color(self) -> tuple[int, tuple[float, ...]]:
        """ConstColor: ``const0 = ( r , g , b , a ) ;``."""
        name = self.take()
        self.take("=")
        self.take("(")
        values: list[float] = []
        while True:
            token = self.here
            if token.kind != "number":
                self.fail(f"expected a number, found {shown(token.text)}")
            self.take()
            values.append(float(token.text))
            if len(values) == 4:
                break
            if self.at(")"):
                self.fail(f"{name.text} needs 4 values (r, g, b, a), got {len(values)}", name)
            self.take(",")
        if self.at(","):
            self.fail(f"{name.text} needs 4 values (r, g, b, a), got more", name)
        self.take(")")
        self.take(";")
        return int(name.text[-1]), tuple(values)

    # ---- GeneralCombiner
    def general_combiner(self) -> None:
        brace = self.take("{")
        stage = self.stages
        if stage >= self.profile.general_combiners:  # counted as they come: bounded
            self.semantic(brace, lambda: self.setup.num_general_combiners(stage + 1))
        self.stages += 1
        local: dict[int, tuple[float, ...]] = {}
        const_tokens: list[Token] = []
        while self.at("const0", "const1") and len(const_tokens) < 2:
            const_tokens.append(self.here)
            index, values = self.const_color()
            if index in local:
                self.fail("local constant set twice", const_tokens[-1])
            local[index] = values
        if self.at("const0", "const1"):
            self.fail("a stage has at most two constants (const0, const1)")
        self.locals.append(local)
        if const_tokens and self.first_local is None:
            self.first_local = const_tokens[0]
        portions: list[_Portion] = []
        while self.at("rgb", "alpha") and len(portions) < 2:
            portions.append(self.general_portion())
        if not portions:
            self.fail(f"expected an rgb {{...}} or alpha {{...}} portion, found "
                      f"{shown(self.here.text)}")
        if not self.at("}"):
            self.fail(f"expected '}}' (a stage has at most one rgb and one alpha portion), "
                      f"found {shown(self.here.text)}")
        self.take("}")
        if len(portions) == 2 and portions[0].designator.text == portions[1].designator.text:
            self.fail("portion declared twice", portions[1].designator)
        written = set()
        for portion in portions:
            which = RGB if portion.designator.text == "rgb" else ALPHA
            written.add(which)
            self.apply_portion(stage, which, portion)
        for which in (RGB, ALPHA):  # GeneralPortionStruct::ZeroOut: nothing written
            if which not in written:
                self.semantic(brace, lambda w=which: self.setup.output(stage, w))

    def general_portion(self) -> _Portion:
        """GeneralPortion: ``rgb|alpha { GeneralFunction [BiasScale] }``."""
        designator = self.take()
        self.take("{")
        ops = [self.op()]
        if self.here.kind == "word" and self.here.text not in _BIAS_SCALES:
            ops.append(self.op())
            if self.here.kind == "word" and self.here.text not in _BIAS_SCALES:
                if any(op.kind == "dot" for op in ops):
                    self.fail("sum() and mux() follow two products A*B and C*D, not a dot "
                              "product")
                ops.append(self.op(third=True))
        if ops[0].kind in ("sum", "mux") or (len(ops) > 1 and ops[1].kind in ("sum", "mux")):
            bad = next(op for op in ops if op.kind in ("sum", "mux"))
            self.fail(f"{bad.kind}() needs two products before it (A*B, then C*D)",
                      bad.dest.token)
        bias, scale = Bias.NONE, Scale.NONE
        if self.here.text in _BIAS_SCALES and self.here.kind == "word":
            name = self.take()
            self.call(name)
            bias, scale = _BIAS_SCALES[name.text]
            if self.here.text in _BIAS_SCALES and self.here.kind == "word":
                self.fail("one bias/scale per portion (nvparse: "
                          "bias_by_negative_one_half_scale_by_two() does both)")
        if not self.at("}"):
            self.fail(f"expected '}}' (a portion has at most two products, then sum() or "
                      f"mux(), then one bias/scale), found {shown(self.here.text)}")
        self.take("}")
        return _Portion(designator, ops, bias, scale)

    def register(self) -> _Reg:
        """Register: a constVariable or regVariable token (its mask glued on)."""
        token = self.here
        name, _, mask = token.text.partition(".")
        if token.kind != "word" or name not in REGISTER_WORDS:
            if name in ("final_product", "color_sum"):
                self.fail(f"{name} exists only in the final combiner")
            self.fail(f"expected a register (tex0-tex3, col0, col1, spare0, spare1, const0, "
                      f"const1, fog, zero, one, discard), found {shown(token.text)}")
        self.take()
        usage = _MASKS[mask] if mask else None
        if name == "one":
            return _Reg(Register.ZERO, usage, token, one=True)
        return _Reg(REGISTERS[name], usage, token)

    def general_mapped(self) -> _Mapped:
        """GeneralMappedRegister: ``[-] reg``, ``[-] expand(reg)``, ``[-] half_bias(reg)``,
        ``unsigned(reg)``, ``unsigned_invert(reg)``."""
        minus = self.at("-") and self.take()
        word = self.here.text if self.here.kind == "word" else ""
        if word in _GENERAL_FUNCTIONS:
            name = self.take()
            plain, negated = _GENERAL_FUNCTIONS[word]
            if minus and negated is None:
                self.fail(f"{word}() cannot be negated (nvparse negates registers, expand() "
                          "and half_bias())", name)
            self.take("(")
            reg = self.register()
            self.take(")")
            return _mapped(reg, negated if minus else plain)  # type: ignore[arg-type]
        reg = self.register()
        return _mapped(reg, Mapping.SIGNED_NEGATE if minus else Mapping.SIGNED_IDENTITY)

    def op(self, third: bool = False) -> _Op:
        """Dot, Mul (``dest = x * y;`` or ``dest = x;``, read as x * one), Mux or Sum."""
        dest = self.register()
        self.take("=")
        if self.at("sum", "mux"):
            which = self.take()
            self.call(which)
            return _Op(which.text, dest)
        if third:
            self.fail("after two products comes sum() or mux() (a portion has at most two "
                      "products)")
        x = self.general_mapped()
        if self.at(";"):  # Mul: Register = GeneralMappedRegister ;  (B = unsigned_invert(zero))
            self.take()
            one = _Mapped(Register.ZERO, None, Mapping.UNSIGNED_INVERT, x.token)
            return _Op("mul", dest, x, one)
        op = self.take("*", ".")
        y = self.general_mapped()
        self.take(";")
        return _Op("dot" if op.text == "." else "mul", dest, x, y)

    # ---- the general stage's meaning (OpStruct / GeneralFunctionStruct::Validate)
    def _usage(self, usage: Component | None, token: Token, portion: Component,
               reg: Register, reading: bool) -> Component:
        channel = usage or (RGB if portion is RGB else ALPHA)  # ConvertRegister
        if reg is Register.FOG and channel is ALPHA:
            self.fail("final register used in general combiner (fog alpha, the fog factor, "
                      "is read by the final combiner only)", token)
        if portion is RGB and channel is BLUE:
            self.fail("blue register used in rgb portion", token)
        if portion is ALPHA and channel is RGB:
            self.fail("rgb register used in alpha portion", token)
        if reading and reg is DISCARD:
            self.fail("reading from discard", token)
        return channel

    def apply_portion(self, stage: int, portion: Component, part: _Portion) -> None:
        ops = part.ops
        for op in ops:
            if op.dest.reg in _READ_ONLY_WRITES or op.dest.one:
                self.fail("writing to a read-only register", op.dest.token)
            if portion is ALPHA and op.kind == "dot":
                self.fail("dot used in alpha portion", op.dest.token)
            self._usage(op.dest.usage, op.dest.token, portion, op.dest.reg, reading=False)
        dests = [op.dest for op in ops]
        if len(dests) > 1 and dests[0].reg is dests[1].reg and dests[0].reg is not DISCARD:
            self.fail("writing to same register twice", dests[1].token)
        if len(dests) > 2 and dests[2].reg in (dests[0].reg, dests[1].reg) \
                and dests[2].reg is not DISCARD:
            self.fail("writing to same register twice", dests[2].token)
        zero = _Mapped(Register.ZERO, None, Mapping.UNSIGNED_IDENTITY, part.designator)
        products = [op for op in ops if op.kind in ("mul", "dot")]
        ab = products[0]
        cd = products[1] if len(products) > 1 else _Op("mul", _Reg(DISCARD, None,
                                                                 part.designator), zero, zero)
        mixed = ops[2] if len(ops) > 2 else None
        for variable, inp in ((A, ab.x), (B, ab.y), (C, cd.x), (D, cd.y)):
            assert inp is not None
            usage = self._usage(inp.usage, inp.token, portion, inp.reg, reading=True)
            self.semantic(inp.token, lambda v=variable, i=inp, u=usage: self.setup.input(
                stage, portion, v, i.reg, i.mapping, u))
        self.semantic(ab.dest.token, lambda: self.setup.output(
            stage, portion, ab=ab.dest.reg, cd=cd.dest.reg,
            sum=mixed.dest.reg if mixed else DISCARD, scale=part.scale, bias=part.bias,
            ab_dot=ab.kind == "dot", cd_dot=cd.kind == "dot",
            mux=bool(mixed and mixed.kind == "mux")))

    # ---- FinalCombiner
    def final_mapped(self) -> _Mapped:
        """FinalMappedRegister: ``reg``, ``unsigned(reg)``, ``unsigned_invert(reg)``, with
        reg also ``color_sum`` or ``final_product``."""
        token = self.here
        if self.at("-"):
            self.fail("the final combiner has no negation")
        if token.kind == "word" and token.text in ("expand", "half_bias"):
            self.fail("the final combiner takes only unsigned() or unsigned_invert()")
        mapping = Mapping.UNSIGNED_IDENTITY
        wrapped = self.at("unsigned", "unsigned_invert")
        if wrapped:
            mapping = _FUNCTIONS[self.take().text]
            self.take("(")
        if self.at("final_product", "color_sum"):
            name = self.take()
            reg = _Reg(REGISTERS[name.text], None, name)
        else:
            reg = self.register()
        if wrapped:
            self.take(")")
        return _mapped(reg, mapping)

    def final_combiner(self) -> None:
        """FinalCombiner: [ClampColorSum] [FinalProduct] in either order, then
        FinalRgbFunction and FinalAlphaFunction in either order, at least one of them."""
        clamp = product = rgb = alpha = None
        start = self.here
        while self.here.kind == "word":
            token = self.here
            if token.text == "clamp_color_sum":
                if clamp or rgb or alpha:
                    self.fail("clamp_color_sum() comes once, before out.rgb and out.a")
                self.take()
                self.call(token)
                clamp = token
            elif token.text == "final_product":
                if product or rgb or alpha:
                    self.fail("final_product = ... comes once, before out.rgb and out.a")
                self.take()
                self.take("=")
                e = self.final_mapped()
                self.take("*")
                f = self.final_mapped()
                self.take(";")
                product = (e, f)
            elif token.text == "out.rgb":
                if rgb:
                    self.fail("out.rgb is set twice")
                self.take()
                self.take("=")
                rgb = self.final_rgb()
            elif token.text == "out.a":
                if alpha:
                    self.fail("out.a is set twice")
                self.take()
                self.take("=")
                alpha = self.final_mapped()
                self.take(";")
            elif token.text in ("const0", "const1"):
                self.fail("global constants come first, before the general combiner stages "
                          "and the final combiner")
            else:
                break
        if rgb is None and alpha is None:
            if self.at("{"):
                self.fail("general combiner stages come before the final combiner")
            what = "the final combiner (out.rgb = ...; and/or out.a = ...;)"
            if self.here is start:
                self.fail(f"expected {what}, found {shown(self.here.text)}")
            self.fail(f"expected out.rgb or out.a, found {shown(self.here.text)}")
        self.apply_final(clamp is not None, product, rgb, alpha)

    def final_rgb(self) -> dict[Variable, _Mapped]:
        """FinalRgbFunction: ``lerp(a, b, c) [+ d]``, ``d + lerp(a, b, c)``, ``a * b [+ d]``,
        ``d``, ``a + d`` — with nvparse's implied operands."""
        zero = _Mapped(Register.ZERO, None, Mapping.UNSIGNED_IDENTITY, self.here)
        one = _Mapped(Register.ZERO, None, Mapping.UNSIGNED_INVERT, self.here)
        if self.at("lerp"):
            terms = self.lerp()
            terms[D] = zero
            if self.at("+"):
                self.take()
                terms[D] = self.final_mapped()
        else:
            first = self.final_mapped()
            if self.at("*"):
                self.take()
                terms = {A: first, B: self.final_mapped(), C: zero, D: zero}
                if self.at("+"):
                    self.take()
                    terms[D] = self.final_mapped()
            elif self.at("+"):
                self.take()
                if self.at("lerp"):
                    terms = {**self.lerp(), D: first}
                else:
                    terms = {A: first, B: one, C: zero, D: self.final_mapped()}
            else:
                terms = {A: zero, B: zero, C: zero, D: first}
        self.take(";")
        return terms

    def lerp(self) -> dict[Variable, _Mapped]:
        self.take("lerp")
        self.take("(")
        a = self.final_mapped()
        self.take(",")
        b = self.final_mapped()
        self.take(",")
        c = self.final_mapped()
        self.take(")")
        return {A: a, B: b, C: c}

    def apply_final(self, clamp: bool, product: tuple[_Mapped, _Mapped] | None,
                    rgb: dict[Variable, _Mapped] | None, alpha: _Mapped | None) -> None:
        """FinalCombinerStruct::Validate and Invoke: the missing function zeroed, the
        colour-sum operand moved off A, every input and the clamp set."""
        here = self.here
        zero = _Mapped(Register.ZERO, None, Mapping.UNSIGNED_IDENTITY, here)
        final_only = (E_TIMES_F, SPARE0_PLUS_SECONDARY_COLOR, DISCARD)
        if product is not None:
            for inp in product:
                if inp.reg in final_only:
                    self.fail("invalid input register for final_product", inp.token)
                if inp.usage is BLUE:
                    self.fail("blue register used in final_product", inp.token)
        g = alpha or zero
        if g.reg in final_only:
            self.fail("invalid input register for final alpha", g.token)
        if g.usage is RGB:
            self.fail("rgb register used in final alpha (G is the alpha result: use .a or "
                      ".b)", g.token)
        terms = dict(rgb) if rgb is not None else {A: zero, B: zero, C: zero, D: zero}
        sum_reg = SPARE0_PLUS_SECONDARY_COLOR

        def is_zero(inp: _Mapped, mapping: Mapping) -> bool:
            return inp.reg is Register.ZERO and inp.mapping is mapping

        if terms[A].reg is sum_reg and terms[B].reg is not sum_reg and \
                is_zero(terms[C], Mapping.UNSIGNED_IDENTITY):
            terms[A], terms[B] = terms[B], terms[A]
        if terms[A].reg is sum_reg and is_zero(terms[B], Mapping.UNSIGNED_INVERT) and \
                is_zero(terms[C], Mapping.UNSIGNED_IDENTITY) and terms[D].reg is not sum_reg:
            terms[A], terms[D] = terms[D], terms[A]
        if terms[A].reg is sum_reg or any(t.reg is DISCARD for t in terms.values()):
            bad = terms[A] if terms[A].reg is sum_reg else \
                next(t for t in terms.values() if t.reg is DISCARD)
            self.fail("invalid input register for final rgb", bad.token)
        for variable in (A, B, C, D):
            if terms[variable].usage is BLUE:
                self.fail("blue register used in final rgb", terms[variable].token)
        if product is None and any(t.reg is E_TIMES_F for t in terms.values()):
            used = next(t for t in terms.values() if t.reg is E_TIMES_F)
            self.fail("final_product used but not set", used.token)
        e, f = product or (zero, zero)
        inputs = {**terms, E: e, F: f, G: g}
        for variable, inp in inputs.items():
            usage = inp.usage or (ALPHA if variable is G else RGB)
            self.semantic(inp.token, lambda v=variable, i=inp, u=usage: self.setup.final_input(
                v, i.reg, i.mapping, u))
        self.setup.color_sum_clamp(clamp)  # FinalCombinerStruct::Invoke always sets it

    # ---- GeneralCombinersStruct::Validate / Invoke
    def finish(self) -> CombinerConfig:
        count = max(1, self.stages)  # no stage: nvparse's "fake" zeroed stage 0
        self.semantic(self.here, lambda: self.setup.num_general_combiners(count))
        if self.first_local is not None:  # local constants: per-stage constants on, and
            first = self.first_local      # every stage's unset ones are the global ones
            self.semantic(first, lambda: self.setup.per_stage_constants(True))
            for stage, local in enumerate(self.locals):
                for index in (0, 1):
                    values = local.get(index, self.globals.get(index))
                    if values is not None:
                        self.semantic(first, lambda s=stage, i=index, v=values:
                                      self.setup.stage_constant(s, i, v))
        else:
            self.setup.per_stage_constants(False)
        try:
            return self.setup.build()
        except CombinerError as exc:
            self.fail(str(exc))


def parse_rc(text: str, *, profile: HardwareProfile = GEFORCE3) -> CombinerConfig:
    """The configuration an nvparse ``!!RC1.0`` script sets up, on ``profile``.

    Every production of nvparse's grammar with the meaning nvparse gives it (see
    docs/combiners.md): the stages are the script's ``{ … }`` blocks (none: one zeroed
    stage), an unwritten portion computes nothing, a missing ``out.rgb`` / ``out.a`` is
    zero, the colour-sum clamp is on only with ``clamp_color_sum()``, and a constant
    inside a block turns per-stage constants on, the other stages reading the global
    ones. A UTF-8 byte order mark is skipped. Raises :class:`RCSourceError` naming line
    and column, at the first token that does not fit.
    """
    return _Reader(text, profile).program()
