"""Agreement of the texture-shader GLSL with the NumPy twin, case by case.

A case is a pipeline (one operation in the role its chain needs, one internal format
as the fetched or the previous texture) with seeded random textures and per-fragment
texture coordinates; :func:`compare` runs it on GL (:class:`~.ts_harness.Harness`) and
in the twin on the same inputs, away from texel and cube-face edges (:func:`edge_mask`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..combiners import GEFORCE3, CombinerConfig, CombinerSetup
from ..combiners.interpreter import evaluate
from ..combiners.registers import (
    ALPHA,
    CONSTANT_COLOR0,
    EXPAND_NORMAL,
    FOG,
    PRIMARY_COLOR,
    RGB,
    SECONDARY_COLOR,
    SIGNED_IDENTITY,
    SPARE0,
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
    D,
    G,
)
from ..texture_shaders import twin
from ..texture_shaders.consistency import OPERATION_TARGETS, check
from ..texture_shaders.formats import FormatType, InternalFormat
from ..texture_shaders.pipeline import Pipeline
from ..texture_shaders.sampling import cube_face
from ..texture_shaders.state import CullMode, Operation, TextureShaderState, stages
from ..texture_shaders.texture import Filter, Target, Texture, Wrap
from .ts_harness import Harness, combiner_config

Op = Operation
EIGHT_BIT = 1.0 / 255.0
HIGH_PRECISION = 1e-3
EDGE = 2e-3  # texels: a NEAREST lookup nearer a texel edge than this is not compared
FACE_EDGE = 1e-3  # relative: a cube lookup whose two largest |components| differ less
SIZE = (16, 16)  # fragments of one case

#: One internal format per (base format, signedness): the sized ones.
FORMATS: tuple[InternalFormat, ...] = tuple(
    f for f in InternalFormat if any(ch.isdigit() for ch in f.gl_name))

#: Where each operation sits: (unit, ops of the units before it).
_CHAINS: dict[Operation, tuple[Operation, ...]] = {
    **{op: () for op in (Op.NONE, Op.TEXTURE_1D, Op.TEXTURE_2D, Op.TEXTURE_RECTANGLE,
                         Op.TEXTURE_CUBE_MAP, Op.TEXTURE_3D, Op.PASS_THROUGH, Op.CULL_FRAGMENT)},
    **{op: (Op.TEXTURE_2D,) for op in (
        Op.OFFSET_TEXTURE_2D, Op.OFFSET_TEXTURE_2D_SCALE, Op.OFFSET_TEXTURE_RECTANGLE,
        Op.OFFSET_TEXTURE_RECTANGLE_SCALE, Op.DEPENDENT_AR_TEXTURE_2D,
        Op.DEPENDENT_GB_TEXTURE_2D, Op.DOT_PRODUCT)},
    **{op: (Op.TEXTURE_2D, Op.DOT_PRODUCT) for op in (
        Op.DOT_PRODUCT_DEPTH_REPLACE, Op.DOT_PRODUCT_TEXTURE_2D,
        Op.DOT_PRODUCT_TEXTURE_RECTANGLE, Op.DOT_PRODUCT_DIFFUSE_CUBE_MAP)},
    **{op: (Op.TEXTURE_2D, Op.DOT_PRODUCT, Op.DOT_PRODUCT) for op in (
        Op.DOT_PRODUCT_TEXTURE_3D, Op.DOT_PRODUCT_TEXTURE_CUBE_MAP,
        Op.DOT_PRODUCT_REFLECT_CUBE_MAP, Op.DOT_PRODUCT_CONST_EYE_REFLECT_CUBE_MAP)},
}


@dataclass(frozen=True)
class Case:
    """One agreement check: the pipeline, (4, h, w, 4) coordinates and the tolerance."""

    name: str
    pipeline: Pipeline
    coords: np.ndarray
    tolerance: float

    @property
    def consistent(self) -> bool:
        textures = [t if isinstance(t, Texture) else None for t in self.pipeline.textures]
        return all(r.consistent for r in check(self.pipeline.texture_shaders, textures))


def random_texture(rng: np.random.Generator, target: Target, fmt: InternalFormat, *,
                   size: int = 8, filter: Filter = Filter.NEAREST,  # noqa: A002
                   wrap: Wrap | None = None) -> Texture:
    """Seeded random stored components on the format's own steps (k/255 unsigned, k/127
    signed for 8 bits; k/65535, k/32767 for 16), every wrap ``wrap``, a random border."""
    n = len(fmt.components)
    shape = {Target.TEXTURE_1D: (size,), Target.TEXTURE_2D: (size, size),
             Target.TEXTURE_RECTANGLE: (size, size + 4), Target.TEXTURE_3D: (size,) * 3,
             Target.TEXTURE_CUBE_MAP: (6, size, size)}[target]
    values = np.empty((*shape, n))
    for k, (signed, bits) in enumerate(zip(fmt.signed, fmt.bits, strict=True)):
        steps = 2 ** (bits - 1) - 1 if signed else 2 ** bits - 1
        low = -steps if signed else 0
        values[..., k] = rng.integers(low, steps + 1, shape) / steps
    if target is Target.TEXTURE_RECTANGLE and wrap in (Wrap.REPEAT, Wrap.MIRRORED_REPEAT):
        wrap = Wrap.CLAMP_TO_EDGE
    border = tuple(float(x) for x in rng.uniform(-1, 1, 4))
    return Texture(target, fmt, (values,), min_filter=filter, mag_filter=filter, wrap_s=wrap,
                   wrap_t=wrap, wrap_r=wrap, border_values=border,  # type: ignore[arg-type]
                   name=f"{fmt.name} {target.name}")


def _unit_coords(rng: np.random.Generator, op: Operation, n: int) -> np.ndarray:
    """(n, 4) coordinates that suit the operation's reading of them."""
    c = rng.uniform(-0.6, 1.6, (n, 4))
    if op in (Op.TEXTURE_1D, Op.TEXTURE_2D, Op.TEXTURE_RECTANGLE, Op.TEXTURE_3D):
        c[:, 3] = rng.uniform(0.6, 1.8, n)  # projective
    if op in (Op.TEXTURE_RECTANGLE, Op.OFFSET_TEXTURE_RECTANGLE,
              Op.OFFSET_TEXTURE_RECTANGLE_SCALE):
        c[:, :2] *= 12.0  # in texels
    if op in (Op.DOT_PRODUCT, Op.DOT_PRODUCT_TEXTURE_2D, Op.DOT_PRODUCT_TEXTURE_3D,
              Op.DOT_PRODUCT_TEXTURE_CUBE_MAP, Op.DOT_PRODUCT_DIFFUSE_CUBE_MAP,
              Op.DOT_PRODUCT_REFLECT_CUBE_MAP, Op.DOT_PRODUCT_CONST_EYE_REFLECT_CUBE_MAP,
              Op.DOT_PRODUCT_DEPTH_REPLACE, Op.DOT_PRODUCT_TEXTURE_RECTANGLE):
        c = rng.uniform(-1.0, 1.0, (n, 4))
    if op is Op.DOT_PRODUCT_DEPTH_REPLACE:
        c[:, 2] += 2.5  # dotC away from 0: the depth dotP / dotC mostly in [0, 1]
    if op in (Op.TEXTURE_CUBE_MAP, Op.CULL_FRAGMENT):
        c = rng.uniform(-1.0, 1.0, (n, 4))
    return c


def chain_state(op: Operation, rng: np.random.Generator | None = None) -> TextureShaderState:
    """``op`` on the unit its chain needs, after the stages it reads (a unit-0 TEXTURE_2D,
    one or two DOT_PRODUCT stages; a reflect stage after the diffuse one), with
    parameters that matter: random cull modes, an offset matrix, scale and bias, a
    constant eye."""
    chain = (*_CHAINS[op], op)
    if op is Op.DOT_PRODUCT_DIFFUSE_CUBE_MAP:
        chain = (*chain, Op.DOT_PRODUCT_REFLECT_CUBE_MAP)
    state = stages(*chain)
    if op is Op.CULL_FRAGMENT and rng is not None:
        modes = tuple(CullMode.LESS if rng.random() < 0.5 else CullMode.GEQUAL for _ in "str")
        state = state.with_stage(0, cull_modes=(*modes, CullMode.GEQUAL))
    if op in (Op.OFFSET_TEXTURE_2D, Op.OFFSET_TEXTURE_2D_SCALE, Op.OFFSET_TEXTURE_RECTANGLE,
              Op.OFFSET_TEXTURE_RECTANGLE_SCALE):
        state = state.with_stage(1, offset_texture_matrix=((0.3, -0.1), (0.2, 0.25)),
                                 offset_texture_scale=0.8, offset_texture_bias=0.1)
    if op is Op.DOT_PRODUCT_CONST_EYE_REFLECT_CUBE_MAP:
        state = state.with_stage(3, const_eye=(0.2, -0.4, 1.1))
    return state


def build_case(op: Operation, fmt: InternalFormat, role: str, seed: int = 0, *,
               filter: Filter = Filter.NEAREST, wrap: Wrap = Wrap.REPEAT,  # noqa: A002
               combiners: CombinerConfig | None = None) -> Case:
    """``op`` on its chain's unit with ``fmt`` as the ``role`` texture: "fetch" (the one
    the operation samples; the previous input a signed RGB, DSDT_MAG or RGBA as the
    operation reads) or "previous" (the unit-0 texture a later stage reads; what the
    operation samples an RGBA8 texture)."""
    rng = np.random.default_rng(seed)
    state = chain_state(op, rng)
    chain = tuple(o for o in state.operations if o is not Op.NONE) or (Op.NONE,)
    if role == "previous" and not fmt.any_signed:
        state = _expand(state)
    prev_fmt = {"previous": fmt}.get(role) or _default_previous(op)
    textures: list[Texture | None] = [None] * 4
    for unit, unit_op in enumerate(chain):
        target = OPERATION_TARGETS.get(unit_op)
        if target is None:
            continue
        is_prev = unit == 0 and len(chain) > 1 and unit_op is Op.TEXTURE_2D
        if is_prev:
            unit_fmt = prev_fmt
        else:
            unit_fmt = fmt if role == "fetch" else InternalFormat.RGBA8
        textures[unit] = random_texture(rng, target, unit_fmt, filter=filter, wrap=wrap)
    n = SIZE[0] * SIZE[1]
    coords = np.stack([_unit_coords(rng, unit_op, n)
                       for unit_op in (*chain, Op.NONE, Op.NONE, Op.NONE)[:4]])
    high = any(t is not None and t.internal_format.format_type is FormatType.HILO
               for t in textures) or any(o.name.startswith("DOT_PRODUCT") for o in chain)
    pipeline = Pipeline(state, combiners or mixing_combiners(), tuple(textures))
    name = f"{op.name} {role}={fmt.name} {filter.name} {wrap.name}"
    return Case(name, pipeline, coords.reshape(4, *SIZE, 4),
                HIGH_PRECISION if high else EIGHT_BIT)


def mixing_combiners() -> CombinerConfig:
    """A combiner setup that reads every unit, ``½·tex0 + ½·tex1 + ½·tex2 + ½·tex3`` in
    three stages (each clamped to [−1, 1]) for rgb and alpha, so that the combined colour
    is compared too."""
    setup = CombinerSetup(GEFORCE3).constant_color(0, (0.5, 0.5, 0.5, 0.5))
    one = (ZERO, UNSIGNED_INVERT)
    for stage, (first, factor, second) in enumerate([
            ((TEXTURE0, UNSIGNED_IDENTITY), (CONSTANT_COLOR0, UNSIGNED_IDENTITY), TEXTURE1),
            ((SPARE0, SIGNED_IDENTITY), one, TEXTURE2),
            ((SPARE0, SIGNED_IDENTITY), one, TEXTURE3)]):
        for portion in (RGB, ALPHA):
            setup.input(stage, portion, A, first[0], first[1])
            setup.input(stage, portion, B, factor[0], factor[1])
            setup.input(stage, portion, C, second, SIGNED_IDENTITY)
            setup.input(stage, portion, D, CONSTANT_COLOR0)
            setup.output(stage, portion, sum=SPARE0)
    setup.final_input(D, SPARE0, UNSIGNED_IDENTITY)
    setup.final_input(G, SPARE0, UNSIGNED_IDENTITY)
    return setup.build()


def _expand(state: TextureShaderState) -> TextureShaderState:
    """Every stage reading an unsigned RGBA previous input with EXPAND_NORMAL."""
    for unit in range(1, 4):
        state = state.with_stage(unit, rgba_unsigned_dot_product_mapping=EXPAND_NORMAL)
    return state


def _default_previous(op: Operation) -> InternalFormat:
    if op.name.startswith("OFFSET"):
        return InternalFormat.DSDT8_MAG8
    if op.name.startswith("DEPENDENT"):
        return InternalFormat.RGBA8
    return InternalFormat.SIGNED_RGB8


# ------------------------------------------------------------------------ comparing


def edge_mask(result: twin.TwinResult, textures: tuple[Texture | None, ...]) -> np.ndarray:
    """(N,) True where every lookup is away from the places where sampling jumps: for
    NEAREST, texel edges (:data:`EDGE` texels); for cube maps, face edges
    (:data:`FACE_EDGE`) and, for LINEAR, the half texel along a face's border where GL
    (seamless, as every context here) filters across faces and the twin clamps to the
    face as a GeForce3 did. LINEAR is continuous elsewhere and is not masked."""
    n = result.culled.shape[0]
    ok = np.ones(n, dtype=bool)
    for unit, coords in enumerate(result.lookups):
        tex = textures[unit]
        if coords is None or tex is None:
            continue
        c = np.where(np.isfinite(coords), coords, 0.0)
        if tex.target is Target.TEXTURE_CUBE_MAP:
            mags = np.sort(np.abs(c), axis=1)
            ok &= mags[:, 2] - mags[:, 1] > FACE_EDGE * np.maximum(mags[:, 2], 1e-30)
            _, st = cube_face(c)
            texels = st * np.asarray(tex.size[:2], np.float64)
            if tex.mag_filter.linear_within_level:  # GL filters across faces (seamless)
                inner = (texels > 0.5 + EDGE) & (texels < np.asarray(tex.size[:2]) - 0.5 - EDGE)
                ok &= inner.all(axis=1)
        elif tex.target is Target.TEXTURE_RECTANGLE:
            texels = c
        else:
            texels = c * np.asarray(tex.size, np.float64)
        if not tex.mag_filter.linear_within_level:
            frac = np.abs(texels - np.round(texels))
            ok &= (frac > EDGE).all(axis=1)
    return ok


@dataclass(frozen=True)
class Agreement:
    """One case's outcome: the largest differences (on the compared fragments)."""

    name: str
    consistent: bool
    compared: int  # fragments compared
    masked: int  # fragments left out at edges
    unit_error: float
    color_error: float
    depth_error: float
    dot_error: float
    discard_mismatches: int
    tolerance: float

    @property
    def max_error(self) -> float:
        return max(self.unit_error, self.color_error, self.depth_error, self.dot_error)

    @property
    def ok(self) -> bool:
        return self.discard_mismatches == 0 and self.max_error <= self.tolerance


@dataclass(frozen=True)
class Fragments:
    """What GL computed for N fragments, and their inputs: ``texcoords`` (N, 4, 4) as each
    fragment received them, ``units`` (N, 4, 4) RGBA results, ``color`` (N, 4), ``depth``
    (N,), ``dots`` (N, 4), ``kept`` (N,) not discarded; ``primary`` and ``secondary``
    (N, 4) the colours the combiners read (None: 1 and 0)."""

    texcoords: np.ndarray
    units: np.ndarray
    color: np.ndarray
    depth: np.ndarray
    dots: np.ndarray
    kept: np.ndarray
    primary: np.ndarray | None = None
    secondary: np.ndarray | None = None


def compare_fragments(name: str, pipeline: Pipeline, gl: Fragments, tolerance: float,
                      depth: float | np.ndarray | None = None) -> Agreement:
    """The twin on ``gl``'s inputs (the window ``depth`` before any replace), against what
    GL computed: the largest differences on the fragments :func:`edge_mask` keeps."""
    n = gl.texcoords.shape[0]
    textures = tuple(t if isinstance(t, Texture) else None for t in pipeline.textures)
    state = pipeline.texture_shaders
    result = twin.run(state, gl.texcoords.astype(np.float64), textures,
                      depth=None if depth is None else np.broadcast_to(depth, (n,)))
    ok = edge_mask(result, textures)
    mismatched = int(((gl.kept == result.discarded) & ok).sum())
    use = ok & gl.kept & ~result.discarded

    def error(a: np.ndarray, b: np.ndarray) -> float:
        return float(np.abs(a[use] - b[use]).max(initial=0.0))

    colours = {PRIMARY_COLOR: np.ones((n, 4)) if gl.primary is None else gl.primary,
               SECONDARY_COLOR: np.zeros((n, 4)) if gl.secondary is None else gl.secondary,
               FOG: np.zeros((n, 4))}  # as drawn: u_fog = 0
    colour = evaluate(combiner_config(pipeline), {**result.registers(), **colours})
    depth_error = 0.0 if result.depth is None else error(gl.depth, result.depth)
    dot_error = max((error(gl.dots[:, u], d) for u, d in enumerate(result.dots)
                     if d is not None), default=0.0)
    consistent = all(r.consistent for r in result.reports)
    return Agreement(name, consistent, int(use.sum()), int((~ok).sum()),
                     error(gl.units, result.rgba), error(gl.color, colour), depth_error,
                     dot_error, mismatched, tolerance)


def compare(harness: Harness, case: Case, depth: float = 0.5) -> Agreement:
    """Run ``case`` on GL and in the twin; the largest differences where compared."""
    gl = harness.run(case.pipeline, case.coords)
    n = SIZE[0] * SIZE[1]
    texcoords = np.moveaxis(case.coords.reshape(4, n, 4), 0, 1).astype(np.float32)
    fragments = Fragments(texcoords, np.moveaxis(gl.units.reshape(4, n, 4), 0, 1),
                          gl.color.reshape(n, 4), gl.depth.reshape(n), gl.dots.reshape(n, 4),
                          gl.kept.reshape(n))
    return compare_fragments(case.name, case.pipeline, fragments, case.tolerance, depth)
