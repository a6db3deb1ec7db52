"""The process's one in-memory cache of derived values: maps, and dot3's pass recipes.

Each value is built once per key (what defines it). A map slow to build is also kept
in the disk store (files/cache.py), used only if it is what the builder makes
(maps/expected.py). No GL here.
"""

from __future__ import annotations

import os
import stat
import sys
import time
import warnings
from collections import OrderedDict
from collections.abc import Callable, Hashable
from functools import cache
from hashlib import blake2b
from pathlib import Path
from typing import Any, TypeVar

import numpy as np
import PIL
import PIL.Image

from ..errors import BumpdemoError
from ..files import cache as disk
from ..files.inputs import is_stdin, open_regular
from . import (
    cubemap,
    deep_png,
    emboss,
    expected,
    heightfield,
    images,
    integrate,
    mipmaps,
    normal_file,
    normalmap,
)
from .heightfield import Source, load_color_texture, load_heightfield, resolve_source

T = TypeVar("T")
#: A map whose build takes at least this long is kept on disk (docs/usage.md: figures).
MIN_DISK_SECONDS = 0.1
#: The memo's size cap in bytes of arrays; the least recently used values go first.
MAX_MEMORY = 1 << 30
#: The modules whose code decides what the stored maps hold.
BUILDERS = (cubemap, deep_png, emboss, expected, heightfield, images, integrate, mipmaps,
            normal_file, normalmap)

_memo: OrderedDict[Hashable, tuple[Any, int]] = OrderedDict()
_held = 0


def memoised(key: Hashable, build: Callable[[], T]) -> T:
    """The value kept for ``key``, or ``build()``'s, kept from now on (arrays in a
    list read-only)."""
    global _held
    found = _memo.get(key)
    if found is not None:
        _memo.move_to_end(key)
        return found[0]
    value = build()
    size = 0
    if isinstance(value, list):  # shared by every caller from now on: read-only views
        value = [a.view() for a in value]  # type: ignore[assignment]
        for a in value:
            a.flags.writeable = False
            size += a.nbytes
    _memo[key] = (value, size)
    _held += size
    while _held > MAX_MEMORY and len(_memo) > 1:
        _held -= _memo.popitem(last=False)[1][1]
    return value


def forget() -> None:
    """Empty the memo (a test's fresh "process")."""
    global _held
    _memo.clear()
    _held = 0


@cache
def code_version() -> str:
    """Digest of the builders' and the store's source and of NumPy's and Pillow's
    versions; "" if a source file cannot be read (then nothing goes to disk)."""
    digest = blake2b(f"{disk.CACHE_FORMAT} numpy {np.__version__} pillow {PIL.__version__}"
                     .encode(), digest_size=16)
    try:
        for module in (*BUILDERS, disk, sys.modules[__name__]):
            path = Path(module.__file__ or "")
            digest.update(path.name.encode() + b"\0" + path.read_bytes())
    except OSError:
        return ""
    return digest.hexdigest()


def array_digest(a: np.ndarray) -> str:
    a = np.ascontiguousarray(a)
    h = blake2b(a.tobytes(), digest_size=20)
    h.update(f"{a.dtype.str} {a.shape}".encode())
    return h.hexdigest()


def file_state(path: Path) -> tuple[str, int, int, int, int] | None:
    """A regular file's identity (real path, device, inode, size, mtime); else None."""
    try:
        st = os.stat(path)
    except (OSError, ValueError):
        return None
    if not stat.S_ISREG(st.st_mode):
        return None
    return os.path.realpath(path), st.st_dev, st.st_ino, st.st_size, st.st_mtime_ns


def file_digest(path: Path) -> str | None:
    """The digest of a regular file's bytes; None for anything else or on any error."""
    try:
        fd = open_regular(path)
    except (BumpdemoError, ValueError):
        return None
    try:
        h = blake2b(digest_size=20)
        while chunk := os.read(fd, 1 << 20):
            h.update(chunk)
        return h.hexdigest()
    except OSError:
        return None
    finally:
        os.close(fd)


Build = Callable[..., list[np.ndarray]]
#: What the arrays must be (maps/expected.py), given the source's (rows, columns).
Expect = Callable[[list[np.ndarray], "tuple[int, int] | None"], bool]


def _map(name: str, source: Source | None, params: tuple, build: Build, expect: Expect,
         of_height: bool = False, of_normals: str | None = None) -> list[np.ndarray]:
    """``build()``'s arrays (``build(height)`` ``if of_height``; ``build(normals)`` of a
    normal-map file in convention ``of_normals``) through the memo, and the disk store
    if slow to build; an entry is used only if ``expect`` passes it."""
    kind = "color" if name == "color" else "normal" if of_normals or name == "normals" \
        else "height"
    if of_normals:
        def source_input() -> np.ndarray:
            return normals_of(source, of_normals, params[0])  # type: ignore[arg-type]
    else:
        def source_input() -> np.ndarray:
            return heightfield_of(source, params[0])  # type: ignore[arg-type]
    of_height = of_height or bool(of_normals)
    if isinstance(source, np.ndarray):
        identity: Hashable = array_digest(source)
    elif source is None:
        identity = "no source"
    elif is_stdin(source):  # read once, never kept
        identity = None
    else:
        identity = file_state(resolve_source(source, kind))  # the errors of a missing file
    if identity is None:  # standard input, a FIFO: nothing is kept
        return build(source_input()) if of_height else build()

    def loaded_or_built() -> list[np.ndarray]:
        key = None
        if disk.cache_enabled() and code_version():
            content = (identity if not isinstance(identity, tuple) else memoised(
                ("file digest", identity), lambda: file_digest(Path(identity[0]))))
            key = f"{code_version()} {name} {content} {params!r}" if content else None
        found = disk.load(key) if key else None
        try:  # no entry of a source whose size is unknown passes
            size = None if found is None else _source_size(source, identity, params[0])
            if found is not None and (size or source is None) and expect(found, size):
                return found
        except (ValueError, TypeError, IndexError, MemoryError):
            pass
        inputs = (source_input(),) if of_height else ()  # not timed
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            start = time.perf_counter()
            built = build(*inputs)
            took = time.perf_counter() - start
        for w in caught:  # given on, as if never caught (and such a map is not stored)
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
        if key and (took >= MIN_DISK_SECONDS or found is not None) and not caught and (
                not isinstance(identity, tuple) or file_state(Path(identity[0])) == identity):
            disk.store(key, built)  # (a file only if unchanged while it was read)
        return built

    return memoised((name, identity, *params), loaded_or_built)


def _source_size(source: Source | None, identity: Hashable, max_side: int | None
                 ) -> expected.Size | None:
    """(rows, columns) of the map the loaders make of ``source``; None if unknown."""
    if source is None:
        return None
    try:
        if isinstance(source, np.ndarray):
            h, w = source.shape[:2]
        else:
            w, h = memoised(("image size", identity), lambda: _header_size(Path(identity[0])))
        nw, nh = images.check_image_size("map", w, h, power_of_two=True, max_side=max_side)
    except (BumpdemoError, ValueError, TypeError, OSError):
        return None
    return nh, nw


def _header_size(path: Path) -> tuple[int, int]:
    """(width, height) from an image file's header alone (nothing decoded)."""
    with os.fdopen(open_regular(path), "rb") as file:
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                with PIL.Image.open(file) as img:
                    return img.size
        except (*images.DECODE_ERRORS, PIL.Image.DecompressionBombError) as exc:
            raise ValueError(str(exc)) from None


def heightfield_of(source: Source, max_side: int | None = None) -> np.ndarray:
    """:func:`~bumpdemo.maps.heightfield.load_heightfield`, kept."""
    return _map("height", source, (max_side,),
                lambda: [load_heightfield(source, max_side)],
                expected.height_field)[0]


def color_texture_of(source: Source, max_side: int | None = None) -> np.ndarray:
    """:func:`~bumpdemo.maps.heightfield.load_color_texture`, kept."""
    return _map("color", source, (max_side,),
                lambda: [load_color_texture(source, max_side)],
                expected.color_texture)[0]


def normal_map_chain(source: Source, max_side: int | None, scale: float, mode: str
                     ) -> list[np.ndarray]:
    """``normal_map_mip_chain(normal_map_rgba(height, scale), mode)`` of the height
    field ``source``, kept."""
    return _map("normal-chain", source, (max_side, repr(float(scale)), mode),
                lambda height: mipmaps.normal_map_mip_chain(
                    normalmap.normal_map_rgba(height, scale), mode),
                lambda levels, size: expected.normal_chain(levels, size, mode), of_height=True)


def float_normal_chain(source: Source, max_side: int | None, scale: float
                       ) -> list[np.ndarray]:
    """``float_mip_chain(normal_map(height, scale).vectors)`` (the reference), kept."""
    return _map("float-normal-chain", source, (max_side, repr(float(scale))),
                lambda height: mipmaps.float_mip_chain(
                    normalmap.normal_map(height, scale).vectors),
                expected.float_normal_chain, of_height=True)


def cube_map_faces(size: int) -> np.ndarray:
    """:func:`~bumpdemo.maps.cubemap.normalization_cubemap`, kept."""
    side = int(size)
    return _map("cube", None, (side,),
                lambda: [cubemap.normalization_cubemap(size)],
                lambda a, _: expected.cube_map(a, side))[0]


def emboss_chains(source: Source, max_side: int | None, half_intensity: bool = True, *,
                  quantized: bool = True) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """:func:`~bumpdemo.maps.emboss.emboss_mip_chains` of the height field ``source``,
    kept (bump levels, then inverted ones)."""
    def build(height: np.ndarray) -> list[np.ndarray]:
        bumps, inverted = emboss.emboss_mip_chains(height, half_intensity,
                                                   quantized=quantized)
        return [*bumps, *inverted]

    levels = _map("emboss", source, (max_side, half_intensity, quantized), build,
                  lambda a, size: expected.emboss_chains(a, size, half_intensity, quantized),
                  of_height=True)
    n = len(levels) // 2
    return levels[:n], levels[n:]


# ---- a normal-map file's maps (bumpdemo/maps/normal_file.py) -----------------------


def normals_of(source: Source, convention: str, max_side: int | None = None) -> np.ndarray:
    """:func:`~bumpdemo.maps.normal_file.normals_of_file`, kept (its notes are warnings,
    given once, when the file is read)."""
    return _map("normals", source, (max_side, convention),
                lambda: [normal_file.normals_of_file(source, convention, max_side=max_side)],
                expected.normals)[0]


def file_normal_chain(source: Source, convention: str, max_side: int | None, mode: str
                      ) -> list[np.ndarray]:
    """The Dot3 mip chain (``mode``) of a normal-map file's own normals, kept."""
    return _map("file-normal-chain", source, (max_side, convention, mode),
                lambda normals: mipmaps.normal_map_mip_chain(normalmap.with_magnitude(
                    normalmap.encode_normals(normals)), mode),
                lambda levels, size: expected.normal_chain(levels, size, mode),
                of_normals=convention)


def file_float_normal_chain(source: Source, convention: str, max_side: int | None
                            ) -> list[np.ndarray]:
    """``float_mip_chain`` of a normal-map file's normals (the reference), kept."""
    return _map("file-float-normal-chain", source, (max_side, convention),
                mipmaps.float_mip_chain, expected.float_normal_chain, of_normals=convention)


def file_heights(source: Source, convention: str, max_side: int | None = None
                 ) -> tuple[np.ndarray, np.ndarray]:
    """Heights integrated from a normal-map file (:func:`.integrate.integrate_normals`),
    kept: float32 heights in [0, 1], and float64 (relief, RMS°, max°)."""
    def build(normals: np.ndarray) -> list[np.ndarray]:
        found = integrate.integrate_normals(normals)
        return [found.heights, np.array([found.relief, found.rms_degrees,
                                         found.max_degrees])]

    heights, figures = _map("file-heights", source, (max_side, convention), build,
                            expected.integrated_heights, of_normals=convention)
    return heights, figures


def file_emboss_chains(source: Source, convention: str, max_side: int | None,
                       half_intensity: bool = True, *, quantized: bool = True
                       ) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """:func:`emboss_chains` of the heights integrated from a normal-map file, kept."""
    def build(_normals: np.ndarray) -> list[np.ndarray]:
        heights = file_heights(source, convention, max_side)[0]
        bumps, inverted = emboss.emboss_mip_chains(heights, half_intensity,
                                                   quantized=quantized)
        return [*bumps, *inverted]

    levels = _map("file-emboss", source, (max_side, convention, half_intensity, quantized),
                  build, lambda a, size: expected.emboss_chains(a, size, half_intensity,
                                                                quantized),
                  of_normals=convention)
    n = len(levels) // 2
    return levels[:n], levels[n:]
