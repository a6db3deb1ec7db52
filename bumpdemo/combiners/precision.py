"""Optional emulation of the GeForce's register-combiner precision.

``"float"`` (the default, what a modern GPU does with the compiled shader) does not
quantise; ``"geforce"`` quantises what enters the combiners to 8-bit unsigned, what a
general stage writes to 9-bit signed and the final result to 8-bit unsigned, with the
same rounding in NumPy and GLSL (:data:`ROUNDING_OFFSET`).
"""

from __future__ import annotations

import numpy as np

from .error import CombinerError

#: "float" or "geforce" (checked by :func:`check_precision`).
Precision = str
PRECISIONS: tuple[str, ...] = ("float", "geforce")
"""The precision names (scene, command line, compiler, interpreter)."""

STEP = 1.0 / 255.0
"""One quantisation step of both formats."""

ROUNDING_OFFSET = 0.5 + 2.0**-10
"""Round to nearest, halves up: ``floor(255·x + ½ + 2⁻¹⁰)``.

Values entering the combiners are ``k/255``, ``k ∈ [0, 255]``; registers a general stage
writes are ``k/255``, ``k ∈ [−256, 255]`` after the output's clamp; the final result is
8-bit. Products, dot products, ``E_TIMES_F`` and ``SPARE0_PLUS_SECONDARY_COLOR`` inside a
stage are not quantised. The hardware's rounding is undocumented; the tiny offset makes
exact ties (common on the k/255 lattice, e.g. odd k under scale ½) round up in float32
(GPU) and float64 (NumPy) alike."""


def check_precision(precision: str) -> Precision:
    if precision not in PRECISIONS:
        raise CombinerError(f"unknown precision {precision!r}; use 'float' or 'geforce'")
    return precision  # type: ignore[return-value]


def quantize_unsigned8(x: np.ndarray) -> np.ndarray:
    """8-bit unsigned: clamp to [0, 1], round to the nearest k/255."""
    return np.floor(np.clip(x, 0.0, 1.0) * 255.0 + ROUNDING_OFFSET) / 255.0


def quantize_signed9(x: np.ndarray) -> np.ndarray:
    """9-bit signed register: the nearest k/255 with k in [−256, 255]."""
    return np.clip(np.floor(np.asarray(x) * 255.0 + ROUNDING_OFFSET), -256.0, 255.0) / 255.0


GLSL_HELPERS = """\
// GeForce precision (bumpdemo.combiners.precision): inputs 8-bit unsigned,
// registers 9-bit signed, both k/255, rounded to nearest (ties up: + 2^-10).
vec4 q8(vec4 x) { return floor(clamp(x, 0.0, 1.0) * 255.0 + 0.5009765625) / 255.0; }
vec3 q9(vec3 x) { return clamp(floor(x * 255.0 + 0.5009765625), -256.0, 255.0) / 255.0; }
float q9(float x) { return clamp(floor(x * 255.0 + 0.5009765625), -256.0, 255.0) / 255.0; }
"""
