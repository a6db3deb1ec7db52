"""`embm`: offset (environment-mapped) bump mapping through the texture shaders.

The pipeline of :mod:`.setup` drawn on the torus: its stages' GLSL
(:func:`~bumpdemo.gl.ts_harness.pipeline_fragment_shader`) with the offset matrix as a
uniform (it changes with the view), GL_SPHERE_MAP coordinates from
``shaders/embm/embm.vert``. It builds only its DSDT map and its sphere map.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable

import moderngl

from ... import surfaces
from ...gl.programs import load_program
from ...gl.scene_cache import SceneResources
from ...gl.ts_harness import pipeline_fragment_shader
from ...gl.ts_textures import TextureUploads
from ...scene import Scene
from ...texture_shaders.glsl import sampler_layout
from ...texture_shaders.pipeline import Pipeline
from ...texture_shaders.texture import Texture
from ..base import Frame, Technique, frame_uniforms, set_uniforms
from ..reflect.environment_gl import environment_key as gl_environment_key
from .setup import (
    Surface,
    dsdt_texture,
    embm_pipeline,
    eye_to_world,
    offset_matrix,
    sphere_texture,
    surface,
    surface_key,
)

#: A matrix no real frame has: its GLSL literal is replaced by ``u_offset_matrix``.
_PLACEHOLDER = ((0.3141592653589793, 0.2718281828459045),
                (0.1414213562373095, 0.1732050807568877))


def matrix_uniform_shader(source: str) -> str:
    """``source`` with the placeholder matrix literal replaced by ``uniform mat2
    u_offset_matrix`` (column-major, as GL's a1 a2 | a3 a4)."""
    (a1, a2), (a3, a4) = _PLACEHOLDER
    literal = f"mat2({a1!r}, {a2!r}, {a3!r}, {a4!r})"
    if source.count(literal) != 1:
        raise RuntimeError("embm: the offset stage's matrix is not where it was expected")
    head, _, rest = source.partition("\n")
    return f"{head}\nuniform mat2 u_offset_matrix;\n{rest}".replace(literal, "u_offset_matrix")


class SurfaceCache:
    """The scene's :class:`~.setup.Surface`, rebuilt only when what it is made of
    changes (keyed through the resources' source keys: no file lookup per frame)."""

    def __init__(self, resources: SceneResources) -> None:
        self.resources = resources
        self._held: tuple[Hashable, Surface] | None = None

    def get(self, scene: Scene) -> Surface:
        res = self.resources
        key = (surfaces.bump_key(scene), scene.embm_form)
        if self._held is None or self._held[0] != key:
            height = None if surfaces.normal_source(scene) is not None else res.height(scene)
            self._held = (key, surface(scene, res.max_texture_size, height))
        return self._held[1]


class Embm(Technique):
    """Unit 0 fetches (ds, dt[, mag]); unit 1 fetches the sphere map at (s, t) + M·(ds, dt)
    (scaled by clamp(bias + scale·mag) in the luminance form); the final combiner shows
    TEXTURE1. One program per form, compiled on first use."""

    name = "embm"

    def __init__(self, ctx: moderngl.Context, resources: SceneResources) -> None:
        super().__init__(ctx, resources)
        self.uploads = TextureUploads(ctx)
        self._programs_by_form: dict[str, moderngl.Program] = {}
        self._layouts: dict[str, Pipeline] = {}
        self._textures: dict[str, tuple[Hashable, Texture]] = {}
        self.surfaces = SurfaceCache(resources)

    def _program(self, scene: Scene) -> moderngl.Program:
        form = scene.embm_form
        if form not in self._programs_by_form:
            self._layouts[form] = embm_pipeline(scene, self.resources.max_texture_size,
                                                _PLACEHOLDER)
            source = pipeline_fragment_shader(self._layouts[form])
            self._programs_by_form[form] = self.program(load_program(
                self.ctx, "embm/embm.vert", fragment_source=matrix_uniform_shader(source)))
        return self._programs_by_form[form]

    def draw(self, frame: Frame) -> None:
        scene = frame.scene
        found = self.surfaces.get(scene)
        prog = self._program(scene)
        (a1, a2), (a3, a4) = offset_matrix(scene, found.tilt_gain)
        source = gl_environment_key(self.resources, scene)
        textures = (self._held("dsdt", surface_key(found), lambda: dsdt_texture(scene, found)),
                    self._held("sphere", (eye_to_world(scene).round(12).tobytes(), source),
                               lambda: sphere_texture(scene, source=source)))
        values: dict[str, object] = {}
        for location, sampler in enumerate(sampler_layout(self._layouts[scene.embm_form])):
            self.uploads.get(textures[sampler.unit]).use(location=location)
            values[f"u_ts{sampler.unit}"] = location
        self.uploads.keep_only(textures)
        set_uniforms(prog, **frame_uniforms(frame), **values,
                     u_model_to_eye=scene.modelview_matrix()[:3, :3],
                     u_offset_matrix=(a1, a2, a3, a4))
        self.ctx.enable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        self.vao(prog, self.resources.mesh(scene)).render(moderngl.TRIANGLES)

    def _held(self, slot: str, key: Hashable, build: Callable[[], Texture]) -> Texture:
        """The texture record of ``slot`` for ``key`` (the same object while the key
        holds, so that it is uploaded once)."""
        held = self._textures.get(slot)
        if held is None or held[0] != key:
            held = self._textures[slot] = (key, build())
        return held[1]

    def release(self) -> None:
        self.uploads.release()
        super().release()
