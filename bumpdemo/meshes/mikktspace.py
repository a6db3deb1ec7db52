"""MikkTSpace tangents in vectorised NumPy, with the reference implementation's rules:
welding, angle-weighted corners grouped by vertex and orientation, splitting where the
groups differ, group-with-anything and degenerate triangles (docs/assets.md).

The sign w is +1 where the UV mapping preserves orientation, -1 where it is mirrored.
"""

from __future__ import annotations

import numpy as np

from .limits import MAX_MESH_MEMORY, TANGENT_TRIANGLE_BYTES
from .mesh import Mesh, MeshError, row_ids

#: The reference's "not zero": anything above the smallest normal float32.
FLT_MIN = float(np.finfo(np.float32).tiny)
#: The tangent space a corner gets when no group covers it (the reference's default).
DEFAULT_TANGENT = (1.0, 0.0, 0.0, -1.0)


def _normalised(v: np.ndarray) -> np.ndarray:
    """Rows scaled to unit length where any component is "not zero" (else unchanged)."""
    nonzero = (np.abs(v) > FLT_MIN).any(axis=-1, keepdims=True)
    length = np.linalg.norm(v, axis=-1, keepdims=True)
    return np.where(nonzero, v / np.where(nonzero, length, 1.0), v)


def _project(v: np.ndarray, n: np.ndarray) -> np.ndarray:
    """``v`` projected into the plane of unit ``n``, normalised (row-wise)."""
    return _normalised(v - (v * n).sum(axis=-1, keepdims=True) * n)


def _weld(p: np.ndarray, n: np.ndarray, uv: np.ndarray) -> np.ndarray:
    """One id per corner: equal exactly when position, normal and UV are equal."""
    return row_ids(np.concatenate([p, n, uv], axis=1))[0]


def _neighbours(w: np.ndarray) -> np.ndarray:
    """(G, 3): the triangle across edge i (corner i to i+1), or -1.

    An edge a→b pairs with an edge b→a of another triangle; where more than two
    triangles share an edge, the k-th a→b (in triangle order) pairs with the k-th b→a,
    as the reference's first-unassigned search does."""
    g = len(w)
    a, b = w.reshape(-1), np.roll(w, -1, axis=1).reshape(-1)
    face = np.repeat(np.arange(g), 3)
    if g == 0:
        return np.full((0, 3), -1, np.int64)
    span = int(w.max()) + 1
    inv = np.unique(np.concatenate([a * span + b, b * span + a]), return_inverse=True)[1]
    inv = inv.reshape(-1)
    fwd, rev = inv[:3 * g], inv[3 * g:]
    order = np.lexsort((face, fwd))
    sorted_keys = fwd[order]
    starts = np.searchsorted(sorted_keys, sorted_keys, side="left")
    rank = np.empty(3 * g, np.int64)
    rank[order] = np.arange(3 * g) - starts
    width = int(rank.max()) + 1
    combined = fwd.astype(np.int64) * width + rank
    corder = np.argsort(combined, kind="stable")
    wanted = rev.astype(np.int64) * width + rank
    at = np.clip(np.searchsorted(combined[corder], wanted), 0, 3 * g - 1)
    found = combined[corder][at] == wanted
    return np.where(found, face[corder][at], -1).reshape(g, 3)


def _components(pairs: np.ndarray, count: int) -> np.ndarray:
    """Connected components of ``count`` nodes joined by ``pairs`` (k, 2): each node's
    smallest member (label propagation with pointer jumping)."""
    label = np.arange(count)
    if len(pairs) == 0:
        return label
    u, v = pairs[:, 0], pairs[:, 1]
    while True:
        new = label.copy()
        np.minimum.at(new, u, label[v])
        np.minimum.at(new, v, label[u])
        while True:
            jumped = new[new]
            if np.array_equal(jumped, new):
                break
            new = jumped
        if np.array_equal(new, label):
            return label
        label = new


def _resolve_any(orient: np.ndarray, any_: np.ndarray, nb: np.ndarray) -> np.ndarray:
    """The orientation a group-with-anything triangle takes: that of the earliest healthy
    triangle bordering its connected patch of such triangles (the reference: "the first
    group to reach it decides"); its own where none borders it."""
    g = len(orient)
    if not any_.any():
        return orient
    f, e = np.nonzero(nb >= 0)
    other = nb[f, e]
    both = any_[f] & any_[other]
    patch = _components(np.stack([f[both], other[both]], 1), g)
    border = any_[f] & ~any_[other]
    first = np.full(g, g)
    np.minimum.at(first, patch[f[border]], other[border])
    source = first[patch]
    return np.where(any_ & (source < g), orient[np.minimum(source, g - 1)], orient)


def corner_tangents(positions: np.ndarray, normals: np.ndarray, uvs: np.ndarray,
                    indices: np.ndarray) -> np.ndarray:
    """(T, 3, 4): the MikkTSpace tangent (x, y, z, w) of every face corner."""
    t = len(indices)
    out = np.tile(np.array(DEFAULT_TANGENT), (t, 3, 1))
    if t == 0:
        return out
    corner = indices.reshape(-1)
    p, n, uv = positions[corner], normals[corner], uvs[corner]
    weld = _weld(p, n, uv).reshape(t, 3)
    pt = p.reshape(t, 3, 3)
    degenerate = ((pt[:, 0] == pt[:, 1]).all(1) | (pt[:, 0] == pt[:, 2]).all(1)
                  | (pt[:, 1] == pt[:, 2]).all(1))
    good = np.flatnonzero(~degenerate)
    g = len(good)
    if g == 0:
        return out
    w = weld[good]
    pg, ng, tg = pt[good], n.reshape(t, 3, 3)[good], uv.reshape(t, 3, 2)[good]

    # Per triangle: the first-order derivatives, their magnitudes, the flags.
    d1, d2 = pg[:, 1] - pg[:, 0], pg[:, 2] - pg[:, 0]
    t21, t31 = tg[:, 1] - tg[:, 0], tg[:, 2] - tg[:, 0]
    area = t21[:, 0] * t31[:, 1] - t21[:, 1] * t31[:, 0]
    os_ = t31[:, 1:2] * d1 - t21[:, 1:2] * d2
    ot = -t31[:, 0:1] * d1 + t21[:, 0:1] * d2
    orient = area > 0
    proper = np.abs(area) > FLT_MIN
    len_s, len_t = np.linalg.norm(os_, axis=1), np.linalg.norm(ot, axis=1)
    sign = np.where(orient, 1.0, -1.0)[:, None]
    vos = np.where((proper & (len_s > FLT_MIN))[:, None], sign * os_ / np.where(
        len_s > 0, len_s, 1.0)[:, None], 0.0)
    abs_area = np.where(proper, np.abs(area), 1.0)
    mag_s, mag_t = np.where(proper, len_s / abs_area, 0), np.where(proper, len_t / abs_area, 0)
    any_ = ~(proper & (mag_s > FLT_MIN) & (mag_t > FLT_MIN))

    nb = _neighbours(w)
    orient = _resolve_any(orient, any_, nb)

    # Groups: corners around one welded vertex, joined across the two edges that meet
    # there, where both triangles have the same orientation.
    pairs = []
    for i in range(3):
        for edge in (i, (i + 2) % 3):
            f = np.flatnonzero(nb[:, edge] >= 0)
            other = nb[f, edge]
            j = np.argmax(w[other] == w[f, i][:, None], axis=1)
            keep = orient[f] == orient[other]
            pairs.append(np.stack([3 * f[keep] + i, 3 * other[keep] + j[keep]], 1))
    label = _components(np.concatenate(pairs), 3 * g)

    # Each group's tangent: the angle-weighted sum of its healthy corners' projections.
    nc = ng.reshape(-1, 3)
    vos_c = _project(np.repeat(vos, 3, axis=0), nc)
    here = pg.reshape(-1, 3)
    prev = np.roll(pg, 1, axis=1).reshape(-1, 3) - here
    nxt = np.roll(pg, -1, axis=1).reshape(-1, 3) - here
    cos = np.clip((_project(prev, nc) * _project(nxt, nc)).sum(axis=1), -1.0, 1.0)
    weight = np.where(np.repeat(any_, 3), 0.0, np.arccos(cos))
    healthy = np.bincount(label, weights=np.repeat(~any_, 3).astype(float), minlength=3 * g)
    total = np.zeros((3 * g, 3))
    np.add.at(total, label, weight[:, None] * vos_c)
    tangent = _normalised(total)[label]
    covered = healthy[label] > 0
    corners = np.empty((3 * g, 4))
    corners[:, :3] = np.where(covered[:, None], tangent, DEFAULT_TANGENT[:3])
    corners[:, 3] = np.where(covered, np.where(np.repeat(orient, 3), 1.0, -1.0),
                             DEFAULT_TANGENT[3])
    out[good] = corners.reshape(g, 3, 4)

    # Degenerate triangles copy the space of the first healthy corner of their vertex.
    bad = np.flatnonzero(degenerate)
    if len(bad):
        flat = w.reshape(-1)
        keys, first = np.unique(flat, return_index=True)
        want = weld[bad].reshape(-1)
        at = np.clip(np.searchsorted(keys, want), 0, len(keys) - 1)
        hit = keys[at] == want
        copied = np.where(hit[:, None], corners[first[at]], DEFAULT_TANGENT)
        out[bad] = copied.reshape(len(bad), 3, 4)
    return out


def split_by_corner(mesh: Mesh, per_corner: np.ndarray, digest_suffix: str) -> Mesh:
    """``mesh`` with per-corner tangents (T, 3, 4): a vertex whose corners got different
    tangents is split into one vertex per tangent, the others are kept as they are."""
    t = mesh.triangle_count
    corner = mesh.indices.reshape(-1)
    key = np.concatenate([corner[:, None].astype(np.float64), per_corner.reshape(-1, 4)],
                         axis=1) + 0.0
    inverse, first = row_ids(key)
    source = corner[first]
    return Mesh(positions=mesh.positions[source], normals=mesh.normals[source],
                uvs=None if mesh.uvs is None else mesh.uvs[source],
                tangents=np.ascontiguousarray(key[first, 1:]),
                indices=inverse.reshape(t, 3).astype(np.int64), maps=mesh.maps,
                name=mesh.name, digest=mesh.digest + digest_suffix)


def with_mikktspace(mesh: Mesh, memory: int = MAX_MESH_MEMORY) -> Mesh:
    """``mesh`` with MikkTSpace tangents (vertices split where the tangent spaces of the
    corners differ); it needs UVs, and refuses a mesh whose working arrays would need
    more than ``memory`` bytes."""
    if mesh.uvs is None:
        raise MeshError(f"{mesh.name}: has no texture coordinates, so it has no tangents; "
                        "give a model with UVs for the techniques that need a tangent space")
    need = mesh.triangle_count * TANGENT_TRIANGLE_BYTES
    if need > memory:
        raise MeshError(f"{mesh.name}: making tangents for {mesh.triangle_count} triangles "
                        f"needs about {need >> 20} MiB, above the {memory >> 20} MiB limit; "
                        "give a model with its own TANGENT attribute, or a smaller one")
    tangents = corner_tangents(mesh.positions, mesh.normals, mesh.uvs, mesh.indices)
    return split_by_corner(mesh, tangents, "+mikktspace")
