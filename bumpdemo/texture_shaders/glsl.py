"""Texture shaders compiled to GLSL 330: the four stages in front of the combiner shader.

Each stage's code computes the unit's RGBA result (``ts_rgba<i>``), which replaces the
texture fetch the register-combiner GLSL reads as TEXTURE<i>; CULL_FRAGMENT discards and
DOT_PRODUCT_DEPTH_REPLACE writes ``gl_FragDepth``. Same rules as the NumPy twin (the
stage views of :func:`describe`); the sampler layout is :func:`sampler_layout`.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass, replace

from ..combiners.registers import EXPAND_NORMAL
from .consistency import check
from .pipeline import Pipeline
from .results import ResultType
from .state import Operation, TextureShaderState
from .texture import Texture

_TARGETS = {
    "1d": ("TEXTURE_1D",), "3d": ("TEXTURE_3D", "DOT_PRODUCT_TEXTURE_3D"),
    "rect": ("TEXTURE_RECTANGLE", "OFFSET_TEXTURE_RECTANGLE", "OFFSET_TEXTURE_RECTANGLE_SCALE",
             "DOT_PRODUCT_TEXTURE_RECTANGLE"),
    "cube": ("TEXTURE_CUBE_MAP", "DOT_PRODUCT_TEXTURE_CUBE_MAP", "DOT_PRODUCT_DIFFUSE_CUBE_MAP",
             "DOT_PRODUCT_REFLECT_CUBE_MAP", "DOT_PRODUCT_CONST_EYE_REFLECT_CUBE_MAP"),
    "2d": ("TEXTURE_2D", "OFFSET_TEXTURE_2D", "OFFSET_TEXTURE_2D_SCALE", "DEPENDENT_AR_TEXTURE_2D",
           "DEPENDENT_GB_TEXTURE_2D", "DOT_PRODUCT_TEXTURE_2D"),
}
_TARGET_OF = {op: target for target, ops in _TARGETS.items() for op in ops}
_NO_PREVIOUS = ("NONE", "TEXTURE_1D", "TEXTURE_2D", "TEXTURE_RECTANGLE", "TEXTURE_3D",
                "TEXTURE_CUBE_MAP", "PASS_THROUGH", "CULL_FRAGMENT")


def fetch_target(op: str) -> str | None:
    """The target an operation fetches from ("1d", "2d", "rect", "3d", "cube"), or None."""
    return _TARGET_OF.get(op)


@dataclass(frozen=True)
class StageView:
    """One stage as the generator needs it: its operation as consistency leaves it, the
    bound texture and the kind of shader result later stages read."""

    unit: int
    op: str  # Operation name
    reason: str | None  # why the stage is inconsistent (it then runs as NONE)
    previous: int | None  # PREVIOUS_TEXTURE_INPUT of an operation that reads one
    texture: Texture | None
    result_kind: str  # "rgba", "hilo", "offset", "float" or "invalid"
    result_signed: bool  # any component of the result signed
    expand_normal: bool  # RGBA_UNSIGNED_DOT_PRODUCT_MAPPING is EXPAND_NORMAL
    cull_modes: tuple[str, ...]
    offset_matrix: tuple[float, float, float, float]  # a1, a2, a3, a4
    offset_scale: float
    offset_bias: float
    const_eye: tuple[float, float, float]

    @property
    def wraps(self) -> tuple[str, str, str]:
        """The wrap modes, GL_CLAMP with LINEAR filtering as "CLAMP_LINEAR"."""
        tex = self.texture
        assert tex is not None
        linear = "_LINEAR" if tex.mag_filter.linear_within_level else ""
        return tuple(w.name + (linear if w.name == "CLAMP" else "")  # type: ignore[return-value]
                     for w in (tex.wrap_s, tex.wrap_t, tex.wrap_r))


def effective_state(pipeline: Pipeline) -> TextureShaderState:
    """The state the GLSL runs: with the enable off, each unit with a texture bound samples
    it as conventional texturing of its target (as the twin does), i.e. that target's
    TEXTURE_* operation."""
    state = pipeline.texture_shaders
    if state.enabled:
        return state
    ops = [Operation[t.target.name] if isinstance(t, Texture) else Operation.NONE
           for t in pipeline.textures]
    return TextureShaderState(True, tuple(replace(s, operation=op)
                                          for s, op in zip(state.stages, ops, strict=True)))


def describe(pipeline: Pipeline) -> tuple[StageView, ...]:
    """Each stage of ``pipeline`` (every binding a :class:`Texture` or None), consistency
    applied by the twin's rules (:func:`~.consistency.check`): an inconsistent stage is
    NONE, with its reason."""
    state = effective_state(pipeline)
    textures = tuple(t if isinstance(t, Texture) else None for t in pipeline.textures)
    if any(isinstance(t, str) for t in pipeline.textures):
        raise ValueError("resolve the pipeline's map names to Textures before compiling")
    views = []
    for report, stage, tex in zip(check(state, textures), state.stages, textures, strict=True):
        op = stage.operation.name
        kind = report.result
        (a1, a2), (a3, a4) = stage.offset_texture_matrix
        views.append(StageView(
            report.unit, op, report.reason,
            None if op in _NO_PREVIOUS else stage.previous_texture_input, tex,
            _KINDS[kind.type], kind.any_signed,
            stage.rgba_unsigned_dot_product_mapping is EXPAND_NORMAL,
            tuple(m.name for m in stage.cull_modes), (a1, a2, a3, a4),
            stage.offset_texture_scale, stage.offset_texture_bias, stage.const_eye))
    return tuple(views)


_KINDS = {ResultType.RGBA: "rgba", ResultType.HILO: "hilo", ResultType.OFFSET: "offset",
          ResultType.FLOAT: "float", ResultType.INVALID: "invalid"}


_RGBA_FROM_STORED = {
    "ALPHA": "vec4(1.0, 1.0, 1.0, {x}.r)",
    "LUMINANCE": "vec4({x}.rrr, 1.0)",
    "INTENSITY": "{x}.rrrr",
    "LUMINANCE_ALPHA": "vec4({x}.rrr, {x}.g)",
    "RGB": "vec4({x}.rgb, 1.0)",
    "RGBA": "{x}",
    "HILO": "vec4(0.0)",
    "DSDT": "vec4(0.0)",
    "DSDT_MAG": "vec4(0.0)",
    "DSDT_MAG_INTENSITY": "{x}.aaaa",
}
"""Texture unit RGBA result from the stored components (table 3.E; HILO and texture
offset groups give (0,0,0,0), table 3.D; DSDT_MAG_INTENSITY reads as INTENSITY = VIB)."""

_RESULT_FROM_STORED = {
    **{base: code for base, code in _RGBA_FROM_STORED.items()
       if base not in ("HILO", "DSDT", "DSDT_MAG", "DSDT_MAG_INTENSITY")},
    "HILO": "vec4({x}.rg, 0.0, 0.0)",
    "DSDT": "vec4({x}.rg, 0.0, 0.0)",
    "DSDT_MAG": "vec4({x}.rgb, 0.0)",
    "DSDT_MAG_INTENSITY": "{x}",
}
"""Shader stage result (what later stages read): RGBA as table 3.E, HILO as (hi, lo),
texture offset groups as (ds, dt, mag, vib)."""

_SAMPLERS = {"1d": "sampler2D", "2d": "sampler2D", "rect": "sampler2D", "3d": "sampler3D",
             "cube": "samplerCube"}
"""GLSL sampler of each target: 1D textures are one-row 2-D textures read at t = ½ and
rectangles 2-D textures read at (s/w, t/h) (moderngl has neither target)."""


@dataclass(frozen=True)
class SamplerInfo:
    """Unit ``unit``'s sampler ``u_ts<unit>``: the target it reads and its GLSL type."""

    unit: int
    target: str  # "1d", "2d", "rect", "3d", "cube"
    glsl_type: str


def sampler_layout(pipeline: Pipeline) -> tuple[SamplerInfo, ...]:
    """The samplers (``u_ts<unit>``) the compiled code declares, one per fetching unit."""
    return tuple(SamplerInfo(v.unit, t, _SAMPLERS[t]) for v in describe(pipeline)
                 if not v.reason and (t := fetch_target(v.op)) is not None)


# ----------------------------------------------------------------------- emitters


def _fold(axis_code: str, wrap: str, size: str | None) -> str:
    """Coordinate ``axis_code``, clamped to [0, 1] (a rectangle's [0, size]) for GL_CLAMP,
    which core GL lacks, with LINEAR filtering: the sampler then clamps to the border
    (:mod:`bumpdemo.gl.ts_textures`), so that filtering at the edge mixes edge and border
    texels as GL_CLAMP does (NEAREST GL_CLAMP is CLAMP_TO_EDGE)."""
    if wrap == "CLAMP_LINEAR":
        return f"clamp({axis_code}, 0.0, {size or '1.0'})"
    return axis_code


def _fetch(view: StageView, coords: Sequence[str]) -> str:
    """GLSL reading unit ``view.unit``'s texture at the given per-axis coordinates."""
    target, u = fetch_target(view.op), view.unit
    tex = view.texture
    assert tex is not None and target is not None
    wraps = view.wraps
    if target == "cube":
        return f"textureLod(u_ts{u}, vec3({', '.join(coords)}), 0.0)"
    if target == "rect":
        size = f"u_ts_size{u}"
        s = _fold(coords[0], wraps[0], f"{size}.x")
        t = _fold(coords[1], wraps[1], f"{size}.y")
        return f"textureLod(u_ts{u}, vec2({s}, {t}) / {size}, 0.0)"
    if target == "1d":
        return f"textureLod(u_ts{u}, vec2({_fold(coords[0], wraps[0], None)}, 0.5), 0.0)"
    n = 2 if target == "2d" else 3
    folded = ", ".join(_fold(c, w, None) for c, w in zip(coords[:n], wraps[:n], strict=True))
    return f"textureLod(u_ts{u}, vec{n}({folded}), 0.0)"


def _dot(view: StageView, prev: StageView) -> str:
    """The stage's dot product of (s, t, r) with the previous texture input (3.8.13.1.14)."""
    i, p = view.unit, prev.unit
    kind, signed = prev.result_kind, prev.result_signed
    if kind == "hilo" and not signed:
        return f"dot(tc{i}.xyz, vec3(ts_res{p}.xy, 1.0))"
    if kind == "hilo":
        return (f"dot(tc{i}.xyz, vec3(ts_res{p}.xy, sqrt(max(0.0, 1.0 - ts_res{p}.x * "
                f"ts_res{p}.x - ts_res{p}.y * ts_res{p}.y))))")
    if not signed and view.expand_normal:  # (mixed signedness is inconsistent)
        return f"dot(tc{i}.xyz, 2.0 * ts_res{p}.rgb - 1.0)"
    return f"dot(tc{i}.xyz, ts_res{p}.rgb)"


def _texel_lines(view: StageView, coords: Sequence[str], note: str) -> list[str]:
    i, tex = view.unit, view.texture
    assert tex is not None
    base, texel = tex.internal_format.base.name, f"ts_texel{i}"
    return [f"    vec4 {texel} = {_fetch(view, coords)};  // {note}",
            f"    ts_res{i} = {_RESULT_FROM_STORED[base].format(x=texel)};",
            f"    ts_rgba{i} = {_RGBA_FROM_STORED[base].format(x=texel)};"]


def _stage_lines(views: Sequence[StageView], i: int) -> list[str]:
    view = views[i]
    op = view.op
    head = f"    // ---- texture shader stage {i}: {op}"
    if view.reason:
        return [f"{head} is inconsistent ({view.reason}): NONE, (0,0,0,0)"]
    lines = [head]
    prev = views[view.previous] if view.previous is not None else None
    if op == "NONE":
        lines[0] += ": (0,0,0,0)"
        return lines
    if op in ("TEXTURE_1D", "TEXTURE_2D", "TEXTURE_RECTANGLE", "TEXTURE_3D"):
        n = {"TEXTURE_1D": 1, "TEXTURE_3D": 3}.get(op, 2)
        coords = [f"tc{i}.{c} / tc{i}.w" for c in "xyz"[:n]]
        return lines + _texel_lines(view, coords, "projective: (s, t, r) / q")
    if op == "TEXTURE_CUBE_MAP":
        return lines + _texel_lines(view, [f"tc{i}.{c}" for c in "xyz"], "(s, t, r)")
    if op == "PASS_THROUGH":
        return lines + [f"    ts_res{i} = clamp(tc{i}, 0.0, 1.0);", f"    ts_rgba{i} = ts_res{i};"]
    if op == "CULL_FRAGMENT":
        fails = [f"tc{i}.{c} {'>=' if mode == 'LESS' else '<'} 0.0"
                 for c, mode in zip("xyzw", view.cull_modes, strict=True)]
        modes = ", ".join(view.cull_modes)
        return lines + [f"    if ({' || '.join(fails)}) discard;  // cull modes {modes}"]
    assert prev is not None
    p = prev.unit
    if op.startswith("OFFSET_TEXTURE"):
        a1, a2, a3, a4 = (_float(x) for x in view.offset_matrix)
        lines.append(f"    vec2 ts_st{i} = tc{i}.xy + mat2({a1}, {a2}, {a3}, {a4}) * "
                     f"ts_res{p}.xy;  // (s, t) + M (ds, dt) of unit {p}")
        lines += _texel_lines(view, [f"ts_st{i}.x", f"ts_st{i}.y"], "no division by q")
        if op.endswith("_SCALE"):
            lines.append(f"    float ts_scale{i} = clamp({_float(view.offset_bias)} + "
                         f"{_float(view.offset_scale)} * ts_res{p}.z, 0.0, 1.0);  // bias + "
                         "scale * MAG")
            lines.append(f"    ts_rgba{i} = vec4(clamp(ts_scale{i} * ts_rgba{i}.rgb, 0.0, 1.0),"
                         f" ts_rgba{i}.a);")
        return lines
    if op in ("DEPENDENT_AR_TEXTURE_2D", "DEPENDENT_GB_TEXTURE_2D"):
        pair = "ar" if op == "DEPENDENT_AR_TEXTURE_2D" else "gb"
        return lines + _texel_lines(view, [f"ts_res{p}.{pair[0]}", f"ts_res{p}.{pair[1]}"],
                                    f"({pair[0].upper()}, {pair[1].upper()}) of unit {p}")
    lines.append(f"    ts_dot{i} = {_dot(view, prev)};  // (s, t, r) . unit {p}")
    if op in ("DOT_PRODUCT", "DOT_PRODUCT_DIFFUSE_CUBE_MAP"):
        return lines  # (the diffuse stage fetches after the next stage's dot product)
    if op == "DOT_PRODUCT_DEPTH_REPLACE":
        return lines + [f"    ts_depth = ts_dot{i - 1} / ts_dot{i};",
                        "    if (!(ts_depth >= 0.0 && ts_depth <= 1.0)) discard;  // outside "
                        "the depth range", "    gl_FragDepth = ts_depth;"]
    if op in ("DOT_PRODUCT_TEXTURE_2D", "DOT_PRODUCT_TEXTURE_RECTANGLE"):
        return lines + _texel_lines(view, [f"ts_dot{i - 1}", f"ts_dot{i}"], "(dotP, dotC)")
    if op in ("DOT_PRODUCT_TEXTURE_3D", "DOT_PRODUCT_TEXTURE_CUBE_MAP"):
        return lines + _texel_lines(view, [f"ts_dot{i - 2}", f"ts_dot{i - 1}", f"ts_dot{i}"],
                                    "(dotPP, dotP, dotC)")
    # the reflect operations
    before = views[i - 1]
    if before.op == "DOT_PRODUCT_DIFFUSE_CUBE_MAP" and not before.reason:
        lines += [f"    // stage {i - 1}'s diffuse lookup, now that dotN is known"]
        lines += _texel_lines(before, [f"ts_dot{i - 2}", f"ts_dot{i - 1}", f"ts_dot{i}"],
                              "(dotP, dotC, dotN)")
    lines.append(f"    vec3 ts_n{i} = vec3(ts_dot{i - 2}, ts_dot{i - 1}, ts_dot{i});")
    if op == "DOT_PRODUCT_REFLECT_CUBE_MAP":
        lines.append(f"    vec3 ts_e{i} = vec3(tc{i - 2}.w, tc{i - 1}.w, tc{i}.w);  // eye from q")
    else:
        ex, ey, ez = (_float(x) for x in view.const_eye)
        lines.append(f"    vec3 ts_e{i} = vec3({ex}, {ey}, {ez});  // CONST_EYE_NV")
    lines.append(f"    vec3 ts_r{i} = 2.0 * dot(ts_n{i}, ts_e{i}) / dot(ts_n{i}, ts_n{i}) * "
                 f"ts_n{i} - ts_e{i};")
    return lines + _texel_lines(view, [f"ts_r{i}.x", f"ts_r{i}.y", f"ts_r{i}.z"], "R")


def _float(x: float) -> str:
    text = repr(float(x))
    return text if "e" in text or "." in text or "n" in text else text + ".0"


@dataclass(frozen=True)
class TextureShaderCode:
    """The pieces of the texture-shader GLSL: declarations (samplers, rectangle sizes,
    helpers) and the body that sets ``ts_rgba0..3`` from ``tc0..3``."""

    declarations: str
    body: str
    samplers: tuple[SamplerInfo, ...]
    replaces_depth: bool


def texture_shader_code(pipeline: Pipeline) -> TextureShaderCode:
    """The texture shaders of ``pipeline`` as GLSL pieces (texture coordinates in ``tc<i>``)."""
    views = describe(pipeline)
    samplers = sampler_layout(pipeline)
    decls = [f"uniform {s.glsl_type} u_ts{s.unit};" for s in samplers]
    decls += [f"uniform vec2 u_ts_size{s.unit};" for s in samplers if s.target == "rect"]
    body = ["    // ==== NV_texture_shader stages (bumpdemo.texture_shaders.glsl) ===="]
    body += [f"    vec4 ts_rgba{v.unit} = vec4(0.0); vec4 ts_res{v.unit} = vec4(0.0); "
             f"float ts_dot{v.unit} = 0.0;" for v in views]
    depth = any(v.op == "DOT_PRODUCT_DEPTH_REPLACE" and not v.reason for v in views)
    if depth:
        body.append("    float ts_depth = gl_FragCoord.z;")
    for i in range(len(views)):
        body += _stage_lines(views, i)
    return TextureShaderCode("\n".join(decls), "\n".join(body), samplers, depth)


# -------------------------------------------------- the combiner shader, fed by stages

_TEXTURE_FETCH = re.compile(r"texture\(u_texture(\d), v_texcoord\d\.\w+\)")
_DECLARATION = re.compile(r"^(uniform sampler\w+ u_texture\d|in vec4 v_texcoord\d);$")


def compile_pipeline_glsl(pipeline: Pipeline, combiner_glsl: str, *,
                          coordinates: str = "varyings", debug_outputs: str | None = None
                          ) -> str:
    """``combiner_glsl`` (:func:`bumpdemo.combiners.compile_glsl` of the pipeline's setup,
    every read unit as ``"2d"``) with each TEXTURE<i> fetch replaced by the texture shader
    stages' ``ts_rgba<i>``.

    ``coordinates="varyings"`` reads unit i's (s, t, r, q) from ``in vec4 v_texcoord<i>``;
    ``"texture"`` from ``uniform sampler2D u_coords<i>`` at the fragment's pixel (exact
    inputs for the agreement tests). For the agreement checks, ``debug_outputs="units"``
    adds ``layout(location = 1..4) out vec4 unit_rgba0..3``, ``location = 5`` ``(depth, 1,
    0, 1)`` and ``location = 6`` the four dot products; ``"coords"`` adds ``location =
    1..4`` ``unit_coords0..3``, each unit's (s, t, r, q) as the fragment received it, and
    5, 6 the primary and secondary colours (1 and 0 where the combiners read none).
    """
    code = texture_shader_code(pipeline)
    units = range(4)
    head: list[str] = []
    body: list[str] = []
    for line in combiner_glsl.splitlines():
        if _DECLARATION.match(line):
            continue
        if line == "out vec4 frag_color;":
            head.append("layout(location = 0) out vec4 frag_color;")
            if debug_outputs == "units":
                head += [f"layout(location = {u + 1}) out vec4 unit_rgba{u};" for u in units]
                head.append("layout(location = 5) out vec4 unit_depth;")
                head.append("layout(location = 6) out vec4 unit_dots;")
            elif debug_outputs == "coords":
                head += [f"layout(location = {u + 1}) out vec4 unit_coords{u};" for u in units]
                head += ["layout(location = 5) out vec4 unit_primary;",
                         "layout(location = 6) out vec4 unit_secondary;"]
            if coordinates == "varyings":
                head += [f"in vec4 v_texcoord{u};" for u in units]
            else:
                head += [f"uniform sampler2D u_coords{u};" for u in units]
            head.append(code.declarations)
            continue
        if line == "void main() {":
            body.append(line)
            for u in units:
                source = (f"v_texcoord{u}" if coordinates == "varyings" else
                          f"texelFetch(u_coords{u}, ivec2(gl_FragCoord.xy), 0)")
                body.append(f"    vec4 tc{u} = {source};")
            body.append(code.body)
            if debug_outputs == "coords":
                body += [f"    unit_coords{u} = tc{u};" for u in units]
                for colour, default in (("primary", "1.0"), ("secondary", "0.0")):
                    read = f"in vec4 v_{colour};" in combiner_glsl
                    value = f"v_{colour}" if read else f"vec4({default})"
                    body.append(f"    unit_{colour} = {value};")
            if debug_outputs == "units":
                body += [f"    unit_rgba{u} = ts_rgba{u};" for u in units]
                depth = "ts_depth" if code.replaces_depth else "gl_FragCoord.z"
                body.append(f"    unit_depth = vec4({depth}, 1.0, 0.0, 1.0);")
                body.append("    unit_dots = vec4(ts_dot0, ts_dot1, ts_dot2, ts_dot3);")
            continue
        body_line = _TEXTURE_FETCH.sub(lambda m: f"ts_rgba{m.group(1)}", line)
        (body if body else head).append(body_line)
    return "\n".join(head + body)
