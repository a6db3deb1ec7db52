"""Any register-combiner setup drawn on the torus: ``bumpdemo combiners FILE --out``.

The fragment shader is :func:`~bumpdemo.combiners.compile_glsl`'s, the vertex half
``shaders/combiner_setup/setup.vert``; texture units are bound to named sources
(:mod:`bumpdemo.combiners.bindings`). Primary and secondary colours are per-vertex
fixed-function lighting, fog reads as zero, constant colours are the setup's own.
"""

from __future__ import annotations

from collections.abc import Mapping

import moderngl
import numpy as np

from ..combiners import CombinerConfig, compile_glsl, uniform_values
from ..combiners.bindings import SOURCES, canonical_bindings, check_bindings, texture_targets
from ..gl.programs import load_program
from ..gl.scene_cache import SceneResources
from .base import (
    Frame,
    Technique,
    frame_uniforms,
    set_uniforms,
    source_texture,
    texcoord_defines,
)


class CombinerSetupTechnique(Technique):
    """One pass of ``config`` with the given texture bindings (not a scene technique).

    The texture units are the profile's (``config.profile.texture_units``)."""

    name = "combiner-setup"

    def __init__(self, ctx: moderngl.Context, resources: SceneResources,
                 config: CombinerConfig, bindings: Mapping[int, str]) -> None:
        super().__init__(ctx, resources)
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
                     u_fog=(0.0, 0.0, 0.0, 0.0), **samplers, **uniform_values(self.config))
        self.ctx.enable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        self.vao(prog, self.resources.mesh(scene)).render(moderngl.TRIANGLES)
