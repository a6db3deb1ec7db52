"""What feeds a setup's texture units when it is drawn: named sources.

A pasted setup gets its textures by name (``--bind UNIT=SOURCE``): the scene's normal
map, colour texture or height field at the surface coordinates, or the normalisation
cube map at the tangent-space light (``cube:L``) or half-angle (``cube:H``) vector.
"""

from __future__ import annotations

from collections.abc import Mapping

from ..errors import did_you_mean
from .config import CombinerConfig
from .registers import TEXTURES
from .shader_inputs import used_resources
from .validation import CombinerError

SOURCES: dict[str, tuple[str | None, str]] = {
    "normalmap": ("2d", "uv"), "colour": ("2d", "uv"), "height": ("2d", "uv"),
    "cube:L": ("cube", "light_t"), "cube:H": ("cube", "half_t"), "none": (None, "uv"),
}
"""Source name → (texture target, texture coordinates)."""

SOURCE_ALIASES: dict[str, str] = {"color": "colour"}
"""Other spellings a person may type for a source (both spellings of colour work)."""


def source_name(source: str, unit: int | None = None) -> str:
    """The source ``source`` names (an alias resolved); CombinerError listing the names."""
    name = SOURCE_ALIASES.get(source, source)
    if name not in SOURCES:
        where = "" if unit is None else f" for unit {unit}"
        hint = did_you_mean(source, [*SOURCES, *SOURCE_ALIASES])
        raise CombinerError(f"unknown texture source {source!r}{where}{hint}; choose one of "
                            f"{', '.join(SOURCES)}")
    return name


def canonical_bindings(bindings: Mapping[int, str]) -> dict[int, str]:
    """``bindings`` with every source in its one spelling (CombinerError if unknown)."""
    return {unit: source_name(source, unit) for unit, source in bindings.items()}


DEFAULT_BINDINGS: dict[int, str] = {0: "normalmap", 1: "cube:L", 2: "cube:H", 3: "colour"}
"""The Dot3 layout: what each unit is bound to unless told otherwise."""


def texture_targets(bindings: Mapping[int, str]) -> tuple[str | None, ...]:
    """The ``texture_targets`` of :func:`~.glsl.compile_glsl` for these bindings: one
    per TEXTUREi register; which of them a card has is checked by :func:`check_bindings`."""
    bindings = canonical_bindings(bindings)
    return tuple(SOURCES[bindings.get(unit, "none")][0] for unit in range(len(TEXTURES)))


def check_bindings(config: CombinerConfig, bindings: Mapping[int, str]) -> None:
    """Every source is known and every unit the setup reads is bound (CombinerError)."""
    bindings = canonical_bindings(bindings)
    for unit in bindings:
        if not 0 <= unit < config.profile.texture_units:
            raise CombinerError(f"texture unit {unit}: {config.profile.name} has "
                                f"{config.profile.texture_units} texture units")
    placeholders = tuple(t or "2d" for t in texture_targets(bindings))  # find every read unit
    for name in used_resources(config, placeholders).samplers:
        unit = int(name.removeprefix("u_texture"))
        if bindings.get(unit, "none") == "none":
            raise CombinerError(f"the setup reads TEXTURE{unit}, but unit {unit} is bound to "
                                f"none; bind it with --bind {unit}=SOURCE")
