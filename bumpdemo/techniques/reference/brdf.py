"""reference's ``brdf`` mode: the exact BRDF (Blinn's exact N·H^n, or Cook–Torrance with
the exact N·V and V·H) on the ray-cast torus, what `lut`'s table approximates.

The ray cast is the exact mode's; only the specular term differs
(``shaders/common/brdf.glsl``, twin :mod:`bumpdemo.maps.brdf_tables`)."""

from __future__ import annotations

from typing import Any

from ...scene import BRDFS, Scene

#: The shader's ``u_brdf`` code of each BRDF name.
BRDF_CODES = {name: code for code, name in enumerate(BRDFS)}
#: The defines of the brdf mode's reference program.
DEFINES = {"BRDF_MODE": True}


def brdf_uniforms(scene: Scene) -> dict[str, Any]:
    """The BRDF's uniforms (read in every mode: they are the reference's switches)."""
    return {"u_brdf": BRDF_CODES[scene.brdf], "u_roughness": float(scene.roughness)}
