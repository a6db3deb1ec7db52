"""``reflect``'s pixel pipeline as the period set it up, GL-free: the TS1.0 and RC1.0
scripts (what ``bumpdemo combiners --print`` shows), their Pipeline with the scene's
constants, and the textures it binds: the 8-bit normal map and the environment cube.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Hashable

import numpy as np

from ... import surfaces
from ...maps import cached
from ...maps.assets import asset_path
from ...maps.environment import SKY_SIZE, cube_faces_of, read_environment, sky_faces, sun_direction
from ...maps.normalmap import normal_map_rgba
from ...readers import parse_rc, parse_ts
from ...scene import Scene
from ...texture_shaders.formats import InternalFormat
from ...texture_shaders.pipeline import Pipeline
from ...texture_shaders.state import Operation
from ...texture_shaders.texture import Filter, Target, Texture, Wrap

#: Units 1-3 read the rows of the tangent-to-world matrix, q the eye vector.
COORDINATES = ("uv", "row0", "row1", "row2")
#: The largest environment face the card's copy keeps (larger ones are box-halved).
CARD_FACE = 512

#: The period setup as nvparse scripts (``bumpdemo combiners`` reads and prints them):
#: the TS1.0 texture shaders and the RC1.0 combiners with the default scene's constants.
TS_FILE, RC_FILE = asset_path("combiners/reflect.ts"), asset_path("combiners/reflect.rc")


def _parsed() -> Pipeline:
    """The scripts as read by the project's readers (the defaults' constants)."""
    # nvparse never enables the texture shaders; the program around it did.
    return cached.memoised(("reflect scripts",), lambda: Pipeline(
        texture_shaders=dataclasses.replace(parse_ts(TS_FILE.read_text("utf-8")).state,
                                            enabled=True),
        combiners=parse_rc(RC_FILE.read_text("utf-8"))))


def const_eye(scene: Scene) -> tuple[float, float, float]:
    """The const-eye variant's eye vector: the world direction from the torus' centre
    to the camera (what a period demo set once per frame)."""
    e = scene.eye_position()
    return tuple(float(x) for x in e / np.linalg.norm(e))  # type: ignore[return-value]


def normal_texture(scene: Scene, max_side: int | None = None) -> Texture:
    """Unit 0: the 8-bit normal map's base level as RGB8 ``n/2 + ½`` (read with
    EXPAND_NORMAL), bilinear: texture-shader fetches read level 0 (no mipmaps)."""
    def build() -> Texture:
        normals = surfaces.normal_source(scene)  # the scene's or a model's normal map
        if normals is not None:  # its own base level
            level = cached.file_normal_chain(*normals, max_side, scene.mipmaps)[0]
        else:
            level = normal_map_rgba(cached.heightfield_of(surfaces.height_source(scene),
                                                          max_side),
                                    surfaces.bump_scale(scene))
        rgb = level[..., :3].astype(np.float64) / 255.0
        return Texture(Target.TEXTURE_2D, InternalFormat.RGB8, (rgb,),
                       min_filter=Filter.LINEAR, mag_filter=Filter.LINEAR, name="normal-rgb")

    return cached.memoised(("reflect normal", surfaces.bump_key(scene), max_side), build)


def _source_key(source: object) -> object:
    """A memo key of ``source`` that reads no file: an array's digest, a path's text (a
    drawer passes the key of its resources, which notices a changed file)."""
    if isinstance(source, np.ndarray):
        return ("array", cached.array_digest(source))
    return str(source)


def halved(faces: np.ndarray, largest: int = CARD_FACE) -> np.ndarray:
    """``faces`` box-averaged by 2 until a side is at most ``largest`` (when a power of 2)."""
    while faces.shape[1] > largest and faces.shape[1] % 2 == 0:
        n = faces.shape[1] // 2
        faces = faces.reshape(6, n, 2, n, 2, -1).mean(axis=(2, 4))
    return faces


def environment_faces(scene: Scene, key: Hashable = None) -> np.ndarray:
    """float (6, n, n, 3): the scene's environment (the generated sky at
    :data:`SKY_SIZE`, or ``scene.environment``, box-halved to at most
    :data:`CARD_FACE`) as cube faces in [0, 1]: what reflect and the mirror both read.
    ``key``: what the environment's texels depend on (default: the path's text)."""
    if scene.environment is None:
        key = ("sky faces", tuple(sun_direction(scene.light)), scene.light_color)
        return cached.memoised(key, lambda: sky_faces(SKY_SIZE, sun_direction(scene.light),
                                                      np.asarray(scene.light_color)))
    key = ("environment faces", key if key is not None else _source_key(scene.environment))
    return cached.memoised(key, lambda: halved(
        cube_faces_of(read_environment(scene.environment)).astype(np.float64)))


def environment_texture(scene: Scene, key: Hashable = None) -> Texture:
    """Unit 3: the environment as the card held it, RGB8 faces, bilinear, clamped."""
    def build() -> Texture:
        faces = environment_faces(scene, key).astype(np.float64)
        stored = np.round(np.clip(faces, 0.0, 1.0) * 255.0) / 255.0
        return Texture(Target.TEXTURE_CUBE_MAP, InternalFormat.RGB8, (stored,),
                       min_filter=Filter.LINEAR, mag_filter=Filter.LINEAR,
                       wrap_s=Wrap.CLAMP_TO_EDGE, wrap_t=Wrap.CLAMP_TO_EDGE,
                       name="environment")

    source = key if key is not None else _source_key(scene.environment)
    memo = ("reflect environment", source,
            tuple(sun_direction(scene.light)) if scene.environment is None else None,
            scene.light_color if scene.environment is None else None)
    return cached.memoised(memo, build)


def constants(scene: Scene) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """(const0, const1): diffuse colour × light colour, and that × ambient, clamped to
    [0, 1] as GL clamps constant colours."""
    c = np.asarray(scene.reflect_color) * np.asarray(scene.light_color)
    lit = np.clip(c, 0.0, 1.0)
    ambient = np.clip(c * scene.ambient, 0.0, 1.0)
    return (*map(float, lit), 1.0), (*map(float, ambient), 1.0)


def reflect_pipeline(scene: Scene, environment_key: Hashable = None,
                     max_side: int | None = None) -> Pipeline:
    """The whole pipeline for ``scene``: the scripts' state (the const-eye variant with
    the camera's direction), the scene's constants, the normal map and environment."""
    parsed = _parsed()
    state = parsed.texture_shaders
    if scene.reflect_eye == "const":
        state = state.with_stage(3, operation=Operation.DOT_PRODUCT_CONST_EYE_REFLECT_CUBE_MAP,
                                 const_eye=const_eye(scene))
    lit, ambient = constants(scene)
    assert parsed.combiners is not None
    combiners = dataclasses.replace(parsed.combiners, constant_color0=lit,
                                    constant_color1=ambient)
    return Pipeline(state, combiners,
                    (normal_texture(scene, max_side), None, None,
                     environment_texture(scene, environment_key)))
