"""Running a texture-shader pipeline's GLSL on given per-fragment inputs (for checks).

Each fragment of a w×h float framebuffer reads its four texture coordinate sets from
RGBA32F textures (``texelFetch`` at its pixel), so the GPU and the NumPy twin see the
very same inputs; the outputs are the combined colour, each unit's RGBA result, the
replaced depth and whether the fragment survived (culled ones keep the clear value).
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import moderngl
import numpy as np

from ..combiners import GEFORCE3, CombinerConfig, CombinerSetup, compile_glsl, uniform_values
from ..texture_shaders.glsl import compile_pipeline_glsl, sampler_layout
from ..texture_shaders.pipeline import Pipeline
from ..texture_shaders.texture import Texture
from .context import make_current
from .ts_textures import TextureUploads

_VERTEX = """#version 330 core
void main() {
    vec2 p = vec2(float((gl_VertexID & 1) * 4 - 1), float((gl_VertexID & 2) * 2 - 1));
    gl_Position = vec4(p, 0.0, 1.0);  // window depth 0.5
}
"""
_COLOUR_INPUTS = re.compile(r"^in vec4 (v_primary|v_secondary);$", re.M)
_SENTINEL = -7.0  # what a culled fragment leaves in every output


@dataclass(frozen=True)
class HarnessResult:
    """(h, w, ...) float arrays of one run: row y is the fragment at window y."""

    color: np.ndarray  # final combiner RGBA
    units: np.ndarray  # (4, h, w, 4): each unit's RGBA result
    depth: np.ndarray  # the fragment depth (replaced or not)
    kept: np.ndarray  # bool: not discarded (cull, depth-replace rejection)
    dots: np.ndarray  # (h, w, 4): each unit's dot product (0 where it computes none)


def pipeline_fragment_shader(pipeline: Pipeline, *, coordinates: str = "varyings",
                             debug_outputs: str | None = None) -> str:
    """The complete fragment shader of ``pipeline`` (combiners: GL's initial ones if
    None); in ``"texture"`` mode the primary and secondary colours are uniforms."""
    config = combiner_config(pipeline)
    source = compile_pipeline_glsl(pipeline, compile_glsl(config, ("2d",) * 4),
                                   coordinates=coordinates, debug_outputs=debug_outputs)
    if coordinates == "texture":
        source = _COLOUR_INPUTS.sub(r"uniform vec4 \1;", source)
    return source


def combiner_config(pipeline: Pipeline) -> CombinerConfig:
    """The pipeline's combiner setup, or GL's initial register-combiner state."""
    return pipeline.combiners or CombinerSetup(GEFORCE3).build()


class Harness:
    """Programs and uploads for running pipelines on one context (reused across runs)."""

    def __init__(self, ctx: moderngl.Context) -> None:
        self.ctx = ctx
        self.uploads = TextureUploads(ctx)
        self._programs: dict[str, moderngl.Program] = {}

    def program(self, pipeline: Pipeline) -> moderngl.Program:
        source = pipeline_fragment_shader(pipeline, coordinates="texture",
                                          debug_outputs="units")
        prog = self._programs.get(source)
        if prog is None:
            make_current(self.ctx)
            prog = self._programs[source] = self.ctx.program(vertex_shader=_VERTEX,
                                                             fragment_shader=source)
        return prog

    def run(self, pipeline: Pipeline, coords: np.ndarray,
            primary: tuple[float, ...] = (1.0, 1.0, 1.0, 1.0),
            secondary: tuple[float, ...] = (0.0, 0.0, 0.0, 0.0)) -> HarnessResult:
        """``pipeline`` on the fragments whose (s, t, r, q) of unit i is ``coords[i, y, x]``
        (shape (4, h, w, 4)), on this harness's context (made current first)."""
        ctx = self.ctx
        make_current(ctx)
        coords = np.ascontiguousarray(coords, dtype=np.float32)
        _, h, w, _ = coords.shape
        prog = self.program(pipeline)
        made: list[moderngl.Texture | moderngl.Framebuffer | moderngl.VertexArray] = []
        try:
            unit = 0
            for i in range(4):
                name = f"u_coords{i}"
                if name in prog:
                    tex = ctx.texture((w, h), 4, coords[i], dtype="f4")
                    tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
                    made.append(tex)
                    tex.use(location=unit)
                    prog[name].value = unit
                    unit += 1
            for sampler in sampler_layout(pipeline):
                texture = pipeline.textures[sampler.unit]
                assert isinstance(texture, Texture)
                if f"u_ts{sampler.unit}" not in prog:
                    continue  # read, but nothing uses what it reads
                self.uploads.get(texture).use(location=unit)
                prog[f"u_ts{sampler.unit}"].value = unit
                unit += 1
                size = f"u_ts_size{sampler.unit}"
                if size in prog:
                    prog[size].value = tuple(float(n) for n in texture.size[:2])
            config = combiner_config(pipeline)
            values = {**uniform_values(config), "v_primary": primary, "v_secondary": secondary,
                      "u_fog": (0.0, 0.0, 0.0, 0.0)}
            for name, value in values.items():
                if name in prog:
                    prog[name].value = tuple(value)
            targets = [ctx.texture((w, h), 4, dtype="f4") for _ in range(7)]
            made += targets
            depth = ctx.depth_renderbuffer((w, h))
            fbo = ctx.framebuffer(targets, depth)
            made += [depth, fbo]
            fbo.use()
            ctx.viewport = (0, 0, w, h)
            fbo.clear(_SENTINEL, _SENTINEL, _SENTINEL, _SENTINEL, depth=1.0)
            ctx.enable_only(moderngl.NOTHING)
            vao = ctx.vertex_array(prog, [])
            made.append(vao)
            vao.render(moderngl.TRIANGLE_STRIP, vertices=4)
            out = [np.frombuffer(t.read(), np.float32).reshape(h, w, 4).copy() for t in targets]
        finally:
            for obj in made:
                obj.release()
        kept = out[5][..., 1] != _SENTINEL
        return HarnessResult(out[0], np.stack(out[1:5]), out[5][..., 0], kept, out[6])

    def release(self) -> None:
        self.uploads.release()
        for prog in self._programs.values():
            prog.release()
        self._programs.clear()
