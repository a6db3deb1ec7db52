"""The register-combiner call table: the ``glCombiner…NV`` calls, their ``glext.h``
enumerants and what each call does to GL's state, on the C front end
(:mod:`.c_replay`). :func:`parse_c` and :func:`read_c` read a setup written as C.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, replace

from ..combiners.config import CombinerConfig
from ..combiners.error import CArgumentError, CombinerError, CSourceError
from ..combiners.profiles import GEFORCE3, HardwareProfile
from ..combiners.records import RGBA, CombinerInput, CombinerOutput, PortionState
from ..combiners.registers import (
    ALPHA,
    FINAL_VARIABLES,
    GENERAL_VARIABLES,
    RGB,
    TEXTURES,
    Bias,
    Component,
    Register,
    Scale,
    Variable,
)
from ..combiners.registers import Mapping as InputMapping
from ..combiners.validation import (
    check_final_input,
    check_input,
    check_output,
    check_stage_index,
    clamp_color,
)
from ..errors import clip
from .c_expressions import EvalError, Unknown, evaluate_tokens, where
from .c_preprocessor import Preprocessor
from .c_replay import (
    Call,
    CArgumentTypeError,
    Replay,
    Statement,
    check_aliases,
    check_constants,
    check_variables,
)
from .combiner_state import GLState, config_of, initial_state, state_of

_REGISTER_VALUES: dict[Register, int] = {
    Register.ZERO: 0, Register.CONSTANT_COLOR0: 0x852A, Register.CONSTANT_COLOR1: 0x852B,
    Register.FOG: 0x0B60, Register.PRIMARY_COLOR: 0x852C, Register.SECONDARY_COLOR: 0x852D,
    **{reg: 0x84C0 + unit for unit, reg in enumerate(TEXTURES)},  # GL_TEXTUREi_ARB
    Register.SPARE0: 0x852E, Register.SPARE1: 0x852F,
    Register.E_TIMES_F: 0x8531, Register.SPARE0_PLUS_SECONDARY_COLOR: 0x8532,
    Register.DISCARD: 0x8530,
}
_COMPONENT_VALUES = {Component.RGB: 0x1907, Component.ALPHA: 0x1906, Component.BLUE: 0x1905}
_VARIABLE_VALUES = {v: 0x8523 + i for i, v in enumerate(Variable)}
_MAPPING_VALUES = {m: 0x8536 + i for i, m in enumerate(InputMapping)}
_SCALE_VALUES = {Scale.NONE: 0, Scale.BY_TWO: 0x853E, Scale.BY_FOUR: 0x853F,
                 Scale.BY_ONE_HALF: 0x8540}
_BIAS_VALUES = {Bias.NONE: 0, Bias.BY_NEGATIVE_ONE_HALF: 0x8541}
COMBINER0 = 0x8550
REGISTER_COMBINERS = 0x8522
PER_STAGE_CONSTANTS = 0x8535
NUM_GENERAL_COMBINERS = 0x854E
COLOR_SUM_CLAMP = 0x854F
MAX_COMBINERS = 8

GL_NAMES: dict[str, int] = {
    **{e.gl_name: v for table in (_REGISTER_VALUES, _COMPONENT_VALUES, _VARIABLE_VALUES,
                                  _MAPPING_VALUES, _SCALE_VALUES, _BIAS_VALUES)
       for e, v in table.items()},
    **{f"GL_TEXTURE{i}": 0x84C0 + i for i in range(32)},
    **{f"GL_TEXTURE{i}_ARB": 0x84C0 + i for i in range(32)},
    **{f"GL_COMBINER{i}_NV": COMBINER0 + i for i in range(MAX_COMBINERS)},
    "GL_NONE": 0, "GL_FALSE": 0, "GL_TRUE": 1, "false": 0, "true": 1, "FALSE": 0, "TRUE": 1,
    "NULL": 0, "nullptr": 0, "GL_REGISTER_COMBINERS_NV": REGISTER_COMBINERS,
    "GL_PER_STAGE_CONSTANTS_NV": PER_STAGE_CONSTANTS,
    "GL_NUM_GENERAL_COMBINERS_NV": NUM_GENERAL_COMBINERS,
    "GL_COLOR_SUM_CLAMP_NV": COLOR_SUM_CLAMP,
    # The extension macros glext.h defines, for #ifdef:
    "GL_NV_register_combiners": 1, "GL_NV_register_combiners2": 1, "GL_ARB_multitexture": 1,
}
"""The ``GL_*`` names the calls take, with their values from ``glext.h``."""

_NAME_OF: dict[int, str] = {}
for _name, _value in GL_NAMES.items():
    _NAME_OF.setdefault(_value, _name)

CALLS = ("glCombinerParameterfvNV", "glCombinerParameterivNV", "glCombinerParameterfNV",
         "glCombinerParameteriNV", "glCombinerInputNV", "glCombinerOutputNV",
         "glFinalCombinerInputNV", "glCombinerStageParameterfvNV", "glEnable", "glDisable")
"""The calls the reader replays (an alias or a prefix must name one of them)."""

SIGNATURES: dict[str, tuple[str, ...]] = {
    "glCombinerInputNV": ("stage", "portion", "variable", "input", "mapping", "usage"),
    "glCombinerOutputNV": ("stage", "portion", "abOutput", "cdOutput", "sumOutput", "scale",
                           "bias", "abDotProduct", "cdDotProduct", "muxSum"),
    "glFinalCombinerInputNV": ("variable", "input", "mapping", "usage"),
    "glCombinerParameteriNV": ("pname", "param"),
    "glCombinerParameterfNV": ("pname", "param"),
    "glCombinerParameterivNV": ("pname", "params"),
    "glCombinerParameterfvNV": ("pname", "params"),
    "glCombinerStageParameterfvNV": ("stage", "pname", "params"),
    "glEnable": ("cap",), "glDisable": ("cap",),
}


def _require_combiners2(profile: HardwareProfile, what: str) -> None:
    if not profile.per_stage_constants:
        raise CombinerError(f"{what} is NV_register_combiners2, which {profile.name} lacks "
                            "(use the GeForce3 profile)")


class _CombinerCall(Call):
    """One register-combiner call: checked as the extension checks it, then applied."""

    reader: _CombinerReplay

    def stage(self, index: int) -> int:
        value = self.value(index) - COMBINER0
        if value != int(value) or not 0 <= value < MAX_COMBINERS:
            self.fail(f"{self._param(index)} {self._text(index)!r} is not GL_COMBINER0_NV.."
                      "GL_COMBINER7_NV")
        stage = int(value)
        self.guard(lambda: check_stage_index(stage, self.reader.profile))
        return stage

    def guard(self, check: Callable[[], object]) -> None:
        try:
            check()
        except CSourceError:
            raise
        except CombinerError as exc:
            self.fail(str(exc))

    def color(self, index: int, integer: bool) -> RGBA:
        values = self.vector(index, integer)
        if len(values) != 4:
            self.fail(f"{self._param(index)}: a constant colour needs 4 values (RGBA), got "
                      f"{len(values)}")
        return clamp_color(values)

    # -- the calls

    def replay(self) -> None:
        r = self.reader
        name = self.name
        if name in ("glEnable", "glDisable"):
            self._enable(name == "glEnable")
            return
        r.calls += 1
        if name == "glCombinerInputNV":
            stage = self.stage(0)
            portion = self.enum(1, {RGB: 0x1907, ALPHA: 0x1906}, "GL_RGB or GL_ALPHA")
            variable = self.enum(2, {v: _VARIABLE_VALUES[v] for v in GENERAL_VARIABLES},
                                 "GL_VARIABLE_A_NV..GL_VARIABLE_D_NV")
            inp = CombinerInput(self.enum(3, _REGISTER_VALUES, "a combiner register"),
                                self.enum(4, _MAPPING_VALUES, "an input mapping"),
                                self.enum(5, _COMPONENT_VALUES, "GL_RGB, GL_ALPHA or GL_BLUE"))
            self.guard(lambda: check_input(stage, portion, variable, inp, r.profile))
            part = r.stages[stage].portion(portion)
            inputs = list(part.inputs)
            inputs[GENERAL_VARIABLES.index(variable)] = inp
            self._set(stage, portion, replace(part, inputs=tuple(inputs)))
        elif name == "glCombinerOutputNV":
            stage = self.stage(0)
            portion = self.enum(1, {RGB: 0x1907, ALPHA: 0x1906}, "GL_RGB or GL_ALPHA")
            regs = [self.enum(i, _REGISTER_VALUES, "a combiner register") for i in (2, 3, 4)]
            out = CombinerOutput(*regs, self.enum(5, _SCALE_VALUES, "an output scale"),
                                 self.enum(6, _BIAS_VALUES, "an output bias"),
                                 self.flag(7), self.flag(8), self.flag(9))
            self.guard(lambda: check_output(stage, portion, out, r.profile))
            self._set(stage, portion, replace(r.stages[stage].portion(portion), output=out))
        elif name == "glFinalCombinerInputNV":
            variable = self.enum(0, {v: _VARIABLE_VALUES[v] for v in FINAL_VARIABLES},
                                 "GL_VARIABLE_A_NV..GL_VARIABLE_G_NV")
            inp = CombinerInput(self.enum(1, _REGISTER_VALUES, "a combiner register"),
                                self.enum(2, _MAPPING_VALUES, "an input mapping"),
                                self.enum(3, _COMPONENT_VALUES, "GL_RGB, GL_ALPHA or GL_BLUE"))
            self.guard(lambda: check_final_input(variable, inp, r.profile))
            r.final[FINAL_VARIABLES.index(variable)] = inp
        elif name == "glCombinerStageParameterfvNV":
            self.guard(lambda: _require_combiners2(r.profile, name))
            stage = self.stage(0)
            index = {0x852A: 0, 0x852B: 1}.get(self.value(1))  # type: ignore[call-overload]
            if index is None:
                self.fail(f"{self._param(1)} must be GL_CONSTANT_COLOR0_NV or "
                          "GL_CONSTANT_COLOR1_NV")
            constants = list(r.stages[stage].constants)
            constants[index] = self.color(2, integer=False)
            r.stages[stage] = replace(r.stages[stage], constants=tuple(constants))
        else:
            self._parameter()

    def _set(self, stage: int, portion: Component, part: PortionState) -> None:
        r = self.reader
        key = "rgb" if portion is RGB else "alpha"
        r.stages[stage] = replace(r.stages[stage], **{key: part})
        r.touched.add(stage)

    def _enable(self, on: bool) -> None:
        r = self.reader
        try:
            cap = evaluate_tokens(self.args[0], r.lookup)
        except Unknown:
            cap = None  # glEnable(GL_BLEND) and the like
        except EvalError as exc:
            self.fail(f"{self._param(0)} {self._text(0)!r}: {exc.message}",
                      exc.token or self.args[0][0])
        if cap == REGISTER_COMBINERS:
            r.calls += 1
        elif cap == PER_STAGE_CONSTANTS:
            if on:
                self.guard(lambda: _require_combiners2(r.profile, "GL_PER_STAGE_CONSTANTS_NV"))
            r.per_stage = on
            r.calls += 1
        elif cap == COLOR_SUM_CLAMP:
            self.fail("GL_COLOR_SUM_CLAMP_NV is not a glEnable capability (GL raises "
                      "GL_INVALID_ENUM and changes nothing); set it with "
                      "glCombinerParameteriNV(GL_COLOR_SUM_CLAMP_NV, GL_TRUE)")
        else:
            r.ignored.append(Statement(f"{self.name}({self._text(0)})", self.line))

    def _parameter(self) -> None:
        r = self.reader
        name = self.name
        pname = self.value(0)
        vector = name.endswith("vNV")
        if pname in (0x852A, 0x852B):
            if not vector:
                self.fail("a constant colour is set with glCombinerParameterfvNV (4 values)")
            r.colors[0 if pname == 0x852A else 1] = self.color(1, name.endswith("ivNV"))
            return
        if pname not in (NUM_GENERAL_COMBINERS, COLOR_SUM_CLAMP):
            self.fail(f"{self._param(0)} must be GL_NUM_GENERAL_COMBINERS_NV, "
                      "GL_COLOR_SUM_CLAMP_NV or GL_CONSTANT_COLORi_NV")
        if vector:
            values = self.vector(1, integer=False)
            if len(values) < 1:
                self.fail("params holds no value")
            value: float = values[0]
        else:
            value = self.value(1)
        if pname == NUM_GENERAL_COMBINERS:
            if value != int(value) or not 1 <= value <= r.profile.general_combiners:
                self.fail(f"GL_NUM_GENERAL_COMBINERS_NV = {clip(repr(value), 30)}: "
                          f"{r.profile.name} allows 1..{r.profile.general_combiners} "
                          "(GL_INVALID_VALUE)")
            r.num_stages = int(value)
        else:
            r.clamp = bool(value)


class _CombinerReplay(Replay):
    """The C front end with the combiner calls, on the GL state they change."""

    names = GL_NAMES
    name_of = _NAME_OF
    call_names = CALLS
    signatures = SIGNATURES
    call_type = _CombinerCall

    def __init__(self, text: str, constants: Mapping[str, tuple[float, ...]],
                 variables: Mapping[str, float], aliases: Mapping[str, str],
                 state: GLState) -> None:
        super().__init__(text, constants, variables, aliases)
        self.profile = state.profile
        self.stages = list(state.stages)
        self.final = list(state.final_inputs)
        self.num_stages = state.num_stages
        self.clamp = state.color_sum_clamp
        self.colors = list(state.constant_colors)
        self.per_stage = state.per_stage_constants
        self.touched: set[int] = set()

    def changes_state(self, k: int) -> bool:
        """glEnable/glDisable change it only for the combiners' capabilities (or a name
        that may be one)."""
        toks = self.tokens
        if not toks[k].text.endswith(("glEnable", "glDisable")):
            return True
        arg = toks[k + 2].text if k + 2 < len(toks) else ""
        return arg in ("GL_PER_STAGE_CONSTANTS_NV", "GL_COLOR_SUM_CLAMP_NV") or \
            not arg.startswith("GL_")


@dataclass(frozen=True)
class ParsedC:
    """What :func:`read_c` found: the configuration, the statements it skipped, the state."""

    config: CombinerConfig
    ignored: Sequence[Statement]  # in order (a StatementLog: long runs written out lazily)
    calls: int  # combiner calls replayed
    state: GLState  # the whole GL state the calls left (for parse_c(…, state=…))

    def ignored_lines(self, limit: int = 8) -> str:
        """The skipped statements' lines for a note: "4, 9, 12 and 120 more" (bounded)."""
        lines = [str(s.line) for s in self.ignored[:limit]]
        more = len(self.ignored) - len(lines)
        return ", ".join(lines) + (f" and {more} more" if more > 0 else "")


def _check_state(state: object, profile: HardwareProfile | None) -> GLState:
    if state is None:
        return initial_state(profile or GEFORCE3)
    if isinstance(state, ParsedC):
        state = state.state
    if isinstance(state, CombinerConfig):
        state = state_of(state)
    if not isinstance(state, GLState):
        raise CArgumentTypeError("state must be a CombinerConfig, a ParsedC or a GLState, not "
                                 f"{type(state).__name__}")
    if profile is not None and profile != state.profile:
        raise CArgumentError(f"state is for {state.profile.name}, profile is {profile.name}; "
                             "retarget the configuration first")
    return state


def read_c(text: str, constants: Mapping[str, Sequence[float]] | None = None, *,
           profile: HardwareProfile | None = None, state: object = None,
           aliases: Mapping[str, str] | None = None,
           variables: Mapping[str, float] | None = None) -> ParsedC:
    """Replay the register-combiner calls in C ``text``; see :func:`parse_c`."""
    reader, start = replay_reader(_CombinerReplay, text, constants, profile=profile,
                                  state=state, aliases=aliases, variables=variables)
    reader.run()
    return finish(reader, start)


def replay_reader(kind: type[_CombinerReplay], text: str,
                  constants: Mapping[str, Sequence[float]] | None, *,
                  profile: HardwareProfile | None, state: object,
                  aliases: Mapping[str, str] | None, variables: Mapping[str, float] | None,
                  ) -> tuple[_CombinerReplay, GLState]:
    """A replay of ``kind`` (this table or one extending it) on the checked arguments."""
    if not isinstance(text, str):
        raise CArgumentTypeError(f"text must be a str, not {type(text).__name__}")
    start = _check_state(state, profile)
    reader = kind(text, check_constants(constants), check_variables(variables),
                  check_aliases(aliases, kind.call_names), start)
    return reader, start


def finish(reader: _CombinerReplay, start: GLState) -> ParsedC:
    """The combiner state a run replay left, checked as GL would draw with it."""
    end = GLState(reader.profile, tuple(reader.stages), tuple(reader.final),
                  reader.num_stages, reader.clamp, tuple(reader.colors),  # type: ignore[arg-type]
                  reader.per_stage)
    beyond = sorted(s for s in reader.touched if s >= end.num_stages)
    if beyond:
        initial = " (GL's initial value)" if end.num_stages == start.num_stages == 1 else ""
        raise CSourceError(
            f"after the last call (line {reader.last_line}): general combiner stage "
            f"{beyond[-1]} is configured but GL_NUM_GENERAL_COMBINERS_NV is "
            f"{end.num_stages}{initial}, so GL would skip it; set "
            f"glCombinerParameteriNV(GL_NUM_GENERAL_COMBINERS_NV, {beyond[-1] + 1})")
    try:
        config = config_of(end)
    except CombinerError as exc:
        raise CSourceError(f"after the last call (line {reader.last_line}): {exc}") from None
    return ParsedC(config, reader.ignored, reader.calls, end)


def parse_c(text: str, constants: Mapping[str, Sequence[float]] | None = None, *,
            profile: HardwareProfile | None = None, state: object = None,
            aliases: Mapping[str, str] | None = None,
            variables: Mapping[str, float] | None = None) -> CombinerConfig:
    """The register-combiner configuration that the C calls in ``text`` set up.

    The calls run on GL's initial state (:func:`initial_state`, the specifications'
    tables) or on ``state`` — a configuration, or ``read_c(…).state`` for the exact GL
    state — as engines set combiners up in several functions. ``constants`` gives the
    RGBA values of colour arrays passed by name (``glCombinerParameterfvNV(
    GL_CONSTANT_COLOR0_NV, lightColor)``); arrays initialised in the text are read too.
    ``variables`` gives values of names used in arguments, ``#if`` and ``if``
    conditions (``{"specularPower": 10}``); ``aliases`` maps wrapper names to the call
    they make (``{"rc::parameter": "glCombinerParameterfvNV"}``). ``profile`` defaults
    to the state's, else the GeForce3. Statements that are not combiner calls are
    skipped (:func:`read_c` lists them). ``parse_c(c_source(cfg), profile=cfg.profile)
    == cfg``. Raises :class:`CSourceError` naming the line.
    """
    return read_c(text, constants, profile=profile, state=state, aliases=aliases,
                  variables=variables).config


def evaluate_expression(text: str, variables: Mapping[str, float] | None = None) -> int | float:
    """A constant C expression over numbers and GL names (see :func:`evaluate_tokens`);
    raises :class:`CSourceError` with line and column."""
    names = dict(variables or {})
    tokens = Preprocessor(text, names, GL_NAMES).tokens()
    try:
        return evaluate_tokens(tokens, lambda name: names.get(name, GL_NAMES.get(name)))
    except Unknown as exc:
        raise CSourceError(where(exc.token, f"{exc.name!r} has no value")) from None
    except EvalError as exc:
        raise CSourceError(where(exc.token, exc.message)) from None
