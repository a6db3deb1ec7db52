"""Reading and writing images the way every command needs: safely.

Conventions used throughout bumpdemo:

* Texture arrays are in **GL row order**: row 0 is t = 0, the *bottom* of the picture.
  Files are stored top row first, so loading (:mod:`bumpdemo.maps.heightfield`) and
  :func:`write_png` flip.
  Rendered frames (``render()``) are the exception: they are ordinary pictures,
  row 0 at the top, and are written with ``flip=False``.
* Output is written atomically: a temporary file in the destination folder, then
  ``os.replace``. A failed or interrupted write never leaves half a PNG, and an
  existing file is only replaced by a complete one.
"""

from __future__ import annotations

import io
import os
import tempfile
import warnings
from pathlib import Path

import numpy as np
from PIL import Image, UnidentifiedImageError

from ..errors import BumpdemoError

#: Refuse images above this many pixels before decoding them (decompression bombs).
MAX_PIXELS = 64 * 1024 * 1024


def _open(path: Path) -> Image.Image:
    if not path.exists():
        raise BumpdemoError(f"{path}: no such file; check the path")
    if path.is_dir():
        raise BumpdemoError(f"{path}: is a folder, not an image file")
    try:
        with warnings.catch_warnings():  # our own pixel limit below speaks for us
            warnings.simplefilter("ignore", Image.DecompressionBombWarning)
            img = Image.open(path)
    except UnidentifiedImageError:
        raise BumpdemoError(f"{path}: not an image Pillow can read; give a PNG, TGA or JPEG"
                            ) from None
    except Image.DecompressionBombError:
        raise BumpdemoError(f"{path}: image is far above the {MAX_PIXELS} pixel limit; "
                            "scale it down first") from None
    except OSError as exc:
        raise BumpdemoError(f"{path}: cannot be read ({exc}); check the file") from None
    w, h = img.size
    if w == 0 or h == 0 or w * h > MAX_PIXELS:
        img.close()
    if w == 0 or h == 0:
        raise BumpdemoError(f"{path}: image has zero size ({w}x{h})")
    if w * h > MAX_PIXELS:
        raise BumpdemoError(
            f"{path}: image is {w}x{h}, above the {MAX_PIXELS} pixel limit; scale it down first"
        )
    return img



def open_image(path: str | os.PathLike[str]) -> Image.Image:
    """The Pillow image for ``path``, checked (exists, readable, sane size), not yet decoded."""
    return _open(Path(path))


def check_writable(path: str | os.PathLike[str]) -> Path:
    """Fail early, with one line, if ``path`` cannot be written as an output file."""
    path = Path(path)
    folder = path.parent if str(path.parent) else Path(".")
    if path.is_dir():
        raise BumpdemoError(f"{path}: is a folder; give a file name such as {path / 'out.png'}")
    if not folder.is_dir():
        raise BumpdemoError(f"{path}: folder {folder} does not exist; create it first")
    if not os.access(folder, os.W_OK):
        raise BumpdemoError(f"{path}: folder {folder} is not writable; choose another --out")
    if path.exists() and not os.access(path, os.W_OK):
        raise BumpdemoError(f"{path}: file is not writable; choose another --out")
    return path


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def atomic_write_bytes(path: str | os.PathLike[str], data: bytes) -> Path:
    """Write ``data`` to ``path`` via a temporary file and rename (never half a file)."""
    path = check_writable(path)
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    except OSError as exc:
        raise BumpdemoError(f"{path}: cannot write there ({exc.strerror}); choose another "
                            "output path") from None
    try:
        # mkstemp makes the file 0600; give it the mode a plain open() would have
        # (or keep the mode of the file it replaces).
        mode = path.stat().st_mode & 0o777 if path.exists() else 0o666 & ~_umask()
        os.fchmod(fd, mode)
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
        os.replace(tmp, path)
    except OSError as exc:
        Path(tmp).unlink(missing_ok=True)
        raise BumpdemoError(f"{path}: writing failed ({exc.strerror}); nothing was written, "
                            "choose another output path") from None
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def encode_png(image: np.ndarray, *, flip: bool) -> bytes:
    """PNG bytes of a uint8 (h, w), (h, w, 3) or (h, w, 4) array."""
    arr = np.asarray(image)
    if arr.dtype != np.uint8:
        raise TypeError(f"encode_png needs uint8 data, got {arr.dtype}")
    if flip:
        arr = arr[::-1]
    buf = io.BytesIO()
    # compress_level 1: a frame is written in a few ms; the files are still small.
    Image.fromarray(np.ascontiguousarray(arr)).save(buf, format="PNG", compress_level=1)
    return buf.getvalue()


def write_png(path: str | os.PathLike[str], image: np.ndarray, *, flip: bool) -> Path:
    """Write a uint8 image as PNG, atomically. ``flip=True`` for GL-row-order arrays."""
    return atomic_write_bytes(path, encode_png(image, flip=flip))
