"""Start-up: a command imports only what it needs, and the lazily built parser reads
and parses exactly as the whole one (issue 23)."""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
from pathlib import Path

import pytest

from bumpdemo import cli

ROOT = Path(__file__).resolve().parents[1]


def subparsers(parser: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    action = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return dict(action.choices)


def test_every_command_is_in_the_table_and_its_module_registers_it():
    whole = subparsers(cli.build_parser())
    assert list(whole) == list(cli.SUBCOMMANDS)


@pytest.mark.parametrize("name", list(cli.SUBCOMMANDS))
def test_a_command_alone_has_the_same_help_as_in_the_whole_parser(name):
    whole = subparsers(cli.build_parser())[name]
    alone = subparsers(cli.build_parser([name, "--help"]))
    assert list(alone) == [name]
    assert alone[name].format_help() == whole.format_help()
    assert alone[name].format_usage() == whole.format_usage()


@pytest.mark.parametrize("argv", [[], ["--help"], ["-h", "shot"], ["--version"], ["bogus"],
                                  ["--no-such-option", "shot"]])
def test_command_lines_without_a_known_first_word_get_the_whole_parser(argv):
    assert cli.named_command(argv) is None
    assert list(subparsers(cli.build_parser(argv))) == list(cli.SUBCOMMANDS)


def modules_after(code: str, **env_vars: str) -> set[str]:
    env = dict(os.environ, PYTHONPATH=str(ROOT), **env_vars)
    code += "\nimport sys; print(' '.join(sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env=env, timeout=120, check=True)
    return set(out.stdout.split())


def test_shot_imports_neither_other_commands_nor_the_report_nor_the_c_reader(renderer,
                                                                                tmp_path):
    out = tmp_path / "s.png"
    mods = modules_after("from bumpdemo.cli import main; main(['shot', '--technique', "
                         f"'dot3', '--size', '16x16', '--out', {str(out)!r}])")
    assert out.exists() and "bumpdemo.cli.shot" in mods
    unwanted = {"bumpdemo.cli.report", "bumpdemo.cli.combiners", "bumpdemo.cli.turntable",
                "bumpdemo.cli.view", "bumpdemo.cli.normalmap", "bumpdemo.cli.list",
                "bumpdemo.report.measure", "bumpdemo.readers", "glfw",
                # needed by C or RC1.0 text only
                "numpy.typing",
                # Pillow's plugins beyond the five its preinit() loads (a .png output)
                "PIL.PdfImagePlugin", "PIL.TiffImagePlugin", "PIL.WebPImagePlugin"}
    assert not unwanted & mods, sorted(unwanted & mods)


def test_dot3_shots_compile_their_passes_in_process(renderer, tmp_path):
    """dot3's passes are compiled in the process that draws them (never read from disk:
    techniques/dot3/recipes.py), so every dot3 shot imports the combiner compiler, and
    two shots draw the same picture."""
    cache = {"BUMPDEMO_CACHE_DIR": str(tmp_path / "cache")}
    compiler = {"bumpdemo.techniques.dot3.program", "bumpdemo.combiners.builder",
                "bumpdemo.combiners.records", "bumpdemo.combiners.glsl",
                "bumpdemo.combiners.config", "bumpdemo.combiners.dataflow"}
    shots = []
    for run in ("first", "second"):
        shots.append(tmp_path / f"{run}.png")
        mods = modules_after("from bumpdemo.cli import main; main(['shot', '--technique', "
                             f"'dot3', '--size', '16x16', '--out', {str(shots[-1])!r}])",
                             **cache)
        assert compiler <= mods, (run, compiler - mods)
    assert shots[0].read_bytes() == shots[1].read_bytes()


def test_a_scene_file_is_read_with_the_toml_reader(renderer, tmp_path):
    scene = tmp_path / "s.toml"
    scene.write_text("light = [1.0, 2.0, 3.0]\n")
    out = tmp_path / "s.png"
    mods = modules_after("from bumpdemo.cli import main; main(['shot', '--technique', "
                         f"'dot3', '--size', '8x8', '--scene', {str(scene)!r}, '--out', "
                         f"{str(out)!r}])")
    assert out.exists() and ("tomllib" in mods or "tomli" in mods)


def test_the_common_extensions_name_the_formats_the_full_plugin_registry_names():
    # image_format() looks these up after Image.preinit() only; Image.init() must agree.
    code = ("from PIL import Image\n"
            "Image.preinit(); pre = dict(Image.EXTENSION)\n"
            "save, save_all = set(Image.SAVE), set(Image.SAVE_ALL)\n"
            "full = Image.registered_extensions()\n"
            "assert pre and all(full[e] == f for e, f in pre.items()), pre\n"
            "assert all((f in save) == (f in Image.SAVE) and (f in save_all) == "
            "(f in Image.SAVE_ALL) for f in pre.values())\n"
            "from bumpdemo.files.outputs import image_format\n"
            "assert [image_format(f'x{e}') for e in ('.png', '.jpg', '.webp', '.tif')] == "
            "['PNG', 'JPEG', 'WEBP', 'TIFF']\n"
            "assert image_format('x.gif', frames=True) == 'GIF'\n")
    subprocess.run([sys.executable, "-c", code], check=True, timeout=60)


def test_top_level_help_is_unchanged_by_the_lazy_table(capsys):
    with pytest.raises(SystemExit):
        cli.main(["--help"])
    text = capsys.readouterr().out
    for name in cli.SUBCOMMANDS:
        assert f"    {name}" in text


def test_the_combiner_package_binds_its_functions_and_imports_no_reader():
    code = ("import sys, bumpdemo.combiners as c\n"
            "from bumpdemo.combiners.c_printer import c_source\n"
            "from bumpdemo.combiners.rc_printer import rc_source\n"
            "assert c.c_source is c_source and c.rc_source is rc_source  # the functions\n"
            "from bumpdemo.combiners import *\n"
            "assert 'bumpdemo.readers' not in sys.modules\n")
    subprocess.run([sys.executable, "-c", code], check=True, timeout=60)


def test_the_quick_exit_loses_no_output_and_keeps_the_status(renderer, tmp_path):
    """The process ends with os._exit after main (bumpdemo.cli.run): a picture on a
    pipe, a long text on a pipe and an error's status and line arrive whole."""
    from tests.helpers import run_bumpdemo, run_bumpdemo_process

    args = ["--technique", "dot3", "--size", "96x80", "--set", "light=1,2,3"]
    piped = run_bumpdemo_process("shot", *args, "--out", "-", text=False)
    assert piped.returncode == 0 and piped.stderr == b""
    (tmp_path / "f.png").write_bytes(b"")
    assert run_bumpdemo("shot", *args, "--out", tmp_path / "f.png").returncode == 0
    assert piped.stdout == (tmp_path / "f.png").read_bytes()
    long = run_bumpdemo_process("completion", "bash")
    assert long.returncode == 0 and long.stdout == run_bumpdemo("completion", "bash").stdout
    assert len(long.stdout) > 4096  # more than one pipe write's worth
    bad = run_bumpdemo_process("shot", "--size", "0x0")
    assert bad.returncode == 2 and len(bad.stderr.strip().splitlines()) == 1


def test_each_common_format_is_encoded_as_itself():
    """encode_image names the buffer after the format's extension so that Pillow loads
    that plugin alone: every common format must come out as that format."""
    import io

    import numpy as np
    from PIL import Image

    from bumpdemo.files.outputs import COMMON_FORMATS, encode_image, image_format

    picture = np.arange(8 * 6 * 3, dtype=np.uint8).reshape(6, 8, 3)
    for fmt, (ext, _, more) in COMMON_FORMATS.items():
        assert all(image_format(f"x{e}") == fmt for e in (ext, *more)), fmt
        with Image.open(io.BytesIO(encode_image(picture, fmt))) as img:
            assert img.format == fmt and img.size == (8, 6), fmt
