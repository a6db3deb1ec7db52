"""The test suite before and after, side by side in one run. Target: ``python -m pytest
-q`` at most half the old main's wall time with the same properties tested.

"Old" is a pinned commit (default: the main the target was set against), checked out
once as a detached git worktree (``--old-tree``; by default the one ``bench_report.py``
makes and reuses, /tmp/bumpdemo-report-old-<commit>); "new" is this checkout. Both run
with this interpreter (its packages) and the project's own pytest options (two xdist
workers), alternating old, new, old, new … so a shared machine's load falls on both
alike. Two comparisons, each printed with every run's wall time, the medians and the
ratio:

* **the same tests**: the test ids both suites collect (the old suite's tests that still
  exist under the same name; the later issues' tests are left out, as are old tests that
  were renamed), passed to both with pytest's ``@file`` argument. This is the one that
  compares the same properties.
* **the whole suites** (``--whole``): each suite as ``python -m pytest -q`` runs it; the
  new one tests what the later issues added too, so this ratio is not like for like.

    python benchmarks/bench_suite.py                 # the same tests, 2 pairs
    python benchmarks/bench_suite.py --whole         # and the whole suites, 2 pairs each
"""

from __future__ import annotations

import argparse
import os
import re
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from bench_report import old_tree  # this folder is the script's first import path

ROOT = Path(__file__).resolve().parents[1]
#: The main when the suite's speed target was set (its review pass before the one-place-
#: per-concept work).
OLD_COMMIT = "fd40bcc"
TARGET = 0.5  # new wall time / old wall time, at most


def pytest_env(tree: Path) -> dict[str, str]:
    return dict(os.environ, PYTHONPATH=str(tree))


def collected(tree: Path) -> list[str]:
    """The test ids the suite in ``tree`` collects."""
    proc = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                           "--collect-only", "-n", "0"], cwd=tree, env=pytest_env(tree),
                          capture_output=True, text=True)
    ids = [line for line in proc.stdout.splitlines() if "::" in line]
    if not ids:
        sys.exit(f"bench_suite: {tree}: nothing collected:\n{proc.stdout[-2000:]}"
                 f"{proc.stderr[-2000:]}")
    return ids


def _busy_cpu() -> float:
    """CPU seconds the whole machine has been busy (Linux: /proc/stat, all but idle and
    I/O wait). Not this process's children's rusage: the tests' zygote lets the kernel
    reap the processes it forks, and a reaped-by-the-kernel child's time is counted
    nowhere, so rusage would leave out every command the new suite runs that way."""
    try:
        fields = Path("/proc/stat").read_text().split("\n", 1)[0].split()[1:]
    except OSError:
        usage = resource.getrusage(resource.RUSAGE_CHILDREN)
        return usage.ru_utime + usage.ru_stime
    ticks = [int(x) for x in fields]
    return (sum(ticks) - ticks[3] - ticks[4]) / os.sysconf("SC_CLK_TCK")


def run_suite(tree: Path, args: list[str]) -> tuple[float, float, str]:
    """Wall and CPU seconds of ``python -m pytest -q ARGS`` in ``tree``, and its summary
    line. CPU is the machine's busy time during the run (:func:`_busy_cpu`): with the
    suite alone on the machine, what the suite used, and less moved by a slow moment
    than wall time."""
    cpu = _busy_cpu()
    start = time.perf_counter()
    proc = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                           *args], cwd=tree, env=pytest_env(tree), capture_output=True,
                          text=True)
    seconds = time.perf_counter() - start
    cpu = _busy_cpu() - cpu
    lines = [line for line in proc.stdout.splitlines() if line.strip()]
    summary = lines[-1] if lines else ""
    if proc.returncode != 0:
        sys.exit(f"bench_suite: {tree}: the suite failed:\n{proc.stdout[-3000:]}")
    return seconds, cpu, re.sub(r"=+", "", summary).strip()


def compare(name: str, old: Path, new: Path, args: dict[str, list[str]], pairs: int) -> None:
    """Run old and new alternately ``pairs`` times; print each run and the ratios."""
    wall: dict[str, list[float]] = {"old": [], "new": []}
    cpu: dict[str, list[float]] = {"old": [], "new": []}
    for k in range(pairs):
        for side, tree in (("old", old), ("new", new)):
            seconds, cpu_seconds, summary = run_suite(tree, args[side])
            wall[side].append(seconds)
            cpu[side].append(cpu_seconds)
            print(f"  {name}, pair {k + 1} {side}: {seconds:6.1f} s wall, {cpu_seconds:6.1f} s "
                  f"CPU  ({summary})", flush=True)
    old_s, new_s = statistics.median(wall["old"]), statistics.median(wall["new"])
    ratio = new_s / old_s
    print(f"{name}: median old {old_s:.1f} s, new {new_s:.1f} s: new/old = {ratio:.2f} "
          f"(target <= {TARGET:g}: {'met' if ratio <= TARGET else 'NOT met'}); pairwise "
          + ", ".join(f"{n / o:.2f}" for o, n in zip(wall["old"], wall["new"], strict=True))
          + f"; CPU median old {statistics.median(cpu['old']):.1f} s, new "
          f"{statistics.median(cpu['new']):.1f} s: new/old = "
          f"{statistics.median(cpu['new']) / statistics.median(cpu['old']):.2f} (machine busy "
          f"time; the target is wall time); load average now {os.getloadavg()[0]:.1f}", flush=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pairs", type=int, default=2, help="old/new pairs per comparison")
    ap.add_argument("--whole", action="store_true", help="compare the whole suites too")
    ap.add_argument("--old-commit", default=OLD_COMMIT)
    ap.add_argument("--old-tree", type=Path, default=None)
    args = ap.parse_args()
    old = old_tree(args.old_commit, args.old_tree)
    old_ids, new_ids = collected(old), collected(ROOT)
    same = sorted(set(old_ids) & set(new_ids))
    print(f"bench_suite: old = {args.old_commit} ({old}, {len(old_ids)} tests), new = {ROOT} "
          f"({len(new_ids)} tests); the same tests: {len(same)} ids in both; "
          f"{args.pairs} pair(s) each, alternating; load average {os.getloadavg()[0]:.1f} "
          f"on {os.cpu_count()} CPUs", flush=True)
    with tempfile.TemporaryDirectory() as tmp:
        ids = Path(tmp, "same-tests.txt")
        ids.write_text("\n".join(same) + "\n")
        compare("the same tests", old, ROOT, {"old": [f"@{ids}"], "new": [f"@{ids}"]},
                args.pairs)
    if args.whole:
        compare("the whole suites", old, ROOT, {"old": [], "new": []}, args.pairs)


if __name__ == "__main__":
    main()
