"""The interactive torus viewer: the article's demo program, in a glfw window.

A second front end over the same :class:`~bumpdemo.rendering.Renderer` as ``shot``:
each frame is drawn offscreen exactly like a headless one and shown with the HUD on
top, so a screenshot equals a headless render. glfw is loaded only when a window
opens (:mod:`.app`), so the CLI can tell "no display" from a real error.
"""

from __future__ import annotations

from .app import run
from .files import screenshot_names, sheet_names, write_new_png
from .options import NoDisplay, ViewerOptions, display_problem

__all__ = ["NoDisplay", "ViewerOptions", "display_problem", "run", "screenshot_names",
           "sheet_names", "write_new_png"]
