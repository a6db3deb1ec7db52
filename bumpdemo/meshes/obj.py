"""Wavefront OBJ: ``v``/``vt``/``vn``, faces with negative indices and n-gons (fan-split),
objects and groups, and ``mtllib``/``usemtl`` with ``map_Kd``, ``map_Bump``/``bump``
(a height map, ``-bm`` its multiplier) and ``norm`` (a normal map).

Read line by line in one pass into typed arrays (linear time, memory bounded by the
limits); OBJ's v already points up the image, as the project's UVs do.
"""

from __future__ import annotations

import io
from array import array
from pathlib import Path

import numpy as np

from .limits import MAX_MESH_MEMORY, check_bytes
from .mesh import MaterialMaps, MeshError, Parts, row_ids, unit_rows, vertex_normals
from .source import ModelFiles, sniff

#: Map options and how many values each takes (``-o``, ``-s``, ``-t``: one to three).
_MAP_OPTIONS = {b"-bm": 1, b"-blendu": 1, b"-blendv": 1, b"-boost": 1, b"-cc": 1,
                b"-clamp": 1, b"-imfchan": 1, b"-texres": 1, b"-type": 1, b"-mm": 2,
                b"-o": 3, b"-s": 3, b"-t": 3}
_UNSUPPORTED = {b"l": "a line element ('l')", b"p": "a point element ('p')",
                b"curv": "a free-form curve", b"curv2": "a free-form curve",
                b"surf": "a free-form surface", b"cstype": "free-form geometry"}
_IGNORED = {b"o", b"g", b"s", b"mg", b"vp", b"usemap", b"maplib", b"shadow_obj",
            b"trace_obj", b"lod", b"bevel", b"c_interp", b"d_interp", b"call", b"csh"}
#: How often (in lines) the growing arrays are measured against the memory limit.
_CHECK_EVERY = 4096


def _lines(data: bytes) -> io.BytesIO:
    return io.BytesIO(data)


def _numbers(name: str, number: int, tokens: list[bytes], need: int, keep: int) -> list[float]:
    if len(tokens) < need:
        raise MeshError(f"{name}: line {number}: {tokens[0].decode(errors='replace')!r} needs "
                        f"{need} numbers, got {len(tokens) - 1}; fix the line")
    try:
        values = [float(t) for t in tokens[1:keep + 1]]
    except ValueError:
        raise MeshError(f"{name}: line {number}: {tokens[0].decode(errors='replace')!r} "
                        "needs numbers; fix the line") from None
    return values + [0.0] * (keep - len(values))


def _face(name: str, number: int, tokens: list[bytes], counts: tuple[int, int, int]
          ) -> list[int]:
    """A face line's vertices as (position, uv, normal) triples, flat and 1-based, 0 where
    absent; negative (relative) indices resolved against ``counts`` (defined so far)."""
    body = b" ".join(tokens[1:]).replace(b"//", b"/0/")
    slashes = body.count(b"/")
    per = slashes // (len(tokens) - 1)
    try:
        if per > 2 or per * (len(tokens) - 1) != slashes or body.endswith(b"/") \
                or b"/ " in body or b" /" in body or body.startswith(b"/"):
            raise ValueError
        values = list(map(int, body.replace(b"/", b" ").split()))
    except ValueError:
        raise MeshError(f"{name}: line {number}: a face vertex is not v, v/vt, v//vn or "
                        "v/vt/vn with whole numbers; fix the line") from None
    if per < 2:
        values = [x for k in range(0, len(values), per + 1)
                  for x in values[k:k + per + 1] + [0] * (2 - per)]
    if b"-" in body:
        for k, value in enumerate(values):
            if value < 0:
                count = counts[k % 3]
                if count + value < 0:
                    raise MeshError(f"{name}: line {number}: face index {value} reaches "
                                    f"back past the {count} defined so far; fix the face "
                                    "indices")
                values[k] = count + value + 1
    return values


def _map(files: ModelFiles, tokens: list[bytes], what: str) -> tuple[Path, float]:
    """A map statement's file (confined) and its ``-bm`` multiplier."""
    multiplier, k = 1.0, 1
    while k < len(tokens) and tokens[k].lower() in _MAP_OPTIONS:
        option, most = tokens[k].lower(), _MAP_OPTIONS[tokens[k].lower()]
        k += 1
        taken = 0
        while taken < most and k < len(tokens):
            if most == 3 and taken > 0:
                try:
                    float(tokens[k])
                except ValueError:
                    break
            if option == b"-bm":
                try:
                    multiplier = float(tokens[k])
                except ValueError:
                    raise MeshError(f"{files.name}: {what}: -bm needs a number") from None
            k, taken = k + 1, taken + 1
    if k >= len(tokens):
        raise MeshError(f"{files.name}: {what} names no file; give the image's name")
    reference = b" ".join(tokens[k:]).decode("utf-8", errors="replace")
    target = files.resolve(reference, what)
    if not files.is_file(reference, what):
        raise MeshError(f"{files.name}: {what} names {reference[:80]!r}, which is not a "
                        "file beside the model; copy the image there or fix the name")
    files.add_to_digest(f"map {what}:")
    files.read(reference, what)  # its content joins the digest (bounded)
    if not np.isfinite(multiplier):
        raise MeshError(f"{files.name}: {what}: -bm must be a finite number")
    return target, multiplier


def read_mtl(files: ModelFiles, reference: str, notes: list[str]) -> dict[str, MaterialMaps]:
    """The materials of one material library (maps only), by name."""
    if not files.is_file(reference, "mtllib"):
        notes.append(f"{files.name}: material library {reference!r} not found; "
                     "its materials have no maps")
        return {}
    data = files.read(reference, "mtllib")
    found: dict[str, dict[str, object]] = {}
    current: dict[str, object] | None = None
    for raw in _lines(data):
        tokens = raw.split(b"#", 1)[0].split()
        if not tokens:
            continue
        key = tokens[0].lower()
        if key == b"newmtl":
            current = found.setdefault(b" ".join(tokens[1:]).decode(errors="replace"), {})
        elif current is None:
            continue
        elif key == b"map_kd":
            current["base_color"] = _map(files, tokens, "map_Kd")[0]
        elif key in (b"map_bump", b"bump"):
            current["height"], current["height_scale"] = _map(files, tokens, "map_Bump")
        elif key == b"norm":
            current["normal"] = _map(files, tokens, "norm")[0]
    return {name: MaterialMaps(**fields) for name, fields in found.items()}  # type: ignore[arg-type]


def read_obj(files: ModelFiles, memory: int = MAX_MESH_MEMORY) -> Parts:
    """The parts of the OBJ file ``files.path`` (see the module docstring)."""
    name = files.name
    data = files.read_model()
    kind = sniff(data)
    if kind is not None:
        raise MeshError(f"{name}: is {kind}, not a Wavefront OBJ; give it its own extension")
    if b"\0" in data:
        raise MeshError(f"{name}: holds NUL bytes, so it is not a Wavefront OBJ (a text "
                        "file); give an OBJ file")
    v, vt, vn = array("d"), array("d"), array("d")
    corners = array("q")  # (position, uv, normal) per triangle corner, 1-based, 0: absent
    tri_material = array("l")
    materials: dict[str, MaterialMaps] = {}
    used: dict[str, int] = {}
    libraries: set[str] = set()
    notes: list[str] = []
    unknown, first_unknown = 0, ""
    current = -1
    pending = b""
    for number, raw in enumerate(_lines(data), 1):
        line = pending + raw.rstrip(b"\r\n")
        if line.endswith(b"\\"):
            pending = line[:-1] + b" "
            continue
        pending = b""
        tokens = line.split(b"#", 1)[0].split()
        if not tokens:
            continue
        key = tokens[0]
        if key == b"v":
            v.extend(_numbers(name, number, tokens, 4, 3))
        elif key == b"vt":
            vt.extend(_numbers(name, number, tokens, 2, 2))
        elif key == b"vn":
            vn.extend(_numbers(name, number, tokens, 4, 3))
        elif key == b"f":
            if len(tokens) < 4:
                raise MeshError(f"{name}: line {number}: a face needs at least 3 vertices, "
                                f"got {len(tokens) - 1}; fix the line")
            face = _face(name, number, tokens, (len(v) // 3, len(vt) // 2, len(vn) // 3))
            first = face[:3]
            for k in range(3, len(face) - 3, 3):
                corners.extend(first)
                corners.extend(face[k:k + 6])
                tri_material.append(current)
        elif key == b"usemtl":
            label = b" ".join(tokens[1:]).decode(errors="replace")
            current = used.setdefault(label, len(used))
        elif key == b"mtllib":
            for reference in b" ".join(tokens[1:]).decode(errors="replace").split():
                if reference not in libraries:
                    libraries.add(reference)
                    materials.update(read_mtl(files, reference, notes))
        elif key in _UNSUPPORTED:
            raise MeshError(f"{name}: line {number}: {_UNSUPPORTED[key]}; only faces are "
                            "drawn (remove it, or export the model as triangles)")
        elif key not in _IGNORED:
            unknown += 1
            first_unknown = first_unknown or f"line {number}"
        if number % _CHECK_EVERY == 0:
            check_bytes(name, "its vertices and faces",
                        8 * (len(v) + len(vt) + len(vn)) + 8 * 10 * len(corners), memory)
    check_bytes(name, "its vertices and faces",
                8 * (len(v) + len(vt) + len(vn)) + 8 * 10 * len(corners), memory)
    if unknown:
        notes.append(f"{name}: ignored {unknown} statements it does not know (the first on "
                     f"{first_unknown})")
    return _assemble(name, v, vt, vn, corners, tri_material, materials, list(used), notes)


def _assemble(name: str, v: array, vt: array, vn: array, corners: array,
              tri_material: array, materials: dict[str, MaterialMaps], used: list[str],
              notes: list[str]) -> Parts:
    if not corners:
        raise MeshError(f"{name}: has no faces, so there is nothing to draw; give an OBJ "
                        "with 'f' lines")
    c = np.frombuffer(corners, np.int64).reshape(-1, 3) - 1  # 0-based, -1: absent
    if (c[:, 0] == -1).any():
        raise MeshError(f"{name}: a face has vertex index 0 (OBJ counts from 1); fix the "
                        "face indices")
    sizes = (len(v) // 3, len(vt) // 2, len(vn) // 3)
    for k, what in enumerate(("vertex", "texture coordinate", "normal")):
        bad = (c[:, k] >= sizes[k]) | ((c[:, k] == -1) if k == 0 else False)
        if bad.any():
            raise MeshError(f"{name}: a face names {what} {int(c[bad][0, k]) + 1}, but the "
                            f"file defines {sizes[k]}; fix the face indices")
    p = np.frombuffer(v, np.float64).reshape(-1, 3)
    for what, a in (("positions", v), ("texture coordinates", vt), ("normals", vn)):
        if not np.isfinite(np.frombuffer(a, np.float64)).all():
            raise MeshError(f"{name}: its {what} hold NaN or infinite values; fix the model")
    inverse, first = row_ids(c)
    unique = c[first]
    indices = inverse.reshape(-1, 3).astype(np.int64)
    positions = p[unique[:, 0]]
    uvs = normals = None
    if (unique[:, 1] >= 0).any():
        t = np.frombuffer(vt, np.float64).reshape(-1, 2)
        uvs = np.where((unique[:, 1] >= 0)[:, None], t[np.maximum(unique[:, 1], 0)], 0.0)
        if (unique[:, 1] < 0).any():
            notes.append(f"{name}: some faces have no texture coordinates; they get (0, 0)")
    has_normal = unique[:, 2] >= 0
    if has_normal.any():
        n = unit_rows(np.frombuffer(vn, np.float64).reshape(-1, 3))
        normals = n[np.maximum(unique[:, 2], 0)]
    if not has_normal.all() or (normals is not None and
                                (np.linalg.norm(normals, axis=1) == 0).any()):
        smooth = vertex_normals(p, unique[:, 0][indices])[unique[:, 0]]
        if normals is None:
            normals = smooth
            notes.append(f"{name}: has no normals; computed smooth ones (area-weighted)")
        else:
            missing = ~has_normal | (np.linalg.norm(normals, axis=1) == 0)
            normals = np.where(missing[:, None], smooth, normals)
            notes.append(f"{name}: {int(missing.sum())} vertices have no (or a zero) "
                         "normal; computed smooth ones for them")
    maps = _choose_material(name, np.frombuffer(tri_material, np.dtype("l")), materials,
                            used, notes)
    return Parts(positions, normals, uvs, None, indices, maps, notes)


def _choose_material(name: str, tri_material: np.ndarray, materials: dict[str, MaterialMaps],
                     used: list[str], notes: list[str]) -> MaterialMaps:
    """The material whose maps the mesh shows: the one with maps on most triangles."""
    counts = np.bincount(tri_material[tri_material >= 0], minlength=len(used))
    with_maps = [(int(counts[k]), label) for k, label in enumerate(used)
                 if label in materials and materials[label].names()]
    missing = [label for label in used if label not in materials]
    if missing and materials:
        notes.append(f"{name}: material {missing[0]!r} is in no material library")
    if not with_maps:
        return MaterialMaps()
    with_maps.sort(key=lambda x: -x[0])
    chosen = with_maps[0][1]
    if len(with_maps) > 1:
        notes.append(f"{name}: {len(with_maps)} materials have maps; the maps of "
                     f"{chosen!r} (on the most faces) are shown on the whole mesh")
    return materials[chosen]
