"""The comparison sheet: a grid of every technique, each captioned with its RMSE
against ``reference`` measured over the torus' pixels (checked against NumPy); the
``--diff`` sheet's figures inside the silhouette and on it, against NumPy too."""

from __future__ import annotations

import re

import numpy as np
import pytest

from bumpdemo import Scene
from bumpdemo.cli.sheet import compose_sheet, diff_tiles, sheet_tiles
from bumpdemo.techniques import TECHNIQUES, counterpart_scene


def test_sheet_tiles_measure_rmse_against_the_reference(renderer):
    size = (96, 96)
    tiles = sheet_tiles(renderer, Scene(), size)
    assert [t.name for t in tiles] == list(TECHNIQUES)
    by_name = {t.name: t for t in tiles}
    reference = renderer.render(Scene(), "reference", size).astype(float)
    background = reference[0, 0]
    for tile in tiles:
        if tile.name == "reference":
            assert tile.rmse is None
            continue
        # Against the technique's own exact answer (reflect's: the mirror).
        exact = renderer.render(counterpart_scene(Scene(), tile.name), "reference",
                                size).astype(float)
        # Independent coverage: pixels that differ from the cleared background.
        covered = (tile.image != background).any(-1) | (exact != background).any(-1)
        diff = exact[covered] - tile.image.astype(float)[covered]
        oracle = np.sqrt(np.mean(diff**2))
        assert abs(tile.rmse - oracle) <= 0.03 * oracle + 0.05, (tile.name, tile.rmse, oracle)
    assert by_name["dot3"].rmse < by_name["emboss"].rmse < by_name["wireframe"].rmse
    assert "profile geforce3" in by_name["dot3"].settings
    assert "emboss strength" in by_name["emboss"].settings

    sheet = compose_sheet(tiles)
    gap = 4  # tile 96 px: gap = max(4, 96 // 40)
    assert np.array_equal(sheet[gap:gap + 96, gap:gap + 96], tiles[0].image)
    assert sheet.shape[1] == 3 * 96 + 4 * gap  # three columns


def _near_outline(a: np.ndarray, b: np.ndarray, band: int = 2) -> np.ndarray:
    """Covered pixels with a pixel not covered by both within ``band`` (brute force)."""
    both, out = a & b, np.zeros_like(a)
    for y, x in zip(*np.nonzero(a | b), strict=True):
        out[y, x] = not both[max(0, y - band):y + band + 1, max(0, x - band):x + band + 1].all()
    return out


def test_diff_sheet_gives_the_inside_and_the_silhouette_apart(renderer):
    """Each heat map's second score line holds the figures inside the silhouette and on
    it, as NumPy finds them on the same frames; the silhouette's max is not everyone's
    inside max (the issue: four techniques all "max 105", from outline pixels)."""
    size = (96, 96)
    tiles = {t.name: t for t in diff_tiles(renderer, Scene(), "reference", size)}
    reference = renderer.render(Scene(), "reference", size)
    covered = renderer.target.read_coverage()
    insides = []
    for name in ("dot3", "perpixel", "emboss"):
        image = renderer.render(Scene(), name, size)
        drawn = renderer.target.read_coverage()
        edge = _near_outline(covered, drawn)
        inside = (covered | drawn) & ~edge
        diff = np.abs(reference.astype(float) - image.astype(float))
        first, second = tiles[name].score.split("\n")
        got = [float(v) for v in re.findall(r"RMSE ([\d.]+), max (\d+)", second)[0]]
        want = (np.sqrt(np.mean(diff[inside] ** 2)), diff[inside].max())
        assert got == pytest.approx(want, abs=0.006), (name, second)
        sil = [float(v) for v in re.findall(r"RMSE ([\d.]+), max (\d+)", second)[1]]
        assert sil == pytest.approx((np.sqrt(np.mean(diff[edge] ** 2)), diff[edge].max()),
                                    abs=0.006)
        overall = int(re.search(r"max (\d+)", first).group(1))
        assert overall == max(got[1], sil[1])
        insides.append(got[1] < overall)
    assert any(insides)
