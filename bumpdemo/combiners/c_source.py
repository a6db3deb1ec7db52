"""Register-combiner setups as C or C++ code: :func:`parse_c` reads them, :func:`c_source`
and :func:`gl_calls` write them.

The reader takes code as engines and demos wrote it — the extension's calls with any
prefix (``qgl…``, ``pgl…``, ``obj->gl…``) or through an alias or wrapper
(``rc::input(…)``, ``GLCALL(glCombinerInputNV, …)``), comments, ``#define`` constants,
calls spread over lines, other statements in between, ``if``/``else`` on variables
whose values are given — and replays the calls on GL's initial state, as the
specifications' state tables give it (:func:`initial_state`), checking each call as the
extension does and naming its line. Arguments are C constant expressions, evaluated by
one guarded evaluator (:func:`evaluate_expression`): ``GL_*`` names have their
``glext.h`` values, integers and nesting are bounded, and every arithmetic failure is a
one-line :class:`CSourceError` with line and column. The reader is linear in its
input. docs/combiners.md lists what is covered.
"""

from __future__ import annotations

import math
import re
from bisect import bisect_right
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, replace
from itertools import islice
from numbers import Real
from typing import NamedTuple

from ..errors import clip
from .builder import CombinerSetup
from .config import CombinerConfig
from .profiles import GEFORCE3, HardwareProfile
from .reads import initial_reads, referenced_registers, stage_reads
from .records import RGBA, ZERO_RGBA, CombinerInput, CombinerOutput, GeneralStage, PortionState
from .registers import (
    ALPHA,
    CONSTANTS,
    FINAL_VARIABLES,
    FOG,
    GENERAL_VARIABLES,
    PRIMARY_COLOR,
    RGB,
    SPARE0,
    SPARE0_PLUS_SECONDARY_COLOR,
    TEXTURES,
    UNSIGNED_IDENTITY,
    UNSIGNED_INVERT,
    ZERO,
    Bias,
    Component,
    Register,
    Scale,
    Variable,
)
from .registers import Mapping as InputMapping
from .validation import (
    CombinerError,
    check_final_input,
    check_input,
    check_output,
    check_stage_index,
    clamp_color,
)


class CSourceError(CombinerError):
    """C source that cannot be read as register-combiner calls (names the line)."""


class CArgumentError(CSourceError, ValueError):
    """A value given to :func:`parse_c` (constants, variables, aliases, state) it cannot use."""


class CArgumentTypeError(CSourceError, TypeError):
    """An argument of :func:`parse_c` of the wrong type."""


MAX_DEPTH = 32
"""Nested parentheses, signs and casts one expression may hold."""
MAX_INT = 2**64
"""The largest integer magnitude an expression may reach (GL's values are 32-bit)."""
MAX_EXPANSION = 100_000
"""Tokens ``#define`` expansion may produce in one text, plus four per character of it."""
MAX_WRAPPERS = 8
"""Wrapper calls (``GLCALL(glCombinerInputNV, …)``) unwrapped around one call."""

# ----------------------------------------------------------------- header values

_REGISTER_VALUES: dict[Register, int] = {
    Register.ZERO: 0, Register.CONSTANT_COLOR0: 0x852A, Register.CONSTANT_COLOR1: 0x852B,
    Register.FOG: 0x0B60, Register.PRIMARY_COLOR: 0x852C, Register.SECONDARY_COLOR: 0x852D,
    **{reg: 0x84C0 + unit for unit, reg in enumerate(TEXTURES)},  # GL_TEXTUREi_ARB
    Register.SPARE0: 0x852E, Register.SPARE1: 0x852F,
    Register.E_TIMES_F: 0x8531, Register.SPARE0_PLUS_SECONDARY_COLOR: 0x8532,
    Register.DISCARD: 0x8530,
}
_COMPONENT_VALUES = {Component.RGB: 0x1907, Component.ALPHA: 0x1906, Component.BLUE: 0x1905}
_VARIABLE_VALUES = {v: 0x8523 + i for i, v in enumerate(Variable)}
_MAPPING_VALUES = {m: 0x8536 + i for i, m in enumerate(InputMapping)}
_SCALE_VALUES = {Scale.NONE: 0, Scale.BY_TWO: 0x853E, Scale.BY_FOUR: 0x853F,
                 Scale.BY_ONE_HALF: 0x8540}
_BIAS_VALUES = {Bias.NONE: 0, Bias.BY_NEGATIVE_ONE_HALF: 0x8541}
COMBINER0 = 0x8550
REGISTER_COMBINERS = 0x8522
PER_STAGE_CONSTANTS = 0x8535
NUM_GENERAL_COMBINERS = 0x854E
COLOR_SUM_CLAMP = 0x854F
MAX_COMBINERS = 8

GL_NAMES: dict[str, int] = {
    **{e.gl_name: v for table in (_REGISTER_VALUES, _COMPONENT_VALUES, _VARIABLE_VALUES,
                                  _MAPPING_VALUES, _SCALE_VALUES, _BIAS_VALUES)
       for e, v in table.items()},
    **{f"GL_TEXTURE{i}": 0x84C0 + i for i in range(32)},
    **{f"GL_TEXTURE{i}_ARB": 0x84C0 + i for i in range(32)},
    **{f"GL_COMBINER{i}_NV": COMBINER0 + i for i in range(MAX_COMBINERS)},
    "GL_NONE": 0, "GL_FALSE": 0, "GL_TRUE": 1, "false": 0, "true": 1, "FALSE": 0, "TRUE": 1,
    "NULL": 0, "nullptr": 0, "GL_REGISTER_COMBINERS_NV": REGISTER_COMBINERS,
    "GL_PER_STAGE_CONSTANTS_NV": PER_STAGE_CONSTANTS,
    "GL_NUM_GENERAL_COMBINERS_NV": NUM_GENERAL_COMBINERS,
    "GL_COLOR_SUM_CLAMP_NV": COLOR_SUM_CLAMP,
    # The extension macros glext.h defines, for #ifdef:
    "GL_NV_register_combiners": 1, "GL_NV_register_combiners2": 1, "GL_ARB_multitexture": 1,
}
"""The ``GL_*`` names the calls take, with their values from ``glext.h``."""

_NAME_OF: dict[int, str] = {}
for _name, _value in GL_NAMES.items():
    _NAME_OF.setdefault(_value, _name)

CALLS = ("glCombinerParameterfvNV", "glCombinerParameterivNV", "glCombinerParameterfNV",
         "glCombinerParameteriNV", "glCombinerInputNV", "glCombinerOutputNV",
         "glFinalCombinerInputNV", "glCombinerStageParameterfvNV", "glEnable", "glDisable")
"""The calls the reader replays (an alias or a prefix must name one of them)."""

_SIGNATURES: dict[str, tuple[str, ...]] = {
    "glCombinerInputNV": ("stage", "portion", "variable", "input", "mapping", "usage"),
    "glCombinerOutputNV": ("stage", "portion", "abOutput", "cdOutput", "sumOutput", "scale",
                           "bias", "abDotProduct", "cdDotProduct", "muxSum"),
    "glFinalCombinerInputNV": ("variable", "input", "mapping", "usage"),
    "glCombinerParameteriNV": ("pname", "param"),
    "glCombinerParameterfNV": ("pname", "param"),
    "glCombinerParameterivNV": ("pname", "params"),
    "glCombinerParameterfvNV": ("pname", "params"),
    "glCombinerStageParameterfvNV": ("stage", "pname", "params"),
    "glEnable": ("cap",), "glDisable": ("cap",),
}

# ------------------------------------------------------------ GL's initial state


def _initial_portion(portion: Component) -> PortionState:
    # NV_register_combiners, Table NV_register_combiners.5 (initial general combiner state):
    #   Portion  Variable  Input             Component Usage  Mapping
    #   RGB      A         PRIMARY_COLOR_NV  RGB              UNSIGNED_IDENTITY_NV
    #   RGB      B         ZERO              RGB              UNSIGNED_INVERT_NV
    #   RGB      C         ZERO              RGB              UNSIGNED_IDENTITY_NV
    #   RGB      D         ZERO              RGB              UNSIGNED_IDENTITY_NV
    #   alpha    A..D      the same, with component usage ALPHA
    # and its New State table: COMBINER_AB_DOT_PRODUCT_NV, COMBINER_CD_DOT_PRODUCT_NV,
    # COMBINER_MUX_SUM_NV False; COMBINER_SCALE_NV, COMBINER_BIAS_NV NONE;
    # COMBINER_AB_OUTPUT_NV, COMBINER_CD_OUTPUT_NV DISCARD_NV; COMBINER_SUM_OUTPUT_NV SPARE0_NV.
    usage = RGB if portion is RGB else ALPHA
    return PortionState(
        (CombinerInput(PRIMARY_COLOR, UNSIGNED_IDENTITY, usage),
         CombinerInput(ZERO, UNSIGNED_INVERT, usage),
         CombinerInput(ZERO, UNSIGNED_IDENTITY, usage),
         CombinerInput(ZERO, UNSIGNED_IDENTITY, usage)),
        CombinerOutput(sum=SPARE0))


INITIAL_FINAL_INPUTS: tuple[CombinerInput, ...] = (
    # NV_register_combiners, Table NV_register_combiners.6 (initial final combiner state):
    #   Variable  Input                           Component Usage  Mapping
    CombinerInput(FOG, UNSIGNED_IDENTITY, ALPHA),  # A  FOG            ALPHA  UNSIGNED_IDENTITY_NV
    CombinerInput(SPARE0_PLUS_SECONDARY_COLOR),    # B  SPARE0_PLUS_SECONDARY_COLOR_NV  RGB
    CombinerInput(FOG),                            # C  FOG            RGB    UNSIGNED_IDENTITY_NV
    CombinerInput(ZERO),                           # D  ZERO           RGB    UNSIGNED_IDENTITY_NV
    CombinerInput(ZERO),                           # E  ZERO           RGB    UNSIGNED_IDENTITY_NV
    CombinerInput(ZERO),                           # F  ZERO           RGB    UNSIGNED_IDENTITY_NV
    CombinerInput(SPARE0, UNSIGNED_IDENTITY, ALPHA),  # G  SPARE0_NV   ALPHA  UNSIGNED_IDENTITY_NV
)
"""The final combiner's seven inputs in a fresh GL context (the standard colour sum and fog)."""


@dataclass(frozen=True)
class GLState:
    """The whole register-combiner state of a GL context, as calls leave it.

    Unlike a :class:`~.config.CombinerConfig` it is not canonical: it keeps every stage
    the profile has (also those beyond ``num_stages``), inputs nothing reads, per-stage
    constants while disabled, so that code continued in another function
    (``parse_c(text, state=read_c(first).state)``) sees exactly what GL kept.
    """

    profile: HardwareProfile
    stages: tuple[GeneralStage, ...]  # all profile.general_combiners stages
    final_inputs: tuple[CombinerInput, ...] = INITIAL_FINAL_INPUTS
    # NV_register_combiners New State: NUM_GENERAL_COMBINERS_NV  Z+  GetIntegerv  1
    num_stages: int = 1
    # NV_register_combiners New State: COLOR_SUM_CLAMP_NV  B  GetBooleanv  True
    color_sum_clamp: bool = True
    # NV_register_combiners New State: CONSTANT_COLOR0_NV, CONSTANT_COLOR1_NV  C  0,0,0,0
    constant_colors: tuple[RGBA, RGBA] = (ZERO_RGBA, ZERO_RGBA)
    # NV_register_combiners2 New State: PER_STAGE_CONSTANTS_NV  B  IsEnabled  False, and
    # the per-stage CONSTANT_COLOR0_NV, CONSTANT_COLOR1_NV  Cx#  0,0,0,0 (GeneralStage.constants)
    per_stage_constants: bool = False


def initial_state(profile: HardwareProfile = GEFORCE3) -> GLState:
    """The register-combiner state of a fresh GL context on ``profile`` (the spec's tables)."""
    stage = GeneralStage(_initial_portion(RGB), _initial_portion(ALPHA), (ZERO_RGBA, ZERO_RGBA))
    return GLState(profile, (stage,) * profile.general_combiners)


def state_of(config: CombinerConfig) -> GLState:
    """A configuration as GL state: its stages, then GL's initial state for the others."""
    fresh = initial_state(config.profile)
    return GLState(config.profile, config.stages + fresh.stages[config.num_stages:],
                   config.final.inputs, config.num_stages, config.final.color_sum_clamp,
                   (config.constant_color0, config.constant_color1),
                   config.per_stage_constants)


def config_of(state: GLState) -> CombinerConfig:
    """The configuration GL computes with in ``state`` (canonical, validated)."""
    setup = CombinerSetup(state.profile).num_general_combiners(state.num_stages)
    for index in range(state.num_stages):
        stage = state.stages[index]
        for portion in (RGB, ALPHA):
            part = stage.portion(portion)
            for variable, inp in zip(GENERAL_VARIABLES, part.inputs, strict=True):
                setup.input(index, portion, variable, inp.reg, inp.mapping, inp.usage)
            out = part.output
            setup.output(index, portion, out.ab, out.cd, out.sum, out.scale, out.bias,
                         out.ab_dot, out.cd_dot, out.mux)
        if state.per_stage_constants:
            for j, color in enumerate(stage.constants):
                setup.stage_constant(index, j, color)
    for variable, inp in zip(FINAL_VARIABLES, state.final_inputs, strict=True):
        setup.final_input(variable, inp.reg, inp.mapping, inp.usage)
    for index, color in enumerate(state.constant_colors):
        setup.constant_color(index, color)
    setup.per_stage_constants(state.per_stage_constants)
    setup.color_sum_clamp(state.color_sum_clamp)
    return setup.build()


# ------------------------------------------------------------------------ lexing


class Token(NamedTuple):
    kind: str  # "id", "num", "op", "str", "chr"
    text: str
    line: int
    column: int
    start: int  # offsets in the text (of the macro use, for expanded tokens)
    end: int
    cond: str | None  # the undecidable #if… this token lies under, if any


# A token with the blanks before it, in one match (half the matches of C's usual
# spacing). After the blanks some branch always matches (\S is an operator at worst,
# other whitespace and the end of the text are blanks), so the engine never gives the
# blanks back to try again: linear in the text.
_LEX = re.compile(r"""
  (?P<pp>^[ \t]*\#(?:[^\n\\]|\\(?:.|\n)?)*)
| [ \t\r\f\v]*(?:
    (?P<ws>\n|\\\n|//[^\n]*|\s|\Z)
  | (?P<bc>/\*(?:[^*]|\*(?!/))*(?:\*/)?)
  | (?P<str>"(?:[^"\\\n]|\\.)*"?)
  | (?P<chr>'(?:[^'\\\n]|\\.)*'?)
  | (?P<num>\.?\d(?:[eEpP][-+]|[\w.])*)
  | (?P<id>[A-Za-z_]\w*)
  | (?P<op>->|::|<<|>>|<=|>=|==|!=|&&|\|\||\+\+|--|\#\#|\S))
""", re.M | re.X)
_DIRECTIVE = re.compile(r"[ \t]*#[ \t]*([A-Za-z_]\w*)?(.*)", re.S)
_MACRO = re.compile(r"\s*([A-Za-z_]\w*)(\()?")


@dataclass
class _Cond:
    """One ``#if…`` of the preprocessor: "on", "off" or "unknown", and the chain so far."""

    mode: str
    done: bool  # a branch of the chain was surely taken
    maybe: bool  # a branch of the chain was undecidable
    what: str


class _Lexer:
    """Tokens of C text, comments dropped, object-like macros expanded, #if… followed."""

    def __init__(self, text: str, variables: Mapping[str, float]) -> None:
        self.text, self.variables = text, variables
        self.macros: dict[str, list[Token] | None] = {}  # None: function-like
        self.unsure: dict[str, str] = {}  # macros defined under an undecidable #if
        self.conds: list[_Cond] = []
        self.region = "on"
        self.expanded = 0
        self.budget = MAX_EXPANSION + 4 * len(text)

    def fail(self, line: int, column: int, message: str) -> None:
        raise CSourceError(f"line {line}, column {column}: {message}")

    def tokens(self) -> list[Token]:
        out: list[Token] = []
        text = self.text
        newlines = [m.start() for m in re.finditer("\n", text)]
        self.newlines = newlines
        pp, ws, bc, string = (_LEX.groupindex[g] for g in ("pp", "ws", "bc", "str"))
        macros = self.macros
        state = self.region
        new = tuple.__new__
        for match in _LEX.finditer(text):
            index = match.lastindex
            if index == ws:
                continue
            start = match.start(index)
            line = bisect_right(newlines, start)
            column = start - (newlines[line - 1] + 1 if line else 0) + 1
            line += 1
            value = match.group(index)
            if index == pp:
                self._directive(value, line, out)
                state = self.region
                continue
            if index == bc:
                if not value.endswith("*/") or len(value) < 4:
                    self.fail(line, column, "a /* comment that never ends")
                continue
            if state == "off":
                continue
            if index == string and (len(value) < 2 or not value.endswith('"')):
                self.fail(line, column, "a string without its closing quote")
            kind = match.lastgroup
            token = new(Token, (kind, value, line, column, start, match.end(),
                                None if state == "on" else state))
            if kind == "id" and value in macros:
                self._expand(token, out)
            else:
                out.append(token)
        return out

    # -- the preprocessor

    def _region(self) -> str:
        """Whether the text here is compiled: "on", "off" or the undecidable #if's name."""
        state = "on"
        for cond in self.conds:
            if cond.mode == "off":
                return "off"
            if cond.mode == "unknown":
                state = cond.what
        return state

    def _directive(self, text: str, line: int, out: list[Token]) -> None:
        body = text.replace("\\\n", " ")
        match = _DIRECTIVE.match(body)
        name, rest = (match.group(1) or ""), match.group(2) if match else ""
        shown = clip(rest.strip(), 40)
        what = f"#{name} {shown}" if shown else f"#{name}"
        if name in ("if", "ifdef", "ifndef"):
            if self.region == "off":
                self.conds.append(_Cond("off", True, False, what))
                self.region = "off"
                return
            value = self._condition(name, rest, line)
            mode = "unknown" if value is None else ("on" if value else "off")
            self.conds.append(_Cond(mode, value is True, value is None, f"{what} (line {line})"))
            self.region = self._region()
        elif name in ("elif", "else"):
            if not self.conds:
                return
            cond = self.conds[-1]
            if cond.done:
                cond.mode = "off"
                self.region = self._region()
                return
            value = self._condition("if", rest, line) if name == "elif" else True
            if value is None or (value and cond.maybe):
                cond.mode, cond.maybe, cond.what = "unknown", True, f"{what} (line {line})"
            else:
                cond.mode, cond.done = ("on", True) if value else ("off", False)
            self.region = self._region()
        elif name == "endif":
            if self.conds:
                self.conds.pop()
            self.region = self._region()
        elif self.region == "off":
            return
        elif name == "define":
            self._define(rest, line)
        elif name == "undef":
            macro = rest.strip().split()
            if macro:
                self.macros.pop(macro[0], None)

    def _define(self, rest: str, line: int) -> None:
        match = _MACRO.match(rest)
        if not match:
            return
        name = match.group(1)
        if match.group(2):  # NAME( : a function-like macro, not expanded
            self.macros[name] = None
            return
        value = _Lexer(rest[match.end():], self.variables).tokens()
        self.macros[name] = [t._replace(line=line) for t in value]
        region = self.region
        if region != "on":
            self.unsure[name] = region
        else:
            self.unsure.pop(name, None)

    def _condition(self, name: str, rest: str, line: int) -> bool | None:
        words = rest.split()
        if name in ("ifdef", "ifndef"):
            if not words:
                return None
            known = self._defined(words[0])
            return None if known is None else known == (name == "ifdef")
        try:
            toks = _Lexer(rest, self.variables).tokens()  # `defined X` is not expanded
        except CSourceError:
            return None
        resolved: list[Token] = []
        i = 0
        while i < len(toks):  # defined NAME, defined(NAME)
            tok = toks[i]
            if tok.text == "defined":
                j = i + 1
                paren = j < len(toks) and toks[j].text == "("
                j += paren
                if j >= len(toks):
                    return None
                known = self._defined(toks[j].text)
                if known is None:
                    return None
                resolved.append(tok._replace(kind="num", text=str(int(known))))
                i = j + 1 + (paren and j + 1 < len(toks) and toks[j + 1].text == ")")
                continue
            if tok.kind == "id" and tok.text in self.macros:
                try:
                    self._expand(tok, resolved)
                except CSourceError:
                    return None
            else:
                resolved.append(tok)
            i += 1
        try:
            return bool(evaluate_tokens(resolved, self._if_name))
        except _Unknown:
            return None
        except _EvalError as exc:
            if exc.syntax:
                return None  # not an expression this reader knows: undecidable
            raise CSourceError(f"line {line}: #{name} {clip(rest.strip(), 40)}: "
                               f"{exc.message}") from None

    def _if_name(self, name: str) -> float | None:
        if name in self.variables:
            return self.variables[name]
        return GL_NAMES.get(name)

    def _defined(self, name: str) -> bool | None:
        if name in self.macros or name in GL_NAMES:
            return True
        if name in self.variables:
            return bool(self.variables[name])
        return None

    def _expand(self, token: Token, out: list[Token]) -> None:
        """Object-like macro expansion (a name is not expanded inside itself, as in C)."""
        stack = [iter([token])]
        names = [""]
        active: set[str] = set()
        while stack:
            item = next(stack[-1], None)
            if item is None:
                stack.pop()
                active.discard(names.pop())
                continue
            self.expanded += 1
            if self.expanded > self.budget:
                self.fail(token.line, token.column, f"#define expansion grows beyond "
                          f"{self.budget} tokens (a macro that doubles itself?)")
            body = self.macros.get(item.text) if item.kind == "id" else None
            if body is not None and item.text not in active:
                cond = self.unsure.get(item.text, token.cond)
                stack.append(iter([t._replace(line=token.line, column=token.column,
                                              start=token.start, end=token.end, cond=cond)
                                   for t in body]))
                names.append(item.text)
                active.add(item.text)
                continue
            out.append(item)


# -------------------------------------------------------------------- evaluating


class _Unknown(Exception):
    """An identifier with no value: a variable, named in the error."""

    def __init__(self, name: str, token: Token | None = None) -> None:
        super().__init__(name)
        self.name, self.token = name, token


_BINARY = {"||": 1, "&&": 2, "|": 3, "^": 4, "&": 5, "==": 6, "!=": 6, "<": 7, ">": 7,
           "<=": 7, ">=": 7, "<<": 8, ">>": 8, "+": 9, "-": 9, "*": 10, "/": 10, "%": 10}
_INTEGER_TYPES = frozenset({"GLenum", "GLint", "GLuint", "GLboolean", "GLsizei", "GLshort",
                            "GLushort", "GLbyte", "GLubyte", "GLbitfield", "int", "unsigned",
                            "signed", "long", "short", "char", "bool", "size_t"})
_FLOAT_TYPES = frozenset({"GLfloat", "GLdouble", "GLclampf", "GLclampd", "float", "double"})
_TYPE_WORDS = _INTEGER_TYPES | _FLOAT_TYPES | {"const", "volatile", "static"}
_INT_LITERAL = re.compile(r"(0[xX][0-9A-Fa-f]+|0[0-7]*|[1-9][0-9]*)(?:[uU](?:ll|LL|[lL])?|"
                          r"(?:ll|LL|[lL])[uU]?)?")
_FLOAT_LITERAL = re.compile(r"((?:[0-9]+\.[0-9]*|\.[0-9]+)(?:[eE][-+]?[0-9]+)?|"
                            r"[0-9]+[eE][-+]?[0-9]+)[fFlL]?")


def _literal(token: Token) -> int | float:
    text = token.text
    if _INT_LITERAL.fullmatch(text):
        digits = _INT_LITERAL.fullmatch(text).group(1)  # type: ignore[union-attr]
        if len(digits) > 24:
            raise _EvalError(token, f"the integer {clip(text, 40)} is beyond ±2**64")
        if digits[:2] in ("0x", "0X"):
            value = int(digits, 16)
        else:
            value = int(digits, 8) if digits.startswith("0") else int(digits)
        return _checked(value, token)
    if _FLOAT_LITERAL.fullmatch(text):
        return _checked(float(_FLOAT_LITERAL.fullmatch(text).group(1)), token)  # type: ignore
    raise _EvalError(token, f"{clip(text, 40)!r} is not a C number (write 1.0f, 0.5f or 1)")


class _EvalError(Exception):
    """What C rejects or what overflows (``syntax``: not an expression at all)."""

    def __init__(self, token: Token | None, message: str, syntax: bool = False) -> None:
        super().__init__(message)
        self.token, self.message, self.syntax = token, message, syntax


def _checked(value: int | float, token: Token | None) -> int | float:
    if isinstance(value, int):
        if abs(value) > MAX_INT:
            raise _EvalError(token, "an integer beyond ±2**64")
    elif math.isnan(value):
        raise _EvalError(token, "a result that is not a number (NaN)")
    elif math.isinf(value):
        raise _EvalError(token, "a number too large for a float (infinite)")
    return value


def _truncate(value: int | float, token: Token | None) -> int:
    if isinstance(value, float):
        if abs(value) >= 2.0**63:
            raise _EvalError(token, f"{value:g} does not fit an integer type")
        return int(value)
    return value


def _apply(op: str, a: int | float, b: int | float, token: Token) -> int | float:
    if op in ("/", "%") and b == 0:
        raise _EvalError(token, "a division by zero")
    if op == "+":
        return _checked(a + b, token)
    if op == "-":
        return _checked(a - b, token)
    if op == "*":
        return _checked(a * b, token)
    if op == "/":
        if isinstance(a, int) and isinstance(b, int):  # C truncates toward zero
            q = abs(a) // abs(b)
            return q if (a < 0) == (b < 0) else -q
        return _checked(a / b, token)
    if op in ("==", "!=", "<", ">", "<=", ">="):
        return int({"==": a == b, "!=": a != b, "<": a < b, ">": a > b, "<=": a <= b,
                    ">=": a >= b}[op])
    if op == "&&":
        return int(bool(a) and bool(b))
    if op == "||":
        return int(bool(a) or bool(b))
    if not (isinstance(a, int) and isinstance(b, int)):
        raise _EvalError(token, f"'{op}' needs integers")
    if op == "%":
        q = abs(a) // abs(b)
        return a - b * (q if (a < 0) == (b < 0) else -q)
    if op in ("<<", ">>"):
        if not 0 <= b < 64:
            raise _EvalError(token, f"a shift by {b} (0..63 allowed)")
        return _checked(a << b if op == "<<" else a >> b, token)
    return {"&": a & b, "|": a | b, "^": a ^ b}[op]


def evaluate_tokens(tokens: Sequence[Token],
                    lookup: Callable[[str], float | None]) -> int | float:
    """A C constant expression: numbers, names (``lookup``; None: unknown → ``_Unknown``),
    unary ``- + ! ~``, casts, ``* / % + - << >> < > <= >= == != & ^ | && ||`` and
    parentheses, nested at most :data:`MAX_DEPTH` deep. Raises ``_EvalError`` (token,
    message) for arithmetic that C rejects or that overflows, never a Python error."""
    if len(tokens) == 1:  # the common case, a name or a number: no parser needed
        only = tokens[0]
        if only.kind == "num":
            return _literal(only)
        if only.kind == "id":
            value = lookup(only.text)
            if value is None:
                raise _Unknown(only.text, only)
            return value
    pos = 0
    n = len(tokens)

    def peek() -> Token | None:
        return tokens[pos] if pos < n else None

    def error(message: str) -> _EvalError:
        tok = peek() or (tokens[-1] if tokens else None)
        return _EvalError(tok, message, syntax=True)

    def is_cast() -> bool:
        j = pos + 1
        if j >= n or tokens[j].text not in _TYPE_WORDS:
            return False
        while j < n and (tokens[j].text in _TYPE_WORDS or tokens[j].text == "*"):
            j += 1
        return j < n and tokens[j].text == ")"

    def unary(depth: int) -> int | float:
        nonlocal pos
        ops: list[tuple[str, Token]] = []
        while True:
            tok = peek()
            if tok is None:
                raise error("an expression that ends too early")
            if len(ops) + depth > MAX_DEPTH:
                raise _EvalError(tok, f"more than {MAX_DEPTH} nested parentheses, signs or "
                                      "casts")
            if tok.kind == "op" and tok.text in ("-", "+", "!", "~"):
                ops.append((tok.text, tok))
                pos += 1
            elif tok.text == "(" and is_cast():
                pos += 1
                words = []
                while tokens[pos].text != ")":
                    words.append(tokens[pos].text)
                    pos += 1
                pos += 1
                cast = "*" if "*" in words else (
                    "int" if any(w in _INTEGER_TYPES for w in words) else "float")
                ops.append((cast, tok))
            else:
                break
        value = primary(depth + len(ops))
        for op, tok in reversed(ops):
            if op == "-":
                value = _checked(-value, tok)
            elif op == "!":
                value = int(not value)
            elif op == "~":
                if not isinstance(value, int):
                    raise _EvalError(tok, "'~' needs an integer")
                value = ~value
            elif op == "int":
                value = _truncate(value, tok)
            elif op == "float":
                value = float(value)
        return value

    def primary(depth: int) -> int | float:
        nonlocal pos
        tok = peek()
        if tok is None:
            raise error("an expression that ends too early")
        pos += 1
        if tok.text == "(" and tok.kind == "op":
            value = binary(1, depth + 1)
            close = peek()
            if close is None or close.text != ")":
                raise _EvalError(close or tok, "a '(' without its ')'", syntax=True)
            pos += 1
            return value
        if tok.kind == "num":
            return _literal(tok)
        if tok.kind == "id":
            value = lookup(tok.text)
            if value is None:
                raise _Unknown(tok.text, tok)
            return value
        raise _EvalError(tok, f"unexpected {clip(tok.text, 20)!r}", syntax=True)

    def binary(min_prec: int, depth: int) -> int | float:
        nonlocal pos
        left = unary(depth)
        while True:
            tok = peek()
            prec = _BINARY.get(tok.text) if tok is not None and tok.kind == "op" else None
            if prec is None or prec < min_prec:
                return left
            pos += 1
            right = binary(prec + 1, depth)
            left = _apply(tok.text, left, right, tok)  # type: ignore[union-attr]

    if not tokens:
        raise _EvalError(None, "an empty expression", syntax=True)
    value = binary(1, 0)
    if pos != n:
        raise _EvalError(tokens[pos], f"unexpected {clip(tokens[pos].text, 20)!r}",
                         syntax=True)
    return value


def evaluate_expression(text: str, variables: Mapping[str, float] | None = None) -> int | float:
    """A constant C expression over numbers and GL names (see :func:`evaluate_tokens`);
    raises :class:`CSourceError` with line and column."""
    names = dict(variables or {})
    tokens = _Lexer(text, names).tokens()
    try:
        return evaluate_tokens(tokens, lambda name: names.get(name, GL_NAMES.get(name)))
    except _Unknown as exc:
        raise CSourceError(_where(exc.token, f"{exc.name!r} has no value")) from None
    except _EvalError as exc:
        raise CSourceError(_where(exc.token, exc.message)) from None


def _where(token: Token | None, message: str) -> str:
    if token is None:
        return message
    return f"line {token.line}, column {token.column}: {message}"


# ------------------------------------------------------------------- the reader


@dataclass(frozen=True)
class Statement:
    text: str  # as written, whitespace collapsed and cut to 80 characters
    line: int  # where it starts (1-based)


@dataclass(frozen=True)
class ParsedC:
    """What :func:`read_c` found: the configuration, the statements it skipped, the state."""

    config: CombinerConfig
    ignored: tuple[Statement, ...]
    calls: int  # combiner calls replayed
    state: GLState  # the whole GL state the calls left (for parse_c(…, state=…))

    def ignored_lines(self, limit: int = 8) -> str:
        """The skipped statements' lines for a note: "4, 9, 12 and 120 more" (bounded)."""
        lines = [str(s.line) for s in self.ignored[:limit]]
        more = len(self.ignored) - len(lines)
        return ", ".join(lines) + (f" and {more} more" if more > 0 else "")


_LOOPS = {"for": "a for loop", "while": "a while loop", "do": "a do loop",
          "switch": "a switch", "goto": "a goto", "case": "a case label",
          "default": "a default label", "break": "a break", "continue": "a continue"}


class _Reader:
    def __init__(self, text: str, constants: Mapping[str, tuple[float, ...]],
                 variables: Mapping[str, float], aliases: Mapping[str, str],
                 state: GLState) -> None:
        self.constants, self.variables, self.aliases = constants, variables, aliases
        self.text = text
        self.tokens = _Lexer(text, variables).tokens()
        self.match = _matching(self.tokens)
        self.profile = state.profile
        self.stages = list(state.stages)
        self.final = list(state.final_inputs)
        self.num_stages = state.num_stages
        self.clamp = state.color_sum_clamp
        self.colors = list(state.constant_colors)
        self.per_stage = state.per_stage_constants
        self.touched: set[int] = set()
        self.alias_names = {re.split(r"->|\.|::", name)[-1] for name in aliases}
        self.arrays: dict[str, tuple[float, ...] | None] = {}
        self.ignored: list[Statement] = []
        self.calls = 0
        self.last_line = 1

    # -- walking the statements

    def run(self) -> None:
        toks, n = self.tokens, len(self.tokens)
        stack: list[int] = []  # _THEN, _BLOCK, _IF_BLOCK
        pos = 0
        while pos < n:
            tok = toks[pos]
            text = tok.text
            if tok.kind == "op" and text == "{":
                stack.append(_BLOCK)
                pos += 1
            elif tok.kind == "op" and text == "}":
                while stack and stack[-1] == _THEN:
                    stack.pop()
                kind = stack.pop() if stack else _BLOCK
                pos += 1
                if kind == _IF_BLOCK and self._is(pos, "else"):
                    pos = self._skip(pos + 1)
                pos = self._finish(pos, stack)
            elif tok.kind == "op" and text == ";":
                pos = self._finish(pos + 1, stack)
            elif tok.kind == "id" and text == "if":
                taken, body = self._condition(pos)
                if taken is None:  # unknown, but no combiner call depends on it: skipped
                    end = self._skip(pos)
                    self._skipped(pos, end)
                    pos = self._finish(end, stack)
                elif taken:
                    if self._is(body, "{"):
                        stack.append(_IF_BLOCK)
                        pos = body + 1
                    else:
                        stack.append(_THEN)
                        pos = body
                else:
                    pos = self._skip(body)
                    if self._is(pos, "else"):
                        pos += 1
                    else:
                        pos = self._finish(pos, stack)
            elif tok.kind == "id" and text == "else":
                raise CSourceError(f"line {tok.line}, column {tok.column}: an else without "
                                   "its if")
            elif tok.kind == "id" and text in _LOOPS:
                end = self._skip(pos) if text not in ("goto", "break", "continue") else \
                    self._simple_end(pos)[0] + 1
                if text in ("case", "default") or self._has_call(pos, end) or (
                        text == "goto" and self._has_call(0, n)):
                    raise CSourceError(
                        f"line {tok.line}: {_LOOPS[text]}: this reader replays straight-line "
                        "code and follows if/else on known variables only; write the calls "
                        "out (or read the setup another way)")
                self._skipped(pos, end)  # no combiner call in it: it changes nothing here
                pos = self._finish(end, stack)
            else:
                end, cut = self._simple_end(pos)
                if end > pos:
                    self._statement(pos, end)
                pos = end if cut else end + 1
                if not cut:
                    pos = self._finish(pos, stack)

    def _is(self, pos: int, text: str) -> bool:
        return pos < len(self.tokens) and self.tokens[pos].text == text and \
            self.tokens[pos].kind in ("op", "id")

    def _finish(self, pos: int, stack: list[int]) -> int:
        """A statement ended: close the single-statement if-branches it completes."""
        while stack and stack[-1] == _THEN:
            stack.pop()
            if self._is(pos, "else"):
                pos = self._skip(pos + 1)
        return pos

    def _simple_end(self, pos: int) -> tuple[int, bool]:
        """Where a statement ends: at its ';' (False), or before a '{' or '}' (True)."""
        toks, match, n = self.tokens, self.match, len(self.tokens)
        j = pos
        while j < n:
            tok = toks[j]
            if tok.kind == "op":
                text = tok.text
                if text in "([" and match[j] > j:
                    j = match[j] + 1
                    continue
                if text == "{":
                    if j > pos and toks[j - 1].text in ("=", "return") and match[j] > j:
                        j = match[j] + 1  # an initialiser
                        continue
                    return j, True
                if text == "}":
                    return j, True
                if text == ";":
                    return j, False
            j += 1
        return n, True

    def _skip(self, i: int) -> int:
        """The end of the statement at ``i``, not run (an untaken branch)."""
        toks, match, n = self.tokens, self.match, len(self.tokens)
        pending: list[str] = []
        while True:
            while i < n and toks[i].kind == "id":
                word = toks[i].text
                if word in ("if", "for", "while", "switch") and self._is(i + 1, "(") \
                        and match[i + 1] > i:
                    if word == "if":
                        pending.append("if")
                    i = match[i + 1] + 1
                elif word == "do":
                    pending.append("do")
                    i += 1
                else:
                    break
            if i >= n:
                return n
            if self._is(i, "{") and match[i] > i:
                i = match[i] + 1
            else:
                while i < n and not self._is(i, ";") and not self._is(i, "}"):
                    i = match[i] + 1 if toks[i].text in "([{" and match[i] > i else i + 1
                i += self._is(i, ";")
            while pending:
                top = pending.pop()
                if top == "if" and self._is(i, "else"):
                    i += 1
                    break
                if top == "do" and self._is(i, "while") and self._is(i + 1, "(") \
                        and match[i + 1] > i:
                    i = match[i + 1] + 1
                    i += self._is(i, ";")
            else:
                return i

    def _has_call(self, start: int, end: int) -> bool:
        """Whether tokens[start:end] may hold a combiner call (one that changes state)."""
        toks = self.tokens
        for k in range(start, min(end, len(toks))):
            tok = toks[k]
            if tok.kind != "id":
                continue
            if tok.text in self.alias_names:
                return True
            if tok.text.endswith(CALLS):
                if not tok.text.endswith(("glEnable", "glDisable")):
                    return True
                arg = toks[k + 2].text if k + 2 < len(toks) else ""
                if arg in ("GL_PER_STAGE_CONSTANTS_NV", "GL_COLOR_SUM_CLAMP_NV") or \
                        not arg.startswith("GL_"):
                    return True
        return False

    def _skipped(self, first: int, end: int) -> None:
        end = min(end, len(self.tokens))
        if end > first:
            self.ignored.append(Statement(clip(self._source(first, end), 80),
                                          self.tokens[first].line))

    def _condition(self, pos: int) -> tuple[bool | None, int]:
        tok = self.tokens[pos]
        if not self._is(pos + 1, "(") or self.match[pos + 1] < 0:
            raise CSourceError(f"line {tok.line}, column {tok.column}: an if without its "
                               "( condition )")
        close = self.match[pos + 1]
        cond = self.tokens[pos + 2:close]
        shown = clip(self._source(pos, close + 1), 60)
        try:
            value = evaluate_tokens(cond, self._name)
        except _Unknown as exc:
            if not self._has_call(pos, self._skip(pos)):
                return None, close + 1
            raise CSourceError(
                f"line {tok.line}: {shown}: {exc.name!r} has no value; give it (variables="
                f"{{{exc.name!r}: …}}, or --define {exc.name}=VALUE; this reader follows an "
                "if only when it knows the condition, it never runs both branches)") from None
        except _EvalError as exc:
            raise CSourceError(_where(exc.token or tok, f"{shown}: {exc.message}")) from None
        return bool(value), close + 1

    def _name(self, name: str) -> float | None:
        if name in self.variables:
            return self.variables[name]
        return GL_NAMES.get(name)

    def _source(self, first: int, end: int) -> str:
        return self.text[self.tokens[first].start:self.tokens[end - 1].end]

    # -- one statement

    def _statement(self, first: int, end: int) -> None:
        toks = self.tokens[first:end]
        call = self._call(toks)
        if call is not None:
            name, args = call
            cond = next((t.cond for t in toks if t.cond), None)  # under an undecidable #if
            if cond:
                raise CSourceError(
                    f"line {toks[0].line}: {name} lies under {cond}, whose condition this "
                    "reader cannot know; pass the macro as variables={…: 1} or {…: 0}")
            self.last_line = toks[0].line
            _Call(self, name, args, toks[0]).replay()
            return
        if not self._array(toks):
            self.ignored.append(Statement(clip(self._source(first, end), 80), toks[0].line))

    def _call(self, toks: list[Token]) -> tuple[str, list[list[Token]]] | None:
        """(the combiner call, its arguments) if the statement is one, else None."""
        if toks[-1].text != ")":
            return None  # a call ends with its ')'
        i = 0
        while len(toks) > 3 and toks[0].text == "(" and toks[1].text == "void" \
                and toks[2].text == ")" and i < 2:
            toks, i = toks[3:], i + 1  # (void)glFoo(…)
        for _ in range(MAX_WRAPPERS + 1):
            callee, rest = _callee(toks)
            if not callee or not rest or rest[0].text != "(" or rest[-1].text != ")" \
                    or _close(rest, 0) != len(rest) - 1:
                return None
            args = _split(rest[1:-1])
            name = self._resolve(callee)
            if name is not None:
                return name, args
            # A wrapper: GLCALL(glCombinerInputNV, …) or CHECK(glCombinerInputNV(…)).
            if not args:
                return None
            inner, after = _callee(args[0])
            if inner and not after and self._resolve(inner) is not None:
                return self._resolve(inner), args[1:]  # type: ignore[return-value]
            if len(args) != 1:
                return None
            toks = args[0]
        return None

    def _resolve(self, callee: list[Token]) -> str | None:
        full = "".join(t.text for t in callee)
        last = callee[-1].text
        for key in (full, last):
            if key in self.aliases:
                return self.aliases[key]
        return next((c for c in CALLS if last.endswith(c)), None)

    def _array(self, toks: list[Token]) -> bool:
        """``[qualifiers] type name[N] = {…}`` of constants: remembered for the calls that
        pass ``name``. Arithmetic C rejects is an error; other initialisers are skipped."""
        if toks[-1].text != "}":
            return False
        eq = next((i for i, t in enumerate(toks) if t.text == "=" and t.kind == "op"), -1)
        head, init = toks[:eq], toks[eq + 1:]
        if eq < 3 or head[-1].text != "]" or not init or init[0].text != "{" \
                or _close(init, 0) != len(init) - 1:
            return False
        bracket = max((i for i, t in enumerate(head) if t.text == "["), default=-1)
        if bracket < 1 or head[bracket - 1].kind != "id":
            return False
        name = head[bracket - 1].text
        try:
            self.arrays[name] = tuple(float(v) for v in self._elements(init, None))
        except (_Unknown, _Syntax):
            self.arrays[name] = None  # not constants: a later call names the variable
            return False
        return True

    def _elements(self, init: list[Token], call: _Call | None) -> list[int | float]:
        items = _split(init[1:-1])
        if items and not items[-1]:
            items = items[:-1]  # {1, 2, 3, 4,}
        values = []
        for item in items:
            if not item:
                if call is None:
                    raise _Syntax
                raise CSourceError(_where(init[0], f"{call.name}: an empty value in {{…}}"))
            try:
                values.append(evaluate_tokens(item, self._name))
            except _EvalError as exc:
                if exc.syntax and call is None:
                    raise _Syntax from None
                where = f"{call.name}: " if call else ""
                raise CSourceError(_where(exc.token or init[0], where + exc.message)) from None
        return values


class _Syntax(Exception):
    """An initialiser that is not a list of constant expressions (skipped, not an error)."""


_THEN, _BLOCK, _IF_BLOCK = 0, 1, 2


def _matching(tokens: Sequence[Token]) -> list[int]:
    """For each bracket token the index of its partner (-1 if none): one linear pass."""
    match = [-1] * len(tokens)
    stack: list[int] = []
    pairs = {")": "(", "]": "[", "}": "{"}
    for i, tok in enumerate(tokens):
        if tok.kind != "op":
            continue
        if tok.text in "([{":
            stack.append(i)
        elif tok.text in pairs:
            while stack and tokens[stack[-1]].text != pairs[tok.text]:
                stack.pop()  # an unclosed bracket of another kind
            if stack:
                j = stack.pop()
                match[i], match[j] = j, i
    return match


def _close(toks: Sequence[Token], i: int) -> int:
    depth = 0
    for j in range(i, len(toks)):
        text = toks[j].text
        if toks[j].kind != "op":
            continue
        if text in "([{":
            depth += 1
        elif text in ")]}":
            depth -= 1
            if depth == 0:
                return j
    return -1


def _split(toks: Sequence[Token]) -> list[list[Token]]:
    """Top-level comma-separated pieces (an empty input: no pieces)."""
    if not toks:
        return []
    parts: list[list[Token]] = [[]]
    depth = 0
    for tok in toks:
        if tok.kind == "op":
            if tok.text in "([{":
                depth += 1
            elif tok.text in ")]}":
                depth -= 1
            elif tok.text == "," and depth == 0:
                parts.append([])
                continue
        parts[-1].append(tok)
    return parts


def _callee(toks: Sequence[Token]) -> tuple[list[Token], list[Token]]:
    """A qualified name at the start (``a->b.c::glX``) and what follows it."""
    i = 0
    if i < len(toks) and toks[i].text == "::":
        i += 1
    if i >= len(toks) or toks[i].kind != "id":
        return [], list(toks)
    i += 1
    while i + 1 < len(toks) and toks[i].text in ("->", ".", "::") and toks[i + 1].kind == "id":
        i += 2
    return list(toks[:i]), list(toks[i:])


class _Call:
    """One call being replayed: evaluates its arguments, names it in errors."""

    def __init__(self, reader: _Reader, name: str, args: list[list[Token]], at: Token) -> None:
        self.reader, self.name, self.args, self.at = reader, name, args, at
        self.line = at.line
        wanted = _SIGNATURES[name]
        if len(args) != len(wanted):
            self.fail(f"takes {len(wanted)} arguments ({', '.join(wanted)}), got {len(args)}")
        empty = next((i for i, a in enumerate(args) if not a), None)
        if empty is not None:
            self.fail(f"{self._param(empty)} is empty")

    def fail(self, message: str, token: Token | None = None) -> None:
        where = f"line {self.line}" if token is None else \
            f"line {token.line}, column {token.column}"
        raise CSourceError(f"{where}: {self.name}: {message}")

    def _param(self, index: int) -> str:
        return f"argument {index + 1} ({_SIGNATURES[self.name][index]})"

    def _text(self, index: int) -> str:
        arg = self.args[index]
        return clip(self.reader.text[arg[0].start:arg[-1].end], 60)

    def value(self, index: int) -> int | float:
        try:
            return evaluate_tokens(self.args[index], self.reader._name)
        except _Unknown as exc:
            self.fail(f"{self._param(index)} is {clip(exc.name, 40)!r}, a variable or a name "
                      "this reader does not know; write the GL name or the number, or pass "
                      "it in variables=")
        except _EvalError as exc:
            self.fail(f"{self._param(index)} {self._text(index)!r}: {exc.message}",
                      exc.token or self.args[index][0])
        raise AssertionError  # fail() raised

    def enum(self, index: int, table: Mapping[object, int], what: str):  # noqa: ANN201
        value = self.value(index)
        for member, member_value in table.items():
            if member_value == value:
                return member
        name = _NAME_OF.get(value) if isinstance(value, int) else None
        self.fail(f"{self._param(index)} is {name or clip(repr(value), 30)}, not {what}")

    def stage(self, index: int) -> int:
        value = self.value(index) - COMBINER0
        if value != int(value) or not 0 <= value < MAX_COMBINERS:
            self.fail(f"{self._param(index)} {self._text(index)!r} is not GL_COMBINER0_NV.."
                      "GL_COMBINER7_NV")
        stage = int(value)
        self.guard(lambda: check_stage_index(stage, self.reader.profile))
        return stage

    def flag(self, index: int) -> bool:
        value = self.value(index)
        if value not in (0, 1):
            self.fail(f"{self._param(index)} must be GL_TRUE or GL_FALSE")
        return bool(value)

    def guard(self, check: Callable[[], object]) -> None:
        try:
            check()
        except CSourceError:
            raise
        except CombinerError as exc:
            self.fail(str(exc))

    def vector(self, index: int, integer: bool) -> list[float]:
        """A ``params`` pointer: ``{…}``, ``(GLfloat[]){…}``, a named constant or array."""
        arg = self.args[index]
        toks = arg
        if toks[0].text == "(":  # a compound literal's type or a pointer cast
            close = _close(toks, 0)
            if close > 0 and all(t.text in _TYPE_WORDS or t.text in ("[", "]", "*")
                                 or t.kind == "num" for t in toks[1:close]):
                toks = toks[close + 1:]
        if toks and toks[0].text == "{":
            if _close(toks, 0) != len(toks) - 1:
                self.fail(f"{self._param(index)} {self._text(index)!r} is not a list of "
                          "values", toks[0])
            try:
                values = [float(v) for v in self.reader._elements(toks, self)]
            except _Unknown as exc:
                self.fail(f"{self._param(index)} {self._text(index)!r} holds "
                          f"{clip(exc.name, 40)!r}, a non-constant")
        else:
            while toks and toks[0].text == "&":
                toks = toks[1:]
            if len(toks) == 4 and toks[1].text == "[" and toks[2].text == "0" and \
                    toks[3].text == "]":
                toks = toks[:1]
            name = toks[0].text if len(toks) == 1 and toks[0].kind == "id" else None
            if name is not None and name in self.reader.constants:
                values = list(self.reader.constants[name])
            elif name is not None and self.reader.arrays.get(name) is not None:
                values = list(self.reader.arrays[name])  # type: ignore[arg-type]
            elif name is not None and name in self.reader.variables:
                values = [float(self.reader.variables[name])]
            else:
                shown = clip(name or self._text(index), 40)
                self.fail(f"{self._param(index)} is {shown!r}, a variable; pass its value as "
                          f"constants={{{shown!r}: (r, g, b, a)}}")
        if integer:  # glCombinerParameterivNV colours: the full int range maps to [0, 1]
            values = [v / 2147483647 for v in values]
        return values

    def color(self, index: int, integer: bool) -> RGBA:
        values = self.vector(index, integer)
        if len(values) != 4:
            self.fail(f"{self._param(index)}: a constant colour needs 4 values (RGBA), got "
                      f"{len(values)}")
        return clamp_color(values)

    # -- the calls

    def replay(self) -> None:
        r = self.reader
        name = self.name
        if name in ("glEnable", "glDisable"):
            self._enable(name == "glEnable")
            return
        r.calls += 1
        if name == "glCombinerInputNV":
            stage = self.stage(0)
            portion = self.enum(1, {RGB: 0x1907, ALPHA: 0x1906}, "GL_RGB or GL_ALPHA")
            variable = self.enum(2, {v: _VARIABLE_VALUES[v] for v in GENERAL_VARIABLES},
                                 "GL_VARIABLE_A_NV..GL_VARIABLE_D_NV")
            inp = CombinerInput(self.enum(3, _REGISTER_VALUES, "a combiner register"),
                                self.enum(4, _MAPPING_VALUES, "an input mapping"),
                                self.enum(5, _COMPONENT_VALUES, "GL_RGB, GL_ALPHA or GL_BLUE"))
            self.guard(lambda: check_input(stage, portion, variable, inp, r.profile))
            part = r.stages[stage].portion(portion)
            inputs = list(part.inputs)
            inputs[GENERAL_VARIABLES.index(variable)] = inp
            self._set(stage, portion, replace(part, inputs=tuple(inputs)))
        elif name == "glCombinerOutputNV":
            stage = self.stage(0)
            portion = self.enum(1, {RGB: 0x1907, ALPHA: 0x1906}, "GL_RGB or GL_ALPHA")
            regs = [self.enum(i, _REGISTER_VALUES, "a combiner register") for i in (2, 3, 4)]
            out = CombinerOutput(*regs, self.enum(5, _SCALE_VALUES, "an output scale"),
                                 self.enum(6, _BIAS_VALUES, "an output bias"),
                                 self.flag(7), self.flag(8), self.flag(9))
            self.guard(lambda: check_output(stage, portion, out, r.profile))
            self._set(stage, portion, replace(r.stages[stage].portion(portion), output=out))
        elif name == "glFinalCombinerInputNV":
            variable = self.enum(0, {v: _VARIABLE_VALUES[v] for v in FINAL_VARIABLES},
                                 "GL_VARIABLE_A_NV..GL_VARIABLE_G_NV")
            inp = CombinerInput(self.enum(1, _REGISTER_VALUES, "a combiner register"),
                                self.enum(2, _MAPPING_VALUES, "an input mapping"),
                                self.enum(3, _COMPONENT_VALUES, "GL_RGB, GL_ALPHA or GL_BLUE"))
            self.guard(lambda: check_final_input(variable, inp, r.profile))
            r.final[FINAL_VARIABLES.index(variable)] = inp
        elif name == "glCombinerStageParameterfvNV":
            self.guard(lambda: _require_combiners2(r.profile, name))
            stage = self.stage(0)
            index = {0x852A: 0, 0x852B: 1}.get(self.value(1))  # type: ignore[call-overload]
            if index is None:
                self.fail(f"{self._param(1)} must be GL_CONSTANT_COLOR0_NV or "
                          "GL_CONSTANT_COLOR1_NV")
            constants = list(r.stages[stage].constants)
            constants[index] = self.color(2, integer=False)
            r.stages[stage] = replace(r.stages[stage], constants=tuple(constants))
        else:
            self._parameter()

    def _set(self, stage: int, portion: Component, part: PortionState) -> None:
        r = self.reader
        key = "rgb" if portion is RGB else "alpha"
        r.stages[stage] = replace(r.stages[stage], **{key: part})
        r.touched.add(stage)

    def _enable(self, on: bool) -> None:
        r = self.reader
        try:
            cap = evaluate_tokens(self.args[0], r._name)
        except _Unknown:
            cap = None  # glEnable(GL_BLEND) and the like
        except _EvalError as exc:
            self.fail(f"{self._param(0)} {self._text(0)!r}: {exc.message}",
                      exc.token or self.args[0][0])
        if cap == REGISTER_COMBINERS:
            r.calls += 1
        elif cap == PER_STAGE_CONSTANTS:
            if on:
                self.guard(lambda: _require_combiners2(r.profile, "GL_PER_STAGE_CONSTANTS_NV"))
            r.per_stage = on
            r.calls += 1
        elif cap == COLOR_SUM_CLAMP:
            self.fail("GL_COLOR_SUM_CLAMP_NV is not a glEnable capability (GL raises "
                      "GL_INVALID_ENUM and changes nothing); set it with "
                      "glCombinerParameteriNV(GL_COLOR_SUM_CLAMP_NV, GL_TRUE)")
        else:
            r.ignored.append(Statement(f"{self.name}({self._text(0)})", self.line))

    def _parameter(self) -> None:
        r = self.reader
        name = self.name
        pname = self.value(0)
        vector = name.endswith("vNV")
        if pname in (0x852A, 0x852B):
            if not vector:
                self.fail("a constant colour is set with glCombinerParameterfvNV (4 values)")
            r.colors[0 if pname == 0x852A else 1] = self.color(1, name.endswith("ivNV"))
            return
        if pname not in (NUM_GENERAL_COMBINERS, COLOR_SUM_CLAMP):
            self.fail(f"{self._param(0)} must be GL_NUM_GENERAL_COMBINERS_NV, "
                      "GL_COLOR_SUM_CLAMP_NV or GL_CONSTANT_COLORi_NV")
        if vector:
            values = self.vector(1, integer=False)
            if len(values) < 1:
                self.fail("params holds no value")
            value: float = values[0]
        else:
            value = self.value(1)
        if pname == NUM_GENERAL_COMBINERS:
            if value != int(value) or not 1 <= value <= r.profile.general_combiners:
                self.fail(f"GL_NUM_GENERAL_COMBINERS_NV = {clip(repr(value), 30)}: "
                          f"{r.profile.name} allows 1..{r.profile.general_combiners}")
            r.num_stages = int(value)
        else:
            r.clamp = bool(value)


def _require_combiners2(profile: HardwareProfile, what: str) -> None:
    if not profile.per_stage_constants:
        raise CombinerError(f"{what} is NV_register_combiners2, which {profile.name} lacks "
                            "(use the GeForce3 profile)")


# ------------------------------------------------------------ checking the API


def _finite(value: object, what: str) -> float:
    if isinstance(value, bool) or not isinstance(value, Real):
        raise CArgumentTypeError(f"{what} must be a number, not {clip(repr(value), 40)}")
    if isinstance(value, int):
        if abs(value) > MAX_INT:
            raise CArgumentError(f"{what} is an integer beyond ±2**64 "
                                 f"({len(str(abs(value)))} digits)")
        return value  # type: ignore[return-value]
    number = float(value)
    if not math.isfinite(number):
        raise CArgumentError(f"{what} is {number}; colours and variables must be finite")
    return number


def _check_constants(constants: object) -> dict[str, tuple[float, ...]]:
    if constants is None:
        return {}
    if not isinstance(constants, Mapping):
        raise CArgumentTypeError("constants must map names to (r, g, b, a), not "
                                 f"{type(constants).__name__}")
    checked = {}
    for name, value in constants.items():
        if not isinstance(name, str) or not name.isidentifier():
            raise CArgumentError(f"constants: {clip(repr(name), 40)} is not a C name")
        what = f"constants[{clip(repr(name), 40)}]"
        if isinstance(value, (str, bytes, Mapping)) or not isinstance(value, Iterable):
            raise CArgumentTypeError(f"{what} must be 1 to 4 numbers such as (r, g, b, a), "
                                     f"not {clip(repr(value), 40)}")
        items = list(islice(value, 5))
        if not 1 <= len(items) <= 4:
            raise CArgumentError(f"{what} must hold 1 to 4 numbers (r, g, b, a), got "
                                 f"{'more than 4' if len(items) > 4 else 'none'}")
        checked[name] = tuple(float(_finite(x, f"{what}[{i}]")) for i, x in enumerate(items))
    return checked


def _check_variables(variables: object) -> dict[str, float]:
    if variables is None:
        return {}
    if not isinstance(variables, Mapping):
        raise CArgumentTypeError("variables must map names to numbers, not "
                                 f"{type(variables).__name__}")
    checked = {}
    for name, value in variables.items():
        if not isinstance(name, str) or not name.isidentifier():
            raise CArgumentError(f"variables: {clip(repr(name), 40)} is not a C name")
        if isinstance(value, bool):
            value = int(value)
        checked[name] = _finite(value, f"variables[{name!r}]")
    return checked


def _check_aliases(aliases: object) -> dict[str, str]:
    if aliases is None:
        return {}
    if not isinstance(aliases, Mapping):
        raise CArgumentTypeError("aliases must map names to GL calls, not "
                                 f"{type(aliases).__name__}")
    checked = {}
    for name, call in aliases.items():
        if not isinstance(name, str) or not re.fullmatch(
                r"(?:::)?[A-Za-z_]\w*(?:(?:->|\.|::)[A-Za-z_]\w*)*", name):
            raise CArgumentError(f"aliases: {clip(repr(name), 40)} is not a C function name "
                                 "(such as rc::input or r->SetInput)")
        if call not in CALLS:
            raise CArgumentError(f"aliases[{name!r}] is {clip(repr(call), 40)}, not one of "
                                 f"{', '.join(CALLS)}")
        checked[name] = call
    return checked


def _check_state(state: object, profile: HardwareProfile | None) -> GLState:
    if state is None:
        return initial_state(profile or GEFORCE3)
    if isinstance(state, ParsedC):
        state = state.state
    if isinstance(state, CombinerConfig):
        state = state_of(state)
    if not isinstance(state, GLState):
        raise CArgumentTypeError("state must be a CombinerConfig, a ParsedC or a GLState, not "
                                 f"{type(state).__name__}")
    if profile is not None and profile != state.profile:
        raise CArgumentError(f"state is for {state.profile.name}, profile is {profile.name}; "
                             "retarget the configuration first")
    return state


# ------------------------------------------------------------------- the entry points


def read_c(text: str, constants: Mapping[str, Sequence[float]] | None = None, *,
           profile: HardwareProfile | None = None, state: object = None,
           aliases: Mapping[str, str] | None = None,
           variables: Mapping[str, float] | None = None) -> ParsedC:
    """Replay the register-combiner calls in C ``text``; see :func:`parse_c`."""
    if not isinstance(text, str):
        raise CArgumentTypeError(f"text must be a str, not {type(text).__name__}")
    start = _check_state(state, profile)
    reader = _Reader(text, _check_constants(constants), _check_variables(variables),
                     _check_aliases(aliases), start)
    reader.run()
    end = GLState(reader.profile, tuple(reader.stages), tuple(reader.final),
                  reader.num_stages, reader.clamp, tuple(reader.colors),  # type: ignore[arg-type]
                  reader.per_stage)
    beyond = sorted(s for s in reader.touched if s >= end.num_stages)
    if beyond:
        initial = " (GL's initial value)" if end.num_stages == start.num_stages == 1 else ""
        raise CSourceError(
            f"after the last call (line {reader.last_line}): general combiner stage "
            f"{beyond[-1]} is configured but GL_NUM_GENERAL_COMBINERS_NV is "
            f"{end.num_stages}{initial}, so GL would skip it; set "
            f"glCombinerParameteriNV(GL_NUM_GENERAL_COMBINERS_NV, {beyond[-1] + 1})")
    try:
        config = config_of(end)
    except CombinerError as exc:
        raise CSourceError(f"after the last call (line {reader.last_line}): {exc}") from None
    return ParsedC(config, tuple(reader.ignored), reader.calls, end)


def parse_c(text: str, constants: Mapping[str, Sequence[float]] | None = None, *,
            profile: HardwareProfile | None = None, state: object = None,
            aliases: Mapping[str, str] | None = None,
            variables: Mapping[str, float] | None = None) -> CombinerConfig:
    """The register-combiner configuration that the C calls in ``text`` set up.

    The calls run on GL's initial state (:func:`initial_state`, the specifications'
    tables) or on ``state`` — a configuration, or ``read_c(…).state`` for the exact GL
    state — as engines set combiners up in several functions. ``constants`` gives the
    RGBA values of colour arrays passed by name (``glCombinerParameterfvNV(
    GL_CONSTANT_COLOR0_NV, lightColor)``); arrays initialised in the text are read too.
    ``variables`` gives values of names used in arguments, ``#if`` and ``if``
    conditions (``{"specularPower": 10}``); ``aliases`` maps wrapper names to the call
    they make (``{"rc::parameter": "glCombinerParameterfvNV"}``). ``profile`` defaults
    to the state's, else the GeForce3. Statements that are not combiner calls are
    skipped (:func:`read_c` lists them). ``parse_c(c_source(cfg), profile=cfg.profile)
    == cfg``. Raises :class:`CSourceError` naming the line.
    """
    return read_c(text, constants, profile=profile, state=state, aliases=aliases,
                  variables=variables).config


# -------------------------------------------------------------------- printing C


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
    combiner inputs. Each line is valid C; :func:`parse_c` reads them back to the same
    configuration, and :func:`c_source` wraps them into a complete function.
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
    ``<GL/glext.h>``, and :func:`parse_c` reads it back to the same configuration."""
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
