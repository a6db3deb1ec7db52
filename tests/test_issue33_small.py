"""Issue 33's smaller things: ``help`` and ``-V``, ``view --backend``/``-v``, Enter's
shortest light values, README's exponent, the viewer's keys in ``list`` order and
``tools/bootstrap.sh --no-system``."""

from __future__ import annotations

import pytest

from bumpdemo import __version__, cli
from tests.helpers import assert_one_line_error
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
