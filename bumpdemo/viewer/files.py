"""The viewer's output files: numbered screenshots and sheets that never overwrite."""

from __future__ import annotations

import os
import re
from collections.abc import Iterable, Iterator
from itertools import count
from pathlib import Path

import numpy as np

from ..errors import BumpdemoError
from ..maps.images import encode_png

SCREENSHOT_PATTERN = re.compile(r"bumpdemo-(\d{4,})\.png")


def screenshot_names(folder: Path) -> Iterator[Path]:
    """``bumpdemo-0001.png``, ``-0002`` …, starting after the highest one in ``folder``."""
    taken = [int(m.group(1)) for p in folder.glob("bumpdemo-*.png")
             if (m := SCREENSHOT_PATTERN.fullmatch(p.name))]
    for n in count(max(taken, default=0) + 1):
        yield folder / f"bumpdemo-{n:04d}.png"


def sheet_names(folder: Path) -> Iterator[Path]:
    """``bumpdemo-sheet.png``, then ``bumpdemo-sheet-1.png``, ``-2`` …"""
    yield folder / "bumpdemo-sheet.png"
    for n in count(1):
        yield folder / f"bumpdemo-sheet-{n}.png"


def write_new_png(image: np.ndarray, candidates: Iterable[Path]) -> Path:
    """Write ``image`` (row 0 at the top) to the first candidate path that does not exist.

    Never overwrites, also against another process racing for the same name: the
    PNG is written completely to a temporary file, then hard-linked to its name
    (which fails if the name exists). Where hard links are not supported the name
    is claimed with an exclusive create instead.
    """
    data = encode_png(image, flip=False)
    for path in candidates:
        if path.exists():
            continue
        folder = path.parent
        if not os.access(folder, os.W_OK):
            raise BumpdemoError(f"{folder}: folder is not writable; run from a writable folder")
        tmp = folder / f".{path.name}.{os.getpid()}.tmp"
        try:
            tmp.write_bytes(data)
            try:
                os.link(tmp, path)
            except FileExistsError:
                continue
            except OSError:  # no hard links on this file system
                try:
                    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
                except FileExistsError:
                    continue
                with os.fdopen(fd, "wb") as fh:
                    fh.write(data)
            return path
        except OSError as exc:
            raise BumpdemoError(f"{path}: cannot write ({exc.strerror}); "
                                "run from a writable folder") from None
        finally:
            tmp.unlink(missing_ok=True)
    raise AssertionError("candidate names are endless")  # pragma: no cover
