"""The on-disk cache of built maps: NumPy arrays stored under a key, reused by later runs.

A cache is an optimisation, never a source of truth, so every problem with it is
**silent**: an entry that is missing, truncated, bit-flipped, of another format or
failing its caller's check is rebuilt (and rewritten); a cache folder that cannot be
made or written (read-only, a regular file in its place, a full disk) means the maps are
built as if there were no cache. Nothing about the cache ever reaches stderr; ``bumpdemo
cache info`` says where it is and whether it is usable.

* Where: ``$BUMPDEMO_CACHE_DIR`` if set, else ``$XDG_CACHE_HOME/bumpdemo`` (on any
  system where it is set), else the platform's folder: ``~/Library/Caches/bumpdemo``
  (macOS), ``%LOCALAPPDATA%\\bumpdemo\\Cache`` (Windows), ``~/.cache/bumpdemo``.
* Off: ``BUMPDEMO_CACHE=off`` (or ``0``, ``no``, ``false``), or ``--no-cache``
  (:func:`disable_cache`).
* An entry is one file ``<key digest>.npc``: a magic line, a JSON header (the full key,
  each array's dtype, shape and length, a BLAKE2b checksum of the payload), the raw
  array bytes. Nothing is unpickled; only plain numeric dtypes are accepted.
* Written atomically (:func:`bumpdemo.files.atomic.write_files`): two processes
  writing one key each put a complete file in place, the last one wins (the same bytes).
* Size cap :data:`MAX_BYTES`; after a write the least recently used entries (by
  modification time, refreshed on every hit) are removed until the rest fit.
"""

from __future__ import annotations

import json
import os
import stat
import sys
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import BumpdemoError

try:  # hashlib itself loads OpenSSL's _hashlib (6 ms of start-up) for hashes not used here
    from _blake2 import blake2b
except ImportError:  # a Python without CPython's module: the same function
    from hashlib import blake2b
from .atomic import folder_write_problem, write_files

#: Bumped when the entry format changes (old entries are then simply not found).
CACHE_FORMAT = 1
MAX_BYTES = 256 * 2**20
SUFFIX = ".npc"
MAGIC = b"bumpdemo-cache\n"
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


def cache_folder() -> Path | None:
    """The cache folder (see the module docstring); None where no home folder is known."""
    explicit = os.environ.get("BUMPDEMO_CACHE_DIR")
    if explicit:
        return Path(explicit)
    xdg = os.environ.get("XDG_CACHE_HOME")
    if xdg and os.path.isabs(xdg):
        return Path(xdg) / "bumpdemo"
    if sys.platform == "win32" and os.environ.get("LOCALAPPDATA"):
        return Path(os.environ["LOCALAPPDATA"]) / "bumpdemo" / "Cache"
    try:
        home = Path.home()
    except (RuntimeError, KeyError, OSError):
        return None
    if sys.platform == "darwin":
        return home / "Library" / "Caches" / "bumpdemo"
    return home / ".cache" / "bumpdemo"


def source_digest(header: str, files: Iterable[Path]) -> str:
    """The code part of a key: a digest of ``header`` (formats, library versions) and of
    each source file's name and bytes; "" if one cannot be read (then nothing is
    cached, rather than kept under a key that would outlive an edit)."""
    digest = blake2b(header.encode(), digest_size=16)
    try:
        for file in files:
            digest.update(file.name.encode() + b"\0" + file.read_bytes())
    except OSError:
        return ""
    return digest.hexdigest()


def key_digest(key: str) -> str:
    return blake2b(key.encode("utf-8"), digest_size=20).hexdigest()


def encode_entry(key: str, arrays: Sequence[np.ndarray]) -> bytes:
    """The bytes of one entry (see the module docstring)."""
    parts = [np.ascontiguousarray(a) for a in arrays]
    payload = b"".join(a.tobytes() for a in parts)
    header = {"format": CACHE_FORMAT, "key": key,
              "arrays": [{"dtype": a.dtype.str, "shape": list(a.shape), "nbytes": a.nbytes}
                         for a in parts],
              "blake2b": blake2b(payload, digest_size=32).hexdigest()}
    text = json.dumps(header, separators=(",", ":")).encode("ascii")
    return MAGIC + len(text).to_bytes(4, "little") + text + payload


def decode_entry(data: bytes, key: str) -> list[np.ndarray] | None:
    """The arrays of an entry written for ``key``, or None if anything about it is wrong
    (another key or format, a bad header, a short or damaged payload)."""
    try:
        if not data.startswith(MAGIC):
            return None
        start = len(MAGIC) + 4
        length = int.from_bytes(data[len(MAGIC):start], "little")
        header = json.loads(data[start:start + length].decode("ascii"))
        if (not isinstance(header, dict) or header.get("format") != CACHE_FORMAT
                or header.get("key") != key):
            return None
        payload = memoryview(data)[start + length:]
        if blake2b(payload, digest_size=32).hexdigest() != header["blake2b"]:
            return None
        buffer = bytearray(payload)  # writable arrays, like freshly built ones
        arrays, offset = [], 0
        for spec in header["arrays"]:
            dtype, shape, nbytes = spec["dtype"], tuple(spec["shape"]), spec["nbytes"]
            if (dtype not in _DTYPES or not all(isinstance(n, int) and n >= 0 for n in shape)
                    or int(np.prod(shape, dtype=np.int64)) * np.dtype(dtype).itemsize != nbytes):
                return None
            arrays.append(np.frombuffer(buffer, dtype=dtype, count=int(np.prod(shape)),
                                        offset=offset).reshape(shape))
            offset += nbytes
        return arrays if offset == len(buffer) else None
    except (ValueError, TypeError, KeyError, UnicodeDecodeError, OverflowError):
        return None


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
        data = _read_all(fd, st.st_size)
    except (OSError, MemoryError):
        return None
    finally:
        os.close(fd)
    arrays = decode_entry(data, key)
    if arrays is not None:
        try:
            os.utime(path)  # recently used
        except OSError:
            pass
    return arrays


def _read_all(fd: int, size: int) -> bytes:
    chunks, left = [], size + 1  # one byte more: a file that grew is read whole, and fails
    while left > 0:
        chunk = os.read(fd, left)
        if not chunk:
            break
        chunks.append(chunk)
        left -= len(chunk)
    return b"".join(chunks)


def store(key: str, arrays: Sequence[np.ndarray]) -> None:
    """Put ``arrays`` under ``key``; any failure leaves the cache as it was, silently."""
    folder = cache_folder() if cache_enabled() else None
    if folder is None:
        return
    try:
        data = encode_entry(key, arrays)
        if len(data) > MAX_BYTES:
            return
        folder.mkdir(parents=True, exist_ok=True)
        write_files({folder / (key_digest(key) + SUFFIX): data})
        evict(folder, MAX_BYTES)
    except (OSError, BumpdemoError, ValueError, MemoryError):
        pass


def cached(key: str, build: Callable[[], Sequence[np.ndarray]],
           check: Callable[[list[np.ndarray]], bool] = lambda arrays: True
           ) -> list[np.ndarray]:
    """The arrays stored under ``key`` if there are any and ``check`` accepts them; else
    ``build()``'s, stored for next time."""
    found = load(key)
    if found is not None:
        try:
            if check(found):
                return found
        except (ValueError, TypeError, IndexError):
            pass
    built = list(build())
    store(key, built)
    return built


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
    state: str  # "on", "off (…)", "not usable (…)"


def info() -> CacheInfo:
    """Where the cache is, what it holds and whether it is used."""
    folder = cache_folder()
    entries = _entries(folder) if folder is not None else []
    size = 0
    for entry in entries:
        try:
            size += entry.stat(follow_symlinks=False).st_size
        except OSError:
            pass
    if _disabled:
        state = "off (--no-cache)"
    elif not cache_enabled():
        state = "off (BUMPDEMO_CACHE=" + os.environ.get("BUMPDEMO_CACHE", "") + ")"
    elif folder is None:
        state = "not usable (no home folder)"
    else:
        problem = _folder_problem(folder)
        state = f"not usable ({problem}); maps are built every time" if problem else "on"
    return CacheInfo(folder, len(entries), size, MAX_BYTES, state)


def _folder_problem(folder: Path) -> str | None:
    existing = next((p for p in (folder, *folder.parents) if os.path.lexists(p)), None)
    if existing is None:
        return None
    if not existing.is_dir():
        return f"{existing} is not a folder"
    return folder_write_problem(existing, as_folder=existing != folder)
