"""Extreme maps: constant heights, maximal slopes, bump scale 0 / 1e6 / 1e30, 1×1 and 2×2
maps, 16-bit input, normals that cancel in a mip level, cube-map lookups on edges,
corners and of the zero vector.

NumPy: normal maps are unit (|n| − 1 ≤ 1e-5) and finite for every method and scale —
a scale of 1e30 used to overflow ``slope²`` in float32 and give (0, 0, 0) normals;
the signed mip chain decodes to unit vectors (within the 8-bit step √3·0.5/127) or
holds the flat normal with mag 0 where the vectors cancel; the float chain is finite.

GPU: every technique within the bounds of :mod:`tests.extremes.harness` and stable,
except where a map is adversarial on purpose — then the test says which bound
holds instead, and why:

* **Maximal slopes** (a 0/255 checkerboard of 2×2-texel squares: 63° tilts flipping
  every two texels). Dot3's *diffuse* term matches the reference where the map is
  magnified (bilinear filtering of N' is linear in N', like the reference's). Its
  specular term does not: the combiners use the filtered, *unnormalised* N' (shorter
  between texels of different tilt) where the reference renormalises, and
  ``(N'·H)^32`` turns that into tens of levels at the p99; minified, the signed
  mipmaps filter direction and mag separately (a product of lerps, not the lerp of
  the product) and the diffuse mean moves past 2.5 levels. Bounds for this map:
  diffuse magnified ≤ dot3's bound; specular and minified mean ≤ 6, p99 ≤ 96
  (``HARD``; measured 4.7 / 82). The minified stripes whose normals cancel get
  ``HARD`` too (measured 2.8 / 26): trilinear blends of a cancelled level.
  Emboss cannot follow a bump smaller than its shift (2.6 texels: "double edges"):
  not compared. A 1-texel checkerboard is the Nyquist pattern: central differences
  see no slope at all (every normal is flat), so there every technique but emboss
  agrees with the flat reference (emboss, which differences heights 2.6 texels
  apart, sees noise: 10 / 57, not compared).
* **Bump scale 1e6**: every sloped texel's normal lies in the surface, so both
  images are almost ambient; emboss has no bump scale and is not compared.
"""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

from bumpdemo import Scene
from bumpdemo.maps.emboss import emboss_mip_chains
from bumpdemo.maps.heightfield import load_heightfield
from bumpdemo.maps.mipmaps import float_mip_chain, signed_mip_chain
from bumpdemo.maps.normalmap import METHODS, decode_normals, normal_map
from bumpdemo.report.stiff_cases import checkerboard, stripes_that_cancel
from tests.extremes import harness as H
from tests.helpers import shade_row

BASE = Scene()
STEP = np.sqrt(3) * 0.5 / 127  # largest length error of an 8-bit encoded unit vector


MAPS = {
    "constant": np.full((32, 32), 0.5, np.float32),
    "checkerboard 1 texel": checkerboard(64, 1),
    "checkerboard 2 texels": checkerboard(64, 2),
    "1x1": np.full((1, 1), 0.25, np.float32),
    "2x2": np.array([[0.0, 1.0], [1.0, 0.0]], np.float32),
    "2x1": np.array([[0.0, 1.0]], np.float32),
    "stripes that cancel": stripes_that_cancel(),
}


def assert_chains_sound(height: np.ndarray, scale: float) -> None:
    for method in METHODS:
        m = normal_map(load_heightfield(height), scale, method=method)
        assert np.isfinite(m.vectors).all()
        assert np.abs(np.linalg.norm(m.vectors, axis=-1) - 1).max() <= 1e-5
        assert (m.vectors[..., 2] >= 0).all()
        for level in signed_mip_chain(m.rgba)[1:]:
            v, mag = decode_normals(level), level[..., 3]
            length = np.linalg.norm(v, axis=-1)
            assert np.isfinite(v).all()
            assert (np.abs(length - 1) <= STEP + 1e-6).all()
            cancelled = mag == 0
            assert (level[cancelled][:, :3] == (128, 128, 255)).all()
        assert all(np.isfinite(lvl).all() for lvl in float_mip_chain(m.vectors))


@pytest.mark.parametrize("name", MAPS)
@pytest.mark.parametrize("scale", [0.0, 4.0, -4.0, 1e6, 1e30])
def test_normal_maps_and_mip_chains_are_sound(name, scale):
    assert_chains_sound(MAPS[name], scale)


def test_constant_heights_give_flat_maps_at_any_scale():
    for scale in (0.0, 1e6, 1e30):
        m = normal_map(MAPS["constant"], scale)
        assert (m.rgba == (128, 128, 255, 255)).all()
    bumps, inverted = emboss_mip_chains(MAPS["constant"])
    assert all(((b.astype(int) + i) == 128).all() for b, i in zip(bumps, inverted, strict=True))


def test_nyquist_checkerboard_is_flat_for_central_differences_only():
    h = load_heightfield(checkerboard(8, 1))
    assert (normal_map(h, 4.0, method="central").rgba == (128, 128, 255, 255)).all()
    forward = normal_map(h, 4.0, method="forward").vectors
    assert np.abs(forward[..., :2]).min() > 0.69  # (∓4, ∓4, 1)/√33: tilted by 80°


def test_normals_cancel_in_mip_level_1():
    m = normal_map(stripes_that_cancel(), 1e6)
    assert np.abs(m.vectors[..., 0]).min() > 0.999999  # (±1, 0, ≈1e-6)
    level1 = signed_mip_chain(m.rgba)[1]
    assert (level1 == (128, 128, 255, 0)).all()  # flat, no magnitude: contributes nothing
    assert np.abs(float_mip_chain(m.vectors)[1][..., :2]).max() < 1e-6


def test_sixteen_bit_input_keeps_its_precision(tmp_path):
    """A 16-bit ramp that climbs one 8-bit step over 64 texels: 8-bit input sees flat
    terraces, 16-bit input sees the true, constant slope."""
    ramp = np.round(np.linspace(0, 257, 64, endpoint=False)).astype(np.uint16)[None].repeat(8, 0)
    path = tmp_path / "ramp16.png"
    Image.fromarray(ramp).save(path)
    h = load_heightfield(path)
    assert h.dtype == np.float32 and np.array_equal(h[::-1], ramp / np.float32(65535))
    slopes = normal_map(h, 4096.0, method="central").vectors[:, 1:-1, 0]
    assert np.ptp(slopes) < 0.05 and slopes.mean() < -0.2  # one smooth tilt, not terraces


# ------------------------------------------------------------------------------- GPU

#: dot3's bound for adversarial maps (module docstring: unnormalised filtered N' in the
#: specular term, direction and mag filtered separately when minified).
HARD = H.Bound(mean=6.0, p99=96.0)

GPU = {
    "constant": (BASE.replace(heightfield=MAPS["constant"]), {}),
    # The reference sees a flat map (Nyquist); emboss sees noise: not compared.
    "checkerboard 1 texel": (BASE.replace(heightfield=MAPS["checkerboard 1 texel"]),
                             {"emboss": None}),
    "bump scale 0": (BASE.replace(bump_scale=0.0), {}),
    "bump scale 1e6": (BASE.replace(bump_scale=1e6), {}),
    "1x1": (BASE.replace(heightfield=MAPS["1x1"]), {}),
    "2x2": (BASE.replace(heightfield=MAPS["2x2"]), {}),
    "2x1": (BASE.replace(heightfield=MAPS["2x1"]), {}),
    # Far away, so that the minified torus reads the cancelled mip levels, which are
    # blended with their neighbours by trilinear filtering: the HARD bound.
    "stripes that cancel, minified": (
        BASE.replace(heightfield=MAPS["stripes that cancel"], bump_scale=1e6,
                     camera_distance=12.0), {"dot3": HARD}),
}


@pytest.mark.parametrize("name", GPU)
def test_map_renders_agree_with_the_reference_and_are_stable(renderer, name):
    scene, bounds = GPU[name]
    H.numpy_side(scene)
    tolerance = {k: v for k, v in (H.TOLERANCE | bounds).items() if v is not None}
    H.check_all(renderer, scene, tolerance=tolerance, min_covered=0.01)
    H.assert_stable(renderer, scene, H.nudge_light(scene))


def test_constant_heights_emboss_is_the_textured_view(renderer):
    """No slope, no relief: bump + inverted is exactly 128 at every level, so emboss is
    the textured view times 256/255 (and llvmpipe's 8-bit filtering): ≤ 3 levels."""
    scene = GPU["constant"][0]
    emboss = renderer.render(scene, "emboss", H.SIZE).astype(int)
    textured = renderer.render(scene, "textured", H.SIZE).astype(int)
    assert np.abs(emboss - textured).max() <= 3


def test_maximal_slopes_meet_the_stated_bounds(renderer):
    hard = HARD
    cases = {  # (scene, bound for dot3 against its comparable reference)
        "magnified diffuse": (BASE.replace(heightfield=MAPS["checkerboard 2 texels"],
                                           texture_repeat=(0.125, 0.125), specular=False),
                              H.TOLERANCE["dot3"]),
        "magnified specular": (BASE.replace(heightfield=MAPS["checkerboard 2 texels"],
                                            texture_repeat=(0.125, 0.125)), hard),
        "minified": (BASE.replace(heightfield=MAPS["checkerboard 2 texels"]), hard),
    }
    for scene, bound in cases.values():
        H.numpy_side(scene)
        H.check_all(renderer, scene, techniques=("wireframe", "textured", "dot3", "reference"),
                    tolerance={"textured": H.TOLERANCE["textured"], "dot3": bound})
        H.assert_stable(renderer, scene, H.nudge_light(scene))


def test_sixteen_bit_height_field_renders_like_its_8_bit_twin(renderer, tmp_path):
    """The same picture at 16 and at 8 bits (heights equal to within 1/510): the frames
    may differ only by the 8-bit quantisation of the slopes, far below dot3's bound."""
    rng = np.random.default_rng(4)
    smooth = np.cumsum(np.cumsum(rng.normal(size=(64, 64)), 0), 1)
    smooth = (smooth - smooth.min()) / np.ptp(smooth)
    paths = {}
    for bits, dtype, top in ((16, np.uint16, 65535), (8, np.uint8, 255)):
        paths[bits] = tmp_path / f"h{bits}.png"
        Image.fromarray(np.round(smooth * top).astype(dtype)).save(paths[bits])
    scene16 = BASE.replace(heightfield=paths[16], bump_scale=1.0)
    H.numpy_side(scene16)
    frames = H.check_all(renderer, scene16)
    for name in ("dot3", "reference", "emboss"):
        eight = H.render(renderer, scene16.replace(heightfield=paths[8]), name)
        result = H.stats(frames[name].image, eight.image, eight.covered)
        assert result.mean <= 1.0 and result.p99 <= 8, f"{name}: {result}"


# ---------------------------------------------------------------------------- cube map


def test_linear_cube_lookups_on_edges_corners_and_zero(gl_ctx):
    """dot3 samples its normalisation cube map LINEAR (seamless): exactly on a face edge
    or corner the lookup blends texels of two or three faces, which all hold nearly the
    direction — within the nearest texel's angle (√2/size rad) plus the 8-bit step. The
    zero vector has no direction (GL leaves it undefined): the result only has to be a
    finite texel value, and NumPy's answer is the +Z centre."""
    import moderngl

    from bumpdemo.gl.textures import upload_cubemap
    from bumpdemo.maps.cubemap import cube_lookup_nearest, normalization_cubemap
    from tests.helpers import CUBE_LOOKUP_FRAGMENT, CUBE_LOOKUP_VERTEX, special_directions

    size = 16
    dirs = np.concatenate([special_directions(), np.zeros((1, 3))]).astype(np.float32)
    w = len(dirs)
    cube = upload_cubemap(gl_ctx, normalization_cubemap(size))  # LINEAR, seamless
    dtex = gl_ctx.texture((w, 1), 3, dirs.tobytes(), dtype="f4")
    dtex.filter = (moderngl.NEAREST, moderngl.NEAREST)
    try:
        got = shade_row(gl_ctx, CUBE_LOOKUP_VERTEX, CUBE_LOOKUP_FRAGMENT, w, [cube, dtex],
                        cube=0, dirs=1)[:, :3]
    finally:
        for obj in (dtex, cube):
            obj.release()
    assert np.isfinite(got).all() and ((got >= 0) & (got <= 1)).all()
    vectors = (got[:-1] * 255 - 128) / 127
    unit = dirs[:-1] / np.linalg.norm(dirs[:-1], axis=-1, keepdims=True)
    nonzero = np.linalg.norm(dirs[:-1], axis=-1) > 0
    cos = np.sum(vectors * unit, -1) / np.linalg.norm(vectors, axis=-1)
    assert (cos[nonzero] > np.cos(np.sqrt(2) / size + 2 * STEP)).all()
    np.testing.assert_allclose(cube_lookup_nearest(normalization_cubemap(size), np.zeros(3)),
                               [0, 0, 1], atol=0.1)
