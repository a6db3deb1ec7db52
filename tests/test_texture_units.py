"""One texture-unit count: a profile with a fifth unit is used everywhere, or refused.

The number of units comes from the profile (``HardwareProfile.texture_units``) and
the register table (``registers.TEXTURES``) only. A card with five units must get a
fifth unit in the interpreter, the GLSL compiler, the bindings and the drawn
picture; one with more units than the table has registers is refused when made.
"""

from __future__ import annotations

import numpy as np
import pytest

from bumpdemo.combiners import (
    GEFORCE3,
    RGB,
    UNSIGNED_IDENTITY,
    CombinerError,
    CombinerSetup,
    HardwareProfile,
    compile_glsl,
    evaluate,
    used_resources,
)
from bumpdemo.combiners.bindings import check_bindings, texture_targets
from bumpdemo.combiners.registers import TEXTURES, D, Register
from bumpdemo.gl.context import make_current
from bumpdemo.scene import Scene
from bumpdemo.techniques.combiner_setup import CombinerSetupTechnique

FIVE_UNITS = HardwareProfile("five-unit card", general_combiners=8, texture_units=5)
TEXTURE4 = Register.TEXTURE4


def _showing(profile: HardwareProfile, reg: Register):  # noqa: ANN202
    """A setup whose output is texture register ``reg``, unchanged."""
    cfg = CombinerSetup(profile)
    cfg.final_input(variable=D, reg=reg, mapping=UNSIGNED_IDENTITY, usage=RGB)
    return cfg.build()


def test_a_profile_has_the_units_it_says_and_no_more_than_the_register_table():
    assert FIVE_UNITS.textures == TEXTURES[:5]
    assert GEFORCE3.textures == TEXTURES[:4]
    with pytest.raises(ValueError, match=rf"texture_units must be 1 \.\. {len(TEXTURES)} "
                                         r"\(the register table has TEXTURE0 \.\. TEXTURE7\)"):
        HardwareProfile("too many", general_combiners=8, texture_units=len(TEXTURES) + 1)
    with pytest.raises(ValueError, match="texture_units"):
        HardwareProfile("none", general_combiners=2, texture_units=0)


def test_a_fifth_unit_is_refused_on_a_four_unit_card():
    cfg = CombinerSetup(GEFORCE3)
    with pytest.raises(CombinerError, match=r"TEXTURE4 needs texture unit 4, but GeForce3 "
                                            r"has 4 texture units \(TEXTURE0..3\)"):
        cfg.final_input(variable=D, reg=TEXTURE4, mapping=UNSIGNED_IDENTITY, usage=RGB)
    with pytest.raises(CombinerError, match="texture unit 4: GeForce3 has 4 texture units"):
        check_bindings(_showing(GEFORCE3, Register.TEXTURE0), {0: "colour", 4: "colour"})


def test_the_interpreter_reads_the_fifth_unit_and_refuses_to_invent_it():
    config = _showing(FIVE_UNITS, TEXTURE4)
    texel = np.array([[0.25, 0.5, 0.75, 1.0]])
    np.testing.assert_allclose(evaluate(config, {TEXTURE4: texel})[..., :3], texel[..., :3])
    with pytest.raises(CombinerError, match="reads TEXTURE4; pass them"):
        evaluate(config, {Register.TEXTURE0: texel})  # not zeros for the missing unit


def test_the_glsl_compiler_and_the_bindings_use_the_fifth_unit():
    config = _showing(FIVE_UNITS, TEXTURE4)
    targets = texture_targets({4: "colour"})
    assert targets[4] == "2d" and len(targets) == len(TEXTURES)
    check_bindings(config, {4: "colour"})
    with pytest.raises(CombinerError, match="reads TEXTURE4, but unit 4 is bound to none"):
        check_bindings(config, {0: "colour"})
    source = compile_glsl(config, targets)
    assert "uniform sampler2D u_texture4;" in source and "in vec4 v_texcoord4;" in source
    assert used_resources(config, targets).samplers == ("u_texture4",)
    with pytest.raises(CombinerError, match=r"texture_targets\[4\] is None"):
        compile_glsl(config, ("2d",) * 4)
    with pytest.raises(CombinerError, match="at most 8 entries"):
        compile_glsl(config, ("2d",) * 9)


def test_the_fifth_unit_is_drawn(renderer):
    """The colour texture on unit 4 of a five-unit card draws the same torus as on
    unit 0 of a GeForce3: the vertex shader gives unit 4 its coordinates and the
    technique binds its texture."""
    scene = Scene()
    pictures = []
    make_current(renderer.ctx)  # the techniques compile on it (another test's may be current)
    for profile, reg, unit in ((GEFORCE3, Register.TEXTURE0, 0), (FIVE_UNITS, TEXTURE4, 4)):
        name = f"combiner-setup-unit{unit}"
        renderer.add_technique(CombinerSetupTechnique(
            renderer.ctx, renderer.resources, _showing(profile, reg), {unit: "colour"}), name)
        pictures.append(renderer.render(scene, name, (64, 48)))
    on_unit0, on_unit4 = pictures
    assert on_unit0.max() > 100  # the colour texture, not black
    np.testing.assert_array_equal(on_unit4, on_unit0)
    # The `bumpdemo combiners --out` path draws it the same way.
    from bumpdemo.cli.combiners import render_setup
    np.testing.assert_array_equal(
        render_setup(_showing(FIVE_UNITS, TEXTURE4), {4: "colour"}, size=(64, 48)), on_unit0)


def test_an_rc_script_round_trips_on_a_five_unit_card():
    from bumpdemo.combiners import rc_source
    from bumpdemo.readers import parse_rc

    config = _showing(FIVE_UNITS, TEXTURE4)
    assert "tex4" in rc_source(config)
    assert parse_rc(rc_source(config), profile=FIVE_UNITS) == config
    with pytest.raises(CombinerError, match="TEXTURE4 needs texture unit 4, but GeForce3"):
        parse_rc(rc_source(config), profile=GEFORCE3)


def test_a_source_may_be_spelt_color_or_colour(renderer):
    """``color`` is ``colour`` wherever a source is named; other names are refused with
    the list."""
    from bumpdemo.combiners.bindings import canonical_bindings, source_name

    assert source_name("color") == source_name("colour") == "colour"
    assert canonical_bindings({0: "color", 1: "cube:L"}) == {0: "colour", 1: "cube:L"}
    config = _showing(GEFORCE3, Register.TEXTURE0)
    assert texture_targets({0: "color"}) == texture_targets({0: "colour"})
    check_bindings(config, {0: "color"})
    with pytest.raises(CombinerError, match=r"unknown texture source 'colr' for unit 0 "
                                            r"\(did you mean 'color' or 'colour'\?\); "
                                            r"choose one of normalmap, colour, "):
        check_bindings(config, {0: "colr"})
    make_current(renderer.ctx)
    pictures = []
    for spelling in ("colour", "color"):
        name = f"combiner-setup-{spelling}"
        renderer.add_technique(CombinerSetupTechnique(
            renderer.ctx, renderer.resources, config, {0: spelling}), name)
        pictures.append(renderer.render(Scene(), name, (32, 24)))
    np.testing.assert_array_equal(*pictures)
