"""`perpixel`: the article's lighting formula per pixel on the triangle mesh, in float.

What a user would write today (``shaders/perpixel/``, the formula in
``shaders/common/exact_shading.glsl``, its NumPy twin :mod:`bumpdemo.blinn`): the
normal from the float normal map (trilinear over float mip levels), L and H from
the interpolated per-pixel position, true ``pow``, Kilgard's self-shadowing ramp —
no cube maps, no 8-bit data, no combiners. It was the project's ``reference`` until
that became the ray-cast analytic torus; the two differ by the mesh's faceting only
(interpolated texture coordinates, position and frame), which the report measures.
"""

from __future__ import annotations

import moderngl
import numpy as np

from ..shaders import load_program
from .base import Frame, Technique, set_uniforms


class PerPixel(Technique):
    name = "perpixel"

    def __init__(self, ctx: moderngl.Context, resources) -> None:  # noqa: ANN001
        super().__init__(ctx, resources)
        self.prog = self.program(load_program(ctx, "perpixel/perpixel.vert",
                                              "perpixel/perpixel.frag"))

    def draw(self, frame: Frame) -> None:
        scene = frame.scene
        mesh = self.resources.mesh(scene)
        self.resources.float_normal_map(scene).use(location=0)
        self.resources.color_texture(scene).use(location=1)
        set_uniforms(self.prog, u_mvp=frame.mvp, u_light_model=frame.light_model,
                     u_eye_model=frame.eye_model, u_light_color=np.asarray(scene.light_color),
                     u_ambient=scene.ambient, u_shininess=scene.shininess,
                     u_specular=scene.specular, u_normal_map=0, u_color_map=1)
        self.ctx.enable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        self.vao(self.prog, mesh).render(moderngl.TRIANGLES)
