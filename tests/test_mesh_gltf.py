"""The glTF 2.0 reader (issue 36): .gltf with data URIs or files beside it, and .glb;
strided, normalised and sparse accessors; the node hierarchy (TRS, matrix, mirroring);
materials with texCoord sets, normalTexture.scale and KHR_texture_transform; the file's
TANGENT; flat normals where none are given; meshes without UVs. Values are checked
against transforms computed here."""

from __future__ import annotations

import base64
import json
import struct
from pathlib import Path

import numpy as np
import pytest

from bumpdemo.meshes import EmbeddedImage, load_mesh
from tests.mesh_builders import FLOAT, PNG, UBYTE, UINT, USHORT, Gltf, triangle_fan

DATA = Path(__file__).resolve().parent / "data" / "meshes"
def test_interleaved_normalised_and_a_transformed_hierarchy(tmp_path):
    b = Gltf()
    p = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], np.float32)
    n = np.tile(np.array([0, 0, 1], np.float32), (3, 1))
    interleaved = np.concatenate([p, n, np.zeros((3, 2), np.float32)], 1)  # 32-byte stride
    view = b.view(interleaved.tobytes(), stride=32)
    pos = b.accessor(None, FLOAT, "VEC3", bufferView=view, count=3)
    nor = b.accessor(None, FLOAT, "VEC3", bufferView=view, byteOffset=12, count=3)
    uv_bytes = np.array([[0, 255, 0, 0], [255, 255, 0, 0], [0, 0, 0, 0]], np.uint8)
    uv = b.accessor(None, UBYTE, "VEC2", bufferView=b.view(uv_bytes.tobytes(), stride=4),
                    count=3, normalized=True)
    mesh = b.mesh({"POSITION": pos, "NORMAL": nor, "TEXCOORD_0": uv})
    c, s = np.cos(np.pi / 4), np.sin(np.pi / 4)  # a quarter turn about z: (0,0,s,c)
    child = b.node(root=False, mesh=mesh, rotation=[0, 0, s, c], scale=[2, 2, 2])
    b.node(children=[child], translation=[10, 0, 0])
    loaded, notes = load_mesh(b.write(tmp_path / "h.gltf"))
    expected = np.array([[10, 0, 0], [10, 2, 0], [8, 0, 0]])
    np.testing.assert_allclose(loaded.positions, expected, atol=1e-6)
    np.testing.assert_allclose(loaded.normals, np.tile([0, 0, 1], (3, 1)), atol=1e-12)
    # Normalised bytes: 255 is 1.0; glTF's v = 1 - ours.
    np.testing.assert_allclose(loaded.uvs, [[0, 0], [1, 0], [0, 1]])


def test_sparse_values_replace_their_elements(tmp_path):
    b = Gltf()
    base = np.zeros((4, 3), np.float32)
    indices = b.view(np.array([1, 3], "<u2").tobytes())
    values = b.view(np.array([[1, 0, 0], [0, 1, 0]], "<f4").tobytes())
    pos = b.accessor(base, sparse={"count": 2, "indices": {"bufferView": indices,
                                                           "componentType": USHORT},
                                   "values": {"bufferView": values}})
    no_view = b.accessor(None, FLOAT, "VEC3", count=4, sparse={
        "count": 1, "indices": {"bufferView": b.view(np.array([2], "u1").tobytes()),
                                "componentType": UBYTE},
        "values": {"bufferView": b.view(np.array([[0, 0, 1]], "<f4").tobytes())}})
    idx = b.accessor(np.array([0, 1, 3, 0, 1, 2]), UINT, "SCALAR")
    b.node(mesh=b.mesh({"POSITION": pos, "NORMAL": no_view}, idx))
    loaded, _ = load_mesh(b.write(tmp_path / "s.gltf"))
    np.testing.assert_allclose(loaded.positions, [[0, 0, 0], [1, 0, 0], [0, 0, 0], [0, 1, 0]])
    assert loaded.uvs is None and loaded.triangle_count == 1  # (0, 1, 2) has zero area


def test_a_mirroring_matrix_keeps_the_winding_and_flips_w(tmp_path):
    b = Gltf()
    tangent = b.accessor(np.tile([1, 0, 0, 1], (4, 1)), kind="VEC4")
    mesh, p = triangle_fan(b, TANGENT=tangent)
    b.node(mesh=mesh, matrix=[-1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1])
    loaded, _ = load_mesh(b.write(tmp_path / "m.gltf"))
    np.testing.assert_allclose(loaded.positions[:, 0], -p[:, 0])
    tri = loaded.positions[loaded.indices]
    face = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    assert (face[:, 2] > 0).all()  # still counter-clockwise seen from its normal (+z)
    np.testing.assert_allclose(loaded.tangents, np.tile([-1, 0, 0, -1], (4, 1)))
    # The mirrored tangent frame still has its bitangent toward the image's top (+y).
    bitangent = loaded.tangents[:, 3:] * np.cross(loaded.normals, loaded.tangents[:, :3])
    np.testing.assert_allclose(bitangent, np.tile([0, 1, 0], (4, 1)))
    regenerated, _ = load_mesh(tmp_path / "m.gltf", tangents="mikktspace")
    np.testing.assert_allclose(regenerated.tangents, np.tile([-1, 0, 0, -1], (4, 1)))


def test_materials_texcoord_sets_scale_and_texture_transform(tmp_path):
    b = Gltf()
    uv1 = np.array([[0, 0], [0.5, 0], [0.5, 0.5], [0, 0.5]], np.float32)
    mesh, p = triangle_fan(b, TEXCOORD_1=b.accessor(uv1, kind="VEC2"))
    transform = {"KHR_texture_transform": {"offset": [0.25, 0], "scale": [2, 2]}}
    b.doc["meshes"][mesh]["primitives"][0]["material"] = 0
    b.doc["materials"] = [{"normalTexture": {"index": 1, "texCoord": 1, "scale": 0.7,
                                             "extensions": transform},
                           "pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}]
    b.doc["textures"] = [{"source": 0}, {"source": 1}]
    (tmp_path / "n.png").write_bytes(PNG)
    b.doc["images"] = [{"uri": "data:image/png;base64," + base64.b64encode(PNG).decode()},
                       {"uri": "n.png"}]
    b.doc["extensionsUsed"] = ["KHR_texture_transform"]
    b.node(mesh=mesh)
    loaded, notes = load_mesh(b.write(tmp_path / "t.gltf", external=True))
    assert loaded.maps.texcoord == 1 and loaded.maps.normal_scale == pytest.approx(0.7)
    assert isinstance(loaded.maps.normal, EmbeddedImage) and loaded.maps.normal.data == PNG
    assert loaded.maps.base_color.data == PNG
    gltf_uv = uv1 * 2 + [0.25, 0]
    np.testing.assert_allclose(loaded.uvs, np.c_[gltf_uv[:, 0], 1 - gltf_uv[:, 1]])
    assert any("other texture coordinates" in n for n in notes)


def test_missing_normals_are_flat_and_missing_uvs_allowed(tmp_path):
    b = Gltf()
    p = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], np.float32)
    idx = b.accessor(np.array([0, 2, 1, 0, 1, 3]), USHORT, "SCALAR")
    b.node(mesh=b.mesh({"POSITION": b.accessor(p)}, idx))
    loaded, notes = load_mesh(b.write(tmp_path / "f.gltf"))
    assert loaded.vertex_count == 6 and loaded.uvs is None
    np.testing.assert_allclose(loaded.normals[:3], np.tile([0, 0, -1], (3, 1)))
    np.testing.assert_allclose(loaded.normals[3:], np.tile([0, -1, 0], (3, 1)))
    assert any("computed flat ones" in n for n in notes)
    assert any("no texture coordinates" in n for n in notes)


def _pack_glb(gltf: Path, out: Path) -> Path:
    doc = json.loads(gltf.read_text())
    blob = base64.b64decode(doc["buffers"][0].pop("uri").split(",", 1)[1])
    for image in doc.get("images", []):  # images into the binary chunk, as exporters do
        data = base64.b64decode(image.pop("uri").split(",", 1)[1])
        blob += bytes(-len(blob) % 4)
        doc["bufferViews"].append({"buffer": 0, "byteOffset": len(blob),
                                   "byteLength": len(data)})
        image.update(bufferView=len(doc["bufferViews"]) - 1, mimeType="image/png")
        blob += data
    blob += bytes(-len(blob) % 4)
    doc["buffers"][0]["byteLength"] = len(blob)
    text = json.dumps(doc).encode()
    text += b" " * (-len(text) % 4)
    body = (struct.pack("<II", len(text), 0x4E4F534A) + text
            + struct.pack("<II", len(blob), 0x004E4942) + blob)
    out.write_bytes(struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body)
    return out


def test_a_glb_reads_as_its_gltf(tmp_path):
    gltf = DATA / "gltf_ntt_embedded" / "NormalTangentTest.gltf"
    text, _ = load_mesh(gltf)
    binary, _ = load_mesh(_pack_glb(gltf, tmp_path / "ntt.glb"))
    for key in ("positions", "normals", "uvs", "indices"):
        np.testing.assert_array_equal(getattr(text, key), getattr(binary, key))
    assert binary.maps.normal.data == text.maps.normal.data


def test_the_files_tangents_agree_with_the_port():
    """NormalTangentMirrorTest's own tangents (transformed, glTF's handedness) against
    tangents="mikktspace": corner by corner, within 1° with the same sign."""
    path = DATA / "gltf_ntmt_embedded" / "NormalTangentMirrorTest.gltf"
    own, _ = load_mesh(path)
    ours, notes = load_mesh(path, tangents="mikktspace")
    a, b = own.tangents[own.indices], ours.tangents[ours.indices]
    cos = np.clip((a[..., :3] * b[..., :3]).sum(-1), -1, 1)
    agree = (np.degrees(np.arccos(cos)) < 1) & (a[..., 3] == b[..., 3])
    assert agree.mean() >= 0.995 and any("regenerated" in n for n in notes)


def test_a_missing_texcoord_set_falls_back_to_the_first(tmp_path):
    b = Gltf()
    mesh, p = triangle_fan(b)
    b.doc["meshes"][mesh]["primitives"][0]["material"] = 0
    b.doc["materials"] = [{"normalTexture": {"index": 0, "texCoord": 2}}]
    b.doc["textures"] = [{"source": 0}]
    b.doc["images"] = [{"uri": "data:image/png;base64," + base64.b64encode(PNG).decode()}]
    b.node(mesh=mesh)
    loaded, notes = load_mesh(b.write(tmp_path / "t.gltf"))
    np.testing.assert_allclose(loaded.uvs, p[:, :2])
    assert any("no TEXCOORD_2" in n for n in notes)
