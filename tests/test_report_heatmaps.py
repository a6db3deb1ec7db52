"""The report's heat maps and its split of the squared error by region
(:mod:`bumpdemo.report.heatmaps`).

The regions are checked on synthetic frames whose silhouette, occlusion contour,
mip-level step and texture edge are placed by hand; the split against a float64
computation of the squared error; the mip-level pass by a property (doubling the
frame's size halves a texel's screen size: one level down); the heat-map grid
against :func:`bumpdemo.compare.heat_map` tile by tile.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from bumpdemo.compare import heat_map
from bumpdemo.report import heatmaps as hm
from bumpdemo.report.cases import plan as make_plan
from bumpdemo.scene import Scene


def _dilate_oracle(mask: np.ndarray, r: int) -> np.ndarray:
    h, w = mask.shape
    out = np.zeros_like(mask)
    for y, x in zip(*np.nonzero(mask), strict=True):
        out[max(0, y - r):y + r + 1, max(0, x - r):x + r + 1] = True
    return out


@pytest.mark.parametrize("radius", [0, 1, 2, 3])
def test_dilate_is_the_square_neighbourhood(radius):
    rng = np.random.default_rng(radius)
    mask = rng.random((23, 31)) < 0.03
    mask[0, 0] = mask[-1, -1] = True  # at the borders too
    assert np.array_equal(hm.dilate(mask, radius), _dilate_oracle(mask, radius))


def _synthetic(size: int = 64) -> tuple[hm.Frames, Scene]:
    """A disc of torus; the candidate's disc one pixel smaller; a mip-level step at
    x = 40; a sharp colour edge in the reference at y = 20; an occlusion contour (a
    depth jump) at x = 16; and an error everywhere of 1..3 levels, larger at the
    edges."""
    scene = Scene()
    yy, xx = np.mgrid[:size, :size]
    r = np.hypot(yy - size / 2, xx - size / 2)
    covered_ref, covered_cand = r < 28, r < 27
    near, far = scene.clip_planes()
    distance = np.where(xx < 16, 3.0, 4.5)  # eye distances; the jump is > 0.5 × 0.4
    depth = ((far / (far - near)) * (1 - near / distance)).astype(np.float32)
    depth[~covered_ref] = 1.0
    reference = np.full((size, size, 3), 100, np.uint8)
    reference[yy >= 20] = 180
    reference[~covered_ref] = 18
    candidate = reference.copy()
    candidate[covered_cand] += 2
    candidate[~covered_cand] = 18
    level = np.where(xx < 40, 2, 3).astype(np.uint8)
    return hm.Frames(reference, candidate, covered_ref, covered_cand, depth, level), scene


def test_regions_partition_the_covered_pixels_and_sit_where_placed():
    frames, scene = _synthetic()
    regions = hm.regions(frames, scene)
    assert list(regions) == list(hm.REGIONS)
    total = np.zeros(frames.covered.shape, int)
    for mask in regions.values():
        total += mask
    assert np.array_equal(total, frames.covered.astype(int))  # disjoint, covering
    yy, xx = np.mgrid[:64, :64]
    r = np.hypot(yy - 32, xx - 32)
    sil = regions["silhouette"]
    assert sil[(r > 25.5) & frames.covered].all()  # the band along the rim
    assert sil[(np.abs(xx - 15.5) <= 2.5) & (r < 24)].all()  # the occlusion contour
    assert not sil[(r < 23) & (np.abs(xx - 15.5) > 3)].any()
    mip = regions["mip transitions"]
    assert mip[(r < 24) & ((xx == 39) | (xx == 40))].all()
    assert not mip[(xx < 39) | (xx > 40)].any()
    tex = regions["texture edges"]
    assert tex[(r < 24) & ((yy == 19) | (yy == 20)) & (np.abs(xx - 15.5) > 3)
               & ~np.isin(xx, (39, 40))].all()
    assert not tex[(yy < 19) | (yy > 20)].any()
    assert regions["interior"][(r < 20) & (yy > 25) & (xx > 20) & (xx < 36)].all()


def test_split_error_against_float64_squares():
    frames, scene = _synthetic()
    rng = np.random.default_rng(3)
    noisy = np.clip(frames.candidate.astype(int) + rng.integers(-9, 10, frames.candidate.shape),
                    0, 255).astype(np.uint8)
    frames = dataclasses.replace(frames, candidate=noisy)
    split = hm.split_error("dot3", "x", [(frames, scene), (frames, scene)])
    d = frames.reference.astype(np.float64) - noisy.astype(np.float64)
    per_pixel = (d * d).sum(axis=-1)
    regions = hm.regions(frames, scene)
    total = per_pixel[frames.covered].sum()
    assert split.total_squares == 2 * total
    for name, mask in regions.items():
        assert split.sum_squares[name] == 2 * per_pixel[mask].sum()
        assert split.share(name) == pytest.approx(per_pixel[mask].sum() / total)
        assert split.pixel_share(name) == pytest.approx(mask.sum() / frames.covered.sum())
    assert sum(split.share(r) for r in hm.REGIONS) == pytest.approx(1.0)
    assert split.largest() == max(hm.REGIONS, key=split.share)


def test_each_region_has_its_own_rmse_and_max():
    """The silhouette's error apart from the interior's: a 120-level error on the
    candidate's rim and 4 levels elsewhere give each region its own RMSE and max
    (float64), and the silhouette's max is not the interior's."""
    frames, scene = _synthetic()
    regions = hm.regions(frames, scene)
    candidate = frames.reference.copy()
    candidate[frames.covered] = np.clip(candidate[frames.covered].astype(int) + 4, 0, 255)
    rim = frames.covered_ref & ~frames.covered_cand
    candidate[rim] = 250
    frames = dataclasses.replace(frames, candidate=candidate)
    split = hm.split_error("dot3", "x", [(frames, scene)])
    d = np.abs(frames.reference.astype(np.float64) - candidate.astype(np.float64))
    for name, mask in regions.items():
        assert split.rmse(name) == pytest.approx(np.sqrt(np.mean(d[mask] ** 2)), rel=1e-12)
        assert split.worst[name] == d[mask].max()
    assert split.worst["interior"] == 4 and split.worst["silhouette"] > 100
    section = hm.markdown_section([split])
    assert (f"| dot3 (x) | RMSE {split.rmse('silhouette'):.2f}, max "
            f"{split.worst['silhouette']} |") in section
    assert f"RMSE {split.rmse('interior'):.2f}, max 4 |" in section


def test_finding_and_markdown_name_the_largest_region_first():
    split = hm.Split("dot3", "cube=64", {"silhouette": 39, "mip transitions": 6,
                                         "texture edges": 48, "interior": 7},
                     {"silhouette": 5, "mip transitions": 4, "texture edges": 17,
                      "interior": 74}, 100, 100)
    sentence = hm.finding([split])
    assert "dot3's error is 48% on texture edges (17.0% of its pixels), then 39% on the " \
        "silhouette (5.0%)" in sentence
    assert hm.finding([]) is None
    section = hm.markdown_section([split])
    assert "| dot3 (cube=64) | 39% (5.0%) | 6% (4.0%) | 48% (17.0%) | 7% (74.0%) |" in section
    assert "](heatmap_dot3.png)" in section


def test_with_where_adds_images_section_and_a_numbered_finding():
    split = hm.Split("emboss", "k=0.01", dict.fromkeys(hm.REGIONS, 1),
                     dict.fromkeys(hm.REGIONS, 1), 4, 4)
    image = np.zeros((4, 4, 3), np.uint8)
    where = hm.WhereResult({"heatmap_emboss.png": image}, (split,))
    md = "# r\n\n## Findings\n\n1. one.\n2. two.\n\n## All configurations\n\nrest\n"
    files, sentences = hm.with_where({"report.md": md.encode(), "findings.md": b"x"},
                                     ["one.", "two."], where)
    text = files["report.md"].decode()
    assert f"2. two.\n3. {sentences[2]}\n" in text
    assert text.index("## Where the error is") < text.index("## All configurations")
    assert files["findings.md"].decode() == "one.\n\ntwo.\n\n" + sentences[2] + "\n"
    assert files["heatmap_emboss.png"].startswith(b"\x89PNG")


def test_mip_level_pass_goes_one_level_down_when_the_frame_doubles(renderer):
    hm.install(renderer)
    scene = Scene(camera_distance=6.0)
    small = renderer.render(scene, hm.MIP_PASS, (96, 96))[..., 0].astype(int)
    cov_small = renderer.target.read_coverage()
    big = renderer.render(scene, hm.MIP_PASS, (192, 192))[..., 0].astype(int)
    cov_big = renderer.target.read_coverage()
    assert cov_small.sum() > 1000
    # The same surface point: pixel (y, x) of the small frame is (2y, 2x) of the big one.
    both = cov_small & cov_big[::2, ::2] & (small >= 1)
    diff = small[both] - big[::2, ::2][both]
    # floor(λ) near a level's boundary may round either way (derivatives per 2×2 quad,
    # pixel centres a half pixel apart): most points differ by exactly 1, on average 1.
    assert np.mean(diff == 1) > 0.85, np.bincount(diff - diff.min())
    assert abs(diff.mean() - 1) < 0.1, diff.mean()
    levels = small[cov_small]
    assert levels.max() <= 9 and len(np.unique(levels)) >= 2  # a 512² map: levels 0..9


def test_measure_where_writes_a_grid_of_heat_maps(renderer):
    plan = make_plan(quick=True, size=(64, 64))
    plan = dataclasses.replace(plan, views=plan.views[:2])
    where = hm.measure_where(plan)
    assert set(where.images) == set(hm.HEATMAP_FILES)
    assert [s.technique for s in where.splits] == [c.technique for c in hm.TECHNIQUES]
    config = hm.find_config(plan, hm.TECHNIQUES[0])
    view = plan.views[1]
    scene = config.candidate_scene(view)
    hm.install(renderer)
    frames = hm.render_frames(renderer, config, scene, config.reference_scene(view), (64, 64))
    tile = heat_map(frames.reference, frames.candidate, frames.covered)
    grid = where.images["heatmap_dot3.png"]
    # The second tile of the first row, found by its content (below the title, which
    # wraps at this width: three lines).
    found = any(np.array_equal(grid[y:y + 64, x:x + 64], tile)
                for y in range(0, 120) for x in range(60, 80))
    assert found, "the grid does not hold the view's heat map"
    for s in where.splits:
        assert s.total_squares > 0 and sum(s.share(r) for r in hm.REGIONS) == pytest.approx(1)


@pytest.mark.parametrize("w", [64, 128, 384])
def test_grid_text_stays_in_its_tile_and_on_the_image(w):
    """The quick report's 128-pixel tiles cannot hold "grazing: RMSE 3.26 · p99 17 · max
    255" on one line, nor the image the split line: they wrap. No text pixel lies in
    the gaps between tiles or in the right margin (before, labels ran into their
    neighbours and captions off the image); at the full report's 384 pixels every label
    stays on one line."""
    magenta = np.array([255, 0, 255], np.uint8)
    tiles = [(f"{view}: RMSE 13.26 · p99 170 · max 255", np.tile(magenta, (w, w, 1)))
             for view in ("front", "grazing", "far")]
    caption = ("dot3 (cube=64) against reference: where the error is\n"
               "squared error: silhouette 47% (17.4% of pixels), mip transitions 14% "
               "(11.1% of pixels), texture edges 36% (25.7% of pixels), interior 3% "
               "(45.8% of pixels)\nper pixel the largest channel difference, 8-bit levels; "
               "black: neither frame drew the torus")
    grid = hm.grid_image("dot3", tiles, caption)
    gap = max(4, w // 48)
    assert grid.shape[1] == 3 * w + 4 * gap
    text = np.any(grid != hm.BACKGROUND, axis=2)
    assert not text[:, -gap:].any(), "text runs off the image"
    tile_top = np.flatnonzero(np.all(grid[:, gap + w // 2] == magenta, axis=1))[0]
    band = text[tile_top + w:]  # the labels, the colour bar and the caption
    # The colour bar's strip: the first rows almost all coloured (text never is).
    bar_top = np.flatnonzero(band.mean(axis=1) > 0.8)[0]
    for k in range(1, 3):  # the gap after tile k, over the labels' band
        x = k * (w + gap)
        assert not band[:bar_top, x:x + gap].any(), f"a label runs into tile {k + 1}"
    rows = np.flatnonzero(band[:bar_top].any(axis=1))
    label_lines = 1 + np.count_nonzero(np.diff(rows) > 1)  # blank rows between lines
    assert (label_lines == 1) == (w == 384), label_lines


def test_heat_maps_drawn_after_measuring_in_the_same_renderer_are_the_same(renderer):
    """The report draws its heat maps in the renderer that measured every configuration
    (no second context): the grids and splits are those a fresh renderer gives."""
    from bumpdemo.report.measure import run_report

    plan = make_plan(quick=True, size=(48, 48), frames=1)
    plan = dataclasses.replace(plan, views=plan.views[:2])
    fresh = hm.measure_where(plan)
    run_report(plan, renderer=renderer)  # every configuration, in the shared renderer
    shared = hm.measure_where(plan, renderer=renderer)
    assert shared.splits == fresh.splits
    assert shared.images.keys() == fresh.images.keys()
    for name, image in fresh.images.items():
        assert np.array_equal(shared.images[name], image), name


def test_a_heat_map_name_taken_by_a_folder_is_refused_before_measuring(tmp_path):
    from tests.helpers import run_bumpdemo

    out = tmp_path / "rep"
    (out / "heatmap_emboss.png").mkdir(parents=True)
    proc = run_bumpdemo("report", "--quick", "--out", str(out),
                        env={"DISPLAY": None, "WAYLAND_DISPLAY": None})
    lines = proc.stderr.strip().splitlines()
    assert proc.returncode == 2 and len(lines) == 1, proc.stderr
    assert lines[0].startswith("bumpdemo: error: ") and "heatmap_emboss.png" in lines[0]
    assert sorted(p.name for p in out.iterdir()) == ["heatmap_emboss.png"]  # nothing written
