"""One way in for every model: :func:`load_mesh` picks the reader by extension, applies the
checks every format shares (finite values, zero-area triangles skipped and counted) and
the tangent choice, and returns the mesh with its notes (one line each).
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from .gltf import read_gltf
from .limits import MAX_MESH_FILE_BYTES, MAX_MESH_MEMORY, check_memory
from .mesh import Mesh, MeshError, Parts, unit_rows, vertex_normals, zero_area
from .mikktspace import with_mikktspace
from .obj import read_obj
from .source import ModelFiles

#: The model formats, by file extension.
MESH_SUFFIXES = {".obj": "Wavefront OBJ", ".gltf": "glTF 2.0 (JSON)", ".glb": "glTF 2.0 (binary)"}
#: Where tangents come from: the file's own (MikkTSpace where it has none, on demand), or
#: always regenerated with MikkTSpace.
TANGENT_SOURCES = ("file", "mikktspace")


def load_mesh(path: str | os.PathLike[str], tangents: str = "file", *,
              max_file_bytes: int = MAX_MESH_FILE_BYTES,
              max_memory: int = MAX_MESH_MEMORY) -> tuple[Mesh, list[str]]:
    """The mesh in the model file ``path`` and the notes on what was assumed or skipped.

    ``tangents="file"`` keeps a glTF's TANGENT attribute (the mesh has none where the file
    has none: :func:`ensure_tangents` makes them when a technique needs them);
    ``"mikktspace"`` regenerates them. Errors are :class:`MeshError`, one line."""
    if tangents not in TANGENT_SOURCES:
        raise MeshError(f"tangents must be {' or '.join(TANGENT_SOURCES)}, not {tangents!r}")
    files = ModelFiles(path, max_file_bytes)
    suffix = Path(path).suffix.lower()
    if suffix not in MESH_SUFFIXES:
        known = ", ".join(MESH_SUFFIXES)
        raise MeshError(f"{path}: unknown model extension {suffix or '(none)'!r}; give a "
                        f"{known} file")
    if suffix == ".obj":
        parts = read_obj(files, max_memory)
    else:
        parts = read_gltf(files, binary=suffix == ".glb", memory=max_memory)
    files.add_to_digest(f"tangents={tangents}")
    mesh = finish(files.name, parts, files.digest(), max_memory)
    notes = parts.notes
    if tangents == "mikktspace":
        mesh = with_mikktspace(mesh, max_memory) if mesh.uvs is not None else mesh
        notes.append(f"{files.name}: tangents regenerated with MikkTSpace"
                     if mesh.uvs is not None else
                     f"{files.name}: no texture coordinates, so no tangents")
    return mesh, notes


def finish(name: str, parts: Parts, digest: str, memory: int = MAX_MESH_MEMORY) -> Mesh:
    """A :class:`Mesh` of a reader's parts, after the checks every format shares."""
    check_memory(name, len(parts.positions), len(parts.indices), memory)
    for what, a in (("positions", parts.positions), ("normals", parts.normals),
                    ("texture coordinates", parts.uvs), ("tangents", parts.tangents)):
        if a is not None and not np.isfinite(a).all():
            raise MeshError(f"{name}: its {what} hold NaN or infinite values; fix the "
                            "model (or export it again)")
    indices = parts.indices
    flat = zero_area(parts.positions, indices)
    if flat.all():
        raise MeshError(f"{name}: every triangle has zero area, so there is nothing to "
                        "draw; fix the model")
    if flat.any():
        parts.notes.append(f"{name}: skipped {int(flat.sum())} zero-area triangles")
        indices = indices[~flat]
    normals = unit_rows(parts.normals)
    zero = np.linalg.norm(normals, axis=1) == 0
    if zero.any():
        normals[zero] = vertex_normals(parts.positions, indices)[zero]
        parts.notes.append(f"{name}: {int(zero.sum())} normals have zero length; computed "
                           "smooth ones for them")
    tangents = parts.tangents
    if tangents is not None:
        tangents = np.concatenate([unit_rows(tangents[:, :3]),
                                   np.where(tangents[:, 3:] < 0, -1.0, 1.0)], axis=1)
    return Mesh(positions=np.ascontiguousarray(parts.positions, np.float64),
                normals=np.ascontiguousarray(normals),
                uvs=None if parts.uvs is None else np.ascontiguousarray(parts.uvs, np.float64),
                tangents=tangents, indices=np.ascontiguousarray(indices, np.int64),
                maps=parts.maps, name=name, digest=digest)


def ensure_tangents(mesh: Mesh, max_memory: int = MAX_MESH_MEMORY
                    ) -> tuple[Mesh, str | None]:
    """``mesh`` with tangents (MikkTSpace where it has none) and a note when they were made;
    a :class:`MeshError` if it has no texture coordinates to make them from."""
    if mesh.tangents is not None:
        return mesh, None
    return with_mikktspace(mesh, max_memory), f"{mesh.name}: tangents made with MikkTSpace"
