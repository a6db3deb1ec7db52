"""`emboss`: the article's second program — bump mapping "on any card".

Only texturing, blending and per-vertex lighting, in three passes (:class:`Emboss`;
the article, and NeHe lesson 22 for the half-intensity maps), or two with
multitexture. It builds only its two grey maps: no normal map, no cube map.
"""

from __future__ import annotations

import moderngl

from ...gl.programs import load_program
from ..base import Frame, Technique, frame_uniforms, set_uniforms


class Emboss(Technique):
    """The three passes: (1) H0/2 at the original coordinates, depth test writing depth;
    (2) (1 − H1)/2 at coordinates shifted toward the light, ``glBlendFunc(GL_ONE,
    GL_ONE)``, ``glDepthFunc(GL_EQUAL)``: ½·(1 + H0 − H1), never clamped; (3) the colour
    texture with fixed-function vertex lighting, ``glBlendFunc(GL_DST_COLOR,
    GL_SRC_COLOR)`` = 2·src·dst. The multitexture variant does passes 1 + 2 in one pass
    with two units. A slope rising toward the light gets darker: F_d·(1 + H0 − H1), the
    sign of NeHe and the physics (the article's text writes the opposite)."""

    name = "emboss"
    #: 8-bit height maps, as on the card (the report's error budget also draws float ones).
    quantized_heights = True

    def __init__(self, ctx: moderngl.Context, resources) -> None:  # noqa: ANN001
        super().__init__(ctx, resources)
        self.height_prog = self.program(load_program(ctx, "emboss/emboss.vert",
                                                     "emboss/single_map.frag"))
        self.lit_prog = self.program(load_program(ctx, "textured/textured.vert",
                                                  "textured/textured.frag"))
        self._multi_prog: moderngl.Program | None = None
        #: Draw only passes up to this one (tests render pass 1 alone).
        self.last_pass = 3

    @property
    def multi_prog(self) -> moderngl.Program:
        if self._multi_prog is None:  # compiled only when the variant is used
            self._multi_prog = self.program(load_program(self.ctx, "emboss/emboss.vert",
                                                         "emboss/multitexture.frag"))
        return self._multi_prog

    def draw(self, frame: Frame) -> None:
        scene = frame.scene
        mesh = self.mesh(scene)
        bump, inverted = self.resources.emboss_maps(scene, quantized=self.quantized_heights)
        ctx = self.ctx
        ctx.enable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        shared = frame_uniforms(frame)

        if scene.emboss_path == "multitexture":
            # Passes 1 + 2 in one: H0/2 + (1 − H1)/2 from two texture units.
            bump.use(location=0)
            inverted.use(location=1)
            set_uniforms(self.multi_prog, **shared, u_strength=scene.emboss_strength,
                         u_bump=0, u_inverted=1)
            ctx.disable(moderngl.BLEND)
            ctx.depth_func = "<"
            self.vao(self.multi_prog, mesh).render(moderngl.TRIANGLES)
        else:
            # Pass 1: bump map, original texcoords, no lighting, no blending.
            bump.use(location=0)
            set_uniforms(self.height_prog, **shared, u_strength=0.0, u_map=0, u_shifted=False)
            ctx.disable(moderngl.BLEND)
            ctx.depth_func = "<"
            self.vao(self.height_prog, mesh).render(moderngl.TRIANGLES)
            if self.last_pass < 2:
                return
            # Pass 2: inverted bump map, shifted texcoords, added; same depth only.
            inverted.use(location=0)
            set_uniforms(self.height_prog, **shared, u_strength=scene.emboss_strength, u_map=0,
                         u_shifted=True)
            ctx.enable(moderngl.BLEND)
            ctx.blend_func = moderngl.ONE, moderngl.ONE
            ctx.depth_func = "=="
            self.vao(self.height_prog, mesh).render(moderngl.TRIANGLES)
        if self.last_pass < 3:
            return
        # Pass 3: colour texture × vertex lighting, blended 2·src·dst.
        self.resources.color_texture(scene).use(location=0)
        set_uniforms(self.lit_prog, **shared, u_color_map=0)
        ctx.enable(moderngl.BLEND)
        ctx.blend_func = moderngl.DST_COLOR, moderngl.SRC_COLOR
        ctx.depth_func = "=="
        self.vao(self.lit_prog, mesh).render(moderngl.TRIANGLES)
