"""Extreme tori: horn, spindle, a hair-thin tube, tiny and huge scales, 3×3 and 2048×1024.

NumPy: the frame (T, B, N) is finite, unit (|·| − 1 ≤ 1e-6) and orthogonal (≤ 1e-6;
float32 storage of analytic cos/sin) with N = T × B at every vertex, also at the
degenerate points, where it is the limit of its neighbours: the horn torus' pinch
at the origin (∂P/∂u = 0) and the spindle's self-intersection circles. The spindle
choice (see :mod:`bumpdemo.geometry`): T is ∂P/∂u over the *signed* ring radius, so
the frame never flips — neighbouring frames along the tube differ by the step
angle, also across the pinch — and on the inner "lemon" (ring radius < 0) the
triangles wind against N (their geometric normal is −N): they face the inside,
which a camera outside never sees.

GPU: every technique renders each case within the bounds of
:mod:`tests.extremes.harness` of its comparable reference, and is stable under a
nudge of the light. Scaled scenes (1e-5 and 1e5, radii, camera and light scaled
together) must give the picture of the unit scene: per channel |Δ| ≤ 2 on 99.9 % of
pixels (the golden tolerance: only float rounding differs). The 3×3 torus is too
coarse for the per-vertex techniques to match the per-pixel reference (its
triangles span 120° of the frame, and L and H are interpolated across them): there
it must only draw, cover the reference's pixels and be stable. At 2048×1024 the
dot3 frame must still agree with the reference (textured and emboss are only
drawn: their comparable references would cost two more frames of 4 M triangles),
and dot3 and reference with a 256×128 torus' frames within dot3's bounds (the
picture has converged).
"""

from __future__ import annotations

import numpy as np
import pytest

from bumpdemo import Scene
from bumpdemo.geometry import torus
from bumpdemo.report.stiff_cases import scaled
from tests.extremes import harness as H
from tests.imagecompare import compare_images

BASE = Scene()


def assert_orthonormal_frames(mesh, atol: float = 1e-6) -> None:  # noqa: ANN001
    n, t, b = (np.asarray(x, np.float64) for x in (mesh.normal, mesh.tangent, mesh.binormal))
    assert all(np.isfinite(x).all() for x in (mesh.position, n, t, b, mesh.texcoord))

    def dot(x: np.ndarray, y: np.ndarray) -> np.ndarray:  # row by row, no (n, 3) temporary
        return np.einsum("ij,ij->i", x, y)

    for v in (n, t, b):
        assert np.abs(np.sqrt(dot(v, v)) - 1).max() <= atol
    for x, y in ((n, t), (n, b), (t, b)):
        assert np.abs(dot(x, y)).max() <= atol
    assert np.abs(np.cross(t, b) - n).max() <= 2 * atol


GEOMETRY = {
    "horn r = R": dict(major_radius=1.0, minor_radius=1.0),
    "spindle r > R": dict(major_radius=0.5, minor_radius=1.0),
    "r/R = 1e-4": dict(major_radius=1.0, minor_radius=1e-4),
    "scale 1e-5": dict(major_radius=1e-5, minor_radius=4e-6),
    "scale 1e5": dict(major_radius=1e5, minor_radius=4e4),
    "3x3": dict(rings=3, sides=3),
}


@pytest.mark.parametrize("name", GEOMETRY)
def test_frames_are_orthonormal(name):
    kwargs = {"rings": 48, "sides": 24} | GEOMETRY[name]
    mesh = torus(**kwargs)
    assert_orthonormal_frames(mesh)
    H.numpy_side(BASE.replace(**kwargs), mesh)  # and everything derived from it is finite


@pytest.mark.parametrize(("R", "r"), [(1.0, 1.0), (0.5, 1.0), (0.0, 1.0)])
def test_frames_are_continuous_through_the_pinch(R, r):
    """Along the tube (v) neighbouring frames turn by the step angle 2π/sides, no more:
    no flip where ∂P/∂u vanishes or changes sign."""
    sides = 36
    mesh = torus(R, r, 12, sides)
    step = 2 * np.pi / sides
    grid = (13, sides + 1, 3)
    for field in (mesh.tangent, mesh.binormal, mesh.normal):
        f = field.reshape(grid).astype(np.float64)
        cos = np.sum(f[:, 1:] * f[:, :-1], axis=-1)
        assert cos.min() >= np.cos(step) - 1e-6


def test_horn_pinch_is_one_point_with_the_limit_frame():
    mesh = torus(1.0, 1.0, 16, 8)  # v = π is column 4
    pinch = mesh.position.reshape(17, 9, 3)[:, 4]
    assert np.abs(pinch).max() < 1e-6  # every ring's inner point is the origin
    normal = mesh.normal.reshape(17, 9, 3)[:, 4]
    u = np.linspace(0, 2 * np.pi, 17)
    np.testing.assert_allclose(normal, np.stack([-np.cos(u), -np.sin(u), 0 * u], -1), atol=1e-6)


def test_spindle_lemon_winds_against_the_normal():
    R, r, rings, sides = 0.5, 1.0, 24, 48
    mesh = torus(R, r, rings, sides)
    a, b, c = (mesh.position[mesh.indices[:, k]].astype(np.float64) for k in range(3))
    geometric = np.cross(b - a, c - a)
    centroid_v = 2 * np.pi * mesh.texcoord[mesh.indices, 1].mean(axis=1)  # repeat t = 1
    ring = R + r * np.cos(centroid_v)
    facing = np.sum(geometric * mesh.normal[mesh.indices].mean(axis=1), axis=1)
    clear = np.abs(ring) > 0.05  # leave out the triangles that straddle the pinch
    assert (facing[clear & (ring > 0)] > 0).all()
    assert (facing[clear & (ring < 0)] < 0).all()


# ------------------------------------------------------------------------------- GPU

SCENES = {
    "horn": BASE.replace(minor_radius=1.0, camera_distance=6.0),
    "spindle": BASE.replace(major_radius=0.5, minor_radius=1.0, camera_distance=6.0),
    # A tube 1e-4 of the ring thick, seen from 5e-4 away through a 1° field of view.
    "r/R = 1e-4": Scene(minor_radius=1e-4, model_rotation=(90, 0, 0), camera_distance=1.0005,
                        fov=1.0, light=(0.3, 0.5, 2.0)),
    "scale 1e-5": scaled(BASE, 1e-5),
    "scale 1e5": scaled(BASE, 1e5),
}


@pytest.mark.parametrize("name", SCENES)
def test_renders_agree_with_the_reference_and_are_stable(renderer, name):
    scene = SCENES[name]
    H.check_case(renderer, scene)


@pytest.mark.parametrize("k", [1e-5, 1e5])
def test_scaled_scene_gives_the_unit_scene_picture(renderer, k):
    for technique in H.all_techniques():
        unit = renderer.render(BASE, technique, H.SIZE)
        big_or_small = renderer.render(scaled(BASE, k), technique, H.SIZE)
        result = compare_images(big_or_small, unit)
        assert result.ok, f"{technique}: {result.summary}"


def test_three_by_three_draws_and_is_stable(renderer):
    scene = BASE.replace(rings=3, sides=3)
    H.numpy_side(scene)
    H.check_all(renderer, scene, tolerance={})  # too coarse to compare: draw, same pixels
    H.assert_stable(renderer, scene, H.nudge_light(scene))


@pytest.fixture(scope="module")
def fine_mesh():
    return torus(1.0, 0.4, 2048, 1024)


def test_2048_by_1024_frames(fine_mesh):
    assert fine_mesh.position.shape == (2049 * 1025, 3)
    assert_orthonormal_frames(fine_mesh)


def test_2048_by_1024_renders_converge(renderer, fine_mesh, monkeypatch):
    from bumpdemo import surfaces as gpu_resources  # builds the GPU side's arrays

    real = gpu_resources.torus

    def reuse(*args):  # the GPU side gets the mesh built once for the NumPy test
        return fine_mesh if args[2:4] == (2048, 1024) else real(*args)

    monkeypatch.setattr(gpu_resources, "torus", reuse)
    scene = BASE.replace(rings=2048, sides=1024)
    # Every technique draws; dot3 is compared with the reference (its comparable
    # reference is the scene itself: no extra frame at 4 M triangles).
    fine = H.check_all(renderer, scene, tolerance={"dot3": H.TOLERANCE["dot3"]})
    for name in ("dot3", "reference"):
        coarse = H.render(renderer, scene.replace(rings=256, sides=128), name)
        result = H.stats(fine[name].image, coarse.image, coarse.covered)
        assert result.within(H.TOLERANCE["dot3"]), f"{name}: {result}"
    renderer.resources.release()  # free the ~170 MB of buffers now, not at session end
