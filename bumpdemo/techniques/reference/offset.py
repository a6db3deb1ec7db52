"""``reference_mode=offset``: embm's exact counterpart, and its budget's steps.

The environment (the generated sky or the given map, as ``mirror`` reads it) along the
true mirror reflection of the eye ray off the bumped surface: no sphere map, no 2×2
matrix, no 8-bit DSDT (shaders/embm/offset_mode.glsl). :class:`OffsetStep` draws it
with embm's approximations switched on up to one step (the report's error budget).
"""

from __future__ import annotations

from collections.abc import Callable, Hashable
from typing import Any

import moderngl
import numpy as np

from ...gl.scene_cache import SceneResources
from ...gl.ts_textures import TextureUploads
from ...maps.environment import sun_direction
from ...texture_shaders.texture import Texture
from ..base import Frame, Technique
from ..embm.setup import (
    LUMINANCE_BIAS,
    LUMINANCE_SCALE,
    dsdt_texture,
    eye_to_world,
    offset_matrix,
    sphere_texture,
    surface_key,
)
from ..embm.technique import SurfaceCache
from ..reflect.environment_gl import environment_cube
from ..reflect.environment_gl import environment_key as gl_environment_key
from .mode import RayCaster, ReferenceMode
from .technique import Reference

#: The budget's steps 1 .. NUM_STEPS (shaders/embm/offset_mode.glsl says what each
#: switches on; report/cases.py's EMBM_SOURCES names them).
NUM_STEPS = 5


class Offset(ReferenceMode):
    """Float normal map at unit 0, the float environment cube at 4; from step 1 the
    sphere map at 2, from step 5 the DSDT map at 3 (embm's own textures)."""

    define = "OFFSET"

    def __init__(self, reference: RayCaster, step: int = 0) -> None:
        super().__init__(reference)
        self.step = step
        self.uploads = TextureUploads(self.ctx)
        self._held: dict[str, tuple[Hashable, Texture]] = {}
        self.surfaces = SurfaceCache(self.resources)

    def _texture(self, slot: str, key: Hashable, build: Callable[[], Texture]) -> Texture:
        held = self._held.get(slot)
        if held is None or held[0] != key:
            held = self._held[slot] = (key, build())
        return held[1]

    def values(self, frame: Frame) -> dict[str, Any]:
        scene = frame.scene
        found = self.surfaces.get(scene)
        self.resources.float_normal_map(scene).use(location=0)
        environment_cube(self.resources, scene).use(location=4)
        units = {"u_sphere": 0, "u_dsdt": 0}  # unread below their steps
        used = []
        if self.step >= 1:
            source = gl_environment_key(self.resources, scene)
            used.append(self._texture("sphere", (eye_to_world(scene).round(12).tobytes(),
                                                 source),
                                      lambda: sphere_texture(scene, source=source)))
            self.uploads.get(used[-1]).use(location=2)
            units["u_sphere"] = 2
        if self.step >= 5:
            used.append(self._texture("dsdt", surface_key(found),
                                      lambda: dsdt_texture(scene, found)))
            self.uploads.get(used[-1]).use(location=3)
            units["u_dsdt"] = 3
        self.uploads.keep_only(used)
        (a1, a2), (a3, a4) = offset_matrix(scene, found.tilt_gain)
        return {"u_normal_map": 0, "u_environment": 4, "u_sky": scene.environment is None,
                "u_model_to_world": np.asarray(scene.model_matrix())[:3, :3],
                "u_model_to_eye": scene.modelview_matrix()[:3, :3],
                "u_sun": sun_direction(scene.light), "u_offset_step": self.step,
                "u_luminance": scene.embm_form == "luminance",
                "u_lum_scale": LUMINANCE_SCALE, "u_lum_bias": LUMINANCE_BIAS,
                "u_offset_matrix": (a1, a2, a3, a4),
                "u_tilt_gain": found.tilt_gain, **units}

    def release(self) -> None:
        self.uploads.release()
        super().release()


class OffsetStep(Reference):
    """One budget step: the offset mode with embm's approximations up to ``step``."""

    def __init__(self, ctx: moderngl.Context, resources: SceneResources, name: str,
                 step: int) -> None:
        super().__init__(ctx, resources)
        self.name = name  # type: ignore[misc]  # instances of one class, several names
        self.offset = Offset(self, step)

    def draw(self, frame: Frame) -> None:
        self.offset.draw(frame)

    def release(self) -> None:
        self.offset.release()
        super().release()


#: The budget's step techniques by name (bumpdemo.report.stages installs them).
STEP_TECHNIQUES: dict[str, Callable[[moderngl.Context, SceneResources], Technique]] = {
    f"step:embm-{k}": (lambda ctx, res, k=k: OffsetStep(ctx, res, f"step:embm-{k}", k))
    for k in range(1, NUM_STEPS + 1)
}

__all__ = ["NUM_STEPS", "STEP_TECHNIQUES", "Offset", "OffsetStep"]
