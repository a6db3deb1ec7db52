"""The speed figures have their source: docs/speed.md's start-up and map block is
exactly what ``benchmarks/speed_table.py`` writes from ``docs/speed.json``, naming the
command, date and machine, every number moving with the record; its frame-time block
and README's speed sentence are exactly what the report writes from
``docs/report/report.csv``. No benchmark is run here."""

from __future__ import annotations

import copy
import json
import re
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))

import speed_table  # noqa: E402

RECORD = ROOT / "docs" / "speed.json"
README = ROOT / "docs" / "speed.md"  # the speed block's home (README.md links to it)


@pytest.fixture(scope="module")
def run() -> dict:
    return json.loads(RECORD.read_text(encoding="utf-8"))


def test_readme_block_is_the_recorded_run(run):
    block = speed_table.readme_block(README.read_text(encoding="utf-8"))
    assert block == speed_table.speed_markdown(run), (
        "docs/speed.md's speed block differs from docs/speed.json: rerun "
        "`python benchmarks/speed_table.py --from-json docs/speed.json --doc docs/speed.md`")


def test_block_names_command_date_and_machine(run):
    block = speed_table.speed_markdown(run)
    m = run["machine"]
    assert run["command"].startswith("python benchmarks/speed_table.py")
    for needle in (run["command"], run["date"], m["cpu"], f"{m['cores']} cores",
                   "docs/speed.json"):
        assert needle in block, needle
    assert re.fullmatch(r"\d{4}-\d\d-\d\d", run["date"])


def _numbers(text: str) -> list[str]:
    return re.findall(r"(?<![\w.])\d+(?:\.\d+)?(?![\w.])", text)


def test_every_figure_moves_with_the_record(run):
    """Double the shot's and bumpdemo's map times and their ratios double, the floors'
    milliseconds stay: no figure is typed in by hand."""
    block = speed_table.speed_markdown(run)
    changed = copy.deepcopy(run)
    changed["startup"]["shot_ms"] *= 2
    changed["maps"]["bumpdemo_ms"] *= 2
    new = speed_table.speed_markdown(changed)
    bold = [float(v) for v in re.findall(r"\*\*([\d.]+)×\*\*", block)]
    new_bold = [float(v) for v in re.findall(r"\*\*([\d.]+)×\*\*", new)]
    startup, maps = run["startup"], run["maps"]
    assert bold == [pytest.approx(startup["shot_ms"] / startup["floor_ms"], abs=0.006),
                    pytest.approx(maps["bumpdemo_ms"] / maps["simple_ms"], abs=0.006)]
    assert new_bold == [pytest.approx(2 * v, abs=0.011) for v in bold]
    for found in re.finditer(r"([\d.]+) ms", block):  # the only milliseconds: the floors'
        assert "floor: " in block[max(0, found.start() - 12):found.start()], found.group()
    assert len(_numbers(block)) > 8


REPORT_CSV = ROOT / "docs" / "report" / "report.csv"


def test_frame_times_here_and_in_readme_are_the_report_csvs():
    """docs/speed.md's frame-time block and README's speed sentence are what
    ``bumpdemo report --readme README.md`` writes from docs/report/report.csv."""
    from bumpdemo.report import speed

    speeds = speed.speeds_from_csv(REPORT_CSV.read_text(encoding="utf-8"))
    doc = README.read_text(encoding="utf-8")
    assert speed.block_of(doc) == speed.speed_block(speeds, "docs/report/report.csv"), (
        "docs/speed.md's frame times differ from docs/report/report.csv: rerun `bumpdemo "
        "report --out docs/report --readme README.md` (or `python benchmarks/speed_table.py "
        "--from-report docs/report/report.csv --doc docs/speed.md`)")
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    assert speed.block_of(readme) == (f"{speed.sentence(speeds)} The table: "
                                      "[docs/speed.md](docs/speed.md).")
    assert speed_table.report_block(REPORT_CSV) == speed.block_of(doc)


def test_from_report_writes_the_frame_block(tmp_path, capsys):
    from bumpdemo.report import speed

    doc = tmp_path / "speed.md"
    doc.write_text(f"top\n{speed.BEGIN}\nold\n{speed.END}\n{speed_table.BEGIN}\nkept\n"
                   f"{speed_table.END}\n", encoding="utf-8")
    assert speed_table.main(["--from-report", str(REPORT_CSV), "--doc", str(doc)]) == 0
    text = doc.read_text(encoding="utf-8")
    assert speed.block_of(text) == speed_table.report_block(REPORT_CSV)
    assert speed_table.readme_block(text) == "kept"


def test_readme_with_replaces_only_the_block():
    text = f"# x\n\nbefore\n{speed_table.BEGIN}\nold\n{speed_table.END}\nafter\n"
    assert speed_table.readme_with(text, "new") == (
        f"# x\n\nbefore\n{speed_table.BEGIN}\nnew\n{speed_table.END}\nafter\n")
    for bad in ("no markers\n", f"{speed_table.END}\n{speed_table.BEGIN}\n",
                f"{speed_table.BEGIN}\n{speed_table.END}\n{speed_table.BEGIN}\n"):
        with pytest.raises(ValueError, match="speed"):
            speed_table.readme_with(bad, "new")


def test_from_json_rewrites_a_readme_and_refuses_one_without_markers(tmp_path, capsys):
    readme = tmp_path / "README.md"
    readme.write_text(f"top\n{speed_table.BEGIN}\nold\n{speed_table.END}\n", encoding="utf-8")
    assert speed_table.main(["--from-json", str(RECORD), "--readme", str(readme)]) == 0
    assert speed_table.readme_block(readme.read_text(encoding="utf-8")) == \
        speed_table.speed_markdown(json.loads(RECORD.read_text(encoding="utf-8")))
    capsys.readouterr()
    plain = tmp_path / "plain.md"
    plain.write_text("nothing here\n", encoding="utf-8")
    assert speed_table.main(["--from-json", str(RECORD), "--readme", str(plain)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("speed_table: error:") and len(err.splitlines()) == 1
    assert plain.read_text(encoding="utf-8") == "nothing here\n"  # untouched
    assert sorted(p.name for p in tmp_path.iterdir()) == ["README.md", "plain.md"]


#: bench_startup's output before and after the `startup` branch (issue 23).
OLD_STARTUP = """bumpdemo shot --technique textured (512x512), median of 2 runs
  whole command, process start to PNG:   354.3 ms  (target <= 800 ms)
  of which bare interpreter start:        62.4 ms
  imports    132.9 ms
"""
NEW_STARTUP = """bumpdemo shot --technique dot3 --size 512x512, whole process; median of 3 rounds
  bare `python -c "import numpy, moderngl, PIL.Image"`:   210.5 ms
  shot, cold cache                  640.0 ms  = 3.04x the bare import (misses the target <= 2x)
  shot, warm cache                  400.0 ms  = 1.90x the bare import (meets the target <= 2x)
  shot, --no-cache                  600.0 ms  = 2.85x the bare import (misses the target <= 2x)
"""


def test_startup_output_is_read_in_either_format():
    new = speed_table.parse_startup(NEW_STARTUP)
    assert (new["shot_ms"], new["floor_ms"], new["cold_shot_ms"]) == (400.0, 210.5, 640.0)
    old = speed_table.parse_startup(OLD_STARTUP)
    assert old == {"shot": "bumpdemo shot --technique textured", "shot_ms": 354.3}
    with pytest.raises(SystemExit, match="bench_startup"):
        speed_table.parse_startup("something else\n")
