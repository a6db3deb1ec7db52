"""Texture shader stage consistency (NV_texture_shader 3.8.13.1, tables 3.A and 3.B):
which stages are consistent for given textures, the first rule each inconsistent one
breaks, and the unit restrictions of 3.8.13.2. An inconsistent stage operates as NONE;
the report says why. It needs only the state and the textures, no fragments.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from .formats import BaseFormat, FormatType
from .results import FLOAT, INVALID, UNSIGNED_RGBA, ResultKind, ResultType, fetched_kind
from .state import NUM_UNITS, Operation, TextureShaderState
from .texture import Target, Texture, texture_problem

Op = Operation

#: The texture target each fetching operation reads (table 3.B).
OPERATION_TARGETS: dict[Operation, Target] = {
    Op.TEXTURE_1D: Target.TEXTURE_1D,
    Op.TEXTURE_2D: Target.TEXTURE_2D,
    Op.TEXTURE_RECTANGLE: Target.TEXTURE_RECTANGLE,
    Op.TEXTURE_CUBE_MAP: Target.TEXTURE_CUBE_MAP,
    Op.TEXTURE_3D: Target.TEXTURE_3D,
    Op.OFFSET_TEXTURE_2D: Target.TEXTURE_2D,
    Op.OFFSET_TEXTURE_2D_SCALE: Target.TEXTURE_2D,
    Op.OFFSET_TEXTURE_RECTANGLE: Target.TEXTURE_RECTANGLE,
    Op.OFFSET_TEXTURE_RECTANGLE_SCALE: Target.TEXTURE_RECTANGLE,
    Op.DEPENDENT_AR_TEXTURE_2D: Target.TEXTURE_2D,
    Op.DEPENDENT_GB_TEXTURE_2D: Target.TEXTURE_2D,
    Op.DOT_PRODUCT_TEXTURE_2D: Target.TEXTURE_2D,
    Op.DOT_PRODUCT_TEXTURE_RECTANGLE: Target.TEXTURE_RECTANGLE,
    Op.DOT_PRODUCT_TEXTURE_3D: Target.TEXTURE_3D,
    Op.DOT_PRODUCT_TEXTURE_CUBE_MAP: Target.TEXTURE_CUBE_MAP,
    Op.DOT_PRODUCT_DIFFUSE_CUBE_MAP: Target.TEXTURE_CUBE_MAP,
    Op.DOT_PRODUCT_REFLECT_CUBE_MAP: Target.TEXTURE_CUBE_MAP,
    Op.DOT_PRODUCT_CONST_EYE_REFLECT_CUBE_MAP: Target.TEXTURE_CUBE_MAP,
}
CONVENTIONAL: frozenset[Operation] = frozenset(
    {Op.TEXTURE_1D, Op.TEXTURE_2D, Op.TEXTURE_RECTANGLE, Op.TEXTURE_CUBE_MAP, Op.TEXTURE_3D})
OFFSET_OPS: frozenset[Operation] = frozenset(
    {Op.OFFSET_TEXTURE_2D, Op.OFFSET_TEXTURE_2D_SCALE, Op.OFFSET_TEXTURE_RECTANGLE,
     Op.OFFSET_TEXTURE_RECTANGLE_SCALE})
SCALE_OPS: frozenset[Operation] = frozenset(
    {Op.OFFSET_TEXTURE_2D_SCALE, Op.OFFSET_TEXTURE_RECTANGLE_SCALE})
DEPENDENT_OPS: frozenset[Operation] = frozenset(
    {Op.DEPENDENT_AR_TEXTURE_2D, Op.DEPENDENT_GB_TEXTURE_2D})
REFLECT_OPS: frozenset[Operation] = frozenset(
    {Op.DOT_PRODUCT_REFLECT_CUBE_MAP, Op.DOT_PRODUCT_CONST_EYE_REFLECT_CUBE_MAP})
#: Operations that compute a dot product of (s,t,r) with the previous texture input.
DOT_OPS: frozenset[Operation] = frozenset(
    {Op.DOT_PRODUCT, Op.DOT_PRODUCT_DEPTH_REPLACE, Op.DOT_PRODUCT_TEXTURE_2D,
     Op.DOT_PRODUCT_TEXTURE_RECTANGLE, Op.DOT_PRODUCT_TEXTURE_3D,
     Op.DOT_PRODUCT_TEXTURE_CUBE_MAP, Op.DOT_PRODUCT_DIFFUSE_CUBE_MAP} | REFLECT_OPS)
#: Operations that read PREVIOUS_TEXTURE_INPUT_NV (table 3.C).
PREVIOUS_INPUT_OPS: frozenset[Operation] = OFFSET_OPS | DEPENDENT_OPS | DOT_OPS
#: Section 3.8.13.2: the operations GL refuses (INVALID_OPERATION) on units 0, 1, 2, n-1.
UNIT_RESTRICTIONS: dict[int, frozenset[Operation]] = {
    0: PREVIOUS_INPUT_OPS,
    1: frozenset({Op.DOT_PRODUCT_DEPTH_REPLACE, Op.DOT_PRODUCT_TEXTURE_2D,
                  Op.DOT_PRODUCT_TEXTURE_RECTANGLE, Op.DOT_PRODUCT_TEXTURE_3D,
                  Op.DOT_PRODUCT_TEXTURE_CUBE_MAP, Op.DOT_PRODUCT_DIFFUSE_CUBE_MAP}
                 | REFLECT_OPS),
    2: frozenset({Op.DOT_PRODUCT_TEXTURE_3D, Op.DOT_PRODUCT_TEXTURE_CUBE_MAP} | REFLECT_OPS),
    NUM_UNITS - 1: frozenset({Op.DOT_PRODUCT, Op.DOT_PRODUCT_DIFFUSE_CUBE_MAP}),
}
_OFFSET_BASES = (BaseFormat.DSDT, BaseFormat.DSDT_MAG, BaseFormat.DSDT_MAG_INTENSITY)
_SCALE_BASES = (BaseFormat.DSDT_MAG, BaseFormat.DSDT_MAG_INTENSITY)


def restriction_error(unit: int, operation: Operation) -> str | None:
    """The INVALID_OPERATION of section 3.8.13.2 that setting ``operation`` on ``unit``
    raises, as one sentence (None: allowed)."""
    if operation in UNIT_RESTRICTIONS.get(unit, frozenset()):
        why = {0: "it needs a previous texture shader result",
               1: "it needs two previous results or a dot product unit 0 cannot make",
               2: "it needs three previous results",
               NUM_UNITS - 1: "it must feed a later stage"}[unit]
        return f"GL refuses {operation.gl_name} on texture unit {unit} ({why}; 3.8.13.2)"
    return None


def gl_errors(state: TextureShaderState) -> tuple[str, ...]:
    """Every unit restriction ``state`` breaks (a reader refuses such a setup)."""
    found = (restriction_error(u, s.operation) for u, s in enumerate(state.stages))
    return tuple(e for e in found if e)


@dataclass(frozen=True)
class StageReport:
    """One stage: its operation, whether it is consistent, why not (the rule it breaks),
    and the kind of shader result it hands on (INVALID when inconsistent)."""

    unit: int
    operation: Operation
    consistent: bool
    reason: str | None
    result: ResultKind

    @property
    def effective(self) -> Operation:
        """"If this texture shader stage is not consistent, it operates as if it is the
        NONE operation.\""""
        return self.operation if self.consistent else Op.NONE

    def describe(self) -> str:
        verdict = "consistent" if self.consistent else f"inconsistent: {self.reason}"
        return f"unit {self.unit} {self.operation.gl_name}: {verdict}"


def _result_kind(op: Operation, texture: Texture | None) -> ResultKind:
    """Table 3.D's "shader stage result type" of a consistent stage."""
    if op is Op.PASS_THROUGH:
        return UNSIGNED_RGBA
    if op is Op.DOT_PRODUCT:
        return FLOAT
    if op in OPERATION_TARGETS and texture is not None:
        return fetched_kind(texture.internal_format)  # the scale forms: unsigned RGBA
    return INVALID  # NONE, CULL_FRAGMENT, DOT_PRODUCT_DEPTH_REPLACE


class _Checker:
    def __init__(self, state: TextureShaderState, textures: Sequence[Texture | None],
                 assumed: Sequence[bool]) -> None:
        self.state, self.textures, self.assumed = state, textures, assumed
        self.reports: list[StageReport] = []

    def prev_rules(self, i: int, op: Operation) -> str | None:
        """The previous-texture-input rules, in the order the spec lists them."""
        k = self.state.stages[i].previous_texture_input
        if k >= i:
            return (f"the previous texture input TEXTURE{k}_ARB is not an earlier unit (GL "
                    "refuses it: INVALID_OPERATION when i >= the active unit)")
        if op in REFLECT_OPS and k in (i - 1, i - 2):
            return (f"the previous texture input TEXTURE{k}_ARB refers to unit i-2 or i-1 "
                    "(the normal's own dot products)")
        prev = self.reports[k]
        if not prev.consistent:
            return f"the previous texture input's stage (unit {k}) is not consistent"
        if prev.operation is Op.DOT_PRODUCT:
            return f"the previous texture input (unit {k}) is DOT_PRODUCT_NV"
        kind = prev.result
        if kind.type is ResultType.INVALID:
            return (f"the previous texture input's shader result (unit {k}, "
                    f"{prev.operation.gl_name}) is invalid")
        if op in OFFSET_OPS:
            bases = _SCALE_BASES if op in SCALE_OPS else _OFFSET_BASES
            if kind.base not in bases:
                names = " or ".join(b.gl_name for b in bases)
                return (f"the previous texture input (unit {k}) has {kind.describe()}, its base "
                        f"internal format must be {names}")
        elif op in DEPENDENT_OPS:
            if kind.type is not ResultType.RGBA:
                return (f"the previous texture input (unit {k}) has {kind.describe()}, not an "
                        "RGBA shader result (DSDT_MAG_INTENSITY_NV does not count as RGBA)")
            if kind.any_signed:
                return (f"the previous texture input (unit {k}) has {kind.describe()}: "
                        "dependent reads need all-unsigned RGBA")
        elif op in DOT_OPS:
            if kind.type not in (ResultType.RGBA, ResultType.HILO):
                return (f"the previous texture input (unit {k}) has {kind.describe()}, not RGBA "
                        "or HILO (DSDT_MAG_INTENSITY_NV does not count as RGBA)")
            if kind.mixed_signedness:
                return (f"the previous texture input (unit {k}) has {kind.describe()}: "
                        "components of mixed signedness")
        return None

    def neighbour(self, j: int, allowed: tuple[Operation, ...], what: str) -> str | None:
        """Stage ``j`` (i-1, i-2 or i+1) must run one of ``allowed`` and be consistent."""
        if not 0 <= j < NUM_UNITS:
            return f"there is no {what} stage"
        op = self.state.stages[j].operation
        if op not in allowed:
            names = " or ".join(a.gl_name for a in allowed)
            return f"the {what} stage (unit {j}) is {op.gl_name}, not {names}"
        consistent = self.reports[j].consistent if j < len(self.reports) else self.assumed[j]
        if not consistent:
            return f"the {what} stage (unit {j}) is not consistent"
        return None

    def neighbour_rules(self, i: int, op: Operation) -> str | None:
        dot = (Op.DOT_PRODUCT,)
        rules: list[tuple[int, tuple[Operation, ...], str]] = []
        if op in (Op.DOT_PRODUCT_TEXTURE_2D, Op.DOT_PRODUCT_TEXTURE_RECTANGLE,
                  Op.DOT_PRODUCT_DEPTH_REPLACE, Op.DOT_PRODUCT_DIFFUSE_CUBE_MAP):
            rules.append((i - 1, dot, "i-1"))
        if op in (Op.DOT_PRODUCT_TEXTURE_3D, Op.DOT_PRODUCT_TEXTURE_CUBE_MAP):
            rules += [(i - 1, dot, "i-1"), (i - 2, dot, "i-2")]
        if op in REFLECT_OPS:
            rules += [(i - 2, dot, "i-2"),
                      (i - 1, (Op.DOT_PRODUCT, Op.DOT_PRODUCT_DIFFUSE_CUBE_MAP), "i-1")]
        if op is Op.DOT_PRODUCT_DIFFUSE_CUBE_MAP:
            rules.append((i + 1, tuple(sorted(REFLECT_OPS, key=lambda o: o.gl_enum)), "i+1"))
        for j, allowed, what in rules:
            if problem := self.neighbour(j, allowed, what):
                return problem
        if op is Op.DOT_PRODUCT_DEPTH_REPLACE:
            for j, r in enumerate(self.reports):
                if r.operation is Op.DOT_PRODUCT_DEPTH_REPLACE and r.consistent:
                    return f"unit {j} already replaces the depth (only one stage may)"
        return None

    def target_rules(self, i: int, op: Operation) -> str | None:
        target = OPERATION_TARGETS.get(op)
        if target is None:
            return None
        texture = self.textures[i]
        if problem := texture_problem(texture, target):
            return f"the unit's {target.gl_name} texture is not consistent: {problem}"
        assert texture is not None
        fmt = texture.internal_format
        if op in SCALE_OPS:
            if fmt.format_type is not FormatType.RGBA:
                return (f"the {target.gl_name} texture is {fmt.gl_name}, not an RGBA format "
                        "type (DSDT_MAG_INTENSITY_NV does not count)")
            if fmt.any_signed:
                return f"the {target.gl_name} texture {fmt.gl_name} has signed components"
        return None

    def report(self, i: int) -> StageReport:
        op = self.state.stages[i].operation
        # The stage's own rules first, so that a report names the root cause and the
        # stages depending on it say "not consistent".
        reason = restriction_error(i, op) or self.target_rules(i, op)
        if reason is None and op in PREVIOUS_INPUT_OPS:
            reason = self.prev_rules(i, op)
        reason = reason or self.neighbour_rules(i, op)
        kind = INVALID if reason else _result_kind(op, self.textures[i])
        return StageReport(i, op, reason is None, reason, kind)


def check(state: TextureShaderState,
          textures: Sequence[Texture | None]) -> tuple[StageReport, ...]:
    """Each stage's consistency for the units' ``textures`` (None: nothing bound).

    The rules run in unit order; DOT_PRODUCT_DIFFUSE_CUBE_MAP depends on the *next*
    stage too, so the check repeats until nothing changes, starting from "all
    consistent" (the largest consistent assignment: a diffuse/reflect pair that meets
    every other rule is consistent together)."""
    textures = tuple(textures)
    if len(textures) != NUM_UNITS:
        raise ValueError(f"pass {NUM_UNITS} units' textures (None where none is bound)")
    assumed = [True] * NUM_UNITS
    for _ in range(NUM_UNITS + 2):
        checker = _Checker(state, textures, assumed)
        for i in range(NUM_UNITS):
            checker.reports.append(checker.report(i))
        found = [r.consistent for r in checker.reports]
        if found == assumed:
            break
        assumed = found
    return tuple(checker.reports)
