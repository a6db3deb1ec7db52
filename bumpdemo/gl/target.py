"""The one offscreen target every frame is drawn into: headless renders, the viewer's
window (which shows its colour texture) and the report all use it.

RGBA8 colour (destination alpha is used by the GeForce 256 multipass dot3) and a depth
buffer, as a texture so that the viewer can draw it into the window; rebuilt only
when the size changes.
"""

from __future__ import annotations

from typing import Literal

import moderngl
import numpy as np

from ..errors import BumpdemoError
from .context import make_current


class OffscreenTarget:
    """Colour texture + depth + framebuffer of one size at a time.

    ``depth`` is a renderbuffer (what a frame needs), a texture (the viewer's difference
    view samples both frames' depth for their coverage) or None (a target that is only
    drawn into with depth testing off).
    """

    def __init__(self, ctx: moderngl.Context,
                 depth: Literal["renderbuffer", "texture"] | None = "renderbuffer") -> None:
        self.ctx = ctx
        self.depth_kind = depth
        self.size: tuple[int, int] | None = None
        self.color: moderngl.Texture | None = None
        self.depth: moderngl.Renderbuffer | moderngl.Texture | None = None
        self.fbo: moderngl.Framebuffer | None = None

    def ensure(self, size: tuple[int, int]) -> moderngl.Framebuffer:
        """The framebuffer of ``size`` (w, h), made on first use or a size change (on
        this target's context: made current first, as :meth:`read` does)."""
        make_current(self.ctx)
        if self.fbo is None or self.size != size:
            self.release()
            try:
                self.color = self.ctx.texture(size, 4)
                self.color.filter = moderngl.NEAREST, moderngl.NEAREST
                if self.depth_kind == "renderbuffer":
                    self.depth = self.ctx.depth_renderbuffer(size)
                elif self.depth_kind == "texture":
                    self.depth = self.ctx.depth_texture(size)
                    self.depth.filter = moderngl.NEAREST, moderngl.NEAREST
                    self.depth.compare_func = ""  # read depth values, not comparisons
                self.fbo = self.ctx.framebuffer(color_attachments=[self.color],
                                                depth_attachment=self.depth)
            except moderngl.Error as exc:  # the driver could not allocate it
                self.release()
                raise BumpdemoError(f"cannot make a {size[0]}x{size[1]} frame ({exc}); out "
                                    "of GL memory? use a smaller --size") from None
            self.size = size
        return self.fbo

    def read(self) -> np.ndarray:
        """The frame as an ordinary (h, w, 3) uint8 picture, row 0 at the top."""
        assert self.fbo is not None and self.size is not None
        make_current(self.ctx)  # another context may have been used since the frame
        w, h = self.size
        # Into our own buffer: NumPy raises MemoryError where moderngl's own read would
        # crash on a failed allocation.
        data = np.empty((h, w, 3), np.uint8)
        self.fbo.read_into(data, components=3, alignment=1)
        return np.ascontiguousarray(data[::-1])

    def read_coverage(self) -> np.ndarray:
        """Which pixels the last frame drew geometry into: (h, w) bool, row 0 at the top
        (depth below the cleared 1.0)."""
        assert self.fbo is not None and self.size is not None and self.depth is not None
        make_current(self.ctx)
        w, h = self.size
        depth = self.fbo.read(components=1, attachment=-1, dtype="f4", alignment=1)
        return np.frombuffer(depth, np.float32).reshape(h, w)[::-1] < 1.0

    def release(self) -> None:
        for obj in (self.fbo, self.color, self.depth):
            if obj is not None:
                obj.release()
        self.fbo = self.color = self.depth = None
        self.size = None
