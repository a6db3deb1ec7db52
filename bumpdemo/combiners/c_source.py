"""Reading register-combiner setups from C or C++ source: :func:`parse_c`.

The reader takes straight-line code as engines and demos wrote it — the extension's
calls with any prefix (``qgl…``, ``pgl…``, ``obj->gl…``), comments, calls spread over
lines, other statements in between — and replays the calls on a
:class:`~.builder.CombinerSetup`, so every error the extension would raise is raised,
naming the call and its line. Arguments are evaluated like the C compiler would:
``GL_*`` names have their header values, so ``GL_COMBINER0_NV + 2``,
``GL_TEXTURE0`` and ``0x84C1`` all work. docs/combiners.md lists what is covered.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, replace

from .builder import CombinerSetup
from .config import CombinerConfig
from .profiles import GEFORCE3, HardwareProfile
from .reads import reads_color_sum
from .registers import (
    FINAL_VARIABLES,
    GENERAL_VARIABLES,
    Bias,
    Component,
    Register,
    Scale,
    Variable,
)
from .registers import Mapping as InputMapping
from .validation import CombinerError


class CSourceError(CombinerError):
    """C source that cannot be read as register-combiner calls (names the line)."""


# ----------------------------------------------------------------- header values

_REGISTER_VALUES: dict[Register, int] = {
    Register.ZERO: 0, Register.CONSTANT_COLOR0: 0x852A, Register.CONSTANT_COLOR1: 0x852B,
    Register.FOG: 0x0B60, Register.PRIMARY_COLOR: 0x852C, Register.SECONDARY_COLOR: 0x852D,
    Register.TEXTURE0: 0x84C0, Register.TEXTURE1: 0x84C1, Register.TEXTURE2: 0x84C2,
    Register.TEXTURE3: 0x84C3, Register.SPARE0: 0x852E, Register.SPARE1: 0x852F,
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
    "NULL": 0, "GL_REGISTER_COMBINERS_NV": REGISTER_COMBINERS,
    "GL_PER_STAGE_CONSTANTS_NV": PER_STAGE_CONSTANTS,
    "GL_NUM_GENERAL_COMBINERS_NV": NUM_GENERAL_COMBINERS,
    "GL_COLOR_SUM_CLAMP_NV": COLOR_SUM_CLAMP,
}
"""The ``GL_*`` names the calls take, with their values from ``glext.h``."""

_NAME_OF: dict[int, str] = {}
for _name, _value in GL_NAMES.items():
    _NAME_OF.setdefault(_value, _name)

# ------------------------------------------------------------------------ lexing

_CALLS = ("glCombinerParameterfvNV", "glCombinerParameterivNV", "glCombinerParameterfNV",
          "glCombinerParameteriNV", "glCombinerInputNV", "glCombinerOutputNV",
          "glFinalCombinerInputNV", "glCombinerStageParameterfvNV", "glEnable", "glDisable")
_CALL = re.compile(r"^(?:[A-Za-z_]\w*\s*(?:->|\.|::)\s*)*([A-Za-z_]\w*)\s*\((.*)\)$", re.S)
_ARRAY = re.compile(r"^(?:[A-Za-z_]\w*\s+)*\**([A-Za-z_]\w*)\s*\[\s*\w*\s*\]\s*=\s*\{(.*)\}$",
                    re.S)
_TOKEN = re.compile(r"\s*(?:(0[xX][0-9A-Fa-f]+[uUlL]*)|(\d+\.?\d*(?:[eE][-+]?\d+)?|\.\d+"
                    r"(?:[eE][-+]?\d+)?)[fFuUlL]*|([A-Za-z_]\w*)|(\S))")
_CASTS = frozenset({"GLenum", "GLint", "GLuint", "GLfloat", "GLboolean", "GLdouble", "int",
                    "unsigned", "float", "double", "const", "GLclampf"})


@dataclass(frozen=True)
class Statement:
    text: str  # comments removed, whitespace collapsed
    line: int  # where it starts (1-based)


def _strip_comments(text: str) -> str:
    """Comments, string literals and preprocessor lines blanked out, newlines kept."""
    def blank(match: re.Match[str]) -> str:
        return re.sub(r"[^\n]", " ", match.group(0))

    pattern = r"/\*.*?\*/|//[^\n]*|\"(?:\\.|[^\"\\\n])*\"|^[ \t]*#[^\n]*"
    return re.sub(pattern, blank, text, flags=re.S | re.M)


def statements(text: str) -> list[Statement]:
    """The code split at ``;``, ``{`` and ``}`` outside parentheses and initialisers."""
    code = _strip_comments(text)
    result: list[Statement] = []
    start, depth, braces = 0, 0, 0

    def cut(end: int) -> None:
        piece = code[start:end]
        if piece.strip():
            first = start + len(piece) - len(piece.lstrip())
            result.append(Statement(" ".join(piece.split()), code.count("\n", 0, first) + 1))

    for i, ch in enumerate(code):
        if ch == "(":
            depth += 1
        elif ch == ")":
            depth = max(0, depth - 1)
        elif ch == "{" and (depth or braces or code[start:i].rstrip().endswith("=")):
            braces += 1  # an initialiser: {…} inside a call or after '='
        elif ch == "}" and braces:
            braces -= 1
        elif ch in ";{}" and not depth:
            cut(i)
            start = i + 1
    cut(len(code))
    return result


def split_arguments(text: str) -> list[str]:
    parts, depth, current = [], 0, []
    for ch in text:
        if ch in "({[":
            depth += 1
        elif ch in ")}]":
            depth -= 1
        if ch == "," and depth == 0:
            parts.append("".join(current).strip())
            current = []
        else:
            current.append(ch)
    last = "".join(current).strip()
    if last or parts:
        parts.append(last)
    return parts


# -------------------------------------------------------------------- evaluating


class _Unknown(Exception):
    """An identifier with no value: a variable, named in the error."""

    def __init__(self, name: str) -> None:
        super().__init__(name)
        self.name = name


def evaluate_expression(text: str) -> float:
    """A constant C expression over numbers and GL names: + − * / ( ) and casts."""
    tokens = [next(g for g in m.groups() if g is not None) if any(m.groups()) else ""
              for m in _TOKEN.finditer(text)]
    tokens = [t for t in tokens if t]
    pos = 0

    def peek() -> str:
        return tokens[pos] if pos < len(tokens) else ""

    def take() -> str:
        nonlocal pos
        pos += 1
        return tokens[pos - 1]

    def atom() -> float:
        token = take() if pos < len(tokens) else ""
        if token == "(":
            if peek() in _CASTS:  # a cast: (GLenum) x, (const GLfloat) x
                while peek() in _CASTS or peek() == "*":
                    take()
                if take() != ")":
                    raise ValueError("bad cast")
                return atom()
            value = expr()
            if take() != ")":
                raise ValueError("unbalanced parentheses")
            return value
        if token in ("-", "+"):
            return -atom() if token == "-" else atom()
        if re.fullmatch(r"0[xX][0-9A-Fa-f]+[uUlL]*", token):
            return int(token.rstrip("uUlL"), 16)
        if re.fullmatch(r"[\d.][\d.eE+-]*", token):
            return float(token) if re.search(r"[.eE]", token) else int(token)
        if re.fullmatch(r"[A-Za-z_]\w*", token):
            if token in GL_NAMES:
                return GL_NAMES[token]
            raise _Unknown(token)
        raise ValueError(f"unexpected {token or 'end'!r}")

    def term() -> float:
        value = atom()
        while peek() in ("*", "/"):
            op, right = take(), atom()
            value = value * right if op == "*" else value / right
        return value

    def expr() -> float:
        value = term()
        while peek() in ("+", "-"):
            op, right = take(), term()
            value = value + right if op == "+" else value - right
        return value

    value = expr()
    if pos != len(tokens):
        raise ValueError(f"unexpected {tokens[pos]!r}")
    return value


# ------------------------------------------------------------------- the reader


@dataclass(frozen=True)
class ParsedC:
    """What :func:`read_c` found: the configuration and the statements it skipped."""

    config: CombinerConfig
    ignored: tuple[Statement, ...]
    calls: int  # combiner calls replayed


_PARAMS = ("stage", "portion", "variable", "input", "mapping", "usage", "abOutput",
           "cdOutput", "sumOutput", "scale", "bias", "abDotProduct", "cdDotProduct", "muxSum",
           "pname", "param", "params", "cap")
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


class _Call:
    """One call being replayed: evaluates its arguments, names it in errors."""

    def __init__(self, name: str, args: list[str], line: int,
                 arrays: Mapping[str, Sequence[float]]) -> None:
        self.name, self.args, self.line, self.arrays = name, args, line, arrays
        wanted = _SIGNATURES[name]
        if len(args) != len(wanted):
            self.fail(f"takes {len(wanted)} arguments ({', '.join(wanted)}), got {len(args)}")

    def fail(self, message: str) -> None:
        raise CSourceError(f"line {self.line}: {self.name}: {message}")

    def _param(self, index: int) -> str:
        return f"argument {index + 1} ({_SIGNATURES[self.name][index]})"

    def value(self, index: int) -> float:
        try:
            return evaluate_expression(self.args[index])
        except _Unknown as exc:
            self.fail(f"{self._param(index)} is {exc.name!r}, a variable or a name this "
                      "reader does not know; write the GL name or the number")
        except (ValueError, ZeroDivisionError) as exc:
            self.fail(f"{self._param(index)} {self.args[index]!r} is not a constant "
                      f"expression ({exc})")
        raise AssertionError  # fail() raised

    def enum(self, index: int, table: Mapping[object, int], what: str):  # noqa: ANN201
        value = self.value(index)
        for member, member_value in table.items():
            if member_value == value:
                return member
        name = _NAME_OF.get(int(value), hex(int(value)))
        self.fail(f"{self._param(index)} is {name}, not {what}")

    def stage(self, index: int) -> int:
        value = self.value(index) - COMBINER0
        if value != int(value) or not 0 <= value < MAX_COMBINERS:
            self.fail(f"{self._param(index)} {self.args[index]!r} is not GL_COMBINER0_NV.."
                      "GL_COMBINER7_NV")
        return int(value)

    def flag(self, index: int) -> bool:
        value = self.value(index)
        if value not in (0, 1):
            self.fail(f"{self._param(index)} must be GL_TRUE or GL_FALSE")
        return bool(value)

    def vector(self, index: int, constants: Mapping[str, Sequence[float]],
               integer: bool) -> list[float]:
        """A ``params`` pointer: an initialiser ``{…}``, a named constant or a local array."""
        text = re.sub(r"^\(\s*(?:const\s+)?\w+\s*\[\s*\d*\s*\]\s*\)\s*", "", self.args[index])
        if text.startswith("{") and text.endswith("}"):
            try:
                values = [evaluate_expression(x) for x in split_arguments(text[1:-1])]
            except (_Unknown, ValueError) as exc:
                self.fail(f"{self._param(index)} {text!r} holds a non-constant ({exc})")
        else:
            name = re.sub(r"^&\s*|\s*\[\s*0\s*\]$", "", text).strip()
            if name in constants:
                values = [float(x) for x in constants[name]]
            elif name in self.arrays:
                values = list(self.arrays[name])
            else:
                self.fail(f"{self._param(index)} is {name!r}, a variable; pass its value as "
                          f"constants={{{name!r}: (r, g, b, a)}}")
        if integer:  # glCombinerParameterivNV colours: the full int range maps to [0, 1]
            values = [v / 2147483647 for v in values]
        return values


def read_c(text: str, constants: Mapping[str, Sequence[float]] | None = None, *,
           profile: HardwareProfile = GEFORCE3) -> ParsedC:
    """Replay the register-combiner calls in C ``text`` on ``profile``; see :func:`parse_c`."""
    constants = dict(constants or {})
    setup = CombinerSetup(profile)
    arrays: dict[str, list[float]] = {}
    ignored: list[Statement] = []
    clamp_set = False
    last_line = 1
    calls = 0
    for statement in statements(text):
        match = _CALL.match(statement.text)
        name = next((c for c in _CALLS if match and match.group(1).endswith(c)), None)
        if match is None or name is None:
            array = _ARRAY.match(statement.text)
            if array:
                try:
                    arrays[array.group(1)] = [evaluate_expression(x)
                                              for x in split_arguments(array.group(2))]
                    continue
                except (_Unknown, ValueError):
                    pass
            ignored.append(statement)
            continue
        call = _Call(name, split_arguments(match.group(2)), statement.line, arrays)
        last_line = statement.line
        try:
            handled = _replay(call, setup, constants)
        except CSourceError:
            raise
        except CombinerError as exc:
            raise CSourceError(f"line {call.line}: {name}: {exc}") from None
        if handled is None:
            ignored.append(statement)
        else:
            calls += 1
        clamp_set = clamp_set or handled == "clamp"
    try:
        config = setup.build()
    except CombinerError as exc:
        raise CSourceError(f"after the last call (line {last_line}): {exc}") from None
    if not clamp_set and reads_color_sum(config):  # GL's initial GL_COLOR_SUM_CLAMP_NV
        config = replace(config, final=replace(config.final, color_sum_clamp=False))
    return ParsedC(config, tuple(ignored), calls)


def _replay(call: _Call, setup: CombinerSetup,
            constants: Mapping[str, Sequence[float]]) -> str | None:
    """Apply one call; returns what it set (``"clamp"`` for the colour-sum clamp), or None
    for a ``glEnable``/``glDisable`` of something other than the combiners."""
    name = call.name
    if name == "glCombinerInputNV":
        setup.input(call.stage(0), call.enum(1, _COMPONENT_VALUES, "GL_RGB or GL_ALPHA"),
                    call.enum(2, {v: _VARIABLE_VALUES[v] for v in GENERAL_VARIABLES},
                              "GL_VARIABLE_A_NV..GL_VARIABLE_D_NV"),
                    call.enum(3, _REGISTER_VALUES, "a combiner register"),
                    call.enum(4, _MAPPING_VALUES, "an input mapping"),
                    call.enum(5, _COMPONENT_VALUES, "GL_RGB, GL_ALPHA or GL_BLUE"))
        return "input"
    if name == "glCombinerOutputNV":
        reg = lambda i: call.enum(i, _REGISTER_VALUES, "a combiner register")  # noqa: E731
        setup.output(call.stage(0), call.enum(1, _COMPONENT_VALUES, "GL_RGB or GL_ALPHA"),
                     ab=reg(2), cd=reg(3), sum=reg(4),
                     scale=call.enum(5, _SCALE_VALUES, "an output scale"),
                     bias=call.enum(6, _BIAS_VALUES, "an output bias"),
                     ab_dot=call.flag(7), cd_dot=call.flag(8), mux=call.flag(9))
        return "output"
    if name == "glFinalCombinerInputNV":
        setup.final_input(call.enum(0, {v: _VARIABLE_VALUES[v] for v in FINAL_VARIABLES},
                                    "GL_VARIABLE_A_NV..GL_VARIABLE_G_NV"),
                          call.enum(1, _REGISTER_VALUES, "a combiner register"),
                          call.enum(2, _MAPPING_VALUES, "an input mapping"),
                          call.enum(3, _COMPONENT_VALUES, "GL_RGB, GL_ALPHA or GL_BLUE"))
        return "final"
    if name in ("glEnable", "glDisable"):
        try:
            cap = evaluate_expression(call.args[0])
        except (_Unknown, ValueError):
            return None  # glEnable(GL_BLEND) and the like
        on = name == "glEnable"
        actions: dict[float, Callable[[], object]] = {
            REGISTER_COMBINERS: lambda: None,
            PER_STAGE_CONSTANTS: lambda: setup.per_stage_constants(on),
            COLOR_SUM_CLAMP: lambda: setup.color_sum_clamp(on),
        }
        if cap not in actions:
            return None
        actions[cap]()
        return "clamp" if cap == COLOR_SUM_CLAMP else "enable"
    if name == "glCombinerStageParameterfvNV":
        stage, pname = call.stage(0), call.value(1)
        index = {_REGISTER_VALUES[Register.CONSTANT_COLOR0]: 0,
                 _REGISTER_VALUES[Register.CONSTANT_COLOR1]: 1}.get(pname)
        if index is None:
            call.fail(f"{call._param(1)} must be GL_CONSTANT_COLOR0_NV or GL_CONSTANT_COLOR1_NV")
        setup.stage_constant(stage, index, call.vector(2, constants, integer=False))
        return "stage constant"
    # glCombinerParameter{i,f,iv,fv}NV
    pname = call.value(0)
    vector = name.endswith("vNV")
    if pname in (_REGISTER_VALUES[Register.CONSTANT_COLOR0],
                 _REGISTER_VALUES[Register.CONSTANT_COLOR1]):
        if not vector:
            call.fail("a constant colour is set with glCombinerParameterfvNV (4 values)")
        index = 0 if pname == _REGISTER_VALUES[Register.CONSTANT_COLOR0] else 1
        setup.constant_color(index, call.vector(1, constants, integer=name.endswith("ivNV")))
        return "constant"
    if pname not in (NUM_GENERAL_COMBINERS, COLOR_SUM_CLAMP):
        call.fail(f"{call._param(0)} must be GL_NUM_GENERAL_COMBINERS_NV, "
                  "GL_COLOR_SUM_CLAMP_NV or GL_CONSTANT_COLORi_NV")
    if vector:
        values = call.vector(1, constants, integer=False)
        if len(values) < 1:
            call.fail("params holds no value")
        value = values[0]
    else:
        value = call.value(1)
    if pname == NUM_GENERAL_COMBINERS:
        if value != int(value):
            call.fail(f"GL_NUM_GENERAL_COMBINERS_NV must be a whole number, not {value}")
        setup.num_general_combiners(int(value))
        return "stages"
    setup.color_sum_clamp(bool(value))
    return "clamp"


def parse_c(text: str, constants: Mapping[str, Sequence[float]] | None = None, *,
            profile: HardwareProfile = GEFORCE3) -> CombinerConfig:
    """The register-combiner configuration that the C calls in ``text`` set up.

    ``constants`` gives the RGBA values of colour arrays passed by name
    (``glCombinerParameterfvNV(GL_CONSTANT_COLOR0_NV, lightColor)``); arrays initialised
    in the text itself are read too. Statements that are not combiner calls are skipped
    (:func:`read_c` lists them). State starts as :class:`~.builder.CombinerSetup`'s
    (inputs ZERO, outputs DISCARD), so ``parse_c(gl_calls(cfg), profile=cfg.profile) ==
    cfg``. Raises :class:`CSourceError` naming the call and line.
    """
    return read_c(text, constants, profile=profile).config
