"""Help for people: "did you mean" for typos, one error prefix naming the subcommand's
own ``--help``, values from the environment named as such, the short options, ``--size
N``, ``-v``, and plain ``bumpdemo`` without a display (docs/cli.md). In-process: the
command line's parsing and messages are the point here, not the process."""

from __future__ import annotations

import argparse

import numpy as np
import pytest
from PIL import Image

from bumpdemo.cli import build_parser, main
from bumpdemo.cli.common import SHORT_OPTIONS
from bumpdemo.files.outputs import encode_image
from tests.helpers import run_entry


def error_line(capsys, *argv: object) -> str:  # noqa: ANN001
    code, out, err = run_entry(main, capsys, *argv)
    lines = err.strip().splitlines()
    assert code == 2 and out == "" and len(lines) == 1, (code, err)
    assert lines[0].startswith("bumpdemo: error: "), lines[0]
    return lines[0]


@pytest.mark.parametrize(("argv", "suggestion", "see"), [
    (["shoot"], "did you mean 'shot'?", "bumpdemo --help"),
    (["turntabel"], "did you mean 'turntable'?", "bumpdemo --help"),
    (["combiner", "x"], "did you mean 'combiners'?", "bumpdemo --help"),
    (["shot", "--tecnique", "dot3", "-o", "x.png"], "'--technique'", "bumpdemo shot --help"),
    (["turntable", "--frmaes", "3", "-o", "x.gif"], "'--frames'", "bumpdemo turntable --help"),
    (["shot", "-t", "embos", "-o", "x.png"], "did you mean 'emboss' or 'embm'?",
     "bumpdemo shot --help"),
    (["view", "--technique", "dot4"], "did you mean 'dot3'?", "bumpdemo view --help"),
    (["shot", "--set", "shinyness=8", "-o", "x.png"], "did you mean 'shininess'?",
     "bumpdemo shot --help"),
    (["shot", "--heightfield", "brick", "-o", "x.png"], "did you mean 'bricks'?",
     "bumpdemo shot --help"),
    (["combiners", "dot3.rc", "--bind", "3=normalmp"], "did you mean 'normalmap'?",
     "bumpdemo combiners --help"),
    (["cache", "info", "--verbos"], "unknown option --verbos", "bumpdemo cache info --help"),
    (["--verison"], "did you mean '--version'?", "bumpdemo --help"),
])
def test_typos_get_a_suggestion_and_the_right_help(capsys, argv, suggestion, see):
    line = error_line(capsys, *argv)
    assert suggestion in line, line
    assert line.endswith(f"(see {see})"), line


def test_an_unknown_field_suggests_rather_than_listing_every_field(capsys):
    line = error_line(capsys, "shot", "--set", "shinyness=8", "-o", "x.png")
    assert "bumpdemo list" in line and "camera_distance" not in line, line


def test_an_unknown_asset_names_the_shipped_ones(capsys):
    line = error_line(capsys, "shot", "--heightfield", "brick", "-o", "x.png")
    assert "no such file" in line and "shipped ones: bricks, rivets, stone" in line, line


def test_errors_after_parsing_have_the_same_prefix(capsys, tmp_path):
    line = error_line(capsys, "turntable", "-o", str(tmp_path / "t.mp4"))
    assert line.startswith("bumpdemo: error: ") and ".gif" in line, line


def test_technique_names_ignore_case(capsys):
    args = build_parser().parse_args(["shot", "-t", "Dot3", "-o", "x.png"])
    assert args.technique == "dot3"
    assert build_parser().parse_args(["view", "-t", "EMBOSS"]).technique == "emboss"
    assert build_parser().parse_args(["turntable", "-t", "Dot3,PerPixel", "-o", "x.gif"]
                                     ).technique == ("dot3", "perpixel")


def test_a_value_from_the_environment_is_named_as_such(capsys, monkeypatch, tmp_path):
    monkeypatch.setenv("BUMPDEMO_BACKEND", "bogus")
    line = error_line(capsys, "shot", "-t", "dot3", "-s", "8", "-o", tmp_path / "x.png")
    assert "BUMPDEMO_BACKEND" in line and "environment" in line and "'bogus'" in line, line
    assert not (tmp_path / "x.png").exists()


def _subparsers(parser: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    action = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return dict(action.choices)


def test_short_options_exist_wherever_their_long_option_does():
    seen = set()
    for name, sub in _subparsers(build_parser()).items():
        for action in sub._actions:
            for long, short in SHORT_OPTIONS.items():
                if long in action.option_strings:
                    assert short in action.option_strings, (name, long)
                    seen.add(long)
        if "--backend" in sub._option_string_actions:
            assert "-v" in sub._option_string_actions, name
    assert seen == set(SHORT_OPTIONS)


def test_short_options_and_a_square_size_parse():
    args = build_parser().parse_args(["shot", "-t", "dot3", "-s", "64", "-o", "x.png"])
    assert (args.technique, args.size, args.out) == ("dot3", (64, 64), "x.png")
    assert build_parser().parse_args(["turntable", "-s", "32x16", "-o", "t.gif"]
                                     ).size == (32, 16)


def test_verbose_names_the_backend_and_renderer(capsys, tmp_path, renderer):
    code, out, err = run_entry(main, capsys, "shot", "-v", "-t", "dot3", "-s", "8", "-o",
                               tmp_path / "x.png")
    assert code == 0, err
    lines = [x for x in err.splitlines() if x.startswith("bumpdemo: backend ")]
    assert len(lines) == 1 and "renderer " in lines[0] and "OpenGL" in lines[0], err
    code, _, err = run_entry(main, capsys, "shot", "-t", "dot3", "-s", "8", "-o",
                             tmp_path / "y.png")
    assert code == 0 and "backend" not in err, err  # -v of the earlier run does not stay


def test_gif_frames_last_at_least_20_ms(capsys, tmp_path, renderer):
    frame = np.zeros((4, 4, 3), np.uint8)
    gif = tmp_path / "fast.gif"
    gif.write_bytes(encode_image([frame, frame + 9], "GIF", fps=100))
    with Image.open(gif) as im:
        assert im.info["duration"] >= 20
    code, _, err = run_entry(main, capsys, "turntable", "-t", "dot3", "-s", "8", "--frames",
                             "2", "--fps", "100", "-o", tmp_path / "t.gif")
    assert code == 0, err
    notes = [x for x in err.splitlines() if x.startswith("bumpdemo: note: ")]
    assert len(notes) == 1 and "50" in notes[0], err
    with Image.open(tmp_path / "t.gif") as im:
        durations = []
        for k in range(im.n_frames):
            im.seek(k)
            durations.append(im.info["duration"])
    assert durations == [20, 20]
    code, _, err = run_entry(main, capsys, "turntable", "-t", "dot3", "-s", "8", "--frames",
                             "2", "--fps", "100", "-o", tmp_path / "t.webp")
    assert code == 0 and "note" not in err, err  # only GIF is clamped


def test_a_video_extension_lists_the_formats_and_how_to_convert(capsys, tmp_path):
    line = error_line(capsys, "turntable", "-o", tmp_path / "t.mp4")
    for fmt in (".gif", ".png", ".webp"):
        assert fmt in line, line
    assert "ffmpeg -f apng -i" in line and str(tmp_path / "t.png") in line, line
    line = error_line(capsys, "turntable", "-o", tmp_path / "t.xyz")
    assert ".gif" in line and "ffmpeg" not in line, line


@pytest.mark.parametrize("columns", [None, "50", "0", "-3", "wide", "200"])
def test_help_is_as_wide_as_argparse_would_make_it(monkeypatch, columns):
    """The parser sizes its help without importing shutil (start-up time); the width is
    shutil.get_terminal_size's, whatever COLUMNS says (stdout is not a terminal here)."""
    import shutil

    from bumpdemo.cli.common import terminal_columns

    if columns is None:
        monkeypatch.delenv("COLUMNS", raising=False)
    else:
        monkeypatch.setenv("COLUMNS", columns)
    assert terminal_columns() == shutil.get_terminal_size().columns
    wrapped = build_parser(["shot", "--help"]).format_help().splitlines()
    assert max(map(len, wrapped)) <= terminal_columns()


@pytest.mark.parametrize(("error", "line"), [
    (PermissionError(13, "Permission denied", "/x/y.png"), "/x/y.png: Permission denied"),
    (OSError(5, "Input/output error"), "cannot go on (Input/output error)"),
    (MemoryError(), "out of memory; use a smaller --size or smaller images"),
])
def test_the_one_error_boundary_makes_any_error_one_line(capsys, error, line):
    from bumpdemo.cli.common import guarded

    def command() -> int:
        raise error

    assert guarded(command) == 2
    assert capsys.readouterr().err == f"bumpdemo: error: {line}\n"
