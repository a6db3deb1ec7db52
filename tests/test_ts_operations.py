"""Each of the 23 texture shader operations of the NumPy twin, against values worked out
by hand from NV_texture_shader(2)'s formulas in this file (texel centres, NEAREST, so
that every expected value is exact)."""

from __future__ import annotations

import numpy as np
import pytest

from bumpdemo.combiners import EXPAND_NORMAL
from bumpdemo.texture_shaders import (
    CullMode,
    Filter,
    InternalFormat,
    Operation,
    ResultType,
    Target,
    Texture,
    run,
    stages,
)

Op = Operation
F = InternalFormat
RNG = np.random.default_rng(34)


def tex(target: Target, fmt: InternalFormat, level: np.ndarray, **kw) -> Texture:
    kw.setdefault("min_filter", Filter.NEAREST)
    kw.setdefault("mag_filter", Filter.NEAREST)
    return Texture(target, fmt, (level,), **kw)


def constant2d(fmt: InternalFormat, value) -> Texture:
    """A 2x2 texture whose every texel is ``value`` (any coordinate reads it)."""
    return tex(Target.TEXTURE_2D, fmt, np.tile(np.asarray(value, float), (2, 2, 1)))


def coords(*units) -> np.ndarray:
    """(N, 4, 4) from per-unit lists of (s, t, r, q) rows (missing units: zeros)."""
    n = max(len(u) for u in units)
    out = np.zeros((n, 4, 4))
    for k, rows in enumerate(units):
        out[:, k] = np.asarray(rows, float)
    return out


RGBA44 = RNG.random((4, 4, 4))
RGB88 = RNG.random((8, 8, 3))
CUBE = RNG.random((6, 4, 4, 3))


def test_none():
    result = run(stages(Op.NONE), coords([[0.3, 0.4, 0.5, 1.0]]),
                 [constant2d(F.RGBA8, (1, 1, 1, 1)), None, None, None])
    assert result.reports[0].consistent
    np.testing.assert_array_equal(result.rgba, 0.0)  # "(0,0,0,0)"
    assert result.results[0].type is ResultType.INVALID


def test_texture_1d_divides_s_by_q():
    level = np.array([0.1, 0.2, 0.3, 0.4])
    t = tex(Target.TEXTURE_1D, F.LUMINANCE8, level)
    # s/q = 0.6/2 = 0.3 → u = 1.2 → texel 1; L → (L, L, L, 1)
    r = run(stages(Op.TEXTURE_1D), coords([[0.6, 0, 0, 2.0]]), [t, None, None, None])
    np.testing.assert_allclose(r.rgba[0, 0], [0.2, 0.2, 0.2, 1.0])


def test_texture_2d_projective():
    t = tex(Target.TEXTURE_2D, F.RGBA8, RGBA44)
    # (s/q, t/q) = (0.1875/0.5, 0.3125/0.5) = (0.375, 0.625) → texel i=1, j=2
    r = run(stages(Op.TEXTURE_2D), coords([[0.1875, 0.3125, 9.0, 0.5]]), [t, None, None, None])
    np.testing.assert_allclose(r.rgba[0, 0], RGBA44[2, 1])
    np.testing.assert_allclose(r.lookups[0], [[0.375, 0.625]])


def test_texture_rectangle_uses_texel_coordinates():
    level = RNG.random((3, 5, 3))  # 5 wide, 3 high: not a power of two
    t = tex(Target.TEXTURE_RECTANGLE, F.RGB8, level)
    # (s/q, t/q) = (5/2, 3/2) = (2.5, 1.5) texels → texel (2, 1)
    r = run(stages(Op.TEXTURE_RECTANGLE), coords([[5.0, 3.0, 0, 2.0]]), [t, None, None, None])
    np.testing.assert_allclose(r.rgba[0, 0], [*level[1, 2], 1.0])


def test_texture_cube_map_selects_the_face():
    t = tex(Target.TEXTURE_CUBE_MAP, F.RGB8, CUBE)
    # (-1, 0.2, 0.5): major axis -x → NEGATIVE_X (face 1), sc = +rz = 0.5, tc = -ry = -0.2,
    # s = (0.5/1 + 1)/2 = 0.75 → i = 3, t = (-0.2 + 1)/2 = 0.4 → j = 1; q is ignored.
    r = run(stages(Op.TEXTURE_CUBE_MAP), coords([[-1.0, 0.2, 0.5, 7.0]]), [t, None, None, None])
    np.testing.assert_allclose(r.rgba[0, 0], [*CUBE[1, 1, 3], 1.0])


def test_texture_3d_divides_by_q():
    level = RNG.random((2, 2, 2, 1))
    t = tex(Target.TEXTURE_3D, F.INTENSITY8, level)
    # (s/q, t/q, r/q) = (0.25, 0.75, 0.75) → texel (0, 1, 1) = level[r=1, t=1, s=0]
    r = run(stages(Op.TEXTURE_3D), coords([[0.5, 1.5, 1.5, 2.0]]), [t, None, None, None])
    np.testing.assert_allclose(r.rgba[0, 0], [level[1, 1, 0, 0]] * 4)


def test_pass_through_clamps_to_0_1():
    r = run(stages(Op.PASS_THROUGH), coords([[-0.5, 0.25, 1.5, 0.75]]), [None] * 4)
    np.testing.assert_allclose(r.rgba[0, 0], [0.0, 0.25, 1.0, 0.75])
    assert r.results[0].type is ResultType.RGBA


def test_cull_fragment_compares_each_coordinate_with_zero():
    modes = (CullMode.GEQUAL, CullMode.LESS, CullMode.GEQUAL, CullMode.GEQUAL)
    state = stages(Op.CULL_FRAGMENT).with_stage(0, cull_modes=modes)
    rows = [[1, -1, 0, 0],    # 1>=0, -1<0, 0>=0, 0>=0: kept
            [1, 1, 0, 0],     # LESS fails on t
            [-1, -1, 0, 0],   # GEQUAL fails on s
            [0, -0.001, 5, 0]]  # kept
    r = run(state, coords(rows), [None] * 4)
    assert r.culled.tolist() == [False, True, True, False]
    np.testing.assert_array_equal(r.rgba, 0.0)


def test_offset_texture_2d_applies_the_column_major_matrix():
    dsdt = constant2d(F.DSDT8, (0.25, -0.5))
    target = tex(Target.TEXTURE_2D, F.RGB8, RGB88)
    # a1, a2, a3, a4 = 1, 0.5, 0.25, -1: s' = s + 1*0.25 + 0.25*(-0.5) = s + 0.125,
    # t' = t + 0.5*0.25 + (-1)*(-0.5) = t + 0.625; s = t = 1/16 → (0.1875, 0.6875) → (1, 5).
    state = stages(Op.TEXTURE_2D, Op.OFFSET_TEXTURE_2D).with_stage(
        1, offset_texture_matrix=((1.0, 0.5), (0.25, -1.0)))
    r = run(state, coords([[0.5, 0.5, 0, 1]], [[0.0625, 0.0625, 0, 0.0]]),
            [dsdt, target, None, None])
    np.testing.assert_allclose(r.lookups[1], [[0.1875, 0.6875]])
    np.testing.assert_allclose(r.rgba[0, 1], [*RGB88[5, 1], 1.0])
    np.testing.assert_array_equal(r.rgba[0, 0], 0.0)  # a DSDT texture's colour is 0
    np.testing.assert_allclose(r.results[0].values, [[0.25, -0.5, 0.0, 0.0]])


def test_offset_texture_2d_scale_scales_rgb_by_the_clamped_magnitude():
    mag = constant2d(F.DSDT8_MAG8, (0.0, 0.0, 0.5))
    target = constant2d(F.RGBA8, (0.2, 0.4, 0.8, 0.6))
    state = stages(Op.TEXTURE_2D, Op.OFFSET_TEXTURE_2D_SCALE).with_stage(
        1, offset_texture_scale=1.5, offset_texture_bias=0.1)
    r = run(state, coords([[0.5, 0.5, 0, 1]], [[0.5, 0.5, 0, 1]]), [mag, target, None, None])
    # Scale = max(0, min(1, 0.1 + 1.5*0.5)) = 0.85; alpha unscaled
    np.testing.assert_allclose(r.rgba[0, 1], [0.17, 0.34, 0.68, 0.6])
    np.testing.assert_allclose(r.results[1].values, [[0.2, 0.4, 0.8, 0.6]])  # unscaled
    clamped = run(state.with_stage(1, offset_texture_scale=4.0),
                  coords([[0.5, 0.5, 0, 1]], [[0.5, 0.5, 0, 1]]), [mag, target, None, None])
    np.testing.assert_allclose(clamped.rgba[0, 1], [0.2, 0.4, 0.8, 0.6])  # Scale = 1


def test_offset_texture_rectangle():
    dsdt = constant2d(F.DSDT8, (0.5, -0.25))
    level = RNG.random((3, 4, 3))
    rect = tex(Target.TEXTURE_RECTANGLE, F.RGB8, level)
    # identity matrix: (s + 0.5, t - 0.25) = (1.5, 1.75) texels → texel (1, 1)
    r = run(stages(Op.TEXTURE_2D, Op.OFFSET_TEXTURE_RECTANGLE),
            coords([[0.5, 0.5, 0, 1]], [[1.0, 2.0, 0, 1]]), [dsdt, rect, None, None])
    np.testing.assert_allclose(r.rgba[0, 1], [*level[1, 1], 1.0])


def test_offset_texture_rectangle_scale():
    mag = constant2d(F.DSDT8_MAG8_INTENSITY8, (0.0, 0.0, 0.25, 0.9))
    level = RNG.random((2, 3, 3))
    rect = tex(Target.TEXTURE_RECTANGLE, F.RGB8, level)
    state = stages(Op.TEXTURE_2D, Op.OFFSET_TEXTURE_RECTANGLE_SCALE).with_stage(
        1, offset_texture_scale=2.0, offset_texture_bias=0.0)
    r = run(state, coords([[0.5, 0.5, 0, 1]], [[2.5, 0.5, 0, 1]]), [mag, rect, None, None])
    np.testing.assert_allclose(r.rgba[0, 1], [*(0.5 * level[0, 2]), 1.0])  # Scale = 0.5
    np.testing.assert_allclose(r.rgba[0, 0], [0.9] * 4)  # the intensity is unit 0's colour


@pytest.mark.parametrize(("op", "expected_st"), [
    (Op.DEPENDENT_AR_TEXTURE_2D, (0.125, 0.625)),  # (Aprev, Rprev)
    (Op.DEPENDENT_GB_TEXTURE_2D, (0.375, 0.875)),  # (Gprev, Bprev)
])
def test_dependent_reads(op, expected_st):
    prev = constant2d(F.RGBA8, (0.625, 0.375, 0.875, 0.125))
    target = tex(Target.TEXTURE_2D, F.RGBA8, RGBA44)
    r = run(stages(Op.TEXTURE_2D, op), coords([[0.5, 0.5, 0, 1]], [[0.9, 0.9, 0.9, 0.9]]),
            [prev, target, None, None])
    s, t = expected_st
    np.testing.assert_allclose(r.lookups[1], [expected_st])
    np.testing.assert_allclose(r.rgba[0, 1], RGBA44[int(t * 4), int(s * 4)])


@pytest.mark.parametrize(("fmt", "value", "mapping", "expected"), [
    (F.SIGNED_RGB8, (0.6, -0.8, 0.0), None, 1 * 0.6 + 2 * -0.8 + 3 * 0.0),
    (F.RGB8, (0.75, 0.25, 1.0), None, 0.75 + 2 * 0.25 + 3 * 1.0),
    (F.RGB8, (0.75, 0.25, 1.0), EXPAND_NORMAL, 0.5 + 2 * -0.5 + 3 * 1.0),
    (F.HILO16, (0.25, 0.5), None, 0.25 + 2 * 0.5 + 3),  # s*HI + t*LO + r
    (F.SIGNED_HILO16, (0.6, 0.0), None, 0.6 + 0 + 3 * 0.8),  # r*sqrt(1 - .36)
    (F.SIGNED_HILO16, (0.9, 0.9), None, 0.9 + 2 * 0.9 + 0.0),  # sqrt(max(0, negative))
])
def test_dot_product_mappings(fmt, value, mapping, expected):
    state = stages(Op.TEXTURE_2D, Op.DOT_PRODUCT)
    if mapping is not None:
        state = state.with_stage(1, rgba_unsigned_dot_product_mapping=mapping)
    r = run(state, coords([[0.5, 0.5, 0, 1]], [[1.0, 2.0, 3.0, 1.0]]),
            [constant2d(fmt, value), None, None, None])
    assert r.reports[1].consistent
    np.testing.assert_allclose(r.dots[1], [expected])
    np.testing.assert_array_equal(r.rgba[0, 1], 0.0)  # "The RGBA color result ... (0,0,0,0)"
    assert r.results[1].type is ResultType.FLOAT


def normal_z() -> Texture:
    """Unit 0's signed normal (0, 0, 1): every later dot product is just its r."""
    return constant2d(F.SIGNED_RGB8, (0.0, 0.0, 1.0))


def test_dot_product_depth_replace():
    state = stages(Op.TEXTURE_2D, Op.DOT_PRODUCT, Op.DOT_PRODUCT_DEPTH_REPLACE)
    # depth = dotP / dotC = r1 / r2
    r = run(state, coords([[0.5, 0.5, 0, 1]] * 3,
                          [[0, 0, 0.25, 1], [0, 0, 1.0, 1], [0, 0, -0.5, 1]],
                          [[0, 0, 0.5, 1], [0, 0, 0.5, 1], [0, 0, 1.0, 1]]),
            [normal_z(), None, None, None], depth=np.full(3, 0.9))
    np.testing.assert_allclose(r.depth, [0.5, 2.0, -0.5])
    assert r.depth_rejected.tolist() == [False, True, True]  # outside [near, far] = [0, 1]
    np.testing.assert_array_equal(r.rgba[:, 2], 0.0)


def test_dot_product_texture_2d():
    target = tex(Target.TEXTURE_2D, F.RGBA8, RGBA44)
    state = stages(Op.TEXTURE_2D, Op.DOT_PRODUCT, Op.DOT_PRODUCT_TEXTURE_2D)
    # (dotP, dotC) = (r1, r2) = (0.375, 0.625) → texel (1, 2)
    r = run(state, coords([[0.5, 0.5, 0, 1]], [[0, 0, 0.375, 1]], [[0, 0, 0.625, 1]]),
            [normal_z(), None, target, None])
    np.testing.assert_allclose(r.rgba[0, 2], RGBA44[2, 1])


def test_dot_product_texture_rectangle():
    level = RNG.random((3, 5, 3))
    rect = tex(Target.TEXTURE_RECTANGLE, F.RGB8, level)
    state = stages(Op.TEXTURE_2D, Op.DOT_PRODUCT, Op.DOT_PRODUCT_TEXTURE_RECTANGLE)
    r = run(state, coords([[0.5, 0.5, 0, 1]], [[0, 0, 4.5, 1]], [[0, 0, 2.5, 1]]),
            [normal_z(), None, rect, None])
    np.testing.assert_allclose(r.rgba[0, 2], [*level[2, 4], 1.0])  # texel (4, 2)


def test_dot_product_texture_3d():
    level = RNG.random((2, 4, 4, 4))
    t3 = tex(Target.TEXTURE_3D, F.RGBA8, level)
    state = stages(Op.TEXTURE_2D, Op.DOT_PRODUCT, Op.DOT_PRODUCT, Op.DOT_PRODUCT_TEXTURE_3D)
    # (dotPP, dotP, dotC) = (0.125, 0.875, 0.75) → texel s=0, t=3, r=1
    r = run(state, coords([[0.5, 0.5, 0, 1]], [[0, 0, 0.125, 1]], [[0, 0, 0.875, 1]],
                          [[0, 0, 0.75, 1]]), [normal_z(), None, None, t3])
    np.testing.assert_allclose(r.rgba[0, 3], level[1, 3, 0])


def test_dot_product_texture_cube_map():
    cube = tex(Target.TEXTURE_CUBE_MAP, F.RGB8, CUBE)
    state = stages(Op.TEXTURE_2D, Op.DOT_PRODUCT, Op.DOT_PRODUCT, Op.DOT_PRODUCT_TEXTURE_CUBE_MAP)
    # direction (0.25, 1, -0.75): +Y (face 2), sc = rx = 0.25 → s = 0.625, tc = rz = -0.75 →
    # t = 0.125: texel (2, 0)
    r = run(state, coords([[0.5, 0.5, 0, 1]], [[0, 0, 0.25, 1]], [[0, 0, 1.0, 1]],
                          [[0, 0, -0.75, 1]]), [normal_z(), None, None, cube])
    np.testing.assert_allclose(r.rgba[0, 3], [*CUBE[2, 0, 2], 1.0])


def reflect_case(op3: Operation, diffuse: bool) -> tuple:
    ops = (Op.TEXTURE_2D, Op.DOT_PRODUCT,
           Op.DOT_PRODUCT_DIFFUSE_CUBE_MAP if diffuse else Op.DOT_PRODUCT, op3)
    state = stages(*ops).with_stage(3, const_eye=(0.25, 0.75, 1.0))
    cube = tex(Target.TEXTURE_CUBE_MAP, F.RGB8, CUBE)
    return state, cube


def test_dot_product_reflect_cube_map_uses_the_q_eye():
    state, cube = reflect_case(Op.DOT_PRODUCT_REFLECT_CUBE_MAP, diffuse=False)
    # N = (r1, r2, r3) = (0, 0, 2), E = (q1, q2, q3) = (0.25, 0.75, 1):
    # R = 2 (N.E)/(N.N) N - E = 2*2/4*(0,0,2) - E = (-0.25, -0.75, 1): +Z (face 4),
    # sc = rx = -0.25 → s = 0.375, tc = -ry = 0.75 → t = 0.875: texel (1, 3)
    r = run(state, coords([[0.5, 0.5, 0, 1]], [[0, 0, 0, 0.25]], [[0, 0, 0, 0.75]],
                          [[0, 0, 2.0, 1.0]]), [normal_z(), None, None, cube])
    np.testing.assert_allclose(r.lookups[3], [[-0.25, -0.75, 1.0]])
    np.testing.assert_allclose(r.rgba[0, 3], [*CUBE[4, 3, 1], 1.0])


def test_dot_product_const_eye_reflect_cube_map_ignores_q():
    state, cube = reflect_case(Op.DOT_PRODUCT_CONST_EYE_REFLECT_CUBE_MAP, diffuse=False)
    r = run(state, coords([[0.5, 0.5, 0, 1]], [[0, 0, 0, 9.0]], [[0, 0, 0, -9.0]],
                          [[0, 0, 2.0, 5.0]]), [normal_z(), None, None, cube])
    np.testing.assert_allclose(r.lookups[3], [[-0.25, -0.75, 1.0]])  # E = const eye
    np.testing.assert_allclose(r.rgba[0, 3], [*CUBE[4, 3, 1], 1.0])


def test_dot_product_diffuse_cube_map_reads_the_next_stages_dot_product():
    state, cube = reflect_case(Op.DOT_PRODUCT_REFLECT_CUBE_MAP, diffuse=True)
    # diffuse direction (dotP, dotC, dotN) = (r1, r2, r3) = (0.25, -1, 0.75): -Y (face 3),
    # sc = rx = 0.25 → s = 0.625, tc = -rz = -0.75 → t = 0.125: texel (2, 0)
    r = run(state, coords([[0.5, 0.5, 0, 1]], [[0, 0, 0.25, 0]], [[0, 0, -1.0, 0]],
                          [[0, 0, 0.75, 0]]), [normal_z(), None, cube, cube])
    assert all(rep.consistent for rep in r.reports)
    np.testing.assert_allclose(r.lookups[2], [[0.25, -1.0, 0.75]])
    np.testing.assert_allclose(r.rgba[0, 2], [*CUBE[3, 0, 2], 1.0])
    # the reflect stage's N is the same three dot products, and E = q = 0: R = 0 - 0 → -E
    np.testing.assert_allclose(r.lookups[3], [[0.0, 0.0, 0.0]])


def test_every_operation_is_covered_here():
    source = open(__file__, encoding="utf-8").read()
    missing = [op.name for op in Operation if f"Op.{op.name}" not in source]
    assert not missing, missing


def test_non_finite_coordinates_run_quietly():
    import warnings

    state, cube = reflect_case(Op.DOT_PRODUCT_REFLECT_CUBE_MAP, diffuse=True)
    texcoords = np.array([[[np.inf, -np.inf, np.nan, 0.0]] * 4, [[0.0, 0.0, np.inf, 0.0]] * 4])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        r = run(state, texcoords, [normal_z(), None, cube, cube], depth=np.zeros(2))
    assert r.rgba.shape == (2, 4, 4) and np.isfinite(r.rgba).all()
