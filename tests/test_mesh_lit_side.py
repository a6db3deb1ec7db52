"""The lit side of every sphere (issue 36), in NumPy. NormalTangentTest and both halves
of NormalTangentMirrorTest show, beside each real sphere, a flat square whose normal map
draws a sphere, its UVs turned or mirrored a different way each time. Turned into world
space by the mesh's tangent frame, every square's normals must lean outward from its
centre along both screen axes, as a sphere's do: then each is lit from the same side as
its neighbour under any light. With w negated they lean inward along one axis."""

from __future__ import annotations

import functools
import io
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from bumpdemo.meshes import ensure_tangents, load_mesh
from bumpdemo.meshes.mikktspace import _components

DATA = Path(__file__).resolve().parent / "data" / "meshes"
MODELS = {"NormalTangentTest": DATA / "gltf_ntt_embedded" / "NormalTangentTest.gltf",
          "NormalTangentMirrorTest": DATA / "gltf_ntmt_embedded" / "NormalTangentMirrorTest.gltf"}
#: Barycentric sample points inside each triangle (a 24-step grid).
_G = np.array([(i, j) for i in range(25) for j in range(25 - i)], float) / 24
BARY = np.c_[1 - _G.sum(1), _G]


@functools.cache
def decoded(data: bytes) -> np.ndarray:
    return np.asarray(Image.open(io.BytesIO(data)).convert("RGB"), np.float32)


def leans(mesh, sign: float = 1.0) -> list[tuple[float, float]]:  # noqa: ANN001
    """Per normal-mapped square: the mean lean of its mapped normals away from its centre
    along the screen's right and up axes (seen from the side it faces)."""
    rgb = decoded(mesh.maps.normal.data)
    h, w = rgb.shape[:2]
    _, place = np.unique(mesh.positions.round(6), axis=0, return_inverse=True)
    place = place.reshape(-1)  # welded by position: a UV seam does not cut a piece
    edges = np.concatenate([mesh.indices[:, [0, 1]], mesh.indices[:, [1, 2]]])
    part = _components(place[edges], place.max() + 1)[place]
    sizes = np.bincount(part)
    out = []
    for label in np.flatnonzero(sizes == 4):  # the squares (the spheres have hundreds)
        tri = mesh.indices[part[mesh.indices[:, 0]] == label]
        at = np.einsum("sk,tkd->tsd", BARY, mesh.positions[tri]).reshape(-1, 3)
        uv = np.einsum("sk,tkd->tsd", BARY, mesh.uvs[tri]).reshape(-1, 2) % 1
        frame = np.einsum("sk,tkd->tsd", BARY, mesh.tangents[tri]).reshape(-1, 4)
        n = np.einsum("sk,tkd->tsd", BARY, mesh.normals[tri]).reshape(-1, 3)
        t = frame[:, :3]
        b = sign * np.sign(frame[:, 3:]) * np.cross(n, t)
        rows = np.minimum(((1 - uv[:, 1]) * h).astype(int), h - 1)  # row 0 is the top, v=1
        local = rgb[rows, np.minimum((uv[:, 0] * w).astype(int), w - 1)] / 255 * 2 - 1
        if np.abs(local[:, :2]).mean() < 0.01:
            continue  # a square with a flat map (a label), no sphere drawn on it
        mapped = t * local[:, :1] + b * local[:, 1:2] + n * local[:, 2:]
        view = np.array([0.0, 0.0, np.sign(n[:, 2].sum())])  # toward the viewer
        up = np.array([0.0, 1.0, 0.0])
        right = np.cross(-view, up)
        offset = at - at.mean(axis=0)
        out.append((float(np.mean((mapped @ right) * np.sign(offset @ right))),
                    float(np.mean((mapped @ up) * np.sign(offset @ up)))))
    return out


@pytest.mark.parametrize("model, tangents", [
    ("NormalTangentTest", "file"),  # it has no TANGENT: MikkTSpace's
    ("NormalTangentMirrorTest", "file"), ("NormalTangentMirrorTest", "mikktspace")])
def test_every_sphere_is_lit_from_the_same_side(model, tangents):
    mesh, _ = ensure_tangents(load_mesh(MODELS[model], tangents=tangents)[0])
    found = leans(mesh)
    assert len(found) == (15 if model == "NormalTangentTest" else 30)
    assert all(x > 0.05 and y > 0.05 for x, y in found), found
    wrong = leans(mesh, sign=-1.0)
    assert all(min(x, y) < 0 for x, y in wrong), wrong  # the bitangent's axis turns
