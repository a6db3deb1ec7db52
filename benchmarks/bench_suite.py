"""The test suite of a pinned old main and of this checkout, side by side in one run.

Target: this checkout's suite at most 1.25x the old one's wall time (old: 2ee21d9, the
main this target was set against). Runs alternate old, new, old, new; the old tree is
a detached git worktree. ``--whole``: the whole suites; default: the tests both collect.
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
OLD_COMMIT = "2ee21d9"
TARGET = 1.25  # new wall time / old wall time, at most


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


def _children_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def run_suite(tree: Path, args: list[str]) -> tuple[float, float, str]:
    """Wall and CPU seconds of ``python -m pytest -q ARGS`` in ``tree`` (CPU: of the
    suite's processes, waited for), and its summary line."""
    cpu = _children_cpu()
    start = time.perf_counter()
    proc = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                           *args], cwd=tree, env=pytest_env(tree), capture_output=True,
                          text=True)
    seconds = time.perf_counter() - start
    cpu = _children_cpu() - cpu
    lines = [line for line in proc.stdout.splitlines() if line.strip()]
    summary = lines[-1] if lines else ""
    if proc.returncode != 0:
        sys.exit(f"bench_suite: {tree}: the suite failed:\n{proc.stdout[-3000:]}")
    return seconds, cpu, re.sub(r"=+", "", summary).strip()


def compare(name: str, old: Path, new: Path, args: list[str], pairs: int) -> None:
    """Run old and new alternately ``pairs`` times; print each run and the ratios."""
    wall: dict[str, list[float]] = {"old": [], "new": []}
    cpu: dict[str, list[float]] = {"old": [], "new": []}
    for k in range(pairs):
        for side, tree in (("old", old), ("new", new)):
            seconds, cpu_seconds, summary = run_suite(tree, args)
            wall[side].append(seconds)
            cpu[side].append(cpu_seconds)
            print(f"  {name}, pair {k + 1} {side}: {seconds:6.1f} s wall, {cpu_seconds:6.1f} s "
                  f"CPU  ({summary}; load {os.getloadavg()[0]:.1f})", flush=True)
    old_s, new_s = statistics.median(wall["old"]), statistics.median(wall["new"])
    ratio = new_s / old_s
    old_cpu, new_cpu = statistics.median(cpu["old"]), statistics.median(cpu["new"])
    pairwise = ", ".join(f"{n / o:.2f}" for o, n in zip(wall["old"], wall["new"], strict=True))
    print(f"{name}: median wall old {old_s:.1f} s, new {new_s:.1f} s: new/old = {ratio:.2f} "
          f"(target <= {TARGET:g}: {'met' if ratio <= TARGET else 'NOT met'}); pairwise "
          f"{pairwise}; median CPU old {old_cpu:.1f} s, new {new_cpu:.1f} s: new/old = "
          f"{new_cpu / old_cpu:.2f}", flush=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pairs", type=int, default=2, help="old/new pairs")
    ap.add_argument("--whole", action="store_true",
                    help="compare the whole suites, not only the tests both collect")
    ap.add_argument("--old-commit", default=OLD_COMMIT)
    ap.add_argument("--old-tree", type=Path, default=None,
                    help="the old worktree (default: one made and kept in the temp folder)")
    args = ap.parse_args()
    old = old_tree(args.old_commit, args.old_tree or Path(tempfile.gettempdir())
                   / f"bumpdemo-suite-old-{args.old_commit}")
    old_ids, new_ids = collected(old), collected(ROOT)
    print(f"bench_suite: old = {args.old_commit} ({old}, {len(old_ids)} tests), new = {ROOT} "
          f"({len(new_ids)} tests), {len(set(old_ids) & set(new_ids))} in both; {args.pairs} "
          f"pair(s), alternating; load {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs",
          flush=True)
    if args.whole:
        compare("the whole suites", old, ROOT, [], args.pairs)
        return
    with tempfile.TemporaryDirectory() as tmp:
        ids = Path(tmp, "same-tests.txt")
        ids.write_text("\n".join(sorted(set(old_ids) & set(new_ids))) + "\n")
        compare("the same tests", old, ROOT, [f"@{ids}"], args.pairs)


if __name__ == "__main__":
    main()
