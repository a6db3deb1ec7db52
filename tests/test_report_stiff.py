"""The stiff cases of ``bumpdemo report --stiff`` (bumpdemo/report/stiff_cases.py), each a test.

Per case: every NumPy result the frame depends on is finite, every technique holds the
case's predicate (no NaN, no speckles, RMSE against ``reference`` within its bound), and
the exact answer itself — ``reference`` drawn by GL — agrees with the tests' float64 ray
caster (tests/torus_raycaster.py) on the whole frame, or on sampled blocks of a large
one, with the bounds of tests/extremes/test_raycast.py: no stray pixel (hole or speckle)
outside 2 px of the caster's silhouette, at most 0.5 % of that neighbourhood differing
in coverage, interior mean ≤ 1 and p99 ≤ 3 levels (× the light colour where it is above
1: it scales every difference; :data:`CASTER_P99` for maximal slopes; beyond the
caster's range, :data:`BEYOND_THE_CASTER`). A case with a ``known_defect`` is expected
to fail (strictly: a fix makes the test say so). Then the pieces: the speckle and NaN
counters on made-up frames, the files, and the command.
"""

from __future__ import annotations

import argparse
import dataclasses
import io

import moderngl
import numpy as np
import pytest
from PIL import Image

from bumpdemo.cli.report_stiff import check_stiff_args
from bumpdemo.errors import BumpdemoError
from bumpdemo.report import stiff_cases
from bumpdemo.report.stiff import FloatTarget, measure_case, speckle_mask, stiff_techniques
from bumpdemo.report.stiff_cases import CASES, CASES_BY_NAME, StiffCase
from bumpdemo.report.stiff_text import STIFF_MD, STIFF_PNG, TILE, scene_changes, stiff_files
from bumpdemo.scene import Scene
from bumpdemo.techniques.base import Frame, Technique
from tests.extremes import harness as H
from tests.helpers import bumpdemo_main, gl_color_levels, render_with_depth
from tests.imagecompare import compare_images
from tests.torus_raycaster import compare, scene_formula, shade

#: The caster's p99 bound where the map makes 3 levels too tight: normals flipping by 63°
#: every 2 texels turn the small difference between the caster's level of detail (finite
#: differences) and the shader's (analytic) into more levels (measured 5).
CASTER_P99 = {"checkerboard of 2-texel squares": 6.0}
#: Beyond 1e5 the caster's unprojection gives out (docs/limits.md, "The ray-cast
#: reference"): there the exact answer must draw the named nearer case's picture (golden
#: tolerance), as tests/extremes/test_raycast.py checks.
BEYOND_THE_CASTER = {"camera 1e8 away": "camera 1e5 away"}
#: Frames larger than this are checked against the caster on blocks of it only.
WHOLE = 96 * 96
BLOCK = 48


def case_params(check: str) -> list[object]:
    """The case list as pytest parameters; a known defect is an expected (strict) failure."""
    return [pytest.param(c, id=c.name, marks=[pytest.mark.xfail(
        strict=True, reason=f"{check}: {c.known_defect}")] if c.known_defect else [])
        for c in CASES]


@pytest.mark.parametrize("case", case_params("known defect"))
def test_case_holds(renderer, case: StiffCase):
    H.numpy_side(case.scene)
    result = measure_case(renderer, case)
    assert [o.technique for o in result.outcomes] == list(stiff_techniques())
    exact = next(o for o in result.outcomes if o.technique == "reference")
    assert exact.covered >= 0.01 * np.prod(case.size)
    failures = [f"{o.technique}: {', '.join(o.failures())}" for o in result.outcomes
                if not o.passed]
    assert not failures, "; ".join(failures)


def blocks(size: tuple[int, int]) -> list[tuple[int, int, int, int] | None]:
    """The whole frame (None), or for a large one three BLOCK² blocks: the centre, the
    left silhouette at mid-height, and a quarter of the way in."""
    w, h = size
    if w * h <= WHOLE:
        return [None]
    b = BLOCK
    return [((w - b) // 2, (h - b) // 2, b, b), (int(0.1 * w), (h - b) // 2, b, b),
            (w // 4, h // 3, b, b)]


@pytest.mark.parametrize("case", case_params("known defect of the exact answer"))
def test_exact_answer_matches_the_float64_caster(renderer, case: StiffCase):
    scene = case.scene
    image, depth = render_with_depth(renderer, scene, size=case.size)
    assert np.isfinite(depth).all() and depth.min() >= 0.0
    if case.name in BEYOND_THE_CASTER:
        nearer = CASES_BY_NAME[BEYOND_THE_CASTER[case.name]]
        result = compare_images(image, renderer.render(nearer.scene, "reference", case.size))
        assert result.ok and (depth < 1.0).mean() > 0.1, result.summary
        return
    levels = gl_color_levels(renderer, scene)
    covered_somewhere = 0.0
    for window in blocks(case.size):
        picture = shade(scene, case.size, levels, window=window,
                        formula=scene_formula(scene))
        rows, cols = ((slice(None), slice(None)) if window is None else
                      (slice(window[1], window[1] + window[3]),
                       slice(window[0], window[0] + window[2])))
        result = compare(image[rows, cols], depth[rows, cols] < 1.0, picture)
        covered_somewhere = max(covered_somewhere, picture.covered.mean())
        assert result.stray == 0, f"{window}: {result.stray} holes or speckles"
        assert result.mismatch_fraction <= 0.005, (window, result.mismatch_fraction)
        if result.interior.any():
            mean, p99, _ = result.stats(result.interior)
            allowed = CASTER_P99.get(case.name, 3.0) * max(1.0, *scene.light_color)
            assert mean <= 1.0 and p99 <= allowed, (window, mean, p99)
    assert covered_somewhere > 0.02  # the caster sees the torus: not a frame of background


def test_a_bound_that_does_not_hold_fails(renderer):
    """The predicate can fail: dot3 is not the exact answer, so an RMSE bound of 0 fails,
    and a speckle that is allowed is not counted against it."""
    case = StiffCase("strict", "test", Scene(), "a test", bounds={"dot3": 0.0})
    outcome = {o.technique: o for o in measure_case(renderer, case, ("dot3",)).outcomes}
    assert outcome["dot3"].rmse > 0.5
    assert [f.split(" ")[0] for f in outcome["dot3"].failures()] == ["RMSE"]
    assert dataclasses.replace(outcome["dot3"], rmse_bound=None, speckles=3,
                               speckle_bound=3).passed


def test_the_case_list_is_well_formed():
    names = [c.name for c in CASES]
    assert len(names) == len(set(names)) == len(CASES_BY_NAME)
    groups = {c.group for c in CASES}
    assert {"torus", "view", "light", "bumps", "specular", "size"} <= groups
    for c in CASES:
        assert set(c.bounds) <= set(stiff_cases.RMSE_BOUND), c.name
        assert not (c.bounds or c.speckles) or c.why, f"{c.name}: a changed bound needs why"
    sizes = [c.size for c in CASES]
    assert min(sizes) <= (16, 16) and max(sizes) >= (1024, 1024)


# ---- the counters ----------------------------------------------------------------------------
def frame_with(value: int = 200) -> tuple[np.ndarray, np.ndarray]:
    return np.full((9, 9, 3), value, np.uint8), np.ones((9, 9), bool)


def test_a_dark_dot_is_a_speckle_and_a_dark_line_is_not():
    image, covered = frame_with()
    image[4, 4] = 0
    assert speckle_mask(image, covered).sum() == 1
    image[4, 5] = 0  # two pixels: each has one dark neighbour
    assert speckle_mask(image, covered).sum() == 2
    line, _ = frame_with()
    line[:, 4] = 0  # a line: two dark neighbours each
    assert speckle_mask(line, covered).sum() == 0
    image, _ = frame_with()
    image[4, 4] = 200 - stiff_cases.SPECKLE_LEVELS  # exactly the threshold: not darker
    assert speckle_mask(image, covered).sum() == 0
    image[4, 4] -= 1
    assert speckle_mask(image, covered).sum() == 1


def test_a_hole_inside_is_a_speckle_but_the_silhouette_is_not():
    image, covered = frame_with()
    image[4, 4], covered[4, 4] = 20, False  # a discarded pixel: background inside
    assert speckle_mask(image, covered).sum() == 1
    image, covered = frame_with()
    image[:, :3], covered[:, :3] = 20, False  # background beside the surface
    image[0, 6] = 0  # on the border: never
    assert speckle_mask(image, covered).sum() == 0


class NanQuad(Technique):
    """Writes NaN (0/0 from a uniform, so the compiler cannot fold it) on every pixel."""

    name = "test:nan"

    def __init__(self, ctx: moderngl.Context, resources: object) -> None:
        super().__init__(ctx, resources)
        self.prog = self.program(ctx.program(
            vertex_shader="#version 330\nvoid main() { vec2 p = vec2(gl_VertexID & 1, "
                          "gl_VertexID >> 1) * 4.0 - 1.0; gl_Position = vec4(p, 0.0, 1.0); }",
            fragment_shader="#version 330\nuniform float u_zero; out vec4 color;\n"
                            "void main() { color = vec4(u_zero / u_zero); }"))
        self.vao_ = ctx.vertex_array(self.prog, [])

    def draw(self, frame: Frame) -> None:
        self.prog["u_zero"].value = 0.0
        self.vao_.render(moderngl.TRIANGLES, vertices=3)

    def release(self) -> None:
        self.vao_.release()
        super().release()


def test_nan_count_sees_what_an_8_bit_frame_hides(renderer):
    if not renderer.has_technique(NanQuad.name):
        renderer.add_technique(NanQuad)
    target = FloatTarget(renderer, (8, 6))
    try:
        assert target.nan_count(Scene(), NanQuad.name) == 48
        assert target.nan_count(Scene(), "perpixel") == 0
    finally:
        target.release()


# ---- the files and the command ------------------------------------------------------------
@pytest.fixture(scope="module")
def two_results(renderer):
    picked = [CASES_BY_NAME["horn torus, r = R"], CASES_BY_NAME["16 × 16 frame"]]
    return [measure_case(renderer, c) for c in picked]


def test_section_files(two_results):
    files = stiff_files(two_results, "bumpdemo report --stiff", {"gl_renderer": "gl",
                        "cpu_count": "2", "load": "0.5"}, 1.5)
    text = files[STIFF_MD].decode()
    for r in two_results:
        assert f"### {r.case.name}" in text and r.case.stiff[1:] in text
        for o in r.outcomes:
            assert f"| {o.technique} | {o.nans} |" in text
    assert "2 of 2 cases hold" in text and "load average 0.5" in text
    sheet = Image.open(io.BytesIO(files[STIFF_PNG]))
    assert sheet.format == "PNG" and sheet.height > 2 * TILE
    pixels = np.asarray(sheet.convert("RGB"))
    assert len(np.unique(pixels.reshape(-1, 3), axis=0)) > 50  # frames, not an empty sheet


def test_scene_changes_name_only_what_differs():
    assert scene_changes(Scene()) == "the default scene"
    text = scene_changes(CASES_BY_NAME["checkerboard of 2-texel squares"].scene)
    assert text == "light=1.2,2.2,3.4, heightfield=a 64×64 array"  # BASE pins the light
    assert scene_changes(Scene(light=(1.0, 2.0, 3.0), shininess=8.0)) == (
        "light=1,2,3, shininess=8")


@pytest.mark.parametrize("option", ["quick", "size", "frames", "jobs", "readme"])
def test_stiff_refuses_the_options_it_ignores(option):
    args = argparse.Namespace(quick=False, size=None, frames=None, jobs=None, readme=None)
    setattr(args, option, True)
    with pytest.raises(BumpdemoError, match=f"drop --{option}"):
        check_stiff_args(args)


def test_report_stiff_command_writes_the_section(tmp_path, monkeypatch, capsys):
    from bumpdemo.cli import report_stiff

    monkeypatch.setattr(report_stiff, "CASES", (CASES_BY_NAME["16 × 16 frame"],))
    out = tmp_path / "new" / "report"
    code, said, err = bumpdemo_main(capsys, "report", "--stiff", "--out", out)
    assert code == 0, err
    assert said.split() == [str(out / STIFF_MD), str(out / STIFF_PNG)]
    assert "1 of 1 cases hold" in err and "16 × 16 frame" in err
    assert sorted(p.name for p in out.iterdir()) == [STIFF_MD, STIFF_PNG]
    code, _, err = bumpdemo_main(capsys, "report", "--stiff", "--quick", "--out", out)
    assert code == 2 and err.count("\n") == 1 and "drop --quick" in err
