"""What a scene asks for that the chosen techniques leave out, in words: the notes of
``shot``, ``turntable`` and the sheet, from the registry's ``switches``, ``needs`` and
``effective`` (:func:`~bumpdemo.techniques.effective_settings`, what the HUD shows).
Decides only; printing is the command line's. Imports no moderngl and no technique."""

from __future__ import annotations

from collections.abc import Iterable, Sequence

from ..scene import FIELDS, Scene
from . import (
    HEIGHT_FIELD_ONLY,
    Setting,
    check_technique,
    effective_settings,
    readers,
    technique_info,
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
    lines: list[str] = []
    for f in FIELDS:
        if f.name in wanted and f.name in HEIGHT_FIELD_ONLY and scene.normalmap is not None:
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
        for name in chosen:
            needed = technique_info(name).needs.get(f.name)
            if needed is not None:
                holders.setdefault(needed, []).append(name)
        if holders:
            lines += [f"{_verb(names, 'does', 'do')} not read {asked} while {needed} is "
                      "off; the picture is as without it"
                      for needed, names in holders.items()]
            continue
        others = [name for name in readers(f.name) if name not in chosen]
        who = (f"{_verb(others, 'reads', 'read')} it" if others else "no technique reads it")
        lines.append(f"{_verb(chosen, 'does', 'do')} not read {asked}; the picture is as "
                     f"without it ({who})")
    return lines


__all__ = ["unused_settings"]
