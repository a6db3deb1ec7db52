"""Reading input files safely: regular files or stdin only, never blocking, bounded.

Every file bumpdemo reads comes through :func:`read_input`: ``-`` (or a path to our own
stdin pipe) is read once and kept; a path is opened ``O_NONBLOCK`` and checked on the
open descriptor (FIFOs, devices, sockets, folders refused). Errors are one line; no GL.
"""

from __future__ import annotations

import errno
import os
import stat
from pathlib import Path

from ..errors import BumpdemoError

STDIN = "-"
#: Default bound on an input file: far above any image within the pixel limit.
MAX_INPUT_BYTES = 1 << 30

_stdin_data: bytes | None = None


def os_reason(exc: OSError) -> str:
    """A short, human reason for an OSError (``symlink loop`` rather than errno 40)."""
    if exc.errno == errno.ELOOP:
        return "too many levels of symbolic links (a symlink loop?)"
    if exc.errno == errno.ENAMETOOLONG:
        return "file name too long for this file system"
    return exc.strerror or str(exc)


def is_stdin(source: object) -> bool:
    """Whether ``source`` names standard input: ``-``, or a path to our own stdin pipe."""
    if not isinstance(source, (str, os.PathLike)):
        return False
    if os.fspath(source) == STDIN:
        return True
    try:
        st = os.stat(source)
        own = os.fstat(0)
    except (OSError, ValueError):
        return False
    return not stat.S_ISREG(st.st_mode) and os.path.samestat(st, own)


def describe_mode(mode: int) -> str:
    """What a non-regular file is, in words."""
    for test, what in ((stat.S_ISDIR, "a folder"), (stat.S_ISFIFO, "a FIFO (named pipe)"),
                       (stat.S_ISCHR, "a character device"), (stat.S_ISBLK, "a block device"),
                       (stat.S_ISSOCK, "a socket")):
        if test(mode):
            return what
    return "not a regular file"


def _read_fd(fd: int, limit: int, name: str) -> bytes:
    chunks, total = [], 0
    while True:
        chunk = os.read(fd, min(1 << 20, limit + 1 - total))
        if not chunk:
            return b"".join(chunks)
        chunks.append(chunk)
        total += len(chunk)
        if total > limit:
            raise BumpdemoError(f"{name}: more than {limit} bytes; refusing to read it "
                                "(give a smaller file)")


def read_stdin(limit: int = MAX_INPUT_BYTES) -> bytes:
    """Standard input, read once per process (bounded); later calls return the same bytes."""
    global _stdin_data
    if _stdin_data is None:
        if not _fd_open(0) or os.isatty(0):
            raise BumpdemoError("stdin: no data (it is a terminal or closed); pipe the "
                                "file in, e.g. < height.png")
        try:
            _stdin_data = _read_fd(0, limit, "stdin")
        except OSError as exc:
            raise BumpdemoError(f"stdin: cannot be read ({os_reason(exc)})") from None
    if len(_stdin_data) > limit:
        raise BumpdemoError(f"stdin: more than {limit} bytes; refusing to read it")
    return _stdin_data


def _fd_open(fd: int) -> bool:
    try:
        os.fstat(fd)
    except OSError:
        return False
    return True


def open_regular(path: str | os.PathLike[str]) -> int:
    """An open read-only descriptor of ``path``, which must be a regular file (checked
    on the descriptor, opened ``O_NONBLOCK``: a FIFO cannot block). The caller closes it."""
    flags = os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_NOCTTY", 0) | getattr(os, "O_CLOEXEC", 0)
    try:
        fd = os.open(path, flags)
    except IsADirectoryError:
        raise BumpdemoError(f"{path}: is a folder, not a file") from None
    except FileNotFoundError:
        raise BumpdemoError(f"{path}: no such file; check the path") from None
    except OSError as exc:
        raise BumpdemoError(f"{path}: cannot be opened ({os_reason(exc)})") from None
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            raise BumpdemoError(f"{path}: is {describe_mode(st.st_mode)}, not a regular file; "
                                "give a file (or - for stdin)")
        # Left non-blocking: a "file" whose read would block (/proc/kmsg) fails at once.
    except BaseException:
        os.close(fd)
        raise
    return fd


def read_input(source: str | os.PathLike[str], limit: int = MAX_INPUT_BYTES) -> bytes:
    """The bytes of an input file or stdin (see the module docstring); one-line errors."""
    if is_stdin(source):
        return read_stdin(limit)
    fd = open_regular(source)
    try:
        size = os.fstat(fd).st_size
        if size > limit:
            raise BumpdemoError(f"{source}: is {size} bytes, above the {limit}-byte limit "
                                "for an input file")
        return _read_fd(fd, limit, str(source))
    except OSError as exc:
        raise BumpdemoError(f"{source}: cannot be read ({os_reason(exc)})") from None
    finally:
        os.close(fd)


def input_state(source: str | os.PathLike[str]) -> tuple[str, os.stat_result | None]:
    """``("stdin", None)``, ``("file", stat)`` for an existing path (symlinks followed), or
    ``("missing", None)``; other failures (a loop, no permission) are one-line errors."""
    if is_stdin(source):
        return "stdin", None
    try:
        return "file", os.stat(source)
    except (FileNotFoundError, NotADirectoryError):
        return "missing", None
    except OSError as exc:
        raise BumpdemoError(f"{source}: cannot be opened ({os_reason(exc)})") from None
    except ValueError:  # an embedded NUL byte
        raise BumpdemoError(f"{source!r}: not a valid file name") from None


def display_name(source: str | os.PathLike[str]) -> str:
    """How messages name an input."""
    return "stdin" if is_stdin(source) else str(Path(source))
