"""``bumpdemo report``: the quick run end to end, its orderings, and the pieces alone.

The end-to-end test runs ``bumpdemo report --quick`` once (about ten seconds) in a
subprocess, exactly as a person would, and checks the CSV is complete and tells the
expected story: bigger cube maps are more accurate, signed mipmaps beat naive ones
on the minified torus, the reference matches itself, the error budget's steps add up
to each technique's error and finer meshes are more accurate. The pure pieces (error
statistics, Pareto front, memory accounting, budget, sweep, outputs) are tested on
small inputs.
"""

from __future__ import annotations

import csv
import io
import math
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from bumpdemo.cli.report import README_BEGIN, README_END
from bumpdemo.report import speed
from bumpdemo.report.analysis import (
    FINDINGS,
    findings,
    pareto_front,
    summarise,
    tessellation,
)
from bumpdemo.report.cases import (
    BUDGET,
    FAR,
    SWEEP_GROUP,
    VIEWS,
    Config,
    Plan,
    View,
    all_configs,
    plan,
    sweep,
    tessellation_sweep,
    views,
)
from bumpdemo.report.measure import (
    Measurement,
    Report,
    accuracy,
    capture,
    error_stats,
    gl_memory,
    keeping_every_slot,
    recording_slots,
    texture_bytes,
)
from bumpdemo.report.plots import plot_png, sweep_png
from bumpdemo.report.text import (
    CSV_COLUMNS,
    csv_text,
    markdown_text,
    with_timings,
    write_report,
)
from bumpdemo.techniques import TECHNIQUES
from tests.helpers import run_bumpdemo, run_process

ROOT = Path(__file__).resolve().parents[1]


def run_cli(*args: str) -> subprocess.CompletedProcess[str]:
    path = os.pathsep.join(filter(None, [str(ROOT), os.environ.get("PYTHONPATH")]))
    env = dict(os.environ, PYTHONPATH=path, MPLBACKEND="Agg")
    return run_process([sys.executable, "-m", "bumpdemo", *args], capture_output=True,
                       text=True, env=env, timeout=120)


# ---- the quick report, end to end ------------------------------------------------------
@pytest.fixture(scope="module")
def quick(tmp_path_factory: pytest.TempPathFactory, make_renderer
          ) -> tuple[Path, subprocess.CompletedProcess, list[dict[str, str]]]:
    with make_renderer():  # skip without GL (fail under CI=true)
        pass
    base = tmp_path_factory.mktemp("report")
    out = base / "nested" / "out"  # created by the command
    # A README and its docs/speed.md with the report's blocks: --readme rewrites both.
    (base / "docs").mkdir()
    (base / "README.md").write_text(f"# x\n{README_BEGIN}\nold\n{README_END}\n"
                                    f"{speed.BEGIN}\nold\n{speed.END}\n", encoding="utf-8")
    (base / "docs" / "speed.md").write_text(f"# s\n{speed.BEGIN}\nold\n{speed.END}\nend\n",
                                            encoding="utf-8")
    proc = run_cli("report", "--quick", "--out", str(out), "--readme", str(base / "README.md"))
    assert proc.returncode == 0, proc.stderr
    with (out / "report.csv").open(newline="") as fh:
        rows = list(csv.DictReader(fh))
    return out, proc, rows


def _row(rows: list[dict[str, str]], technique: str, setting: str, view: str = "all"
         ) -> dict[str, str]:
    found = [r for r in rows if (r["technique"], r["setting"], r["view"]) ==
             (technique, setting, view)]
    assert len(found) == 1, (technique, setting, view)
    return found[0]


def test_quick_report_writes_every_output(quick):
    out, proc, _ = quick
    for name in ("report.csv", "report.md", "findings.md"):
        assert (out / name).is_file() and str(out / name) in proc.stdout
    md = (out / "report.md").read_text()
    assert "### dot3" in md and "### emboss" in md and "**" in md  # grouped, front in bold
    assert "## Error budget" in md and "## Tessellation sweep" in md
    assert "llvmpipe" in md or "GL:" in md  # the machine is stated
    # The rows' findings, then the budgets' (two: the article's techniques, the texture
    # shaders') and the heat maps' (they need renders).
    assert len((out / "findings.md").read_text().strip().split("\n\n")) == len(FINDINGS) + 3
    for name in ("heatmap_dot3.png", "heatmap_emboss.png", "heatmap_perpixel.png"):
        assert (out / name).is_file() and f"]({name})" in md  # where the error is
    assert "## Where the error is" in md
    plots = ("error_vs_time.png", "error_budget.png", "tessellation.png")
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        assert not any((out / name).exists() for name in plots)
        hint = [line for line in proc.stderr.splitlines() if "bumpdemo[report]" in line]
        assert len(hint) == 1
    else:
        from PIL import Image

        for name in plots:
            with Image.open(out / name) as img:
                assert img.format == "PNG" and min(img.size) > 300, name


def test_quick_report_plots_have_no_clashing_labels(quick):
    """The plots drawn from the rows, rebuilt from the quick run's CSV: labels apart and inside
    (tests/test_report_plots.py does the same on the committed full run)."""
    pytest.importorskip("matplotlib")
    from bumpdemo.report.plots import _pyplot, error_time_figure, sweep_figure
    from tests.helpers import check_layout, check_plain_ticks, summaries_from_csv

    out, _, _ = quick
    summaries = summaries_from_csv(out / "report.csv")
    plt = _pyplot()
    for make in (error_time_figure, sweep_figure):  # the budget's: test_report_plots.py
        fig = make(plt, summaries, "bumpdemo: quick (128×128, llvmpipe (LLVM 15.0.6))")
        try:
            check_layout(fig)
            check_plain_ticks(fig)
        finally:
            plt.close(fig)


def test_quick_report_prints_one_progress_line_per_configuration(quick):
    _, proc, _ = quick
    configs = all_configs(quick=True)
    lines = [line for line in proc.stderr.splitlines() if line.startswith("[")]
    assert len(lines) == len(configs)
    assert lines[-1].startswith(f"[{len(configs)}/{len(configs)}]")
    assert all("rmse" in line and " ms" in line for line in lines)
    # The first configuration also opens the context and compiles: no estimate from it.
    assert lines[0].endswith("(estimating time left)"), lines[0]
    assert all(re.search(r"\(about [\d.]+ (s|min) left\)$", line) for line in lines[1:]), lines
    assert lines[-1].endswith("(about 0.0 s left)")  # the estimate reaches the end


def test_csv_has_every_technique_view_and_setting(quick):
    _, _, rows = quick
    assert tuple(rows[0]) == CSV_COLUMNS
    assert set(TECHNIQUES) <= {r["technique"] for r in rows}
    configs = all_configs(quick=True)
    expected_views = {v.name for v in views(quick=True)} | {"all"}
    for c in configs:
        got = {r["view"] for r in rows if (r["technique"], r["setting"]) == (c.technique,
                                                                          c.label)}
        assert got == expected_views, c.name
    assert len(rows) == len(configs) * len(expected_views)
    settings = " ".join(r["settings"] for r in rows)
    for needle in ("cube_size=8", "cube_size=256", "cube_map=off", "mipmaps=naive",
                   "mipmaps=none", "precision=geforce", "profile=geforce256",
                   "candidate.shininess=8.0", "emboss_path=multitexture",
                   "emboss_strength=0.04", "rings=16", "specular=off"):
        assert needle in settings, needle


def test_csv_numbers_are_finite_and_sane(quick):
    _, _, rows = quick
    for r in rows:
        for column in ("rmse", "p99", "frame_ms"):
            value = float(r[column])
            assert math.isfinite(value) and value >= 0, (column, r)
        assert float(r["frame_ms"]) > 0 and int(r["covered_px"]) > 0
        assert int(r["gl_bytes"]) == int(r["texture_bytes"]) + int(r["buffer_bytes"]) > 0
        assert (r["width"], r["height"]) == ("128", "128")
    aggregates = [r for r in rows if r["view"] == "all"]
    assert {r["pareto"] for r in aggregates} <= {"0", "1"} and any(
        r["pareto"] == "1" for r in aggregates)
    assert all(r["pareto"] == "0" for r in aggregates
               if r["technique"] in ("reference", "wireframe"))


def test_quick_report_orderings(quick):
    _, _, rows = quick

    def rmse(technique: str, setting: str, view: str = "all") -> float:
        return float(_row(rows, technique, setting, view)["rmse"])

    for view in [v.name for v in views(quick=True)] + ["all"]:
        assert rmse("reference", "self", view) == 0.0
        assert float(_row(rows, "reference", "self", view)["p99"]) == 0.0
    assert rmse("dot3", "cube=8") > rmse("dot3", "cube=256")
    assert rmse("dot3", "mip=naive", "far") > rmse("dot3", "cube=64", "far")  # signed
    assert rmse("dot3", "mip=none", "far") > rmse("dot3", "mip=naive", "far")
    assert rmse("dot3", "cube=64") < rmse("emboss", "k=0.01") < rmse("textured", "no bumps")
    assert rmse("dot3", "geforce256") > rmse("dot3", "cube=64")  # exponent 8 vs 32
    assert rmse("dot3", "mesh=16x8") > rmse("dot3", "cube=64")
    # Against the exact torus, the mesh's faceting is most of dot3's error.
    assert 0 < rmse("perpixel", "mesh=64x32") < rmse("dot3", "cube=64")
    for technique in ("perpixel", "dot3", "emboss"):
        assert rmse(technique, "mesh=8x4") > rmse(technique, "mesh=128x64")
    # GL memory: a bigger cube map costs more; emboss builds no normal or cube map.
    mem = {s: int(_row(rows, "dot3", s)["texture_bytes"]) for s in ("cube=8", "cube=256")}
    assert mem["cube=256"] - mem["cube=8"] == 6 * (256**2 - 8**2) * 3
    assert int(_row(rows, "emboss", "k=0.01")["texture_bytes"]) < int(
        _row(rows, "dot3", "cube=8")["texture_bytes"])


def test_quick_times_are_labelled_indicative(quick):
    """A quick run's times are a median of 3 frames: every CSV row, report.md and the
    findings say they only indicate, and the sweep finding leaves speed out."""
    out, _, rows = quick
    assert {r["times"] for r in rows} == {"indicative"}
    # 3 frames: no interval, nothing settles (the floor, timed between every segment of
    # the round, has more frames).
    assert all(r["settled"] == "0" and r["ms_low"] == "" for r in rows
               if r["timed_as"] != "textured no bumps")
    assert all(r["gl_renderer"] and re.fullmatch(r"(\d+\.\d\d ){2}\d+\.\d\d",
                                                 r["load_before"]) for r in rows)
    md = (out / "report.md").read_text()
    assert "**Times are indicative only**" in md and "Load average (1, 5, 15 min)" in md
    found = (out / "findings.md").read_text().split("\n\n")
    assert "Indicative frame times (a quick run" in found[0]
    sweep = next(f for f in found if f.startswith("Over tori"))
    assert " ms" not in sweep


def test_rows_of_one_setup_share_one_timing(quick):
    """dot3 cube=64 and the sweep's dot3 mesh=64x32 draw the same frames: timed once,
    both rows carry the very same numbers, and say whose they are."""
    _, _, rows = quick
    columns = ("frame_ms", "frames", "settled", "ms_low", "ms_high", "floor_ratio",
               "ratio_low", "ratio_high", "timed_as", "rmse", "p99")
    for view in [v.name for v in views(quick=True)] + ["all"]:
        for main, sweep_row in ((("dot3", "cube=64"), ("dot3", "mesh=64x32")),
                                (("emboss", "k=0.01"), ("emboss", "mesh=64x32"))):
            a, b = _row(rows, *main, view), _row(rows, *sweep_row, view)
            assert [a[c] for c in columns] == [b[c] for c in columns], (main, view)
            assert b["timed_as"] == " ".join(main)
    floor = [r for r in rows if (r["technique"], r["setting"]) == ("textured", "no bumps")]
    assert all(r["floor_ratio"] == "1.0000" for r in floor)


def test_every_speed_figure_is_the_csvs(quick):
    """The findings, the README's speed sentence and docs/speed.md's table: one CSV."""
    out, _, _ = quick
    speeds = speed.speeds_from_csv((out / "report.csv").read_text())
    said = speed.sentence(speeds)
    assert said in (out / "findings.md").read_text().split("\n\n")[0]
    readme = (out.parent.parent / "README.md").read_text()
    assert speed.block_of(readme) == f"{said} The table: [docs/speed.md](docs/speed.md)."
    assert "1. Against the exact" in readme  # the findings block too
    doc = (out.parent.parent / "docs" / "speed.md").read_text()
    assert speed.block_of(doc) == speed.speed_block(speeds, "nested/out/report.csv")
    assert doc.startswith("# s\n") and doc.endswith("\nend\n")
    assert "dot3 costs" in said and "indicative only" in speed.block_of(doc)


# ---- CLI errors (no GL needed: they happen before any rendering) --------------------------
def _one_line_error(proc: subprocess.CompletedProcess[str], needle: str) -> None:
    assert proc.returncode == 2, (proc.returncode, proc.stderr)
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0] and "Traceback" not in proc.stderr, lines


def test_out_that_is_a_file_is_an_error(tmp_path):
    target = tmp_path / "report"
    target.write_text("not a folder")
    _one_line_error(run_bumpdemo("report", "--quick", "--out", str(target)), "is a file")
    assert target.read_text() == "not a folder"


@pytest.mark.parametrize("args, needle", [(("--frames", "0"), "frames must be"),
                                          (("--frames", "many"), "whole number"),
                                          (("--size", "big"), "size must look like")])
def test_bad_arguments(tmp_path, args, needle):
    _one_line_error(run_bumpdemo("report", "--quick", "--out", str(tmp_path), *args), needle)


# ---- measurement pieces -----------------------------------------------------------------------
def test_error_stats_known_values():
    ref = np.zeros((2, 50, 3), np.uint8)
    cand = ref.copy()
    cand[0, :, 0] = 10  # 50 pixels off by 10 in one channel
    cand[1, 0] = 200  # one pixel off by 200 in all channels
    covered = np.ones((2, 50), bool)
    rmse, p99 = error_stats(ref, cand, covered)
    assert rmse == pytest.approx(math.sqrt((50 * 100 + 3 * 200**2) / 300))
    assert p99 == 200.0  # 'higher': the 99th percentile of 100 pixels is a real pixel
    covered[1, 0] = False
    assert error_stats(ref, cand, covered)[1] == 10.0
    assert error_stats(ref, cand, np.zeros((2, 50), bool)) == (0.0, 0.0)
    with pytest.raises(ValueError):
        error_stats(ref, cand[:1], covered)


def test_pareto_front():
    pts = [(1.0, 10.0), (2.0, 5.0), (3.0, 5.0), (2.5, 1.0), (4.0, 1.0), (1.0, 10.0)]
    # (3, 5) is dominated by (2, 5); (4, 1) by (2.5, 1); equal points both stay.
    assert pareto_front(pts) == [0, 1, 3, 5]
    assert pareto_front([]) == []


def test_texture_and_buffer_bytes(gl_ctx):
    import moderngl

    plain = gl_ctx.texture((8, 4), 4)
    mipped = gl_ctx.texture((8, 4), 4)
    mipped.build_mipmaps()
    floats = gl_ctx.texture((4, 4), 3, dtype="f4")
    cube = gl_ctx.texture_cube((8, 8), 3)
    buf = gl_ctx.buffer(reserve=100)
    try:
        assert texture_bytes(plain) == 8 * 4 * 4
        assert mipped.filter[0] == moderngl.LINEAR_MIPMAP_LINEAR
        assert texture_bytes(mipped) == (32 + 8 + 2 + 1) * 4  # 8×4, 4×2, 2×1, 1×1
        assert texture_bytes(floats) == 16 * 3 * 4
        assert texture_bytes(cube) == 6 * 64 * 3
        nested = {"a": (plain, buf), "b": [plain, np.zeros(1000)], "c": cube}
        assert gl_memory(nested) == (128 + 1152, 100)  # plain once; arrays are CPU data
    finally:
        for obj in (plain, mipped, floats, cube, buf):
            obj.release()


def test_recording_slots_sees_what_each_technique_reads(renderer):
    from bumpdemo.gl.context import make_current

    make_current(renderer.ctx)
    scene = VIEWS[0].scene()
    size = (32, 32)
    resources = renderer.resources
    for technique, changes, wanted, unwanted in [
        ("dot3", {}, {"mesh", "normal_map", "cube_map", "color_texture"}, {"emboss_maps"}),
        ("dot3", {"cube_map": False}, {"normal_map"}, {"cube_map"}),
        ("emboss", {}, {"mesh", "emboss_maps", "color_texture"}, {"normal_map", "cube_map"}),
        ("wireframe", {}, {"mesh"}, {"color_texture"}),
    ]:
        got = set(capture(renderer, scene.replace(**changes), technique, size).slots)
        assert wanted <= got and not unwanted & got, (technique, changes, got)
    assert "slot" not in vars(resources)  # the instance wrapper is gone again
    with pytest.raises(RuntimeError), recording_slots(resources):
        raise RuntimeError("restored on error too")
    assert "slot" not in vars(resources)


#: The slots of the generated sky's environment cubes (techniques/reflect/environment_gl.py):
#: keyed by the light, its sun.
SKY_SLOTS = frozenset({"environment", "environment_float"})


def test_the_views_of_a_configuration_read_the_same_maps(make_renderer):
    """The report skips the warm-up frame between two views of one configuration
    (measure module docstring): that holds only if the views change nothing but
    uniforms. For one configuration of every technique the full report times (the
    budget's steps too), every view reads the very same mesh, textures and cube map;
    the generated sky's cube (embm's offset mode, reflect) changes exactly where the
    view moves the light, its sun (one rebuild in a view's frames, which the median
    absorbs)."""
    from bumpdemo.report.stages import install as install_steps

    one_each = {c.technique: c for c in reversed(all_configs(quick=False))}
    with make_renderer() as renderer, keeping_every_slot(renderer.resources):
        install_steps(renderer)
        for config in one_each.values():
            # Drawn once first: the maps are built then (and the CPU data they are built
            # from is read then only).
            capture(renderer, config.candidate_scene(VIEWS[-1]), config.technique, (8, 8))
            seen, lights = [], []
            for view in VIEWS:
                scene = config.candidate_scene(view)
                got = capture(renderer, scene, config.technique, (8, 8)).slots
                seen.append({name: id(value) for name, value in got.items()})
                lights.append((scene.light, scene.light_color))
            assert seen[0], config.name
            for s, light in zip(seen, lights, strict=True):
                # The generated sky's sun is the light: its cube follows the view's light
                # (and only it); every other map is the very same.
                assert {k: v for k, v in s.items() if k not in SKY_SLOTS} == {
                    k: v for k, v in seen[0].items() if k not in SKY_SLOTS}, config.name
                for k in SKY_SLOTS & s.keys():
                    assert (s[k] == seen[0][k]) == (light == lights[0]), (config.name, k)
    assert len(one_each) >= 8, sorted(one_each)


def test_errors_are_deterministic(renderer):
    from bumpdemo.gl.context import make_current

    make_current(renderer.ctx)
    view, size = VIEWS[2], (48, 48)
    config = next(c for c in sweep(quick=True) if c.name == "emboss k=0.01")
    ref = capture(renderer, config.reference_scene(view), "reference", size)
    first = accuracy(renderer, view, config, size, ref)
    again = accuracy(renderer, view, config, size,
                     capture(renderer, config.reference_scene(view), "reference", size))
    assert first == again and first.rmse > 0


_WORKER_CHECK = """
import json
from bumpdemo.report.cases import Plan, all_configs, views
from bumpdemo.report.measure import run_report

if __name__ == "__main__":
    configs = tuple(c for c in all_configs(quick=True)
                    if c.name in ("reference self", "dot3 cube=8", "emboss k=0.01"))
    tiny = Plan(views(quick=True)[:2], configs, (24, 24), 30, rounds=4, min_frames=6,
                case_seconds=0.05)
    print(json.dumps([[(r.view, r.config.name, r.rmse, r.p99, r.covered, r.gl_bytes,
                        r.frames, r.frame_ms) for r in run_report(tiny, jobs=jobs).results]
                      for jobs in (1, 2)]))
"""


def test_errors_are_the_same_in_a_worker_process_and_frames_stop_when_stable(renderer):
    """Two processes (the second spawned, its own GL context) give the very same error
    numbers as one; every case has its frame count within the plan's bounds. (In a
    subprocess of its own: its renderers come and go without touching this one's.)"""
    import json

    proc = subprocess.run([sys.executable, "-c", _WORKER_CHECK], capture_output=True,
                          text=True, timeout=300, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr[-2000:]
    one, two = json.loads(proc.stdout.strip().splitlines()[-1])
    assert [r[:6] for r in one] == [r[:6] for r in two] and len(one) == 6
    for r in (*one, *two):
        assert 6 <= r[6] <= 30 and r[7] > 0


def test_plan_rule_and_rounds():
    """The plan's timing rule (tested on a synthetic clock in test_report_timing.py)."""
    p = Plan((), (), (8, 8), 20, rounds=4, min_frames=6, tolerance=0.05, case_seconds=1.0)
    rule = p.rule
    assert (rule.bound, rule.min_frames, rule.max_frames, rule.case_seconds, rule.rounds) == (
        0.05, 6, 20, 1.0, 4)
    assert [p.frames_in_round(i) for i in range(4)] == [6, 5, 5, 4]
    assert not p.indicative
    fixed = plan(quick=True)
    assert fixed.first_frames == fixed.frames == 3 and fixed.rounds == 1
    assert fixed.indicative and fixed.rule.fixed
    assert not plan(quick=False).indicative


def test_keeping_every_slot_builds_each_value_once_and_releases_them(renderer):
    class Held:
        released = 0

        def __init__(self, size: int) -> None:
            self.size = size

        def release(self) -> None:
            self.released += 1

    resources, built = renderer.resources, []

    def build(size: int) -> Held:
        built.append(Held(size))
        return built[-1]

    with keeping_every_slot(resources):
        for size in (8, 16, 8, 16):
            assert resources.slot("test:cube", size, lambda s=size: build(s)).size == size
        with recording_slots(resources) as seen:
            resources.slot("test:cube", 8, lambda: pytest.fail("rebuilt"))
        assert [h.size for h in built] == [8, 16] and seen["test:cube"] is built[0]
        assert "slot" in vars(resources)  # recording_slots put the keeper back
        assert all(h.released == 0 for h in built)
    assert "slot" not in vars(resources) and "test:cube" not in resources.filled()
    assert [h.released for h in built] == [1, 1]  # each released once, at the end


def test_one_setup_is_timed_once_and_the_floor_is_textured():
    """The full plan: only the sweep's 64×32 rows of dot3 and emboss draw what a main
    row draws; every timed case's floor is `textured no bumps` on its view."""
    from bumpdemo.report.measure import floors, setups

    p = plan(quick=False)
    timed = setups(p)
    names = {(p.configs[c[0]].name, p.configs[t[0]].name) for c, t in timed.items() if c != t}
    assert names == {("dot3 mesh=64x32", "dot3 cube=64"), ("emboss mesh=64x32", "emboss k=0.01")}
    assert len(set(timed.values())) == (len(p.configs) - 2) * len(p.views)
    floor_of = floors(p, timed)
    assert set(floor_of) == set(timed.values())
    assert all(p.configs[f[0]].name == "textured no bumps" and f[1] == c[1]
               for c, f in floor_of.items())


@pytest.mark.parametrize("quick", [True, False], ids=["quick", "full"])
def test_the_sweep_is_the_runs_with_the_same_meshes_for_every_technique(quick):
    """The sweep's lines hold exactly this run's sweep meshes, the same for every
    technique: a main-table row joins a line only as the setup it draws."""
    from bumpdemo.report.analysis import SWEEP_KEYS
    from bumpdemo.report.cases import QUICK_SWEEP_MESHES, SWEEP_MESHES

    configs = plan(quick=quick).configs
    assert {c.key for c in configs} & SWEEP_KEYS == {c.key for c in tessellation_sweep(
        quick=quick)}
    lines = tessellation(summarise(_synthetic_report(quick).results))
    meshes = QUICK_SWEEP_MESHES if quick else SWEEP_MESHES
    assert len(lines) == 3
    assert all([(int(p.config.settings.get("rings", 64)), int(p.config.settings.get(
        "sides", 32))) for p in line.points] == list(meshes) for line in lines)


def test_config_scenes():
    config = next(c for c in sweep(quick=False) if c.label == "geforce3 n=8")
    view = VIEWS[0]
    assert config.reference_scene(view).shininess == 32.0
    assert config.candidate_scene(view).shininess == 8.0
    assert "candidate.shininess=8.0" in config.settings_text()
    full, fast = sweep(quick=False), sweep(quick=True)
    assert len({c.name for c in full}) == len(full)  # names are unique
    assert {c.group for c in fast} == {c.group for c in full}  # quick covers every axis
    assert {c.settings["cube_size"] for c in full if c.group == "cube map size"} == {
        8, 16, 32, 64, 128, 256, 512}
    p = plan(quick=False)
    assert sum(p.frames_in_round(i) for i in range(p.rounds)) == p.frames


# ---- outputs from a synthetic report (no GL) ----------------------------------------------
def _synthetic_report(quick: bool = True) -> Report:
    """Every configuration of a plan on two views with made-up but ordered numbers."""
    configs = all_configs(quick=quick)
    two = (View("front", "f"), FAR)
    results = []
    for i, c in enumerate(configs):
        for j, v in enumerate(two):
            err = 0.0 if c.technique == "reference" else 1.0 + (i * 7 % 11) + j
            results.append(Measurement(v.name, c, err, 4 * err, None, 1000,
                                       1.0 + i % 5 + j, 1000 * (i + 1), 500))
    machine = {"platform": "test", "cpu": "cpu", "cpu_count": "2", "python": "3",
               "gl_renderer": "fake GL", "gl_version": "0"}
    return Report(Plan(two, configs, (64, 64), 3), tuple(results), machine)


def test_summaries_csv_and_markdown_agree():
    report = _synthetic_report()
    summaries = summarise(report.results)
    assert len(summaries) == len(report.plan.configs)
    rows = list(csv.DictReader(io.StringIO(csv_text(report, summaries))))
    assert len(rows) == len(report.results) + len(summaries)
    front = {(s.config.technique, s.config.label) for s in summaries if s.pareto}
    assert front == {(r["technique"], r["setting"]) for r in rows if r["pareto"] == "1"}
    assert all(s.config.group != "diffuse target" for s in summaries if s.pareto)
    md = markdown_text(report, summaries, "bumpdemo report --quick", ["One.", "Two."])
    bold = {line.split("|")[1].strip().strip("*") for line in md.splitlines()
            if line.startswith("| **")}
    assert bold == {label for _, label in front}
    assert "1. One." in md and "fake GL" in md


def test_markdown_states_the_bound_and_marks_what_did_not_settle():
    """A full run's report.md: the bound in its method line, each row's interval, ratio
    to the floor, frames and settled mark; a case that did not settle marked †."""
    import dataclasses

    from bumpdemo.report.timing import Timing

    report = _synthetic_report()
    full = dataclasses.replace(report.plan, frames=60, rounds=10, min_frames=8,
                               case_seconds=0.2)
    results = tuple(dataclasses.replace(r, frames=8, timing=Timing(
        r.frame_ms, 0.9 * r.frame_ms, 1.1 * r.frame_ms, 8, int(r.view == "far"), 0.05,
        0.95, r.frame_ms / 2, r.frame_ms / 2.2, r.frame_ms / 1.8, setup=r.config.name))
        for r in report.results)
    report = dataclasses.replace(report, plan=full, results=results)
    summaries = with_timings(summarise(report.results), report.results)
    md = markdown_text(report, summaries, "bumpdemo report", ["One."])
    assert "within the bound, ±5 % of it" in md and "marked *did not settle*" in md
    assert "indicative" not in md.lower()
    dot3 = next(line for line in md.splitlines() if line.startswith("| cube=64 |"))
    ms = next(s for s in summaries if s.config.name == "dot3 cube=64").frame_ms
    cells = [c.strip() for c in dot3.split("|")[1:-1]]
    assert cells[4:9] == [f"{ms:.2f}", f"{0.9 * ms:.2f}–{1.1 * ms:.2f}",
                          f"{ms / 2:.2f} ({ms / 2.2:.2f}–{ms / 1.8:.2f})", "8",
                          "did not settle (1 of 2)"]
    assert "## Frame time per view" in md and " 8 †" in md
    assert "dot3 mesh=64x32 (timed as" not in md  # synthetic rows: each its own setup


@pytest.mark.parametrize("quick", [True, False], ids=["quick", "full"])
def test_every_row_a_finding_names_is_in_the_plan(quick):
    """The findings, the budget and the heat maps name their rows by the constants of
    report/cases.py (technique and settings), never by label: each must be a row the
    plan measures, or the finding would have nothing to say. A missing one fails here,
    named."""
    from bumpdemo.report.cases import plan as make_plan
    from bumpdemo.report.heatmaps import TECHNIQUES as HEATMAPS

    configs = make_plan(quick=quick).configs
    keys = {c.key for c in configs}
    assert len({c.name for c in configs}) == len(keys) == len(configs)  # one row each
    named = [*(s.config for chain in BUDGET for s in chain.steps), *HEATMAPS]
    missing = [c.name for c in named if c.key not in keys]
    assert not missing, f"rows named in report/cases.py but not in the plan: {missing}"
    report = _synthetic_report(quick)
    sentences = findings(report, summarise(report.results))  # MissingRow names the row
    assert len(sentences) == len(FINDINGS)
    assert all(s.endswith(".") and any(ch.isdigit() for ch in s) for s in sentences)


def test_every_function_of_rows_is_a_finding():
    """A study's sentence is a function of the measured rows in report/analysis.py; one
    not marked @finding would never be said. Each such function is in FINDINGS."""
    import inspect

    from bumpdemo.report import analysis

    words = [f for f in vars(analysis).values() if inspect.isfunction(f)
             and f.__module__ == analysis.__name__
             and [p.annotation for p in inspect.signature(f).parameters.values()] == ["Rows"]]
    missing = [f.__name__ for f in words if f not in analysis.FINDINGS]
    assert not missing, ("functions of the rows in bumpdemo/report/analysis.py not marked "
                         f"@finding (so never in findings.md): {missing}")
    # >= 4: the budget's finding needs its renders (report/budget.py, test_report_shares.py)
    assert len(words) == len(analysis.FINDINGS) >= 4


def test_a_finding_without_its_row_names_the_row():
    from bumpdemo.report.analysis import MissingRow
    from bumpdemo.report.cases import DOT3_NO_CUBE

    report = _synthetic_report()
    rest = [s for s in summarise(report.results) if s.config.key != DOT3_NO_CUBE.key]
    with pytest.raises(MissingRow, match=r"'dot3 cube=off'.*bumpdemo/report/cases.py"):
        findings(report, rest)


def test_findings_find_their_rows_by_settings_not_by_label():
    """A renamed label changes no finding: the rows are found by what defines them."""
    import dataclasses

    report = _synthetic_report()
    summaries = summarise(report.results)
    renamed = [dataclasses.replace(s, config=dataclasses.replace(
        s.config, label=f"renamed {k}")) for k, s in enumerate(summaries)]
    assert findings(report, renamed) == findings(report, summaries)


def test_without_matplotlib_the_rest_is_still_written(tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "matplotlib", None)  # import matplotlib → ImportError
    written = write_report(_synthetic_report(), tmp_path, "bumpdemo report")
    assert written.plot_missing
    assert sorted(p.name for p in written.paths) == ["findings.md", "report.csv", "report.md"]
    assert not list(tmp_path.glob(".*tmp"))  # atomic writes leave no temporaries


def test_plots_are_pngs():
    pytest.importorskip("matplotlib")
    summaries = summarise(_synthetic_report().results)
    for make in (plot_png, sweep_png):
        png = make(summaries, "test")
        assert png is not None and png[:8] == b"\x89PNG\r\n\x1a\n", make.__name__


def test_tessellation_knee_is_the_coarsest_mesh_near_the_finest():
    configs = tessellation_sweep(quick=False)
    assert {c.group for c in configs} == {SWEEP_GROUP}
    errors = [20.0, 8.0, 3.0, 2.05, 2.02, 2.0, 2.0]
    dot3 = [c for c in configs if c.technique == "dot3"]
    assert len(dot3) == len(errors)
    rows = [Measurement("all", c, e, e, None, 1, float(k + 1), 0, 0)
            for k, (c, e) in enumerate(zip(dot3, errors, strict=True))]
    (line,) = tessellation(rows)
    assert line.knee.config.label == "mesh=64x32"  # 2.05 is within 5 % of 2.0


def test_config_name_and_settings_text():
    c = Config("dot3", "x", "g", {"cube_size": 8})
    assert c.name == "dot3 x" and c.settings_text() == "cube_size=8"


def test_readme_findings_block_is_rewritten_in_place(tmp_path):
    from bumpdemo.cli.report import README_BEGIN, README_END, check_readme, readme_with
    from bumpdemo.errors import BumpdemoError

    readme = tmp_path / "README.md"
    readme.write_text(f"# x\n\nbefore\n{README_BEGIN}\n1. old\n{README_END}\nafter\n")
    path = check_readme(str(readme))
    path.write_bytes(readme_with(path, ["First.", "Second."]))
    assert readme.read_text() == (f"# x\n\nbefore\n{README_BEGIN}\n1. First.\n2. Second.\n"
                                  f"{README_END}\nafter\n")
    plain = tmp_path / "plain.md"
    plain.write_text("no markers\n")
    with pytest.raises(BumpdemoError, match="has no"):
        check_readme(str(plain))
