"""``bumpdemo shot``: render one technique, or the labelled sheet of all, to a PNG."""

from __future__ import annotations

import argparse

from ..gl.context import BACKENDS
from ..gl.renderer import Renderer
from ..maps.images import check_writable, write_png
from ..techniques import TECHNIQUES, check_technique
from .common import (
    existing_image,
    parse_size,
    parse_vec3,
    refuse_to_overwrite_an_input,
    scene_from_args,
)
from .sheet import compose_sheet


def run(args: argparse.Namespace) -> int:
    """Render and write the PNG; print its path."""
    check_technique(args.technique, allow_all=True)
    out = check_writable(args.out)
    scene = scene_from_args(args)
    refuse_to_overwrite_an_input(out, scene)
    with Renderer(backend=args.backend) as renderer:
        if args.technique == "all":
            image = compose_sheet({n: renderer.render(scene, n, args.size) for n in TECHNIQUES})
        else:
            image = renderer.render(scene, args.technique, args.size)
    write_png(out, image, flip=False)
    print(out)
    return 0


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    """Register ``shot``."""
    shot = subparsers.add_parser("shot", help="render a technique (or all of them) to a PNG",
                                 description="Render the scene headless and write a PNG.")
    shot.add_argument("--technique", default="all", metavar="NAME|all",
                      help="technique to render, or all for a labelled sheet (default: all)")
    shot.add_argument("--size", type=parse_size, default=(512, 512), metavar="WxH",
                      help="frame size in pixels (default: 512x512)")
    shot.add_argument("--out", required=True, metavar="PATH", help="output PNG file")
    shot.add_argument("--light", type=parse_vec3, metavar="X,Y,Z",
                      help="light position in world space (default: the scene's)")
    shot.add_argument("--heightfield", type=existing_image, metavar="PATH",
                      help="grey-scale height field image (default: assets/bricks)")
    shot.add_argument("--texture", type=existing_image, metavar="PATH",
                      help="colour texture image (default: the one matching the height field)")
    shot.add_argument("--backend", choices=("auto", *BACKENDS), default="auto",
                      help="headless GL backend (default: auto = EGL, then OSMesa)")
    shot.set_defaults(handler=run)
