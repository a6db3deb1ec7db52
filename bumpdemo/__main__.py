"""``python -m bumpdemo`` — the same as the ``bumpdemo`` command."""

# First, before anything else is imported: Ctrl-C, SIGTERM and SIGHUP wait (blocked)
# until the command can end on them with one line (bumpdemo.cli.run holds them too).
import _signal

if hasattr(_signal, "pthread_sigmask"):  # not on Windows
    _signal.pthread_sigmask(_signal.SIG_BLOCK, {getattr(_signal, name) for name in (
        "SIGINT", "SIGTERM", "SIGHUP")})

from .cli import run  # noqa: E402 - after the signals are held

run()
