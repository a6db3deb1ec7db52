"""`reference`: the article's lighting formula evaluated exactly per pixel, in float.

The ground truth every other technique's error is measured against (see
``shaders/reference/reference.frag`` and its NumPy twin :mod:`bumpdemo.shading.per_pixel`): the
normal from the float normal map (trilinear over float mip levels), L and H from
the per-pixel position, true ``pow``, Kilgard's self-shadowing ramp — and no cube
maps, no 8-bit data, no combiners.
"""

from __future__ import annotations

import moderngl
import numpy as np

from ...gl.programs import load_program
from ..base import Frame, Technique, set_uniforms


class Reference(Technique):
    name = "reference"
    summary = "the same formula exactly per pixel in float: what the others are measured against"
    switches = ("specular", "shininess", "bump_scale")

    def __init__(self, ctx: moderngl.Context, resources) -> None:  # noqa: ANN001
        super().__init__(ctx, resources)
        self.prog = self.program(load_program(ctx, "reference/reference.vert",
                                              "reference/reference.frag"))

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
