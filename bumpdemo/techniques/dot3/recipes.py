"""The dot3 pass plans as the renderer draws them: plain data, cached on disk.

Drawing a dot3 pass needs its fragment shader (the pass's register combiners compiled
to GLSL), the vertex shader's defines, the texture source of each unit, the constant
colours and the blend, depth and mask state: strings, names and flags. Making them
needs the pass plan (:mod:`.program`) and the combiner compiler behind it — the
largest part of the package to import, and a few milliseconds of compiling — though
for given settings the result never changes. So a :class:`PassRecipe` is stored in
the on-disk cache of built maps (:mod:`bumpdemo.files.cache`: checked, atomic, capped,
``--no-cache``), keyed by the settings and by a digest of the source of every module
that decides it (the combiners, this technique's modules, the shared vertex defines,
the cache); a later run with the same settings draws without importing the compiler.
An entry that is missing, damaged or not a well-formed plan is made again.
"""

from __future__ import annotations

import importlib
import json
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from functools import cache
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ...combiners.profiles import PROFILES_BY_NAME
from ...files import cache as disk
from ..base import texcoord_defines

if TYPE_CHECKING:
    from .program import Pass

#: Imported on a cache miss only (a lazy-import table, docs/architecture.md): the pass
#: plan, and through it the combiner builder and compiler.
LAZY: dict[str, str] = {"program": "bumpdemo.techniques.dot3.program"}

#: Bumped when the stored form changes.
RECIPE_FORMAT = 1
_PACKAGE = Path(__file__).resolve().parents[2]
#: The source files whose code decides a recipe (folders: every module in them).
_SOURCES = ("combiners", "techniques/dot3", "techniques/base.py", "files/cache.py")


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
    """The recipes made now, from the pass plan (imports the combiner compiler)."""
    build_passes = importlib.import_module(LAZY["program"]).build_passes
    passes = build_passes(PROFILES_BY_NAME[profile], specular=specular,
                          normalize="cubemap" if cube_map else "interpolated",
                          exponent=exponent)
    return tuple(PassRecipe(tuple(p.texture_bindings), tuple(p.constants),
                            None if p.blend is None else tuple(p.blend), p.depth_func,
                            p.writes_depth, tuple(p.color_mask),
                            p.fragment_shader(precision), vertex_defines(p))
                 for p in passes)


@cache
def code_version() -> str:
    """A digest of the source that decides a recipe; "" if any of it cannot be read
    (then nothing is cached)."""
    files = []
    for name in _SOURCES:
        path = _PACKAGE / name
        files += sorted(path.glob("*.py")) if path.is_dir() else [path]
    return disk.source_digest(f"{RECIPE_FORMAT} {disk.CACHE_FORMAT}", files)


def _encode(recipes: Sequence[PassRecipe]) -> list[np.ndarray]:
    text = json.dumps([asdict(r) for r in recipes])  # in order: the defines too
    return [np.frombuffer(text.encode("utf-8"), dtype=np.uint8).copy()]


def _decode(arrays: list[np.ndarray]) -> tuple[PassRecipe, ...] | None:
    """The recipes of a cache entry, or None unless it is exactly a list of them."""
    try:
        (data,) = arrays
        items = json.loads(bytes(data).decode("utf-8"))
        out = []
        for item in items:
            blend = item["blend"]
            recipe = PassRecipe(
                tuple(item["texture_bindings"]), tuple(item["constants"]),
                None if blend is None else (blend[0], blend[1]), item["depth_func"],
                item["writes_depth"], tuple(item["color_mask"]), item["fragment"],
                dict(item["vertex_defines"]))
            if (set(item) != set(PassRecipe.__dataclass_fields__) or blend is not None
                    and len(blend) != 2 or len(recipe.color_mask) != 4
                    or recipe.depth_func not in ("less", "equal")
                    or not all(isinstance(v, (str, bool))
                               for v in recipe.vertex_defines.values())
                    or not isinstance(recipe.fragment, str)):
                return None
            out.append(recipe)
        return tuple(out) if out else None
    except (ValueError, TypeError, KeyError, IndexError, AttributeError,
            UnicodeDecodeError):
        return None


def pass_recipes(profile: str, specular: bool, cube_map: bool, precision: str,
                 exponent: int | None) -> tuple[PassRecipe, ...]:
    """The recipes for these settings: from the cache, else made (and stored)."""
    settings = (profile, specular, cube_map, precision, exponent)
    version = code_version()
    if not version or not disk.cache_enabled():
        return compile_recipes(*settings)
    key = f"dot3-passes {version} {settings!r}"
    found = disk.load(key)
    recipes = None if found is None else _decode(found)
    if recipes is None:
        recipes = compile_recipes(*settings)
        disk.store(key, _encode(recipes))
    return recipes
