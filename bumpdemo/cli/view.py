"""``bumpdemo view`` (the interactive torus viewer) and what plain ``bumpdemo`` does.

Both open the viewer. Without a window (no display, or no GL 3.3 window from glfw),
plain ``bumpdemo`` prints :data:`NO_DISPLAY_GUIDE` on stderr and ``view`` a one-line
error; both write nothing and exit 2. This module must not import glfw.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from ..errors import BumpdemoError
from ..gl.context import BACKENDS
from ..scene import Scene
from ..techniques import technique_names
from ..techniques.drawable import check_drawable
from ..viewer import NoDisplay, ViewerOptions, run
from ..viewer.controls import help_text
from .common import (
    PROG,
    add_scene_arguments,
    parse_size,
    scene_from_args,
    technique_name,
    tell,
)
from .left_out import note_model

DEFAULT_SIZE = (800, 600)


def default_technique() -> str:
    """The article's first program, dot3."""
    return "dot3"


def _epilog() -> str:
    return ("keys and mouse in the window:\n" + help_text() + "\n\n"
            "Screenshots (without the HUD) are numbered PNGs in the current folder and\n"
            "match `bumpdemo shot` of the same scene. The light circles in front of the\n"
            "torus unless paused. A frame has at most 1920x1080 pixels (1024x768 where the\n"
            "reference is ray-cast: it, D and W): a larger window shows it stretched, and\n"
            "screenshots are the frame's size. Without a display, use `bumpdemo shot`.")


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    """Register ``view`` (called by :func:`bumpdemo.cli.build_parser`)."""
    view = subparsers.add_parser(
        "view", help="open the interactive torus viewer (a window)",
        description="Open the torus in a window: the article's Dot3 and emboss programs, "
                    "switched and tuned live.",
        epilog=_epilog(), formatter_class=argparse.RawDescriptionHelpFormatter)
    view.add_argument("--technique", type=technique_name, default=None, metavar="NAME",
                      help=f"technique to start with: {', '.join(technique_names())} "
                           f"(default: {default_technique()})")
    view.add_argument("--size", type=parse_size, default=DEFAULT_SIZE, metavar="WxH",
                      help="window size in screen units (default: {}x{}); at most a 4K "
                           "screen's pixels, a larger one is shrunk (aspect kept)"
                           .format(*DEFAULT_SIZE))
    view.add_argument("--fullscreen", action="store_true",
                      help="open full screen on the primary monitor")
    view.add_argument("--no-vsync", dest="vsync", action="store_false",
                      help="do not wait for the display's refresh (measure the frame rate)")
    view.add_argument("--paused", action="store_true",
                      help="start with the light animation paused (P resumes): the frame "
                           "then stays exactly the default scene's")
    view.add_argument("--backend", choices=("auto", *BACKENDS), default="auto",
                      metavar="auto|glfw",
                      help="the viewer draws in its glfw window, so auto and glfw are the "
                           "same and a headless backend is refused (for `shot`)")
    add_scene_arguments(view)


#: The --backend values the viewer can draw with: its window is glfw's.
WINDOW_BACKENDS = ("auto", "glfw")


def _options(args: argparse.Namespace | None = None) -> ViewerOptions:
    if args is None:
        return ViewerOptions(scene=Scene(), technique=default_technique())
    return ViewerOptions(scene=scene_from_args(args),
                         technique=args.technique or default_technique(),
                         size=args.size, fullscreen=args.fullscreen, vsync=args.vsync,
                         paused=args.paused, folder=Path.cwd())


def run_view(args: argparse.Namespace) -> int:
    """``bumpdemo view``: run the viewer; no display is a one-line error (exit 2)."""
    backend = getattr(args, "backend", "auto")
    if backend not in WINDOW_BACKENDS:
        raise BumpdemoError(f"--backend {backend} draws headless, and the viewer draws in a "
                            "glfw window: use --backend auto or glfw here, or "
                            f"`bumpdemo shot --backend {backend}`")
    options = _options(args)
    check_drawable(options.scene, options.technique)  # reference with a mesh: one line
    note_model(args, options.scene, (options.technique,))
    try:
        return run(options)
    except NoDisplay as exc:
        raise BumpdemoError(f"{exc}; `bumpdemo shot` renders without a window") from None


#: What plain ``bumpdemo`` says where no window can open (after the reason's line).
NO_DISPLAY_GUIDE = f"""without a window, render to files instead:
  {PROG} shot -o sheet.png              the labelled sheet of every technique
  {PROG} shot -t dot3 -o dot3.png       one technique (`{PROG} list` names them)
  {PROG} turntable -o turn.gif          an animated loop
  {PROG} --help                         every command"""


def default_command() -> int:
    """Plain ``bumpdemo``: the viewer; without a display, a short guide of what to run
    instead (on stderr), nothing written, exit 2."""
    # Other errors are one line and exit 2 through cli.main, which calls this.
    try:
        return run(_options())
    except NoDisplay as exc:
        tell(f"{PROG}: error: {exc}; plain `{PROG}` opens the viewer")
        tell(NO_DISPLAY_GUIDE)
        return 2
