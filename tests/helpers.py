"""Helpers several test modules (and the viewer benchmark) share."""

from __future__ import annotations

import contextlib
import csv
import importlib.util
import itertools
import os
import re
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
    BIAS_BY_NEGATIVE_ONE_HALF,
    BLUE,
    CONSTANT_COLOR0,
    CONSTANT_COLOR1,
    E_TIMES_F,
    FOG,
    GEFORCE3,
    PRIMARY_COLOR,
    RGB,
    SCALE_BY_ONE_HALF,
    SCALE_BY_TWO,
    SECONDARY_COLOR,
    SIGNED_IDENTITY,
    SPARE0,
    SPARE0_PLUS_SECONDARY_COLOR,
    SPARE1,
    TEXTURE0,
    TEXTURE1,
    TEXTURE2,
    TEXTURE3,
    UNSIGNED_IDENTITY,
    UNSIGNED_INVERT,
    ZERO,
    A,
    B,
    Bias,
    C,
    CombinerConfig,
    CombinerSetup,
    D,
    E,
    F,
    G,
    Mapping,
    Register,
    Scale,
    compile_glsl,
    uniform_values,
    used_resources,
)
from bumpdemo.report.cases import all_configs
from bumpdemo.report.measure import Measurement
from bumpdemo.scene import Scene


def load_tool(name: str, module_name: str | None = None):  # noqa: ANN201
    """tools/``name``.py run as module ``module_name`` (default ``name``), registered in
    sys.modules first: its dataclasses look their module up there."""
    path = Path(__file__).resolve().parents[1] / "tools" / f"{name}.py"
    spec = importlib.util.spec_from_file_location(module_name or name, path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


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


def bumpdemo_main(capsys, *argv: object) -> tuple[int, str, str]:  # noqa: ANN001
    """(exit status, stdout, stderr) of ``bumpdemo ARGV`` run in-process (capsys)."""
    from bumpdemo.cli import main

    return run_entry(main, capsys, *argv)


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
    return run_process([sys.executable, "-m", "bumpdemo", *map(str, args)], cwd=cwd,
                       env=full, text=text, timeout=timeout, **kwargs)


def run_process(args: Sequence[str], *, closed: Sequence[int] = (),
                **kwargs: object) -> subprocess.CompletedProcess:
    """:func:`subprocess.run`, with the descriptors in ``closed`` (1: stdout) closed in
    the child before it starts."""
    if closed:
        kwargs["preexec_fn"] = lambda: [os.close(fd) for fd in closed]
    return subprocess.run(list(args), **kwargs)  # type: ignore[call-overload]


def assert_one_line_error(proc: subprocess.CompletedProcess, needle: str) -> None:
    """``proc`` failed as the project's errors must: status 2, one line on stderr that
    contains ``needle``, no traceback."""
    assert proc.returncode == 2, (proc.returncode, proc.stderr)
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert "Traceback" not in proc.stderr
    assert needle in lines[0], lines[0]


# ---- helpers that several test modules share (moved from the module that had them) ----
#: Whether the tests run as root (who writes into read-only folders).
IS_ROOT = hasattr(os, "geteuid") and os.geteuid() == 0


def assert_one_line(code: int, err: str, needle: str = "") -> str:
    """Exit 2 and one line on stderr (``report``'s own progress line aside)."""
    lines = [x for x in err.strip().splitlines() if not x.startswith("bumpdemo report: ")]
    assert code == 2, (code, err)
    assert len(lines) == 1 and "Traceback" not in err, err
    assert needle.lower() in lines[0].lower(), lines[0]
    return lines[0]


def fake_measurement(monkeypatch, files: dict[str, bytes] | None = None) -> None:
    """Skip the measuring (it is not what is tested): the write phase gets these files."""
    from types import SimpleNamespace

    import bumpdemo.cli.report as report_cli

    files = files or {"report.csv": b"new csv", "report.md": b"new md",
                      "findings.md": b"new findings"}
    machine = {"gl_renderer": "fake", "cpu_count": "2"}
    monkeypatch.setattr(report_cli, "Renderer", lambda *a, **k: contextlib.nullcontext())
    monkeypatch.setattr(report_cli, "run_report",
                        lambda *a, **k: SimpleNamespace(machine=machine))
    monkeypatch.setattr(report_cli, "plot_jobs", lambda report: [])
    monkeypatch.setattr(report_cli, "report_files",
                        lambda report, command, plots: (dict(files), ("One.", "Two."), False))
    # The heat maps render for real otherwise (seconds), and their maps go through the
    # on-disk cache, whose writes would count among the write phase's.
    monkeypatch.setattr(report_cli, "measure_where", lambda *a, **k: None)
    monkeypatch.setattr(report_cli, "with_where",
                        lambda files, findings, where: (files, tuple(findings)))
    monkeypatch.setattr(report_cli, "measure_mesh_case", lambda *a, **k: [])  # renders too
    monkeypatch.setattr(report_cli, "with_mesh_case", lambda files, rows: files)


def old_report(folder: Path) -> dict[str, bytes]:
    folder.mkdir()
    old = {"report.csv": b"old csv", "report.md": b"old md", "findings.md": b"old findings"}
    for name, data in old.items():
        (folder / name).write_bytes(data)
    return old


def contents(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in folder.iterdir() if p.is_file()}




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
        self.proc = subprocess.Popen(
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


# ---- the combiner GPU harness (tests/test_combiner_glsl.py, tests/extremes) ---------------
SIZE = 64
TEXTURES = (TEXTURE0, TEXTURE1, TEXTURE2, TEXTURE3)
ALL_2D = ("2d", "2d", "2d", "2d")
READABLE = (ZERO, CONSTANT_COLOR0, CONSTANT_COLOR1, FOG, PRIMARY_COLOR, SECONDARY_COLOR,
            *TEXTURES, SPARE0, SPARE1)
WRITABLE = (PRIMARY_COLOR, SECONDARY_COLOR, *TEXTURES, SPARE0, SPARE1)
SCALE_BIAS = [(s, Bias.NONE) for s in Scale] + [(Scale.NONE, BIAS_BY_NEGATIVE_ONE_HALF),
                                                 (SCALE_BY_TWO, BIAS_BY_NEGATIVE_ONE_HALF)]


def random_config(seed: int) -> CombinerConfig:
    """A valid setup drawing every feature at random (GeForce3 profile)."""
    rng = np.random.default_rng(seed)

    def pick(options):
        return options[rng.integers(len(options))]

    cfg = CombinerSetup(GEFORCE3)
    for stage in range(int(rng.integers(1, 5))):
        for portion in (RGB, ALPHA):
            for variable in (A, B, C, D):
                reg = pick(READABLE)
                usages = (RGB, ALPHA) if portion is RGB else (ALPHA, BLUE)
                usage = pick(usages) if reg is not FOG else usages[0 if portion is RGB else 1]
                cfg.input(stage, portion, variable, reg, pick(list(Mapping)), usage)
            dots = portion is RGB and rng.random() < 0.4
            names = pick([("ab",), ("cd",), ("ab", "cd")] if dots else
                         [("ab",), ("sum",), ("ab", "cd"), ("cd", "sum"), ("ab", "cd", "sum")])
            targets = rng.choice(len(WRITABLE), size=len(names), replace=False)
            outputs = {n: WRITABLE[t] for n, t in zip(names, targets, strict=True)}
            scale, bias = pick(SCALE_BIAS)
            cfg.output(stage, portion, scale=scale, bias=bias, mux=bool(rng.random() < 0.5),
                       ab_dot=dots and bool(rng.random() < 0.7), cd_dot=dots and "cd" in names,
                       **outputs)
    for variable in (A, B, C, D, E, F, G):
        options = READABLE + ((E_TIMES_F,) if variable in (A, B, C, D) else ()) + (
            (SPARE0_PLUS_SECONDARY_COLOR,) if variable in (B, C, D) else ())  # the spec's rules
        reg = pick(options)
        if variable is G:
            usage = BLUE if reg is not FOG and rng.random() < 0.3 else ALPHA
        else:
            usage = RGB if reg in (E_TIMES_F, SPARE0_PLUS_SECONDARY_COLOR) else pick((RGB, ALPHA))
        cfg.final_input(variable, reg, pick((UNSIGNED_IDENTITY, UNSIGNED_INVERT)), usage)
    cfg.color_sum_clamp(bool(rng.random() < 0.7))
    return cfg.build()


VERTEX_SHADER = """
#version 330 core
in vec2 in_pixel;
in vec4 in_primary;
in vec4 in_secondary;
in vec4 in_coords1;
uniform vec2 u_size;
out vec4 v_texcoord0;
out vec4 v_texcoord1;
out vec4 v_texcoord2;
out vec4 v_texcoord3;
out vec4 v_primary;
out vec4 v_secondary;
void main() {
    vec2 uv = (in_pixel + 0.5) / u_size;   // this pixel's texel centre
    gl_Position = vec4(uv * 2.0 - 1.0, 0.0, 1.0);
    v_texcoord0 = vec4(uv, 0.0, 1.0);
    v_texcoord1 = in_coords1.w > 0.0 ? in_coords1 : vec4(uv, 0.0, 1.0);
    v_texcoord2 = vec4(uv, 0.0, 1.0);
    v_texcoord3 = vec4(uv, 0.0, 1.0);
    v_primary = in_primary;
    v_secondary = in_secondary;
}
"""


def render(ctx, config, registers, *, targets=ALL_2D, precision="float", cubes=None,
           coords1=None) -> np.ndarray:
    """Draw ``config`` compiled to GLSL with per-pixel ``registers`` (SIZE, SIZE, 4)."""
    import moderngl

    source = compile_glsl(config, targets, precision=precision)
    program = ctx.program(vertex_shader=VERTEX_SHADER, fragment_shader=source)
    resources = used_resources(config, targets)
    members = set(program)
    # Every sampler and uniform the shader really reads is reported, and every reported
    # one is declared. The converse is the driver's business: its optimiser may drop
    # one whose value cannot change the output (a mux between two zeros, say).
    reported = {*resources.samplers, *resources.uniforms}
    uniforms = {m for m in members if isinstance(program[m], moderngl.Uniform)}
    assert uniforms - {"u_size"} <= reported
    assert all(f" {name};" in source for name in reported)
    keep = []
    for unit, reg in enumerate(TEXTURES):
        name = f"u_texture{unit}"
        if name not in members:
            continue
        if targets[unit] == "cube":
            texture = cubes[unit]
        else:
            texture = ctx.texture((SIZE, SIZE), 4, registers[reg].astype("f4").tobytes(),
                                  dtype="f4")
        texture.filter = (moderngl.NEAREST, moderngl.NEAREST)
        texture.use(unit)
        program[name].value = unit
        keep.append(texture)
    for name, reg in (("u_constant0", CONSTANT_COLOR0), ("u_constant1", CONSTANT_COLOR1),
                      ("u_fog", FOG)):
        if name in members:
            program[name].value = tuple(float(x) for x in registers[reg])
    for name, value in uniform_values(config).items():
        if name.startswith("u_stage"):  # per-stage constants: the configuration's own
            program[name].value = value
    program["u_size"].value = (SIZE, SIZE)
    ys, xs = np.mgrid[0:SIZE, 0:SIZE]
    attributes = {
        "in_pixel": np.stack([xs, ys], -1).reshape(-1, 2),
        "in_primary": registers.get(PRIMARY_COLOR, np.zeros((SIZE, SIZE, 4))).reshape(-1, 4),
        "in_secondary": registers.get(SECONDARY_COLOR, np.zeros((SIZE, SIZE, 4))).reshape(-1, 4),
        "in_coords1": (coords1 if coords1 is not None else np.zeros((SIZE, SIZE, 4))
                       ).reshape(-1, 4),
    }
    buffers = [(ctx.buffer(v.astype("f4").tobytes()), f"{v.shape[1]}f", name)
               for name, v in attributes.items() if name in members]
    vao = ctx.vertex_array(program, buffers)
    target = ctx.texture((SIZE, SIZE), 4, dtype="f4")
    fbo = ctx.framebuffer(color_attachments=[target])
    fbo.use()
    fbo.clear(-7.0, -7.0, -7.0, -7.0)  # any pixel not drawn shows up
    vao.render(moderngl.POINTS)
    out = np.frombuffer(fbo.read(components=4, dtype="f4"), dtype="f4").reshape(SIZE, SIZE, 4)
    for obj in (vao, fbo, target, program, *keep, *(b for b, _, _ in buffers)):
        obj.release()
    return out.astype(np.float64)


def random_registers(rng, low=-1.5, high=1.5) -> dict[Register, np.ndarray]:
    regs = {reg: rng.uniform(low, high, (SIZE, SIZE, 4))
            for reg in (*TEXTURES, PRIMARY_COLOR, SECONDARY_COLOR)}
    regs |= {reg: rng.uniform(low, high, 4) for reg in (CONSTANT_COLOR0, CONSTANT_COLOR1, FOG)}
    return regs


# ---- the report's plots, checked (tests/test_report_plots.py, tests/test_report.py) -------
REPORT_CSV = ROOT / "docs" / "report" / "report.csv"


def summaries_from_csv(path: Path = REPORT_CSV) -> list[Measurement]:
    """The aggregate rows (``view = all``) of a report's CSV, as measurements."""
    configs = {(c.technique, c.label): c for c in all_configs(quick=False)}
    out = []
    with path.open(newline="") as fh:
        for row in csv.DictReader(fh):
            if row["view"] != "all":
                continue
            config = configs[row["technique"], row["setting"]]
            assert config.group == row["group"], (config, row["group"])
            out.append(Measurement(
                "all", config, float(row["rmse"]),
                float(row["p99"]), float(row["flip"]) if row["flip"] else None,
                int(row["covered_px"]), float(row["frame_ms"]), int(row["texture_bytes"]),
                int(row["buffer_bytes"]), row["pareto"] == "1"))
    return out


def _texts(fig):
    """Every text drawn, with its box in pixels: the axes' own texts (point and value
    labels), legends, titles, axis labels and the tick labels inside the view."""
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    texts = [*fig.texts, *(t for legend in fig.legends for t in legend.get_texts())]
    for ax in fig.axes:
        texts += [*ax.texts, ax.title, ax.xaxis.label, ax.yaxis.label]
        if ax.get_legend() is not None:
            texts += ax.get_legend().get_texts()
        for axis in (ax.xaxis, ax.yaxis):
            lo, hi = sorted(axis.get_view_interval())
            for tick in (*axis.get_major_ticks(), *axis.get_minor_ticks()):
                if lo <= tick.get_loc() <= hi:
                    texts.append(tick.label1)
    return [(t, _text_box(t, renderer)) for t in texts
            if t.get_visible() and t.get_text().strip()], renderer


def _text_box(text, renderer):
    from matplotlib.text import Text

    return Text.get_window_extent(text, renderer)  # the text alone, not a leader line


def check_layout(fig) -> None:
    """No label overlaps another label or the legend or leaves the axes; no text leaves
    the figure."""
    texts, renderer = _texts(fig)
    figure_box = fig.bbox
    for text, box in texts:
        assert (box.x0 >= figure_box.x0 - 0.5 and box.x1 <= figure_box.x1 + 0.5
                and box.y0 >= figure_box.y0 - 0.5 and box.y1 <= figure_box.y1 + 0.5), \
            f"{text.get_text()!r} leaves the figure: {box} not in {figure_box}"
    for ax in fig.axes:
        inside = ax.get_window_extent(renderer)
        labels = [(t, _text_box(t, renderer)) for t in ax.texts if t.get_visible()]
        for t, box in labels:
            assert (box.x0 >= inside.x0 and box.x1 <= inside.x1 and box.y0 >= inside.y0
                    and box.y1 <= inside.y1), \
                f"label {t.get_text()!r} crosses the axes' edge: {box} not in {inside}"
        for i, (a, box_a) in enumerate(labels):
            for b, box_b in labels[i + 1:]:
                assert not box_a.overlaps(box_b), \
                    f"labels {a.get_text()!r} and {b.get_text()!r} overlap"
        legend = ax.get_legend()
        if legend is not None:
            legend_box = legend.get_window_extent(renderer)
            for t, box in labels:
                assert not box.overlaps(legend_box), f"{t.get_text()!r} under the legend"


def check_plain_ticks(fig) -> None:
    """A log axis's tick labels are plain numbers ("0.5", "20"), not "2×10⁰"."""
    texts, _ = _texts(fig)
    ticks = {id(tick.label1) for ax in fig.axes for axis in (ax.xaxis, ax.yaxis)
             if axis.get_scale() == "log"
             for tick in (*axis.get_major_ticks(), *axis.get_minor_ticks())}
    shown = [t.get_text() for t, _ in texts if id(t) in ticks]
    assert shown or not ticks
    for text in shown:
        assert re.fullmatch(r"[−-]?\d+(\.\d+)?", text), f"tick label {text!r} is not plain"


def c_compiler() -> str:
    """The system C compiler, where it and the GL headers are installed (else skip)."""
    import shutil

    import pytest

    cc = shutil.which("cc") or shutil.which("gcc")
    if cc is None:
        pytest.skip("no C compiler installed (tools/bootstrap.sh installs gcc)")
    probe = subprocess.run([cc, "-fsyntax-only", "-x", "c", "-"], input=(
        "#define GL_GLEXT_PROTOTYPES\n#include <GL/gl.h>\n#include <GL/glext.h>\n"),
        capture_output=True, text=True)
    if probe.returncode:
        pytest.skip("no GL headers (<GL/glext.h>, Debian libgl-dev): " + probe.stderr[:120])
    return cc
