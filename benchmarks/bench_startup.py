"""Start-up: `bumpdemo shot --technique dot3` as a whole process, against the bare import
of its libraries (`python -c "import numpy, moderngl, PIL.Image"`), in one run.

Target (issue 31): at most 2.5× the bare import; ratios of medians over interleaved
rounds, then where one shot's time goes (docs/history.md, "Benchmarks").
    python benchmarks/bench_startup.py [--runs 7] [--size 512x512] [--baseline DIR] [--no-compile]
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TARGET = 2.5
BARE = "import numpy, moderngl, PIL.Image"

# One shot, instrumented: the steps `bumpdemo shot` takes, timed one by one.
_PROBE = r"""
import time, json, sys
t0 = time.perf_counter()
import numpy, moderngl, PIL.Image
t1 = time.perf_counter()
from bumpdemo.cli import build_parser
from bumpdemo.cli.common import scene_from_args
from bumpdemo.files.outputs import check_output, write_image
from bumpdemo import Renderer
t2 = time.perf_counter()
args = build_parser(["shot"]).parse_args(["shot", "--technique", "dot3", "--size",
                                          sys.argv[2], "--out", sys.argv[1]])
scene = scene_from_args(args)
r = Renderer()
r.ctx.finish()
t3 = time.perf_counter()
res = r.resources
res.mesh(scene); res.color_texture(scene); res.normal_map(scene)
res.cube_map(scene.cube_size); r.ctx.finish()
t4 = time.perf_counter()
img = r.render(scene, "dot3", args.size)
t5 = time.perf_counter()
write_image(img, check_output(args.out))
t6 = time.perf_counter()
print(json.dumps({"python + numpy, moderngl, PIL": t1 - t0, "bumpdemo imports": t2 - t1,
                  "arguments + GL context": t3 - t2, "maps + textures (first upload)": t4 - t3,
                  "draw + read-back": t5 - t4, "PNG encode + write": t6 - t5}))
"""


def timed(cmd: list[str], env: dict[str, str], cwd: Path = ROOT) -> tuple[float, float]:
    """(wall seconds, CPU seconds of the child: user + system, all its threads)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t = time.perf_counter()
    subprocess.run(cmd, check=True, env=env, stdout=subprocess.DEVNULL, cwd=cwd)
    wall = time.perf_counter() - t
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime + after.ru_stime) - (before.ru_utime + before.ru_stime)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=7)
    ap.add_argument("--size", default="512x512")
    ap.add_argument("--baseline", type=Path, metavar="DIR",
                    help="another checkout whose shot runs in the same rounds")
    ap.add_argument("--no-compile", action="store_true",
                    help="do not compile the checkouts' bytecode first")
    args = ap.parse_args()
    if not args.no_compile:
        for tree in (ROOT, *([args.baseline] if args.baseline else [])):
            subprocess.run([sys.executable, "-m", "compileall", "-q", str(tree / "bumpdemo")],
                           check=True, stdout=subprocess.DEVNULL)
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    env.pop("BUMPDEMO_CACHE", None)
    py = sys.executable
    times: dict[str, list[tuple[float, float]]] = {"bare": [], "cold": [], "warm": [],
                                                   "no-cache": []}
    with tempfile.TemporaryDirectory() as tmp:
        out = str(Path(tmp) / "shot.png")
        shot = [py, "-m", "bumpdemo", "shot", "--technique", "dot3", "--size", args.size,
                "--out", out]
        warm_env = dict(env, BUMPDEMO_CACHE_DIR=str(Path(tmp) / "warm"))
        timed(shot, warm_env)  # fills the warm cache
        timed([py, "-c", BARE], env)  # the page cache holds the libraries for everyone
        for i in range(args.runs):
            times["bare"].append(timed([py, "-c", BARE], env))
            cold_env = dict(env, BUMPDEMO_CACHE_DIR=str(Path(tmp) / f"cold{i}"))
            times["cold"].append(timed(shot, cold_env))
            times["warm"].append(timed(shot, warm_env))
            times["no-cache"].append(timed([*shot, "--no-cache"], env))
            if args.baseline:
                times.setdefault("baseline", []).append(timed(
                    shot, dict(env, PYTHONPATH=str(args.baseline.resolve())),
                    cwd=args.baseline.resolve()))
        parts = [json.loads(subprocess.run([py, "-c", _PROBE, out, args.size], check=True,
                                           env=warm_env, capture_output=True, cwd=ROOT,
                                           text=True).stdout)
                 for _ in range(max(3, args.runs // 2))]
    med = {k: statistics.median(w for w, _ in v) for k, v in times.items()}
    cpu = {k: statistics.median(c for _, c in v) for k, v in times.items()}
    print(f"bumpdemo shot --technique dot3 --size {args.size}, whole process; median of "
          f"{args.runs} interleaved rounds (wall time; CPU time, user + system, in brackets:"
          " the steadier figure on a loaded machine); bumpdemo's bytecode "
          + ("as the environment left it" if args.no_compile else "compiled first"))
    print(f"  bare `python -c \"{BARE}\"`: {med['bare'] * 1000:7.1f} ms "
          f"[{cpu['bare'] * 1000:6.1f} ms]")
    rows = [("cold", "shot, cold cache"), ("warm", "shot, warm cache"),
            ("no-cache", "shot, --no-cache")]
    if args.baseline:
        rows.append(("baseline", "shot, --baseline"))
    for key, label in rows:
        ratio = med[key] / med["bare"]
        verdict = "meets" if ratio <= TARGET else "misses"
        print(f"  {label:<18}              {med[key] * 1000:7.1f} ms "
              f"[{cpu[key] * 1000:6.1f} ms] = {ratio:4.2f}x the bare import "
              f"[{cpu[key] / cpu['bare']:4.2f}x] ({verdict} the target <= {TARGET:g}x)")
    print("  where a warm shot's time goes (median of "
          f"{len(parts)} instrumented runs):")
    for key in parts[0]:
        print(f"    {key:<32} {statistics.median(p[key] for p in parts) * 1000:7.1f} ms")


if __name__ == "__main__":
    main()
