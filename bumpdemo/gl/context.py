"""The one place that creates OpenGL contexts without a display.

``create_headless_context("auto")`` tries EGL (Mesa's llvmpipe through libEGL and a
surfaceless display), then OSMesa (Debian ``libosmesa6``: a core-profile context made
with ``OSMesaCreateContextAttribs`` and handed to moderngl through a loader built on
``OSMesaGetProcAddress``). Every renderer draws into its own framebuffer object, so
neither backend needs a window surface. When no backend works, the error names each
one tried, why it failed, and the Debian packages that fix it.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import os
from typing import Literal

import moderngl

from ..errors import BackendUnavailable

Backend = Literal["auto", "egl", "osmesa"]
BACKENDS: tuple[str, ...] = ("egl", "osmesa")
GL_REQUIRE = 330

_FIXES = {
    "egl": "apt-get install libegl1 libegl-mesa0 libgl1-mesa-dri",
    "osmesa": "apt-get install libosmesa6",
}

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


def _create(backend: str) -> tuple[moderngl.Context, object]:
    """The context and whatever must stay alive with it (OSMesa's loader)."""
    if backend == "egl":
        return moderngl.create_context(standalone=True, backend="egl", require=GL_REQUIRE), None
    loader = _OSMesaLoader()
    return moderngl.create_context(standalone=True, context=loader, require=GL_REQUIRE), loader


def create_headless_context(backend: Backend | str = "auto") -> moderngl.Context:
    """A GL 3.3+ core moderngl context with no display.

    ``backend`` is "auto" (EGL, then OSMesa; the environment variable
    ``BUMPDEMO_BACKEND`` can pin it), "egl" or "osmesa". Raises
    :class:`BackendUnavailable` with one line naming every backend tried.
    """
    if backend == "auto":
        backend = os.environ.get("BUMPDEMO_BACKEND", "auto") or "auto"
    if backend not in ("auto", *BACKENDS):
        raise BackendUnavailable(
            f"unknown GL backend {backend!r}; use one of auto, {', '.join(BACKENDS)}"
        )
    tried = BACKENDS if backend == "auto" else (backend,)
    failures = []
    for name in tried:
        try:
            ctx, keepalive = _create(name)
        except Exception as exc:  # any failure of a backend means: try the next one
            reason = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
            failures.append(f"{name}: {reason} (fix: {_FIXES[name]})")
            continue
        ctx.extra = {"backend": name, "keepalive": keepalive}
        return ctx
    raise BackendUnavailable("no headless OpenGL 3.3 backend works — " + "; ".join(failures))


def context_backend(ctx: moderngl.Context) -> str:
    """Which backend made ``ctx`` ("egl", "osmesa" or "window")."""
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
