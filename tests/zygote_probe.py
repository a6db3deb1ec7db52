"""The probe of tests/test_zygote.py: run as ``python -m tests.zygote_probe HOW``, it
prints (to stderr, as JSON) what a command could observe of the process it runs in,
then ends as HOW says. It imports nothing heavy, so that a new interpreter running it
costs little more than its start-up."""

from __future__ import annotations

import json
import os
import signal
import sys
from pathlib import Path


def _stream(stream: object) -> object:
    if stream is None:
        return None
    return {name: repr(getattr(stream, name, None)) for name in (
        "encoding", "errors", "line_buffering", "write_through", "mode", "newlines")} | {
        "buffer": type(getattr(stream, "buffer", None)).__name__,
        "tty": stream.isatty(), "fd": stream.fileno()}  # type: ignore[attr-defined]


def probe_state() -> dict[str, object]:
    """What a command could observe of the process it runs in."""
    fds = sorted(int(fd) for fd in os.listdir("/proc/self/fd"))
    return {
        "argv": sys.argv[1:], "argv0": Path(sys.argv[0]).name, "path0": sys.path[0],
        "cwd": os.getcwd(), "name": __name__, "variable": os.environ.get("ZYGOTE_PROBE"),
        "stdin": _stream(sys.stdin), "stdout": _stream(sys.stdout),
        "stderr": _stream(sys.stderr), "dunder": sys.__stdout__ is sys.stdout,
        "signals": {s.name: repr(signal.getsignal(s)) for s in signal.valid_signals()
                    if isinstance(s, signal.Signals)},
        "mask": sorted(signal.pthread_sigmask(signal.SIG_BLOCK, [])),
        "fds": fds[:3] + [fd for fd in fds[3:] if os.path.exists(f"/proc/self/fd/{fd}")],
        "pgrp_is_parent's": os.getpgrp() == os.getpgid(os.getppid()),
        "umask": os.umask(0o22),
        # a GL driver loaded before the fork would be the zygote's, set up for its
        # environment (the children get none loaded, like a new interpreter)
        "gl_driver_loaded": any(name in Path("/proc/self/maps").read_text() for name in
                                ("libEGL", "libGL", "libgallium", "swrast", "libOSMesa")),
    }


def _probe() -> None:
    state = json.dumps(probe_state())
    print(state, file=sys.stderr, flush=True)
    how = sys.argv[1] if len(sys.argv) > 1 else "return"
    if how == "print":
        print("x" * 10000)
    elif how == "exit":
        sys.exit(3)
    elif how == "message":
        sys.exit("a message")
    elif how == "raise":
        raise ValueError("boom")
    elif how == "interrupt":
        raise KeyboardInterrupt
    elif how == "wait":
        sys.stdin.read()


if __name__ == "__main__":
    _probe()
