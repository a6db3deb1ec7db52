"""The framebuffer of a multipass technique, in NumPy: ``glBlendFunc`` with
``GL_FUNC_ADD`` into a fixed-point colour buffer that clamps after every pass, and the
colour mask. The GeForce 256 Dot3 plan joins its three passes this way."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..combiners.precision import quantize_unsigned8

_FACTORS = {
    "ZERO": lambda s, d: np.zeros_like(s), "ONE": lambda s, d: np.ones_like(s),
    "SRC_COLOR": lambda s, d: s, "ONE_MINUS_SRC_COLOR": lambda s, d: 1.0 - s,
    "DST_COLOR": lambda s, d: d, "ONE_MINUS_DST_COLOR": lambda s, d: 1.0 - d,
    "SRC_ALPHA": lambda s, d: np.repeat(s[..., 3:], 4, -1),
    "ONE_MINUS_SRC_ALPHA": lambda s, d: 1.0 - np.repeat(s[..., 3:], 4, -1),
    "DST_ALPHA": lambda s, d: np.repeat(d[..., 3:], 4, -1),
    "ONE_MINUS_DST_ALPHA": lambda s, d: 1.0 - np.repeat(d[..., 3:], 4, -1),
}


def blend(src: np.ndarray, dst: np.ndarray, func: tuple[str, str] | None) -> np.ndarray:
    """glBlendFunc(src_factor, dst_factor) with GL_FUNC_ADD into a fixed-point buffer."""
    if func is None:
        return np.clip(src, 0.0, 1.0)
    src_factor, dst_factor = (_FACTORS[name](src, dst) for name in func)
    return np.clip(src * src_factor + dst * dst_factor, 0.0, 1.0)


def composite(layers: Sequence[tuple[np.ndarray, tuple[str, str] | None, tuple[bool, ...]]],
              *, eight_bit: bool = False) -> np.ndarray:
    """Draw (source RGBA, blend function, colour mask) layers in order into a buffer
    that starts at zero; ``eight_bit`` rounds the buffer to RGBA8 after each pass.
    Every layer covers the same pixels (as depth test EQUAL passes do)."""
    framebuffer: np.ndarray | None = None
    for src, func, color_mask in layers:
        dst = np.zeros_like(src) if framebuffer is None else framebuffer
        src, dst = np.broadcast_arrays(src, dst)
        out = blend(src, dst, func)
        if eight_bit:
            out = quantize_unsigned8(out)
        framebuffer = np.where(np.asarray(color_mask), out, dst)
    if framebuffer is None:
        raise ValueError("composite needs at least one layer")
    return framebuffer
