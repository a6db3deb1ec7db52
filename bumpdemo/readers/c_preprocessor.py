"""The C preprocessor as the reader needs it: :class:`Preprocessor` turns C text into
tokens, drops comments, follows ``#if``/``#ifdef``/``#elif``/``#else`` on known names,
expands object-like ``#define`` macros (bounded), and marks undecidable regions.
Knows GL only through the table of names it is given.
"""

from __future__ import annotations

from collections.abc import Collection, Mapping
from dataclasses import dataclass

from ..combiners.error import CSourceError
from ..errors import clip
from .c_expressions import EvalError, Unknown, evaluate_tokens
from .c_tokens import DIRECTIVE, LEX, MACRO, OFF, RunFinder, Token

MAX_EXPANSION = 100_000
"""Tokens ``#define`` expansion may produce in one text, plus four per character of it."""
MAX_TOKENS = 2_000_000
"""Tokens one text may hold outside runs of plain statements (a setup has thousands;
each costs about 250 bytes while the text is read)."""


@dataclass
class _Cond:
    """One ``#if…`` of the preprocessor: "on", "off" or "unknown", and the chain so far."""

    mode: str
    done: bool  # a branch of the chain was surely taken
    maybe: bool  # a branch of the chain was undecidable
    what: str


class Preprocessor:
    """Tokens of C text, comments dropped, object-like macros expanded, #if… followed."""

    def __init__(self, text: str, variables: Mapping[str, float],
                 names: Mapping[str, float], stop_words: Collection[str] | None = None,
                 stop_endings: tuple[str, ...] = ()) -> None:
        """``stop_words``/``stop_endings``: the names (whole, and endings of names) the
        reader handles itself; given, runs of plain statements become ``run`` tokens."""
        self.text, self.variables, self.names = text, variables, names
        self.macros: dict[str, list[Token] | None] = {}  # None: function-like
        self.unsure: dict[str, str] = {}  # macros defined under an undecidable #if
        self.conds: list[_Cond] = []
        self.regions: list[str] = []  # the region inside each #if… of self.conds
        self.region = "on"
        self.expanded = 0
        self.budget = MAX_EXPANSION + 4 * len(text)
        self.runs: dict[int, int] = {}  # a run token's start: its statements with a token
        self._runs = None if stop_words is None else \
            RunFinder(frozenset(stop_words), tuple(stop_endings))

    def fail(self, line: int, column: int, message: str) -> None:
        raise CSourceError(f"line {line}, column {column}: {message}")

    def tokens(self) -> list[Token]:
        out: list[Token] = []
        text, n = self.text, len(self.text)
        pp, ws, bc, string = (LEX.groupindex[g] for g in ("pp", "ws", "bc", "str"))
        macros = self.macros
        state = self.region
        new = tuple.__new__
        lex = LEX.match
        runs = self._runs is not None
        boundary = runs  # at a statement's start: a run may follow
        limit = MAX_TOKENS
        pos, line, line_start, counted = 0, 1, 0, 0
        while pos < n:
            if state == "off":  # up to the next directive (or an unfinished comment)
                skip = OFF.match(text, pos)
                if skip is not None:
                    pos = skip.end()
                    continue
            if boundary:
                boundary = False
                span = self._plain_run(pos) if state != "off" else None
                if span is not None:
                    start, pos = span
                    newlines = text.count("\n", counted, start)
                    if newlines:
                        line += newlines
                        line_start = text.rindex("\n", counted, start) + 1
                    counted = start
                    first = lex(text, start)
                    out.append(new(Token, ("run", first.group(first.lastindex), line,
                                           start - line_start + 1, start, pos,
                                           None if state == "on" else state)))
                    boundary = True
                    continue
            match = lex(text, pos)
            index = match.lastindex
            pos = match.end()
            if index == ws:
                continue
            start = match.start(index)
            newlines = text.count("\n", counted, start)
            if newlines:
                line += newlines
                line_start = text.rindex("\n", counted, start) + 1
            counted = start
            column = start - line_start + 1
            value = match.group(index)
            if index == pp:
                self._directive(value, line, out)
                state = self.region
                boundary = runs and (not out or out[-1].kind == "run" or (
                    out[-1].kind == "op" and out[-1].text == ";"))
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
            token = new(Token, (kind, value, line, column, start, pos,
                                None if state == "on" else state))
            if len(out) >= limit:
                self._too_many(token)
            if kind == "id" and value in macros:
                self._expand(token, out)
                boundary = runs and bool(out) and out[-1].kind == "op" and out[-1].text == ";"
            else:
                out.append(token)
                if value == ";":  # (boundary is False here: reset at the loop's top)
                    boundary = runs and kind == "op"
        return out

    def _too_many(self, token: Token) -> None:
        self.fail(token.line, token.column, f"more than {MAX_TOKENS} tokens outside plain "
                  "statements; this reader reads combiner setups: give it the file or "
                  "function that sets them up")

    def _plain_run(self, pos: int) -> tuple[int, int] | None:
        """(start, end) of the plain statements at ``pos``, their count in :attr:`runs`."""
        found = self._runs.find(self.text, pos, self.macros)  # type: ignore[union-attr]
        if found is None:
            return None
        start, end, self.runs[start] = found
        return start, end

    # -- the preprocessor

    def _region(self) -> str:
        """Whether the text here is compiled: "on", "off" or the undecidable #if's name,
        from the innermost #if… and the region around it (constant time at any depth)."""
        conds, regions = self.conds, self.regions
        del regions[len(conds):]  # after an #endif
        if conds and len(regions) == len(conds):
            regions.pop()  # the innermost #if… changed
        if conds:
            parent, cond = (regions[-1] if regions else "on"), conds[-1]
            regions.append("off" if parent == "off" or cond.mode == "off" else
                           cond.what if cond.mode == "unknown" else parent)
        return regions[-1] if regions else "on"

    def _directive(self, text: str, line: int, out: list[Token]) -> None:
        body = text.replace("\\\n", " ")
        match = DIRECTIVE.match(body)
        name, rest = (match.group(1) or ""), match.group(2) if match else ""
        shown = clip(rest.strip(), 40)
        what = f"#{name} {shown}" if shown else f"#{name}"
        if name in ("if", "ifdef", "ifndef"):
            if self.region == "off":
                self.conds.append(_Cond("off", True, False, what))
                self.regions.append("off")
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
        match = MACRO.match(rest)
        if not match:
            return
        name = match.group(1)
        if match.group(2):  # NAME( : a function-like macro, not expanded
            self.macros[name] = None
            return
        body = rest[match.end():]
        single = LEX.match(body)  # one name or number: what the lexer below would give
        if single is not None and single.lastgroup in ("id", "num") and (
                single.end() == len(body) or body[single.end():].isspace()):
            start = single.start(single.lastindex)
            self.macros[name] = [Token(single.lastgroup, single.group(single.lastindex), line,
                                       start + 1, start, single.end(), None)]
        else:
            value = Preprocessor(body, self.variables, self.names).tokens()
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
            # `defined X` is not expanded
            toks = Preprocessor(rest, self.variables, self.names).tokens()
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
        except Unknown:
            return None
        except EvalError as exc:
            if exc.syntax:
                return None  # not an expression this reader knows: undecidable
            raise CSourceError(f"line {line}: #{name} {clip(rest.strip(), 40)}: "
                               f"{exc.message}") from None

    def _if_name(self, name: str) -> float | None:
        if name in self.variables:
            return self.variables[name]
        return self.names.get(name)

    def _defined(self, name: str) -> bool | None:
        if name in self.macros or name in self.names:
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
            if len(out) >= MAX_TOKENS:
                self._too_many(token)
            out.append(item)
