"""``bumpdemo shot``: render one technique, or the captioned sheet of all, to a picture."""

from __future__ import annotations

import argparse

from ..errors import BumpdemoError
from ..files.outputs import check_output, check_picture_size, emit, write_image
from ..gl.context import BACKENDS
from ..rendering import Renderer
from ..scene import Scene
from ..techniques import check_technique, technique_names
from ..techniques.drawable import check_drawable, comparison_base, drawable
from . import sheet
from .common import (
    BACKEND_HELP,
    add_scene_arguments,
    parse_size,
    refuse_to_overwrite_an_input,
    scene_from_args,
    technique_name,
    technique_or_all,
)
from .left_out import add_quiet_argument, note_left_out, note_model


def run(args: argparse.Namespace) -> int:
    """Render and write the picture (format by extension, ``-``: PNG on stdout); print
    its path."""
    args.technique = check_technique(args.technique, allow_all=True)  # Dot3 is dot3
    base = args.diff
    if base is not None and base == args.technique:
        raise BumpdemoError(f"--diff {base} would compare {base} with itself; choose "
                            f"another --technique or --diff")
    target = check_output(args.out)
    if args.technique == "all" and base is not None:
        bar = sheet.diff_sheet_bar(args.size).shape[0]
        sheet.check_sheet_size(sheet.diff_sheet_count(), args.size, bar)
        box = sheet.sheet_box(sheet.diff_sheet_count(), args.size)
        check_picture_size(target, box.width, box.height + bar + box.gap,
                           hint="use a smaller --size")
    elif args.technique == "all":
        count = len(technique_names(where="in_sheet"))
        sheet.check_sheet_size(count, args.size)
        box = sheet.sheet_box(count, args.size)
        check_picture_size(target, box.width, box.height, hint="use a smaller --size")
    else:
        check_picture_size(target, *args.size)
    scene = scene_from_args(args)
    if base is COMPARISON:  # --diff alone: reference, or perpixel for a mesh
        base = comparison_base(scene)
        if base == args.technique:
            raise BumpdemoError(f"--diff would compare {base} with itself (with a mesh, "
                                f"{base} is the comparison); choose another --technique")
    for name in (args.technique, base):
        if name not in (None, "all"):
            check_drawable(scene, name)  # reference with a mesh: one line, exit 2
    refuse_to_overwrite_an_input(target, scene, args)
    note_model(args, scene, drawn_techniques(args.technique, base, scene))
    note_left_out(args, scene, drawn_techniques(args.technique, base, scene))
    with Renderer(backend=args.backend) as renderer:
        if args.technique == "all" and base is not None:
            image = sheet.render_diff_sheet(renderer, scene, base, args.size)
        elif args.technique == "all":
            image = sheet.render_sheet(renderer, scene, args.size)
        elif base is not None:
            image = sheet.render_diff(renderer, scene, args.technique, base, args.size)
        else:
            image = renderer.render(scene, args.technique, args.size)
    write_image(image, target)
    if not target.stdout:
        emit(str(target))
    return 0


#: ``--diff`` without a name: the scene's comparison (reference; perpixel for a mesh);
#: not a string, which argparse would pass through the option's type.
COMPARISON = object()


def drawn_techniques(technique: str, base: str | None, scene: Scene | None = None
                     ) -> tuple[str, ...]:
    """The techniques a shot draws: ``technique`` (all: the sheet's that can draw
    ``scene``) and the ``--diff`` base."""
    names = ((technique_names(where="in_sheet") if scene is None else
              drawable(scene, technique_names(where="in_sheet")))
             if technique == "all" else (technique,))
    return (*names, *(() if base is None or base in names else (base,)))


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    """Register ``shot``."""
    shot = subparsers.add_parser(
        "shot", help="render a technique (or the sheet of all) to a picture",
        description="Render the scene headless and write a picture (format by extension).")
    shot.add_argument("--technique", type=technique_or_all, default="all", metavar="NAME|all",
                      help=f"technique to render: {', '.join(technique_names())}; or all for the "
                           "labelled comparison sheet (default: all)")
    shot.add_argument("--size", type=parse_size, default=(512, 512), metavar="WxH",
                      help="frame size in pixels (per tile for all) (default: 512x512)")
    shot.add_argument("--out", required=True, metavar="PATH",
                      help="output file, format by extension (.png, .jpg, .webp, …); "
                           "- writes PNG to stdout")
    shot.add_argument("--diff", nargs="?", const=COMPARISON, type=technique_name,
                      metavar="reference|TECHNIQUE",
                      help="write the heat map of --technique against this technique "
                           "(default: reference; with --mesh perpixel) instead of the "
                           "picture: per pixel the "
                           "largest channel difference over the torus' pixels, a colour "
                           "bar in 8-bit levels and the statistics; with --technique all, "
                           "the sheet of heat maps")
    shot.add_argument("--backend", choices=("auto", *BACKENDS), default="auto",
                      help=BACKEND_HELP)
    add_quiet_argument(shot)
    add_scene_arguments(shot)
