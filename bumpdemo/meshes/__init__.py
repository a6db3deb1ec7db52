"""Meshes of the user's own: plain NumPy data (mesh), MikkTSpace tangents (mikktspace),
and the OBJ and glTF 2.0 readers (obj, gltf) behind one ``load_mesh``. No GL here;
the limits every reader keeps are in :mod:`.limits`."""

from __future__ import annotations

from .mesh import EmbeddedImage, MaterialMaps, Mesh, MeshError

__all__ = ["EmbeddedImage", "MaterialMaps", "Mesh", "MeshError"]
