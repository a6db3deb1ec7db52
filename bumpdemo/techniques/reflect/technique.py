"""``reflect``: bumpy shiny reflection on the torus, one pass of the GeForce3 pipeline
that :mod:`.setup` builds (texture shaders + register combiners, generated GLSL); the
vertex shader feeds units 1-3 the tangent-to-world rows and the eye vector in q. Unit 0
reads the 8-bit normal map with its mip levels, as the card's conventional fetch did.
"""

from __future__ import annotations

import moderngl
import numpy as np

from ...combiners import uniform_values
from ...gl.programs import load_program
from ...gl.scene_cache import SceneResources
from ...gl.ts_harness import pipeline_fragment_shader
from ...gl.ts_textures import TextureUploads
from ...texture_shaders.glsl import sampler_layout
from ...texture_shaders.pipeline import Pipeline
from ..base import Frame, Technique, frame_uniforms, set_uniforms, texcoord_defines
from .environment_gl import environment_key
from .setup import COORDINATES, reflect_pipeline

#: Unit 0's fetch as the generated GLSL writes it (level 0, as the twin reads it) ...
LEVEL0_FETCH = "textureLod(u_ts0, vec2(tc0.x / tc0.w, tc0.y / tc0.w), 0.0)"
#: ... and as the GeForce3 did it: a conventional TEXTURE_2D fetch is mipmapped.
MIPMAPPED_FETCH = "texture(u_ts0, vec2(tc0.x / tc0.w, tc0.y / tc0.w))"


def mipmapped_unit0(fragment: str) -> str:
    """``fragment`` with unit 0's normal-map fetch mipmapped (the dependent cube fetch
    stays at level 0, the twin's and the spec's implementation-defined choice)."""
    if fragment.count(LEVEL0_FETCH) != 1:
        raise RuntimeError("reflect: unit 0's fetch is not in the generated GLSL as expected")
    return fragment.replace(LEVEL0_FETCH, MIPMAPPED_FETCH)


class Reflect(Technique):
    """One program per eye variant (local or const), compiled on first use."""

    name = "reflect"

    def __init__(self, ctx: moderngl.Context, resources: SceneResources) -> None:
        super().__init__(ctx, resources)
        self.uploads = TextureUploads(ctx)
        self._programs_by_eye: dict[str, moderngl.Program] = {}

    def _program(self, eye: str, pipeline: Pipeline) -> moderngl.Program:
        prog = self._programs_by_eye.get(eye)
        if prog is None:
            prog = self._programs_by_eye[eye] = self.program(load_program(
                self.ctx, "reflect/reflect.vert",
                fragment_source=mipmapped_unit0(pipeline_fragment_shader(pipeline)),
                defines=texcoord_defines(COORDINATES)))
        return prog

    def draw(self, frame: Frame) -> None:
        scene = frame.scene
        pipeline = reflect_pipeline(scene, environment_key(self.resources, scene),
                                    self.resources.max_texture_size)
        prog = self._program(scene.reflect_eye, pipeline)
        values: dict[str, object] = {"u_rect_size": (1.0, 1.0)}
        used = []
        for location, sampler in enumerate(sampler_layout(pipeline)):
            texture = pipeline.textures[sampler.unit]
            if sampler.unit == 0:  # its texels, with the scene's mip levels
                self.resources.normal_map(scene).use(location=location)
            else:
                used.append(texture)
                self.uploads.get(texture).use(location=location)  # type: ignore[arg-type]
            values[f"u_ts{sampler.unit}"] = location
            values[f"u_ts_size{sampler.unit}"] = tuple(float(n) for n in texture.size[:2])  # type: ignore[union-attr]
        self.uploads.keep_only(used)  # type: ignore[arg-type]
        assert pipeline.combiners is not None
        set_uniforms(prog, **frame_uniforms(frame), u_fog=(0.0, 0.0, 0.0, 0.0),
                     u_model_to_world=np.asarray(scene.model_matrix())[:3, :3],
                     u_fresnel_base=scene.fresnel_base, **values,
                     **uniform_values(pipeline.combiners))
        self.ctx.enable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        self.vao(prog, self.resources.mesh(scene)).render(moderngl.TRIANGLES)

    def release(self) -> None:
        self.uploads.release()
        self._programs_by_eye.clear()
        super().release()
