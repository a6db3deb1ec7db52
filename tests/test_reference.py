"""The ray-cast `reference` against the independent float64 NumPy caster (tests/torus_raycaster.py).

* Close view (``camera_distance=2``), interior pixels where the caster's level of
  detail is ≤ 0 (magnified: level 0, bilinear): **mean ≤ 0.5, p99 ≤ 2 levels** — an
  8-bit render of a float32 GPU against float64, whose rounding floor is about 0.4.
* Minified view (``camera_distance=8``), interior pixels with the caster's own level
  of detail (OpenGL's λ = log2 ρ from its own ray differentials, trilinear between
  the levels): the same bounds.
* Coverage: the pixels covered by exactly one of the two are at most 0.5 % of the
  silhouette's neighbourhood (2 px either side of the caster's silhouette), and none
  lie outside it (no holes, no speckles).
* No seam: the close view shows the u = 0 seam, a more edge-on view the v = 0 one;
  the largest error over all interior pixels stays ≤ 8 and ≤ 3 next to the seam.
  (Checked to bite: with ``texture()``'s own finite differences instead of the
  analytic derivatives, the wrap at the seam picks the coarsest mip and these tests
  fail with a 56- and a 67-level line.)
* Depth: the depth buffer holds the exact hit's depth.
* The float path (a context without fp64) meets the same bounds on the close view.

Measured on llvmpipe at 192²: close magnified 0.12 / 1, minified 0.5 / 2 (mean / p99);
no coverage mismatch.
"""

from __future__ import annotations

import numpy as np
import pytest

from bumpdemo import Scene
from tests.helpers import gl_color_levels, render_with_depth
from tests.torus_raycaster import cast, compare, shade, surface_frame

SIZE = (192, 192)
CLOSE = Scene(camera_distance=2.0)
FAR = Scene(camera_distance=8.0)
SEAM_V = Scene(camera_distance=2.0, model_rotation=(-80.0, 0.0, 18.0))
BOUND_MEAN, BOUND_P99 = 0.5, 2.0
MAX_INTERIOR = 8  # no seam line, no speckle


def check_against_caster(renderer, scene: Scene, size=SIZE, technique="reference"):  # noqa: ANN001, ANN201
    image, depth = render_with_depth(renderer, scene, technique, size)
    picture = shade(scene, size, gl_color_levels(renderer, scene))
    result = compare(image, depth < 1.0, picture)
    assert picture.covered.mean() > 0.05 and image[picture.covered].std() > 10  # not flat
    assert result.stray == 0, f"{result.stray} holes or speckles"
    assert result.mismatch_fraction <= 0.005, result.mismatch_fraction
    return picture, result, depth


@pytest.fixture(scope="module")
def close(renderer):  # noqa: ANN001, ANN201
    return check_against_caster(renderer, CLOSE)


def test_close_view_magnified_pixels_match_the_caster(close):
    picture, result, _ = close
    magnified = result.interior & (picture.lod <= 0.0)
    assert magnified.mean() > 0.2
    mean, p99, _ = result.stats(magnified)
    assert mean <= BOUND_MEAN and p99 <= BOUND_P99, (mean, p99)


@pytest.mark.parametrize("seam", ["u", "v"])
def test_no_seam_line_and_no_speckle(renderer, close, seam):
    """The close view shows the u = 0 seam; a more edge-on one the v = 0 seam (the
    outer equator). Interior pixels within 0.02 rad of it exist and stay close."""
    scene = CLOSE if seam == "u" else SEAM_V
    _, result, _ = close if seam == "u" else check_against_caster(renderer, scene)
    assert result.stats(result.interior)[2] <= MAX_INTERIOR
    hits = cast(scene, SIZE)
    u, v, *_ = surface_frame(hits.point, hits.sheet, scene.major_radius / hits.unit)
    angle = u if seam == "u" else v
    near_seam = np.minimum(angle, 2 * np.pi - angle) < 0.02
    assert (near_seam & result.interior).sum() >= 50
    assert result.diff[near_seam & result.interior].max() <= 3


def test_minified_view_matches_the_caster_with_its_level_of_detail(renderer):
    picture, result, _ = check_against_caster(renderer, FAR)
    minified = result.interior & (picture.lod > 0.5)
    assert minified.sum() > 1000
    mean, p99, worst = result.stats(minified)
    assert mean <= BOUND_MEAN and p99 <= BOUND_P99, (mean, p99)
    assert worst <= MAX_INTERIOR


def test_depth_is_the_exact_hits(close):
    picture, result, depth = close
    near, far = CLOSE.clip_planes()
    hits = cast(CLOSE, SIZE)
    forward = -np.linalg.inv(CLOSE.modelview_matrix())[:3, 2]
    z = (hits.t * hits.unit * (hits.direction @ forward))[hits.covered]  # eye depth
    expected = 0.5 * ((far + near) / (far - near) - 2 * far * near / ((far - near) * z)) + 0.5
    assert np.abs(depth[hits.covered] - expected).max() <= 1e-5


def test_float_path_without_fp64(renderer):
    """The variant for contexts without ARB_gpu_shader_fp64, forced on this one."""
    from bumpdemo.techniques.reference.technique import Reference

    tech = Reference(renderer.ctx, renderer.resources, fp64=False)
    renderer._techniques["reference (float)"] = tech
    try:
        picture, result, _ = check_against_caster(renderer, CLOSE, technique="reference (float)")
    finally:
        del renderer._techniques["reference (float)"]
        tech.release()
    magnified = result.interior & (picture.lod <= 0.0)
    mean, p99, _ = result.stats(magnified)
    assert mean <= BOUND_MEAN and p99 <= BOUND_P99, (mean, p99)
