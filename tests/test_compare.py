"""bumpdemo.compare (statistics, tolerance, heat maps) and the ``bumpdemo compare`` command.

The statistics are checked against an independent float64 NumPy computation written
out here; the command run in-process (identical → 0, different → 1 with the
right figures, bad input → 2 and one line). ``shot --diff`` is checked against the
module on frames this process renders itself.
"""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from bumpdemo.compare import (
    DEFAULT_SCALE,
    GOLDEN_TOLERANCE,
    HEAT_RAMP,
    UNCOVERED,
    CompareError,
    Stats,
    Tolerance,
    amplified_diff,
    check_images,
    color_bar,
    heat_lut,
    heat_map,
    heat_map_figure,
    measure,
    measure_edges,
    parse_tolerance,
    pixel_error,
    rmse,
    silhouette_band,
    stats_of_errors,
)
from tests.helpers import png_header_only, run_bumpdemo
from tests.imagecompare import compare_images

ROOT = Path(__file__).resolve().parents[1]


# ---------------------------------------------------------------------------- oracle
def oracle(expected: np.ndarray, actual: np.ndarray, mask: np.ndarray | None = None,
           threshold: int = 2) -> dict[str, float]:
    """The figures in float64, written independently of the module."""
    e = expected.astype(np.float64)
    a = actual.astype(np.float64)
    if mask is None:
        mask = np.ones(expected.shape[:2], bool)
    d = np.abs(e - a)[mask]  # (n, 3)
    if d.shape[0] == 0:
        return dict(pixels=0, mean=0.0, p99=0, max=0, over=0.0, rmse=0.0)
    per_pixel = d.max(axis=1)
    return dict(pixels=d.shape[0], mean=per_pixel.mean(),
                p99=float(np.percentile(per_pixel, 99, method="higher")),
                max=per_pixel.max(), over=float(np.mean(per_pixel > threshold)),
                rmse=float(np.sqrt(np.mean(d ** 2))))


def assert_matches(stats: Stats, want: dict[str, float]) -> None:
    assert stats.pixels == want["pixels"]
    for key in ("mean", "p99", "max", "over", "rmse"):
        assert getattr(stats, key) == pytest.approx(want[key], rel=1e-12, abs=1e-12), key


def pair(rng: np.random.Generator, h: int, w: int, spread: int) -> tuple[np.ndarray, np.ndarray]:
    a = rng.integers(0, 256, (h, w, 3), dtype=np.uint8)
    noise = rng.integers(-spread, spread + 1, (h, w, 3))
    return a, np.clip(a.astype(int) + noise, 0, 255).astype(np.uint8)


# ---------------------------------------------------------------------------- statistics
@pytest.mark.parametrize("seed", range(6))
def test_measure_equals_the_float64_oracle(seed):
    rng = np.random.default_rng(seed)
    h, w = rng.integers(1, 70, 2)
    a, b = pair(rng, h, w, int(rng.integers(0, 60)))
    mask = rng.random((h, w)) < rng.random()
    for m in (None, mask):
        for threshold in (0, 2, 7):
            assert_matches(measure(a, b, m, threshold), oracle(a, b, m, threshold))


def test_statistics_are_symmetric_and_zero_for_equal_pictures():
    rng = np.random.default_rng(1)
    a, b = pair(rng, 20, 30, 9)
    assert measure(a, b) == measure(b, a)
    same = measure(a, a)
    assert (same.mean, same.p99, same.max, same.over, same.rmse) == (0, 0, 0, 0, 0)
    assert same.pixels == 600


def test_no_counted_pixel_is_no_error():
    rng = np.random.default_rng(2)
    a, b = pair(rng, 8, 8, 100)
    s = measure(a, b, np.zeros((8, 8), bool))
    assert (s.pixels, s.mean, s.p99, s.max, s.over, s.rmse) == (0, 0, 0, 0, 0, 0)
    assert s.share_over(0) == 0 and s.quantile(0.5) == 0


def test_pixel_error_is_the_largest_channel_difference():
    a = np.zeros((1, 3, 3), np.uint8)
    b = np.array([[[3, 0, 0], [0, 250, 1], [7, 7, 200]]], np.uint8)
    assert pixel_error(a, b).tolist() == [[3, 250, 200]]
    assert pixel_error(b, a).dtype == np.uint8


def test_histogram_gives_any_threshold_and_quantile():
    rng = np.random.default_rng(3)
    a, b = pair(rng, 40, 50, 30)
    s = measure(a, b)
    per_pixel = np.abs(a.astype(int) - b).max(axis=2).ravel()
    for t in (0, 1, 5, 29, 30, 255):
        assert s.share_over(t) == pytest.approx(np.mean(per_pixel > t))
    for q in (0.0, 0.5, 0.9, 0.99, 0.999, 1.0):
        assert s.quantile(q) == np.percentile(per_pixel, 100 * q, method="higher")
    assert sum(s.histogram) == s.pixels


def test_stats_of_errors_equals_measure():
    rng = np.random.default_rng(4)
    a, b = pair(rng, 30, 20, 40)
    mask = rng.random((30, 20)) < 0.6
    d = a.astype(np.int64) - b
    squares = int((d[mask] ** 2).sum())
    assert stats_of_errors(pixel_error(a, b), squares, mask) == measure(a, b, mask)


def test_region_shares_of_the_squared_error_add_up():
    rng = np.random.default_rng(5)
    a, b = pair(rng, 30, 30, 20)
    region = rng.random((30, 30)) < 0.3
    parts = measure(a, b, region).sum_squares + measure(a, b, ~region).sum_squares
    assert parts == measure(a, b).sum_squares
    assert rmse(a, b, region) == measure(a, b, region).rmse


def test_sizes_that_differ_are_one_line_naming_both():
    a = np.zeros((4, 5, 3), np.uint8)
    b = np.zeros((6, 7, 3), np.uint8)
    with pytest.raises(CompareError, match="expected is 5x4, actual is 7x6"):
        measure(a, b)
    with pytest.raises(CompareError, match="mask"):
        measure(a, a, np.ones((5, 4), bool))
    with pytest.raises(CompareError, match="RGB uint8"):
        measure(a.astype(np.float32), a)


# ---------------------------------------------------------------------------- tolerance
def old_golden_rule(actual: np.ndarray, expected: np.ndarray) -> bool:
    """tests/imagecompare.py before bumpdemo.compare, verbatim in substance."""
    diff = np.abs(actual.astype(np.int16) - expected.astype(np.int16))
    per_pixel = diff.max(axis=-1)
    return float(np.mean(per_pixel <= 2)) >= 0.999 and int(per_pixel.max()) <= 32


@pytest.mark.parametrize("over, worst", [(262, 32), (263, 32), (0, 33), (262, 3), (100, 40)])
def test_golden_tolerance_is_the_old_golden_rule(over, worst):
    rng = np.random.default_rng(over + worst)
    a = rng.integers(40, 200, (512, 512, 3), dtype=np.uint8)  # 262144 pixels: 262.1 is 0.1 %
    b = a.copy()
    flat = b.reshape(-1, 3)
    picks = rng.choice(flat.shape[0], over + 1, replace=False)
    flat[picks[:-1], 1] += 3  # just over the threshold
    flat[picks[0], 0] += worst - 3 if over else 0
    flat[picks[-1], 2] += 2  # within it
    if not over:
        flat[picks[-1], 2] += worst - 2
    accepted = GOLDEN_TOLERANCE.accepts(measure(a, b))
    assert accepted == old_golden_rule(b, a)
    assert compare_images(b, a).ok == accepted
    assert accepted == (over <= 262 and worst <= 32)


def test_tolerance_failures_name_each_limit():
    a = np.zeros((10, 100, 3), np.uint8)
    b = a.copy()
    b[0, 0] = 50
    stats, failures = check_images(a, b, parse_tolerance("mean=0.01,p99=1,max=40,over=0.05%"))
    assert (stats.max, stats.mean, stats.p99) == (50, 0.05, 0)
    assert failures == ("mean 0.05 > 0.01", "max 50 > 40", "0.10% of pixels over 2 > 0.05%")
    assert check_images(a, b, Tolerance(max=50, over=0.001, p99=0))[1] == ()
    assert check_images(a, b, Tolerance(over=0.01, threshold=50))[1] == ()
    assert Tolerance().accepts(measure(a, b))  # no limit


@pytest.mark.parametrize("text, want", [
    ("mean=1,p99=4,max=32", Tolerance(mean=1, p99=4, max=32)),
    (" max = 32 , over = 0.1% ", Tolerance(max=32, over=0.001)),
    ("over=0.001,threshold=5", Tolerance(over=0.001, threshold=5)),
    ("rmse=.5", Tolerance(rmse=0.5)),
    ("p99=0", Tolerance(p99=0)),
])
def test_parse_tolerance(text, want):
    got = parse_tolerance(text)
    assert got == want
    assert parse_tolerance(str(got)) == got


def test_golden_tolerance_is_spelled_the_project_way():
    assert str(GOLDEN_TOLERANCE) == "max=32,over=0.1%,threshold=2"
    assert parse_tolerance("max=32,over=0.1%") == GOLDEN_TOLERANCE


@pytest.mark.parametrize("text", ["", " ", "mean", "mean=", "mean=-1", "mean=nan", "mean=inf",
                                  "mean=1e3", "mean=1,mean=2", "speed=1", "over=2",
                                  "over=101%", "threshold=1.5", "threshold=256",
                                  "max=32;p99=4", "max=0x20", "max=١"])
def test_bad_tolerances_are_one_line_errors(text):
    with pytest.raises(CompareError) as err:
        parse_tolerance(text)
    assert "\n" not in str(err.value)


# ---------------------------------------------------------------------------- pictures
def test_heat_lut_follows_the_ramp_and_saturates():
    for scale in (1, 8, DEFAULT_SCALE, 255):
        lut = heat_lut(scale)
        assert lut.shape == (256, 3) and lut.dtype == np.uint8
        assert tuple(lut[0]) == HEAT_RAMP[0][1]
        assert (lut[scale:] == HEAT_RAMP[-1][1]).all()
    lut = heat_lut(32)
    for pos, color in HEAT_RAMP:  # 32 levels put every stop on a whole level
        assert tuple(lut[round(pos * 32)]) == color
    with pytest.raises(CompareError):
        heat_lut(0)


def test_heat_map_colours_the_pixel_error_and_blacks_out_the_rest():
    rng = np.random.default_rng(6)
    a, b = pair(rng, 16, 24, 50)
    mask = rng.random((16, 24)) < 0.5
    heat = heat_map(a, b, mask)
    errors = np.abs(a.astype(int) - b).max(axis=2)
    assert (heat[mask] == heat_lut()[errors[mask]]).all()
    assert (heat[~mask] == UNCOVERED).all()
    assert (heat_map(a, b) == heat_lut()[errors]).all()


def test_heat_map_figure_is_the_heat_map_over_bar_and_caption():
    rng = np.random.default_rng(7)
    a, b = pair(rng, 60, 200, 20)
    fig = heat_map_figure(a, b, caption="a caption that is long enough to wrap at this "
                                        "width once or twice, to see that it does")
    assert fig.dtype == np.uint8 and fig.shape[1] == 200 and fig.shape[0] > 60
    assert (fig[:60] == heat_map(a, b)).all()
    bar = color_bar(200)
    assert (fig[60:60 + bar.shape[0]] == bar).all()
    assert fig[60 + bar.shape[0]:].std() > 5  # the caption was drawn


def test_color_bar_shows_the_ramp_left_to_right():
    bar = color_bar(300)
    row = bar[bar.shape[0] // 5]  # through the strip
    index = {tuple(c): k for k, c in reversed(list(enumerate(heat_lut()[:DEFAULT_SCALE + 1])))}
    levels = [index[tuple(c)] for c in row if tuple(c) in index]
    assert len(levels) > 250  # the strip is (nearly) the bar's width
    assert levels[0] == 0 and levels[-1] == DEFAULT_SCALE
    assert all(np.diff(levels) >= 0)


def test_amplified_diff():
    a = np.zeros((1, 2, 3), np.uint8)
    b = np.array([[[1, 2, 3], [40, 0, 255]]], np.uint8)
    assert amplified_diff(a, b).tolist() == [[[8, 16, 24], [255, 0, 255]]]


# ---------------------------------------------------------------------------- the command
def run_cli(*args: str, cwd: Path | None = None, stdin: bytes | None = None
            ) -> subprocess.CompletedProcess[bytes]:
    """``bumpdemo ARGS`` in-process (tests.helpers.run_bumpdemo), bytes out."""
    return run_bumpdemo(*args, cwd=cwd, stdin=stdin, text=False)


def one_line_error(proc: subprocess.CompletedProcess[bytes], needle: str) -> str:
    err = proc.stderr.decode()
    assert proc.returncode == 2, (proc.returncode, err)
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err, err
    assert needle in lines[0], lines[0]
    assert proc.stdout == b""
    return lines[0]


def save(path: Path, image: np.ndarray) -> Path:
    Image.fromarray(image).save(path)
    return path


@pytest.fixture
def pictures(tmp_path):
    rng = np.random.default_rng(8)
    a, b = pair(rng, 48, 64, 12)
    b[5, 7] = 255 - a[5, 7]  # one far pixel
    return save(tmp_path / "expected.png", a), save(tmp_path / "actual.png", b), a, b


@pytest.mark.parametrize("command, option", [("compare", b"--tolerance"), ("shot", b"--diff")])
def test_help(command, option):
    proc = run_cli(command, "--help")
    assert proc.returncode == 0 and option in proc.stdout
    assert proc.stderr == b""


def test_identical_pictures_exit_0(pictures):
    expected, _, a, _ = pictures
    proc = run_cli("compare", str(expected), str(expected))
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.decode().splitlines()
    assert len(lines) == 1 and "max 0," in lines[0] and "within" in lines[0]
    assert proc.stderr == b""


def test_different_pictures_exit_1_with_the_right_figures(pictures):
    expected, actual, a, b = pictures
    proc = run_cli("compare", str(expected), str(actual), "--json")
    assert proc.returncode == 1, proc.stderr
    got = json.loads(proc.stdout)
    want = oracle(a, b)
    for key, value in want.items():
        assert got[key] == pytest.approx(value, rel=1e-12), key
    assert got["ok"] is False and got["tolerance"] == "max=32,over=0.1%,threshold=2"
    assert got["failures"] and got["diff"] is None
    line = run_cli("compare", str(expected), str(actual)).stdout.decode()
    assert line.count("\n") == 1 and "OUTSIDE" in line and f"max {int(want['max'])}," in line


def test_a_loose_enough_tolerance_exits_0(pictures):
    expected, actual, a, b = pictures
    want = oracle(a, b)
    loose = f"mean={want['mean'] + 0.01:.3f},p99={want['p99']:.0f},max={want['max']:.0f}"
    assert run_cli("compare", str(expected), str(actual), "--tolerance", loose).returncode == 0
    tight = f"mean={want['mean'] - 0.01:.3f}"
    proc = run_cli("compare", str(expected), str(actual), "--tolerance", tight)
    assert proc.returncode == 1 and b"mean" in proc.stdout.split(b"OUTSIDE")[1]


def test_mask_counts_only_its_light_pixels(pictures, tmp_path):
    expected, actual, a, b = pictures
    rng = np.random.default_rng(9)
    grey = np.where(rng.random(a.shape[:2]) < 0.4, 255, 0).astype(np.uint8)
    grey[5, 7] = 0  # the far pixel is outside the mask
    mask = save(tmp_path / "mask.png", grey)
    proc = run_cli("compare", str(expected), str(actual), "--mask", str(mask), "--json")
    got = json.loads(proc.stdout)
    want = oracle(a, b, grey >= 128)
    for key, value in want.items():
        assert got[key] == pytest.approx(value, rel=1e-12), key
    assert got["mask"] == str(mask)


def test_out_writes_the_heat_map(pictures, tmp_path):
    expected, actual, a, b = pictures
    out = tmp_path / "diff.png"
    proc = run_cli("compare", str(expected), str(actual), "--out", str(out))
    assert proc.returncode == 1
    fig = np.asarray(Image.open(out).convert("RGB"))
    errors = np.abs(a.astype(int) - b).max(axis=2)
    assert fig.shape[1] == 64 and (fig[:48] == heat_lut()[errors]).all()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["actual.png", "diff.png",
                                                           "expected.png"]


def test_stdin_is_one_of_the_inputs(pictures):
    expected, actual, a, b = pictures
    proc = run_cli("compare", str(expected), "-", "--json", stdin=actual.read_bytes())
    assert proc.returncode == 1 and json.loads(proc.stdout)["actual"] == "stdin"


def test_sizes_that_differ_exit_2_naming_both(pictures, tmp_path):
    expected, _, _, _ = pictures
    small = save(tmp_path / "small.png", np.zeros((10, 20, 3), np.uint8))
    line = one_line_error(run_cli("compare", str(expected), str(small)), "sizes differ")
    assert "64x48" in line and "20x10" in line
    mask = save(tmp_path / "m.png", np.zeros((10, 20), np.uint8))
    one_line_error(run_cli("compare", str(expected), str(expected), "--mask", str(mask)),
                   "20x10")


def test_out_may_not_be_an_input(pictures, tmp_path):
    expected, actual, _, _ = pictures
    before = expected.read_bytes()
    (tmp_path / "link.png").symlink_to(expected)
    os.link(actual, tmp_path / "hard.png")
    for out, what in ((expected, "EXPECTED"), (tmp_path / "link.png", "EXPECTED"),
                      (tmp_path / "hard.png", "ACTUAL"),
                      (tmp_path / "." / "actual.png", "ACTUAL")):
        one_line_error(run_cli("compare", str(expected), str(actual), "--out", str(out)),
                       f"is the input {what}")
    assert expected.read_bytes() == before


@pytest.mark.parametrize("case", ["missing", "text", "truncated", "huge", "folder", "fifo",
                                  "sixteen", "tolerance", "both-stdin", "out-folder",
                                  "out-json-stdout", "out-device", "usage"])
def test_bad_input_exits_2_with_one_line(pictures, tmp_path, case):
    expected, actual, a, _ = pictures
    e, x = str(expected), str(actual)
    args, needle = {
        "missing": ([e, str(tmp_path / "nope.png")], "no such file"),
        "text": ([e, "notes.txt"], "not an image"),
        "truncated": ([e, "cut.png"], "damaged or truncated"),
        "huge": ([e, "huge.png"], "pixel limit"),
        "folder": ([e, str(tmp_path)], "folder"),
        "fifo": ([e, "fifo.png"], "FIFO"),
        "sixteen": ([e, "sixteen.png"], "8-bit"),
        "tolerance": ([e, x, "--tolerance", "max=lots"], "--tolerance"),
        "both-stdin": (["-", "-"], "only one input can be stdin"),
        "out-folder": ([e, x, "--out", str(tmp_path / "no" / "d.png")], "does not exist"),
        "out-json-stdout": ([e, x, "--out", "-", "--json"], "stdout"),
        "out-device": ([e, x, "--out", "/dev/null"], "character device"),
        "usage": ([e], "ACTUAL"),
    }[case]
    (tmp_path / "notes.txt").write_text("hello\n")
    (tmp_path / "cut.png").write_bytes(expected.read_bytes()[:-40])
    (tmp_path / "huge.png").write_bytes(png_header_only(100_000, 100_000))
    os.mkfifo(tmp_path / "fifo.png")
    Image.fromarray(np.full((48, 64), 300, np.uint16)).save(tmp_path / "sixteen.png")
    one_line_error(run_cli("compare", *args, cwd=tmp_path, stdin=b""), needle)
    assert not (tmp_path / "no").exists()


# ---------------------------------------------------------------------------- shot --diff
def test_shot_diff_is_the_heat_map_of_the_two_frames(renderer, tmp_path):
    from bumpdemo import Scene

    size = (96, 80)
    scene = Scene()
    ref = renderer.render(scene, "reference", size)
    covered = renderer.target.read_coverage()
    dot3 = renderer.render(scene, "dot3", size)
    covered = covered | renderer.target.read_coverage()
    out = tmp_path / "d.png"
    proc = run_cli("shot", "--technique", "dot3", "--diff", "--size", "96x80", "--out",
                   str(out))
    assert proc.returncode == 0, proc.stderr
    fig = np.asarray(Image.open(out).convert("RGB"))
    assert fig.shape[1] == 96 and fig.shape[0] > 80
    assert (fig[:80] == heat_map(ref, dot3, covered)).all()
    assert (fig[:80][~covered] == UNCOVERED).all() and covered.mean() > 0.2
    assert (fig[:80][covered] != UNCOVERED).any(axis=-1).all()


def test_shot_diff_against_another_technique_and_the_sheet(tmp_path):
    from bumpdemo.techniques import TECHNIQUES

    one = tmp_path / "one.png"
    proc = run_cli("shot", "--technique", "emboss", "--diff", "dot3", "--size", "64x64",
                   "--out", str(one))
    assert proc.returncode == 0, proc.stderr
    sheet = tmp_path / "sheet.png"
    proc = run_cli("shot", "--diff", "--size", "64x64", "--out", str(sheet))
    assert proc.returncode == 0, proc.stderr
    img = np.asarray(Image.open(sheet).convert("RGB"))
    columns = min(len(TECHNIQUES) - 1, 3)
    assert img.shape[1] > columns * 64 and img.std() > 5
    lut = {tuple(c) for c in heat_lut()}
    colours = {tuple(c) for c in img.reshape(-1, 3)[::7]}
    assert len(colours & lut) > 10  # heat-map colours, not pictures


@pytest.mark.parametrize("args, needle", [
    (["--technique", "dot3", "--diff", "dot3"], "with itself"),
    (["--technique", "dot3", "--diff", "phong"], "phong"),
])
def test_shot_diff_errors(tmp_path, args, needle):
    proc = run_cli("shot", "--size", "16x16", "--out", str(tmp_path / "x.png"), *args)
    one_line_error(proc, needle)
    assert not (tmp_path / "x.png").exists()


def test_the_readme_ci_example_runs_as_written(tmp_path):
    import re
    import shlex

    text = (ROOT / "README.md").read_text(encoding="utf-8")
    block = re.search(r"<!-- ci-example -->\n```sh\n(.*?)```", text, re.S)
    assert block, "README lost its CI example"
    lines = [line.split("#")[0].split() for line in block.group(1).splitlines()]
    assert len(lines) == 3 and [w[:2] for w in lines] == [["bumpdemo", "shot"]] * 2 + [
        ["bumpdemo", "compare"]]
    for words in lines:
        proc = run_cli(*shlex.split(" ".join(words[1:])), cwd=tmp_path)
        assert proc.returncode == 0, (words, proc.stderr)
    assert (tmp_path / "diff.png").stat().st_size > 0
    assert b"within" in proc.stdout


@pytest.mark.parametrize("shape", [(9, 11), (9, 11, 3), (9, 11, 4)])
def test_the_tests_wrapper_keeps_the_old_rule_for_any_channels(shape):
    rng = np.random.default_rng(len(shape) + shape[-1])
    a = rng.integers(0, 256, shape, dtype=np.uint8)
    for spread in (0, 2, 3, 40):
        b = np.clip(a.astype(int) + rng.integers(-spread, spread + 1, shape), 0, 255
                    ).astype(np.uint8)
        diff = np.abs(b.astype(int) - a)
        per_pixel = diff.max(axis=-1) if diff.ndim == 3 else diff
        old = float(np.mean(per_pixel <= 2)) >= 0.999 and per_pixel.max() <= 32
        result = compare_images(b, a)
        assert result.ok == old and result.max_diff == per_pixel.max()
        assert result.within == pytest.approx(np.mean(per_pixel <= 2))


# ---------------------------------------------------------------------------- silhouette
def _band_oracle(a: np.ndarray, b: np.ndarray, band: int,
                 contour: np.ndarray | None = None) -> np.ndarray:
    """Pixels either mask covers whose square neighbourhood of radius ``band`` holds a
    pixel that not both cover (or of ``contour``), by brute force over every pixel."""
    both = a & b if contour is None else a & b & ~contour
    out = np.zeros_like(a)
    for y, x in zip(*np.nonzero(a | b), strict=True):
        window = both[max(0, y - band):y + band + 1, max(0, x - band):x + band + 1]
        out[y, x] = not window.all()
    return out


def _discs(size: int = 40) -> tuple[np.ndarray, np.ndarray]:
    y, x = np.mgrid[:size, :size]
    a = (x - 20) ** 2 + (y - 20) ** 2 <= 12 ** 2
    b = (x - 21) ** 2 + (y - 19) ** 2 <= 12 ** 2  # the same outline, shifted
    return a, b


@pytest.mark.parametrize("band", [0, 1, 2, 3])
def test_silhouette_band_is_the_pixels_near_where_not_both_cover(band):
    a, b = _discs()
    assert np.array_equal(silhouette_band(a, b, band), _band_oracle(a, b, band))
    contour = np.zeros_like(a)
    contour[20, 14:26] = True  # an occlusion contour across the middle
    got = silhouette_band(a, b, band, contour)
    assert np.array_equal(got, _band_oracle(a, b, band, contour))


def test_edge_split_separates_a_silhouette_error_from_the_inside():
    """The outline's pixels are 90 levels off, the inside's 6 in one channel: the
    figures of each region are its own (float64 oracle), the max of all pixels is the
    silhouette's, the inside's is 6."""
    a, b = _discs()
    expected = np.full((*a.shape, 3), 40, np.uint8)
    actual = expected.copy()
    edge = _band_oracle(a, b, 2)
    inside = (a | b) & ~edge
    actual[inside, 1] += 6
    rim = edge & ~(a & b)  # one frame only: where the outlines disagree
    actual[rim] += 90
    split = measure_edges(expected, actual, a, b)
    for stats, mask in ((split.all, a | b), (split.silhouette, edge), (split.inside, inside)):
        want = oracle(expected, actual, mask)
        assert stats.pixels == want["pixels"] and stats.max == want["max"]
        assert stats.rmse == pytest.approx(want["rmse"], rel=1e-12)
    assert split.all.max == split.silhouette.max == 90 and split.inside.max == 6
    assert split.inside.rmse == pytest.approx(6 / np.sqrt(3))
    assert split.inside.pixels + split.silhouette.pixels == split.all.pixels
    assert "inside the silhouette RMSE 3.46" in split.summary()
