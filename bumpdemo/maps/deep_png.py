"""16-bit colour PNGs read at 16 bits: Pillow opens them as 8-bit RGB(A), low bits lost.

Pillow's own PNG decoder (inflate and unfilter, in C) is run twice on the image data,
once unpacking each sample's high byte and once its low byte; the two make the
samples. The file has passed :func:`~bumpdemo.maps.pngcheck.check_png` first.
"""

from __future__ import annotations

import struct

import numpy as np
from PIL import Image

from .pngcheck import PNG_SIGNATURE

#: PNG colour type → (Pillow mode, channels) of the 16-bit colour images read here.
_COLOUR_TYPES = {2: ("RGB", 3), 6: ("RGBA", 4)}


def png_header(data: bytes) -> tuple[int, int, int, int, int] | None:
    """(width, height, bit depth, colour type, interlace) of a PNG; None if not one."""
    if not data.startswith(PNG_SIGNATURE) or len(data) < 33 or data[12:16] != b"IHDR":
        return None
    w, h, depth, color, _, _, interlace = struct.unpack(">IIBBBBB", data[16:29])
    return w, h, depth, color, interlace


def is_deep_colour_png(data: bytes) -> bool:
    """Whether ``data`` is a 16-bit RGB or RGBA PNG (what :func:`read_deep_colour` reads)."""
    header = png_header(data)
    return header is not None and header[2] == 16 and header[3] in _COLOUR_TYPES


def _image_data(data: bytes) -> bytes:
    """The concatenated IDAT chunk bodies (the structure is already checked)."""
    parts, pos = [], len(PNG_SIGNATURE)
    while pos + 8 <= len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        if kind == b"IDAT":
            parts.append(data[pos + 8:pos + 8 + length])
        elif kind == b"IEND":
            break
        pos += 12 + length
    return b"".join(parts)


def read_deep_colour(data: bytes) -> np.ndarray:
    """uint16 (h, w, 3|4) samples of a checked 16-bit RGB(A) PNG, file row order.

    Pillow's raw mode ``RGB;16B`` takes the first (high, PNG being big-endian) byte of
    each sample and ``RGB;16L``, meant for little-endian data, the second (low) one; the
    unfiltering works on whole pixels of 6 (8) bytes either way, so both decodes see the
    same bytes. Raises the decoders' errors (the caller makes them one line).
    """
    header = png_header(data)
    if header is None or header[2] != 16 or header[3] not in _COLOUR_TYPES:
        raise ValueError("not a 16-bit RGB or RGBA PNG")
    w, h, _, color, interlace = header
    mode, channels = _COLOUR_TYPES[color]
    stream = _image_data(data)
    high, low = (np.asarray(Image.frombytes(mode, (w, h), stream, "zip",
                                            (f"{mode};16{order}", interlace)))
                 for order in "BL")
    out = high.astype(np.uint16)
    out <<= 8
    out |= low
    return out.reshape(h, w, channels)
