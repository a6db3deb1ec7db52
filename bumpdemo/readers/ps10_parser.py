"""The texture half of nvparse's Direct3D ``ps.1.0`` / ``ps.1.1`` front end
(ps1.0_tokens.l, ps1.0_program.cpp ``set_texture_shaders``): :func:`parse_ps` reads the
texture address instructions into texture-shader state; the arithmetic half is not read.
"""

from __future__ import annotations

import re

from ..combiners.registers import EXPAND_NORMAL
from ..texture_shaders.state import NUM_UNITS, Operation, TextureShaderState
from ..texture_shaders.state import initial_state as initial_ts_state
from .rc10_tokens import shown
from .ts10_parser import MAX_SCRIPT_CHARS, ParsedTS
from .ts_texenv import (
    TSSourceError,
    nvparse_call,
    set_const_eye,
    set_mapping,
    set_operation,
    set_previous,
)

Op = Operation
#: The address instructions and the operation set_texture_shaders gives each.
ADDRESS_OPS: dict[str, Operation | None] = {
    "tex": None,  # the unit's texture target
    "texbem": Op.OFFSET_TEXTURE_2D, "texbeml": Op.OFFSET_TEXTURE_2D_SCALE,
    "texcoord": Op.PASS_THROUGH, "texkill": Op.CULL_FRAGMENT,
    "texm3x2pad": Op.DOT_PRODUCT, "texm3x2tex": Op.DOT_PRODUCT_TEXTURE_2D,
    "texm3x3pad": Op.DOT_PRODUCT, "texm3x3tex": Op.DOT_PRODUCT_TEXTURE_CUBE_MAP,
    "texm3x3spec": Op.DOT_PRODUCT_CONST_EYE_REFLECT_CUBE_MAP,
    "texm3x3vspec": Op.DOT_PRODUCT_REFLECT_CUBE_MAP,
    "texreg2ar": Op.DEPENDENT_AR_TEXTURE_2D, "texreg2gb": Op.DEPENDENT_GB_TEXTURE_2D,
}
#: ps1.0_tokens.l's BLENDOPs: mapped onto register combiners by nvparse, not read here.
ARITHMETIC = ("add", "cnd", "dp3", "lrp", "mad", "mov", "mul", "sub")
TARGETS = {"1d": Op.TEXTURE_1D, "2d": Op.TEXTURE_2D, "3d": Op.TEXTURE_3D,
           "cube": Op.TEXTURE_CUBE_MAP, "rectangle": Op.TEXTURE_RECTANGLE}
_ARITHMETIC = re.compile(r"\+?\s*(?:" + "|".join(ARITHMETIC) + r")(?:_x2|_x4|_d2)?(?:_sat)?$")
_REG = re.compile(r"(?:1\s*)?-?\s*([rctv])([0-7])(\.a|\.w|\.rgb|\.xyz|_bias|_bx2)?$")
_HEADER = re.compile(r"[Pp]s\.1\.[01]$")


def _lines(text: str) -> list[tuple[int, str]]:
    out = []
    for number, line in enumerate(text.split("\n"), start=1):
        code = re.split(r";|//", line, maxsplit=1)[0].strip()
        if code:
            out.append((number, code))
    return out


def is_ps(text: str) -> bool:
    """Whether ``text`` is a ps.1.0 / ps.1.1 pixel shader (its first code line)."""
    lines = _lines(text[:4096].removeprefix("\ufeff"))
    return bool(lines) and _HEADER.match(lines[0][1]) is not None


def parse_ps(text: str, state: TextureShaderState | None = None,
             targets: dict[int, str] | None = None) -> ParsedTS:
    """The texture-shader state nvparse's ps.1.x front end sets: every unit NONE, then
    unit i runs the i-th address instruction (``tex``, ``texbem``, … ``texreg2gb``) with
    the previous input the register names. ``tex`` takes the unit's target from
    ``targets`` (``{0: "cube"}``; nvparse's ``nvparse(text, n, unit, target, …)``
    arguments or the enabled target), else TEXTURE_2D. The arithmetic instructions
    (``add`` … ``sub``: register combiners) are not read and listed in ``warnings``,
    with nvparse's own behaviours. Raises :class:`TSSourceError` naming the line.
    """
    if len(text) > MAX_SCRIPT_CHARS:
        raise TSSourceError(f"the shader is {len(text)} characters (limit {MAX_SCRIPT_CHARS})")
    if "\0" in text:
        line = text.count("\n", 0, text.index("\0")) + 1
        raise TSSourceError(f"line {line}: a NUL byte, where nvparse's lexer would stop "
                            "reading; remove it")
    lines = _lines(text.removeprefix("\ufeff"))
    if not lines or not _HEADER.match(lines[0][1]):
        raise TSSourceError("a Direct3D pixel shader starts with ps.1.0 or ps.1.1")
    targets = dict(targets or {})
    for unit, name in targets.items():
        if unit not in range(NUM_UNITS) or name not in TARGETS:
            raise TSSourceError(f"targets: unit {unit!r} = {name!r}; give units 0-3 and one "
                                f"of {', '.join(TARGETS)}")
    ts = state if state is not None else initial_ts_state()
    for unit in range(NUM_UNITS):
        ts = set_operation(ts, unit, Op.NONE)
    warnings: list[str] = []
    constants: dict[str, tuple[float, ...]] = {}
    reg2stage: dict[str, int] = {}
    stage, skipped, instructions = 0, 0, []
    for number, code in lines[1:]:
        word, _, rest = code.partition(" ")
        args = [a.strip() for a in rest.split(",")] if rest.strip() else []
        where = f"line {number}: {word}"
        if word == "def":
            values = args[1:]
            if len(args) != 5 or not re.fullmatch(r"c[0-7]", args[0]):
                raise TSSourceError(f"{where} takes cN, x, y, z, w; got {shown(rest)}")
            try:
                constants[args[0]] = tuple(float(v) for v in values)
            except ValueError:
                raise TSSourceError(f"{where}: {shown(rest)} holds a value that is no "
                                    "number") from None
            continue
        if _ARITHMETIC.match(word):
            skipped += 1
            continue
        if word not in ADDRESS_OPS:
            raise TSSourceError(f"line {number}: unknown instruction {shown(word)}")
        for arg in args:
            if not _REG.match(arg):
                raise TSSourceError(f"{where}: {shown(arg)} is not a register (t0-t3, r0, "
                                    "r1, c0-c7, v0, v1)")
        instructions.append(word)
        if stage >= NUM_UNITS:
            warnings.append(f"{where}: a fifth address instruction; nvparse ignores it")
            continue
        needed = 1 if word in ("tex", "texcoord", "texkill") else \
            3 if word == "texm3x3spec" else 2
        if len(args) != needed:
            warnings.append(f"{where}: takes {needed} registers, got {len(args)} (nvparse "
                            "prints 'incorrect' and goes on)")
        if args:
            reg2stage[args[0]] = stage

        op = ADDRESS_OPS[word]
        if word == "tex":
            op = TARGETS[targets.get(stage, "2d")]
            if stage not in targets:
                warnings.append(f"{where}: the unit's target is TEXTURE_2D (nvparse takes the "
                                "target passed to nvparse or the one enabled; give targets=)")
        if word == "texm3x3spec":
            eye = constants.get("c0")
            if eye is None or len(args) < 3 or args[2] != "c0":
                warnings.append(f"{where}: nvparse sets texm3x3spec only with the eye in c0 "
                                "defined by def; it leaves the unit NONE and the next "
                                "instruction takes the same unit")
                continue
            ts = nvparse_call(ts, stage, where, warnings, set_operation, op)
            ts = nvparse_call(ts, stage, where, warnings, set_const_eye, eye[:3])
        else:
            ts = nvparse_call(ts, stage, where, warnings, set_operation, op)
        if word in ("texbem", "texbeml"):
            extra = ", scale or bias" if word == "texbeml" else ""
            warnings.append(f"{where}: nvparse sets no offset matrix{extra} (Direct3D's bump "
                            "environment state): they keep their values")
        if len(args) >= 2:
            source = args[1]
            if source.endswith("_bx2") and word.startswith("texm3x"):
                source = source[:-4]
                ts = nvparse_call(ts, stage, where, warnings, set_mapping, EXPAND_NORMAL)
            if source not in reg2stage:
                warnings.append(f"{where}: {source} is no earlier texture register; nvparse "
                                "reads unit 0")
            ts = nvparse_call(ts, stage, where, warnings, set_previous,
                       reg2stage.get(source, 0))
        stage += 1
    if skipped:
        warnings.append(f"{skipped} arithmetic instruction(s) ({', '.join(ARITHMETIC)}) not "
                        "read: nvparse maps them onto register combiners, which this reader "
                        "leaves out (read the combiners as RC1.0 or C)")
    warnings.append("nvparse never enables GL_TEXTURE_SHADER_NV: the program around it "
                    "calls glEnable(GL_TEXTURE_SHADER_NV)")
    return ParsedTS(ts, tuple(warnings), tuple(instructions))
