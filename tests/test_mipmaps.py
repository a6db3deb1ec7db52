"""Signed (article) and naive (gluBuild2DMipmaps) mip chains of normal maps."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from bumpdemo.maps import mipmaps as mm
from bumpdemo.maps.heightfield import load_heightfield
from bumpdemo.maps.mipmaps import (
    float_mip_chain,
    mip_level_shapes,
    naive_mip_chain,
    signed_mip_chain,
)
from bumpdemo.maps.normalmap import decode_normals, normal_map

FLAT = [128, 128, 255, 255]


def reference_level(src: np.ndarray) -> np.ndarray:
    """The article's rule, one texel at a time in float64 (test only)."""
    h, w = src.shape[:2]
    fh, fw = (2 if h > 1 else 1), (2 if w > 1 else 1)
    out = np.zeros((h // fh, w // fw, 4), np.uint8)
    for i in range(h // fh):
        for j in range(w // fw):
            s = np.zeros(3)
            for di in range(fh):
                for dj in range(fw):
                    px = src[i * fh + di, j * fw + dj].astype(np.float64)
                    s += (px[:3] - 128) / 127 * (px[3] / 255)
            length = np.sqrt((s * s).sum())
            if length == 0:
                out[i, j] = (128, 128, 255, 0)
                continue
            n = s / length
            out[i, j, :3] = np.clip(np.floor(128 + 127 * n + 0.5), 1, 255)
            out[i, j, 3] = min(255, np.floor(255 * length / (fh * fw) + 0.5))
    return out


def random_map(shape, seed, mag=True):
    rng = np.random.default_rng(seed)
    rgba = rng.integers(1, 256, size=(*shape, 4), dtype=np.uint8)
    if not mag:
        rgba[..., 3] = 255
    return rgba


@pytest.mark.parametrize("shape", [(8, 8), (4, 16), (16, 2), (1, 8), (8, 1), (2, 2), (1, 1)])
def test_signed_chain_matches_the_per_texel_reference(shape, monkeypatch):
    monkeypatch.setattr(mm, "_BAND_TEXELS", 3)  # several bands even on tiny levels
    level0 = random_map(shape, seed=shape[0] * 31 + shape[1])
    chain = signed_mip_chain(level0)
    assert [lvl.shape[:2] for lvl in chain] == mip_level_shapes(*shape)
    assert np.array_equal(chain[0], level0) and chain[0] is not level0
    for above, below in zip(chain, chain[1:], strict=False):
        assert np.array_equal(below, reference_level(above))


def test_level_shapes_follow_opengl():
    assert mip_level_shapes(8, 2) == [(8, 2), (4, 1), (2, 1), (1, 1)]
    assert mip_level_shapes(1, 4) == [(1, 4), (1, 2), (1, 1)]
    assert len(mip_level_shapes(1024, 1024)) == 11


@pytest.mark.parametrize("shape", [(8, 8), (2, 16), (16, 1)])
def test_flat_map_stays_flat_with_full_magnitude(shape):
    chain = signed_mip_chain(np.broadcast_to(np.array(FLAT, np.uint8), (*shape, 4)).copy())
    assert all((lvl == FLAT).all() for lvl in chain)


def test_cancelling_normals_give_flat_normal_with_zero_magnitude():
    a, b = (128 + 90, 128, 128 + 90, 255), (128 - 90, 128, 128 - 90, 255)  # a = -b exactly
    square = np.array([[a, b], [b, a]], np.uint8)
    assert signed_mip_chain(square)[1].tolist() == [[[128, 128, 255, 0]]]
    row = np.array([[a, b]], np.uint8)  # non-square: two neighbours
    assert signed_mip_chain(row)[1].tolist() == [[[128, 128, 255, 0]]]
    # The zero texel then weighs nothing one level further down.
    quad = np.zeros((4, 4, 4), np.uint8)
    quad[:] = FLAT
    quad[:2, :2] = square.repeat(1, 0)
    level2 = signed_mip_chain(quad)[2]
    assert level2[0, 0, :3].tolist() == [128, 128, 255]
    assert level2[0, 0, 3] == round(255 * 3 / 4)


def test_magnitude_is_the_length_of_the_mean():
    # Four normals tilted ±θ about y average to (0, 0, cos θ): mag = 255·cos θ.
    theta = np.radians(40)
    nx, nz = np.sin(theta), np.cos(theta)
    p = [round(128 + 127 * nx), 128, round(128 + 127 * nz), 255]
    m = [round(128 - 127 * nx), 128, round(128 + 127 * nz), 255]
    lvl = signed_mip_chain(np.array([[p, m], [m, p]], np.uint8))[1][0, 0]
    assert lvl[:3].tolist() == [128, 128, 255]
    decoded_z = (p[2] - 128) / 127
    assert lvl[3] == round(255 * decoded_z)
    assert abs(lvl[3] - 255 * np.cos(theta)) < 1.5


def test_mag_zero_texels_do_not_count():
    tilted = [200, 128, 200, 0]  # weight 0
    lvl = signed_mip_chain(np.array([[tilted, FLAT], [FLAT, FLAT]], np.uint8))[1][0, 0]
    assert lvl.tolist() == [128, 128, 255, round(255 * 3 / 4)]


def test_signed_chain_follows_the_exact_float_average():
    h = load_heightfield("bricks")[:64, :64]
    m = normal_map(h, 4.0)
    signed = signed_mip_chain(m.rgba)
    exact = float_mip_chain(decode_normals(m.rgba))
    for k in range(1, len(signed)):
        got = decode_normals(signed[k]) * (signed[k][..., 3:4] / 255.0)
        assert np.abs(got - exact[k]).max() < 0.03, k
    assert np.allclose(float_mip_chain(m.vectors)[1], m.vectors.reshape(32, 2, 32, 2, 3)
                       .mean(axis=(1, 3)), atol=1e-6)


def test_naive_chain_is_the_glu_box_filter():
    level0 = random_map((4, 8), seed=5, mag=False)
    chain = naive_mip_chain(level0)
    x = level0.astype(int)
    expect = (x[0::2, 0::2] + x[0::2, 1::2] + x[1::2, 0::2] + x[1::2, 1::2] + 2) // 4
    assert np.array_equal(chain[1], expect)
    assert all((lvl[..., 3] == 255).all() for lvl in chain)  # alpha averaged, stays 255
    assert [lvl.shape[:2] for lvl in chain] == mip_level_shapes(4, 8)
    row = naive_mip_chain(np.array([[[10, 20, 30, 255], [11, 20, 31, 255]]], np.uint8))
    assert row[1].tolist() == [[[11, 20, 31, 255]]]  # (a + b + 1) // 2


def test_naive_chain_shortens_vectors_the_signed_chain_keeps_unit():
    # The article's point: box-averaged bytes are not unit vectors; ours are.
    m = normal_map(load_heightfield("rivets"), 4.0)
    naive = decode_normals(naive_mip_chain(m.rgba)[4])
    signed = decode_normals(signed_mip_chain(m.rgba)[4])
    assert np.linalg.norm(naive, axis=-1).min() < 0.98
    assert np.allclose(np.linalg.norm(signed, axis=-1), 1.0, atol=0.01)


def test_bad_inputs():
    with pytest.raises(ValueError, match="power-of-two"):
        signed_mip_chain(np.zeros((6, 8, 4), np.uint8))
    with pytest.raises(ValueError, match="uint8"):
        signed_mip_chain(np.zeros((8, 8, 4), np.float32))
    with pytest.raises(ValueError):
        signed_mip_chain(np.zeros((8, 8, 3), np.uint8))
    with pytest.raises(ValueError):
        naive_mip_chain(np.zeros((0, 8, 4), np.uint8))


pot = st.sampled_from([1, 2, 4, 8])


@settings(max_examples=30, deadline=None)
@given(data=st.data(), rows=pot, cols=pot)
def test_random_maps_never_give_nan_and_stay_unit(data, rows, cols):
    rgba = data.draw(hnp.arrays(np.uint8, (rows, cols, 4)))
    rgba[..., :3] = np.maximum(rgba[..., :3], 1)  # valid encodings are 1..255
    chain = signed_mip_chain(rgba)
    for lvl in chain[1:]:
        v = decode_normals(lvl)
        assert np.isfinite(v).all()
        assert (lvl[..., :3] >= 1).all()
        assert np.allclose(np.linalg.norm(v, axis=-1), 1.0, atol=np.sqrt(3) * 0.5 / 127 + 1e-6)
    for above, below in zip(chain, chain[1:], strict=False):
        assert np.abs(below.astype(int) - reference_level(above)).max() <= 1
