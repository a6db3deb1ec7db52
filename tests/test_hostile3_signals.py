"""Issue 32, signals: Ctrl-C at any moment of a command ends it with one line and exit
130 (or silently, or in Python's own words, within the interpreter's start-up), and
``report`` refuses frames it cannot measure. A few seeded moments here;
``tools/sigint_soak.py`` runs the long count."""

from __future__ import annotations

import importlib.util
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from tests.helpers import bumpdemo_main as main  # in-process: (status, stdout, stderr)

ROOT = Path(__file__).resolve().parents[1]
_spec = importlib.util.spec_from_file_location("sigint_soak", ROOT / "tools" / "sigint_soak.py")
soak = sys.modules.setdefault("sigint_soak", importlib.util.module_from_spec(_spec))
_spec.loader.exec_module(soak)  # type: ignore[union-attr]

#: What the promise allows (everything but BROKEN).
KEPT = set(soak.KINDS) - {soak.BROKEN}


def _check(command: str, moments: list[tuple[float, float | None]]) -> None:
    for delay, _ in moments:
        outcome = soak.one_run(command, delay, sys.executable, timeout=60)
        assert outcome.kind in KEPT, (f"SIGINT {delay * 1e3:.0f} ms into {command}: exit "
                                      f"{outcome.returncode}\n{outcome.stderr[-3000:]}")


def test_ctrl_c_in_the_first_half_second_of_shot_all_is_one_line():
    """The reproducer: 8-80 ms (and up to the first picture) was a KeyboardInterrupt
    traceback from inside NumPy's, Pillow's or moderngl's imports (or exit 1 with an
    ImportError NumPy made of it). Now the signals wait from the entry point's first
    line until the command can take them."""
    _check("shot", soak.delays(3, 32, 0.5, 0.08))


def test_ctrl_c_of_report_quick_in_its_imports_and_as_measuring_starts():
    """The report: once in its imports, once about 1.1 s in (the SIGSEGV of the issue:
    the GL programs compile then; see the next test). No process of its group is left
    (``soak.one_run`` checks)."""
    _check("report", [*soak.delays(1, 33, 0.25, 0.06), (1.1, None)])


def test_a_signal_while_moderngl_calls_back_into_python_waits_for_it_to_return(tmp_path):
    """The SIGSEGV's cause, made certain: moderngl's C ``Context.program`` calls
    ``_moderngl.make_uniform`` for each uniform and stores the result unchecked; a
    KeyboardInterrupt raised in there was a NULL stored, a segmentation fault. The
    signal now raises once moderngl has returned: one line, 130."""
    out = tmp_path / "s.png"
    script = f"""
import os, signal, sys
sys.argv = ["bumpdemo", "shot", "-t", "dot3", "-s", "32x32", "-o", {str(out)!r}]
import _moderngl
real, fired = _moderngl.make_uniform, []
def make_uniform(*args):
    if not fired:
        fired.append(1)
        os.kill(os.getpid(), signal.SIGINT)  # Python runs its handler at the next line
    return real(*args)
_moderngl.make_uniform = make_uniform
from bumpdemo.cli import run
run()
"""
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                          timeout=60, cwd=tmp_path, env=dict(os.environ, PYTHONPATH=str(ROOT)))
    assert (proc.returncode, proc.stderr) == (130, "bumpdemo: interrupted\n")
    assert not out.exists()


def _reading_stdin(pid: int) -> bool:
    """Whether process ``pid`` waits in read(0, ...) (Linux's /proc/PID/syscall)."""
    try:
        return Path(f"/proc/{pid}/syscall").read_text().startswith("0 0x0 ")
    except OSError:
        pytest.skip("no /proc/PID/syscall here")


@pytest.mark.parametrize("sig, ignored, expected", [
    (signal.SIGHUP, True, (0, "")),  # the variant: under nohup, a hang-up is ignored
    (signal.SIGINT, False, (130, "bumpdemo: interrupted\n")),  # waiting for stdin
])
def test_a_signal_while_the_scene_is_read_from_stdin(tmp_path, sig, ignored, expected):
    """Under ``nohup`` (SIGHUP ignored) a hang-up must not end the command; it did
    ("terminated (signal 1)", 129: the boundary took SIGHUP whatever its disposition).
    And Ctrl-C still stops a command that waits for its stdin."""
    out = tmp_path / "s.png"

    def ignore_hangups() -> None:
        if ignored:
            signal.signal(sig, signal.SIG_IGN)

    proc = subprocess.Popen([sys.executable, "-m", "bumpdemo", "shot", "-t", "dot3",
                             "-s", "32x32", "--scene", "-", "-o", str(out)], cwd=tmp_path,
                            env=dict(os.environ, PYTHONPATH=str(ROOT)),
                            stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, preexec_fn=ignore_hangups)
    try:
        deadline = time.monotonic() + 60
        while not _reading_stdin(proc.pid):
            assert proc.poll() is None and time.monotonic() < deadline
            time.sleep(0.01)
        proc.send_signal(sig)
        time.sleep(0.1)
        _, err = proc.communicate("", timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert (proc.returncode, err) == expected
    assert out.exists() == (expected[0] == 0)


def test_the_api_keeps_pythons_ctrl_c():
    """``import bumpdemo`` (and its command-line package) changes no signal handling:
    Ctrl-C in an API user's REPL stays Python's KeyboardInterrupt."""
    code = ("import signal, bumpdemo, bumpdemo.cli; bumpdemo.Scene(); "
            "assert signal.getsignal(signal.SIGINT) is signal.default_int_handler; "
            "assert not signal.pthread_sigmask(signal.SIG_BLOCK, [])")
    subprocess.run([sys.executable, "-c", code], check=True, timeout=60,
                   env=dict(os.environ, PYTHONPATH=str(ROOT)))


@pytest.mark.parametrize("size", ["1x1", "400x1", "7x7", "15x400"])
def test_report_refuses_frames_it_cannot_measure(capsys, tmp_path, size):
    """``report --quick --size 1x1`` printed ~85 lines of matplotlib warnings, then a
    ZeroDivisionError (400x1 too: the torus covers no pixel); 7x7 ran, to say nothing.
    Now one line naming the smallest size."""
    code, _, err = main(capsys, "report", "--quick", "--size", size, "--out",
                        str(tmp_path / "r"))
    assert code == 2
    assert err.count("\n") == 1 and "at least 16x16" in err and size in err, err
    assert not (tmp_path / "r").exists()
