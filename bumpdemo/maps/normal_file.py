"""A user's tangent-space normal map: read (8- or 16-bit), checked, in bumpdemo's frame.

:func:`load_normal_map` gives unit float32 (h, w, 3) normals, +y toward +t (OpenGL's
convention; DirectX maps have green flipped), GL row order, power-of-two sides, and one
line per repair it made. Grey or height-like images and maps far from unit length are
refused in one line. Thresholds: docs/normal-maps.md. No GL here.
"""

from __future__ import annotations

import os
import warnings
from typing import Union

import numpy as np
from PIL import Image

from ..errors import BumpdemoError
from ..files.inputs import display_name, input_state
from . import deep_png, images
from .heightfield import ResampledWarning, _resample
from .mipmaps import is_power_of_two
from .normalmap import decode_normals

NormalSource = Union[str, "os.PathLike[str]", bytes, np.ndarray]

#: The two ways a normal map's green channel points: up the image (OpenGL, Blender,
#: glTF) or down it (DirectX, Unreal); ``--normal-convention``.
CONVENTIONS: tuple[str, ...] = ("gl", "dx")
DEFAULT_CONVENTION = "gl"

#: Texels within this of unit length are only quantised: renormalised without a word.
#: (8-bit codes are off by at most 0.7 %.)
UNIT_TOLERANCE = 0.02
#: A texel this far from unit length (|length − 1| above it) is no normal at all ...
FAR_FROM_UNIT = 0.5
#: ... and a map with more than this fraction of such texels is refused.
MAX_FAR_FRACTION = 0.01
#: A map with more than this fraction of texels pointing into the surface (z < 0) is
#: refused: it is an object-space map, or its blue channel is empty.
MAX_BACK_FRACTION = 0.01
#: An image whose channels differ by at most this (in 8-bit steps) on at least
#: GREY_FRACTION of its texels is a grey picture: a height field, not a normal map.
GREY_SPREAD = 2.0
GREY_FRACTION = 0.99
#: The steepest normal kept: z at least this, so that slopes stay finite downstream.
MIN_Z = 1e-3

_F32 = np.float32
_GREY_MODES = frozenset({"1", "L", "LA", "La", "I", "F"})


class NormalMapWarning(UserWarning):
    """A normal map was repaired (renormalised, resampled): the one line says how."""


def check_convention(convention: str) -> str:
    if convention not in CONVENTIONS:
        raise BumpdemoError(f"normal convention must be {' or '.join(CONVENTIONS)} "
                            f"(green up or down), got {convention!r}")
    return convention


def _height_hint(name: str) -> str:
    return f"to bump with a grey height image give it as --heightfield {name}"


# ------------------------------------------------------------------------- reading


def _texels(name: str, data: bytes, max_side: int | None) -> np.ndarray:
    """The file's RGB samples as float32 in [0, 1], file row order (16 bits kept)."""
    img = images.open_image(name, data)
    try:
        if img.mode in _GREY_MODES or img.mode.startswith("I;16"):
            raise BumpdemoError(f"{name}: is a grey image, not an RGB normal map; "
                                f"{_height_hint(name)}")
        images.check_image_size(name, *img.size, power_of_two=True, max_side=max_side)
        deep = deep_png.is_deep_colour_png(data)
        if not deep and images.stored_bits(img) > 8:
            raise BumpdemoError(f"{name}: is a {images.stored_bits(img)}-bit colour image "
                                "other than PNG; save the normal map as a 16- or 8-bit PNG")
    except BaseException:
        img.close()
        raise

    def convert(im: Image.Image) -> np.ndarray:
        if deep:
            return deep_png.read_deep_colour(data)[..., :3].astype(_F32) / _F32(65535)
        return np.asarray(im.convert("RGB"), dtype=_F32) / _F32(255)

    return images.decode(name, img, data, convert)


def _decode(unit: np.ndarray, eight_bit: bool) -> np.ndarray:
    """Vectors from samples in [0, 1]: 8-bit ones as bumpdemo encodes them
    (:func:`~bumpdemo.maps.normalmap.decode_normals`), deeper ones as ``2·v − 1``."""
    if eight_bit:
        codes = np.rint(unit * _F32(255)).astype(np.uint8)
        return decode_normals(codes)
    return unit * _F32(2) - _F32(1)


def _from_array(a: np.ndarray) -> tuple[np.ndarray, bool]:
    """An API array as samples in [0, 1] (uint8, uint16) or vectors (floats in [-1, 1])."""
    if a.ndim != 3 or a.shape[2] not in (3, 4) or a.size == 0:
        raise BumpdemoError(f"normal map array must be (h, w, 3|4), got shape {a.shape}")
    a = a[..., :3]
    if a.dtype == np.uint8:
        return a.astype(_F32) / _F32(255), True
    if a.dtype == np.uint16:
        return a.astype(_F32) / _F32(65535), False
    if np.issubdtype(a.dtype, np.floating):
        if not np.all(np.isfinite(a)) or float(np.abs(a).max()) > 1.5:
            raise BumpdemoError("normal map array: float vectors must be finite, each "
                                "component in [-1, 1]")
        return (a.astype(_F32) + _F32(1)) / _F32(2), False
    raise BumpdemoError(f"normal map array has unsupported dtype {a.dtype}; give uint8, "
                        "uint16 or float vectors")


# ------------------------------------------------------------------------ checking


def _refuse_grey(name: str, unit: np.ndarray) -> None:
    spread = unit.max(axis=2) - unit.min(axis=2)
    if np.mean(spread <= GREY_SPREAD / 255.0) >= GREY_FRACTION:
        raise BumpdemoError(f"{name}: is a grey picture (R = G = B), a height field rather "
                            f"than a normal map; {_height_hint(name)}")


def _checked(name: str, v: np.ndarray) -> tuple[np.ndarray, list[str]]:
    """Unit vectors from decoded ones, or a one-line refusal; the repair notes."""
    length = np.sqrt(np.einsum("...i,...i->...", v, v, dtype=np.float64))
    off = np.abs(length - 1.0)
    n = off.size
    far = float(np.count_nonzero(off > FAR_FROM_UNIT)) / n
    if far > MAX_FAR_FRACTION:
        raise BumpdemoError(
            f"{name}: {far:.0%} of the texels are far from unit length (more than "
            f"{FAR_FROM_UNIT:.0%} off; at most {MAX_FAR_FRACTION:.0%} may be): not a normal "
            f"map? A height field goes with --heightfield, a colour picture with --texture")
    back = float(np.count_nonzero(v[..., 2] < 0)) / n
    if back > MAX_BACK_FRACTION:
        raise BumpdemoError(
            f"{name}: {back:.0%} of the texels point into the surface (blue below half): "
            "bumpdemo reads tangent-space normal maps, not object-space ones")
    notes = []
    repaired = off > UNIT_TOLERANCE
    if repaired.any():
        notes.append(f"{name}: renormalised {np.count_nonzero(repaired)} of {n} texels "
                     f"({np.mean(repaired):.1%}) that were more than {UNIT_TOLERANCE:.0%} "
                     f"from unit length (mean {np.mean(off[repaired]):.1%}, up to "
                     f"{off.max():.0%} off)")
    zero = length < 1e-6
    out = v / np.where(zero, 1.0, length)[..., None].astype(_F32)
    if zero.any():
        out[zero] = (0.0, 0.0, 1.0)
        notes.append(f"{name}: {np.count_nonzero(zero)} texels of length 0 made flat")
    np.maximum(out[..., 2], _F32(MIN_Z), out=out[..., 2])
    return _unit(out), notes


def _unit(v: np.ndarray) -> np.ndarray:
    v = np.asarray(v, dtype=_F32)
    v /= np.sqrt(np.einsum("...i,...i->...", v, v))[..., None]
    return v


def scaled_normals(normals: np.ndarray, scale: float) -> np.ndarray:
    """glTF's ``normalTexture.scale``: ``normalize(x·scale, y·scale, z)``."""
    if scale == 1.0:
        return normals
    out = np.array(normals, dtype=_F32, copy=True)
    out[..., :2] *= _F32(scale)
    return _unit(out)


# -------------------------------------------------------------------------- public


def _read(source: NormalSource, max_side: int | None, name: str | None
          ) -> tuple[str, np.ndarray, bool]:
    if isinstance(source, np.ndarray):
        unit, eight = _from_array(np.asarray(source))
        label = name or "normal map array"
        images.check_image_size(label, unit.shape[1], unit.shape[0], power_of_two=True,
                                max_side=max_side)
        return label, unit[::-1], eight  # arrays come in GL row order: undo the flip
    if isinstance(source, (bytes, bytearray, memoryview)):
        data = bytes(source)
        label = name or "embedded normal map"
    else:
        if input_state(source)[0] == "missing":
            raise BumpdemoError(f"{source}: no such file; --normalmap takes a normal-map "
                                "image (PNG)")
        label = name or display_name(source)
        data = images.image_bytes(source)
    eight = not deep_png.is_deep_colour_png(data)
    return label, _texels(label, data, max_side), eight


def load_normal_map(source: NormalSource, convention: str = DEFAULT_CONVENTION,
                    scale: float = 1.0, *, max_side: int | None = None,
                    name: str | None = None) -> tuple[np.ndarray, tuple[str, ...]]:
    """``(normals, notes)``: float32 (h, w, 3) unit tangent-space normals, +x along +s,
    +y along +t (whatever ``convention`` the file is in), +z out of the surface; GL row
    order; power-of-two sides (others resampled, with a note). ``notes``: one line per
    repair (renormalised texels, resampling), for the caller to print.

    ``source``: an image path, the bytes of one (a model's embedded image; ``name``
    names it in messages), or an array in GL row order (uint8 or uint16 samples, or
    float vectors in [-1, 1]). 8-bit samples decode as bumpdemo's ``(byte − 128)/127``,
    16-bit ones as ``2·v/65535 − 1``; both renormalised. ``scale``: glTF's normal scale,
    multiplying x and y before normalising. Raises :class:`BumpdemoError` (one line).
    """
    check_convention(convention)
    label, unit, eight = _read(source, max_side, name)
    _refuse_grey(label, unit)
    normals, notes = _checked(label, _decode(unit, eight))
    normals = np.ascontiguousarray(normals[::-1])  # file rows top first → GL order
    if convention == "dx":
        normals[..., 1] *= -1
    h, w = normals.shape[:2]
    if not (is_power_of_two(h) and is_power_of_two(w)):
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", ResampledWarning)
            resampled = _resample((normals + _F32(1)) * _F32(0.5), label)
        notes += [str(c.message) for c in caught]
        normals = _unit(resampled * _F32(2) - _F32(1))
    return scaled_normals(normals, float(scale)), tuple(notes)


def normals_of_file(source: NormalSource, convention: str = DEFAULT_CONVENTION, *,
                    max_side: int | None = None) -> np.ndarray:
    """:func:`load_normal_map`'s normals, its notes given as :class:`NormalMapWarning`\\ s
    (what the command line prints as one ``warning:`` line each)."""
    normals, notes = load_normal_map(source, convention, max_side=max_side)
    for line in notes:
        warnings.warn(line, NormalMapWarning, stacklevel=2)
    return normals
