"""Where shaders and shipped assets are found.

In a checkout (and an editable install) they sit at the top level, beside the
package: ``shaders/`` and ``assets/``. A wheel carries them inside the package as
``bumpdemo/_data/shaders`` and ``bumpdemo/_data/assets`` (see ``pyproject.toml``).
The packaged copy wins when present, so an installed wheel never reads a stray
checkout.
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


def asset_path(name: str) -> Path:
    """Path of a shipped asset file, ``name`` relative to ``assets/``."""
    return data_dir("assets") / name


def asset_names() -> list[str]:
    """Names of the shipped height fields: ``assets/<name>_height.png``, sorted."""
    return list(_asset_names())


@cache
def _asset_names() -> tuple[str, ...]:
    # Looked up every frame (colour texture of the scene); the shipped files do not change.
    return tuple(sorted(p.name[: -len("_height.png")]
                        for p in data_dir("assets").glob("*_height.png")))
