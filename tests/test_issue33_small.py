"""Issue 33's smaller things: ``help`` and ``-V``, ``view --backend``/``-v``, Enter's
shortest light values, README's exponent, the viewer's keys in ``list`` order and
``tools/bootstrap.sh --no-system``."""

from __future__ import annotations

from pathlib import Path

import pytest

from bumpdemo import __version__, cli
from tests.helpers import ViewerProcess, assert_one_line_error
from tests.helpers import run_bumpdemo as run_cli


def test_help_is_the_top_level_help() -> None:
    proc, expected = run_cli("help"), run_cli("--help")
    assert proc.returncode == 0 and proc.stdout == expected.stdout
    assert "help COMMAND" in proc.stdout


@pytest.mark.parametrize("name", ["shot", "view", "cache"])
def test_help_command_is_the_command_help(name: str) -> None:
    proc, expected = run_cli("help", name), run_cli(name, "--help")
    assert proc.returncode == 0 and proc.stdout == expected.stdout
    assert proc.stdout.startswith(f"usage: bumpdemo {name}")


def test_help_of_an_unknown_command_is_one_line() -> None:
    assert_one_line_error(run_cli("help", "shoot"), "did you mean 'shot'?")
    assert_one_line_error(run_cli("help", "shot", "view"), "at most one command")


def test_help_is_not_a_command_of_the_table() -> None:
    assert "help" not in cli.SUBCOMMANDS  # README's list and --help stay the table's


@pytest.mark.parametrize("flag", ["-V", "--version"])
def test_version(flag: str) -> None:
    proc = run_cli(flag)
    assert proc.returncode == 0 and proc.stdout == f"bumpdemo {__version__}\n"


# ---- view --backend and -v, like every other rendering command ----
def test_view_takes_backend_and_verbose() -> None:
    args = cli.build_parser(["view"]).parse_args(["view", "--backend", "glfw", "-v"])
    assert (args.backend, args.verbose) == ("glfw", True)
    args = cli.build_parser(["view"]).parse_args(["view"])
    assert (args.backend, args.verbose) == ("auto", False)


@pytest.mark.parametrize("backend", ["egl", "osmesa", "native"])
def test_view_refuses_a_headless_backend_in_one_line(backend: str) -> None:
    assert_one_line_error(run_cli("view", "--backend", backend),
                          f"`bumpdemo shot --backend {backend}`")


def test_view_verbose_names_the_window_context(display: str, tmp_path: Path) -> None:
    viewer = ViewerProcess(display, tmp_path, "--size", "64x48", "--paused", "-v",
                           "--backend", "glfw")
    try:
        viewer.quit()
        code, _out, err = viewer.finish()
    finally:
        viewer.kill()
    assert code == 0, err
    said = [line for line in err.splitlines() if line.startswith("bumpdemo: backend ")]
    assert len(said) == 1 and "renderer" in said[0] and "OpenGL" in said[0], err
