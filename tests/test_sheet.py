"""The comparison sheet: a grid of every technique, each captioned with its RMSE
against ``reference`` measured over the torus' pixels (checked against NumPy)."""

from __future__ import annotations

import numpy as np

from bumpdemo import Scene
from bumpdemo.cli.sheet import compose_sheet, sheet_tiles
from bumpdemo.techniques import TECHNIQUES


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
        # Independent coverage: pixels that differ from the cleared background.
        covered = (tile.image != background).any(-1) | (reference != background).any(-1)
        diff = reference[covered] - tile.image.astype(float)[covered]
        oracle = np.sqrt(np.mean(diff**2))
        assert abs(tile.rmse - oracle) <= 0.03 * oracle + 0.05, (tile.name, tile.rmse, oracle)
    assert by_name["dot3"].rmse < by_name["emboss"].rmse < by_name["wireframe"].rmse
    assert "profile geforce3" in by_name["dot3"].settings
    assert "emboss strength" in by_name["emboss"].settings

    sheet = compose_sheet(tiles)
    gap = 4  # tile 96 px: gap = max(4, 96 // 40)
    assert np.array_equal(sheet[gap:gap + 96, gap:gap + 96], tiles[0].image)
    assert sheet.shape[1] == 3 * 96 + 4 * gap  # three columns
