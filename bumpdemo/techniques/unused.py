"""What a scene asks for that the chosen techniques leave out, in words: the notes of
``shot``, ``turntable`` and the sheet, from the registry's ``switches``, ``needs`` and
``effective`` (:func:`~bumpdemo.techniques.effective_settings`, what the HUD shows) and
``chosen_unread``.
Decides only; printing is the command line's. Imports no moderngl and no technique."""

from __future__ import annotations

from collections.abc import Iterable, Sequence

from ..scene import FIELDS, Scene, normal_mapped
from . import (
    HEIGHT_FIELD_ONLY,
    Setting,
    check_technique,
    effective_settings,
    readers,
    technique_info,
    unread_by_choice,
)


def _and(names: Sequence[str]) -> str:
    """``a``, ``a and b``, ``a, b and c``."""
    return names[0] if len(names) == 1 else f"{', '.join(names[:-1])} and {names[-1]}"


def _verb(names: Sequence[str], singular: str, plural: str) -> str:
    return f"{_and(names)} {singular if len(names) == 1 else plural}"


def unused_settings(scene: Scene, set_fields: Iterable[str],
                    techniques: Sequence[str]) -> list[str]:
    """One line per field of ``set_fields`` (those the user set) that none of
    ``techniques`` reads in ``scene`` — not among its switches, or without effect while
    the switch it needs is off — unless its value is the default (the picture is the
    same either way); and one per technique that draws such a field with another value
    than asked (dot3's power-of-two exponent), in the HUD's words. Fields every
    technique draws (``shared``) give none, but with a normal map the
    :data:`HEIGHT_FIELD_ONLY` ones do, and without one ``normal_convention``. In
    :data:`~bumpdemo.scene.FIELDS` order."""
    chosen = tuple(dict.fromkeys(check_technique(name) for name in techniques))
    wanted = set(set_fields)
    drawn = {name: {s.field: s for s in effective_settings(scene, name)} for name in chosen}
    lines: list[str] = surface_unused(scene, wanted)
    for f in FIELDS:
        if f.name in wanted and f.name in HEIGHT_FIELD_ONLY and normal_mapped(scene):
            asked = f"{f.name}={Setting(f.name, getattr(scene, f.name)).shown}"
            lines.append(f"no technique reads {asked} with a normal map: the map's own "
                         "normals replace the height field's")
            continue
        if f.name in wanted and f.name == "normal_convention" and scene.normalmap is None \
                and not f.is_default(scene.normal_convention):
            lines.append(f"no technique reads normal_convention={scene.normal_convention} "
                         "without a normal map (--normalmap)")
            continue
        if f.name not in wanted or f.shared:
            continue
        users = [name for name in chosen if f.name in drawn[name]]
        if users:
            changed: dict[str, list[str]] = {}
            for name in users:
                setting = drawn[name][f.name]
                if setting.note:
                    changed.setdefault(setting.text(), []).append(name)
            lines += [f"{_verb(names, 'draws', 'draw')} {text}"
                      for text, names in changed.items()]
            continue
        value = getattr(scene, f.name)
        if f.is_default(value):
            continue
        asked = f"{f.name}={Setting(f.name, value).shown}"
        holders: dict[str, list[str]] = {}  # the switch it needs (off) -> who holds it
        modes: dict[str, list[str]] = {}  # the choice that leaves it unread -> whose
        for name in chosen:
            choice = unread_by_choice(scene, name).get(f.name)
            needed = technique_info(name).needs.get(f.name)
            if choice is not None:
                modes.setdefault(choice, []).append(name)
            elif needed is not None:
                holders.setdefault(needed, []).append(name)
        if modes or holders:
            lines += [f"{_verb(names, 'does', 'do')} not read {asked} with {choice}; the "
                      "picture is as without it" for choice, names in modes.items()]
            lines += [f"{_verb(names, 'does', 'do')} not read {asked} while {needed} is "
                      "off; the picture is as without it"
                      for needed, names in holders.items()]
            continue
        others = [name for name in readers(f.name) if name not in chosen]
        who = (f"{_verb(others, 'reads', 'read')} it" if others else "no technique reads it")
        lines.append(f"{_verb(chosen, 'does', 'do')} not read {asked}; the picture is as "
                     f"without it ({who})")
    return lines


#: The torus' own fields: a scene with a mesh draws none of them.
TORUS_FIELDS = ("major_radius", "minor_radius", "rings", "sides", "texture_repeat")


def surface_unused(scene: Scene, wanted: set[str]) -> list[str]:
    """The torus fields set for a scene with a mesh, and a model's tangent choice set
    for the torus: no technique reads them."""
    if scene.mesh is not None:
        torus = [f.name for f in FIELDS if f.name in TORUS_FIELDS and f.name in wanted]
        return [f"the mesh is drawn instead of the torus: {_and(torus)} "
                f"{'is' if len(torus) == 1 else 'are'} not read"] if torus else []
    if "tangents" in wanted and scene.tangents != "file":
        return [f"tangents={scene.tangents} is not read: the torus has its own tangent "
                "frame (it applies to --mesh)"]
    return []


__all__ = ["TORUS_FIELDS", "surface_unused", "unused_settings"]
