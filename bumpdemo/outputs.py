"""Every file bumpdemo writes goes through here: output targets, formats, atomic writes.

What holds for an output path (``--out``, ``normalmap``'s OUT, ``report``'s files):

* ``-`` writes the picture (PNG) to standard output; refused when stdout is a
  terminal or closed.
* A name ending in ``/`` is refused (it names a folder), and so is an existing
  output that is not a regular file (a folder, a device such as ``/dev/null``, a
  FIFO, a socket): bumpdemo never replaces one of those by a file, not even as root.
* A **symlink is written through**: the file it points to is replaced, the link
  stays. A dangling link creates its target; a symlink loop is a one-line error.
* The **format follows the extension** for every format Pillow can write (``.png``,
  ``.jpg``, ``.bmp``, ``.tif``, ``.webp``, ``.gif`` …); an unknown or missing extension
  is refused before any work is done. Frames (a list of pictures) need a format that
  holds several (``.gif``, ``.png`` as APNG, ``.webp``).
* Writes are **atomic**: the data goes to an unnamed file in the destination folder
  (``O_TMPFILE``, Linux) which is given its name only when complete, so nothing can be
  left behind, even by ``SIGKILL``. Where ``O_TMPFILE`` is missing, a named temporary
  ``.bumpdemo-<pid>-<random>.tmp`` is used and removed on any error or signal; stale
  ones of dead processes are cleaned up by the next write into that folder. The
  rename onto the final name runs with SIGINT, SIGTERM and SIGHUP held back.
* :func:`write_files` writes a set of files all-or-nothing: every file is written
  aside first; only when all are complete are they renamed into place, one after the
  other with signals held back.
* A replaced file keeps its permission bits (and, for root, its owner).
"""

from __future__ import annotations

import errno
import io
import itertools
import os
import re
import secrets
import signal
import stat
import sys
import time
from collections.abc import Iterable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from PIL import Image

from .errors import BumpdemoError
from .inputs import describe_mode, os_reason

STDOUT = "-"
TEMP_PATTERN = re.compile(r"\.bumpdemo-(\d+)-[0-9a-f]{8}\.tmp")
STALE_SECONDS = 60.0
_DEFERRED = tuple(s for s in (getattr(signal, n, None) for n in ("SIGINT", "SIGTERM", "SIGHUP"))
                  if s is not None)
#: Standard descriptors that were closed when the command started (see protect_std_fds).
_CLOSED_AT_START: set[int] = set()


# ---------------------------------------------------------------------------- signals
@contextmanager
def signals_held() -> Iterator[None]:
    """Hold back SIGINT/SIGTERM/SIGHUP for a short critical section (delivered after)."""
    if not hasattr(signal, "pthread_sigmask"):
        yield
        return
    old = signal.pthread_sigmask(signal.SIG_BLOCK, _DEFERRED)
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, old)


def protect_std_fds() -> None:
    """Put /dev/null on stdin/stdout/stderr where they are closed, so that no file we
    open gets descriptor 1 (anything printed would land in it). Remembered, so that
    ``--out -`` with a closed stdout is still refused."""
    for fd in (0, 1, 2):
        try:
            os.fstat(fd)
        except OSError:
            _CLOSED_AT_START.add(fd)
            null = os.open(os.devnull, os.O_RDWR)
            if null != fd:
                os.dup2(null, fd)
                os.close(null)


def silence_stdout() -> None:
    """After stdout failed: point it at /dev/null so that the exit flush cannot fail again."""
    try:
        null = os.open(os.devnull, os.O_WRONLY)
        os.dup2(null, 1)
        os.close(null)
    except OSError:
        pass


def emit(line: str) -> None:
    """Print a line on stdout; a full or broken stdout is a one-line error."""
    try:
        try:
            print(line, flush=True)
        except UnicodeEncodeError:  # a file name that is not valid in this locale
            sys.stdout.flush()
            sys.stdout.buffer.write(os.fsencode(line) + b"\n")
            sys.stdout.flush()
    except OSError as exc:
        silence_stdout()
        raise BumpdemoError(f"stdout: cannot write ({os_reason(exc)}); the output files "
                            "were written") from None


# ---------------------------------------------------------------------------- formats
_COMMON = (".png", ".jpg", ".webp", ".bmp", ".tga", ".tif", ".gif", ".ppm")


def _writable_formats(frames: bool) -> dict[str, str]:
    """extension → Pillow format, for the formats Pillow can write (several frames)."""
    Image.init()
    able = Image.SAVE_ALL if frames else Image.SAVE
    return {ext: fmt for ext, fmt in Image.registered_extensions().items() if fmt in able}


def writable_extensions(frames: bool = False) -> list[str]:
    return sorted(_writable_formats(frames))


def image_format(path: str | os.PathLike[str], frames: bool = False) -> str:
    """The Pillow format the extension of ``path`` asks for; one line if none writes it."""
    if str(path) == STDOUT:
        return "PNG"
    ext = Path(path).suffix.lower()
    fmt = _writable_formats(frames).get(ext)
    if fmt is None:
        kind = "an animation" if frames else "a picture"
        what = f"extension {ext}" if ext else "no extension"
        known = writable_extensions(frames)
        common = [e for e in _COMMON if e in known]
        more = len(known) - len(common)
        raise BumpdemoError(f"{path}: {what}; {kind} can be written as "
                            f"{', '.join(common)}" + (f" or {more} more Pillow formats"
                                                      if more > 0 else ""))
    return fmt


def _pil_images(image: np.ndarray | Sequence[np.ndarray], flip: bool) -> list[Image.Image]:
    frames = [image] if isinstance(image, np.ndarray) else list(image)
    if not frames:
        raise ValueError("no frames to write")
    out = []
    for frame in frames:
        arr = np.asarray(frame)
        if arr.dtype != np.uint8:
            raise TypeError(f"images are written from uint8 data, got {arr.dtype}")
        out.append(Image.fromarray(np.ascontiguousarray(arr[::-1] if flip else arr)))
    return out


def encode_image(image: np.ndarray | Sequence[np.ndarray], fmt: str = "PNG", *,
                 flip: bool = False, fps: float = 25.0) -> bytes:
    """The file bytes of a uint8 picture, or of frames (an animation), in ``fmt``."""
    images = _pil_images(image, flip)
    buf = io.BytesIO()
    options: dict[str, object] = {}
    if fmt == "PNG":
        options["compress_level"] = 1  # a frame in a few ms; files still small
    elif fmt == "JPEG":
        options["quality"] = 95
    elif fmt == "WEBP":
        options["lossless"] = True
    if len(images) > 1 or not isinstance(image, np.ndarray):
        options.update(save_all=True, append_images=images[1:], loop=0,
                       duration=max(1, round(1000 / fps)))
    try:
        images[0].save(buf, format=fmt, **options)
    except (OSError, ValueError, KeyError, TypeError) as exc:
        reason = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        w, h = images[0].size
        raise BumpdemoError(f"cannot write a {w}x{h} {images[0].mode} picture as {fmt} "
                            f"({reason}); choose another extension, such as .png") from None
    return buf.getvalue()


# ---------------------------------------------------------------------------- targets
@dataclass(frozen=True)
class OutputTarget:
    """A checked output: ``path`` is the regular file to replace (a symlink's target),
    or None for stdout; ``given`` is what the user wrote."""

    given: str
    path: Path | None
    format: str

    @property
    def stdout(self) -> bool:
        return self.path is None

    def __str__(self) -> str:
        return self.given


def _shared_folder_link(link: Path, st: os.stat_result) -> bool:
    """A symlink the kernel's ``protected_symlinks`` rule would not follow: in a sticky,
    world-writable folder (such as /tmp), owned neither by us nor by the folder's owner.
    Resolving the link ourselves must not bypass that protection (as root it stops a
    link planted by another user from redirecting the write to, say, /etc/passwd)."""
    try:
        folder = os.stat(link.parent)
    except OSError:
        return False
    shared = folder.st_mode & stat.S_ISVTX and folder.st_mode & stat.S_IWOTH
    return bool(shared) and st.st_uid not in (os.geteuid(), folder.st_uid)


def _real_target(path: Path) -> Path:
    """The file a write to ``path`` should replace: the final component's symlinks
    followed (even to a target that does not exist yet), hop by hop."""
    for _ in range(40):
        try:
            st = os.lstat(path)
        except FileNotFoundError:
            return path
        except OSError as exc:
            raise BumpdemoError(f"{path}: cannot be used as output ({os_reason(exc)})"
                                ) from None
        if not stat.S_ISLNK(st.st_mode):
            return path
        if _shared_folder_link(path, st):
            raise BumpdemoError(f"{path}: is a symlink of another user in a shared folder; "
                                "refusing to follow it, choose another output path")
        try:
            path = path.parent / os.readlink(path)
        except OSError as exc:
            raise BumpdemoError(f"{path}: cannot be used as output ({os_reason(exc)})"
                                ) from None
    raise BumpdemoError(f"{path}: cannot be used as output (too many levels of symbolic "
                        "links (a symlink loop?))")


def folder_write_problem(folder: Path, *, as_folder: bool = False) -> str | None:
    """Why a file (``as_folder``: a folder) cannot be created in ``folder``, found by
    trying (``os.access`` says yes to root in /proc and read-only folders); None if it can."""
    if not os.access(folder, os.W_OK | os.X_OK):
        return "permission denied"
    probe = _temp_name(folder)
    try:
        with signals_held():
            if as_folder:
                os.mkdir(probe, 0o700)
                os.rmdir(probe)
            elif _tmpfile_linkable(folder):
                os.close(os.open(folder, os.O_TMPFILE | os.O_WRONLY | os.O_CLOEXEC, 0o600))
            else:
                os.close(os.open(probe, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600))
                os.unlink(probe)
    except OSError as exc:
        return os_reason(exc)
    return None


def check_output_file(text: str | os.PathLike[str]) -> Path:
    """The regular file a write to ``text`` replaces (or creates), checked now, before any
    work: see the module docstring. Raises a one-line :class:`BumpdemoError`."""
    given = os.fspath(text)
    if not given:
        raise BumpdemoError("output path is empty; give a file name")
    if "\0" in given:
        raise BumpdemoError(f"{given!r}: not a valid file name")
    if given.endswith(("/", os.sep)) or Path(given).name in ("", ".", ".."):
        raise BumpdemoError(f"{given}: names a folder; give a file name such as "
                            f"{Path(given) / 'out.png'}")
    real = _real_target(Path(given))
    folder = real.parent
    try:
        st = os.stat(real)
    except FileNotFoundError:
        st = None
    except OSError as exc:
        raise BumpdemoError(f"{given}: cannot be used as output ({os_reason(exc)})") from None
    if st is not None and stat.S_ISDIR(st.st_mode):
        raise BumpdemoError(f"{given}: is a folder; give a file name such as "
                            f"{Path(given) / 'out.png'}")
    if st is not None and not stat.S_ISREG(st.st_mode):
        raise BumpdemoError(f"{given}: is {describe_mode(st.st_mode)}, not a regular file; "
                            "refusing to replace it, choose another output path")
    try:
        fst = os.stat(folder)
    except FileNotFoundError:
        raise BumpdemoError(f"{given}: folder {folder} does not exist; create it first"
                            ) from None
    except OSError as exc:
        raise BumpdemoError(f"{given}: folder {folder} cannot be used ({os_reason(exc)})"
                            ) from None
    if not stat.S_ISDIR(fst.st_mode):
        raise BumpdemoError(f"{given}: {folder} is not a folder; check the path")
    try:
        name_max = os.pathconf(folder, "PC_NAME_MAX")
    except (OSError, ValueError):
        name_max = 255
    if len(os.fsencode(real.name)) > name_max:
        raise BumpdemoError(f"{given}: file name is longer than the {name_max} bytes this "
                            "file system allows; choose a shorter name")
    problem = folder_write_problem(folder)
    if problem:
        raise BumpdemoError(f"{given}: folder {folder} is not writable ({problem}); choose "
                            "another output path")
    if st is not None and not os.access(real, os.W_OK):
        raise BumpdemoError(f"{given}: file is not writable; choose another output path")
    return real


def check_output(text: str | os.PathLike[str], *, frames: bool = False) -> OutputTarget:
    """An image output (``-`` for stdout), checked before any work: the target (see
    :func:`check_output_file`) and that its extension names a format Pillow writes."""
    given = os.fspath(text)
    if given == STDOUT:
        if 1 in _CLOSED_AT_START:
            raise BumpdemoError("stdout is closed; give an output file instead of -")
        if os.isatty(1):
            raise BumpdemoError("stdout is a terminal; redirect it (> out.png) or give "
                                "an output file instead of -")
        return OutputTarget(given, None, "PNG")
    real = check_output_file(given)
    fmt = image_format(given, frames)
    probe = np.zeros((2, 2, 3), np.uint8)
    try:  # can this format hold an RGB picture at all (some need 1-bit, some a plugin)?
        encode_image([probe, probe] if frames else probe, fmt)
    except BumpdemoError as exc:
        reason = str(exc).split(f" as {fmt} (", 1)[-1].rsplit(");", 1)[0]
        raise BumpdemoError(f"{given}: Pillow cannot write an RGB picture as {fmt} "
                            f"({reason}); choose another extension, such as .png") from None
    return OutputTarget(given, real, fmt)


def as_target(target: OutputTarget | str | os.PathLike[str], *, frames: bool = False
              ) -> OutputTarget:
    return target if isinstance(target, OutputTarget) else check_output(target, frames=frames)


# ---------------------------------------------------------------------------- writing
def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _write_all(fd: int, data: bytes) -> None:
    view = memoryview(data)
    while view:
        written = os.write(fd, view)
        view = view[written:]


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:
        return True
    return True


def clean_stale_temps(folder: Path) -> None:
    """Remove ``.bumpdemo-<pid>-<hex>.tmp`` files of ours whose process is gone (and that
    are older than a minute): what a ``SIGKILL`` may leave where ``O_TMPFILE`` is missing."""
    try:
        entries = list(os.scandir(folder))
    except OSError:
        return
    now = time.time()
    for entry in entries:
        m = TEMP_PATTERN.fullmatch(entry.name)
        if not m or int(m.group(1)) == os.getpid():
            continue
        try:
            st = entry.stat(follow_symlinks=False)
            if (stat.S_ISREG(st.st_mode) and st.st_uid == os.geteuid()
                    and now - st.st_mtime > STALE_SECONDS and not _pid_alive(int(m.group(1)))):
                os.unlink(entry.path)
        except OSError:
            pass


class _Pending:
    """One file written aside, not yet in place."""

    def __init__(self, target: Path, data: bytes) -> None:
        self.target = target
        self.fd: int | None = None  # an O_TMPFILE file, unnamed
        self.temp: Path | None = None  # or a named temporary
        folder = target.parent
        try:
            st: os.stat_result | None = os.stat(target)
        except OSError:
            st = None
        mode = stat.S_IMODE(st.st_mode) if st else 0o666 & ~_umask()
        try:
            self._open(folder)
            fd = self.fd if self.fd is not None else self._named_fd
            _write_all(fd, data)
            os.fchmod(fd, mode)
            if st is not None and os.geteuid() == 0:
                try:
                    os.fchown(fd, st.st_uid, st.st_gid)
                except OSError:
                    pass
            if self.temp is not None:
                os.close(self._named_fd)
                self._named_fd = -1
        except OSError as exc:
            self.discard()
            raise BumpdemoError(f"{target}: writing failed ({os_reason(exc)}); nothing was "
                                "written, choose another output path") from None
        except BaseException:
            self.discard()
            raise

    _named_fd: int = -1

    def _open(self, folder: Path) -> None:
        if _tmpfile_linkable(folder):
            try:
                self.fd = os.open(folder, os.O_TMPFILE | os.O_WRONLY | os.O_CLOEXEC, 0o600)
                return
            except OSError as exc:  # this file system has no O_TMPFILE: a named one
                if exc.errno not in (errno.EOPNOTSUPP, errno.EISDIR, errno.EINVAL):
                    raise
        clean_stale_temps(folder)
        with signals_held():  # the name exists only together with our record of it
            for _ in range(100):
                temp = _temp_name(folder)
                try:
                    self._named_fd = os.open(temp, os.O_WRONLY | os.O_CREAT | os.O_EXCL
                                             | getattr(os, "O_CLOEXEC", 0), 0o600)
                except FileExistsError:
                    continue
                self.temp = temp
                return
        raise FileExistsError(errno.EEXIST, "no free temporary name")

    def commit(self) -> None:
        """Give the file its name (replacing what was there); call with signals held."""
        try:
            st = os.lstat(self.target)
        except FileNotFoundError:
            st = None
        if st is not None and not stat.S_ISREG(st.st_mode):  # swapped in since the check
            raise IsADirectoryError(errno.EISDIR, f"became {describe_mode(st.st_mode)}")
        if self.fd is not None:
            try:
                _link_fd(self.fd, self.target)  # a new name: no temporary name at all
                self.discard()
                return
            except FileExistsError:
                pass
            temp = _temp_name(self.target.parent)
            _link_fd(self.fd, temp)
            self.temp = temp
            os.close(self.fd)
            self.fd = None
        assert self.temp is not None
        os.replace(self.temp, self.target)
        self.temp = None

    def discard(self) -> None:
        if self.fd is not None:
            os.close(self.fd)
            self.fd = None
        if self._named_fd >= 0:
            os.close(self._named_fd)
            self._named_fd = -1
        if self.temp is not None:
            try:
                os.unlink(self.temp)
            except OSError:
                pass
            self.temp = None


def _temp_name(folder: Path) -> Path:
    return folder / f".bumpdemo-{os.getpid()}-{secrets.token_hex(4)}.tmp"


_AT_FDCWD, _AT_EMPTY_PATH = -100, 0x1000
_libc: object = None


def _link_fd(fd: int, dst: Path) -> None:
    """Give the unnamed (O_TMPFILE) file ``fd`` the name ``dst``: linkat through
    /proc/self/fd, else linkat(AT_EMPTY_PATH) (which some systems allow only to root)."""
    try:
        os.link(f"/proc/self/fd/{fd}", dst, follow_symlinks=True)
        return
    except FileExistsError:
        raise
    except OSError as exc:
        first = exc
    global _libc
    try:
        import ctypes

        if _libc is None:
            _libc = ctypes.CDLL(None, use_errno=True)
        linkat = _libc.linkat  # type: ignore[attr-defined]
    except (OSError, AttributeError):
        raise first from None
    if linkat(fd, b"", _AT_FDCWD, os.fsencode(dst), _AT_EMPTY_PATH) != 0:
        err = ctypes.get_errno()
        if err == errno.EEXIST:
            raise FileExistsError(err, os.strerror(err), str(dst))
        raise first
    return


#: st_dev → whether an O_TMPFILE file can be given a name there (probed once).
_LINKABLE: dict[int, bool] = {}


def _tmpfile_linkable(folder: Path) -> bool:
    if not hasattr(os, "O_TMPFILE"):
        return False
    try:
        dev = os.stat(folder).st_dev
    except OSError:
        return False
    if dev not in _LINKABLE:
        ok = False
        try:
            fd = os.open(folder, os.O_TMPFILE | os.O_WRONLY | os.O_CLOEXEC, 0o600)
        except OSError:
            fd = -1
        if fd >= 0:
            probe = _temp_name(folder)
            with signals_held():
                try:
                    _link_fd(fd, probe)
                    os.unlink(probe)
                    ok = True
                except OSError:
                    pass
            os.close(fd)
        _LINKABLE[dev] = ok
    return _LINKABLE[dev]


def write_files(files: Mapping[Path, bytes], make_folders: Sequence[Path] = ()) -> list[Path]:
    """Write every file, all or nothing (see the module docstring). ``files`` maps the
    final regular-file paths (already checked with :func:`check_output_file`) to their
    bytes; ``make_folders`` are created first (and removed again on failure)."""
    made: list[Path] = []
    pending: list[_Pending] = []
    try:
        for folder in make_folders:
            missing = [p for p in (folder, *folder.parents) if not p.exists()]
            for p in reversed(missing):
                try:
                    p.mkdir()
                except OSError as exc:
                    raise BumpdemoError(f"{p}: cannot create the folder ({os_reason(exc)}); "
                                        "choose another output path") from None
                made.append(p)
        for path, data in files.items():
            pending.append(_Pending(path, data))
        with signals_held():
            for i, p in enumerate(pending):
                try:
                    p.commit()
                except OSError as exc:
                    done = ", ".join(str(q.target) for q in pending[:i]) or "none"
                    raise BumpdemoError(f"{p.target}: cannot be put in place "
                                        f"({os_reason(exc)}); already replaced: {done}"
                                        ) from None
    except BaseException:
        for p in pending:
            p.discard()
        for folder in reversed(made):
            try:
                folder.rmdir()
            except OSError:
                pass
        raise
    return list(files)


def _create_exclusive(path: Path, data: bytes) -> bool:
    """Create ``path`` with ``data`` unless it exists (False then). Not atomic: the last
    resort where a complete file cannot be hard-linked to its name."""
    try:
        fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_CLOEXEC", 0),
                     0o666)
    except FileExistsError:
        return False
    try:
        _write_all(fd, data)
    except BaseException:
        os.close(fd)
        os.unlink(path)
        raise
    os.close(fd)
    return True


def write_new(data: bytes, candidates: Iterable[Path]) -> Path:
    """Write ``data`` under the first candidate name that does not exist yet, never
    replacing anything, also against another process racing for the same name: the
    complete file is hard-linked to its name, which fails if the name is taken. The
    candidates share one folder. Nothing is left behind (see :class:`_Pending`)."""
    names = iter(candidates)
    first = next(names)
    problem = folder_write_problem(first.parent)
    if problem:
        raise BumpdemoError(f"{first.parent}: folder is not writable ({problem}); run from "
                            "a writable folder")
    pending = _Pending(first, data)
    try:
        for path in itertools.chain([first], names):
            if os.path.lexists(path):
                continue
            with signals_held():
                try:
                    if pending.fd is not None:
                        _link_fd(pending.fd, path)
                    else:
                        assert pending.temp is not None
                        os.link(pending.temp, path)
                except FileExistsError:
                    continue
                except OSError as exc:  # no hard links here (FAT, some FUSE): claim the
                    if exc.errno in (errno.ENOENT, errno.EACCES, errno.EROFS):  # name
                        raise
                    if not _create_exclusive(path, data):
                        continue
            return path
    except OSError as exc:
        raise BumpdemoError(f"{first.parent}: cannot write there ({os_reason(exc)}); run "
                            "from a writable folder") from None
    finally:
        pending.discard()
    raise AssertionError("ran out of candidate names")  # pragma: no cover


def write_bytes(path: str | os.PathLike[str], data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically (checks the target first)."""
    real = check_output_file(path)
    write_files({real: data})
    return Path(os.fspath(path))


def _write_stdout(data: bytes) -> None:
    try:
        if sys.stdout is not None:
            sys.stdout.flush()
        _write_all(1, data)
    except OSError as exc:
        silence_stdout()
        raise BumpdemoError(f"stdout: cannot write the picture ({os_reason(exc)})") from None


def write_image(image: np.ndarray | Sequence[np.ndarray],
                target: OutputTarget | str | os.PathLike[str], *, flip: bool = False,
                fps: float = 25.0) -> OutputTarget:
    """Write a uint8 picture, or frames (a list: an animation), to ``target`` in the format
    its extension names; ``-`` is stdout (PNG). ``flip=True`` for GL-row-order arrays.
    Everything is encoded before anything is touched; the file is replaced atomically."""
    frames = not isinstance(image, np.ndarray)
    target = as_target(target, frames=frames)
    data = encode_image(image, target.format, flip=flip, fps=fps)
    if target.path is None:
        _write_stdout(data)
    else:
        write_files({target.path: data})
    return target
