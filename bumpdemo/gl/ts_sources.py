"""The project's maps as texture-shader :class:`Texture` records, by name (no GL here).

What ``bumpdemo combiners`` binds to a unit that names a map: the normal map as
SIGNED_RGB8 or as range-compressed RGB8, DSDT offsets from the height field's slopes,
the normalisation, environment and diffuse cube maps, lut's lighting table, the
colour texture and height field. Images from files become RGBA8 (or a named format).
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np

from ..errors import BumpdemoError, did_you_mean
from ..maps import brdf_tables, cached, images
from ..maps.cubemap import face_directions
from ..maps.normalmap import decode_normals
from ..scene import Scene
from ..surfaces import surface_color, surface_heights, surface_normal_chain
from ..texture_shaders.formats import FORMATS_BY_GL_NAME, FormatType, InternalFormat
from ..texture_shaders.state import TextureShaderState
from ..texture_shaders.texture import Filter, Target, Texture, Wrap

_F = InternalFormat


def _signed8(x: np.ndarray) -> np.ndarray:
    """Values as an 8-bit signed component stores them: the nearest k/127."""
    return np.round(np.clip(x, -1.0, 1.0) * 127.0) / 127.0


def _unsigned8(x: np.ndarray) -> np.ndarray:
    return np.round(np.clip(x, 0.0, 1.0) * 255.0) / 255.0


def _normal_rgba(scene: Scene) -> np.ndarray:
    levels = surface_normal_chain(scene)  # of the height field, or a normal map's own
    return levels[0]


def normal_signed(scene: Scene) -> Texture:
    """The normal map's vectors in SIGNED_RGB8 (what DOT_PRODUCT reads as signed RGBA)."""
    n = decode_normals(_normal_rgba(scene)).astype(np.float64)
    return Texture(Target.TEXTURE_2D, _F.SIGNED_RGB8, (_signed8(n),), name="normal-signed")


def normal_rgb(scene: Scene) -> Texture:
    """The normal map's bytes in RGB8, ``n/2 + ½`` (read with EXPAND_NORMAL)."""
    rgb = _normal_rgba(scene)[..., :3].astype(np.float64) / 255.0
    return Texture(Target.TEXTURE_2D, _F.RGB8, (rgb,), name="normal-rgb")


def _slopes(scene: Scene) -> tuple[np.ndarray, np.ndarray]:
    h = surface_heights(scene).astype(np.float64)
    ds = (np.roll(h, -1, axis=1) - np.roll(h, 1, axis=1)) * 0.5
    dt = (np.roll(h, -1, axis=0) - np.roll(h, 1, axis=0)) * 0.5
    return _signed8(-ds * scene.bump_scale), _signed8(-dt * scene.bump_scale)


def dsdt(scene: Scene) -> Texture:
    """DSDT8 offsets: minus the height field's central differences × bump_scale."""
    ds, dt = _slopes(scene)
    return Texture(Target.TEXTURE_2D, _F.DSDT8, (np.stack([ds, dt], -1),), name="dsdt")


def dsdt_mag(scene: Scene) -> Texture:
    """DSDT8_MAG8: the offsets and MAG = 1 − ½·height (OFFSET_TEXTURE_2D_SCALE darkens
    the hollows)."""
    ds, dt = _slopes(scene)
    h = surface_heights(scene).astype(np.float64)
    return Texture(Target.TEXTURE_2D, _F.DSDT8_MAG8,
                   (np.stack([ds, dt, _unsigned8(1.0 - 0.5 * h)], -1),), name="dsdt-mag")


def _directions(size: int) -> np.ndarray:
    d = face_directions(size).astype(np.float64)
    return d / np.linalg.norm(d, axis=-1, keepdims=True)


def cube_normalize(scene: Scene) -> Texture:
    """The normalisation cube map: each texel ``n/2 + ½`` of its direction, RGB8."""
    d = _directions(scene.cube_size)
    return Texture(Target.TEXTURE_CUBE_MAP, _F.RGB8, (_unsigned8(0.5 * d + 0.5),),
                   name="cube:normalize")


def cube_env(scene: Scene) -> Texture:
    """An environment in model space: sky above (+y), ground below, a bright sun toward
    the light and a grid of lines, so that reflections show what they reflect."""
    d = _directions(max(scene.cube_size, 64))
    up = d[..., 1:2]
    sky = np.where(up > 0, (0.35 + 0.4 * up) * np.array([0.45, 0.65, 1.0]),
                   (0.35 - 0.25 * up) * np.array([0.55, 0.42, 0.3]))
    light = np.asarray(scene.light_model_space(), dtype=np.float64)[:3]
    sun = np.clip(d @ (light / np.linalg.norm(light)), 0.0, 1.0)[..., None] ** 64
    grid = (np.abs(np.sin(d * 12.0)) < 0.08).any(axis=-1, keepdims=True) * 0.25
    return Texture(Target.TEXTURE_CUBE_MAP, _F.RGB8, (_unsigned8(sky + sun + grid),),
                   name="cube:env")


def cube_diffuse(scene: Scene) -> Texture:
    """A diffuse (irradiance) cube map of the scene's light seen from the torus' centre:
    ``ambient + max(N·L, 0)`` in the light colour, per model-space normal N."""
    d = _directions(max(scene.cube_size, 32))
    light = np.asarray(scene.light_model_space(), dtype=np.float64)[:3]
    lit = np.clip(d @ (light / np.linalg.norm(light)), 0.0, 1.0)[..., None]
    rgb = (scene.ambient + lit) * np.clip(np.asarray(scene.light_color), 0.0, 1.0)
    return Texture(Target.TEXTURE_CUBE_MAP, _F.RGB8, (_unsigned8(rgb),), name="cube:diffuse")


def lighting_table(scene: Scene) -> Texture:
    """lut's lighting table for DOT_PRODUCT_TEXTURE_2D, the one that technique binds: at
    (N·L, N·H) the cell mean of the scene's BRDF (:func:`~bumpdemo.maps.brdf_tables.
    lighting_table`), RGB8 grey, lut_size² texels, LINEAR, clamped to the edge."""
    table = brdf_tables.lighting_table(scene.brdf, scene.lut_size, scene.shininess,
                                       scene.roughness, scene.specular)
    grey = np.repeat(brdf_tables.quantized_table(table)[..., None], 3, axis=-1)
    return Texture(Target.TEXTURE_2D, _F.RGB8, (grey,), wrap_s=Wrap.CLAMP_TO_EDGE,
                   wrap_t=Wrap.CLAMP_TO_EDGE, name=f"lut:{scene.brdf}")


def colour(scene: Scene) -> Texture:
    rgb = cached.color_texture_of(surface_color(scene)).astype(np.float64) / 255.0
    return Texture(Target.TEXTURE_2D, _F.RGB8, (rgb[..., :3],), name="colour")


def colour_rect(scene: Scene) -> Texture:
    """The colour texture as a rectangle texture (coordinates in texels)."""
    tex = colour(scene)
    return Texture(Target.TEXTURE_RECTANGLE, _F.RGB8, tex.levels, name="colour-rect")


def height(scene: Scene) -> Texture:
    h = surface_heights(scene).astype(np.float64)
    return Texture(Target.TEXTURE_2D, _F.LUMINANCE8, (_unsigned8(h),), name="height")


def ramp(scene: Scene) -> Texture:
    """A 1-D colour ramp (dark blue → orange → white) for TEXTURE_1D."""
    x = (np.arange(256) + 0.5) / 256.0
    rgb = np.stack([np.clip(2 * x, 0, 1), np.clip(2 * x - 0.4, 0, 1), 0.3 + 0.7 * x ** 3], -1)
    return Texture(Target.TEXTURE_1D, _F.RGB8, (_unsigned8(rgb),), name="ramp")


def volume(scene: Scene) -> Texture:
    """A 3-D texture of soft colour bands (for TEXTURE_3D and DOT_PRODUCT_TEXTURE_3D)."""
    c = (np.arange(32) + 0.5) / 32.0
    z, y, x = np.meshgrid(c, c, c, indexing="ij")
    rgb = np.stack([0.5 + 0.5 * np.sin(6.3 * x), 0.5 + 0.5 * np.sin(6.3 * y + 2),
                    0.5 + 0.5 * np.sin(6.3 * z + 4)], -1)
    return Texture(Target.TEXTURE_3D, _F.RGB8, (_unsigned8(rgb),), name="volume")


MAPS: dict[str, Callable[[Scene], Texture]] = {
    "normal-signed": normal_signed, "normal-rgb": normal_rgb, "dsdt": dsdt,
    "dsdt-mag": dsdt_mag, "cube:normalize": cube_normalize, "cube:env": cube_env,
    "cube:diffuse": cube_diffuse, "lut": lighting_table, "colour": colour,
    "colour-rect": colour_rect, "height": height, "ramp": ramp, "volume": volume,
}
"""Map name → the Texture it makes from a scene."""


def map_texture(name: str, scene: Scene) -> Texture:
    """The Texture of a named map (BumpdemoError listing the names)."""
    make = MAPS.get(name)
    if make is None:
        raise BumpdemoError(f"unknown texture map {name!r}{did_you_mean(name, list(MAPS))}; "
                            f"choose one of {', '.join(MAPS)} or an image file")
    return make(scene)


def image_texture(pixels: np.ndarray, internal_format: str | None, name: str) -> Texture:
    """A 2-D Texture from 8-bit image pixels (h, w, 1..4), row 0 at t = 0: RGBA8 by
    default, else the named internal format (a signed component reads byte/127.5 − 1)."""
    a = np.asarray(pixels, dtype=np.float64) / 255.0
    if a.ndim == 2:
        a = a[..., None]
    fmt = _F.RGBA8 if internal_format is None else _format(internal_format)
    n = len(fmt.components)
    if a.shape[-1] < n:  # grey → repeat, missing alpha → 1
        a = np.concatenate([a, np.repeat(a[..., -1:], n - a.shape[-1], -1)], -1)
    a = a[..., :n]
    signed = np.asarray(fmt.signed)
    a = np.where(signed, 2.0 * a - 1.0, a)
    if fmt.format_type is not FormatType.HILO:
        a = np.where(signed, _signed8(a), a)
    return Texture(Target.TEXTURE_2D, fmt, (a,), min_filter=Filter.LINEAR, name=name)


def _format(text: str) -> InternalFormat:
    key = text.upper()
    key = key if key.startswith("GL_") else f"GL_{key}"
    fmt = FORMATS_BY_GL_NAME.get(key) or FORMATS_BY_GL_NAME.get(f"{key}_NV")
    if fmt is None:
        names = [f.gl_name.removeprefix("GL_") for f in InternalFormat]
        raise BumpdemoError(f"unknown internal format {text!r}"
                            f"{did_you_mean(text.upper(), names)}; choose one of "
                            f"{', '.join(names)}")
    return fmt


_READERS_OF_PREVIOUS = {
    "DOT_PRODUCT", "DOT_PRODUCT_DEPTH_REPLACE", "DOT_PRODUCT_TEXTURE_2D",
    "DOT_PRODUCT_TEXTURE_RECTANGLE", "DOT_PRODUCT_TEXTURE_3D", "DOT_PRODUCT_TEXTURE_CUBE_MAP",
    "DOT_PRODUCT_DIFFUSE_CUBE_MAP", "DOT_PRODUCT_REFLECT_CUBE_MAP",
    "DOT_PRODUCT_CONST_EYE_REFLECT_CUBE_MAP"}
_OWN_MAP = {
    "TEXTURE_1D": "ramp", "TEXTURE_2D": "colour", "TEXTURE_RECTANGLE": "colour-rect",
    "TEXTURE_3D": "volume", "TEXTURE_CUBE_MAP": "cube:normalize",
    "OFFSET_TEXTURE_2D": "colour", "OFFSET_TEXTURE_2D_SCALE": "colour",
    "OFFSET_TEXTURE_RECTANGLE": "colour-rect", "OFFSET_TEXTURE_RECTANGLE_SCALE": "colour-rect",
    "DEPENDENT_AR_TEXTURE_2D": "colour", "DEPENDENT_GB_TEXTURE_2D": "colour",
    "DOT_PRODUCT_TEXTURE_2D": "lut", "DOT_PRODUCT_TEXTURE_RECTANGLE": "colour-rect",
    "DOT_PRODUCT_TEXTURE_3D": "volume", "DOT_PRODUCT_TEXTURE_CUBE_MAP": "cube:env",
    "DOT_PRODUCT_DIFFUSE_CUBE_MAP": "cube:diffuse", "DOT_PRODUCT_REFLECT_CUBE_MAP": "cube:env",
    "DOT_PRODUCT_CONST_EYE_REFLECT_CUBE_MAP": "cube:env"}


def default_maps(state: TextureShaderState) -> tuple[str | None, ...]:
    """The map each unit binds unless told otherwise: a unit that a later stage reads as
    its previous texture input gets what that stage expects (the normal map, signed or
    ``n/2 + ½`` as its dot-product mapping says; DSDT offsets, with MAG for the _SCALE
    forms); otherwise the unit's own operation decides (:data:`_OWN_MAP`)."""
    ops = [s.operation.name for s in state.stages]
    maps: list[str | None] = [_OWN_MAP.get(op) for op in ops]
    for stage, op in zip(state.stages, ops, strict=True):
        p = stage.previous_texture_input
        if op in _READERS_OF_PREVIOUS and ops[p] in ("TEXTURE_2D", "NONE"):
            expand = stage.rgba_unsigned_dot_product_mapping.name == "EXPAND_NORMAL"
            maps[p] = "normal-rgb" if expand else "normal-signed"
        elif op.startswith("OFFSET_TEXTURE") and ops[p] in ("TEXTURE_2D", "NONE"):
            maps[p] = "dsdt-mag" if op.endswith("_SCALE") else "dsdt"
    return tuple(maps)


def load_image(path: Path) -> np.ndarray:
    """uint8 (h, w, 4) RGBA of an image file, GL row order (row 0 at t = 0); a file that
    cannot be read is one line (BumpdemoError)."""
    data = images.image_bytes(path)
    img = images.open_image(path, data)
    try:
        images.check_image_size(str(path), *img.size)
    except BaseException:
        img.close()
        raise
    rgba = images.decode(path, img, data, lambda im: np.asarray(im.convert("RGBA")))
    return np.ascontiguousarray(rgba[::-1])
