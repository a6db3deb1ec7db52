"""The names a compiled shader declares: samplers, uniforms and varyings.

:func:`used_resources` lists exactly what the linked program contains (the registers
whose entering values live code reads, per :func:`~.dataflow.analyse`), so a renderer
binds nothing more; :func:`uniform_values` gives the setup's constant colours by
uniform name.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

from .builder import CombinerSetup, as_config
from .config import CombinerConfig
from .dataflow import Flow, analyse
from .precision import check_precision
from .registers import (
    CONSTANT_COLOR0,
    CONSTANT_COLOR1,
    FOG,
    PRIMARY_COLOR,
    SECONDARY_COLOR,
    TEXTURES,
)
from .validation import CombinerError

TextureTarget = Literal["2d", "cube"]
Targets = Sequence["TextureTarget | None"]

UNIFORMS = {CONSTANT_COLOR0: "u_constant0", CONSTANT_COLOR1: "u_constant1", FOG: "u_fog"}
"""The uniform that feeds each register that has one."""


@dataclass(frozen=True)
class ShaderResources:
    """The names a compiled shader declares (and nothing else)."""

    samplers: tuple[str, ...]  # u_texture<i>
    uniforms: tuple[str, ...]  # u_constant0, u_constant1, u_fog, u_stage<i>_constant<j>
    varyings: tuple[str, ...]  # v_texcoord<i>, v_primary, v_secondary


def stage_uniform(stage: int, index: int) -> str:
    """The uniform of general stage ``stage``'s own CONSTANT_COLOR<index> (per-stage)."""
    return f"u_stage{stage}_constant{index}"


def check_targets(flow: Flow, texture_targets: Targets) -> tuple[str | None, ...]:
    """One target per TEXTUREi register (missing entries are None), checked."""
    units = len(TEXTURES)
    targets = tuple(texture_targets) + (None,) * (units - len(texture_targets))
    if len(targets) != units or any(t not in (None, "2d", "cube") for t in targets):
        raise CombinerError(
            f"texture_targets must be at most {units} entries (TEXTURE0 .. "
            f"TEXTURE{units - 1}) of '2d', 'cube' or None, got {texture_targets!r}"
        )
    for reg in flow.inputs:
        unit = reg.texture_unit
        if unit is not None and targets[unit] is None:
            raise CombinerError(
                f"the combiners read TEXTURE{unit} but texture_targets[{unit}] is None"
            )
    return targets


def shader_resources(flow: Flow) -> ShaderResources:
    inputs = flow.inputs
    units = sorted(r.texture_unit for r in inputs if r.texture_unit is not None)
    varyings = [f"v_texcoord{i}" for i in units]
    varyings += [name for reg, name in ((PRIMARY_COLOR, "v_primary"),
                                         (SECONDARY_COLOR, "v_secondary")) if reg in inputs]
    uniforms = [name for reg, name in UNIFORMS.items() if reg in inputs]
    uniforms += [stage_uniform(stage, index) for stage, index in sorted(flow.stage_constants)]
    return ShaderResources(tuple(f"u_texture{i}" for i in units), tuple(uniforms),
                           tuple(varyings))


def used_resources(
    config: CombinerConfig | CombinerSetup,
    texture_targets: Targets = (),
    *,
    precision: str = "float",
) -> ShaderResources:
    """Samplers, uniforms and varyings that :func:`compile_glsl` declares for ``config``."""
    config = as_config(config)
    flow = analyse(config, check_precision(precision) == "geforce")
    check_targets(flow, texture_targets)
    return shader_resources(flow)


def uniform_values(config: CombinerConfig | CombinerSetup) -> dict[str, tuple[float, ...]]:
    """The configuration's own constant colours, by uniform name (only those declared)."""
    config = as_config(config)
    flow = analyse(config)
    values = {name: config.constant_color(i)
              for i, (reg, name) in enumerate(list(UNIFORMS.items())[:2]) if reg in flow.inputs}
    values.update({stage_uniform(stage, i): config.stages[stage].constants[i]
                   for stage, i in sorted(flow.stage_constants)})
    return values
