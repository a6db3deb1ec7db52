"""The viewer's output files: numbered screenshots and sheets that never overwrite."""

from __future__ import annotations

import re
from collections.abc import Iterable, Iterator
from itertools import count
from pathlib import Path

import numpy as np

from ..files.outputs import write_new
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

    Never overwrites, also against another process racing for the same name, and
    leaves no temporary file (:func:`bumpdemo.files.outputs.write_new`).
    """
    return write_new(encode_png(image, flip=False), candidates)
