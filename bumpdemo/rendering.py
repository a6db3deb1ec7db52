"""Rendering scenes: :class:`Renderer` (many frames, one context) and :func:`render`.

The renderer owns one moderngl context (its own headless one, or a window's), one
:class:`~bumpdemo.gl.scene_cache.SceneResources` and the techniques it has drawn with.
Headless frames go into an offscreen RGBA8 + depth framebuffer (dot3's GeForce 256
passes use destination alpha) and come back as a picture, row 0 at the top.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from types import TracebackType
from typing import Any

import moderngl
import numpy as np

from .errors import BumpdemoError
from .gl.context import create_headless_context, make_current, release_context
from .gl.scene_cache import SceneResources
from .gl.target import OffscreenTarget
from .gl.textures import GL_TEXTURE_CUBE_MAP_SEAMLESS
from .scene import Scene, check_scene, show
from .techniques import check_technique, registry, technique_class, technique_info
from .techniques.base import Frame, Technique
from .techniques.drawable import check_drawable

#: The background colour every technique clears to (linear RGB).
BACKGROUND = (0.07, 0.08, 0.10)
MAX_SIZE = 8192


def check_frame_size(size: tuple[int, int]) -> tuple[int, int]:
    """Validate a frame size (w, h) — one-line error for a person."""
    bad = BumpdemoError(f"size must be two integers (width, height), got {show(size)}")
    if isinstance(size, (str, bytes)) or not hasattr(size, "__len__") or len(size) != 2:
        raise bad
    if not all(isinstance(x, (int, np.integer)) and not isinstance(x, (bool, np.bool_))
               for x in size):
        raise bad  # floats are not truncated, strings not split into digits
    w, h = (int(x) for x in size)
    if not (1 <= w <= MAX_SIZE and 1 <= h <= MAX_SIZE):
        raise BumpdemoError(f"size {w}x{h} is out of range; use 1..{MAX_SIZE} per side")
    return w, h


class Renderer:
    """Renders scenes with any technique, reusing one GL context and its resources.

    ``Renderer(backend="auto")`` makes a headless context (see
    :func:`bumpdemo.gl.context.create_headless_context`); ``Renderer(ctx=ctx)`` draws
    with an existing one (the viewer's window). Use it as a context manager, or
    call :meth:`close`.
    """

    def __init__(self, backend: str = "auto", ctx: moderngl.Context | None = None) -> None:
        self._owns_ctx = ctx is None
        self.ctx = create_headless_context(backend) if ctx is None else ctx
        self.resources = SceneResources(self.ctx)
        self._techniques: dict[str, Technique] = {}
        self.target = OffscreenTarget(self.ctx)
        self._closed = False
        self._depth = 0  # nested `with` blocks: only the outermost exit closes
        self._thread = threading.get_ident()  # its context is current on this thread only

    # ---- techniques -------------------------------------------------------------
    def _check_open(self) -> None:
        if self._closed:
            raise BumpdemoError("this Renderer is closed; make a new one (or render inside "
                                "its `with` block)")
        if threading.get_ident() != self._thread:
            raise BumpdemoError("this Renderer was made in another thread, and its GL "
                                "context is current there only; make a Renderer in the "
                                "thread that draws")

    def technique(self, name: str) -> Technique:
        """The technique ``name`` on this context, created on first use."""
        self._check_open()
        tech = self._techniques.get(name)
        if tech is None:
            cls = technique_class(name)
            make_current(self.ctx)
            tech = cls(self.ctx, self.resources)
            tech.surface = technique_info(name).surface
            self._techniques[name] = tech
        return tech

    def has_technique(self, name: str) -> bool:
        """Whether ``name`` has been created or added on this renderer."""
        return name in self._techniques

    def add_technique(self, technique: Technique | Callable[..., Technique],
                      name: str | None = None, **options: Any) -> Technique:
        """Draw with a technique made outside the registry (a pasted combiner setup, the
        report's budget steps) under ``name`` (default: its own); it is released with
        the renderer.

        Pass its class (or any ``factory(ctx, resources, **options)``) rather than an
        instance: the renderer makes its context current first, so the technique's
        programs are compiled on this context even when another renderer was used (or
        closed) since. An instance must have been made while this context was current.
        """
        self._check_open()
        if not isinstance(technique, Technique):
            make_current(self.ctx)
            technique = technique(self.ctx, self.resources, **options)
        self._techniques[name or technique.name] = technique
        return technique

    # ---- drawing ----------------------------------------------------------------
    def draw(self, scene: Scene, technique: str, framebuffer: moderngl.Framebuffer,
             size: tuple[int, int]) -> None:
        """Draw one frame into ``framebuffer`` (its full ``size``), clearing it first."""
        check_scene(scene)
        self._check_open()
        if scene.mesh is not None and technique in registry():
            check_drawable(scene, technique)  # a torus-only one, a model without UVs
        make_current(self.ctx)  # another context may have been used meanwhile
        tech = self.technique(technique)
        framebuffer.use()
        self.ctx.viewport = (0, 0, *size)
        self._reset_state(framebuffer)  # the masks and the scissor also limit the clear
        framebuffer.clear(*BACKGROUND, 1.0, depth=1.0)
        tech.draw(Frame.of(scene, size))
        self._reset_state(framebuffer)

    def _reset_state(self, framebuffer: moderngl.Framebuffer) -> None:
        """The fixed-function defaults each technique starts from (and leaves behind):
        every piece of state a technique may change, so that none leaks into the next
        (``tests/test_renderer_state.py`` draws each after every other)."""
        ctx = self.ctx
        ctx.enable_only(moderngl.DEPTH_TEST)  # blend, cull face, point size, discard off
        ctx.depth_func = "<"
        ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA
        ctx.blend_equation = moderngl.FUNC_ADD
        ctx.front_face = "ccw"
        ctx.cull_face = "back"
        ctx.polygon_offset = (0.0, 0.0)
        ctx.wireframe = False
        ctx.scissor = None
        ctx.enable_direct(GL_TEXTURE_CUBE_MAP_SEAMLESS)  # as every cube map is uploaded
        framebuffer.depth_mask = True
        framebuffer.color_mask = (True, True, True, True)

    def framebuffer(self, size: tuple[int, int]) -> moderngl.Framebuffer:
        """The offscreen framebuffer of ``size`` (kept while the size stays the same)."""
        self._check_open()
        return self.target.ensure(size)

    def render(self, scene: Scene, technique: str, size: tuple[int, int] = (512, 512)
               ) -> np.ndarray:
        """One frame as a (h, w, 3) uint8 picture, row 0 at the top."""
        size = check_frame_size(size)
        self._check_open()
        make_current(self.ctx)
        self.draw(scene, technique, self.framebuffer(size), size)
        return self.target.read()

    # ---- lifetime -----------------------------------------------------------------
    def close(self) -> None:
        """Release every GL object this renderer made (and its context, if it made it).
        Closing again does nothing."""
        if self._closed:
            return
        self._closed = True
        make_current(self.ctx)
        for tech in self._techniques.values():
            tech.release()
        self._techniques.clear()
        self.resources.release()
        self.target.release()
        if self._owns_ctx:
            release_context(self.ctx)

    def __enter__(self) -> Renderer:
        """Re-entrant: ``with r:`` inside ``with r:`` keeps it open until the outer exit."""
        self._check_open()
        self._depth += 1
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self._depth -= 1
        if self._depth <= 0:
            self.close()


def render(scene: Scene, technique: str, size: tuple[int, int] = (512, 512),
           backend: str = "auto") -> np.ndarray:
    """Render one frame headless: (h, w, 3) uint8, row 0 at the top.

    Makes and releases a context; for many frames use :class:`Renderer`.
    """
    check_scene(scene)
    check_technique(technique)
    check_frame_size(size)
    with Renderer(backend=backend) as renderer:
        return renderer.render(scene, technique, size)
