"""Issue 32 (hostile round three), the viewer: its X connection and its largest sizes.

A window destroyed by another client (``xdotool windowclose``) ends the viewer with one
line and exit 0, also an unmapped, idle one that draws nothing; a lost X connection
(``xdotool windowkill``, or the X server ending) with one line and exit 2; the window
manager's close request (WM_DELETE_WINDOW), as before, silently with exit 0. At the
largest size it accepts (``--size 8192x8192``, or a window made 16000 px square from
outside) with the heat map or the split view on, a key acts within
:data:`KEY_BOUND` s (``tools/viewer_latency.py`` checks 1 s over many keys).
"""

from __future__ import annotations

import time
from pathlib import Path

import pytest

from bumpdemo.viewer.controls import digit_techniques
from tests.helpers import ViewerProcess, start_xvfb, stop, xdotool

#: The suite's bound on a key's effect (the machine is shared: the promise, 1 s, is
#: checked by tools/viewer_latency.py). Before the fix: 15-24 s.
KEY_BOUND = 3.0
CONNECTION_LOST = "bumpdemo: error: the connection to the X server was lost"
WINDOW_CLOSED = "bumpdemo: the window was closed from outside; the viewer ends"


def _one_line(err: str) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    return lines[0]


def _viewer(display: str, tmp_path: Path, *args: str) -> ViewerProcess:
    return ViewerProcess(display, tmp_path, "--no-vsync", *args)


# ---- A: the window destroyed, the connection lost -------------------------------------
def test_a_window_closed_from_outside_ends_the_viewer_in_one_line(display, tmp_path):
    viewer = _viewer(display, tmp_path, "--size", "160x120", "--paused")
    try:
        xdotool(display, "windowclose", viewer.window)
        code, out, err = viewer.finish()
    finally:
        viewer.kill()
    assert code == 0 and _one_line(err) == WINDOW_CLOSED, (code, err)


def _ask_to_close(display: str, window: str) -> None:
    """What a window manager's close button sends: WM_DELETE_WINDOW (xdotool has no
    command for it), through libX11."""
    import ctypes

    x11 = ctypes.CDLL("libX11.so.6")
    x11.XOpenDisplay.restype = ctypes.c_void_p
    x11.XOpenDisplay.argtypes = [ctypes.c_char_p]
    x11.XInternAtom.restype = ctypes.c_ulong
    x11.XInternAtom.argtypes = [ctypes.c_void_p, ctypes.c_char_p, ctypes.c_int]
    x11.XSendEvent.argtypes = [ctypes.c_void_p, ctypes.c_ulong, ctypes.c_int, ctypes.c_long,
                               ctypes.c_void_p]
    x11.XCloseDisplay.argtypes = [ctypes.c_void_p]

    class ClientMessage(ctypes.Structure):
        _fields_ = [("type", ctypes.c_int), ("serial", ctypes.c_ulong),
                    ("send_event", ctypes.c_int), ("display", ctypes.c_void_p),
                    ("window", ctypes.c_ulong), ("message_type", ctypes.c_ulong),
                    ("format", ctypes.c_int), ("data", ctypes.c_long * 5),
                    ("pad", ctypes.c_long * 24)]  # XEvent is 24 longs

    dpy = x11.XOpenDisplay(display.encode())
    assert dpy
    try:
        event = ClientMessage(type=33, window=int(window), format=32,  # ClientMessage
                              message_type=x11.XInternAtom(dpy, b"WM_PROTOCOLS", 0))
        event.data[0] = x11.XInternAtom(dpy, b"WM_DELETE_WINDOW", 0)
        assert x11.XSendEvent(dpy, int(window), 0, 0, ctypes.byref(event))
    finally:
        x11.XCloseDisplay(dpy)  # flushes


def test_a_a_close_request_of_the_window_manager_ends_it_silently(display, tmp_path):
    viewer = _viewer(display, tmp_path, "--size", "160x120")
    try:
        _ask_to_close(display, viewer.window)
        code, out, err = viewer.finish()
    finally:
        viewer.kill()
    assert code == 0 and err == "", (code, err)


def test_a_variant_an_unmapped_idle_window_destroyed_is_noticed(display, tmp_path):
    """Unmapped and paused, the viewer draws nothing, so no failing swap tells it: it
    asks the server while idle (before: it waited for ever)."""
    viewer = _viewer(display, tmp_path, "--size", "160x120", "--paused")
    try:
        viewer.keys("d")  # the heat map on, too
        xdotool(display, "windowunmap", "--sync", viewer.window)
        time.sleep(0.5)
        xdotool(display, "windowclose", viewer.window)
        code, out, err = viewer.finish(timeout=10)
    finally:
        viewer.kill()
    assert code == 0 and _one_line(err) == WINDOW_CLOSED, (code, err)


def test_a_connection_killed_from_outside_is_one_line_exit_2(display, tmp_path):
    viewer = _viewer(display, tmp_path, "--size", "160x120")
    try:
        xdotool(display, "windowkill", viewer.window)
        code, out, err = viewer.finish()
    finally:
        viewer.kill()
    assert code == 2 and _one_line(err).startswith(CONNECTION_LOST), (code, err)


def test_a_variant_the_x_server_ending_is_one_line_exit_2(tmp_path):
    pytest.importorskip("glfw")
    server, name = start_xvfb()
    try:
        viewer = _viewer(name, tmp_path, "--size", "160x120", "--paused")
        viewer.keys("w")  # split view on
        time.sleep(0.3)
    finally:
        stop(server)
    try:
        code, out, err = viewer.finish()
    finally:
        viewer.kill()
    assert code == 2 and _one_line(err).startswith(CONNECTION_LOST), (code, err)


def test_a_the_x_error_handler_tells_a_gone_window_from_other_errors():
    """What the handler decides, without a server: an error on the viewer's window means
    it is gone (and then every error is its echo); any other is one line, exit 2."""
    import ctypes

    from bumpdemo.viewer.xerrors import BAD_DRAWABLE, XErrorEvent, XGuard

    class NoX11:  # glfw on another platform: the guard does nothing
        PLATFORM_X11 = 1

        @staticmethod
        def get_platform() -> int:
            return 2

    guard = XGuard(NoX11())
    assert not guard.active
    guard.window_id = 0x400007
    other = XErrorEvent(error_code=11, request_code=53, resourceid=0x77)  # BadAlloc
    guard._on_error(None, ctypes.pointer(other))
    assert guard.failure == ("the X server refused a request (BadAlloc, request 53.0); "
                             "the viewer ends") and not guard.window_gone
    guard.failure = None
    gone = XErrorEvent(error_code=BAD_DRAWABLE, request_code=130, minor_code=3,
                       resourceid=0x400007)
    guard._on_error(None, ctypes.pointer(gone))
    guard._on_error(None, ctypes.pointer(other))
    assert guard.window_gone and guard.failure is None


# ---- D: responsive at the largest accepted size ---------------------------------------
def _key_latency(viewer: ViewerProcess, digit: int, timeout: float = 40.0) -> float:
    """Seconds from pressing number key ``digit`` to the title naming its technique."""
    title = f"bumpdemo \u2014 {digit_techniques()[digit - 1]}"
    start = time.monotonic()
    viewer.keys(str(digit))
    while viewer.title() != title:
        assert time.monotonic() - start < timeout, f"no {title!r} after {timeout} s"
        time.sleep(0.01)
    return time.monotonic() - start


def _assert_responsive(viewer: ViewerProcess, mode_key: str) -> None:
    viewer.keys(mode_key)
    time.sleep(0.4)  # its first frame (the dear one: the reference too) is under way
    late = [_key_latency(viewer, digit) for digit in (3, 4)]
    assert max(late) < KEY_BOUND, f"keys acted after {late} s"
    start = time.monotonic()
    viewer.quit()
    code, out, err = viewer.finish(timeout=40)
    assert code == 0 and err == "", err
    assert time.monotonic() - start < KEY_BOUND


def test_d_the_largest_size_with_the_heat_map_answers_keys(display, tmp_path):
    viewer = _viewer(display, tmp_path, "--size", "8192x8192")
    try:
        _assert_responsive(viewer, "d")
    finally:
        viewer.kill()


def test_d_variant_a_window_made_huge_from_outside_in_split_view(display, tmp_path):
    viewer = _viewer(display, tmp_path, "--size", "160x120", "--technique", "reference")
    try:
        xdotool(display, "windowsize", viewer.window, "16000", "16000")
        _assert_responsive(viewer, "w")
    finally:
        viewer.kill()
