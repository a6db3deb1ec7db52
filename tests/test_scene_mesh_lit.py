"""The done-when check of issue 36, on rendered pictures: NormalTangentTest and both
halves of NormalTangentMirrorTest drawn with every technique but the torus-only
reference, each real sphere and each normal-mapped square lit from the light's side.

Each piece (a sphere, a square) is found in the mesh, projected with the scene's own
matrices, and its disc on screen split across the light's direction: the half toward
the light must be brighter by a clear margin. The squares are flat, so only the
techniques that read the normal map (dot3 and perpixel; emboss its integrated heights)
light them; textured must at least not light them from the wrong side."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from bumpdemo.meshes.mikktspace import _components
from bumpdemo.scene import Scene

DATA = Path(__file__).resolve().parent / "data" / "meshes"
MODELS = {"NormalTangentTest": (DATA / "gltf_ntt_embedded" / "NormalTangentTest.gltf", 15),
          "NormalTangentMirrorTest": (DATA / "gltf_ntmt_embedded"
                                      / "NormalTangentMirrorTest.gltf", 30)}
SIZE = (512, 512)
#: Up and to the left of the viewer, in front: every piece's lit side is its upper left.
LIGHT = (-4.0, 4.0, 4.0)
TOWARD_LIGHT = np.array([-1.0, -1.0]) / np.sqrt(2)  # on screen: x right, rows down
#: How much brighter (8-bit luminance) the lit half must be.
MARGIN = 12.0


def pieces(mesh, scene: Scene) -> list[tuple[str, np.ndarray, float]]:  # noqa: ANN001
    """(kind, screen centre (x, row), screen radius) of every sphere and square."""
    _, place = np.unique(mesh.positions.round(6), axis=0, return_inverse=True)
    place = place.reshape(-1)
    edges = np.concatenate([mesh.indices[:, [0, 1]], mesh.indices[:, [1, 2]]])
    part = _components(place[edges], place.max() + 1)[place]
    mvp = scene.projection_matrix(SIZE[0] / SIZE[1]) @ scene.modelview_matrix()
    out = []
    for label in np.unique(part):
        p = mesh.positions[part == label]
        clip = np.c_[p, np.ones(len(p))] @ mvp.T
        ndc = clip[:, :2] / clip[:, 3:]
        px = np.c_[(ndc[:, 0] + 1) / 2 * SIZE[0], (1 - ndc[:, 1]) / 2 * SIZE[1]]
        lo, hi = px.min(axis=0), px.max(axis=0)
        w, h = hi - lo
        if not 0.8 < w / h < 1.25 or w < 12:
            continue  # a label, the lettering
        out.append(("square" if (part == label).sum() <= 8 else "sphere", (lo + hi) / 2,
                    min(w, h) / 2))
    return out


def lit_margin(image: np.ndarray, centre: np.ndarray, radius: float) -> float:
    """Mean luminance of the disc's half toward the light minus the other half's."""
    x0, y0 = (int(max(0, c - radius)) for c in centre)
    x1, y1 = (int(c + radius) + 1 for c in centre)
    rows, cols = np.mgrid[y0:y1, x0:x1]
    offset = np.stack([cols + 0.5 - centre[0], rows + 0.5 - centre[1]], axis=-1)
    inside = (offset ** 2).sum(axis=-1) < (0.7 * radius) ** 2
    along = offset @ TOWARD_LIGHT
    grey = image[y0:y1, x0:x1].astype(np.float64) @ np.array([0.299, 0.587, 0.114])
    near, far = inside & (along > 0.25 * radius), inside & (along < -0.25 * radius)
    return float(grey[near].mean() - grey[far].mean())


#: The techniques lit by the point light (reflect and embm show the environment
#: instead; tests/test_scene_mesh.py draws them on a model).
LIT_TECHNIQUES = ("textured", "dot3", "emboss", "perpixel", "lut")


@pytest.fixture(scope="module")
def frames(renderer):  # noqa: ANN001, ANN201
    out = {}
    for model, (path, _) in MODELS.items():
        # mipmaps="none": the frames test the tangent space, not mip filtering, and the
        # 2048² maps' signed chains would cost a second each.
        scene = Scene(mesh=path, model_rotation=(0.0, 0.0, 0.0), camera_distance=2.0,
                      light=LIGHT, specular=False, mipmaps="none")
        out[model] = scene, {name: renderer.render(scene, name, SIZE)
                             for name in LIT_TECHNIQUES}
    return out


@pytest.mark.parametrize("model", sorted(MODELS))
@pytest.mark.parametrize("technique", LIT_TECHNIQUES)
def test_every_sphere_is_lit_from_the_lights_side(frames, model, technique):
    scene, images = frames[model]
    found = pieces(scene.mesh, scene)
    squares = [p for p in found if p[0] == "square"]
    spheres = [p for p in found if p[0] == "sphere"]
    assert len(squares) == MODELS[model][1]
    assert len(spheres) == (15 if model == "NormalTangentTest" else 10)
    image = images[technique]
    sphere_margins = [lit_margin(image, c, r) for _, c, r in spheres]
    assert min(sphere_margins) > MARGIN, sphere_margins
    square_margins = [lit_margin(image, c, r) for _, c, r in squares]
    if technique in ("dot3", "emboss", "perpixel", "lut"):  # they read the normal map
        assert min(square_margins) > MARGIN, square_margins
    else:  # flat squares: evenly lit, never from the wrong side
        assert min(square_margins) > -1.0, square_margins
