"""``reference_mode=mirror``: the true mirror reflection of the environment off the
bumped surface, blended as ``reflect`` blends it but exactly (shaders/reference/
mirror.glsl has the formula): the exact counterpart of ``reflect`` and ``embm``."""

from __future__ import annotations

from typing import Any

import numpy as np

from ...maps.environment import sun_direction
from ..base import Frame
from ..reflect.environment_gl import environment_cube
from .mode import ReferenceMode


class Mirror(ReferenceMode):
    """Float normal map at unit 0, the float environment cube at unit 2."""

    define = "MIRROR"

    def values(self, frame: Frame) -> dict[str, Any]:
        scene = frame.scene
        self.resources.float_normal_map(scene).use(location=0)
        environment_cube(self.resources, scene).use(location=2)
        return {"u_normal_map": 0, "u_environment": 2, "u_sky": scene.environment is None,
                "u_model_to_world": np.asarray(scene.model_matrix())[:3, :3],
                "u_sun": sun_direction(scene.light),
                "u_reflect_color": np.asarray(scene.reflect_color),
                "u_fresnel_base": scene.fresnel_base}
