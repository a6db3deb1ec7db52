"""Emboss bump / inverted bump textures and what the three passes make of them."""

from __future__ import annotations

import numpy as np
import pytest

from bumpdemo.maps.emboss import emboss_maps


def passes(bump: np.ndarray, inverted: np.ndarray, lit: float) -> np.ndarray:
    """The framebuffer after the article's passes, in 8-bit steps (as blending does)."""
    after2 = np.minimum(bump.astype(int) + inverted.astype(int), 255) / 255  # ONE, ONE
    return np.minimum(2 * lit * after2, 1.0)  # DST_COLOR, SRC_COLOR = 2·src·dst


def test_bytes_and_complement():
    h = np.array([[0.0, 0.25, 0.5, 1.0]])
    bump, inv = emboss_maps(h)
    assert bump.dtype == np.uint8 and bump.shape == h.shape
    assert bump.tolist() == [[0, 32, 64, 128]]  # round(255·H/2), half up
    assert (bump.astype(int) + inv == 128).all()  # no ±1 ripple on flat areas
    full_b, full_i = emboss_maps(h, half_intensity=False)
    assert full_b.tolist() == [[0, 64, 128, 255]]
    assert (full_b.astype(int) + full_i == 255).all()


def test_gl_row_order_is_kept():
    h = np.zeros((4, 2))
    h[0] = 1.0
    bump, _ = emboss_maps(h)
    assert bump[0].tolist() == [128, 128] and bump[1:].max() == 0


def test_half_intensity_gives_lit_times_one_plus_slope():
    rng = np.random.default_rng(4)
    h0, h1 = rng.random(2000), rng.random(2000)
    lit = 0.45
    b0, _ = emboss_maps(h0[None, :])
    _, i1 = emboss_maps(h1[None, :])
    got = passes(b0, i1, lit)[0]
    want = np.minimum(lit * (1 + h0 - h1), 1.0)
    assert np.abs(got - want).max() <= 2 / 255 + 1e-9


def test_full_intensity_clamps_slopes_facing_the_light():
    # Without halving, pass 2's sum H0 + (1 − H1) saturates whenever H0 > H1: slopes of
    # 0.6 and 0.3 toward the light end up the same — the reason for half intensity.
    h0, h1 = np.array([[0.8, 0.5]]), np.array([[0.2, 0.2]])
    b0, _ = emboss_maps(h0, half_intensity=False)
    _, i1 = emboss_maps(h1, half_intensity=False)
    full = np.minimum(b0.astype(int) + i1, 255)
    assert full[0, 0] == full[0, 1] == 255
    b0, _ = emboss_maps(h0)
    _, i1 = emboss_maps(h1)
    half = passes(b0, i1, 0.45)[0]
    assert half == pytest.approx([0.45 * 1.6, 0.45 * 1.3], abs=2 / 255)


def test_bad_input():
    with pytest.raises(ValueError):
        emboss_maps(np.zeros((2, 2), np.uint8))
    with pytest.raises(ValueError):
        emboss_maps(np.zeros((2, 2, 1)))
    with pytest.raises(ValueError):
        emboss_maps(np.array([[np.nan]]))
