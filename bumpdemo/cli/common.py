"""What every subcommand shares: the one-line parser, argument types, the scene built
from arguments, and :func:`guarded`, the one error boundary: it alone turns an error
(BumpdemoError, OSError, no memory, a closed pipe, a signal) into one line and an exit
status. Nothing else here catches an error to report it."""

from __future__ import annotations

import _thread
import argparse
import functools
import math
import os
import re
import signal
import sys
import threading
import warnings
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from dataclasses import field as dataclass_field
from pathlib import Path
from types import FrameType
from typing import Any, TypeVar

from ..errors import BumpdemoError, clip, did_you_mean, friendly_choice, interruption
from ..files.atomic import SIGNALS
from ..files.outputs import (
    EXIT_CLOSED_PIPE,
    OutputTarget,
    ReaderGone,
    refuse_overwriting_inputs,
    silence_stdout,
    write_text,
)
from ..gl.context import BACKENDS
from ..maps.assets import asset_names
from ..maps.environment import check_environment_path
from ..maps.heightfield import ResampledWarning, resolve_source
from ..maps.images import open_image
from ..maps.normal_file import CONVENTIONS as NORMAL_CONVENTIONS
from ..maps.normal_file import NormalMapWarning
from ..rendering import MAX_SIZE
from ..scene import (
    FIELDS_BY_NAME,
    Scene,
    SceneError,
    color_source,
    field,
    parse_float,
    parse_int,
    show,
)
from ..scene_text import read_scene_file
from ..techniques import check_technique

PROG = "bumpdemo"
T = TypeVar("T")


#: The short form of an option, added wherever a command has the long one.
SHORT_OPTIONS = {"--out": "-o", "--technique": "-t", "--size": "-s", "--verbose": "-v"}


def terminal_columns() -> int:
    """The terminal's width by :func:`shutil.get_terminal_size`'s rule, without shutil."""
    text = os.environ.get("COLUMNS", "")
    columns = int(text) if text.isascii() and text.isdigit() else 0
    if columns <= 0:
        try:
            columns = os.get_terminal_size(sys.__stdout__.fileno()).columns
        except (AttributeError, ValueError, OSError):
            columns = 0
    return columns or 80


class OneLineParser(argparse.ArgumentParser):
    """argparse with one-line usage errors (exit 2), ``-3,0,1`` taken as a value, the
    :data:`SHORT_OPTIONS` everywhere, and help text written by ``write_text``."""

    def __init__(self, *args: object, **kwargs: object) -> None:
        super().__init__(*args, **kwargs)  # type: ignore[arg-type]
        # -3,0,1 and -inf,0,0 are values (refused or not by their type), not options.
        self._negative_number_matcher = re.compile(r"^-(\.?\d|inf|nan)", re.IGNORECASE)

    def _get_formatter(self) -> argparse.HelpFormatter:
        # Given a width, argparse's formatter does not import shutil to ask for one.
        return self.formatter_class(prog=self.prog, width=terminal_columns() - 2)

    def add_argument(self, *names: str, **kwargs: Any) -> argparse.Action:  # type: ignore[override]
        short = SHORT_OPTIONS.get(names[0]) if len(names) == 1 else None
        if short is not None and short not in self._option_string_actions:
            names = (short, *names)
        action = super().add_argument(*names, **kwargs)
        if names[-1] == "--backend" and "--verbose" not in self._option_string_actions:
            # Wherever a backend is picked, -v says which one was (and its renderer).
            self.add_argument("--verbose", action="store_true",
                              help="say which GL backend and renderer were picked (one "
                                   "line on stderr)")
        return action

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(2, f"{PROG}: error: {one_line(friendly_choice(message))} "
                     f"(see {self.prog} --help)\n")

    def parse_args(self, args: Sequence[str] | None = None,  # type: ignore[override]
                   namespace: argparse.Namespace | None = None) -> argparse.Namespace:
        """An unknown option is reported by the subcommand it was given to."""
        parsed, extras = self.parse_known_args(args, namespace)
        if extras:
            target: OneLineParser = self
            while True:  # down to the (sub-)subcommand that was given: `cache info`
                given = [a.choices[name] for a in target._actions
                         if isinstance(a, argparse._SubParsersAction)
                         and isinstance(name := getattr(parsed, a.dest, None), str)
                         and name in a.choices]
                if not given:
                    break
                target = given[0]
            target.unknown_option_error(extras)
        return parsed

    def _print_message(self, message: str, file: Any = None) -> None:
        if not message:
            return
        if file is None or file is sys.stdout:
            write_text(message, end="")
        else:  # stderr: a usage error; a stderr that cannot take it is not ours to report
            tell(message.rstrip("\n"))

    def unknown_option_error(self, extras: Sequence[str]) -> None:
        """Refuse arguments this (sub)command does not take, suggesting close options."""
        first = extras[0]
        if first.startswith("-") and first != "-":
            name = first.split("=", 1)[0]
            options = [o for a in self._actions for o in a.option_strings if o.startswith("--")]
            self.error(f"unknown option {name}{did_you_mean(name, options)}")
        self.error(f"unrecognized arguments: {' '.join(extras)}")


#: A run of this many characters without a space in a message (a value passed) is cut.
LONG_WORD = 200
#: And no message line is longer than this, whatever it holds.
MAX_LINE = 2000


def _clip_word(match: re.Match[str]) -> str:
    word = match.group()
    colon = ":" if word.endswith(":") else ""  # "PATH: reason": the colon stays
    return clip(word[: len(word) - len(colon)], 120) + colon


def one_line(text: str) -> str:
    """``text`` with control characters (a newline in a file name) escaped, long values
    cut with "…" and their length: one short line."""
    line = "".join(c if c.isprintable() else repr(c)[1:-1] for c in str(text))
    if len(line) > LONG_WORD:
        line = re.sub(rf"\S{{{LONG_WORD + 1},}}", _clip_word, line)
    return clip(line, MAX_LINE)


class Terminated(KeyboardInterrupt):
    """SIGTERM or SIGHUP: handled like Ctrl-C (clean up, one line), exit 128 + signal."""

    def __init__(self, signum: int) -> None:
        super().__init__(signum)
        self.signum = signum


#: Libraries whose C code calls back into Python and does not pass an exception on
#: (docs/history.md): a signal while one is on the stack waits until it returns.
CALLS_BACK = frozenset({"moderngl", "_moderngl", "glcontext", "glfw", "matplotlib"})
#: importlib's frames that run a C extension's initialisation.
_EXTENSION_INIT = frozenset({"ExtensionFileLoader.create_module",
                             "ExtensionFileLoader.exec_module"})


#: How soon a signal that came inside such a call is handled again.
SIGNAL_RETRY_S = 0.002


def _in_c_callback(frame: FrameType | None) -> bool:
    """Whether ``frame`` runs inside a call an exception must not be raised in."""
    while frame is not None:
        code = frame.f_code
        if (str(frame.f_globals.get("__name__", "")).partition(".")[0] in CALLS_BACK
                or getattr(code, "co_qualname", "") in _EXTENSION_INIT):
            return True
        frame = frame.f_back
    return False


def _interrupt(signum: int, frame: FrameType | None) -> None:
    """The handler :func:`taking_signals` installs: inside a C callback the signal is
    sent again in a moment (from a thread); else further signals are held, and it raises."""
    if _in_c_callback(frame):
        kill = getattr(signal, "pthread_kill", None)  # not on Windows: simulated there
        again = threading.Timer(SIGNAL_RETRY_S, *(
            (kill, (threading.main_thread().ident, signum)) if kill is not None
            else (_thread.interrupt_main, (signum,))))
        again.daemon = True
        again.start()
        return
    mask = getattr(signal, "pthread_sigmask", None)
    if mask is not None:
        mask(signal.SIG_BLOCK, SIGNALS)
    if signum == signal.SIGINT:
        raise KeyboardInterrupt
    raise Terminated(signum)


@contextmanager
def _one_line_warnings(prog: str) -> Iterator[None]:
    """Every warning as one ``prog: warning: ...`` line (others' with their category)."""
    with warnings.catch_warnings():

        def show_one_line(message, category, filename, lineno, file=None, line=None):  # noqa: ANN001, ANN202
            text = str(message) if issubclass(category, (ResampledWarning,
                                                         NormalMapWarning)) \
                else f"{category.__name__}: {message}"
            tell(f"{prog}: warning: {one_line(text)}")

        warnings.showwarning = show_one_line
        yield


def tell(line: str) -> None:
    """One line on stderr, dropped where stderr cannot take it (:func:`quietly`)."""
    if sys.stderr is not None:
        quietly(sys.stderr.write, f"{line}\n")
        quietly(sys.stderr.flush)


def quietly(call: Callable[..., T], *args: Any, **kwargs: Any) -> T | None:
    """``call(*args, **kwargs)``, or None where a stream cannot take it (full, broken,
    closed): output that is not the command's own is dropped then."""
    try:
        return call(*args, **kwargs)
    except (OSError, ValueError, TypeError):
        return None


class _TolerantStderr:
    """sys.stderr during a command: what a full or broken stderr cannot take is dropped
    (:func:`quietly`), never a traceback."""

    def __init__(self, stream: Any) -> None:
        self._stream = stream

    def write(self, text: str) -> int:
        written = quietly(self._stream.write, text)
        return len(text) if written is None else written

    def flush(self) -> None:
        quietly(self._stream.flush)

    def __getattr__(self, name: str) -> Any:
        return getattr(self._stream, name)


def guarded(run: Callable[[], int | None], prog: str = PROG) -> int:
    """Run a command: the one error boundary. A BumpdemoError, OSError or MemoryError
    is one line and exit 2; a reader gone is a quiet exit 141; a signal (or an error it
    caused) is one line and 128 + the signal (130 for SIGINT)."""
    for stream in (sys.stdout, sys.stderr):  # any text: what cannot be encoded escaped
        reconfigure = getattr(stream, "reconfigure", None)
        if reconfigure is not None and getattr(stream, "errors", None) == "strict":
            quietly(reconfigure, errors="backslashreplace")  # closed: as it is
    try:
        os.getcwd()
    except OSError:
        tell(f"{prog}: error: the current folder no longer exists (deleted?); cd to an "
             "existing folder")
        return 2
    stderr, flushing = sys.stderr, False  # flushing: the command is done, stdout is not
    if stderr is not None and not isinstance(stderr, _TolerantStderr):
        sys.stderr = _TolerantStderr(stderr)  # type: ignore[assignment]
    try:
        with _one_line_warnings(prog):
            code = int(taking_signals(run) or 0)
        flushing = True
        if sys.stdout is not None:  # None: stdout was closed when we started
            sys.stdout.flush()
        return code
    except (ReaderGone, BrokenPipeError):  # the reader went away (| head): a quiet exit
        silence_stdout()
        return EXIT_CLOSED_PIPE
    except BaseException as exc:
        interrupt = interruption(exc)
        if interrupt is not None:
            if isinstance(interrupt, Terminated):
                tell(f"{prog}: terminated (signal {interrupt.signum})")
                return 128 + interrupt.signum
            tell(f"{prog}: interrupted")
            return 130
        if not isinstance(exc, (BumpdemoError, OSError, MemoryError)):
            raise
        if flushing:
            silence_stdout()
        tell(f"{prog}: error: {one_line(error_text(exc, flushing))}")
        return 2
    finally:
        sys.stderr = stderr


def taking_signals(run: Callable[[], T]) -> T:
    """``run()`` with SIGINT raising KeyboardInterrupt and SIGTERM and SIGHUP
    :class:`Terminated`, where Python's default handling was in place. The signals the
    command line held are let in for ``run`` and held again from the first one on."""
    if threading.current_thread() is not threading.main_thread():
        return run()
    previous = {}
    for number in SIGNALS:
        handler = signal.getsignal(number)
        if handler in (signal.SIG_DFL, signal.default_int_handler):
            previous[number] = signal.signal(number, _interrupt)
    mask = getattr(signal, "pthread_sigmask", None)
    try:
        held = mask(signal.SIG_UNBLOCK, SIGNALS) if mask is not None else None
        try:
            return run()
        finally:
            if held is not None:
                mask(signal.SIG_SETMASK, held)  # as they were: held, for the command line
    finally:
        for number, handler in previous.items():
            signal.signal(number, handler)


def error_text(exc: BaseException, stdout: bool = False) -> str:
    """What the error line says about ``exc`` (``stdout``: it came from writing stdout)."""
    if isinstance(exc, MemoryError):
        return "out of memory; use a smaller --size or smaller images"
    if isinstance(exc, OSError) and (stdout or exc.filename is None):
        where = "stdout: cannot write" if stdout else "cannot go on"
        return f"{where} ({exc.strerror or exc})"
    if isinstance(exc, OSError):
        return f"{exc.filename}: {exc.strerror or exc}"
    return str(exc)


def argument_type(parse: Callable[[str], T], message: str | None = None
                  ) -> Callable[[str], T]:
    """``parse`` as an argparse ``type=``: its BumpdemoError or ValueError is a usage
    error with its own text or ``message`` (``{shown}``: the value)."""

    @functools.wraps(parse)
    def checked(text: str) -> T:
        try:
            return parse(text)
        except (BumpdemoError, ValueError) as exc:
            text_ = str(exc) if message is None else message.format(shown=show(text))
            raise argparse.ArgumentTypeError(text_) from None

    return checked


def parse_size(text: str) -> tuple[int, int]:
    """``"640x480"`` → (640, 480), ``"512"`` → (512, 512): ASCII digits and one x,
    nothing else (no spaces, underscores or other digits that ``int()`` would take)."""
    m = re.fullmatch(r"([0-9]{1,9})(?:[xX]([0-9]{1,9}))?", text)
    if m is None:
        raise argparse.ArgumentTypeError(f"size must look like 512x512 (or 512 for a "
                                         f"square), got {show(text)}")
    w = int(m.group(1))
    h = int(m.group(2)) if m.group(2) is not None else w
    if not (1 <= w <= MAX_SIZE and 1 <= h <= MAX_SIZE):
        raise argparse.ArgumentTypeError(f"size {show(text)} out of range 1..{MAX_SIZE} "
                                         "per side")
    return w, h


def frame_count(maximum: int, option: str = "frames") -> Callable[[str], int]:
    """argparse type: a whole number of frames, 1..``maximum``."""

    whole_number = argument_type(parse_int, f"expected a whole number of {option}, got "
                                            "{shown}")

    def parse(text: str) -> int:
        value = whole_number(text)
        if not 1 <= value <= maximum:
            raise argparse.ArgumentTypeError(f"{option} must be 1..{maximum}, got {value}")
        return value

    return parse


def parse_vec3(text: str) -> tuple[float, float, float]:
    """``"1,2,3"`` → (1.0, 2.0, 3.0), finite numbers only (as ``--set`` reads them)."""
    vec = _numbers(text)
    if len(vec) != 3 or not all(math.isfinite(x) for x in vec):
        raise argparse.ArgumentTypeError(f"expected three finite numbers X,Y,Z, got "
                                         f"{show(text)}")
    return vec  # type: ignore[return-value]


_numbers = argument_type(lambda text: tuple(parse_float(p) for p in text.split(",")),
                         "expected three numbers X,Y,Z, got {shown}")


@argument_type
def existing_image(text: str) -> str:
    """An image path that exists and Pillow can identify (header only, nothing decoded)."""
    open_image(text).close()
    return text


def heightfield_argument(text: str) -> str:
    """A shipped asset's name, or an image path (checked as :func:`existing_image`); a
    missing file that looks like a mistyped name names the shipped ones."""
    if text in asset_names():
        return text
    if not (os.path.lexists(text) or os.sep in text or Path(text).suffix):
        raise argparse.ArgumentTypeError(
            f"{show(text)}: no such file, nor a shipped asset"
            f"{did_you_mean(text, asset_names())}; the shipped ones: "
            f"{', '.join(asset_names())}")
    return existing_image(text)


@argument_type
def scene_assignment(text: str) -> tuple[str, object]:
    """argparse type of ``--set FIELD=VALUE``: the field and its value, parsed by the
    field's type and checked (image fields: a shipped name or an existing image)."""
    name, sep, value = text.partition("=")
    if not sep:
        raise SceneError(f"--set needs FIELD=VALUE, got {show(text)} (fields: "
                         f"{', '.join(FIELDS_BY_NAME)})")
    f = field(name.strip())
    if f.kind == "image" and not (f.optional and value == "default"):
        value = (environment_argument(value) if f.folder else heightfield_argument(value)
                 if f.assets else existing_image(value))
    return f.name, f.parse(value)


def environment_argument(text: str) -> str:
    """An environment (``--environment``): a folder of six faces, a cross image or a
    sphere map, read now so that a bad one is one line before anything is drawn."""
    check_environment_path(text)
    return text


@dataclass(frozen=True)
class SceneFile:
    """What ``--scene`` read: the path as given (``-`` for stdin) and the fields it sets."""

    path: str
    values: dict[str, Any] = dataclass_field(default_factory=dict)


@argument_type
def scene_file(text: str) -> SceneFile:
    """argparse type of ``--scene FILE.toml`` (``-``: stdin): the fields the file sets,
    checked, and where they came from (an input no output may replace)."""
    return SceneFile(text, read_scene_file(text))


def _default(name: str) -> str:
    return str(field(name).format(field(name).default))


BACKEND_HELP = (f"headless GL backend (default: auto = {', then '.join(BACKENDS)}; "
                "the environment variable BUMPDEMO_BACKEND pins what auto means)")


def add_scene_arguments(parser: argparse.ArgumentParser) -> None:
    """The scene options every rendering subcommand takes: --scene, --set, the three
    most used fields (:data:`SCENE_ARGUMENTS`) and --no-cache."""
    group = parser.add_argument_group(
        "scene", "every scene field can be set; `bumpdemo list` shows them with their "
        "types, defaults and ranges")
    group.add_argument("--scene", type=scene_file, metavar="FILE.toml",
                       help="read scene fields from a TOML file (FIELD = value lines); "
                            "- reads it from stdin")
    group.add_argument("--set", type=scene_assignment, action="append", default=[],
                       dest="assignments", metavar="FIELD=VALUE",
                       help="set one scene field, e.g. --set profile=geforce256 (repeatable)")
    group.add_argument("--light", type=parse_vec3, metavar="X,Y,Z",
                       help=f"light position in world space (default: {_default('light')})")
    group.add_argument("--heightfield", type=heightfield_argument, metavar="NAME|PATH",
                       help=f"shipped height field ({', '.join(asset_names())}) or a "
                            f"grey-scale image (default: {_default('heightfield')})")
    group.add_argument("--texture", type=heightfield_argument, metavar="NAME|PATH",
                       help="colour texture: shipped name or image (default: the one "
                            "matching the height field)")
    group.add_argument("--normalmap", type=existing_image, metavar="PATH",
                       help="tangent-space normal map (8- or 16-bit PNG) used instead of "
                            "the height field; docs/normal-maps.md")
    group.add_argument("--normal-convention", choices=NORMAL_CONVENTIONS,
                       help="the normal map's green channel: gl = up (OpenGL, Blender), "
                            f"dx = down (DirectX) (default: {_default('normal_convention')})")
    group.add_argument("--environment", type=argument_type(environment_argument),
                       metavar="PATH",
                       help="embm's and reflect's environment: a folder of six faces "
                            "(px..nz or posx..negz), a cross image or a sphere map "
                            "(default: the generated sky)")
    parser.add_argument("--no-cache", action="store_true",
                        help="build every map afresh, neither reading nor writing the "
                             "cache of built maps (also: BUMPDEMO_CACHE=off)")


@argument_type
def technique_name(text: str) -> str:
    """argparse type: one of the technique names (any case)."""
    return check_technique(text)


@argument_type
def technique_or_all(text: str) -> str:
    """argparse type: one of the technique names (any case), or "all"."""
    return check_technique(text, allow_all=True)


SCENE_ARGUMENTS = ("light", "heightfield", "texture", "normalmap", "normal_convention",
                   "environment")
"""The scene fields that ``shot``, ``view`` and ``turntable`` take as options."""


def scene_from_args(args: argparse.Namespace) -> Scene:
    """The default scene with the scene file, the scene options and then each ``--set``
    applied, in that order (a later one wins)."""
    source = getattr(args, "scene", None)
    changes = dict(source.values) if source is not None else {}
    changes.update({name: getattr(args, name) for name in SCENE_ARGUMENTS
                    if getattr(args, name, None) is not None})
    changes.update(getattr(args, "assignments", None) or [])
    return Scene(**changes)


def scene_inputs(scene: Scene, args: argparse.Namespace | None = None
                 ) -> list[tuple[str, str | Path]]:
    """Every file a rendering command reads (the ``--scene`` file, the height field and
    the colour texture), as :func:`refuse_overwriting_inputs` takes them."""
    inputs: list[tuple[str, str | Path]] = []
    source = getattr(args, "scene", None)
    if source is not None:
        inputs.append(("scene file", source.path))
    for what, image, kind in (("height field", scene.heightfield, "height"),
                              ("colour texture", color_source(scene), "color"),
                              ("normal map", scene.normalmap, "normal")):
        if isinstance(image, (str, Path)):
            inputs.append((what, resolve_source(image, kind)))
    return inputs


def refuse_to_overwrite_an_input(out: OutputTarget | Path, scene: Scene | None,
                                 args: argparse.Namespace | None = None,
                                 inputs: Sequence[tuple[str, str | Path]] = ()) -> None:
    """``--out`` must not be any file the command reads (:func:`scene_inputs`, and any
    other ``inputs``)."""
    found = [] if scene is None else scene_inputs(scene, args)
    refuse_overwriting_inputs([out], [*found, *inputs])
