"""The sphere map ``embm`` reads: the scene's environment (maps/environment.py: the
generated sky, or ``--environment``) as GL_SPHERE_MAP indexes it for the camera.

A sphere map is the environment seen in a mirror ball from the eye: texel (s, t) shows
the reflection R of the eye's ray (0, 0, −1) off the ball's normal (2s − 1, 2t − 1, z),
in eye space, so it is rebuilt when the camera turns. No GL here.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import cache

import numpy as np

from .environment import sphere_coords

#: Sphere-map texels per side (power of two, as a GeForce3 needs).
SPHERE_SIZE = 256
#: An environment: world directions (..., 3) → RGB (..., 3) in [0, 1].
EnvironmentFunction = Callable[[np.ndarray], np.ndarray]


def sphere_texgen(position_eye: np.ndarray, normal_eye: np.ndarray) -> np.ndarray:
    """GL_SPHERE_MAP texture generation: u = the unit eye-to-vertex vector, r = u −
    2n(n·u), (s, t) = r.xy/m + ½ with m = 2·√(rx² + ry² + (rz + 1)²)."""
    p = np.asarray(position_eye, np.float64)
    u = p / np.maximum(np.linalg.norm(p, axis=-1, keepdims=True), 1e-300)
    n = np.asarray(normal_eye, np.float64)
    return sphere_coords(u - 2.0 * n * np.sum(n * u, axis=-1, keepdims=True))


@cache
def sphere_directions(size: int) -> np.ndarray:
    """Eye-space (size, size, 3) reflections at the texel centres (row j = t): the mirror
    ball's normal n = (x, y, √(1 − x² − y²)) reflects (0, 0, −1) to (2zx, 2zy, 2z² − 1).
    Outside the ball the texel takes the rim's direction (0, 0, −1), as a clamped map.
    Kept per size (read-only): every view's sphere map starts from it."""
    c = (np.arange(size, dtype=np.float64) + 0.5) / size * 2.0 - 1.0
    x, y = np.meshgrid(c, c)
    rr = x * x + y * y
    inside = rr < 1.0
    z = np.sqrt(np.clip(1.0 - rr, 0.0, 1.0))
    r = np.stack([2.0 * z * x, 2.0 * z * y, 2.0 * z * z - 1.0], axis=-1)
    r[~inside] = (0.0, 0.0, -1.0)
    r /= np.linalg.norm(r, axis=-1, keepdims=True)
    r.flags.writeable = False  # kept for every later call
    return r


def sphere_map(eye_to_world: np.ndarray, environment: EnvironmentFunction,
               size: int = SPHERE_SIZE) -> np.ndarray:
    """float64 (size, size, 3) RGB: ``environment`` at each texel's reflection, the
    eye-space direction rotated to world space by the 3×3 ``eye_to_world``."""
    return environment(sphere_directions(size) @ np.asarray(eye_to_world, np.float64).T)
