"""The procedural torus and its per-vertex tangent space (article: "Tangent Space").

:func:`torus` builds the mesh of ``P(u, v) = ((R + r·cos v)·cos u, (R + r·cos v)·sin u,
r·sin v)`` with an analytic frame: T = ∂P/∂u, B = ∂P/∂v normalised, N = T × B outward,
so T runs along texture +s and B along +t. Pure NumPy: no GL here.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .errors import BumpdemoError, clip

#: The most quads a torus may have (rings × sides), as :data:`bumpdemo.scene.MAX_QUADS`
#: (4 Mi quads are ~230 MB of vertices; the scene layer does not import this one).
MAX_QUADS = 1 << 22


class GeometryError(BumpdemoError, ValueError):
    """Bad torus parameters (one line: which, and what is allowed)."""


#: The one vertex layout every technique uses: moderngl format and attribute names.
VERTEX_FORMAT = "3f 3f 3f 3f 2f"
VERTEX_ATTRIBUTES = ("in_position", "in_normal", "in_tangent", "in_binormal", "in_texcoord")


@dataclass(frozen=True)
class TorusMesh:
    """Vertex arrays of a torus (float32, one row per vertex) and triangle indices."""

    position: np.ndarray  # (n, 3)
    normal: np.ndarray  # (n, 3) outward, unit
    tangent: np.ndarray  # (n, 3) along +s, unit
    binormal: np.ndarray  # (n, 3) along +t, unit
    texcoord: np.ndarray  # (n, 2) (s, t)
    indices: np.ndarray  # (m, 3) uint32, counter-clockwise seen from outside

    def interleaved(self) -> np.ndarray:
        """The vertex buffer in :data:`VERTEX_FORMAT` order, float32 (n, 14)."""
        return np.ascontiguousarray(
            np.concatenate(
                [self.position, self.normal, self.tangent, self.binormal, self.texcoord], axis=1
            ),
            dtype=np.float32,
        )

    def edges(self) -> np.ndarray:
        """Line indices (k, 2) of the quad grid (rings and sides), for the wireframe view."""
        tri = self.indices.reshape(-1, 2, 3)  # two triangles per quad: (a, b, c), (c, b, d)
        a, b, c = tri[:, 0, 0], tri[:, 0, 1], tri[:, 0, 2]
        return np.ascontiguousarray(np.concatenate([np.stack([a, b], 1), np.stack([a, c], 1)]))


def _check(name: str, value: object) -> float:
    if isinstance(value, (bool, np.bool_)) or not isinstance(
            value, (int, float, np.floating, np.integer)):
        raise GeometryError(f"torus: {name} must be a finite number, got {_show(value)}")
    try:
        x = float(value)
    except OverflowError:  # an int beyond float
        x = math.inf
    if not math.isfinite(x):
        raise GeometryError(f"torus: {name} must be a finite number, got {_show(value)}")
    return x


def _show(value: object) -> str:
    return clip(repr(value), 60)


def torus(
    major_radius: float = 1.0,
    minor_radius: float = 0.4,
    rings: int = 64,
    sides: int = 32,
    texture_repeat: tuple[float, float] = (3.0, 1.0),
) -> TorusMesh:
    """Build the torus mesh with an analytic, orthonormal, right-handed tangent frame.

    ``rings`` quads go around the major circle (u), ``sides`` around the tube (v);
    the texture repeats ``texture_repeat = (s, t)`` times along them. Raises a one-line
    :class:`GeometryError` (a ``BumpdemoError`` and ``ValueError``) for r ≤ 0, R < 0,
    fewer than 3 rings or sides, more than :data:`MAX_QUADS` quads, or values that are
    not finite numbers — before allocating anything.

    The frame ``T = (−sin u, cos u, 0)``, ``B = (−sin v·cos u, −sin v·sin u, cos v)``,
    ``N = (cos v·cos u, cos v·sin u, sin v)`` does not depend on R or r, so it stays
    orthonormal everywhere, also where ∂P/∂u vanishes (the horn torus at cos v = −1, the
    pinch circles of the spindle torus): there it is the limit of its neighbours. For the
    spindle torus T is ∂P/∂u over the *signed* ring radius R + r·cos v, so on the hidden
    inner "lemon" T and N keep their orientation instead of flipping (a texture's +s runs
    along −T there). The seam vertices (u, v = 2π) are duplicated with s, t = repeat, so
    texture coordinates never wrap backwards across a triangle.
    """
    R = _check("major_radius", major_radius)
    r = _check("minor_radius", minor_radius)
    if isinstance(texture_repeat, (str, bytes)) or not hasattr(texture_repeat, "__len__") \
            or len(texture_repeat) != 2:
        raise GeometryError(f"torus: texture_repeat must be two numbers (s, t), got "
                            f"{_show(texture_repeat)}")
    rep_s = _check("texture_repeat[0]", texture_repeat[0])
    rep_t = _check("texture_repeat[1]", texture_repeat[1])
    if r <= 0:
        raise GeometryError(f"torus: minor_radius must be > 0, got {r}")
    if R < 0:
        raise GeometryError(f"torus: major_radius must be >= 0, got {R}")
    for name, count in (("rings", rings), ("sides", sides)):
        if isinstance(count, (bool, np.bool_)) or not isinstance(count, (int, np.integer)) \
                or count < 3:
            raise GeometryError(f"torus: {name} must be an integer >= 3, got {_show(count)}")
    if int(rings) * int(sides) > MAX_QUADS:
        raise GeometryError(f"torus: rings × sides must be at most {MAX_QUADS}, got "
                            f"{rings} × {sides}")
    if rep_s == 0 or rep_t == 0:
        raise GeometryError("torus: texture_repeat must be non-zero")
    rings, sides = int(rings), int(sides)

    # (rings + 1) × (sides + 1) grid: the last row/column duplicates the seam. Each value
    # is computed in float64 and rounded to float32 once, straight into the vertex
    # arrays (no full-size float64 temporaries: at 2048×1024 they cost 0.2-0.4 s).
    fu = np.linspace(0.0, 1.0, rings + 1)
    fv = np.linspace(0.0, 1.0, sides + 1)
    u = (2 * np.pi * fu)[:, None]
    v = (2 * np.pi * fv)[None, :]
    cu, su, cv, sv = np.cos(u), np.sin(u), np.cos(v), np.sin(v)
    shape = (rings + 1, sides + 1)
    ring = R + r * cv
    position = _grid(shape, (ring, cu), (ring, su), r * sv)
    tangent = _grid(shape, -su, cu, 0.0)
    binormal = _grid(shape, (-sv, cu), (-sv, su), cv)
    normal = _grid(shape, (cv, cu), (cv, su), sv)
    texcoord = _grid(shape, fu[:, None] * rep_s, fv[None, :] * rep_t)
    return TorusMesh(position=position, normal=normal, tangent=tangent, binormal=binormal,
                     texcoord=texcoord, indices=_quad_indices(rings, sides))


def _grid(shape: tuple[int, int], *components: np.ndarray | float
          | tuple[np.ndarray, np.ndarray]) -> np.ndarray:
    """A float32 vertex attribute of ``shape`` grid points, (points, components): each
    component an array broadcast to the grid, or a pair whose product it is (multiplied
    in float64, rounded once on the way in)."""
    out = np.empty((*shape, len(components)), np.float32)
    for k, part in enumerate(components):
        if isinstance(part, tuple):
            np.multiply(*part, out=out[..., k], casting="same_kind")
        else:
            out[..., k] = part
    return out.reshape(-1, len(components))


def _quad_indices(rings: int, sides: int) -> np.ndarray:
    """Two triangles per quad of the grid, (triangles, 3) uint32. With a = (u, v),
    b = (u + du, v), c = (u, v + dv), d = (u + du, v + dv): T × B = N outward, so
    (a → b → c) and (c → b → d) are counter-clockwise seen from outside."""
    a = (np.arange(rings, dtype=np.uint32)[:, None] * np.uint32(sides + 1)
         + np.arange(sides, dtype=np.uint32)[None, :])
    step = np.uint32(sides + 1)
    quads = np.empty((rings, sides, 6), np.uint32)
    for k, offset in enumerate((0, step, 1, 1, step, step + 1)):  # a, b, c, c, b, d
        np.add(a, np.uint32(offset), out=quads[..., k])
    return quads.reshape(-1, 3)
