"""``reflect`` and its exact counterpart ``reference_mode=mirror``: the mirror mode
against the float64 caster, the pipeline's NumPy twin against its GLSL on the torus,
and reflect's error against the mirror within its budget."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from bumpdemo.gl.context import make_current
from bumpdemo.gl.ts_cases import compare_fragments
from bumpdemo.maps.cubemap import face_directions
from bumpdemo.maps.environment import FACE_NAMES, sky, sun_direction
from bumpdemo.scene import Scene
from bumpdemo.techniques.combiner_setup import read_fragments
from bumpdemo.techniques.reflect.setup import reflect_pipeline
from tests.helpers import render_with_depth
from tests.torus_raycaster import compare, shade_mirror

SIZE = (192, 192)
CLOSE = Scene(camera_distance=2.0, reference_mode="mirror")
TILTED = CLOSE.replace(heightfield="rivets", model_rotation=(-30.0, 10.0, 5.0))
#: As the exact mode's: mean and 99th percentile of |GL − caster| on magnified pixels.
BOUND_MEAN, BOUND_P99 = 0.5, 2.0
#: reflect's budget against the mirror: RMSE in 8-bit levels over the torus' pixels
#: (covered in either frame) of a 256² frame, local and constant eye (measured: 14.1,
#: 17.9 on bricks; 10.1, 13.8 on rivets).
REFLECT_RMSE, CONST_EYE_RMSE = 16.0, 20.0
#: Each golden against the mirror of its scene: RMSE over the whole 256² frame
#: (measured 9.3 and 9.1).
GOLDEN_RMSE = 12.0
GOLDEN_DIR = Path(__file__).parent / "golden"


def check_mirror(renderer, scene: Scene) -> None:  # noqa: ANN001
    image, depth = render_with_depth(renderer, scene, "reference", SIZE)
    picture = shade_mirror(scene, SIZE)
    result = compare(image, depth < 1.0, picture)
    assert picture.covered.mean() > 0.05 and image[picture.covered].std() > 10
    assert result.stray == 0 and result.mismatch_fraction <= 0.005
    magnified = result.interior & (picture.lod <= 0.0)
    assert magnified.mean() > 0.1
    mean, p99, _ = result.stats(magnified)
    assert mean <= BOUND_MEAN and p99 <= BOUND_P99, (mean, p99)


@pytest.mark.parametrize("scene", [CLOSE, TILTED], ids=["close", "tilted-rivets"])
def test_the_mirror_mode_is_the_float64_mirror_reflection(renderer, scene):
    check_mirror(renderer, scene)


def test_the_mirror_mode_reads_a_given_environment(renderer, tmp_path):
    """Six smooth faces in a folder: GL's float cube against the caster's bilinear."""
    faces = sky(face_directions(32).astype(np.float64), sun_direction((1.0, 0.3, 2.0)),
                np.array([1.0, 0.8, 0.6]))
    for name, face in zip(FACE_NAMES[1], faces, strict=True):
        Image.fromarray(np.round(face * 255).astype(np.uint8)).save(tmp_path / f"{name}.png")
    check_mirror(renderer, CLOSE.replace(environment=str(tmp_path)))


@pytest.mark.parametrize("eye", ["local", "const"])
def test_the_pipeline_s_twin_and_glsl_agree_on_the_torus(renderer, eye):
    """The setup reflect draws, on the torus, through tsgl's read-back: every unit's
    result, the dot products and the combined colour within 1/255 (8-bit textures)
    away from texel and cube-face edges."""
    make_current(renderer.ctx)
    scene = Scene(reflect_eye=eye)
    pipeline = reflect_pipeline(scene)
    fragments = read_fragments(renderer.ctx, renderer.resources, pipeline,
                               ("uv", "row0", "row1", "row2"), scene, (64, 64))
    agreement = compare_fragments(f"reflect-{eye}", pipeline, fragments, 1 / 255)
    assert agreement.compared > 1000
    assert agreement.ok, agreement


@pytest.mark.parametrize("changes", [{}, {"reflect_eye": "const"}, {"heightfield": "rivets"},
                                     {"reflect_eye": "const", "heightfield": "rivets"}],
                         ids=["default", "const-eye", "rivets", "const-eye-rivets"])
def test_reflect_is_within_its_budget_of_the_mirror(renderer, changes):
    scene = Scene(**changes)
    drawn = renderer.render(scene, "reflect", (256, 256)).astype(np.float64)
    covered = renderer.target.read_coverage()
    exact = renderer.render(scene.replace(reference_mode="mirror"), "reference",
                            (256, 256)).astype(np.float64)
    covered |= renderer.target.read_coverage()
    assert drawn.std() > 10 and covered.mean() > 0.2
    rmse = float(np.sqrt(np.mean((drawn - exact)[covered] ** 2)))
    budget = CONST_EYE_RMSE if scene.reflect_eye == "const" else REFLECT_RMSE
    assert 2.0 < rmse <= budget, rmse  # an approximation, but a close one


def test_the_environment_and_the_fresnel_weight_change_the_picture(renderer):
    base = renderer.render(Scene(), "reflect", (64, 64)).astype(int)
    assert np.abs(renderer.render(Scene(fresnel_base=1.0), "reflect", (64, 64)) - base).max() > 40
    moved = renderer.render(Scene(light=(3.0, 1.0, 3.0)), "reflect", (64, 64)).astype(int)
    assert np.abs(moved - base).max() > 20  # the generated sky's sun follows the light


def test_the_goldens_are_within_budget_of_their_exact_counterparts(renderer):
    """Each reflect golden against the mirror of its scene (tests/golden/reference_mirror
    for the default one): RMSE in 8-bit levels over the frame, within GOLDEN_RMSE."""
    from tests.helpers import golden_cases

    cases = golden_cases()
    for name in ("reflect", "reflect_const_eye"):
        drawn = np.asarray(Image.open(GOLDEN_DIR / f"{name}.png").convert("RGB"), float)
        scene = cases[name][1].replace(reference_mode="mirror")
        exact = renderer.render(scene, "reference", drawn.shape[1::-1]).astype(float)
        assert float(np.sqrt(np.mean((drawn - exact) ** 2))) <= GOLDEN_RMSE, name
    mirror = np.asarray(Image.open(GOLDEN_DIR / "reference_mirror.png").convert("RGB"), float)
    drawn = np.asarray(Image.open(GOLDEN_DIR / "reflect.png").convert("RGB"), float)
    assert float(np.sqrt(np.mean((drawn - mirror) ** 2))) <= GOLDEN_RMSE


def test_the_shipped_scripts_are_the_pipeline_and_the_command_prints_them(tmp_path):
    """``bumpdemo combiners`` reads assets/combiners/reflect.ts and .rc as the technique
    does: the same texture-shader state and combiners (the default scene's constants)."""
    from bumpdemo.readers import read_setup
    from bumpdemo.techniques.reflect.setup import RC_FILE, TS_FILE
    from tests.helpers import run_bumpdemo

    read = read_setup([(p.name, p.read_text("utf-8")) for p in (TS_FILE, RC_FILE)])
    pipeline = reflect_pipeline(Scene())
    assert read.pipeline.texture_shaders == pipeline.texture_shaders
    assert read.pipeline.combiners == pipeline.combiners
    proc = run_bumpdemo("combiners", TS_FILE, RC_FILE, "--print", "ts")
    assert proc.returncode == 0, proc.stderr
    assert "dot_product_reflect_cube_map_eye_from_qs_3of3(expand(tex0));" in proc.stdout


def test_reflect_and_the_mirror_build_only_their_own_maps(make_renderer):
    """reflect: the mesh, the 8-bit normal map and (in its own uploads) the environment;
    no colour texture, no normalisation cube, no DSDT. The mirror: the float normal map
    and the float environment, not the colour texture."""
    r = make_renderer()
    try:
        r.render(Scene(), "reflect", (32, 32))
        assert r.resources.filled() == ["mesh", "normal_map"]
        uploads = r.technique("reflect").uploads._held.values()
        assert [t.name for t, _ in uploads] == ["environment"]
        r.resources.release()
        r.render(Scene(reference_mode="mirror"), "reference", (32, 32))
        assert r.resources.filled() == ["environment_float", "float_normal_map"]
    finally:
        r.close()


@pytest.mark.parametrize("kind", ["cross", "sphere"])
def test_reflect_draws_a_given_cross_or_sphere_map(renderer, tmp_path, kind):
    """A warm-red environment instead of the blue sky: the reflection turns red."""
    side = 16
    shape = (3 * side, 4 * side) if kind == "cross" else (4 * side, 4 * side)
    path = tmp_path / f"{kind}.png"
    Image.fromarray(np.full((*shape, 3), (230, 60, 40), np.uint8)).save(path)
    scene = Scene(fresnel_base=1.0)
    sky_picture = renderer.render(scene, "reflect", (64, 64)).astype(int)
    red = renderer.render(scene.replace(environment=str(path)), "reflect", (64, 64)).astype(int)
    lit = red.sum(-1) > 120
    assert lit.mean() > 0.2
    assert (red[lit, 0] > red[lit, 2]).mean() > 0.95
    assert (sky_picture[lit, 2] >= sky_picture[lit, 0]).mean() > 0.5


def test_the_mirror_mode_shows_and_notes_the_settings_it_reads():
    """In mirror mode the reference reads reflect's settings: the HUD's list shows them
    and no note calls them unread; in the exact mode they are unread."""
    from bumpdemo.techniques import effective_settings
    from bumpdemo.techniques.unused import unused_settings

    mirror = Scene(reference_mode="mirror", fresnel_base=0.5)
    shown = [s.field for s in effective_settings(mirror, "reference")]
    assert shown[-3:] == ["environment", "fresnel_base", "reflect_color"]
    assert unused_settings(mirror, ["reference_mode", "fresnel_base"], ["reference"]) == []
    assert unused_settings(Scene(fresnel_base=0.5), ["fresnel_base"], ["reference"]) == [
        "reference does not read fresnel_base=0.5; the picture is as without it (reflect "
        "reads it)"]
