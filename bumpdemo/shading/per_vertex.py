"""Per-vertex lighting and tangent-space vectors, in NumPy.

The CPU twins of what the vertex shaders compute, so that tests can check the GPU
against an independent evaluation: :func:`fixed_function_light` (OpenGL 1.x lighting)
and :func:`to_tangent_space`. No GL here.
"""

from __future__ import annotations

import numpy as np

from .per_pixel import normalize


def safe_normalize(v: np.ndarray) -> np.ndarray:
    """``v / |v|`` along the last axis (float64), and 0 (not NaN) for a zero vector.

    Like ``safe_normalize`` in ``shaders/common/lighting.glsl``: no overflow for huge
    vectors, no cut-off for tiny ones (see :func:`bumpdemo.shading.per_pixel.normalize`).
    """
    return normalize(np.asarray(v, dtype=np.float64))


def fixed_function_light(
    positions: np.ndarray,
    normals: np.ndarray,
    light_model: np.ndarray,
    light_color: np.ndarray,
    ambient: float,
) -> np.ndarray:
    """Vertex colours (n, 3) from the OpenGL 1.x equation.

    One positional light, white material, no specular (what ``glEnable(GL_LIGHTING)``
    gives the `textured` view and emboss pass 3): ``clamp(D_l·(a + max(0, N·L̂)), 0, 1)``.
    """
    l_dir = safe_normalize(np.asarray(light_model, dtype=np.float64) - positions)
    diffuse = np.maximum(np.sum(normals * l_dir, axis=-1, keepdims=True), 0.0)
    return np.clip(np.asarray(light_color, dtype=np.float64) * (ambient + diffuse), 0.0, 1.0)


def to_tangent_space(
    vectors: np.ndarray, tangent: np.ndarray, binormal: np.ndarray, normal: np.ndarray
) -> np.ndarray:
    """Model-space vectors (n, 3) expressed in each vertex's (T, B, N) frame."""
    return np.stack(
        [np.sum(vectors * tangent, -1), np.sum(vectors * binormal, -1),
         np.sum(vectors * normal, -1)], axis=-1,
    )


def emboss_shift(
    positions: np.ndarray,
    tangent: np.ndarray,
    binormal: np.ndarray,
    normal: np.ndarray,
    light_model: np.ndarray,
    strength: float,
) -> np.ndarray:
    """The emboss texture-coordinate shift (n, 2) toward the light, per vertex.

    Article and NeHe lesson 22: ``L = light − vertex`` (model space), normalised,
    then ``Δs = k·(T·L)`` and ``Δt = k·(B·L)`` with k the emboss strength in texture
    units — weighted here by Kilgard's ramp ``clamp(8·N·L, 0, 1)``, so that a light
    below the surface shifts nothing. The CPU twin of ``emboss_shift()`` in
    ``shaders/emboss/emboss.vert``.
    """
    l_dir = safe_normalize(np.asarray(light_model, dtype=np.float64) - positions)
    ramp = np.clip(8.0 * np.sum(normal * l_dir, -1), 0.0, 1.0)[..., None]
    return strength * ramp * np.stack([np.sum(tangent * l_dir, -1),
                                       np.sum(binormal * l_dir, -1)], -1)
