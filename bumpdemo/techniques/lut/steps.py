"""lut's error-budget steps (``step:lut-*``, report-only, see bumpdemo/report/stages.py):
the exact BRDF on the mesh with lut's approximations switched on one at a time, from
mesh faceting to the 8-bit table (``shaders/lut/step.frag`` lists them)."""

from __future__ import annotations

from collections.abc import Callable

import moderngl
import numpy as np

from ...gl.programs import load_program
from ...gl.scene_cache import SceneResources
from ...maps import brdf_tables, cached
from ...scene import Scene
from ..base import Frame, Technique, frame_uniforms, set_uniforms
from ..reference.brdf import brdf_uniforms
from .setup import lut_pipeline
from .technique import MipUploads

#: The steps in chain order: name → the step.frag flags switched on up to it.
FLAGS = ("STEP_VERTEX", "STEP_8BIT", "BRDF_TABLE_VARIABLES", "STEP_TABLE", "STEP_TABLE8")
STEPS: dict[str, tuple[str, ...]] = {
    "step:lut-mesh": (),
    "step:lut-vertex": FLAGS[:1],
    "step:lut-8bit": FLAGS[:2],
    "step:lut-reduced": FLAGS[:3],
    "step:lut-table": FLAGS[:4],
    "step:lut-table8": FLAGS[:5],
}


def float_table(scene: Scene) -> np.ndarray:
    """The lighting table's cell means as float32 (unclamped, not quantised)."""
    return cached.memoised(("lut float table", scene.brdf, scene.lut_size,
                            float(scene.shininess), float(scene.roughness), scene.specular),
                           lambda: [brdf_tables.lighting_table(
                               scene.brdf, scene.lut_size, scene.shininess, scene.roughness,
                               scene.specular).astype(np.float32)])[0]


class LutStep(Technique):
    """One step of lut's budget chain (``flags``: the approximations switched on)."""

    def __init__(self, ctx: moderngl.Context, resources: SceneResources, name: str,
                 flags: tuple[str, ...]) -> None:
        super().__init__(ctx, resources)
        self.name = name  # type: ignore[misc]  # instances of one class, several names
        self.flags = flags
        self.prog = self.program(load_program(
            ctx, "lut/step.vert", "lut/step.frag",
            defines={f: True if f in flags else None for f in FLAGS if f != "STEP_TABLE8"}))
        self.mips = MipUploads(ctx)
        self._table: tuple[object, moderngl.Texture] | None = None

    def _table_texture(self, scene: Scene) -> moderngl.Texture:
        eight_bit = "STEP_TABLE8" in self.flags
        pipeline = lut_pipeline(scene, self.resources.max_texture_size)
        table = (pipeline.textures[2].levels[0][..., 0] if eight_bit  # type: ignore[union-attr]
                 else float_table(scene))
        if self._table is None or self._table[0] is not table:
            if self._table is not None:
                self._table[1].release()
            tex = self.ctx.texture(table.shape[::-1], 1, np.ascontiguousarray(
                table, np.float32).tobytes(), dtype="f4")
            tex.repeat_x = tex.repeat_y = False
            tex.filter = (moderngl.LINEAR, moderngl.LINEAR)
            self._table = (table, tex)
        return self._table[1]

    def draw(self, frame: Frame) -> None:
        scene = frame.scene
        if "STEP_8BIT" in self.flags:
            normal = lut_pipeline(scene, self.resources.max_texture_size).textures[0]
            self.mips.get(normal).use(location=0)  # type: ignore[arg-type]
        else:
            self.resources.float_normal_map(scene).use(location=0)
        self.resources.color_texture(scene).use(location=1)
        self._table_texture(scene).use(location=2)
        set_uniforms(self.prog, **frame_uniforms(frame), **brdf_uniforms(scene),
                     u_normal_map=0, u_color_map=1, u_table=2)
        self.ctx.enable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        self.vao(self.prog, self.resources.mesh(scene)).render(moderngl.TRIANGLES)

    def release(self) -> None:
        if self._table is not None:
            self._table[1].release()
            self._table = None
        self.mips.release()
        super().release()


def _maker(name: str) -> Callable[[moderngl.Context, SceneResources], Technique]:
    return lambda ctx, res: LutStep(ctx, res, name, STEPS[name])


#: The steps as report/stages.py's STEP_TECHNIQUES wants them.
STEP_TECHNIQUES = {name: _maker(name) for name in STEPS}
