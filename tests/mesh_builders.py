"""Building glTF 2.0 files for the mesh tests (issue 36): a document piece by piece,
written as .gltf (a data URI or a .bin beside it) or .glb, and a unit square."""

from __future__ import annotations

import base64
import json
import struct
from pathlib import Path

import numpy as np

FLOAT, UBYTE, USHORT, UINT = 5126, 5121, 5123, 5125
PNG = (b"\x89PNG\r\n\x1a\n\0\0\0\rIHDR\0\0\0\1\0\0\0\1\x08\x02\0\0\0\x90wS\xde\0\0\0\x0c"
       b"IDATx\x9cc\xf8\xff\xff?\0\x05\xfe\x02\xfe\xa7\x35\x81\x84\0\0\0\0IEND\xaeB`\x82")


class Gltf:
    """A glTF document built piece by piece, written as .gltf (data URI or .bin) or .glb."""

    def __init__(self) -> None:
        self.doc: dict = {"asset": {"version": "2.0"}, "bufferViews": [], "accessors": [],
                          "meshes": [], "nodes": [], "scenes": [{"nodes": []}], "scene": 0}
        self.blob = bytearray()

    def view(self, data: bytes, stride: int | None = None) -> int:
        self.blob += bytes(-len(self.blob) % 4)
        v = {"buffer": 0, "byteOffset": len(self.blob), "byteLength": len(data)}
        if stride:
            v["byteStride"] = stride
        self.blob += data
        self.doc["bufferViews"].append(v)
        return len(self.doc["bufferViews"]) - 1

    def accessor(self, array: np.ndarray | None = None, component: int = FLOAT,
                 kind: str = "VEC3", **fields: object) -> int:
        a = {"componentType": component, "type": kind, **fields}
        if array is not None:
            dtype = {FLOAT: "<f4", UBYTE: "u1", USHORT: "<u2", UINT: "<u4"}[component]
            a.setdefault("bufferView", self.view(np.ascontiguousarray(array, dtype).tobytes()))
            a.setdefault("count", len(array))
        self.doc["accessors"].append(a)
        return len(self.doc["accessors"]) - 1

    def mesh(self, attributes: dict[str, int], indices: int | None = None, **fields: object
             ) -> int:
        prim = {"attributes": attributes, **fields}
        if indices is not None:
            prim["indices"] = indices
        self.doc["meshes"].append({"primitives": [prim]})
        return len(self.doc["meshes"]) - 1

    def node(self, root: bool = True, **fields: object) -> int:
        self.doc["nodes"].append(fields)
        if root:
            self.doc["scenes"][0]["nodes"].append(len(self.doc["nodes"]) - 1)
        return len(self.doc["nodes"]) - 1

    def write(self, path: Path, external: bool = False) -> Path:
        doc = json.loads(json.dumps(self.doc))
        blob = bytes(self.blob + bytes(-len(self.blob) % 4))
        buffer = {"byteLength": len(blob)}
        if path.suffix == ".glb":
            doc["buffers"] = [buffer]
            text = json.dumps(doc).encode()
            text += b" " * (-len(text) % 4)
            body = (struct.pack("<II", len(text), 0x4E4F534A) + text
                    + struct.pack("<II", len(blob), 0x004E4942) + blob)
            path.write_bytes(struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body)
            return path
        if external:
            path.with_suffix(".bin").write_bytes(blob)
            buffer["uri"] = path.with_suffix(".bin").name
        else:
            buffer["uri"] = "data:application/octet-stream;base64," + base64.b64encode(
                blob).decode()
        doc["buffers"] = [buffer]
        path.write_text(json.dumps(doc))
        return path


def triangle_fan(builder: Gltf, **extra: object) -> tuple[int, np.ndarray]:
    """A unit square (two triangles) in z = 0: positions, normals +z, and UVs whose u runs
    along x and whose v (glTF's, down the image) along -y: the image upright."""
    p = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], np.float32)
    attributes = {"POSITION": builder.accessor(p, min=[0, 0, 0], max=[1, 1, 0]),
                  "NORMAL": builder.accessor(np.tile([0, 0, 1], (4, 1))),
                  "TEXCOORD_0": builder.accessor(np.c_[p[:, 0], 1 - p[:, 1]], kind="VEC2")}
    attributes.update(extra)  # type: ignore[arg-type]
    idx = builder.accessor(np.array([0, 1, 2, 0, 2, 3]), USHORT, "SCALAR")
    return builder.mesh(attributes, idx), p
