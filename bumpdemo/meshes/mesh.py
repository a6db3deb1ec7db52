"""A mesh as plain NumPy data: positions, normals, UVs, tangents, triangles, and the maps
its material names; compared and hashed by the content it was read from, not its path.

UVs are in the project's texture convention: (0, 0) at the bottom-left of the image,
v up (GL row order). Tangents are (x, y, z, w) with glTF's handedness: the bitangent is
``w · cross(normal, tangent)`` and points toward the top of the texture image.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import BumpdemoError


class MeshError(BumpdemoError, ValueError):
    """A model file or mesh arrays that cannot be used (one line: what, and the fix)."""


@dataclass(frozen=True)
class EmbeddedImage:
    """An image stored inside a model (a data URI or a .glb buffer view), still encoded."""

    name: str  # how messages name it: "model.glb: image 2"
    data: bytes = field(repr=False)
    mime_type: str = ""


#: Where a map's pixels come from: a file beside the model, an embedded image, or an array.
MapSource = Path | EmbeddedImage | np.ndarray


@dataclass(frozen=True, eq=False)
class MaterialMaps:
    """The maps a model's material names (None where it names none).

    ``normal_scale`` is glTF's normalTexture.scale (1 for OBJ's ``norm``);
    ``height_scale`` is OBJ's ``bump -bm`` multiplier; ``texcoord`` the UV set the maps
    use (the one the mesh's ``uvs`` hold)."""

    base_color: MapSource | None = None
    normal: MapSource | None = None
    normal_scale: float = 1.0
    height: MapSource | None = None
    height_scale: float = 1.0
    texcoord: int = 0

    def names(self) -> dict[str, str]:
        """Which maps are set, each named (for notes and ``bumpdemo list``)."""
        out = {}
        for key in ("base_color", "normal", "height"):
            source = getattr(self, key)
            if source is not None:
                out[key] = (source.name if isinstance(source, EmbeddedImage) else
                            str(source) if isinstance(source, Path) else "array")
        return out


@dataclass(frozen=True, eq=False)
class Mesh:
    """Triangles with per-vertex attributes, all float64 but ``indices`` (int64).

    positions (V, 3), normals (V, 3) unit, uvs (V, 2) or None, tangents (V, 4) or None,
    indices (T, 3) counter-clockwise seen from the front. ``digest`` identifies the
    content (the file's bytes and every file it named, and how tangents were made):
    two meshes are equal, and hash alike, exactly when their digests are."""

    positions: np.ndarray
    normals: np.ndarray
    uvs: np.ndarray | None
    tangents: np.ndarray | None
    indices: np.ndarray
    maps: MaterialMaps = field(default_factory=MaterialMaps)
    name: str = "mesh"
    digest: str = ""

    def __post_init__(self) -> None:
        check_arrays(self.name, self.positions, self.normals, self.uvs, self.tangents,
                     self.indices)
        for a in (self.positions, self.normals, self.uvs, self.tangents, self.indices):
            if a is not None:
                a.flags.writeable = False
        if not self.digest:
            object.__setattr__(self, "digest", array_digest(
                self.positions, self.normals, self.uvs, self.tangents, self.indices))

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Mesh) and other.digest == self.digest

    def __hash__(self) -> int:
        return hash(("Mesh", self.digest))

    @property
    def vertex_count(self) -> int:
        return len(self.positions)

    @property
    def triangle_count(self) -> int:
        return len(self.indices)

    def bounding_sphere(self) -> tuple[np.ndarray, float]:
        """(centre, radius): the centre of the bounding box and the farthest vertex from
        it (what the camera frames); radius 1 for a mesh that is a single point."""
        used = self.positions[np.unique(self.indices)] if len(self.indices) else self.positions
        centre = (used.min(axis=0) + used.max(axis=0)) / 2
        radius = float(np.sqrt(((used - centre) ** 2).sum(axis=1).max()))
        return centre, radius if radius > 0 else 1.0

    def edges(self) -> np.ndarray:
        """The distinct triangle edges (k, 2), each once, for the wireframe view."""
        e = np.concatenate([self.indices[:, [0, 1]], self.indices[:, [1, 2]],
                            self.indices[:, [2, 0]]])
        e = np.sort(e, axis=1)
        return e[row_ids(e)[1]]


def array_digest(*arrays: np.ndarray | None) -> str:
    """A SHA-256 of the arrays' shapes, dtypes and bytes (None counts as absent)."""
    h = hashlib.sha256()
    for a in arrays:
        if a is None:
            h.update(b"none;")
        else:
            c = np.ascontiguousarray(a)
            h.update(f"{c.dtype.str}{c.shape};".encode())
            h.update(c.tobytes())
    return h.hexdigest()


def check_arrays(name: str, positions: np.ndarray, normals: np.ndarray,
                 uvs: np.ndarray | None, tangents: np.ndarray | None,
                 indices: np.ndarray) -> None:
    """Refuse arrays of the wrong shape or dtype, non-finite values, or indices out of range."""
    n = positions.shape[0] if positions.ndim == 2 else -1
    wanted = [("positions", positions, 3), ("normals", normals, 3), ("uvs", uvs, 2),
              ("tangents", tangents, 4)]
    for what, a, width in wanted:
        if a is None:
            continue
        if a.dtype != np.float64 or a.shape != (n, width):
            raise MeshError(f"{name}: {what} must be float64 of shape ({max(n, 0)}, {width}),"
                            f" not {a.dtype} {a.shape}")
        if not np.isfinite(a).all():
            raise MeshError(f"{name}: {what} hold NaN or infinite values; fix the model")
    if indices.dtype != np.int64 or indices.ndim != 2 or indices.shape[1] != 3:
        raise MeshError(f"{name}: indices must be int64 of shape (T, 3), not "
                        f"{indices.dtype} {indices.shape}")
    if indices.size and (indices.min() < 0 or indices.max() >= n):
        raise MeshError(f"{name}: an index is outside the {n} vertices; fix the model")


def face_normals(positions: np.ndarray, indices: np.ndarray) -> np.ndarray:
    """Each triangle's (unnormalised) normal: the cross product of two edges, so its
    length is twice the area (area-weighted when summed)."""
    p = positions[indices]
    return np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])


def vertex_normals(positions: np.ndarray, indices: np.ndarray) -> np.ndarray:
    """Area-weighted vertex normals (unit); a vertex of no proper triangle gets +z."""
    sums = np.zeros_like(positions)
    fn = face_normals(positions, indices)
    for k in range(3):
        np.add.at(sums, indices[:, k], fn)
    length = np.linalg.norm(sums, axis=1, keepdims=True)
    out = np.divide(sums, length, out=np.zeros_like(sums), where=length > 0)
    out[length[:, 0] == 0] = (0.0, 0.0, 1.0)
    return out


def zero_area(positions: np.ndarray, indices: np.ndarray) -> np.ndarray:
    """Which triangles have no area (a repeated corner, or three corners on a line)."""
    fn = face_normals(positions, indices)
    return ~(np.abs(fn) > 0).any(axis=1)


def row_ids(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(ids, first): one id per row of the 2-D ``a``, equal exactly for equal rows (``==``
    on each column, so -0.0 is 0.0), numbered in sorted row order; and the index of the
    first row (in sorted order) of each id. A lexsort: far faster than unique(axis=0)."""
    if len(a) == 0:
        return np.zeros(0, np.int64), np.zeros(0, np.int64)
    order = np.lexsort(a.T[::-1])
    ordered = a[order]
    change = np.empty(len(a), bool)
    change[0] = True
    change[1:] = (ordered[1:] != ordered[:-1]).any(axis=1)
    ids = np.empty(len(a), np.int64)
    ids[order] = np.cumsum(change) - 1
    return ids, order[change]


def unit_rows(a: np.ndarray) -> np.ndarray:
    """Rows scaled to unit length (zero rows stay zero)."""
    length = np.linalg.norm(a, axis=-1, keepdims=True)
    return np.divide(a, length, out=np.zeros_like(a), where=length > 0)


@dataclass
class Parts:
    """What a reader found, before the common checks make a :class:`Mesh` of it: arrays
    as in Mesh (the readers compute normals where the file has none), the maps, notes."""

    positions: np.ndarray
    normals: np.ndarray
    uvs: np.ndarray | None
    tangents: np.ndarray | None
    indices: np.ndarray
    maps: MaterialMaps
    notes: list[str]
