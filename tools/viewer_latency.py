"""How soon the viewer acts on a key at the largest sizes it accepts (issue 32, D).

``python tools/viewer_latency.py [--presses N] [--bound S]``: in a private Xvfb, for
each case (``--size 8192x8192`` with the heat map, the split view, the reference
technique; a window made 16000 px square from outside), the light animating, press
number keys N times at seeded random moments and time each until the title shows it;
then Escape until the process has ended. Exit 1 if any took ``--bound`` s or more.
"""

from __future__ import annotations

import argparse
import random
import sys
import time
from pathlib import Path
from tempfile import TemporaryDirectory

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from tests.helpers import ViewerProcess, start_xvfb, stop, xdotool  # noqa: E402
from tests.test_hostile3_viewer import _key_latency  # noqa: E402

CASES = {  # name: (viewer arguments, keys first, resize to)
    "8192x8192 heat map": (("--size", "8192x8192"), ("d",), None),
    "8192x8192 split view": (("--size", "8192x8192"), ("w",), None),
    "8192x8192 reference": (("--size", "8192x8192", "--technique", "reference"), (), None),
    "16000x16000 from outside, heat map": (("--size", "160x120"), ("d",), "16000"),
}


def run_case(display: str, folder: Path, args: tuple[str, ...], keys: tuple[str, ...],
             resize: str | None, presses: int, rng: random.Random) -> list[float]:
    viewer = ViewerProcess(display, folder, "--no-vsync", *args)
    try:
        if resize:
            xdotool(display, "windowsize", viewer.window, resize, resize)
        if keys:
            viewer.keys(*keys)
        times = []
        for n in range(presses):
            time.sleep(rng.uniform(0.0, 0.6))  # somewhere inside a frame
            times.append(_key_latency(viewer, 3 + n % 2))
        start = time.monotonic()
        viewer.quit()
        code, _, err = viewer.finish(timeout=60)
        times.append(time.monotonic() - start)
        if code != 0 or err:
            raise SystemExit(f"the viewer ended with {code}: {err.strip()}")
        return times
    finally:
        viewer.kill()


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--presses", type=int, default=20)
    parser.add_argument("--bound", type=float, default=1.0)
    parser.add_argument("--seed", type=int, default=32)
    args = parser.parse_args()
    rng = random.Random(args.seed)
    server, display = start_xvfb()
    worst = 0.0
    try:
        with TemporaryDirectory() as folder:
            for name, (viewer_args, keys, resize) in CASES.items():
                times = run_case(display, Path(folder), viewer_args, keys, resize,
                                 args.presses, rng)
                keys_only = sorted(times[:-1])
                print(f"{name}: keys median {keys_only[len(keys_only) // 2]:.2f} s, "
                      f"max {keys_only[-1]:.2f} s; Escape to exit {times[-1]:.2f} s")
                worst = max(worst, *times)
    finally:
        stop(server)
    print(f"worst {worst:.2f} s (bound {args.bound} s)")
    return 0 if worst < args.bound else 1


if __name__ == "__main__":
    sys.exit(main())
