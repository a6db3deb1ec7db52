"""Does skipping the report's warm-up frame between views of one configuration change
its frame times? Target: the median ratio within the run's own noise.

Times the same cases both ways in one process, alternating round by round (docs/speed.md).

    python benchmarks/bench_warm_up.py [--configs 12] [--rounds 12] [--frames 6]
"""

from __future__ import annotations

import argparse
import collections
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from bumpdemo.rendering import Renderer  # noqa: E402
from bumpdemo.report.cases import plan as make_plan  # noqa: E402
from bumpdemo.report.measure import capture, frame_times_ms, keeping_every_slot  # noqa: E402
from bumpdemo.report.stages import install as install_steps  # noqa: E402


def spread(ratios: list[float]) -> str:
    return (f"median {np.median(ratios):.3f} (p10 {np.percentile(ratios, 10):.3f}, "
            f"p90 {np.percentile(ratios, 90):.3f}, {len(ratios)} cases)")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--configs", type=int, default=12,
                        help="configurations, every 5th of the full report's")
    parser.add_argument("--rounds", type=int, default=12, help="rounds, A and B alternating")
    parser.add_argument("--frames", type=int, default=6, help="timed frames per case and round")
    args = parser.parse_args()
    plan = make_plan(quick=False)
    configs = plan.configs[::5][:args.configs]
    times = {mode: collections.defaultdict(list) for mode in "AB"}
    with Renderer() as renderer, keeping_every_slot(renderer.resources):
        install_steps(renderer)
        for config in configs:  # every map built and program compiled before timing
            for view in plan.views:
                capture(renderer, config.candidate_scene(view), config.technique, plan.size)
        for index in range(args.rounds):
            mode = "AB"[index % 2]
            for ci, config in enumerate(configs):
                for vi, view in enumerate(plan.views):
                    times[mode][ci, vi] += frame_times_ms(
                        renderer, config.candidate_scene(view), config.technique, plan.size,
                        args.frames, warm_up=mode == "A" or vi == 0)
    ratio = {case: float(np.median(times["B"][case]) / np.median(times["A"][case]))
             for case in times["A"]}
    print(f"bench_warm_up: {len(configs)} configurations x {len(plan.views)} views at "
          f"{plan.size[0]}x{plan.size[1]}, {args.rounds} rounds of {args.frames} frames")
    print("  B / A, views timed without a warm-up in B:  "
          + spread([r for (_, vi), r in ratio.items() if vi > 0]))
    print("  control, first views (warmed up in both):   "
          + spread([r for (_, vi), r in ratio.items() if vi == 0]))


if __name__ == "__main__":
    main()
