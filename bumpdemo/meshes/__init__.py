"""Meshes of the user's own: plain NumPy data (mesh), MikkTSpace tangents (mikktspace),
and the OBJ and glTF 2.0 readers (obj, gltf) behind one :func:`load_mesh`. No GL here;
the limits every reader keeps are in :mod:`.limits`."""

from __future__ import annotations

from .load import MESH_SUFFIXES, TANGENT_SOURCES, ensure_tangents, load_mesh
from .mesh import EmbeddedImage, MaterialMaps, Mesh, MeshError

__all__ = ["MESH_SUFFIXES", "TANGENT_SOURCES", "EmbeddedImage", "MaterialMaps", "Mesh",
           "MeshError", "ensure_tangents", "load_mesh"]
