"""Replacing files safely: a name holds its old file or the complete new one, never half.

Each file is written to a temporary ``.bumpdemo-XXXXXXXX.tmp`` in its folder, fsynced,
then renamed onto its name (``os.replace``); a set is renamed only once all are written.
Targets come checked and resolved: this module must not decide where a file goes.
"""

from __future__ import annotations

import errno
import itertools
import os
import signal
import stat
import threading
from collections.abc import Iterable, Iterator, Mapping, Sequence
from contextlib import contextmanager, suppress
from pathlib import Path

from ..errors import BumpdemoError
from .inputs import describe_mode, os_reason

SIGNALS = tuple(s for s in (getattr(signal, n, None) for n in ("SIGINT", "SIGTERM", "SIGHUP"))
                if s is not None)


@contextmanager
def signals_held() -> Iterator[None]:
    """Hold :data:`SIGNALS` back (delivered after) while a set of files is renamed, by
    Python-level handlers: the kernel may hand a signal to any thread's mask."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    caught: list[int] = []
    old = {s: signal.signal(s, lambda signum, frame: caught.append(signum)) for s in SIGNALS}
    try:
        yield
    finally:
        for s, handler in old.items():
            signal.signal(s, handler)
        if caught:
            signal.raise_signal(caught[0])


def write_all(fd: int, data: bytes) -> None:
    """Write all of ``data`` to ``fd`` (os.write may write less than asked)."""
    view = memoryview(data)
    while view:
        view = view[os.write(fd, view):]


def _open_temp(folder: Path) -> tuple[int, Path]:
    """A new empty ``.bumpdemo-XXXXXXXX.tmp`` in ``folder``, open for writing, mode 0600."""
    for _ in range(100):
        temp = folder / f".bumpdemo-{os.urandom(4).hex()}.tmp"
        try:
            return os.open(temp, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_CLOEXEC, 0o600), temp
        except FileExistsError:
            continue
    raise FileExistsError(errno.EEXIST, "no free temporary name", str(folder))


def _remove(path: Path) -> None:
    with suppress(OSError):
        os.unlink(path)


def _stat(path: Path) -> os.stat_result | None:
    try:
        return os.stat(path)
    except OSError:
        return None


def _write_aside(folder: Path, data: bytes, like: os.stat_result | None,
                 durable: bool = True) -> Path:
    """``data`` in a complete temporary in ``folder`` (fsynced if ``durable``), with the
    mode (and, for root, the owner) of ``like``, the file it replaces; else the umask's."""
    fd, temp = _open_temp(folder)
    try:
        try:
            write_all(fd, data)
            if like is None:
                mask = os.umask(0)
                os.umask(mask)
                os.fchmod(fd, 0o666 & ~mask)
            else:
                os.fchmod(fd, stat.S_IMODE(like.st_mode))
                if os.geteuid() == 0:
                    with suppress(OSError):
                        os.fchown(fd, like.st_uid, like.st_gid)
            if durable:
                os.fsync(fd)
        finally:
            os.close(fd)
    except BaseException:
        _remove(temp)
        raise
    return temp


def folder_write_problem(folder: Path, *, as_folder: bool = False) -> str | None:
    """Why a file (``as_folder``: a folder) cannot be created in ``folder``, found by
    trying (``os.access`` says yes to root in /proc and read-only folders); None if it can."""
    if not os.access(folder, os.W_OK | os.X_OK):
        return "permission denied"
    try:
        if as_folder:
            probe = folder / f".bumpdemo-{os.urandom(4).hex()}.tmp"
            os.mkdir(probe, 0o700)
            os.rmdir(probe)
        else:
            fd, probe = _open_temp(folder)
            os.close(fd)
            os.unlink(probe)
    except OSError as exc:
        return os_reason(exc)
    return None


def write_files(files: Mapping[Path, bytes], make_folders: Sequence[Path] = (), *,
                durable: bool = True) -> list[Path]:
    """Write every file (checked path → bytes), all or nothing, renamed into place with
    signals held; ``make_folders`` first (removed on failure); ``durable``: fsync."""
    made: list[Path] = []
    temps: dict[Path, Path] = {}
    try:
        for folder in make_folders:  # each with its missing parents, each one made kept
            for p in reversed([p for p in (folder, *folder.parents) if not p.exists()]):
                try:
                    p.mkdir()
                except OSError as exc:
                    raise BumpdemoError(f"{p}: cannot create the folder ({os_reason(exc)}); "
                                        "choose another output path") from None
                made.append(p)
        for target, data in files.items():
            try:
                temps[target] = _write_aside(target.parent, data, _stat(target), durable)
            except OSError as exc:
                raise BumpdemoError(f"{target}: writing failed ({os_reason(exc)}); nothing "
                                    "was written, choose another output path") from None
        with signals_held():
            for target in temps:  # still a regular file or absent (not swapped since)
                try:
                    st = os.lstat(target)
                except FileNotFoundError:
                    continue
                except OSError as exc:
                    raise BumpdemoError(f"{target}: cannot be replaced ({os_reason(exc)}); "
                                        "nothing was written") from None
                if not stat.S_ISREG(st.st_mode):
                    raise BumpdemoError(f"{target}: cannot be replaced (it became "
                                        f"{describe_mode(st.st_mode)}); nothing was written")
            for target, temp in list(temps.items()):
                try:
                    os.replace(temp, target)
                except OSError as exc:
                    done = ", ".join(str(t) for t in files if t not in temps) or "none"
                    raise BumpdemoError(f"{target}: cannot be put in place "
                                        f"({os_reason(exc)}); already replaced: {done}"
                                        ) from None
                del temps[target]
    except BaseException:
        for temp in temps.values():
            _remove(temp)
        for folder in reversed(made):
            with suppress(OSError):
                folder.rmdir()
        raise
    return list(files)


def _create_exclusive(path: Path, data: bytes) -> bool:
    """Create ``path`` with ``data`` unless it exists (False then). Not atomic: the last
    resort where a complete file cannot be hard-linked to its name."""
    try:
        fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_CLOEXEC, 0o666)
    except FileExistsError:
        return False
    try:
        write_all(fd, data)
    except BaseException:
        os.close(fd)
        _remove(path)
        raise
    os.close(fd)
    return True


def write_new(data: bytes, candidates: Iterable[Path]) -> Path:
    """Write ``data`` under the first free name of ``candidates`` (one folder), never
    replacing anything: the complete temporary is hard-linked to the name."""
    names = iter(candidates)
    first = next(names)
    problem = folder_write_problem(first.parent)
    if problem:
        raise BumpdemoError(f"{first.parent}: folder is not writable ({problem}); run from "
                            "a writable folder")
    temp: Path | None = None
    try:
        temp = _write_aside(first.parent, data, None)
        for path in itertools.chain([first], names):
            if os.path.lexists(path):
                continue
            try:
                os.link(temp, path)
            except FileExistsError:
                continue
            except OSError as exc:  # no hard links here (FAT, some FUSE): claim the name
                if exc.errno in (errno.ENOENT, errno.EACCES, errno.EROFS):
                    raise
                if not _create_exclusive(path, data):
                    continue
            return path
    except OSError as exc:
        raise BumpdemoError(f"{first.parent}: cannot write there ({os_reason(exc)}); run "
                            "from a writable folder") from None
    finally:
        if temp is not None:
            _remove(temp)
    raise AssertionError("ran out of candidate names")  # pragma: no cover
