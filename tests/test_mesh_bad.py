"""Bad models (issue 36): each kind is one line (a BumpdemoError), nothing is allocated
that the file did not prove, and nothing outside the model's folder is read."""

from __future__ import annotations

import json
import os
import tracemalloc
from pathlib import Path

import numpy as np
import pytest

from bumpdemo.errors import BumpdemoError
from bumpdemo.meshes import ensure_tangents, load_mesh
from tests.mesh_builders import PNG, UINT, USHORT, Gltf, triangle_fan


def refused(path: Path, *words: str, **options: object) -> str:
    with pytest.raises(BumpdemoError) as info:
        load_mesh(path, **options)  # type: ignore[arg-type]
    text = str(info.value)
    assert "\n" not in text and len(text) < 300, text
    for word in words:
        assert word in text, text
    return text


def square(tmp_path: Path, name: str = "m.gltf") -> tuple[Gltf, Path]:
    b = Gltf()
    b.node(mesh=triangle_fan(b)[0])
    return b, tmp_path / name


@pytest.mark.parametrize("uri, words", [
    ("/etc/passwd", "absolute"), ("file:///etc/passwd", "absolute"),
    ("https://example.com/a.bin", "absolute"), ("C:/x.bin", "absolute"),
    ("../outside.bin", "outside the model's folder"),
    ("sub/../../outside.bin", "outside the model's folder"),
    ("%2e%2e/outside.bin", "outside the model's folder"),
])
def test_uris_that_leave_the_folder_are_refused_before_opening(tmp_path, uri, words):
    (tmp_path / "outside.bin").write_bytes(bytes(1000))
    b, path = square(tmp_path / "model")
    path.parent.mkdir()
    b.write(path, external=True)
    doc = json.loads(path.read_text())
    doc["buffers"][0]["uri"] = uri
    path.write_text(json.dumps(doc))
    refused(path, words)


def test_a_symlink_out_of_the_folder_is_refused(tmp_path):
    (tmp_path / "secret.bin").write_bytes(bytes(1000))
    (tmp_path / "model").mkdir()
    b, path = square(tmp_path / "model")
    b.write(path, external=True)  # m.gltf names m.bin beside it
    (tmp_path / "model" / "m.bin").unlink()
    os.symlink(tmp_path / "secret.bin", tmp_path / "model" / "m.bin")
    refused(path, "outside the model's folder")


def test_obj_names_outside_the_folder_are_refused(tmp_path):
    (tmp_path / "m").mkdir()
    obj = tmp_path / "m" / "a.obj"
    obj.write_text("mtllib ../lib.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    (tmp_path / "lib.mtl").write_text("newmtl x\n")
    refused(obj, "outside the model's folder")
    (tmp_path / "m" / "lib.mtl").write_text("newmtl x\nmap_Kd /etc/hostname\n")
    obj.write_text("mtllib lib.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl x\nf 1 2 3\n")
    refused(obj, "absolute")


def test_bad_base64_is_refused(tmp_path):
    b, path = square(tmp_path)
    b.write(path)
    doc = json.loads(path.read_text())
    doc["buffers"][0]["uri"] = doc["buffers"][0]["uri"][:-8] + "!!!!===="
    path.write_text(json.dumps(doc))
    refused(path, "not valid base64")


def test_buffers_shorter_than_their_views_or_length(tmp_path):
    b, path = square(tmp_path)
    b.write(path)
    doc = json.loads(path.read_text())
    doc["bufferViews"][0]["byteLength"] = 10_000
    path.write_text(json.dumps(doc))
    refused(path, "runs past the end of its buffer")
    doc = json.loads(b.write(path).read_text())
    doc["buffers"][0]["byteLength"] += 4
    path.write_text(json.dumps(doc))
    refused(path, "fewer than its byteLength")


@pytest.mark.parametrize("change, words", [
    (lambda d: d["accessors"][0].update(count=5), "need"),
    (lambda d: d["accessors"][0].update(byteOffset=8), "need"),
    (lambda d: d["meshes"][0]["primitives"][0]["attributes"].update(NORMAL=99), "out of range"),
    (lambda d: d["accessors"][1].update(componentType=5124), "componentType"),
    (lambda d: d["bufferViews"][0].update(byteStride=6), "byteStride"),
    (lambda d: d["nodes"][0].update(children=[0]), "loops"),
    (lambda d: d["asset"].update(version="1.0"), "only glTF 2.0"),
    (lambda d: d.update(extensionsRequired=["KHR_draco_mesh_compression"]), "extensions"),
])
def test_accessors_and_documents_out_of_range(tmp_path, change, words):
    b, path = square(tmp_path)
    doc = json.loads(b.write(path).read_text())
    change(doc)
    path.write_text(json.dumps(doc))
    refused(path, words)


def test_indices_out_of_range(tmp_path):
    b = Gltf()
    p = np.zeros((3, 3), np.float32)
    b.node(mesh=b.mesh({"POSITION": b.accessor(p)},
                       b.accessor(np.array([0, 1, 3]), USHORT, "SCALAR")))
    refused(b.write(tmp_path / "i.gltf"), "outside its 3 vertices")
    obj = tmp_path / "i.obj"
    obj.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n")
    refused(obj, "names vertex 4", "defines 3")
    obj.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n")
    refused(obj, "reaches back past")
    obj.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n")
    refused(obj, "index 0")


def test_counts_beyond_the_memory_limit_are_refused_before_allocating(tmp_path):
    b, path = square(tmp_path)
    doc = json.loads(b.write(path).read_text())
    doc["accessors"][0]["count"] = 10**12
    path.write_text(json.dumps(doc))
    tracemalloc.start()
    try:
        refused(path, "limit for a mesh")
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 5 << 20  # a few MB of parsing, not the 24 TB the count asks for
    obj = tmp_path / "big.obj"
    obj.write_text("v 0 0 0\n" * 3000 + "f 1 2 3\n" * 3000)
    refused(obj, "limit for a mesh", max_memory=100_000)


def test_nan_and_infinite_positions_are_refused(tmp_path):
    for value in ("nan", "inf", "-1e999"):
        obj = tmp_path / "n.obj"
        obj.write_text(f"v 0 0 0\nv 1 0 0\nv 0 {value} 0\nf 1 2 3\n")
        refused(obj, "NaN or infinite")
    b = Gltf()
    p = np.array([[0, 0, 0], [1, 0, 0], [0, np.nan, 0]], np.float32)
    b.node(mesh=b.mesh({"POSITION": b.accessor(p)}))
    refused(b.write(tmp_path / "n.gltf"), "NaN or infinite")


def test_zero_area_triangles_are_skipped_and_counted(tmp_path):
    obj = tmp_path / "z.obj"
    obj.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\n"
                   "f 1 2 3\nf 1 2 4\nf 1 1 3\n")
    mesh, notes = load_mesh(obj)
    assert mesh.triangle_count == 1 and "skipped 2 zero-area triangles" in " ".join(notes)
    obj.write_text("v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n")
    refused(obj, "every triangle has zero area")


def test_files_beyond_the_size_bound_are_refused_at_once(tmp_path):
    big = tmp_path / "big.obj"
    with open(big, "wb") as f:  # sparse: 300 MB that are never read
        f.truncate(300 << 20)
    refused(big, "above the", "limit")
    small = tmp_path / "s.gltf"
    small.write_text(json.dumps({"asset": {"version": "2.0"}, "pad": "x" * 5000}))
    refused(small, "limit", max_file_bytes=4096)


@pytest.mark.parametrize("suffix", [".obj", ".gltf", ".glb"])
def test_junk_is_one_line(tmp_path, suffix):
    rng = np.random.default_rng(7)
    path = tmp_path / f"junk{suffix}"
    path.write_bytes(rng.integers(0, 256, 20_000, dtype=np.uint8).tobytes())
    refused(path)
    path.write_bytes(b"".join(rng.choice([b"v 1 2\n", b"f 1 2 3\n", b"vt x\n", b"{", b"[",
                                          b"glTF", b"\xff"], 500)))
    refused(path)


@pytest.mark.parametrize("mode, name", [(0, "POINTS"), (1, "LINES"), (3, "LINE_STRIP"),
                                        (5, "TRIANGLE_STRIP"), (6, "TRIANGLE_FAN")])
def test_unsupported_modes_are_refused(tmp_path, mode, name):
    b, path = square(tmp_path)
    b.doc["meshes"][0]["primitives"][0]["mode"] = mode
    refused(b.write(path), name, "only TRIANGLES")


def test_obj_lines_and_points_are_refused(tmp_path):
    obj = tmp_path / "l.obj"
    obj.write_text("v 0 0 0\nv 1 0 0\nl 1 2\n")
    refused(obj, "a line element", "only faces")


@pytest.mark.parametrize("name, content, words", [
    ("a.obj", PNG, "is a PNG image, not a Wavefront OBJ"),
    ("a.obj", b'{"asset": {"version": "2.0"}}', "JSON glTF"),
    ("a.gltf", b"glTF\x02\0\0\0\x14\0\0\0" + bytes(8), "binary glTF"),
    ("a.gltf", b"v 0 0 0\nf 1 1 1\n", "not a .gltf"),
    ("a.glb", b'{"asset": {}}', "JSON glTF"),
    ("a.glb", PNG, "PNG image"),
    ("a.stl", b"solid x", "unknown model extension"),
])
def test_files_that_are_not_what_their_extension_says(tmp_path, name, content, words):
    path = tmp_path / name
    path.write_bytes(content)
    refused(path, words)


def test_a_cut_glb_is_refused(tmp_path):
    b, path = square(tmp_path, "m.glb")
    data = b.write(path).read_bytes()
    for cut in (10, 30, len(data) - 4):
        path.write_bytes(data[:cut])
        refused(path)


def test_stdin_is_not_a_model():
    refused(Path("-"), "not stdin")


def test_indices_must_be_unsigned_integers(tmp_path):
    b = Gltf()
    p = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], np.float32)
    b.node(mesh=b.mesh({"POSITION": b.accessor(p)}, b.accessor(np.zeros((3, 1)), kind="SCALAR")))
    refused(b.write(tmp_path / "f.gltf"), "unsigned")
    assert UINT == 5125


def test_tangents_beyond_the_memory_limit_are_refused(tmp_path):
    obj = tmp_path / "q.obj"
    obj.write_text("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
                   "f 1/1 2/2 3/3 4/4\n")
    refused(obj, "making tangents for 2 triangles", tangents="mikktspace", max_memory=3000)
    mesh, _ = load_mesh(obj)
    with pytest.raises(BumpdemoError, match="own TANGENT attribute"):
        ensure_tangents(mesh, max_memory=3000)
    assert ensure_tangents(mesh)[0].tangents is not None
