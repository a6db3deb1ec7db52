"""`lut`: lookup-table lighting drawn through the GeForce3 pixel pipeline of :mod:`.setup`.

The texture-shader and combiner GLSL are the generated ones (bumpdemo.gl.ts_harness)
with units 0 and 3 mip-mapped (:func:`mipmapped_source`), the vertex shader
``shaders/lut/lut.vert``; the textures are made per scene (:func:`.setup.lut_pipeline`).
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

#: The conventional TEXTURE_2D fetches of units 0 and 3 as the generator writes them (at
#: the base level, as the NumPy twin reads them) and as lut draws them: with λ from the
#: derivatives, as a GeForce3's conventional stages filter (trilinear).
_BASE_LEVEL = "textureLod(u_ts{u}, vec2(tc{u}.x / tc{u}.w, tc{u}.y / tc{u}.w), 0.0)"
_MIPMAPPED = "texture(u_ts{u}, vec2(tc{u}.x / tc{u}.w, tc{u}.y / tc{u}.w))"
MIPMAPPED_UNITS = (0, 3)


def mipmapped_source(source: str) -> str:
    """The generated fragment shader with units 0 and 3 fetching mip-mapped."""
    for u in MIPMAPPED_UNITS:
        base = _BASE_LEVEL.format(u=u)
        if source.count(base) != 1:
            raise RuntimeError(f"lut: the texture-shader GLSL no longer reads unit {u} as "
                               f"{base!r}; update techniques/lut/technique.py")
        source = source.replace(base, _MIPMAPPED.format(u=u))
    return source


class MipUploads:
    """Mip-mapped RGBA32F GL textures of :class:`Texture` records (every level), each
    uploaded once while it is the one drawn."""

    def __init__(self, ctx: moderngl.Context) -> None:
        self.ctx = ctx
        self._held: tuple[Texture, moderngl.Texture] | None = None

    def get(self, texture: Texture) -> moderngl.Texture:
        if self._held is None or self._held[0] is not texture:
            self.release()
            levels = [np.asarray(level, np.float32) for level in texture.levels]
            base = levels[0]
            tex = self.ctx.texture(base.shape[1::-1], 4, dtype="f4")
            tex.build_mipmaps(0, len(levels) - 1)
            for k, level in enumerate(levels):
                rgba = np.zeros((*level.shape[:2], 4), np.float32)
                rgba[..., :level.shape[2]] = level
                tex.write(rgba.tobytes(), level=k)
            tex.filter = (moderngl.LINEAR_MIPMAP_LINEAR, moderngl.LINEAR)
            self._held = (texture, tex)
        return self._held[1]

    def release(self) -> None:
        if self._held is not None:
            self._held[1].release()
            self._held = None


class Lut(Technique):
    """DOT_PRODUCT + DOT_PRODUCT_TEXTURE_2D: any exponent, any tabulated BRDF, one fetch."""

    name = "lut"

    def __init__(self, ctx: moderngl.Context, resources: SceneResources) -> None:
        super().__init__(ctx, resources)
        self.uploads = TextureUploads(ctx)
        self.mips = MipUploads(ctx)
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
        pipeline = lut_pipeline(scene, self.resources.max_texture_size)
        if self._last is None or self._last[0] is not pipeline:  # pipelines are memoised
            source = mipmapped_source(pipeline_fragment_shader(pipeline))
            self._last = (pipeline, self._program(source))
        prog = self._last[1]
        table = pipeline.textures[2]
        assert isinstance(table, Texture)
        self.uploads.keep_only([table])
        values: dict[str, object] = {}
        for location, sampler in enumerate(sampler_layout(pipeline)):
            texture = pipeline.textures[sampler.unit]
            assert isinstance(texture, Texture)
            if sampler.unit == 0:
                self.mips.get(texture).use(location=location)
            elif sampler.unit == 3:  # the colour map as every technique has it
                self.resources.color_texture(scene).use(location=location)
            else:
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
        self.mips.release()
        super().release()
