"""``bumpdemo turntable``: an animated loop of the torus turning (or the light, or the
camera going round), one technique or several side by side.

One renderer draws every frame (one GL context, every map built once); the frames are
encoded by Pillow into an animated GIF, PNG (APNG) or WebP, chosen by the extension of
``--out``, and written atomically. A progress line with the time left goes to stderr.
"""

from __future__ import annotations

import argparse

import numpy as np
from PIL import Image, ImageDraw

from ..errors import BumpdemoError
from ..files.outputs import (
    GIF_MAX_FPS,
    GIF_MIN_DELAY_MS,
    OutputTarget,
    check_output,
    check_picture_size,
    emit,
    write_image,
)
from ..gl.context import BACKENDS
from ..maps.fonts import load_font
from ..rendering import Renderer
from ..scene import Scene, parse_float, show
from ..techniques import check_technique, technique_names
from ..techniques.drawable import check_drawable, drawable
from ..transforms import rotate_about
from ..viewer.controls import fit_light
from .common import (
    BACKEND_HELP,
    add_scene_arguments,
    frame_count,
    parse_size,
    refuse_to_overwrite_an_input,
    scene_from_args,
)
from .left_out import add_quiet_argument, note, note_left_out, note_model
from .progress import Progress

ORBITS = ("model", "light", "camera", "camera-light")
#: Pillow's format name for each output extension.
MAX_FRAMES = 3600
#: The most bytes the rendered frames may take together (frames × width × height × 3,
#: all held until the loop is encoded; encoding needs about as much again).
MAX_FRAME_BYTES = 1 << 30
LABEL_COLOR = (230, 232, 236)



def _fps(text: str) -> float:
    try:
        fps = parse_float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected frames per second, got {show(text)}"
                                         ) from None
    if not 0.1 <= fps <= 100:  # GIF holds delays in 1/100 s
        raise argparse.ArgumentTypeError(f"fps must be 0.1..100, got {text}")
    return fps


def technique_list(text: str) -> tuple[str, ...]:
    """``all``, one name, or names separated by commas (side by side)."""
    if text == "all":
        return technique_names()
    try:
        return tuple(check_technique(name.strip()) for name in text.split(","))
    except BumpdemoError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None



def orbit_scene(scene: Scene, orbit: str, fraction: float) -> Scene:
    """``scene`` a ``fraction`` of the way round one turn of ``orbit``.

    model: the torus turns about y (``model_rotation``'s second angle); camera: the
    camera goes round the torus (``camera_azimuth``) and the light stays where it is in
    the world, so half the turn looks at the unlit side; camera-light: the light goes
    round with the camera (about the same world y axis), so the lit side stays in view;
    light: the light circles about the axis from the torus to the camera, so it stays
    on the viewer's side (as the viewer's animated light does).
    """
    degrees = 360.0 * fraction
    if orbit == "model":
        rx, ry, rz = scene.pose()  # a mesh's default pose is MESH_POSE
        return scene.replace(model_rotation=(rx, (ry + degrees + 180.0) % 360.0 - 180.0, rz))
    if orbit in ("camera", "camera-light"):
        turned = scene.replace(camera_azimuth=(scene.camera_azimuth + degrees + 180.0)
                               % 360.0 - 180.0)
        if orbit == "camera":
            return turned
        light = rotate_about(scene.light, np.array([0.0, 1.0, 0.0]), degrees)
        return turned.replace(light=fit_light(light, scene.light))
    eye = scene.eye_position()
    turned = rotate_about(scene.light, eye / np.linalg.norm(eye), degrees)
    # Scaled back into the scene's range (direction kept) exactly as the viewer's
    # circling light is: turning (1e30, 1e30, 0) puts 1.4e30 into one axis.
    return scene.replace(light=fit_light(turned, scene.light))


def _labelled(frames: list[np.ndarray], names: tuple[str, ...]) -> np.ndarray:
    """Frames side by side; with several, each named in its top-left corner."""
    row = np.concatenate(frames, axis=1) if len(frames) > 1 else frames[0]
    if len(frames) == 1:
        return row
    image = Image.fromarray(row)
    draw = ImageDraw.Draw(image)
    w = frames[0].shape[1]
    font = load_font(max(10, w // 16))
    for k, name in enumerate(names):
        draw.text((k * w + w // 32, w // 40), name, fill=LABEL_COLOR, font=font)
    return np.asarray(image)



def check_loop_size(target: OutputTarget, techniques: int, size: tuple[int, int],
                    frames: int) -> None:
    """Refuse, before rendering, a loop the format cannot hold (WebP: 16383 pixels a
    side …) or whose frames would take more than :data:`MAX_FRAME_BYTES` of memory."""
    width, height = size[0] * techniques, size[1]
    check_picture_size(target, width, height,
                       hint="use a smaller --size or fewer techniques")
    total = frames * width * height * 3
    if total > MAX_FRAME_BYTES:
        most = MAX_FRAME_BYTES // (width * height * 3)
        fix = (f"use at most --frames {most}, a smaller --size or fewer techniques" if most
               else "use a smaller --size or fewer techniques")
        raise BumpdemoError(f"{frames} frame{'s' if frames > 1 else ''} of {width}x{height} "
                            "would take "
                            f"{total / 2**20:.0f} MiB, above the {MAX_FRAME_BYTES >> 20} MiB "
                            f"limit for a loop; {fix}")


def run(args: argparse.Namespace) -> int:
    """Render the loop, encode it, write it atomically; print its path."""
    target = check_output(args.out, frames=True)  # the format follows the extension
    fps = args.fps
    if target.format == "GIF" and fps > GIF_MAX_FPS:
        fps = GIF_MAX_FPS
        note(args, f"--fps {args.fps:g} lowered to {fps:g} for GIF (frames of at least "
                   f"{GIF_MIN_DELAY_MS} ms; browsers play shorter ones at 100 ms); .png or "
                   ".webp keep it")
    scene = scene_from_args(args)
    refuse_to_overwrite_an_input(target, scene, args)
    names: tuple[str, ...] = args.technique
    if args.technique == technique_names():  # all: those that can draw the scene
        names = drawable(scene, names)
    for name in names:
        check_drawable(scene, name)  # reference with a mesh: one line, exit 2
    check_loop_size(target, len(names), args.size, args.frames)
    note_model(args, scene, names)
    note_left_out(args, scene, names)
    frames = []
    progress = Progress(args.frames, "turntable", warmup=True)  # frame 1 compiles, builds
    with Renderer(backend=args.backend) as renderer:
        for k in range(args.frames):
            frame_scene = orbit_scene(scene, args.orbit, k / args.frames)
            tiles = [renderer.render(frame_scene, name, args.size) for name in names]
            frames.append(_labelled(tiles, names))
            progress.step(k + 1)
    write_image(frames, target, fps=fps)
    if not target.stdout:
        emit(str(target))
    return 0


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    """Register ``turntable``."""
    p = subparsers.add_parser(
        "turntable", help="render an animated loop (GIF, PNG or WebP) of the torus turning",
        description="Render a looping animation: the torus turns (or the light, or the "
                    "camera, goes round), one technique or several side by side.")
    p.add_argument("--technique", type=technique_list, default=("dot3", "emboss"),
                   metavar="NAME[,NAME...]|all",
                   help=f"technique(s) side by side: {', '.join(technique_names())}, or all "
                        "(default: dot3,emboss)")
    p.add_argument("--frames", type=frame_count(MAX_FRAMES), default=36, metavar="N",
                   help="frames in one turn (default: 36)")
    p.add_argument("--fps", type=_fps, default=12.0, metavar="F",
                   help="frames per second, 0.1..100 (default: 12; a GIF plays at most "
                        "50, so more is lowered to 50 with a note)")
    p.add_argument("--size", type=parse_size, default=(256, 256), metavar="WxH",
                   help="size of each technique's frame (default: 256x256)")
    p.add_argument("--orbit", choices=ORBITS, default="model",
                   help="what goes round: the torus (model), the light, the camera (the "
                        "light stays put, so half the turn shows the unlit side), or the "
                        "camera with the light (camera-light) (default: model)")
    p.add_argument("--out", required=True, metavar="PATH",
                   help="output file: .gif, .png (animated PNG) or .webp; for a video, "
                        "write .png and convert it with ffmpeg (the error for .mp4 says how)")
    p.add_argument("--backend", choices=("auto", *BACKENDS), default="auto", help=BACKEND_HELP)
    add_quiet_argument(p)
    add_scene_arguments(p)
