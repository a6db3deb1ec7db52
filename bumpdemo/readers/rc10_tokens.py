"""nvparse's ``!!RC1.0`` lexer (``rc1.0_tokens.l``): :func:`tokens` yields the script's
tokens lazily, with line and column; :class:`RCSourceError` is the readers' one error
for RC1.0 text. Knows no production of the grammar.
"""

from __future__ import annotations

import re
import sys
from collections.abc import Iterator
from dataclasses import dataclass

from ..combiners.error import CombinerError
from ..combiners.rc_printer import RC_NAMES
from ..combiners.registers import Register


class RCSourceError(CombinerError):
    """An RC1.0 script that cannot be read (names line and column)."""


REGISTERS: dict[str, Register] = {name: reg for reg, name in RC_NAMES.items()}
"""Each RC1.0 register name's register."""


_WORD = re.compile(r"[A-Za-z0-9_]+")
_NUMBER = re.compile(r"[+-]?(?:[0-9]+\.[0-9]*|[0-9]*\.[0-9]+|[0-9]+)(?![A-Za-z0-9_])")
_SKIP_ONE = r"[ \t\r\n]+|//[^\n]*|\#[^\n]*|/\*.*?\*/|!!RC1\.0"
# Space, comments and later headers: a whole run in one match where the possessive
# repeat exists (Python 3.11: no backtracking record, so memory stays bounded), else one
# at a time in a loop (the same result, slower).
_SKIP = re.compile(f"(?:{_SKIP_ONE})++" if sys.version_info >= (3, 11) else _SKIP_ONE, re.S)
_MASK_SUFFIX = re.compile(r"\.(rgb|a|b)(?![A-Za-z0-9_])")
_PUNCT = frozenset("{}();,.*-+=")
#: The words nvparse's lexer knows as registers (``one`` included: rc1.0_tokens.l).
REGISTER_WORDS = frozenset({*REGISTERS, "one"}) - {"final_product", "color_sum"}
_MAX_SHOWN = 40


def shown(text: str) -> str:
    """A token as an error names it: long ones cut, with their length."""
    if len(text) <= _MAX_SHOWN:
        return repr(text)
    return repr(text[:_MAX_SHOWN]) + f"… ({len(text)} characters)"


@dataclass(frozen=True)
class Token:
    kind: str  # "word" (a name, with its .rgb/.a/.b mask glued on), "number", "punct", "end"
    text: str
    line: int
    column: int


def fail_at(line: int, column: int, message: str) -> RCSourceError:
    return RCSourceError(f"line {line}, column {column}: {message}")


def tokens(text: str, pos: int) -> Iterator[Token]:
    """nvparse's lexer (rc1.0_tokens.l), lazily from ``pos``: comments ``//``, ``#`` and
    ``/* */``; a later ``!!RC1.0`` is eaten as nvparse eats it; numbers without
    exponents; a register's mask is part of its token (``tex0.rgb``, never ``tex0 .rgb``)."""
    line, line_start, n = 1, 0, len(text)
    while True:
        while (skip := _SKIP.match(text, pos)) is not None:  # space, comments, a header
            end = skip.end()
            newlines = text.count("\n", pos, end)
            if newlines:
                line += newlines
                line_start = text.rindex("\n", pos, end) + 1
            pos = end
        if text.startswith("/*", pos):
            raise fail_at(line, pos - line_start + 1, "a /* comment is never closed")
        column = pos - line_start + 1
        if pos >= n:
            yield Token("end", "end of script", line, column)
            return
        ch = text[pos]
        m = _NUMBER.match(text, pos)
        if m is not None:
            yield Token("number", m.group(), line, column)
            pos = m.end()
            continue
        m = _WORD.match(text, pos)
        if m is not None:
            word, pos = m.group(), m.end()
            if word in REGISTER_WORDS or word == "out":
                mask = _MASK_SUFFIX.match(text, pos)
                if mask is not None and word != "discard":
                    word, pos = word + mask.group(), mask.end()
            yield Token("word", word, line, column)
            continue
        if ch in _PUNCT:
            yield Token("punct", ch, line, column)
            pos += 1
            continue
        raise fail_at(line, column, f"unexpected character {ch!r}")
