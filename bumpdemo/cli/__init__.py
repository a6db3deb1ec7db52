"""The ``bumpdemo`` command line: :func:`main`, :func:`run` and the subcommand table.

:data:`SUBCOMMANDS` names each command's module and handler; only the module of the
command being run is imported (all of them for the top-level ``--help``). This is the
only module that imports the subcommands. Errors a person can cause end as one line
and exit status 2, through :func:`.common.guarded`; none may end in a traceback."""

from __future__ import annotations

import _signal  # built in and loaded with the interpreter: signal without its imports
import os
import sys

TYPE_CHECKING = False  # typing.TYPE_CHECKING, without importing typing
if TYPE_CHECKING:
    import argparse
    from collections.abc import Callable, Sequence
    from types import ModuleType
    from typing import Any, NoReturn

#: The signals a command ends on with one line (:func:`.common.guarded`): from the
#: first line of :func:`run` on, they wait (blocked) until the command is imported and
#: guarded takes them; a Ctrl-C in the imports comes out as "interrupted", not as a
#: traceback from inside them (or as an ImportError a C extension made of it).
HELD_SIGNALS = frozenset(getattr(_signal, name) for name in ("SIGINT", "SIGTERM", "SIGHUP")
                         if hasattr(_signal, name))

#: Subcommand name → ``"module:handler"``, in the order ``--help`` lists them: the
#: module's ``add_parser(subparsers)`` registers the command's options, and
#: ``handler(args)`` runs it. A new subcommand is one line here and a module with both;
#: nothing is imported for it until it is run (or the whole parser is built).
SUBCOMMANDS: dict[str, str] = {
    "shot": "bumpdemo.cli.shot:run",
    "turntable": "bumpdemo.cli.turntable:run",
    "view": "bumpdemo.cli.view:run_view",
    "list": "bumpdemo.cli.list:run",
    "normalmap": "bumpdemo.cli.normalmap:run",
    "report": "bumpdemo.cli.report:run",
    "combiners": "bumpdemo.cli.combiners:run",
    "compare": "bumpdemo.cli.compare:run",
    "cache": "bumpdemo.cli.cache:run",
    "completion": "bumpdemo.cli.completion:run",
}
#: What plain ``bumpdemo`` (no command) runs: the viewer, or a guide without a display.
NO_COMMAND = "bumpdemo.cli.view:default_command"


class CommandTableError(RuntimeError):
    """A line of :data:`SUBCOMMANDS` names a module or function that is not there (a
    bug of bumpdemo, not of its user: it is raised, never turned into one line)."""


def _check_table() -> None:
    for name, spec in {**SUBCOMMANDS, "(no command)": NO_COMMAND}.items():
        module, _, function = spec.partition(":")
        if not module.startswith("bumpdemo.cli.") or not function.isidentifier():
            raise CommandTableError(f"bumpdemo.cli.SUBCOMMANDS[{name!r}] = {spec!r}: it "
                                    "must be 'bumpdemo.cli.<module>:<handler>'")


_check_table()


def _named(name: str, spec: str, what: str) -> Callable[..., Any]:
    """The function ``spec`` names (its module imported now), or CommandTableError."""
    import importlib

    module_name, _, attr = spec.partition(":")
    module = importlib.import_module(module_name)
    function = getattr(module, attr if what == "handler" else "add_parser", None)
    if not callable(function):
        wanted = (f"def {attr}(args) -> int" if what == "handler"
                  else "def add_parser(subparsers)")
        raise CommandTableError(f"bumpdemo.cli.SUBCOMMANDS[{name!r}] = {spec!r}, but "
                                f"{module_name} has no {wanted}: define it there")
    return function


def subcommand_module(name: str) -> ModuleType:
    """The module of subcommand ``name`` (imported now, if it was not yet)."""
    import importlib

    return importlib.import_module(SUBCOMMANDS[name].partition(":")[0])


def handler(name: str | None) -> Callable[[argparse.Namespace], int | None]:
    """The function that runs subcommand ``name`` (None: plain ``bumpdemo``)."""
    if name is None:
        function = _named("(no command)", NO_COMMAND, "handler")
        return lambda _args: function()
    return _named(name, SUBCOMMANDS[name], "handler")


def named_command(argv: Sequence[str]) -> str | None:
    """The subcommand ``argv`` runs, when that is certain before parsing: its first
    word is a known command (the top level has no options that take a value, so
    anything else, such as ``--help`` first, is left to the whole parser)."""
    return argv[0] if argv and argv[0] in SUBCOMMANDS else None


def help_words(argv: Sequence[str]) -> list[str]:
    """``argv`` with ``help [COMMAND]`` first read as ``[COMMAND] --help``; any other
    ``argv`` as it is. ``help`` is a word of the top level, not a command of the table."""
    if not argv or argv[0] != "help":
        return [*argv]
    if len(argv) > 2:
        from .common import PROG, OneLineParser

        OneLineParser(prog=PROG).error(f"`{PROG} help` takes at most one command, not "
                                       f"{' '.join(argv[1:])!r}; e.g. `{PROG} help shot`")
    return [*argv[1:], "--help"]


def build_parser(argv: Sequence[str] | None = None) -> argparse.ArgumentParser:
    """The parser; with ``argv`` naming its command (see :func:`named_command`), one
    that registers only that command (what it parses is the same)."""
    from .. import __version__
    from .common import PROG, OneLineParser

    parser = OneLineParser(prog=PROG, description="Dot3 and emboss bump mapping on a live torus.",
                           epilog=f"`{PROG} help COMMAND` is `{PROG} COMMAND --help`.")
    parser.add_argument("-V", "--version", action="version", version=f"bumpdemo {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=OneLineParser)
    only = named_command(argv) if argv is not None else None
    for name in SUBCOMMANDS if only is None else (only,):
        _named(name, SUBCOMMANDS[name], "add_parser")(sub)
        handler(name)  # a table line without its handler fails here, not when run
    return parser


def run() -> NoReturn:
    """The ``bumpdemo`` console script and ``python -m bumpdemo``: :func:`main`, then a
    quick exit.

    Its first line holds :data:`HELD_SIGNALS` (blocks them: the kernel keeps one that
    comes pending); the modules the command needs are imported then, and
    :func:`.common.guarded` lets the signals in once it can end the command with one
    line. After main they are held again, so nothing can interrupt the exit.

    When main returns, every file it wrote is closed and renamed into place and stdout
    is flushed; what is left is Python's teardown of ~250 modules and the GL driver's
    (llvmpipe joins its rasteriser threads and frees its JIT): 35-70 ms, a tenth of a
    shot. So the streams are flushed once more and the process ends with ``os._exit``.
    An exception main lets out (a bug) still ends the normal way, with its traceback.
    """
    hold = getattr(_signal, "pthread_sigmask", None)  # not on Windows
    if hold is not None:
        hold(_signal.SIG_BLOCK, HELD_SIGNALS)
    _import_command(sys.argv[1:])
    code = main()
    for stream in (sys.stdout, sys.stderr):
        try:
            if stream is not None:
                stream.flush()
        except (OSError, ValueError):
            from ..files.outputs import EXIT_CLOSED_PIPE

            code = code or EXIT_CLOSED_PIPE
    os._exit(code)


def _import_command(argv: Sequence[str]) -> None:
    """Import what :func:`main` runs for ``argv`` (the boundary and, when the first word
    names it, the command's module; with no words, plain ``bumpdemo``'s) while the
    signals are held. An import that fails is left for main to meet again inside the
    boundary (or as the bug it is)."""
    import importlib

    from . import common  # noqa: F401 - the boundary, and what every command shares

    name = named_command(argv[1:2] if argv[:1] == ["help"] else argv)
    spec = SUBCOMMANDS[name] if name is not None else None if argv else NO_COMMAND
    if spec is not None:
        try:
            importlib.import_module(spec.partition(":")[0])
        except Exception:  # noqa: BLE001, S110 - main imports it again, and reports it
            pass


def main(argv: Sequence[str] | None = None) -> int:
    """The command line, in-process: the exit status of the command ``argv`` (default
    ``sys.argv[1:]``) names. :func:`run` is the process around it."""
    from ..errors import did_you_mean
    from ..files.cache import disable_cache
    from ..files.outputs import protect_std_fds
    from ..gl.context import CONTEXT_LISTENERS, describe_context
    from .common import PROG, OneLineParser, guarded, tell

    protect_std_fds()  # no file of ours may become fd 1 when stdout was closed
    # (not list(...): importing the submodule bumpdemo.cli.list binds `list` here)
    words = [*(sys.argv[1:] if argv is None else argv)]

    def command() -> int | None:  # parsing too: it may read stdin, and be interrupted
        nonlocal words
        words = help_words(words)
        if words and not words[0].startswith("-") and words[0] not in SUBCOMMANDS:
            OneLineParser(prog=PROG).error(
                f"unknown command {words[0]!r}{did_you_mean(words[0], SUBCOMMANDS)}; the "
                f"commands are {', '.join(SUBCOMMANDS)}")
        args = build_parser(words).parse_args(words)
        if getattr(args, "no_cache", False):
            disable_cache()
        args.build_parser = build_parser  # the whole parser, for `completion`
        run_command = handler(args.command)
        if not getattr(args, "verbose", False):
            return run_command(args)

        def report(ctx: object) -> None:  # -v: which backend and renderer were picked
            tell(f"{PROG}: {describe_context(ctx)}")

        CONTEXT_LISTENERS.append(report)
        try:
            return run_command(args)
        finally:
            CONTEXT_LISTENERS.remove(report)

    return guarded(command)
