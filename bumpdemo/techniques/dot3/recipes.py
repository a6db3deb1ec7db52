"""dot3's passes as the renderer draws them: each pass's GLSL and draw state.

Plain data compiled from the pass plan (.program) once per settings and process, kept
in the memo of maps/cached.py; never stored on disk. Must not touch GL.
"""

from __future__ import annotations

from dataclasses import dataclass

from ...combiners.profiles import PROFILES_BY_NAME
from ...maps.cached import memoised
from ..base import texcoord_defines
from .program import Pass, build_passes


@dataclass(frozen=True)
class PassRecipe:
    """One pass, as the renderer draws it (:meth:`.program.Pass` made plain)."""

    texture_bindings: tuple[str | None, ...]  # the texture source per unit, or None
    constants: tuple[str | None, ...]  # what u_constant0/1 hold (light_color, ambient)
    blend: tuple[str, str] | None  # glBlendFunc(src, dst) names; None = off
    depth_func: str  # "less" or "equal"
    writes_depth: bool
    color_mask: tuple[bool, bool, bool, bool]
    fragment: str  # the GLSL of the pass's combiners
    vertex_defines: dict[str, str | bool]  # for shaders/dot3/dot3.vert


def vertex_defines(p: Pass) -> dict[str, str | bool]:
    """The vertex shader variant for one pass: only the outputs its combiners read."""
    varyings = set(p.resources().varyings)
    sources = [source if f"v_texcoord{unit}" in varyings else None
               for unit, source in enumerate(p.texcoord_sources)]
    primary = "v_primary" in varyings
    secondary = "v_secondary" in varyings
    return {**texcoord_defines(sources), "NEED_PRIMARY": primary,
            "NEED_SECONDARY": secondary, "NEED_L": primary or "light_t" in sources,
            "NEED_H": secondary or "half_t" in sources}


def compile_recipes(profile: str, specular: bool, cube_map: bool, precision: str,
                    exponent: int | None) -> tuple[PassRecipe, ...]:
    """The recipes made now, from the pass plan (by the combiner compiler)."""
    passes = build_passes(PROFILES_BY_NAME[profile], specular=specular,
                          normalize="cubemap" if cube_map else "interpolated",
                          exponent=exponent)
    return tuple(PassRecipe(tuple(p.texture_bindings), tuple(p.constants),
                            None if p.blend is None else tuple(p.blend), p.depth_func,
                            p.writes_depth, tuple(p.color_mask),
                            p.fragment_shader(precision), vertex_defines(p))
                 for p in passes)


def pass_recipes(profile: str, specular: bool, cube_map: bool, precision: str,
                 exponent: int | None) -> tuple[PassRecipe, ...]:
    """The recipes for these settings, compiled on their first use in this process."""
    settings = (profile, specular, cube_map, precision, exponent)
    return memoised(("dot3 passes", *settings), lambda: compile_recipes(*settings))
