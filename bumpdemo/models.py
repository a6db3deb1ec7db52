"""Models of the user's own as scene values: each file read once per state (its notes
kept), named by the path it came from, framed by its bounding sphere, its tangents made
on demand. The scene holds the :class:`~bumpdemo.meshes.Mesh`, so two scenes of the
same model compare and hash by its content (``Mesh.digest``), not by its path."""

from __future__ import annotations

import os
from collections import OrderedDict
from collections.abc import Hashable
from functools import lru_cache
from pathlib import Path

import numpy as np

from .files.inputs import is_stdin
from .maps.assets import asset_path
from .maps.cached import file_state
from .meshes import MESH_SUFFIXES, Mesh, MeshError, ensure_tangents, load_mesh
from .meshes.mesh import face_normals
from .meshes.mikktspace import with_mikktspace

#: Models kept by file state (the last few: the viewer's drops, a test's models).
MAX_MODELS = 8
_models: OrderedDict[Hashable, Mesh] = OrderedDict()
#: Per mesh read (by id; the mesh kept with it): the path it was read from. Per digest:
#: the notes of reading it.
_paths: dict[int, tuple[Mesh, str]] = {}
_notes: dict[str, list[str]] = {}


def load_model(path: str | os.PathLike[str]) -> Mesh:
    """The mesh in the model file ``path`` (the file's own tangents, if any), read once
    while the file stays the same; a one-line :class:`MeshError` if it cannot be used."""
    if is_stdin(path):
        raise MeshError("a mesh is read from a file, not stdin (its buffers and maps lie "
                        "beside it); give the model's path")
    state = file_state(Path(path))
    if state is None:  # missing, a folder, a FIFO: the reader's own line says which
        load_mesh(path)
        raise MeshError(f"{os.fspath(path)}: not a regular model file; check the path")
    key = (os.fspath(path), state)
    mesh = _models.get(key)
    if mesh is None:
        mesh, notes = load_mesh(path)
        _notes[mesh.digest] = list(notes)
        while len(_models) >= MAX_MODELS:
            _models.popitem(last=False)
        _models[key] = mesh
    _models.move_to_end(key)
    _paths[id(mesh)] = (mesh, os.fspath(path))
    return mesh


def model_path(mesh: Mesh) -> str | None:
    """The path ``mesh`` was read from (None for a mesh made of arrays)."""
    held = _paths.get(id(mesh))
    return held[1] if held is not None and held[0] is mesh else None


def model_notes(mesh: Mesh) -> list[str]:
    """The notes of reading ``mesh`` (normals computed, triangles skipped, …)."""
    return list(_notes.get(mesh.digest, ()))


@lru_cache(maxsize=16)
def framing(mesh: Mesh) -> tuple[tuple[float, float, float], float]:
    """(centre, radius) of the mesh's bounding sphere: what the camera frames; the scene
    counts ``camera_distance`` and the light's distance in these radii."""
    centre, radius = mesh.bounding_sphere()
    return (float(centre[0]), float(centre[1]), float(centre[2])), float(radius)


#: A model whose triangles' area-weighted mean normal is at least this long faces one
#: way (a panel of samples): it is turned about +y to face the camera (+z).
FACING = 0.5


@lru_cache(maxsize=16)
def facing_yaw(mesh: Mesh) -> float:
    """The turn about +y (degrees) that brings a model facing one way to face +z (0 for
    one that faces every way, as closed shapes do)."""
    fn = face_normals(mesh.positions, mesh.indices)
    area = np.linalg.norm(fn, axis=1).sum()
    mean = fn.sum(axis=0) / area if area > 0 else np.zeros(3)
    if np.hypot(mean[0], mean[2]) < FACING:
        return 0.0
    return float(-np.degrees(np.arctan2(mean[0], mean[2])))


def normalising_matrix(mesh: Mesh) -> np.ndarray:
    """Model → framed units: the bounding sphere moved to the origin, its radius 1, and
    a model facing one way turned to face +z (:func:`facing_yaw`)."""
    centre, radius = framing(mesh)
    m = np.eye(4)
    m[:3, :3] /= radius
    m[:3, 3] = -np.asarray(centre) / radius
    yaw = np.radians(facing_yaw(mesh))
    c, s = np.cos(yaw), np.sin(yaw)
    turn = np.array([[c, 0, s, 0], [0, 1, 0, 0], [-s, 0, c, 0], [0, 0, 0, 1.0]])
    return turn @ m


@lru_cache(maxsize=8)
def with_tangents(mesh: Mesh, source: str) -> tuple[Mesh, str | None]:
    """``mesh`` with tangents: the file's own where it has them (``source="file"``,
    MikkTSpace otherwise) or always MikkTSpace (``"mikktspace"``), and the note saying
    they were made. A mesh without texture coordinates has none to make."""
    if mesh.uvs is None:
        raise MeshError(f"{mesh.name}: has no texture coordinates, so no tangents can be "
                        "made; export it with UVs")
    if source == "mikktspace":
        return with_mikktspace(mesh), f"{mesh.name}: tangents regenerated with MikkTSpace"
    return ensure_tangents(mesh)


def sample_models() -> list[Path]:
    """The sample models shipped in ``assets/meshes/`` (``bumpdemo list`` shows them)."""
    folder = asset_path("meshes")
    return sorted(p for p in folder.glob("*") if p.suffix.lower() in MESH_SUFFIXES)


def forget_models() -> None:
    """Empty the memo (a test's fresh "process")."""
    _models.clear()
    framing.cache_clear()
    facing_yaw.cache_clear()
    with_tangents.cache_clear()


__all__ = ["MAX_MODELS", "forget_models", "framing", "load_model", "model_notes",
           "model_path", "normalising_matrix", "sample_models", "with_tangents"]
