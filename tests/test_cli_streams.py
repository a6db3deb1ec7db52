"""Text on stdout keeps the promise, run as a new user runs bumpdemo: a real process,
real pipes and special files (docs/cli.md, "Streams")."""

# | case                                   | expected                                   |
# |----------------------------------------|--------------------------------------------|
# | the reader closed the pipe (``| head``) | quiet: status 141, nothing on stderr       |
# | ``| head -1`` in a shell, repeatedly    | never a traceback; status 0 or 141         |
# | stdout is /dev/full                    | one line ``stdout: cannot write``, 2       |
# | stdout closed (``>&-``)                | one line ``stdout is closed``, 2           |
# | stderr is /dev/full (progress, notes)  | the command still succeeds                 |
#
# Each command that writes text is one parameter: help (top level and a subcommand),
# ``list``, ``combiners --print c``, ``compare`` (``--json``), ``cache info``,
# ``completion bash``.

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from tests.helpers import run_process

ROOT = Path(__file__).resolve().parents[1]
CLOSED_PIPE = 141  # 128 + SIGPIPE, bumpdemo.files.outputs.EXIT_CLOSED_PIPE


@pytest.fixture(scope="module")
def pictures(tmp_path_factory: pytest.TempPathFactory) -> tuple[str, str]:
    folder = tmp_path_factory.mktemp("pictures")
    paths = []
    for name in ("a.png", "b.png"):
        Image.fromarray(np.full((8, 8, 3), 90, np.uint8)).save(folder / name)
        paths.append(str(folder / name))
    return paths[0], paths[1]


def text_commands(pictures: tuple[str, str]) -> dict[str, list[str]]:
    return {
        "help": ["--help"],
        "shot-help": ["shot", "--help"],
        "list": ["list"],
        "combiners-print": ["combiners", "dot3.rc", "--print", "c"],
        "compare-json": ["compare", *pictures, "--json"],
        "cache-info": ["cache", "info"],
        "completion": ["completion", "bash"],
    }


COMMANDS = ["help", "shot-help", "list", "combiners-print", "compare-json", "cache-info",
            "completion"]


def env(tmp: Path) -> dict[str, str]:
    e = dict(os.environ, PYTHONPATH=str(ROOT), BUMPDEMO_CACHE_DIR=str(tmp / "cache"))
    e.pop("DISPLAY", None)
    return e


def bumpdemo(args: list[str], tmp: Path, **kw: object) -> subprocess.CompletedProcess[bytes]:
    kw.setdefault("stderr", subprocess.PIPE)
    return run_process([sys.executable, "-m", "bumpdemo", *args], env=env(tmp), cwd=tmp,
                       timeout=120, **kw)


def one_error_line(proc: subprocess.CompletedProcess[bytes], needle: str) -> None:
    err = proc.stderr.decode()
    assert proc.returncode == 2, (proc.returncode, err)
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err, err
    assert lines[0].startswith("bumpdemo: error: ") and needle in lines[0], lines[0]


@pytest.mark.parametrize("command", COMMANDS)
def test_a_closed_pipe_is_a_quiet_exit(command, pictures, tmp_path):
    read, write = os.pipe()
    os.close(read)  # the reader is gone before the first byte: EPIPE, every time
    try:
        proc = bumpdemo(text_commands(pictures)[command], tmp_path, stdout=write)
    finally:
        os.close(write)
    assert proc.returncode == CLOSED_PIPE and proc.stderr == b"", proc.stderr.decode()


@pytest.mark.parametrize("command", COMMANDS)
def test_a_full_stdout_is_one_line(command, pictures, tmp_path):
    with open("/dev/full", "wb") as full:
        proc = bumpdemo(text_commands(pictures)[command], tmp_path, stdout=full)
    one_error_line(proc, "stdout: cannot write (No space left on device)")


@pytest.mark.parametrize("command", COMMANDS)
def test_a_closed_stdout_is_one_line(command, pictures, tmp_path):
    proc = bumpdemo(text_commands(pictures)[command], tmp_path, closed=(1,))
    one_error_line(proc, "stdout is closed")


@pytest.mark.parametrize("pipeline", ["list | head -1", "list | head -0",
                                      "combiners dot3.rc --print c | head -3"])
def test_head_in_a_shell_never_shows_a_traceback(pipeline, tmp_path):
    command, _, head = pipeline.partition(" | ")
    script = (f"set -o pipefail; for i in 1 2; do {sys.executable} -m bumpdemo {command} "
              f"| {head} > /dev/null; echo $?; done")
    proc = subprocess.run(["bash", "-c", script], env=env(tmp_path), cwd=tmp_path,
                          capture_output=True, text=True, timeout=120)
    assert proc.stderr == "", proc.stderr  # no traceback, no message
    assert set(proc.stdout.split()) <= {"0", str(CLOSED_PIPE)}, proc.stdout


def test_a_full_stderr_does_not_stop_the_progress_or_the_notes(tmp_path):
    with open("/dev/full", "wb") as full:
        proc = bumpdemo(["turntable", "-s", "16", "--frames", "2", "--fps", "100", "-o",
                         "t.gif"], tmp_path, stdout=subprocess.PIPE, stderr=full)
    assert proc.returncode == 0
    assert proc.stdout.decode().strip() == "t.gif"
    assert Image.open(tmp_path / "t.gif").n_frames == 2
