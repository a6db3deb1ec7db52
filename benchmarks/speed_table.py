"""docs/speed.md's figures: start-up and map building from one benchmark run, frame
times from the report's CSV (the figures README and the findings quote too).

Runs ``bench_startup`` and ``bench_maps``, records the run as JSON and writes its block
(``<!-- speed -->``, ``--doc``); ``--from-json`` rewrites it from a record, and
``--from-report CSV`` writes the frame-time block (``<!-- report:speed -->``) from it.
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import re
import shlex
import statistics
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
HERE = Path(__file__).resolve().parent
BEGIN, END = "<!-- speed -->", "<!-- /speed -->"
BARE = "import numpy, moderngl, PIL.Image"

# ---- measuring --------------------------------------------------------------------------
def _ms(pattern: str, text: str) -> float | None:
    found = re.search(pattern, text, re.MULTILINE)
    return float(found.group(1)) if found else None


def parse_startup(stdout: str) -> dict[str, Any]:
    """The shot and the floor from bench_startup's output: the shot against the bare
    import where it prints that (``bare `python -c "..."`: N ms``, ``shot, warm cache
    N ms``), else its older lines (whole command; bare interpreter start)."""
    bare = _ms(r"^\s*bare `[^`]*`:\s*([\d.]+) ms", stdout)
    shot = _ms(r"^\s*shot, warm cache\s+([\d.]+) ms", stdout)
    if bare is not None and shot is not None:
        cold = _ms(r"^\s*shot, cold cache\s+([\d.]+) ms", stdout)
        return {"shot": "bumpdemo shot --technique dot3, warm cache", "shot_ms": shot,
                "floor": f'bare python -c "{BARE}"', "floor_ms": bare,
                **({"cold_shot_ms": cold} if cold is not None else {})}
    shot = _ms(r"whole command, process start to PNG:\s*([\d.]+) ms", stdout)
    if shot is None:
        raise SystemExit("speed_table: error: bench_startup printed neither its shot nor "
                         "its whole-command line; check benchmarks/bench_startup.py")
    return {"shot": "bumpdemo shot --technique textured", "shot_ms": shot}


def bare_import_ms(runs: int) -> float:
    """Median wall time of a fresh ``python -c "import numpy, moderngl, PIL.Image"``."""
    samples = []
    for _ in range(runs):
        t = time.perf_counter()
        subprocess.run([sys.executable, "-c", BARE], check=True)
        samples.append((time.perf_counter() - t) * 1000)
    return round(statistics.median(samples), 1)


def startup_run(runs: int) -> dict[str, Any]:
    """bench_startup once, as a subprocess (its output is its interface)."""
    out = subprocess.run([sys.executable, str(HERE / "bench_startup.py"), "--runs", str(runs)],
                         check=True, capture_output=True, text=True, cwd=ROOT).stdout
    result = parse_startup(out)
    if "floor_ms" not in result:  # an older bench_startup: time the bare import here
        result.update(floor=f'bare python -c "{BARE}"', floor_ms=bare_import_ms(runs),
                      floor_note="timed by speed_table after the shots, not interleaved "
                                 "with them")
    return {"runs": runs, **result}


def maps_run(repeat: int) -> dict[str, Any]:
    """bench_maps' total line: bumpdemo's maps against the straightforward NumPy ones."""
    out = subprocess.run([sys.executable, str(HERE / "bench_maps.py"), "--repeat", str(repeat)],
                         check=True, capture_output=True, text=True, cwd=ROOT).stdout
    found = re.search(r"^total\s+([\d.]+)\s+([\d.]+)", out, re.MULTILINE)
    if not found:
        raise SystemExit("speed_table: error: bench_maps printed no total line")
    return {"repeat": repeat, "bumpdemo_ms": float(found.group(1)),
            "simple_ms": float(found.group(2))}


def machine(note: str, load: dict[str, float]) -> dict[str, Any]:
    sys.path.insert(0, str(ROOT))
    from bumpdemo.report.measure import cpu_name

    return {"cpu": cpu_name(), "cores": os.cpu_count(), "note": note, **load}


def measure(runs: int, repeat: int, note: str, command: str) -> dict[str, Any]:
    """One run of the two benchmarks, as the JSON record (``command``: as typed)."""
    load = {"load_average": round(os.getloadavg()[0], 2)} if hasattr(os, "getloadavg") else {}
    return {
        "command": command,
        "date": datetime.date.today().isoformat(),
        "machine": machine(note, load),
        "startup": startup_run(runs),
        "maps": maps_run(repeat),
    }


# ---- the table, from the record --------------------------------------------------------
def _x(value: float) -> str:
    return f"{value:.2f}"


def speed_markdown(run: dict[str, Any]) -> str:
    """The block of docs/speed.md (between the markers, markers excluded), every figure
    computed from ``run``; links are relative to docs/."""
    m, startup, maps = run["machine"], run["startup"], run["maps"]
    said = [m["note"]] if m.get("note") else []
    if "load_average" in m:
        said.append(f"load average {m['load_average']:.1f} when it started")
    note = f" ({'; '.join(said)})" if said else ""
    lines = [
        f"Measured by `{run['command']}` in one run on {run['date']}: {m['cpu']}, "
        f"{m['cores']} cores{note}. The record is [docs/speed.json](speed.json). Ratios "
        "first; milliseconds only beside the floors.",
        "",
        f"Start-up (`benchmarks/bench_startup.py`, median of {startup['runs']} runs): "
        f"`{startup['shot']}`, process start to PNG, takes "
        f"**{_x(startup['shot_ms'] / startup['floor_ms'])}×** the "
        f"{startup['floor'].replace('python -c ', '`python -c ', 1)}` (the floor: "
        f"{startup['floor_ms']:.0f} ms here"
        + (f"; {startup['floor_note']}" if startup.get("floor_note") else "") + ").",
        "",
        f"Map building (`benchmarks/bench_maps.py`, median of {maps['repeat']} runs): the "
        "normal map, signed mip chain and 128² cube map of a 1024² height field take "
        f"**{_x(maps['bumpdemo_ms'] / maps['simple_ms'])}×** the time of the "
        "straightforward NumPy version (the floor: "
        f"{maps['simple_ms']:.0f} ms here), {maps['simple_ms'] / maps['bumpdemo_ms']:.1f}× "
        "faster.",
    ]
    return "\n".join(lines)


def report_block(csv_path: Path) -> str:
    """docs/speed.md's frame-time block from a report CSV (what ``bumpdemo report
    --readme README.md`` writes there itself)."""
    sys.path.insert(0, str(ROOT))
    from bumpdemo.report.speed import speed_block, speeds_from_csv

    source = os.path.relpath(csv_path.resolve(), ROOT)
    return speed_block(speeds_from_csv(csv_path.read_text(encoding="utf-8")),
                       Path(source).as_posix())


def readme_with(text: str, block: str) -> str:
    """``text`` with its speed block replaced by ``block``."""
    if text.count(BEGIN) != 1 or text.count(END) != 1 or text.index(BEGIN) > text.index(END):
        raise ValueError(f"no single {BEGIN} … {END} block; add one where the speed "
                         "table belongs")
    head, rest = text.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    return f"{head}{BEGIN}\n{block}\n{END}{tail}"


def readme_block(text: str) -> str:
    """The block between the markers of ``text`` (without them)."""
    return text.split(BEGIN, 1)[1].split(END, 1)[0].strip("\n")


# ---- command line --------------------------------------------------------------------------
def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--doc", "--readme", dest="readme", metavar="FILE",
                    help="rewrite the block in FILE (docs/speed.md)")
    ap.add_argument("--json", metavar="FILE", help="write the run's record to FILE")
    ap.add_argument("--from-json", metavar="FILE",
                    help="no measuring: write the table from a recorded run")
    ap.add_argument("--from-report", metavar="CSV",
                    help="no measuring: write the frame-time block of --doc from this "
                         "report CSV (docs/report/report.csv)")
    ap.add_argument("--runs", type=int, default=5, help="bench_startup runs (default 5)")
    ap.add_argument("--repeat", type=int, default=5, help="bench_maps repeats (default 5)")
    ap.add_argument("--note", default="shared with other work while measuring",
                    help="said beside the machine (default: %(default)s)")
    args = ap.parse_args(argv)
    sys.path.insert(0, str(ROOT))
    from bumpdemo.errors import BumpdemoError
    from bumpdemo.files.outputs import check_output_file, write_files

    try:
        targets = [check_output_file(p) for p in (args.readme, args.json) if p]
        readme = Path(args.readme) if args.readme else None
        if readme is not None and not args.from_report:
            readme_with(readme.read_text(encoding="utf-8"), "")  # markers checked first
        if args.from_report:
            block = report_block(Path(args.from_report))
            if readme is not None:
                from bumpdemo.report.speed import with_block

                write_files({targets[0]: with_block(readme.read_text(encoding="utf-8"),
                                                    block).encode()})
            print(block)
            return 0
        if args.from_json:
            run = json.loads(Path(args.from_json).read_text(encoding="utf-8"))
        else:
            typed = sys.argv[1:] if argv is None else argv
            command = " ".join(["python benchmarks/speed_table.py",
                                *(shlex.quote(a) for a in typed)])
            run = measure(args.runs, args.repeat, args.note, command)
        block = speed_markdown(run)
        files: dict[Path, bytes] = {}
        if readme is not None:
            files[targets[0]] = readme_with(readme.read_text(encoding="utf-8"),
                                            block).encode()
        if args.json:
            files[targets[-1]] = (json.dumps(run, indent=2, ensure_ascii=False)
                                  + "\n").encode()
        write_files(files)
    except (BumpdemoError, OSError, ValueError, KeyError) as exc:
        print(f"speed_table: error: {exc}", file=sys.stderr)
        return 2
    print(block)
    return 0


if __name__ == "__main__":
    sys.exit(main())
