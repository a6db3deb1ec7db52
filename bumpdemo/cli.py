"""The ``bumpdemo`` command line.

Every error a person can cause prints one line, ``bumpdemo: error: ...``, and exits
with status 2; no traceback, no partial output file. Heavy modules (moderngl, the
renderers) are imported only by the subcommand that needs them, so ``--help`` and
argument errors are instant.
"""

from __future__ import annotations

import argparse
import math
import re
import sys
from collections.abc import Callable, Sequence
from pathlib import Path

from .errors import BumpdemoError

PROG = "bumpdemo"


class OneLineParser(argparse.ArgumentParser):
    """argparse, but a usage error is one line (and still exit status 2), and values such
    as ``--light -3,0,1`` are taken as numbers, not as unknown options."""

    def __init__(self, *args: object, **kwargs: object) -> None:
        super().__init__(*args, **kwargs)  # type: ignore[arg-type]
        self._negative_number_matcher = re.compile(r"^-\.?\d[\d.,eExX+-]*$")

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def parse_size(text: str) -> tuple[int, int]:
    """``"640x480"`` → (640, 480)."""
    from .renderer import MAX_SIZE

    parts = text.lower().split("x")
    try:
        w, h = (int(p) for p in parts)
    except ValueError:
        raise argparse.ArgumentTypeError(f"size must look like 512x512, got {text!r}") from None
    if not (1 <= w <= MAX_SIZE and 1 <= h <= MAX_SIZE):
        raise argparse.ArgumentTypeError(f"size {text!r} out of range 1..{MAX_SIZE} per side")
    return w, h


def parse_vec3(text: str) -> tuple[float, float, float]:
    """``"1,2,3"`` → (1.0, 2.0, 3.0), finite numbers only."""
    try:
        vec = tuple(float(p) for p in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected three numbers X,Y,Z, got {text!r}") from None
    if len(vec) != 3 or not all(math.isfinite(x) for x in vec):
        raise argparse.ArgumentTypeError(f"expected three finite numbers X,Y,Z, got {text!r}")
    return vec  # type: ignore[return-value]


def existing_image(text: str) -> str:
    """An image path that exists and Pillow can identify (header only, nothing decoded)."""
    from .imageio import open_image

    try:
        open_image(text).close()
    except BumpdemoError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None
    return text


def _technique_names() -> tuple[str, ...]:
    from .techniques import TECHNIQUES

    return TECHNIQUES


def _scene_from_args(args: argparse.Namespace):  # noqa: ANN202 - Scene, imported lazily
    from .scene import Scene

    changes: dict[str, object] = {}
    if args.light is not None:
        changes["light"] = args.light
    if args.heightfield is not None:
        changes["heightfield"] = args.heightfield
    if args.texture is not None:
        changes["texture"] = args.texture
    return Scene(**changes)


def _refuse_to_overwrite_an_input(out: Path, scene) -> None:  # noqa: ANN001 - a Scene
    """``--out`` must not be the height field or colour texture the frame reads (any
    spelling of the path; a shipped asset's name stands for its file)."""
    from .cli_normalmap import _same_file
    from .gpu_resources import color_source
    from .heightfield import resolve_source

    for what, source, kind in (("height field", scene.heightfield, "height"),
                               ("colour texture", color_source(scene), "color")):
        if isinstance(source, (str, Path)) and _same_file(resolve_source(source, kind), out):
            raise BumpdemoError(f"{out}: is the input {what}; refusing to overwrite it, "
                                "choose another --out")


def cmd_shot(args: argparse.Namespace) -> int:
    """Render one technique (or the labelled sheet of all) to a PNG."""
    from .imageio import check_writable, write_png

    names = _technique_names()
    if args.technique != "all" and args.technique not in names:
        raise BumpdemoError(f"unknown technique {args.technique!r}; "
                            f"choose one of {', '.join(names)} or all")
    out = check_writable(args.out)
    scene = _scene_from_args(args)
    _refuse_to_overwrite_an_input(out, scene)

    from .renderer import Renderer

    with Renderer(backend=args.backend) as renderer:
        if args.technique == "all":
            from .sheet import compose_sheet

            image = compose_sheet({n: renderer.render(scene, n, args.size) for n in names})
        else:
            image = renderer.render(scene, args.technique, args.size)
    write_png(out, image, flip=False)
    print(out)
    return 0


def _add_scene_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--light", type=parse_vec3, metavar="X,Y,Z",
                   help="light position in world space (default: the scene's)")
    p.add_argument("--heightfield", type=existing_image, metavar="PATH",
                   help="grey-scale height field image (default: assets/bricks)")
    p.add_argument("--texture", type=existing_image, metavar="PATH",
                   help="colour texture image (default: the one matching the height field)")


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(prog=PROG, description="Dot3 and emboss bump mapping on a live torus.")
    parser.add_argument("--version", action="version", version="bumpdemo 0.1.0")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=OneLineParser)

    shot = sub.add_parser("shot", help="render a technique (or all of them) to a PNG",
                          description="Render the scene headless and write a PNG.")
    shot.add_argument("--technique", default="all", metavar="NAME|all",
                      help="technique to render, or all for a labelled sheet (default: all)")
    shot.add_argument("--size", type=parse_size, default=(512, 512), metavar="WxH",
                      help="frame size in pixels (default: 512x512)")
    shot.add_argument("--out", required=True, metavar="PATH", help="output PNG file")
    _add_scene_arguments(shot)
    shot.add_argument("--backend", choices=("auto", "egl", "osmesa"), default="auto",
                      help="headless GL backend (default: auto = EGL, then OSMesa)")
    shot.set_defaults(handler=cmd_shot)

    for module in _SUBCOMMAND_MODULES:
        _import_optional(module)(sub)
    return parser


#: Modules that contribute a subcommand through ``add_parser(subparsers)``.
_SUBCOMMAND_MODULES = ("cli_normalmap", "cli_view", "cli_report", "cli_combiners")


def _import_optional(module: str) -> Callable[[argparse._SubParsersAction], None]:
    from importlib import import_module

    return import_module(f".{module}", __package__).add_parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``bumpdemo`` console script and ``python -m bumpdemo``."""
    parser = build_parser()
    args = parser.parse_args(argv)
    handler = getattr(args, "handler", None)
    if handler is None:
        # Plain `bumpdemo`: the viewer; without a display, the comparison sheet.
        from .cli_view import default_command

        handler = lambda _args: default_command()  # noqa: E731
    return guarded(lambda: handler(args))


def guarded(run: Callable[[], int | None], prog: str = PROG) -> int:
    """Run a command; a :class:`BumpdemoError` becomes one line and exit status 2."""
    try:
        return int(run() or 0)
    except BumpdemoError as exc:
        print(f"{prog}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"{prog}: interrupted", file=sys.stderr)
        return 130

