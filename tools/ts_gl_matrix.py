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
RC1.0, C, in order, as ``bumpdemo combiners`` reads them), ``--out`` saving its picture;
``--period FOLDER`` for each period setup of tools/ts_period_setups.py.
"""

from __future__ import annotations

import argparse
import importlib.util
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
from bumpdemo.readers import SetupRead, read_setup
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
    parser.add_argument("--out", help="with --setup: write its picture here (PNG); with "
                        "--period: a folder for the pictures")
    parser.add_argument("--period", metavar="FOLDER", help="the period setups of "
                        "tools/ts_period_setups.py in FOLDER, each on the torus")
    args = parser.parse_args(argv)
    if args.torus:
        return torus()
    if args.setup:
        return setup_on_torus([Path(f) for f in args.setup], args.out)
    if args.period:
        return period(Path(args.period), None if args.out is None else Path(args.out))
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


def setup_on_torus(paths: list[Path], out: str | None) -> int:
    """The files' pipeline on the torus (maps, coordinates and default combiners as
    ``bumpdemo combiners``), compared per pixel with the twin."""
    name = ", ".join(p.name for p in paths)
    try:
        read = read_setup([(p.name, p.read_text(encoding="utf-8")) for p in paths])
    except (OSError, CombinerError) as exc:
        print(f"{name}: {exc}")
        return 2
    return 0 if check_read(name, read, out) else 1


def period(folder: Path, pictures: Path | None) -> int:
    """Each period setup of tools/ts_period_setups.py (read with its table's aliases,
    variables, constants, prelude and edits) on the torus against the twin."""
    spec = importlib.util.spec_from_file_location(
        "ts_period_setups", Path(__file__).with_name("ts_period_setups.py"))
    assert spec is not None and spec.loader is not None
    table = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = table  # (its dataclasses look their module up)
    spec.loader.exec_module(table)
    failed = 0
    for setup in table.SETUPS:
        path = folder / setup.file
        if not path.is_file():
            print(f"{setup.file}: missing")
            continue
        text = path.read_text()
        for old, new in setup.replace:
            text = text.replace(old, new)
        if setup.prelude:
            text = setup.prelude + "\n" + text
        try:
            read = read_setup([(setup.file, text)], aliases=setup.aliases,
                              variables=setup.variables, constants=setup.constants)
        except CombinerError as exc:
            print(f"{setup.file}: refused by the reader: {exc}")
            continue
        out = None if pictures is None else str(pictures / (Path(setup.file).stem + ".png"))
        failed += not check_read(setup.file, read, out)
    return 1 if failed else 0


def check_read(name: str, read: SetupRead, out: str | None,
               size: tuple[int, int] = (128, 128)) -> bool:
    """One read setup on the torus against the twin, printed; its picture to ``out``."""
    state = read.pipeline.texture_shaders
    scene = Scene()
    textures, labels = bound_textures(state, scene, [])
    combiners = read.pipeline.combiners or default_combiners(state, textures)
    pipeline = Pipeline(state, combiners, textures)
    coords = default_coordinates(state)
    with Renderer() as renderer:
        gl = read_fragments(renderer.ctx, renderer.resources, pipeline, coords, scene, size)
    high = any(o.name.startswith("DOT_PRODUCT") for o in state.operations)
    result = compare_fragments(name, pipeline, gl, HIGH_PRECISION if high else EIGHT_BIT)
    ops = ", ".join(f"{u}={o.name}({labels[u]}, {coords[u]})"
                    for u, o in enumerate(state.operations) if o.name != "NONE")
    enabled = "" if state.enabled else " [texture shaders disabled: conventional texturing]"
    print(f"{name}: {'pass' if result.ok else 'FAIL'}, max error {result.max_error:.2e} "
          f"(tolerance {result.tolerance:.2e}), {result.compared} pixels compared, "
          f"{result.masked} masked; {ops or 'all NONE'}{enabled}")
    if out:
        write_png(out, render_pipeline(pipeline, coords, scene, (384, 384)), flip=False)
    return result.ok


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
