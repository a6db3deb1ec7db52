"""C tokens: the :class:`Token` record, the lexer's patterns, and the bracket and comma
structure of a token list. Knows no GL call and no preprocessor directive's meaning.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from typing import NamedTuple


class Token(NamedTuple):
    """One C token: its kind, its text, where it is, the undecidable #if it lies under."""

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
LEX = re.compile(r"""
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
DIRECTIVE = re.compile(r"[ \t]*#[ \t]*([A-Za-z_]\w*)?(.*)", re.S)
MACRO = re.compile(r"\s*([A-Za-z_]\w*)(\()?")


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
