"""The maps a frame needs, through the on-disk cache of :mod:`bumpdemo.files.cache`.

Each function returns exactly what the builder it names returns (the arrays are stored
and read back byte for byte, so a picture from cached maps is bit-identical to one from
fresh maps). A key holds everything the result depends on:

* the **inputs**: an image file by the BLAKE2b digest of its bytes (never its name or
  date), an array by the digest of its bytes, dtype and shape, and the parameters;
* the **code**: the digest of the source files of the modules that build the maps (and
  of this module and the cache's), and the NumPy and Pillow versions. Editing any of
  them makes every old entry unreachable (the size cap removes them in time).

Standard input, FIFOs and other non-regular files are never cached (reading them to
hash them would consume them). A load that warns (a resampled, non-power-of-two image)
is not cached either, so the warning is given on every run.
"""

from __future__ import annotations

import os
import stat
import sys
import warnings
from collections.abc import Callable, Sequence
from functools import cache
from pathlib import Path

import numpy as np
import PIL

from ..files import cache as disk
from ..files.cache import blake2b
from ..files.inputs import is_stdin
from . import cubemap, emboss, heightfield, images, mipmaps, normalmap
from .heightfield import Source, load_color_texture, load_heightfield, resolve_source

#: The modules whose code decides what the cached maps hold.
BUILDERS = (cubemap, emboss, heightfield, images, mipmaps, normalmap)


@cache
def code_version() -> str:
    """A digest of the builders' source (and of the cache's), NumPy's and Pillow's
    versions; "" if a source file cannot be read (then nothing is cached)."""
    return disk.source_digest(
        f"{disk.CACHE_FORMAT} numpy {np.__version__} pillow {PIL.__version__}",
        [Path(module.__file__ or "") for module in (*BUILDERS, disk, sys.modules[__name__])])


def array_digest(a: np.ndarray) -> str:
    a = np.ascontiguousarray(a)
    h = blake2b(a.tobytes(), digest_size=20)
    h.update(f"{a.dtype.str} {a.shape}".encode())
    return h.hexdigest()


def _file_state(path: Path) -> tuple[int, int, int, int] | None:
    try:
        st = os.stat(path)
    except (OSError, ValueError):
        return None
    if not stat.S_ISREG(st.st_mode):
        return None
    return st.st_dev, st.st_ino, st.st_size, st.st_mtime_ns


def file_digest(path: Path) -> str | None:
    """The digest of a regular file's bytes; None for anything else or on any error."""
    if _file_state(path) is None:
        return None
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0)
                     | getattr(os, "O_CLOEXEC", 0))
    except (OSError, ValueError):
        return None
    try:
        if not stat.S_ISREG(os.fstat(fd).st_mode):
            return None
        h = blake2b(digest_size=20)
        while chunk := os.read(fd, 1 << 20):
            h.update(chunk)
        return h.hexdigest()
    except OSError:
        return None
    finally:
        os.close(fd)


def _key(*parts: object) -> str | None:
    version = code_version()
    return None if not version else " ".join([version, *map(str, parts)])


def _through_cache(key: str | None, build: Callable[[], Sequence[np.ndarray]],
                   check: Callable[[list[np.ndarray]], bool]) -> list[np.ndarray]:
    if key is None or not disk.cache_enabled():
        return list(build())
    return disk.cached(key, build, check)


def _levels_ok(levels: list[np.ndarray], dtype: type, base: tuple[int, ...]) -> bool:
    """A mip chain: ``dtype``, level 0 of shape ``base``, each level its half."""
    shapes = mipmaps.mip_level_shapes(*base[:2])
    return (len(levels) <= len(shapes) and all(
        lv.dtype == dtype and lv.shape[:2] == s and lv.shape[2:] == base[2:]
        for lv, s in zip(levels, shapes, strict=False)))  # a chain may stop early


def _loaded_image(source: Source, kind: str, max_side: int | None,
                  load: Callable[[Source, int | None], np.ndarray],
                  check: Callable[[np.ndarray], bool]) -> np.ndarray:
    """``load(source, max_side)``, cached by the content of the file behind ``source``."""
    if isinstance(source, np.ndarray) or is_stdin(source) or not disk.cache_enabled():
        return load(source, max_side)
    path = resolve_source(source, kind)  # the errors of a missing file, as before
    before = _file_state(path)
    digest = file_digest(path) if before is not None else None
    key = _key(kind, digest, max_side) if digest is not None else None
    if key is None:
        return load(source, max_side)
    found = disk.load(key)
    if found is not None and len(found) == 1 and check(found[0]):
        return found[0]
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = load(source, max_side)
    for w in caught:  # given on, as if never caught (and such a load is not cached)
        warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    if not caught and _file_state(path) == before:  # unchanged while it was read
        disk.store(key, [result])
    return result


def heightfield_of(source: Source, max_side: int | None = None) -> np.ndarray:
    """:func:`~bumpdemo.maps.heightfield.load_heightfield`, cached."""
    return _loaded_image(source, "height", max_side, load_heightfield,
                         lambda a: a.dtype == np.float32 and a.ndim == 2)


def color_texture_of(source: Source, max_side: int | None = None) -> np.ndarray:
    """:func:`~bumpdemo.maps.heightfield.load_color_texture`, cached."""
    return _loaded_image(source, "color", max_side, load_color_texture,
                         lambda a: a.dtype == np.uint8 and a.ndim == 3 and a.shape[2] == 3)


def normal_map_chain(height: np.ndarray, scale: float, mode: str) -> list[np.ndarray]:
    """``normal_map_mip_chain(normal_map_rgba(height, scale), mode)``, cached."""
    key = _key("normal-chain", array_digest(height), repr(float(scale)), mode)
    return _through_cache(
        key, lambda: mipmaps.normal_map_mip_chain(normalmap.normal_map_rgba(height, scale),
                                                  mode),
        lambda levels: _levels_ok(levels, np.uint8, (*height.shape, 4)))


def cube_map_faces(size: int) -> np.ndarray:
    """:func:`~bumpdemo.maps.cubemap.normalization_cubemap`, cached."""
    shape = (6, size, size, 3)
    faces = _through_cache(_key("cube", int(size)),
                           lambda: [cubemap.normalization_cubemap(size)],
                           lambda a: len(a) == 1 and a[0].shape[1:] == shape[1:]
                           and a[0].shape[0] == 6 and a[0].dtype == np.uint8)
    return faces[0]


def emboss_chains(height: np.ndarray, half_intensity: bool = True, *, quantized: bool = True
                  ) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """:func:`~bumpdemo.maps.emboss.emboss_mip_chains`, cached."""
    key = _key("emboss", array_digest(height), half_intensity, quantized)

    def build() -> list[np.ndarray]:
        bumps, inverted = emboss.emboss_mip_chains(height, half_intensity,
                                                   quantized=quantized)
        return [*bumps, *inverted]

    def check(levels: list[np.ndarray]) -> bool:
        n = len(levels) // 2
        return (len(levels) % 2 == 0 and len(levels[:n]) == len(mipmaps.mip_level_shapes(
            *height.shape)) and _levels_ok(levels[:n], levels[0].dtype, height.shape)
            and _levels_ok(levels[n:], levels[0].dtype, height.shape))

    levels = _through_cache(key, build, check)
    n = len(levels) // 2
    return levels[:n], levels[n:]
