"""The NumPy twin of the texture shaders: :func:`run` maps each fragment's four texture
coordinate sets through the four stages to the units' RGBA results, with the shader
results, the cull mask, the replaced depth and the consistency report;
:func:`run_pipeline` feeds those results on into the register combiners.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from ..combiners.interpreter import evaluate
from ..combiners.registers import TEXTURES, Register
from . import operations as ops
from .consistency import (
    CONVENTIONAL,
    OFFSET_OPS,
    SCALE_OPS,
    StageReport,
    check,
)
from .pipeline import Pipeline
from .results import INVALID, UNSIGNED_RGBA, ShaderResult, fetched_kind, texel_result, texel_rgba
from .sampling import sample
from .state import NUM_UNITS, Operation, TextureShaderState
from .texture import Target, Texture, texture_problem

Array = np.ndarray
Op = Operation
Lod = float | Array | None
_FETCH_BY_TARGET = {Target.TEXTURE_1D: Op.TEXTURE_1D, Target.TEXTURE_2D: Op.TEXTURE_2D,
                    Target.TEXTURE_RECTANGLE: Op.TEXTURE_RECTANGLE,
                    Target.TEXTURE_3D: Op.TEXTURE_3D,
                    Target.TEXTURE_CUBE_MAP: Op.TEXTURE_CUBE_MAP}


@dataclass(frozen=True, eq=False)
class TwinResult:
    """What :func:`run` computed for N fragments.

    ``rgba`` (N, 4, 4): each unit's texture unit RGBA result, what the combiners'
    TEXTUREi register starts as (signed where the format is). ``results``: each unit's
    shader result (HILO and ds/dt/mag/vib values included); ``dots``: the dot product a
    unit computed (None if none); ``lookups``: the coordinates each unit fetched with (N, d)
    (after division, offsets, dot products; None if it fetched nothing). ``culled`` and
    ``depth_rejected`` (N,) bool; ``depth`` (N,) the fragment depth after any replace
    (None if no depth was given and none replaced). ``reports``: per-stage consistency.
    """

    rgba: Array
    results: tuple[ShaderResult, ...]
    dots: tuple[Array | None, ...]
    lookups: tuple[Array | None, ...]
    culled: Array
    depth: Array | None
    depth_rejected: Array
    reports: tuple[StageReport, ...]
    enabled: bool

    @property
    def discarded(self) -> Array:
        """(N,) fragments that never reach the combiners (culled or depth-rejected)."""
        return self.culled | self.depth_rejected

    def registers(self) -> dict[Register, Array]:
        """TEXTURE0..3 → (N, 4): the combiners' texture registers."""
        return {TEXTURES[u]: self.rgba[:, u] for u in range(NUM_UNITS)}


def _per_unit_lod(lod: Lod | Sequence[Lod]) -> list[Lod]:
    if isinstance(lod, (list, tuple)):
        if len(lod) != NUM_UNITS:
            raise ValueError(f"lod per unit needs {NUM_UNITS} entries, not {len(lod)}")
        return list(lod)
    return [lod] * NUM_UNITS  # type: ignore[list-item]


def _conventional_reports(textures: Sequence[Texture | None]) -> tuple[StageReport, ...]:
    """Texture shaders disabled: each unit with a texture bound acts as conventional
    texturing of its target (treated as the unit's enabled target); others give 0."""
    reports = []
    for u, tex in enumerate(textures):
        op = _FETCH_BY_TARGET[tex.target] if tex is not None else Op.NONE
        problem = texture_problem(tex, tex.target) if tex is not None else None
        kind = INVALID if tex is None or problem else fetched_kind(tex.internal_format)
        reason = (f"texture shaders are disabled; conventional texturing: {problem}"
                  if problem else None)
        reports.append(StageReport(u, op, problem is None, reason, kind))
    return tuple(reports)


@np.errstate(invalid="ignore", over="ignore", divide="ignore")  # non-finite input is data
def run(state: TextureShaderState, texcoords: Array, textures: Sequence[Texture | None], *,
        depth: Array | None = None, lod: Lod | Sequence[Lod] = None,
        depth_range: tuple[float, float] = (0.0, 1.0)) -> TwinResult:
    """Run the texture shaders on N fragments.

    ``texcoords`` (N, 4, 4): unit × (s, t, r, q), float64. ``textures``: the texture each
    unit binds (None: none). ``depth`` (N,): window depth in [0, 1] before any replace.
    ``lod``: λ for the conventional operations (TEXTURE_1D/2D/RECTANGLE/3D/CUBE_MAP): None
    (0: the base level), one value or (N,) array, or one such per unit; dependent reads
    always use λ = 0 (the base level), since the spec leaves their λ to the
    implementation. ``depth_range``: glDepthRange's (near, far) for the depth replace.
    With the enable off, each unit with a texture samples it as conventional texturing.
    """
    tc = np.asarray(texcoords, dtype=np.float64)
    if tc.ndim != 3 or tc.shape[1:] != (NUM_UNITS, 4):
        raise ValueError(f"texcoords must be (N, {NUM_UNITS}, 4), not {tc.shape}")
    textures = tuple(textures)
    if len(textures) != NUM_UNITS or not all(t is None or isinstance(t, Texture)
                                             for t in textures):
        raise ValueError(f"textures must be {NUM_UNITS} Textures or None (resolve map names "
                         "first)")
    n = tc.shape[0]
    lods = _per_unit_lod(lod)
    reports = check(state, textures) if state.enabled else _conventional_reports(textures)
    rgba = np.zeros((n, NUM_UNITS, 4))
    invalid = ShaderResult(INVALID)
    results: list[ShaderResult] = [invalid] * NUM_UNITS
    dots: list[Array | None] = [None] * NUM_UNITS
    lookups: list[Array | None] = [None] * NUM_UNITS
    culled = np.zeros(n, dtype=bool)
    rejected = np.zeros(n, dtype=bool)
    depth_out = None if depth is None else np.broadcast_to(
        np.asarray(depth, dtype=np.float64), (n,)).copy()
    stages = state.stages

    def dot(unit: int) -> Array:
        """Unit ``unit``'s dot product with its previous texture input (computed once)."""
        if dots[unit] is None:
            stage = stages[unit]
            dots[unit] = ops.dot_product(stage, tc[:, unit], results[stage.previous_texture_input])
        return dots[unit]  # type: ignore[return-value]

    def fetch(unit: int, coords: Array, unit_lod: Lod = None) -> tuple[ShaderResult, Array]:
        """Sample unit ``unit``'s texture: (shader result, texture unit RGBA result)."""
        tex = textures[unit]
        assert tex is not None
        lookups[unit] = coords
        texels = sample(tex, coords, unit_lod)
        return (texel_result(tex.internal_format, texels),
                texel_rgba(tex.internal_format.base, texels))

    for i, report in enumerate(reports):
        op = report.effective
        stage = stages[i]
        x = tc[:, i]
        k = stage.previous_texture_input  # an earlier unit wherever a consistent stage reads it
        prev = results[k] if k < NUM_UNITS else invalid
        if op is Op.NONE:
            continue
        if op in CONVENTIONAL:
            results[i], rgba[:, i] = fetch(i, ops.projective(op, x), lods[i])
        elif op is Op.PASS_THROUGH:
            rgba[:, i] = ops.pass_through(x)
            results[i] = ShaderResult(UNSIGNED_RGBA, rgba[:, i].copy())
        elif op is Op.CULL_FRAGMENT:
            culled |= ops.culled(stage, x)
        elif op in OFFSET_OPS:
            results[i], rgba[:, i] = fetch(i, ops.offset_coords(stage, x, prev))
            if op in SCALE_OPS:  # the shader result stays the unscaled texel
                rgba[:, i] = ops.scaled(rgba[:, i], ops.offset_scale(stage, prev))
        elif op in (Op.DEPENDENT_AR_TEXTURE_2D, Op.DEPENDENT_GB_TEXTURE_2D):
            results[i], rgba[:, i] = fetch(i, ops.dependent_coords(op, prev))
        elif op is Op.DOT_PRODUCT:
            results[i] = ShaderResult(report.result, dot(i))
        elif op in (Op.DOT_PRODUCT_TEXTURE_2D, Op.DOT_PRODUCT_TEXTURE_RECTANGLE):
            results[i], rgba[:, i] = fetch(i, np.stack([dot(i - 1), dot(i)], axis=1))
        elif op in (Op.DOT_PRODUCT_TEXTURE_3D, Op.DOT_PRODUCT_TEXTURE_CUBE_MAP):
            results[i], rgba[:, i] = fetch(i, np.stack([dot(i - 2), dot(i - 1), dot(i)], 1))
        elif op is Op.DOT_PRODUCT_DIFFUSE_CUBE_MAP:
            # "(dotP,dotC,dotN)": dotN is the next (reflect) stage's dot product.
            results[i], rgba[:, i] = fetch(i, np.stack([dot(i - 1), dot(i), dot(i + 1)], 1))
        elif op in (Op.DOT_PRODUCT_REFLECT_CUBE_MAP, Op.DOT_PRODUCT_CONST_EYE_REFLECT_CUBE_MAP):
            normal = np.stack([dot(i - 2), dot(i - 1), dot(i)], axis=1)
            if op is Op.DOT_PRODUCT_REFLECT_CUBE_MAP:  # "E = (qPP,qP,qC)"
                eye = tc[:, i - 2:i + 1, 3]
            else:  # the eye constant
                eye = np.broadcast_to(np.asarray(stage.const_eye, np.float64), (n, 3))
            results[i], rgba[:, i] = fetch(i, ops.reflect(normal, eye))
        elif op is Op.DOT_PRODUCT_DEPTH_REPLACE:
            new_depth, out = ops.replaced_depth(dot(i - 1), dot(i), depth_range)
            depth_out, rejected = new_depth, out
        else:  # pragma: no cover - every operation is handled above
            raise AssertionError(op)
    return TwinResult(rgba, tuple(results), tuple(dots), tuple(lookups), culled, depth_out,
                      rejected, reports, state.enabled)


def run_pipeline(pipeline: Pipeline, texcoords: Array, colors: dict[Register, Array] | None
                 = None, *, resolve: Callable[[str], Texture] | None = None,
                 precision: str = "float", **options: object) -> tuple[TwinResult, Array | None]:
    """The whole pipeline: :func:`run`, then the register combiners on its TEXTUREi
    results and ``colors`` (PRIMARY_COLOR, SECONDARY_COLOR, FOG → (N, 4)). Map names
    among the bindings go through ``resolve``. Returns (twin result, final RGBA (N, 4),
    None when the pipeline has no combiner setup); discarded fragments keep their value
    (mask them with ``discarded``). ``options`` go to :func:`run`."""
    textures = []
    for binding in pipeline.textures:
        if isinstance(binding, str):
            if resolve is None:
                raise ValueError(f"the pipeline binds the map {binding!r}; pass resolve=")
            binding = resolve(binding)
        textures.append(binding)
    twin = run(pipeline.texture_shaders, texcoords, textures, **options)  # type: ignore[arg-type]
    if pipeline.combiners is None:
        return twin, None
    registers = {**twin.registers(), **(colors or {})}
    return twin, evaluate(pipeline.combiners, registers, precision=precision)

