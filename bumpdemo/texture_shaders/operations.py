"""The arithmetic of each texture shader operation (NV_texture_shader 3.8.13.1), as
vectorised float64 functions of texture coordinates and previous results; :mod:`.twin`
chains them over the four stages. Each function quotes the formula it implements.
"""

from __future__ import annotations

import numpy as np

from ..combiners.registers import EXPAND_NORMAL
from .results import ResultType, ShaderResult
from .state import CullMode, Operation, StageState

Array = np.ndarray
Op = Operation


def projective(op: Operation, strq: Array) -> Array:
    """The lookup coordinates of the conventional operations: TEXTURE_1D "(s/q)",
    TEXTURE_2D and TEXTURE_RECTANGLE "(s/q,t/q)", TEXTURE_3D "(s/q,t/q,r/q)",
    TEXTURE_CUBE_MAP "(s,t,r)" (no division: q only scales the direction)."""
    s, t, r, q = strq.T
    with np.errstate(divide="ignore", invalid="ignore"):
        if op is Op.TEXTURE_1D:
            return (s / q)[:, None]
        if op in (Op.TEXTURE_2D, Op.TEXTURE_RECTANGLE):
            return np.stack([s / q, t / q], axis=1)
        if op is Op.TEXTURE_3D:
            return np.stack([s / q, t / q, r / q], axis=1)
    if op is Op.TEXTURE_CUBE_MAP:
        return strq[:, :3].copy()
    raise ValueError(f"{op.gl_name} is no conventional texture operation")


def pass_through(strq: Array) -> Array:
    """PASS_THROUGH_NV: "(max(0,min(1,s)), max(0,min(1,t)), max(0,min(1,r)),
    max(0,min(1,q)))"."""
    return np.clip(strq, 0.0, 1.0)


def culled(stage: StageState, strq: Array) -> Array:
    """CULL_FRAGMENT_NV: (N,) True where the fragment is discarded. "For the LESS cull mode
    to succeed, the corresponding component must be less than zero ... For the GEQUAL cull
    mode ... greater or equal to zero ... If any of the four comparisons fails, the
    fragment is discarded." (A NaN coordinate fails both.)"""
    passes = np.ones(strq.shape[0], dtype=bool)
    for k, mode in enumerate(stage.cull_modes):
        passes &= (strq[:, k] < 0.0) if mode is CullMode.LESS else (strq[:, k] >= 0.0)
    return ~passes


def offset_coords(stage: StageState, strq: Array, prev: ShaderResult) -> Array:
    """OFFSET_TEXTURE_2D_NV (and the rectangle and scale forms), without division by q:
    "s' = s + a1 * DSprev + a3 * DTprev, t' = t + a2 * DSprev + a4 * DTprev"."""
    assert prev.values is not None
    (a1, a2), (a3, a4) = stage.offset_texture_matrix
    ds, dt = prev.values[:, 0], prev.values[:, 1]
    return np.stack([strq[:, 0] + a1 * ds + a3 * dt, strq[:, 1] + a2 * ds + a4 * dt], axis=1)


def offset_scale(stage: StageState, prev: ShaderResult) -> Array:
    """(N,): "Scale = max(0.0, min(1.0, textureOffsetBias + textureOffsetScale *
    MAGprev))"."""
    assert prev.values is not None
    return np.clip(stage.offset_texture_bias + stage.offset_texture_scale * prev.values[:, 2],
                   0.0, 1.0)


def scaled(rgba: Array, scale: Array) -> Array:
    """"red' = Scale * red, green' = Scale * green, blue' = Scale * blue, alpha' = alpha"."""
    out = rgba.copy()
    out[:, :3] *= scale[:, None]
    return out


def dependent_coords(op: Operation, prev: ShaderResult) -> Array:
    """DEPENDENT_AR_TEXTURE_2D_NV reads at "(Aprev, Rprev)", DEPENDENT_GB_TEXTURE_2D_NV
    at "(Gprev, Bprev)" of the previous RGBA shader result."""
    assert prev.values is not None
    v = prev.values
    return v[:, [3, 0]].copy() if op is Op.DEPENDENT_AR_TEXTURE_2D else v[:, [1, 2]].copy()


def dot_product(stage: StageState, strq: Array, prev: ShaderResult) -> Array:
    """DOT_PRODUCT_NV's (N,) result of (s,t,r) and the remapped previous result:
    unsigned HILO "s * HI + t * LO + r"; signed HILO "s * HI + t * LO + r * sqrt(max(0,
    1.0 - HI*HI - LO*LO))"; signed RGBA "s * Rprev + t * Gprev + r * Bprev"; unsigned
    RGBA the same, or with EXPAND_NORMAL_NV "s * (2.0*Rprev-1.0) + t * (2.0*Gprev-1.0) +
    r * (2.0*Bprev-1.0)" (the current stage's RGBA_UNSIGNED_DOT_PRODUCT_MAPPING_NV)."""
    assert prev.values is not None
    s, t, r = strq[:, 0], strq[:, 1], strq[:, 2]
    v = prev.values
    if prev.type is ResultType.HILO:
        hi, lo = v[:, 0], v[:, 1]
        third = (np.sqrt(np.maximum(0.0, 1.0 - hi * hi - lo * lo)) if prev.kind.all_signed
                 else np.ones_like(hi))
        return s * hi + t * lo + r * third
    rgb = v[:, :3]
    if not prev.kind.any_signed and stage.rgba_unsigned_dot_product_mapping is EXPAND_NORMAL:
        rgb = 2.0 * rgb - 1.0
    return s * rgb[:, 0] + t * rgb[:, 1] + r * rgb[:, 2]


def reflect(normal: Array, eye: Array) -> Array:
    """DOT_PRODUCT_REFLECT_CUBE_MAP_NV: "R = 2 * (N dot E) / (N dot N) * N - E". Where
    N = 0 the spec divides by zero; the twin returns -E there (the limit along E)."""
    nn = np.einsum("ij,ij->i", normal, normal)
    ne = np.einsum("ij,ij->i", normal, eye)
    factor = np.divide(2.0 * ne, nn, out=np.zeros_like(nn), where=nn != 0.0)
    return factor[:, None] * normal - eye


def replaced_depth(dot_p: Array, dot_c: Array, depth_range: tuple[float, float]
                   ) -> tuple[Array, Array]:
    """DOT_PRODUCT_DEPTH_REPLACE_NV: "depth = dotP / dotC"; (depth, rejected): "If the new
    depth value is outside of the range of the near and far depth range values, the
    fragment is rejected" (so is a NaN or infinite quotient)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        depth = dot_p / dot_c
    low, high = min(depth_range), max(depth_range)
    inside = (depth >= low) & (depth <= high)
    return depth, ~inside
