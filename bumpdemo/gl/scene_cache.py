"""The GL objects of one context that a scene needs, each uploaded once from its maps.

One slot per kind (mesh, textures, cube map), filled when a technique first asks and
refilled only when the scene inputs it depends on change (the old objects released).
The NumPy maps come from the process's one memo (maps/cached.py); none is kept here.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TypeVar

import moderngl
import numpy as np

from ..files.inputs import is_stdin
from ..geometry import torus
from ..maps import cached
from ..maps.assets import asset_names
from ..scene import ImageSource, Scene, color_source
from .textures import upload_color, upload_cubemap, upload_mipmapped_2d

T = TypeVar("T")


def source_key(source: ImageSource | None) -> Hashable:
    """A key that changes when the image behind ``source`` changes."""
    if source is None or isinstance(source, np.ndarray):
        return None if source is None else ("array", cached.array_digest(source))
    if is_stdin(source):
        return ("stdin",)
    return ("file", str(source), cached.file_state(Path(source)))


def release_all(value: Any) -> None:
    """Release a GL object (or a :class:`GpuMesh`), or every one in a tuple or list."""
    if value is None:
        return
    if isinstance(value, (list, tuple)):
        for item in value:
            release_all(item)
    elif hasattr(value, "release"):
        value.release()


@dataclass
class GpuMesh:
    """The torus on the GPU: one interleaved vertex buffer, triangle and edge indices."""

    vbo: moderngl.Buffer
    ibo: moderngl.Buffer
    edge_ibo: moderngl.Buffer

    def release(self) -> None:
        release_all((self.vbo, self.ibo, self.edge_ibo))


class SceneResources:
    """The slots (see module docstring) of one GL context."""

    def __init__(self, ctx: moderngl.Context) -> None:
        self.ctx = ctx
        self._slots: dict[str, tuple[Hashable, Any]] = {}
        #: The last (source, key) per scene field: see :meth:`source_key`.
        self._source_keys: dict[str, tuple[ImageSource, Hashable]] = {}
        #: Images with a longer side (after resampling) are refused from the header.
        self.max_texture_size = int(ctx.info.get("GL_MAX_TEXTURE_SIZE") or 2048)

    def slot(self, name: str, key: Hashable, build: Callable[[], T]) -> T:
        """The value in slot ``name`` for ``key``, building (and replacing) it if needed."""
        held = self._slots.get(name)
        if held is not None and held[0] == key:
            return held[1]
        if held is not None:
            release_all(held[1])
            del self._slots[name]
        value = build()
        self._slots[name] = (key, value)
        return value

    def source_key(self, field: str, source: ImageSource | None) -> Hashable:
        """:func:`source_key` of the scene field ``field``'s image ``source``, looked up
        on disk only when that field's value changes (or after :meth:`reload`)."""
        if not isinstance(source, (str, Path)):
            return source_key(source)
        held = self._source_keys.get(field)
        if held is not None and type(held[0]) is type(source) and held[0] == source:
            return held[1]
        key = source_key(source)
        self._source_keys[field] = (source, key)
        return key

    def reload(self) -> None:
        """Look at the image files again on the next draw (a changed file is read again)."""
        self._source_keys.clear()

    def filled(self) -> list[str]:
        """Names of the slots built so far (tests check what was *not* built)."""
        return sorted(self._slots)

    def release(self) -> None:
        for _, value in self._slots.values():
            release_all(value)
        self._slots.clear()

    # ---- the slots -------------------------------------------------------------
    def mesh(self, scene: Scene) -> GpuMesh:
        key = (scene.major_radius, scene.minor_radius, scene.rings, scene.sides,
               scene.texture_repeat)

        def build() -> GpuMesh:
            m = torus(*key)
            # The arrays themselves, not .tobytes() copies: moderngl reads their buffers.
            return GpuMesh(
                vbo=self.ctx.buffer(m.interleaved()),
                ibo=self.ctx.buffer(np.ascontiguousarray(m.indices)),
                edge_ibo=self.ctx.buffer(m.edges()),
            )

        return self.slot("mesh", key, build)

    def color_texture(self, scene: Scene) -> moderngl.Texture:
        if (scene.texture is None and scene.normalmap is None
                and isinstance(scene.heightfield, str)
                and scene.heightfield in asset_names()):
            # A shipped asset's own colour texture, keyed by name: shipped files do not change.
            key: Hashable = ("asset color", scene.heightfield)
        else:
            key = self.source_key("texture", color_source(scene))

        def build() -> moderngl.Texture:
            rgb = cached.color_texture_of(color_source(scene), self.max_texture_size)
            # Uploaded as opaque RGBA, the normal map's format (same texels and mip levels).
            opaque = np.empty((*rgb.shape[:2], 4), np.uint8)
            opaque[..., :3] = rgb
            opaque[..., 3] = 255
            return upload_color(self.ctx, opaque)

        return self.slot("color_texture", key, build)

    def height(self, scene: Scene) -> np.ndarray:
        """The scene's height field (float, GL row order), from the memo; with a normal
        map, the heights integrated from it (maps/integrate.py)."""
        if scene.normalmap is not None:
            return cached.file_heights(scene.normalmap, scene.normal_convention,
                                       self.max_texture_size)[0]
        return cached.heightfield_of(scene.heightfield, self.max_texture_size)

    def _height_key(self, scene: Scene) -> Hashable:
        """What the surface's maps depend on: the height field, or the normal map (and
        its convention) that replaces it."""
        if scene.normalmap is not None:
            return ("normal map", self.source_key("normalmap", scene.normalmap),
                    scene.normal_convention)
        return self.source_key("heightfield", scene.heightfield)

    def height_texture(self, scene: Scene) -> moderngl.Texture:
        """The height field as a grey texture reading (h, h, h, 1), with mipmaps (a source
        a pasted combiner setup may bind)."""
        return self.slot("height_texture", self._height_key(scene),
                         lambda: upload_color(self.ctx, self.height(scene), swizzle="RRR1"))

    def emboss_maps(self, scene: Scene, *, quantized: bool = True
                    ) -> tuple[moderngl.Texture, moderngl.Texture]:
        """Half-intensity bump and inverted bump textures (emboss passes 1 and 2); 8-bit
        as on the card, or float (``quantized=False``, the report's error budget)."""

        def build() -> tuple[moderngl.Texture, moderngl.Texture]:
            if scene.normalmap is not None:
                chains = cached.file_emboss_chains(
                    scene.normalmap, scene.normal_convention, self.max_texture_size,
                    half_intensity=True, quantized=quantized)
            else:
                chains = cached.emboss_chains(scene.heightfield, self.max_texture_size,
                                              half_intensity=True, quantized=quantized)
            # GL_LINEAR_MIPMAP_NEAREST, as NeHe's lesson 22 sets for its bump maps (the
            # period's cheap mip filter); read as (L, L, L, 1), like GL_LUMINANCE.
            return tuple(upload_mipmapped_2d(  # type: ignore[return-value]
                self.ctx, levels, filter=(moderngl.LINEAR_MIPMAP_NEAREST, moderngl.LINEAR),
                swizzle="RRR1") for levels in chains)

        name = "emboss_maps" if quantized else "emboss_maps_float"
        return self.slot(name, self._height_key(scene), build)

    def normal_map(self, scene: Scene) -> moderngl.Texture:
        """The 8-bit Dot3 normal map (RGB = N', A = mag) with the scene's mip chain: of
        the height field at ``bump_scale``, or of the normal map's own normals."""
        if scene.normalmap is not None:
            return self.slot("normal_map", (self._height_key(scene), scene.mipmaps),
                             lambda: upload_mipmapped_2d(self.ctx, cached.file_normal_chain(
                                 scene.normalmap, scene.normal_convention,
                                 self.max_texture_size, scene.mipmaps)))
        return self.slot("normal_map", (self._height_key(scene), scene.bump_scale,
                                        scene.mipmaps),
                         lambda: upload_mipmapped_2d(self.ctx, cached.normal_map_chain(
                             scene.heightfield, self.max_texture_size, scene.bump_scale,
                             scene.mipmaps)))

    def float_normal_map(self, scene: Scene) -> moderngl.Texture:
        """Float normal vectors with box-averaged float mip levels (the reference)."""
        if scene.normalmap is not None:
            return self.slot("float_normal_map", self._height_key(scene),
                             lambda: upload_mipmapped_2d(
                                 self.ctx, cached.file_float_normal_chain(
                                     scene.normalmap, scene.normal_convention,
                                     self.max_texture_size)))
        return self.slot("float_normal_map", (self._height_key(scene), scene.bump_scale),
                         lambda: upload_mipmapped_2d(self.ctx, cached.float_normal_chain(
                             scene.heightfield, self.max_texture_size, scene.bump_scale)))

    def cube_map(self, size: int) -> moderngl.TextureCube:
        """The normalisation cube map of ``size`` texels per face edge."""
        return self.slot("cube_map", size,
                         lambda: upload_cubemap(self.ctx, cached.cube_map_faces(size)))
