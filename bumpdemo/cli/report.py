"""``bumpdemo report``: measure every technique's error, frame time and GL memory.

Renders the fixed views, the settings sweep, the error budget's steps and the
tessellation sweep of :mod:`bumpdemo.report.cases`, every error measured against
the exact, ray-cast ``reference``, and writes ``report.csv``, ``report.md``,
``findings.md`` and (with matplotlib) ``error_vs_time.png``, ``error_budget.png``
and ``tessellation.png`` into ``--out``. Progress goes to stderr: one line per timing
round, then one line per configuration as its numbers are complete (times are
collected in rounds over the whole sweep, see :mod:`bumpdemo.report.measure`). The
paths written and the findings go to stdout at the end. ``--quick`` (fewer views,
settings and meshes, 128×128, 3 frames, one round) takes about ten seconds and is
what the tests run; the full run takes a few minutes on two cores.

Nothing is written until every measurement is done, and then each file atomically,
so an interrupted run leaves the previous report intact.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

from ..errors import BumpdemoError
from ..gl.context import BACKENDS
from ..maps.images import atomic_write_bytes
from ..report.cases import plan as make_plan
from ..report.measure import Measurement, run_report
from ..report.output import PLOT_HINT, write_report
from .common import BACKEND_HELP, parse_size
from .progress import time_left

DESCRIPTION = (
    "Render a fixed set of views with every technique and a sweep of settings (cube map "
    "size, mipmaps, precision, GeForce 256 vs GeForce3, emboss strength and path), and "
    "measure each one's error against the exact, ray-cast reference, its frame time and "
    "its GL memory; split dot3's and emboss's error into its sources (error budget) and "
    "sweep the tessellation from 8x4 to 512x256 quads. Writes report.csv, report.md, "
    "findings.md, error_vs_time.png, error_budget.png and tessellation.png (the plots "
    "need matplotlib: pip install 'bumpdemo[report]')."
)
MAX_FRAMES = 1000


def frame_count(text: str) -> int:
    """argparse type: an integer number of frames, 1..MAX_FRAMES."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number of frames, got {text!r}"
                                         ) from None
    if not 1 <= value <= MAX_FRAMES:
        raise argparse.ArgumentTypeError(f"frames must be 1..{MAX_FRAMES}, got {value}")
    return value


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register the ``report`` subcommand on ``bumpdemo``'s subparsers."""
    p = subparsers.add_parser("report", help="measure error, frame time and memory of "
                              "every technique", description=DESCRIPTION)
    p.add_argument("--out", default="report", metavar="DIR",
                   help="output folder, created if missing (default: ./report)")
    p.add_argument("--size", type=parse_size, default=None, metavar="WxH",
                   help="frame size (default: 384x384; with --quick 128x128)")
    p.add_argument("--frames", type=frame_count, default=None, metavar="N",
                   help="timed frames per view and configuration, median taken, collected "
                        "in up to 10 rounds over the sweep (default: 60; with --quick 3, "
                        "one round)")
    p.add_argument("--quick", action="store_true",
                   help="fewer views, settings and meshes, small frames: about ten seconds")
    p.add_argument("--backend", choices=("auto", *BACKENDS), default="auto",
                   help=BACKEND_HELP)
    p.add_argument("--readme", metavar="PATH", default=None,
                   help="also rewrite the findings between the <!-- report:findings --> "
                        "markers of this Markdown file (the project's README.md)")
    p.set_defaults(handler=run)
    return p


def prepare_out_dir(text: str) -> Path:
    """The output folder, created if missing; one-line errors for a file or no access."""
    out = Path(text)
    if out.exists() and not out.is_dir():
        raise BumpdemoError(f"{out}: is a file; --out needs a folder (it is created if "
                            "missing)")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise BumpdemoError(f"{out}: cannot create the output folder ({exc.strerror}); "
                            "choose another --out") from None
    if not os.access(out, os.W_OK):
        raise BumpdemoError(f"{out}: folder is not writable; choose another --out")
    return out


README_BEGIN = "<!-- report:findings -->"
README_END = "<!-- /report:findings -->"


def check_readme(text: str | None) -> Path | None:
    """The ``--readme`` file, checked before the long run: it exists and has the markers."""
    if text is None:
        return None
    path = Path(text)
    try:
        body = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise BumpdemoError(f"{path}: cannot read it ({exc.strerror}); check --readme"
                            ) from None
    if README_BEGIN not in body or README_END not in body:
        raise BumpdemoError(f"{path}: has no {README_BEGIN} … {README_END} block; add "
                            "one where the findings belong")
    return path


def update_readme(path: Path, findings: list[str]) -> None:
    """Replace the findings block of ``path`` with ``findings``, numbered (atomically)."""
    body = path.read_text(encoding="utf-8")
    head, rest = body.split(README_BEGIN, 1)
    _, tail = rest.split(README_END, 1)
    lines = "\n".join(f"{k}. {sentence}" for k, sentence in enumerate(findings, 1))
    atomic_write_bytes(path, f"{head}{README_BEGIN}\n{lines}\n{README_END}{tail}".encode())


def command_line(args: argparse.Namespace) -> str:
    """The command as a person would retype it (without --out, which is theirs)."""
    parts = ["bumpdemo report"]
    if args.quick:
        parts.append("--quick")
    if args.size is not None:
        parts.append(f"--size {args.size[0]}x{args.size[1]}")
    if args.frames is not None:
        parts.append(f"--frames {args.frames}")
    return " ".join(parts)


def run(args: argparse.Namespace) -> int:
    """Measure, then write the outputs. Returns 0; raises BumpdemoError on bad input."""
    out = prepare_out_dir(args.out)
    readme = check_readme(args.readme)
    plan = make_plan(quick=args.quick, size=args.size, frames=args.frames)
    width = max(len(c.name) for c in plan.configs)
    print(f"bumpdemo report: {len(plan.configs)} configurations x {len(plan.views)} views "
          f"at {plan.size[0]}x{plan.size[1]}, median of {plan.frames} frames in "
          f"{plan.rounds} round{'s' if plan.rounds > 1 else ''}",
          file=sys.stderr, flush=True)
    started = time.perf_counter()

    def progress(index: int, count: int, config: object, done: list[Measurement]) -> None:
        rmse = sum(r.rmse for r in done) / len(done)
        p99 = sum(r.p99 for r in done) / len(done)
        ms = sum(r.frame_ms for r in done) / len(done)
        mib = max(r.gl_bytes for r in done) / 2**20
        fraction = (plan.rounds - 1 + index / count) / plan.rounds
        print(f"[{index:>{len(str(count))}}/{count}] {done[0].config.name:<{width}}  "
              f"rmse {rmse:6.2f}  p99 {p99:5.1f}  {ms:6.2f} ms  {mib:5.2f} MiB  "
              f"({time_left(time.perf_counter() - started, fraction)})",
              file=sys.stderr, flush=True)

    def timing_round(done: int, rounds: int) -> None:
        elapsed = time.perf_counter() - started
        print(f"timing round {done}/{rounds} done ({elapsed:.0f} s, "
              f"{time_left(elapsed, done / rounds)})", file=sys.stderr, flush=True)

    report = run_report(plan, backend=args.backend, on_config=progress,
                        on_round=timing_round)
    written = write_report(report, out, command_line(args))
    m = report.machine
    print(f"bumpdemo report: done in {time.perf_counter() - started:.1f} s on "
          f"{m['gl_renderer']}, {m['cpu_count']} CPUs", file=sys.stderr)
    if written.plot_missing:
        print(f"bumpdemo: note: {PLOT_HINT}", file=sys.stderr)
    if readme is not None:
        update_readme(readme, list(written.findings))
    for path in written.paths:
        print(path)
    for sentence in written.findings:
        print(sentence)
    return 0
