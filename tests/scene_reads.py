"""A scene that records which of its fields are read, for the tests of who reads what
(tests/test_switches.py, tests/test_effective.py). No fixtures, no tests here."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

from bumpdemo.scene import FIELDS_BY_NAME, Scene
from bumpdemo.techniques.base import SCENE_UNIFORMS

ROOT = Path(__file__).resolve().parent.parent


class Reads:
    """Field name → where it was first read (file:line, or the uniform it filled)."""

    def __init__(self) -> None:
        self.current: dict[str, str] = {}


def traced(scene: Scene, reads: Reads) -> Scene:
    """``scene``, recording in ``reads`` each field read, except by Scene's own hashing
    and comparing."""
    own = {Scene.__eq__.__code__, Scene.__hash__.__code__, Scene._key.__code__}

    class Traced(Scene):
        def __getattribute__(self, name: str) -> Any:
            if name in FIELDS_BY_NAME:
                caller = sys._getframe(1)
                if caller.f_code not in own:
                    path = Path(caller.f_code.co_filename)
                    shown = path.relative_to(ROOT) if path.is_relative_to(ROOT) else path
                    where = f"{shown}:{caller.f_lineno}"
                    reads.current.setdefault(name, where)
            return object.__getattribute__(self, name)

    copy = object.__new__(Traced)
    copy.__dict__.update(scene.__dict__)
    return copy


def uniform_fields() -> dict[str, set[str]]:
    """The scene fields each ``SCENE_UNIFORMS`` entry reads."""
    out = {}
    for name, get in SCENE_UNIFORMS.items():
        reads = Reads()
        get(traced(Scene(), reads))
        out[name] = set(reads.current)
    return out


def uniform_carriers() -> dict[str, str]:
    """Scene field → the ``SCENE_UNIFORMS`` uniform that carries it (for messages)."""
    return {f: u for u, fields in uniform_fields().items() for f in fields}
