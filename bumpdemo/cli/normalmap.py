"""``bumpdemo normalmap HEIGHT OUT``: the article's ``normalmapgen height.tga bump.tga``.

Reads any image Pillow reads (or a shipped asset name), differentiates it
(:mod:`bumpdemo.maps.normalmap`) and writes the level-0 encoding as an RGB PNG, top
row first. The output is written atomically, its folder checked before any work, and
it must never overwrite the command's own input.
"""

from __future__ import annotations

import argparse
import math
import sys
import warnings

from ..files.outputs import check_output, emit, refuse_overwriting_inputs, write_image
from ..maps.heightfield import ResampledWarning, load_heightfield, resolve_source
from ..maps.normalmap import DEFAULT_METHOD, DEFAULT_SCALE, METHODS, normal_map_rgba
from ..scene import parse_float, show

DESCRIPTION = (
    "Turn a grey-scale height field (brighter = further out) into a Dot3 normal map PNG: "
    "RGB = 128 + 127*n, tangent space x along +s, y along +t, z out of the surface."
)


def positive_finite_float(text: str) -> float:
    """argparse type: a finite number > 0."""
    try:
        value = parse_float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {show(text)}") from None
    if not math.isfinite(value) or value <= 0:
        raise argparse.ArgumentTypeError(f"must be a finite number > 0, got {show(text)}")
    return value


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The arguments shared by ``bumpdemo normalmap`` and ``tools/normalmapgen.py``."""
    parser.add_argument("height", metavar="HEIGHT",
                        help="height field image (any format Pillow reads) or a shipped "
                             "asset name such as bricks")
    parser.add_argument("out", metavar="OUT",
                        help="output normal map, format by extension (.png, .tga, .bmp, …; "
                             "lossless ones keep the encoding exact); - writes PNG to stdout")
    parser.add_argument("--scale", type=positive_finite_float, default=DEFAULT_SCALE,
                        metavar="S",
                        help="bump strength: texel widths per full black-to-white height "
                             f"step (default: {DEFAULT_SCALE:g})")
    parser.add_argument("--method", choices=METHODS, default=DEFAULT_METHOD,
                        help=f"differencing scheme (default: {DEFAULT_METHOD}; forward is "
                             "NVIDIA's original)")
    parser.add_argument("--no-wrap", dest="wrap", action="store_false",
                        help="one-sided differences at the borders instead of wrapping "
                             "around (for maps that do not tile)")


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register the ``normalmap`` subcommand on ``bumpdemo``'s subparsers."""
    p = subparsers.add_parser("normalmap", help="make a Dot3 normal map image from a height field",
                              description=DESCRIPTION)
    add_arguments(p)
    p.set_defaults(prog_name="bumpdemo")
    return p


def run(args: argparse.Namespace) -> int:
    """Make the normal map. Returns 0; raises :class:`BumpdemoError` on bad input.

    A non-power-of-two input is resampled (see :mod:`bumpdemo.maps.heightfield`) and the
    notice printed as one ``<prog>: warning: ...`` line on stderr.
    """
    prog = getattr(args, "prog_name", "bumpdemo")
    target = check_output(args.out)  # format by extension; - is PNG on stdout
    src = resolve_source(args.height)  # an asset name stands for its file: protect it too
    refuse_overwriting_inputs([target], [("height field", src)], option="OUT")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", ResampledWarning)
        height = load_heightfield(src)
    for w in caught:
        if issubclass(w.category, ResampledWarning):
            print(f"{prog}: warning: {w.message}", file=sys.stderr)
        else:
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    rgba = normal_map_rgba(height, args.scale, wrap=args.wrap, method=args.method)
    write_image(rgba[..., :3], target, flip=True)  # GL row order → top row first
    rows, cols = height.shape
    line = (f"{target} ({cols}x{rows}, method {args.method}, scale {args.scale:g}, "
            f"{'wrap' if args.wrap else 'no wrap'})")
    if target.stdout:
        print(f"{prog}: wrote {line}", file=sys.stderr)
    else:
        emit(line)
    return 0
