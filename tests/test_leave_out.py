"""Leave out, visibly (issue 33): ``shot``, ``turntable`` and the sheet say in a
``bumpdemo: note:`` line which fields the user set that no chosen technique reads, or
that one draws otherwise than asked; defaults and ``--quiet`` print nothing."""

from __future__ import annotations

import pytest

from bumpdemo.scene import FIELDS, Scene
from bumpdemo.techniques import effective_settings, readers, technique_names
from bumpdemo.techniques.unused import unused_settings
from tests.helpers import run_bumpdemo

NOTE = "bumpdemo: note: "


def notes(stderr: str) -> list[str]:
    return [line.removeprefix(NOTE) for line in stderr.splitlines() if line.startswith(NOTE)]


def shot(tmp_path, *args: str) -> list[str]:
    """The notes of ``shot ARGS`` on a tiny frame (which must succeed)."""
    proc = run_bumpdemo("shot", "-s", "16", "-o", tmp_path / "x.png", *args)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == str(tmp_path / "x.png")
    return notes(proc.stderr)


# ---- the decision: unused_settings (no GL) ----------------------------------------
def test_a_field_the_technique_does_not_read_is_named_with_who_reads_it():
    assert unused_settings(Scene(bump_scale=20), ["bump_scale"], ["emboss"]) == [
        "emboss does not read bump_scale=20; the picture is as without it (dot3, "
        "perpixel, reference, reflect, embm and lut read it)"]


def test_dot3s_power_of_two_exponent_is_said_in_the_huds_words():
    scene = Scene(shininess=33)
    hud = {s.field: s.text() for s in effective_settings(scene, "dot3")}["shininess"]
    assert hud == "shininess 32 (set 33, a power of 2)"
    assert unused_settings(scene, ["shininess"], ["dot3"]) == [f"dot3 draws {hud}"]
    # perpixel and reference draw 33; dot3 in the sheet still draws 32
    assert unused_settings(scene, ["shininess"], technique_names()) == [f"dot3 draws {hud}"]
    assert unused_settings(scene, ["shininess"], ["perpixel", "reference"]) == []


def test_a_switch_without_effect_names_the_switch_it_needs():
    scene = Scene(cube_map=False, cube_size=8)
    line = "dot3 does not read cube_size=8 while cube_map is off; the picture is as without it"
    assert unused_settings(scene, ["cube_map", "cube_size"], ["dot3"]) == [line]
    assert unused_settings(scene, ["cube_map", "cube_size"], technique_names()) == [line]
    off = Scene(specular=False, shininess=8)
    assert unused_settings(off, ["specular", "shininess"], technique_names()) == [
        "dot3, perpixel, reference and lut do not read shininess=8 while specular is off; the "
        "picture is as without it"]


def test_defaults_and_fields_not_set_print_nothing():
    assert unused_settings(Scene(), [], technique_names()) == []
    # set to its default value: the picture is the same whoever reads it
    assert unused_settings(Scene(), ["bump_scale", "cube_size"], ["emboss"]) == []
    # changed but not set by the user (a caller's base scene): not the user's to hear
    assert unused_settings(Scene(bump_scale=20), [], ["emboss"]) == []


def test_a_default_set_explicitly_and_drawn_otherwise_is_still_said():
    """shininess=32 asked for on a GeForce 256 is drawn as 8: not what was asked."""
    scene = Scene(shininess=32, profile="geforce256")
    assert unused_settings(scene, ["shininess", "profile"], ["dot3"]) == [
        "dot3 draws shininess 8 (set 32, geforce256 max 8)"]
    assert unused_settings(scene, ["profile"], ["dot3"]) == []  # the exponent not asked for


@pytest.mark.parametrize("f", [f for f in FIELDS if f.shared], ids=lambda f: f.name)
def test_a_field_every_technique_reads_prints_nothing(f):
    assert readers(f.name) == ()
    assert unused_settings(Scene(), [f.name], ["wireframe"]) == []


def test_a_field_one_chosen_technique_reads_prints_nothing():
    scene = Scene(bump_scale=20, emboss_strength=0.02, profile="geforce256")
    fields = ["bump_scale", "emboss_strength", "profile"]
    assert unused_settings(scene, fields, ["dot3", "emboss"]) == []
    assert unused_settings(scene, fields, technique_names()) == []
    assert unused_settings(scene, fields, ["emboss", "textured"]) == [
        "emboss and textured do not read bump_scale=20; the picture is as without it "
        "(dot3, perpixel, reference, reflect, embm and lut read it)",
        "emboss and textured do not read profile=geforce256; the picture is as without it "
        "(dot3 reads it)"]


# ---- the commands ---------------------------------------------------------------
def test_shot_notes_the_issues_three_examples(tmp_path):
    assert shot(tmp_path, "-t", "emboss", "--set", "bump_scale=20") == [
        "emboss does not read bump_scale=20; the picture is as without it (dot3, "
        "perpixel, reference, reflect, embm and lut read it)"]
    assert shot(tmp_path, "-t", "dot3", "--set", "shininess=33") == [
        "dot3 draws shininess 32 (set 33, a power of 2)"]
    assert shot(tmp_path, "-t", "dot3", "--set", "cube_map=off", "--set", "cube_size=8") == [
        "dot3 does not read cube_size=8 while cube_map is off; the picture is as without it"]


def test_quiet_silences_the_notes(tmp_path):
    proc = run_bumpdemo("shot", "-q", "-t", "emboss", "--set", "bump_scale=20", "-s", "16",
                        "-o", tmp_path / "x.png")
    assert proc.returncode == 0 and proc.stderr == ""
    proc = run_bumpdemo("turntable", "--quiet", "-t", "emboss", "--set", "bump_scale=20",
                        "-s", "8", "--frames", "1", "--fps", "100", "-o", tmp_path / "t.gif")
    assert proc.returncode == 0 and NOTE not in proc.stderr  # the --fps note too


def test_shot_with_defaults_or_fields_read_prints_nothing(tmp_path):
    assert shot(tmp_path, "-t", "dot3") == []
    assert shot(tmp_path, "-t", "emboss", "--set", "emboss_strength=0.02",
                "--light", "-1,1,2", "--heightfield", "rivets") == []


def test_a_scene_file_counts_as_set(tmp_path):
    (tmp_path / "s.toml").write_text("bump_scale = 20\nemboss_path = 'multitexture'\n",
                                     encoding="utf-8")
    assert shot(tmp_path, "-t", "dot3", "--scene", tmp_path / "s.toml") == [
        "dot3 does not read emboss_path=multitexture; the picture is as without it "
        "(emboss reads it)"]


def test_the_sheet_and_a_diff_note_only_what_none_of_theirs_reads(tmp_path):
    # -t all: every switch has a reader in the sheet, so only a switch without effect
    assert shot(tmp_path, "-t", "all", "--set", "bump_scale=20", "--set", "cube_map=off",
                "--set", "cube_size=8") == [
        "dot3 does not read cube_size=8 while cube_map is off; the picture is as without it"]
    # a heat map draws the technique and its base: the base reads bump_scale
    assert shot(tmp_path, "-t", "emboss", "--diff", "--set", "bump_scale=20") == []


def test_turntable_notes_for_its_techniques(tmp_path):
    args = ("turntable", "-s", "8", "--frames", "1", "-o", tmp_path / "t.gif")
    proc = run_bumpdemo(*args, "-t", "emboss,textured", "--set", "bump_scale=20")
    assert proc.returncode == 0, proc.stderr
    assert notes(proc.stderr) == [
        "emboss and textured do not read bump_scale=20; the picture is as without it "
        "(dot3, perpixel, reference, reflect, embm and lut read it)"]
    proc = run_bumpdemo(*args, "-t", "dot3,emboss", "--set", "bump_scale=20")
    assert proc.returncode == 0 and notes(proc.stderr) == []
