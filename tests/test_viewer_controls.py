"""The viewer without a window: the key table, mouse and light controls, the HUD.

Keys against glfw's codes, every binding's action and help row, the ranges the keys
keep fields in (``scene.FIELDS``' ``viewer_range``), the HUD's text and raster, the
window's exact presentation, numbered screenshots, and glfw kept out of imports."""

from __future__ import annotations

import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from bumpdemo.combiners.profiles import PROFILE_NAMES
from bumpdemo.scene import Scene
from bumpdemo.techniques import registry
from bumpdemo.viewer import controls as c
from bumpdemo.viewer import screenshot_names, sheet_names, write_new_png
from bumpdemo.viewer.controls import ViewState, apply_key

ROOT = Path(__file__).resolve().parents[1]
ALL = ("wireframe", "textured", "dot3", "emboss", "reference")


def state(technique: str = "dot3", techniques: tuple[str, ...] = ALL, **kw: object) -> ViewState:
    return ViewState(scene=Scene(), technique=technique, techniques=techniques,
                     heightfields=("bricks", "rivets", "stone"), **kw)


def press(s: ViewState, *keys: int, mods: int = 0) -> ViewState:
    for key in keys:
        s = apply_key(s, key, mods)
    return s


def test_key_codes_match_glfw():
    glfw = pytest.importorskip("glfw")  # importing glfw needs no display
    for name in dir(c):
        if name.startswith(("KEY_", "MOD_", "MOUSE_BUTTON_")):
            assert getattr(c, name) == getattr(glfw, name), name
    assert c.KEY_KP_1 + 4 == glfw.KEY_KP_5


# ---- techniques --------------------------------------------------------------------
def test_toggle_switches_between_the_two_programs():
    s = state("dot3")
    assert press(s, c.KEY_SPACE).technique == "emboss"
    assert press(s, c.KEY_SPACE, c.KEY_SPACE).technique == "dot3"
    assert press(s, c.KEY_TAB).technique == "emboss"
    assert press(state("wireframe"), c.KEY_SPACE).technique == "dot3"


def test_toggle_cycles_through_every_registered_bump_technique():
    """Space / Tab steps dot3 → emboss → … in BUMP_TECHNIQUES' order, skipping the ones
    not registered (a branch without embm or reflect) and those this build lacks."""
    everything = tuple(registry())
    ring = tuple(t for t in c.BUMP_TECHNIQUES if t in registry())
    assert ring[:2] == ("dot3", "emboss") and "lut" in ring
    s, seen = state("dot3", everything), []
    for _ in ring:
        s = press(s, c.KEY_SPACE)
        seen.append(s.technique)
    assert tuple(seen) == (*ring[1:], ring[0])
    assert press(state("reference", everything), c.KEY_TAB).technique == "dot3"
    assert press(state("lut", everything), c.KEY_SPACE).technique == "dot3"  # round
    assert c.bump_cycle(ALL) == ("dot3", "emboss")  # lut not in this build's list
    for t in ring:
        assert t in c.help_text().split("\n")[0]


def test_lut_keys_cycle_brdf_table_size_roughness_and_reference_mode():
    s = state("lut", tuple(registry()))
    assert press(s, c.KEY_B).scene.brdf == "cook-torrance"
    assert press(s, c.KEY_B, c.KEY_B).scene.brdf == "blinn"
    assert press(s, c.KEY_L).scene.lut_size == 512
    assert press(s, c.KEY_L, c.KEY_L, c.KEY_L).scene.lut_size == 8  # round
    assert press(s, c.KEY_PERIOD).scene.roughness == pytest.approx(0.375)
    assert press(s, *[c.KEY_COMMA] * 40).scene.roughness == c.viewer_range("roughness")[0]
    from bumpdemo.scene import REFERENCE_MODES

    assert [press(s, *[c.KEY_Y] * k).scene.reference_mode
            for k in range(1, len(REFERENCE_MODES) + 1)] == [*REFERENCE_MODES[1:], "exact"]
    assert "used by reference" in press(s, c.KEY_Y).message
    assert press(state("dot3"), c.KEY_B).message == "brdf -> cook-torrance (used by lut)"


def test_toggle_without_dot3_falls_back_to_emboss():
    no_dot3 = tuple(t for t in ALL if t != "dot3")
    assert press(state("textured", no_dot3), c.KEY_SPACE).technique == "emboss"
    s = press(state("emboss", no_dot3), c.KEY_SPACE)
    assert s.technique == "emboss" and "dot3" in s.message


def test_digits_select_by_name_whatever_the_registry_order():
    registry = ("reference", "wireframe", "textured", "emboss", "perpixel", "dot3")
    listed = ("wireframe", "textured", "dot3", "emboss", "perpixel", "reference")
    for key, name in zip(range(c.KEY_1, c.KEY_6 + 1), listed, strict=True):
        assert press(state("emboss", registry), key).technique == name
        assert press(state("emboss", registry), key - c.KEY_1 + c.KEY_KP_1).technique == name


def test_digits_for_missing_and_extra_techniques():
    s = press(state("emboss", ("wireframe", "emboss")), c.KEY_3)
    assert s.technique == "emboss" and s.message == "dot3 is not available in this build"
    # An unregistered technique gets the first key the registry leaves free; past the
    # ninth there is none (every registered technique keeps its key).
    extra = (*ALL, "parallax")
    keys = c.digit_techniques(extra)
    assert keys[4:6] == ("perpixel", "reference") and "" not in keys and len(keys) <= 9
    free = 9 - len([n for n in c.digit_techniques() if n])
    assert ("parallax" in keys) == (free > 0)
    if "parallax" in keys:
        assert press(state("emboss", extra), c.KEY_1 + keys.index("parallax")).technique == (
            "parallax")
    nine = keys[8] if len(keys) == 9 else ""
    assert press(state("emboss"), c.KEY_9).technique == (nine if nine in ALL else "emboss")


# ---- switches ----------------------------------------------------------------------
def test_switches():
    s = state()
    assert press(s, c.KEY_S).scene.specular is (not s.scene.specular)
    assert press(s, c.KEY_S, c.KEY_S).scene.specular is s.scene.specular
    assert press(s, c.KEY_C).scene.cube_map is (not s.scene.cube_map)
    assert press(s, c.KEY_P).animate is (not s.animate)
    assert press(s, c.KEY_S).message == ""  # the HUD's status line shows the switch


def test_mipmaps_cycle():
    s = state()
    seen = [s.scene.mipmaps]
    for _ in range(3):
        s = press(s, c.KEY_M)
        seen.append(s.scene.mipmaps)
    assert seen == ["signed", "naive", "none", "signed"]


def test_heightfield_key_cycles_and_resets_the_texture():
    s = ViewState(scene=Scene(texture="my_colour.png"), technique="dot3", techniques=ALL,
                  heightfields=("bricks", "rivets", "stone"))
    s = press(s, c.KEY_H)
    assert (s.scene.heightfield, s.scene.texture) == ("rivets", None)
    assert press(s, c.KEY_H, c.KEY_H).scene.heightfield == "bricks"
    custom = ViewState(scene=Scene(heightfield="mine.png"), technique="dot3", techniques=ALL,
                       heightfields=("bricks", "stone"))
    assert press(custom, c.KEY_H).scene.heightfield == "bricks"
    empty = ViewState(scene=Scene(), technique="dot3", techniques=ALL)
    assert press(empty, c.KEY_H).scene.heightfield == "bricks"
    assert "no shipped" in press(empty, c.KEY_H).message


def test_bump_strength_is_multiplicative_per_technique():
    s = state("dot3")
    up = press(s, c.KEY_EQUAL)
    assert up.scene.bump_scale == pytest.approx(s.scene.bump_scale * c.BUMP_FACTOR)
    assert up.scene.emboss_strength == s.scene.emboss_strength
    assert press(s, c.KEY_KP_ADD, c.KEY_MINUS).scene.bump_scale == pytest.approx(
        s.scene.bump_scale)
    e = state("emboss")
    down = press(e, c.KEY_KP_SUBTRACT)
    assert down.scene.emboss_strength == pytest.approx(e.scene.emboss_strength / c.BUMP_FACTOR)
    assert down.scene.bump_scale == e.scene.bump_scale
    assert press(state("reference"), c.KEY_EQUAL).scene.bump_scale > s.scene.bump_scale


@settings(max_examples=60, deadline=None)
@given(st.lists(st.sampled_from([c.KEY_EQUAL, c.KEY_MINUS]), max_size=80),
       st.sampled_from(["dot3", "emboss"]))
def test_bump_strength_stays_in_range(keys, technique):
    s = press(state(technique), *keys)
    for name in ("bump_scale", "emboss_strength"):
        low, high = c.viewer_range(name)
        assert low <= getattr(s.scene, name) <= high, name


def test_the_strength_keys_change_the_bumps_strength_not_other_ranges():
    from bumpdemo.techniques import registry

    assert c.strength_field("emboss") == "emboss_strength"
    assert c.strength_field("textured") == "bump_scale"  # none of its own: the slope
    for name, info in registry().items():
        if "bump_scale" in info.switches and "emboss_strength" not in info.switches:
            assert c.strength_field(name) == "bump_scale", name


def test_bump_strength_clamps_at_the_ends():
    s = press(state("dot3"), *[c.KEY_EQUAL] * 40)
    assert s.scene.bump_scale == c.viewer_range("bump_scale")[1]
    s = press(state("emboss"), *[c.KEY_MINUS] * 40)
    assert s.scene.emboss_strength == c.viewer_range("emboss_strength")[0]


def _drawn_shininess(s: ViewState) -> float | None:
    from bumpdemo.techniques import effective_settings

    return next((x.value for x in effective_settings(s.scene, s.technique)
                 if x.field == "shininess"), None)


@pytest.mark.parametrize(("profile", "drawn"), [("geforce3", [1, 2, 4, 8, 16, 32, 64]),
                                                ("geforce256", [1, 2, 4, 8])])
def test_shininess_keys_step_through_the_powers_of_two_dot3_draws(profile, drawn):
    """] and [ step dot3's exponent through the powers of two its profile reaches (its
    max: repeated squaring in the stages): every press changes the picture, and a press
    past the ends changes nothing and says why."""
    from bumpdemo.combiners.profiles import PROFILES_BY_NAME
    from bumpdemo.techniques.dot3.exponent import max_specular_exponent

    assert drawn[-1] == max_specular_exponent(PROFILES_BY_NAME[profile])
    s = state("dot3").replace(scene=Scene(profile=profile))
    for _ in range(8):
        s = press(s, c.KEY_LEFT_BRACKET)
    assert _drawn_shininess(s) == 1 and s.scene.shininess == 1.0
    assert s.message == "shininess 1 is the lowest the keys set"
    seen = [1]
    for _ in range(len(drawn) - 1):
        s = press(s, c.KEY_RIGHT_BRACKET)
        seen.append(_drawn_shininess(s))
        assert s.scene.shininess == seen[-1]  # the scene holds what is drawn
    assert seen == drawn
    top = press(s, c.KEY_RIGHT_BRACKET)
    assert top.scene == s.scene
    assert top.message == f"shininess {drawn[-1]} is the highest dot3 draws"


def test_shininess_keys_step_the_exact_techniques_through_every_power_of_two():
    s = state("reference")
    assert press(s, c.KEY_RIGHT_BRACKET).scene.shininess == 64.0
    assert press(s, c.KEY_LEFT_BRACKET).scene.shininess == 16.0
    odd = s.replace(scene=Scene(shininess=20.0))  # from --set: to its neighbours
    assert press(odd, c.KEY_RIGHT_BRACKET).scene.shininess == 32.0
    assert press(odd, c.KEY_LEFT_BRACKET).scene.shininess == 16.0
    low, high = c.viewer_range("shininess")
    assert c.powers_of_two("shininess") == tuple(2 ** k for k in range(9)) == (1, 2, 4, 8, 16,
                                                                               32, 64, 128, 256)
    up = press(s, *[c.KEY_RIGHT_BRACKET] * 20)
    assert up.scene.shininess == high and "256 is the highest the keys set" in up.message
    assert press(s, *[c.KEY_LEFT_BRACKET] * 20).scene.shininess == low
    assert apply_key(s, c.KEY_RIGHT_BRACKET, repeat=True).scene.shininess == 64.0  # held


@settings(max_examples=40, deadline=None)
@given(st.lists(st.sampled_from([c.KEY_LEFT_BRACKET, c.KEY_RIGHT_BRACKET]), max_size=30),
       st.sampled_from(["dot3", "perpixel", "reference"]),
       st.sampled_from(PROFILE_NAMES), st.floats(1.0, 1e4))
def test_every_shininess_press_changes_the_picture_or_says_why(keys, technique, profile,
                                                               shininess):
    s = state(technique).replace(scene=Scene(profile=profile, shininess=shininess))
    for key in keys:
        after = press(s, key)
        if after.scene.shininess == s.scene.shininess:
            assert "is the" in after.message
        else:
            assert _drawn_shininess(after) != _drawn_shininess(s)
            low, high = c.viewer_range("shininess")
            assert low <= after.scene.shininess <= high
        s = after


def test_shininess_keys_elsewhere_say_who_draws_it():
    s = press(state("emboss"), c.KEY_RIGHT_BRACKET)
    assert s.scene.shininess == 64.0
    assert s.message == "shininess -> 64 (used by dot3, perpixel, reference, lut)"
    off = press(state("dot3").replace(scene=Scene(specular=False)), c.KEY_LEFT_BRACKET)
    assert off.scene.shininess == 16.0
    assert off.message == "shininess 16 (no effect while specular is off)"


def test_cube_size_key_cycles_the_powers_of_two():
    from bumpdemo.viewer.hud import hud_lines

    s, seen = state("dot3"), []
    for _ in range(6):
        s = press(s, c.KEY_K)
        seen.append(s.scene.cube_size)
        assert f"cube size {seen[-1]} " in " ".join(hud_lines(s)) + " " and s.message == ""
    assert seen == [128, 256, 8, 16, 32, 64]
    assert press(state().replace(scene=Scene(cube_size=100)), c.KEY_K).scene.cube_size == 128
    off = press(state().replace(scene=Scene(cube_map=False)), c.KEY_K)
    assert off.scene.cube_size == 128
    assert off.message == "cube size 128 (no effect while cube map is off)"
    assert press(state("emboss"), c.KEY_K).message == "cube size -> 128 (used by dot3)"


def test_emboss_path_key_cycles_the_paths():
    from bumpdemo.scene import EMBOSS_PATHS
    from bumpdemo.viewer.hud import hud_lines

    s = press(state("emboss"), c.KEY_T)
    assert s.scene.emboss_path == EMBOSS_PATHS[1] == "multitexture" and s.message == ""
    assert "emboss path multitexture" in " ".join(hud_lines(s))
    assert press(s, c.KEY_T).scene.emboss_path == EMBOSS_PATHS[0]
    assert press(state("dot3"), c.KEY_T).message == (
        "emboss path -> multitexture (used by emboss)")


# ---- one-shot keys, HUD, modifiers -------------------------------------------------------
def test_one_shot_requests():
    assert press(state(), c.KEY_F12).requests == ("screenshot",)
    assert press(state(), c.KEY_X, c.KEY_X).requests == ("screenshot", "screenshot")
    assert press(state(), c.KEY_ESCAPE).requests == ("quit",)


def test_hud_key_cycles():
    s = state()
    modes = [s.hud]
    for _ in range(3):
        s = press(s, c.KEY_F1)
        modes.append(s.hud)
    assert modes == ["status", "help", "off", "status"]
    assert press(state(), c.KEY_SLASH, mods=c.MOD_SHIFT).hud == "help"  # "?"


def test_shortcuts_and_repeat_are_ignored():
    s = state()
    assert apply_key(s, c.KEY_S, c.MOD_CONTROL) is s
    assert apply_key(s, c.KEY_SPACE, c.MOD_ALT) is s
    assert apply_key(s, 12345) is s
    assert apply_key(s, c.KEY_SPACE, repeat=True) is s  # holding Space does not flicker
    assert apply_key(s, c.KEY_EQUAL, repeat=True).scene.bump_scale > s.scene.bump_scale
    assert apply_key(s, c.KEY_EQUAL, c.MOD_SHIFT).scene.bump_scale > s.scene.bump_scale  # "+"


def test_help_lists_every_key():
    text = c.help_text()
    digits = f"1 .. {len(c.digit_techniques())}"  # 1 .. 6 with the shipped techniques
    for label in ("Space / Tab", digits, "S, C", "K", "[ / ]", "M", "+ / -", "T", "H", "P",
                  "R, V", "F12 / X", "F1 / ?, Esc", "left drag, wheel", "right / shift drag"):
        assert label in text
    documented = {b.action for b in c.key_table() if b.label}
    # the second key of a pair shares its row: "+ / -", "[ / ]"
    assert {b.action for b in c.key_table()} - documented == {c._bump_down, c._shininess_up,
                                                               c._rough_up}
    assert all(b.label for b in c.key_table() if b.joined)  # a joined row names its key


def test_view_help_epilog_has_the_key_table():
    from bumpdemo.cli import build_parser

    parser = build_parser()
    sub = next(a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction")
    if "view" not in sub.choices:
        pytest.skip("view is not registered in bumpdemo.cli.SUBCOMMANDS")
    help_text = sub.choices["view"].format_help()
    assert c.help_text() in help_text
    for flag in ("--technique", "--heightfield", "--texture", "--size", "--fullscreen",
                 "--no-vsync", "--paused"):
        assert flag in help_text
    assert "--soak" not in help_text


# ---- mouse and time -----------------------------------------------------------------
def test_drag_left_orbits_the_camera_and_clamps_elevation():
    s = state()
    moved = c.drag(s, c.MOUSE_BUTTON_LEFT, 10, 0)
    assert moved.scene.camera_azimuth == pytest.approx(-10 * c.ORBIT_DEG_PER_PIXEL)
    assert moved.scene.light == s.scene.light and moved.scene.model_rotation == \
        s.scene.model_rotation
    high = c.drag(s, c.MOUSE_BUTTON_LEFT, 0, 10_000)
    assert high.scene.camera_elevation == c.viewer_range("camera_elevation")[1]
    assert c.drag(s, c.MOUSE_BUTTON_LEFT, 0, 0) is s
    spun = c.drag(s, c.MOUSE_BUTTON_LEFT, 10_000, 0)
    assert -180 <= spun.scene.camera_azimuth < 180


@pytest.mark.parametrize(("button", "mods"), [(c.MOUSE_BUTTON_RIGHT, 0),
                                              (c.MOUSE_BUTTON_LEFT, c.MOD_SHIFT)])
def test_drag_right_or_shift_moves_the_light_at_its_distance(button, mods):
    s = state()
    moved = c.drag(s, button, 25, -40, mods)
    assert moved.scene.camera_azimuth == s.scene.camera_azimuth
    assert moved.scene.light != s.scene.light
    assert np.linalg.norm(moved.scene.light) == pytest.approx(np.linalg.norm(s.scene.light))
    assert moved.scene.light[1] > s.scene.light[1]  # dragged up: the light rises
    top = c.drag(s, button, 0, -10_000, mods).scene.light
    elevation = math.degrees(math.atan2(top[1], math.hypot(top[0], top[2])))
    assert elevation == pytest.approx(c.LIGHT_ELEVATION_LIMIT)


def test_scroll_zooms_within_limits():
    s = state()
    assert c.scroll(s, 1).scene.camera_distance < s.scene.camera_distance
    assert c.scroll(s, 100).scene.camera_distance == c.viewer_range("camera_distance")[0]
    assert c.scroll(s, -100).scene.camera_distance == c.viewer_range("camera_distance")[1]
    assert c.scroll(s, 0) is s


def test_advance_orbits_the_light_unless_paused():
    s = state()
    paused = s.replace(animate=False)
    assert c.advance(paused, 1.0) is paused
    moved = c.advance(s, 0.5)
    # It turns about the axis toward the camera: distance and the component along that
    # axis stay, and the angle about it grows by LIGHT_SPEED per second.
    axis = s.scene.eye_position() / np.linalg.norm(s.scene.eye_position())
    l0, l1 = np.array(s.scene.light), np.array(moved.scene.light)
    assert np.linalg.norm(l1) == pytest.approx(np.linalg.norm(l0))
    assert l1 @ axis == pytest.approx(l0 @ axis)
    p0, p1 = l0 - (l0 @ axis) * axis, l1 - (l1 @ axis) * axis
    turned = math.degrees(math.atan2(np.cross(p0, p1) @ axis, p0 @ p1))
    assert turned == pytest.approx(c.LIGHT_SPEED * 0.5)  # counter-clockwise about the axis
    full = s
    for _ in range(int(360 / c.LIGHT_SPEED * 10)):
        full = c.advance(full, 0.1)
    assert np.allclose(full.scene.light, s.scene.light, atol=1e-9)


# ---- HUD --------------------------------------------------------------------------------
def test_hud_lines():
    from bumpdemo.viewer.hud import hud_lines

    lines = hud_lines(state("emboss"), fps=59.6)
    assert lines[0].startswith("emboss") and "bricks" in lines[0]
    scene = Scene()
    assert f"emboss strength {scene.emboss_strength:g}" in lines[1] and "60 fps" in lines[2]
    assert "16.8 ms a frame" in lines[2]  # 1000 / 59.6: what a frame costs, beside the rate
    dot3 = "\n".join(hud_lines(state("dot3")))
    assert f"bump scale {scene.bump_scale:g}" in dot3
    assert "paused" in hud_lines(state(animate=False))[-1]
    assert hud_lines(state(hud="off")) == ()
    help_lines = hud_lines(state(hud="help"))
    assert sum("\t" in line for line in help_lines) == len(c.help_rows())
    assert "saved x.png" in hud_lines(state(message="saved x.png"))


def test_hud_shows_only_the_switches_the_technique_reads():
    from bumpdemo.viewer.hud import hud_lines

    def shown(technique):
        return " ".join(hud_lines(state(technique)))

    dot3, emboss, textured = shown("dot3"), shown("emboss"), shown("textured")
    for switch in ("profile geforce3", "precision float", "specular on", "cube map on",
                   "cube size 64", "mipmaps signed", "bump scale"):
        assert switch in dot3 and switch not in emboss and switch not in textured
    assert "emboss path three-pass" in emboss and "emboss strength" not in dot3
    assert "specular on" in shown("reference") and "cube map" not in shown("reference")
    assert len(hud_lines(state("textured"))) == 2  # technique, light: nothing else to say


def test_hud_labels_are_the_field_names():
    """Every switch the HUD shows is spelled as its scene field, '_' read as a space."""
    from bumpdemo.scene import FIELDS_BY_NAME
    from bumpdemo.techniques import registry
    from bumpdemo.viewer.hud import hud_lines

    for name, info in registry().items():
        text = " ".join(hud_lines(state(name, techniques=tuple(registry()))))
        for switch in info.switches:
            assert switch in FIELDS_BY_NAME and f"{switch.replace('_', ' ')} " in text, (
                name, switch)


@pytest.mark.parametrize(("scene", "technique", "shown", "hidden"), [
    (Scene(profile="geforce256"), "dot3", "shininess 8 (set 32, geforce256 max 8)",
     "shininess 32"),
    (Scene(shininess=20.0), "dot3", "shininess 16 (set 20, a power of 2)", "shininess 20"),
    (Scene(shininess=20.0), "reference", "shininess 20", "set 20"),
    (Scene(shininess=1e3), "dot3", "shininess 64 (set 1000, geforce3 max 64)", "shininess 1000"),
    (Scene(cube_map=False), "dot3", "cube map off", "cube size"),
    (Scene(specular=False), "dot3", "specular off", "shininess"),
    (Scene(specular=False), "perpixel", "specular off", "shininess"),
])
def test_hud_shows_what_is_in_effect(scene, technique, shown, hidden):
    from bumpdemo.viewer.hud import hud_lines, in_effect_comment

    s = state(technique).replace(scene=scene)
    text = " ".join(hud_lines(s))
    assert shown in text and hidden not in text, text
    comment = in_effect_comment(s)
    assert comment.startswith(f"# in effect for {technique}: ") and shown in comment


def test_a_key_whose_switch_the_hud_does_not_show_says_what_it_changed():
    s = press(state("emboss"), c.KEY_G)
    assert s.scene.profile == "geforce256"
    assert s.message == "profile -> geforce256 (used by dot3)"
    # every technique whose switches have it, in registry order (a contributor's too)
    users = [name for name, info in registry().items() if "specular" in info.switches]
    assert {"dot3", "perpixel", "reference"} <= set(users)
    assert press(state("emboss"), c.KEY_S).message == (
        f"specular -> off (used by {', '.join(users)})")
    assert press(state("textured"), c.KEY_EQUAL).message.startswith("bump scale -> 5 (used by")
    assert press(state("reference"), c.KEY_C).message == "cube map -> off (used by dot3)"
    assert press(state("dot3"), c.KEY_G).message == ""  # the HUD shows it
    assert press(state("dot3"), c.KEY_C).message == ""


def test_new_keys_profile_precision_vsync_reset_and_print():
    s, seen = state(), []
    for _ in PROFILE_NAMES:  # G steps through every profile and back to the first
        s = press(s, c.KEY_G)
        seen.append(s.scene.profile)
    assert state().scene.profile == PROFILE_NAMES[0] == "geforce3"
    assert seen == [*PROFILE_NAMES[1:], PROFILE_NAMES[0]] and seen[0] == "geforce256"
    s = press(state(), c.KEY_E)
    assert s.scene.precision == "geforce" and press(s, c.KEY_E).scene.precision == "float"
    s = press(state(), c.KEY_V)
    assert s.vsync is False and s.requests == ("vsync",) and "vsync off" in s.message
    home = Scene(camera_distance=5.0, camera_azimuth=10.0)
    moved = c.scroll(c.drag(state().replace(scene=home, home=home), c.MOUSE_BUTTON_LEFT, 30,
                            20), 2)
    assert moved.scene.camera_azimuth != 10.0 and moved.scene.camera_distance != 5.0
    back = press(moved.replace(scene=moved.scene.replace(light=(0, 1, 2))), c.KEY_R)
    assert (back.scene.camera_distance, back.scene.camera_azimuth,
            back.scene.camera_elevation) == (5.0, 10.0, 0.0)
    assert back.scene.light == (0.0, 1.0, 2.0)  # the light stays where it was put
    assert press(state(), c.KEY_ENTER).requests == ("print-command",)
    assert press(state(), c.KEY_KP_ENTER).requests == ("print-command",)


def test_light_marker_follows_the_light():
    from bumpdemo.viewer.hud import light_marker

    scene = Scene()
    ahead = scene.replace(light=(0.0, 0.0, 1.0))  # on the camera's axis, in front
    assert light_marker(ahead, (640, 480)) == pytest.approx((320, 240))
    x, y = light_marker(scene.replace(light=(0.5, 0.5, 1.0)), (640, 480))
    # Independent: the pinhole projection for a camera on +z looking at the origin.
    f = 240 / np.tan(np.radians(scene.fov / 2))
    assert (x, y) == pytest.approx((320 + f * 0.5 / 2.8, 240 - f * 0.5 / 2.8))
    right = light_marker(scene.replace(light=(1e6, 0.0, 1.0)), (640, 480), inset=10)
    assert right == pytest.approx((630, 240), abs=0.5)  # off screen: on the edge
    behind = light_marker(scene.replace(light=(2.0, 0.0, 9.0)), (640, 480))
    assert behind[0] == pytest.approx(640)  # behind the camera, to the right


def test_hud_does_not_hide_the_torus_at_640x480(renderer):
    """The status block and the key table's panel, as laid out at 640×480, cover none of
    the torus' pixels (its coverage rendered at the size the frame is drawn)."""
    from bumpdemo.viewer.hud import MARGIN, hud_lines, layout, rasterise

    size = (640, 480)
    for mode in ("status", "help"):
        for technique in ("dot3", "emboss"):
            text = rasterise(hud_lines(state(technique, hud=mode), fps=60.0))
            view, hud = layout(size, (text.shape[1], text.shape[0]), mode)
            renderer.render(Scene(), technique, (view[2], view[3]))
            torus = np.zeros(size[::-1], bool)
            torus[view[1]:view[1] + view[3], view[0]:view[0] + view[2]] = \
                renderer.target.read_coverage()
            assert torus.sum() > 0.15 * view[2] * view[3]
            x, y, w, h = hud
            assert not torus[y:y + h + MARGIN, x:x + w + MARGIN].any(), (mode, technique)


def test_hud_key_panel_fits_a_640x480_window_with_a_message():
    """The help panel, with the longest status (dot3's) and a key's message, fits the
    window's height at 640×480: no key row falls off the bottom."""
    from bumpdemo.viewer.hud import MARGIN, hud_lines, rasterise

    message = c.set_switch(state("dot3"), "emboss_path", "multitexture").message
    assert message
    for technique in registry():
        lines = hud_lines(state(technique, techniques=tuple(registry()), hud="help",
                                message=message), fps=60.0)
        assert rasterise(lines).shape[0] + 2 * MARGIN <= 480, technique


def test_hud_raster_is_text_on_a_translucent_box():
    from bumpdemo.viewer.hud import PANEL_FILL, rasterise

    img = rasterise(("dot3", "a\tb"))
    assert img.dtype == np.uint8 and img.ndim == 3 and img.shape[2] == 4
    assert img[0, 0, 3] == PANEL_FILL[3] and img[..., :3].max() > 200  # light text
    assert rasterise(("x",), scale=2).shape[0] > rasterise(("x",)).shape[0]


def test_hud_rasterises_only_when_the_text_changes(gl_ctx):
    from bumpdemo.viewer.hud import Hud, TexturedQuad

    quad = TexturedQuad(gl_ctx)
    hud = Hud(gl_ctx, quad)
    try:
        hud.update(("dot3", "fps 10"))
        hud.update(("dot3", "fps 10"))
        assert hud.rasterisations == 1
        first = hud.texture
        hud.update(("dot3", "fps 20"))  # the same size (tabular digits): rewritten in place
        assert hud.rasterisations == 2 and hud.texture is first
        hud.update(())
        hud.update(("dot3", "fps 20", "a longer line"))  # another size: a new texture
        assert hud.rasterisations == 3 and hud.texture is not first
    finally:
        hud.release()
        quad.release()


def test_textured_quad_presents_exactly(gl_ctx):
    """The window shows the offscreen frame pixel for pixel (flip, opaque) and the HUD on top."""
    import moderngl

    from bumpdemo.viewer.hud import TexturedQuad

    w, h = 37, 23
    rng = np.random.default_rng(3)
    frame = rng.integers(0, 256, (h, w, 4), dtype=np.uint8)  # GL row order, alpha random
    src = gl_ctx.texture((w, h), 4, frame.tobytes())
    src.filter = moderngl.NEAREST, moderngl.NEAREST
    dst = gl_ctx.simple_framebuffer((w, h), components=4)
    quad = TexturedQuad(gl_ctx)
    try:
        dst.use()
        gl_ctx.viewport = (0, 0, w, h)
        quad.draw(src, (0, 0, w, h), (w, h), flip_y=True, blend=False)
        out = np.frombuffer(dst.read(components=4), np.uint8).reshape(h, w, 4)
        assert np.array_equal(out[..., :3], frame[..., :3]) and (out[..., 3] == 255).all()
        # A HUD texture (row 0 = top) lands at the top-left corner, alpha-blended.
        hud = np.zeros((4, 6, 4), np.uint8)
        hud[0] = (255, 0, 0, 255)
        tex = gl_ctx.texture((6, 4), 4, hud.tobytes())
        tex.filter = moderngl.NEAREST, moderngl.NEAREST
        quad.draw(tex, (2, 1, 6, 4), (w, h), flip_y=False, blend=True)
        top = np.frombuffer(dst.read(components=4), np.uint8).reshape(h, w, 4)[::-1]
        assert (top[1, 2:8, :3] == (255, 0, 0)).all()
        assert np.array_equal(top[2:5, 2:8, :3], out[::-1][2:5, 2:8, :3])  # alpha 0: unchanged
        tex.release()
    finally:
        quad.release()
        src.release()
        dst.release()


# ---- files -------------------------------------------------------------------------------
def test_write_new_png_numbers_and_never_overwrites(tmp_path):
    img = np.zeros((2, 3, 3), np.uint8)
    (tmp_path / "bumpdemo-0007.png").write_bytes(b"keep")
    (tmp_path / "bumpdemo-x.png").write_bytes(b"other")
    first = write_new_png(img, screenshot_names(tmp_path))
    second = write_new_png(img, screenshot_names(tmp_path))
    assert (first.name, second.name) == ("bumpdemo-0008.png", "bumpdemo-0009.png")
    assert (tmp_path / "bumpdemo-0007.png").read_bytes() == b"keep"
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".")] == []
    assert next(screenshot_names(tmp_path / "empty")).name == "bumpdemo-0001.png"


def test_write_new_png_sheet_names(tmp_path):
    img = np.zeros((2, 3, 3), np.uint8)
    names = [write_new_png(img, sheet_names(tmp_path)).name for _ in range(3)]
    assert names == ["bumpdemo-sheet.png", "bumpdemo-sheet-1.png", "bumpdemo-sheet-2.png"]


def test_write_new_png_loses_a_race_gracefully(tmp_path, monkeypatch):
    """A name taken between the exists() check and the link is skipped, not overwritten."""
    def racing(real):  # noqa: ANN001, ANN202
        def link(src, dst, *args, **kwargs):  # noqa: ANN001, ANN202
            if Path(dst).name == "bumpdemo-sheet.png" and not Path(dst).exists():
                Path(dst).write_bytes(b"theirs")  # another process got there first
            return real(src, dst, *args, **kwargs)
        return link

    monkeypatch.setattr(os, "link", racing(os.link))  # the temporary's link to its name
    path = write_new_png(np.zeros((2, 2, 3), np.uint8), sheet_names(tmp_path))
    assert path.name == "bumpdemo-sheet-1.png"
    assert (tmp_path / "bumpdemo-sheet.png").read_bytes() == b"theirs"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bumpdemo-sheet-1.png",
                                                           "bumpdemo-sheet.png"]


def test_write_new_png_without_hard_links(tmp_path, monkeypatch):
    def no_links(src, dst, *args, **kwargs):  # noqa: ANN001, ANN202
        raise PermissionError(1, "Operation not permitted")

    monkeypatch.setattr(os, "link", no_links)
    (tmp_path / "bumpdemo-sheet.png").write_bytes(b"keep")
    path = write_new_png(np.zeros((2, 2, 3), np.uint8), sheet_names(tmp_path))
    assert path.name == "bumpdemo-sheet-1.png" and path.read_bytes()[:4] == b"\x89PNG"
    assert (tmp_path / "bumpdemo-sheet.png").read_bytes() == b"keep"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bumpdemo-sheet-1.png",
                                                           "bumpdemo-sheet.png"]


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only folders")
def test_write_new_png_read_only_folder_is_one_line(tmp_path):
    from bumpdemo.errors import BumpdemoError

    ro = tmp_path / "ro"
    ro.mkdir(mode=0o500)
    with pytest.raises(BumpdemoError, match="not writable"):
        write_new_png(np.zeros((1, 1, 3), np.uint8), screenshot_names(ro))


# ---- glfw hygiene -------------------------------------------------------------------------
def _modules_after(code: str) -> set[str]:
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    code += "\nimport sys; print(' '.join(sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env,
                         timeout=60, check=True)
    return set(out.stdout.split())


def test_glfw_is_not_imported_by_bumpdemo_the_cli_or_the_viewer_package():
    mods = _modules_after("import bumpdemo, bumpdemo.cli.view, bumpdemo.viewer, "
                          "bumpdemo.viewer.controls\n"
                          "from bumpdemo.cli import build_parser; build_parser()")
    assert "glfw" not in mods and "bumpdemo.viewer.controls" in mods


def test_glfw_is_not_imported_by_shot(renderer, tmp_path):
    out = tmp_path / "t.png"
    mods = _modules_after(f"from bumpdemo.cli import main; main(['shot', '--technique', "
                          f"'wireframe', '--size', '16x16', '--out', {str(out)!r}])")
    assert "glfw" not in mods and out.exists()
