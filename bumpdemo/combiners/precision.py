"""Optional emulation of the GeForce's register-combiner precision.

``precision="float"`` computes in floating point with no quantisation (the default,
and what a modern GPU does with the compiled shader). ``precision="geforce"``
quantises the way the GeForce 256 did:

* every value *entering* the combiners — textures, primary/secondary colour, fog,
  constant colours — is 8-bit unsigned: ``k/255``, ``k ∈ [0, 255]``;
* every register *written* by a general stage is 9-bit signed: ``k/255``,
  ``k ∈ [−256, 255]`` (after the output's clamp to [−1, 1]);
* the final combiner's result is 8-bit unsigned (the colour buffer is RGBA8).

Intermediate products, dot products, ``E_TIMES_F`` and ``SPARE0_PLUS_SECONDARY_COLOR``
inside a stage are not quantised. The hardware's rounding mode is undocumented; both
executions round to nearest, halves up: ``floor(255·x + ½ + 2⁻¹⁰)``. The tiny offset
makes exact ties — common on the k/255 lattice, e.g. any odd k under scale ½ — round
up in float32 (GPU) and float64 (NumPy) alike, where representation error would
otherwise send them either way.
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
"""Round to nearest, ties up, robust to float error (see the module docstring)."""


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
