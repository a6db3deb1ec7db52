"""Python-side time per viewer frame, per technique. Target: <= 0.3 ms; Frame.of of an
unchanged scene and a slot's source key without a file-system call (a few µs each).

Runs the viewer's loop body in a real 1×1 glfw window (a private Xvfb without DISPLAY)
and subtracts the time inside the GL driver's calls (docs/history.md, "Benchmarks").
    python benchmarks/bench_viewer.py [--frames 400] [--rounds 3]
"""

from __future__ import annotations

import argparse
import itertools
import os
import shutil
import statistics
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from tests.helpers import start_xvfb  # noqa: E402

TARGET_MS = 0.3


def private_display() -> subprocess.Popen[bytes]:
    """A private Xvfb; sets DISPLAY for this process."""
    if shutil.which("Xvfb") is None:
        sys.exit("bench_viewer: no DISPLAY and no Xvfb (apt-get install xvfb)")
    try:
        proc, display = start_xvfb("640x480x24")
    except RuntimeError as exc:
        sys.exit(f"bench_viewer: {exc}")
    os.environ["DISPLAY"] = display
    os.environ.setdefault("LIBGL_ALWAYS_SOFTWARE", "1")
    return proc


def per_call_ns(fn: Callable[[], object], n: int = 2000) -> float:
    """Median of 7 batches of ``n`` calls, ns per call."""
    fn()
    batches = []
    for _ in range(7):
        t = time.perf_counter_ns()
        for _ in range(n):
            fn()
        batches.append((time.perf_counter_ns() - t) / n)
    return statistics.median(batches)


class GlCallTimer:
    """Wraps the moderngl methods that call into the driver; sums the time spent in them."""

    def __init__(self) -> None:
        import moderngl

        self.ns = 0
        self._saved = []
        targets = [(moderngl.VertexArray, "render"), (moderngl.Framebuffer, "use"),
                   (moderngl.Framebuffer, "clear"), (moderngl.Texture, "use"),
                   (moderngl.TextureCube, "use"), (moderngl.Texture, "write"),
                   (moderngl.Context, "enable"), (moderngl.Context, "disable")]
        for cls, name in targets:
            original = getattr(cls, name)
            self._saved.append((cls, name, original))
            setattr(cls, name, self._timed(original))

    def _timed(self, fn: Callable[..., object]) -> Callable[..., object]:
        def wrapper(*args: object, **kwargs: object) -> object:
            t = time.perf_counter_ns()
            try:
                return fn(*args, **kwargs)
            finally:
                self.ns += time.perf_counter_ns() - t

        return wrapper

    def restore(self) -> None:
        for cls, name, original in self._saved:
            setattr(cls, name, original)


def frame_loop(viewer, frames: int, gl: GlCallTimer) -> dict[str, float]:  # noqa: ANN001
    """The loop body of Viewer.run (poll, tick, draw), timed per part; swap untimed."""
    glfw = viewer.glfw
    parts: dict[str, list[int]] = {k: [] for k in ("poll", "tick", "draw", "total", "gl")}
    last = time.perf_counter()
    for k in range(frames + 20):
        gl.ns = 0
        t0 = time.perf_counter_ns()
        glfw.poll_events()
        t1 = time.perf_counter_ns()
        now = time.perf_counter()
        viewer.tick(now, now - last)
        last = now
        t2 = time.perf_counter_ns()
        viewer.draw()
        t3 = time.perf_counter_ns()
        glfw.swap_buffers(viewer.window)
        if k >= 20:  # after the warm-up (programs compiled, textures built)
            for name, dt in (("poll", t1 - t0), ("tick", t2 - t1), ("draw", t3 - t2),
                             ("total", t3 - t0), ("gl", gl.ns)):
                parts[name].append(dt)
    result = {name: statistics.median(v) / 1e6 for name, v in parts.items()}
    result["python"] = statistics.median(t - g for t, g in zip(parts["total"], parts["gl"],
                                                                strict=True)) / 1e6
    return result


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=400)
    ap.add_argument("--rounds", type=int, default=3)
    args = ap.parse_args()
    xvfb = None if os.environ.get("DISPLAY") else private_display()
    try:
        run(args.frames, args.rounds)
    finally:
        if xvfb is not None:
            xvfb.terminate()
            xvfb.wait()


def run(frames: int, rounds: int) -> None:
    from bumpdemo.scene import Scene
    from bumpdemo.techniques import TECHNIQUES
    from bumpdemo.viewer import ViewerOptions
    from bumpdemo.viewer.app import Viewer

    print(f"viewer loop body, 1x1 framebuffer, light animating, HUD on, demo torus 64x32; "
          f"median of {frames} frames, best of {rounds} rounds, ms")
    print(f"  {'technique':<10} {'total':>7} {'in GL':>7} {'Python':>7}   "
          f"{'poll':>6} {'tick':>6} {'draw':>6}   (Python target <= {TARGET_MS})")
    gl = GlCallTimer()
    viewer = None
    try:
        for technique in TECHNIQUES:
            results = []
            for _ in range(rounds):
                if viewer is not None:
                    viewer.close()
                viewer = Viewer(ViewerOptions(scene=Scene(), technique=technique, size=(1, 1),
                                              vsync=False))
                results.append(frame_loop(viewer, frames, gl))
            r = min(results, key=lambda x: x["python"])
            flag = "" if r["python"] <= TARGET_MS else "  over"
            print(f"  {technique:<10} {r['total']:7.3f} {r['gl']:7.3f} {r['python']:7.3f}   "
                  f"{r['poll']:6.3f} {r['tick']:6.3f} {r['draw']:6.3f}{flag}")
    finally:
        gl.restore()
    assert viewer is not None
    try:
        breakdown(viewer)
    finally:
        viewer.close()


def breakdown(viewer) -> None:  # noqa: ANN001 - Viewer, its window current
    """Median us per call of the pieces of one frame (textured: the simplest lit technique)."""
    import numpy as np

    from bumpdemo.gl.scene_cache import source_key
    from bumpdemo.scene import color_source
    from bumpdemo.techniques.base import Frame, set_uniforms
    from bumpdemo.viewer import controls
    from bumpdemo.viewer.hud import hud_lines

    renderer, state = viewer.renderer, viewer.state
    scene = state.scene
    fbo = viewer.canvas.ensure((1, 1))
    tech = renderer.technique("textured")
    frame = Frame.of(scene, (1, 1))
    lines = hud_lines(state, 60.0)
    viewer.hud.update(lines)
    step = itertools.count()
    rows: list[tuple[str, Callable[[], object]]] = [
        ("glfw.poll_events()", viewer.glfw.poll_events),
        ("controls.advance (a new Scene: replace + validation)",
         lambda: controls.advance(state, 0.016)),
        ("  Scene.replace(light=...)", lambda: scene.replace(light=(1.0, 2.0, 3.0))),
        ("Frame.of(fresh scene, size) incl. Scene.replace",
         lambda: Frame.of(scene.replace(camera_azimuth=1.0), (1, 1))),
        ("Frame.of(same scene again, size)", lambda: Frame.of(scene, (1, 1))),
        ("Frame.of(a new light every call) incl. Scene.replace",
         lambda: Frame.of(scene.replace(light=(1e-3 * next(step), 2.0, 3.0)), (1, 1))),
        ("  scene.modelview_matrix()", scene.modelview_matrix),
        ("  scene.light_model_space() (inverse model-view)", scene.light_model_space),
        ("  scene.eye_model_space() (inverse model-view)", scene.eye_model_space),
        ("  scene.projection_matrix()", scene.projection_matrix),
        ("resources.mesh(scene) (slot lookup)", lambda: renderer.resources.mesh(scene)),
        ("resources.color_texture(scene) (slot key: glob + stat)",
         lambda: renderer.resources.color_texture(scene)),
        ("  source_key(color_source(scene))", lambda: source_key(color_source(scene))),
    ]
    if hasattr(renderer.resources, "source_key"):  # per source, looked up once
        rows.append(("  resources.source_key('heightfield', same source)",
                     lambda: renderer.resources.source_key("heightfield", scene.heightfield)))
    rows += [
        ("set_uniforms(textured program, 6 values, unchanged)",
         lambda: set_uniforms(tech.prog, u_mvp=frame.mvp, u_light_model=frame.light_model,
                              u_light_color=np.asarray(scene.light_color),
                              u_ambient=scene.ambient, u_color_map=0)),
    ]
    from bumpdemo.gl import context

    if hasattr(context, "make_current"):
        rows.append(("context.make_current(ctx) (Renderer.draw calls it)",
                     lambda: context.make_current(renderer.ctx)))
    rows += [
        ("renderer.draw(scene, 'textured', fbo, 1x1) in all",
         lambda: renderer.draw(scene, "textured", fbo, (1, 1))),
        ("hud_lines(state, fps)", lambda: hud_lines(state, 60.0)),
        ("hud.update(same text) (no re-rasterising)", lambda: viewer.hud.update(lines)),
        ("present quad + HUD quad (2 draws)", lambda: (
            viewer.quad.draw(viewer.canvas.color, (0, 0, 1, 1), (1, 1), flip_y=True,
                             blend=False), viewer.hud.draw((1, 1)))),
    ]
    print("\nparts of a frame (textured), median us per call:")
    for label, fn in rows:
        n = 200 if "draw" in label else 2000
        print(f"  {label:<56} {per_call_ns(fn, n) / 1000:8.1f}")
        if "draw" in label:
            renderer.ctx.finish()


if __name__ == "__main__":
    main()
