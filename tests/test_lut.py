"""`lut` (lookup-table lighting) and reference's brdf mode, against independent answers.

* The tables: Blinn's cell means against a float64 quadrature, any exponent (10⁴ too);
  the two-variable Cook–Torrance equals the exact one wherever the view does mirror
  the light; the 8-bit table is the nearest k/255.
* The period setup: the shipped lut.ts + lut.rc read back as the technique's pipeline.
* GL against the NumPy twin: the pipeline on the torus, every unit's result and the
  combined colour within 1/255 (8-bit paths; the dot products within 10⁻³).
* The exact counterpart: reference_mode=brdf (Cook–Torrance) against the float64 caster
  on the pixels of a close view, mean ≤ 0.5 and p99 ≤ 2 levels, as tests/test_reference.py.
* lut's golden against its exact counterpart's: RMSE ≤ 6.5, mean ≤ 3 levels (256²).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from bumpdemo.maps import brdf_tables as bt
from bumpdemo.scene import Scene
from bumpdemo.techniques.lut.setup import COORDINATES, lut_combiners, lut_pipeline, lut_state
from tests.helpers import gl_color_levels, render_with_depth
from tests.torus_raycaster import compare, scene_formula, shade

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.parametrize("n", [0.0, 1.0, 32.0, 300.0, 1e4])
def test_blinn_cell_means_are_the_integral_over_each_cell(n):
    size = 64
    table = bt.lighting_table("blinn", size, n, 0.3)
    x = (np.arange(size) + 0.5) / size
    k = 4000  # midpoint rule per cell, in float64
    t = (np.arange(size * k) + 0.5) / (size * k)
    means = (t ** n).reshape(size, k).mean(axis=1)
    assert np.all(np.isfinite(table))
    np.testing.assert_allclose(table - x[None, :], np.repeat(means[:, None], size, 1),
                               rtol=1e-4, atol=1e-9)


def test_a_very_high_exponent_keeps_its_highlight_energy():
    """At n = 10⁴ a point sample at the last texel centre is 0.998^10⁴ ≈ 2e-9; the cell
    mean keeps the highlight's integral, (n + 1)⁻¹ per unit of N·H."""
    size, n = 256, 1e4
    spec = bt.lighting_table("blinn", size, n, 0.3)[:, 0] - 0.5 / size
    assert spec[-1] == pytest.approx(size / (n + 1) * (1 - (1 - 1 / size) ** (n + 1)))
    assert spec.sum() / size == pytest.approx(1 / (n + 1), rel=1e-6)


def test_two_variable_cook_torrance_is_exact_where_the_view_mirrors_the_light():
    rng = np.random.default_rng(3)
    theta_l = rng.uniform(0.05, 1.4, 500)
    phi = rng.uniform(0, 2 * np.pi, 500)
    L = np.stack([np.sin(theta_l) * np.cos(phi), np.sin(theta_l) * np.sin(phi),
                  np.cos(theta_l)], -1)
    N = np.array([0.0, 0.0, 1.0])
    V = 2 * (L @ N)[:, None] * N - L  # the mirror direction: N·V = N·L
    H = (L + V) / np.linalg.norm(L + V, axis=1, keepdims=True)
    nl, nv, nh, vh = L @ N, V @ N, H @ N, np.sum(V * H, 1)
    exact = bt.cook_torrance(nl, nv, nh, vh, 0.3)
    np.testing.assert_allclose(bt.table_specular("cook-torrance", nl, nh, 0, 0.3), exact,
                               rtol=1e-12)
    assert np.all(exact >= 0) and exact.max() > 1.0
    assert np.all(bt.cook_torrance(-nl, nv, nh, vh, 0.3) == 0)


def test_the_8bit_table_is_the_nearest_step_clamped():
    table = bt.lighting_table("cook-torrance", 32, 0, 0.2)
    q = bt.quantized_table(table)
    assert table.max() > 1.0 and q.max() == 1.0
    np.testing.assert_allclose(q * 255, np.round(q * 255), atol=1e-9)
    assert np.abs(q - np.clip(table, 0, 1)).max() <= 0.5 / 255 + 1e-12


def test_the_shipped_setup_is_the_technique_s_pipeline():
    from bumpdemo.readers import read_setup

    files = [ROOT / "assets" / "combiners" / name for name in ("lut.ts", "lut.rc")]
    read = read_setup([(str(f), f.read_text()) for f in files])
    scene = Scene()
    assert read.pipeline.texture_shaders.stages == lut_state().stages
    assert read.pipeline.combiners == lut_combiners(scene.ambient, (1.0, 1.0, 1.0))


def test_the_gl_pipeline_agrees_with_the_twin_on_the_torus(renderer):
    from bumpdemo.gl.context import make_current
    from bumpdemo.gl.ts_cases import EIGHT_BIT, compare_fragments
    from bumpdemo.techniques.combiner_setup import read_fragments

    make_current(renderer.ctx)  # another test's renderer may have been current since
    for scene in (Scene(), Scene(brdf="cook-torrance", lut_size=64, light=(0.0, 4.5, 0.6))):
        pipeline = lut_pipeline(scene)
        gl = read_fragments(renderer.ctx, renderer.resources, pipeline, COORDINATES, scene,
                            (96, 96))
        assert gl.texcoords.shape[0] > 0.2 * 96 * 96
        result = compare_fragments("lut", pipeline, gl, EIGHT_BIT)
        assert result.ok, result
        assert result.masked < 0.05 * gl.texcoords.shape[0], result
        assert np.abs(gl.units[:, 2]).max() > 0.5  # the table was read


@pytest.mark.parametrize("brdf", ["cook-torrance", "blinn"])
def test_reference_brdf_mode_matches_the_float64_caster(renderer, brdf):
    scene = Scene(camera_distance=2.0, reference_mode="brdf", brdf=brdf, roughness=0.25,
                  shininess=90.0)
    size = (128, 128)
    image, depth = render_with_depth(renderer, scene, "reference", size)
    picture = shade(scene, size, gl_color_levels(renderer, scene),
                    formula=scene_formula(scene))
    result = compare(image, depth < 1.0, picture)
    assert result.stray == 0
    magnified = result.interior & (picture.lod <= 0.0)
    assert magnified.mean() > 0.2
    mean, p99, _ = result.stats(magnified)
    assert mean <= 0.5 and p99 <= 2.0, (mean, p99)
    exact = render_with_depth(renderer, scene.replace(reference_mode="exact"), "reference",
                              size)[0]
    if brdf == "cook-torrance":  # not the article's formula
        assert np.abs(exact.astype(int) - image).max() > 40
    else:  # Blinn's exact BRDF is the article's formula: the exact mode's picture
        assert np.abs(exact.astype(int) - image).max() <= 1


@pytest.mark.parametrize(("name", "counterpart"), [
    ("lut", "reference"), ("lut_cook_torrance", "reference_brdf_cook_torrance")])
def test_lut_goldens_are_close_to_their_exact_counterparts(name, counterpart):
    from PIL import Image

    def load(n: str) -> np.ndarray:
        return np.asarray(Image.open(ROOT / "tests" / "golden" / f"{n}.png").convert("RGB"),
                          dtype=np.float64)

    a, b = load(name), load(counterpart)
    torus = (a != a[0, 0]).any(-1) & (b != b[0, 0]).any(-1)
    d = (a - b)[torus]
    assert torus.mean() > 0.2
    assert np.sqrt((d ** 2).mean()) <= 6.5 and np.abs(d).mean() <= 3.0


def test_lut_builds_only_its_own_maps(make_renderer):
    """No cube map, no environment, no 8-bit or float normal map of the scene cache: the
    mesh and colour texture, and its own three Texture records (normal map, table, colour)."""
    with make_renderer() as r:
        r.render(Scene(brdf="cook-torrance"), "lut", (32, 32))
        assert set(r.resources.filled()) == {"mesh", "color_texture"}
    names = [t.name if t is not None else None for t in lut_pipeline(Scene()).textures]
    assert names == ["normal-signed", None, "lut:blinn", "colour"]


def test_the_budget_chain_ends_at_lut_itself(renderer):
    """step:lut-table8 is lut's arithmetic without the combiners: the two pictures agree to
    a level (so the chain's last step, the register combiners, is measured, not assumed)."""
    from bumpdemo.report.stages import install

    install(renderer)
    for scene in (Scene(), Scene(brdf="cook-torrance", reference_mode="brdf")):
        a = renderer.render(scene, "step:lut-table8", (96, 96)).astype(int)
        b = renderer.render(scene, "lut", (96, 96)).astype(int)
        assert np.abs(a - b).max() <= 1 and b.std() > 10


def test_a_normal_map_file_replaces_the_height_fields_normals(tmp_path):
    """With ``normalmap``, unit 0 holds the file's normals (to the 8-bit steps), not the
    height field's."""
    from bumpdemo.maps.heightfield import load_heightfield
    from bumpdemo.maps.images import encode_png
    from bumpdemo.maps.normalmap import normal_map

    path = tmp_path / "rivets_n.png"
    vectors = normal_map(load_heightfield("rivets"), 4.0).vectors
    path.write_bytes(encode_png(normal_map(load_heightfield("rivets"), 4.0).rgb, flip=True))
    drawn = lut_pipeline(Scene(normalmap=path)).textures[0].levels[0]
    assert np.abs(drawn - vectors).max() <= 3 / 127
    bricks = lut_pipeline(Scene()).textures[0].levels[0]
    assert drawn.shape != bricks.shape or np.abs(drawn - bricks).max() > 0.5
