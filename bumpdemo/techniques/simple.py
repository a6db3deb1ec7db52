"""The single-pass views, as data: a program, the textures it samples, how it draws.

:class:`SinglePass` is one program and one draw call; a subclass only names its
shaders, textures and primitive. `wireframe` is the quad grid as lines (the article's
first picture); `textured` is the colour texture with per-vertex lighting and no bumps
(its second, and the floor every bump technique is compared with).
"""

from __future__ import annotations

from typing import ClassVar

import moderngl

from ..gl.programs import load_program
from .base import Frame, Technique, frame_uniforms, set_uniforms


class SinglePass(Technique):
    """One program, one draw call; subclasses only set the class attributes."""

    #: ``shaders/<shader>.vert`` and ``.frag``.
    shader: ClassVar[str] = ""
    #: (sampler uniform, scene-cache slot) per texture unit, in unit order.
    textures: ClassVar[tuple[tuple[str, str], ...]] = ()
    #: "triangles" (back faces culled) or "edges" (lines, nothing culled).
    primitive: ClassVar[str] = "triangles"

    def __init__(self, ctx: moderngl.Context, resources) -> None:  # noqa: ANN001
        super().__init__(ctx, resources)
        self.prog = self.program(load_program(ctx, f"{self.shader}.vert", f"{self.shader}.frag"))

    def draw(self, frame: Frame) -> None:
        scene = frame.scene
        mesh = self.mesh(scene)
        samplers = {}
        for unit, (sampler, slot) in enumerate(self.textures):
            getattr(self.resources, slot)(scene).use(location=unit)
            samplers[sampler] = unit
        set_uniforms(self.prog, **frame_uniforms(frame), **samplers)
        if self.primitive == "edges":
            self.ctx.enable(moderngl.DEPTH_TEST)
            self.vao(self.prog, mesh, "edges").render(moderngl.LINES)
        else:
            self.ctx.enable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
            self.vao(self.prog, mesh).render(moderngl.TRIANGLES)


class Wireframe(SinglePass):
    name = "wireframe"
    shader = "wireframe/wireframe"
    primitive = "edges"


class Textured(SinglePass):
    name = "textured"
    shader = "textured/textured"
    textures = (("u_color_map", "color_texture"),)

