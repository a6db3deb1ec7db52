"""The techniques, by name. Each lives in its own module (or folder) and is imported on
first use, so naming a technique costs nothing until it draws."""

from __future__ import annotations

from importlib import import_module
from typing import TYPE_CHECKING

from ..errors import BumpdemoError

if TYPE_CHECKING:  # the base class pulls in moderngl; naming techniques should not
    from .base import Technique

#: name → "module:Class"; the order is the order of the comparison sheet.
_REGISTRY = {
    "wireframe": "simple:Wireframe",
    "textured": "simple:Textured",
    "dot3": "dot3.technique:Dot3",
    "emboss": "emboss.technique:Emboss",
    "perpixel": "simple:PerPixel",
    "reference": "reference.technique:Reference",
}

TECHNIQUES: tuple[str, ...] = tuple(_REGISTRY)

__all__ = ["TECHNIQUES", "check_technique", "technique_class"]


def check_technique(name: str, *, allow_all: bool = False) -> str:
    """``name`` if it names a technique (or is "all" where a sheet of all is meant);
    otherwise a one-line BumpdemoError listing the names."""
    if name in TECHNIQUES or (allow_all and name == "all"):
        return name
    choices = ", ".join(TECHNIQUES) + (" or all" if allow_all else "")
    raise BumpdemoError(f"unknown technique {name!r}; choose one of {choices}")


def technique_class(name: str) -> type[Technique]:
    """The class implementing technique ``name`` (BumpdemoError for an unknown name)."""
    module, cls = _REGISTRY[check_technique(name)].split(":")
    return getattr(import_module(f".{module}", __name__), cls)
