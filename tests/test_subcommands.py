"""The subcommand table, ``bumpdemo.cli.SUBCOMMANDS``: every line names a module with
``add_parser`` and its handler, and README.md and ``bumpdemo --help`` list exactly its
commands (``--help`` in its order). A step of the subcommand recipe left out fails here, by name."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from bumpdemo import cli

README = Path(__file__).resolve().parent.parent / "README.md"


@pytest.mark.parametrize("name", list(cli.SUBCOMMANDS))
def test_every_command_has_its_parser_and_its_handler(name: str) -> None:
    assert callable(cli.handler(name)), name
    parser = cli.build_parser([name])
    assert name in parser._subparsers._group_actions[0].choices  # type: ignore[union-attr]


@pytest.mark.parametrize(("spec", "says"), [
    ("bumpdemo.cli.list:nothing", "bumpdemo.cli.list has no def nothing(args) -> int"),
    ("bumpdemo.cli.scene_text_x:run", "No module named 'bumpdemo.cli.scene_text_x'"),
])
def test_a_line_without_its_handler_or_module_fails_when_its_parser_is_built(
        monkeypatch: pytest.MonkeyPatch, spec: str, says: str) -> None:
    monkeypatch.setitem(cli.SUBCOMMANDS, "flat", spec)
    with pytest.raises((cli.CommandTableError, ModuleNotFoundError), match=re.escape(says)):
        cli.build_parser(["flat"])
    with pytest.raises((cli.CommandTableError, ModuleNotFoundError)):  # never the viewer
        cli.main(["flat"])


def test_a_line_without_a_handler_fails_at_import(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(cli.SUBCOMMANDS, "flat", "bumpdemo.cli.flat")
    with pytest.raises(cli.CommandTableError, match=re.escape(
            "SUBCOMMANDS['flat'] = 'bumpdemo.cli.flat': it must be "
            "'bumpdemo.cli.<module>:<handler>'")):
        cli._check_table()


def readme_commands() -> list[str]:
    """The commands of README.md's command list (its "Command line" code block)."""
    text = README.read_text(encoding="utf-8")
    block = re.search(r"^## Command line\n+```text\n(.*?)^```", text, re.M | re.S)
    assert block, "README.md has no ```text block under '## Command line'"
    return list(dict.fromkeys(re.findall(r"^bumpdemo ([a-z]+)", block.group(1), re.M)))


def test_readme_lists_exactly_the_registered_commands() -> None:
    listed, registered = readme_commands(), list(cli.SUBCOMMANDS)
    missing = [n for n in registered if n not in listed]
    assert not missing, (f"README.md's command list (## Command line) has no line "
                         f"`bumpdemo {missing[0]} ...`, which bumpdemo.cli.SUBCOMMANDS "
                         "registers: add one")
    extra = [n for n in listed if n not in registered]
    assert not extra, (f"README.md's command list shows `bumpdemo {extra[0]}`, which "
                       "bumpdemo.cli.SUBCOMMANDS does not register")


def test_help_lists_exactly_the_registered_commands() -> None:
    text = cli.build_parser().format_help()
    shown = re.findall(r"^    ([a-z]+)(?: |$)", text, re.M)
    for name in cli.SUBCOMMANDS:
        assert name in shown, (f"`bumpdemo --help` does not list {name!r}: its add_parser "
                               "needs subparsers.add_parser(..., help='one line')")
    assert shown == list(cli.SUBCOMMANDS), shown


def test_list_needs_no_gl() -> None:
    """``bumpdemo list`` (who reads which field: the registry's switches) runs where no
    GL context can be made and glfw is unavailable."""
    import subprocess
    import sys

    code = ("import sys, moderngl; sys.modules['glfw'] = None\n"
            "def no_gl(*args, **kwargs): raise RuntimeError('no GL here')\n"
            "moderngl.create_context = moderngl.create_standalone_context = no_gl\n"
            "from bumpdemo.cli import main; sys.exit(main(['list', '--markdown']))")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=60)
    assert proc.returncode == 0, proc.stderr
    assert "| `bump_scale` |" in proc.stdout and "dot3, perpixel, reference" in proc.stdout
