"""A progress line with an estimate of the time left, for long commands (``turntable``,
``report``).

On a terminal the line is rewritten in place (``\\r``); into a file or a pipe a new line
is written at most every :data:`LOG_INTERVAL` seconds, and always for the last step,
so logs stay short. The estimate assumes the remaining work goes at the pace so far.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from typing import TextIO

LOG_INTERVAL = 2.0  # seconds between lines when stderr is not a terminal


def time_left(elapsed: float, fraction: float) -> str:
    """``"about 12 s left"`` after ``fraction`` (0..1] of the work took ``elapsed`` s."""
    if fraction <= 0:
        return "time left unknown"
    left = elapsed * (1.0 - fraction) / fraction
    if left >= 90:
        return f"about {left / 60:.0f} min left"
    return f"about {left:.0f} s left" if left >= 9.5 else f"about {left:.1f} s left"


class Progress:
    """``label  12/36  33 %  1.2 s, about 2.4 s left`` for ``total`` steps."""

    def __init__(self, total: int, label: str, stream: TextIO | None = None,
                 clock: Callable[[], float] = time.perf_counter) -> None:
        self.total = max(1, total)
        self.label = label
        self.stream = stream if stream is not None else sys.stderr
        self.clock = clock
        self.started = clock()
        self._last_line = -LOG_INTERVAL
        self._live = bool(getattr(self.stream, "isatty", lambda: False)())
        self._width = 0

    def line(self, done: int) -> str:
        """The text shown after ``done`` steps."""
        elapsed = self.clock() - self.started
        fraction = done / self.total
        tail = "done" if done >= self.total else time_left(elapsed, fraction)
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
        elif last or self.clock() - self._last_line >= LOG_INTERVAL:
            self._last_line = self.clock()
            self.stream.write(text + "\n")
        self.stream.flush()
