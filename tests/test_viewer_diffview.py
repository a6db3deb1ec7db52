"""The viewer's difference view (D) and split view (W), in a real window under Xvfb.

Two kinds of test, both in a private Xvfb (``display`` fixture):

* :func:`drive` runs *inside* a viewer process (``python -c``): it toggles the modes
  through :func:`apply_key` as a key press would, draws, and checks what only the
  process can see — the live GL objects (counted as the soak test counts them) after
  many toggles, the HUD's figures against :func:`bumpdemo.compare.measure` of the
  two frames read back from the GPU, the composed heat map against
  :func:`bumpdemo.compare.heat_map` of the same frames, and the split columns
  against the two frames. It saves the frames for the parent to compare with
  headless renders.
* the window is typed at with xdotool: D-mode screenshots of dot3, emboss and
  perpixel equal the top of the headless ``shot --diff`` figure (its colour bar and
  caption below are the file's, not the frame's; screenshots are the frame without
  HUD, as in every mode), Enter in D mode prints a ``shot --diff`` command that,
  run, gives that picture, and the divider dragged with the mouse is where the
  split screenshot changes from the technique to the reference.
"""

from __future__ import annotations

import json
import shlex
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
from PIL import Image

from bumpdemo.scene import Scene
from tests.helpers import ViewerProcess, display_env, run_bumpdemo, wait_for_files, xdotool
from tests.imagecompare import compare_images

SIZE = (192, 160)


# ---- inside the viewer ------------------------------------------------------------------
def drive(folder: str) -> None:
    """Run in a viewer process: print one JSON line of findings, save frames."""
    from bumpdemo.compare import heat_map, measure
    from bumpdemo.viewer.app import Viewer
    from bumpdemo.viewer.controls import KEY_3, KEY_4, KEY_5, KEY_D, KEY_W, apply_key
    from bumpdemo.viewer.diffview import divider_column, figures_line
    from bumpdemo.viewer.options import ViewerOptions
    from tests.soak import viewer_gl_objects

    out: dict[str, object] = {}
    viewer = Viewer(ViewerOptions(scene=Scene(), technique="dot3", size=SIZE, vsync=False,
                                  paused=True, folder=Path(folder)))
    try:
        def press(*keys: int) -> None:
            for key in keys:
                viewer.set_state(apply_key(viewer.state, key))
                viewer.draw()

        def settle() -> None:
            """Draw until the throttled figures have measured the current frame."""
            viewer.draw()
            while viewer.diff.pending:
                time.sleep(viewer.diff.due_in(time.perf_counter()) + 0.01)
                viewer.draw()
            viewer.draw()  # the HUD shows the new figures

        # HUD figures = compare.measure of the two read-back frames; the GPU heat map =
        # compare.heat_map of them.
        checks = {}
        frames = {}
        for key, name in ((KEY_3, "dot3"), (KEY_4, "emboss"), (KEY_5, "perpixel")):
            press(key)
            if viewer.state.compare != "diff":
                press(KEY_D)
            settle()
            expected, actual, mask = viewer.diff.frames()
            stats = measure(expected, actual, mask)
            figures = viewer.diff.figures
            hud_text = viewer.hud._key[0] if viewer.hud._key else ()
            gpu = viewer.diff.composed.read()
            checks[name] = {
                "technique": viewer.state.technique,
                "figures_equal": figures is not None and figures.stats == stats,
                "hud_has_figures": any(figures_line(figures) in line for line in hud_text),
                "hud_line": figures_line(figures),
                "rmse": stats.rmse, "p99": stats.p99, "max": stats.max,
                "heat_map_equal": bool(np.array_equal(gpu, heat_map(expected, actual,
                                                                    mask))),
                "covered": int(mask.sum()),
            }
            frames[f"{name}_expected"], frames[f"{name}_actual"] = expected, actual
            frames[f"{name}_mask"] = mask
        out["diff"] = checks
        # The split: the technique left of the divider, the reference from it on.
        press(KEY_3, KEY_W)
        viewer.set_state(viewer.state.replace(divider=0.3))
        settle()
        expected, actual, _ = viewer.diff.frames()
        split = viewer.diff.composed.read()
        column = divider_column(0.3, split.shape[1])
        out["split"] = {
            "mode": viewer.state.compare, "column": column, "width": split.shape[1],
            "left_is_technique": bool(np.array_equal(split[:, :column], actual[:, :column])),
            "right_is_reference": bool(np.array_equal(split[:, column:],
                                                      expected[:, column:])),
            "frames_differ": bool((expected[:, :column] != actual[:, :column]).any()
                                  and (expected[:, column:] != actual[:, column:]).any()),
        }
        # Leaks: one round of toggles (and a resize) to warm up, count, five more, count.
        def round_of_toggles(k: int) -> None:
            press(KEY_D, KEY_W, KEY_4, KEY_D, KEY_D, KEY_W, KEY_W, KEY_3, KEY_D, KEY_D)
            viewer._on_framebuffer_size(viewer.window, *((160, 120) if k % 2 else SIZE))
            press(KEY_W, KEY_W)
            viewer._on_framebuffer_size(viewer.window, 1, 1)  # a 1×1 frame in both modes
            press(KEY_D, KEY_W, KEY_W)
            viewer._on_framebuffer_size(viewer.window, 0, 0)  # minimised: draws nothing
            press(KEY_D, KEY_D)
            viewer._on_framebuffer_size(viewer.window, *SIZE)

        round_of_toggles(0)
        start = viewer_gl_objects(viewer)
        for k in range(1, 6):
            round_of_toggles(k)
        end = viewer_gl_objects(viewer)
        out["gl"] = {"start": start, "end": end, "mode": viewer.state.compare}
        np.savez(Path(folder) / "frames.npz", **frames)
    finally:
        viewer.close()
    print(json.dumps(out), flush=True)


def _run_drive(display: str, tmp_path: Path) -> dict:
    code = f"from tests.test_viewer_diffview import drive; drive({str(tmp_path)!r})"
    proc = subprocess.run([sys.executable, "-c", code], cwd=tmp_path,
                          env=display_env(display), capture_output=True, text=True,
                          timeout=180)
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout.strip().splitlines()[-1])


def test_hud_figures_heat_map_split_and_gl_objects(display, renderer, tmp_path):
    from bumpdemo.compare import measure

    result = _run_drive(display, tmp_path)
    frames = np.load(tmp_path / "frames.npz")
    for name, check in result["diff"].items():
        assert check["technique"] == name
        assert check["figures_equal"], check  # the HUD's Stats == measure(read-back)
        assert check["hud_has_figures"], check  # ... and they are what the HUD shows
        assert check["heat_map_equal"], check  # GPU pass == compare.heat_map, bit for bit
        assert check["covered"] > 1000 and check["max"] > 0, check
        # The frames the viewer compared are the headless ones of the same scene.
        for which, technique in (("expected", "reference"), ("actual", name)):
            headless = renderer.render(Scene(), technique, SIZE)
            result_ = compare_images(frames[f"{name}_{which}"], headless)
            assert result_.ok, f"{name} {which}: {result_.summary}"
        stats = measure(frames[f"{name}_expected"], frames[f"{name}_actual"],
                        frames[f"{name}_mask"])
        assert (stats.rmse, stats.p99, stats.max) == (check["rmse"], check["p99"],
                                                      check["max"])
        assert f"RMSE {stats.rmse:.2f}   p99 {stats.p99}   max {stats.max}" in \
            check["hud_line"]
    split = result["split"]
    assert split["mode"] == "split" and split["column"] == round(0.3 * SIZE[0])
    assert split["left_is_technique"] and split["right_is_reference"], split
    assert split["frames_differ"], split  # else the split check proves nothing
    gl = result["gl"]
    assert sum(gl["start"].values()) > 10
    assert sum(gl["end"].values()) <= sum(gl["start"].values()), gl
    assert gl["end"] == gl["start"], gl


# ---- typed at with xdotool -----------------------------------------------------------
def _shot(path: Path) -> np.ndarray:
    return np.asarray(Image.open(path).convert("RGB"))


def test_diff_screenshots_equal_shot_diff_and_the_divider_follows_the_mouse(
        display, renderer, tmp_path):
    from bumpdemo.cli.sheet import render_diff

    w, h = SIZE
    viewer = ViewerProcess(display, tmp_path, "--size", f"{w}x{h}", "--no-vsync", "--paused")
    try:
        viewer.keys("3", "d", "x", "Return", "4", "x", "5", "x", "d", "x")
        wait_for_files([tmp_path / f"bumpdemo-000{k}.png" for k in range(1, 5)], viewer)
        # Split (W); grab the divider in the middle and drag it to x = 60.
        viewer.keys("3", "w")
        time.sleep(0.5)  # the viewer has drawn the split (a press elsewhere would orbit)
        xdotool(display, "mousemove", "--window", viewer.window, str(w // 2), str(h // 2),
                 "mousedown", "1")
        time.sleep(0.2)
        xdotool(display, "mousemove", "--window", viewer.window, "60", str(h // 2),
                 "mouseup", "1")
        time.sleep(0.2)
        viewer.keys("x", "w", "x")
        wait_for_files([tmp_path / f"bumpdemo-000{k}.png" for k in range(5, 7)], viewer)
        viewer.quit()
        code, out, err = viewer.finish()
    finally:
        viewer.kill()
    assert code == 0 and "Traceback" not in err, err
    logged = [line.split() for line in out.splitlines() if line.startswith("screenshot ")]
    assert [words[2:] for words in logged] == [
        ["dot3", f"{w}x{h}", "heat-map"], ["emboss", f"{w}x{h}", "heat-map"],
        ["perpixel", f"{w}x{h}", "heat-map"], ["perpixel", f"{w}x{h}"],
        ["dot3", f"{w}x{h}", "split", "60"], ["dot3", f"{w}x{h}"]], out
    # D-mode screenshots are the heat map of shot --diff (its top h rows, exactly the
    # frame; below it the file has the colour bar and the caption).
    for k, name in ((1, "dot3"), (2, "emboss"), (3, "perpixel")):
        shot = _shot(tmp_path / f"bumpdemo-000{k}.png")
        figure = render_diff(renderer, Scene(), name, "reference", SIZE)
        assert figure.shape[0] > h and figure.shape[1] == w
        result = compare_images(shot, figure[:h])
        assert result.ok, f"{name}: {result.summary}"
        assert len(np.unique(shot.reshape(-1, 3), axis=0)) > 8, f"{name}: a flat picture"
    # D off again: the plain frame.
    plain = compare_images(_shot(tmp_path / "bumpdemo-0004.png"),
                           renderer.render(Scene(), "perpixel", SIZE))
    assert plain.ok, plain.summary
    # Enter in D mode: a `shot --diff reference` command that remakes the heat map.
    commands = [line for line in out.splitlines() if line.startswith("bumpdemo shot ")]
    assert len(commands) == 1, out
    words = shlex.split(commands[0])
    assert words[words.index("--diff") + 1] == "reference" and "dot3" in words
    words[words.index("--out") + 1] = "remade.png"
    proc = run_bumpdemo(*words[1:], cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    remade = _shot(tmp_path / "remade.png")
    assert remade.shape[1] == w and remade.shape[0] > h
    result = compare_images(_shot(tmp_path / "bumpdemo-0001.png"), remade[:h])
    assert result.ok, result.summary
    # The split: columns left of the dragged divider are dot3, from it on the reference.
    split = _shot(tmp_path / "bumpdemo-0005.png")
    dot3, reference = renderer.render(Scene(), "dot3", SIZE), renderer.render(
        Scene(), "reference", SIZE)
    assert compare_images(split[:, :60], np.ascontiguousarray(dot3[:, :60])).ok
    assert compare_images(split[:, 60:], np.ascontiguousarray(reference[:, 60:])).ok
    assert not compare_images(split[:, 50:60], np.ascontiguousarray(reference[:, 50:60])).ok
    assert not compare_images(split[:, 60:70], np.ascontiguousarray(dot3[:, 60:70])).ok
    assert compare_images(_shot(tmp_path / "bumpdemo-0006.png"), dot3).ok  # W off


# ---- without a window: the controls and helpers --------------------------------------
def _state(**kw: object):
    from bumpdemo.techniques import TECHNIQUES
    from bumpdemo.viewer.controls import ViewState

    return ViewState(scene=Scene(), technique="dot3", techniques=TECHNIQUES,
                     heightfields=("bricks", "rivets"), **kw)


def test_d_and_w_toggle_the_compare_modes():
    from bumpdemo.viewer import controls as c

    s = _state()
    assert s.compare == "off"
    s = c.apply_key(s, c.KEY_D)
    assert s.compare == "diff"
    assert c.apply_key(s, c.KEY_D).compare == "off"
    s = c.apply_key(s, c.KEY_W)  # from the heat map straight to the split
    assert s.compare == "split"
    assert c.apply_key(s, c.KEY_D).compare == "diff"
    assert c.apply_key(s, c.KEY_W).compare == "off"
    assert c.apply_key(s, c.KEY_W, repeat=True) is s  # auto-repeat does not flicker
    assert c.apply_key(s, c.KEY_D, c.MOD_CONTROL) is s
    text = c.help_text()
    assert "D" in [k for k, _ in c.help_rows()] and "W" in [k for k, _ in c.help_rows()]
    assert "heat map" in text and "split" in text and "drag line" in text


def _fields(state: object) -> dict[str, str]:
    """A state's fields as text (Scene compares by identity; its repr is its value)."""
    import dataclasses

    return {f.name: repr(getattr(state, f.name)) for f in dataclasses.fields(state)}


def test_every_other_key_works_the_same_in_both_modes():
    """Each binding other than D and W does to a comparing state what it does to a plain
    one, and leaves the mode (and the divider) alone."""
    from bumpdemo.viewer import controls as c

    for binding in c.key_table():
        if set(binding.keys) & {c.KEY_D, c.KEY_W}:
            continue
        for key in binding.keys:
            plain = c.apply_key(_state(), key)
            for mode in ("diff", "split"):
                comparing = c.apply_key(_state(compare=mode, divider=0.25), key)
                assert comparing.compare == mode and comparing.divider == 0.25, key
                same = comparing.replace(compare="off", divider=0.5)
                assert _fields(same) == _fields(plain), (key, mode)


def test_divider_helpers():
    from bumpdemo.viewer.diffview import divider_at, divider_column, divider_screen_x

    assert divider_column(0.5, 192) == 96 and divider_column(0.0, 9) == 0
    assert divider_column(1.0, 9) == 9 and divider_column(-3.0, 9) == 0
    assert divider_column(7.0, 9) == 9
    view = (100, 10, 400, 300)  # the frame drawn beside the help panel
    assert divider_at(300, view) == 0.5 and divider_at(0, view) == 0.0
    assert divider_at(10_000, view) == 1.0
    assert divider_screen_x(0.5, view, 400) == 300
    assert divider_screen_x(0.5, view, 200) == 300  # a stretched frame: same place
    assert divider_at(divider_screen_x(0.3, view, 400), view) == 0.3


def test_diff_command_and_hud_lines():
    from bumpdemo.compare import measure
    from bumpdemo.scene_text import shot_command
    from bumpdemo.viewer.diffview import Figures, diff_command, mode_lines

    line = diff_command(shot_command(Scene(), "emboss", (64, 48)))
    words = shlex.split(line)
    assert words[words.index("--diff") + 1] == "reference"
    assert words[words.index("--technique") + 1] == "emboss"
    commented = diff_command("bumpdemo shot --out a.png  # not expressible as text: texture")
    assert commented == ("bumpdemo shot --out a.png --diff reference  # not expressible as "
                         "text: texture")
    a = np.zeros((4, 4, 3), np.uint8)
    b = a.copy()
    b[0, 0] = (9, 3, 0)
    stats = measure(a, b)
    lines = mode_lines("diff", Figures("dot3", stats, (4, 4)))
    assert f"RMSE {stats.rmse:.2f}   p99 {stats.p99}   max 9" in lines[0]
    assert mode_lines("off", None) == () and "measuring" in mode_lines("split", None)[0]
