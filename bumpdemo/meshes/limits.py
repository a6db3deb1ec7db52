"""The bounds every mesh reader keeps, stated once: file size, counts, memory.

A file above :data:`MAX_MESH_FILE_BYTES` is refused before it is read; a count from a
header (vertices, indices, an accessor) is turned into bytes and refused above
:data:`MAX_MESH_MEMORY` before anything of that size is allocated.
"""

from __future__ import annotations

from .mesh import MeshError

#: The largest OBJ, .gltf, .glb or external buffer read (refused at once above it).
MAX_MESH_FILE_BYTES = 256 << 20
#: The most bytes of arrays one mesh may need (positions, normals, UVs, tangents, indices,
#: and the readers' working copies); a count that needs more is refused before allocating.
MAX_MESH_MEMORY = 1 << 30
#: Bytes a vertex costs once loaded: float64 position, normal, UV, tangent (3+3+2+4).
VERTEX_BYTES = 8 * 12
#: Bytes a triangle costs once loaded: three int64 indices and the per-corner work arrays.
TRIANGLE_BYTES = 8 * 3 * 8
#: Bytes MikkTSpace's working arrays cost per triangle at their peak (measured: 1540).
TANGENT_TRIANGLE_BYTES = 1600
#: The deepest glTF node hierarchy followed (a cycle or a chain deeper is refused).
MAX_NODE_DEPTH = 64


def check_memory(name: str, vertices: int, triangles: int,
                 limit: int = MAX_MESH_MEMORY) -> None:
    """Refuse a mesh whose counts would need more than ``limit`` bytes (before allocating)."""
    need = int(vertices) * VERTEX_BYTES + int(triangles) * TRIANGLE_BYTES
    if need > limit:
        raise MeshError(f"{name}: {vertices} vertices and {triangles} triangles need about "
                        f"{need >> 20} MiB, above the {limit >> 20} MiB limit for a mesh; "
                        "give a smaller model (or decimate it)")


def check_bytes(name: str, what: str, nbytes: int, limit: int = MAX_MESH_MEMORY) -> None:
    """Refuse to allocate ``nbytes`` for ``what`` above ``limit``."""
    if nbytes > limit:
        raise MeshError(f"{name}: {what} would need {nbytes >> 20} MiB, above the "
                        f"{limit >> 20} MiB limit for a mesh; give a smaller model")
