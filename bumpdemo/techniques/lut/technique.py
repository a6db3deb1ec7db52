"""`lut`: lookup-table lighting drawn through the GeForce3 pixel pipeline of :mod:`.setup`.

The texture-shader and combiner GLSL are the generated ones (bumpdemo.gl.ts_harness),
the vertex shader ``shaders/lut/lut.vert``; the textures are made per scene
(:func:`.setup.lut_pipeline`) and uploaded when they change.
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
from ...texture_shaders.texture import Texture
from ..base import Frame, Technique, frame_uniforms, set_uniforms, texcoord_defines
from .setup import COORDINATES, lut_pipeline


class Lut(Technique):
    """DOT_PRODUCT + DOT_PRODUCT_TEXTURE_2D: any exponent, any tabulated BRDF, one fetch."""

    name = "lut"

    def __init__(self, ctx: moderngl.Context, resources: SceneResources) -> None:
        super().__init__(ctx, resources)
        self.uploads = TextureUploads(ctx)
        self._programs_by_source: dict[str, moderngl.Program] = {}
        self._last: tuple[object, moderngl.Program] | None = None

    def _program(self, source: str) -> moderngl.Program:
        prog = self._programs_by_source.get(source)
        if prog is None:
            prog = self.program(load_program(self.ctx, "lut/lut.vert", fragment_source=source,
                                             defines=texcoord_defines(COORDINATES)))
            self._programs_by_source[source] = prog
        return prog

    def draw(self, frame: Frame) -> None:
        scene = frame.scene
        pipeline = lut_pipeline(scene)
        if self._last is None or self._last[0] is not pipeline:  # pipelines are memoised
            self._last = (pipeline, self._program(pipeline_fragment_shader(pipeline)))
        prog = self._last[1]
        textures = [t for t in pipeline.textures if isinstance(t, Texture)]
        self.uploads.keep_only(textures)
        values: dict[str, object] = {}
        for location, sampler in enumerate(sampler_layout(pipeline)):
            texture = pipeline.textures[sampler.unit]
            assert isinstance(texture, Texture)
            self.uploads.get(texture).use(location=location)
            values[f"u_ts{sampler.unit}"] = location
            values[f"u_ts_size{sampler.unit}"] = tuple(float(n) for n in texture.size[:2])
        assert pipeline.combiners is not None
        set_uniforms(prog, **frame_uniforms(frame, u_light_color=np.clip(scene.light_color,
                                                                          0.0, 1.0)),
                     **values, **uniform_values(pipeline.combiners))
        self.ctx.enable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        self.vao(prog, self.resources.mesh(scene)).render(moderngl.TRIANGLES)

    def release(self) -> None:
        self.uploads.release()
        super().release()
