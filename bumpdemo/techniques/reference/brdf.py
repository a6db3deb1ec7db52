"""``reference_mode=brdf``: the exact BRDF (Blinn's exact N·H^n, or Cook–Torrance with
the exact N·V and V·H) at the exact hit, what `lut`'s table approximates.

The ray cast is the exact mode's; only the specular term differs
(``shaders/reference/brdf.glsl``, ``shaders/common/brdf.glsl``; twin
:mod:`bumpdemo.maps.brdf_tables`)."""

from __future__ import annotations

from typing import Any

from ...scene import BRDFS, Scene
from ..base import Frame
from .mode import ReferenceMode

#: The shader's ``u_brdf`` code of each BRDF name.
BRDF_CODES = {name: code for code, name in enumerate(BRDFS)}


def brdf_uniforms(scene: Scene) -> dict[str, Any]:
    """The BRDF's uniforms (common/brdf.glsl)."""
    return {"u_brdf": BRDF_CODES[scene.brdf], "u_roughness": float(scene.roughness)}


class Brdf(ReferenceMode):
    """The float normal map at unit 0 and the colour map at unit 1, as the exact mode."""

    define = "BRDF"

    def values(self, frame: Frame) -> dict[str, Any]:
        scene = frame.scene
        self.resources.float_normal_map(scene).use(location=0)
        self.resources.color_texture(scene).use(location=1)
        return {"u_normal_map": 0, "u_color_map": 1, **brdf_uniforms(scene)}
