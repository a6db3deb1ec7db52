"""The torus and its analytic tangent frame (no GL)."""

from __future__ import annotations

import numpy as np
import pytest

import bumpdemo
from bumpdemo.geometry import torus

PARAMS = [
    (1.0, 0.4, 64, 32),
    (1.0, 1.0, 24, 16),  # horn torus
    (0.5, 1.5, 12, 9),  # spindle torus, r > R
    (3.0, 0.01, 3, 3),
    (0.0, 1.0, 7, 5),  # R = 0: a doubly covered sphere
    (1e3, 2.5, 40, 20),
]


@pytest.mark.parametrize(("R", "r", "rings", "sides"), PARAMS)
def test_frame_is_orthonormal_right_handed_and_analytic(R, r, rings, sides):
    m = torus(R, r, rings, sides)
    n, t, b = (x.astype(np.float64) for x in (m.normal, m.tangent, m.binormal))
    for v in (n, t, b):
        np.testing.assert_allclose(np.linalg.norm(v, axis=1), 1.0, atol=1e-6)
    for x, y in ((n, t), (n, b), (t, b)):
        np.testing.assert_allclose(np.sum(x * y, axis=1), 0.0, atol=1e-6)
    np.testing.assert_allclose(np.cross(t, b), n, atol=1e-6)  # right-handed, N = T × B
    # Independent check: T and B are the normalised finite differences of P along u, v.
    u = 2 * np.pi * m.texcoord[:, 0].astype(np.float64) / 3.0
    v = 2 * np.pi * m.texcoord[:, 1].astype(np.float64)
    h = 1e-6

    def p(uu, vv):
        ring = R + r * np.cos(vv)
        return np.stack([ring * np.cos(uu), ring * np.sin(uu), r * np.sin(vv)], axis=1)

    np.testing.assert_allclose(p(u, v), m.position, atol=1e-6 * max(1.0, R + r))
    dv = (p(u, v + h) - p(u, v - h)) / (2 * h)
    np.testing.assert_allclose(dv / np.linalg.norm(dv, axis=1, keepdims=True), b, atol=1e-5)
    # ∂P/∂u = (R + r·cos v)·T: T is ∂P/∂u divided by the signed ring radius (it flips
    # where that radius is negative, inside a spindle torus) and ∂P/∂u vanishes at a pinch.
    du = (p(u + h, v) - p(u - h, v)) / (2 * h) * np.sign(R + r * np.cos(v))[:, None]
    ok = np.abs(R + r * np.cos(v)) > 1e-3
    du_len = np.maximum(np.linalg.norm(du, axis=1, keepdims=True), 1e-300)
    np.testing.assert_allclose((du / du_len)[ok], t[ok], atol=1e-5)
    assert np.isfinite(m.interleaved()).all()


def test_tangent_follows_s_and_binormal_follows_t():
    m = torus(1.0, 0.4, 16, 8)
    # Along each triangle edge, dP ≈ T·ds·(2πR'/rep) + B·dt·...: check signs per triangle.
    a, b_, c = (m.indices[:, k] for k in range(3))
    tri_dp_s = m.position[b_] - m.position[a]
    ds = m.texcoord[b_, 0] - m.texcoord[a, 0]
    sel = ds > 0
    assert np.all(np.sum(tri_dp_s[sel] * m.tangent[a][sel], axis=1) > 0)
    dp_t = m.position[c] - m.position[a]
    dt = m.texcoord[c, 1] - m.texcoord[a, 1]
    sel = dt > 0
    assert np.all(np.sum(dp_t[sel] * m.binormal[a][sel], axis=1) > 0)


def test_seam_is_duplicated_and_texcoords_never_wrap_backwards():
    m = torus(1.0, 0.4, 10, 6, texture_repeat=(3.0, 1.0))
    assert len(m.position) == 11 * 7
    s, t = m.texcoord[:, 0], m.texcoord[:, 1]
    assert s.min() == 0 and s.max() == pytest.approx(3.0) and t.max() == pytest.approx(1.0)
    tri_s = s[m.indices]
    tri_t = t[m.indices]
    assert (tri_s.max(1) - tri_s.min(1)).max() <= 3.0 / 10 + 1e-6
    assert (tri_t.max(1) - tri_t.min(1)).max() <= 1.0 / 6 + 1e-6
    np.testing.assert_allclose(m.position[:7], m.position[-7:], atol=1e-6)  # seam copies


def test_triangles_face_outward():
    m = torus(1.0, 0.4, 16, 8)
    p = m.position.astype(np.float64)
    a, b, c = (p[m.indices[:, k]] for k in range(3))
    face_n = np.cross(b - a, c - a)
    assert np.all(np.sum(face_n * m.normal[m.indices[:, 0]], axis=1) > 0)


@pytest.mark.parametrize(
    "kwargs",
    [dict(minor_radius=0.0), dict(minor_radius=-1.0), dict(rings=2), dict(sides=1),
     dict(major_radius=float("nan")), dict(minor_radius=float("inf")), dict(rings=3.5),
     dict(major_radius=-1.0), dict(texture_repeat=(0.0, 1.0)), dict(sides=True)],
)
def test_invalid_parameters_raise_value_error(kwargs):
    with pytest.raises(ValueError, match="torus"):
        bumpdemo.torus(**kwargs)


def test_edges_cover_the_grid():
    m = torus(1.0, 0.4, 8, 4)
    assert m.edges().shape == (2 * 8 * 4, 2)


@pytest.mark.parametrize(("R", "r", "rings", "sides"), PARAMS[:3] + [(1.0, 0.4, 301, 157)])
def test_every_attribute_is_the_float64_formula_rounded_once(R, r, rings, sides):
    """The vertex arrays hold the analytic values computed in float64 and rounded to
    float32 once (written straight into the arrays, they must round as an ``astype`` of
    the float64 grid does), and the indices are the grid's two triangles per quad."""
    m = torus(R, r, rings, sides, texture_repeat=(3.0, -2.5))
    u, v = np.meshgrid(2 * np.pi * np.linspace(0, 1, rings + 1),
                       2 * np.pi * np.linspace(0, 1, sides + 1), indexing="ij")
    fu, fv = u / (2 * np.pi), v / (2 * np.pi)
    ring = R + r * np.cos(v)
    expected = {
        "position": (ring * np.cos(u), ring * np.sin(u), r * np.sin(v)),
        "tangent": (-np.sin(u), np.cos(u), np.zeros_like(u)),
        "binormal": (-np.sin(v) * np.cos(u), -np.sin(v) * np.sin(u), np.cos(v)),
        "normal": (np.cos(v) * np.cos(u), np.cos(v) * np.sin(u), np.sin(v)),
        "texcoord": (fu * 3.0, fv * -2.5),
    }
    for name, parts in expected.items():
        want = np.stack(parts, axis=-1).reshape(-1, len(parts)).astype(np.float32)
        got = getattr(m, name)
        assert got.dtype == np.float32 and got.flags.c_contiguous, name
        assert np.array_equal(got.view(np.uint32), want.view(np.uint32)), name  # -0.0 too
    quads = [(a, a + sides + 1, a + 1, a + 1, a + sides + 1, a + sides + 2)
             for i in range(rings) for a in range(i * (sides + 1), i * (sides + 1) + sides)]
    assert m.indices.dtype == np.uint32
    assert np.array_equal(m.indices, np.array(quads, np.uint32).reshape(-1, 3))
