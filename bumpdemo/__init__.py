"""bumpdemo: the two programs of a classic real-time bump-mapping article, reproduced.

Dot3 bump mapping with (emulated) register combiners and three-pass emboss, on one
procedural torus, rendered with moderngl in a window or headless. ``import bumpdemo``
loads nothing more (no NumPy, no moderngl): each name here loads on first use.
Example: ``bumpdemo.render(bumpdemo.Scene(), "dot3", size=(512, 512))``.
"""

__version__ = "0.1.0"
__all__ = ["BumpdemoError", "Renderer", "Scene", "TECHNIQUES", "render", "torus"]

TYPE_CHECKING = False  # typing.TYPE_CHECKING, without importing typing
if TYPE_CHECKING:
    from .errors import BumpdemoError
    from .geometry import torus
    from .rendering import Renderer, render
    from .scene import Scene
    from .techniques import TECHNIQUES

# Every name loads on first use: the renderer pulls in moderngl, the rest NumPy, and
# the command line must be able to take its signals before either is imported.
_LAZY = {"BumpdemoError": "errors", "torus": "geometry", "Scene": "scene",
         "Renderer": "rendering", "render": "rendering", "TECHNIQUES": "techniques"}


def __getattr__(name: str) -> object:
    if name in _LAZY:
        from importlib import import_module

        return getattr(import_module(f".{_LAZY[name]}", __name__), name)
    raise AttributeError(f"module 'bumpdemo' has no attribute {name!r}")
