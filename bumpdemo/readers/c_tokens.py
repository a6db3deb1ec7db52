"""C tokens: the :class:`Token` record, the lexer's patterns, the bracket and comma
structure of a token list, and runs of plain statements (one ``run`` token for many
statements that set nothing, lexed again only when asked). Knows no GL call and no
preprocessor directive's meaning.
"""

from __future__ import annotations

import re
import sys
from bisect import bisect_right
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from functools import lru_cache
from itertools import accumulate, islice
from typing import NamedTuple

from ..errors import clip


class Token(NamedTuple):
    """One C token: its kind, its text, where it is, the undecidable #if it lies under.
    A ``run`` token stands for plain statements (:class:`RunFinder`): its text is that
    of their first token, ``start``/``end`` span them."""

    kind: str  # "id", "num", "op", "str", "chr", "run"
    text: str
    line: int
    column: int
    start: int  # offsets in the text (of the macro use, for expanded tokens)
    end: int
    cond: str | None  # the undecidable #if… this token lies under, if any


# Possessive repeats (Python 3.11) keep no backtracking record: a long comment, string
# or directive costs no memory beyond its text. Earlier Pythons get the same matches.
_P = "+" if sys.version_info >= (3, 11) else ""
# A token with the blanks before it, in one match (half the matches of C's usual
# spacing). After the blanks some branch always matches (\S is an operator at worst,
# other whitespace and the end of the text are blanks), so the engine never gives the
# blanks back to try again: linear in the text.
LEX = re.compile(rf"""
  (?P<pp>^[ \t]*\#(?:[^\n\\]|\\(?:.|\n)?)*{_P})
| [ \t\r\f\v]*(?:
    (?P<ws>\n|\\\n|//[^\n]*|\s|\Z)
  | (?P<bc>/\*(?:[^*]|\*(?!/))*{_P}(?:\*/)?)
  | (?P<str>"(?:[^"\\\n]|\\.)*{_P}"?)
  | (?P<chr>'(?:[^'\\\n]|\\.)*{_P}'?)
  | (?P<num>\.?\d(?:[eEpP][-+]|[\w.])*)
  | (?P<id>[A-Za-z_]\w*)
  | (?P<op>->|::|<<|>>|<=|>=|==|!=|&&|\|\||\+\+|--|\#\#|\S))
""", re.M | re.X)
DIRECTIVE = re.compile(r"[ \t]*#[ \t]*([A-Za-z_]\w*)?(.*)", re.S)
MACRO = re.compile(r"\s*([A-Za-z_]\w*)(\()?")
NAME = re.compile(r"[A-Za-z_]\w*")


@dataclass(frozen=True)
class Statement:
    text: str  # as written, whitespace collapsed and cut to 80 characters
    line: int  # where it starts (1-based)


# -- runs of plain statements: a complete statement of tokens that no reader looks at
# (no bracket, no directive, no keyword or call the reader handles), many in one match.

MAX_RUN = 1024
"""Statements one ``run`` token holds at most (8 after a run was cut short)."""
_BLANK = (r"[ \t\r\f\v]++|\n(?![ \t]*\#)|\\\n(?![ \t]*\#)|//[^\n]*+"
          r"|/\*(?:[^*]++|\*(?!/))*+\*/|(?!\n)\s")
_ATOM = (r'"(?:[^"\\\n]++|\\.)*+"|' r"'(?:[^'\\\n]++|\\.)*+'?|"
         r"[^\s(){}\[\];\#"r'"'r"'/\\]++|/(?![*/])|\\(?!\n)")
# Without comments, strings and backslashes: one character class, fast.
_PLAIN = r"(?:[^(){}\[\]"r'"'r"'/\\\#;]++|/(?![*/]))*+;"
_FULL = f"(?:{_BLANK}|{_ATOM})*+;"
_EMPTY = re.compile(r";\s*(?=;)")
OFF = re.compile(
    r"""(?!^[ \t]*\#)(?:[^\n/"'\\]++|\n(?![ \t]*\#)|//[^\n]*+|/\*(?:[^*]++|\*(?!/))*+\*/"""
    r"""|/(?![*/])|"""
    r""""(?:[^"\\\n]++|\\.)*+"?|'(?:[^'\\\n]++|\\.)*+'?|\\\n(?![ \t]*\#)|\\(?!\n))++"""
    if _P else "(?!)", re.M)
"""Text inside an ``#if 0`` up to the next directive or unfinished comment, in one match."""


class _Patterns(NamedTuple):
    plain: tuple[re.Pattern[str], re.Pattern[str]]  # (short, long) runs
    full: tuple[re.Pattern[str], re.Pattern[str]]
    stop: re.Pattern[str] | None  # a word that ends a run
    first: re.Pattern[str]  # one statement, its first token (if any) as group 1


@lru_cache(maxsize=8)
def _patterns(words: frozenset[str], endings: tuple[str, ...]) -> _Patterns:
    def runs(one: str, lead: str) -> tuple[re.Pattern[str], re.Pattern[str]]:
        return tuple(re.compile(f"{lead}(?P<body>{one}(?:{one}){{0,{n - 1}}})")
                     for n in (8, MAX_RUN))  # type: ignore[return-value]

    stops = [f"{re.escape(w)}(?<!\\w{re.escape(w)})" for w in words] + \
        [re.escape(e) for e in endings]  # whole words; endings of names
    stop = "|".join(sorted(stops, key=len, reverse=True))
    return _Patterns(runs(_PLAIN, r"\s*+"), runs(_FULL, f"(?:{_BLANK})*+"),
                     re.compile(f"(?:{stop})(?!\\w)") if stop else None,
                     re.compile(f"(?:{_BLANK})*+({_ATOM})?{_FULL}"))


class RunFinder:
    """Finds runs of plain statements: complete statements with no bracket, directive,
    unfinished comment or string, and no name that is one of ``words``, ends in one of
    ``endings`` or is a macro. Off before Python 3.11 (possessive repeats keep the
    patterns linear)."""

    def __init__(self, words: frozenset[str], endings: tuple[str, ...]) -> None:
        self._patterns = _patterns(words, endings) if _P else None
        self._long = False  # the last run was not cut short: try a long one

    def find(self, text: str, pos: int, macros: Mapping[str, object]
             ) -> tuple[int, int, int] | None:
        """(start, end, statements with a token) of the run at ``pos``, else None."""
        p = self._patterns
        if p is None:
            return None
        for runs in (p.plain, p.full):
            pattern = runs[self._long]
            match = pattern.match(text, pos)
            if match is not None:
                break
        else:
            self._long = False
            return None
        start, end = match.start("body"), match.end()
        stop = p.stop.search(text, start, end) if p.stop is not None else None
        cut = end if stop is None else stop.start()
        if macros and not macros.keys().isdisjoint(NAME.findall(text, start, cut)):
            cut = next(m.start() for m in NAME.finditer(text, start, cut)
                       if m.group() in macros)
        self._long = cut == end
        if cut < end:
            match = pattern.match(text, pos, cut)  # the statements before the stop
            if match is None:
                return None
            start, end = match.start("body"), match.end()
        if runs is p.plain:
            empty = _EMPTY.subn("", text[start:end])[1] + (text[start] == ";")
            count = text.count(";", start, end) - empty
        else:
            firsts = p.first.findall(text, start, end)
            count = len(firsts) - firsts.count("")
        return start, end, count


def _lexed(text: str, run: Token) -> Iterator[Token]:
    """The tokens a ``run`` token stands for, as the lexer gave them."""
    pos, end, line, line_start = run.start, run.end, run.line, run.start - run.column + 1
    counted = pos
    ws, bc = LEX.groupindex["ws"], LEX.groupindex["bc"]
    new = tuple.__new__
    while pos < end:
        match = LEX.match(text, pos, end)
        index = match.lastindex
        pos = match.end()
        if index == ws or index == bc:
            continue
        start = match.start(index)
        newlines = text.count("\n", counted, start)
        if newlines:
            line += newlines
            line_start = text.rindex("\n", counted, start) + 1
        counted = start
        yield new(Token, (match.lastgroup, match.group(index), line, start - line_start + 1,
                          start, pos, run.cond))


def run_tokens(text: str, tokens: Sequence[Token]) -> list[Token]:
    """``tokens`` with each ``run`` token replaced by the tokens it stands for."""
    out: list[Token] = []
    for tok in tokens:
        if tok.kind == "run":
            out.extend(_lexed(text, tok))
        else:
            out.append(tok)
    return out


def _statements(text: str, run: Token) -> Iterator[Statement]:
    first: Token | None = None
    last = run
    for tok in _lexed(text, run):
        if tok.kind == "op" and tok.text == ";":
            if first is not None:
                yield Statement(clip(text[first.start:last.end], 80), first.line)
            first = None
        else:
            first = first or tok
            last = tok


class StatementLog(Sequence[Statement]):
    """The statements a reader skipped, in order; a run of them is kept as its token and
    written out only when read (a text of plain statements costs no memory per one)."""

    def __init__(self, text: str) -> None:
        self._text = text
        self._items: list[Statement | tuple[Token, int]] = []
        self._len = 0
        self._starts: list[int] = []

    def append(self, statement: Statement) -> None:
        self._items.append(statement)
        self._len += 1

    def add_run(self, run: Token, count: int) -> None:
        """A ``run`` token holding ``count`` statements with a token."""
        if count:
            self._items.append((run, count))
            self._len += count

    def __len__(self) -> int:
        return self._len

    def __iter__(self) -> Iterator[Statement]:
        for item in self._items:
            if isinstance(item, Statement):
                yield item
            else:
                yield from _statements(self._text, item[0])

    def __getitem__(self, index):  # type: ignore[no-untyped-def, override]  # noqa: ANN001, ANN204
        if isinstance(index, slice):
            start, stop, step = index.indices(self._len)
            if step < 0:
                return tuple(self)[index]
            return tuple(islice(self, start, max(start, stop), step))
        if not isinstance(index, int):
            raise TypeError(f"statement indices are integers, not {type(index).__name__}")
        i = index + self._len if index < 0 else index
        if not 0 <= i < self._len:
            raise IndexError("statement index out of range")
        if len(self._starts) != len(self._items):  # each item's first index, for bisect
            self._starts = list(accumulate(
                (1 if isinstance(item, Statement) else item[1] for item in self._items[:-1]),
                initial=0))
        k = bisect_right(self._starts, i) - 1
        item = self._items[k]
        if isinstance(item, Statement):
            return item
        return next(islice(_statements(self._text, item[0]), i - self._starts[k], None))

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Sequence) or isinstance(other, str):
            return NotImplemented
        return len(self) == len(other) and all(a == b for a, b in zip(self, other, strict=True))

    def __hash__(self) -> int:
        return hash(tuple(self))

    def __repr__(self) -> str:
        shown = ", ".join(repr(s) for s in self[:3])
        return f"StatementLog([{shown}{', …' if self._len > 3 else ''}], {self._len} in all)"


def matching(tokens: Sequence[Token]) -> list[int]:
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


def closing(toks: Sequence[Token], i: int) -> int:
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


def split_commas(toks: Sequence[Token]) -> list[list[Token]]:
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


def split_callee(toks: Sequence[Token]) -> tuple[list[Token], list[Token]]:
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
