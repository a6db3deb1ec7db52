"""A process forked by the test zygote (tests/zygote.py) is the process a new
interpreter gives: the same state as ``python -m MODULE`` sees it (tests/zygote_probe.py
prints it), the same exit status, the same streams."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest

from tests import zygote

ROOT = Path(__file__).resolve().parents[1]
PROBE = [sys.executable, "-m", "tests.zygote_probe"]
# The probe reads /proc; the zygote needs AF_UNIX SOCK_SEQPACKET (elsewhere every run is a
# real process, and there is nothing to compare).
pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="Linux only")


def both(*args: str, **kw: object) -> tuple[subprocess.CompletedProcess,
                                              subprocess.CompletedProcess]:
    """The probe run fresh and from the zygote, with the same arguments."""
    env = dict(os.environ, ZYGOTE_PROBE="yes")
    runs = [zygote.run([*PROBE, *args], env=env, cwd=ROOT / "tests", timeout=60,
                       fresh=fresh, **kw) for fresh in (True, False)]
    return runs[0], runs[1]


def state(proc: subprocess.CompletedProcess) -> dict[str, object]:
    err = proc.stderr if isinstance(proc.stderr, str) else proc.stderr.decode()
    return json.loads(err.splitlines()[0])


def test_the_probe_runs_in_the_zygote():
    proc = zygote.popen([*PROBE], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    proc.communicate(timeout=60)
    assert isinstance(proc, zygote.ZygotePopen) and proc.returncode == 0


@pytest.mark.parametrize("how", ["return", "print", "exit", "message", "raise",
                                 "interrupt"])
def test_state_streams_and_status_are_a_new_interpreter_s(how):
    fresh, forked = both(how, capture_output=True, text=True)
    assert state(forked) == state(fresh)
    assert (forked.returncode, forked.stdout) == (fresh.returncode, fresh.stdout)
    assert forked.stderr.splitlines()[1:] == fresh.stderr.splitlines()[1:]


@pytest.mark.parametrize("where", ["devnull", "full", "closed", "tty", "pipe-in"])
def test_odd_descriptors_are_seen_as_in_a_new_interpreter(where, tmp_path):
    import pty

    kw: dict[str, object] = {"stderr": subprocess.PIPE}
    opened: list[int] = []
    if where == "devnull":
        kw.update(stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL)
    elif where == "full":
        kw["stdout"] = os.open("/dev/full", os.O_WRONLY)
        opened.append(kw["stdout"])  # type: ignore[arg-type]
    elif where == "closed":
        kw.update(closed=(0, 1))
    elif where == "tty":
        parent, child = pty.openpty()
        kw.update(stdin=child, stdout=child)
        opened += [parent, child]
    else:
        kw.update(input=b"some input", stdout=subprocess.PIPE)
    try:
        # (nobody reads the terminal: a long print would fill it and wait)
        fresh, forked = both("return" if where == "tty" else "print", **kw)
    finally:
        for fd in opened:
            os.close(fd)
    assert state(forked) == state(fresh)
    assert forked.returncode == fresh.returncode


def test_signals_end_it_as_they_end_a_new_interpreter():
    for sig in (signal.SIGTERM, signal.SIGINT, signal.SIGKILL):
        codes = []
        for fresh in (True, False):
            proc = zygote.popen([*PROBE, "wait"], stdin=subprocess.PIPE,
                                stderr=subprocess.PIPE, fresh=fresh)
            assert proc.stderr is not None
            proc.stderr.readline()  # it has started
            proc.send_signal(sig)
            proc.communicate(timeout=60)
            codes.append(proc.returncode)
        assert codes[0] == codes[1], (sig, codes)


def test_a_changed_start_up_variable_gets_a_new_interpreter():
    odd = dict(os.environ, PYTHONIOENCODING="latin-1")
    proc = zygote.popen([*PROBE], env=odd, stdout=subprocess.DEVNULL,
                        stderr=subprocess.PIPE)
    proc.communicate(timeout=60)
    assert not isinstance(proc, zygote.ZygotePopen)
    with zygote.popen([sys.executable, "-c", "pass"]) as p:
        assert not isinstance(p, zygote.ZygotePopen)


def test_a_dead_zygote_gives_a_real_process_then_a_new_zygote():
    dead = zygote._ZYGOTE.proc
    assert dead is not None
    dead.kill()
    dead.wait()
    runs = [zygote.run([*PROBE, "print"], capture_output=True, timeout=60) for _ in range(2)]
    assert [r.returncode for r in runs] == [0, 0]
    assert all(r.stdout == b"x" * 10000 + b"\n" for r in runs)
    assert zygote._ZYGOTE.proc is not dead and zygote._ZYGOTE.proc.poll() is None
    with zygote.popen([*PROBE], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL) as p:
        assert isinstance(p, zygote.ZygotePopen)
