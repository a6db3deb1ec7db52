"""Dot3 normal maps: encoding, sign conventions, border rules, accuracy ranking."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from bumpdemo.maps import normalmap as nm
from bumpdemo.maps.normalmap import (
    DEFAULT_METHOD,
    METHODS,
    decode_normals,
    encode_normals,
    height_gradient,
    normal_map,
    normal_map_rgba,
    normal_vectors,
    with_magnitude,
)
from tests.helpers import sine_bumps

# --------------------------------------------------------------------------- encoding


def test_flat_normal_encodes_to_128_128_255_and_decodes_exactly():
    enc = encode_normals(np.array([0.0, 0.0, 1.0]))
    assert enc.tolist() == [128, 128, 255]
    assert decode_normals(enc).tolist() == [0.0, 0.0, 1.0]


def test_every_byte_round_trips():
    b = np.arange(1, 256, dtype=np.uint8)
    bytes3 = np.stack([b, b[::-1], np.roll(b, 7)], axis=-1)
    assert np.array_equal(encode_normals(decode_normals(bytes3)), bytes3)


def test_decode_of_encode_is_within_half_a_step():
    v = np.random.default_rng(3).normal(size=(5000, 3))
    v /= np.linalg.norm(v, axis=-1, keepdims=True)
    err = np.abs(decode_normals(encode_normals(v)) - v)
    assert err.max() <= 0.5 / 127 + 1e-6


def test_encoding_extremes_and_clipping():
    assert encode_normals(np.array([-1.0, 1.0, 0.0])).tolist() == [1, 255, 128]
    assert encode_normals(np.array([-3.0, 3.0, 0.0])).tolist() == [1, 255, 128]


def test_articles_decode_is_biased():
    # The article's x/127 − 1 does not invert 128 + 127·n: flat 128 is not 0.
    assert 128 / 127 - 1 == pytest.approx(0.007874, abs=1e-6)
    assert decode_normals(np.array([128, 128, 128], np.uint8)).tolist() == [0.0, 0.0, 0.0]


def test_with_magnitude_and_bad_shapes():
    rgba = with_magnitude(np.full((2, 3, 3), 128, np.uint8), 200)
    assert rgba.shape == (2, 3, 4) and (rgba[..., 3] == 200).all()
    with pytest.raises(ValueError):
        encode_normals(np.zeros((4, 2)))
    with pytest.raises(ValueError):
        decode_normals(np.zeros((4, 3), np.float32))


# ------------------------------------------------------------------ sign conventions


def test_flat_height_gives_flat_map():
    m = normal_map(np.full((8, 16), 0.3), scale=5.0)
    assert m.rgba.shape == (8, 16, 4) and m.rgba.dtype == np.uint8
    assert (m.rgba == [128, 128, 255, 255]).all()
    assert m.vectors.dtype == np.float32 and (m.vectors == [0, 0, 1]).all()
    assert m.rgb.shape == (8, 16, 3) and m.shape == (8, 16)


@pytest.mark.parametrize("method", METHODS)
def test_ramps_tilt_against_the_slope_exactly(method):
    # Height rising along +s (columns) tilts the normal toward -x; along +t toward -y.
    a, scale = 0.05, 4.0
    j = np.arange(16)
    along_s = np.tile(a * j, (8, 1))
    along_t = np.tile(a * np.arange(8)[:, None], (1, 16))
    expected = np.array([-scale * a, 0.0, 1.0])
    expected /= np.linalg.norm(expected)
    vs = normal_vectors(along_s, scale, wrap=False, method=method)
    vt = normal_vectors(along_t, scale, wrap=False, method=method)
    assert np.allclose(vs, expected, atol=1e-6)  # one-sided borders are exact on ramps
    assert np.allclose(vt, expected[[1, 0, 2]], atol=1e-6)


def test_scale_is_texel_widths_per_unit_height():
    # A ramp climbing 1/8 per texel (0 to 1 over 8 texels) with scale 8 leans at 45°.
    h = np.tile(np.arange(8) / 8, (4, 1))
    v = normal_vectors(h, 8.0, wrap=False)
    assert np.allclose(v[..., 0], -np.sqrt(0.5), atol=1e-6)
    assert np.allclose(v[..., 2], np.sqrt(0.5), atol=1e-6)


# ------------------------------------------------------------- reference (explicit loop)


def reference_gradient(h: np.ndarray, method: str, wrap: bool):
    """A per-texel loop written straight from the definitions (test only)."""
    rows, cols = h.shape

    def diff(get, i, n):
        if n == 1:
            return 0.0
        if method == "forward":
            if wrap:
                return get((i + 1) % n) - get(i)
            return get(i + 1) - get(i) if i + 1 < n else get(i) - get(i - 1)
        if wrap:
            return (get((i + 1) % n) - get((i - 1) % n)) / 2
        if i == 0:
            return get(1) - get(0)
        if i == n - 1:
            return get(n - 1) - get(n - 2)
        return (get(i + 1) - get(i - 1)) / 2

    def nb(i, n, d):
        return (i + d) % n if wrap else min(max(i + d, 0), n - 1)

    ds = np.zeros((rows, cols))
    dt = np.zeros((rows, cols))
    for i in range(rows):
        for j in range(cols):
            ds[i, j] = diff(lambda c, i=i: h[i, c], j, cols)
            dt[i, j] = diff(lambda r, j=j: h[r, j], i, rows)
    if method == "sobel":
        ds2, dt2 = ds.copy(), dt.copy()
        for i in range(rows):
            for j in range(cols):
                ds2[i, j] = (ds[nb(i, rows, -1), j] + 2 * ds[i, j] + ds[nb(i, rows, 1), j]) / 4
                dt2[i, j] = (dt[i, nb(j, cols, -1)] + 2 * dt[i, j] + dt[i, nb(j, cols, 1)]) / 4
        ds, dt = ds2, dt2
    return ds, dt


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("wrap", [True, False])
@pytest.mark.parametrize("shape", [(7, 9), (1, 5), (6, 1), (2, 2), (1, 1), (3, 2)])
def test_gradient_matches_the_explicit_loop(method, wrap, shape, monkeypatch):
    monkeypatch.setattr(nm, "_BAND_ELEMENTS", 8)  # many bands, even on tiny maps
    h = np.random.default_rng(sum(shape)).random(shape).astype(np.float32)
    ds, dt = height_gradient(h, method=method, wrap=wrap)
    rs, rt = reference_gradient(h.astype(np.float64), method, wrap)
    assert np.allclose(ds, rs, atol=1e-6) and np.allclose(dt, rt, atol=1e-6)


@pytest.mark.parametrize("method", METHODS)
def test_wrap_is_translation_invariant_across_bands(method):
    # 40 x 4096: the band is 16 rows, so rows wrap across several bands.
    h = np.random.default_rng(7).random((40, 4096)).astype(np.float32)
    base = normal_map(h, 3.0, method=method).rgba
    shifted = normal_map(np.roll(h, (5, -3), axis=(0, 1)), 3.0, method=method).rgba
    assert np.array_equal(np.roll(base, (5, -3), axis=(0, 1)), shifted)


# ------------------------------------------------------------------- accuracy ranking


def angular_errors(period: int, scale: float, size: int = 64) -> dict[str, float]:
    """Mean error (degrees) of each method on h = ½ + ½·sin(2πx/P)·sin(2πy/P)."""
    h, exact = sine_bumps(size, period, scale)
    out = {}
    for m in METHODS:
        v = normal_vectors(h, scale, method=m)
        out[m] = float(np.degrees(np.arccos(np.clip((v * exact).sum(-1), -1, 1))).mean())
    return out


@pytest.mark.parametrize("period, scale", [(8, 1.0), (16, 4.0), (32, 4.0), (64, 16.0)])
def test_central_differences_are_most_accurate_and_the_default(period, scale):
    err = angular_errors(period, scale)
    # Measured at P = 16, scale 4: central 0.58°, sobel 1.44°, forward 4.28° (mean).
    assert err["central"] < err["sobel"] < err["forward"], err
    assert DEFAULT_METHOD == min(err, key=err.get)


# ------------------------------------------------------------------ properties / API

heights = hnp.arrays(
    np.float32,
    hnp.array_shapes(min_dims=2, max_dims=2, min_side=1, max_side=12),
    elements=st.floats(0, 1, width=32),
)


@settings(max_examples=30, deadline=None)
@given(h=heights, scale=st.floats(0.01, 64), method=st.sampled_from(METHODS),
       wrap=st.booleans())
def test_random_fields_give_unit_normals_and_matching_bytes(h, scale, method, wrap):
    m = normal_map(h, scale, wrap=wrap, method=method)
    assert np.isfinite(m.vectors).all()
    assert np.allclose(np.linalg.norm(m.vectors, axis=-1), 1.0, atol=1e-5)
    assert (m.vectors[..., 2] > 0).all()
    assert np.array_equal(m.rgba, with_magnitude(encode_normals(m.vectors)))
    assert np.array_equal(normal_map_rgba(h, scale, wrap=wrap, method=method), m.rgba)


def test_bad_arguments():
    with pytest.raises(ValueError, match="unknown method"):
        normal_map(np.zeros((4, 4)), method="prewitt")
    with pytest.raises(ValueError, match="finite"):
        normal_map(np.zeros((4, 4)), scale=float("nan"))
    with pytest.raises(ValueError, match="2-D"):
        normal_map(np.zeros((4, 4, 1)))
    with pytest.raises(ValueError, match="2-D"):
        normal_map(np.zeros((0, 4)))
