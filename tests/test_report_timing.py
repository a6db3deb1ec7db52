"""The report's timing machinery (bumpdemo/report/timing.py) on a synthetic clock: cases
that settle, that never do (marked, with bound, frames and interval), drift, outliers,
the ratio to a floor timed in the same rounds. Deterministic: no wall time is read."""

from __future__ import annotations

import dataclasses
import math
import statistics
from collections import Counter
from collections.abc import Callable
from itertools import product

import pytest

from bumpdemo.report.timing import (
    Rule,
    Timing,
    mean_timing,
    median_interval,
    median_ranks,
    ratio_of,
    round_order,
    stops,
    time_cases,
    timing_of,
)


class FakeGPU:
    """A clock that moves only when a frame is drawn: by ``cost(case, now, k)`` ms for
    the k-th frame of ``case`` drawn at synthetic time ``now`` (s)."""

    def __init__(self, cost: Callable[[str, float, int], float]) -> None:
        self.cost, self.now, self.drawn, self.log = cost, 0.0, Counter(), []

    def clock(self) -> float:
        return self.now

    def draw(self, case: str) -> None:
        self.now += self.cost(case, self.now, self.drawn[case]) / 1e3
        self.drawn[case] += 1
        self.log.append(case)


def _jitter(k: int, amplitude: float) -> float:
    """A deterministic spread in [-amplitude, amplitude] (a fixed pattern of 7)."""
    return amplitude * ((k * 3) % 7 - 3) / 3


RULE = Rule(bound=0.05, confidence=0.95, min_frames=8, max_frames=60, case_seconds=0.2,
            rounds=10)


def test_a_steady_case_settles_in_its_first_frames():
    gpu = FakeGPU(lambda case, now, k: 2.0 * (1 + _jitter(k, 0.01)))
    t = time_cases(["a"], gpu.draw, RULE, clock=gpu.clock)["a"]
    assert t.settled and t.frames == RULE.min_frames == gpu.drawn["a"]
    assert t.median_ms == pytest.approx(2.0, rel=0.011)
    assert t.low_ms <= t.median_ms <= t.high_ms
    assert t.median_ms * 0.95 <= t.low_ms and t.high_ms <= t.median_ms * 1.05
    assert (t.bound, t.confidence) == (0.05, 0.95)


def test_a_case_that_never_settles_is_marked_with_its_bound_frames_and_interval():
    """Frames alternating 1 and 3 ms: the median's interval is [1, 3] whatever the
    count, so the case takes every frame the rule allows and is marked."""
    gpu = FakeGPU(lambda case, now, k: 1.0 if k % 2 else 3.0)
    t = time_cases(["a"], gpu.draw, RULE, clock=gpu.clock)["a"]
    assert not t.settled and t.settled_cases == 0
    assert t.frames == RULE.max_frames == gpu.drawn["a"]
    assert (t.low_ms, t.high_ms, t.bound) == (pytest.approx(1.0), pytest.approx(3.0), 0.05)


def test_a_slow_case_stops_at_the_time_cap_unsettled():
    gpu = FakeGPU(lambda case, now, k: 100.0 * (1 + _jitter(k, 0.3)))
    t = time_cases(["slow"], gpu.draw, RULE, clock=gpu.clock)["slow"]
    assert t.frames == RULE.min_frames  # 8 frames of ~100 ms are past the 0.2 s cap
    assert not t.settled and t.low_ms < t.median_ms < t.high_ms


def test_outliers_do_not_move_the_median():
    """Every 7th frame 40× slower (another process took the CPU): the median and its
    interval are order statistics, so the case still settles on its usual time."""
    gpu = FakeGPU(lambda case, now, k: 80.0 if k % 7 == 3 else 2.0 * (1 + _jitter(k, 0.01)))
    t = time_cases(["a"], gpu.draw, RULE, clock=gpu.clock)["a"]
    assert t.settled and t.median_ms == pytest.approx(2.0, rel=0.011)
    assert statistics.fmean([80.0, *[2.0] * 6]) > 12  # a mean would have been far off


COSTS = {"floor": 1.0, "a": 2.0, "b": 3.0, "c": 5.0}


def _slowing(factor: float, after_s: float) -> Callable[[str, float, int], float]:
    """Each case's cost, ``factor`` times slower from ``after_s`` on, with a little
    spread; ``c`` spreads ±40 % so it never settles and is timed in every round."""
    def cost(case: str, now: float, k: int) -> float:
        spread = _jitter(k, 0.4 if case == "c" else 0.01)
        return COSTS[case] * (1 + spread) * (factor if now >= after_s else 1.0)
    return cost


def test_ratios_to_the_floor_of_the_same_rounds_survive_a_slower_machine():
    """The machine gets 3× slower part-way through. ``c`` is timed in every round, so
    its milliseconds mix both phases, but its ratio to the floor (timed in the same
    rounds, which slowed alike) stays 5; ``a`` and ``b`` settle in the first round,
    before the change, and so do their ratios."""
    gpu = FakeGPU(_slowing(3.0, after_s=0.1))
    floor_of = {case: "floor" for case in COSTS}
    rule = dataclasses.replace(RULE, case_seconds=math.inf)
    out = time_cases(list(COSTS), gpu.draw, rule, floor_of=floor_of, clock=gpu.clock)
    assert [out[k].settled for k in ("a", "b", "c")] == [True, True, False]
    assert out["floor"].ratio == out["floor"].ratio_low == out["floor"].ratio_high == 1.0
    for case in ("a", "b", "c"):
        t = out[case]
        assert t.ratio_low <= COSTS[case] <= t.ratio_high, (case, t)
    assert out["c"].ratio == pytest.approx(5.0, rel=0.05)
    assert out["c"].frames == rule.max_frames
    c = out["c"]
    assert c.ratio_low < c.ratio < c.ratio_high
    assert c.median_ms > 1.5 * COSTS["c"]  # its milliseconds did move


def test_floor_runs_between_segments_follow_a_drift_inside_a_round():
    """A machine slowing steadily (2.3× over the round): every case costs twice the
    floor. With the floor timed between every case (segment 1), each ratio sees the
    floor's frames around its own and stays 2; with the floor only at the round's two
    ends, the first and last cases are far off."""
    names = [f"c{k}" for k in range(8)]

    def run(segment: int) -> dict[str, Timing]:
        gpu = FakeGPU(lambda case, now, k: (1.0 if case == "floor" else 2.0) * (1 + 10 * now))
        rule = Rule(min_frames=8, max_frames=8, rounds=1)
        return time_cases(["floor", *names], gpu.draw, rule,
                          floor_of={n: "floor" for n in names}, clock=gpu.clock,
                          segment=segment)

    near, ends = run(1), run(100)
    assert all(near[n].ratio == pytest.approx(2.0, rel=0.03) for n in names)
    assert ends[names[0]].ratio < 1.6 and ends[names[-1]].ratio > 2.4
    assert near["floor"].frames == 4 * (len(names) + 1)  # half a case's frames per run


def test_rounds_alternate_their_order_and_the_floor_brackets_each_round():
    """Round 0 forward, round 1 reversed; the floor's frames of each round come half
    before the other cases and half after them."""
    gpu = FakeGPU(lambda case, now, k: 1.0 if k % 2 else 3.0)  # nothing settles
    rule = Rule(min_frames=2, max_frames=6, rounds=3)
    time_cases(["f", "x", "y"], gpu.draw, rule, floor_of={"x": "f", "y": "f"},
               clock=gpu.clock)
    runs = [case for k, case in enumerate(gpu.log) if k == 0 or gpu.log[k - 1] != case]
    assert runs == ["f", "x", "y", "f", "y", "x", "f", "x", "y", "f"]
    assert [rule.frames_in_round(i) for i in range(3)] == [2, 2, 2]
    assert gpu.drawn == {"f": 6, "x": 6, "y": 6}
    assert round_order([1, 2, 3], 0) == [1, 2, 3] and round_order([1, 2, 3], 1) == [3, 2, 1]


def test_begin_comes_before_every_run_of_a_cases_frames_untimed():
    gpu = FakeGPU(lambda case, now, k: 2.0)
    began = []

    def begin(case: str) -> None:
        began.append(case)
        gpu.now += 1.0  # a slow warm-up: not in any frame's time

    out = time_cases(["f", "x"], gpu.draw, RULE, floor_of={"x": "f", "f": "f"},
                     begin=begin, clock=gpu.clock)
    assert began == ["f", "x", "f"]
    assert out["x"].median_ms == pytest.approx(2.0) == out["f"].median_ms
    assert out["x"].ratio == pytest.approx(1.0) and out["x"].settled


def test_on_round_reports_the_cases_stopped_in_each_round():
    gpu = FakeGPU(lambda case, now, k: (1.0 if k % 2 else 3.0) if case == "noisy" else 2.0)
    seen = []
    time_cases(["steady", "noisy"], gpu.draw, Rule(min_frames=6, max_frames=12, rounds=3),
               clock=gpu.clock,
               on_round=lambda i, done, left: seen.append((i, list(done), left)))
    assert seen == [(0, ["steady"], 1), (1, [], 1), (2, ["noisy"], 0)]


def test_a_fixed_count_rule_times_that_many_frames_in_one_round():
    gpu = FakeGPU(lambda case, now, k: 2.0 + k)
    rule = Rule(min_frames=0, max_frames=3, rounds=1)
    assert rule.fixed and not RULE.fixed
    t = time_cases(["a"], gpu.draw, rule, clock=gpu.clock)["a"]
    assert t.frames == 3 and t.median_ms == pytest.approx(3.0) and not t.settled
    assert math.isnan(t.low_ms) and math.isnan(t.high_ms)  # 3 frames: no 95 % interval


def test_stops_and_timing_of():
    assert not stops([1.0] * 7, RULE)  # fewer than min_frames
    assert stops([1.0, 1.01, 0.99, 1.0, 1.02, 0.98, 1.0, 1.0], RULE)  # within ±5 %
    noisy = [1.0, 2.0, 1.0, 3.0, 1.0, 2.5, 1.0, 2.0]
    assert not stops(noisy, RULE) and stops(noisy * 8, RULE)  # 64 >= 60 frames
    assert stops([40.0] * 4 + [20.0] * 4, RULE)  # 0.24 s >= 0.2 s
    t = timing_of([2.0] * 8, RULE)
    assert (t.median_ms, t.frames, t.settled) == (2.0, 8, True) and math.isnan(t.ratio)
    # Per round: the floor 1 ms then 2 ms (the machine slowed), the case twice it.
    assert ratio_of([[2.0] * 4, [4.0] * 4], [[1.0] * 4, [2.0] * 4], 0.95) == (2.0, 2.0, 2.0)
    ratio, low, high = ratio_of([[2.0, 2.2, 1.8]], [[1.0, 1.1, 0.9]], 0.95)
    assert ratio == 2.0 and math.isnan(low) and math.isnan(high)  # 3 frames: no interval


def test_mean_timing_averages_and_counts_the_settled():
    a = Timing(2.0, 1.9, 2.1, 8, 1, 0.05, 0.95, 2.0, 1.8, 2.2)
    b = Timing(4.0, 3.0, 5.0, 20, 0, 0.05, 0.95, 4.0, 2.8, 5.2)
    m = mean_timing([a, b])
    assert (m.median_ms, m.low_ms, m.high_ms, m.frames) == (3.0, 2.45, 3.55, 8)
    assert (m.ratio, m.ratio_low, m.ratio_high) == (3.0, 2.3, 3.7)
    assert (m.settled_cases, m.cases, m.settled) == (1, 2, False)


def test_median_ranks_against_the_binomial_by_brute_force():
    for n in range(1, 13):
        ranks = median_ranks(n, 0.95)

        # P(the median of a continuous distribution lies in [x_(lo), x_(hi)]): count the
        # sign patterns (each sample below or above the median, 2**n equally likely).
        def cover(lo: int, hi: int, n: int = n) -> float:
            hits = sum(1 for signs in product((0, 1), repeat=n) if lo <= sum(signs) < hi)
            return hits / 2 ** n

        if n < 6:
            assert ranks is None, n  # even [min, max] covers only 1 - 2/2**n < 95 %
            continue
        lo, hi = ranks
        assert lo + hi == n + 1 and cover(lo, hi) >= 0.95
        assert lo + 1 > hi - 1 or cover(lo + 1, hi - 1) < 0.95  # the narrowest such
    assert median_interval([5.0, 1.0, 4.0, 2.0, 3.0, 6.0], 0.95) == (1.0, 6.0)


# ---- two runs compared (tools/compare_report_runs.py), on CSVs the report writes ------------
def _tool():  # noqa: ANN202
    from tests.helpers import load_tool

    return load_tool("compare_report_runs")


def _run_csv(ratios: dict[str, tuple[float, float, float, bool]]) -> str:
    """A report CSV (text.csv_text) of one view whose configurations have these
    (ratio, low, high, settled) to the floor; the floor is `textured no bumps`."""
    from bumpdemo.report.cases import TEXTURED, Config, Plan, View
    from bumpdemo.report.measure import Measurement, Report
    from bumpdemo.report.text import csv_text

    view = View("front", "f")
    configs = {name: Config("dot3", name, "g", {"cube_size": 8 * (k + 1)})
               for k, name in enumerate(ratios)}
    results = [Measurement("front", TEXTURED, 1.0, 1.0, None, 1, 2.0, 0, 0, frames=8,
                           timing=Timing(2.0, 1.9, 2.1, 8, 1, 0.05, 0.95, 1.0, 1.0, 1.0,
                                         setup=TEXTURED.name))]
    for name, (ratio, low, high, ok) in ratios.items():
        results.append(Measurement(
            "front", configs[name], 1.0, 1.0, None, 1, 2 * ratio, 0, 0, frames=8,
            timing=Timing(2 * ratio, 2 * low, 2 * high, 8, int(ok), 0.05, 0.95, ratio, low,
                          high, setup=configs[name].name)))
    plan = Plan((view,), (TEXTURED, *configs.values()), (64, 64), 60, rounds=10,
                min_frames=8)
    report = Report(plan, tuple(results), {"gl_renderer": "fake", "load_before": "0 0 0",
                                           "load_after": "0 0 0"})
    return csv_text(report, [])


def test_compare_report_runs_counts_the_settled_cases_that_agree(tmp_path, capsys):
    tool = _tool()
    a = tmp_path / "a.csv"
    b = tmp_path / "b.csv"
    a.write_text(_run_csv({"same": (2.0, 1.9, 2.1, True), "near": (3.0, 2.8, 3.2, True),
                           "off": (4.0, 3.9, 4.1, True), "loose": (5.0, 4.0, 6.0, False)}))
    b.write_text(_run_csv({"same": (2.0, 1.9, 2.1, True), "near": (3.3, 3.15, 3.45, True),
                           "off": (4.5, 4.3, 4.7, True), "loose": (9.0, 8.0, 10.0, True)}))
    assert tool.main([str(a), str(b), "--target", "0.5"]) == 0
    out = capsys.readouterr().out
    assert "2 of 3 cases settled in both runs agree" in out and "66.7%" in out
    assert "disagree: dot3 off on front: 4.000 [3.900, 4.100] vs 4.500" in out
    assert "1 cases not settled in one run or both" in out  # "loose"; the floor is left out
    assert tool.main([str(a), str(b)]) == 1  # 67 % is below the default 90 %
    capsys.readouterr()
    assert tool.main([str(a), str(b), "--unsettled-too"]) == 1
    assert "2 of 4 cases with an interval in both runs" in capsys.readouterr().out
    old = tmp_path / "old.csv"
    old.write_text("view,technique,setting,frame_ms\nfront,dot3,x,1.0\n")
    assert tool.main([str(a), str(old)]) == 2
    assert "ratio columns" in capsys.readouterr().err
