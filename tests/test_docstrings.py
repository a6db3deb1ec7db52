"""Every module of the package says in at most six docstring lines what it is for.

Measurements, history and long rationale belong in docs/ (docs/history.md) or in
commit messages; a module docstring that grows past six lines fails here, by name.
"""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "bumpdemo"
MAX_LINES = 6


def docstring_lines(path: Path) -> int | None:
    """The number of lines of ``path``'s module docstring (None: it has none)."""
    text = ast.get_docstring(ast.parse(path.read_text(encoding="utf-8")), clean=True)
    return None if text is None else len(text.splitlines())


def test_every_module_has_a_short_docstring() -> None:
    found = {p.relative_to(ROOT).as_posix(): docstring_lines(p)
             for p in sorted(PACKAGE.rglob("*.py"))}
    assert found, "no modules found under bumpdemo/"
    missing = [name for name, n in found.items() if n is None]
    long = [f"{name} ({n} lines)" for name, n in found.items() if n and n > MAX_LINES]
    assert not missing, f"modules without a docstring: {', '.join(missing)}"
    assert not long, (f"module docstrings over {MAX_LINES} lines (move measurements and "
                      f"history to docs/): {', '.join(long)}")


def test_the_count_is_of_docstring_lines(tmp_path: Path) -> None:
    module = tmp_path / "m.py"
    module.write_text('"""One.\n\n    Three.\n"""\nx = 1\n', encoding="utf-8")
    assert docstring_lines(module) == 3
    module.write_text("x = 1\n", encoding="utf-8")
    assert docstring_lines(module) is None
