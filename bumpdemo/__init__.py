"""bumpdemo: the two programs of a classic real-time bump-mapping article, reproduced.

Dot3 bump mapping with (emulated) register combiners and three-pass emboss, on one
procedural torus, rendered with moderngl in a window or headless. ``import bumpdemo``
must not load moderngl: ``Renderer``, ``render`` and ``TECHNIQUES`` load on first use.
Example: ``bumpdemo.render(bumpdemo.Scene(), "dot3", size=(512, 512))``.
"""

from __future__ import annotations

from importlib import import_module
from typing import TYPE_CHECKING, Any

__version__ = "0.1.0"
__all__ = ["BumpdemoError", "Renderer", "Scene", "TECHNIQUES", "render", "torus"]

from .errors import BumpdemoError
from .geometry import torus
from .scene import Scene

if TYPE_CHECKING:
    from .rendering import Renderer

# The renderer pulls in moderngl; importing bumpdemo for its NumPy parts should not.
_LAZY = {"Renderer": "rendering", "render": "rendering", "TECHNIQUES": "techniques"}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        return getattr(import_module(f".{_LAZY[name]}", __name__), name)
    raise AttributeError(f"module 'bumpdemo' has no attribute {name!r}")
