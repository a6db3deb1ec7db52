"""The generated environment of ``embm``: the scene's sky and light as a function of a
world direction, and its sphere map (the view-dependent 2D map GL_SPHERE_MAP indexes).

A sphere map is the environment seen in a mirror ball from the eye: texel (s, t) shows
the reflection R of the eye's ray (0, 0, −1) off the ball's normal (2s − 1, 2t − 1, z).
shaders/embm/environment.glsl evaluates the same function. No GL here.
"""

from __future__ import annotations

from functools import cache

import numpy as np

#: Sphere-map texels per side (power of two, as a GeForce3 needs).
SPHERE_SIZE = 256
ZENITH = np.array([0.18, 0.36, 0.78])
HORIZON = np.array([0.80, 0.86, 0.95])
GROUND_NEAR = np.array([0.42, 0.36, 0.28])
GROUND_FAR = np.array([0.10, 0.09, 0.08])
#: The horizon's soft band (in the direction's y) and the light's width: the light is
#: light_colour · exp((cos θ − 1)/SUN_WIDTH) around its direction (half width ≈ 0.09 rad).
HORIZON_BAND = 0.05
SUN_WIDTH = 0.004


def light_direction(light: np.ndarray) -> np.ndarray:
    """The world direction from the torus' centre to the light (+y for a light at 0)."""
    v = np.asarray(light, np.float64)
    n = float(np.linalg.norm(v))
    return v / n if n > 0.0 else np.array([0.0, 1.0, 0.0])


def environment(directions: np.ndarray, light_dir: np.ndarray, light_color: np.ndarray
                ) -> np.ndarray:
    """RGB in [0, 1] of the environment along unit world ``directions`` (..., 3): a sky
    from horizon to zenith over a ground darkening toward the nadir, blended across
    the horizon by a smoothstep, plus the light's glow, clamped."""
    d = np.asarray(directions, np.float64)
    y = d[..., 1:2]
    up, down = np.clip(y, 0.0, 1.0), np.clip(-y, 0.0, 1.0)
    sky = HORIZON + (ZENITH - HORIZON) * up
    ground = GROUND_NEAR + (GROUND_FAR - GROUND_NEAR) * down
    x = np.clip((y + HORIZON_BAND) / (2.0 * HORIZON_BAND), 0.0, 1.0)
    blend = x * x * (3.0 - 2.0 * x)
    cos = d @ np.asarray(light_dir, np.float64)
    glow = np.exp((np.clip(cos, -1.0, 1.0) - 1.0) / SUN_WIDTH)[..., None]
    rgb = ground + (sky - ground) * blend + glow * np.clip(light_color, 0.0, None)
    return np.clip(rgb, 0.0, 1.0)


def sphere_coords(r_eye: np.ndarray) -> np.ndarray:
    """GL_SPHERE_MAP's (s, t) of eye-space reflections ``r_eye`` (..., 3):
    m = 2·√(rx² + ry² + (rz + 1)²), (rx/m + ½, ry/m + ½)."""
    r = np.asarray(r_eye, np.float64)
    m = 2.0 * np.sqrt(r[..., 0] ** 2 + r[..., 1] ** 2 + (r[..., 2] + 1.0) ** 2)
    m = np.maximum(m, 1e-300)
    return np.stack([r[..., 0] / m + 0.5, r[..., 1] / m + 0.5], axis=-1)


def sphere_texgen(position_eye: np.ndarray, normal_eye: np.ndarray) -> np.ndarray:
    """GL_SPHERE_MAP texture generation: u = the unit eye-to-vertex vector, r = u −
    2n(n·u), then :func:`sphere_coords`."""
    p = np.asarray(position_eye, np.float64)
    u = p / np.maximum(np.linalg.norm(p, axis=-1, keepdims=True), 1e-300)
    n = np.asarray(normal_eye, np.float64)
    r = u - 2.0 * n * np.sum(n * u, axis=-1, keepdims=True)
    return sphere_coords(r)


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


def sphere_map(eye_to_world: np.ndarray, light_dir: np.ndarray, light_color: np.ndarray,
               size: int = SPHERE_SIZE) -> np.ndarray:
    """float64 (size, size, 3) RGB: :func:`environment` at each texel's reflection, the
    eye-space direction rotated to world space by the 3×3 ``eye_to_world``."""
    world = sphere_directions(size) @ np.asarray(eye_to_world, np.float64).T
    return environment(world, light_dir, light_color)
