"""The viewer's soak test driver: ``python -m tests.soak [--size WxH] [--no-vsync] FRAMES``.

Drives the real viewer loop, in a real window, the way a user would — key presses
(every technique's number key, every toggle), mouse drags and scrolls, resizes to
1×1 and a 0×0 minimise — and counts the live GL objects after a warm-up and at the
end; exit status 1 if they grew. Test tooling, so it lives with the tests
(``tests/test_viewer_window.py`` runs it in Xvfb); the viewer only offers the hook,
:meth:`bumpdemo.viewer.app.Viewer.run`'s ``driver``.
"""

from __future__ import annotations

import argparse
import ctypes
import gc
import sys
import time
from typing import Any

import moderngl

from bumpdemo.scene import Scene
from bumpdemo.viewer.app import Viewer
from bumpdemo.viewer.controls import (
    KEY_0,
    KEY_1,
    KEY_C,
    KEY_E,
    KEY_EQUAL,
    KEY_F1,
    KEY_G,
    KEY_H,
    KEY_M,
    KEY_MINUS,
    KEY_P,
    KEY_R,
    KEY_S,
    KEY_SPACE,
    MOUSE_BUTTON_LEFT,
    MOUSE_BUTTON_RIGHT,
    apply_key,
    digit_techniques,
    drag,
    scroll,
)
from bumpdemo.viewer.options import ViewerOptions

# ---- live GL objects (the soak test's measure) --------------------------------------
_GL_KINDS = ("Buffer", "Texture", "Framebuffer", "Renderbuffer", "VertexArray", "Program",
             "Shader", "Sampler", "Query")


def gl_object_counts(ctx: moderngl.Context, get_proc_address: Any) -> dict[str, int]:
    """How many GL names of each kind are alive in the current context.

    Asks GL itself (``glIsBuffer`` … for every name up to well past the highest one in
    use), so an object leaked with its Python wrapper dropped still counts.
    """
    proto = ctypes.CFUNCTYPE(ctypes.c_ubyte, ctypes.c_uint)
    probes = [ctx.buffer(reserve=4), ctx.texture((1, 1), 4), ctx.renderbuffer((1, 1))]
    highest = max(p.glo for p in probes)
    for p in probes:
        p.release()
    highest = max(highest, *(getattr(o, "glo", 0) or 0 for o in _live_moderngl_objects()))
    limit = 2 * highest + 1024
    counts = {}
    for kind in _GL_KINDS:
        address = get_proc_address(f"glIs{kind}")
        if not address:
            continue
        is_kind = proto(address)
        counts[kind] = sum(1 for name in range(1, limit) if is_kind(name))
    return counts


def _live_moderngl_objects() -> list[Any]:
    kinds = (moderngl.Buffer, moderngl.Texture, moderngl.TextureCube, moderngl.Framebuffer,
             moderngl.Renderbuffer, moderngl.VertexArray, moderngl.Program)
    return [o for o in gc.get_objects() if isinstance(o, kinds)
            and not isinstance(getattr(o, "mglo", None), moderngl.InvalidObject)]


def viewer_gl_objects(viewer: Viewer) -> dict[str, int]:
    return gl_object_counts(viewer.ctx, viewer.glfw.get_proc_address)


# ---- the driver -------------------------------------------------------------------------
def soak_keys() -> tuple[int, ...]:
    """Every technique's number key (from the registry), then every toggle."""
    digits = tuple(KEY_1 + k for k, name in enumerate(digit_techniques()) if name)
    return (*digits, KEY_0, KEY_SPACE, KEY_S, KEY_C, KEY_M, KEY_EQUAL, KEY_MINUS, KEY_H, KEY_G,
            KEY_E, KEY_R, KEY_F1, KEY_P, KEY_SPACE)


class Soak:
    """Drive the real loop with toggles, input and resizes, in a schedule that repeats.

    Every ``KEY_EVERY`` frames the next key of :func:`soak_keys` is pressed (through
    the same path as a real key press), every ``INPUT_EVERY`` frames the mouse drags
    and scrolls, and every ``resize_every`` frames the window takes the next size of
    :data:`SIZES` (``None``: minimised, simulated as a 0×0 framebuffer). The schedule
    repeats exactly every :attr:`period` frames: two rounds of the keys (a toggle
    pressed twice is back where it started), the sizes cycled in each round, the drags
    one way in the first round and back in the second. So the viewer is in the same
    state at every multiple of the period, and the same GL objects should be alive
    then: after one period of warm-up (every technique and resource built once) the
    live GL objects of each kind are counted, and again after ``frames`` more frames
    (rounded up to whole periods); the result is 1 if any kind grew. A leak of one
    object per period shows after a few periods as surely as after thousands of frames.
    """

    SIZES: tuple[tuple[int, int] | None, ...] = ((160, 120), (1, 1), (200, 90), None,
                                                 (64, 180), (128, 128))
    KEY_EVERY = 2
    INPUT_EVERY = 1

    def __init__(self, frames: int) -> None:
        self.keys = soak_keys()
        self.round = len(self.keys) * self.KEY_EVERY
        self.resize_every = max(1, self.round // len(self.SIZES))
        self.period = 2 * self.round
        self.warmup = self.period
        self.frames = -(-max(1, frames) // self.period) * self.period
        self.index = 0
        self.start: dict[str, int] = {}
        self.result = 0
        self._t0 = 0.0

    def step(self, viewer: Viewer) -> bool:
        """Act for frame ``index``; True when done."""
        k = self.index
        self.index += 1
        if k == self.warmup:
            self.start = viewer_gl_objects(viewer)
            self._t0 = time.perf_counter()
            print(f"soak: warm-up done after {k} frames; GL objects {self.start}", flush=True)
        if k == self.warmup + self.frames:
            self.finish(viewer)
            return True
        p = k % self.period  # the place in the schedule: the same state at the same p
        if p % self.KEY_EVERY == 0:
            key = self.keys[(p // self.KEY_EVERY) % len(self.keys)]
            viewer.set_state(apply_key(viewer.state, key))
        if p % self.INPUT_EVERY == 0:
            sign = 1 if p < self.round else -1
            state = drag(viewer.state, MOUSE_BUTTON_LEFT, 3 * sign, 2 * sign)
            state = drag(state, MOUSE_BUTTON_RIGHT, -2 * sign, sign)
            viewer.set_state(scroll(state, 0.5 * sign))
        if p % self.resize_every == 0:
            size = self.SIZES[(p // self.resize_every) % len(self.SIZES)]
            if size is None:
                viewer._on_framebuffer_size(viewer.window, 0, 0)
            else:
                glfw = viewer.glfw
                glfw.set_window_size(viewer.window, *size)
                viewer._on_framebuffer_size(viewer.window,
                                            *glfw.get_framebuffer_size(viewer.window))
        return False

    def finish(self, viewer: Viewer) -> None:
        end = viewer_gl_objects(viewer)
        seconds = time.perf_counter() - self._t0
        start_total, end_total = sum(self.start.values()), sum(end.values())
        grew = {kind: (self.start.get(kind, 0), n) for kind, n in end.items()
                if n > self.start.get(kind, 0)}
        print(f"soak: {self.frames} frames ({self.frames // self.period} periods of "
              f"{self.period}) in {seconds:.2f} s after warm-up; GL objects {end}", flush=True)
        print(f"soak: gl_objects start={start_total} end={end_total} "
              f"frames_drawn={viewer.frames_drawn}", flush=True)
        if grew:
            print(f"soak: grew (start, end): {grew}", flush=True)
        self.result = 1 if grew else 0


def main(argv: list[str] | None = None) -> int:
    """Open the viewer (default scene, paused light) and soak it for FRAMES frames."""
    parser = argparse.ArgumentParser(prog="python -m tests.soak")
    parser.add_argument("frames", type=int)
    parser.add_argument("--size", default="160x120")
    parser.add_argument("--no-vsync", dest="vsync", action="store_false")
    args = parser.parse_args(argv)
    w, h = (int(x) for x in args.size.split("x"))
    viewer = Viewer(ViewerOptions(scene=Scene(), technique="dot3", size=(w, h),
                                  vsync=args.vsync, paused=True))
    try:
        return viewer.run(Soak(max(1, args.frames)))
    finally:
        viewer.close()


if __name__ == "__main__":
    sys.exit(main())
