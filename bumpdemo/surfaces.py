"""The surface a scene draws, as the arrays every technique reads (positions, normals,
tangents, binormals, UVs, triangles, edges): the torus or a model, through one path. And
the maps it wears: named in the scene over the model's material maps, over the defaults.
NumPy only."""

from __future__ import annotations

from collections.abc import Hashable
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

from .geometry import torus
from .maps import cached, images
from .maps.heightfield import Source
from .maps.normal_file import NormalSource
from .meshes import EmbeddedImage
from .meshes.mesh import MapSource, unit_rows
from .models import with_tangents
from .scene import Scene, color_source, field, normal_mapped


@dataclass(frozen=True)
class Surface:
    """What the GPU mesh is made of: vertices in ``geometry.VERTEX_FORMAT`` (float32,
    n × 14), triangles (m × 3) and edges (k × 2), uint32."""

    vertices: np.ndarray
    triangles: np.ndarray
    edges: np.ndarray


def surface_key(scene: Scene, tangents: bool) -> Hashable:
    """What :func:`surface` depends on: the torus' fields, or the model's content and,
    where ``tangents`` are wanted, where they come from."""
    if scene.mesh is None:
        return (scene.major_radius, scene.minor_radius, scene.rings, scene.sides,
                scene.texture_repeat)
    return ("mesh", scene.mesh.digest, scene.tangents if tangents else None)


def surface(scene: Scene, tangents: bool) -> Surface:
    """The scene's surface; a model's tangents are made only if ``tangents`` (the views
    that read no tangent space build none), the binormal ``w · cross(N, T)``."""
    if scene.mesh is None:
        m = torus(scene.major_radius, scene.minor_radius, scene.rings, scene.sides,
                  scene.texture_repeat)
        return Surface(m.interleaved(), np.ascontiguousarray(m.indices), m.edges())
    mesh = with_tangents(scene.mesh, scene.tangents)[0] if tangents else scene.mesh
    n = mesh.vertex_count
    frame = np.zeros((n, 6))
    if tangents:  # T made orthogonal to N (a file's may not be), then B = w·N×T
        nt = mesh.tangents[:, :3] - mesh.normals * (mesh.normals * mesh.tangents[:, :3]
                                                    ).sum(axis=1, keepdims=True)
        t = unit_rows(nt)
        frame[:, :3] = t
        frame[:, 3:] = mesh.tangents[:, 3:] * np.cross(mesh.normals, t)
    uvs = mesh.uvs if mesh.uvs is not None else np.zeros((n, 2))
    vertices = np.concatenate([mesh.positions, mesh.normals, frame, uvs], axis=1)
    return Surface(np.ascontiguousarray(vertices, np.float32),
                   np.ascontiguousarray(mesh.indices, np.uint32),
                   np.ascontiguousarray(mesh.edges(), np.uint32))


# ---- maps: the scene's over the model's over the defaults --------------------------
def _named(scene: Scene, name: str) -> bool:
    """Whether the scene names the map field ``name`` (not at its default)."""
    return not field(name).is_default(getattr(scene, name))


def model_map(scene: Scene, kind: str) -> MapSource | None:
    """The model's ``kind`` map ("base_color", "normal", "height") where the scene names
    none in its place (``texture`` for the colour, ``heightfield`` for the bumps)."""
    if scene.mesh is None or _named(scene, "texture" if kind == "base_color"
                                    else "heightfield"):
        return None
    return getattr(scene.mesh.maps, kind)


def normal_source(scene: Scene) -> tuple[NormalSource, str] | None:
    """The normal map the scene's bumps come from, with its convention: the scene's
    ``normalmap``, else a model's normal map (glTF's convention, green up; its
    ``scale`` applied) where the scene names no height field; None: bumps from heights."""
    if not normal_mapped(scene):
        return None
    if scene.normalmap is not None:
        return scene.normalmap, scene.normal_convention
    source = scene.mesh.maps.normal
    rgb = decoded(source)
    scale = scene.mesh.maps.normal_scale
    return (rgb if scale == 1.0 else _scaled(rgb, scale)), "gl"


_scaled_memo: dict[tuple[int, float], tuple[np.ndarray, np.ndarray]] = {}


def _scaled(rgb: np.ndarray, scale: float) -> np.ndarray:
    """glTF's ``normalTexture.scale``: x and y of the decoded vectors times it (float
    vectors in [-1, 1], kept per decoded map)."""
    held = _scaled_memo.get((id(rgb), scale))
    if held is not None and held[0] is rgb:
        return held[1]
    v = rgb[..., :3].astype(np.float32) * np.float32(2 / 255) - np.float32(1)
    v[..., :2] *= np.float32(scale)
    v /= np.maximum(np.linalg.norm(v, axis=-1, keepdims=True), np.float32(1e-12))
    np.clip(v, -1.0, 1.0, out=v)
    v.flags.writeable = False
    if len(_scaled_memo) > 4:
        _scaled_memo.clear()
    _scaled_memo[(id(rgb), scale)] = (rgb, v)
    return v


def height_source(scene: Scene) -> Source:
    """The height field the scene's bumps come from where no normal map gives them: the
    scene's, the model's height map, or the default."""
    height = model_map(scene, "height")
    return scene.heightfield if height is None else decoded(height, grey=True)


def surface_color(scene: Scene) -> Source:
    """The colour texture: the scene's, the model's base colour, grey for a model that
    brings its own bumps, else the default (the shipped height field's colours)."""
    base = model_map(scene, "base_color")
    if base is not None:
        return decoded(base)
    if scene.texture is None and scene.mesh is not None and (
            model_map(scene, "normal") is not None or model_map(scene, "height") is not None):
        return GREY  # (the scene's own normal map makes color_source grey too)
    return color_source(scene)


def bump_scale(scene: Scene) -> float:
    """The slope the height field is drawn with: ``bump_scale``, times a model's own
    height map's multiplier (OBJ's ``bump -bm``) where that map is the one drawn."""
    if normal_source(scene) is None and model_map(scene, "height") is not None:
        return scene.bump_scale * scene.mesh.maps.height_scale
    return scene.bump_scale


def surface_heights(scene: Scene, max_side: int | None = None) -> np.ndarray:
    """The scene's heights (float, GL row order): of its height field, or integrated
    from its normal map (the scene's or the model's)."""
    normals = normal_source(scene)
    if normals is not None:
        return cached.file_heights(*normals, max_side)[0]
    return cached.heightfield_of(height_source(scene), max_side)


def surface_normal_chain(scene: Scene, max_side: int | None = None) -> list[np.ndarray]:
    """The scene's 8-bit Dot3 normal-map chain (RGB = N', A = mag), in its mipmap mode:
    of its height field at ``bump_scale``, or of its normal map's own normals."""
    normals = normal_source(scene)
    if normals is not None:
        return cached.file_normal_chain(*normals, max_side, scene.mipmaps)
    return cached.normal_map_chain(height_source(scene), max_side, bump_scale(scene),
                                   scene.mipmaps)


GREY = np.full((4, 4, 3), 200, np.uint8)
GREY.flags.writeable = False


def bump_key(scene: Scene) -> Hashable:
    """A cheap key of what the scene's bumps come from: its normal map (the scene's or
    the model's) with its convention, or its height field with the slope drawn."""
    normals = normal_source(scene)
    if normals is not None:
        return ("normal map", map_key(normals[0]), normals[1])
    return ("heights", map_key(height_source(scene)), float(bump_scale(scene)))


def map_key(source: Source) -> Hashable:
    """A cheap key for a map source of this module (decoded model maps by identity)."""
    if isinstance(source, np.ndarray):
        return ("decoded", id(source))
    return ("path", str(source))


@lru_cache(maxsize=8)
def _decode(image: EmbeddedImage | Path, grey: bool) -> np.ndarray:
    data = images.image_bytes(image) if isinstance(image, Path) else image.data
    name = str(image) if isinstance(image, Path) else image.name
    img = images.open_image(name, data)
    with img:
        a = np.asarray(img.convert("L" if grey else "RGB"))
    a = np.ascontiguousarray(a[::-1])  # file rows top-first → GL order
    a.flags.writeable = False
    return a


def decoded(source: MapSource, grey: bool = False) -> np.ndarray:
    """A model's map as an array in GL row order (uint8 RGB, or grey)."""
    if isinstance(source, np.ndarray):
        return source
    return _decode(source, grey)


__all__ = ["GREY", "Surface", "bump_scale", "decoded", "height_source", "map_key", "model_map",
           "normal_source", "surface", "surface_color", "surface_heights", "surface_key",
           "surface_normal_chain"]
