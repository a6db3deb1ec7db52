"""The one place that creates OpenGL contexts for headless frames.

``create_headless_context("auto")`` tries ``egl``, ``osmesa``, ``native`` (moderngl's
own) and ``glfw`` (a hidden window), in that order; ``BUMPDEMO_BACKEND`` pins what
"auto" means. When none works, the error names each one tried, why it failed, and a
fix that fits the platform.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import os
import shutil
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import moderngl

from ..errors import BackendUnavailable, did_you_mean
from .mesa_cache import use_usable_shader_cache

#: The backends, in the order "auto" tries them.
BACKENDS: tuple[str, ...] = ("egl", "osmesa", "native", "glfw")
GL_REQUIRE = 330

_APT_FIXES = {
    "egl": "apt-get install libegl1 libegl-mesa0 libgl1-mesa-dri",
    "osmesa": "apt-get install libosmesa6",
}


def debian_like(os_release: Path = Path("/etc/os-release")) -> bool:
    """Whether this is Debian, Ubuntu or a derivative (where apt-get is the fix)."""
    try:
        text = os_release.read_text(errors="replace").lower()
    except OSError:
        return shutil.which("apt-get") is not None
    ids = [line.split("=", 1)[1].strip().strip('"') for line in text.splitlines()
           if line.startswith(("id=", "id_like="))]
    return any(word in ("debian", "ubuntu") for value in ids for word in value.split())


def _fix(backend: str) -> str | None:
    """The fix for one backend on this platform, or None where there is nothing to say."""
    if not sys.platform.startswith("linux"):
        return None
    if backend in _APT_FIXES:
        return _APT_FIXES[backend] if debian_like() else None
    if not os.environ.get("DISPLAY"):
        return "start an X server (e.g. Xvfb :99 &) and set DISPLAY"
    return None


def platform_fix() -> str:
    """What to do when no backend works, for the platform this runs on."""
    if sys.platform == "darwin":
        return ("macOS's own OpenGL (CGL) should work: run from a logged-in session, "
                "or pip install glfw for the glfw backend")
    if sys.platform == "win32":
        return ("install your graphics card's driver (OpenGL 3.3 or newer), or Mesa's "
                "llvmpipe opengl32.dll beside python.exe")
    if debian_like():
        return ("apt-get install libegl1 libegl-mesa0 libgl1-mesa-dri libosmesa6 "
                "(or run an X server and set DISPLAY)")
    return ("install Mesa's EGL (libEGL and the DRI drivers) or OSMesa with your package "
            "manager, or run an X server and set DISPLAY")

# OSMesa constants (GL/osmesa.h).
_OSMESA_FORMAT = 0x22
_OSMESA_DEPTH_BITS = 0x30
_OSMESA_STENCIL_BITS = 0x31
_OSMESA_ACCUM_BITS = 0x32
_OSMESA_PROFILE = 0x33
_OSMESA_CORE_PROFILE = 0x34
_OSMESA_CONTEXT_MAJOR_VERSION = 0x36
_OSMESA_CONTEXT_MINOR_VERSION = 0x37
_GL_RGBA = 0x1908
_GL_UNSIGNED_BYTE = 0x1401


class _OSMesaLoader:
    """A glcontext-style loader over an OSMesa context (what moderngl calls into).

    OSMesa needs a client buffer to make a context current; a 1×1 one is enough
    because every frame is drawn into a framebuffer object.
    """

    def __init__(self) -> None:
        found = ctypes.util.find_library("OSMesa")
        names = [found] if found else ["libOSMesa.so.8", "libOSMesa.so.6"]  # .6: older Debian
        errors = []
        for name in names:
            try:
                lib = ctypes.CDLL(name)
                break
            except OSError as exc:  # name every failure, not just the last fallback's
                errors.append(str(exc).strip() or name)
        else:
            raise OSError("libOSMesa cannot be loaded: " + "; ".join(errors))
        lib.OSMesaCreateContextAttribs.restype = ctypes.c_void_p
        lib.OSMesaCreateContextAttribs.argtypes = [ctypes.POINTER(ctypes.c_int), ctypes.c_void_p]
        lib.OSMesaMakeCurrent.restype = ctypes.c_ubyte
        lib.OSMesaMakeCurrent.argtypes = [
            ctypes.c_void_p, ctypes.c_void_p, ctypes.c_uint, ctypes.c_int, ctypes.c_int,
        ]
        lib.OSMesaGetProcAddress.restype = ctypes.c_void_p
        lib.OSMesaGetProcAddress.argtypes = [ctypes.c_char_p]
        lib.OSMesaDestroyContext.argtypes = [ctypes.c_void_p]
        attrs = (ctypes.c_int * 15)(
            _OSMESA_FORMAT, _GL_RGBA, _OSMESA_DEPTH_BITS, 24, _OSMESA_STENCIL_BITS, 8,
            _OSMESA_ACCUM_BITS, 0, _OSMESA_PROFILE, _OSMESA_CORE_PROFILE,
            _OSMESA_CONTEXT_MAJOR_VERSION, 3, _OSMESA_CONTEXT_MINOR_VERSION, 3, 0,
        )
        handle = lib.OSMesaCreateContextAttribs(attrs, None)
        if not handle:
            raise RuntimeError("OSMesaCreateContextAttribs returned no 3.3 core context")
        self._lib, self._handle = lib, handle
        self._buffer = (ctypes.c_ubyte * 4)()
        if not lib.OSMesaMakeCurrent(handle, self._buffer, _GL_UNSIGNED_BYTE, 1, 1):
            lib.OSMesaDestroyContext(handle)
            raise RuntimeError("OSMesaMakeCurrent failed")

    def load_opengl_function(self, name: str) -> int:
        return self._lib.OSMesaGetProcAddress(name.encode()) or 0

    def __enter__(self) -> None:
        self._lib.OSMesaMakeCurrent(self._handle, self._buffer, _GL_UNSIGNED_BYTE, 1, 1)

    def __exit__(self, *exc: object) -> None:
        pass

    def release(self) -> None:
        if self._handle:
            self._lib.OSMesaDestroyContext(self._handle)
            self._handle = None


class _HiddenGlfwWindow:
    """A never-shown 1×1 glfw window whose GL 3.3 core context moderngl draws with."""

    def __init__(self) -> None:
        import glfw

        errors: list[str] = []
        glfw.set_error_callback(lambda code, text: errors.append(
            text.decode(errors="replace") if isinstance(text, bytes) else str(text)))
        try:
            if not glfw.init():
                raise RuntimeError(f"glfw cannot initialise ({_last(errors)})")
            glfw.default_window_hints()
            for hint, value in ((glfw.VISIBLE, False), (glfw.CONTEXT_VERSION_MAJOR, 3),
                                (glfw.CONTEXT_VERSION_MINOR, 3),
                                (glfw.OPENGL_PROFILE, glfw.OPENGL_CORE_PROFILE),
                                (glfw.OPENGL_FORWARD_COMPAT, True)):
                glfw.window_hint(hint, value)
            window = glfw.create_window(1, 1, "bumpdemo (hidden)", None, None)
            if not window:
                glfw.terminate()
                raise RuntimeError(f"glfw cannot make a GL 3.3 window ({_last(errors)})")
        finally:
            glfw.set_error_callback(None)
        glfw.make_context_current(window)
        self.glfw, self.window = glfw, window

    def release(self) -> None:
        if self.window is not None:
            self.glfw.destroy_window(self.window)
            self.glfw.terminate()
            self.window = None


def _last(errors: list[str]) -> str:
    return errors[-1] if errors else "no reason given"


def _create_egl() -> moderngl.Context:
    """An EGL context (glcontext finds the libraries; its environment variables apply)."""
    return moderngl.create_context(standalone=True, backend="egl", require=GL_REQUIRE)


def _create(backend: str) -> tuple[moderngl.Context, Any]:
    """The context and whatever must stay alive with it (OSMesa's loader, glfw's window)."""
    if backend == "egl":
        return _create_egl(), None
    if backend == "osmesa":
        loader = _OSMesaLoader()
        return (moderngl.create_context(standalone=True, context=loader, require=GL_REQUIRE),
                loader)
    if backend == "native":
        if sys.platform.startswith("linux") and not os.environ.get("DISPLAY"):
            raise RuntimeError("GLX needs an X server and DISPLAY is unset")
        return moderngl.create_context(standalone=True, require=GL_REQUIRE), None
    if sys.platform.startswith("linux") and not (os.environ.get("DISPLAY")
                                                 or os.environ.get("WAYLAND_DISPLAY")):
        raise RuntimeError("no display for a hidden window (DISPLAY and WAYLAND_DISPLAY unset)")
    window = _HiddenGlfwWindow()
    try:
        return moderngl.create_context(require=GL_REQUIRE), window
    except BaseException:
        window.release()
        raise


def create_headless_context(backend: str = "auto") -> moderngl.Context:
    """A GL 3.3+ core moderngl context with no display.

    ``backend`` is "auto" (EGL, OSMesa, native, glfw in turn; the environment variable
    ``BUMPDEMO_BACKEND`` can pin it) or one of :data:`BACKENDS`. Raises
    :class:`BackendUnavailable` with one line naming every backend tried.

    The backends: ``egl`` (Mesa's llvmpipe or a GPU through libEGL and a surfaceless
    display); ``osmesa`` (Debian ``libosmesa6``: a core-profile context from
    ``OSMesaCreateContextAttribs``, handed to moderngl through a loader built on
    ``OSMesaGetProcAddress``); ``native`` (moderngl's standalone context: GLX on X11,
    which needs an X server, CGL on macOS, WGL on Windows); ``glfw`` (a hidden window).
    Every renderer draws into its own framebuffer, so none needs a visible surface.
    Where Mesa's shader cache has no usable place, it is turned off first
    (:func:`bumpdemo.gl.mesa_cache.use_usable_shader_cache`).
    """
    given = ""
    if backend == "auto":
        backend = os.environ.get("BUMPDEMO_BACKEND", "auto") or "auto"
        given = " (from the environment variable BUMPDEMO_BACKEND)"
    if backend not in ("auto", *BACKENDS):
        fix = "unset it or set it to" if given else "use"
        raise BackendUnavailable(
            f"unknown GL backend {backend!r}{given}{did_you_mean(backend, BACKENDS)}; "
            f"{fix} one of auto, {', '.join(BACKENDS)}")
    tried = BACKENDS if backend == "auto" else (backend,)
    use_usable_shader_cache()  # before Mesa reads its settings: no SIGBUS, no noise
    failures: list[str] = []
    fixes_shown: set[str] = set()
    for name in tried:
        try:
            ctx, keepalive = _create(name)
        except Exception as exc:  # any failure of a backend means: try the next one
            reason = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
            fix = _fix(name)
            shown = f" (fix: {fix})" if fix and fix not in fixes_shown else ""
            fixes_shown.add(fix or "")
            failures.append(f"{name}: {reason}{shown}")
            continue
        ctx.extra = {"backend": name, "keepalive": keepalive}
        for listener in CONTEXT_LISTENERS:
            listener(ctx)
        return ctx
    if backend != "auto":  # its own fix says what it needs; the others may work
        raise BackendUnavailable(f"the {backend} GL backend does not work — {failures[0]}; "
                                 "or let bumpdemo pick one: --backend auto")
    raise BackendUnavailable(f"no headless OpenGL 3.3 backend works — {'; '.join(failures)}"
                             f" — {platform_fix()}")


#: Called with every context :func:`create_headless_context` makes (``-v``: the CLI
#: says which backend and renderer were picked, :func:`describe_context`).
CONTEXT_LISTENERS: list[Callable[[moderngl.Context], None]] = []


def describe_context(ctx: moderngl.Context) -> str:
    """"backend egl, renderer llvmpipe (...), OpenGL 4.5 (...)": which context this is."""
    info = ctx.info
    return (f"backend {context_backend(ctx)}, renderer {info.get('GL_RENDERER', '?')}, "
            f"OpenGL {info.get('GL_VERSION', '?')}")


def release_context(ctx: moderngl.Context) -> None:
    """Release a context made by :func:`create_headless_context`, and what kept it alive."""
    keepalive = ctx.extra.get("keepalive") if isinstance(ctx.extra, dict) else None
    ctx.release()
    if keepalive is not None and hasattr(keepalive, "release"):
        keepalive.release()


def context_backend(ctx: moderngl.Context) -> str:
    """Which backend made ``ctx`` (one of :data:`BACKENDS`, or "window")."""
    extra = ctx.extra if isinstance(ctx.extra, dict) else {}
    return str(extra.get("backend", "window"))


def make_current(ctx: moderngl.Context) -> None:
    """Make ``ctx`` the current GL context of this thread, and leave it current.

    Several contexts may live in one process (tests, a window plus a headless
    renderer); GL calls go to whichever is current. ``with ctx:`` would restore the
    previous context on exit, and glcontext's EGL backend restores *no* context when
    the previous one was its own — so we enter and deliberately never exit.
    """
    ctx.__enter__()
