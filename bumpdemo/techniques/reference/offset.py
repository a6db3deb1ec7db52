"""The reference's ``offset`` mode: embm's exact counterpart, and the budget's steps.

The ray-cast torus of :mod:`.technique`, another shading at the hit
(``shaders/embm/offset_mode.glsl``): the environment along the true mirror reflection
of the eye ray off the bumped surface (float normal, exact level of detail), as an
exact function of direction. :class:`OffsetStep` makes embm's approximations one by one.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Hashable

import moderngl
import numpy as np

from ...gl.programs import build_source, preprocess
from ...gl.scene_cache import SceneResources
from ...gl.ts_textures import TextureUploads
from ...maps import cached
from ...maps.sphere_env import light_direction
from ..base import Frame, Technique, frame_uniforms, set_uniforms
from ..embm.setup import (
    LUMINANCE_BIAS,
    LUMINANCE_SCALE,
    dsdt_texture,
    eye_to_world,
    offset_dsdt,
    offset_matrix,
    sphere_texture,
)
from .technique import FP64_EXTENSION, ray_uniforms

_SHADE = re.compile(r"frag_color = vec4\(shade_exact\(.*?\), 1\.0\);", re.S)
_CALL = "frag_color = vec4(offset_shade(T, B, N, dn, st, filtered), 1.0);"
#: The budget's steps 1 .. NUM_STEPS (shaders/embm/offset_mode.glsl says what each
#: switches on; report/cases.py's EMBM_SOURCES names them).
NUM_STEPS = 5


def offset_fragment_source(fp64: bool) -> str:
    """reference.frag with the offset mode's functions before ``main`` and its call in
    place of the exact formula."""
    source, _ = build_source("reference/reference.frag",
                             {"REFERENCE_FP64": True if fp64 else None})
    snippet = "\n".join(line for name in ("embm/environment.glsl", "embm/offset_mode.glsl")
                        for line in preprocess(name)[0].splitlines()
                        if not line.startswith("#line"))
    if source.count("void main() {") != 1 or len(_SHADE.findall(source)) != 1:
        raise RuntimeError("reference.frag changed: the offset mode cannot find its hooks")
    source = source.replace("void main() {", f"{snippet}\nvoid main() {{")
    return _SHADE.sub(_CALL, source)


class OffsetMode(Technique):
    """``reference`` with ``reference_mode="offset"``: step 0 (no approximation)."""

    name = "reference"
    step = 0

    def __init__(self, ctx: moderngl.Context, resources: SceneResources,
                 fp64: bool | None = None) -> None:
        super().__init__(ctx, resources)
        self.fp64 = FP64_EXTENSION in ctx.extensions if fp64 is None else fp64
        self.prog = self.program(load_offset_program(ctx, self.fp64))
        self.proxy = ctx.vertex_array(self.prog, [])
        self.uploads = TextureUploads(ctx)
        self._textures: dict[str, tuple[Hashable, object]] = {}

    def _held(self, slot: str, key: Hashable, build: Callable[[], object]) -> object:
        held = self._textures.get(slot)
        if held is None or held[0] != key:
            held = self._textures[slot] = (key, build())
        return held[1]

    def draw(self, frame: Frame) -> None:
        scene = frame.scene
        rays = ray_uniforms(scene, frame.size)
        height = self.resources.height(scene)
        dsdt = offset_dsdt(height)
        self.resources.float_normal_map(scene).use(location=0)
        self.resources.color_texture(scene).use(location=1)
        samplers = {"u_normal_map": 0, "u_color_map": 1, "u_sphere": 2, "u_dsdt": 3}
        if self.step >= 1:
            sphere = self._held("sphere", (eye_to_world(scene).round(12).tobytes(),
                                           scene.light, scene.light_color),
                                lambda: sphere_texture(scene))
            self.uploads.get(sphere).use(location=2)  # type: ignore[arg-type]
        if self.step >= 5:
            key = (cached.array_digest(height), scene.embm_form, scene.bump_scale)
            table = self._held("dsdt", key, lambda: dsdt_texture(scene, height))
            self.uploads.get(table).use(location=3)  # type: ignore[arg-type]
        (a1, a2), (a3, a4) = offset_matrix(scene, dsdt.slope)
        set_uniforms(self.prog, **frame_uniforms(frame),
                     u_R=rays.R, u_r=rays.r, u_eye=rays.eye, u_forward=rays.forward,
                     u_right=rays.right, u_up=rays.up, u_light=rays.light,
                     u_bounds=np.asarray(rays.bounds), u_center=rays.center,
                     u_clip=rays.clip, u_depth=rays.depth,
                     u_repeat=tuple(float(x) for x in scene.texture_repeat),
                     u_model_to_world=scene.model_matrix()[:3, :3],
                     u_model_to_eye=scene.modelview_matrix()[:3, :3],
                     u_env_light_dir=tuple(light_direction(scene.light)),
                     u_env_light_color=tuple(float(c) for c in scene.light_color),
                     u_offset_step=self.step, u_luminance=scene.embm_form == "luminance",
                     u_lum_scale=LUMINANCE_SCALE, u_lum_bias=LUMINANCE_BIAS,
                     u_offset_matrix=(a1, a2, a3, a4),
                     u_tilt_gain=float(scene.bump_scale) * dsdt.slope, **samplers)
        self.ctx.enable(moderngl.DEPTH_TEST)
        self.proxy.render(moderngl.TRIANGLE_STRIP, vertices=4)

    def release(self) -> None:
        self.proxy.release()
        self.uploads.release()
        super().release()


def load_offset_program(ctx: moderngl.Context, fp64: bool) -> moderngl.Program:
    """The offset mode's program (the reference's vertex shader)."""
    vertex, _ = build_source("reference/reference.vert",
                             {"REFERENCE_FP64": True if fp64 else None})
    program = ctx.program(vertex_shader=vertex, fragment_shader=offset_fragment_source(fp64))
    program.extra = {"label": "reference/reference.vert + offset mode"}
    return program


class OffsetStep(OffsetMode):
    """One budget step: the offset mode with embm's approximations up to ``step``."""

    def __init__(self, ctx: moderngl.Context, resources: SceneResources, name: str,
                 step: int) -> None:
        self.step = step
        super().__init__(ctx, resources)
        self.name = name  # type: ignore[misc]


#: The budget's step techniques by name (bumpdemo.report.stages installs them).
STEP_TECHNIQUES: dict[str, Callable[[moderngl.Context, SceneResources], Technique]] = {
    f"step:embm-{k}": (lambda ctx, res, k=k: OffsetStep(ctx, res, f"step:embm-{k}", k))
    for k in range(1, NUM_STEPS + 1)
}

__all__ = ["NUM_STEPS", "STEP_TECHNIQUES", "OffsetMode", "OffsetStep",
           "offset_fragment_source"]
