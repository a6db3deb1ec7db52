"""Texture sampling in NumPy, vectorised over fragments: wrap modes, NEAREST and LINEAR
within a level, GL's level-of-detail rules across mip levels, border values, the cube-map
face table; float64 throughout. Each rule cites GL 1.2.1 / ARB_texture_cube_map /
NV_texture_rectangle in docs/texture-shaders.md, "Sampling".
"""

from __future__ import annotations

import itertools

import numpy as np

from .texture import Filter, Target, Texture, Wrap

Array = np.ndarray
_LIMIT = float(2 ** 40)  # coordinates beyond this (or not finite) are undefined in GL


def _finite(x: Array) -> Array:
    """Non-finite coordinates (q = 0, …) read coordinate 0; huge ones are bounded so that
    texel indices stay integers (GL leaves both undefined)."""
    return np.clip(np.where(np.isfinite(x), x, 0.0), -_LIMIT, _LIMIT)


def _axis(s: Array, size: int, wrap: Wrap, linear: bool) -> list[tuple[Array, Array, Array]]:
    """One axis's taps: (texel index, weight, inside the image?) for normalised ``s``.

    GL's wrap modes clamp the coordinate first (CLAMP to [0,1], CLAMP_TO_EDGE to
    [1/2N, 1-1/2N], CLAMP_TO_BORDER to [-1/2N, 1+1/2N], MIRRORED_REPEAT mirrors then
    clamps to the edge); REPEAT takes indices modulo N; an index outside [0, N-1] reads
    the border values (only CLAMP and CLAMP_TO_BORDER get there)."""
    n = float(size)
    if wrap is Wrap.MIRRORED_REPEAT:
        whole = np.floor(s)
        frac = s - whole
        s = np.where(np.mod(whole, 2.0) == 0.0, frac, 1.0 - frac)
    if wrap is Wrap.CLAMP:
        s = np.clip(s, 0.0, 1.0)
    elif wrap in (Wrap.CLAMP_TO_EDGE, Wrap.MIRRORED_REPEAT):
        s = np.clip(s, 0.5 / n, 1.0 - 0.5 / n)
    elif wrap is Wrap.CLAMP_TO_BORDER:
        s = np.clip(s, -0.5 / n, 1.0 + 0.5 / n)
    u = s * n
    if linear:
        a = u - 0.5
        i0 = np.floor(a)
        frac = a - i0
        taps = [(i0, 1.0 - frac), (i0 + 1.0, frac)]
    else:
        i = np.floor(u)
        if wrap is Wrap.CLAMP:  # s = 1 exactly: "i = N - 1"
            i = np.minimum(i, n - 1.0)
        taps = [(i, np.ones_like(u))]
    out = []
    for index, weight in taps:
        index = index.astype(np.int64)
        if wrap is Wrap.REPEAT:
            index = np.mod(index, size)
        elif wrap in (Wrap.CLAMP_TO_EDGE, Wrap.MIRRORED_REPEAT):
            index = np.clip(index, 0, size - 1)  # the second LINEAR tap at the last texel
        inside = (index >= 0) & (index < size)
        out.append((np.clip(index, 0, size - 1), weight, inside))
    return out


def filter_level(texture: Texture, level: Array, coords: Array, linear: bool,
                 face: Array | None = None) -> Array:
    """(N, components): ``level`` sampled at normalised ``coords`` (N, d) = (s[, t[, r]]),
    NEAREST or LINEAR (the weighted sum of the 2^d surrounding texels, GL's (1-α)(1-β)…
    weights); ``face`` picks each fragment's cube face."""
    spatial = level.shape[1:-1] if face is not None else level.shape[:-1]
    sizes = tuple(reversed(spatial))  # (width[, height[, depth]])
    wraps = (texture.wrap_s, texture.wrap_t, texture.wrap_r)
    taps = [_axis(coords[:, a], sizes[a], wraps[a], linear)  # type: ignore[arg-type]
            for a in range(len(sizes))]
    border = texture.border
    flat_level = level.reshape(-1, level.shape[-1])
    strides = np.cumprod((1, *level.shape[-2:0:-1]))  # texels per step along s, t, r, face
    base = np.zeros(coords.shape[0], dtype=np.int64)
    if face is not None:
        base = face.astype(np.int64) * int(strides[len(sizes)])
    out = np.zeros((coords.shape[0], level.shape[-1]))
    for combo in itertools.product(*taps):
        weight = np.ones(coords.shape[0])
        inside = np.ones(coords.shape[0], dtype=bool)
        flat = base.copy()
        for axis, (i, w, ok) in enumerate(combo):
            weight = weight * w
            inside &= ok
            flat += i * int(strides[axis])
        texels = np.take(flat_level, flat, axis=0)
        if not inside.all():
            texels = np.where(inside[:, None], texels, border)
        out += weight[:, None] * texels
    return out


def _magnification_limit(texture: Texture) -> float:
    """GL's c: "If the magnification filter is given by LINEAR and the minification filter
    is given by NEAREST_MIPMAP_NEAREST or NEAREST_MIPMAP_LINEAR, then c = 0.5"; else 0."""
    if texture.mag_filter is Filter.LINEAR and texture.min_filter in (
            Filter.NEAREST_MIPMAP_NEAREST, Filter.NEAREST_MIPMAP_LINEAR):
        return 0.5
    return 0.0


def _levels(texture: Texture, coords: Array, lod: Array,
            face: Array | None) -> Array:
    """GL 1.2.1 section 3.8.5/3.8.6: λ <= c magnifies (level 0, the mag filter); else the
    min filter, from level 0 or, for the mipmap modes, level d = ceil(λ + 1/2) - 1
    (MIPMAP_NEAREST) or levels floor(λ) and floor(λ) + 1 weighted by frac(λ)
    (MIPMAP_LINEAR), both clamped to the last level q."""
    n = coords.shape[0]
    out = np.zeros((n, texture.levels[0].shape[-1]))
    magnified = lod <= _magnification_limit(texture)
    minified = ~magnified
    mn = texture.min_filter

    def put(mask: Array, level: int, linear: bool, weight: Array | float = 1.0) -> None:
        if mask.all():  # the common case (one λ for all): no copies
            w = weight[:, None] if isinstance(weight, np.ndarray) else weight
            out[...] += w * filter_level(texture, texture.levels[level], coords, linear, face)
        elif mask.any():
            f = None if face is None else face[mask]
            w = weight[mask][:, None] if isinstance(weight, np.ndarray) else weight
            out[mask] += w * filter_level(texture, texture.levels[level], coords[mask],
                                          linear, f)

    put(magnified, 0, texture.mag_filter is Filter.LINEAR)
    if not minified.any():
        return out
    if not mn.mipmapped:
        put(minified, 0, mn.linear_within_level)
        return out
    q = len(texture.levels) - 1
    if not mn.linear_between_levels:
        d = np.where(lod > 0.5, np.ceil(lod + 0.5) - 1.0, 0.0)
        d = np.clip(d, 0, q).astype(np.int64)
        for level in np.unique(d[minified]):
            put(minified & (d == level), int(level), mn.linear_within_level)
        return out
    d1 = np.clip(np.floor(lod), 0, q).astype(np.int64)
    d2 = np.minimum(d1 + 1, q)
    frac = np.where(lod >= q, 0.0, lod - np.floor(lod))
    for level in np.unique(d1[minified]):
        mask = minified & (d1 == level)
        put(mask, int(level), mn.linear_within_level, 1.0 - frac)
        put(mask, int(d2[mask][0]), mn.linear_within_level, frac)
    return out


def cube_face(direction: Array) -> tuple[Array, Array]:
    """ARB_texture_cube_map's major-axis table: (face index 0-5 in +X,-X,+Y,-Y,+Z,-Z order,
    (s, t) on it). Ties (equal magnitudes) go to x, then y, then z, a deterministic rule
    as the spec asks; the zero vector reads +X's centre (undefined in GL)."""
    rx, ry, rz = (_finite(direction[:, k]) for k in range(3))
    ax, ay, az = np.abs(rx), np.abs(ry), np.abs(rz)
    major = np.where((ax >= ay) & (ax >= az), 0, np.where(ay >= az, 1, 2))
    negative = np.choose(major, (rx, ry, rz)) < 0
    face = 2 * major + negative
    #        +X   -X   +Y   -Y   +Z   -Z
    sc = np.choose(face, (-rz, rz, rx, rx, rx, -rx))
    tc = np.choose(face, (-ry, -ry, rz, -rz, -ry, -ry))
    ma = np.abs(np.choose(major, (rx, ry, rz)))
    safe = np.where(ma > 0, ma, 1.0)
    s = np.where(ma > 0, (sc / safe + 1.0) / 2.0, 0.5)
    t = np.where(ma > 0, (tc / safe + 1.0) / 2.0, 0.5)
    return face, np.stack([s, t], axis=1)


def sample(texture: Texture, coords: Array, lod: float | Array | None = None) -> Array:
    """(N, components): ``texture``'s stored components at ``coords`` (N, d): (s,) for 1D,
    (s, t) for 2D, (s, t) in texels for a rectangle, (s, t, r) for 3D, a direction
    (rx, ry, rz) for a cube map. ``lod`` is λ per fragment (None: 0, the base level with
    the magnification filter; what the twin uses for dependent reads)."""
    coords = _finite(np.asarray(coords, dtype=np.float64))
    n = coords.shape[0]
    lam = np.zeros(n) if lod is None else np.broadcast_to(np.asarray(lod, np.float64), (n,))
    face = None
    if texture.target is Target.TEXTURE_CUBE_MAP:
        face, coords = cube_face(coords)
    elif texture.target is Target.TEXTURE_RECTANGLE:
        # NV_texture_rectangle: coordinates are in texels, [0,w]x[0,h].
        coords = coords / np.asarray(texture.size, dtype=np.float64)
    return _levels(texture, coords, lam, face)


def texel_edge_distance(texture: Texture, coords: Array) -> Array:
    """(N,) how far (in texels of level 0, the smallest over the axes) each lookup lies
    from where its filter jumps: a texel boundary for NEAREST, a texel centre for LINEAR
    (where the pair of texels changes). For comparing against a GPU away from edges; for
    a cube map the coordinates are directions and the face's (s, t) is measured."""
    coords = _finite(np.asarray(coords, dtype=np.float64))
    if texture.target is Target.TEXTURE_CUBE_MAP:
        _, coords = cube_face(coords)
    elif texture.target is Target.TEXTURE_RECTANGLE:
        coords = coords / np.asarray(texture.size, dtype=np.float64)
    u = coords * np.asarray(texture.size[:coords.shape[1]], dtype=np.float64)
    if texture.mag_filter is Filter.LINEAR:
        u = u - 0.5
    return np.min(np.abs(u - np.round(u)), axis=1)


def cube_edge_distance(direction: Array) -> Array:
    """(N,) 1 - max(|sc|, |tc|)/|ma|: 0 on a cube-face edge, 1 at a face's centre."""
    _, st = cube_face(np.asarray(direction, dtype=np.float64))
    return 1.0 - np.max(np.abs(2.0 * st - 1.0), axis=1)
