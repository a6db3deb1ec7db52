"""The techniques, by name. Each lives in its own module and is imported on first use."""

from __future__ import annotations

from importlib import import_module

from ..errors import BumpdemoError
from .base import Frame, Technique

#: name → "module:Class"; the order is the order of the comparison sheet.
_REGISTRY = {
    "wireframe": "wireframe:Wireframe",
    "textured": "textured:Textured",
    "dot3": "dot3:Dot3",
    "emboss": "emboss:Emboss",
    "perpixel": "perpixel:PerPixel",
    "reference": "reference:Reference",
}

TECHNIQUES: tuple[str, ...] = tuple(_REGISTRY)

__all__ = ["TECHNIQUES", "Frame", "Technique", "technique_class"]


def technique_class(name: str) -> type[Technique]:
    """The class implementing technique ``name`` (BumpdemoError for an unknown name)."""
    try:
        module, cls = _REGISTRY[name].split(":")
    except KeyError:
        raise BumpdemoError(
            f"unknown technique {name!r}; choose one of {', '.join(TECHNIQUES)}"
        ) from None
    return getattr(import_module(f".{module}", __name__), cls)
