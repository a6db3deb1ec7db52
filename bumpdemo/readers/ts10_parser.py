"""nvparse's ``!!TS1.0`` texture-shader scripts (ts1.0_tokens.l, ts1.0_grammar.y,
ts1.0_inst.cpp, ts1.0_inst_list.cpp): :func:`parse_ts` reads one into the texture-shader
state the script's calls leave, with nvparse's own behaviours, each reported as a warning.
"""

from __future__ import annotations

import difflib
import re
import sys
from collections.abc import Iterator
from dataclasses import dataclass
from typing import NamedTuple

from ..combiners.registers import EXPAND_NORMAL, UNSIGNED_IDENTITY
from ..texture_shaders.state import NUM_UNITS, CullMode, Operation, TextureShaderState
from ..texture_shaders.state import initial_state as initial_ts_state
from .rc10_tokens import shown
from .ts_texenv import (
    TSSourceError,
    nvparse_call,
    set_bias,
    set_const_eye,
    set_cull_modes,
    set_mapping,
    set_matrix,
    set_operation,
    set_previous,
    set_scale,
)

HEADER = "!!TS1.0"
MAX_SCRIPT_CHARS = 1 << 20
"""A script longer than this is refused before it is read (period scripts are < 2 KB)."""

Op = Operation


@dataclass(frozen=True)
class Instruction:
    """One nvparse instruction: the operation its Invoke sets, its arguments, and the
    bits nvparse validates with (TSP_SET_INSTRUCTION_ENUM: id, stage, dependent, noOutput)."""

    name: str
    operation: Operation
    args: str  # "" | "cull" | "tex" | "offset" | "offset_scale" | "mapped" | "mapped_eye"
    group: int
    position: int
    dependent: bool
    no_output: bool

    @property
    def group_size(self) -> int:
        return _GROUP_SIZES.get(self.group, 1)


def _table() -> dict[str, Instruction]:
    rows: list[Instruction] = []

    def add(name: str, op: Op, args: str, group: int, position: int = 0,
            dependent: bool = False, no_output: bool = False) -> None:
        rows.append(Instruction(name, op, args, group, position, dependent, no_output))

    add("nop", Op.NONE, "", 0, no_output=True)
    for group, (name, op) in enumerate(
            (("texture_1d", Op.TEXTURE_1D), ("texture_2d", Op.TEXTURE_2D),
             ("texture_rectangle", Op.TEXTURE_RECTANGLE), ("texture_3d", Op.TEXTURE_3D),
             ("texture_cube_map", Op.TEXTURE_CUBE_MAP)), start=1):
        add(name, op, "", group)
    add("cull_fragment", Op.CULL_FRAGMENT, "cull", 6, no_output=True)
    add("pass_through", Op.PASS_THROUGH, "", 7)
    add("dependent_ar", Op.DEPENDENT_AR_TEXTURE_2D, "tex", 8, dependent=True)
    add("dependent_gb", Op.DEPENDENT_GB_TEXTURE_2D, "tex", 9, dependent=True)
    add("offset_2d", Op.OFFSET_TEXTURE_2D, "offset", 10, dependent=True)
    add("offset_2d_scale", Op.OFFSET_TEXTURE_2D_SCALE, "offset_scale", 11, dependent=True)
    add("offset_rectangle", Op.OFFSET_TEXTURE_RECTANGLE, "offset", 12, dependent=True)
    add("offset_rectangle_scale", Op.OFFSET_TEXTURE_RECTANGLE_SCALE, "offset_scale", 13,
        dependent=True)
    dp = Op.DOT_PRODUCT
    groups = [
        (14, "dot_product_2d", (dp, Op.DOT_PRODUCT_TEXTURE_2D), (True, False)),
        (15, "dot_product_rectangle", (dp, Op.DOT_PRODUCT_TEXTURE_RECTANGLE), (True, False)),
        (16, "dot_product_depth_replace", (dp, Op.DOT_PRODUCT_DEPTH_REPLACE), (True, False)),
        # ts1.0_inst.cpp: dot_product_3d_3of3 sets DOT_PRODUCT_TEXTURE_2D (a quirk).
        (17, "dot_product_3d", (dp, dp, Op.DOT_PRODUCT_TEXTURE_2D), (True, True, False)),
        (18, "dot_product_cube_map", (dp, dp, Op.DOT_PRODUCT_TEXTURE_CUBE_MAP),
         (True, True, False)),
        (19, "dot_product_reflect_cube_map_eye_from_qs",
         (dp, dp, Op.DOT_PRODUCT_REFLECT_CUBE_MAP), (True, True, False)),
        (20, "dot_product_reflect_cube_map_const_eye",
         (dp, dp, Op.DOT_PRODUCT_CONST_EYE_REFLECT_CUBE_MAP), (True, True, False)),
        (21, "dot_product_cube_map_and_reflect_cube_map_eye_from_qs",
         (dp, Op.DOT_PRODUCT_DIFFUSE_CUBE_MAP, Op.DOT_PRODUCT_REFLECT_CUBE_MAP),
         (True, False, False)),
        (22, "dot_product_cube_map_and_reflect_cube_map_const_eye",
         (dp, Op.DOT_PRODUCT_DIFFUSE_CUBE_MAP, Op.DOT_PRODUCT_CONST_EYE_REFLECT_CUBE_MAP),
         (True, False, False)),
    ]
    for group, stem, ops, no_outputs in groups:
        size = len(ops)
        for position, (op, no_output) in enumerate(zip(ops, no_outputs, strict=True)):
            args = "mapped_eye" if position == 0 and "const_eye" in stem else "mapped"
            add(f"{stem}_{position + 1}of{size}", op, args, group, position, True, no_output)
    return {row.name: row for row in rows}


_GROUP_SIZES = {14: 2, 15: 2, 16: 2, **{g: 3 for g in range(17, 23)}}
INSTRUCTIONS: dict[str, Instruction] = _table()
"""nvparse's 38 ``!!TS1.0`` instructions by name."""

_CULL_WORDS = {"GEQUAL_TO_ZERO": CullMode.GEQUAL, "LESS_THAN_ZERO": CullMode.LESS}
_TEX_WORDS = {"tex0": 0, "tex1": 1, "tex2": 2}  # ts1.0_tokens.l knows no tex3

# ---------------------------------------------------------------- the lexer


@dataclass(frozen=True)
class Token:
    kind: str  # "word" | "number" | "punct" | "end"
    text: str
    line: int
    column: int


_NUMBER = re.compile(r"[+-]?(?:[0-9]+\.[0-9]*|[0-9]*\.[0-9]+|[0-9]+)(?![A-Za-z0-9_])")
_WORD = re.compile(r"[A-Za-z0-9_]+")
_SKIP_ONE = r"[ \t\r\n]+|//[^\n]*|\#[^\n]*|/\*.*?\*/|!!TS1\.0"
_SKIP = re.compile(f"(?:{_SKIP_ONE})++" if sys.version_info >= (3, 11) else _SKIP_ONE, re.S)


def _fail(token: Token, message: str) -> TSSourceError:
    return TSSourceError(f"line {token.line}, column {token.column}: {message}")


def _tokens(text: str) -> Iterator[Token]:
    """ts1.0_tokens.l: ``/* */``, ``//`` and ``#`` comments, a ``!!TS1.0`` eaten anywhere,
    ``( ) ; ,``, numbers without exponents and words."""
    line, line_start, pos, n = 1, 0, 0, len(text)
    while True:
        while (skip := _SKIP.match(text, pos)) is not None:
            end = skip.end()
            newlines = text.count("\n", pos, end)
            if newlines:
                line += newlines
                line_start = text.rindex("\n", pos, end) + 1
            pos = end
        column = pos - line_start + 1
        if text.startswith("/*", pos):
            raise TSSourceError(f"line {line}, column {column}: a /* comment is never closed "
                                "(nvparse: end-of-file in comment)")
        if pos >= n:
            yield Token("end", "end of script", line, column)
            return
        if (m := _NUMBER.match(text, pos)) is not None:
            yield Token("number", m.group(), line, column)
        elif (m := _WORD.match(text, pos)) is not None:
            yield Token("word", m.group(), line, column)
        elif text[pos] in "();,":
            yield Token("punct", text[pos], line, column)
            pos += 1
            continue
        else:
            raise TSSourceError(f"line {line}, column {column}: unexpected character "
                                f"{text[pos]!r}")
        pos = m.end()


# ---------------------------------------------------------------- the grammar


@dataclass(frozen=True)
class _Parsed:
    inst: Instruction
    token: Token
    tex: int | None = None  # the texVariable argument
    expand: bool = False
    numbers: tuple[float, ...] = ()
    culls: tuple[CullMode, ...] = ()


class ParsedTS(NamedTuple):
    """What :func:`parse_ts` read: the state the script's calls leave, nvparse's own
    behaviours met on the way (one line each), and the instructions in order."""

    state: TextureShaderState
    warnings: tuple[str, ...]
    instructions: tuple[str, ...]


class _Reader:
    def __init__(self, text: str) -> None:
        self.tokens = _tokens(text)
        self.token = next(self.tokens)

    def advance(self) -> Token:
        token, self.token = self.token, next(self.tokens)
        return token

    def expect(self, text: str, what: str) -> Token:
        if self.token.text != text or self.token.kind != "punct":
            raise _fail(self.token, f"expected {what}, found {shown(self.token.text)}")
        return self.advance()

    def program(self) -> list[_Parsed]:
        parsed: list[_Parsed] = []
        while self.token.kind != "end":
            parsed.append(self.instruction())
            self.expect(";", f"';' after {parsed[-1].inst.name}(…)")
            if len(parsed) > NUM_UNITS:
                raise _fail(parsed[-1].token, f"a fifth instruction: the GeForce3 has "
                            f"{NUM_UNITS} texture shader stages (nvparse: too many "
                            "instructions)")
        if not parsed:
            raise _fail(self.token, "the script holds no instruction (one per texture unit, "
                        "such as texture_2d();)")
        return parsed

    def instruction(self) -> _Parsed:
        token = self.token
        inst = INSTRUCTIONS.get(token.text) if token.kind == "word" else None
        if inst is None:
            close = difflib.get_close_matches(token.text, INSTRUCTIONS, n=1)
            hint = f"; did you mean {close[0]}?" if close else \
                " (TS1.0 instructions: nop, texture_2d, offset_2d, dot_product_… )"
            raise _fail(token, f"unknown instruction {shown(token.text)}{hint}")
        self.advance()
        self.expect("(", f"'(' after {inst.name}")
        args: dict[str, object] = {}
        if inst.args == "cull":
            args["culls"] = tuple(self.cull(i) for i in range(4))
        elif inst.args in ("tex", "offset", "offset_scale"):
            args["tex"] = self.tex(inst)
            count = {"tex": 0, "offset": 4, "offset_scale": 6}[inst.args]
            args["numbers"] = tuple(self.number(inst) for _ in range(count))
        elif inst.args in ("mapped", "mapped_eye"):
            args["expand"], args["tex"] = self.mapped(inst)
            if inst.args == "mapped_eye":
                args["numbers"] = tuple(self.number(inst) for _ in range(3))
        self.expect(")", f"')' closing {inst.name}(…)")
        return _Parsed(inst, token, **args)  # type: ignore[arg-type]

    def comma(self, inst: Instruction) -> None:
        self.expect(",", f"',' between {inst.name}'s arguments")

    def cull(self, index: int) -> CullMode:
        if index:
            self.expect(",", "',' between cull_fragment's four modes")
        mode = _CULL_WORDS.get(self.token.text)
        if mode is None:
            raise _fail(self.token, f"cull_fragment takes GEQUAL_TO_ZERO or LESS_THAN_ZERO for "
                        f"s, t, r and q, not {shown(self.token.text)}")
        self.advance()
        return mode

    def tex(self, inst: Instruction) -> int:
        token = self.token
        if token.text not in _TEX_WORDS:
            extra = " (nvparse's lexer knows no tex3: a stage reads earlier units)" \
                if re.fullmatch(r"tex\d+", token.text) else ""
            raise _fail(token, f"{inst.name} reads tex0, tex1 or tex2, not "
                        f"{shown(token.text)}{extra}")
        self.advance()
        return _TEX_WORDS[token.text]

    def mapped(self, inst: Instruction) -> tuple[bool, int]:
        if self.token.text == "expand":
            self.advance()
            self.expect("(", "'(' after expand")
            tex = self.tex(inst)
            self.expect(")", "')' closing expand(…)")
            return True, tex
        return False, self.tex(inst)

    def number(self, inst: Instruction) -> float:
        self.comma(inst)
        if self.token.kind != "number":
            raise _fail(self.token, f"{inst.name} takes a number here, not "
                        f"{shown(self.token.text)}")
        return float(self.advance().text)


# ---------------------------------------------------------------- Validate and Invoke


def _validate(parsed: list[_Parsed], warnings: list[str]) -> None:
    """InstList::Validate, with its errors that leave no meaning refused, the others
    reported as nvparse reports them and applied as nvparse applies them."""
    for i, p in enumerate(parsed):
        inst, where = p.inst, f"line {p.token.line}: {p.inst.name}"
        if inst.position > i:
            raise _fail(p.token, f"{inst.name} on texture unit {i} needs the group's earlier "
                        f"instructions on the units before (nvparse: prior stage missing)")
        first = parsed[i - inst.position].inst
        if first.group != inst.group:
            warnings.append(f"{where} follows {first.name}, not its own group's first "
                            "instruction (nvparse reports 'stage mismatch' and applies it)")
        if inst.position + 1 < inst.group_size:
            following = parsed[i + 1].inst if i + 1 < len(parsed) else None
            if following is None or following.group != inst.group:
                warnings.append(f"{where}: the group's later instructions do not follow "
                                "(nvparse does not check this; the stage is applied alone)")
        if inst.dependent and p.tex is not None:
            if p.tex >= i - inst.position:
                first_unit = i - inst.position
                target = "itself" if p.tex == i else "a later unit" if p.tex > i else \
                    f"a unit of its own group (which starts at unit {first_unit})"
                raise _fail(p.token, f"{inst.name} on texture unit {i} reads tex{p.tex}, "
                            f"{target}; a stage reads only units before its group (nvparse: "
                            "invalid texture reference)")
            if parsed[p.tex].inst.no_output:
                warnings.append(f"{where} reads tex{p.tex}, which gives no result "
                                f"({parsed[p.tex].inst.name}; nvparse reports 'no output on "
                                "referenced texture' and applies it)")


def _invoke(parsed: list[_Parsed], state: TextureShaderState,
            warnings: list[str]) -> TextureShaderState:
    """InstList::Invoke: unit i runs instruction i (nop on the units left), each
    Inst::Invoke making its glTexEnv calls in its order."""
    for unit in range(len(parsed), NUM_UNITS):
        state = set_operation(state, unit, Op.NONE)
    for unit, p in enumerate(parsed):
        inst, where = p.inst, f"line {p.token.line}: {p.inst.name}"
        if inst.args in ("mapped", "mapped_eye"):
            mapping = EXPAND_NORMAL if p.expand else UNSIGNED_IDENTITY
            state = nvparse_call(state, unit, where, warnings, set_mapping, mapping)
        state = nvparse_call(state, unit, where, warnings, set_operation, inst.operation)
        if inst.args == "cull":
            state = nvparse_call(state, unit, where, warnings, set_cull_modes, p.culls)
        if p.tex is not None:
            state = nvparse_call(state, unit, where, warnings, set_previous, p.tex)
        if inst.args in ("offset", "offset_scale"):
            state = nvparse_call(state, unit, where, warnings, set_matrix, p.numbers[:4])
        if inst.args == "offset_scale":
            state = nvparse_call(state, unit, where, warnings, set_scale, p.numbers[4])
            state = nvparse_call(state, unit, where, warnings, set_bias, p.numbers[5])
        if inst.operation is Op.DOT_PRODUCT_CONST_EYE_REFLECT_CUBE_MAP:
            state = nvparse_call(state, unit, where, warnings, set_const_eye, (0.0, 0.0, 0.0))
    return state


def _quirks(parsed: list[_Parsed], warnings: list[str]) -> None:
    for p in parsed:
        where = f"line {p.token.line}: {p.inst.name}"
        if p.inst.name == "dot_product_3d_3of3":
            warnings.append(f"{where} sets GL_DOT_PRODUCT_TEXTURE_2D_NV, as nvparse does "
                            "(the spec's 3D dot product is GL_DOT_PRODUCT_TEXTURE_3D_NV)")
        if p.inst.args == "mapped_eye":
            eye = ", ".join(f"{v:g}" for v in p.numbers)
            warnings.append(f"{where}: nvparse ignores the eye ({eye}) and its 3of3 sets "
                            "GL_CONST_EYE_NV to (0, 0, 0)")


def parse_ts(text: str, state: TextureShaderState | None = None) -> ParsedTS:
    """Read an nvparse ``!!TS1.0`` script onto ``state`` (default: GL's initial state).

    As nvparse: unit i runs the script's instruction i and the units after the last run
    ``nop()``; each instruction makes the glTexEnv calls ts1.0_inst.cpp makes (parameters
    it does not set keep their values); GL_TEXTURE_SHADER_NV is never enabled. nvparse's
    behaviours that differ from the spec, or that it applies despite reporting an
    error, are applied and listed in ``warnings``. Raises :class:`TSSourceError` (line
    and column) for text that is not a script nvparse can apply.
    """
    if not isinstance(text, str):
        raise TypeError(f"text must be a str, not {type(text).__name__}")
    if len(text) > MAX_SCRIPT_CHARS:
        raise TSSourceError(f"the script is {len(text)} characters; a !!TS1.0 script holds "
                            f"at most {NUM_UNITS} instructions (limit {MAX_SCRIPT_CHARS})")
    nul = text.find("\0")
    if nul >= 0:
        line = text.count("\n", 0, nul) + 1
        raise TSSourceError(f"line {line}: a NUL byte, where nvparse's lexer would stop "
                            "reading; remove it")
    body = text.removeprefix("\ufeff")
    if not is_ts(body):
        raise TSSourceError("a !!TS1.0 script starts with !!TS1.0")
    start = state if state is not None else initial_ts_state()
    if not isinstance(start, TextureShaderState):
        raise TypeError(f"state must be a TextureShaderState, not {type(start).__name__}")
    parsed = _Reader(body).program()
    warnings: list[str] = []
    _validate(parsed, warnings)
    _quirks(parsed, warnings)
    end = _invoke(parsed, start, warnings)
    warnings.append("nvparse never enables GL_TEXTURE_SHADER_NV: the program around it "
                    f"calls glEnable(GL_TEXTURE_SHADER_NV) (left {'on' if end.enabled else 'off'})")
    return ParsedTS(end, tuple(warnings), tuple(p.inst.name for p in parsed))


def is_ts(text: str) -> bool:
    """Whether ``text`` is a TS1.0 script (its first token is ``!!TS1.0``)."""
    head = text[:4096].removeprefix("\ufeff")
    stripped = re.sub(r"\s+|//[^\n]*|/\*.*?\*/|#[^\n]*", "", head, flags=re.S)
    return stripped.startswith(HEADER)
