"""embm's period setup as data: the DSDT (DSDT_MAG) and sphere-map textures, the offset
matrix of the bump scale and the view, and the texture-shader + combiner
:class:`~bumpdemo.texture_shaders.Pipeline` (unit 0 TEXTURE_2D on the DSDT map, unit 1
OFFSET_TEXTURE_2D(_SCALE) on the sphere map, the combiners pass TEXTURE1 on). No GL.
"""

from __future__ import annotations

from collections.abc import Hashable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ... import surfaces
from ...combiners import GEFORCE3, CombinerConfig, CombinerSetup
from ...combiners.registers import TEXTURE1, UNSIGNED_INVERT, ZERO, D, G
from ...maps import cached
from ...maps.dsdt import (
    DsdtMap,
    dsdt_map,
    dsdt_of_normals,
    magnitude_map,
    quantize_signed8,
    quantize_unsigned8,
)
from ...maps.environment import (
    read_environment,
    sample,
    sky,
    sky_base,
    sun_direction,
    sunlit_sky,
)
from ...maps.sphere_env import (
    SPHERE_SIZE,
    EnvironmentFunction,
    sphere_directions,
    sphere_map,
    sphere_texgen,
)
from ...scene import Scene
from ...texture_shaders.formats import InternalFormat
from ...texture_shaders.pipeline import Pipeline
from ...texture_shaders.state import Operation, stages
from ...texture_shaders.texture import Target, Texture, Wrap

#: The luminance form: Scale = clamp(bias + scale·MAG) with MAG the normal's z.
LUMINANCE_SCALE, LUMINANCE_BIAS = 1.0, 0.0
#: The texture coordinates of units 0-3 (techniques/embm/technique.py's vertex shader).
COORDINATES = ("uv", "sphere", None, None)
#: Torus points searched for the one facing the eye (:func:`facing_frame`): u × v.
_FACING_GRID = (96, 48)


def offset_dsdt(height: np.ndarray) -> DsdtMap:
    """The height field's DSDT map, kept in the process memo."""
    key = ("embm-dsdt", cached.array_digest(np.ascontiguousarray(height)))

    def build() -> list[np.ndarray]:
        found = dsdt_map(height)
        return [found.dsdt, np.array(found.slope)]

    dsdt, slope = cached.memoised(key, build)
    return DsdtMap(dsdt, float(slope))


@dataclass(frozen=True)
class Surface:
    """What embm reads of the scene's surface: its DSDT map, ``gain`` (the bump scale
    for a height field, 1 for a normal map's own tilts) and, for the luminance form,
    ``mag`` (the unit normal's z, else None). ``gain·slope·dsdt`` is the tilt."""

    dsdt: DsdtMap
    gain: float
    mag: np.ndarray | None

    @property
    def tilt_gain(self) -> float:
        """bump scale × slope: tilt = tilt_gain · (ds, dt)."""
        return self.gain * self.dsdt.slope


def surface(scene: Scene, max_side: int | None = None, height: np.ndarray | None = None
            ) -> Surface:
    """The scene's surface as embm reads it: the height field at ``bump_scale``
    (``height``: the one a caller holds already), or the normal map given instead
    (``Scene.normalmap``, its own tilts; bump_scale unread)."""
    luminance = scene.embm_form == "luminance"
    given = surfaces.normal_source(scene)  # the scene's or a model's normal map
    if given is not None:
        normals = cached.file_float_normal_chain(*given, max_side)[0]
        key = ("embm-dsdt-normals", cached.array_digest(normals))

        def build() -> list[np.ndarray]:
            found = dsdt_of_normals(normals)
            return [found.dsdt, np.array(found.slope)]

        dsdt, slope = cached.memoised(key, build)
        mag = np.asarray(normals[..., 2], np.float64) if luminance else None
        return Surface(DsdtMap(dsdt, float(slope)), 1.0, mag)
    if height is None:
        height = cached.heightfield_of(surfaces.height_source(scene), max_side)
    gain = surfaces.bump_scale(scene)
    mag = None
    if luminance:
        key = ("embm-mag", cached.array_digest(height), repr(float(gain)))
        mag = cached.memoised(key, lambda: [magnitude_map(height, gain)])[0]
    return Surface(offset_dsdt(height), float(gain), mag)


def surface_key(found: Surface) -> Hashable:
    """What unit 0's texture is made of (its DSDT and MAG values)."""
    return (cached.array_digest(found.dsdt.dsdt),
            None if found.mag is None else cached.array_digest(found.mag))


def facing_frame(scene: Scene) -> tuple[np.ndarray, np.ndarray]:
    """The eye-space (x, y) of the tangent T and binormal B where the torus faces the eye
    most directly (largest N·E over a grid of its points): the one frame the 2×2 matrix
    assumes for the whole object."""
    R, r = scene.major_radius, scene.minor_radius
    u = np.linspace(0.0, 2.0 * np.pi, _FACING_GRID[0], endpoint=False)[:, None]
    v = np.linspace(0.0, 2.0 * np.pi, _FACING_GRID[1], endpoint=False)[None, :]
    cu, su, cv, sv = np.cos(u), np.sin(u), np.cos(v), np.sin(v)
    p = np.stack(np.broadcast_arrays((R + r * cv) * cu, (R + r * cv) * su, r * sv), -1)
    n = np.stack(np.broadcast_arrays(cv * cu, cv * su, sv), -1)
    t = np.stack(np.broadcast_arrays(-su, cu, 0.0 * sv), -1)
    b = np.cross(n, t)
    e = scene.eye_model_space() - p
    facing = np.sum(n * e, axis=-1) / np.linalg.norm(e, axis=-1)
    i, j = np.unravel_index(int(np.argmax(facing)), facing.shape)
    rot = scene.modelview_matrix()[:3, :3]
    return (rot @ t[i, j])[:2], (rot @ b[i, j])[:2]


def offset_matrix(scene: Scene, tilt_gain: float
                  ) -> tuple[tuple[float, float], tuple[float, float]]:
    """GL's ((a1, a2), (a3, a4)) so that M·(ds, dt) = ½·k·(ds·T_xy + dt·B_xy), k =
    ``tilt_gain`` (:attr:`Surface.tilt_gain`: bump scale × the map's slope): the
    first-order shift of the sphere-map coordinates (½ of the eye-space normal's tilt)
    in the facing frame, the same for every pixel."""
    t, b = facing_frame(scene)
    k = 0.5 * float(tilt_gain)
    return ((k * t[0], k * t[1]), (k * b[0], k * b[1]))


def dsdt_texture(scene: Scene, found: Surface) -> Texture:
    """Unit 0's texture: DSDT8 (the offset form) or DSDT8_MAG8 (the luminance form),
    8-bit values as stored, REPEAT, LINEAR, base level only."""
    d = quantize_signed8(found.dsdt.dsdt)
    if found.mag is not None:
        mag = quantize_unsigned8(found.mag)
        return Texture(Target.TEXTURE_2D, InternalFormat.DSDT8_MAG8,
                       (np.concatenate([d, mag[..., None]], axis=-1),),
                       wrap_s=Wrap.REPEAT, wrap_t=Wrap.REPEAT, name="dsdt-mag")
    return Texture(Target.TEXTURE_2D, InternalFormat.DSDT8, (d,), wrap_s=Wrap.REPEAT,
                   wrap_t=Wrap.REPEAT, name="dsdt")


def eye_to_world(scene: Scene) -> np.ndarray:
    """The 3×3 rotation from eye to world space (the view's inverse)."""
    return scene.view_matrix()[:3, :3].T


def environment_key(scene: Scene) -> Hashable:
    """What the scene's environment's texels depend on: the generated sky's sun and
    light colour, or the given array's content, or the file (path, size, time)."""
    source = scene.environment
    if source is None:
        return ("sky", tuple(sun_direction(scene.light)), tuple(scene.light_color))
    if isinstance(source, np.ndarray):
        return ("array", cached.array_digest(source))
    return ("file", str(source), cached.file_state(Path(source)))


def environment_function(scene: Scene) -> EnvironmentFunction:
    """The scene's environment along world directions: the generated sky, or the given
    cube or sphere map (bilinear, maps/environment.py's ``sample``)."""
    if scene.environment is None:
        sun, color = sun_direction(scene.light), np.asarray(scene.light_color, np.float64)
        return lambda d: sky(d, sun, color)
    found = read_environment(scene.environment)
    return lambda d: sample(found, d)


def sphere_rgb(scene: Scene, size: int = SPHERE_SIZE, source: Hashable = None
               ) -> np.ndarray:
    """The scene's environment as a sphere map for its camera, float RGB (memo;
    ``source``: the environment's key where the caller knows it, else
    :func:`environment_key`'s)."""
    view = eye_to_world(scene)
    key = ("embm-sphere", size, view.round(12).tobytes(),
           environment_key(scene) if source is None else source)
    if scene.environment is None:  # the sky: its sunless part kept while the light moves
        parts = cached.memoised(("embm-sky", size, view.round(12).tobytes()),
                                lambda: sky_base(sphere_directions(size) @ view.T))
        sun, color = sun_direction(scene.light), np.asarray(scene.light_color, np.float64)
        return cached.memoised(key, lambda: [np.clip(sunlit_sky(parts, sun, color),
                                                     0.0, 1.0)])[0]
    return cached.memoised(key, lambda: [np.clip(sphere_map(
        view, environment_function(scene), size), 0.0, 1.0)])[0]


def sphere_texture(scene: Scene, size: int = SPHERE_SIZE, source: Hashable = None
                   ) -> Texture:
    """Unit 1's texture: the sphere map as RGBA8 (opaque), CLAMP_TO_EDGE, LINEAR."""
    rgb = quantize_unsigned8(sphere_rgb(scene, size, source))
    rgba = np.concatenate([rgb, np.ones((*rgb.shape[:2], 1))], axis=-1)
    return Texture(Target.TEXTURE_2D, InternalFormat.RGBA8, (rgba,),
                   wrap_s=Wrap.CLAMP_TO_EDGE, wrap_t=Wrap.CLAMP_TO_EDGE, name="sphere-env")


def embm_combiners() -> CombinerConfig:
    """The final combiner alone: rgb = D = TEXTURE1 (the perturbed environment), alpha 1."""
    setup = CombinerSetup(GEFORCE3)
    setup.final_input(D, TEXTURE1)
    setup.final_input(G, ZERO, UNSIGNED_INVERT)
    return setup.build()


def embm_pipeline(scene: Scene, max_side: int | None = None,
                  matrix: tuple[tuple[float, float], tuple[float, float]] | None = None,
                  sphere: Texture | None = None) -> Pipeline:
    """The whole pixel pipeline of ``scene``'s embm frame (``matrix``: another offset
    matrix, e.g. a placeholder the GL side replaces by a uniform)."""
    found = surface(scene, max_side)
    luminance = scene.embm_form == "luminance"
    op = Operation.OFFSET_TEXTURE_2D_SCALE if luminance else Operation.OFFSET_TEXTURE_2D
    state = stages(Operation.TEXTURE_2D, op).with_stage(
        1, previous_texture_input=0,
        offset_texture_matrix=matrix or offset_matrix(scene, found.tilt_gain),
        offset_texture_scale=LUMINANCE_SCALE, offset_texture_bias=LUMINANCE_BIAS)
    textures = (dsdt_texture(scene, found), sphere or sphere_texture(scene), None, None)
    return Pipeline(state, embm_combiners(), textures)


def vertex_texcoords(scene: Scene, position: np.ndarray, normal: np.ndarray,
                     texcoord: np.ndarray) -> np.ndarray:
    """(N, 4, 4) texture coordinates the vertex shader gives model-space vertices: unit 0
    (s, t, 0, 1), unit 1 GL_SPHERE_MAP's (s, t, 0, 1) from the eye-space position and
    normal, units 2 and 3 (0, 0, 0, 1)."""
    mv = scene.modelview_matrix()
    p_eye = position @ mv[:3, :3].T + mv[:3, 3]
    n_eye = normal @ mv[:3, :3].T
    out = np.zeros((position.shape[0], 4, 4))
    out[:, :, 3] = 1.0
    out[:, 0, :2] = texcoord
    out[:, 1, :2] = sphere_texgen(p_eye, n_eye)
    return out
