"""The labelled side-by-side comparison sheet (``bumpdemo shot --technique all``)."""

from __future__ import annotations

import numpy as np
from PIL import Image, ImageDraw, ImageFont

LABEL_HEIGHT = 22
GAP = 4


def compose_sheet(images: dict[str, np.ndarray]) -> np.ndarray:
    """Place same-sized frames side by side, each with its name above it."""
    frames = list(images.values())
    h, w = frames[0].shape[:2]
    width = len(frames) * w + (len(frames) - 1) * GAP
    sheet = Image.new("RGB", (width, h + LABEL_HEIGHT), (18, 20, 24))
    draw = ImageDraw.Draw(sheet)
    font = ImageFont.load_default()
    for k, (name, frame) in enumerate(images.items()):
        x = k * (w + GAP)
        sheet.paste(Image.fromarray(frame), (x, LABEL_HEIGHT))
        left, top, right, bottom = draw.textbbox((0, 0), name, font=font)
        draw.text((x + (w - (right - left)) // 2, (LABEL_HEIGHT - (bottom - top)) // 2 - top),
                  name, fill=(230, 232, 236), font=font)
    return np.asarray(sheet)
