"""`dot3`: Dot3 bump mapping with register combiners, drawn from its pass recipes.

Each pass's fragment shader is its register combiners compiled to GLSL (:mod:`.recipes`,
once per settings and process); the vertex half is ``shaders/dot3/dot3.vert``. Links
only the programs of the current plan and binds only the textures a pass samples.
"""

from __future__ import annotations

from dataclasses import dataclass

import moderngl
import numpy as np

from ...gl.programs import load_program
from ...scene import Scene
from ..base import Frame, Technique, frame_uniforms, set_uniforms, source_texture
from .exponent import specular_power
from .recipes import PassRecipe, pass_recipes

_DEPTH_FUNC = {"less": "<", "equal": "=="}


@dataclass
class CompiledPass:
    recipe: PassRecipe
    program: moderngl.Program


class Dot3(Technique):
    name = "dot3"

    #: Compiled pass plans kept for recently used settings. Switching settings back
    #: and forth (the viewer's toggles, the report's sweep) must not recompile every
    #: frame; the bound keeps the number of live programs from growing.
    MAX_PLANS = 4

    def __init__(self, ctx: moderngl.Context, resources) -> None:  # noqa: ANN001
        super().__init__(ctx, resources)
        self._plans: dict[tuple, list[CompiledPass]] = {}

    def passes(self, scene: Scene) -> list[CompiledPass]:
        """The pass plan for the scene's settings, its programs linked on first use from
        the passes' recipes (:mod:`.recipes`, compiled once per process)."""
        key = (scene.profile, scene.specular, scene.cube_map, scene.precision,
               specular_power(scene) if scene.specular else None)
        plan = self._plans.pop(key, None)
        if plan is None:
            plan = [
                CompiledPass(r, self.program(load_program(
                    self.ctx, "dot3/dot3.vert", fragment_source=r.fragment,
                    defines=r.vertex_defines)))
                for r in pass_recipes(*key)
            ]
            while len(self._plans) >= self.MAX_PLANS:
                self._release_plan(self._plans.pop(next(iter(self._plans))))
        self._plans[key] = plan  # most recently used last
        return plan

    def _release_plan(self, plan: list[CompiledPass]) -> None:
        for held in plan:
            for key in [k for k in self._vaos if k[0] == id(held.program)]:
                self._vaos.pop(key)[1].release()
            held.program.release()
            self._programs.remove(held.program)

    def draw(self, frame: Frame) -> None:
        scene = frame.scene
        mesh = self.mesh(scene)
        ctx = self.ctx
        fbo = ctx.fbo
        constants = {
            "light_color": (*np.clip(scene.light_color, 0.0, 1.0), 1.0),
            "ambient": (*(min(scene.ambient, 1.0),) * 3, 1.0),
        }
        shared = frame_uniforms(frame)
        ctx.enable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        for compiled in self.passes(scene):
            p, prog = compiled.recipe, compiled.program
            samplers = {}
            for unit, role in enumerate(p.texture_bindings):
                if role is None or f"u_texture{unit}" not in prog:
                    continue
                source_texture(self.resources, role, scene).use(location=unit)
                samplers[f"u_texture{unit}"] = unit
            uniforms = {f"u_constant{i}": constants[name]
                        for i, name in enumerate(p.constants) if name}
            set_uniforms(prog, **shared, **samplers, **uniforms)
            if p.blend is None:
                ctx.disable(moderngl.BLEND)
            else:
                ctx.enable(moderngl.BLEND)
                ctx.blend_func = tuple(getattr(moderngl, f) for f in p.blend)
            ctx.depth_func = _DEPTH_FUNC[p.depth_func]
            fbo.depth_mask = p.writes_depth
            fbo.color_mask = p.color_mask
            self.vao(prog, mesh).render(moderngl.TRIANGLES)
        fbo.depth_mask = True
        fbo.color_mask = (True, True, True, True)

    def release(self) -> None:
        self._plans.clear()
        super().release()
