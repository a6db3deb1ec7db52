"""The viewer's own Xlib error handlers: a window destroyed from outside, an X error or a
lost X connection end the viewer in one line (Xlib's defaults print a report and exit
from inside libX11). X11 only; elsewhere a no-op. The handlers only note what happened
(a handler may make no X request); the loop asks and ends, except on a lost connection,
which Xlib cannot survive: that handler prints its line and ends the process itself.
"""

from __future__ import annotations

import ctypes
import os
import sys
from typing import Any

#: One line, exit 2, where the X connection is gone (docs/promises.md).
CONNECTION_LOST = ("bumpdemo: error: the connection to the X server was lost (the server "
                   "ended, or a client such as `xdotool windowkill` cut it); start the "
                   "viewer again where a display is running")
EXIT_CONNECTION_LOST = 2
BAD_WINDOW, BAD_DRAWABLE = 3, 9
#: Xlib's core error codes, for the one line of an unexpected error.
X_ERROR_NAMES = ("Success", "BadRequest", "BadValue", "BadWindow", "BadPixmap", "BadAtom",
                 "BadCursor", "BadFont", "BadMatch", "BadDrawable", "BadAccess", "BadAlloc",
                 "BadColor", "BadGC", "BadIDChoice", "BadName", "BadLength",
                 "BadImplementation")


class XErrorEvent(ctypes.Structure):
    _fields_ = [("type", ctypes.c_int), ("display", ctypes.c_void_p),
                ("resourceid", ctypes.c_ulong), ("serial", ctypes.c_ulong),
                ("error_code", ctypes.c_ubyte), ("request_code", ctypes.c_ubyte),
                ("minor_code", ctypes.c_ubyte)]


ERROR_HANDLER = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_void_p, ctypes.POINTER(XErrorEvent))
IO_ERROR_HANDLER = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_void_p)


def _connection_lost(display: Any) -> int:
    """Xlib's IO error handler: it must not return (Xlib would exit), so it ends here."""
    try:
        sys.stdout.flush()  # what the viewer printed (screenshots) still arrives
    except Exception:  # noqa: BLE001 - a closed stdout must not hide the line
        pass
    os.write(2, (CONNECTION_LOST + "\n").encode())
    os._exit(EXIT_CONNECTION_LOST)


class XGuard:
    """Xlib's error handlers while the viewer runs (:meth:`release` puts back the old).

    ``window_gone``: an X error said the window no longer exists; ``failure``: the one
    line of another X error. Inactive (both stay unset) where glfw does not use X11.
    """

    def __init__(self, glfw: Any) -> None:
        self.window_id = 0  # the X window (set once glfw has made it)
        self.window_gone = False
        self.failure: str | None = None
        self._display: int | None = None
        self._lib = _libx11(glfw)
        self._handlers = (ERROR_HANDLER(self._on_error), IO_ERROR_HANDLER(_connection_lost))
        self._previous: tuple[Any, Any] | None = None
        if self._lib is not None:
            error, io_error = (ctypes.cast(h, ctypes.c_void_p) for h in self._handlers)
            self._previous = (self._lib.XSetErrorHandler(error),
                              self._lib.XSetIOErrorHandler(io_error))

    @property
    def active(self) -> bool:
        return self._previous is not None

    def watch(self, glfw: Any, window: Any) -> None:
        """Watch glfw's window ``window`` (its errors mean it is gone)."""
        if not self.active:
            return
        try:
            self.window_id = int(glfw.get_x11_window(window) or 0)
            self._display = glfw.get_x11_display() or None
        except Exception:  # noqa: BLE001 - an older glfw: errors still end in one line
            self.window_id, self._display = 0, None

    def _on_error(self, display: Any, event: Any) -> int:
        e = event.contents
        if e.error_code in (BAD_WINDOW, BAD_DRAWABLE) and (
                e.resourceid == self.window_id or self.window_gone):
            self.window_gone = True
        elif not self.window_gone and self.failure is None:
            code = int(e.error_code)
            name = X_ERROR_NAMES[code] if code < len(X_ERROR_NAMES) else f"error {code}"
            self.failure = (f"the X server refused a request ({name}, request "
                            f"{e.request_code}.{e.minor_code}); the viewer ends")
        return 0

    def check_window(self) -> None:
        """Ask the server whether the window still exists (one round trip): if not, its
        error sets ``window_gone``. For an idle loop, which otherwise never learns it."""
        if self._lib is None or self._display is None or not self.window_id:
            return
        attributes = ctypes.create_string_buffer(512)  # XWindowAttributes (~136 bytes)
        self._lib.XGetWindowAttributes(ctypes.c_void_p(self._display),
                                       ctypes.c_ulong(self.window_id), attributes)

    def release(self) -> None:
        """Put back the handlers that were there before (after glfw has terminated)."""
        if self._lib is None or self._previous is None:
            return
        error, io_error = self._previous
        self._lib.XSetErrorHandler(error)  # None: Xlib's default
        self._lib.XSetIOErrorHandler(io_error)
        self._previous = None


def _libx11(glfw: Any) -> Any:
    """libX11 (the one glfw loads), typed; None where glfw (initialised) does not use
    X11."""
    if not sys.platform.startswith("linux"):
        return None
    platform = getattr(glfw, "get_platform", None)
    try:
        if platform is not None and platform() != glfw.PLATFORM_X11:
            return None
        lib = ctypes.CDLL("libX11.so.6")
    except Exception:  # noqa: BLE001 - no libX11 (Wayland only): nothing to guard
        return None
    for setter in (lib.XSetErrorHandler, lib.XSetIOErrorHandler):
        setter.restype = ctypes.c_void_p  # the handler it replaces
        setter.argtypes = [ctypes.c_void_p]
    lib.XGetWindowAttributes.restype = ctypes.c_int
    lib.XGetWindowAttributes.argtypes = [ctypes.c_void_p, ctypes.c_ulong, ctypes.c_char_p]
    return lib


__all__ = ["CONNECTION_LOST", "EXIT_CONNECTION_LOST", "XGuard"]
