"""``bumpdemo report``: measure every technique's error, frame time and GL memory.

Checks every target first, measures, then writes every file aside and swaps them in
together, so a failed or interrupted run leaves the previous report. Details:
docs/report/method.md.
"""

from __future__ import annotations

import argparse
import os
import stat
import sys
import time
from collections.abc import Sequence
from pathlib import Path

from ..errors import BumpdemoError
from ..files.inputs import describe_mode, is_stdin, os_reason, read_input
from ..files.outputs import (
    check_output_file,
    emit,
    folder_write_problem,
    refuse_overwriting_inputs,
    write_files,
)
from ..gl.context import BACKENDS
from ..rendering import Renderer
from ..report import speed as speed_words
from ..report.cases import MIN_SIDE, Plan, check_size
from ..report.cases import plan as make_plan
from ..report.heatmaps import HEATMAP_FILES, measure_where, with_where
from ..report.measure import Measurement, default_jobs, run_report
from ..report.mesh_case import MESH_FILES, measure_mesh_case, with_mesh_case
from ..report.plots import PLOT_HINT, draw_plots, plot_jobs
from ..report.speed import Speeds, block_of, speed_block, speeds_from_csv, with_block
from ..report.text import REPORT_FILES, report_files
from .common import BACKEND_HELP, argument_type, frame_count, parse_size
from .progress import RoundPace, describe_left
from .report_stiff import run_stiff

DESCRIPTION = (
    "Render a fixed set of views with every technique and a sweep of settings (cube map "
    "size, mipmaps, precision, GeForce 256 vs GeForce3, emboss strength and path), and "
    "measure each one's error against the exact, ray-cast reference, its frame time and "
    "its GL memory; split dot3's and emboss's error into its sources (error budget) and "
    "sweep the tessellation from 8x4 to 512x256 quads. Writes report.csv, report.md, "
    "findings.md, error_vs_time.png, error_budget.png and tessellation.png (the plots "
    "need matplotlib: pip install 'bumpdemo[report]'), and heatmap_dot3.png, "
    "heatmap_emboss.png, heatmap_perpixel.png: where each one's error is."
)
MAX_FRAMES = 1000
MAX_JOBS = 16


@argument_type
def report_size(text: str) -> tuple[int, int]:
    """argparse type of ``report --size``: a size (:func:`parse_size`) a report can
    measure at (:func:`bumpdemo.report.cases.check_size`)."""
    return check_size(parse_size(text))


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register the ``report`` subcommand on ``bumpdemo``'s subparsers."""
    p = subparsers.add_parser("report", help="measure error, frame time and memory of "
                              "every technique", description=DESCRIPTION)
    p.add_argument("--out", default="report", metavar="DIR",
                   help="output folder, created if missing (default: ./report)")
    p.add_argument("--size", type=report_size, default=None, metavar="WxH",
                   help=f"frame size, at least {MIN_SIDE}x{MIN_SIDE} (default: 384x384; "
                        "with --quick 128x128)")
    p.add_argument("--frames", type=frame_count(MAX_FRAMES), default=None, metavar="N",
                   help="most timed frames per view and configuration, median taken; each "
                        "is timed until the 95%% interval of its median is within +-5%% "
                        "(at least 8 frames, then at most 0.2 s; else marked 'did not "
                        "settle'), in up to 10 rounds over the sweep (default: 60; with "
                        "--quick a fixed 3, one round: indicative times)")
    p.add_argument("--jobs", type=frame_count(MAX_JOBS, "jobs"), default=None, metavar="N",
                   help="processes measuring the errors, one GL context each (default: 1; "
                        "a second one pays off only on a machine with idle cores); "
                        "frame times are always taken in one")
    p.add_argument("--quick", action="store_true",
                   help="fewer views, settings and meshes, small frames: about ten seconds")
    p.add_argument("--stiff", action="store_true",
                   help="only the stiff and extreme cases (degenerate tori, grazing and far "
                        "views, huge bump scales, ...): stiff.md and stiff.png")
    p.add_argument("--backend", choices=("auto", *BACKENDS), default="auto",
                   help=BACKEND_HELP)
    p.add_argument("--readme", metavar="PATH", default=None,
                   help="also rewrite the findings between the <!-- report:findings --> "
                        "markers of this Markdown file (the project's README.md), its "
                        "speed sentence between <!-- report:speed --> markers if it has "
                        "them, and the frame-time table between those markers of "
                        "docs/speed.md beside it, if that exists: every speed figure "
                        "from this run's report.csv")
    return p


def check_out_dir(text: str) -> Path:
    """The output folder, checked before the long run but not yet created (a failed
    run leaves no empty folder): an existing folder whose report files can all be
    replaced, or a missing one whose nearest existing parent is a writable folder."""
    if not text:
        raise BumpdemoError("--out is empty; give a folder name (it is created if missing)")
    out = Path(text)
    try:
        st = os.stat(out)
    except FileNotFoundError:
        st = None
    except OSError as exc:
        raise BumpdemoError(f"{out}: cannot be used as the output folder "
                            f"({os_reason(exc)}); choose another --out") from None
    if st is not None and not stat.S_ISDIR(st.st_mode):
        what = "a file" if stat.S_ISREG(st.st_mode) else describe_mode(st.st_mode)
        raise BumpdemoError(f"{out}: is {what}; --out needs a folder (it is created if "
                            "missing)")
    if st is None:
        parent = next((p for p in out.absolute().parents if p.exists()), None)
        if parent is None or not parent.is_dir():
            raise BumpdemoError(f"{out}: no existing folder to create it in; choose "
                                "another --out")
        problem = folder_write_problem(parent, as_folder=True)
        if problem:
            raise BumpdemoError(f"{out}: cannot be created in {parent} ({problem}); "
                                "choose another --out")
        return out
    problem = folder_write_problem(out)
    if problem:
        raise BumpdemoError(f"{out}: folder is not writable ({problem}); choose another "
                            "--out")
    for name in (*REPORT_FILES, *HEATMAP_FILES, *MESH_FILES):
        check_output_file(out / name)
    return out


#: The longest --readme read (a README is a few kB; /dev/zero is refused anyway).
MAX_README_BYTES = 16 * 1024 * 1024
README_BEGIN = "<!-- report:findings -->"
README_END = "<!-- /report:findings -->"


def _readme_text(path: Path) -> str:
    data = read_input(path, MAX_README_BYTES)
    try:
        body = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise BumpdemoError(f"{path}: is not UTF-8 text (byte {exc.start}); check --readme"
                            ) from None
    if README_BEGIN not in body or README_END not in body:
        raise BumpdemoError(f"{path}: has no {README_BEGIN} … {README_END} block; add "
                            "one where the findings belong")
    if README_END not in body.split(README_BEGIN, 1)[1]:  # what readme_with replaces
        raise BumpdemoError(f"{path}: its {README_END} marker comes before "
                            f"{README_BEGIN}; put the findings block's markers in order")
    return body


def check_readme(text: str | None) -> Path | None:
    """The ``--readme`` file, checked before the long run: a regular UTF-8 file with the
    markers, which can be replaced (through a symlink: its target)."""
    if text is None:
        return None
    if not text:
        raise BumpdemoError("--readme is empty; give the Markdown file to update")
    path = Path(text)
    if is_stdin(text):
        raise BumpdemoError(f"{text}: --readme must be a file, it is rewritten in place")
    _readme_text(path)
    check_output_file(path)
    return path


def readme_with(path: Path, findings: Sequence[str], speeds: Speeds | None = None) -> bytes:
    """``path``'s text (read again now) with its findings block replaced, numbered, and
    its speed block (if it has one) by the speed sentence of ``speeds``."""
    body = _readme_text(path)
    head, rest = body.split(README_BEGIN, 1)
    _, tail = rest.split(README_END, 1)
    lines = "\n".join(f"{k}. {sentence}" for k, sentence in enumerate(findings, 1))
    body = f"{head}{README_BEGIN}\n{lines}\n{README_END}{tail}"
    if speeds is not None and block_of(body) is not None:
        body = with_block(body, f"{speed_words.sentence(speeds)} The table: [docs/speed.md]"
                                "(docs/speed.md).")
    return body.encode()


#: The speed page the README links, beside it (its frame-time block is the report's).
SPEED_DOC = Path("docs") / "speed.md"


def check_speed_doc(readme: Path | None) -> Path | None:
    """docs/speed.md beside ``readme`` where it exists with a frame-time block, checked
    before the long run; None otherwise."""
    if readme is None:
        return None
    path = readme.parent / SPEED_DOC
    if not path.is_file():
        return None
    try:
        text = read_input(path, MAX_README_BYTES).decode("utf-8")
    except UnicodeDecodeError:
        raise BumpdemoError(f"{path}: is not UTF-8 text; fix it or move it away") from None
    if block_of(text) is None:
        return None
    check_output_file(path)
    return path


def speed_doc_with(path: Path, speeds: Speeds, source: str) -> bytes:
    """docs/speed.md's text (read again now) with its frame-time block from ``speeds``."""
    text = read_input(path, MAX_README_BYTES).decode("utf-8")
    return with_block(text, speed_block(speeds, source)).encode()


def frames_text(plan: Plan) -> str:
    """How the frames are timed, for the first progress line."""
    if plan.first_frames >= plan.frames:
        return f"median of {plan.frames} frames in 1 round (indicative times)"
    return (f"median of {plan.first_frames} to {plan.frames} frames (until its 95% "
            f"interval is within +-{100 * plan.tolerance:g}%) in up to {plan.rounds} rounds")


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
    out = check_out_dir(args.out)  # every target checked before measuring
    if args.stiff:  # the stiff cases alone: bumpdemo/cli/report_stiff.py
        return run_stiff(args, out)
    readme = check_readme(args.readme)
    speed_doc = check_speed_doc(readme)
    # The README is read and rewritten on purpose; it must not be one of the report's
    # own files (then one write would undo the other).
    refuse_overwriting_inputs([out / name for name in (*REPORT_FILES, *HEATMAP_FILES,
                                                    *MESH_FILES)],
                              [("README (--readme)", readme),
                               ("docs/speed.md beside the README", speed_doc)])
    plan = make_plan(quick=args.quick, size=args.size, frames=args.frames)
    width = max(len(c.name) for c in plan.configs)
    jobs = args.jobs or default_jobs()
    print(f"bumpdemo report: {len(plan.configs)} configurations x {len(plan.views)} views "
          f"at {plan.size[0]}x{plan.size[1]}, {frames_text(plan)}; errors in {jobs} "
          f"process{'es' if jobs > 1 else ''}", file=sys.stderr, flush=True)
    started = time.perf_counter()
    pace = RoundPace(plan.rounds, len(plan.configs))

    def progress(index: int, count: int, config: object, done: list[Measurement]) -> None:
        rmse = sum(r.rmse for r in done) / len(done)
        p99 = sum(r.p99 for r in done) / len(done)
        ms = sum(r.frame_ms for r in done) / len(done)
        mib = max(r.gl_bytes for r in done) / 2**20
        print(f"[{index:>{len(str(count))}}/{count}] {done[0].config.name:<{width}}  "
              f"rmse {rmse:6.2f}  p99 {p99:5.1f}  {ms:6.2f} ms  {mib:5.2f} MiB  "
              f"({describe_left(pace.step_done(index))})", file=sys.stderr, flush=True)

    def timing_round(done: int, rounds: int, cases_left: int) -> None:
        left = pace.round_done(done)
        print(f"timing round {done}/{rounds} done ({pace.elapsed():.0f} s, "
              f"{cases_left} cases still settling, at most {describe_left(left)})",
              file=sys.stderr, flush=True)

    with Renderer(backend=args.backend) as renderer:  # one context for all
        report = run_report(plan, backend=args.backend, on_config=progress,
                            on_round=timing_round, jobs=jobs, renderer=renderer)
        print("bumpdemo report: heat maps and the error split by region", file=sys.stderr,
              flush=True)
        where = measure_where(plan, backend=args.backend, renderer=renderer)
        mesh_rows = measure_mesh_case(renderer, plan.size)  # against perpixel
        # The estimates covered the measuring; the plots take a second or so more.
        print(f"bumpdemo report: measured in {pace.elapsed():.1f} s; writing the tables "
              "and plots", file=sys.stderr, flush=True)
    plots = draw_plots(plot_jobs(report))
    # Everything is written aside, then swapped in together: all or nothing.
    files, findings, plot_missing = report_files(report, command_line(args), plots)
    files, findings = with_where(files, findings, where)
    files = with_mesh_case(files, mesh_rows)
    targets = {out / name: data for name, data in files.items()}
    speeds = speeds_from_csv(files["report.csv"].decode())  # every speed figure: this CSV
    if readme is not None:
        targets[check_output_file(readme)] = readme_with(readme, findings, speeds)
    if speed_doc is not None:
        source = os.path.relpath(out / "report.csv", speed_doc.parent.parent)
        targets[check_output_file(speed_doc)] = speed_doc_with(
            speed_doc, speeds, Path(source).as_posix())
    paths = write_files(targets, make_folders=[out])
    m = report.machine
    print(f"bumpdemo report: done in {time.perf_counter() - started:.1f} s on "
          f"{m['gl_renderer']}, {m['cpu_count']} CPUs", file=sys.stderr)
    if plot_missing:
        print(f"bumpdemo: note: {PLOT_HINT}", file=sys.stderr)
    for path in paths[:len(files)]:
        emit(str(path))
    for sentence in findings:
        emit(sentence)
    return 0
