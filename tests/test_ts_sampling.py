"""The twin's texture sampling: wrap modes, border texels, GL's λ rules across mip
levels, rectangles in texel units and the cube-map face table, each value by hand."""

from __future__ import annotations

import numpy as np
import pytest

from bumpdemo.texture_shaders import (
    CUBE_FACES,
    Filter,
    InternalFormat,
    Target,
    Texture,
    Wrap,
    cube_face,
    sample,
)

L4 = np.array([0.0, 0.25, 0.5, 0.75])  # a 1D LUMINANCE texture of 4 texels
BORDER = (0.8, 0.0, 0.0, 0.0)


def line(wrap: Wrap, filt: Filter) -> Texture:
    return Texture(Target.TEXTURE_1D, InternalFormat.LUMINANCE8, (L4,), min_filter=filt,
                   mag_filter=filt, wrap_s=wrap, border_values=BORDER)


@pytest.mark.parametrize(("wrap", "filt", "s", "expected"), [
    (Wrap.REPEAT, Filter.NEAREST, 1.125, 0.0),        # u = 4.5 → 4 mod 4 = 0
    (Wrap.REPEAT, Filter.NEAREST, -0.125, 0.75),      # floor(-0.5) = -1 → 3
    (Wrap.REPEAT, Filter.LINEAR, 0.0, 0.375),         # texels 3 and 0, half each
    (Wrap.CLAMP_TO_EDGE, Filter.LINEAR, 0.0, 0.0),    # s → 1/8: texel 0 alone
    (Wrap.CLAMP_TO_EDGE, Filter.LINEAR, 1.0, 0.75),
    (Wrap.CLAMP, Filter.LINEAR, 0.0, 0.4),            # half border 0.8, half texel 0
    (Wrap.CLAMP, Filter.NEAREST, 1.0, 0.75),          # s = 1 reads the last texel
    (Wrap.CLAMP, Filter.LINEAR, 1.5, 0.775),          # s → 1: half texel 3, half border
    (Wrap.CLAMP_TO_BORDER, Filter.NEAREST, 1.1, 0.8),  # → 1 + 1/8: index 4, the border
    (Wrap.CLAMP_TO_BORDER, Filter.NEAREST, -0.05, 0.8),
    (Wrap.CLAMP_TO_BORDER, Filter.LINEAR, -1.0, 0.8),  # → -1/8: all border
    (Wrap.MIRRORED_REPEAT, Filter.NEAREST, 1.125, 0.75),  # odd: 1 - 0.125 → texel 3
    (Wrap.MIRRORED_REPEAT, Filter.NEAREST, 2.375, 0.25),  # even: 0.375 → texel 1
])
def test_wrap_modes(wrap, filt, s, expected):
    np.testing.assert_allclose(sample(line(wrap, filt), [[s]])[:, 0], [expected])


def pyramid(filt: Filter, mag: Filter = Filter.NEAREST) -> Texture:
    levels = (np.zeros((4, 4, 1)), np.full((2, 2, 1), 0.5), np.ones((1, 1, 1)))
    return Texture(Target.TEXTURE_2D, InternalFormat.LUMINANCE8, levels, min_filter=filt,
                   mag_filter=mag)


@pytest.mark.parametrize(("filt", "mag", "lod", "expected"), [
    (Filter.NEAREST_MIPMAP_NEAREST, Filter.NEAREST, 1.2, 0.5),  # ceil(1.7) - 1 = 1
    (Filter.NEAREST_MIPMAP_NEAREST, Filter.NEAREST, 1.6, 1.0),  # ceil(2.1) - 1 = 2
    (Filter.LINEAR_MIPMAP_LINEAR, Filter.NEAREST, 1.25, 0.625),  # .75 level 1 + .25 level 2
    (Filter.LINEAR_MIPMAP_LINEAR, Filter.NEAREST, 5.0, 1.0),    # beyond q: the last level
    (Filter.LINEAR_MIPMAP_LINEAR, Filter.NEAREST, 0.0, 0.0),    # λ <= 0: magnified
    (Filter.NEAREST_MIPMAP_NEAREST, Filter.LINEAR, 0.4, 0.0),   # c = 0.5: still magnified
    (Filter.NEAREST_MIPMAP_NEAREST, Filter.LINEAR, 0.6, 0.5),   # minified, level 1
    (Filter.LINEAR, Filter.NEAREST, 3.0, 0.0),                  # no mipmaps: level 0
])
def test_level_of_detail(filt, mag, lod, expected):
    got = sample(pyramid(filt, mag), [[0.3, 0.6]], lod=lod)
    np.testing.assert_allclose(got[:, 0], [expected])


def test_rectangle_coordinates_are_texels():
    level = np.arange(6.0).reshape(2, 3, 1) / 8  # 3 wide, 2 high
    rect = Texture(Target.TEXTURE_RECTANGLE, InternalFormat.LUMINANCE8, (level,),
                   min_filter=Filter.NEAREST, mag_filter=Filter.NEAREST)
    assert rect.wrap_s is Wrap.CLAMP_TO_EDGE  # GL's initial wrap for rectangles
    got = sample(rect, [[2.5, 1.5], [0.2, 0.7], [7.0, -3.0]])[:, 0]
    np.testing.assert_allclose(got, [5 / 8, 0.0, 2 / 8])  # (2,1), (0,0), clamped (2,0)


# direction → (face, s, t) from ARB_texture_cube_map's table, worked out by hand
@pytest.mark.parametrize(("direction", "face", "st"), [
    ((2.0, 0.5, -1.0), 0, (0.75, 0.375)),   # +X: sc = -rz, tc = -ry, ma = 2
    ((-2.0, 0.5, -1.0), 1, (0.25, 0.375)),  # -X: sc = +rz, tc = -ry
    ((0.5, 2.0, -1.0), 2, (0.625, 0.25)),   # +Y: sc = +rx, tc = +rz
    ((0.5, -2.0, -1.0), 3, (0.625, 0.75)),  # -Y: sc = +rx, tc = -rz
    ((0.5, -1.0, 2.0), 4, (0.625, 0.75)),   # +Z: sc = +rx, tc = -ry
    ((0.5, -1.0, -2.0), 5, (0.375, 0.75)),  # -Z: sc = -rx, tc = -ry
])
def test_cube_face_table(direction, face, st):
    got_face, got_st = cube_face(np.array([direction]))
    assert got_face.tolist() == [face], CUBE_FACES[face]
    np.testing.assert_allclose(got_st[0], st)


def test_cube_ties_are_deterministic():
    faces, _ = cube_face(np.array([[1.0, 1.0, 1.0], [0.0, -1.0, 1.0], [0.0, 0.0, 0.0]]))
    assert faces.tolist() == [0, 3, 0]  # x before y before z; zero reads +X


def test_cube_map_sampling_reads_the_selected_face():
    level = np.arange(6 * 2 * 2, dtype=float).reshape(6, 2, 2, 1) / 32
    cube = Texture(Target.TEXTURE_CUBE_MAP, InternalFormat.LUMINANCE8, (level,),
                   min_filter=Filter.NEAREST, mag_filter=Filter.NEAREST)
    # -Z with (s, t) = (0.375, 0.75): texel (0, 1) of face 5
    np.testing.assert_allclose(sample(cube, [[0.5, -1.0, -2.0]])[:, 0], [level[5, 1, 0, 0]])


def test_non_finite_coordinates_read_coordinate_zero():
    got = sample(line(Wrap.REPEAT, Filter.NEAREST), [[np.inf], [np.nan], [1e300]])
    assert np.isfinite(got).all()


def test_edge_distances():
    from bumpdemo.texture_shaders import cube_edge_distance, texel_edge_distance

    near = Texture(Target.TEXTURE_2D, InternalFormat.LUMINANCE8, (np.zeros((4, 4, 1)),),
                   mag_filter=Filter.NEAREST)
    # u = 4s: 1.5 and 2.25 → 0.5 and 0.25 texels from the nearest boundary
    np.testing.assert_allclose(texel_edge_distance(near, [[0.375, 0.5625]]), [0.25])
    lin = Texture(Target.TEXTURE_2D, InternalFormat.LUMINANCE8, (np.zeros((4, 4, 1)),))
    np.testing.assert_allclose(texel_edge_distance(lin, [[0.375, 0.5]]), [0.0])  # a centre
    np.testing.assert_allclose(cube_edge_distance([[0.0, 0.0, 1.0], [1.0, 0.5, 1.0]]), [1, 0])


def test_lod_reaches_conventional_operations_only():
    """Dependent reads use the base level whatever ``lod`` says (docs: the spec leaves
    their λ to the implementation); TEXTURE_2D takes it."""
    from bumpdemo.texture_shaders import Operation, run, stages

    pyr = pyramid(Filter.NEAREST_MIPMAP_NEAREST)  # levels 0, 0.5, 1
    prev = Texture(Target.TEXTURE_2D, InternalFormat.RGBA8,
                   (np.full((1, 1, 4), 0.3),))
    texcoords = np.full((1, 4, 4), 0.3)
    state = stages(Operation.TEXTURE_2D, Operation.TEXTURE_2D, Operation.DEPENDENT_AR_TEXTURE_2D)
    r = run(state, texcoords, [prev, pyr, pyr, None], lod=[None, 1.0, 2.0, None])
    np.testing.assert_allclose(r.rgba[0, 1, :3], 0.5)  # level 1
    np.testing.assert_allclose(r.rgba[0, 2, :3], 0.0)  # the base level
    r = run(state, texcoords, [prev, pyr, pyr, None], lod=2.0)
    np.testing.assert_allclose(r.rgba[0, 1, :3], 1.0)
