"""The normalisation cube map: the article's per-pixel renormalisation of L and H.

The interpolated tangent-space vector reaches the pixel shortened; a cube map whose
every texel stores the encoded unit vector through its centre returns ``normalize(L)``
whatever L's length. Faces follow OpenGL's major-axis table (:func:`face_directions`),
in GL order +X, −X, +Y, −Y, +Z, −Z, rows in upload order. No GL here.
"""

from __future__ import annotations

import numpy as np

from .normalmap import decode_normals, encode_normals

_F32 = np.float32

#: Face indices in GL order.
POS_X, NEG_X, POS_Y, NEG_Y, POS_Z, NEG_Z = range(6)


def face_directions(size: int) -> np.ndarray:
    """float32 (6, size, size, 3): the (unnormalised) direction through every texel centre.

    OpenGL's major-axis table, direction through (s', t') ∈ (−1, 1) with
    ``s' = 2s − 1``, ``t' = 2t − 1``, ``s = (sc/|ma| + 1)/2``, ``t = (tc/|ma| + 1)/2``:

    ====  ======  ======  ====  ================
    face  sc      tc      ma    direction
    ====  ======  ======  ====  ================
    +X    −z      −y      x     (1, −t', −s')
    −X    z       −y      x     (−1, −t', s')
    +Y    x       z       y     (s', 1, t')
    −Y    x       −z      y     (s', −1, −t')
    +Z    x       −y      z     (s', −t', 1)
    −Z    −x      −y      z     (−s', −t', −1)
    ====  ======  ======  ====  ================

    Arrays are (6, size, size, channels), faces in the order moderngl's
    ``texture_cube`` takes; texel (row i, column j) has its centre at
    s = (j + ½)/size, t = (i + ½)/size.
    """
    if int(size) != size or size < 1:
        raise ValueError(f"cube map size must be a positive integer, got {size!r}")
    size = int(size)
    c = ((np.arange(size, dtype=np.float64) + 0.5) * (2.0 / size) - 1.0).astype(_F32)
    tp, sp = np.meshgrid(c, c, indexing="ij")  # tp varies along rows, sp along columns
    one = np.ones_like(sp)
    faces = (
        (one, -tp, -sp),  # +X
        (-one, -tp, sp),  # -X
        (sp, one, tp),  # +Y
        (sp, -one, -tp),  # -Y
        (sp, -tp, one),  # +Z
        (-sp, -tp, -one),  # -Z
    )
    return np.stack([np.stack(f, axis=-1) for f in faces])


def normalization_cubemap(size: int = 64) -> np.ndarray:
    """uint8 (6, size, size, 3): each texel the encoded unit vector through its centre.

    Sizes of 32 to 128 per face were common in 2001; the largest angular error of a
    NEAREST lookup is about √2/size rad (half a texel diagonal at a face centre) plus
    the 8-bit quantisation (≤ √3/254 rad), and linear filtering roughly halves the first.
    """
    d = face_directions(size)
    inv = d[..., 0] * d[..., 0]
    inv += d[..., 1] * d[..., 1]
    inv += d[..., 2] * d[..., 2]
    np.sqrt(inv, out=inv)
    np.divide(1.0, inv, out=inv)
    d *= inv[..., None]
    return encode_normals(d)


def cube_face_coords(v: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """OpenGL's face selection: (face, s, t) for direction(s) ``v`` of shape (..., 3).

    The face is that of the largest-magnitude component, its sign choosing + or −.
    Ties (edges and corners of the cube), which the GL spec leaves to the
    implementation, are broken like Mesa's llvmpipe, the rasteriser bumpdemo's
    reference images come from: **Z before Y before X**, i.e. Z when ``|z| ≥ |x|`` and
    ``|z| ≥ |y|``, else Y when ``|y| ≥ |x|``, else X. This was measured, not guessed:
    tests/test_cubemap.py renders every edge and corner direction through llvmpipe
    (AMD's ``v_cubeid`` instruction documents the same order). On a tie both faces'
    edge texels hold nearly the same vector, so another driver's choice moves the
    result by about one texel at most.

    The zero vector has no direction; GL divides by zero and the texel is undefined.
    Here it is face +Z (the tie rule, whatever the signs of the zeros) with
    s = t = ½, so it looks up the texel at the middle of +Z, ≈ (0, 0, 1): in tangent
    space "straight out of the surface". ``s, t = sc·(½/|ma|) + ½``, the same float32
    operations as llvmpipe, so texel boundaries agree with it.
    Raises ``ValueError`` for non-finite input.
    """
    v = np.asarray(v, dtype=_F32)
    if v.shape[-1:] != (3,):
        raise ValueError(f"cube_face_coords needs (..., 3) vectors, got shape {v.shape}")
    if not np.all(np.isfinite(v)):
        raise ValueError("cube_face_coords needs finite vectors (got NaN or infinity)")
    x, y, z = v[..., 0], v[..., 1], v[..., 2]
    ax, ay, az = np.abs(x), np.abs(y), np.abs(z)
    use_z = (az >= ax) & (az >= ay)
    use_y = ~use_z & (ay >= ax)
    ma = np.where(use_z, z, np.where(use_y, y, x))
    pos = ma >= 0  # −0.0 counts as positive; only the zero vector has a zero major axis
    face = np.where(use_z, POS_Z, np.where(use_y, POS_Y, POS_X)) + (~pos).astype(np.int64)
    # sc, tc from the spec's major-axis table (face_directions' docstring).
    sc = np.select(
        [face == POS_X, face == NEG_X, face == POS_Y, face == NEG_Y, face == POS_Z],
        [-z, z, x, x, x],
        default=-x,
    )
    tc = np.select([use_y & pos, use_y & ~pos], [z, -z], default=-y)
    ama = np.abs(ma)
    zero = ama == 0
    half_inv = np.divide(_F32(0.5), ama, out=np.zeros_like(ama), where=~zero)
    s = sc * half_inv + _F32(0.5)
    t = tc * half_inv + _F32(0.5)
    return face.astype(np.int64), s.astype(_F32), t.astype(_F32)


def cube_texel_indices(
    v: np.ndarray, size: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(face, row, column) of the texel a NEAREST, clamp-to-edge lookup of ``v`` reads."""
    face, s, t = cube_face_coords(v)
    col = np.clip(np.floor(s * _F32(size)), 0, size - 1).astype(np.int64)
    row = np.clip(np.floor(t * _F32(size)), 0, size - 1).astype(np.int64)
    return face, row, col


def cube_lookup_nearest(cubemap: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Decoded float32 (..., 3) vectors a NEAREST lookup of ``v`` returns from ``cubemap``
    (uint8 (6, size, size, 3|4), e.g. from :func:`normalization_cubemap`)."""
    cube = np.asarray(cubemap)
    if cube.ndim != 4 or cube.shape[0] != 6 or cube.shape[1] != cube.shape[2]:
        raise ValueError(f"cubemap must be (6, size, size, channels), got shape {cube.shape}")
    face, row, col = cube_texel_indices(v, cube.shape[1])
    return decode_normals(cube[face, row, col])
