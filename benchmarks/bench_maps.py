#!/usr/bin/env python3
"""How fast bumpdemo makes its maps, against a straightforward NumPy version.

For a 1024² height field: the Dot3 normal map (vectors and RGBA bytes), the full signed
mip chain (the article's custom mipmaps) and a 128² normalisation cube map. Each is
timed as the median of several runs, next to the same work written the obvious way
(``np.gradient`` + ``np.linalg.norm`` in float64, per-level ``reshape(...).mean``)
measured in the same process, and the ratio is printed::

    python benchmarks/bench_maps.py [--size 1024] [--cube 128] [--repeat 7]

It also prints the accuracy ranking of the differencing methods that chose
``normalmap.DEFAULT_METHOD``. With ``--disk`` it prints instead, for every map a frame
can need (default scene and the largest allowed maps), its build time and the time to
load it back from the disk cache: the figures behind ``maps.cached.MIN_DISK_SECONDS``
(docs/usage.md)::

    python benchmarks/bench_maps.py --disk [--repeat 3]
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from bumpdemo.maps.cubemap import normalization_cubemap  # noqa: E402
from bumpdemo.maps.mipmaps import signed_mip_chain  # noqa: E402
from bumpdemo.maps.normalmap import METHODS, normal_map, normal_vectors  # noqa: E402
from tests.helpers import sine_bumps  # noqa: E402

SCALE = 4.0


# ------------------------------------------------------------- the straightforward way


def simple_normal_map(height: np.ndarray, scale: float) -> tuple[np.ndarray, np.ndarray]:
    """Central differences with wrap-around, the textbook way."""
    padded = np.pad(height, 1, mode="wrap")
    dy, dx = np.gradient(padded)
    dx, dy = dx[1:-1, 1:-1], dy[1:-1, 1:-1]
    n = np.stack([-scale * dx, -scale * dy, np.ones_like(dx)], axis=-1)
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    rgb = np.clip(np.floor(128 + 127 * n + 0.5), 1, 255).astype(np.uint8)
    rgba = np.concatenate([rgb, np.full((*rgb.shape[:2], 1), 255, np.uint8)], axis=-1)
    return n, rgba


def simple_mip_chain(rgba: np.ndarray) -> list[np.ndarray]:
    levels = [rgba]
    while levels[-1].shape[0] > 1:
        lvl = levels[-1]
        h, w = lvl.shape[:2]
        v = (lvl[..., :3].astype(np.float64) - 128) / 127 * (lvl[..., 3:4] / 255)
        mean = v.reshape(h // 2, 2, w // 2, 2, 3).mean(axis=(1, 3))
        length = np.linalg.norm(mean, axis=-1, keepdims=True)
        n = np.where(length > 0, mean / np.where(length > 0, length, 1), [0, 0, 1])
        rgb = np.clip(np.floor(128 + 127 * n + 0.5), 1, 255).astype(np.uint8)
        mag = np.minimum(255, np.floor(255 * length + 0.5)).astype(np.uint8)
        levels.append(np.concatenate([rgb, mag], axis=-1))
    return levels


def simple_cubemap(size: int) -> np.ndarray:
    c = (np.arange(size) + 0.5) / size * 2 - 1
    t, s = np.meshgrid(c, c, indexing="ij")
    one = np.ones_like(s)
    faces = [(one, -t, -s), (-one, -t, s), (s, one, t), (s, -one, -t), (s, -t, one),
             (-s, -t, -one)]
    d = np.stack([np.stack(f, -1) for f in faces])
    d /= np.linalg.norm(d, axis=-1, keepdims=True)
    return np.clip(np.floor(128 + 127 * d + 0.5), 1, 255).astype(np.uint8)


# ----------------------------------------------------------------------------- timing


def median_ms(fn: Callable[[], object], repeat: int,
              clock: Callable[[], float] = time.perf_counter) -> float:
    fn()  # warm up (first-touch allocations, imports)
    times = []
    for _ in range(repeat):
        t0 = clock()
        fn()
        times.append(clock() - t0)
    return float(np.median(times) * 1e3)


def method_ranking(size: int = 128) -> list[tuple[str, float, float]]:
    """Mean and max angular error (degrees) of each method on
    h = ½ + ½·sin(2πx/P)·sin(2πy/P), P = 16 texels, scale 4, against exact normals."""
    h, exact = sine_bumps(size, 16, SCALE)
    rows = []
    for m in METHODS:
        v = normal_vectors(h, SCALE, method=m)
        ang = np.degrees(np.arccos(np.clip((v * exact).sum(-1), -1, 1)))
        rows.append((m, float(ang.mean()), float(ang.max())))
    return sorted(rows, key=lambda r: r[1])


def disk_table(repeat: int) -> None:
    """Build and disk-load times of each map (files/cache.py's store and load), in CPU
    time (steadier than wall time on a shared machine); then whole ``bumpdemo shot``
    processes with a cold cache, a warm one and ``--no-cache``."""
    import os
    import resource
    import subprocess
    import tempfile

    from PIL import Image

    from bumpdemo.files import cache as disk
    from bumpdemo.maps.emboss import emboss_mip_chains
    from bumpdemo.maps.heightfield import load_color_texture, load_heightfield
    from bumpdemo.maps.mipmaps import float_mip_chain, normal_map_mip_chain
    from bumpdemo.maps.normalmap import normal_map_rgba
    from bumpdemo.techniques.dot3.recipes import compile_recipes

    assets = Path(__file__).resolve().parent.parent / "assets"
    with tempfile.TemporaryDirectory() as tmp:
        os.environ["BUMPDEMO_CACHE_DIR"] = tmp
        os.environ.pop("BUMPDEMO_CACHE", None)
        big = {kind: Path(tmp) / f"{kind}2048.png" for kind in ("height", "color")}
        for kind, path in big.items():
            with Image.open(assets / f"bricks_{kind}.png") as im:
                im.resize((2048, 2048), Image.Resampling.BICUBIC).save(path)
        rows: list[tuple[str, Callable[[], object]]] = []
        for h_src, c_src in (("bricks", assets / "bricks_color.png"),
                             (big["height"], big["color"])):
            h = load_heightfield(h_src)
            side = h.shape[0]
            rows += [
                (f"height field {side}² (PNG decode)", lambda s=h_src: load_heightfield(s)),
                (f"colour texture {side}² (PNG decode)",
                 lambda s=c_src: load_color_texture(s)),
                (f"normal-map mip chain {side}²",
                 lambda h=h: normal_map_mip_chain(normal_map_rgba(h, SCALE), "signed")),
                (f"float normal chain {side}²",
                 lambda h=h: float_mip_chain(normal_map(h, SCALE).vectors)),
                (f"emboss chains {side}²", lambda h=h: emboss_mip_chains(h)),
            ]
        rows += [(f"cube map 6×{n}²", lambda n=n: normalization_cubemap(n))
                 for n in (64, 128, 256, 512, 1024, 2048)]
        cpu = time.process_time
        print(f"maps: build, and load from the disk cache; median of {repeat} runs "
              "(ms of CPU time)")
        print(f"{'map':<36}{'build':>9}{'disk load':>11}{'MB':>7}")
        for name, build in rows:
            built = build()
            arrays = ([built] if isinstance(built, np.ndarray) else
                      [a for part in built for a in (part if isinstance(part, list) else
                                                     [part])])
            disk.store(name, arrays)
            assert disk.load(name) is not None, name
            mb = sum(a.nbytes for a in arrays) / 2**20
            print(f"{name:<36}{median_ms(build, repeat, cpu):>9.1f}"
                  f"{median_ms(lambda k=name: disk.load(k), repeat, cpu):>11.1f}{mb:>7.1f}")
        passes = median_ms(lambda: compile_recipes("geforce3", True, True, "float", 8),
                           repeat, cpu)
        print(f"{'dot3 passes compiled (GLSL, in-process)':<36}{passes:>9.1f}")
        print(f"whole `bumpdemo shot -t dot3 -s 64x64`, median of {repeat} runs "
              "(ms wall [CPU])")
        env = {**os.environ, "PYTHONPATH": str(assets.parent)}
        for label, extra in (("default scene", []), ("cube_size=2048, 2048² height field",
                             ["--set", "cube_size=2048", "--heightfield", str(big["height"]),
                              "--texture", str(big["color"])])):
            shot = [sys.executable, "-m", "bumpdemo", "shot", "-t", "dot3", "-s", "64x64",
                    "-o", str(Path(tmp) / "s.png"), *extra]
            warm = {**env, "BUMPDEMO_CACHE_DIR": str(Path(tmp) / f"warm-{len(extra)}")}
            subprocess.run(shot, env=warm, check=True, stdout=subprocess.DEVNULL)
            times: dict[str, list[tuple[float, float]]] = {"cold": [], "warm": [],
                                                           "--no-cache": []}
            for i in range(repeat):
                for kind, cmd, e in (
                        ("cold", shot, {**env, "BUMPDEMO_CACHE_DIR": str(Path(tmp) / f"c{i}")}),
                        ("warm", shot, warm), ("--no-cache", [*shot, "--no-cache"], env)):
                    before = resource.getrusage(resource.RUSAGE_CHILDREN)
                    t0 = time.perf_counter()
                    subprocess.run(cmd, env=e, check=True, stdout=subprocess.DEVNULL)
                    wall = time.perf_counter() - t0
                    after = resource.getrusage(resource.RUSAGE_CHILDREN)
                    times[kind].append((wall, after.ru_utime + after.ru_stime
                                        - before.ru_utime - before.ru_stime))
            print(f"  {label:<36}" + "  ".join(
                f"{kind} {np.median([w for w, _ in v]) * 1e3:6.0f} "
                f"[{np.median([c for _, c in v]) * 1e3:5.0f}]" for kind, v in times.items()))


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--size", type=int, default=1024, help="height field side (default 1024)")
    p.add_argument("--cube", type=int, default=128, help="cube map face size (default 128)")
    p.add_argument("--repeat", type=int, default=7, help="runs per measurement (default 7)")
    p.add_argument("--disk", action="store_true", help="the disk cache's figures instead")
    args = p.parse_args(argv)
    if args.disk:
        disk_table(args.repeat)
        return 0

    rng = np.random.default_rng(0)
    height = rng.random((args.size, args.size), dtype=np.float32)
    rgba = normal_map(height, SCALE).rgba

    # Same results first (so the comparison is fair): identical bytes up to rounding ties.
    _, simple_rgba = simple_normal_map(height.astype(np.float64), SCALE)
    differing = np.mean(np.any(simple_rgba != rgba, axis=-1))

    rows = [
        (f"normal map {args.size}²", lambda: normal_map(height, SCALE),
         lambda: simple_normal_map(height, SCALE)),
        (f"signed mip chain {args.size}²→1²", lambda: signed_mip_chain(rgba),
         lambda: simple_mip_chain(rgba)),
        (f"cube map 6×{args.cube}²", lambda: normalization_cubemap(args.cube),
         lambda: simple_cubemap(args.cube)),
    ]
    print(f"bumpdemo map building, median of {args.repeat} runs (ms)")
    print(f"{'work':<28}{'bumpdemo':>10}{'simple':>10}{'speed-up':>10}")
    tot_fast = tot_simple = 0.0
    for name, fast, simple in rows:
        f_ms, s_ms = median_ms(fast, args.repeat), median_ms(simple, args.repeat)
        tot_fast += f_ms
        tot_simple += s_ms
        print(f"{name:<28}{f_ms:>10.1f}{s_ms:>10.1f}{s_ms / f_ms:>9.1f}×")
    print(f"{'total':<28}{tot_fast:>10.1f}{tot_simple:>10.1f}{tot_simple / tot_fast:>9.1f}×")
    print(f"(normal-map texels whose bytes differ from the float64 version: {differing:.4%})")
    print()
    print("differencing methods vs an analytic height field (P = 16 texels, scale 4):")
    for m, mean, worst in method_ranking():
        print(f"  {m:<8} mean {mean:6.3f}°  max {worst:6.3f}°")
    return 0


if __name__ == "__main__":
    sys.exit(main())
