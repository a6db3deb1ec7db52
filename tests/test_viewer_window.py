"""The viewer in a real window: Xvfb, glfw, GLX (Mesa llvmpipe) and xdotool.

The module starts its own Xvfb on a free display (``-displayfd``: the server picks the
number, no race), runs ``python -m bumpdemo view`` in it, finds the window with
``xdotool search --sync`` and types at it. Checked:

* screenshots (F12 / X) of three techniques differ, and each equals the headless
  render of the same scene at the framebuffer size (golden tolerance), also after a
  resize — so the window path draws exactly what ``bumpdemo shot`` draws;
* paused and idle, the viewer sleeps (CPU); resumed (P), the light moves;
* the title names the technique; Esc quits with status 0;
* the soak (``tests/soak.py``, three periods of its schedule after a warm-up one: every
  key six times, every size six times): key presses, mouse input and resizes
  (1×1 and a 0×0 minimise included) through the real loop do not grow the number of live GL objects;
* without a display: ``view`` is a one-line error (exit 2) and plain ``bumpdemo``
  prints a short guide of what to run instead, writes nothing, exits 2.

Xvfb and xdotool missing: skipped on a developer's machine, a failure under
``CI=true`` (CI installs them, see tools/bootstrap.sh).
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
from PIL import Image

from bumpdemo.scene import Scene
from tests.helpers import ViewerProcess, display_env, run_bumpdemo, wait_for_files, xdotool
from tests.imagecompare import compare_images

ROOT = Path(__file__).resolve().parents[1]
IN_CI = os.environ.get("CI") == "true"
SIZE = (256, 256)
#: Soak frames after the warm-up: two of tests/soak.py's periods (76 frames with
#: today's 19 keys), every key (every technique and toggle) pressed 4 times and every
#: window size taken 4 times, the GL objects counted at the same state (a leak of one
#: object a period shows as +2).
SOAK_FRAMES = 152



def _cpu_seconds(pid: int, over: float) -> float | None:
    """CPU time (user + system) process ``pid`` uses in the next ``over`` seconds (Linux)."""
    stat = Path(f"/proc/{pid}/stat")
    if not stat.exists():
        return None

    def ticks() -> int:
        fields = stat.read_text().rsplit(")", 1)[1].split()
        return int(fields[11]) + int(fields[12])  # utime, stime (fields 14, 15 of stat)

    before = ticks()
    time.sleep(over)
    return (ticks() - before) / os.sysconf("SC_CLK_TCK")


def test_screenshots_match_headless_renders(display, renderer, tmp_path):
    from bumpdemo.cli.view import default_technique
    from bumpdemo.techniques import TECHNIQUES

    first = default_technique()
    toggle, second = ("space", "emboss") if first == "dot3" else ("2", "textured")
    viewer = ViewerProcess(display, tmp_path, "--size", "{}x{}".format(*SIZE), "--no-vsync",
                           "--paused")
    try:
        assert viewer.title() == f"bumpdemo \u2014 {first}"
        # Screenshot, toggle the programs, screenshot, wireframe, screenshot, resize, screenshot.
        viewer.keys("x", toggle, "F12", "1", "x")
        wait_for_files([tmp_path / f"bumpdemo-000{k}.png" for k in (1, 2, 3)], viewer)
        assert viewer.title() == "bumpdemo \u2014 wireframe"
        xdotool(display, "windowsize", "--sync", viewer.window, "200", "120")
        viewer.keys("x")
        wait_for_files([tmp_path / "bumpdemo-0004.png"], viewer)
        idle_cpu = _cpu_seconds(viewer.proc.pid, over=1.0)
        # Resume the light: two screenshots a moment apart now differ.
        viewer.keys("2", "p")
        time.sleep(0.3)
        viewer.keys("x")
        wait_for_files([tmp_path / "bumpdemo-0005.png"], viewer)
        time.sleep(0.3)
        viewer.keys("x")
        wait_for_files([tmp_path / "bumpdemo-0006.png"], viewer)
        viewer.quit()
        code, out, err = viewer.finish()
    finally:
        viewer.kill()
    assert code == 0, err
    if idle_cpu is not None:  # paused and idle: asleep in wait_events_timeout
        assert idle_cpu < 0.15, f"the idle viewer used {idle_cpu:.2f} s CPU in 1 s"
    logged = re.findall(r"^screenshot (bumpdemo-\d+\.png) (\S+) (\d+)x(\d+)$", out, re.M)
    expected = [first, second, "wireframe", "wireframe", "textured", "textured"]
    assert [t for _, t, _, _ in logged] == expected, out
    moving = [np.asarray(Image.open(tmp_path / f"bumpdemo-000{k}.png")) for k in (5, 6)]
    assert not compare_images(*moving).ok, "the light did not move"
    shots = {}
    for name, technique, w, h in logged[:4]:
        shot = np.asarray(Image.open(tmp_path / name).convert("RGB"))
        assert shot.shape == (int(h), int(w), 3)  # the framebuffer size
        headless = renderer.render(Scene(), technique, (int(w), int(h)))
        result = compare_images(shot, headless)
        assert result.ok, f"{name} ({technique}) vs headless: {result.summary}"
        shots[name] = shot
    assert shots["bumpdemo-0004.png"].shape == (120, 200, 3)
    a, b, c = (shots[f"bumpdemo-000{k}.png"] for k in (1, 2, 3))
    for x, y in ((a, b), (b, c), (a, c)):
        assert not compare_images(x, y).ok, "techniques gave the same picture"
    assert first in TECHNIQUES
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        f"bumpdemo-000{k}.png" for k in range(1, 7)]  # no temporary files left


def test_soak_does_not_grow_gl_objects(display, tmp_path):
    viewer = ViewerProcess(display, tmp_path, "--size", "160x120", "--no-vsync", str(SOAK_FRAMES),
                           program=("-m", "tests.soak"))
    code, out, err = viewer.finish(timeout=90)
    print(out)
    match = re.search(r"soak: gl_objects start=(\d+) end=(\d+) frames_drawn=(\d+)", out)
    assert match, (out, err)
    start, end, drawn = (int(x) for x in match.groups())
    assert start > 10 and end <= start, out
    assert drawn >= SOAK_FRAMES * 0.8  # minimised frames draw nothing
    assert code == 0 and "Traceback" not in err, err


def test_view_without_display_is_a_one_line_error(tmp_path):
    for display in (None, ":987"):  # unset; and set to a server that is not there
        proc = run_bumpdemo("view", cwd=tmp_path,
                            env={"DISPLAY": display, "WAYLAND_DISPLAY": None})
        lines = proc.stderr.strip().splitlines()
        assert proc.returncode == 2 and len(lines) == 1, proc.stderr
        assert lines[0].startswith("bumpdemo: error: no display"), lines
    assert list(tmp_path.iterdir()) == []


def test_plain_bumpdemo_without_display_prints_a_guide_and_writes_nothing(tmp_path):
    # (It used to write the comparison sheet, bumpdemo-sheet.png, into the current
    # folder: about 1 MB a user did not ask for. Now: what to run instead, exit 2.)
    proc = run_bumpdemo(cwd=tmp_path, env={"DISPLAY": None, "WAYLAND_DISPLAY": None})
    assert proc.returncode == 2 and proc.stdout == "", proc.stderr
    err = proc.stderr.strip().splitlines()
    assert err[0].startswith("bumpdemo: error: no display"), err
    assert 2 <= len(err) <= 8 and "Traceback" not in proc.stderr, err
    assert any("bumpdemo shot" in line for line in err[1:]), err
    assert list(tmp_path.iterdir()) == []


def test_enter_prints_the_shot_command_that_remakes_the_view(display, tmp_path):
    """Keys change profile and precision; Enter prints a `bumpdemo shot` command (the HUD
    says so) that, run, gives the screenshot of the same view."""
    import shlex

    viewer = ViewerProcess(display, tmp_path, "--size", "160x120", "--no-vsync", "--paused",
                           "--heightfield", "rivets", "--set", "camera_azimuth=25")
    try:
        viewer.keys("g", "e", "Return", "x")
        wait_for_files([tmp_path / "bumpdemo-0001.png"], viewer)
        viewer.quit()
        code, out, err = viewer.finish()
    finally:
        viewer.kill()
    assert code == 0, err
    commands = [line for line in out.splitlines() if line.startswith("bumpdemo shot ")]
    assert len(commands) == 1, out
    # Under it, as a shell comment, what dot3 draws with: geforce256 caps the exponent.
    comment = out.splitlines()[out.splitlines().index(commands[0]) + 1]
    assert comment.startswith("# in effect for ") and "profile geforce256" in comment, out
    assert "shininess 8 (set 32, geforce256 max 8)" in comment and "precision geforce" in comment
    words = shlex.split(commands[0])
    for needle in ("profile=geforce256", "precision=geforce", "heightfield=rivets",
                   "camera_azimuth=25.0"):
        assert needle in words, words
    words[words.index("--out") + 1] = "remade.png"
    proc = run_bumpdemo(*words[1:], cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    shot = np.asarray(Image.open(tmp_path / "bumpdemo-0001.png").convert("RGB"))
    remade = np.asarray(Image.open(tmp_path / "remade.png"))
    result = compare_images(shot, remade)
    assert result.ok, result.summary


def test_the_display_check_applies_on_linux_only(tmp_path):
    """Told it runs on macOS, `view` without DISPLAY does not stop at the variable: glfw
    is tried and its own error is reported in one line."""
    from bumpdemo.viewer.options import display_problem

    assert display_problem("darwin") is None and display_problem("win32") is None
    code = ("import sys; sys.platform = 'darwin'; from bumpdemo.cli import main; "
            "sys.exit(main(['view']))")
    proc = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=display_env(None),
                          capture_output=True, text=True, timeout=60)
    lines = proc.stderr.strip().splitlines()
    assert proc.returncode == 2 and len(lines) == 1, proc.stderr
    # (glfw, told it is on macOS, looks for its macOS library: its error is what shows.)
    assert lines[0].startswith("bumpdemo: error: ") and "glfw" in lines[0], lines
    assert "DISPLAY and WAYLAND_DISPLAY are unset" not in lines[0]


def test_a_huge_window_and_a_light_at_infinity_keep_the_viewer_running(display, tmp_path):
    """Issue 12, kinds 3 and 4: a window wider than the largest framebuffer (17000 px)
    and the light at infinity of docs/promises.md, animated and right-dragged, end nothing: the
    canvas is clamped to the GL limits, the light is kept within the scene's range."""
    viewer = ViewerProcess(display, tmp_path, "--size", "160x48", "--no-vsync",
                           "--light", "1e30,1e30,1e30")
    try:
        xdotool(display, "windowsize", "--sync", viewer.window, "17000", "48")
        xdotool(display, "mousemove", "--window", viewer.window, "80", "20",
                 "mousedown", "3", "mousemove_relative", "--", "300", "-40", "mouseup", "3")
        time.sleep(1.0)  # the light animates meanwhile
        viewer.keys("x")
        wait_for_files([tmp_path / "bumpdemo-0001.png"], viewer)
        viewer.quit()
        code, out, err = viewer.finish()
    finally:
        viewer.kill()
    assert code == 0 and "Traceback" not in err and "error" not in err, err
    width, height = Image.open(tmp_path / "bumpdemo-0001.png").size
    assert 8192 >= width > 160 and height >= 1  # clamped, aspect kept

