"""The error budget: its step techniques, report-only, one approximation switched on at
a time where no shipped technique offers it (``step:*``, registered on a renderer by
:func:`install`, never in the technique registry), and :func:`measure_budget`, which
renders every chain's steps and splits each technique's squared error over them.

What each step switches on is in docs/report/method.md.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import moderngl
import numpy as np

from ..gl.programs import load_program
from ..gl.scene_cache import SceneResources
from ..rendering import Renderer
from ..scene import Scene
from ..techniques.base import Frame, Technique, frame_uniforms, set_uniforms, texcoord_defines
from ..techniques.dot3.exponent import specular_power
from ..techniques.emboss.technique import Emboss
from ..techniques.lut.steps import STEP_TECHNIQUES as LUT_STEPS
from ..techniques.reference.offset import STEP_TECHNIQUES as EMBM_STEPS
from ..techniques.reflect.steps import STEPS as REFLECT_STEPS
from ..techniques.reflect.steps import step_factory
from .cases import BUDGET, Chain, Plan
from .shares import ChainShares, chain_shares

#: dot3.vert's variant that hands L and H on as texture coordinates 1 and 2.
_DOT3_VERTEX = {**texcoord_defines(("uv", "light_t", "half_t")),
                "NEED_L": True, "NEED_H": True, "NEED_PRIMARY": False, "NEED_SECONDARY": False}


class StepTechnique(Technique):
    """dot3's per-vertex L/H with the exact per-pixel formula, some parts 8-bit."""

    def __init__(self, ctx: moderngl.Context, resources: SceneResources, name: str, *,
                 eight_bit: bool = False, cube: bool = False, power_of_two: bool = False
                 ) -> None:
        super().__init__(ctx, resources)
        self.name = name  # type: ignore[misc]  # instances of one class, several names
        self.eight_bit, self.cube, self.power_of_two = eight_bit, cube, power_of_two
        self.prog = self.program(load_program(
            ctx, "dot3/dot3.vert", "perpixel/stage.frag",
            defines={**_DOT3_VERTEX, "STEP_8BIT": eight_bit, "STEP_CUBE": cube}))

    def draw(self, frame: Frame) -> None:
        scene = frame.scene
        nmap = (self.resources.normal_map(scene) if self.eight_bit
                else self.resources.float_normal_map(scene))
        nmap.use(location=0)
        self.resources.color_texture(scene).use(location=1)
        if self.cube:
            self.resources.cube_map(scene.cube_size).use(location=2)
        shininess = float(specular_power(scene)) if self.power_of_two else scene.shininess
        set_uniforms(self.prog, **frame_uniforms(frame, u_shininess=shininess),
                     u_normal_map=0, u_color_map=1, u_cube_map=2)
        self.ctx.enable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        self.vao(self.prog, self.resources.mesh(scene)).render(moderngl.TRIANGLES)


class FloatEmboss(Emboss):
    """The emboss program reading float height maps."""

    name = "step:emboss-float"
    quantized_heights = False


STEP_TECHNIQUES: dict[str, Callable[[moderngl.Context, SceneResources], Technique]] = {
    "step:per-vertex": lambda ctx, res: StepTechnique(ctx, res, "step:per-vertex"),
    "step:8-bit": lambda ctx, res: StepTechnique(ctx, res, "step:8-bit", eight_bit=True),
    "step:cube": lambda ctx, res: StepTechnique(ctx, res, "step:cube", eight_bit=True, cube=True),
    "step:exponent": lambda ctx, res: StepTechnique(ctx, res, "step:exponent", eight_bit=True,
                                                    cube=True, power_of_two=True),
    "step:emboss-float": FloatEmboss,
    **{name: step_factory(name) for name in REFLECT_STEPS},
    **EMBM_STEPS,  # embm's: the reference's offset mode, steps 1-5
    **LUT_STEPS,
}


def install(renderer: Renderer) -> None:
    """Make the step techniques drawable by name on ``renderer`` (``renderer.draw(scene,
    name, …)``).

    The renderer creates registry techniques itself; these report-only ones are put
    into its technique table, where :meth:`Renderer.close` releases them too.
    """
    for name, make in STEP_TECHNIQUES.items():
        if not renderer.has_technique(name):
            renderer.add_technique(make)  # compiled on the renderer's own context


def measure_budget(plan: Plan, renderer: Renderer, chains: Sequence[Chain] = BUDGET
                   ) -> tuple[ChainShares, ...]:
    """Every chain's steps rendered on the plan's views and their shares of the chain's
    mean squared error (:mod:`.shares`). Each step and each reference picture is drawn
    once per view (the chains share their first steps): 17 configurations, about 2 s at
    the full report's size on llvmpipe."""
    install(renderer)
    drawn: dict[tuple[str, str], tuple[np.ndarray, np.ndarray]] = {}

    def draw(scene: Scene, technique: str) -> tuple[np.ndarray, np.ndarray]:
        key = (technique, repr(scene))
        if key not in drawn:
            rgb = renderer.render(scene, technique, plan.size)
            drawn[key] = (rgb, renderer.target.read_coverage())  # uint8: 8× less memory
        return drawn[key]

    out = []
    for chain in chains:
        per_view = []
        for view in plan.views:
            reference, covered = draw(chain.steps[-1].config.reference_scene(view),
                                      "reference")
            frames = [draw(step.config.candidate_scene(view), step.config.technique)
                      for step in chain.steps]
            for _, drew in frames:
                covered = covered | drew  # one set of counted pixels for the whole chain
            exact = reference[covered].astype(np.float64)
            per_view.append([rgb[covered] - exact for rgb, _ in frames])
        out.append(chain_shares(chain, per_view))
    return tuple(out)
