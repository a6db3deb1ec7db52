"""Any register-combiner setup, alone or fed by texture shaders, drawn on the torus.

Combiners alone: :func:`~bumpdemo.combiners.compile_glsl`'s shader with units bound to
named sources; with texture shaders, their stages' GLSL in front of it
(:class:`PipelineTechnique`). Primary and secondary colours are per-vertex
fixed-function lighting, fog reads as zero, constant colours are the setup's own.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import moderngl
import numpy as np

from ..combiners import CombinerConfig, compile_glsl, uniform_values
from ..combiners.bindings import SOURCES, canonical_bindings, check_bindings, texture_targets
from ..gl.context import make_current
from ..gl.programs import load_program
from ..gl.scene_cache import SceneResources
from ..gl.ts_cases import Fragments
from ..gl.ts_harness import combiner_config, pipeline_fragment_shader
from ..gl.ts_textures import TextureUploads
from ..scene import Scene
from ..texture_shaders.glsl import sampler_layout
from ..texture_shaders.pipeline import Pipeline
from ..texture_shaders.state import NUM_UNITS, TextureShaderState
from ..texture_shaders.texture import Target, Texture
from .base import (
    Frame,
    Technique,
    frame_uniforms,
    set_uniforms,
    source_texture,
    texcoord_defines,
)

#: What the primary colour's alpha holds: 1 (fixed-function lighting's material alpha), or
#: lut's self-shadowing ramp ``clamp(8 L_z, 0, 1)`` of the tangent-space unit light.
PRIMARY_ALPHAS = ("one", "self-shadow")


def _self_shadow(primary_alpha: str) -> float:
    if primary_alpha not in PRIMARY_ALPHAS:
        raise ValueError(f"primary_alpha: one of {PRIMARY_ALPHAS}, not {primary_alpha!r}")
    return float(primary_alpha == "self-shadow")


class CombinerSetupTechnique(Technique):
    """One pass of ``config`` with the given texture bindings (not a scene technique).

    The texture units are the profile's (``config.profile.texture_units``);
    ``primary_alpha``: one of :data:`PRIMARY_ALPHAS`."""

    name = "combiner-setup"

    def __init__(self, ctx: moderngl.Context, resources: SceneResources,
                 config: CombinerConfig, bindings: Mapping[int, str], *,
                 primary_alpha: str = "one") -> None:
        super().__init__(ctx, resources)
        self.self_shadow = _self_shadow(primary_alpha)
        check_bindings(config, bindings)
        self.config, self.bindings = config, canonical_bindings(bindings)
        self.units = range(config.profile.texture_units)
        sources = [SOURCES[self.bindings.get(unit, "none")][1] for unit in self.units]
        self.prog = self.program(load_program(
            ctx, "combiner_setup/setup.vert",
            fragment_source=compile_glsl(config, texture_targets(self.bindings)),
            defines=texcoord_defines(sources)))

    def draw(self, frame: Frame) -> None:
        scene, prog = frame.scene, self.prog
        samplers = {}
        for unit in self.units:
            name = f"u_texture{unit}"
            if name in prog:
                source_texture(self.resources, self.bindings[unit], scene).use(location=unit)
                samplers[name] = unit
        # Fixed-function light colours are clamped to [0, 1] when set.
        set_uniforms(prog, **frame_uniforms(frame, u_light_color=np.clip(scene.light_color,
                                                                          0.0, 1.0)),
                     u_fog=(0.0, 0.0, 0.0, 0.0), u_self_shadow=self.self_shadow, **samplers,
                     **uniform_values(self.config))
        self.ctx.enable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        self.vao(prog, self.resources.mesh(scene)).render(moderngl.TRIANGLES)


#: Texture coordinate sources of the texture-shader vertex shader
#: (``shaders/combiner_setup/pipeline.vert`` says what each is).
COORDINATE_SOURCES = ("uv", "uv_rect", "light_t", "half_t", "eye_t", "row0", "row1", "row2",
                      "depth_p", "depth_q")


class PipelineTechnique(Technique):
    """A :class:`~bumpdemo.texture_shaders.Pipeline` (texture shaders enabled, every
    binding a :class:`~bumpdemo.texture_shaders.Texture`) drawn on the torus: the texture
    shader stages of :mod:`bumpdemo.texture_shaders.glsl` feed the combiner shader
    (``debug_outputs``: its extra outputs for the agreement checks, into a float
    framebuffer with that many colour attachments; ``primary_alpha`` as
    :class:`CombinerSetupTechnique`'s)."""

    name = "pipeline-setup"

    def __init__(self, ctx: moderngl.Context, resources: SceneResources, pipeline: Pipeline,
                 coordinates: Sequence[str], *, debug_outputs: str | None = None,
                 primary_alpha: str = "one") -> None:
        super().__init__(ctx, resources)
        self.self_shadow = _self_shadow(primary_alpha)
        unknown = [c for c in coordinates if c not in COORDINATE_SOURCES]
        if len(coordinates) != NUM_UNITS or unknown:
            raise ValueError(f"coordinates: {NUM_UNITS} of {', '.join(COORDINATE_SOURCES)}, "
                             f"not {tuple(coordinates)!r}")
        self.pipeline, self.coordinates = pipeline, tuple(coordinates)
        self.config = combiner_config(pipeline)
        self.uploads = TextureUploads(ctx)
        self.samplers = sampler_layout(pipeline)
        self.prog = self.program(load_program(
            ctx, "combiner_setup/pipeline.vert",
            fragment_source=pipeline_fragment_shader(pipeline, debug_outputs=debug_outputs),
            defines=texcoord_defines(self.coordinates)))

    def draw(self, frame: Frame) -> None:
        scene, prog = frame.scene, self.prog
        rects = [t.size[:2] for t in self.pipeline.textures
                 if isinstance(t, Texture) and t.target is Target.TEXTURE_RECTANGLE]
        values: dict[str, object] = {"u_rect_size": tuple(float(n) for n in
                                                          (rects[0] if rects else (1, 1)))}
        for location, sampler in enumerate(self.samplers):
            texture = self.pipeline.textures[sampler.unit]
            assert isinstance(texture, Texture)
            self.uploads.get(texture).use(location=location)
            values[f"u_ts{sampler.unit}"] = location
            values[f"u_ts_size{sampler.unit}"] = tuple(float(n) for n in texture.size[:2])
        set_uniforms(prog, **frame_uniforms(frame, u_light_color=np.clip(scene.light_color,
                                                                          0.0, 1.0)),
                     u_fog=(0.0, 0.0, 0.0, 0.0), u_self_shadow=self.self_shadow, **values,
                     **uniform_values(self.config))
        self.ctx.enable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        self.vao(prog, self.resources.mesh(scene)).render(moderngl.TRIANGLES)

    def release(self) -> None:
        self.uploads.release()
        super().release()


_RECT_READS = ("TEXTURE_RECTANGLE", "OFFSET_TEXTURE_RECTANGLE", "OFFSET_TEXTURE_RECTANGLE_SCALE")
_CUBE_CHAINS = ("DOT_PRODUCT_TEXTURE_CUBE_MAP", "DOT_PRODUCT_TEXTURE_3D",
                "DOT_PRODUCT_REFLECT_CUBE_MAP", "DOT_PRODUCT_CONST_EYE_REFLECT_CUBE_MAP")


def default_coordinates(state: TextureShaderState) -> tuple[str, ...]:
    """Each unit's texture coordinates unless told otherwise, as period programs set them:
    the three stages of a chain ending in a cube-map or 3-D lookup read the rows of the
    tangent-to-model matrix (q: the model-space eye vector), the two of
    DOT_PRODUCT_TEXTURE_2D/RECTANGLE the tangent-space light and half-angle vectors, those
    of DOT_PRODUCT_DEPTH_REPLACE the clip-space depth pair, TEXTURE_CUBE_MAP the
    tangent-space light vector (a normalisation cube map), the rectangle fetches uv in
    texels; everything else uv."""
    ops = [s.operation.name for s in state.stages]
    coords = ["light_t" if op == "TEXTURE_CUBE_MAP" else "uv_rect" if op in _RECT_READS
              else "uv" for op in ops]
    for i, op in enumerate(ops):
        if op in _CUBE_CHAINS and i >= 2:
            coords[i - 2:i + 1] = ["row0", "row1", "row2"]
        elif op in ("DOT_PRODUCT_TEXTURE_2D", "DOT_PRODUCT_TEXTURE_RECTANGLE") and i >= 1:
            coords[i - 1:i + 1] = ["light_t", "half_t"]
        elif op == "DOT_PRODUCT_DEPTH_REPLACE" and i >= 1:
            coords[i - 1:i + 1] = ["depth_p", "depth_q"]
    return tuple(coords)


def read_fragments(ctx: moderngl.Context, resources: SceneResources, pipeline: Pipeline,
                   coordinates: Sequence[str], scene: Scene, size: tuple[int, int]
                   ) -> Fragments:
    """``pipeline`` on the torus, read back per covered pixel for the agreement checks:
    drawn twice into float framebuffers (the same fragments: the vertex transform is
    invariant), once with the units' results, depth and dot products, once with the
    texture coordinates and colours each fragment received. ``ctx`` is made current
    first: another context may have been used meanwhile."""
    make_current(ctx)
    frame = Frame.of(scene, size)
    outs = {}
    for mode, count in (("units", 7), ("coords", 7)):
        technique = PipelineTechnique(ctx, resources, pipeline, coordinates,
                                      debug_outputs=mode)
        targets = [ctx.texture(size, 4, dtype="f4") for _ in range(count)]
        depth = ctx.depth_renderbuffer(size)
        fbo = ctx.framebuffer(targets, depth)
        try:
            fbo.use()
            ctx.viewport = (0, 0, *size)
            fbo.clear(_UNDRAWN, _UNDRAWN, _UNDRAWN, _UNDRAWN, depth=1.0)
            technique.draw(frame)
            outs[mode] = [np.frombuffer(t.read(), np.float32).reshape(-1, 4) for t in targets]
        finally:
            for obj in (*targets, depth, fbo):
                obj.release()
            technique.release()
    covered = outs["coords"][1][:, 3] != _UNDRAWN
    units = np.stack(outs["units"][1:5], axis=1)[covered]
    texcoords = np.stack(outs["coords"][1:5], axis=1)[covered]
    return Fragments(texcoords, units, outs["units"][0][covered],
                     outs["units"][5][covered, 0], outs["units"][6][covered],
                     np.ones(int(covered.sum()), dtype=bool), outs["coords"][5][covered],
                     outs["coords"][6][covered])


_UNDRAWN = -7.0  # what the read-back framebuffers are cleared to
