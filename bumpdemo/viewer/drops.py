"""Files dropped onto the viewer's window: a model becomes the scene's mesh, an image its
height field, colour texture or normal map by what the image is (:func:`image_role`).
:func:`apply_drop` is the glfw drop callback's work, testable without a window."""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from ..errors import BumpdemoError, clip
from ..maps import images
from ..meshes import MESH_SUFFIXES
from ..techniques.drawable import MESH_REFERENCE, NotDrawable, check_drawable
from .controls import ViewState

#: The side an image is looked at in to tell what it is (a thumbnail, not the map).
LOOK_SIDE = 64
#: A normal map: most texels (this share) of unit length within this much, facing out.
NORMAL_SHARE, NORMAL_SLACK = 0.9, 0.15
#: A grey picture: channels within this many 8-bit steps of each other almost everywhere.
GREY_STEPS, GREY_SHARE = 3, 0.99


def image_role(path: str | os.PathLike[str]) -> str:
    """"heightfield" (a grey picture), "normalmap" (RGB whose texels are unit vectors
    facing out, as ``128 + 127·n`` encodes them) or "texture" (any other colour picture);
    from a thumbnail. A one-line BumpdemoError if it is no image."""
    img = images.open_image(path)
    with img:
        if img.mode in ("1", "L", "LA", "La", "I", "F") or img.mode.startswith("I;16"):
            return "heightfield"
        img.draft("RGB", (LOOK_SIDE, LOOK_SIDE))
        small = img.convert("RGB")
        small.thumbnail((LOOK_SIDE, LOOK_SIDE))
        rgb = np.asarray(small, dtype=np.float64)
    spread = rgb.max(axis=-1) - rgb.min(axis=-1)
    if (spread <= GREY_STEPS).mean() >= GREY_SHARE:
        return "heightfield"
    v = rgb / 255 * 2 - 1
    unit = np.abs(np.linalg.norm(v, axis=-1) - 1) < NORMAL_SLACK
    if (unit & (v[..., 2] > 0)).mean() >= NORMAL_SHARE:
        return "normalmap"
    return "texture"


def apply_drop(state: ViewState, paths: Sequence[str]) -> ViewState:
    """``state`` with the dropped files loaded, in order (a later one of a kind wins),
    and a HUD message saying what became what, or why a file was not used. A model the
    current technique cannot draw (the torus-only reference) switches to perpixel."""
    scene, technique, said = state.scene, state.technique, []
    for text in paths:
        path = Path(text)
        try:
            if path.suffix.lower() in MESH_SUFFIXES:
                scene = scene.replace(mesh=text)
                said.append(f"mesh {path.name}")
                try:
                    check_drawable(scene, technique)
                except NotDrawable:
                    technique = MESH_REFERENCE
                    said.append(f"{state.technique} draws the torus alone: {technique}")
                continue
            role = image_role(text)
            if role == "normalmap":
                scene = scene.replace(normalmap=text)
            elif role == "heightfield":
                scene = scene.replace(heightfield=text, normalmap=None)
            else:
                scene = scene.replace(texture=text)
            said.append(f"{role} {path.name}")
        except BumpdemoError as exc:
            said.append(clip(f"{path.name} not used: {exc}", 160))
    if not said:
        return state
    return state.replace(scene=scene, technique=technique, message="; ".join(said))


__all__ = ["apply_drop", "image_role"]
