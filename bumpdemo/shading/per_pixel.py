"""The Dot3 lighting formula, exactly, in NumPy: the ground truth of the bump mapping.

:func:`shade_dot3` is Blinn's model with Kilgard's magnitude, self-shadowing ramp and
ambient (docs/techniques.md, "The lighting formula"), term by term. The ``reference``
GLSL technique mirrors it and dot3's combiner programs compute it exactly; tests
compare all three. No GL here.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

SELF_SHADOW_SLOPE = 8.0
"""The self-shadowing ramp s = clamp(8·L̂_z, 0, 1) (Kilgard)."""


ZERO_LENGTH = 1e-15
"""Vectors with no component above this are zero to :func:`normalize` (and the shaders)."""


def _dtype(*arrays: ArrayLike) -> np.dtype:
    dtypes = [np.asarray(a).dtype for a in arrays]
    return np.dtype(np.float32) if all(d == np.float32 for d in dtypes) else np.dtype(np.float64)


def normalize(v: ArrayLike) -> np.ndarray:
    """``v / |v|`` along the last axis; a zero vector stays zero (no NaN).

    Float input keeps its dtype (other input becomes float64). A vector whose
    components are all ≤ ``ZERO_LENGTH`` counts as zero (rounding noise, as for a light
    computed onto a vertex). ``v`` is divided by its largest component first, so
    ``|v|²`` cannot overflow (it did for a light at 1e30 in float32): every other
    finite vector keeps its direction. Mirrors ``safe_normalize`` in
    ``shaders/common/lighting.glsl``.
    """
    v = np.asarray(v)
    if not np.issubdtype(v.dtype, np.floating):
        v = v.astype(np.float64)
    biggest = np.max(np.abs(v), axis=-1, keepdims=True)
    nonzero = biggest > ZERO_LENGTH
    u = np.divide(v, biggest, out=np.zeros_like(v), where=nonzero)
    length = np.sqrt(np.sum(u * u, axis=-1, keepdims=True))  # in [1, √3] where nonzero
    return np.divide(u, length, out=np.zeros_like(v), where=nonzero)


def self_shadow(light_t: ArrayLike) -> np.ndarray:
    """``s = clamp(8·L̂_z, 0, 1)`` for tangent-space light vectors (..., 3) → (...)."""
    return np.clip(SELF_SHADOW_SLOPE * normalize(light_t)[..., 2], 0.0, 1.0)


def shade_dot3(
    normal: ArrayLike,
    mag: ArrayLike,
    light_t: ArrayLike,
    half_t: ArrayLike,
    color_m: ArrayLike,
    color_l: ArrayLike,
    ambient: ArrayLike,
    shininess: float,
    specular: bool = True,
) -> np.ndarray:
    """The Dot3 colour (..., 3); inputs broadcast.

    Per channel ``C = D_m ⊙ D_l ⊙ min(1, a + s·mag·sat(N'·L̂) + s·sat(N'·Ĥ)^n)``, with
    ``N'`` the normal-map vector as given (not normalised: the shortening of averaged
    normals in mipmaps is part of the look), ``mag`` its stored magnitude, ``L̂``, ``Ĥ``
    the normalised tangent-space light and half-angle vectors (``normalize(0) = 0``),
    ``s = clamp(8·L̂_z, 0, 1)`` the self-shadowing ramp, ``sat(x) = clamp(x, 0, 1)``,
    ``a`` the ambient and ``n`` the shininess; the specular term only if ``specular``.
    ``sat``, not ``max(0, ·)``: the combiners' registers clamp a dot product above 1
    (an 8-bit ``N'`` may be ≈ 1.00002 long) before the power. The clamp comes *before*
    the modulation by ``D_m ⊙ D_l``, as a multipass split computes it, so dot3's passes
    are exactly this formula.

    ``normal``, ``light_t``, ``half_t``: (..., 3); ``mag``: (...); ``color_m``,
    ``color_l``: (..., 3); ``ambient``: scalar or (..., 3). float32 inputs give
    float32, anything else float64.
    """
    dtype = _dtype(normal, mag, light_t, half_t, color_m, color_l, ambient)
    n = np.asarray(normal, dtype=dtype)
    l_hat = normalize(np.asarray(light_t, dtype=dtype))
    s = np.clip(SELF_SHADOW_SLOPE * l_hat[..., 2], 0.0, 1.0)[..., None]
    m = np.asarray(mag, dtype=dtype)[..., None]
    lit = np.asarray(ambient, dtype=dtype) + s * m * np.clip(
        np.sum(n * l_hat, axis=-1, keepdims=True), 0.0, 1.0
    )
    if specular:
        h_hat = normalize(np.asarray(half_t, dtype=dtype))
        n_dot_h = np.clip(np.sum(n * h_hat, axis=-1, keepdims=True), 0.0, 1.0)
        lit = lit + s * n_dot_h ** dtype.type(shininess)
    modulate = np.asarray(color_m, dtype=dtype) * np.asarray(color_l, dtype=dtype)
    color = modulate * np.minimum(lit, 1.0)
    shape = np.broadcast_shapes(color.shape, n.shape[:-1] + (3,))
    return np.broadcast_to(color, shape).astype(dtype)  # (..., 3), a fresh array
