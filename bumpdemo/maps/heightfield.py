"""Loading the artist's input: the grey-scale height field and the colour texture.

Any picture (a path, a shipped asset name, or an array) becomes the one form the rest
uses: float32 (h, w) in [0, 1], GL row order, power-of-two sides (others are resampled
up, with a :class:`ResampledWarning`). Every user-caused failure is a one-line
:class:`~bumpdemo.errors.BumpdemoError`; nothing is decoded before the header is checked.
"""

from __future__ import annotations

import os
import warnings
from collections.abc import Callable
from pathlib import Path
from typing import Union

import numpy as np
from PIL import Image

from ..errors import BumpdemoError
from ..files.inputs import display_name, input_state
from . import assets, images
from .mipmaps import is_power_of_two

Source = Union[str, "os.PathLike[str]", np.ndarray]

_F32 = np.float32
#: Rec. 601 luma weights (Pillow's convert("L") uses the same).
REC601 = (0.299, 0.587, 0.114)


class ResampledWarning(UserWarning):
    """A non-power-of-two image was resampled to the next power of two."""


class _BadValues(ValueError):
    """Decoded fine, but the values are no height field (NaN, outside the range)."""


# ----------------------------------------------------------------------------- files


def resolve_source(source: str | os.PathLike[str], kind: str = "height") -> Path:
    """The file a path or shipped-asset name stands for (``kind``: "height" or "color").

    An existing file wins over an asset of the same name; ``-`` (stdin) stands for
    itself. Raises :class:`BumpdemoError` when neither exists, or the path cannot be
    looked at (a symlink loop, no permission).
    """
    path = Path(source)
    state, _ = input_state(source)
    if state != "missing":
        return path
    name = str(source)
    if os.sep not in name and "/" not in name and "." not in name:
        try:
            names = assets.asset_names()
        except FileNotFoundError:
            names = []
        if name in names:
            return assets.asset_path(f"{name}_{kind}.png")
        shipped = f" (shipped assets: {', '.join(names)})" if names else ""
        raise BumpdemoError(f"{name}: no such file or shipped asset{shipped}")
    raise BumpdemoError(f"{path}: no such file; check the path")


def _load(path: Path, convert: Callable[[Image.Image], np.ndarray],
          max_side: int | None) -> np.ndarray:
    """Read, check the size from the header (as resampled to powers of two, against
    the pixel limit and ``max_side``), and only then decode."""
    data = images.image_bytes(path)
    img = images.open_image(path, data)
    try:
        images.check_image_size(display_name(path), *img.size, power_of_two=True,
                          max_side=max_side)
        if img.mode in _RGB_MODES and images.stored_bits(img) > 8:
            raise BumpdemoError(
                f"{display_name(path)}: is a {images.stored_bits(img)}-bit colour picture, "
                "which would be read with its low bits dropped; save it as 8-bit RGB "
                "(or a height field as 16-bit grey)")
    except BaseException:
        img.close()
        raise

    def checked(im: Image.Image) -> np.ndarray:
        try:
            return convert(im)
        except _BadValues as exc:  # the file is fine, its values are not
            raise BumpdemoError(f"{display_name(path)}: {exc}") from None

    return images.decode(path, img, data, checked)


def _grey_from_image(img) -> np.ndarray:  # noqa: ANN001
    """float32 (h, w) in [0, 1], file row order (top row first)."""
    mode = img.mode
    if mode == "L":
        return np.asarray(img, dtype=_F32) / _F32(255)
    if mode.startswith("I;16"):
        return np.asarray(img).astype(_F32) / _F32(65535)
    if mode == "I":
        a = np.asarray(img)
        lo, hi = int(a.min()), int(a.max())
        if lo < 0 or hi > 65535:
            raise _BadValues(f"32-bit integer grey values {lo}..{hi} are outside 0..65535")
        return a.astype(_F32) / _F32(65535)
    if mode == "F":
        a = np.asarray(img, dtype=_F32)
        _check_float_range(a, "32-bit float grey image")
        return a.copy()
    if mode in ("1", "LA", "La"):
        return np.asarray(img.convert("L"), dtype=_F32) / _F32(255)
    if mode not in _RGB_MODES:
        raise _BadValues(f"image mode {mode} is not supported; save it as grey or RGB")
    rgb = np.asarray(img.convert("RGB"), dtype=_F32)
    return _luminance(rgb) / _F32(255)


def _luminance(rgb: np.ndarray) -> np.ndarray:
    r, g, b = REC601
    out = rgb[..., 0] * _F32(r)
    out += rgb[..., 1] * _F32(g)
    out += rgb[..., 2] * _F32(b)
    return out


# ---------------------------------------------------------------------------- arrays


def _check_float_range(a: np.ndarray, what: str) -> None:
    if not np.all(np.isfinite(a)):
        raise _BadValues(f"{what} contains NaN or infinity")
    lo, hi = float(a.min()), float(a.max())
    if lo < 0.0 or hi > 1.0:
        raise _BadValues(f"{what} has values {lo:g}..{hi:g}, outside [0, 1]")


def _array_to_unit(a: np.ndarray, what: str) -> np.ndarray:
    """Any numeric array to float32 in [0, 1] (same shape); ValueError when invalid."""
    if a.size == 0:
        raise ValueError(f"{what} is empty (shape {a.shape})")
    if a.dtype == np.bool_:
        return a.astype(_F32)
    if a.dtype == np.uint8:
        return a.astype(_F32) / _F32(255)  # true division: 255 → exactly 1
    if a.dtype == np.uint16:
        return a.astype(_F32) / _F32(65535)
    if np.issubdtype(a.dtype, np.integer):
        lo, hi = int(a.min()), int(a.max())
        if lo < 0 or hi > 255:
            raise ValueError(f"{what} ({a.dtype}) has values {lo}..{hi}; integers must be 0..255")
        return a.astype(_F32) / _F32(255)
    if np.issubdtype(a.dtype, np.floating):
        _check_float_range(a, what)
        return a.astype(_F32)
    raise ValueError(f"{what} has unsupported dtype {a.dtype}")


# ------------------------------------------------------------------------ resampling


def _resample(a: np.ndarray, name: str, stacklevel: int = 3) -> np.ndarray:
    """float32 (h, w) or (h, w, c) in [0, 1] up to power-of-two sides, with a warning."""
    h, w = a.shape[:2]
    if is_power_of_two(h) and is_power_of_two(w):
        return a
    nw, nh = images.resampled_size(name, w, h)
    warnings.warn(
        f"{name}: {w}x{h} is not a power of two; resampled to {nw}x{nh}",
        ResampledWarning,
        stacklevel=stacklevel,  # point at the caller of the public loader
    )
    planes = a[..., None] if a.ndim == 2 else a
    out = np.empty((nh, nw, planes.shape[2]), dtype=_F32)
    for c in range(planes.shape[2]):
        img = Image.fromarray(np.ascontiguousarray(planes[..., c], dtype=_F32), mode="F")
        out[..., c] = np.asarray(img.resize((nw, nh), Image.Resampling.BICUBIC))
    np.clip(out, 0.0, 1.0, out=out)  # bicubic overshoots at sharp steps
    return out[..., 0] if a.ndim == 2 else out


# ---------------------------------------------------------------------------- public


def _check_array_size(a: np.ndarray, what: str, max_side: int | None) -> None:
    h, w = a.shape[:2]
    if h and w:
        images.check_image_size(what, w, h, power_of_two=True, max_side=max_side)


def load_heightfield(source: Source, max_side: int | None = None) -> np.ndarray:
    """float32 (h, w) heights in [0, 1], GL row order, power-of-two sides.

    ``source``: a path to any image Pillow reads (8-bit grey / 255, 16-bit grey / 65535,
    float "F" already in [0, 1]; colour, palette and grey+alpha become Rec. 601
    luminance in float, alpha ignored); a shipped asset name ("bricks" →
    ``assets/bricks_height.png``; an existing file of that name wins); or an array
    (floats finite in [0, 1], uint8 / 255, uint16 / 65535, bool 0/1, other integers
    0..255). Non-power-of-two sizes are resampled up (bicubic on floats, clipped), as
    the article's hardware needed and the signed mipmaps and the torus' wrap want.
    ``max_side`` (a GL context's ``GL_MAX_TEXTURE_SIZE``) refuses larger images from
    the header.
    Raises :class:`BumpdemoError` (one line) for anything a user can get wrong.
    """
    if isinstance(source, np.ndarray):
        a = np.asarray(source)
        if a.ndim != 2:
            raise BumpdemoError(
                f"height field array must be 2-D (rows, columns), got shape {a.shape}"
            )
        _check_array_size(a, "height field array", max_side)
        try:
            h = _array_to_unit(a, "height field array")
        except ValueError as exc:
            raise BumpdemoError(str(exc)) from None
        return _resample(h, "height field array")
    path = resolve_source(source, "height")
    h = _load(path, _grey_from_image, max_side)
    h = np.ascontiguousarray(h[::-1])  # file rows top-first → GL order
    return _resample(h, display_name(path))


#: Modes Pillow converts to RGB faithfully (8 bits per channel, or a palette).
_RGB_MODES = frozenset({"RGB", "RGBA", "RGBa", "RGBX", "P", "PA", "CMYK", "YCbCr", "HSV",
                        "BGR;15", "BGR;16", "BGR;24"})


def _rgb_from_image(img: Image.Image) -> np.ndarray:
    """uint8 (h, w, 3), file row order. Grey of any depth is scaled like a height field
    (16-bit by 65535, float in [0, 1]) and repeated into RGB, not clipped at 255."""
    if img.mode in _RGB_MODES:
        return np.asarray(img.convert("RGB"))
    if img.mode in ("1", "L", "LA", "La", "I", "F") or img.mode.startswith("I;16"):
        grey = _to_bytes(_grey_from_image(img))
        return np.repeat(grey[..., None], 3, axis=2)
    raise _BadValues(f"colour mode {img.mode} is not supported; save it as RGB")


def load_color_texture(source: Source, max_side: int | None = None) -> np.ndarray:
    """uint8 (h, w, 3) RGB, GL row order, power-of-two sides.

    ``source`` as for :func:`load_heightfield` (an asset name picks
    ``assets/<name>_color.png``). Arrays: uint8 or floats in [0, 1]; (h, w, 3), (h, w, 4)
    (alpha dropped) or (h, w) grey (repeated into RGB).
    """
    if isinstance(source, np.ndarray):
        a = np.asarray(source)
        if a.ndim == 2:
            a = np.repeat(a[..., None], 3, axis=2)
        if a.ndim != 3 or a.shape[2] not in (3, 4):
            raise BumpdemoError(
                f"colour texture array must be (h, w, 3|4) or (h, w), got shape {source.shape}"
            )
        a = a[..., :3]
        _check_array_size(a, "colour texture array", max_side)
        if a.dtype == np.uint8:
            if a.size == 0:
                raise BumpdemoError(f"colour texture array is empty (shape {a.shape})")
            rgb = a
        else:
            try:
                rgb = _to_bytes(_array_to_unit(a, "colour texture array"))
            except ValueError as exc:
                raise BumpdemoError(str(exc)) from None
        return _resample_rgb(np.ascontiguousarray(rgb), "colour texture array")
    path = resolve_source(source, "color")
    rgb = _load(path, _rgb_from_image, max_side)
    return _resample_rgb(np.ascontiguousarray(rgb[::-1]), display_name(path))


def _to_bytes(unit: np.ndarray) -> np.ndarray:
    t = unit * _F32(255)
    t += 0.5
    return t.astype(np.uint8)


def _resample_rgb(rgb: np.ndarray, name: str) -> np.ndarray:
    h, w = rgb.shape[:2]
    if is_power_of_two(h) and is_power_of_two(w):
        return rgb
    unit = rgb.astype(_F32) / _F32(255)
    return _to_bytes(_resample(unit, name, stacklevel=4))
