#!/usr/bin/env python3
"""Make the sample models in assets/meshes/ (issue 36), so that their provenance is plain.

    python tools/make_sample_meshes.py [--out assets/meshes]

* ``knot.obj`` (+ ``knot.mtl``, ``knot_normal.png``): a (2, 3) torus knot, a tube of
  72 × 8 quads, its normals analytic, with a normal map (``norm``) of rounded studs;
  no tangents in the file (MikkTSpace makes them).
* ``rounded_box.glb``: a box with rounded edges (6 faces of 8 × 8 quads), its normal
  map (an egg-crate of dimples) embedded, no TANGENT attribute.

Everything is computed here with NumPy; the normal maps come from height fields
through bumpdemo's own normal-map builder. The output is deterministic.
"""

from __future__ import annotations

import argparse
import json
import struct
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from bumpdemo.maps.images import encode_png  # noqa: E402
from bumpdemo.maps.normalmap import normal_map_rgba  # noqa: E402

MAP_SIDE = 64


def studs(side: int = MAP_SIDE, count: int = 4) -> np.ndarray:
    """A height field of ``count``² rounded studs (float32 in [0, 1], tiling)."""
    x = (np.arange(side) + 0.5) / side * count
    fx = np.abs(x - np.floor(x) - 0.5) * 2  # 0 at a stud's centre, 1 at its edge
    r = np.hypot(fx[None, :], fx[:, None])
    return np.clip(1 - r * r, 0, 1).astype(np.float32) ** 0.5


def dimples(side: int = MAP_SIDE, count: int = 4, radius: float = 0.8) -> np.ndarray:
    """An egg-crate of ``count``² round dimples (float32 in [0, 1], tiling): in each cell
    a cosine bowl of ``radius`` (1: touching its neighbours) around the centre, flat
    between. Round, so that a light from any side shows dimples; ``cos x · cos y`` is two
    diagonal waves, and a diagonal light shows one of them alone, as stripes."""
    x = (np.arange(side) + 0.5) / side * count
    fx = np.abs(x - np.floor(x) - 0.5) * 2  # 0 at a dimple's centre, 1 at its cell's edge
    r = np.minimum(np.hypot(fx[None, :], fx[:, None]) / radius, 1.0)
    return (0.5 - 0.5 * np.cos(np.pi * r)).astype(np.float32)


def normal_png(height: np.ndarray, scale: float) -> bytes:
    """The normal map of ``height`` as an RGB PNG (image rows top first)."""
    return encode_png(normal_map_rgba(height, scale)[..., :3], flip=True)


def knot(rings: int = 72, sides: int = 8, p: int = 2, q: int = 3, tube: float = 0.35
         ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """A (p, q) torus knot tube: positions, normals, UVs (v up) and quads (1-based)."""
    t = 2 * np.pi * np.arange(rings) / rings
    r = 2 + np.cos(q * t)
    c = np.stack([r * np.cos(p * t), r * np.sin(p * t), np.sin(q * t)], 1)
    d1 = np.stack([-q * np.sin(q * t) * np.cos(p * t) - p * r * np.sin(p * t),
                   -q * np.sin(q * t) * np.sin(p * t) + p * r * np.cos(p * t),
                   q * np.cos(q * t)], 1)
    d2 = np.roll(d1, -1, 0) - np.roll(d1, 1, 0)  # a periodic difference: its direction counts
    tangent = d1 / np.linalg.norm(d1, axis=1, keepdims=True)
    binormal = np.cross(d1, d2)
    binormal /= np.linalg.norm(binormal, axis=1, keepdims=True)
    normal = np.cross(binormal, tangent)
    a = 2 * np.pi * np.arange(sides) / sides
    around = (np.cos(a)[None, :, None] * normal[:, None, :]
              + np.sin(a)[None, :, None] * binormal[:, None, :])  # (rings, sides, 3)
    ring_idx = np.arange(rings + 1) % rings
    side_idx = np.arange(sides + 1) % sides
    n = around[ring_idx][:, side_idx]  # the seams repeat the first ring and side exactly
    pos = c[ring_idx][:, None, :] * 0.5 + tube * 0.5 * n
    u, v = np.meshgrid(np.arange(rings + 1) / rings * 12, 1 - np.arange(sides + 1) / sides,
                       indexing="ij")  # v runs so that the mapping keeps its orientation
    uv = np.stack([u, v], -1)
    k = (np.arange(rings)[:, None] * (sides + 1) + np.arange(sides)).ravel() + 1
    quads = np.stack([k, k + 1, k + sides + 2, k + sides + 1], 1)  # counter-clockwise
    return pos.reshape(-1, 3), n.reshape(-1, 3), uv.reshape(-1, 2), quads


def knot_obj() -> bytes:
    pos, nor, uv, quads = knot()
    lines = ["# A (2, 3) torus knot made by tools/make_sample_meshes.py (bumpdemo).",
             "mtllib knot.mtl", "o knot"]
    lines += [f"v {x:.4f} {y:.4f} {z:.4f}" for x, y, z in pos]
    lines += [f"vt {a:.4f} {b:.4f}" for a, b in uv]
    lines += [f"vn {x:.4f} {y:.4f} {z:.4f}" for x, y, z in nor]
    lines += ["usemtl studs"]
    lines += ["f " + " ".join(f"{i}/{i}/{i}" for i in quad) for quad in quads]
    return ("\n".join(lines) + "\n").encode()


KNOT_MTL = b"""# The knot's material: a normal map of studs (tools/make_sample_meshes.py).
newmtl studs
Kd 0.8 0.8 0.8
norm knot_normal.png
"""


def rounded_box(n: int = 8, radius: float = 0.25
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """A cube [-1, 1]³ with edges rounded by ``radius``: positions, normals, UVs (glTF's,
    v down) and triangles, one ``n`` × ``n`` grid per face."""
    s = np.linspace(-1, 1, n + 1)
    a, b = np.meshgrid(s, s, indexing="xy")  # a along u, b along v (up)
    faces = [((0, 0, 1), (1, 0, 0), (0, 1, 0)), ((0, 0, -1), (-1, 0, 0), (0, 1, 0)),
             ((1, 0, 0), (0, 0, -1), (0, 1, 0)), ((-1, 0, 0), (0, 0, 1), (0, 1, 0)),
             ((0, 1, 0), (1, 0, 0), (0, 0, -1)), ((0, -1, 0), (1, 0, 0), (0, 0, 1))]
    positions, normals, uvs, tris = [], [], [], []
    k = (np.arange(n)[:, None] * (n + 1) + np.arange(n)).ravel()
    for f, (out, right, up) in enumerate(faces):
        cube = (np.array(out)[None, :] + a.reshape(-1, 1) * np.array(right)
                + b.reshape(-1, 1) * np.array(up))
        inner = np.clip(cube, -(1 - radius), 1 - radius)
        direction = cube - inner
        direction /= np.linalg.norm(direction, axis=1, keepdims=True)
        positions.append(inner + radius * direction)
        normals.append(direction)
        uvs.append(np.stack([(a.ravel() + 1) / 2, 1 - (b.ravel() + 1) / 2], 1))
        base = f * (n + 1) ** 2
        tris.append(np.concatenate([np.stack([k, k + 1, k + n + 2], 1),
                                    np.stack([k, k + n + 2, k + n + 1], 1)]) + base)
    return (np.concatenate(positions), np.concatenate(normals), np.concatenate(uvs),
            np.concatenate(tris))


def rounded_box_glb() -> bytes:
    pos, nor, uv, tri = rounded_box()
    image = normal_png(dimples(), 3.0)
    parts = [pos.astype("<f4").tobytes(), nor.astype("<f4").tobytes(),
             uv.astype("<f4").tobytes(), tri.astype("<u2").tobytes(), image]
    views, blob = [], b""
    for data in parts:
        views.append({"buffer": 0, "byteOffset": len(blob), "byteLength": len(data)})
        blob += data + bytes(-len(data) % 4)
    count = len(pos)
    doc = {
        "asset": {"version": "2.0", "generator": "bumpdemo tools/make_sample_meshes.py"},
        "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0, "name": "rounded box"}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1,
                                                   "TEXCOORD_0": 2},
                                    "indices": 3, "material": 0}]}],
        "materials": [{"name": "dimples", "normalTexture": {"index": 0, "scale": 1.0}}],
        "textures": [{"source": 0}], "images": [{"bufferView": 4, "mimeType": "image/png"}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": count, "type": "VEC3",
             "min": pos.min(0).tolist(), "max": pos.max(0).tolist()},
            {"bufferView": 1, "componentType": 5126, "count": count, "type": "VEC3"},
            {"bufferView": 2, "componentType": 5126, "count": count, "type": "VEC2"},
            {"bufferView": 3, "componentType": 5123, "count": tri.size, "type": "SCALAR"}],
        "bufferViews": views, "buffers": [{"byteLength": len(blob)}]}
    text = json.dumps(doc, separators=(",", ":")).encode()
    text += b" " * (-len(text) % 4)
    body = (struct.pack("<II", len(text), 0x4E4F534A) + text
            + struct.pack("<II", len(blob), 0x004E4942) + blob)
    return struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body


def sample_files() -> dict[str, bytes]:
    """Every file of assets/meshes/, by name."""
    return {"knot.obj": knot_obj(), "knot.mtl": KNOT_MTL,
            "knot_normal.png": normal_png(studs(), 3.0), "rounded_box.glb": rounded_box_glb()}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, default=ROOT / "assets" / "meshes")
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    for name, data in sample_files().items():
        (args.out / name).write_bytes(data)
        print(f"{args.out / name}: {len(data)} bytes")
    return 0


if __name__ == "__main__":
    sys.exit(main())
