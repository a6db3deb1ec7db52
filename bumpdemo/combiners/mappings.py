"""The eight input mappings, each in every form the package writes it: one table.

``MAPPINGS[m](e)`` applies mapping ``m`` to element values in NumPy (the interpreter
and the compiler's constant folding); ``MAPPINGS[m].glsl`` is the same formula as a
GLSL expression of ``{x}`` (the compiler); ``MAPPINGS[m].rc`` is its nvparse
``!!RC1.0`` spelling in a general stage (the RC reader and printer).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from .registers import Mapping

Array = np.ndarray


@dataclass(frozen=True)
class InputMapping:
    """One mapping: NumPy function, GLSL template and RC1.0 template (``{x}`` = the input)."""

    numpy: Callable[[Array], Array]
    glsl: str
    rc: str

    def __call__(self, e: Array) -> Array:
        return self.numpy(e)

    @property
    def of_zero(self) -> float:
        """The mapping of 0 (the ZERO register): where the idioms 1 and −1 come from."""
        return float(self.numpy(np.float64(0.0)))


MAPPINGS: dict[Mapping, InputMapping] = {
    Mapping.UNSIGNED_IDENTITY: InputMapping(
        lambda e: np.maximum(e, 0.0), "max({x}, 0.0)", "unsigned({x})"),
    Mapping.UNSIGNED_INVERT: InputMapping(
        lambda e: 1.0 - np.clip(e, 0.0, 1.0), "1.0 - clamp({x}, 0.0, 1.0)",
        "unsigned_invert({x})"),
    Mapping.EXPAND_NORMAL: InputMapping(
        lambda e: 2.0 * np.maximum(e, 0.0) - 1.0, "2.0 * max({x}, 0.0) - 1.0", "expand({x})"),
    Mapping.EXPAND_NEGATE: InputMapping(
        lambda e: -2.0 * np.maximum(e, 0.0) + 1.0, "-2.0 * max({x}, 0.0) + 1.0",
        "-expand({x})"),
    Mapping.HALF_BIAS_NORMAL: InputMapping(
        lambda e: np.maximum(e, 0.0) - 0.5, "max({x}, 0.0) - 0.5", "half_bias({x})"),
    Mapping.HALF_BIAS_NEGATE: InputMapping(
        lambda e: -np.maximum(e, 0.0) + 0.5, "-max({x}, 0.0) + 0.5", "-half_bias({x})"),
    Mapping.SIGNED_IDENTITY: InputMapping(lambda e: e, "{x}", "{x}"),
    Mapping.SIGNED_NEGATE: InputMapping(lambda e: -e, "-{x}", "-{x}"),
}
