"""``reflect``: bumpy shiny reflection on the torus, one pass of the GeForce3 pipeline
that :mod:`.setup` builds (texture shaders + register combiners, generated GLSL); the
vertex shader feeds units 1-3 the tangent-to-world rows and the eye vector in q.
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
from ..base import Frame, Technique, frame_uniforms, set_uniforms, texcoord_defines
from .setup import COORDINATES, reflect_pipeline


class Reflect(Technique):
    """One program per eye variant (local or const), compiled on first use."""

    name = "reflect"

    def __init__(self, ctx: moderngl.Context, resources: SceneResources) -> None:
        super().__init__(ctx, resources)
        self.uploads = TextureUploads(ctx)
        self._programs_by_eye: dict[str, moderngl.Program] = {}

    def _program(self, eye: str, pipeline: object) -> moderngl.Program:
        prog = self._programs_by_eye.get(eye)
        if prog is None:
            prog = self._programs_by_eye[eye] = self.program(load_program(
                self.ctx, "reflect/reflect.vert",
                fragment_source=pipeline_fragment_shader(pipeline),  # type: ignore[arg-type]
                defines=texcoord_defines(COORDINATES)))
        return prog

    def draw(self, frame: Frame) -> None:
        scene = frame.scene
        pipeline = reflect_pipeline(scene)
        prog = self._program(scene.reflect_eye, pipeline)
        values: dict[str, object] = {"u_rect_size": (1.0, 1.0)}
        used = []
        for location, sampler in enumerate(sampler_layout(pipeline)):
            texture = pipeline.textures[sampler.unit]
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
