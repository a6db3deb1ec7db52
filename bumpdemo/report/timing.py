"""Frame times that say how sure they are: each case timed in rounds until the
confidence interval of its median is within a stated bound, or marked as not settled,
and its ratio to a floor case timed in the same rounds.

Pure Python: the clock and the frame are passed in, so tests drive it with a synthetic
clock. The rule, the round order and the ratio's interval: docs/report/method.md.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import statistics
import time
from collections.abc import Callable, Hashable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import TypeVar

K = TypeVar("K", bound=Hashable)
NAN = math.nan


@dataclass(frozen=True)
class Rule:
    """When a case's frames are enough. It has settled once the ``confidence`` interval
    of its median lies within ±``bound`` of it (at least ``min_frames`` frames); it stops
    unsettled at ``max_frames`` frames, after ``case_seconds`` of timed frames, or at the
    end of the last of ``rounds`` rounds. ``min_frames`` 0: a fixed ``max_frames``."""

    bound: float = 0.05
    confidence: float = 0.95
    min_frames: int = 8
    max_frames: int = 60
    case_seconds: float = math.inf
    rounds: int = 10

    @property
    def first_frames(self) -> int:
        """The frames every case gets in the first round."""
        return min(self.max_frames, self.min_frames or self.max_frames)

    @property
    def fixed(self) -> bool:
        """A fixed frame count with no settling: its times are indicative only."""
        return self.first_frames >= self.max_frames

    def frames_in_round(self, round_index: int) -> int:
        """Frames a case still timed gets in round ``round_index`` (from 0): the first
        frames, then the rest of ``max_frames`` spread over the later rounds."""
        if round_index == 0:
            return self.first_frames
        later = max(1, self.rounds - 1)
        base, extra = divmod(self.max_frames - self.first_frames, later)
        return base + (1 if round_index - 1 < extra else 0)


@dataclass(frozen=True)
class Timing:
    """One case's frame time (or, ``cases`` > 1, the mean over several: bounds and
    ratios averaged, ``frames`` the fewest). ``low_ms``/``high_ms``: the median's
    interval (NaN: too few frames for one). ``ratio``: the median over its floor's
    median in the same rounds, with the interval its two intervals allow."""

    median_ms: float
    low_ms: float
    high_ms: float
    frames: int
    settled_cases: int
    bound: float
    confidence: float
    ratio: float = NAN
    ratio_low: float = NAN
    ratio_high: float = NAN
    cases: int = 1
    #: A name for what was timed (the report: the row whose setup drew these frames).
    setup: str = ""

    @property
    def settled(self) -> bool:
        return self.settled_cases == self.cases


# ---- the median's interval --------------------------------------------------------------
@functools.cache
def median_ranks(n: int, confidence: float) -> tuple[int, int] | None:
    """The 1-based ranks (lo, hi) of the sorted sample whose interval holds the median of
    the distribution with probability >= ``confidence``, the narrowest symmetric such
    pair; None when ``n`` samples are too few (6 are needed for 95 %).

    Distribution-free: the number of samples below the median is binomial(n, 1/2), so
    [x_(k), x_(n+1-k)] misses it with probability 2·P(B <= k-1).
    """
    if n < 1:
        return None
    total = 2 ** n
    below = 0  # P(B <= k-1) * 2**n
    best = None
    for k in range(1, n // 2 + 1):
        below += math.comb(n, k - 1)
        if 1 - 2 * below / total < confidence:
            break
        best = (k, n + 1 - k)
    return best


def median_interval(times: Sequence[float], confidence: float
                    ) -> tuple[float, float] | None:
    """The ``confidence`` interval of the median of ``times`` (:func:`median_ranks`)."""
    ranks = median_ranks(len(times), confidence)
    if ranks is None:
        return None
    ordered = sorted(times)
    return ordered[ranks[0] - 1], ordered[ranks[1] - 1]


def within_bound(times: Sequence[float], rule: Rule) -> bool:
    """Whether the median's interval of ``times`` lies within ±``rule.bound`` of it."""
    if len(times) < rule.first_frames:
        return False
    interval = median_interval(times, rule.confidence)
    if interval is None:
        return False
    median = statistics.median(times)
    return interval[0] >= median * (1 - rule.bound) and interval[1] <= median * (1 + rule.bound)


def stops(times: Sequence[float], rule: Rule) -> bool:
    """Whether a case timed ``times`` (ms) so far gets no more frames: settled, at the
    frame cap, or (after the first frames) at the time cap."""
    n = len(times)
    if n >= rule.max_frames or within_bound(times, rule):
        return True
    return n >= rule.first_frames and sum(times) >= rule.case_seconds * 1e3


def timing_of(times: Sequence[float], rule: Rule) -> Timing:
    """The :class:`Timing` of one case's frame times (ms), without a ratio."""
    interval = median_interval(times, rule.confidence)
    low, high = interval if interval is not None else (NAN, NAN)
    return Timing(statistics.median(times), low, high, len(times),
                  int(within_bound(times, rule)), rule.bound, rule.confidence)


def ratio_of(own: Sequence[Sequence[float]], floor: Sequence[Sequence[float]],
             confidence: float) -> tuple[float, float, float]:
    """(ratio, low, high) of a case's frames to its floor's, both given per piece (a run
    of the case's frames, and the floor's frames around it). Every frame of either is
    divided by the floor's median of its piece, so a machine that slows between pieces
    slows both alike; the ratio is the median of the case's quotients over the median of
    the floor's, and its interval is the one their two intervals allow (NaN: too few
    frames for one)."""
    medians = [statistics.median(frames) for frames in floor]
    mine = [t / m for frames, m in zip(own, medians, strict=True) for t in frames]
    base = [t / m for frames, m in zip(floor, medians, strict=True) for t in frames]
    ratio = statistics.median(mine) / statistics.median(base)
    a, b = median_interval(mine, confidence), median_interval(base, confidence)
    if a is None or b is None:
        return ratio, NAN, NAN
    return ratio, a[0] / b[1], a[1] / b[0]


def mean_timing(parts: Sequence[Timing]) -> Timing:
    """The mean of several cases' timings (a configuration over its views): medians,
    bounds and ratios averaged, the fewest frames, the settled cases counted."""
    def mean(values: Iterable[float]) -> float:
        return statistics.fmean(values)

    return Timing(mean(t.median_ms for t in parts), mean(t.low_ms for t in parts),
                  mean(t.high_ms for t in parts), min(t.frames for t in parts),
                  sum(t.settled_cases for t in parts), max(t.bound for t in parts),
                  min(t.confidence for t in parts), mean(t.ratio for t in parts),
                  mean(t.ratio_low for t in parts), mean(t.ratio_high for t in parts),
                  sum(t.cases for t in parts), parts[0].setup)


# ---- the rounds ----------------------------------------------------------------------------
RoundEnd = Callable[[int, dict, int], None]


def round_order(cases: Sequence[K], round_index: int) -> list[K]:
    """The order cases are timed in round ``round_index``: as given in even rounds,
    reversed in odd ones, so a drift across a round hits every case alike on average."""
    return list(cases) if round_index % 2 == 0 else list(reversed(cases))


#: Cases between two runs of the floor in a round (the report: four configurations
#: of five views), so each case's floor frames are at most a few seconds from its own.
SEGMENT = 20


def time_cases(cases: Sequence[K], draw: Callable[[K], object], rule: Rule,
               floor_of: Mapping[K, K] | None = None,
               begin: Callable[[K], object] | None = None,
               clock: Callable[[], float] = time.perf_counter,
               on_round: RoundEnd | None = None, segment: int = SEGMENT) -> dict[K, Timing]:
    """Time every case of ``cases``: ``draw(case)`` draws one frame (to the GPU's
    finish), timed by ``clock`` (seconds); ``begin(case)``, untimed, comes before each
    run of a case's frames (its warm-up).

    Each round times every case not yet stopped (:func:`stops`) for
    ``rule.frames_in_round`` frames, in :func:`round_order`. ``floor_of`` maps a case to
    its floor case: the floors are timed before the round's first case and after every
    ``segment`` cases (half a case's frames each time), and each case's ratio is taken
    against its floor's frames just before and just after its own, in every round it
    was timed in. ``on_round(index, {case stopped in it: its Timing}, cases still
    timed)`` is called after each round (the floors' timings come with the return value
    only). Returns every case's :class:`Timing`.
    """
    floor_of = dict(floor_of or {})
    floors = list(dict.fromkeys(f for f in floor_of.values()))
    timed = [c for c in dict.fromkeys(cases) if c not in floors]
    #: Per case, per round it was timed in: (its frames, its floor's frames around them).
    pieces: dict[K, list[tuple[list[float], list[float]]]] = {c: [] for c in timed}
    floor_frames: dict[K, list[float]] = {f: [] for f in floors}

    def run(case: K, count: int) -> list[float]:
        got: list[float] = []
        if count <= 0:
            return got
        if begin is not None:
            begin(case)
        for _ in range(count):
            start = clock()
            draw(case)
            got.append((clock() - start) * 1e3)
        return got

    def floor_run(count: int) -> dict[K, list[float]]:
        slot = {f: run(f, count) for f in floors}
        for f, got in slot.items():
            floor_frames[f] += got
        return slot

    out: dict[K, Timing] = {}
    pending = timed
    for round_index in range(max(1, rule.rounds)):
        count = rule.frames_in_round(round_index)
        order = round_order(pending, round_index)
        half = (count + 1) // 2
        before = floor_run(half)
        for start in range(0, max(1, len(order)), max(1, segment)):
            chunk = order[start:start + max(1, segment)]
            got = {case: run(case, count) for case in chunk}
            after = floor_run(half)
            for case, own in got.items():
                floor = floor_of.get(case)
                near = before.get(floor, []) + after.get(floor, []) if floor else []
                pieces[case].append((own, near))
            before = after
        last = round_index == max(1, rule.rounds) - 1
        done = [c for c in pending if last or stops(_own(pieces[c]), rule)]
        for case in done:
            out[case] = _timing(pieces[case], rule)
        pending = [c for c in pending if c not in out]
        if on_round is not None:
            on_round(round_index, {c: out[c] for c in done}, len(pending))
        if not pending:
            break
    for f in floors:
        out[f] = dataclasses.replace(timing_of(floor_frames[f], rule), ratio=1.0,
                                     ratio_low=1.0, ratio_high=1.0)
    return {c: out[c] for c in dict.fromkeys(cases)}


def _own(pieces: Sequence[tuple[Sequence[float], Sequence[float]]]) -> list[float]:
    return [t for own, _ in pieces for t in own]


def _timing(pieces: Sequence[tuple[list[float], list[float]]], rule: Rule) -> Timing:
    """A case's timing and, where it has a floor, its ratio to the floor's frames timed
    around its own."""
    timing = timing_of(_own(pieces), rule)
    if not all(near for _, near in pieces):
        return timing
    ratio = ratio_of([own for own, _ in pieces], [near for _, near in pieces],
                     rule.confidence)
    return dataclasses.replace(timing, ratio=ratio[0], ratio_low=ratio[1],
                               ratio_high=ratio[2])
