"""The reference's modes: what it draws at the exact hit besides the exact formula.

A mode (``Scene.reference_mode``, one :class:`ReferenceMode` subclass per module here)
compiles the reference's ray cast with its own ``shade_mode`` (shaders/reference/
modes.glsl) and gives its own uniforms and textures; the ray cast is the exact mode's.
"""

from __future__ import annotations

from typing import Any, ClassVar, Protocol

import moderngl

from ...gl.programs import load_program
from ..base import Frame


class RayCaster(Protocol):
    """What a mode uses of :class:`~.technique.Reference` (named here without importing it)."""

    ctx: moderngl.Context
    resources: Any
    fp64: bool

    def program(self, program: moderngl.Program) -> moderngl.Program: ...

    def ray_cast(self, prog: moderngl.Program, proxy: moderngl.VertexArray, frame: Frame,
                 **values: object) -> None: ...


class ReferenceMode:
    """One mode of :class:`~.technique.Reference`: ``define`` selects its GLSL
    (``REFERENCE_<DEFINE>`` in shaders/reference/modes.glsl); :meth:`values` binds its
    textures and returns its uniforms for one frame."""

    define: ClassVar[str] = ""

    def __init__(self, reference: RayCaster) -> None:
        self.reference = reference
        self.ctx = reference.ctx
        self.resources = reference.resources
        self.prog = reference.program(load_program(
            self.ctx, "reference/reference.vert", "reference/reference.frag",
            defines={"REFERENCE_FP64": True if reference.fp64 else None,
                     "REFERENCE_MODE": True, f"REFERENCE_{self.define}": True}))
        self.proxy = self.ctx.vertex_array(self.prog, [])

    def values(self, frame: Frame) -> dict[str, Any]:
        """Bind this mode's textures; its uniforms (beyond the ray cast's) by name."""
        raise NotImplementedError

    def draw(self, frame: Frame) -> None:
        self.reference.ray_cast(self.prog, self.proxy, frame, **self.values(frame))

    def release(self) -> None:
        self.proxy.release()


__all__ = ["RayCaster", "ReferenceMode"]
