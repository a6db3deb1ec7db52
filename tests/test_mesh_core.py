"""The mesh as plain NumPy data (issue 36): its checks, its identity by content, its
normals, bounding sphere and edges, each against an independent computation."""

from __future__ import annotations

import numpy as np
import pytest

from bumpdemo.errors import BumpdemoError
from bumpdemo.meshes.mesh import Mesh, MeshError, vertex_normals, zero_area


def quad(**overrides: object) -> Mesh:
    arrays: dict[str, object] = dict(
        positions=np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], float),
        normals=np.tile([0.0, 0.0, 1.0], (4, 1)),
        uvs=np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float), tangents=None,
        indices=np.array([[0, 1, 2], [0, 2, 3]], np.int64))
    arrays.update(overrides)
    return Mesh(**arrays)  # type: ignore[arg-type]


def test_a_mesh_is_equal_and_hashed_by_content_not_name():
    a, b = quad(name="a.obj"), quad(name="b.obj")
    assert a == b and hash(a) == hash(b)
    moved = quad(positions=np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 1e-9]]))
    assert moved != a
    assert quad(digest="file-sha") == quad(digest="file-sha") != a


def test_arrays_are_read_only_once_in_a_mesh():
    m = quad()
    with pytest.raises(ValueError):
        m.positions[0, 0] = 5


@pytest.mark.parametrize("overrides, words", [
    (dict(positions=np.array([[0, 0, 0], [1, 0, 0], [1, np.nan, 0], [0, 1, 0]])), "NaN"),
    (dict(positions=np.array([[0, 0, 0], [1, 0, 0], [1, np.inf, 0], [0, 1, 0]])), "infinite"),
    (dict(indices=np.array([[0, 1, 4]], np.int64)), "outside the 4 vertices"),
    (dict(indices=np.array([[0, -1, 2]], np.int64)), "outside"),
    (dict(indices=np.array([[0, 1, 2]], np.int32)), "int64"),
    (dict(uvs=np.zeros((3, 2))), "uvs must be float64 of shape (4, 2)"),
    (dict(normals=np.zeros((4, 3), np.float32)), "normals must be float64"),
])
def test_bad_arrays_are_one_line_errors(overrides, words):
    with pytest.raises(MeshError) as info:
        quad(**overrides)
    assert words in str(info.value) and "\n" not in str(info.value)
    assert isinstance(info.value, BumpdemoError)


def test_vertex_normals_are_area_weighted_unit_vectors():
    # A roof: two slopes at right angles. Vertex 0 lies on one slope only; ridge vertex 2
    # touches one triangle of the near slope and two of the far one (equal areas).
    p = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 1], [1, 1, 1], [0, 2, 0], [1, 2, 0]], float)
    tri = np.array([[0, 1, 3], [0, 3, 2], [2, 3, 5], [2, 5, 4]], np.int64)
    n = vertex_normals(p, tri)
    s = 1 / np.sqrt(2)
    np.testing.assert_allclose(n[0], [0, -s, s], atol=1e-12)
    np.testing.assert_allclose(n[2], np.array([0, 1, 3]) / np.sqrt(10), atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(n, axis=1), 1)


def test_zero_area_triangles_are_found():
    p = np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0]], float)
    tri = np.array([[0, 1, 2], [0, 1, 3], [1, 1, 3]], np.int64)
    assert zero_area(p, tri).tolist() == [True, False, True]


def test_bounding_sphere_and_edges():
    centre, radius = quad().bounding_sphere()
    np.testing.assert_allclose(centre, [0.5, 0.5, 0])
    assert radius == pytest.approx(np.sqrt(0.5))
    assert quad().edges().tolist() == [[0, 1], [0, 2], [0, 3], [1, 2], [2, 3]]


def test_the_mesh_layer_imports_without_gl():
    import subprocess
    import sys
    code = ("import sys; sys.modules['moderngl'] = None; sys.modules['glfw'] = None\n"
            "import bumpdemo.meshes, bumpdemo.meshes.mikktspace, bumpdemo.meshes.limits\n"
            "print('ok')")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=60)
    assert proc.stdout.strip() == "ok", proc.stderr[-1000:]
