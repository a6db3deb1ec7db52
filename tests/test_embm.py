"""`embm` (offset bump mapping) and its exact counterpart, the reference's offset mode.

* Maps: ``bump·slope·(ds, dt)`` is the normal map's tangent-plane tilt (x/z, y/z) of the
  same bump scale (float32 rounding); the sphere map's texel centres give back their
  own (s, t) through GL_SPHERE_MAP's formula.
* The pipeline's texture shaders and combiners: the NumPy twin and the generated GLSL
  agree within 1/255 on the torus' vertices as fragments (both forms).
* The offset mode against float64 NumPy (tests/torus_raycaster.shade_offset) on
  interior pixels: mean ≤ 0.5, p99 ≤ 5 levels, at most 1 % of them beyond 8 (measured
  on llvmpipe at 160²: 0.26 / 4, under 1 %: reflections sweeping across the horizon
  band turn float32 differences of the filtered normal into colour; max 119).
* The goldens against their exact counterpart (RMSE over covered pixels, 8-bit levels;
  measured at 256²: offset 49.8, luminance 42.6): at most 56 and 48 — the 2×2 matrix's
  error (docs/techniques.md: mostly the missing rotation into each pixel's frame and
  the first-order offset, the report's budget). A given environment replaces the sky
  in both, within the offset form's bound.
* Bump scale 0: embm is the unperturbed sphere-map lookup, so it matches step 3 of the
  budget (no tilt) within the mesh's per-vertex texture generation.
* It builds only its own maps (no normal map, no cube map, no emboss maps).
* A normal map given instead of the height field gives its own tilts (bump scale
  unread): within 1/100 of the heights' where it was made from them.
* Stiff views: no covered pixel is darker than the environment's darkest colour (no
  black speckle: the dark dots docs/limits.md allows are the ground's reflection).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from bumpdemo import Scene
from bumpdemo.geometry import torus
from bumpdemo.gl.ts_cases import Case, compare
from bumpdemo.gl.ts_harness import Harness
from bumpdemo.maps import cached
from bumpdemo.maps.dsdt import dsdt_map
from bumpdemo.maps.environment import sphere_coords
from bumpdemo.maps.normalmap import normal_vectors
from bumpdemo.maps.sphere_env import sphere_directions
from bumpdemo.techniques.embm.setup import embm_pipeline, vertex_texcoords
from tests.helpers import render_with_depth
from tests.torus_raycaster import compare as compare_caster
from tests.torus_raycaster import shade_offset

GOLDEN_DIR = Path(__file__).parent / "golden"
SIZE = (160, 160)
OFFSET = Scene(reference_mode="offset")
GOLDEN_RMSE = {"offset": 56.0, "luminance": 48.0}


def test_dsdt_times_scale_and_slope_is_the_normal_maps_tilt():
    height = cached.heightfield_of("bricks")
    found = dsdt_map(height)
    assert np.abs(found.dsdt).max() == pytest.approx(1.0)
    n = normal_vectors(height, 4.0).astype(np.float64)
    tilt = n[..., :2] / n[..., 2:]
    assert np.abs(4.0 * found.slope * found.dsdt - tilt).max() < 1e-5


def test_sphere_map_texels_give_back_their_coordinates():
    size = 32
    st = sphere_coords(sphere_directions(size))
    c = (np.arange(size) + 0.5) / size
    x, y = np.meshgrid(c, c)
    inside = (2 * x - 1) ** 2 + (2 * y - 1) ** 2 < 0.98
    assert np.abs(st[..., 0] - x)[inside].max() < 1e-9
    assert np.abs(st[..., 1] - y)[inside].max() < 1e-9


@pytest.mark.parametrize("form", ["offset", "luminance"])
def test_twin_and_glsl_agree_on_the_pipeline(gl_ctx, form):
    scene = Scene(embm_form=form, rings=16, sides=16)
    pipeline = embm_pipeline(scene)
    mesh = torus(scene.major_radius, scene.minor_radius, scene.rings, scene.sides,
                 scene.texture_repeat)
    coords = vertex_texcoords(scene, mesh.position, mesh.normal, mesh.texcoord)[:256]
    case = Case(f"embm {form}", pipeline, coords.transpose(1, 0, 2).reshape(4, 16, 16, 4),
                1.0 / 255.0)
    agreement = compare(Harness(gl_ctx), case)
    assert agreement.consistent and agreement.compared == 256
    assert agreement.ok, agreement


@pytest.mark.parametrize("form", ["offset", "luminance"])
def test_offset_mode_matches_float64_numpy(renderer, form):
    scene = OFFSET.replace(embm_form=form)
    image, depth = render_with_depth(renderer, scene, size=SIZE)
    picture = shade_offset(scene, SIZE)
    result = compare_caster(image, depth < 1.0, picture)
    assert picture.covered.mean() > 0.05 and image[picture.covered].std() > 10
    assert result.stray == 0 and result.mismatch_fraction <= 0.005
    mean, p99, _ = result.stats(result.interior)
    beyond = float((result.diff.max(-1) > 8)[result.interior].mean())
    assert mean <= 0.5 and p99 <= 5.0 and beyond <= 0.01, (mean, p99, beyond)


@pytest.mark.parametrize("form", ["offset", "luminance"])
def test_golden_is_within_its_budget_of_the_exact_counterpart(form):
    suffix = "" if form == "offset" else "_luminance"
    embm = np.asarray(Image.open(GOLDEN_DIR / f"embm{suffix}.png").convert("RGB"), float)
    exact = np.asarray(Image.open(GOLDEN_DIR / f"reference_offset{suffix}.png")
                       .convert("RGB"), float)
    background = np.all(exact == exact[0, 0], axis=-1) & np.all(embm == exact[0, 0], axis=-1)
    rmse = float(np.sqrt(((embm - exact)[~background] ** 2).mean()))
    assert 10.0 < rmse <= GOLDEN_RMSE[form], rmse


def test_flat_bumps_are_the_plain_sphere_map_lookup(renderer):
    from bumpdemo.techniques.reference.offset import STEP_TECHNIQUES

    if not renderer.has_technique("step:embm-3"):
        renderer.add_technique(STEP_TECHNIQUES["step:embm-3"])
    scene = Scene(bump_scale=0.0, rings=128, sides=64)
    embm = renderer.render(scene, "embm", SIZE).astype(float)
    covered = renderer.target.read_coverage()
    step = renderer.render(scene, "step:embm-3", SIZE).astype(float)
    both = covered & renderer.target.read_coverage()
    assert both.mean() > 0.1
    assert np.sqrt(((embm - step)[both] ** 2).mean()) < 3.0


def test_builds_only_its_own_maps(renderer):
    renderer.resources.release()
    renderer.render(Scene(), "embm", (32, 32))
    filled = set(renderer.resources.filled())
    assert not filled & {"normal_map", "float_normal_map", "cube_map", "emboss_maps"}, filled


@pytest.mark.parametrize("name", ["grazing view, 0.5° off edge-on", "edge-on",
                                  "bump scale 1e30", "camera inside the tube", "scale 1e5",
                                  "checkerboard of 2-texel squares"])
def test_no_pixel_is_darker_than_the_environment(renderer, name):
    from bumpdemo.maps.environment import GROUND_FAR
    from bumpdemo.report.stiff_cases import CASES_BY_NAME

    case = CASES_BY_NAME[name]
    image = renderer.render(case.scene, "embm", case.size)
    covered = renderer.target.read_coverage()
    assert covered.any()
    darkest = np.floor(GROUND_FAR.max() * 255) - 1
    assert image[covered].max(axis=-1).min() >= darkest


@pytest.mark.parametrize(("form", "name"), [("offset", "embm.ts"),
                                            ("luminance", "embm_luminance.ts")])
def test_shipped_scripts_are_the_default_scenes_setup(form, name):
    from dataclasses import replace

    from bumpdemo.combiners.rc_printer import rc_source
    from bumpdemo.maps.assets import asset_path
    from bumpdemo.readers import parse_rc, parse_ts

    pipeline = embm_pipeline(Scene(embm_form=form))
    folder = asset_path("combiners")
    read = parse_ts((folder / name).read_text()).state
    assert replace(read, enabled=True) == pipeline.texture_shaders
    assert (folder / "embm.rc").read_text() == rc_source(pipeline.combiners)
    assert parse_rc((folder / "embm.rc").read_text()) == pipeline.combiners


def test_heat_maps_measure_embm_against_its_mirror(renderer):
    from bumpdemo.cli.sheet import diff_tiles
    from bumpdemo.compare import measure_edges

    size = (64, 64)
    (tile,) = [t for t in diff_tiles(renderer, Scene(), "reference", size) if t.name == "embm"]
    exact = renderer.render(OFFSET, "reference", size)
    covered = renderer.target.read_coverage()
    image = renderer.render(Scene(), "embm", size)
    split = measure_edges(exact, image, covered, renderer.target.read_coverage())
    assert tile.rmse == pytest.approx(split.all.rmse)


def test_a_given_environment_replaces_the_sky_in_both(renderer):
    y, x = np.mgrid[0:64, 0:64] / 63.0
    sphere = (np.stack([x, y, 1.0 - x * y], -1) * 255).astype(np.uint8)
    given = Scene(environment=sphere)
    size = (96, 96)
    embm = renderer.render(given, "embm", size).astype(float)
    covered = renderer.target.read_coverage()
    exact = renderer.render(given.replace(reference_mode="offset"), "reference", size)
    both = covered | renderer.target.read_coverage()
    sky = renderer.render(Scene(), "embm", size).astype(float)
    assert np.sqrt(((embm - sky)[both] ** 2).mean()) > 30.0  # the picture changed
    rmse = float(np.sqrt(((embm - exact)[both] ** 2).mean()))
    assert rmse <= GOLDEN_RMSE["offset"], rmse


def test_a_normal_map_gives_its_own_tilts():
    from bumpdemo.maps.normalmap import normal_map_rgba
    from bumpdemo.techniques.embm.setup import surface

    height = cached.heightfield_of("bricks")
    rgb = np.ascontiguousarray(normal_map_rgba(height, 4.0)[..., :3])  # GL row order
    from_map = surface(Scene(normalmap=rgb, bump_scale=9.0))  # bump_scale unread
    from_heights = surface(Scene(bump_scale=4.0))
    assert from_map.gain == 1.0 and from_heights.gain == 4.0
    tilt_map = from_map.tilt_gain * from_map.dsdt.dsdt
    tilt_heights = from_heights.tilt_gain * from_heights.dsdt.dsdt
    # 8-bit normals: their tilt is within 1/100 where the slope is gentle (measured
    # median 0.002, max 0.0065)
    gentle = np.abs(tilt_heights).max(axis=-1) < 0.5
    assert gentle.mean() > 0.5
    assert np.median(np.abs(tilt_map - tilt_heights)[gentle]) < 0.004
    assert np.abs(tilt_map - tilt_heights)[gentle].max() < 0.01
