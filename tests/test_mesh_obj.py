"""The Wavefront OBJ reader (issue 36): v/vt/vn, negative indices, n-gons fan-split,
objects and groups, mtllib/usemtl with map_Kd, map_Bump/bump (-bm) and norm; missing
normals computed with a note, missing UVs allowed; identity by content, not path."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from bumpdemo.meshes import load_mesh

CUBE = """# a unit cube: 8 positions, 4 UVs, 6 normals, one quad per side
mtllib cube.mtl
o cube
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 0 0 1
v 1 0 1
v 1 1 1
v 0 1 1
vt 0 0
vt 1 0
vt 1 1
vt 0 1
vn 0 0 -1
vn 0 0 1
vn 0 -1 0
vn 0 1 0
vn -1 0 0
vn 1 0 0
g bottom
usemtl stone
f 1/1/1 4/4/1 3/3/1 2/2/1
g top
f -4/1/2 -3/2/2 -2/3/2 -1/4/2
g sides
f 1/1/3 2/2/3 6/3/3 5/4/3
f 4/1/4 8/2/4 7/3/4 3/4/4
usemtl plain
f 1/1/5 5/2/5 8/3/5 4/4/5
f 2/1/6 3/2/6 7/3/6 6/4/6
"""
MTL = """newmtl stone
Kd 1 1 1
map_Kd -o 0.5 0.5 colour map.png
map_Bump -bm 0.25 height.png
norm -clamp on normals.png
newmtl plain
Kd 0.5 0.5 0.5
"""


def write_cube(folder: Path, text: str = CUBE, mtl: str = MTL) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "cube.obj").write_text(text)
    (folder / "cube.mtl").write_text(mtl)
    for name in ("colour map.png", "height.png", "normals.png"):
        Image.new("RGB", (4, 4), (128, 128, 255)).save(folder / name)
    return folder / "cube.obj"


def test_a_cube_with_quads_negative_indices_groups_and_a_material(tmp_path):
    mesh, notes = load_mesh(write_cube(tmp_path))
    assert mesh.triangle_count == 12  # six quads, fan-split
    assert mesh.vertex_count == 24  # each corner differs in UV or normal
    tri = mesh.positions[mesh.indices]
    face_n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    corner_n = mesh.normals[mesh.indices].mean(axis=1)
    assert (np.einsum("ij,ij->i", face_n, corner_n) > 0).all()  # normals agree with winding
    top = mesh.normals[:, 2] == 1
    np.testing.assert_array_equal(mesh.positions[top][:, 2], 1)  # -4..-1: the last four
    assert mesh.maps.base_color == tmp_path / "colour map.png"  # a name with a space
    assert mesh.maps.height == tmp_path / "height.png" and mesh.maps.height_scale == 0.25
    assert mesh.maps.normal == tmp_path / "normals.png"
    assert mesh.tangents is None and mesh.uvs is not None
    assert not [n for n in notes if "normals" in n]


def test_an_ngon_is_fan_split_and_missing_normals_are_computed(tmp_path):
    pentagon = np.exp(2j * np.pi * np.arange(5) / 5)
    lines = [f"v {z.real} {z.imag} 0" for z in pentagon] + ["f 1 2 3 4 5"]
    path = tmp_path / "p.obj"
    path.write_text("\n".join(lines))
    mesh, notes = load_mesh(path)
    assert mesh.indices.tolist() == [[0, 1, 2], [0, 2, 3], [0, 3, 4]]
    np.testing.assert_allclose(mesh.normals, np.tile([0, 0, 1.0], (5, 1)))
    assert mesh.uvs is None
    assert any("has no normals; computed" in n for n in notes)


def test_vertex_forms_continuations_and_unknown_statements(tmp_path):
    path = tmp_path / "forms.obj"
    path.write_text("v 0 0 0 1\nv 1 0 0\nv 0 1 0 \\\n\nvt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 1\n"
                    "f 1/1 2/2 3/3\nf 1//1 2//1 3//1\ncstuff 1 2\nf 1/1/1 \\\n 2/2/1 3/3/1\n")
    mesh, notes = load_mesh(path)
    assert mesh.triangle_count == 3
    assert any("ignored 1 statements" in n for n in notes)
    assert any("some faces have no texture coordinates" in n for n in notes)


def test_a_missing_material_library_is_a_note(tmp_path):
    path = tmp_path / "m.obj"
    path.write_text("mtllib nowhere.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl x\nf 1 2 3\n")
    mesh, notes = load_mesh(path)
    assert mesh.maps.names() == {} and any("nowhere.mtl' not found" in n for n in notes)


def test_meshes_are_equal_by_content_not_path(tmp_path):
    a = write_cube(tmp_path / "a")
    shutil.copytree(tmp_path / "a", tmp_path / "b")
    first, _ = load_mesh(a)
    second, _ = load_mesh(tmp_path / "b" / "cube.obj")
    assert first == second and hash(first) == hash(second)
    assert first.name != second.name
    Image.new("RGB", (4, 4), (0, 0, 0)).save(tmp_path / "b" / "height.png")
    changed, _ = load_mesh(tmp_path / "b" / "cube.obj")
    assert changed != first  # a map's content is part of the identity
    assert load_mesh(a, tangents="mikktspace")[0] != first


def test_regenerated_tangents_follow_the_uvs(tmp_path):
    mesh, notes = load_mesh(write_cube(tmp_path), tangents="mikktspace")
    assert mesh.tangents is not None and any("MikkTSpace" in n for n in notes)
    # Each side is flat and mapped affinely: the tangent is that side's dP/du.
    tri = mesh.indices
    p, uv = mesh.positions[tri], mesh.uvs[tri]
    du = uv[:, 1] - uv[:, 0], uv[:, 2] - uv[:, 0]
    dp = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
    det = du[0][:, 0] * du[1][:, 1] - du[0][:, 1] * du[1][:, 0]
    dpdu = (dp[0] * du[1][:, 1:] - dp[1] * du[0][:, 1:]) / det[:, None]
    dpdu /= np.linalg.norm(dpdu, axis=1, keepdims=True)
    np.testing.assert_allclose(mesh.tangents[tri][:, 0, :3], dpdu, atol=1e-12)


@pytest.mark.parametrize("face", ["f 1 2 3 4", "f 1/1 2/1 3/1 4/1"])
def test_uv_less_and_uv_faces_both_load(tmp_path, face):
    path = tmp_path / "q.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\n" + face + "\n")
    mesh, _ = load_mesh(path)
    assert mesh.triangle_count == 2
