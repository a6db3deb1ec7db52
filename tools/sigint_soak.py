#!/usr/bin/env python3
"""SIGINTs at seeded random moments of ``shot -t all`` or ``report --quick`` (issue 32).

    python tools/sigint_soak.py --command shot --count 100 --seed 1 [--twice 0.05]

Counts how each run ended (:data:`KINDS`: 130 with one line, silent or Python's own
words in start-up, finished first, or broken), lists the broken ones; exit 1 if any.
"""

from __future__ import annotations

import argparse
import os
import random
import re
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

#: The command lines soaked (``{out}``: a fresh folder of the run's own).
COMMANDS = {
    "shot": ["shot", "-t", "all", "-o", "{out}/shot.png"],
    "report": ["report", "--quick", "--out", "{out}/report"],
    "report-jobs2": ["report", "--quick", "--jobs", "2", "--out", "{out}/report"],
}
#: Lines the report prints on stderr as it goes, before any signal: not the answer.
PROGRESS = re.compile(r"^(bumpdemo report: |\[ *\d+/\d+\] |timing round |bumpdemo: note: )")
INTERRUPTED = "bumpdemo: interrupted"
#: Lines shown of a broken run's stderr (its end, where the exception is).
TAIL = 8


@dataclass(frozen=True)
class Outcome:
    """How one run ended: ``kind`` is one of :data:`KINDS`."""

    kind: str
    delay: float
    returncode: int
    stderr: str


KINDS = ("interrupted (130, one line)", "silent in start-up",
         "Python's start-up traceback (no bumpdemo frame)", "finished before the signal",
         "BROKEN")
BROKEN = KINDS[-1]
#: How Python's own start-up says that a KeyboardInterrupt stopped it (exit status 1).
PYTHON_START_UP = ("Fatal Python error: init_import_site", "Could not import runpy module")
#: A frame of a traceback in bumpdemo's own code.
OUR_FRAME = re.compile(r'^  File ".*[/\\]bumpdemo[/\\][^"]*\.py", line', re.MULTILINE)


def classify(returncode: int, stderr: str, left_behind: bool) -> str:
    """Which of :data:`KINDS` a run that ended so is."""
    lines = [line for line in stderr.splitlines() if not PROGRESS.match(line)]
    if left_behind:
        return BROKEN
    if returncode == 130 and lines == [INTERRUPTED]:
        return KINDS[0]
    if returncode == -signal.SIGINT and not stderr:
        return KINDS[1]
    if (lines and lines[-1] == "KeyboardInterrupt" and not OUR_FRAME.search(stderr)
            and (returncode == -signal.SIGINT and lines[0].startswith("Traceback")
                 or returncode == 1 and lines[0].startswith(PYTHON_START_UP))):
        return KINDS[2]
    if returncode == 0 and not lines:
        return KINDS[3]
    return BROKEN


def group_alive(pgid: int) -> bool:
    """Whether a process of process group ``pgid`` still runs. A zombie does not count:
    one whose parent has gone waits for PID 1 to reap it, which a container's init may
    never do (multiprocessing's resource tracker, which ends just after the report)."""
    try:
        os.killpg(pgid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    proc = Path("/proc")
    if not proc.is_dir():
        return True
    for stat in proc.glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except (OSError, IndexError):
            continue
        if int(fields[2]) == pgid and fields[0] != "Z":
            return True
    return False


def one_run(command: str, delay: float, python: str, timeout: float = 120.0,
            env: dict[str, str] | None = None, again: float | None = None) -> Outcome:
    """Start ``command``, SIGINT its process group after ``delay`` seconds (and once more
    ``again`` seconds later: a second Ctrl-C while it cleans up), and see how it ended
    (a run still there after ``timeout`` is killed and counted as broken)."""
    with tempfile.TemporaryDirectory(prefix="sigint-soak-") as out:
        argv = [python, "-m", "bumpdemo", *(a.format(out=out) for a in COMMANDS[command])]
        run_env = dict(os.environ if env is None else env)
        run_env["PYTHONPATH"] = str(ROOT)
        proc = subprocess.Popen(argv, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                stderr=subprocess.PIPE, cwd=out, env=run_env,
                                start_new_session=True)
        time.sleep(delay)
        for pause in (0.0,) if again is None else (0.0, again):
            time.sleep(pause)
            try:
                os.killpg(proc.pid, signal.SIGINT)
            except ProcessLookupError:
                pass  # it had ended
        try:
            _, err = proc.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            _, err = proc.communicate()
            return Outcome(BROKEN, delay, proc.returncode, "timed out\n" + err.decode(
                errors="replace"))
        deadline = time.monotonic() + 2.0
        while group_alive(proc.pid) and time.monotonic() < deadline:
            time.sleep(0.02)
        left = group_alive(proc.pid)
        if left:
            os.killpg(proc.pid, signal.SIGKILL)
        text = err.decode(errors="replace") + ("(a process of its group was left)\n"
                                                if left else "")
        return Outcome(classify(proc.returncode, text, left), delay, proc.returncode, text)


def delays(count: int, seed: int, max_delay: float, min_delay: float = 0.0,
           twice: float = 0.0) -> list[tuple[float, float | None]]:
    """``count`` moments in [``min_delay``, ``max_delay``) seconds, seeded, each with
    the pause before a second SIGINT (in [0, ``twice``) s; None: no second one)."""
    rng = random.Random(seed)
    return [(rng.uniform(min_delay, max_delay), rng.uniform(0.0, twice) if twice else None)
            for _ in range(count)]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--command", choices=tuple(COMMANDS), default="shot")
    parser.add_argument("--count", type=int, default=100)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--min-delay", type=float, default=0.0,
                        help="earliest moment in seconds (default 0)")
    parser.add_argument("--max-delay", type=float, default=None,
                        help="latest moment in seconds (default: shot 1.5, report 3.0)")
    parser.add_argument("--twice", type=float, default=0.0, metavar="SECONDS",
                        help="send a second SIGINT up to this long after the first")
    parser.add_argument("--python", default=sys.executable)
    parser.add_argument("--full", action="store_true",
                        help=f"print the whole stderr of a broken run (default: its last "
                             f"{TAIL} lines)")
    args = parser.parse_args(argv)
    max_delay = args.max_delay if args.max_delay is not None else \
        {"shot": 1.5, "report": 3.0, "report-jobs2": 3.0}[args.command]
    counts = dict.fromkeys(KINDS, 0)
    bad: list[Outcome] = []
    started = time.monotonic()
    moments = delays(args.count, args.seed, max_delay, args.min_delay, args.twice)
    for k, (delay, again) in enumerate(moments, 1):
        outcome = one_run(args.command, delay, args.python, again=again)
        counts[outcome.kind] += 1
        if outcome.kind == BROKEN:
            bad.append(outcome)
        print(f"[{k}/{args.count}] {delay * 1e3:7.1f} ms  rc {outcome.returncode:4}  "
              f"{outcome.kind}", flush=True)
    print(f"\n{args.command}: {args.count} SIGINTs, seed {args.seed}, moments in "
          f"[{args.min_delay}, {max_delay}) s"
          f"{f', a second one within {args.twice} s' if args.twice else ''}, "
          f"{time.monotonic() - started:.0f} s; load average "
          f"{' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    for kind in KINDS:
        print(f"  {counts[kind]:4}  {kind}")
    for outcome in bad:
        print(f"\n--- broken: {outcome.delay * 1e3:.1f} ms, exit {outcome.returncode}, "
              "stderr:")
        lines = outcome.stderr.rstrip().splitlines()
        shown = lines if args.full else lines[-TAIL:]
        if len(shown) < len(lines):
            print(f"({len(lines) - len(shown)} lines before)")
        print("\n".join(shown) or "(empty)")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
