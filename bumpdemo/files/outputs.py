"""Every file bumpdemo writes goes through here: output targets, formats, stdout.

Targets are checked before any work (regular files only, symlinks written through,
never one of the command's inputs), pictures encoded in memory, then written by
:mod:`bumpdemo.files.atomic`. What holds is listed in docs/promises.md; no GL here.
"""

from __future__ import annotations

import importlib
import io
import os
import stat
import sys
from collections.abc import Iterable, Sequence
from contextlib import suppress
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from PIL import Image

from ..errors import BumpdemoError
from . import atomic
from .atomic import folder_write_problem, write_files, write_new
from .inputs import describe_mode, is_stdin, os_reason

__all__ = ["MAX_SIDE", "STDOUT", "OutputTarget", "check_output", "check_output_file",
           "EXIT_CLOSED_PIPE", "GIF_MIN_DELAY_MS", "ReaderGone", "VIDEO_EXTENSIONS",
           "check_picture_size", "emit", "encode_image",
           "folder_write_problem", "GIF_MAX_FPS", "image_format", "protect_std_fds",
           "refuse_overwriting_inputs", "silence_stdout", "writable_extensions",
           "video_hint", "write_bytes", "write_files", "write_image", "write_new",
           "write_text"]

STDOUT = "-"
#: Standard descriptors that were closed when the command started (see protect_std_fds).
_CLOSED_AT_START: set[int] = set()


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
    with suppress(OSError):
        null = os.open(os.devnull, os.O_WRONLY)
        os.dup2(null, 1)
        os.close(null)


#: The exit status when the reader went away (``| head -1``): 128 + SIGPIPE, as ``cat``.
EXIT_CLOSED_PIPE = 128 + 13


class ReaderGone(Exception):  # noqa: N818 (not an error of the user: a quiet exit)
    """stdout is a pipe whose reader has gone (EPIPE): stop quietly, exit
    :data:`EXIT_CLOSED_PIPE` (:func:`bumpdemo.cli.common.guarded` does)."""


def write_text(text: str, *, end: str = "\n", after: str = "", required: bool = True,
               names: bool = False) -> None:
    """The one writer of text on stdout, flushed at once. A closed pipe raises
    :class:`ReaderGone`; a full stdout, or one closed at start (unless not ``required``),
    a BumpdemoError ending in ``after``. ``names``: unencodable text as fs bytes."""
    if 1 in _CLOSED_AT_START or sys.stdout is None:  # closed at start (``>&-``)
        if not required:
            return
        raise BumpdemoError(f"stdout is closed; nothing can be written to it{after}")
    stream = sys.stdout
    try:
        try:
            whole = text + end
            if names:
                whole.encode(getattr(stream, "encoding", None) or "utf-8")
            stream.write(whole)
            stream.flush()
        except (UnicodeEncodeError, LookupError):
            # A file name that is not valid in this locale (or stdout's encoding cannot
            # hold it): its bytes, as the file system has them.
            stream.flush()
            stream.buffer.write(os.fsencode(text + end))
            stream.flush()
    except BrokenPipeError:
        silence_stdout()
        raise ReaderGone() from None
    except OSError as exc:
        silence_stdout()
        raise BumpdemoError(f"stdout: cannot write ({os_reason(exc)}){after}") from None


def emit(line: str) -> None:
    """Print a result line (a path written) on stdout, through :func:`write_text`; the
    files are written, so a stdout closed at start (``>&-``) is no error here."""
    write_text(line, after="; the output files were written", required=False, names=True)


# ---------------------------------------------------------------------------- formats
#: Pillow format → (usual extension, plugin ``PIL.<name>ImagePlugin``, other extensions).
COMMON_FORMATS: dict[str, tuple[str, str, tuple[str, ...]]] = {
    "PNG": (".png", "Png", (".apng",)), "JPEG": (".jpg", "Jpeg", (".jpeg",)),
    "WEBP": (".webp", "WebP", ()), "BMP": (".bmp", "Bmp", ()), "TGA": (".tga", "Tga", ()),
    "TIFF": (".tif", "Tiff", (".tiff",)), "GIF": (".gif", "Gif", ()), "PPM": (".ppm", "Ppm", ()),
}
#: Extension → plugin, for the common formats' extensions.
_PLUGINS = {e: plugin for ext, plugin, more in COMMON_FORMATS.values() for e in (ext, *more)}
#: Video containers Pillow does not write: refused with the way to get one (ffmpeg).
VIDEO_EXTENSIONS = (".mp4", ".m4v", ".mov", ".mkv", ".webm", ".avi")
#: The shortest GIF frame delay browsers play as written (shorter ones: 100 ms).
GIF_MIN_DELAY_MS = 20


#: The highest frame rate a GIF plays at as written (50 fps).
GIF_MAX_FPS = 1000 / GIF_MIN_DELAY_MS


def video_hint(path: str | os.PathLike[str]) -> str:
    """How to make the video ``path`` names from an animated PNG (ffmpeg)."""
    stem = Path(path).with_suffix(".png")
    return (f"for {Path(path).suffix.lower()}, write {stem} (an animated PNG, lossless) "
            f"and convert it: ffmpeg -f apng -i {stem} -pix_fmt yuv420p {path}")


#: Extensions Pillow writes as something other than what they name: refused, with why.
MISLEADING_EXTENSIONS = {
    ".pfm": "Pillow writes it as an 8-bit PPM (P6), not as PFM's 32-bit floats",
    ".pbm": "Pillow writes it as a colour PPM (P6), not as PBM's 1-bit bitmap",
    ".pgm": "Pillow writes it as a colour PPM (P6), not as PGM's grey",
    ".bw": "Pillow writes it as a colour SGI image, not as the grey one .bw names",
    ".rgba": "Pillow writes it as an SGI image without the alpha .rgba names",
    ".icns": "an Apple icon holds fixed square sizes only; Pillow would rescale the frame",
}


def _writable_formats(frames: bool) -> dict[str, str]:
    """extension → Pillow format, for the formats Pillow can write (several frames)."""
    Image.init()
    able = Image.SAVE_ALL if frames else Image.SAVE
    return {ext: fmt for ext, fmt in Image.registered_extensions().items()
            if fmt in able and ext not in MISLEADING_EXTENSIONS}


def writable_extensions(frames: bool = False) -> list[str]:
    return sorted(_writable_formats(frames))


def _load_plugin(ext: str) -> None:
    """Register the Pillow plugin for ``ext`` alone for a common format, else preinit()'s."""
    name = _PLUGINS.get(ext)
    if name is not None:
        try:
            importlib.import_module(f"PIL.{name}ImagePlugin")
            return
        except ImportError:
            pass
    Image.preinit()


def _save(image: Image.Image, buf: io.BytesIO, fmt: str, options: dict[str, object]) -> None:
    """``image.save(buf, format=fmt)``, a common format named by the buffer's file name
    (then Pillow imports that plugin alone, not the five a format argument imports)."""
    ext = COMMON_FORMATS[fmt][0] if fmt in COMMON_FORMATS else None
    if ext is not None:
        _load_plugin(ext)
    if ext is None or Image.EXTENSION.get(ext) != fmt:
        image.save(buf, format=fmt, **options)
        return
    buf.name = f"picture{ext}"  # type: ignore[attr-defined]
    image.save(buf, **options)


def image_format(path: str | os.PathLike[str], frames: bool = False) -> str:
    """The Pillow format the extension of ``path`` asks for; one line if none writes it."""
    if str(path) == STDOUT:
        return "PNG"
    ext = Path(path).suffix.lower()
    if ext in MISLEADING_EXTENSIONS:
        raise BumpdemoError(f"{path}: {ext} cannot hold the frame as written "
                            f"({MISLEADING_EXTENSIONS[ext]}); choose another extension, "
                            "such as .png")
    _load_plugin(ext)
    fmt = Image.EXTENSION.get(ext)
    if fmt is None or fmt not in (Image.SAVE_ALL if frames else Image.SAVE):
        fmt = _writable_formats(frames).get(ext)
    if fmt is None:
        kind = "an animation" if frames else "a picture"
        what = f"extension {ext}" if ext else "no extension"
        known = writable_extensions(frames)
        common = [ext for ext, _, _ in COMMON_FORMATS.values() if ext in known]
        more = len(known) - len(common)
        video = f"; {video_hint(path)}" if frames and ext in VIDEO_EXTENSIONS else ""
        raise BumpdemoError(f"{path}: {what}; {kind} can be written as "
                            f"{', '.join(common)}" + (f" or {more} rarer formats Pillow "
                                                      "writes" if more > 0 else "")
                            + video)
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
    """The file bytes of a uint8 picture, or of frames (a looping animation), in ``fmt``."""
    images = _pil_images(image, flip)
    animation = not isinstance(image, np.ndarray)
    buf = io.BytesIO()
    options: dict[str, object] = {}
    if fmt == "PNG":
        options["compress_level"] = 6 if animation else 1  # a frame in a few ms
    elif fmt in ("JPEG", "PDF", "AVIF"):  # lossy: as the JPEG (PDF holds one), not q75
        options["quality"] = 95
    elif fmt == "ICO":  # one icon of the frame's own size (Pillow's default: smaller ones)
        options["sizes"] = [images[0].size]
    elif fmt == "WEBP":  # an animation lossy (a tenth of the size), a picture lossless
        options.update({"lossless": False, "quality": 90, "method": 4} if animation
                       else {"lossless": True})
    if animation:
        delay = max(1, round(1000 / fps))
        if fmt == "GIF":
            delay = max(GIF_MIN_DELAY_MS, delay)  # browsers slow shorter ones to 100 ms
            # One adaptive palette for the whole loop (no flicker between frames), made
            # from up to 16 of its frames side by side so that every frame's colours count.
            step = max(1, len(images) // 16)
            sample = [im.convert("RGB").resize((max(1, im.width // 4), max(1, im.height // 4)))
                      for im in images[::step]]
            strip = Image.new("RGB", (sum(im.width for im in sample), sample[0].height))
            x = 0
            for im in sample:
                strip.paste(im, (x, 0))
                x += im.width
            palette = strip.quantize(colors=255, method=Image.Quantize.MEDIANCUT)
            images = [im.quantize(palette=palette, dither=Image.Dither.NONE) for im in images]
            options.update(optimize=False, disposal=1)
        options.update(save_all=True, append_images=images[1:], loop=0, duration=delay)
    w, h = images[0].size
    side = MAX_SIDE.get(fmt)
    if side is not None and (w > side or h > side):  # Pillow would shrink it, silently
        raise BumpdemoError(f"cannot write a {w}x{h} picture as {fmt}: it holds at most "
                            f"{side}x{side} pixels; choose another extension, such as .png")
    try:
        _save(images[0], buf, fmt, options)
    except (OSError, ValueError, KeyError, TypeError) as exc:
        reason = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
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


def _real_target(path: Path) -> Path:
    """The file a write to ``path`` should replace: the final component's symlinks
    followed (even to a target that does not exist yet), hop by hop."""
    for _ in range(40):
        try:
            if not stat.S_ISLNK(os.lstat(path).st_mode):
                return path
            path = path.parent / os.readlink(path)
        except FileNotFoundError:
            return path
        except OSError as exc:
            raise BumpdemoError(f"{path}: cannot be used as output ({os_reason(exc)})"
                                ) from None
    raise BumpdemoError(f"{path}: cannot be used as output (too many levels of symbolic "
                        "links (a symlink loop?))")


def refuse_overwriting_inputs(
        outputs: Iterable[OutputTarget | str | os.PathLike[str] | None],
        inputs: Iterable[tuple[str, str | os.PathLike[str] | None]], *,
        option: str = "--out") -> None:
    """Refuse, before any work, an output (None skipped) that is one of the ``(what,
    path)`` inputs (device and inode: any spelling, symlink or hard link; a stdin input
    is stdin's file). A regular-file stdout is checked too (``-o - >> h.png``)."""
    read = []
    for what, source in inputs:
        if source is None:
            continue
        try:
            in_st = os.fstat(0) if is_stdin(source) else os.stat(source)
        except (OSError, ValueError):
            continue  # a missing input is reported by whoever reads it
        if not is_stdin(source) or stat.S_ISREG(in_st.st_mode):
            read.append((what, source, in_st))
    if not read:
        return
    try:  # a regular-file stdout must not be one of them either
        out_st = None if 1 in _CLOSED_AT_START else os.fstat(1)
    except OSError:
        out_st = None
    for what, source, in_st in read:
        if out_st is not None and stat.S_ISREG(out_st.st_mode) \
                and os.path.samestat(out_st, in_st):
            shown = "stdin" if is_stdin(source) else os.fspath(source)  # type: ignore[arg-type]
            raise BumpdemoError(f"stdout is the input {what} ({shown}); refusing to write "
                                "onto it, redirect stdout to another file")
    for output in outputs:
        if output is None or (isinstance(output, OutputTarget) and output.stdout):
            continue
        given = str(output)
        path = output.path if isinstance(output, OutputTarget) else output
        try:
            st = os.stat(path)  # type: ignore[arg-type]
        except (OSError, ValueError):
            continue
        for what, source, in_st in read:
            if os.path.samestat(st, in_st):
                same = "" if os.fspath(source) == given else f" ({source})"
                raise BumpdemoError(f"{given}: is the input {what}{same}; refusing to "
                                    f"overwrite it, choose another {option}")


#: The largest width and height each format can hold, as far as Pillow writes it
#: (checked before rendering by :func:`check_picture_size`; others: no known limit).
MAX_SIDE = {"WEBP": 16383, "GIF": 65535, "JPEG": 65500, "MPO": 65500, "PDF": 65500,
            "PCX": 65535, "SGI": 65535, "TGA": 65535, "ICO": 256}


def check_picture_size(target: OutputTarget, width: int, height: int, *,
                       hint: str = "use a smaller --size") -> None:
    """Refuse, before rendering, a ``width`` × ``height`` picture (or animation) that
    ``target``'s format cannot hold: one line naming the format's limit and ``hint``."""
    side = MAX_SIDE.get(target.format)
    if side is not None and (width > side or height > side):
        raise BumpdemoError(f"{target}: {target.format} holds at most {side}x{side} pixels, "
                            f"this picture would be {width}x{height}; {hint}, or write "
                            ".png")


def check_output_file(text: str | os.PathLike[str]) -> Path:
    """The regular file a write to ``text`` replaces (or creates), checked before any work."""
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


# ---------------------------------------------------------------------------- writing
def write_bytes(path: str | os.PathLike[str], data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically (checks the target first)."""
    real = check_output_file(path)
    write_files({real: data})
    return Path(os.fspath(path))


def write_image(image: np.ndarray | Sequence[np.ndarray],
                target: OutputTarget | str | os.PathLike[str], *, flip: bool = False,
                fps: float = 25.0) -> OutputTarget:
    """Write a uint8 picture, or frames (an animation), to ``target`` (``-``: stdout) in
    its extension's format, encoded before anything is touched, replaced atomically."""
    frames = not isinstance(image, np.ndarray)
    if not isinstance(target, OutputTarget):
        target = check_output(target, frames=frames)
    first = image if isinstance(image, np.ndarray) else next(iter(image), None)
    if first is not None and np.ndim(first) >= 2:  # the limit named with the path
        h, w = np.shape(first)[:2]
        check_picture_size(target, w, h, hint="choose another extension")
    data = encode_image(image, target.format, flip=flip, fps=fps)
    if target.path is None:
        try:
            if sys.stdout is not None:
                sys.stdout.flush()
            atomic.write_all(1, data)
        except OSError as exc:
            silence_stdout()
            raise BumpdemoError(f"stdout: cannot write the picture ({os_reason(exc)})"
                                ) from None
    else:
        write_files({target.path: data})
    return target
