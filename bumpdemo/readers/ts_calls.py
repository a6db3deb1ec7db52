"""The texture-shader call table: ``glTexEnv*(GL_TEXTURE_SHADER_NV, …)``,
``glActiveTexture(ARB)`` and ``glEnable(GL_TEXTURE_SHADER_NV)``, on the C front end
beside the combiner calls (one block may mix both). :func:`read_pipeline_c` reads them.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from ..combiners.profiles import HardwareProfile
from ..combiners.registers import EXPAND_NORMAL, UNSIGNED_IDENTITY
from ..texture_shaders.state import (
    OPERATIONS,
    OPERATIONS_BY_ENUM,
    PARAMETER_ALIASES,
    PARAMETERS,
    CullMode,
    TextureShaderState,
)
from ..texture_shaders.state import initial_state as initial_ts_state
from .c_expressions import EvalError, Unknown, evaluate_tokens
from .c_replay import CArgumentTypeError, Statement
from .combiner_calls import (
    CALLS,
    GL_NAMES,
    SIGNATURES,
    ParsedC,
    _CombinerCall,
    _CombinerReplay,
    finish,
    replay_reader,
)
from .combiner_state import GLState
from .ts_texenv import (
    check_unit,
    set_bias,
    set_const_eye,
    set_cull_modes,
    set_mapping,
    set_matrix,
    set_operation,
    set_previous,
    set_scale,
)

TEXTURE_SHADER = PARAMETERS["GL_TEXTURE_SHADER_NV"]
TEXTURE0 = 0x84C0
_P = {name: value for name, value in PARAMETERS.items()}

TS_NAMES: dict[str, int] = {
    **PARAMETERS,
    **{alias: PARAMETERS[name] for alias, name in PARAMETER_ALIASES.items()},
    **{op.gl_name: op.gl_enum for op in OPERATIONS},
    "GL_TEXTURE_CUBE_MAP": 0x8513, "GL_TEXTURE_CUBE_MAP_EXT": 0x8513,
    "GL_TEXTURE_RECTANGLE_ARB": 0x84F5, "GL_TEXTURE_RECTANGLE_EXT": 0x84F5,
    "GL_TEXTURE_3D_EXT": 0x806F, "GL_LESS": CullMode.LESS.gl_enum,
    "GL_GEQUAL": CullMode.GEQUAL.gl_enum, "GL_TEXTURE_ENV": 0x2300,
    "GL_NOOP": 0x1505,  # a logic op that period code gave as an operation (INVALID_ENUM)
    "GL_NV_texture_shader": 1, "GL_NV_texture_shader2": 1,
}
"""The ``GL_*`` names of the texture-shader calls, with their ``glext.h`` values."""

NAMES = {**TS_NAMES, **GL_NAMES}
_NAME_OF: dict[int, str] = {}
for _name, _value in NAMES.items():
    _NAME_OF.setdefault(_value, _name)  # type: ignore[arg-type]

UNIT_INDEX = "glActiveTextureIndex"
TS_CALLS = ("glTexEnvi", "glTexEnvf", "glTexEnviv", "glTexEnvfv", "glActiveTextureARB",
            "glActiveTexture", UNIT_INDEX)
"""The texture-shader calls the reader replays, besides glEnable/glDisable.
``glActiveTextureIndex`` is no GL call: an alias names it for an engine's wrapper that
takes the unit's number (``GL_ActiveTexture(1)``, ``GL_SelectTexture(0)``)."""

_MAPPINGS = {0x8536: UNSIGNED_IDENTITY, 0x8538: EXPAND_NORMAL}
_CULLS = {m.gl_enum: m for m in CullMode}


class _PipelineCall(_CombinerCall):
    """A combiner or texture-shader call, checked as the extensions check it."""

    reader: _PipelineReplay

    def replay(self) -> None:
        name = self.name
        if name.startswith("glActiveTexture"):  # glActiveTextureIndex too
            self._active()
        elif name.startswith("glTexEnv"):
            self._tex_env()
        elif name in ("glEnable", "glDisable") and self._cap() == TEXTURE_SHADER:
            self.reader.ts = _with_enabled(self.reader.ts, name == "glEnable")
            self.reader.ts_calls += 1
            self.reader.enable_set = True
        else:
            super().replay()

    def _cap(self) -> float | None:
        try:
            return evaluate_tokens(self.args[0], self.reader.lookup)
        except (Unknown, EvalError):
            return None  # the combiner table says what is wrong with it

    def _active(self) -> None:
        r = self.reader
        unit = self.value(0) - (0 if self.name == UNIT_INDEX else TEXTURE0)
        units = r.profile.texture_units
        if unit != int(unit) or not 0 <= unit < units:
            what = f"0..{units - 1}" if self.name == UNIT_INDEX else \
                f"GL_TEXTURE0_ARB..GL_TEXTURE{units - 1}_ARB"
            self.fail(f"{self._param(0)} {self._text(0)!r} is not {what} ({r.profile.name}; "
                      "GL_INVALID_ENUM)")
        r.active = int(unit)
        r.ts_calls += 1

    def _tex_env(self) -> None:
        r = self.reader
        try:
            target = evaluate_tokens(self.args[0], r.lookup)
        except (Unknown, EvalError):
            target = None
        if target != TEXTURE_SHADER:  # GL_TEXTURE_ENV and the like: not ours
            r.ignored.append(Statement(f"{self.name}({self._text(0)}, …)", self.line))
            return
        r.ts_calls += 1
        pname = self.value(1)
        vector = self.name.endswith("v")
        unit = r.active
        self.guard(lambda: check_unit(unit))
        state = r.ts
        if pname == _P["GL_SHADER_OPERATION_NV"]:
            value = self._scalar(vector)
            op = OPERATIONS_BY_ENUM.get(value) if value == int(value) else None  # type: ignore[call-overload]
            if op is None:
                self._bad(2, "a texture shader operation")
            self.guard(lambda: setattr(r, "ts", set_operation(state, unit, op)))
        elif pname == _P["GL_CULL_MODES_NV"]:
            values = self._values(vector, 4, "glTexEnviv")
            modes = [_CULLS.get(v) for v in values]  # type: ignore[call-overload]
            if None in modes:
                self._bad(2, "four of GL_LESS and GL_GEQUAL")
            self.guard(lambda: setattr(r, "ts", set_cull_modes(state, unit, modes)))
        elif pname == _P["GL_OFFSET_TEXTURE_MATRIX_NV"]:
            values = self._values(vector, 4, "glTexEnvfv")
            self.guard(lambda: setattr(r, "ts", set_matrix(state, unit, values)))
        elif pname in (_P["GL_OFFSET_TEXTURE_SCALE_NV"], _P["GL_OFFSET_TEXTURE_BIAS_NV"]):
            value = self._scalar(vector)
            change = set_scale if pname == _P["GL_OFFSET_TEXTURE_SCALE_NV"] else set_bias
            self.guard(lambda: setattr(r, "ts", change(state, unit, value)))
        elif pname == _P["GL_PREVIOUS_TEXTURE_INPUT_NV"]:
            value = self._scalar(vector) - TEXTURE0
            if value != int(value) or not 0 <= value < 32:
                self._bad(2, "GL_TEXTUREi_ARB")
            self.guard(lambda: setattr(r, "ts", set_previous(state, unit, int(value))))
        elif pname == _P["GL_RGBA_UNSIGNED_DOT_PRODUCT_MAPPING_NV"]:
            mapping = _MAPPINGS.get(self._scalar(vector))  # type: ignore[call-overload]
            if mapping is None:
                self._bad(2, "GL_UNSIGNED_IDENTITY_NV or GL_EXPAND_NORMAL_NV")
            self.guard(lambda: setattr(r, "ts", set_mapping(state, unit, mapping)))
        elif pname == _P["GL_CONST_EYE_NV"]:
            values = self._values(vector, 3, "glTexEnvfv")
            self.guard(lambda: setattr(r, "ts", set_const_eye(state, unit, values)))
        else:
            name = _NAME_OF.get(pname) if isinstance(pname, int) else None
            self.fail(f"{self._param(1)} is {name or repr(pname)}, not a texture shader "
                      "parameter this call sets (GL_INVALID_ENUM)")

    def _scalar(self, vector: bool) -> float:
        if vector:
            values = self.vector(2, integer=False)
            if not values:
                self.fail(f"{self._param(2)} holds no value")
            return values[0]
        return self.value(2)

    def _values(self, vector: bool, count: int, call: str) -> list[float]:
        if not vector:
            self.fail(f"{self._param(1)} {self._text(1)} takes {count} values; set it with "
                      f"{call}")
        values = self.vector(2, integer=False)
        if len(values) < count:
            self.fail(f"{self._param(2)}: {self._text(1)} takes {count} values, got "
                      f"{len(values)}")
        return values[:count]

    def _bad(self, index: int, what: str) -> None:
        value = None
        try:
            value = self.value(index) if not self.name.endswith("v") else None
        except Exception:  # noqa: BLE001 - value() has already said what is wrong
            value = None
        name = _NAME_OF.get(value) if isinstance(value, int) else None
        shown = name or self._text(index)
        self.fail(f"{self._param(index)} is {shown}, not {what} (GL_INVALID_ENUM)")


def _with_enabled(state: TextureShaderState, on: bool) -> TextureShaderState:
    return TextureShaderState(on, state.stages)


class _PipelineReplay(_CombinerReplay):
    """The C front end with the combiner and the texture-shader calls."""

    names = NAMES
    name_of = _NAME_OF
    call_names = CALLS + TS_CALLS
    signatures = {**SIGNATURES,
                  **{name: ("target", "pname", "params" if name.endswith("v") else "param")
                     for name in TS_CALLS if name.startswith("glTexEnv")},
                  "glActiveTextureARB": ("texture",), "glActiveTexture": ("texture",),
                  UNIT_INDEX: ("unit",)}
    call_type = _PipelineCall

    def __init__(self, text: str, constants: Mapping[str, tuple[float, ...]],
                 variables: Mapping[str, float], aliases: Mapping[str, str],
                 state: GLState) -> None:
        super().__init__(text, constants, variables, aliases, state)
        self.ts = initial_ts_state()
        self.active = 0
        self.ts_calls = 0
        self.enable_set = False  # a glEnable/glDisable(GL_TEXTURE_SHADER_NV) was replayed
        self.has_ts = "TEXTURE_SHADER" in text or bool(aliases)

    def changes_state(self, k: int) -> bool:
        toks = self.tokens
        name = toks[k].text
        arg = toks[k + 2].text if k + 2 < len(toks) else ""
        if name.endswith(("glActiveTextureARB", "glActiveTexture")) or name in self.alias_names:
            return self.has_ts
        if name.endswith(TS_CALLS[:4]):
            return arg == "GL_TEXTURE_SHADER_NV" or not arg.startswith("GL_")
        if name.endswith(("glEnable", "glDisable")) and arg == "GL_TEXTURE_SHADER_NV":
            return True
        return super().changes_state(k)


@dataclass(frozen=True)
class ParsedPipelineC:
    """What :func:`read_pipeline_c` found: the combiner part (a :class:`ParsedC`), the
    texture-shader state, the active texture unit the block leaves, its texture-shader
    call count and whether it enables or disables the texture shaders itself."""

    combiners: ParsedC
    texture_shaders: TextureShaderState
    active_unit: int
    ts_calls: int
    enable_set: bool  # the block enables or disables GL_TEXTURE_SHADER_NV itself

    @property
    def calls(self) -> int:
        return self.combiners.calls + self.ts_calls


def read_pipeline_c(text: str, constants: Mapping[str, Sequence[float]] | None = None, *,
                    profile: HardwareProfile | None = None, state: object = None,
                    ts_state: TextureShaderState | None = None, active_unit: int = 0,
                    aliases: Mapping[str, str] | None = None,
                    variables: Mapping[str, float] | None = None) -> ParsedPipelineC:
    """Replay the register-combiner and texture-shader calls of C ``text``.

    As :func:`~.combiner_calls.read_c` (the same arguments, behaviours and errors), plus
    ``glTexEnv{i,f,iv,fv}(GL_TEXTURE_SHADER_NV, pname, …)`` for every texture-shader
    parameter on the active unit, ``glActiveTexture(ARB)`` and ``glEnable/glDisable(
    GL_TEXTURE_SHADER_NV)``, from ``ts_state`` (default: GL's initial state) and
    ``active_unit``. A call GL refuses (NV_texture_shader's "Errors") raises
    :class:`~bumpdemo.combiners.error.CSourceError` naming its line and GL's error.
    """
    start_ts = ts_state if ts_state is not None else initial_ts_state()
    if not isinstance(start_ts, TextureShaderState):
        raise CArgumentTypeError(f"ts_state must be a TextureShaderState, not "
                                 f"{type(start_ts).__name__}")
    reader, start = replay_reader(_PipelineReplay, text, constants, profile=profile,
                                  state=state, aliases=aliases, variables=variables)
    assert isinstance(reader, _PipelineReplay)
    reader.ts = start_ts
    reader.active = int(active_unit)
    reader.run()
    return ParsedPipelineC(finish(reader, start), reader.ts, reader.active, reader.ts_calls,
                           reader.enable_set)
