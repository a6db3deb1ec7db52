"""The MikkTSpace port (issue 36): hand-computed cases (affine maps, a mirrored strip, a
UV seam, degenerate UVs and positions) and the tangents Blender wrote into the Khronos
sample NormalTangentMirrorTest (read here with a few lines of json, not the reader)."""

from __future__ import annotations

import base64
import json
from pathlib import Path

import numpy as np
import pytest

from bumpdemo.meshes.mesh import Mesh
from bumpdemo.meshes.mikktspace import DEFAULT_TANGENT, corner_tangents, with_mikktspace

DATA = Path(__file__).resolve().parent / "data" / "meshes"
UP = np.array([0.0, 0.0, 1.0])


def grid(nx: int, ny: int) -> tuple[np.ndarray, np.ndarray]:
    """A flat (nx × ny)-quad grid on [0, nx] × [0, ny] (z = 0), counter-clockwise."""
    x, y = np.meshgrid(np.arange(nx + 1.0), np.arange(ny + 1.0))
    p = np.stack([x.ravel(), y.ravel(), np.zeros(x.size)], 1)
    k = (np.arange(ny)[:, None] * (nx + 1) + np.arange(nx)).ravel()
    tri = np.concatenate([np.stack([k, k + 1, k + nx + 2], 1),
                          np.stack([k, k + nx + 2, k + nx + 1], 1)]).astype(np.int64)
    return p, tri


@pytest.mark.parametrize("seed", range(4))
def test_an_affine_map_gives_dp_du_and_its_orientation(seed):
    """uv = M·xy + c on a plane: the tangent is ∂P/∂u (M⁻¹'s first column), w the sign
    of det M, and w·cross(N, T) points along ∂P/∂v's side (the top of the image)."""
    rng = np.random.default_rng(seed)
    m = rng.normal(size=(2, 2))
    p, tri = grid(3, 2)
    uv = p[:, :2] @ m.T + rng.normal(size=2)
    t = corner_tangents(p, np.tile(UP, (len(p), 1)), uv, tri)
    inv = np.linalg.inv(m)
    dpdu = np.array([inv[0, 0], inv[1, 0], 0]) / np.hypot(inv[0, 0], inv[1, 0])
    np.testing.assert_allclose(t[..., :3], np.broadcast_to(dpdu, t[..., :3].shape), atol=1e-12)
    assert (t[..., 3] == np.sign(np.linalg.det(m))).all()
    bitangent = t[0, 0, 3] * np.cross(UP, t[0, 0, :3])
    assert bitangent @ np.array([inv[0, 1], inv[1, 1], 0]) > 0


def test_a_mirrored_strip_splits_at_the_mirror_line():
    """u = x up to x = 2, then u = 4 - x: the right half is mirrored, its tangents point
    along -x with w = -1 (so the bitangent still points along +v = +y), and the vertices
    on the mirror line are split in two."""
    p, tri = grid(4, 1)
    uv = np.stack([np.where(p[:, 0] <= 2, p[:, 0], 4 - p[:, 0]), p[:, 1]], 1)
    normals = np.tile(UP, (len(p), 1))
    t = corner_tangents(p, normals, uv, tri)
    right = p[tri].mean(axis=1)[:, 0] > 2
    np.testing.assert_allclose(t[~right][..., :3], np.broadcast_to([1, 0, 0], (4, 3, 3)))
    np.testing.assert_allclose(t[right][..., :3], np.broadcast_to([-1, 0, 0], (4, 3, 3)))
    assert (t[~right][..., 3] == 1).all() and (t[right][..., 3] == -1).all()
    bitangents = t[..., 3:] * np.cross(UP, t[..., :3])
    np.testing.assert_allclose(bitangents, np.broadcast_to([0, 1, 0], bitangents.shape))
    mesh = with_mikktspace(Mesh(p, normals, uv, None, tri))
    assert mesh.vertex_count == len(p) + 2  # the two vertices at x = 2, one per side
    on_line = np.flatnonzero(mesh.positions[:, 0] == 2)
    assert sorted(mesh.tangents[on_line, 3].tolist()) == [-1, -1, 1, 1]


def test_a_uv_seam_keeps_the_tangent_continuous():
    """A cylinder of 12 sides whose u runs once around it, the seam's vertices twice (u
    = 0 and u = 1): every corner's tangent is the circumferential direction at its
    vertex, exactly, on the seam too (the projection of the chord is exact)."""
    sides = 12
    a = np.linspace(0, 2 * np.pi, sides + 1)
    ring = np.stack([np.cos(a), np.sin(a)], 1)
    p = np.concatenate([np.c_[ring, np.zeros(sides + 1)], np.c_[ring, np.ones(sides + 1)]])
    p[[sides, 2 * sides + 1], :2] = ring[0]  # the seam: the same positions exactly
    n = np.c_[p[:, :2], np.zeros(len(p))]
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    uv = np.c_[np.tile(a / (2 * np.pi), 2), np.repeat([0.0, 1.0], sides + 1)]
    k = np.arange(sides)
    tri = np.concatenate([np.stack([k, k + 1, k + sides + 2], 1),
                          np.stack([k, k + sides + 2, k + sides + 1], 1)]).astype(np.int64)
    t = corner_tangents(p, n, uv, tri)
    around = np.c_[-p[:, 1], p[:, 0], np.zeros(len(p))][tri]
    np.testing.assert_allclose(t[..., :3], around, atol=1e-12)
    assert (t[..., 3] == 1).all()
    bitangents = np.cross(n[tri], t[..., :3])
    np.testing.assert_allclose(bitangents, np.broadcast_to([0, 0, 1], bitangents.shape),
                               atol=1e-12)


def test_zero_uv_area_triangles_group_with_their_neighbours():
    """A triangle whose UVs lie on a line has no tangent of its own: its corners take the
    space of the healthy corners of their vertex, and a corner no healthy triangle
    reaches gets the reference's default (1, 0, 0), w = -1."""
    p = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [2, 0.5, 0]], float)
    uv = np.array([[0, 0], [1, 0], [1, 1], [0, 1], [1, 0.5]], float)
    tri = np.array([[0, 1, 2], [0, 2, 3], [1, 4, 2]], np.int64)
    t = corner_tangents(p, np.tile(UP, (5, 1)), uv, tri)
    np.testing.assert_allclose(t[:2], np.broadcast_to([1, 0, 0, 1], (2, 3, 4)))
    np.testing.assert_allclose(t[2, [0, 2]], [[1, 0, 0, 1]] * 2)
    np.testing.assert_allclose(t[2, 1], DEFAULT_TANGENT)


def test_degenerate_triangles_copy_the_space_of_their_vertex():
    """A triangle with two corners at one position is left out of the groups; each of
    its corners copies the space of a healthy corner of the same vertex."""
    p, tri = grid(1, 1)
    uv = np.stack([p[:, 1], -p[:, 0]], 1)  # a rotation: +u runs along +y
    tri = np.concatenate([tri, [[0, 0, 1]]]).astype(np.int64)
    t = corner_tangents(p, np.tile(UP, (len(p), 1)), uv, tri)
    healthy = t[:2].reshape(-1, 4)
    np.testing.assert_allclose(healthy, np.broadcast_to([0, 1, 0, 1], healthy.shape),
                               atol=1e-12)
    np.testing.assert_allclose(t[2], [[0, 1, 0, 1]] * 3, atol=1e-12)


def _accessor(doc: dict, buffer: bytes, index: int) -> np.ndarray:
    a = doc["accessors"][index]
    view = doc["bufferViews"][a["bufferView"]]
    dtype = {5126: "<f4", 5123: "<u2", 5125: "<u4"}[a["componentType"]]
    width = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4}[a["type"]]
    start = view.get("byteOffset", 0) + a.get("byteOffset", 0)
    flat = np.frombuffer(buffer, dtype, a["count"] * width, start)
    return flat.reshape(a["count"], width).astype(np.float64)


def test_normal_tangent_mirror_test_matches_blenders_tangents():
    """Issue 36's check: within 1° and with the same sign on at least 99.5 % of the face
    corners (measured: all 15 720, the largest difference 0.003°, docs/assets.md)."""
    path = DATA / "gltf_ntmt_embedded" / "NormalTangentMirrorTest.gltf"
    doc = json.loads(path.read_text())
    buffer = base64.b64decode(doc["buffers"][0]["uri"].split(",", 1)[1])
    prim = doc["meshes"][0]["primitives"][0]
    get = {name: _accessor(doc, buffer, i) for name, i in prim["attributes"].items()}
    tri = _accessor(doc, buffer, prim["indices"]).astype(np.int64).reshape(-1, 3)
    uv = get["TEXCOORD_0"] * [1, -1] + [0, 1]  # glTF's v runs down the image
    normals = get["NORMAL"] / np.linalg.norm(get["NORMAL"], axis=1, keepdims=True)
    ours = corner_tangents(get["POSITION"], normals, uv, tri)
    blender = get["TANGENT"][tri]
    cos = (ours[..., :3] * blender[..., :3]).sum(-1) / np.linalg.norm(blender[..., :3], axis=-1)
    within = np.degrees(np.arccos(np.clip(cos, -1, 1))) < 1
    same_sign = np.sign(ours[..., 3]) == np.sign(blender[..., 3])
    assert ours.shape == (5240, 3, 4)
    assert (within & same_sign).mean() >= 0.995
    assert (blender[..., 3] < 0).any() and (blender[..., 3] > 0).any()  # both halves
