"""Stiff cases of the ray-cast `reference`, judged by the float64 NumPy caster.

Every case renders a 96² frame and compares it with :mod:`tests.torus_raycaster`:
no pixel covered by one and not the other outside 2 px of the caster's silhouette
(no holes, no speckles; a NaN would discard or mis-shade a pixel), at most 0.5 % of
that neighbourhood differing in coverage, and on interior pixels mean ≤ 1, p99 ≤ 3
levels (measured worst over these cases on llvmpipe: 0.31 / 2, and no coverage
difference at all). The cases:

* grazing rays: the torus edge-on (most of the picture is at grazing incidence);
* the camera 1e5 away (a 0.0018° telephoto view, so the torus fills the frame) and
  1e-3 from the surface;
* the camera inside the tube (its near wall is culled; the far side of the torus
  shows) and in the hole;
* horn (R = r) and spindle (R < r) tori, the spindle seen from inside its lemon
  (visible only from there) and from inside its body; r/R = 1e-4 seen up close;
* the close view scaled by 1e-5 and 1e5 (radii, camera and light together), which
  must also give the unit scene's picture (golden tolerance); and the 1e5 view from
  1e8 away (field of view narrowed to match), judged against the 1e5 picture, as
  the caster's own unprojection gives out there.

Also, since the mesh techniques define what "behaves like the mesh" means: with a
fine mesh (256 × 128), ``perpixel`` must cover the same pixels as ``reference``
from inside the tube, the hole, the lemon and the spindle's body (back-face culling
matched).
"""

from __future__ import annotations

import numpy as np
import pytest

from bumpdemo import Scene
from bumpdemo.report.stiff_cases import scaled
from tests.extremes import harness as H
from tests.helpers import gl_color_levels, render_with_depth
from tests.imagecompare import compare_images
from tests.torus_raycaster import compare, shade

SIZE = (96, 96)
SIDE = (0.0, -90.0, 10.0)  # model +x faces the camera: the eye sits on the outer equator
CLOSE = Scene(camera_distance=2.0)

CASES = {
    "edge-on": Scene(model_rotation=(90.0, 0.0, 0.0)),
    "camera 1e5 away": Scene(camera_distance=1e5, fov=0.0018),
    "camera 1e-3 from the surface": Scene(model_rotation=SIDE, camera_distance=1.4 + 1e-3),
    "camera inside the tube": Scene(model_rotation=(0.0, -90.0, 0.0), camera_distance=1.0),
    "camera in the hole": Scene(model_rotation=(0.0, -90.0, 0.0), camera_distance=0.3),
    "horn R = r": Scene(major_radius=1.0, minor_radius=1.0, camera_distance=5.0),
    "spindle R < r": Scene(major_radius=0.5, minor_radius=1.0, camera_distance=4.5),
    "inside the lemon": Scene(major_radius=0.5, minor_radius=1.0,
                              model_rotation=(0.0, -90.0, 0.0), camera_distance=0.1),
    "inside the spindle's body": Scene(major_radius=0.5, minor_radius=1.0,
                                       model_rotation=(0.0, -90.0, 0.0), camera_distance=1.2),
    "r/R = 1e-4": Scene(minor_radius=1e-4, model_rotation=(0.0, -90.0, 20.0),
                        camera_distance=1.01, fov=2.0),
    "scale 1e-5": scaled(CLOSE, 1e-5),
    "scale 1e5": scaled(CLOSE, 1e5),
}


@pytest.mark.parametrize("name", CASES)
def test_reference_matches_the_caster(renderer, name):
    scene = CASES[name]
    image, depth = render_with_depth(renderer, scene, size=SIZE)
    assert np.isfinite(depth).all() and depth.min() >= 0.0
    picture = shade(scene, SIZE, gl_color_levels(renderer, scene))
    result = compare(image, depth < 1.0, picture)
    assert picture.covered.mean() > 0.1
    assert result.stray == 0, f"{result.stray} holes or speckles"
    assert result.mismatch_fraction <= 0.005, result.mismatch_fraction
    mean, p99, _ = result.stats(result.interior)
    assert mean <= 1.0 and p99 <= 3.0, (mean, p99)


@pytest.mark.parametrize("k", [1e-5, 1e5])
def test_scaled_scene_gives_the_same_picture(renderer, k):
    unit = renderer.render(CLOSE, "reference", SIZE)
    result = compare_images(renderer.render(scaled(CLOSE, k), "reference", SIZE), unit)
    assert result.ok, result.summary


def test_farther_cameras_keep_the_picture(renderer):
    """Beyond 1e5 the caster's unprojection gives out (docs/limits.md); the reference
    must still draw the 1e5 picture from 1e8 away with the view narrowed to match."""
    near = CASES["camera 1e5 away"]
    fov = np.degrees(2 * np.arctan(np.tan(np.radians(near.fov) / 2) * 1e-3))
    far = near.replace(camera_distance=1e8, fov=float(fov))
    expected = renderer.render(near, "reference", SIZE)
    result = compare_images(renderer.render(far, "reference", SIZE), expected)
    assert result.ok, result.summary


@pytest.mark.parametrize("name", ["camera inside the tube", "camera in the hole",
                                  "inside the lemon", "inside the spindle's body"])
def test_culling_matches_the_mesh(renderer, name):
    scene = CASES[name].replace(rings=256, sides=128)
    ref = H.render(renderer, scene, "reference", SIZE)
    mesh = H.render(renderer, scene, "perpixel", SIZE)
    assert (ref.covered ^ mesh.covered).mean() <= 0.002
    both = ref.covered & mesh.covered
    assert H.stats(ref.image, mesh.image, both).mean <= 0.5
