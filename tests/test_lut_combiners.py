"""``bumpdemo combiners lut.ts lut.rc`` draws lut's own picture: the technique's table.

The shipped scripts are lut's setup; the command binds the ``lut`` map (the table lut
binds) and, by lut.rc's option line, lut's self-shadowing ramp in the primary alpha.
What remains is minification: lut fetches units 0 and 3 trilinear (from the signed mip
chain), the generic pipeline at the base level, so brick edges far away differ.
"""

from __future__ import annotations

import numpy as np
from PIL import Image

from bumpdemo.gl.ts_sources import map_texture
from bumpdemo.maps.assets import asset_path
from bumpdemo.scene import Scene
from bumpdemo.techniques.lut.setup import lut_pipeline
from tests.helpers import bumpdemo_main

SIZE = 256


def _picture(tmp_path, capsys, *argv: object) -> np.ndarray:  # noqa: ANN001
    out = tmp_path / "picture.png"
    code, _, err = bumpdemo_main(capsys, *argv, "--size", f"{SIZE}x{SIZE}", "--out", out)
    assert code == 0, err
    return np.asarray(Image.open(out).convert("RGB")).astype(int)


def _combiners(tmp_path, capsys, *extra: str) -> np.ndarray:  # noqa: ANN001
    return _picture(tmp_path, capsys, "combiners", asset_path("combiners/lut.ts"),
                    asset_path("combiners/lut.rc"), *extra)


def test_the_lut_map_is_the_table_lut_binds():
    for scene in (Scene(), Scene(shininess=7.0, lut_size=64),
                  Scene(brdf="cook-torrance", roughness=0.25)):
        ours, luts = map_texture("lut", scene), lut_pipeline(scene).textures[2]
        assert ours.levels[0].shape == luts.levels[0].shape
        assert np.array_equal(ours.levels[0], luts.levels[0])
        assert (ours.min_filter, ours.mag_filter, ours.wrap_s, ours.wrap_t) == (
            luts.min_filter, luts.mag_filter, luts.wrap_s, luts.wrap_t)


def test_the_command_draws_luts_picture(tmp_path, capsys):
    lut = _picture(tmp_path, capsys, "shot", "-t", "lut")
    drawn = _combiners(tmp_path, capsys)
    # Per pixel the largest channel difference; measured at 256²: mean 1.87 levels,
    # 6.7 % of pixels over 8, 2.2 % over 24 (brick edges in the minified far half; the
    # channel mean falls from 1.35 at 256² to 0.38 at 512²).
    diff = np.abs(lut - drawn).max(axis=-1)
    assert diff.mean() < 2.2
    assert (diff > 8).mean() < 0.08
    # Without the ramp (alpha 1, as fixed-function lighting gives it) the grazing band
    # of the outer equator is brighter than lut's: a real difference, larger.
    plain = np.abs(lut - _combiners(tmp_path, capsys, "--primary-alpha", "one")).max(axis=-1)
    # (measured: mean 2.82, 3.7 % over 24)
    assert plain.mean() > diff.mean() + 0.6
    assert (plain > 24).mean() > 1.4 * (diff > 24).mean()
