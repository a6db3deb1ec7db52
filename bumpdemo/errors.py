"""The one exception type that reaches a person.

Everything that a user can cause (a bad file, a bad argument, a missing GL backend)
raises :class:`BumpdemoError` with a message of one line that names the problem and
the fix. The CLI prints that line and exits with status 2; nothing else is caught,
so real bugs still show their traceback.
"""

from __future__ import annotations

import difflib
import re
from collections.abc import Iterable


class BumpdemoError(Exception):
    """A user-facing error: ``str(err)`` is one line naming the problem and the fix."""


class BackendUnavailable(BumpdemoError):
    """No headless OpenGL backend could create a 3.3 core context."""


#: The longest value an error message echoes in full (:func:`clip`).
CLIP_LIMIT = 80


def clip(text: object, limit: int = CLIP_LIMIT) -> str:
    """``text`` on one line, cut to about ``limit`` characters for an error message: the
    start, "…" and the full length, so that a huge value never makes a huge line."""
    full = str(text)
    if len(full) <= limit and full.isprintable() and "  " not in full:
        return full
    flat = " ".join(full[:limit + 1].split())
    if len(full) <= limit:
        return flat
    return f"{flat[:max(limit - 24, 8)]}… ({len(full)} characters)"


def did_you_mean(word: object, candidates: Iterable[str]) -> str:
    """``" (did you mean 'shot'?)"`` for the close matches of ``word`` among
    ``candidates`` (difflib, case-insensitive), or "" when none is close: the one way
    every "unknown NAME" message suggests a fix for a typo. Options compare without
    their dashes (``--out`` is not close to ``--set``)."""
    pool = {c.lower().lstrip("-"): c for c in candidates}
    close = [pool[c] for c in difflib.get_close_matches(str(word).lower().lstrip("-"),
                                                        list(pool), n=3, cutoff=0.6)]
    if not close:
        return ""
    return f" (did you mean {' or '.join(repr(c) for c in close)}?)"


def interruption(exc: BaseException) -> KeyboardInterrupt | None:
    """The KeyboardInterrupt (a Ctrl-C, or the CLI's SIGTERM / SIGHUP) ``exc`` is, or was
    raised from or while handling, or None: a C extension's import interrupted comes
    out as an ImportError made of it, and that is the signal, not a missing package."""
    seen: set[int] = set()
    current: BaseException | None = exc
    while current is not None and id(current) not in seen:
        if isinstance(current, KeyboardInterrupt):
            return current
        seen.add(id(current))
        current = current.__cause__ or current.__context__
    return None


_INVALID_CHOICE = re.compile(
    r"argument (?P<arg>.+?): invalid choice: (?P<value>.*?) \(choose from (?P<choices>.*)\)",
    re.S)


def friendly_choice(message: str) -> str:
    """argparse's "invalid choice: 'x' (choose from 'a', 'b')" as the project says it
    elsewhere: the close choices suggested, the choices listed plainly."""
    match = _INVALID_CHOICE.fullmatch(message)
    if not match:
        return message
    value = match["value"].strip("'\"")
    choices = [c.strip().strip("'\"") for c in match["choices"].split(",")]
    listed = ", ".join(choices[:-1]) + " or " + choices[-1] if len(choices) > 1 else choices[0]
    return (f"argument {match['arg']}: invalid choice {value!r}"
            f"{did_you_mean(value, choices)}; choose {listed}")
