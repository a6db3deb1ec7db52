"""``bumpdemo completion SHELL``: the scripts are generated from the parser, the bash one
is valid bash and completes subcommands, options and technique names in a real bash
(driven through COMP_WORDS, as bash's completion calls it)."""

from __future__ import annotations

import shutil
import subprocess

import pytest

from bumpdemo.cli import SUBCOMMANDS, build_parser
from bumpdemo.cli.completion import bash_script, fish_script, zsh_script
from bumpdemo.cli.turntable import ORBITS
from bumpdemo.techniques import technique_names

pytestmark = pytest.mark.skipif(shutil.which("bash") is None, reason="needs bash")


@pytest.fixture(scope="module")
def script(tmp_path_factory: pytest.TempPathFactory) -> str:
    path = tmp_path_factory.mktemp("completion") / "bumpdemo.bash"
    path.write_text(bash_script(build_parser()), encoding="utf-8")
    return str(path)


def complete(script: str, *words: str) -> list[str]:
    """What bash's completion offers for the command line ``words`` (the last is the
    word being completed)."""
    line = " ".join(f"'{w}'" for w in words)
    program = (f'source "$1"; COMP_WORDS=({line}); COMP_CWORD={len(words) - 1}; '
               '_bumpdemo; printf "%s\\n" "${COMPREPLY[@]}"')
    proc = subprocess.run(["bash", "-c", program, "bash", script], capture_output=True,
                          text=True, timeout=30)
    assert proc.returncode == 0 and proc.stderr == "", proc.stderr
    return [w for w in proc.stdout.splitlines() if w]


def test_the_bash_script_is_valid_bash(script):
    proc = subprocess.run(["bash", "-n", script], capture_output=True, text=True, timeout=30)
    assert proc.returncode == 0, proc.stderr


def test_bash_completes_subcommands_options_and_techniques(script):
    assert complete(script, "bumpdemo", "") == [*SUBCOMMANDS, "--help", "--version"]
    assert complete(script, "bumpdemo", "sh") == ["shot"]
    assert complete(script, "bumpdemo", "turn") == ["turntable"]
    assert complete(script, "bumpdemo", "shot", "-t", "") == [*technique_names(), "all"]
    assert complete(script, "bumpdemo", "shot", "--technique", "e") == ["emboss", "embm"]
    assert complete(script, "bumpdemo", "view", "-t", "d") == ["dot3"]  # no "all" there
    assert complete(script, "bumpdemo", "turntable", "--orbit", "") == list(ORBITS)
    assert {"--out", "--orbit"} <= set(complete(script, "bumpdemo", "turntable", "--o"))
    assert complete(script, "bumpdemo", "cache", "") == ["info", "clear"]
    assert complete(script, "bumpdemo", "completion", "") == ["bash", "zsh", "fish"]
    assert complete(script, "bumpdemo", "shot", "--heightfield", "ri") == ["rivets"]


def test_zsh_and_fish_scripts_cover_every_command():
    parser = build_parser()
    zsh, fish = zsh_script(parser), fish_script(parser)
    assert zsh.startswith("#compdef bumpdemo") and "bashcompinit" in zsh
    for name in SUBCOMMANDS:
        assert f"-n __fish_use_subcommand -a {name} " in fish
    assert "-s t -l technique -r -a 'wireframe" in fish
    if shutil.which("fish"):
        proc = subprocess.run(["fish", "--no-execute", "-c", fish], capture_output=True,
                              text=True, timeout=30)
        assert proc.returncode == 0, proc.stderr


def test_bash_completes_field_names_after_set_and_examples_after_combiners(script):
    """--set completes FIELD= (not file names), combiners its shipped examples too."""
    assert complete(script, "bumpdemo", "shot", "--set", "shin") == ["shininess="]
    assert complete(script, "bumpdemo", "turntable", "--set", "cube_s") == ["cube_size="]
    assert "dot3.rc" in complete(script, "bumpdemo", "combiners", "dot3.")
