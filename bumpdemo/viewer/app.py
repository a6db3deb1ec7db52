"""The viewer's window and event loop (glfw).

One resizable window, one moderngl context made from it and one
:class:`~bumpdemo.rendering.Renderer` owning every technique (:class:`Viewer`). Frames
are drawn offscreen like headless ones, so screenshots equal headless pictures; with
D or W on, :mod:`.diffview` composes what the window shows.
"""

from __future__ import annotations

import math
import sys
import time
from typing import Any, Protocol

import moderngl
import numpy as np

from ..errors import BumpdemoError
from ..gl.context import CONTEXT_LISTENERS
from ..gl.mesa_cache import use_usable_shader_cache
from ..maps.assets import asset_names
from ..rendering import BACKGROUND, MAX_SIZE, Renderer
from ..scene import Scene
from ..scene_text import shortest_decimals, shot_command
from ..techniques import check_technique, technique_names
from ..techniques.drawable import comparison_base
from ..techniques.reference.technique import FP64_EXTENSION, light_torus_units
from .controls import (
    COMPARE_MODES,
    MOD_SHIFT,
    MOUSE_BUTTON_LEFT,
    MOUSE_BUTTON_RIGHT,
    ViewState,
    advance,
    apply_key,
    drag,
    scroll,
)
from .diffview import (
    GRAB_PIXELS,
    REFERENCE,
    DiffView,
    diff_command,
    divider_at,
    divider_column,
    mode_lines,
)
from .diffview import divider_screen_x as _divider_x
from .drops import apply_drop
from .files import screenshot_names, write_new_png
from .hud import (
    MARKER_SIZE,
    Hud,
    TexturedQuad,
    hud_lines,
    in_effect_comment,
    layout,
    light_marker,
)
from .options import NoDisplay, ViewerOptions, display_problem
from .xerrors import XGuard

TITLE = "bumpdemo"
MESSAGE_SECONDS = 3.0  # a HUD message (screenshot saved, …) shows this long
FPS_INTERVAL = 0.5  # the FPS figure is updated this often (so is the HUD text)
IDLE_WAIT = 0.5  # longest sleep in wait_events_timeout when nothing animates
MAX_STEP = 0.1  # the light never jumps further than this many seconds of motion
WINDOW_CHECK = 0.25  # while drawing, the window's existence is asked at most this often
#: The one line (stderr, exit 0) when another client destroys the window.
WINDOW_DESTROYED = "bumpdemo: the window was closed from outside; the viewer ends"
#: The most pixels a frame has (a full-HD screen's), and one that ray-casts the reference
#: (the reference technique, the heat map, the split view: 10 times dearer) 1024 x 768: a
#: larger window shows it stretched, so that a key acts within a second even with Mesa's
#: software GL on two busy cores.
FRAME_PIXELS = 1920 * 1080
REFERENCE_FRAME_PIXELS = 1024 * 768
#: The most pixels the window's framebuffer has (a 4K screen's): a larger window is
#: shrunk back to it, aspect kept (full screen excepted).
WINDOW_PIXELS = 3840 * 2160


def _glfw() -> Any:
    """The glfw module; a library that does not load means no window (NoDisplay)."""
    try:
        import glfw
    except Exception as exc:  # ImportError, or its shared library failing to load
        raise NoDisplay(f"glfw cannot be loaded ({str(exc).strip() or type(exc).__name__})"
                        ) from None
    return glfw


# ---- the render target's size ---------------------------------------------------------
def gl_size_limit(ctx: moderngl.Context) -> int:
    """The longest side this context can render into and sample (the offscreen canvas is
    a texture with a depth renderbuffer, drawn through a viewport)."""
    info = ctx.info
    dims = info.get("GL_MAX_VIEWPORT_DIMS") or (MAX_SIZE, MAX_SIZE)
    limits = [MAX_SIZE, *(int(x) for x in dims)]
    for name in ("GL_MAX_TEXTURE_SIZE", "GL_MAX_RENDERBUFFER_SIZE"):
        if info.get(name):
            limits.append(int(info[name]))
    return min(limits)


def canvas_size(window: tuple[int, int], limit: int,
                pixels: int | None = None) -> tuple[int, int]:
    """The offscreen frame for a window framebuffer of ``window``: the same, or scaled
    down (aspect kept) so that no side exceeds ``limit`` and, given ``pixels``, the
    frame has at most that many pixels; the window shows it stretched."""
    w, h = window
    by_side = limit / max(w, h, 1)
    by_pixels = math.sqrt(pixels / (w * h)) if pixels is not None and w * h else math.inf
    k = min(by_side, by_pixels)
    if k >= 1.0:
        return w, h
    fit = math.floor if by_pixels < by_side else round  # floor: never over the budget
    return max(1, min(limit, fit(w * k))), max(1, min(limit, fit(h * k)))


def frame_pixels(state: ViewState) -> int:
    """The most pixels a frame of ``state`` has (fewer where it ray-casts the reference)."""
    dear = state.compare in COMPARE_MODES[1:] or state.technique == REFERENCE
    return REFERENCE_FRAME_PIXELS if dear else FRAME_PIXELS


# ---- Enter's light, as short as the frame allows ---------------------------------------
def light_as_drawn(scene: Scene, reference: type[np.floating] | None = None) -> bytes:
    """What the shaders receive of ``scene.light``: every technique's float32
    ``u_light_model`` and, with ``reference``, the ray-cast reference's ``u_light`` in
    that precision (float64 where it casts in double). Lights with the same bytes draw
    the same frame; nothing else is computed from the light."""
    drawn = np.asarray(scene.light_model_space(), np.float32).tobytes()
    if reference is not None:
        drawn += np.asarray(light_torus_units(scene), reference).tobytes()
    return drawn


def shortest_light(scene: Scene, reference: type[np.floating] | None = None) -> Scene:
    """``scene`` with its light in the fewest decimals that :func:`light_as_drawn` keeps
    (Enter prints ``light=1.0236479,2.4001138,3.1929364``, not 17 digits a number)."""
    drawn = light_as_drawn(scene, reference)
    light = shortest_decimals(
        scene.light, lambda trial: light_as_drawn(scene.replace(light=trial), reference)
        == drawn)
    return scene if light == tuple(scene.light) else scene.replace(light=light)


# ---- the viewer ----------------------------------------------------------------------
class Driver(Protocol):
    """Steps the loop in the user's place (the tests' soak): :meth:`step` acts before
    each frame and says whether it is done; ``result`` is the loop's return value."""

    result: int

    def step(self, viewer: Viewer) -> bool: ...


class Viewer:
    """The window, its GL context and renderers, the controls' state, and the loop.

    A GL 3.3 core, forward-compatible context; frames go into the offscreen
    :class:`Canvas` of the window's framebuffer size (at most :func:`frame_pixels`),
    which is drawn opaque over the window with the HUD blended on top. The loop draws
    only when something changed (a key, the mouse, a resize, an expose, the HUD text)
    or the light animates, else it sleeps in ``glfw.wait_events_timeout``; with vsync
    at most one frame per refresh; a minimised window draws nothing. A :class:`Driver`
    may step it instead of the user. The window destroyed by another client, an X error
    or a lost X connection end it in one line (:mod:`.xerrors`).
    """

    def __init__(self, options: ViewerOptions) -> None:
        check_technique(options.technique)
        problem = display_problem()
        if problem:
            raise NoDisplay(problem)
        self.glfw = glfw = _glfw()
        self.options = options
        self.folder = options.folder
        self._glfw_errors: list[str] = []
        glfw.set_error_callback(self._on_glfw_error)
        use_usable_shader_cache()  # the window's context is Mesa's too
        if not glfw.init():
            raise NoDisplay(f"no display: glfw cannot initialise ({self._last_glfw_error()})"
                            + self._display_hint())
        self.x11 = XGuard(glfw)  # Xlib's own handlers would print a report and exit(1)
        try:
            self.window = self._open_window(options)
            self.x11.watch(glfw, self.window)
        except BaseException:
            glfw.terminate()
            self.x11.release()
            raise
        try:
            glfw.make_context_current(self.window)
            glfw.swap_interval(1 if options.vsync else 0)
            self.ctx = moderngl.create_context(require=330)
            for listener in CONTEXT_LISTENERS:  # -v: which context the window got
                listener(self.ctx)
            self.renderer = Renderer(ctx=self.ctx)
            self.canvas = self.renderer.target
            self.size_limit = gl_size_limit(self.ctx)
            self.quad = TexturedQuad(self.ctx)
            self.hud = Hud(self.ctx, self.quad)
            self.diff = DiffView(self.ctx, self.quad)
        except BaseException:
            glfw.destroy_window(self.window)
            glfw.terminate()
            self.x11.release()
            raise
        self.state = ViewState(scene=options.scene, technique=options.technique,
                               techniques=technique_names(), heightfields=tuple(asset_names()),
                               animate=not options.paused, vsync=options.vsync,
                               home=options.scene)
        self._fb_size = self._fit_window(glfw.get_framebuffer_size(self.window))
        self._hud_scale = self._content_scale()
        self._dirty = True
        self._buttons: set[int] = set()
        self._cursor = glfw.get_cursor_pos(self.window)
        self._message_time = 0.0
        self._frames = 0  # frames drawn, ever
        self._fps: float | None = None
        self._fps_since = (time.perf_counter(), 0)
        self._last_draw = 0.0
        self._frame_period = self._refresh_period() if options.vsync else 0.0
        self._closed = False
        self._view: tuple[int, int, int, int] = (0, 0, *self._fb_size)  # the frame's rect
        self._frame_size: tuple[int, int] = self._fb_size  # the offscreen frame's size
        self._dragging_divider = False
        self._install_callbacks()
        self._set_title()
        glfw.show_window(self.window)

    # ---- window ---------------------------------------------------------------------
    def _on_glfw_error(self, code: int, description: bytes) -> None:
        text = description.decode(errors="replace") if isinstance(description, bytes) \
            else str(description)
        said = text in self._glfw_errors
        self._glfw_errors.append(text)
        x11 = getattr(self, "x11", None)
        if x11 is not None and (x11.window_gone or x11.failure):
            return  # the window or the connection is gone: the viewer's own line says so
        if getattr(self, "window", None) is not None and not said:  # report once, go on
            print(f"bumpdemo: glfw: {' '.join(text.split())}", file=sys.stderr)

    def _last_glfw_error(self) -> str:
        text = self._glfw_errors[-1] if self._glfw_errors else "no reason given"
        return " ".join(text.split())  # one line, whatever the platform says

    @staticmethod
    def _display_hint() -> str:
        return "" if sys.platform.startswith("linux") else "; does this session have a desktop?"

    def _open_window(self, options: ViewerOptions) -> Any:
        glfw = self.glfw
        glfw.default_window_hints()
        glfw.window_hint(glfw.CONTEXT_VERSION_MAJOR, 3)
        glfw.window_hint(glfw.CONTEXT_VERSION_MINOR, 3)
        glfw.window_hint(glfw.OPENGL_PROFILE, glfw.OPENGL_CORE_PROFILE)
        glfw.window_hint(glfw.OPENGL_FORWARD_COMPAT, True)
        glfw.window_hint(glfw.RESIZABLE, True)
        glfw.window_hint(glfw.DOUBLEBUFFER, True)
        width, height = canvas_size(options.size, max(options.size), WINDOW_PIXELS)
        monitor = None
        if options.fullscreen:
            monitor = glfw.get_primary_monitor()
            mode = glfw.get_video_mode(monitor) if monitor else None
            if mode is not None:
                width, height = mode.size.width, mode.size.height
                glfw.window_hint(glfw.REFRESH_RATE, mode.refresh_rate)
        # Hidden until the viewer is ready for input (shown at the end of __init__), and
        # titled with the technique from the start: whoever finds the window by its name
        # (a test, a window-manager rule) finds it complete.
        glfw.window_hint(glfw.VISIBLE, False)
        window = glfw.create_window(width, height, f"{TITLE} \u2014 {options.technique}",
                                    monitor, None)
        if not window:
            raise NoDisplay("no display: glfw cannot open an OpenGL 3.3 core window "
                            f"({self._last_glfw_error()})")
        return window

    def _install_callbacks(self) -> None:
        glfw, w = self.glfw, self.window
        glfw.set_key_callback(w, self._on_key)
        glfw.set_mouse_button_callback(w, self._on_mouse_button)
        glfw.set_cursor_pos_callback(w, self._on_cursor)
        glfw.set_scroll_callback(w, self._on_scroll)
        glfw.set_framebuffer_size_callback(w, self._on_framebuffer_size)
        glfw.set_window_refresh_callback(w, self._on_refresh)
        glfw.set_window_content_scale_callback(w, self._on_content_scale)
        glfw.set_drop_callback(w, self._on_drop)

    def _refresh_period(self) -> float:
        """Seconds per display refresh (60 Hz where the monitor does not say)."""
        glfw = self.glfw
        monitor = glfw.get_window_monitor(self.window) or glfw.get_primary_monitor()
        mode = glfw.get_video_mode(monitor) if monitor else None
        rate = getattr(mode, "refresh_rate", 0) or 60
        return 1.0 / rate

    def _content_scale(self) -> int:
        sx, sy = self.glfw.get_window_content_scale(self.window)
        return max(1, round(max(sx, sy)))

    def _set_title(self) -> None:
        self.glfw.set_window_title(self.window, f"{TITLE} \u2014 {self.state.technique}")

    # ---- input -----------------------------------------------------------------------
    def set_state(self, state: ViewState) -> None:
        """Take a new state from the controls: perform its requests, note what changed."""
        if state is self.state:
            return
        requests = state.requests
        if requests:
            state = state.replace(requests=())
        if state.message and state.message != self.state.message:
            self._message_time = time.perf_counter()
        retitle = state.technique != self.state.technique
        self.state = state
        self._dirty = True
        if retitle:
            self._set_title()
        for request in requests:
            if request == "quit":
                self.glfw.set_window_should_close(self.window, True)
            elif request == "screenshot":
                self.screenshot()
            elif request == "vsync":
                self.glfw.swap_interval(1 if state.vsync else 0)
                self._frame_period = self._refresh_period() if state.vsync else 0.0
            elif request == "print-command":
                self.print_command()

    def _on_key(self, window: Any, key: int, scancode: int, action: int, mods: int) -> None:
        if action == self.glfw.RELEASE:
            return
        self.set_state(apply_key(self.state, key, mods, repeat=action == self.glfw.REPEAT))

    def _on_drop(self, window: Any, paths: list[str]) -> None:
        """Files dropped onto the window: a model, or an image by what it is (.drops)."""
        self.set_state(apply_drop(self.state, paths))

    def _on_mouse_button(self, window: Any, button: int, action: int, mods: int) -> None:
        if action == self.glfw.PRESS:
            self._buttons.add(button)
            self._cursor = self.glfw.get_cursor_pos(window)
            if button == MOUSE_BUTTON_LEFT and self.state.compare == "split":
                x = self._framebuffer_x(self._cursor[0])
                at = _divider_x(self.state.divider, self._view, self._frame_size[0])
                self._dragging_divider = abs(x - at) <= GRAB_PIXELS * self._hud_scale
        else:
            self._buttons.discard(button)
            if button == MOUSE_BUTTON_LEFT:
                self._dragging_divider = False

    def _framebuffer_x(self, x: float) -> float:
        """A cursor x (screen coordinates) in framebuffer pixels (they differ on HiDPI)."""
        width = self.glfw.get_window_size(self.window)[0]
        return x * self._fb_size[0] / width if width > 0 else x

    def _shift_held(self) -> bool:
        glfw = self.glfw
        return any(glfw.get_key(self.window, k) == glfw.PRESS
                   for k in (glfw.KEY_LEFT_SHIFT, glfw.KEY_RIGHT_SHIFT))

    def _on_cursor(self, window: Any, x: float, y: float) -> None:
        dx, dy = x - self._cursor[0], y - self._cursor[1]
        self._cursor = (x, y)
        if self._dragging_divider and MOUSE_BUTTON_LEFT in self._buttons:
            if self.state.compare == "split":
                divider = divider_at(self._framebuffer_x(x), self._view)
                self.set_state(self.state.replace(divider=divider))
                return
            self._dragging_divider = False
        if MOUSE_BUTTON_RIGHT in self._buttons:
            self.set_state(drag(self.state, MOUSE_BUTTON_RIGHT, dx, dy))
        elif MOUSE_BUTTON_LEFT in self._buttons:
            mods = MOD_SHIFT if self._shift_held() else 0
            self.set_state(drag(self.state, MOUSE_BUTTON_LEFT, dx, dy, mods))

    def _on_scroll(self, window: Any, dx: float, dy: float) -> None:
        self.set_state(scroll(self.state, dy))

    def _on_framebuffer_size(self, window: Any, width: int, height: int) -> None:
        self._fb_size = self._fit_window((width, height))
        self._dirty = True

    def _fit_window(self, size: tuple[int, int]) -> tuple[int, int]:
        """The framebuffer size ``size``, or, above :data:`WINDOW_PIXELS` (and not full
        screen), the size the window is shrunk back to (aspect kept): what the window
        manager, if any, then allows."""
        w, h = size
        glfw, window = self.glfw, self.window
        if w * h <= WINDOW_PIXELS or glfw.get_window_monitor(window):
            return w, h
        fw, fh = canvas_size((w, h), max(w, h), WINDOW_PIXELS)
        sw, sh = glfw.get_window_size(window)  # screen units (HiDPI: fewer than pixels)
        glfw.set_window_size(window, max(1, fw * sw // w), max(1, fh * sh // h))
        w, h = glfw.get_framebuffer_size(window)
        return w, h

    def _on_refresh(self, window: Any) -> None:
        # Expose, or a live resize on platforms whose event loop blocks meanwhile.
        self._fb_size = self._fit_window(self.glfw.get_framebuffer_size(window))
        if self.draw():
            self.glfw.swap_buffers(window)

    def _on_content_scale(self, window: Any, sx: float, sy: float) -> None:
        self._hud_scale = self._content_scale()
        self._dirty = True

    # ---- frames ----------------------------------------------------------------------
    def draw(self) -> bool:
        """Draw the current state into the window's back buffer; False if minimised."""
        w, h = self._fb_size
        if w <= 0 or h <= 0:
            return False
        size = (w, h)
        state = self.state
        comparing = state.compare in COMPARE_MODES[1:]
        lines = hud_lines(state, self._fps)
        if lines and comparing:
            lines = (*lines[:1], *mode_lines(state.compare, self.diff.figures,
                                             comparison_base(state.scene)), *lines[1:])
        self.hud.update(lines, self._hud_scale)
        view, hud_rect = layout(size, self.hud.size, state.hud, self._hud_scale)
        view_size = (view[2], view[3])
        frame = canvas_size(view_size, self.size_limit, frame_pixels(state))  # stretched
        self._view, self._frame_size = view, frame
        remeasured = False
        if comparing:
            picture = self.diff.render(self.renderer, state.scene, state.technique,
                                       state.compare, state.divider, frame)
            remeasured = self.diff.update_figures(state.scene, state.technique, frame)
        else:
            self.diff.release_frames()
            fbo = self.canvas.ensure(frame)
            self.renderer.draw(state.scene, state.technique, fbo, frame)
            assert self.canvas.color is not None
            picture = self.canvas.color
        self.ctx.screen.use()
        self.ctx.viewport = (0, 0, w, h)  # the screen object's own size is from start-up
        if view_size != size:
            self.ctx.clear(*BACKGROUND)
        self.quad.draw(picture, view, size, flip_y=True, blend=False)
        if state.compare == "split":
            self.diff.draw_divider(state.divider, view, frame[0], size, self._hud_scale)
        if state.compare == "diff" and state.hud != "off":
            self.diff.draw_bar(view, size, self._hud_scale)
        if state.hud != "off":
            marker = light_marker(state.scene, view_size,
                                  inset=MARKER_SIZE * self._hud_scale / 2 + 2)
            if marker is not None:
                self.hud.draw_marker((view[0] + marker[0], view[1] + marker[1]), size,
                                     self._hud_scale)
        self.hud.draw(size, self._hud_scale, hud_rect)
        self.ctx.enable(moderngl.DEPTH_TEST)
        self.ctx.disable(moderngl.BLEND)
        self._dirty = remeasured and state.hud != "off"  # show the new figures
        self._frames += 1
        self._last_draw = time.perf_counter()
        return True

    def screenshot(self) -> None:
        """Save the current frame (no HUD) as the next free ``bumpdemo-NNNN.png``."""
        w, h = self._fb_size
        if w <= 0 or h <= 0:
            self.state = self.state.replace(message="window minimised: no screenshot")
            self._message_time = time.perf_counter()
            return
        state = self.state
        w, h = canvas_size((w, h), self.size_limit, frame_pixels(state))
        if state.compare in COMPARE_MODES[1:]:
            self.diff.render(self.renderer, state.scene, state.technique, state.compare,
                             state.divider, (w, h))
            picture = self.diff.composed.read()
        else:
            fbo = self.canvas.ensure((w, h))
            self.renderer.draw(state.scene, state.technique, fbo, (w, h))
            picture = self.canvas.read()
        try:
            path = write_new_png(picture, screenshot_names(self.folder))
        except BumpdemoError as exc:
            print(f"bumpdemo: screenshot failed: {exc}", file=sys.stderr)
            message = "screenshot failed (see the terminal)"
        else:
            mode = ""
            if state.compare == "diff":
                mode = " heat-map"
            elif state.compare == "split":
                mode = f" split {divider_column(state.divider, w)}"
            print(f"screenshot {path.name} {state.technique} {w}x{h}{mode}", flush=True)
            message = f"saved {path.name}"
        self.state = self.state.replace(message=message)
        self._message_time = time.perf_counter()
        self._dirty = True

    def print_command(self) -> None:
        """Print the ``bumpdemo shot`` command that renders the current view exactly
        (at the window's framebuffer size, as a screenshot would be), and under it, as a
        shell comment, the switches in effect (:func:`~.hud.in_effect_comment`)."""
        w, h = self._fb_size
        size = (max(w, 1), max(h, 1))
        base = comparison_base(self.state.scene)
        diff = self.state.compare == "diff" and self.state.technique != base
        ray_cast = (diff or self.state.technique == REFERENCE) and base == REFERENCE
        precision = np.float64 if FP64_EXTENSION in self.ctx.extensions else np.float32
        scene = shortest_light(self.state.scene, precision if ray_cast else None)
        command = shot_command(scene, self.state.technique, size)
        if diff:
            command = diff_command(command, base)
        comment = in_effect_comment(self.state)
        print(command + (f"\n{comment}" if comment else ""), flush=True)
        self.state = self.state.replace(message="shot command printed to the terminal")
        self._message_time = time.perf_counter()
        self._dirty = True

    def tick(self, now: float, dt: float) -> None:
        """Time passes: the light moves, a message expires, the FPS figure is refreshed."""
        if self._fb_size[0] > 0 and self._fb_size[1] > 0:
            self.set_state(advance(self.state, min(dt, MAX_STEP)))
        if self.diff.pending and self.diff.due_in(now) == 0.0:
            self._dirty = True  # the figures are owed a measurement of the current frame
        if self.state.message and now - self._message_time > MESSAGE_SECONDS:
            self.state = self.state.replace(message="")
            self._dirty = True
        since, frames = self._fps_since
        if now - since >= FPS_INTERVAL:
            drawn = self._frames - frames
            self._fps = drawn / (now - since) if drawn > 1 else None
            self._fps_since = (now, self._frames)

    def wait(self) -> None:
        """Poll while there is something to draw; otherwise sleep until an event comes."""
        glfw = self.glfw
        w, h = self._fb_size
        if w <= 0 or h <= 0:
            glfw.wait_events_timeout(IDLE_WAIT)
        elif self._dirty or self.state.animate:
            # With vsync the swap waits for the display; where it does not (Xvfb, some
            # drivers) wait here, so an animated frame costs at most one per refresh.
            early = self._frame_period - (time.perf_counter() - self._last_draw)
            if early > 0.001:
                glfw.wait_events_timeout(early)
            else:
                glfw.poll_events()
        else:
            timeout = IDLE_WAIT
            if self.diff.pending:
                timeout = min(timeout, max(self.diff.due_in(time.perf_counter()), 0.01))
            if self.state.message:
                left = MESSAGE_SECONDS - (time.perf_counter() - self._message_time)
                timeout = min(timeout, max(left, 0.01))
            glfw.wait_events_timeout(timeout)

    @property
    def frames_drawn(self) -> int:
        return self._frames

    def run(self, driver: Driver | None = None) -> int:
        """The loop, until the window is closed (or the driver is done): 0, or the
        driver's ``result``."""
        glfw = self.glfw
        last = checked = time.perf_counter()
        while not glfw.window_should_close(self.window):
            if driver is not None:
                if driver.step(self):
                    break
                glfw.poll_events()
                self._dirty = True
            else:
                self.wait()
            if self._window_destroyed():
                return 0
            now = time.perf_counter()
            self.tick(now, now - last)
            last = now
            drew = self._dirty and self.draw()
            if drew:
                glfw.swap_buffers(self.window)
            if not drew or now - checked >= WINDOW_CHECK:
                self.x11.check_window()  # idle, no failing swap tells that it is gone
                checked = now
        return driver.result if driver is not None else 0

    def _window_destroyed(self) -> bool:
        """True, said in one line, if another client destroyed the window; another X
        error ends the viewer with its one line (BumpdemoError)."""
        x11 = self.x11
        if x11.window_gone:
            print(WINDOW_DESTROYED, file=sys.stderr)
            return True
        if x11.failure:
            raise BumpdemoError(x11.failure)
        return False

    def close(self) -> None:
        """Release every GL object, the window and glfw."""
        if self._closed:
            return
        self._closed = True
        self.hud.release()
        self.diff.release()
        self.quad.release()
        self.canvas.release()
        self.renderer.close()
        self.glfw.destroy_window(self.window)
        self.glfw.terminate()
        self.x11.release()


def run(options: ViewerOptions) -> int:
    """Open the viewer for ``options`` and run it until it is closed."""
    viewer = Viewer(options)
    try:
        return viewer.run()
    finally:
        viewer.close()


__all__ = ["Driver", "Viewer", "canvas_size", "gl_size_limit", "run"]
