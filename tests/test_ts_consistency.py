"""Texture shader consistency (tables 3.A and 3.B, the rules of 3.8.13.1) and the unit
restrictions of 3.8.13.2: each rule makes its stage inconsistent, the report names it,
and an inconsistent stage behaves as NONE (0,0,0,0)."""

from __future__ import annotations

import numpy as np
import pytest

from bumpdemo.texture_shaders import (
    Filter,
    InternalFormat,
    Operation,
    Target,
    Texture,
    check,
    gl_errors,
    initial_state,
    run,
    stages,
)

Op = Operation
F = InternalFormat


def t2d(fmt: InternalFormat = F.RGBA8, size: int = 2, **kw) -> Texture:
    n = len(fmt.components)
    return Texture(Target.TEXTURE_2D, fmt, (np.full((size, size, n), 0.5),), **kw)


def cube(fmt: InternalFormat = F.RGB8) -> Texture:
    return Texture(Target.TEXTURE_CUBE_MAP, fmt, (np.full((6, 2, 2, 3), 0.5),))


def reasons(state, textures) -> list[str | None]:
    return [r.reason for r in check(state, textures)]


def test_initial_state_is_consistent():
    assert all(r.consistent for r in check(initial_state(), [None] * 4))


@pytest.mark.parametrize(("unit", "op"), [
    (0, Op.DOT_PRODUCT), (0, Op.OFFSET_TEXTURE_2D), (0, Op.DEPENDENT_GB_TEXTURE_2D),
    (1, Op.DOT_PRODUCT_TEXTURE_2D), (1, Op.DOT_PRODUCT_DEPTH_REPLACE),
    (2, Op.DOT_PRODUCT_REFLECT_CUBE_MAP), (2, Op.DOT_PRODUCT_TEXTURE_3D),
    (3, Op.DOT_PRODUCT), (3, Op.DOT_PRODUCT_DIFFUSE_CUBE_MAP),
])
def test_unit_restrictions(unit, op):
    state = initial_state().with_stage(unit, operation=op)
    errors = gl_errors(state)
    assert len(errors) == 1 and f"unit {unit}" in errors[0] and op.gl_name in errors[0]
    assert not check(state, [t2d()] * 4)[unit].consistent


def test_unit_restrictions_allow_the_rest():
    state = stages(Op.TEXTURE_2D, Op.DOT_PRODUCT, Op.DOT_PRODUCT, Op.DOT_PRODUCT_TEXTURE_3D)
    assert gl_errors(state) == ()


def test_missing_or_incomplete_textures():
    state = stages(Op.TEXTURE_2D, Op.TEXTURE_2D, Op.TEXTURE_2D, Op.TEXTURE_CUBE_MAP)
    one_level = t2d(min_filter=Filter.LINEAR_MIPMAP_LINEAR)  # needs 2x2 and 1x1 too
    npot = Texture(Target.TEXTURE_2D, F.RGB8, (np.zeros((3, 2, 3)),))
    got = reasons(state, [None, one_level, npot, t2d()])
    assert "no GL_TEXTURE_2D texture is bound" in got[0]
    assert "mipmap pyramid" in got[1]
    assert "power of two" in got[2]
    assert "is GL_TEXTURE_2D, not GL_TEXTURE_CUBE_MAP_ARB" in got[3]


def test_an_inconsistent_stage_operates_as_none():
    state = stages(Op.TEXTURE_2D)
    texcoords = np.full((3, 4, 4), 0.5)
    result = run(state, texcoords, [None] * 4)
    assert not result.reports[0].consistent and result.reports[0].effective is Op.NONE
    np.testing.assert_array_equal(result.rgba, 0.0)


def test_rectangle_rules():
    rect = Texture(Target.TEXTURE_RECTANGLE, F.RGB8, (np.zeros((3, 5, 3)),),
                   min_filter=Filter.LINEAR_MIPMAP_NEAREST)
    assert "cannot use GL_LINEAR_MIPMAP_NEAREST" in reasons(
        stages(Op.TEXTURE_RECTANGLE), [rect, None, None, None])[0]


@pytest.mark.parametrize(("prev", "needle"), [
    (t2d(F.SIGNED_RGB8_UNSIGNED_ALPHA8), "mixed signedness"),
    (t2d(F.DSDT8_MAG8_INTENSITY8), "not RGBA or HILO"),
    (t2d(F.DSDT8), "not RGBA or HILO"),
])
def test_dot_product_needs_rgba_or_hilo_of_one_signedness(prev, needle):
    state = stages(Op.TEXTURE_2D, Op.DOT_PRODUCT, Op.DOT_PRODUCT_TEXTURE_2D)
    got = reasons(state, [prev, None, t2d(), None])
    assert needle in got[1]
    assert got[2] is not None  # reads the same input, and follows unit 1


def test_previous_input_rules():
    # the previous input is DOT_PRODUCT
    s = stages(Op.TEXTURE_2D, Op.DOT_PRODUCT, Op.DOT_PRODUCT_TEXTURE_2D).with_stage(
        2, previous_texture_input=1)
    assert "is DOT_PRODUCT_NV" in reasons(s, [t2d(), None, t2d(), None])[2]
    # the previous input's result is invalid (NONE, CULL_FRAGMENT)
    for first in (Op.NONE, Op.CULL_FRAGMENT):
        s = stages(first, Op.DOT_PRODUCT, Op.DOT_PRODUCT_TEXTURE_2D)
        assert "is invalid" in reasons(s, [None, None, t2d(), None])[1]
    # the previous input must be an earlier unit
    s = stages(Op.TEXTURE_2D, Op.DEPENDENT_AR_TEXTURE_2D).with_stage(
        1, previous_texture_input=1)
    assert "not an earlier unit" in reasons(s, [t2d(), t2d(), None, None])[1]
    # PASS_THROUGH gives an unsigned RGBA result a dot product may read
    s = stages(Op.PASS_THROUGH, Op.DOT_PRODUCT, Op.DOT_PRODUCT_TEXTURE_2D)
    assert all(r.consistent for r in check(s, [None, None, t2d(), None]))


def test_offset_rules():
    state = stages(Op.TEXTURE_2D, Op.OFFSET_TEXTURE_2D)
    assert check(state, [t2d(F.DSDT8), t2d(), None, None])[1].consistent
    assert "must be GL_DSDT_NV or" in reasons(state, [t2d(F.RGB8), t2d(), None, None])[1]
    scale = stages(Op.TEXTURE_2D, Op.OFFSET_TEXTURE_2D_SCALE)
    assert check(scale, [t2d(F.DSDT8_MAG8), t2d(), None, None])[1].consistent
    assert "must be GL_DSDT_MAG_NV or" in reasons(scale, [t2d(F.DSDT8), t2d(), None, None])[1]
    assert "signed components" in reasons(
        scale, [t2d(F.DSDT8_MAG8), t2d(F.SIGNED_RGBA8), None, None])[1]
    assert "not an RGBA format type" in reasons(
        scale, [t2d(F.DSDT8_MAG8), t2d(F.HILO16), None, None])[1]


def test_dependent_rules():
    state = stages(Op.TEXTURE_2D, Op.DEPENDENT_AR_TEXTURE_2D)
    assert check(state, [t2d(F.RGBA8), t2d(), None, None])[1].consistent
    assert "all-unsigned" in reasons(state, [t2d(F.SIGNED_RGBA8), t2d(), None, None])[1]
    assert "not an RGBA" in reasons(state, [t2d(F.HILO16), t2d(), None, None])[1]
    assert "not an RGBA" in reasons(state, [t2d(F.DSDT8_MAG8_INTENSITY8), t2d(), None,
                                            None])[1]


def test_neighbour_rules():
    s = stages(Op.TEXTURE_2D, Op.TEXTURE_2D, Op.DOT_PRODUCT_TEXTURE_2D)
    assert "the i-1 stage (unit 1) is GL_TEXTURE_2D" in reasons(s, [t2d()] * 3 + [None])[2]
    s = stages(Op.TEXTURE_2D, Op.DOT_PRODUCT, Op.DOT_PRODUCT_DIFFUSE_CUBE_MAP,
               Op.DOT_PRODUCT_TEXTURE_CUBE_MAP)
    got = reasons(s, [t2d(), None, cube(), cube()])
    assert "the i+1 stage (unit 3) is GL_DOT_PRODUCT_TEXTURE_CUBE_MAP_NV" in got[2]
    assert "the i-1 stage (unit 2) is GL_DOT_PRODUCT_DIFFUSE_CUBE_MAP_NV" in got[3]


def test_diffuse_and_reflect_stand_or_fall_together():
    s = stages(Op.TEXTURE_2D, Op.DOT_PRODUCT, Op.DOT_PRODUCT_DIFFUSE_CUBE_MAP,
               Op.DOT_PRODUCT_REFLECT_CUBE_MAP)
    assert all(r.consistent for r in check(s, [t2d(), None, cube(), cube()]))
    got = check(s, [t2d(), None, cube(), None])  # the reflect stage lacks its cube map
    assert "no GL_TEXTURE_CUBE_MAP_ARB texture" in got[3].reason
    assert "the i+1 stage (unit 3) is not consistent" in got[2].reason
    assert [r.consistent for r in got] == [True, True, False, False]


@pytest.mark.parametrize("k", [1, 2])
def test_reflect_must_not_read_its_own_dot_products(k):
    s = stages(Op.TEXTURE_2D, Op.DOT_PRODUCT, Op.DOT_PRODUCT_DIFFUSE_CUBE_MAP,
               Op.DOT_PRODUCT_REFLECT_CUBE_MAP).with_stage(3, previous_texture_input=k)
    got = reasons(s, [t2d(), None, cube(), cube()])
    assert "refers to unit i-2 or i-1" in got[3]
    assert "the i+1 stage (unit 3) is not consistent" in got[2]


def test_disabled_texture_shaders_sample_conventionally():
    state = initial_state()  # disabled, all NONE
    texcoords = np.zeros((1, 4, 4))
    texcoords[0, 1] = (0.25, 0.25, 0.0, 1.0)
    r = run(state, texcoords, [None, t2d(F.LUMINANCE8), None, None])
    assert not r.enabled and r.reports[1].operation is Op.TEXTURE_2D
    np.testing.assert_allclose(r.rgba[0, 1], [0.5, 0.5, 0.5, 1.0])


def test_a_previous_input_beyond_the_units_is_reported_not_raised():
    state = stages(Op.TEXTURE_2D, Op.DEPENDENT_AR_TEXTURE_2D, Op.NONE).with_stage(
        1, previous_texture_input=6).with_stage(2, previous_texture_input=7)
    r = run(state, np.full((1, 4, 4), 0.5), [t2d(), t2d(), None, None])
    assert "TEXTURE6_ARB is not an earlier unit" in r.reports[1].reason
    assert r.reports[2].consistent  # NONE reads no previous input
