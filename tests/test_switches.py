"""A technique's ``switches`` are exactly the technique switches it reads.

Each technique draws a scene that records every field read (a field read to fill a
SCENE_UNIFORMS uniform counts where a drawn program declares it); the fields not
``shared`` must be its switches, and its shader files' uniforms may carry no other."""

from __future__ import annotations

import re
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from bumpdemo.scene import FIELDS, FIELDS_BY_NAME, Scene
from bumpdemo.techniques import registry, technique_class, technique_names
from bumpdemo.techniques.base import SCENE_UNIFORMS, active_uniforms
from tests.scene_reads import Reads, traced, uniform_carriers, uniform_fields

ROOT = Path(__file__).resolve().parent.parent
SHADERS = ROOT / "shaders"
SIZE = (24, 20)
#: Every on/off switch on, so that no switch is left unread for want of another.
ALL_ON = Scene(**{f.name: True for f in FIELDS if f.kind == "switch" and not f.shared})
#: Where the registry is, for the messages.
REGISTRY = "bumpdemo/techniques/__init__.py"


def switch_reads(r, technique: str, monkeypatch: pytest.MonkeyPatch) -> dict[str, str]:  # noqa: ANN001
    """The technique switches (fields not ``shared``) ``technique`` reads drawing ALL_ON
    with empty caches, and where each was read."""
    from bumpdemo.techniques import base

    reads, by_uniform, drawn = Reads(), {}, set()
    cls = technique_class(technique)  # its modules imported before any is patched
    real_set = base.set_uniforms

    def set_uniforms(program: Any, **values: Any) -> None:
        drawn.update(n for n in active_uniforms(program) if n in values)
        real_set(program, **values)

    for module in list(sys.modules.values()):
        if getattr(module, "set_uniforms", None) is real_set and module is not base:
            monkeypatch.setattr(module, "set_uniforms", set_uniforms)

    def recorded(name: str, get: Callable[[Scene], Any]) -> Callable[[Scene], Any]:
        def read_apart(scene: Scene) -> Any:  # counted only if a program declares `name`
            outer, reads.current = reads.current, {}
            try:
                return get(scene)
            finally:
                for field in reads.current:
                    by_uniform.setdefault(field, set()).add(name)
                reads.current = outer

        return read_apart

    for name, get in SCENE_UNIFORMS.items():
        monkeypatch.setitem(SCENE_UNIFORMS, name, recorded(name, get))
    r.resources.release()
    if r.has_technique(technique):
        r.technique(technique).release()
    r.add_technique(cls(r.ctx, r.resources), technique)
    r.render(traced(ALL_ON, reads), technique, SIZE)
    monkeypatch.undo()
    found = dict(reads.current)
    for field, names in by_uniform.items():
        for name in sorted(names & drawn):
            found.setdefault(field, f"uniform {name} (SCENE_UNIFORMS)")
    return {f: where for f, where in found.items() if not FIELDS_BY_NAME[f].shared}


@pytest.fixture(scope="module")
def probe(make_renderer):  # noqa: ANN001, ANN201
    r = make_renderer()
    yield r
    r.close()


def check_switches(technique: str, read: dict[str, str], declared: tuple[str, ...]) -> None:
    """The fields read are the switches declared, or an AssertionError naming the place."""
    for field, where in read.items():
        assert field in declared, (
            f"{technique} reads scene.{field} while it draws ({where}), but its switches "
            f"do not list it: add {field!r} to {technique}'s switches=(...) in {REGISTRY}")
    carriers = uniform_carriers()
    for field in declared:
        unread = (f"its uniform {carriers[field]} (SCENE_UNIFORMS) is active in none of "
                  "its programs: read it in the shader" if field in carriers
                  else "read it")
        assert field in read, (
            f"{technique}'s switches in {REGISTRY} list {field!r}, but drawing it never "
            f"reads scene.{field}: {unread}, or remove it there")


@pytest.mark.parametrize("technique", technique_names())
def test_switches_are_what_the_technique_reads_while_it_draws(probe, monkeypatch, technique):
    check_switches(technique, switch_reads(probe, technique, monkeypatch),
                   registry()[technique].switches)


def shader_uniforms(technique: str) -> dict[str, str]:
    """Uniform → the file declaring it, of ``shaders/<technique>/`` and its includes."""
    found: dict[str, str] = {}
    pending = sorted((SHADERS / technique).glob("*.*"))
    seen: set[Path] = set()
    while pending:
        path = pending.pop()
        if path in seen:
            continue
        seen.add(path)
        text = path.read_text(encoding="utf-8")
        pending += [SHADERS / name for name in re.findall(r'#include\s+"([^"]+)"', text)]
        for name in re.findall(r"^\s*uniform\s+\w+\s+(\w+)", text, re.M):
            found.setdefault(name, str(path.relative_to(SHADERS.parent)))
    return found


@pytest.mark.parametrize("technique", technique_names())
def test_the_uniforms_a_technique_s_shaders_declare_read_only_its_switches(technique):
    fields = uniform_fields()
    declared = registry()[technique].switches
    for uniform, where in shader_uniforms(technique).items():
        for field in sorted(fields.get(uniform, ())):
            assert FIELDS_BY_NAME[field].shared or field in declared, (
                f"{where} declares {uniform}, which carries scene.{field}, but {technique}'s "
                f"switches do not list {field!r}: add it to switches=(...) in {REGISTRY}")


def test_a_forgotten_switch_is_named(probe, monkeypatch):
    """perpixel's switches without bump_scale fail the trace, naming it and the place."""
    read = switch_reads(probe, "perpixel", monkeypatch)
    says = "perpixel reads scene.bump_scale while it draws (bumpdemo/surfaces.py:"
    with pytest.raises(AssertionError, match=re.escape(says)) as caught:
        check_switches("perpixel", read, ("specular", "shininess"))
    assert f"add 'bump_scale' to perpixel's switches=(...) in {REGISTRY}" in str(caught.value)
