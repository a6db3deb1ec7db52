"""reference's modes show (HUD, notes) the settings each reads: mirror and offset draw
no specular term, so specular and shininess are neither shown nor counted as read there.

What a mode reads is checked against its linked GLSL program's active uniforms."""

from __future__ import annotations

import pytest

from bumpdemo.scene import Scene
from bumpdemo.techniques import effective_settings, technique_names
from bumpdemo.techniques.base import active_uniforms
from bumpdemo.techniques.unused import unused_settings
from bumpdemo.viewer import controls as c
from bumpdemo.viewer.controls import ViewState
from tests.helpers import run_bumpdemo

SPECULAR_UNIFORMS = {"specular": "u_specular", "shininess": "u_shininess"}


@pytest.mark.parametrize("mode", ["exact", "mirror", "offset", "brdf"])
def test_a_mode_shows_the_specular_settings_exactly_where_its_program_reads_them(
        renderer, gl_ctx, mode):
    scene = Scene(reference_mode=mode, shininess=8.0)
    shown = [s.field for s in effective_settings(scene, "reference")]
    reference = renderer.technique("reference")
    prog = reference.prog if mode == "exact" else reference.mode(mode).prog
    read = set(active_uniforms(prog))
    for field, uniform in SPECULAR_UNIFORMS.items():
        assert (field in shown) == (uniform in read), (mode, field, shown)
    assert "bump_scale" in shown and "reference_mode" in shown
    if mode in ("mirror", "offset"):
        assert "specular" not in shown and "environment" in shown


def test_shininess_set_with_the_offset_mode_is_noted_as_unread(tmp_path):
    scene = Scene(reference_mode="offset", shininess=8.0)
    line = ("reference does not read shininess=8 with reference_mode=offset; the picture "
            "is as without it")
    assert unused_settings(scene, ["reference_mode", "shininess"], ["reference"]) == [line]
    assert unused_settings(scene.replace(reference_mode="mirror"), ["shininess"],
                           ["reference"]) == [line.replace("offset", "mirror")]
    # dot3 reads it: nothing is left out of the picture pair
    assert unused_settings(scene, ["shininess"], ["reference", "dot3"]) == []
    assert unused_settings(scene.replace(reference_mode="exact"), ["shininess"],
                           ["reference"]) == []
    proc = run_bumpdemo("shot", "-s", "16", "-o", tmp_path / "x.png", "-t", "reference",
                        "--set", "reference_mode=offset", "--set", "shininess=8")
    assert proc.returncode == 0, proc.stderr
    assert f"bumpdemo: note: {line}" in proc.stderr.splitlines()


def test_the_viewer_answers_a_shininess_key_in_the_offset_mode():
    state = ViewState(scene=Scene(reference_mode="offset"), technique="reference",
                      techniques=technique_names())
    message = c.set_switch(state, "shininess", 8.0).message
    assert message == "shininess 8 (not read with reference_mode=offset)"
