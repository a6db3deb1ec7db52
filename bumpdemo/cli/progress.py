"""A progress line with an estimate of the time left, for ``turntable`` and ``report``.

On a terminal the line is rewritten in place; into a file or pipe a line is written at
most every :data:`LOG_INTERVAL` seconds, and for the last step. The estimate is a cost
model (:class:`Pace`); a first step that does one-time work (``warmup``) never sets
the pace.
"""

from __future__ import annotations

import itertools
import sys
import time
from collections.abc import Callable, Sequence
from typing import TextIO

LOG_INTERVAL = 2.0  # seconds between lines when stderr is not a terminal
ESTIMATING = "estimating time left"


def describe_left(seconds: float | None) -> str:
    """``"about 12 s left"`` (``"estimating time left"`` for None)."""
    if seconds is None:
        return ESTIMATING
    if seconds >= 90:
        return f"about {seconds / 60:.0f} min left"
    return f"about {seconds:.0f} s left" if seconds >= 9.5 else f"about {seconds:.1f} s left"


def time_left(elapsed: float, fraction: float) -> str:
    """``"about 12 s left"`` after ``fraction`` (0..1] of the work took ``elapsed`` s."""
    if fraction <= 0:
        return "time left unknown"
    return describe_left(elapsed * (1.0 - fraction) / fraction)


class Pace:
    """Seconds left from a cost model: ``costs[k]`` is step k's relative cost.

    The rate (seconds per unit of cost) is measured on the finished steps and scaled
    by the cost still to go. With ``warmup``, the steps finished at the first call to
    :meth:`left` (normally just the first) also did one-time work: the rate is measured
    from that point on, and :meth:`left` is None until a later step has finished.
    """

    def __init__(self, costs: Sequence[float], warmup: bool = False) -> None:
        self.cumulative = list(itertools.accumulate(float(c) for c in costs)) or [0.0]
        self.warmup = warmup
        self._base: tuple[float, float] | None = None  # (cost done, elapsed) after warm-up

    def left(self, done: int, elapsed: float) -> float | None:
        """Seconds left once ``done`` steps have finished, ``elapsed`` s after the start."""
        total = self.cumulative[-1]
        if done >= len(self.cumulative):
            return 0.0
        if done <= 0:
            return None
        cost_done = self.cumulative[done - 1]
        if self._base is None:
            self._base = (cost_done, elapsed) if self.warmup else (0.0, 0.0)
        base_cost, base_time = self._base
        if cost_done <= base_cost:
            return None
        return (elapsed - base_time) / (cost_done - base_cost) * (total - cost_done)


class Progress:
    """``label  12/36  33 %  1.2 s, about 2.4 s left`` for ``total`` steps.

    ``costs``: each step's relative cost (equal if None); ``warmup``: the first step
    also does one-time work (see the module docstring)."""

    def __init__(self, total: int, label: str, stream: TextIO | None = None,
                 clock: Callable[[], float] = time.perf_counter,
                 costs: Sequence[float] | None = None, warmup: bool = False) -> None:
        self.total = max(1, total)
        self.label = label
        self.stream = stream if stream is not None else sys.stderr
        self.clock = clock
        self.started = clock()
        self.pace = Pace(costs if costs is not None else [1.0] * self.total, warmup)
        self._last_line = -LOG_INTERVAL
        self._live = bool(getattr(self.stream, "isatty", lambda: False)())
        self._width = 0

    def line(self, done: int) -> str:
        """The text shown after ``done`` steps."""
        elapsed = self.clock() - self.started
        fraction = done / self.total
        tail = "done" if done >= self.total else describe_left(self.pace.left(done, elapsed))
        width = len(str(self.total))
        return (f"{self.label} {done:>{width}}/{self.total} {100 * fraction:3.0f} %  "
                f"{elapsed:.1f} s, {tail}")

    def step(self, done: int) -> None:
        """Report that ``done`` of the steps are complete."""
        text = self.line(done)
        last = done >= self.total
        if self._live:
            pad = " " * max(0, self._width - len(text))
            self._width = len(text)
            self.stream.write(f"\r{text}{pad}" + ("\n" if last else ""))
        elif last or (self.clock() - self._last_line >= LOG_INTERVAL
                      and not text.endswith(ESTIMATING)):
            # Into a log, a line without an estimate is left out: the next one has one.
            self._last_line = self.clock()
            self.stream.write(text + "\n")
        self.stream.flush()


class RoundPace:
    """Time left in a run of ``rounds`` passes over ``steps`` steps (``report``'s timing
    rounds over its configurations), from a clock started with the run.

    The first round also does one-time work (``report`` measures every error and
    compiles every shader in it), so it never sets the pace. Later rounds repeat the
    same work, so each is expected to take what the last one took; inside the final
    round the steps differ in cost (a 512×256 mesh takes 50 times a 16×8 one), so
    that round is paced by the previous round's length, not by counting its steps.
    A single round is paced by :class:`Pace` over its steps, the first one warm-up.
    """

    def __init__(self, rounds: int, steps: int,
                 clock: Callable[[], float] = time.perf_counter) -> None:
        self.rounds, self.steps, self.clock = max(1, rounds), max(1, steps), clock
        self.started = clock()
        self.round_ends: list[float] = []
        self.single = Pace([1.0] * self.steps, warmup=True)

    def elapsed(self) -> float:
        return self.clock() - self.started

    def round_done(self, done: int) -> float | None:
        """Seconds left once ``done`` rounds (not the last) are complete."""
        self.round_ends.append(self.elapsed())
        if len(self.round_ends) < 2:
            return None
        return (self.round_ends[-1] - self.round_ends[-2]) * (self.rounds - done)

    def step_done(self, done: int) -> float | None:
        """Seconds left once ``done`` steps of the final round are complete."""
        if done >= self.steps:
            return 0.0
        if self.rounds == 1 or not self.round_ends:
            return self.single.left(done, self.elapsed())
        ends = [0.0, *self.round_ends]
        length = ends[-1] - ends[-2]  # the round before the final one
        return max(0.0, length - (self.elapsed() - ends[-1]))
