#!/usr/bin/env python3
"""The big cases of the mesh readers' bounds (issue 36), too slow for the suite.

    python tools/mesh_limits.py [--megabytes 8 16 32]

For OBJ and glTF files of growing size (valid grids, and junk: random statements, deep
and wide JSON), each is loaded in a fresh process; the seconds and the peak resident
memory are printed, with the ratio to the smallest size, so that linear time and
bounded memory can be read off. Files above the size bound are refused from fstat
(a sparse file, never read), and a count of 10^12 before anything is allocated.
"""

from __future__ import annotations

import argparse
import json
import random
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

PROBE = """
import resource, sys, time
sys.path.insert(0, {root!r})
from bumpdemo.errors import BumpdemoError
from bumpdemo.meshes import load_mesh
start = time.perf_counter()
try:
    mesh, notes = load_mesh({path!r})
    outcome = f"mesh of {{mesh.triangle_count}} triangles"
except BumpdemoError as exc:
    outcome = "refused: " + str(exc)[:90]
took = time.perf_counter() - start
try:  # this process's own high-water mark (ru_maxrss may keep the forking parent's)
    status = open("/proc/self/status").read()
    peak = int(status.split("VmHWM:")[1].split()[0]) / 1024
except (OSError, IndexError):
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
print(f"{{took:.2f}}|{{peak:.0f}}|{{outcome}}")
"""


def valid_obj(megabytes: int) -> bytes:
    """A square grid of quads with UVs, about ``megabytes`` long (about 90 bytes a quad)."""
    side = max(2, int(((megabytes << 20) / 90) ** 0.5))
    lines = [f"v {i}.5 {j}.25 0.125" for j in range(side + 1) for i in range(side + 1)]
    lines += [f"vt {i / side:.4f} {j / side:.4f}" for j in range(side + 1)
              for i in range(side + 1)]
    for j in range(side):
        for i in range(side):
            a = j * (side + 1) + i + 1
            lines.append(f"f {a}/{a} {a + 1}/{a + 1} {a + side + 2}/{a + side + 2} "
                         f"{a + side + 1}/{a + side + 1}")
    return "\n".join(lines).encode()


def junk_obj(megabytes: int, rng: random.Random) -> bytes:
    """Statements that parse but draw nothing: comments, groups, unknown words, UVs."""
    pieces = [b"vt 0.5 0.25\n", b"# comment\n", b"usemtl m\n", b"g a b c\n",
              b"vn 0 0 1\n", b"s off\n", b"zzz 1 2 3\n", b"o thing\n", b"\\\n"]
    block = b"".join(rng.choice(pieces) for _ in range(4096))
    return block * max(1, (megabytes << 20) // len(block))


def junk_json(megabytes: int) -> bytes:
    """A glTF whose JSON is one wide array of small numbers."""
    numbers = ",".join(["0"] * ((megabytes << 20) // 2))
    return ('{"asset":{"version":"2.0"},"extras":[' + numbers + "]}").encode()


def deep_json() -> bytes:
    return b'{"asset":{"version":"2.0"},"x":' + b"[" * 100_000 + b"]" * 100_000 + b"}"


def huge_count(folder: Path) -> Path:
    doc = {"asset": {"version": "2.0"}, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
           "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
           "accessors": [{"bufferView": 0, "componentType": 5126, "count": 10**12,
                          "type": "VEC3"}],
           "bufferViews": [{"buffer": 0, "byteLength": 12}],
           "buffers": [{"byteLength": 12, "uri": "data:application/octet-stream;base64,"
                        "AAAAAAAAAAAAAAAA"}]}
    path = folder / "count.gltf"
    path.write_text(json.dumps(doc))
    return path


def probe(path: Path) -> tuple[float, float, str]:
    code = PROBE.format(root=str(ROOT), path=str(path))
    start = time.perf_counter()
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=1200)
    line = out.stdout.strip().splitlines()[-1] if out.stdout.strip() else ""
    if "|" not in line:
        return time.perf_counter() - start, 0.0, f"BROKEN: {out.stderr.strip()[-200:]}"
    took, peak, outcome = line.split("|", 2)
    return float(took), float(peak), outcome


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--megabytes", type=int, nargs="+", default=[8, 16, 32])
    args = parser.parse_args(argv)
    rng = random.Random(36)
    broken = False
    with tempfile.TemporaryDirectory(prefix="bumpdemo-mesh-limits-") as tmp:
        folder = Path(tmp)
        cases = {"valid OBJ grid": lambda mb: (valid_obj(mb), ".obj"),
                 "junk OBJ statements": lambda mb: (junk_obj(mb, rng), ".obj"),
                 "wide JSON glTF": lambda mb: (junk_json(mb), ".gltf")}
        for label, make in cases.items():
            first = None
            for mb in args.megabytes:
                data, suffix = make(mb)
                path = folder / f"case{suffix}"
                path.write_bytes(data)
                took, peak, outcome = probe(path)
                first = first or (took / len(data), len(data))
                ratio = (took / len(data)) / first[0] if first[0] else 0
                print(f"{label:22s} {len(data) / 2**20:7.1f} MB  {took:7.2f} s  "
                      f"(x{ratio:.2f} per byte)  peak {peak:6.0f} MB  {outcome}")
                broken |= outcome.startswith("BROKEN")
        big = folder / "big.obj"
        with open(big, "wb") as f:
            f.truncate(300 << 20)
        deep = folder / "deep.gltf"
        deep.write_bytes(deep_json())
        for label, path in (("300 MB sparse OBJ", big), ("JSON nested 100000 deep", deep),
                            ("accessor count 10^12", huge_count(folder))):
            took, peak, outcome = probe(path)
            print(f"{label:30s} {took:7.2f} s  peak {peak:6.0f} MB  {outcome}")
            broken |= outcome.startswith("BROKEN")
    return 1 if broken else 0


if __name__ == "__main__":
    sys.exit(main())
