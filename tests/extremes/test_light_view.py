"""Extreme lights and views: L = 0, light on the surface, inside the tube, at 1e30,
behind the surface, opposite the viewer (H = 0), camera in the tube and in the hole,
grazing angles. The scenes that are also stiff cases of the report come from its one
list (bumpdemo/report/stiff_cases.py).

Every case: all NumPy results finite (:func:`tests.extremes.harness.numpy_side`),
every technique within its bound of its comparable reference and stable under a
nudge of the light (bounds and reasons: :mod:`tests.extremes.harness`).

Where the maths is undefined — L = 0 at the vertex the light sits on, H = 0 where
the light is exactly behind a point as seen from the eye — the implementations
choose 0 for the normalised vector (``safe_normalize``,
:func:`bumpdemo.shading.per_pixel.normalize`), so L and H contribute nothing there;
the cube map's answer for the zero vector is the +Z face centre, ≈ (0, 0, 1). The
tests check that these points stay single points: the frame is still within the
bounds, and a nudge changes it a little.

Light at 1e30: directional in effect. It must give the picture of a light 1e6
away in the same direction (per channel |Δ| ≤ 2 on 99.9 % of pixels, the golden
tolerance) — before the fix, ``|L|²`` overflowed float32 in the shaders and
the lit techniques went dark.

Behind the surface: Kilgard's ramp ``s = clamp(8·L_z, 0, 1)`` cuts the Dot3 and
reference lighting to ambient (within one level of rounding of the ambient-only
frame, on the pixels where the light is below the tangent plane). Emboss must not add light
there either: the per-vertex ramp gates its shift.
"""

from __future__ import annotations

import numpy as np
import pytest

from bumpdemo import Scene
from bumpdemo.geometry import torus
from bumpdemo.report.stiff_cases import CASES_BY_NAME
from tests.extremes import harness as H
from tests.imagecompare import compare_images

BASE = Scene()
FLAT = Scene(model_rotation=(0.0, 0.0, 0.0))  # torus in the xy plane, camera on +z


STIFF = {c.name: c.scene for c in CASES_BY_NAME.values()}  # the one list of stiff cases

CASES = {
    "L = 0 at a vertex": STIFF["light on a vertex (L = 0)"],
    # Between vertices: half a quad along u and along v from the top of the tube.
    "light on the surface": STIFF["light on the surface"],
    "light inside the tube": STIFF["light inside the tube"],
    "light at 1e30": STIFF["light at 1e30"],
    "light behind the surface": STIFF["light behind the surface"],
    "light opposite the viewer": STIFF["light opposite the viewer (H = 0)"],
    "camera inside the tube": BASE.replace(model_rotation=(90, 0, 0), camera_distance=1.0,
                                           fov=90.0),
    "camera in the hole": STIFF["camera in the hole"],
    # The torus' plane 0.5° from the line of sight (until issue 33 this entry was the
    # face-on view below, named "grazing view").
    "grazing view": STIFF["grazing view, 0.5° off edge-on"],
    "face-on view, 0.5° elevation": FLAT.replace(camera_elevation=0.5),
    "edge-on, from the orbit's pole": FLAT.replace(camera_elevation=90.0),
    "grazing light": STIFF["grazing light"],
}


@pytest.mark.parametrize("name", CASES)
def test_case_agrees_with_the_reference_and_is_stable(renderer, name):
    scene = CASES[name]
    H.check_case(renderer, scene)


def test_zero_vectors_where_the_maths_is_undefined():
    """At the light's vertex L_t = 0 (below ``ZERO_LENGTH`` after rounding): no shift, no
    light. Where the light is behind a point as seen from the eye, L̂ + V̂ = 0 up to
    rounding, so H is rounding noise — finite, unit, and harmless: the light is below
    that point, the ramp s is 0 and nothing of H reaches the frame."""
    from bumpdemo.shading.per_pixel import self_shadow
    from bumpdemo.shading.per_vertex import safe_normalize

    values = H.numpy_side(CASES["L = 0 at a vertex"])
    assert np.abs(values["light_t"][100]).max() < 1e-6
    assert np.abs(values["emboss_shift"][100]).max() < 1e-6
    assert self_shadow(values["light_t"][100]) == 0
    scene = CASES["light opposite the viewer"]
    values = H.numpy_side(scene)
    top = 8  # u = 0, v = π/2: column 8 of 33
    p = torus().position[top].astype(np.float64)
    opposite = (safe_normalize(scene.light_model_space() - p)
                + safe_normalize(scene.eye_model_space() - p))
    assert np.abs(opposite).max() < 1e-6
    assert abs(np.linalg.norm(values["half_t"][top]) - 1) < 1e-6
    assert self_shadow(values["light_t"][top]) == 0


def test_light_at_1e30_is_a_directional_light(renderer):
    far = CASES["light at 1e30"]
    near = far.replace(light=tuple(np.asarray(far.light) * 1e-24))  # 1e6 away
    for technique in H.all_techniques():
        a, b = renderer.render(far, technique, H.SIZE), renderer.render(near, technique, H.SIZE)
        result = compare_images(a, b)
        assert result.ok, f"{technique}: {result.summary}"
    lit = renderer.render(far, "reference", H.SIZE).astype(int)
    unlit = renderer.render(far.replace(light_color=(0, 0, 0), ambient=0.0), "reference", H.SIZE)
    assert (lit.max(-1) > unlit.max(-1) + 40).mean() > 0.1  # really lit, not ambient


def self_shadowed(renderer, scene: Scene) -> np.ndarray:  # noqa: ANN001
    """Pixels where the reference's ramp s is 0: its frame is black without ambient.
    Eroded by 3 pixels, about a triangle, so that per-vertex techniques are inside too."""
    shot = H.render(renderer, scene.replace(ambient=0.0), "reference")
    mask = shot.covered & (shot.image.max(-1) == 0)
    for axis in (0, 1):
        for shift in (-3, 3):
            mask &= np.roll(mask, shift, axis=axis)
    return mask


def test_light_behind_the_surface_is_cut_off_to_ambient(renderer):
    scene = CASES["light behind the surface"]
    dark = self_shadowed(renderer, scene)
    assert dark.mean() > 0.2
    # No diffuse and no specular: there the frame is the ambient-only frame, that of
    # the reference lit from straight below, from 1e6 away.
    ambient_only = renderer.render(scene.replace(light=(0.0, 0.0, -1e6)), "reference", H.SIZE)
    for technique in ("dot3", "reference"):
        frame = renderer.render(scene, technique, H.SIZE)
        assert np.abs(frame.astype(int) - ambient_only)[dark].max() <= 1, technique


def test_emboss_adds_no_light_behind_the_surface(renderer):
    # A strong ambient, so that a relief in the shadow (ambient · colour · (H0 − H1))
    # would be tens of levels, not a few.
    scene = CASES["light behind the surface"].replace(ambient=0.6)
    dark = self_shadowed(renderer, scene)
    emboss = renderer.render(scene, "emboss", H.SIZE).astype(int)
    flat = renderer.render(scene.replace(emboss_strength=0.0), "emboss", H.SIZE).astype(int)
    added = (emboss - flat).max(-1)[dark]
    assert added.max() <= 1, f"emboss adds up to {added.max()} levels in self-shadow"


def test_camera_in_the_hole_sees_the_torus(renderer):
    """The near plane follows the distance to the surface, not to the origin: from the
    hole's centre (1e-6 from the origin) the inner wall is all around the view."""
    scene = CASES["camera in the hole"]
    shot = H.render(renderer, scene, "reference")
    assert shot.covered.mean() > 0.3
    for d in (1e-5, 1e-9):  # still in the hole's centre: the same picture
        other = renderer.render(scene.replace(camera_distance=d), "reference", H.SIZE)
        result = compare_images(other, shot.image)
        assert result.ok, f"{d}: {result.summary}"
