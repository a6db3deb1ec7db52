"""Which techniques can draw a scene's surface, from the registry's ``surface`` and
``torus_only``: the one place that says the exact ray cast (``reference``) is the
torus' alone, and that ``perpixel`` (the same formula on the same mesh and maps) is
what a model is measured against. Imports no moderngl."""

from __future__ import annotations

from collections.abc import Sequence

from ..errors import BumpdemoError
from ..scene import Scene
from . import REFERENCE, check_technique, technique_info, technique_names

#: What a model's pictures are compared with: the exact formula per pixel on the mesh.
MESH_REFERENCE = "perpixel"


class NotDrawable(BumpdemoError):
    """A technique cannot draw the scene's surface (one line: why, and what to use)."""


def comparison_base(scene: Scene) -> str:
    """The technique a scene's pictures are measured against: the ray-cast
    ``reference`` for the torus, ``perpixel`` for a model."""
    return REFERENCE if scene.mesh is None else MESH_REFERENCE


def check_drawable(scene: Scene, technique: str) -> None:
    """A one-line :class:`NotDrawable` if ``technique`` cannot draw ``scene``: a
    torus-only technique with a mesh, or a model without what the technique reads."""
    info = technique_info(check_technique(technique))
    mesh = scene.mesh
    if mesh is None:
        return
    if info.torus_only:
        raise NotDrawable(f"{info.name} ray-casts the analytic torus and cannot draw the "
                          f"mesh {mesh.name}; compare with {MESH_REFERENCE} (the exact "
                          "formula per pixel on the mesh) instead")
    if "uvs" in info.surface and mesh.uvs is None:
        raise NotDrawable(f"{info.name} needs texture coordinates, and the mesh "
                          f"{mesh.name} has none; export it with UVs (wireframe draws it "
                          "as it is)")


def drawable(scene: Scene, names: Sequence[str] | None = None) -> tuple[str, ...]:
    """The techniques of ``names`` (default: all) that can draw ``scene``."""
    out = []
    for name in technique_names() if names is None else names:
        try:
            check_drawable(scene, name)
        except NotDrawable:
            continue
        out.append(name)
    return tuple(out)


__all__ = ["MESH_REFERENCE", "NotDrawable", "check_drawable", "comparison_base",
           "drawable"]
