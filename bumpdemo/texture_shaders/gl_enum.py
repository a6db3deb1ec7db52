"""The base of the texture-shader enumerations whose value starts (C spelling, enum value).

Operations, cull modes, targets, filters, wraps and base formats get ``gl_name`` and
``gl_enum`` from here; further value fields stay properties of each class.
"""

from __future__ import annotations

from enum import Enum


class GLEnum(Enum):
    """An enumerant whose value is a tuple (``GL_*`` spelling, enum value, …)."""

    @property
    def gl_name(self) -> str:
        return self.value[0]

    @property
    def gl_enum(self) -> int:
        return self.value[1]
