"""The labelled side-by-side comparison sheet (``bumpdemo shot --technique all``)."""

from __future__ import annotations

import numpy as np
from PIL import Image, ImageDraw, ImageFont

from ..errors import BumpdemoError
from ..maps.images import MAX_PIXELS

LABEL_HEIGHT = 22
GAP = 4


def sheet_size(count: int, size: tuple[int, int]) -> tuple[int, int]:
    """(width, height) of the sheet of ``count`` frames of ``size``."""
    w, h = size
    return count * w + (count - 1) * GAP, h + LABEL_HEIGHT


def check_sheet_size(count: int, size: tuple[int, int]) -> None:
    """Refuse, before rendering, a sheet bumpdemo could not read back (pixel limit)."""
    sw, sh = sheet_size(count, size)
    if sw * sh > MAX_PIXELS:
        side = int(((MAX_PIXELS // count) ** 0.5) * 0.99)
        raise BumpdemoError(f"a sheet of {count} frames of {size[0]}x{size[1]} would be "
                            f"{sw}x{sh}, above the {MAX_PIXELS} pixel limit bumpdemo reads; "
                            f"use --size {side}x{side} or less, or one --technique")


def compose_sheet(images: dict[str, np.ndarray]) -> np.ndarray:
    """Place same-sized frames side by side, each with its name above it."""
    frames = list(images.values())
    h, w = frames[0].shape[:2]
    sheet = Image.new("RGB", sheet_size(len(frames), (w, h)), (18, 20, 24))
    draw = ImageDraw.Draw(sheet)
    font = ImageFont.load_default()
    for k, (name, frame) in enumerate(images.items()):
        x = k * (w + GAP)
        sheet.paste(Image.fromarray(frame), (x, LABEL_HEIGHT))
        left, top, right, bottom = draw.textbbox((0, 0), name, font=font)
        draw.text((x + (w - (right - left)) // 2, (LABEL_HEIGHT - (bottom - top)) // 2 - top),
                  name, fill=(230, 232, 236), font=font)
    return np.asarray(sheet)
