"""lut's period setup as a texture-shader + register-combiner Pipeline (no GL here).

Unit 0 fetches the normal map (SIGNED_RGB8, mip-mapped), unit 1 dots it with the tangent-space L
(DOT_PRODUCT), unit 2 with H and looks up the lighting table at (N·L, N·H)
(DOT_PRODUCT_TEXTURE_2D), unit 3 the colour map. One general combiner: spare0 =
s·table + ambient (s in the primary alpha); final: spare0 · colour · light colour.
"""

from __future__ import annotations

import numpy as np

from ... import surfaces
from ...combiners import (
    ALPHA,
    CONSTANT_COLOR0,
    CONSTANT_COLOR1,
    E_TIMES_F,
    GEFORCE3,
    PRIMARY_COLOR,
    RGB,
    SPARE0,
    TEXTURE2,
    TEXTURE3,
    UNSIGNED_IDENTITY,
    UNSIGNED_INVERT,
    ZERO,
    A,
    B,
    C,
    CombinerConfig,
    CombinerSetup,
    D,
    E,
    F,
    G,
)
from ...gl.ts_sources import lighting_table as table_texture
from ...maps import cached
from ...maps.normalmap import decode_normals
from ...scene import Scene, color_source, value_key
from ...texture_shaders.formats import InternalFormat
from ...texture_shaders.pipeline import Pipeline
from ...texture_shaders.state import Operation, TextureShaderState, stages
from ...texture_shaders.texture import Filter, Target, Texture

#: Each unit's texture coordinates (shaders/lut/lut.vert; as `bumpdemo combiners`
#: names them): uv, the tangent-space L and H (normalised per vertex), uv.
COORDINATES = ("uv", "light_t", "half_t", "uv")


def lut_state() -> TextureShaderState:
    """TEXTURE_2D, DOT_PRODUCT, DOT_PRODUCT_TEXTURE_2D, TEXTURE_2D; both dot products
    read unit 0 (the initial previous input)."""
    return stages(Operation.TEXTURE_2D, Operation.DOT_PRODUCT,
                  Operation.DOT_PRODUCT_TEXTURE_2D, Operation.TEXTURE_2D)


def lut_combiners(ambient: float, light_color: tuple[float, float, float]) -> CombinerConfig:
    """spare0 = tex2 · primary.a + const0 (the ambient); out = spare0 · (tex3 · const1),
    const1 the light colour (clamped to [0, 1], as glCombinerParameterfvNV does)."""
    setup = CombinerSetup(GEFORCE3).num_general_combiners(1)
    setup.constant_color(0, (ambient, ambient, ambient, 1.0))
    setup.constant_color(1, (*light_color, 1.0))
    setup.input(0, RGB, A, TEXTURE2, UNSIGNED_IDENTITY, RGB)
    setup.input(0, RGB, B, PRIMARY_COLOR, UNSIGNED_IDENTITY, ALPHA)
    setup.input(0, RGB, C, CONSTANT_COLOR0, UNSIGNED_IDENTITY, RGB)
    setup.input(0, RGB, D, ZERO, UNSIGNED_INVERT, RGB)
    setup.output(0, RGB, sum=SPARE0)
    setup.final_input(E, TEXTURE3)
    setup.final_input(F, CONSTANT_COLOR1)
    setup.final_input(A, SPARE0)
    setup.final_input(B, E_TIMES_F)
    setup.final_input(C, ZERO)
    setup.final_input(D, ZERO)
    setup.final_input(G, ZERO, UNSIGNED_INVERT)
    return setup.build()


def _signed8(x: np.ndarray) -> np.ndarray:
    return np.round(np.clip(x, -1.0, 1.0) * 127.0) / 127.0


def normal_texture(scene: Scene, max_side: int | None = None) -> Texture:
    """The normal map as SIGNED_RGB8 with the article's signed mip chain: each level's
    vector times its stored length (mag), to the nearest k/127, so that N'·L is the
    exact formula's mag·N·L; trilinear, as a GeForce3's conventional TEXTURE_2D stage.
    Of the height field at ``bump_scale``, or of the scene's normal-map file."""
    normals = surfaces.normal_source(scene)  # the scene's or a model's normal map
    if normals is not None:
        chain = cached.file_normal_chain(*normals, max_side, "signed")
    else:
        chain = cached.normal_map_chain(surfaces.height_source(scene), max_side,
                                        surfaces.bump_scale(scene), "signed")
    levels = tuple(_signed8(decode_normals(rgba).astype(np.float64)
                            * (rgba[..., 3:4].astype(np.float64) / 255.0)) for rgba in chain)
    return Texture(Target.TEXTURE_2D, InternalFormat.SIGNED_RGB8, levels,
                   min_filter=Filter.LINEAR_MIPMAP_LINEAR, name="normal-signed")


def colour_texture(scene: Scene) -> Texture:
    rgb = cached.color_texture_of(color_source(scene)).astype(np.float64) / 255.0
    return Texture(Target.TEXTURE_2D, InternalFormat.RGB8, (rgb[..., :3],), name="colour")


def lut_pipeline(scene: Scene, max_side: int | None = None) -> Pipeline:
    """The whole pipeline for ``scene``, each part made once per its own settings
    (``max_side``: the largest texture side the drawing GL takes)."""
    normal = cached.memoised(("lut normal", surfaces.bump_key(scene), max_side),
                             lambda: normal_texture(scene, max_side))
    table = cached.memoised(("lut table", scene.brdf, scene.lut_size, float(scene.shininess),
                             float(scene.roughness), scene.specular),
                            lambda: table_texture(scene))
    colour = cached.memoised(("lut colour", value_key(color_source(scene))),
                             lambda: colour_texture(scene))
    light = tuple(float(x) for x in np.clip(scene.light_color, 0.0, 1.0))
    config = cached.memoised(("lut combiners", float(scene.ambient), light),
                             lambda: lut_combiners(scene.ambient, light))  # type: ignore[arg-type]
    parts = (normal, table, colour, config)
    held = _LAST.get("pipeline")
    if held is None or any(a is not b for a, b in zip(held[0], parts, strict=True)):
        held = _LAST["pipeline"] = (parts, Pipeline(lut_state(), config,
                                                    (normal, None, table, colour)))
    return held[1]  # the same object while its parts are: drawers key their GLSL by it


#: The last pipeline made and its parts (a scene a frame asks for the same one).
_LAST: dict[str, tuple[tuple[object, ...], Pipeline]] = {}


__all__ = ["COORDINATES", "lut_combiners", "lut_pipeline", "lut_state"]
