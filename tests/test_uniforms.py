"""Per-frame uniforms: one shared list, and a loud error for a uniform nobody gave.

moderngl leaves an unset uniform at zero; :func:`bumpdemo.techniques.base.set_uniforms`
refuses that. These tests show it does for every program of every technique, and that
a scene field added to the exact formula reaches all of them from the one place."""

from __future__ import annotations

import dataclasses
import re

import moderngl
import numpy as np
import pytest

from bumpdemo.combiners.bindings import DEFAULT_BINDINGS
from bumpdemo.combiners.profiles import GEFORCE3
from bumpdemo.errors import BumpdemoError
from bumpdemo.gl import programs
from bumpdemo.gl.context import make_current
from bumpdemo.gl.programs import load_program
from bumpdemo.report.stages import STEP_TECHNIQUES, install
from bumpdemo.scene import Scene
from bumpdemo.techniques import TECHNIQUES
from bumpdemo.techniques.base import (
    SCENE_UNIFORMS,
    Frame,
    MissingUniform,
    active_uniforms,
    frame_uniforms,
    set_uniforms,
)
from bumpdemo.techniques.combiner_setup import CombinerSetupTechnique
from bumpdemo.techniques.dot3.program import build_passes
from bumpdemo.techniques.reference.technique import Reference

SIZE = (48, 40)

#: Scenes that between them run every pass and program variant of every technique:
#: dot3's one- and three-pass plans, with and without specular and the cube map, at
#: both precisions and both mip chains; emboss' three-pass and multitexture paths.
SCENES = {
    "default": Scene(),
    "geforce256": Scene(profile="geforce256"),
    "no-specular": Scene(specular=False),
    "no-cube-map": Scene(cube_map=False),
    "geforce-precision": Scene(precision="geforce", mipmaps="naive"),
    "geforce256-no-specular": Scene(profile="geforce256", specular=False, cube_map=False),
    "geforce256-no-cube-map": Scene(profile="geforce256", cube_map=False),
    "multitexture": Scene(emboss_path="multitexture"),
}

_FRAG_WITH = """#version 330 core
uniform sampler2D u_color_map;
uniform float u_forgotten;
uniform float u_unread;        // declared, never read: the compiler drops it
{extra}
in vec2 v_texcoord;
out vec4 frag_color;
void main() {{ frag_color = texture(u_color_map, v_texcoord) * u_forgotten{use}; }}
"""


def _program(ctx: moderngl.Context, extra: str = "", use: str = "") -> moderngl.Program:
    return load_program(ctx, "textured/textured.vert",
                        fragment_source=_FRAG_WITH.format(extra=extra, use=use))


def test_a_declared_uniform_nobody_gave_is_an_error_naming_it(renderer):
    prog = _program(renderer.ctx)
    try:
        frame = Frame.of(Scene(), SIZE)
        with pytest.raises(MissingUniform, match=r"^textured/textured\.vert \+ <generated "
                                                 r"fragment shader> declares uniform "
                                                 r"u_forgotten but .* would read 0"):
            set_uniforms(prog, **frame_uniforms(frame), u_color_map=0)
        assert issubclass(MissingUniform, BumpdemoError)
        # Given, it works; a value for a uniform the compiler dropped stays allowed.
        assert "u_unread" not in active_uniforms(prog)
        set_uniforms(prog, **frame_uniforms(frame), u_color_map=0, u_forgotten=0.5,
                     u_unread=1.0, u_no_such_uniform=(1.0, 2.0))
        assert prog["u_forgotten"].value == 0.5
    finally:
        prog.release()


def test_a_sampler_nobody_bound_is_an_error_too(renderer):
    prog = _program(renderer.ctx, "uniform sampler2D u_gloss_map;",
                    " * texture(u_gloss_map, v_texcoord).r")
    try:
        frame = Frame.of(Scene(), SIZE)
        with pytest.raises(MissingUniform, match="u_gloss_map"):
            set_uniforms(prog, **frame_uniforms(frame), u_color_map=0, u_forgotten=1.0)
    finally:
        prog.release()


def test_nothing_is_set_when_one_is_missing(renderer):
    """The check comes first: a refused call leaves the program as it was."""
    prog = _program(renderer.ctx)
    try:
        with pytest.raises(MissingUniform):
            set_uniforms(prog, u_color_map=3, u_ambient=0.7)
        assert prog["u_color_map"].value == 0
    finally:
        prog.release()


def test_frame_uniforms_refuses_an_override_of_a_name_it_does_not_share():
    with pytest.raises(TypeError, match="u_shinyness"):
        frame_uniforms(Frame.of(Scene(), SIZE), u_shinyness=8.0)


def _every_drawable(renderer) -> list[str]:  # noqa: ANN001
    """All registry techniques, the float-uniform reference, the budget steps and a
    pasted combiner setup (the Dot3 one on its default bindings), on ``renderer``."""
    make_current(renderer.ctx)  # they compile on it (another renderer's may be current)
    install(renderer)
    if not renderer.has_technique("reference-float"):
        renderer.add_technique(Reference(renderer.ctx, renderer.resources, fp64=False),
                               "reference-float")
    if not renderer.has_technique("combiner-setup"):
        config = build_passes(GEFORCE3)[0].config
        renderer.add_technique(CombinerSetupTechnique(renderer.ctx, renderer.resources,
                                                      config, DEFAULT_BINDINGS))
    return [*TECHNIQUES, "reference-float", *STEP_TECHNIQUES, "combiner-setup"]


@pytest.fixture
def drawn_programs(monkeypatch: pytest.MonkeyPatch) -> list[moderngl.Program]:
    """Every program a vertex array draws with, while the test runs."""
    drawn: list[moderngl.Program] = []
    real = moderngl.VertexArray.render

    def render(self, *args, **kwargs):  # noqa: ANN001, ANN002, ANN003, ANN202
        drawn.append(self.program)
        return real(self, *args, **kwargs)

    monkeypatch.setattr(moderngl.VertexArray, "render", render)
    return drawn


@pytest.mark.parametrize("variant", SCENES)
def test_every_program_of_every_technique_is_given_all_its_uniforms(renderer, variant,
                                                                    drawn_programs):
    """Drawing raises MissingUniform if any pass forgets one; and no program is drawn
    without :func:`set_uniforms` having checked it (its cache is made there)."""
    scene = SCENES[variant]
    for name in _every_drawable(renderer):
        drawn_programs.clear()
        image = renderer.render(scene, name, SIZE)
        assert drawn_programs, name
        for prog in drawn_programs:
            assert isinstance(prog.extra, dict) and "active" in prog.extra, (
                f"{name}: a program was drawn without set_uniforms")
        assert (image != image[0, 0]).any(), f"{name} drew nothing on {variant}"


_GAIN_DECLARATION = "uniform float u_test_gain;\n"


def _with_a_new_field(original):  # noqa: ANN001, ANN202
    """``programs._read`` with a new scene field read by the exact formula: the lit
    factor is multiplied by ``u_test_gain``."""

    def read(name: str) -> str:
        text = original(name)
        if name == "common/exact_shading.glsl":
            # shade_terms' return value, whatever it says, times the gain
            text, n = re.subn(r"(\nvec3 shade_terms\(.*?\n    return )([^;]*);",
                              r"\1(\2) * u_test_gain;", text, count=1, flags=re.S)
            assert n == 1, "shade_terms() and its return line are not where expected"
            text = _GAIN_DECLARATION + text
        return text

    return read


def test_a_scene_field_added_to_the_exact_formula_reaches_every_program_that_reads_it(
        renderer, make_renderer, monkeypatch: pytest.MonkeyPatch):
    """The change of issue 18: a shader reads a new scene field. Until the field is in
    the one shared list every program that declares it refuses to draw — ``perpixel``,
    ``reference`` and the budget's steps alike (a step with its own list once drew
    with a silent 0 and moved the budget's "per-vertex" step from 0.21 to 1.54 RMSE).
    Once added there, all of them draw it: with a gain of 1 exactly the picture of
    today."""
    readers = ["perpixel", "reference", "reference-float", "step:per-vertex", "step:8-bit",
               "step:cube", "step:exponent"]
    scene = Scene()
    before = {}
    _every_drawable(renderer)
    for name in readers:
        before[name] = renderer.render(scene, name, SIZE)

    monkeypatch.setattr(programs, "_read", _with_a_new_field(programs._read))
    fresh = make_renderer()
    try:
        names = _every_drawable(fresh)
        for name in readers:
            with pytest.raises(MissingUniform, match="u_test_gain"):
                fresh.render(scene, name, SIZE)
        monkeypatch.setitem(SCENE_UNIFORMS, "u_test_gain", lambda s: 1.0)
        for name in names:  # every technique draws; the readers as before, to the byte
            image = fresh.render(scene, name, SIZE)
            if name in before:
                np.testing.assert_array_equal(image, before[name], err_msg=name)
        monkeypatch.setitem(SCENE_UNIFORMS, "u_test_gain", lambda s: 0.5)
        for name in readers:  # and the value is really read, by every reader
            dimmer = fresh.render(scene, name, SIZE).astype(int)
            torus = (before[name] != before[name][0, 0]).any(axis=-1)  # not the background
            assert dimmer[torus].sum() < 0.7 * before[name][torus].astype(int).sum(), name
    finally:
        fresh.close()


def test_scene_uniforms_cover_every_scene_value_the_shared_shaders_declare():
    """Each ``uniform`` of the shared formula files is in the one shared list (or is a
    frame value), so a technique cannot be the only one that knows it."""
    shared = set(frame_uniforms(Frame.of(Scene(), SIZE)))
    for name in ("common/exact_shading.glsl", "common/lighting.glsl",
                 "common/transform.glsl"):
        for line in programs._read(name).splitlines():
            words = line.split()
            if words[:1] == ["uniform"]:
                assert words[2].rstrip(";") in shared, (
                    f"shaders/{name} declares {words[2].rstrip(';')}, which no entry of "
                    "SCENE_UNIFORMS (techniques/base.py) gives: add one")


def test_scene_uniforms_are_scene_fields():
    """Only scene fields (and values derived from them) feed the shared list."""
    fields = {f.name for f in dataclasses.fields(Scene)}
    for uniform in SCENE_UNIFORMS:
        assert uniform.removeprefix("u_") in fields, uniform


def test_the_numpy_twin_takes_every_shared_scene_uniform():
    """A field in :data:`SCENE_UNIFORMS` (what the shaders read) must also be an
    argument of the NumPy twin the oracles compute with, or this fails."""
    import inspect

    from bumpdemo.shading.per_pixel import shade_dot3
    from tests.helpers import TWIN_ARGUMENTS, twin_arguments

    for uniform in SCENE_UNIFORMS:
        assert uniform in TWIN_ARGUMENTS, (
            f"SCENE_UNIFORMS has {uniform}, but tests/helpers.py TWIN_ARGUMENTS does not say "
            "which argument of shading/per_pixel.py shade_dot3 takes it: add it there")
    extra = set(TWIN_ARGUMENTS) - set(SCENE_UNIFORMS)
    assert not extra, f"tests/helpers.py TWIN_ARGUMENTS has {extra}, not in SCENE_UNIFORMS"
    parameters = inspect.signature(shade_dot3).parameters
    for uniform, argument in TWIN_ARGUMENTS.items():
        assert argument in parameters, (
            f"TWIN_ARGUMENTS gives {uniform} to shade_dot3's {argument!r}, which "
            "bumpdemo/shading/per_pixel.py shade_dot3 does not take: add that argument")
    scene = Scene(ambient=0.25, shininess=12.0, specular=False, light_color=(0.5, 1.0, 0.75))
    args = twin_arguments(scene)
    assert (args["ambient"], args["shininess"], args["specular"]) == (0.25, 12.0, False)
    np.testing.assert_array_equal(args["color_l"], (0.5, 1.0, 0.75))
