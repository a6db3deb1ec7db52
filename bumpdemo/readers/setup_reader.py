"""Several period texts applied in order, as a program paired them: ``!!TS1.0`` and
``!!RC1.0`` scripts and C blocks (mixing both call tables), each continuing from the GL
state the ones before left. :func:`read_setup` gives the GeForce3 pipeline they set up.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace

from ..combiners.config import CombinerConfig
from ..combiners.error import CombinerError
from ..combiners.profiles import GEFORCE3, HardwareProfile
from ..texture_shaders.pipeline import Pipeline
from ..texture_shaders.state import TextureShaderState
from ..texture_shaders.state import initial_state as initial_ts_state
from .combiner_state import GLState, state_of
from .combiner_state import initial_state as initial_combiner_state
from .ps10_parser import is_ps, parse_ps
from .rc10_parser import parse_rc
from .rc10_scripts import embedded_scripts, is_rc
from .ts10_parser import HEADER as TS_HEADER
from .ts10_parser import is_ts, parse_ts
from .ts_calls import read_pipeline_c


class SetupError(CombinerError):
    """A text of a setup that cannot be read; names the text (and its line)."""


@dataclass(frozen=True)
class SetupRead:
    """:func:`read_setup`'s result: the pipeline, each text's kind ("TS1.0", "RC1.0",
    "C", "TS1.0 in C strings", "RC1.0 in C strings"), nvparse's behaviours met
    (``warnings``) and what the reader did or skipped (``notes``), one line each."""

    pipeline: Pipeline
    kinds: tuple[str, ...]
    warnings: tuple[str, ...]
    notes: tuple[str, ...]


@dataclass
class _Progress:
    combiners: GLState
    config: CombinerConfig | None
    ts: TextureShaderState
    active: int = 0
    ts_script: bool = False  # a TS1.0 script was read
    enable_set: bool = False  # a C block enabled or disabled the texture shaders


def _script(name: str, text: str, kind: str, at: _Progress, profile: HardwareProfile,
            warnings: list[str]) -> None:
    if kind == "TS1.0":
        read = parse_ts(text, at.ts)
        at.ts, at.ts_script = read.state, True
        warnings.extend(f"{name}: {w}" for w in read.warnings)
    else:
        at.config = parse_rc(text, profile=profile)
        at.combiners = state_of(at.config)


def _one(name: str, text: str, at: _Progress, profile: HardwareProfile,
         aliases: Mapping[str, str], variables: Mapping[str, float],
         constants: Mapping[str, Sequence[float]], warnings: list[str],
         notes: list[str]) -> str:
    if is_ps(text):
        read = parse_ps(text, at.ts)
        at.ts, at.ts_script = read.state, True
        warnings.extend(f"{name}: {w}" for w in read.warnings)
        return "ps.1.x"
    kind = "TS1.0" if is_ts(text) else "RC1.0" if is_rc(text) else None
    if kind is not None:
        other = "!!RC1.0" if kind == "TS1.0" else TS_HEADER
        cut = text.find(other)
        if cut < 0:
            _script(name, text, kind, at, profile, warnings)
            return kind
        # One file holding both scripts, as period material files did: each in turn.
        second = "RC1.0" if kind == "TS1.0" else "TS1.0"
        line = text.count("\n", 0, cut) + 1
        _script(name, text[:cut], kind, at, profile, warnings)
        try:
            _script(f"{name} line {line}", text[cut:], second, at, profile, warnings)
        except CombinerError as exc:
            raise SetupError(f"{name}: the {second} script at line {line}: {exc}") from None
        notes.append(f"{name}: read the {kind} script, then the {second} script at line {line}")
        return f"{kind} and {second}"
    parsed = read_pipeline_c(text, constants, profile=profile, state=at.combiners,
                             ts_state=at.ts, active_unit=at.active, aliases=aliases,
                             variables=variables)
    if parsed.calls == 0:
        scripts = [(line, s, "TS1.0") for line, s in embedded_scripts(text, TS_HEADER)]
        scripts += [(line, s, "RC1.0") for line, s in embedded_scripts(text)]
        if not scripts:
            raise SetupError(f"{name}: no texture-shader or register-combiner calls found (a "
                             "script starts with !!TS1.0 or !!RC1.0)")
        for line, script, kind in sorted(scripts):
            try:
                _script(f"{name} line {line}", script, kind, at, profile, warnings)
            except CombinerError as exc:
                raise SetupError(f"{name}: the {kind} string at line {line}: {exc}") from None
            notes.append(f"{name}: read the {kind} script in the string at line {line}")
        kinds = sorted({kind for _, _, kind in scripts})
        return " and ".join(kinds) + " in C strings"
    at.combiners, at.ts, at.active = parsed.combiners.state, parsed.texture_shaders, \
        parsed.active_unit
    at.enable_set |= parsed.enable_set
    if parsed.combiners.calls:
        at.config = parsed.combiners.config
    if parsed.combiners.ignored:
        notes.append(f"{name}: skipped {len(parsed.combiners.ignored)} statement(s) that set "
                     f"no texture-shader or combiner state (line "
                     f"{parsed.combiners.ignored_lines()})")
    return "C"


def read_setup(texts: Sequence[str | tuple[str, str]], *,
               profile: HardwareProfile = GEFORCE3,
               aliases: Mapping[str, str] | None = None,
               variables: Mapping[str, float] | None = None,
               constants: Mapping[str, Sequence[float]] | None = None) -> SetupRead:
    """The pipeline that ``texts`` set up, applied in the order given.

    Each text is ``(name, text)`` (the name prefixes its errors and notes) or a bare
    text. A text is a ``!!TS1.0`` script (:func:`~.ts10_parser.parse_ts`), an ``!!RC1.0``
    script (:func:`~.rc10_parser.parse_rc`: it sets the whole combiner state) or C
    (:func:`~.ts_calls.read_pipeline_c`, continuing from the combiner and texture-shader
    state and the active unit the texts before left; ``aliases``, ``variables`` and
    ``constants`` are its); C holding no call but nvparse
    strings has those strings read. The pipeline's ``combiners`` is None when no text
    set up combiners. nvparse never enables the texture shaders: when a TS1.0 script was
    read and no C block enables or disables them, the reader enables them as the
    program around nvparse did, and says so in ``notes``. Raises :class:`SetupError`.
    """
    if isinstance(texts, (str, bytes)) or not isinstance(texts, Sequence):
        raise TypeError("texts must be a sequence of texts or (name, text) pairs")
    if not texts:
        raise SetupError("no texts given: name at least one !!TS1.0, !!RC1.0 or C file")
    at = _Progress(initial_combiner_state(profile), None, initial_ts_state())
    kinds: list[str] = []
    warnings: list[str] = []
    notes: list[str] = []
    for index, item in enumerate(texts):
        name, text = item if isinstance(item, tuple) else (f"text {index + 1}", item)
        if not isinstance(text, str):
            raise TypeError(f"{name}: the text must be a str, not {type(text).__name__}")
        try:
            kinds.append(_one(name, text, at, profile, dict(aliases or {}),
                              dict(variables or {}), dict(constants or {}), warnings, notes))
        except SetupError:
            raise
        except CombinerError as exc:
            raise SetupError(f"{name}: {exc}") from None
    ts = at.ts
    if at.ts_script and not at.enable_set and not ts.enabled:
        ts = replace(ts, enabled=True)
        notes.append("enabled GL_TEXTURE_SHADER_NV, as the program around nvparse does "
                     "(nvparse never enables it)")
    elif not ts.enabled and any(s.operation.name != "NONE" for s in ts.stages):
        notes.append("texture-shader operations are set but GL_TEXTURE_SHADER_NV is never "
                     "enabled: the units texture as conventional OpenGL (add "
                     "glEnable(GL_TEXTURE_SHADER_NV))")
    return SetupRead(Pipeline(ts, at.config), tuple(kinds), tuple(warnings), tuple(notes))
