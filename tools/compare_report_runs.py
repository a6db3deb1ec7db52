"""Do two report runs agree on speed? For every case (view and timed setup) that settled
in both CSVs, whether the two ratios to the floor agree within their stated intervals
(the intervals overlap). Prints the share that agrees and every case that does not.

    python tools/compare_report_runs.py A/report.csv B/report.csv [--target 0.9]

Exit status 0 when the share is at least the target, 1 below it, 2 on unusable input.
"""

from __future__ import annotations

import argparse
import csv
import math
import sys
from dataclasses import dataclass
from pathlib import Path

#: The columns a report CSV needs here (written by `bumpdemo report` since issue 33).
NEEDED = ("view", "technique", "setting", "settled", "floor_ratio", "ratio_low",
          "ratio_high", "timed_as")


@dataclass(frozen=True)
class Case:
    """One timed case of a run: its ratio to the floor and that ratio's interval."""

    name: str
    settled: bool
    ratio: float
    low: float
    high: float

    @property
    def floor(self) -> bool:
        """The floor itself: its ratio is 1 by definition, so it cannot disagree."""
        return self.low == self.high == self.ratio == 1.0


def _number(text: str) -> float:
    return float(text) if text else math.nan


def read_cases(path: Path) -> dict[tuple[str, str], Case]:
    """The per-view cases of a report CSV, one per (view, timed setup): rows that share
    a setup (``timed_as``) are one measurement."""
    try:
        with path.open(newline="", encoding="utf-8") as fh:
            rows = list(csv.DictReader(fh))
    except (OSError, UnicodeDecodeError, csv.Error) as exc:
        raise ValueError(f"{path}: cannot be read ({exc})") from None
    missing = [c for c in NEEDED if rows and c not in rows[0]]
    if not rows or missing:
        raise ValueError(f"{path}: is not a report CSV with ratio columns (missing "
                         f"{', '.join(missing) or 'every row'}); make it with a current "
                         "`bumpdemo report`")
    out = {}
    for r in rows:
        if r["view"] == "all":
            continue
        setup = r["timed_as"] or f"{r['technique']} {r['setting']}"
        out[r["view"], setup] = Case(f"{setup} on {r['view']}", r["settled"] == "1",
                                     _number(r["floor_ratio"]), _number(r["ratio_low"]),
                                     _number(r["ratio_high"]))
    return out


@dataclass(frozen=True)
class Comparison:
    """The cases settled in both runs, those of them that agree, and the rest."""

    both: tuple[tuple[Case, Case], ...]
    disagree: tuple[tuple[Case, Case], ...]
    unsettled: int  # cases of both runs not settled in one or both
    only_one: int  # cases in one run only

    @property
    def share(self) -> float:
        return 1.0 - len(self.disagree) / len(self.both) if self.both else math.nan


def agree(a: Case, b: Case) -> bool:
    """Whether two ratios agree within their stated intervals: the intervals overlap."""
    return max(a.low, b.low) <= min(a.high, b.high)


def compare(a: dict[tuple[str, str], Case], b: dict[tuple[str, str], Case],
            unsettled_too: bool = False) -> Comparison:
    """The settled cases of both runs compared (``unsettled_too``: every case with an
    interval in both, a diagnosis when few settled)."""
    common = [k for k in a if k in b and not a[k].floor]
    both = tuple((a[k], b[k]) for k in common
                 if (unsettled_too or (a[k].settled and b[k].settled))
                 and not math.isnan(a[k].low) and not math.isnan(b[k].low))
    return Comparison(both, tuple(p for p in both if not agree(*p)),
                      len(common) - len(both), len(a.keys() ^ b.keys()))


def report_text(c: Comparison, target: float, unsettled_too: bool = False) -> str:
    which = "with an interval in both runs (settled or not)" if unsettled_too else \
        "settled in both runs"
    lines = []
    if not c.both:
        lines.append(f"no case {which}: nothing to compare (a --quick run settles none)")
    else:
        met = "meets" if c.share >= target else "misses"
        lines.append(f"{len(c.both) - len(c.disagree)} of {len(c.both)} cases {which} "
                     f"agree on their ratio to the floor within their intervals: "
                     f"{c.share:.1%} ({met} the target {target:.0%})")
    lines.append(f"not compared: {c.unsettled} cases "
                 + ("without an interval in one run" if unsettled_too else
                    "not settled in one run or both")
                 + f", {c.only_one} in one run only")
    for x, y in c.disagree:
        lines.append(f"  disagree: {x.name}: {x.ratio:.3f} [{x.low:.3f}, {x.high:.3f}] vs "
                     f"{y.ratio:.3f} [{y.low:.3f}, {y.high:.3f}]")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("a", type=Path, help="the first run's report.csv")
    ap.add_argument("b", type=Path, help="the second run's report.csv")
    ap.add_argument("--target", type=float, default=0.9,
                    help="the share that must agree (default: 0.9)")
    ap.add_argument("--unsettled-too", action="store_true",
                    help="compare every case with an interval, settled or not (a "
                         "diagnosis for runs on a busy machine)")
    args = ap.parse_args(argv)
    try:
        result = compare(read_cases(args.a), read_cases(args.b), args.unsettled_too)
    except ValueError as exc:
        print(f"compare_report_runs: error: {exc}", file=sys.stderr)
        return 2
    print(report_text(result, args.target, args.unsettled_too))
    return 0 if result.both and result.share >= args.target else 1


if __name__ == "__main__":
    sys.exit(main())
