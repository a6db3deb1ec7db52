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
from .maps import cached, images, mipmaps
from .maps.heightfield import Source
from .maps.normalmap import encode_normals, with_magnitude
from .meshes import EmbeddedImage, MeshError
from .meshes.mesh import MapSource, unit_rows
from .models import with_tangents
from .scene import Scene, color_source, field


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
    if tangents:
        t = mesh.tangents[:, :3]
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


def height_source(scene: Scene) -> Source:
    """The height field the scene's bumps come from: the scene's, the model's height
    map, a flat one for a model that brings only a normal map, or the default."""
    height = model_map(scene, "height")
    if height is not None:
        return decoded(height, grey=True)
    if model_map(scene, "normal") is not None:
        return FLAT
    return scene.heightfield


#: The height field of a surface without bumps (a model with only a normal map: emboss
#: draws it flat until heights are integrated from its normals).
FLAT = np.zeros((4, 4), np.float32)
FLAT.flags.writeable = False


def surface_color(scene: Scene) -> Source:
    """The colour texture: the scene's, the model's base colour, grey for a model that
    brings its own bumps, else the default (the shipped height field's colours)."""
    base = model_map(scene, "base_color")
    if base is not None:
        return decoded(base)
    if scene.texture is None and scene.mesh is not None and (
            model_map(scene, "normal") is not None or model_map(scene, "height") is not None):
        return GREY
    return color_source(scene)


GREY = np.full((4, 4, 3), 200, np.uint8)
GREY.flags.writeable = False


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


def model_normals(scene: Scene) -> np.ndarray | None:
    """The model's normal map as unit tangent-space vectors (float32, GL row order),
    glTF's ``scale`` applied to x and y, where the scene's bumps come from it."""
    source = model_map(scene, "normal")
    if source is None or model_map(scene, "height") is not None:
        return None
    rgb = decoded(source)
    if rgb.ndim != 3 or rgb.shape[2] < 3:
        raise MeshError(f"{scene.mesh.name}: its normal map is not an RGB image")
    scale = scene.mesh.maps.normal_scale

    def build() -> list[np.ndarray]:
        v = rgb[..., :3].astype(np.float64) * (2.0 / 255.0) - 1.0
        v[..., :2] *= scale
        return [np.ascontiguousarray(unit_rows(v), np.float32)]

    return cached.memoised(("model normals", scene.mesh.digest, scale), build)[0]


def model_normal_chain(scene: Scene, vectors: np.ndarray) -> list[np.ndarray]:
    """dot3's 8-bit chain of the model's normal map, in the scene's mipmap mode."""
    return cached.memoised(("model normal chain", scene.mesh.digest, scene.mipmaps),
                           lambda: mipmaps.normal_map_mip_chain(
                               with_magnitude(encode_normals(vectors)), scene.mipmaps))


def model_float_chain(scene: Scene, vectors: np.ndarray) -> list[np.ndarray]:
    """The float chain of the model's normal map (perpixel's)."""
    return cached.memoised(("model float chain", scene.mesh.digest),
                           lambda: mipmaps.float_mip_chain(vectors))


__all__ = ["FLAT", "GREY", "Surface", "decoded", "height_source", "map_key", "model_map",
           "model_normal_chain", "model_normals", "model_float_chain", "surface",
           "surface_color", "surface_key"]
