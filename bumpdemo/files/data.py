"""Where the package's data folders ``shaders/`` and ``assets/`` are.

A checkout has them beside the package, a wheel inside it as ``bumpdemo/_data/``; the
packaged copy wins, so an installed wheel never reads a stray checkout. Only paths here.
"""

from __future__ import annotations

from functools import cache
from pathlib import Path

_PACKAGE = Path(__file__).resolve().parents[1]  # bumpdemo/


@cache
def data_dir(kind: str) -> Path:
    """The folder holding ``kind`` ("shaders" or "assets")."""
    for candidate in (_PACKAGE / "_data" / kind, _PACKAGE.parent / kind):
        if candidate.is_dir():
            return candidate
    raise FileNotFoundError(
        f"bumpdemo's {kind}/ folder is missing (looked in {_PACKAGE / '_data'} and "
        f"{_PACKAGE.parent}); reinstall the package"
    )
