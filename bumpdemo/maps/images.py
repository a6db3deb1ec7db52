"""Reading images the way every command needs: safely, from the header first.

Input goes through :mod:`bumpdemo.files.inputs` (regular files or stdin, bounded);
the size is checked from the header before decoding, and a PNG's structure before
Pillow reads it (:mod:`.pngcheck`). Texture arrays are in GL row order (row 0 at the
bottom); rendered frames are ordinary pictures (row 0 at the top).
"""

from __future__ import annotations

import io
import logging
import os
import re
import struct
import sys
import tempfile
import warnings
import zlib
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import TypeVar

import numpy as np
from PIL import Image

from ..errors import BumpdemoError
from ..files import outputs
from ..files.inputs import display_name, read_input
from .mipmaps import next_power_of_two
from .pngcheck import PNG_SIGNATURE, check_png

T = TypeVar("T")

# Pillow logs some refusals ("More samples per pixel than can be decoded") at WARNING;
# with no handler, Python would print them as extra lines beside our one-line error.
logging.getLogger("PIL").addHandler(logging.NullHandler())

#: Refuse images above this many pixels before decoding them (decompression bombs).
MAX_PIXELS = 64 * 1024 * 1024
#: Largest image file read: an uncompressed 16-bit RGBA image at the pixel limit.
MAX_FILE_BYTES = MAX_PIXELS * 8 + (1 << 20)

#: What Pillow raises on a damaged file, besides OSError (the fuzz test found them).
DECODE_ERRORS = (OSError, ValueError, SyntaxError, EOFError, struct.error, IndexError,
                 KeyError, TypeError, ZeroDivisionError, OverflowError, zlib.error,
                 NotImplementedError, AttributeError, RuntimeError, MemoryError)


def _reason(exc: BaseException) -> str:
    text = str(exc).strip()
    return text.splitlines()[0][:200] if text else type(exc).__name__


def image_bytes(source: str | os.PathLike[str]) -> bytes:
    """The file's bytes (a regular file or stdin, bounded; one-line errors)."""
    return read_input(source, MAX_FILE_BYTES)


def resampled_size(name: str, w: int, h: int) -> tuple[int, int]:
    """The power-of-two size a ``w``×``h`` map is resampled to (the one message when
    that is above :data:`MAX_PIXELS`)."""
    nw, nh = next_power_of_two(w), next_power_of_two(h)
    if nw * nh > MAX_PIXELS:
        raise BumpdemoError(f"{name}: {w}x{h} would be resampled to {nw}x{nh}, above the "
                            f"{MAX_PIXELS} pixel limit; scale it to a power of two first")
    return nw, nh


def check_image_size(name: str, w: int, h: int, *, power_of_two: bool = False,
               max_side: int | None = None) -> tuple[int, int]:
    """The size the image will have (``power_of_two``: rounded up, as the loaders
    resample), checked against :data:`MAX_PIXELS` and ``max_side`` (the GL context's
    ``GL_MAX_TEXTURE_SIZE``). One-line errors; nothing is decoded."""
    if w <= 0 or h <= 0:
        raise BumpdemoError(f"{name}: image has zero size ({w}x{h})")
    if w * h > MAX_PIXELS:
        raise BumpdemoError(f"{name}: image is {w}x{h}, above the {MAX_PIXELS} pixel "
                            "limit; scale it down first")
    nw, nh = resampled_size(name, w, h) if power_of_two else (w, h)
    if max_side is not None and max(nw, nh) > max_side:
        grown = f" (resampled to {nw}x{nh})" if (nw, nh) != (w, h) else ""
        raise BumpdemoError(f"{name}: image is {w}x{h}{grown}, above this GL's largest "
                            f"texture side {max_side} (GL_MAX_TEXTURE_SIZE); scale it down")
    return nw, nh


def open_image(source: str | os.PathLike[str], data: bytes | None = None) -> Image.Image:
    """The Pillow image of ``source`` (its bytes read if not given), header checked
    (readable, an image, sane size), not yet decoded."""
    name = display_name(source)
    if data is None:
        data = image_bytes(source)
    try:
        with warnings.catch_warnings(), c_stderr():  # our own messages speak for us
            warnings.simplefilter("ignore")
            img = Image.open(io.BytesIO(data))
    except Image.DecompressionBombError:
        raise BumpdemoError(f"{name}: image is far above the {MAX_PIXELS} pixel limit; "
                            "scale it down first") from None
    except Image.UnidentifiedImageError:
        raise BumpdemoError(f"{name}: not an image Pillow can read; give a PNG, TGA or JPEG"
                            ) from None
    except DECODE_ERRORS as exc:
        raise BumpdemoError(f"{name}: not a readable image ({_reason(exc)}); check the file"
                            ) from None
    try:
        w, h = img.size
        check_image_size(name, int(w), int(h))
    except BaseException:
        img.close()
        raise
    return img


#: Pillow raw modes that unpack more than 8 bits a channel (``RGB;16B``: a 48-bit PNG)
#: into an 8-bit mode; ``RGB;16`` without a byte order is 5-6-5 packed, 8 bits or less.
_DEEP_RAWMODE = re.compile(r"[A-Za-z]+;(16|32)[BLN]|L;(16|32)")


def stored_bits(img: Image.Image) -> int:
    """Bits a channel the file stores: 16 (or 32) where Pillow would open it as an 8-bit
    mode and drop the low bits (16-bit colour PNG or TIFF, PPM above 255), else 8. From
    the header alone (call it before decoding)."""
    for tile in getattr(img, "tile", None) or ():
        args = tile[3] if len(tile) > 3 else None
        raw = args if isinstance(args, str) else (
            args[0] if isinstance(args, tuple) and args and isinstance(args[0], str) else "")
        if (tile[0] == "ppm" and isinstance(args, tuple) and len(args) > 1
                and isinstance(args[1], int) and args[1] > 255):
            return 16
        deep = _DEEP_RAWMODE.fullmatch(raw)
        if deep:
            return int(deep.group(1) or deep.group(2))
    return 8


class _Said:
    """What C decoders wrote to stderr during a decode."""

    text = ""

    def first_line(self) -> str:
        lines = [x.strip() for x in self.text.splitlines() if x.strip()]
        return lines[0][:200] if lines else "no reason given"


@contextmanager
def c_stderr() -> Iterator[_Said]:
    """Capture file descriptor 2 while C decoders (libtiff, libjpeg) run: they print
    warnings there, which would break the one-line promise. The text is handed back."""
    said = _Said()
    try:
        saved = os.dup(2)
    except OSError:
        yield said
        return
    with tempfile.TemporaryFile() as sink:
        os.dup2(sink.fileno(), 2)
        try:
            yield said
        finally:
            os.dup2(saved, 2)
            os.close(saved)
            sink.seek(0)
            said.text = sink.read(1 << 16).decode(errors="replace")


def decode(source: str | os.PathLike[str], img: Image.Image, data: bytes,
           convert: Callable[[Image.Image], T]) -> T:
    """``convert(img)`` after a full load, with every decoding failure one line.

    ``data`` are the file's bytes: a PNG is checked first (:func:`check_png`)."""
    name = display_name(source)
    said = _Said()
    try:
        if data.startswith(PNG_SIGNATURE):
            problem = check_png(data)
            if problem:
                raise BumpdemoError(f"{name}: image data is damaged or truncated ({problem})")
        with warnings.catch_warnings(), c_stderr() as said:
            warnings.simplefilter("ignore")
            try:
                img.load()
            finally:
                sys.stderr.flush()
        if any(word in said.text for word in ("Corrupt", "premature end")):  # libjpeg
            raise BumpdemoError(f"{name}: image data is damaged or truncated "
                                f"({said.first_line()})")
        return convert(img)
    except BumpdemoError:
        raise
    except DECODE_ERRORS as exc:
        if isinstance(exc, MemoryError):
            raise BumpdemoError(f"{name}: out of memory decoding it; scale it down") from None
        reason = _reason(exc)
        if said.text and ("decoder error" in reason or reason == type(exc).__name__):
            reason = said.first_line()  # what libtiff / libjpeg said is more telling
        raise BumpdemoError(f"{name}: image data is damaged or truncated ({reason})"
                            ) from None
    finally:
        img.close()



# ---- writing (kept for the PNG writers; the logic lives in bumpdemo.files.outputs) ---------
def atomic_write_bytes(path: str | os.PathLike[str], data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically (see :mod:`bumpdemo.files.outputs`)."""
    return outputs.write_bytes(path, data)


def encode_png(image: np.ndarray, *, flip: bool) -> bytes:
    """PNG bytes of a uint8 (h, w), (h, w, 3) or (h, w, 4) array."""
    arr = np.asarray(image)
    if arr.dtype != np.uint8:
        raise TypeError(f"encode_png needs uint8 data, got {arr.dtype}")
    return outputs.encode_image(arr, "PNG", flip=flip)


def write_png(path: str | os.PathLike[str], image: np.ndarray, *, flip: bool) -> Path:
    """Write a uint8 image as PNG, atomically. ``flip=True`` for GL-row-order arrays."""
    return atomic_write_bytes(path, encode_png(image, flip=flip))
