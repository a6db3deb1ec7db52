"""The texture-shader GLSL agrees with the NumPy twin on GL (Mesa llvmpipe here).

Every operation and every sized internal format runs at least once, on 16x16 fragments
whose coordinates the shader reads from a float texture (the twin gets the very same
values), then on the torus. Tolerances: 1/255 on 8-bit paths, 1e-3 where a HILO texture
or a dot product is involved; lookups at NEAREST texel edges and cube-face edges (and
LINEAR's half texel along a face border, where GL filters across faces) are not compared.
"""

from __future__ import annotations

import numpy as np
import pytest

from bumpdemo.gl.ts_cases import (
    EIGHT_BIT,
    FORMATS,
    HIGH_PRECISION,
    build_case,
    compare,
    compare_fragments,
    mixing_combiners,
)
from bumpdemo.gl.ts_harness import Harness
from bumpdemo.gl.ts_sources import map_texture
from bumpdemo.readers import parse_rc
from bumpdemo.scene import Scene
from bumpdemo.techniques.combiner_setup import default_coordinates, read_fragments
from bumpdemo.texture_shaders.formats import InternalFormat as F
from bumpdemo.texture_shaders.glsl import compile_pipeline_glsl, texture_shader_code
from bumpdemo.texture_shaders.pipeline import Pipeline
from bumpdemo.texture_shaders.state import Operation as O
from bumpdemo.texture_shaders.state import stages
from bumpdemo.texture_shaders.texture import Filter, Wrap

N, L = Filter.NEAREST, Filter.LINEAR

#: (operation, format, role, filter, wrap): every operation, every sized format as a
#: fetched texture, HILO and texture-offset formats as previous inputs, every wrap mode.
CASES = [
    (O.NONE, F.RGBA8, "fetch", N, Wrap.REPEAT),
    (O.TEXTURE_1D, F.LUMINANCE8, "fetch", L, Wrap.MIRRORED_REPEAT),
    (O.TEXTURE_2D, F.ALPHA8, "fetch", N, Wrap.CLAMP),
    (O.TEXTURE_2D, F.LUMINANCE8_ALPHA8, "fetch", L, Wrap.CLAMP_TO_BORDER),
    (O.TEXTURE_2D, F.INTENSITY8, "fetch", N, Wrap.CLAMP_TO_EDGE),
    (O.TEXTURE_2D, F.SIGNED_RGBA8, "fetch", L, Wrap.REPEAT),
    (O.TEXTURE_2D, F.SIGNED_ALPHA8, "fetch", N, Wrap.REPEAT),
    (O.TEXTURE_2D, F.DSDT8_MAG8_INTENSITY8, "fetch", L, Wrap.REPEAT),
    (O.TEXTURE_RECTANGLE, F.SIGNED_LUMINANCE8, "fetch", N, Wrap.CLAMP),
    (O.TEXTURE_CUBE_MAP, F.SIGNED_INTENSITY8, "fetch", L, Wrap.CLAMP_TO_EDGE),
    (O.TEXTURE_3D, F.SIGNED_LUMINANCE8_ALPHA8, "fetch", L, Wrap.REPEAT),
    (O.PASS_THROUGH, F.RGBA8, "fetch", N, Wrap.REPEAT),
    (O.CULL_FRAGMENT, F.RGBA8, "fetch", N, Wrap.REPEAT),
    (O.OFFSET_TEXTURE_2D, F.DSDT8, "previous", L, Wrap.REPEAT),
    (O.OFFSET_TEXTURE_2D_SCALE, F.DSDT8_MAG8, "previous", N, Wrap.MIRRORED_REPEAT),
    (O.OFFSET_TEXTURE_RECTANGLE, F.SIGNED_RGB8_UNSIGNED_ALPHA8, "fetch", L, Wrap.CLAMP),
    (O.OFFSET_TEXTURE_RECTANGLE_SCALE, F.DSDT8_MAG8_INTENSITY8, "previous", L,
     Wrap.CLAMP_TO_BORDER),
    (O.DEPENDENT_AR_TEXTURE_2D, F.HILO16, "fetch", N, Wrap.REPEAT),
    (O.DEPENDENT_GB_TEXTURE_2D, F.RGBA8, "previous", L, Wrap.CLAMP_TO_EDGE),
    (O.DOT_PRODUCT, F.HILO16, "previous", L, Wrap.REPEAT),
    (O.DOT_PRODUCT_DEPTH_REPLACE, F.SIGNED_HILO16, "previous", L, Wrap.REPEAT),
    (O.DOT_PRODUCT_TEXTURE_2D, F.RGB8, "fetch", L, Wrap.CLAMP_TO_EDGE),
    (O.DOT_PRODUCT_TEXTURE_RECTANGLE, F.SIGNED_HILO16, "fetch", N, Wrap.CLAMP_TO_EDGE),
    (O.DOT_PRODUCT_TEXTURE_3D, F.RGB8, "previous", L, Wrap.REPEAT),
    (O.DOT_PRODUCT_TEXTURE_CUBE_MAP, F.SIGNED_RGB8, "fetch", N, Wrap.CLAMP_TO_EDGE),
    (O.DOT_PRODUCT_DIFFUSE_CUBE_MAP, F.RGBA8, "fetch", L, Wrap.CLAMP_TO_EDGE),
    (O.DOT_PRODUCT_REFLECT_CUBE_MAP, F.SIGNED_RGBA8, "previous", L, Wrap.CLAMP_TO_EDGE),
    (O.DOT_PRODUCT_CONST_EYE_REFLECT_CUBE_MAP, F.RGBA8, "fetch", N, Wrap.CLAMP_TO_EDGE),
]


def test_the_cases_cover_every_operation_format_and_wrap():
    assert {op for op, *_ in CASES} == set(O)
    fetched = {fmt for _, fmt, role, *_ in CASES if role == "fetch"}
    assert set(FORMATS) - fetched <= {F.RGBA8, F.DSDT8, F.DSDT8_MAG8}  # previous inputs
    assert set(FORMATS) <= {fmt for _, fmt, *_ in CASES} | {F.RGBA8}
    assert {wrap for *_, wrap in CASES} == set(Wrap)
    assert {F.HILO16, F.SIGNED_HILO16} <= {f for _, f, role, *_ in CASES if role == "previous"}


@pytest.fixture(scope="module")
def harness(renderer):  # noqa: ANN001, ANN201
    h = Harness(renderer.ctx)
    yield h
    h.release()


@pytest.mark.parametrize(("op", "fmt", "role", "filt", "wrap"), CASES,
                         ids=[f"{c[0].name}-{c[1].name}" for c in CASES])
def test_glsl_agrees_with_the_twin(harness, gl_ctx, op, fmt, role, filt, wrap):
    case = build_case(op, fmt, role, seed=list(O).index(op), filter=filt, wrap=wrap)
    assert case.consistent, "a case must run its operation, not NONE"
    result = compare(harness, case)
    assert result.masked <= 0.4 * 256, result  # most fragments are compared
    assert result.discard_mismatches == 0, result
    expected = HIGH_PRECISION if case.tolerance == HIGH_PRECISION else EIGHT_BIT
    assert result.max_error <= expected, result


def test_cull_and_depth_replace_discard_the_same_fragments(harness, gl_ctx):
    for op in (O.CULL_FRAGMENT, O.DOT_PRODUCT_DEPTH_REPLACE):
        result = compare(harness, build_case(op, F.SIGNED_RGB8, "previous", seed=3))
        assert 10 < result.compared < 250, result  # some fragments go, some stay
        assert result.discard_mismatches == 0


def test_an_inconsistent_stage_is_none_on_gl_too(harness, gl_ctx):
    # OFFSET_TEXTURE_2D reading a plain RGBA8 texture: inconsistent, so NONE (0,0,0,0).
    case = build_case(O.OFFSET_TEXTURE_2D, F.RGBA8, "previous", seed=5)
    assert not case.consistent
    code = texture_shader_code(case.pipeline).body
    assert "stage 1: OFFSET_TEXTURE_2D is inconsistent" in code
    result = compare(harness, case)
    assert result.ok, result
    gl = harness.run(case.pipeline, case.coords)
    assert np.all(gl.units[1] == 0.0)


def test_glsl_text_names_each_stage_and_replaces_the_fetches():
    state = stages(O.TEXTURE_2D, O.DOT_PRODUCT, O.DOT_PRODUCT, O.DOT_PRODUCT_REFLECT_CUBE_MAP)
    scene = Scene()
    pipeline = Pipeline(state, mixing_combiners(), (map_texture("normal-signed", scene), None,
                                                   None, map_texture("cube:env", scene)))
    from bumpdemo.combiners import compile_glsl
    text = compile_pipeline_glsl(pipeline, compile_glsl(mixing_combiners(), ("2d",) * 4))
    assert "texture(u_texture" not in text and "uniform sampler2D u_texture" not in text
    assert "vec3 ts_r3 = 2.0 * dot(ts_n3, ts_e3) / dot(ts_n3, ts_n3) * ts_n3 - ts_e3;" in text
    assert "uniform samplerCube u_ts3;" in text and "uniform sampler2D u_ts0;" in text
    assert "vec4 tex3 = ts_rgba3;" in text


# ------------------------------------------------------------------------- the torus


SETUPS = {
    "bumpy-shiny": (stages(O.TEXTURE_2D, O.DOT_PRODUCT, O.DOT_PRODUCT,
                           O.DOT_PRODUCT_REFLECT_CUBE_MAP),
                    ("normal-signed", None, None, "cube:env")),
    "offset": (stages(O.TEXTURE_2D, O.OFFSET_TEXTURE_2D),
               ("dsdt", "colour", None, None)),
    "diffuse": (stages(O.TEXTURE_2D, O.DOT_PRODUCT, O.DOT_PRODUCT_DIFFUSE_CUBE_MAP,
                       O.DOT_PRODUCT_REFLECT_CUBE_MAP),
                ("normal-signed", None, "cube:diffuse", "cube:env")),
}


@pytest.mark.parametrize("name", list(SETUPS))
def test_glsl_agrees_with_the_twin_on_the_torus(renderer, gl_ctx, name):
    state, maps = SETUPS[name]
    scene = Scene()
    textures = tuple(None if m is None else map_texture(m, scene) for m in maps)
    combiners = mixing_combiners()
    if name == "offset":  # and the per-vertex lighting: the primary colour
        state = state.with_stage(1, offset_texture_matrix=((0.05, 0.0), (0.0, 0.05)))
        combiners = parse_rc("!!RC1.0\nout.rgb = tex1 * col0;\n")
    pipeline = Pipeline(state, combiners, textures)
    gl = read_fragments(renderer.ctx, renderer.resources, pipeline, default_coordinates(state),
                        scene, (96, 96))
    assert gl.texcoords.shape[0] > 0.3 * 96 * 96  # the torus fills a good part of the frame
    result = compare_fragments(name, pipeline, gl, HIGH_PRECISION)
    assert result.masked < 0.2 * gl.texcoords.shape[0], result
    assert result.ok, result
    assert np.abs(gl.units).max() > 0.1  # a real picture, not zeros


def test_without_a_gl_loader_moderngl_sets_what_it_can(renderer, gl_ctx, monkeypatch):
    from bumpdemo.errors import BumpdemoError
    from bumpdemo.gl import ts_textures

    def no_loader(ctx):  # noqa: ANN001, ANN202
        raise LookupError("glTexParameteri")

    monkeypatch.setattr(ts_textures, "_Raw", no_loader)
    harness = Harness(renderer.ctx)
    try:
        for wrap in (Wrap.REPEAT, Wrap.CLAMP_TO_EDGE):
            case = build_case(O.TEXTURE_2D, F.RGBA8, "fetch", seed=2, filter=L, wrap=wrap)
            assert compare(harness, case).ok
        case = build_case(O.TEXTURE_2D, F.RGBA8, "fetch", wrap=Wrap.MIRRORED_REPEAT)
        with pytest.raises(BumpdemoError, match="wrap modes need glTexParameteri"):
            compare(harness, case)
    finally:
        harness.release()
