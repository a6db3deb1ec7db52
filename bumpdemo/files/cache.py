"""The disk store of slow maps: NumPy arrays under a key, checked on every read.

An optimisation, never a source of truth: any problem with an entry or the folder is
silent (the map is built again). Entry format, folder rules and switches: docs/usage.md.
Must not pickle, nor write except through files.atomic.
"""

from __future__ import annotations

import io
import json
import math
import os
import stat
import sys
import zlib
from collections.abc import Sequence
from contextlib import suppress
from dataclasses import dataclass
from hashlib import blake2b
from pathlib import Path

import numpy as np

from ..errors import BumpdemoError
from .atomic import write_files
from .places import folder_problem

#: Bumped when the entry format changes (old entries are then simply not found).
CACHE_FORMAT = 2
MAX_BYTES = 256 * 2**20
SUFFIX = ".npc"
MAGIC = b"bumpdemo-cache\n"
#: Below this much free space, ``cache info`` says that nothing can be stored.
MIN_FREE = 2**20
_OFF = {"off", "0", "no", "false"}
#: dtypes an entry may hold (nothing that would need pickling).
_DTYPES = {"|u1", "<f4", "<f8", "<u2", "<i4", "|b1"}

_disabled = False


def disable_cache() -> None:
    """Turn the cache off for this process (``--no-cache``)."""
    global _disabled
    _disabled = True


def cache_enabled() -> bool:
    return not _disabled and os.environ.get("BUMPDEMO_CACHE", "").strip().lower() not in _OFF


def _home() -> Path | None:
    try:
        return Path.home()
    except (RuntimeError, KeyError, OSError):
        return None


def cache_folder() -> Path | None:
    """``$BUMPDEMO_CACHE_DIR``, else ``$XDG_CACHE_HOME/bumpdemo``, else the platform's
    cache folder; None where no home folder is known."""
    explicit = os.environ.get("BUMPDEMO_CACHE_DIR")
    if explicit:
        return Path(explicit)
    xdg = os.environ.get("XDG_CACHE_HOME")
    if xdg and os.path.isabs(xdg):
        return Path(xdg) / "bumpdemo"
    if sys.platform == "win32" and os.environ.get("LOCALAPPDATA"):
        return Path(os.environ["LOCALAPPDATA"]) / "bumpdemo" / "Cache"
    home = _home()
    if home is None:
        return None
    if sys.platform == "darwin":
        return home / "Library" / "Caches" / "bumpdemo"
    return home / ".cache" / "bumpdemo"


def make_folder(folder: Path) -> None:
    """Create ``folder`` and its missing parents, but never a home folder (OSError)."""
    home = _home()
    if home is not None and not os.path.isdir(home):
        whole = Path(os.path.abspath(folder))
        kept = Path(os.path.abspath(home))
        if whole == kept or kept in whole.parents or whole in kept.parents:
            raise FileNotFoundError(f"the home folder {home} does not exist")
    folder.mkdir(parents=True, exist_ok=True)


def key_digest(key: str) -> str:
    return blake2b(key.encode("utf-8"), digest_size=20).hexdigest()


def encode_entry(key: str, arrays: Sequence[np.ndarray]) -> bytes:
    """Magic line, header length, JSON header (key, each array's dtype, shape and
    length, a CRC-32 of the payload: damage, not malice), the raw array bytes."""
    parts = [np.ascontiguousarray(a) for a in arrays]
    payload = b"".join(a.tobytes() for a in parts)
    header = {"format": CACHE_FORMAT, "key": key,
              "arrays": [{"dtype": a.dtype.str, "shape": list(a.shape), "nbytes": a.nbytes}
                         for a in parts],
              "crc32": zlib.crc32(payload)}
    text = json.dumps(header, separators=(",", ":")).encode("ascii")
    return MAGIC + len(text).to_bytes(4, "little") + text + payload


def decode_entry(data: bytes | bytearray, key: str) -> list[np.ndarray] | None:
    """The (writable) arrays of an entry written for ``key``, or None if anything about
    its form is wrong; what they hold is the caller's to check (maps/expected.py)."""
    try:
        if bytes(data[:len(MAGIC)]) != MAGIC:
            return None
        start = len(MAGIC) + 4
        length = int.from_bytes(data[len(MAGIC):start], "little")
        header = _header(bytes(data[start:start + length])) if length <= MAX_HEADER else None
        if header is None or header["format"] != CACHE_FORMAT or header["key"] != key:
            return None
        buffer = data if isinstance(data, bytearray) else bytearray(data)
        payload = memoryview(buffer)[start + length:]
        if zlib.crc32(payload) != header["crc32"]:
            return None
        arrays, offset = [], start + length
        for spec in header["arrays"]:
            dtype, shape, nbytes = np.dtype(spec["dtype"]), tuple(spec["shape"]), spec["nbytes"]
            count = math.prod(shape)
            if count * dtype.itemsize != nbytes or offset + nbytes > len(buffer):
                return None
            arrays.append(np.frombuffer(buffer, dtype=dtype, count=count,
                                        offset=offset).reshape(shape))
            offset += nbytes
        return arrays if offset == len(buffer) else None  # nothing left over
    except (ValueError, TypeError, KeyError, UnicodeDecodeError, OverflowError,
            RecursionError):  # json nested deeper than the stack
        return None


#: The longest header read: a real one (a key, a few dozen array specs) is under 4 KiB.
MAX_HEADER = 1 << 16
_HEADER_KEYS = {"format", "key", "arrays", "crc32"}
_SPEC_KEYS = {"dtype", "shape", "nbytes"}


def _header(text: bytes) -> dict | None:
    """The header if it is the flat object encode_entry writes (each field of its type,
    each shape at most 4 sides), else None."""
    header = json.loads(text.decode("ascii"))
    if (not isinstance(header, dict) or header.keys() != _HEADER_KEYS
            or not isinstance(header["key"], str) or not isinstance(header["arrays"], list)
            or not _is_int(header["format"]) or not _is_int(header["crc32"])):
        return None
    for spec in header["arrays"]:
        if (not isinstance(spec, dict) or spec.keys() != _SPEC_KEYS
                or not isinstance(spec["dtype"], str) or spec["dtype"] not in _DTYPES
                or not isinstance(spec["shape"], list) or len(spec["shape"]) > 4
                or not all(_is_int(n) and n >= 0 for n in spec["shape"])
                or not _is_int(spec["nbytes"])):
            return None
    return header


def _is_int(x: object) -> bool:
    return isinstance(x, int) and not isinstance(x, bool)


def load(key: str) -> list[np.ndarray] | None:
    """The arrays stored under ``key``, or None (off, missing, unreadable, damaged)."""
    folder = cache_folder() if cache_enabled() else None
    if folder is None:
        return None
    path = folder / (key_digest(key) + SUFFIX)
    try:  # non-blocking: a FIFO put in an entry's place must not hang us
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0)
                     | getattr(os, "O_CLOEXEC", 0) | getattr(os, "O_BINARY", 0))
    except (OSError, ValueError):
        return None
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode) or st.st_size > MAX_BYTES:
            return None
        data = bytearray(st.st_size + 1)  # one byte more: a file that grew fails
        view, got, file = memoryview(data), 0, io.FileIO(fd, closefd=False)
        while got < len(data) and (n := file.readinto(view[got:])):
            got += n
        del view
        del data[got:]
    except (OSError, MemoryError):
        return None
    finally:
        os.close(fd)
    arrays = decode_entry(data, key)
    if arrays is not None:
        with suppress(OSError):
            os.utime(path)  # recently used
    return arrays


def store(key: str, arrays: Sequence[np.ndarray]) -> None:
    """Put ``arrays`` under ``key``; any failure leaves the cache as it was, silently."""
    folder = cache_folder() if cache_enabled() else None
    if folder is None:
        return
    try:
        data = encode_entry(key, arrays)
        if len(data) > MAX_BYTES:
            return
        make_folder(folder)
        write_files({folder / (key_digest(key) + SUFFIX): data})
        evict(folder, MAX_BYTES)
    except (OSError, BumpdemoError, ValueError, MemoryError):
        pass


def _entries(folder: Path) -> list[os.DirEntry]:
    try:
        return [e for e in os.scandir(folder)
                if e.name.endswith(SUFFIX) and e.is_file(follow_symlinks=False)]
    except OSError:
        return []


def evict(folder: Path, limit: int) -> None:
    """Remove the least recently used entries until the rest take at most ``limit``."""
    aged = []
    for entry in _entries(folder):
        try:
            st = entry.stat(follow_symlinks=False)
        except OSError:
            continue
        aged.append((st.st_mtime_ns, st.st_size, entry.path))
    total = sum(size for _, size, _ in aged)
    for _, size, path in sorted(aged):
        if total <= limit:
            break
        try:
            os.unlink(path)
        except OSError:
            continue
        total -= size


def clear() -> tuple[Path | None, int]:
    """Remove every entry; (the folder, how many were removed)."""
    folder = cache_folder()
    removed = 0
    if folder is None:
        return None, 0
    for entry in _entries(folder):
        try:
            os.unlink(entry.path)
            removed += 1
        except FileNotFoundError:
            pass
        except OSError as exc:
            raise BumpdemoError(f"{entry.path}: cannot remove the cache entry "
                                f"({exc.strerror or exc}); remove it by hand") from None
    return folder, removed


@dataclass(frozen=True)
class CacheInfo:
    folder: Path | None
    entries: int
    size: int
    limit: int
    state: str  # "on", "on, but nothing can be stored (…)…", "off (…)", "not usable (…)…"


def info() -> CacheInfo:
    """Where the cache is, what it holds and whether it is used."""
    folder = cache_folder()
    entries = _entries(folder) if folder is not None else []
    size = 0
    for entry in entries:
        with suppress(OSError):
            size += entry.stat(follow_symlinks=False).st_size
    if _disabled:
        state = "off (--no-cache)"
    elif not cache_enabled():
        state = "off (BUMPDEMO_CACHE=" + os.environ.get("BUMPDEMO_CACHE", "") + ")"
    elif folder is None:
        state = "not usable (no home folder is known); maps are built every time"
    else:
        problem = folder_problem(folder, min_free=MIN_FREE, keep_out=_home())
        state = (f"on, but nothing can be stored ({problem}); maps are built every time"
                 if problem else "on")
    return CacheInfo(folder, len(entries), size, MAX_BYTES, state)
