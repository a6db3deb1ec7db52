"""Replaying C: :class:`Replay` walks the statements (blocks, ``if``/``else`` on known
variables, skipped statements, constant arrays) and hands each call of its call table
to a :class:`Call`, which evaluates the arguments; plus the checks of the readers'
arguments. Knows no particular GL call: a call table subclasses both.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable, Mapping
from itertools import islice
from numbers import Real

from ..combiners.error import CArgumentError, CSourceError
from ..errors import clip
from .c_expressions import MAX_INT, TYPE_WORDS, EvalError, Unknown, evaluate_tokens, where
from .c_preprocessor import Preprocessor
from .c_tokens import (
    Statement,
    StatementLog,
    Token,
    closing,
    matching,
    run_tokens,
    split_callee,
    split_commas,
)

MAX_WRAPPERS = 8
"""Wrapper calls (``GLCALL(glCall, …)``, ``CHECK(glCall(…))``) unwrapped around one call."""


class CArgumentTypeError(CSourceError, TypeError):
    """An argument of a C reader of the wrong type."""


_LOOPS = {"for": "a for loop", "while": "a while loop", "do": "a do loop",
          "switch": "a switch", "goto": "a goto", "case": "a case label",
          "default": "a default label", "break": "a break", "continue": "a continue"}


class Replay:
    """Walks C statements and replays the calls of a call table; a subclass gives the
    table (:attr:`names`, :attr:`call_names`, :attr:`signatures`, :attr:`call_type`),
    the GL state the calls change and :meth:`changes_state`."""

    names: Mapping[str, float]  # the GL names and their header values
    name_of: Mapping[float, str]  # a value's first GL name, for errors
    call_names: tuple[str, ...]  # the calls replayed (an alias or prefix names one)
    signatures: Mapping[str, tuple[str, ...]]  # each call's parameter names
    call_type: type[Call]

    def __init__(self, text: str, constants: Mapping[str, tuple[float, ...]],
                 variables: Mapping[str, float], aliases: Mapping[str, str]) -> None:
        self.constants, self.variables, self.aliases = constants, variables, aliases
        self.text = text
        self.alias_names = {re.split(r"->|\.|::", name)[-1] for name in aliases}
        pre = Preprocessor(text, variables, self.names, _STOP_WORDS | self.alias_names,
                           self.call_names)
        self.tokens = pre.tokens()
        self.runs = pre.runs
        self.match = matching(self.tokens)
        self.arrays: dict[str, tuple[float, ...] | None] = {}
        self.tables: dict[str, tuple[tuple[float, ...], ...]] = {}  # name[rows][n]
        self.ignored = StatementLog(text)
        self._any_call: bool | None = None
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
            if tok.kind == "run":  # plain statements: they set nothing
                self.ignored.add_run(tok, self.runs[tok.start])
                pos += 1
            elif tok.kind == "op" and text == "{":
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
                        text == "goto" and self._calls_anywhere()):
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
            if tok.text.endswith(self.call_names) and self.changes_state(k):
                return True
        return False

    def _calls_anywhere(self) -> bool:
        if self._any_call is None:
            self._any_call = self._has_call(0, len(self.tokens))
        return self._any_call

    def changes_state(self, k: int) -> bool:
        """Whether the call named by token ``k`` may change the state replayed."""
        return True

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
        cond = self._plain(self.tokens[pos + 2:close])
        shown = clip(self._source(pos, close + 1), 60)
        try:
            value = evaluate_tokens(cond, self.lookup)
        except Unknown as exc:
            if not self._has_call(pos, self._skip(pos)):
                return None, close + 1
            raise CSourceError(
                f"line {tok.line}: {shown}: {exc.name!r} has no value; give it (variables="
                f"{{{exc.name!r}: …}}, or --define {exc.name}=VALUE; this reader follows an "
                "if only when it knows the condition, it never runs both branches)") from None
        except EvalError as exc:
            raise CSourceError(where(exc.token or tok, f"{shown}: {exc.message}")) from None
        return bool(value), close + 1

    def lookup(self, name: str) -> float | None:
        """A name's value: a variable given, else a GL name."""
        if name in self.variables:
            return self.variables[name]
        return self.names.get(name)

    def _source(self, first: int, end: int) -> str:
        return self.text[self.tokens[first].start:self.tokens[end - 1].end]

    # -- one statement

    def _plain(self, toks: list[Token]) -> list[Token]:
        """``toks`` with their runs lexed (runs after a ';' inside brackets)."""
        return run_tokens(self.text, toks) if any(t.kind == "run" for t in toks) else toks

    def _statement(self, first: int, end: int) -> None:
        toks = self._plain(self.tokens[first:end])
        call = self._call(toks)
        if call is not None:
            name, args = call
            cond = next((t.cond for t in toks if t.cond), None)  # under an undecidable #if
            if cond:
                raise CSourceError(
                    f"line {toks[0].line}: {name} lies under {cond}, whose condition this "
                    "reader cannot know; pass the macro as variables={…: 1} or {…: 0}")
            self.last_line = toks[0].line
            self.call_type(self, name, args, toks[0]).replay()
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
            callee, rest = split_callee(toks)
            if not callee or not rest or rest[0].text != "(" or rest[-1].text != ")" \
                    or closing(rest, 0) != len(rest) - 1:
                return None
            args = split_commas(rest[1:-1])
            name = self._resolve(callee)
            if name is not None:
                return name, args
            # A wrapper: GLCALL(glCall, …) or CHECK(glCall(…)).
            if not args:
                return None
            inner, after = split_callee(args[0])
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
        return next((c for c in self.call_names if last.endswith(c)), None)

    def _array(self, toks: list[Token]) -> bool:
        """``[qualifiers] type name[N] = {…}`` (or ``name[R][N] = {{…}, …}``) of constants:
        remembered for the calls that pass ``name`` (or a row ``name[i]``). Arithmetic C
        rejects is an error; other initialisers are skipped."""
        if toks[-1].text != "}":
            return False
        eq = next((i for i, t in enumerate(toks) if t.text == "=" and t.kind == "op"), -1)
        head, init = toks[:eq], toks[eq + 1:]
        if eq < 3 or head[-1].text != "]" or not init or init[0].text != "{" \
                or closing(init, 0) != len(init) - 1:
            return False
        dims: list[list[Token]] = []
        j = len(head)
        while j > 0 and head[j - 1].text == "]" and len(dims) < 3:
            k = j - 1
            while k >= 0 and head[k].text != "[":
                k -= 1
            if k < 0:
                return False
            dims.insert(0, head[k + 1:j - 1])
            j = k
        if j < 1 or head[j - 1].kind != "id" or len(dims) > 2:
            return False
        name = head[j - 1].text
        try:
            if len(dims) == 1:
                self.arrays[name] = tuple(float(v) for v in self.elements(init, None))
            else:
                self.tables[name] = self._rows(init, dims[1])
                self.arrays[name] = None
        except (Unknown, _Syntax):
            self.arrays[name] = None  # not constants: a later call names the variable
            self.tables.pop(name, None)
            return False
        return True

    def _rows(self, init: list[Token], width: list[Token]) -> tuple[tuple[float, ...], ...]:
        """A two-dimensional initialiser: ``{{…}, {…}}`` or flat ``{…}`` in rows of
        ``width``; short rows are filled with zeros, as C fills them."""
        try:
            n = evaluate_tokens(width, self.lookup) if width else 0
        except EvalError:
            raise _Syntax from None
        if n != int(n) or not 1 <= n <= 64:
            raise _Syntax
        n = int(n)
        items = split_commas(init[1:-1])
        if items and not items[-1]:
            items = items[:-1]
        if items and all(item and item[0].text == "{" and closing(item, 0) == len(item) - 1
                         for item in items):
            rows = [[float(v) for v in self.elements(item, None)] for item in items]
        else:
            flat = [float(v) for v in self.elements(init, None)]
            rows = [flat[i:i + n] for i in range(0, len(flat), n)]
        if any(len(row) > n for row in rows):
            raise _Syntax
        return tuple(tuple(row + [0.0] * (n - len(row))) for row in rows)

    def elements(self, init: list[Token], call: Call | None) -> list[int | float]:
        items = split_commas(init[1:-1])
        if items and not items[-1]:
            items = items[:-1]  # {1, 2, 3, 4,}
        values = []
        for item in items:
            if not item:
                if call is None:
                    raise _Syntax
                raise CSourceError(where(init[0], f"{call.name}: an empty value in {{…}}"))
            try:
                values.append(evaluate_tokens(item, self.lookup))
            except EvalError as exc:
                if exc.syntax and call is None:
                    raise _Syntax from None
                prefix = f"{call.name}: " if call else ""
                raise CSourceError(where(exc.token or init[0], prefix + exc.message)) from None
        return values


class _Syntax(Exception):
    """An initialiser that is not a list of constant expressions (skipped, not an error)."""


_THEN, _BLOCK, _IF_BLOCK = 0, 1, 2
_STOP_WORDS = frozenset({"if", "else", *_LOOPS})
"""The words :meth:`Replay.run` handles itself: no run of plain statements holds one."""


class Call:
    """One call being replayed: evaluates its arguments, names it in errors; a subclass
    replays it (:meth:`replay`)."""

    def __init__(self, reader: Replay, name: str, args: list[list[Token]], at: Token) -> None:
        self.reader, self.name, self.args, self.at = reader, name, args, at
        self.line = at.line
        wanted = reader.signatures[name]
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
        return f"argument {index + 1} ({self.reader.signatures[self.name][index]})"

    def _text(self, index: int) -> str:
        arg = self.args[index]
        return clip(self.reader.text[arg[0].start:arg[-1].end], 60)

    def value(self, index: int) -> int | float:
        try:
            return evaluate_tokens(self.args[index], self.reader.lookup)
        except Unknown as exc:
            self.fail(f"{self._param(index)} is {clip(exc.name, 40)!r}, a variable or a name "
                      "this reader does not know; write the GL name or the number, or pass "
                      "it in variables=")
        except EvalError as exc:
            self.fail(f"{self._param(index)} {self._text(index)!r}: {exc.message}",
                      exc.token or self.args[index][0])
        raise AssertionError  # fail() raised

    def enum(self, index: int, table: Mapping[object, int], what: str):  # noqa: ANN201
        value = self.value(index)
        for member, member_value in table.items():
            if member_value == value:
                return member
        name = self.reader.name_of.get(value) if isinstance(value, int) else None
        self.fail(f"{self._param(index)} is {name or clip(repr(value), 30)}, not {what}")

    def flag(self, index: int) -> bool:
        value = self.value(index)
        if value not in (0, 1):
            self.fail(f"{self._param(index)} must be GL_TRUE or GL_FALSE")
        return bool(value)

    def vector(self, index: int, integer: bool) -> list[float]:
        """A ``params`` pointer: ``{…}``, ``(GLfloat[]){…}``, a named constant or array."""
        arg = self.args[index]
        toks = arg
        if toks[0].text == "(":  # a compound literal's type or a pointer cast
            close = closing(toks, 0)
            if close > 0 and all(t.text in TYPE_WORDS or t.text in ("[", "]", "*")
                                 or t.kind == "num" for t in toks[1:close]):
                toks = toks[close + 1:]
        if toks and toks[0].text == "{":
            if closing(toks, 0) != len(toks) - 1:
                self.fail(f"{self._param(index)} {self._text(index)!r} is not a list of "
                          "values", toks[0])
            try:
                values = [float(v) for v in self.reader.elements(toks, self)]
            except Unknown as exc:
                self.fail(f"{self._param(index)} {self._text(index)!r} holds "
                          f"{clip(exc.name, 40)!r}, a non-constant")
        else:
            while toks and toks[0].text == "&":
                toks = toks[1:]
            row = self._row(toks)
            start = 0
            if len(toks) == 4 and toks[1].text == "[" and toks[3].text == "]" and \
                    toks[2].kind == "num" and toks[2].text.isdigit():
                start = int(toks[2].text)  # &name[k]: the values from k on
                toks = toks[:1]
            name = toks[0].text if len(toks) == 1 and toks[0].kind == "id" else None
            if row is not None:
                values = list(row)
            elif name is not None and name in self.reader.constants:
                values = list(self.reader.constants[name])[start:]
            elif name is not None and self.reader.arrays.get(name) is not None:
                values = list(self.reader.arrays[name])[start:]  # type: ignore[index]
            elif name is not None and name in self.reader.variables:
                values = [float(self.reader.variables[name])]
            else:
                shown = clip(name or self._text(index), 40)
                self.fail(f"{self._param(index)} is {shown!r}, a variable; pass its value as "
                          f"constants={{{shown!r}: (r, g, b, a)}}")
        if integer:  # integer colours (the …iv calls): the int range maps to [0, 1]
            values = [v / 2147483647 for v in values]
        return values

    def _row(self, toks: list[Token]) -> tuple[float, ...] | None:
        """``table[i]`` or ``table[i][0]`` of a two-dimensional constant array: row i."""
        tables = self.reader.tables
        if len(toks) < 4 or toks[0].text not in tables or toks[1].text != "[":
            return None
        close = closing(toks, 1)
        rest = toks[close + 1:]
        if close < 0 or not (not rest or [t.text for t in rest] == ["[", "0", "]"]):
            return None
        try:
            index = evaluate_tokens(toks[2:close], self.reader.lookup) if close > 2 else -1
        except Unknown as exc:
            self.fail(f"the row index {clip(exc.name, 40)!r} of {toks[0].text} has no value; "
                      "pass it in variables=", toks[2])
        except EvalError as exc:
            self.fail(f"the row index of {toks[0].text}: {exc.message}", exc.token or toks[2])
        rows = tables[toks[0].text]
        if index != int(index) or not 0 <= index < len(rows):
            self.fail(f"row {clip(repr(index), 20)} of {toks[0].text}, which has "
                      f"{len(rows)} rows", toks[2] if close > 2 else toks[1])
        return rows[int(index)]

    def replay(self) -> None:
        """Make the call: change the replayed state, or fail naming the argument."""
        raise NotImplementedError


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


def check_constants(constants: object) -> dict[str, tuple[float, ...]]:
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


def check_variables(variables: object) -> dict[str, float]:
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


def check_aliases(aliases: object, calls: tuple[str, ...]) -> dict[str, str]:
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
        if call not in calls:
            raise CArgumentError(f"aliases[{name!r}] is {clip(repr(call), 40)}, not one of "
                                 f"{', '.join(calls)}")
        checked[name] = call
    return checked
