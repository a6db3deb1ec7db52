"""Helpers several test modules (and the viewer benchmark) share."""

from __future__ import annotations

import itertools
import os
import select
import subprocess
import sys
import time
import warnings
import zlib
from collections.abc import Callable, Sequence
from pathlib import Path

import moderngl
import numpy as np

from bumpdemo.combiners import (
    ALPHA,
    RGB,
    SCALE_BY_ONE_HALF,
    SIGNED_IDENTITY,
    SPARE0,
    SPARE1,
    UNSIGNED_INVERT,
    ZERO,
    A,
    B,
    C,
    CombinerSetup,
    D,
    G,
    Register,
)
from bumpdemo.scene import Scene
from tests import zygote


def png_chunk(kind: bytes, data: bytes) -> bytes:
    """One PNG chunk: length, type, data, CRC."""
    crc = zlib.crc32(kind + data) & 0xFFFFFFFF
    return len(data).to_bytes(4, "big") + kind + data + crc.to_bytes(4, "big")


def png_header_only(width: int, height: int, *, idat: bool = True) -> bytes:
    """A PNG whose header claims width×height but holds (almost) no pixel data: the
    cheap way to test refusals that must come from the header alone."""
    ihdr = width.to_bytes(4, "big") + height.to_bytes(4, "big") + bytes([8, 0, 0, 0, 0])
    body = png_chunk(b"IDAT", zlib.compress(b"\0" * 16)) if idat else b""
    return b"\x89PNG\r\n\x1a\n" + png_chunk(b"IHDR", ihdr) + body + png_chunk(b"IEND", b"")


def observe(cfg: CombinerSetup, stage: int, reg: Register = SPARE0) -> CombinerSetup:
    """Append a stage that maps ``reg`` from [−1, 1] to [0, 1] and route it to the output.

    The final combiner only sees max(0, ·); ``(x + 1)/2`` (SUM of x·1 and 1·1, scale
    ½) shows a stage's signed result exactly.
    """
    for portion, usage in ((RGB, RGB), (ALPHA, ALPHA)):
        cfg.input(stage, portion, A, reg, SIGNED_IDENTITY, usage)
        for variable in (B, C, D):
            cfg.input(stage, portion, variable, ZERO, UNSIGNED_INVERT, usage)
        cfg.output(stage, portion, sum=SPARE1, scale=SCALE_BY_ONE_HALF)
    cfg.final_input(A, SPARE1)
    cfg.final_input(B, ZERO, UNSIGNED_INVERT)
    cfg.final_input(G, SPARE1)
    return cfg


def start_xvfb(screen: str = "800x600x24", timeout: float = 15.0
               ) -> tuple[subprocess.Popen[bytes], str]:
    """A private Xvfb on a display it picks itself (``-displayfd``): (process, ":N").

    Raises RuntimeError (with Xvfb's last words) if it does not come up in ``timeout``.
    """
    read_fd, write_fd = os.pipe()
    proc = subprocess.Popen(
        ["Xvfb", "-displayfd", str(write_fd), "-screen", "0", screen, "-nolisten", "tcp",
         "-noreset"], pass_fds=(write_fd,), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    os.close(write_fd)
    number = b""
    deadline = time.monotonic() + timeout
    while not number.endswith(b"\n") and time.monotonic() < deadline:
        if select.select([read_fd], [], [], 0.2)[0]:
            chunk = os.read(read_fd, 16)
            if not chunk:
                break
            number += chunk
    os.close(read_fd)
    if not number.strip().isdigit():
        proc.kill()
        err = proc.communicate()[1].decode(errors="replace").strip().splitlines()[-3:]
        raise RuntimeError(f"Xvfb did not start: {' / '.join(err)}")
    return proc, f":{int(number)}"


def stop(proc: subprocess.Popen[bytes]) -> None:
    """Terminate a helper process, killing it if it does not go within 5 s."""
    proc.terminate()
    try:
        proc.wait(5)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()


def sine_bumps(size: int, period: int, scale: float) -> tuple[np.ndarray, np.ndarray]:
    """``h = ½ + ½·sin(2πx/P)·sin(2πy/P)`` on a size² grid and its exact unit normals
    at bump ``scale`` (the test pattern for the normal-map differencing schemes)."""
    k = 2 * np.pi / period
    j = np.arange(size)
    x, y = j[None, :], j[:, None]
    h = 0.5 + 0.5 * np.sin(k * x) * np.sin(k * y)
    exact = np.stack(np.broadcast_arrays(
        -scale * 0.5 * k * np.cos(k * x) * np.sin(k * y),
        -scale * 0.5 * k * np.sin(k * x) * np.cos(k * y), 1.0), axis=-1)
    return h, exact / np.linalg.norm(exact, axis=-1, keepdims=True)


def run_entry(main: Callable[[list[str]], int], capsys, *argv: object  # noqa: ANN001
              ) -> tuple[int, str, str]:
    """(exit status, stdout, stderr) of a command-line ``main`` run in-process."""
    try:
        code = main([str(a) for a in argv])
    except SystemExit as exc:  # argparse errors
        code = exc.code
    out, err = capsys.readouterr()
    return code, out, err


def shade_row(ctx: moderngl.Context, vertex: str, fragment: str, width: int,
              textures: Sequence[moderngl.Texture], **uniforms: object) -> np.ndarray:
    """Run a full-screen-triangle program into a (1, width) RGBA32F target: what a
    shader computes per probe (probe i = pixel i). ``textures`` bind to units 0, 1, …"""
    target = ctx.texture((width, 1), 4, dtype="f4")
    fbo = ctx.framebuffer([target])
    prog = ctx.program(vertex_shader=vertex, fragment_shader=fragment)
    vao = ctx.vertex_array(prog, [])
    try:
        fbo.use()
        ctx.viewport = (0, 0, width, 1)
        for unit, texture in enumerate(textures):
            texture.use(unit)
        for name, value in uniforms.items():
            if isinstance(value, list):
                prog[name].value = value
            else:
                prog[name] = value
        vao.render(moderngl.TRIANGLES, vertices=3)
        return np.frombuffer(target.read(), np.float32).reshape(width, 4)
    finally:
        for obj in (vao, prog, fbo, target):
            obj.release()


ROOT = Path(__file__).resolve().parents[1]


def display_env(display: str | None) -> dict[str, str]:
    """This environment for a subprocess on X display ``display`` (none: no display),
    with the checkout importable and Mesa's software GLX."""
    env = {k: v for k, v in os.environ.items()
           if k not in ("DISPLAY", "WAYLAND_DISPLAY", "XDG_SESSION_TYPE")}
    env.update(PYTHONPATH=str(ROOT), LIBGL_ALWAYS_SOFTWARE="1", PYGLFW_LIBRARY_VARIANT="x11")
    if display:
        env["DISPLAY"] = display
    return env


#: The NumPy twin's (``shading.per_pixel.shade_dot3``) argument for each scene uniform
#: of the exact formula (``techniques.base.SCENE_UNIFORMS``): the oracles take the
#: scene's parameters through :func:`twin_arguments`, so a new field cannot reach the
#: shaders and miss the twin (tests/test_uniforms.py checks both lists agree).
TWIN_ARGUMENTS = {"u_light_color": "color_l", "u_ambient": "ambient",
                  "u_shininess": "shininess", "u_specular": "specular"}


def twin_arguments(scene: object, **overrides: object) -> dict[str, object]:
    """``shade_dot3``'s scene arguments (``color_l``, ``ambient``, …) from ``scene``, as
    :data:`~bumpdemo.techniques.base.SCENE_UNIFORMS` gives them to the shaders."""
    from bumpdemo.techniques.base import SCENE_UNIFORMS

    values = {TWIN_ARGUMENTS[name]: get(scene) for name, get in SCENE_UNIFORMS.items()}
    return {**values, **overrides}


def gl_initial_setup(profile=None):  # noqa: ANN001, ANN201
    """A CombinerSetup holding a fresh GL context's combiner state, written here from the
    NV_register_combiners tables (5: each general portion A = PRIMARY_COLOR, B = ZERO
    inverted, C = D = ZERO, sum -> SPARE0; 6: the final combiner's standard colour sum and
    fog; NUM_GENERAL_COMBINERS_NV 1), independently of the C reader's own table."""
    from bumpdemo import combiners as rc

    setup = rc.CombinerSetup(profile or rc.GEFORCE3).num_general_combiners(1)
    for usage in (rc.RGB, rc.ALPHA):
        setup.input(0, usage, rc.A, rc.PRIMARY_COLOR, rc.UNSIGNED_IDENTITY, usage)
        setup.input(0, usage, rc.B, rc.ZERO, rc.UNSIGNED_INVERT, usage)
        setup.output(0, usage, sum=rc.SPARE0)
    return (setup.final_input(rc.A, rc.FOG, rc.UNSIGNED_IDENTITY, rc.ALPHA)
            .final_input(rc.B, rc.SPARE0_PLUS_SECONDARY_COLOR).final_input(rc.C, rc.FOG)
            .final_input(rc.G, rc.SPARE0, rc.UNSIGNED_IDENTITY, rc.ALPHA))


# ---- running the command line ----------------------------------------------------------
#: What a fresh interpreter ignores (``python -W`` and PYTHONWARNINGS unset).
_IGNORED_BY_DEFAULT = (DeprecationWarning, PendingDeprecationWarning, ImportWarning,
                       ResourceWarning)


def run_bumpdemo(*args: object, cwd: str | os.PathLike[str] | None = None,
                 stdin: bytes | None = None, env: dict[str, str | None] | None = None,
                 text: bool = True) -> subprocess.CompletedProcess:
    """``bumpdemo ARGS`` run *in this process*, as ``python -m bumpdemo`` would run it:
    the same :func:`bumpdemo.cli.main`, with descriptors 0, 1 and 2 (and ``sys.stdin``,
    ``sys.stdout``, ``sys.stderr`` on them) pointed at temporary files, so that what the
    command writes through Python or straight to a descriptor (``--out -``) is caught,
    and stdin is ``stdin`` (empty by default, like ``subprocess.DEVNULL``). ``cwd`` and
    the variables in ``env`` (added to this environment; ``None`` removes one) hold for
    the call only.

    The result is a :class:`subprocess.CompletedProcess`, like :func:`run_bumpdemo_process`
    (text, or bytes with ``text=False``). Costs no interpreter start-up (0.5–1 s here);
    what needs a real process (closed or full descriptors, signals, resource limits,
    the interpreter's own encoding or import-time environment, a deleted folder) uses
    :func:`run_bumpdemo_process`.
    """
    import io
    import tempfile

    from bumpdemo.cli import main
    from bumpdemo.files import cache, inputs

    argv = [os.fspath(a) if isinstance(a, os.PathLike) else str(a) for a in args]
    saved_env = dict(os.environ)
    saved_cwd = os.getcwd()
    saved_streams = (sys.stdin, sys.stdout, sys.stderr)
    saved_cache, saved_stdin_data = cache._disabled, inputs._stdin_data
    inputs._stdin_data = None  # stdin is read once per process: this "process" has its own
    for stream in saved_streams[1:]:
        stream.flush()
    saved_fds = [os.dup(fd) for fd in (0, 1, 2)]
    files = [tempfile.TemporaryFile() for _ in range(3)]
    files[0].write(stdin or b"")
    files[0].seek(0)
    try:
        for fd, f in enumerate(files):
            os.dup2(f.fileno(), fd)
        sys.stdin = io.TextIOWrapper(io.BufferedReader(io.FileIO(0, "r", closefd=False)),
                                     encoding="utf-8")
        sys.stdout = io.TextIOWrapper(io.BufferedWriter(io.FileIO(1, "w", closefd=False)),
                                      encoding="utf-8")
        sys.stderr = io.TextIOWrapper(io.BufferedWriter(io.FileIO(2, "w", closefd=False)),
                                      encoding="utf-8", line_buffering=True)
        for name, value in (env or {}).items():
            if value is None:
                os.environ.pop(name, None)
            else:
                os.environ[name] = value
        if cwd is not None:
            os.chdir(cwd)
        try:
            with warnings.catch_warnings():
                # A fresh interpreter's filters, and every warning shown again as in a
                # new process (resetting the filters forgets what was shown "once").
                warnings.resetwarnings()
                for category in _IGNORED_BY_DEFAULT:
                    warnings.filterwarnings("ignore", category=category)
                warnings.filterwarnings("default", category=DeprecationWarning,
                                        module="__main__")
                with np.errstate(divide="warn", over="warn", under="ignore",
                                 invalid="warn"):  # NumPy's own defaults
                    code = main(argv)
        except SystemExit as exc:  # argparse's --help and --version
            code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 2)
        for stream in (sys.stdout, sys.stderr):
            try:
                stream.flush()
            except (OSError, ValueError):
                pass
    finally:
        sys.stdin, sys.stdout, sys.stderr = saved_streams
        for fd, saved in enumerate(saved_fds):
            os.dup2(saved, fd)
            os.close(saved)
        os.chdir(saved_cwd)
        os.environ.clear()
        os.environ.update(saved_env)
        cache._disabled, inputs._stdin_data = saved_cache, saved_stdin_data
    outputs = []
    for f in files[1:]:
        f.seek(0)
        data = f.read()
        outputs.append(data.decode("utf-8", errors="replace") if text else data)
    for f in files:
        f.close()
    return subprocess.CompletedProcess(["bumpdemo", *argv], code, *outputs)


def run_bumpdemo_process(*args: object, cwd: str | os.PathLike[str] | None = None,
                         stdin: bytes | None = None, env: dict[str, str] | None = None,
                         text: bool = True, timeout: float = 120,
                         **popen: object) -> subprocess.CompletedProcess:
    """``python -m bumpdemo ARGS`` as a real subprocess: for what only a process shows
    (see :func:`run_bumpdemo`). ``env`` is added to this environment; stdin is
    ``stdin`` or ``/dev/null``; other keywords go to :func:`subprocess.run`."""
    full = {**os.environ, **(env or {})}
    kwargs: dict[str, object] = {"capture_output": True}
    kwargs.update(popen)
    if stdin is not None:
        kwargs["input"] = stdin.decode() if text else stdin
    elif "stdin" not in popen:
        kwargs["stdin"] = subprocess.DEVNULL
    return zygote.run([sys.executable, "-m", "bumpdemo", *map(str, args)], cwd=cwd,
                      env=full, text=text, timeout=timeout, **kwargs)


def assert_one_line_error(proc: subprocess.CompletedProcess, needle: str) -> None:
    """``proc`` failed as the project's errors must: status 2, one line on stderr that
    contains ``needle``, no traceback."""
    assert proc.returncode == 2, (proc.returncode, proc.stderr)
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert "Traceback" not in proc.stderr
    assert needle in lines[0], lines[0]


# ---- helpers that several test modules share (moved from the module that had them) ----
def golden_renderer_problem(ctx: moderngl.Context) -> str | None:
    """Why this context cannot be held to the goldens (None: it can). They were made
    with Mesa's llvmpipe; another rasteriser differs in the last bit of filtering and
    coverage, which is not a bug, so the goldens skip there with the renderer's name."""
    name = ctx.info.get("GL_RENDERER", "")
    return None if "llvmpipe" in name else f"goldens are made with llvmpipe; this is {name!r}"


def special_directions() -> np.ndarray:
    """Axes, edge diagonals and corners: every vector with components in {-1, 0, 1}."""
    v = [d for d in itertools.product((-1.0, 0.0, 1.0), repeat=3) if any(d)]
    return np.array(v, np.float32)


#: A full-screen triangle whose fragment shader looks up ``cube`` in the direction
#: stored at its pixel of ``dirs`` (tests/test_cubemap.py, tests/extremes/test_maps.py).
CUBE_LOOKUP_FRAGMENT = """#version 330
uniform samplerCube cube;
uniform sampler2D dirs;
out vec4 color;
void main() {
    vec3 d = texelFetch(dirs, ivec2(gl_FragCoord.xy), 0).xyz;
    color = vec4(textureLod(cube, d, 0.0).rgb, 1.0);
}
"""
CUBE_LOOKUP_VERTEX = """#version 330
void main() {
    vec2 p = vec2(gl_VertexID == 1 ? 3.0 : -1.0, gl_VertexID == 2 ? 3.0 : -1.0);
    gl_Position = vec4(p, 0.0, 1.0);
}
"""


def gl_color_levels(renderer, scene: Scene) -> list[np.ndarray]:  # noqa: ANN001
    """The colour texture's mip levels (RGB) as GL holds them, read back level by level
    (see torus_raycaster.shade)."""
    from bumpdemo.gl.textures import read_level

    tex = renderer.resources.color_texture(scene)
    levels, k = [], 0
    while True:
        levels.append(read_level(renderer.ctx, tex, k)[..., :3].copy())
        if levels[-1].shape[:2] == (1, 1):
            return levels
        k += 1


def render_with_depth(renderer, scene: Scene, technique: str = "reference",  # noqa: ANN001
                      size: tuple[int, int] = (192, 192)
                      ) -> tuple[np.ndarray, np.ndarray]:
    """``technique``'s picture of ``scene`` and its depth buffer (rows top first)."""
    image = renderer.render(scene, technique, size)
    depth = renderer.framebuffer(size).read(attachment=-1, components=1, dtype="f4")
    return image, np.frombuffer(depth, np.float32).reshape(size[1], size[0])[::-1]


def golden_cases() -> dict[str, tuple[str, Scene]]:
    """golden name → (technique, scene): each registry entry's ``goldens``."""
    from bumpdemo.techniques import registry

    return {name: (technique, Scene(**changes)) for technique, info in registry().items()
            for name, changes in info.goldens.items()}


# ---- the viewer in a real window (tests/test_viewer_window.py, test_viewer_diffview.py)
def xdotool(display: str, *args: str, timeout: float = 20) -> str:
    """``xdotool ARGS`` on X display ``display``; its stdout (it must succeed)."""
    proc = subprocess.run(["xdotool", *args], env=display_env(display), capture_output=True,
                          text=True, timeout=timeout)
    assert proc.returncode == 0, (args, proc.stderr)
    return proc.stdout


class ViewerProcess:
    """``python -m bumpdemo view …`` in the Xvfb display, with its window id."""

    def __init__(self, display: str, cwd: Path, *args: str,
                 program: tuple[str, ...] = ("-m", "bumpdemo", "view")) -> None:
        self.display = display
        self.proc = zygote.popen(
            [sys.executable, *program, *args], cwd=cwd, env=display_env(display),
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        self.window = self._wait_for_window()

    def _wait_for_window(self, timeout: float = 20) -> str:
        """The viewer's window id, once it is mapped. Polled every 20 ms (``xdotool
        search --sync`` looks only every half second: 1 s per viewer here), and a
        viewer that exits first fails at once, with what it said."""
        deadline = time.monotonic() + timeout
        while True:
            proc = subprocess.run(["xdotool", "search", "--onlyvisible", "--name", "^bumpdemo"],
                                  env=display_env(self.display), capture_output=True,
                                  text=True, timeout=timeout)
            if proc.returncode == 0 and proc.stdout.split():
                return proc.stdout.split()[0]
            if self.proc.poll() is not None or time.monotonic() > deadline:
                self.proc.kill()
                raise AssertionError(f"no viewer window appeared: {self.proc.communicate()}")
            time.sleep(0.02)

    def keys(self, *keys: str) -> None:
        if self.proc.poll() is not None:
            out, err = self.proc.communicate()
            raise AssertionError(f"the viewer exited ({self.proc.returncode}): {out!r} {err!r}")
        xdotool(self.display, "key", "--window", self.window, *keys)

    def quit(self) -> None:
        """Press Esc: the press goes to the window, which may close before the release
        arrives (``key --window`` would then fail on a gone window), so the release is
        sent to the server alone — else Esc stays held for the next test's window."""
        self.keys_pressed_only("Escape")
        xdotool(self.display, "keyup", "Escape")

    def keys_pressed_only(self, *keys: str) -> None:
        xdotool(self.display, "keydown", "--window", self.window, *keys)

    def title(self) -> str:
        return xdotool(self.display, "getwindowname", self.window).strip()

    def finish(self, timeout: float = 20) -> tuple[int, str, str]:
        try:
            out, err = self.proc.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            out, err = self.proc.communicate()
            raise AssertionError(f"the viewer did not quit: {out!r} {err!r}") from None
        return self.proc.returncode, out, err

    def kill(self) -> None:
        if self.proc.poll() is None:
            self.proc.kill()
            self.proc.communicate()


def wait_for_files(paths: list[Path], viewer: ViewerProcess, timeout: float = 30) -> None:
    """Wait until every one of ``paths`` exists (the viewer's screenshots)."""
    deadline = time.monotonic() + timeout
    while not all(p.exists() for p in paths):
        if viewer.proc.poll() is not None:
            raise AssertionError(f"the viewer exited early: {viewer.proc.communicate()}")
        assert time.monotonic() < deadline, f"screenshots missing: {paths}"
        time.sleep(0.05)
