"""Finding ``!!RC1.0`` scripts: :func:`is_rc` tells a script from other text, and
:func:`embedded_scripts` finds those held in C string literals. Parses none of them.
"""

from __future__ import annotations

import re

from ..combiners.rc_printer import HEADER


def is_rc(text: str) -> bool:
    """Whether ``text`` is an RC1.0 script (its first token is ``!!RC1.0``)."""
    head = text[:4096].removeprefix("\ufeff")
    stripped = re.sub(r"\s+|//[^\n]*|/\*.*?\*/|#[^\n]*", "", head, flags=re.S)
    return stripped.startswith(HEADER)


_STRING = re.compile(r'"((?:\\.|[^"\\\n])*)"')
_BETWEEN = re.compile(r"(?:\s|//[^\n]*|/\*.*?\*/)*", re.S)
_ESCAPES = {"n": "\n", "t": "\t", "r": "\r", '"': '"', "\\": "\\", "'": "'", "0": ""}


def embedded_scripts(text: str, header: str = HEADER) -> list[tuple[int, str]]:
    """RC1.0 scripts (or those starting with ``header``, such as ``!!TS1.0``) held in C
    string literals (``nvparse("!!RC1.0\\n" "{ …")``), with the line each starts on;
    adjacent literals are joined as the C compiler joins them."""
    scripts: list[tuple[int, str]] = []
    pos = 0
    while (match := _STRING.search(text, pos)) is not None:
        start, parts, end = match.start(), [match.group(1)], match.end()
        while (following := _STRING.match(text, _BETWEEN.match(text, end).end())) is not None:
            parts.append(following.group(1))
            end = following.end()
        value = re.sub(r"\\(.)", lambda m: _ESCAPES.get(m.group(1), m.group(1)), "".join(parts))
        if value.lstrip().startswith(header):
            scripts.append((text.count("\n", 0, start) + 1, value))
        pos = end
    return scripts
