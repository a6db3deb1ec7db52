"""Every texture-shader operation on every internal format, on GL and in the NumPy twin.

For each operation and each sized internal format, in each role the format can take
(the texture the operation fetches; the previous texture input a later stage reads),
with NEAREST and LINEAR filtering: the case runs where the consistency rules allow it,
and the table says pass/fail and the largest difference (docs/texture-shaders-gpu.md).

    PYTHONPATH=. .venv/bin/python tools/ts_gl_matrix.py [--wrap REPEAT] [--seeds 1]
    PYTHONPATH=. .venv/bin/python tools/ts_gl_matrix.py --torus   # each operation drawn

``--torus`` draws every operation's chain on the torus instead, with the maps and
texture coordinates ``bumpdemo combiners`` gives it, and compares each covered pixel;
``--setup FILE...`` does the same for the pipeline that period files set up (TS1.0,
RC1.0, C, in order, as ``bumpdemo combiners`` reads them), ``--out`` saving its picture.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from bumpdemo.cli.texture_shaders import bound_textures, default_combiners, render_pipeline
from bumpdemo.combiners import CombinerError
from bumpdemo.gl.ts_cases import (
    EIGHT_BIT,
    FORMATS,
    HIGH_PRECISION,
    build_case,
    chain_state,
    compare,
    compare_fragments,
    mixing_combiners,
)
from bumpdemo.gl.ts_harness import Harness
from bumpdemo.gl.ts_sources import default_maps, map_texture
from bumpdemo.maps.images import write_png
from bumpdemo.readers import read_setup
from bumpdemo.rendering import Renderer
from bumpdemo.scene import Scene
from bumpdemo.techniques.combiner_setup import default_coordinates, read_fragments
from bumpdemo.texture_shaders.consistency import OPERATION_TARGETS, PREVIOUS_INPUT_OPS
from bumpdemo.texture_shaders.pipeline import Pipeline
from bumpdemo.texture_shaders.state import Operation
from bumpdemo.texture_shaders.texture import Filter, Wrap


def roles(op: Operation) -> list[str]:
    found = []
    if op in OPERATION_TARGETS:
        found.append("fetch")
    if op in PREVIOUS_INPUT_OPS:
        found.append("previous")
    return found or ["fetch"]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--wrap", choices=[w.name for w in Wrap], default="REPEAT")
    parser.add_argument("--seeds", type=int, default=1, help="random cases per cell")
    parser.add_argument("--torus", action="store_true", help="every operation on the torus")
    parser.add_argument("--setup", nargs="+", metavar="FILE",
                        help="the pipeline these files set up, on the torus")
    parser.add_argument("--out", help="with --setup: write its picture here (PNG)")
    args = parser.parse_args(argv)
    if args.torus:
        return torus()
    if args.setup:
        return setup_on_torus([Path(f) for f in args.setup], args.out)
    wrap = Wrap[args.wrap]
    start = time.perf_counter()
    rows = []
    with Renderer() as renderer:
        harness = Harness(renderer.ctx)
        for op in Operation:
            for role in roles(op):
                for fmt in FORMATS:
                    cell = []
                    for filt in (Filter.NEAREST, Filter.LINEAR):
                        for seed in range(args.seeds):
                            case = build_case(op, fmt, role, seed, filter=filt, wrap=wrap)
                            if not case.consistent:
                                cell = None
                                break
                            cell.append(compare(harness, case))
                        if cell is None:
                            break
                    rows.append((op, role, fmt, cell))
        harness.release()
    ran = [r for r in rows if r[3] is not None]
    failed = [r for r in ran if not all(a.ok for a in r[3])]
    print(f"{'operation':40s} {'role':8s} {'format':28s} result  max error  tolerance  "
          "compared/masked")
    for op, role, fmt, cell in ran:
        worst = max(a.max_error for a in cell)
        verdict = "pass" if all(a.ok for a in cell) else "FAIL"
        compared = sum(a.compared for a in cell)
        masked = sum(a.masked for a in cell)
        print(f"{op.name:40s} {role:8s} {fmt.name:28s} {verdict:6s}  {worst:9.2e}  "
              f"{cell[0].tolerance:9.2e}  {compared}/{masked}")
    worst = max((a.max_error for *_, cell in ran for a in cell), default=0.0)
    print(f"\n{len(ran)} consistent (operation, role, format) cells of {len(rows)} run "
          f"({sum(len(c) for *_, c in ran)} cases, NEAREST and LINEAR, wrap {wrap.name}); "
          f"{len(ran) - len(failed)} pass, {len(failed)} fail; largest difference "
          f"{worst:.2e}; {len(rows) - len(ran)} cells inconsistent (NONE); "
          f"{time.perf_counter() - start:.0f} s")
    return 1 if failed else 0


def setup_on_torus(paths: list[Path], out: str | None, size: tuple[int, int] = (128, 128)
                   ) -> int:
    """The files' pipeline on the torus (maps, coordinates and default combiners as
    ``bumpdemo combiners``), compared per pixel with the twin."""
    try:
        read = read_setup([(p.name, p.read_text(encoding="utf-8")) for p in paths])
    except (OSError, CombinerError) as exc:
        print(f"{', '.join(p.name for p in paths)}: {exc}")
        return 2
    state = read.pipeline.texture_shaders
    scene = Scene()
    textures, labels = bound_textures(state, scene, [])
    combiners = read.pipeline.combiners or default_combiners(state)
    pipeline = Pipeline(state, combiners, textures)
    coords = default_coordinates(state)
    with Renderer() as renderer:
        gl = read_fragments(renderer.ctx, renderer.resources, pipeline, coords, scene, size)
    high = any(o.name.startswith("DOT_PRODUCT") for o in state.operations)
    result = compare_fragments(", ".join(p.name for p in paths), pipeline, gl,
                               HIGH_PRECISION if high else EIGHT_BIT)
    ops = ", ".join(f"{u}={o.name}({labels[u]}, {coords[u]})"
                    for u, o in enumerate(state.operations))
    print(f"{result.name}: {'pass' if result.ok else 'FAIL'}, max error "
          f"{result.max_error:.2e} (tolerance {result.tolerance:.2e}), "
          f"{result.compared} pixels compared, {result.masked} masked; {ops}")
    if out:
        write_png(out, render_pipeline(pipeline, coords, scene, (384, 384)), flip=False)
        print(out)
    return 0 if result.ok else 1


def torus(size: tuple[int, int] = (128, 128)) -> int:
    """Every operation's chain drawn on the torus and compared per pixel."""
    start = time.perf_counter()
    scene = Scene()
    failed = 0
    print(f"{'operation':40s} result  max error  tolerance  compared/masked  maps")
    with Renderer() as renderer:
        for op in Operation:
            state = chain_state(op)
            maps = default_maps(state)
            textures = tuple(None if m is None else map_texture(m, scene) for m in maps)
            pipeline = Pipeline(state, mixing_combiners(), textures)
            gl = read_fragments(renderer.ctx, renderer.resources, pipeline,
                                default_coordinates(state), scene, size)
            high = any(o.name.startswith("DOT_PRODUCT") for o in state.operations)
            result = compare_fragments(op.name, pipeline, gl,
                                       HIGH_PRECISION if high else EIGHT_BIT)
            failed += not (result.ok and result.consistent)
            verdict = "pass" if result.ok else "FAIL"
            if not result.consistent:
                verdict += "(NONE)"
            print(f"{op.name:40s} {verdict:6s}  {result.max_error:9.2e}  "
                  f"{result.tolerance:9.2e}  {result.compared}/{result.masked}  "
                  f"{', '.join(m or '-' for m in maps)}")
    print(f"\n{len(Operation) - failed} of {len(Operation)} operations agree on the torus "
          f"({size[0]}x{size[1]}); {time.perf_counter() - start:.0f} s")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
