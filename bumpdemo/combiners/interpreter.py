"""Executing a register-combiner configuration in NumPy, per pixel, vectorised.

The extension's arithmetic, spelled out once so that it can be read and tested
without a GPU (:func:`evaluate`; docs/combiners.md, "The arithmetic"). The formulas are
applied literally to whatever comes in, so out-of-range inputs exercise the clamps
exactly as the compiled GLSL does. No GL here.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from .builder import CombinerSetup, as_config
from .config import CombinerConfig
from .mappings import MAPPINGS
from .precision import check_precision, quantize_signed9, quantize_unsigned8
from .reads import initial_reads
from .records import CombinerInput, FinalCombiner, PortionState
from .registers import (
    ALPHA,
    BLUE,
    CONSTANT_COLOR0,
    CONSTANT_COLOR1,
    CONSTANTS,
    E_TIMES_F,
    RGB,
    SECONDARY_COLOR,
    SPARE0,
    SPARE0_PLUS_SECONDARY_COLOR,
    SPARE1,
    TEXTURE0,
    TEXTURES,
    ZERO,
    A,
    B,
    C,
    Component,
    D,
    E,
    F,
    G,
    Register,
    Variable,
)
from .registers import Mapping as InputMapping
from .validation import CombinerError

Array = np.ndarray

_INPUT_REGISTERS = frozenset(
    {Register.FOG, Register.PRIMARY_COLOR, Register.SECONDARY_COLOR, *TEXTURES}
)
"""Registers whose values come from outside: a read one that is not given raises."""


def _initial_registers(
    config: CombinerConfig, registers: Mapping[Register, Array], geforce: bool
) -> dict[Register, Array]:
    reads = initial_reads(config)
    missing = sorted(
        r.name for r in reads.registers & _INPUT_REGISTERS if r not in registers
    )
    if missing:
        raise CombinerError(
            f"the configuration reads {', '.join(missing)}; pass them as (..., 4) arrays"
        )
    values: dict[Register, Array] = {}
    for reg, value in registers.items():
        array = np.asarray(value, dtype=np.float64)
        if array.shape[-1:] != (4,):
            raise CombinerError(f"register {reg.name} needs shape (..., 4), got {array.shape}")
        values[reg] = array
    for index, reg in enumerate((CONSTANT_COLOR0, CONSTANT_COLOR1)):
        color = values.get(reg, np.asarray(config.constant_color(index), dtype=np.float64))
        values[reg] = np.clip(color, 0.0, 1.0)  # constants are clamped when set
    if geforce:
        values = {reg: quantize_unsigned8(v) for reg, v in values.items()}
    shape = np.broadcast_shapes(*(v.shape for v in values.values()))
    state = {reg: np.broadcast_to(v, shape).copy() for reg, v in values.items()}
    zeros = np.zeros(shape)
    for reg in Register:
        if reg not in state:
            state[reg] = zeros.copy()
    state[SPARE0] = zeros.copy()
    state[SPARE0][..., 3] = state[TEXTURE0][..., 3]  # SPARE0 alpha starts as TEXTURE0 alpha
    state[SPARE1] = zeros.copy()
    state[ZERO] = zeros
    return state


def _read(inp: CombinerInput, regs: dict[Register, Array], portion: Component) -> Array:
    """An input after component usage and mapping: (..., 3) for RGB, (..., 1) for alpha."""
    reg = regs[inp.reg]
    if portion is RGB:
        value = reg[..., :3] if inp.usage is RGB else np.repeat(reg[..., 3:4], 3, axis=-1)
    else:
        value = reg[..., 2:3] if inp.usage is BLUE else reg[..., 3:4]
    return MAPPINGS[inp.mapping](value)


def _portion(
    state: PortionState, portion: Component, regs: dict[Register, Array]
) -> list[tuple[Register, Array]]:
    """One portion's (register, value) writes, computed from the pre-stage registers."""
    out = state.output
    if not out.writes:
        return []
    v = {var: _read(state.input(var), regs, portion) for var in state.needed_variables}

    def product(x: Array, y: Array, dot: bool) -> Array:
        if dot:
            return np.repeat(np.sum(x * y, axis=-1, keepdims=True), 3, axis=-1)
        return x * y

    ab = product(v[A], v[B], out.ab_dot) if state.needs_ab else None
    cd = product(v[C], v[D], out.cd_dot) if state.needs_cd else None
    results = {"ab": ab, "cd": cd}
    if out.sum is not Register.DISCARD:
        if out.mux:
            select_cd = regs[SPARE0][..., 3:4] >= 0.5
            results["sum"] = np.where(select_cd, cd, ab)
        else:
            results["sum"] = ab + cd
    return [
        (reg, np.clip((results[name] + out.bias.value) * out.scale.value, -1.0, 1.0))
        for name, reg in out.writes
    ]


def _final(final: FinalCombiner, regs: dict[Register, Array]) -> Array:
    def raw(inp: CombinerInput, extra: dict[Register, Array]) -> Array:
        if inp.reg in extra:
            return extra[inp.reg]
        reg = regs[inp.reg]
        if inp.usage is RGB:
            return reg[..., :3]
        return reg[..., 2:3] if inp.usage is BLUE else reg[..., 3:4]

    unsigned = MAPPINGS[InputMapping.UNSIGNED_IDENTITY]  # both summands mapped (3.8.12.3)
    color_sum = unsigned(regs[SPARE0][..., :3]) + unsigned(regs[SECONDARY_COLOR][..., :3])
    if final.color_sum_clamp:
        color_sum = np.clip(color_sum, 0.0, 1.0)
    extra = {SPARE0_PLUS_SECONDARY_COLOR: color_sum}

    def mapped(variable: Variable) -> Array:
        inp = final.input(variable)
        return MAPPINGS[inp.mapping](raw(inp, extra))

    if E in final.needed_variables:
        extra[E_TIMES_F] = mapped(E) * mapped(F)
    a, b, c, d, g = (mapped(v) for v in (A, B, C, D, G))
    rgb = np.minimum(a * b + (1.0 - a) * c + d, 1.0)
    shape = np.broadcast_shapes(rgb.shape[:-1], g.shape[:-1])
    return np.concatenate(
        [np.broadcast_to(rgb, (*shape, 3)), np.broadcast_to(g, (*shape, 1))], axis=-1
    )


def evaluate(
    config: CombinerConfig | CombinerSetup,
    registers: Mapping[Register, Array],
    *,
    precision: str = "float",
) -> Array:
    """Run ``config`` on per-pixel register values; returns the final RGBA, (..., 4).

    ``registers`` maps each input register the configuration reads (TEXTUREi,
    PRIMARY_COLOR, SECONDARY_COLOR, FOG) to RGBA values of any broadcastable shape
    ``(..., 4)``; CONSTANT_COLOR0/1 default to the configuration's constants. A
    register that the setup reads (as written, see :func:`~.reads.initial_reads`) but
    that is missing raises :class:`CombinerError` — any TEXTUREi of the register table,
    so a unit is never silently zero; registers it does not read may be left out.
    ``precision="geforce"`` quantises as :mod:`.precision` describes.

    The steps: registers enter with the caller's values (a format that lacks channels
    filled as GL fills it: RGB → a=1, LUMINANCE → L,L,L,1); constant colours are clamped to
    [0, 1]; SPARE0's alpha starts as TEXTURE0's, SPARE0 rgb and SPARE1 as 0. Each general
    stage's portions map their inputs (usage, then mapping), form ``AB`` and ``CD``
    (products, or dot products splatted to rgb) and ``SUM`` or ``MUX`` (on spare0 alpha
    from before the stage); every output is ``clamp((x + bias)·scale, −1, 1)``, written
    after both portions have read. Final: ``E_TIMES_F``, ``SPARE0_PLUS_SECONDARY_COLOR =
    max(spare0, 0) + max(secondary, 0)`` (clamped when ``color_sum_clamp``),
    ``rgb = min(A·B + (1 − A)·C + D, 1)``,
    ``alpha = G``. With per-stage constants each general stage reads its own
    CONSTANT_COLOR0/1; the final combiner reads the global ones.
    """
    config = as_config(config)
    geforce = check_precision(precision) == "geforce"
    regs = _initial_registers(config, registers, geforce)
    global_constants = {reg: regs[reg] for reg in CONSTANTS}
    for stage in config.stages:
        if config.per_stage_constants:  # NV_register_combiners2: the stage's own constants
            for reg, color in zip(CONSTANTS, stage.constants, strict=True):
                value = np.clip(np.asarray(color, dtype=np.float64), 0.0, 1.0)
                value = quantize_unsigned8(value) if geforce else value
                regs[reg] = np.broadcast_to(value, regs[ZERO].shape)
        writes = [(reg, slice(0, 3), v) for reg, v in _portion(stage.rgb, RGB, regs)]
        writes += [(reg, slice(3, 4), v) for reg, v in _portion(stage.alpha, ALPHA, regs)]
        for reg, components, value in writes:  # after both portions: pre-stage reads
            regs[reg][..., components] = quantize_signed9(value) if geforce else value
    regs.update(global_constants)  # the final combiner reads the global constants
    result = _final(config.final, regs)
    return quantize_unsigned8(result) if geforce else result
