"""The article's Dot3 program as register-combiner setups per card, with its pass plan.

GeForce3: one pass on four units; GeForce 256: three passes joined by framebuffer
blending, as Kilgard did (docs/techniques.md, "The dot3 pass plans", says what each
pass computes and what the renderer must honour). NumPy and the combiner model only:
must not touch GL.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal, get_args

import numpy as np

from ... import combiners
from ...combiners import (
    ALPHA,
    BLUE,
    CONSTANT_COLOR0,
    CONSTANT_COLOR1,
    DISCARD,
    E_TIMES_F,
    EXPAND_NORMAL,
    GEFORCE3,
    GEFORCE256,
    PRIMARY_COLOR,
    RGB,
    SCALE_BY_FOUR,
    SECONDARY_COLOR,
    SPARE0,
    SPARE1,
    TEXTURE0,
    TEXTURE1,
    TEXTURE2,
    TEXTURE3,
    UNSIGNED_IDENTITY,
    UNSIGNED_INVERT,
    ZERO,
    A,
    B,
    C,
    CombinerConfig,
    CombinerError,
    CombinerSetup,
    D,
    E,
    F,
    G,
    HardwareProfile,
    Register,
    ShaderResources,
    compile_glsl,
    evaluate,
    used_resources,
)
from ...combiners.bindings import SOURCES
from ...combiners.precision import check_precision
from ...shading.blending import composite
from .exponent import (
    effective_values,
    max_specular_exponent,
    single_pass,
    specular_exponent,
    specular_power,
)

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = [
    "GEFORCE3", "GEFORCE256", "INPUTS", "Pass", "build_passes", "describe",
    "effective_values", "evaluate_passes", "max_specular_exponent", "specular_exponent",
    "specular_power",
]

TextureRole = Literal["normalmap", "cube:L", "cube:H", "colour"]
"""What a unit is bound to: the texture sources of :mod:`bumpdemo.combiners.bindings`."""
TexcoordSource = Literal["uv", "light_t", "half_t"]
Normalize = Literal["cubemap", "interpolated"]

ROLE_TARGET: dict[str, str | None] = {role: SOURCES[role][0] for role in get_args(TextureRole)}
ROLE_TEXCOORDS: dict[str, str] = {role: SOURCES[role][1] for role in get_args(TextureRole)}
"""What each unit's ``v_texcoord<i>`` carries (from :data:`~bumpdemo.combiners.bindings.SOURCES`):
``uv`` = (u, v, 0, 1) of the surface; ``light_t`` = (L_t, 1), L_t = light − vertex in
tangent space (not normalised: the cube map normalises); ``half_t`` = (H_t, 1), the
tangent-space half-angle."""

INPUTS: dict[str, str] = {
    "normalmap": "RGBA texel of the normal map: (128 + 127·N')/255, a = mag",
    "cube:L": "RGBA texel of the normalisation cube map at L_t",
    "cube:H": "RGBA texel of the normalisation cube map at H_t",
    "colour": "RGBA texel of the colour texture (D_m)",
    "light_t_rc": "primary colour: 0.5 + 0.5·normalize(L_t), interpolated",
    "half_t_rc": "secondary colour: 0.5 + 0.5·normalize(H_t), interpolated",
    "light_color": "D_l (RGB or RGBA), clamped to [0, 1]",
    "ambient": "a (RGB or RGBA), clamped to [0, 1]",
}
"""The named per-pixel values a pass plan reads (for :func:`evaluate_passes`)."""


@dataclass(frozen=True)
class Pass:
    """One rendering pass: a combiner setup and how to draw it."""

    name: str
    config: CombinerConfig
    texture_bindings: tuple[TextureRole | None, ...]  # per unit of the profile
    texcoord_sources: tuple[TexcoordSource | None, ...]  # per unit of the profile
    primary: str | None = None  # what v_primary carries (an INPUTS name) or None
    secondary: str | None = None  # what v_secondary carries
    constants: tuple[str | None, str | None] = (None, None)  # u_constant0/1 contents
    blend: tuple[str, str] | None = None  # glBlendFunc(src, dst) names; None = off
    depth_func: Literal["less", "equal"] = "less"
    writes_depth: bool = True
    color_mask: tuple[bool, bool, bool, bool] = (True, True, True, True)

    @property
    def texture_targets(self) -> tuple[str | None, ...]:
        return tuple(ROLE_TARGET[r] if r else None for r in self.texture_bindings)

    def fragment_shader(self, precision: str = "float") -> str:
        """The pass's combiners as GLSL (see :func:`bumpdemo.combiners.compile_glsl`)."""
        return compile_glsl(self.config, self.texture_targets, precision=precision)

    def resources(self) -> ShaderResources:
        return used_resources(self.config, self.texture_targets)


def _pass(name: str, config: CombinerConfig, roles: Sequence[str | None],
          **kwargs: object) -> Pass:
    roles = tuple(roles) + (None,) * (config.profile.texture_units - len(roles))
    texcoords = tuple(ROLE_TEXCOORDS[r] if r else None for r in roles)
    return Pass(name, config, roles, texcoords, **kwargs)  # type: ignore[arg-type]


# ---------------------------------------------------------------------- the program


def _self_shadow(cfg: CombinerSetup, stage: int, light: Register) -> None:
    """Alpha portion: spare0.a = clamp(4·(L_z + L_z), −1, 1); s = max(0, ·) on read."""
    for variable in (A, C):
        cfg.input(stage, ALPHA, variable, light, EXPAND_NORMAL, BLUE)
    for variable in (B, D):
        cfg.input(stage, ALPHA, variable, ZERO, UNSIGNED_INVERT, ALPHA)
    cfg.output(stage, ALPHA, sum=SPARE0, scale=SCALE_BY_FOUR)


def _geforce3_pass(profile: HardwareProfile, specular: bool, light: Register,
                   half: Register, exponent: int) -> CombinerConfig:
    k = exponent.bit_length() - 1  # squarings: exponent = 2^k
    cfg = CombinerSetup(profile)
    # Stage 0: spare0.rgb = N'·L, spare1.rgb = N'·H (dot products), spare0.a = 8·L_z.
    cfg.input(0, RGB, A, TEXTURE0, EXPAND_NORMAL, RGB)
    cfg.input(0, RGB, B, light, EXPAND_NORMAL, RGB)
    if specular:
        cfg.input(0, RGB, C, TEXTURE0, EXPAND_NORMAL, RGB)
        cfg.input(0, RGB, D, half, EXPAND_NORMAL, RGB)
    cfg.output(0, RGB, ab=SPARE0, cd=SPARE1 if specular else DISCARD, ab_dot=True,
               cd_dot=specular)
    _self_shadow(cfg, 0, light)
    # Stage 1: spare0.rgb = mag·max(0, N'·L); spare1.rgb = max(0, N'·H)².
    cfg.input(1, RGB, A, SPARE0, UNSIGNED_IDENTITY, RGB)
    cfg.input(1, RGB, B, TEXTURE0, UNSIGNED_IDENTITY, ALPHA)
    square = specular and k >= 1
    if square:
        cfg.input(1, RGB, C, SPARE1, UNSIGNED_IDENTITY, RGB)
        cfg.input(1, RGB, D, SPARE1, UNSIGNED_IDENTITY, RGB)
    cfg.output(1, RGB, ab=SPARE0, cd=SPARE1 if square else DISCARD)
    # Stage 2: spare0.rgb = s·(mag·N'·L) + a (register clamp = min(1, ·)).
    cfg.input(2, RGB, A, SPARE0, UNSIGNED_IDENTITY, RGB)
    cfg.input(2, RGB, B, SPARE0, UNSIGNED_IDENTITY, ALPHA)
    cfg.input(2, RGB, C, CONSTANT_COLOR1, UNSIGNED_IDENTITY, RGB)
    cfg.input(2, RGB, D, ZERO, UNSIGNED_INVERT, RGB)
    cfg.output(2, RGB, sum=SPARE0)
    if specular:
        # Stages 2..k, alpha portion: spare1.a = (N'·H)^(2^stage), squared in place
        # (stage 2 reads the splatted rgb value through BLUE usage).
        for stage in range(2, k + 1):
            usage = BLUE if stage == 2 else ALPHA
            cfg.input(stage, ALPHA, A, SPARE1, UNSIGNED_IDENTITY, usage)
            cfg.input(stage, ALPHA, B, SPARE1, UNSIGNED_IDENTITY, usage)
            cfg.output(stage, ALPHA, ab=SPARE1)
        # Last stage: spare0.rgb = s·spec + (a + s·mag·N'·L), clamped by the register.
        last = max(k + 1, 3)
        cfg.input(last, RGB, A, SPARE1, UNSIGNED_IDENTITY, ALPHA if k >= 2 else RGB)
        cfg.input(last, RGB, B, SPARE0, UNSIGNED_IDENTITY, ALPHA)
        cfg.input(last, RGB, C, SPARE0, UNSIGNED_IDENTITY, RGB)
        cfg.input(last, RGB, D, ZERO, UNSIGNED_INVERT, RGB)
        cfg.output(last, RGB, sum=SPARE0)
    # Final: E×F = D_m ⊙ D_l; rgb = spare0 · E×F; alpha = 1.
    cfg.final_input(E, TEXTURE3, UNSIGNED_IDENTITY, RGB)
    cfg.final_input(F, CONSTANT_COLOR0, UNSIGNED_IDENTITY, RGB)
    cfg.final_input(A, SPARE0, UNSIGNED_IDENTITY, RGB)
    cfg.final_input(B, E_TIMES_F, UNSIGNED_IDENTITY, RGB)
    cfg.final_input(G, ZERO, UNSIGNED_INVERT, ALPHA)
    return cfg.build()


def _diffuse_pass(profile: HardwareProfile, light: Register) -> CombinerConfig:
    """rgb = min(1, s·(mag·max(0, N'·L)) + a), alpha = s — one general stage."""
    cfg = CombinerSetup(profile)
    cfg.input(0, RGB, A, TEXTURE0, EXPAND_NORMAL, RGB)
    cfg.input(0, RGB, B, light, EXPAND_NORMAL, RGB)
    cfg.output(0, RGB, ab=SPARE0, ab_dot=True)
    _self_shadow(cfg, 0, light)
    cfg.final_input(E, SPARE0, UNSIGNED_IDENTITY, RGB)  # max(0, N'·L)
    cfg.final_input(F, TEXTURE0, UNSIGNED_IDENTITY, ALPHA)  # mag
    cfg.final_input(A, SPARE0, UNSIGNED_IDENTITY, ALPHA)  # s
    cfg.final_input(B, E_TIMES_F, UNSIGNED_IDENTITY, RGB)
    cfg.final_input(D, CONSTANT_COLOR1, UNSIGNED_IDENTITY, RGB)  # ambient
    cfg.final_input(G, SPARE0, UNSIGNED_IDENTITY, ALPHA)  # s → destination alpha
    return cfg.build()


def _specular_pass(profile: HardwareProfile, half: Register, exponent: int) -> CombinerConfig:
    """rgb = max(0, N'·H)^exponent: general stages square first, then E×F and A·B."""
    k = exponent.bit_length() - 1
    in_final = min(k, 2)
    cfg = CombinerSetup(profile)
    cfg.input(0, RGB, A, TEXTURE0, EXPAND_NORMAL, RGB)
    cfg.input(0, RGB, B, half, EXPAND_NORMAL, RGB)
    cfg.output(0, RGB, ab=SPARE0, ab_dot=True)
    for stage in range(1, k - in_final + 1):
        cfg.input(stage, RGB, A, SPARE0, UNSIGNED_IDENTITY, RGB)
        cfg.input(stage, RGB, B, SPARE0, UNSIGNED_IDENTITY, RGB)
        cfg.output(stage, RGB, ab=SPARE0)
    if in_final >= 1:
        cfg.final_input(E, SPARE0, UNSIGNED_IDENTITY, RGB)
        cfg.final_input(F, SPARE0, UNSIGNED_IDENTITY, RGB)
        cfg.final_input(A, E_TIMES_F, UNSIGNED_IDENTITY, RGB)
    else:
        cfg.final_input(A, SPARE0, UNSIGNED_IDENTITY, RGB)
    if in_final == 2:
        cfg.final_input(B, E_TIMES_F, UNSIGNED_IDENTITY, RGB)
    else:
        cfg.final_input(B, ZERO, UNSIGNED_INVERT, RGB)
    return cfg.build()


def _modulate_pass(profile: HardwareProfile) -> CombinerConfig:
    """rgb = D_m ⊙ D_l (no general stage does anything)."""
    cfg = CombinerSetup(profile)
    cfg.final_input(A, TEXTURE0, UNSIGNED_IDENTITY, RGB)
    cfg.final_input(B, CONSTANT_COLOR0, UNSIGNED_IDENTITY, RGB)
    return cfg.build()


def build_passes(
    profile: HardwareProfile,
    *,
    specular: bool = True,
    normalize: Normalize = "cubemap",
    exponent: int | None = None,
) -> list[Pass]:
    """The Dot3 program for ``profile`` as a list of passes (see the module docstring).

    ``normalize`` is ``"cubemap"`` (normalisation cube maps) or ``"interpolated"``
    (per-vertex range-compressed colours); ``exponent`` asks for a lower power of two
    than :func:`max_specular_exponent`.
    """
    if normalize not in ("cubemap", "interpolated"):
        raise CombinerError(f"normalize must be 'cubemap' or 'interpolated', not {normalize!r}")
    n = specular_exponent(profile, exponent)
    cube = normalize == "cubemap"
    light, l_role, l_rc = (TEXTURE1, "cube:L", None) if cube else (
        PRIMARY_COLOR, None, "light_t_rc")
    if single_pass(profile):
        half, h_role, h_rc = (TEXTURE2, "cube:H", None) if cube else (
            SECONDARY_COLOR, None, "half_t_rc")
        if not specular:
            h_role = h_rc = None
        config = _geforce3_pass(profile, specular, light, half, n)
        title = f"ambient + self-shadowed diffuse{f' + specular^{n}' if specular else ''}, " \
                "modulated by D_m·D_l (one pass)"
        return [_pass(title, config, ("normalmap", l_role, h_role, "colour"), primary=l_rc,
                      secondary=h_rc, constants=("light_color", "ambient"))]
    if profile.texture_units < 2:
        raise CombinerError(f"{profile.name}: the Dot3 program needs 2 texture units")
    passes = [_pass("ambient + self-shadowed diffuse; destination alpha keeps s",
                    _diffuse_pass(profile, light), ("normalmap", l_role), primary=l_rc,
                    constants=(None, "ambient"))]
    if specular:
        half, h_role, h_rc = (TEXTURE1, "cube:H", None) if cube else (
            SECONDARY_COLOR, None, "half_t_rc")
        passes.append(_pass(
            f"specular (N'·H)^{n}, added weighted by destination alpha s",
            _specular_pass(profile, half, n), ("normalmap", h_role), secondary=h_rc,
            blend=("DST_ALPHA", "ONE"), depth_func="equal", writes_depth=False,
            color_mask=(True, True, True, False)))
    passes.append(_pass(
        "modulate by D_m·D_l (colour texture × light colour)", _modulate_pass(profile),
        ("colour",), constants=("light_color", None), blend=("DST_COLOR", "ZERO"),
        depth_func="equal", writes_depth=False, color_mask=(True, True, True, False)))
    return passes


# ------------------------------------------------------- the passes, in NumPy

def _rgba(value: ArrayLike) -> np.ndarray:
    array = np.asarray(value, dtype=np.float64)
    if array.shape[-1] == 3:
        array = np.concatenate([array, np.ones_like(array[..., :1])], axis=-1)
    return array


def pass_registers(p: Pass, inputs: Mapping[str, ArrayLike]) -> dict[Register, np.ndarray]:
    """The register values entering ``p``'s combiners, from named INPUTS."""
    names: dict[Register, str | None] = {
        reg: role for reg, role in zip(p.config.profile.textures, p.texture_bindings,
                                        strict=True)
    }
    names |= {PRIMARY_COLOR: p.primary, SECONDARY_COLOR: p.secondary,
              CONSTANT_COLOR0: p.constants[0], CONSTANT_COLOR1: p.constants[1]}
    missing = sorted({n for n in names.values() if n and n not in inputs})
    if missing:
        raise CombinerError(f"pass {p.name!r} needs inputs {', '.join(missing)}")
    return {reg: _rgba(inputs[name]) for reg, name in names.items() if name}


def evaluate_passes(
    passes: Sequence[Pass], inputs: Mapping[str, ArrayLike], *, precision: str = "float"
) -> np.ndarray:
    """Draw ``passes`` over per-pixel ``inputs`` (see :data:`INPUTS`) into an RGBA buffer.

    Emulates what the renderer does with the GPU: every pass runs its combiners
    (:func:`bumpdemo.combiners.evaluate`), is clamped to [0, 1] by the colour buffer,
    blended, colour-masked; with ``precision="geforce"`` the buffer is RGBA8 (8-bit
    after each pass). All passes cover the same pixels (depth test EQUAL passes).
    """
    layers = [(evaluate(p.config, pass_registers(p, inputs), precision=precision), p.blend,
               p.color_mask) for p in passes]
    return composite(layers, eight_bit=check_precision(precision) == "geforce")


# -------------------------------------------------------------------- pretty printer

_TARGET_GL = {"2d": "GL_TEXTURE_2D", "cube": "GL_TEXTURE_CUBE_MAP_ARB"}
_DEPTH_GL = {"less": "GL_LESS", "equal": "GL_EQUAL"}


def describe(passes: Sequence[Pass]) -> str:
    """The pass plan as the original C: texture setup comments, combiner calls, blending."""
    lines: list[str] = []
    for number, p in enumerate(passes, 1):
        lines.append(f"/* ---- pass {number} of {len(passes)} ({p.config.profile.name}): "
                     f"{p.name} ---- */")
        for unit, (role, coords) in enumerate(zip(p.texture_bindings, p.texcoord_sources,
                                                  strict=True)):
            if role:
                lines.append(f"/* texture unit {unit}: {role}, {_TARGET_GL[ROLE_TARGET[role]]}"
                             f", texture coordinates = {coords} */")
        for name, what in (("primary", p.primary), ("secondary", p.secondary)):
            if what:
                lines.append(f"/* {name} colour: {INPUTS[what]} */")
        lines.append("glEnable(GL_REGISTER_COMBINERS_NV);")
        lines += combiners.gl_calls(p.config, constant_names=p.constants)  # on first use
        if p.blend is None:
            lines.append("glDisable(GL_BLEND);")
        else:
            lines += ["glEnable(GL_BLEND);",
                      f"glBlendFunc(GL_{p.blend[0]}, GL_{p.blend[1]});"]
        lines.append(f"glDepthFunc({_DEPTH_GL[p.depth_func]}); "
                     f"glDepthMask({'GL_TRUE' if p.writes_depth else 'GL_FALSE'});")
        if not all(p.color_mask):
            mask = ", ".join("GL_TRUE" if m else "GL_FALSE" for m in p.color_mask)
            lines.append(f"glColorMask({mask});")
        lines.append("")
    return "\n".join(lines).rstrip() + "\n"


