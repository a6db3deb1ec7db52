"""``bumpdemo report --stiff``: the stiff and extreme cases alone, into stiff.md and
stiff.png in the report folder (bumpdemo/report/stiff_cases.py holds the cases).

It reports; a case that does not hold is a result, not an error (exit 0).
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

from ..errors import BumpdemoError
from ..files.outputs import check_output_file, emit, write_files
from ..rendering import Renderer
from ..report.measure import machine_info
from ..report.stiff import CaseResult, measure_stiff, stiff_techniques
from ..report.stiff_cases import CASES
from ..report.stiff_text import STIFF_FILES, stiff_files

#: The report options that have no meaning for the stiff cases (each case has its size).
NOT_WITH_STIFF = ("quick", "size", "frames", "jobs", "readme")


def check_stiff_args(args: argparse.Namespace) -> None:
    """Refuse the options ``--stiff`` ignores, in one line."""
    given = [f"--{name}" for name in NOT_WITH_STIFF if getattr(args, name, None)]
    if given:
        raise BumpdemoError(f"--stiff runs only the stiff cases, at their own sizes; drop "
                            f"{', '.join(given)} (or --stiff)")


def _load() -> str:
    try:
        return f"{os.getloadavg()[0]:.2f}"
    except OSError:  # not on every system
        return "unknown"


def run_stiff(args: argparse.Namespace, out: Path) -> int:
    """Measure every stiff case and write the section into ``out`` (already checked as a
    report folder). Returns 0; raises BumpdemoError on bad input."""
    check_stiff_args(args)
    if out.is_dir():  # a missing folder is created (checked by check_out_dir)
        for name in STIFF_FILES:
            check_output_file(out / name)
    cases = CASES
    width = max(len(c.name) for c in cases)
    load_before = _load()
    print(f"bumpdemo report --stiff: {len(cases)} cases x {len(stiff_techniques())} "
          f"techniques (load average {load_before})", file=sys.stderr, flush=True)
    started = time.perf_counter()

    def progress(index: int, count: int, result: CaseResult) -> None:
        bad = [f"{o.technique}: {', '.join(o.failures())}" for o in result.outcomes
               if not o.passed]
        verdict = "holds" if not bad else ("fails (known defect): " if result.case.known_defect
                                           else "FAILS: ") + "; ".join(bad)
        print(f"[{index:>{len(str(count))}}/{count}] {result.case.name:<{width}}  "
              f"{result.seconds:5.2f} s  {verdict}", file=sys.stderr, flush=True)

    with Renderer(backend=args.backend) as renderer:
        machine = machine_info(renderer)
        results = measure_stiff(renderer, cases, on_case=progress)
    seconds = time.perf_counter() - started
    machine = {**machine, "load": f"{load_before} at the start, {_load()} at the end"}
    files = stiff_files(results, "bumpdemo report --stiff", machine, seconds)
    paths = write_files({out / name: data for name, data in files.items()},
                        make_folders=[out])
    held = sum(r.passed for r in results)
    print(f"bumpdemo report --stiff: {held} of {len(results)} cases hold; measured in "
          f"{seconds:.1f} s on {machine['gl_renderer']}", file=sys.stderr)
    for path in paths:
        emit(str(path))
    return 0
