"""Median wall time per 512×512 frame for every technique, with the floors, in one run.

Timed around ``ctx.finish()`` (docs/techniques.md, "Measuring on llvmpipe"); the cases
are in docs/history.md, "Benchmarks". Targets: dot3 ≤ perpixel; three-pass emboss
≤ 1.2× its floor; multitexture ≤ 0.9×.
    python benchmarks/bench_frame.py [--frames 40] [--size 512x512]
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import time

import moderngl

from bumpdemo import Scene
from bumpdemo.rendering import Renderer
from bumpdemo.techniques.base import Frame, Technique, set_uniforms

_VERT = """#version 330 core
uniform mat4 u_mvp;
in vec3 in_position;
in vec2 in_texcoord;
out vec2 v_texcoord;
invariant gl_Position;
void main() { gl_Position = u_mvp * vec4(in_position, 1.0); v_texcoord = in_texcoord; }
"""
_FLAT = """#version 330 core
out vec4 frag_color;
void main() { frag_color = vec4(0.8, 0.5, 0.3, 1.0); }
"""
_ONE_TEXTURE = """#version 330 core
uniform sampler2D u_map;
in vec2 v_texcoord;
out vec4 frag_color;
void main() { frag_color = vec4(texture(u_map, v_texcoord).rgb * 0.5, 1.0); }
"""


class _Floor(Technique):
    """Benchmark-only technique: plain passes of a trivial shader.

    ``maps`` names the texture of each pass: "color" (the colour texture), or "bump" /
    "inverted" (emboss's own two maps, with their filtering), so the emboss floor reads
    exactly the textures emboss reads, without shift, lighting or doubling.
    """

    def __init__(self, ctx: moderngl.Context, resources, fragment: str,  # noqa: ANN001
                 maps: tuple[str | None, ...]) -> None:
        super().__init__(ctx, resources)
        self.prog = self.program(ctx.program(vertex_shader=_VERT, fragment_shader=fragment))
        self.maps = maps

    def draw(self, frame: Frame) -> None:
        mesh = self.resources.mesh(frame.scene)
        set_uniforms(self.prog, u_mvp=frame.mvp, u_map=0)
        self.ctx.enable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        vao = self.vao(self.prog, mesh)
        for k, name in enumerate(self.maps):
            if name == "color":
                self.resources.color_texture(frame.scene).use(location=0)
            elif name is not None:
                bump, inverted = self.resources.emboss_maps(frame.scene)
                (bump if name == "bump" else inverted).use(location=0)
            if k:
                self.ctx.enable(moderngl.BLEND)
                self.ctx.blend_func = moderngl.ONE, moderngl.ONE
                self.ctx.depth_func = "=="
            vao.render(moderngl.TRIANGLES)


def time_frames(r: Renderer, cases: list[tuple[str, str, Scene]], size: tuple[int, int],
                frames: int) -> dict[str, float]:
    """Median frame time per case. The cases take turns frame by frame (round robin), so
    a load change on this shared 2-core machine hits all of them alike and the ratios
    stay meaningful."""
    fbo = r.framebuffer(size)
    for _, technique, scene in cases:  # warm-up: shader variants, textures, JIT
        for _ in range(3):
            r.draw(scene, technique, fbo, size)
        r.ctx.finish()
    samples: dict[str, list[float]] = {label: [] for label, _, _ in cases}
    for _ in range(frames):
        for label, technique, scene in cases:
            t = time.perf_counter()
            r.draw(scene, technique, fbo, size)
            r.ctx.finish()
            samples[label].append(time.perf_counter() - t)
    return {label: statistics.median(v) for label, v in samples.items()}


#: The cases' labels, in the order measured and printed.
FLAT, THREE_PASS_FLOOR = "floor: flat colour", "floor: 3 one-texture passes"


def measure(frames: int, size: tuple[int, int]) -> tuple[dict[str, float], str]:
    """Median seconds per frame of every case (one run, round robin) and the GL renderer."""
    scene = Scene()
    with Renderer() as r:
        r.add_technique(_Floor(r.ctx, r.resources, _FLAT, (None,)), "floor:flat")
        r.add_technique(_Floor(r.ctx, r.resources, _ONE_TEXTURE, ("bump", "inverted", "color")),
                        "floor:3x one-texture")
        rows = [
            (FLAT, "floor:flat", scene),
            ("textured", "textured", scene),
            ("dot3 GeForce3 (1 pass)", "dot3", scene),
            ("dot3 GeForce 256 (3 passes)", "dot3", scene.replace(profile="geforce256")),
            ("perpixel", "perpixel", scene),
            ("reference (ray-cast)", "reference", scene),
            (THREE_PASS_FLOOR, "floor:3x one-texture", scene),
            ("emboss three-pass", "emboss", scene),
            ("emboss multitexture", "emboss", scene.replace(emboss_path="multitexture")),
            ("reflect (texture shaders)", "reflect", scene),
            ("reflect const eye", "reflect", scene.replace(reflect_eye="const")),
            ("embm offset", "embm", scene),
            ("embm luminance", "embm", scene.replace(embm_form="luminance")),
            ("reference offset mode", "reference", scene.replace(reference_mode="offset")),
            ("lut Blinn (texture shaders)", "lut", scene),
            ("lut Cook-Torrance", "lut", scene.replace(brdf="cook-torrance")),
            ("reference brdf (Cook-Torrance)", "reference",
             scene.replace(reference_mode="brdf", brdf="cook-torrance")),
        ]
        return time_frames(r, rows, size, frames), str(r.ctx.info["GL_RENDERER"])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=40)
    ap.add_argument("--size", default="512x512")
    args = ap.parse_args()
    size = tuple(int(x) for x in args.size.split("x"))
    times, renderer = measure(args.frames, size)
    print(f"median wall time per {size[0]}x{size[1]} frame, {args.frames} frames, "
          f"{renderer}, {platform.processor() or platform.machine()} x{os.cpu_count()}")
    flat = times[FLAT]
    for label, t in times.items():
        print(f"  {label:<30} {t * 1000:7.2f} ms   {t / flat:5.2f}x flat")
    ref, dot3 = times["reference (ray-cast)"], times["dot3 GeForce3 (1 pass)"]
    perpixel = times["perpixel"]
    floor3 = times[THREE_PASS_FLOOR]
    print(f"  dot3 / perpixel                {dot3 / perpixel:5.2f}   (target <= 1.0)")
    print(f"  reference / perpixel           {ref / perpixel:5.2f}   (the ray cast's cost)")
    print(f"  reference / dot3               {ref / dot3:5.2f}")
    print(f"  textured / flat                {times['textured'] / flat:5.2f}")
    print(f"  emboss three-pass / its floor  {times['emboss three-pass'] / floor3:5.2f}   "
          "(target <= 1.2)")
    print(f"  emboss multitexture / floor    {times['emboss multitexture'] / floor3:5.2f}   "
          "(target <= 0.9)")
    print(f"  reflect / dot3                 {times['reflect (texture shaders)'] / dot3:5.2f}")
    for label in ("embm offset", "embm luminance"):
        print(f"  {label + ' / dot3':<30} {times[label] / dot3:5.2f}")
    print(f"  lut / dot3                     {times['lut Blinn (texture shaders)'] / dot3:5.2f}")


if __name__ == "__main__":
    main()
