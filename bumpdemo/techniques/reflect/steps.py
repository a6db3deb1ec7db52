"""The error budget's steps of ``reflect`` (report-only techniques, ``step:reflect-*``):
reflect's vertex half with the mirror's formula per pixel, its approximations switched
on one by one (shaders/reflect/step.frag): per-vertex Fresnel, the 8-bit normal map,
the environment's 8-bit cube map. The first step is the mesh with per-vertex L alone.
"""

from __future__ import annotations

import moderngl
import numpy as np

from ...gl.programs import load_program
from ...gl.scene_cache import SceneResources
from ...gl.ts_textures import TextureUploads
from ...maps.environment import sun_direction
from ..base import Frame, Technique, frame_uniforms, set_uniforms, texcoord_defines
from .environment_gl import environment_key
from .setup import COORDINATES, environment_texture


class ReflectStep(Technique):
    """One step: which of reflect's approximations are on (see the module docstring)."""

    def __init__(self, ctx: moderngl.Context, resources: SceneResources, name: str, *,
                 vertex_fresnel: bool = False, eight_bit: bool = False,
                 cube: bool = False) -> None:
        super().__init__(ctx, resources)
        self.name = name  # type: ignore[misc]  # instances of one class, several names
        self.eight_bit, self.cube = eight_bit, cube
        self.uploads = TextureUploads(ctx)
        self.prog = self.program(load_program(
            ctx, "reflect/reflect.vert", "reflect/step.frag",
            defines={**texcoord_defines(COORDINATES), "STEP_VERTEX_FRESNEL": vertex_fresnel,
                     "STEP_8BIT": eight_bit, "STEP_CUBE": cube}))

    def draw(self, frame: Frame) -> None:
        scene = frame.scene
        nmap = (self.resources.normal_map(scene) if self.eight_bit
                else self.resources.float_normal_map(scene))
        nmap.use(location=0)
        if self.cube:
            texture = environment_texture(scene, environment_key(self.resources, scene))
            self.uploads.keep_only([texture])
            self.uploads.get(texture).use(location=1)
        set_uniforms(self.prog, **frame_uniforms(frame), u_normal_map=0, u_environment=1,
                     u_model_to_world=np.asarray(scene.model_matrix())[:3, :3],
                     u_sun=sun_direction(scene.light),
                     u_reflect_color=np.asarray(scene.reflect_color),
                     u_fresnel_base=scene.fresnel_base)
        self.ctx.enable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        self.vao(self.prog, self.resources.mesh(scene)).render(moderngl.TRIANGLES)

    def release(self) -> None:
        self.uploads.release()
        super().release()


#: The steps by name, each switching on one more approximation.
STEPS = {
    "step:reflect-mesh": {},
    "step:reflect-fresnel": {"vertex_fresnel": True},
    "step:reflect-8-bit": {"vertex_fresnel": True, "eight_bit": True},
    "step:reflect-cube": {"vertex_fresnel": True, "eight_bit": True, "cube": True},
}


def step_factory(name: str):  # noqa: ANN201
    """``factory(ctx, resources)`` of step ``name`` (for report/stages.py's table)."""
    return lambda ctx, res: ReflectStep(ctx, res, name, **STEPS[name])
