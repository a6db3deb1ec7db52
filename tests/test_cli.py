"""The command line: shot, and every error path (exit 2, one line, no file left)."""

# | case                         | command                                   |
# |------------------------------|-------------------------------------------|
# | unknown technique            | shot --technique phong                    |
# | bad size (text, zero, huge)  | shot --size big / 0x10 / 99999x2          |
# | bad light                    | shot --light 1,2 / 1,nan,2                |
# | missing / non-image file     | shot --heightfield missing.png / notes.txt|
# | output folder missing        | shot --out nowhere/x.png                  |
# | output is a folder           | shot --out tmp/                           |
# | output folder read-only      | shot --out ro/x.png                       |
# | unknown backend              | shot --backend vulkan                     |
# | unknown subcommand           | frobnicate                                |

from __future__ import annotations

import os

import numpy as np
import pytest
from PIL import Image

from tests.helpers import assert_one_line_error, run_bumpdemo_process
from tests.helpers import run_bumpdemo as run_cli


def test_shot_writes_a_png_of_the_requested_size(tmp_path):
    """As a user runs it: ``python -m bumpdemo`` in a process of its own (the other
    tests run the same ``main`` in-process)."""
    out = tmp_path / "t.png"
    proc = run_bumpdemo_process("shot", "--technique", "textured", "--size", "120x80",
                                "--out", str(out))
    assert proc.returncode == 0, proc.stderr
    img = np.asarray(Image.open(out))
    assert img.shape == (80, 120, 3) and img.std() > 5
    assert [p.name for p in tmp_path.iterdir()] == ["t.png"]  # no temp file left


def test_shot_all_writes_a_labelled_sheet(tmp_path):
    from bumpdemo.techniques import technique_names

    tiles = len(technique_names(where="in_sheet"))
    out = tmp_path / "sheet.png"
    proc = run_cli("shot", "--technique", "all", "--size", "64x64", "--out", str(out))
    assert proc.returncode == 0, proc.stderr
    img = np.asarray(Image.open(out))
    columns = min(tiles, 3)  # a grid, at most three tiles wide
    rows = -(-tiles // columns)
    assert columns * 64 < img.shape[1] < (columns + 1) * 64 and img.shape[0] > rows * 64


def test_shot_light_moves_the_highlight(tmp_path):
    a, b = tmp_path / "a.png", tmp_path / "b.png"
    assert run_cli("shot", "--technique", "textured", "--size", "64x64", "--out", str(a),
                   "--light", "-3,0,3").returncode == 0
    assert run_cli("shot", "--technique", "textured", "--size", "64x64", "--out", str(b),
                   "--light", "3,0,3").returncode == 0
    left = np.asarray(Image.open(a)).astype(int)
    right = np.asarray(Image.open(b)).astype(int)
    assert left[:, :32].mean() > right[:, :32].mean()
    assert right[:, 32:].mean() > left[:, 32:].mean()


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--technique", "phong"], "unknown technique 'phong'"),
        (["--size", "big"], "size must look like 512x512"),
        (["--size", "0x10"], "out of range"),
        (["--size", "99999x2"], "out of range"),
        (["--light", "1,2"], "three"),
        (["--light", "1,nan,2"], "finite"),
        (["--heightfield", "missing.png"], "no such file"),
        (["--texture", "notes.txt"], "not an image"),
        (["--backend", "vulkan"], "invalid choice"),
    ],
)
def test_shot_errors(tmp_path, args, needle):
    (tmp_path / "notes.txt").write_text("not a picture")
    proc = run_cli("shot", "--out", "o.png", "--size", "32x32", *args, cwd=tmp_path)
    assert_one_line_error(proc, needle)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["notes.txt"]


def test_output_folder_missing(tmp_path):
    proc = run_cli("shot", "--technique", "textured", "--out", str(tmp_path / "no" / "x.png"))
    assert_one_line_error(proc, "does not exist")
    assert list(tmp_path.iterdir()) == []


def test_output_is_a_folder(tmp_path):
    proc = run_cli("shot", "--technique", "textured", "--out", str(tmp_path))
    assert_one_line_error(proc, "is a folder")


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only folders")
def test_output_folder_read_only(tmp_path):
    ro = tmp_path / "ro"
    ro.mkdir(mode=0o500)
    proc = run_cli("shot", "--technique", "textured", "--out", str(ro / "x.png"))
    assert_one_line_error(proc, "not writable")


def test_output_on_a_filesystem_that_refuses_writes():
    proc = run_cli("shot", "--technique", "wireframe", "--size", "8x8",
                   "--out", "/proc/bumpdemo-test.png")
    assert_one_line_error(proc, "/proc/bumpdemo-test.png")


def test_existing_output_is_replaced_only_by_a_complete_file(tmp_path, monkeypatch):
    from bumpdemo.maps import images as imageio

    out = tmp_path / "keep.png"
    out.write_bytes(b"old")

    def boom(*a, **k):
        raise KeyboardInterrupt

    monkeypatch.setattr(imageio.os, "replace", boom)
    with pytest.raises(KeyboardInterrupt):
        imageio.write_png(out, np.zeros((4, 4, 3), np.uint8), flip=False)
    assert out.read_bytes() == b"old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["keep.png"]


def test_unknown_subcommand():
    assert_one_line_error(run_cli("frobnicate"), "unknown command")


def test_help_lists_subcommands():
    proc = run_cli("--help")
    assert proc.returncode == 0 and "shot" in proc.stdout and "normalmap" in proc.stdout
