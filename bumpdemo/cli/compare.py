"""``bumpdemo compare EXPECTED ACTUAL``: screenshot regression for CI.

Prints one line of :mod:`bumpdemo.compare` statistics (``--json``: one object) and
exits 0 within ``--tolerance``, 1 beyond it, 2 on an error. ``--out`` writes the heat
map with colour bar and statistics, atomically, and may not be either input. Inputs
are read like every other picture (bounded, header first, PNG checked).
"""

from __future__ import annotations

import argparse
import json

import numpy as np
from PIL import Image, ImageMode

from ..compare import GOLDEN_TOLERANCE, Stats, Tolerance, check_images, heat_map_figure
from ..compare import parse_tolerance as parse_tolerance_text
from ..errors import BumpdemoError
from ..files.inputs import display_name, is_stdin
from ..files.outputs import check_output, refuse_overwriting_inputs, write_image, write_text
from ..maps import images
from .common import tell

DESCRIPTION = (
    "Compare two pictures (a screenshot and its expected version) and exit 0 when they "
    "are within the tolerance, 1 when not, 2 on an error. Errors are 8-bit levels: per "
    "pixel the largest channel difference (mean, p99, max, share over the threshold) and "
    "the per-channel RMSE. Where either picture has alpha that is not opaque everywhere, "
    "alpha is compared as a fourth channel. Pictures with more than 8 bits per channel "
    "(16-bit PNG) are refused.")

#: Pillow band types of 8-bit (and 1-bit) modes: the pictures compare compares.
_EIGHT_BIT = ("|u1", "|b1")


def tolerance_argument(text: str) -> Tolerance:
    """argparse type of ``--tolerance``."""
    try:
        return parse_tolerance_text(text)
    except BumpdemoError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def read_picture(source: str, mode: str = "RGB") -> np.ndarray:
    """An 8-bit picture as a uint8 array in ``mode`` (``RGB``: (h, w, 3); ``RGBA``:
    (h, w, 4); ``L``: (h, w); ``auto``: RGBA where the picture has alpha, else RGB),
    read through the bounded, checked readers; one-line errors. Pictures stored with
    more than 8 bits a channel are refused, never read with their low bits dropped."""
    data = images.image_bytes(source)
    img = images.open_image(source, data)
    band = ImageMode.getmode(img.mode).typestr
    bits = images.stored_bits(img)
    if band not in _EIGHT_BIT or bits > 8:
        depth = f"{bits}-bit {img.mode}" if bits > 8 else img.mode
        img.close()
        raise BumpdemoError(f"{display_name(source)}: is a {depth} picture (more than 8 "
                            "bits per channel); compare reads 8-bit pictures, convert it "
                            "first")
    if mode == "auto":
        mode = "RGBA" if has_alpha(img) else "RGB"
    final = mode

    def convert(im: Image.Image) -> np.ndarray:
        return np.array(im.convert(final), np.uint8)

    return images.decode(source, img, data, convert)


def has_alpha(img: Image.Image) -> bool:
    """Whether ``img`` has an alpha channel or a transparent colour."""
    return "A" in img.getbands() or "a" in img.getbands() or "transparency" in img.info


def with_alpha(expected: np.ndarray, actual: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Both RGB, or both RGBA where either has alpha that is not opaque everywhere (a
    picture without alpha is opaque): alpha is compared as a fourth channel."""
    if expected.shape[-1] == actual.shape[-1] == 3:
        return expected, actual
    pair = []
    for image in (expected, actual):
        if image.shape[-1] == 3:
            image = np.concatenate([image, np.full(image.shape[:2] + (1,), 255, np.uint8)],
                                   axis=-1)
        pair.append(image)
    if all((image[..., 3] == 255).all() for image in pair):
        return expected[..., :3], actual[..., :3]
    return pair[0], pair[1]


def _size(image: np.ndarray) -> str:
    return f"{image.shape[1]}x{image.shape[0]}"


def run(args: argparse.Namespace) -> int:
    """Compare, print, maybe write the heat map; 0 within the tolerance, 1 outside."""
    tolerance: Tolerance = args.tolerance
    inputs = [("EXPECTED", args.expected), ("ACTUAL", args.actual)]
    if args.mask is not None:
        inputs.append(("--mask", args.mask))
    if sum(is_stdin(path) for _, path in inputs) > 1:
        raise BumpdemoError("only one input can be stdin (-); give the others as files")
    target = None
    if args.out is not None:
        target = check_output(args.out)
        if target.stdout and args.json:
            raise BumpdemoError("--out - and --json both want stdout; give --out a file")
    refuse_overwriting_inputs([target], inputs)  # --out, and stdout (the line, the map)
    expected = read_picture(args.expected, "auto")
    actual = read_picture(args.actual, "auto")
    if expected.shape[:2] != actual.shape[:2]:
        raise BumpdemoError(f"sizes differ: {display_name(args.expected)} is "
                            f"{_size(expected)}, {display_name(args.actual)} is "
                            f"{_size(actual)}; compare pictures of one size")
    mask = None
    if args.mask is not None:
        grey = read_picture(args.mask, "L")
        if grey.shape != expected.shape[:2]:
            raise BumpdemoError(f"sizes differ: the mask {display_name(args.mask)} is "
                                f"{_size(grey)}, the pictures are {_size(expected)}; give a "
                                "mask of their size")
        mask = grey >= 128
        if not mask.any():
            raise BumpdemoError(f"{display_name(args.mask)}: the mask has no light pixel "
                                "(grey >= 128), so nothing would be compared; give a mask "
                                "that is light where the pictures count")
    expected, actual = with_alpha(expected, actual)
    stats, failures = check_images(expected, actual, tolerance, mask)
    line = verdict_line(stats, tolerance, failures)
    if target is not None:
        write_image(heat_map_figure(expected, actual, mask, caption=line), target)
    if args.json:
        write_text(json.dumps({"expected": display_name(args.expected),
                         "actual": display_name(args.actual),
                         "mask": None if args.mask is None else display_name(args.mask),
                         **stats.as_dict(), "tolerance": str(tolerance),
                         "ok": not failures, "failures": list(failures),
                         "diff": None if target is None else str(target)}))
    elif target is not None and target.stdout:
        tell(line)  # stdout holds the picture
    else:
        write_text(line)
    return 1 if failures else 0


def verdict_line(stats: Stats, tolerance: Tolerance, failures: tuple[str, ...]) -> str:
    """The statistics and whether they are within ``tolerance``, one ASCII line."""
    if failures:
        return f"{stats.summary()}: OUTSIDE {tolerance} ({'; '.join(failures)})"
    return f"{stats.summary()}: within {tolerance}"


def _percent(value: object) -> str:
    """``value`` as text for an argparse help string (which treats % as a format)."""
    return str(value).replace("%", "%%")


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    """Register ``compare``."""
    p = subparsers.add_parser("compare", help="compare two pictures (screenshot regression)",
                              description=DESCRIPTION)
    p.add_argument("expected", metavar="EXPECTED", help="the expected picture (- for stdin)")
    p.add_argument("actual", metavar="ACTUAL", help="the picture to check (- for stdin)")
    p.add_argument("--tolerance", type=tolerance_argument, default=GOLDEN_TOLERANCE,
                   metavar="KEY=N,...",
                   help="limits, any of mean, p99, max, rmse (levels), over (share of "
                        "pixels above threshold, e.g. 0.1%%) and threshold (levels, default "
                        f"2), e.g. mean=1,p99=4,max=32 (default: {_percent(GOLDEN_TOLERANCE)}, the "
                        "project's golden rule)")
    p.add_argument("--mask", metavar="PATH",
                   help="compare only where this picture (same size) is light (grey >= 128), "
                        "e.g. the object's pixels; a mask with no light pixel is an error")
    p.add_argument("--out", metavar="DIFF.png",
                   help="write the heat map of the pixel error with a colour bar and the "
                        "statistics (format by extension; - writes PNG to stdout)")
    p.add_argument("--json", action="store_true",
                   help="print the figures as one JSON object instead of the line")
