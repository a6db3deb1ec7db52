"""The BRDFs of `lut` and of reference's brdf mode, exact and as (N·L, N·H) tables.

Blinn ``sat(N·H)^n`` with any exponent, and Cook–Torrance (Beckmann distribution,
Schlick's Fresnel, the V-cavity shadowing), tabulated here from their formulas: no
outside data. A table has two variables only, so it takes the view as mirroring the
light (N·V = N·L, hence L·H = V·H = N·L / N·H); docs/techniques.md derives it.
"""

from __future__ import annotations

import numpy as np

#: Schlick's reflectance at normal incidence of the Cook–Torrance surface: a metal-like
#: 0.6, so that the highlight shows beside Blinn's (a dielectric's 0.04 is faint).
FRESNEL_F0 = 0.6
#: The most sub-samples per table cell and axis of a Cook–Torrance cell mean.
MAX_SUBSAMPLES = 4


def _sat(x: np.ndarray) -> np.ndarray:
    return np.clip(x, 0.0, 1.0)


def blinn(nh: np.ndarray, shininess: float) -> np.ndarray:
    """``sat(N·H)^n`` (0^0 = 1, as NumPy and the shaders take it)."""
    return np.power(_sat(np.asarray(nh, np.float64)), shininess)


def cook_torrance(nl: np.ndarray, nv: np.ndarray, nh: np.ndarray, vh: np.ndarray,
                  roughness: float, f0: float = FRESNEL_F0) -> np.ndarray:
    """The Cook–Torrance specular radiance per unit light, ``π·D·F·G / (4·N·V)`` (the
    BRDF times N·L times π, the factor that makes Lambert's term N·L): Beckmann ``D =
    exp((c² − 1)/(m² c²)) / (π m² c⁴)`` with c = N·H, ``F = F0 + (1 − F0)(1 − V·H)^5``,
    ``G = min(1, 2 N·H N·V / V·H, 2 N·H N·L / V·H)``; 0 where N·L, N·V or N·H ≤ 0."""
    nl, nv, nh, vh = (np.asarray(a, np.float64) for a in (nl, nv, nh, vh))
    lit = (nl > 0) & (nv > 0) & (nh > 0)
    c = np.where(lit, np.minimum(nh, 1.0), 1.0)
    v = np.where(lit, np.clip(vh, 1e-12, 1.0), 1.0)
    m2 = roughness * roughness
    d = np.exp((c * c - 1.0) / (m2 * c * c)) / (np.pi * m2 * c ** 4)
    f = f0 + (1.0 - f0) * (1.0 - v) ** 5
    g = np.minimum(1.0, np.minimum(2 * c * nv / v, 2 * c * nl / v))
    return np.where(lit, np.pi * d * f * g / (4.0 * np.where(lit, nv, 1.0)), 0.0)


def specular(brdf: str, nl: np.ndarray, nv: np.ndarray, nh: np.ndarray, vh: np.ndarray,
             shininess: float, roughness: float) -> np.ndarray:
    """The exact specular term of ``brdf`` ("blinn", "cook-torrance")."""
    if brdf == "blinn":
        return blinn(nh, shininess)
    return cook_torrance(nl, nv, nh, vh, roughness)


def table_specular(brdf: str, nl: np.ndarray, nh: np.ndarray, shininess: float,
                   roughness: float) -> np.ndarray:
    """The specular term as a function of (N·L, N·H) alone: the exact one where the view
    mirrors the light about the plane of N and H (N·V = N·L, V·H = L·H = N·L / N·H,
    at most 1). Blinn needs no assumption."""
    nl, nh = np.asarray(nl, np.float64), np.asarray(nh, np.float64)
    if brdf == "blinn":
        return blinn(nh, shininess)
    vh = np.minimum(1.0, np.maximum(nl, 0.0) / np.where(nh > 0, nh, 1.0))
    return cook_torrance(nl, nl, nh, vh, roughness)


def _blinn_cell_means(edges: np.ndarray, shininess: float) -> np.ndarray:
    """The mean of ``t^n`` over each cell [a, b] of ``edges``, exactly:
    (b^(n+1) − a^(n+1)) / ((n + 1)(b − a))."""
    a, b = edges[:-1], edges[1:]
    n1 = shininess + 1.0
    with np.errstate(under="ignore"):
        return (np.power(b, n1) - np.power(a, n1)) / (n1 * (b - a))


def lighting_table(brdf: str, size: int, shininess: float, roughness: float,
                   specular_on: bool = True) -> np.ndarray:
    """The (size, size) table of DOT_PRODUCT_TEXTURE_2D, float64, unclamped: texel (i, j)
    (``[j, i]``) holds the mean over its cell of ``max(N·L, 0) + spec(N·L, N·H)``, N·L
    along s and N·H along t, both over [0, 1]. Cell means, not point samples, keep a
    narrow highlight's energy: at N·H^10000 the last cell still holds (n + 1)⁻¹·size."""
    edges = np.linspace(0.0, 1.0, size + 1)
    centres = 0.5 * (edges[:-1] + edges[1:])
    table = np.broadcast_to(centres[None, :], (size, size)).copy()  # diffuse: linear
    if not specular_on:
        return table
    if brdf == "blinn":
        return table + _blinn_cell_means(edges, shininess)[:, None]
    k = max(1, min(MAX_SUBSAMPLES, 1024 // size))
    sub = (np.arange(size * k) + 0.5) / (size * k)
    nh, nl = np.meshgrid(sub, sub, indexing="ij")
    spec = table_specular(brdf, nl, nh, shininess, roughness)
    return table + spec.reshape(size, k, size, k).mean(axis=(1, 3))


def quantized_table(table: np.ndarray) -> np.ndarray:
    """A table as an 8-bit unsigned texture stores it: clamped to [0, 1], nearest k/255."""
    return np.round(np.clip(table, 0.0, 1.0) * 255.0) / 255.0


def shade_brdf(normal: np.ndarray, mag: np.ndarray, l_hat: np.ndarray, v_hat: np.ndarray,
               material: np.ndarray, light_color: np.ndarray, ambient: float, *, brdf: str,
               shininess: float, roughness: float, specular_on: bool = True) -> np.ndarray:
    """The exact colour, float64: ``D_m·D_l·min(1, a + s·(mag·sat(N·L) + spec))`` with
    ``s = clamp(8·L_z, 0, 1)``, unit tangent-space ``normal``, ``l_hat``, ``v_hat``; the
    formula of shaders/common/exact_shading.glsl with the BRDF's specular term."""
    h = l_hat + v_hat
    h = h / np.maximum(np.linalg.norm(h, axis=-1, keepdims=True), 1e-300)
    nl = np.sum(normal * l_hat, -1)
    s = np.clip(8.0 * l_hat[..., 2], 0.0, 1.0)
    light = ambient + s * mag * np.maximum(nl, 0.0)
    if specular_on:
        light = light + s * specular(brdf, nl, np.sum(normal * v_hat, -1),
                                     np.sum(normal * h, -1), np.sum(v_hat * h, -1),
                                     shininess, roughness)
    return material * np.asarray(light_color) * np.minimum(light, 1.0)[..., None]


__all__ = ["FRESNEL_F0", "blinn", "cook_torrance", "lighting_table", "quantized_table",
           "shade_brdf", "specular", "table_specular"]
