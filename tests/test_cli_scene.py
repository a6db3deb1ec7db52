"""Every scene field from the command line (``--set``, ``--scene FILE.toml``, shipped
asset names), ``bumpdemo list``, ``--help`` with the real defaults, and ``turntable``;
all in-process (``tests.helpers.run_bumpdemo``: the same ``main``, no interpreter
start-up)."""

from __future__ import annotations

import numpy as np
from PIL import Image

from bumpdemo import Scene
from tests.helpers import assert_one_line_error
from tests.helpers import run_bumpdemo as run_cli


def test_set_and_scene_file_reach_every_renderer_setting(tmp_path, renderer):
    (tmp_path / "gf256.toml").write_text('profile = "geforce256"\nlight = [2.0, 1.0, 3.0]\n'
                                         'camera_azimuth = 30\nspecular = "on"\n')
    proc = run_cli("shot", "--technique", "dot3", "--size", "64x48", "--out", "a.png",
                   "--scene", "gf256.toml", "--heightfield", "rivets", "--set", "rings=24",
                   "--set", "camera_azimuth=-20", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    expected = renderer.render(Scene(profile="geforce256", light=(2, 1, 3), rings=24,
                                     camera_azimuth=-20, heightfield="rivets"), "dot3", (64, 48))
    assert np.array_equal(np.asarray(Image.open(tmp_path / "a.png")), expected)
    assert not np.array_equal(expected, renderer.render(Scene(), "dot3", (64, 48)))


def _main_error(capsys, *argv: str) -> str:
    """``bumpdemo ARGV`` in this process: exit status 2 and one line on stderr."""
    import pytest

    from bumpdemo.cli import main

    with pytest.raises(SystemExit) as info:
        main(list(argv))
    err = capsys.readouterr().err.strip().splitlines()
    assert info.value.code == 2 and len(err) == 1, err
    return err[0]


def test_scene_setting_errors_are_one_line(tmp_path, capsys, monkeypatch):
    (tmp_path / "bad.toml").write_text("cube_size = 0\n")
    (tmp_path / "broken.toml").write_text("profile = \n")
    for args, needle in [(["--set", "colour=red"], "unknown field 'colour'; `bumpdemo list` "
                                                   "shows every field"),
                         (["--scene", "broken.toml"], "broken.toml: not a TOML scene file")]:
        proc = run_cli("shot", "--out", "o.png", "--size", "8x8", *args, cwd=tmp_path)
        assert_one_line_error(proc, needle)
    monkeypatch.chdir(tmp_path)
    for args, needle in [(["--set", "specular=perhaps"], "specular takes on or off"),
                         (["--set", "rings"], "--set needs FIELD=VALUE"),
                         (["--scene", "bad.toml"], "bad.toml: scene: cube_size must be in "
                                                   "1..4096"),
                         (["--heightfield", "bricksx"], "no such file")]:
        assert needle in _main_error(capsys, "shot", "--out", "o.png", *args)
    # Each field passes its own check; the pair does not: Scene says so, in one line.
    proc = run_cli("shot", "--out", "o.png", "--set", "rings=4096", "--set", "sides=2048",
                   cwd=tmp_path)
    assert_one_line_error(proc, "rings × sides must be at most 4194304")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.toml", "broken.toml"]


def test_list_and_help_show_the_real_defaults():
    from bumpdemo.cli import build_parser
    from bumpdemo.scene import FIELDS
    from bumpdemo.techniques import TECHNIQUES

    listing = run_cli("list")
    assert listing.returncode == 0, listing.stderr
    for name in (*TECHNIQUES, "bricks", "rivets", "stone"):
        assert f"  {name} " in listing.stdout
    rows = {line.split()[0]: line for line in listing.stdout.splitlines()
            if line.startswith("  ") and line.split()[0] in {f.name for f in FIELDS}}
    assert len(rows) == len(FIELDS)
    assert "1..4096" in rows["cube_size"] and "geforce3 | geforce256" in rows["profile"]
    assert "-3.2,2.7,0.6" in rows["light"] and "(0, 180)" in rows["fov"]
    shot_help = run_cli("shot", "--help").stdout
    assert all(name in shot_help for name in TECHNIQUES)
    assert "(default: -3.2,2.7,0.6)" in " ".join(shot_help.split())
    sub = next(a for a in build_parser()._actions if a.__class__.__name__ == "_SubParsersAction")
    for command in ("view", "turntable"):
        text = " ".join(sub.choices[command].format_help().split())
        assert "--set FIELD=VALUE" in text and "--scene FILE.toml" in text and "bricks" in text


def test_list_fits_100_columns_and_says_who_reads_each_field():
    """`list` fits 100 columns (wrapping descriptions); `--wide` is one field a line with
    every column; "read by" is the registry's: perpixel reads bump_scale and specular."""
    from bumpdemo.scene import FIELDS
    from bumpdemo.techniques import registry

    narrow = run_cli("list").stdout.splitlines()
    assert max(map(len, narrow)) <= 100
    assert "  - switches read by dot3, perpixel, reference, lut:" in narrow
    wide = run_cli("list", "--wide")
    assert wide.returncode == 0, wide.stderr
    rows = {line.split()[0]: line for line in wide.stdout.splitlines()
            if line.startswith("  ") and line.split()[0] in {f.name for f in FIELDS}}
    assert len(rows) == len(FIELDS)
    for f in FIELDS:
        row = rows[f.name]
        assert f.help in row and f.range_text() in row and f.type_name in row, row
        who = [name for name, info in registry().items() if f.name in info.switches]
        assert (", ".join(who) or "scene") in row, row
    assert "dot3, perpixel, reference" in rows["bump_scale"]
    assert "dot3, perpixel, reference" in rows["specular"]
    assert max(map(len, wide.stdout.splitlines())) > 100  # the full table, unwrapped


def test_help_scene_describes_every_field():
    import pydoc

    from bumpdemo.scene import FIELDS

    text = pydoc.render_doc(Scene, renderer=pydoc.plaintext)
    flat = " ".join(text.split())
    for f in FIELDS:
        assert f"{f.name}: {f.type_name} = {f.format(f.default)} -- {f.help}" in flat, f.name


def test_turntable_writes_an_animation_in_the_format_of_the_extension(tmp_path):
    proc = run_cli("turntable", "--technique", "dot3,emboss", "--frames", "4", "--size",
                   "48x40", "--fps", "10", "--out", "t.gif", "--set", "rings=24", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert "turntable 4/4 100 %" in proc.stderr and "left" in proc.stderr
    with Image.open(tmp_path / "t.gif") as gif:
        assert (gif.n_frames, gif.size, gif.info["duration"]) == (4, (96, 40), 100)
        frames = []
        for k in range(4):
            gif.seek(k)
            frames.append(np.asarray(gif.convert("RGB")).astype(int))
    assert all(np.abs(frames[0] - f).mean() > 1 for f in frames[1:])  # it turns
    proc = run_cli("turntable", "--technique", "textured", "--frames", "3", "--size", "32x32",
                   "--orbit", "light", "--out", "t.png", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    with Image.open(tmp_path / "t.png") as apng:
        assert apng.format == "PNG" and apng.n_frames == 3 and apng.size == (32, 32)
    assert_one_line_error(run_cli("turntable", "--out", "t.bmp", cwd=tmp_path),
                          "extension .bmp; an animation can be written as")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["t.gif", "t.png"]


def test_progress_line_estimates_the_time_left():
    import io

    from bumpdemo.cli.progress import Progress, time_left

    now = [100.0]
    stream = io.StringIO()
    progress = Progress(10, "work", stream=stream, clock=lambda: now[0])
    for done in range(1, 11):
        now[0] += 0.5  # half a second a step
        progress.step(done)
    lines = stream.getvalue().splitlines()
    assert lines[0] == "work  1/10  10 %  0.5 s, about 4.5 s left"
    assert lines[-1] == "work 10/10 100 %  5.0 s, done"
    assert len(lines) == 4  # into a file: a line every 2 s at most (1, 5, 9), and the last
    assert time_left(60.0, 0.25) == "about 3 min left" and time_left(1, 0) == "time left unknown"


def test_readme_geforce256_command_makes_the_readme_picture(tmp_path):
    """The README's `--set profile=geforce256` example renders its GeForce 256 golden."""
    import re
    import shlex
    from pathlib import Path

    from tests.imagecompare import compare_images

    root = Path(__file__).resolve().parents[1]
    text = (root / "README.md").read_text()
    line = next(line for line in re.findall(r"^bumpdemo shot .*$", text, re.M)
                if "profile=geforce256" in line)
    proc = run_cli(*shlex.split(line)[1:], cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    out = shlex.split(line)[shlex.split(line).index("--out") + 1]
    made = np.asarray(Image.open(tmp_path / out))
    golden = np.asarray(Image.open(root / "tests" / "golden" / "dot3_geforce256.png")
                        .convert("RGB"))
    result = compare_images(made, golden)
    assert result.ok, result.summary
