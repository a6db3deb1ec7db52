"""The GLSL compiler of combiner setups: what it declares, and agreement with NumPy on a GPU.

The GPU side draws one GL_POINT per pixel of a 64×64 float32 target, so that every
pixel gets its own exact varyings (a point has one vertex: nothing is interpolated)
and reads its own texel of NEAREST-filtered float32 data textures at the texel
centre. The same per-pixel register values go through :func:`evaluate`.

Tolerances: float mode agrees to 1e-4 (float32 on the GPU against float64; random
inputs in [−1.5, 1.5] exercise every clamp). GeForce mode quantises both sides the
same way (exact ties are made deterministic in :mod:`bumpdemo.combiners.precision`),
but a value within float32 error of a rounding boundary may still land one step
apart: on 8-bit lattice inputs at most 0.1 % of values may differ, by at most 2/255
(one step, plus one more where a later stage amplifies it); the Dot3 setups, whose
arithmetic on the lattice never comes near a boundary, must agree to 1e-4.
"""

from __future__ import annotations

import re
import zlib

import numpy as np
import pytest

from bumpdemo.combiners import (
    ALPHA,
    BLUE,
    CONSTANT_COLOR0,
    CONSTANT_COLOR1,
    DISCARD,
    E_TIMES_F,
    EXPAND_NORMAL,
    FOG,
    GEFORCE3,
    PRIMARY_COLOR,
    RGB,
    SECONDARY_COLOR,
    SIGNED_IDENTITY,
    SPARE0,
    SPARE0_PLUS_SECONDARY_COLOR,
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
    Bias,
    C,
    CombinerConfig,
    CombinerError,
    CombinerSetup,
    D,
    E,
    F,
    G,
    Mapping,
    Register,
    Scale,
    compile_glsl,
    evaluate,
    gl_calls,
    rc_source,
    uniform_values,
    used_resources,
)
from bumpdemo.readers import parse_c, parse_rc
from tests.helpers import (
    ALL_2D,
    SCALE_BIAS,
    SIZE,
    VERTEX_SHADER,
    observe,
    random_config,
    random_registers,
    render,
)

# --------------------------------------------------------------- source inspection


def test_one_stage_config_compiles_to_one_stage():
    cfg = CombinerSetup(GEFORCE3)
    cfg.input(0, RGB, A, TEXTURE1, EXPAND_NORMAL)
    cfg.input(0, RGB, B, PRIMARY_COLOR, EXPAND_NORMAL)
    cfg.output(0, RGB, ab=SPARE0, ab_dot=True)
    cfg.final_input(A, SPARE0)
    cfg.final_input(B, CONSTANT_COLOR1)
    source = compile_glsl(cfg, (None, "cube", None, None))
    assert source.startswith("#version 330 core\n")
    assert source.count("general combiner stage") == 1
    assert "GL_COMBINER0_NV" in source and "GL_COMBINER1_NV" not in source
    assert "uniform samplerCube u_texture1;" in source
    assert "texture(u_texture1, v_texcoord1.xyz)" in source
    for absent in ("u_texture0", "v_texcoord0", "u_texture2", "v_texcoord2", "v_secondary",
                   "u_constant0", "u_fog", "spare1", "q9"):
        assert absent not in source
    assert re.search(r"^in vec4 v_primary;$", source, re.M)
    assert "out vec4 frag_color;" in source
    resources = used_resources(cfg, (None, "cube"))
    assert resources.samplers == ("u_texture1",)
    assert resources.uniforms == ("u_constant1",)
    assert resources.varyings == ("v_texcoord1", "v_primary")


def test_stages_that_write_nothing_emit_no_code():
    cfg = CombinerSetup(GEFORCE3).num_general_combiners(3)
    cfg.input(1, ALPHA, A, TEXTURE0, usage=BLUE)
    cfg.input(1, ALPHA, B, ZERO, UNSIGNED_INVERT)
    cfg.output(1, ALPHA, ab=SPARE1)
    cfg.final_input(G, SPARE1)
    source = compile_glsl(cfg, ALL_2D)
    assert "GL_COMBINER1_NV" in source
    assert "GL_COMBINER0_NV" not in source and "GL_COMBINER2_NV" not in source
    assert "uniform sampler2D u_texture0;" in source
    assert source.count("uniform sampler") == 1


def test_dead_code_declares_nothing():
    cfg = CombinerSetup(GEFORCE3)
    # Stage 0: TEXTURE1 → spare1 (overwritten in stage 1 before anyone reads it);
    # TEXTURE2 · ZERO → spare0 (a known zero); a mux on spare0.a, which stage 0 sets to
    # the constant 1, so stage 1 always takes C·D.
    cfg.input(0, RGB, A, TEXTURE1)
    cfg.input(0, RGB, B, ZERO, UNSIGNED_INVERT)
    cfg.input(0, RGB, C, TEXTURE2)
    cfg.input(0, RGB, D, ZERO, UNSIGNED_IDENTITY)
    cfg.output(0, RGB, ab=SPARE1, cd=SPARE0)
    cfg.input(0, ALPHA, A, ZERO, UNSIGNED_INVERT)
    cfg.input(0, ALPHA, B, ZERO, UNSIGNED_INVERT)
    cfg.output(0, ALPHA, ab=SPARE0)
    cfg.input(1, RGB, A, PRIMARY_COLOR)
    cfg.input(1, RGB, B, ZERO, UNSIGNED_INVERT)
    cfg.input(1, RGB, C, TEXTURE3)
    cfg.input(1, RGB, D, ZERO, UNSIGNED_INVERT)
    cfg.output(1, RGB, sum=SPARE1, mux=True)
    cfg.final_input(A, SPARE1)
    cfg.final_input(B, SPARE0)  # known zero: A·B vanishes, but (1 − A)·C keeps A alive
    cfg.final_input(C, FOG)
    cfg.final_input(E, SECONDARY_COLOR)  # E×F is not read by A–D: E, F are dead
    source = compile_glsl(cfg, ALL_2D)
    resources = used_resources(cfg, ALL_2D)
    assert resources.samplers == ("u_texture3",)
    assert resources.uniforms == ("u_fog",)
    assert resources.varyings == ("v_texcoord3",)
    for absent in ("u_texture1", "u_texture2", "v_primary", "v_secondary", "vec4 spare0",
                   "GL_COMBINER0_NV", "(spare0.a >= 0.5) ?"):
        assert absent not in source
    assert "always CD" in source


def test_texture_unit_without_target_is_an_error():
    cfg = CombinerSetup(GEFORCE3).final_input(A, TEXTURE2).final_input(B, ZERO, UNSIGNED_INVERT)
    with pytest.raises(CombinerError, match=r"TEXTURE2 but texture_targets\[2\] is None"):
        compile_glsl(cfg, ("2d", "2d"))
    with pytest.raises(CombinerError, match="texture_targets"):
        compile_glsl(cfg, ("2d", "2d", "3d"))


def test_registers_written_before_read_need_no_input():
    cfg = CombinerSetup(GEFORCE3)
    cfg.input(0, RGB, A, ZERO, UNSIGNED_INVERT)
    cfg.input(0, RGB, B, CONSTANT_COLOR0)
    cfg.output(0, RGB, ab=TEXTURE2, cd=DISCARD)
    cfg.final_input(A, TEXTURE2)
    cfg.final_input(B, ZERO, UNSIGNED_INVERT)
    source = compile_glsl(cfg)
    assert "u_texture2" not in source and "v_texcoord2" not in source
    assert "vec4 tex2 = vec4(0.0);" in source
    assert uniform_values(cfg) == {"u_constant0": (0.0, 0.0, 0.0, 0.0)}


def test_precision_mode_adds_quantisation():
    cfg = CombinerSetup(GEFORCE3).final_input(A, TEXTURE0).final_input(B, CONSTANT_COLOR0)
    source = compile_glsl(cfg, ALL_2D, precision="geforce")
    assert "q8(texture(u_texture0" in source and "frag_color = q8(" in source
    with pytest.raises(CombinerError, match="unknown precision"):
        compile_glsl(cfg, ALL_2D, precision="half")


# ------------------------------------------------------------------- configurations




def mapping_config(mapping: Mapping) -> CombinerConfig:
    cfg = CombinerSetup(GEFORCE3)
    cfg.input(0, RGB, A, TEXTURE0, mapping, RGB)
    cfg.input(0, RGB, B, TEXTURE1, mapping, ALPHA)
    cfg.input(0, RGB, C, PRIMARY_COLOR, mapping, RGB)
    cfg.input(0, RGB, D, SECONDARY_COLOR, SIGNED_IDENTITY, RGB)
    cfg.output(0, RGB, sum=SPARE0)
    cfg.input(0, ALPHA, A, TEXTURE2, mapping, BLUE)
    cfg.input(0, ALPHA, B, FOG, mapping, BLUE)
    cfg.input(0, ALPHA, C, CONSTANT_COLOR0, mapping, ALPHA)
    cfg.input(0, ALPHA, D, TEXTURE3, mapping, ALPHA)
    cfg.output(0, ALPHA, sum=SPARE0)
    return observe(cfg, 1).build()


def output_config(scale: Scale, bias: Bias, ab_dot: bool, cd_dot: bool,
                  mux: bool) -> CombinerConfig:
    cfg = CombinerSetup(GEFORCE3)
    sum_out = DISCARD if ab_dot or cd_dot else SPARE0
    cfg.input(0, RGB, A, TEXTURE0, EXPAND_NORMAL)
    cfg.input(0, RGB, B, TEXTURE1, EXPAND_NORMAL)
    cfg.input(0, RGB, C, PRIMARY_COLOR, SIGNED_IDENTITY)
    cfg.input(0, RGB, D, CONSTANT_COLOR1, UNSIGNED_INVERT)
    cfg.output(0, RGB, ab=SPARE1, cd=TEXTURE3, sum=sum_out, scale=scale, bias=bias,
               ab_dot=ab_dot, cd_dot=cd_dot, mux=mux)
    cfg.input(0, ALPHA, A, TEXTURE2, SIGNED_IDENTITY, ALPHA)
    cfg.input(0, ALPHA, B, SECONDARY_COLOR, EXPAND_NORMAL, BLUE)
    cfg.input(0, ALPHA, C, TEXTURE0, SIGNED_IDENTITY, BLUE)
    cfg.input(0, ALPHA, D, PRIMARY_COLOR, SIGNED_IDENTITY, ALPHA)
    cfg.output(0, ALPHA, ab=SPARE1, sum=SPARE0, scale=scale, bias=bias, mux=mux)
    # Stage 1 combines them with the other sense, stage 2 shows spare0.
    cfg.input(1, RGB, A, SPARE1, SIGNED_IDENTITY)
    cfg.input(1, RGB, B, TEXTURE3, SIGNED_IDENTITY)
    cfg.input(1, RGB, C, SPARE0 if sum_out is SPARE0 else TEXTURE3, SIGNED_IDENTITY)
    cfg.input(1, RGB, D, SPARE1, SIGNED_IDENTITY, ALPHA)
    cfg.output(1, RGB, sum=SPARE0, scale=scale, bias=bias, mux=not mux)
    return observe(cfg, 2).build()


def final_config(variant: int) -> CombinerConfig:
    cfg = CombinerSetup(GEFORCE3)
    cfg.input(0, RGB, A, TEXTURE0, SIGNED_IDENTITY)
    cfg.input(0, RGB, B, TEXTURE1, SIGNED_IDENTITY)
    cfg.output(0, RGB, ab=SPARE0)
    specials = [E_TIMES_F, SPARE0_PLUS_SECONDARY_COLOR]
    cfg.final_input(E, [TEXTURE2, SECONDARY_COLOR, FOG][variant % 3],
                    UNSIGNED_IDENTITY, RGB)
    cfg.final_input(F, [PRIMARY_COLOR, TEXTURE3, SPARE0][variant % 3], UNSIGNED_INVERT,
                    [RGB, ALPHA][variant % 2])
    unsigned = (UNSIGNED_IDENTITY, UNSIGNED_INVERT)
    cfg.final_input(A, [E_TIMES_F, TEXTURE3][variant % 2], unsigned[variant // 2 % 2])
    cfg.final_input(B, [SPARE0, TEXTURE0, CONSTANT_COLOR0][variant % 3], UNSIGNED_IDENTITY,
                    [RGB, ALPHA][variant // 2 % 2])
    cfg.final_input(C, specials[(variant + 1) % 2], UNSIGNED_INVERT)
    cfg.final_input(D, [FOG, SECONDARY_COLOR, TEXTURE1][variant % 3], UNSIGNED_IDENTITY,
                    [ALPHA, RGB][variant % 2])
    cfg.final_input(G, [FOG, TEXTURE2, SPARE0, SECONDARY_COLOR][variant % 4],
                    unsigned[1 - variant % 2], [ALPHA, BLUE][variant // 2 % 2])
    cfg.color_sum_clamp(variant % 3 != 1)
    return cfg.build()


def stage_constants_config(variant: int) -> CombinerConfig:
    """NV_register_combiners2: each stage reads its own constants, the final the global ones;
    stage 1 muxes between them on spare0.a."""
    cfg = CombinerSetup(GEFORCE3).per_stage_constants(True)
    cfg.constant_color(0, (0.9, 0.1, 0.4, 0.6)).constant_color(1, (0.2, 0.7, 0.3, 0.8))
    cfg.stage_constant(0, 0, (0.25, 0.5, 0.75, 1.0)).stage_constant(0, 1, (0.6, 0.2, 0.1, 0.3))
    cfg.stage_constant(1, 0, (1.0, 0.0, 0.5, 0.7))
    if variant:
        cfg.stage_constant(1, 1, (0.1, 0.9, 0.9, 0.2))
    cfg.input(0, RGB, A, TEXTURE0, SIGNED_IDENTITY).input(0, RGB, B, CONSTANT_COLOR0, EXPAND_NORMAL)
    cfg.input(0, RGB, C, PRIMARY_COLOR).input(0, RGB, D, CONSTANT_COLOR1, UNSIGNED_IDENTITY, ALPHA)
    cfg.output(0, RGB, sum=SPARE0)
    cfg.input(0, ALPHA, A, TEXTURE1, UNSIGNED_IDENTITY, ALPHA)
    cfg.input(0, ALPHA, B, CONSTANT_COLOR1, UNSIGNED_IDENTITY, BLUE)
    cfg.output(0, ALPHA, ab=SPARE0)
    cfg.input(1, RGB, A, CONSTANT_COLOR0).input(1, RGB, B, SPARE0, SIGNED_IDENTITY)
    cfg.input(1, RGB, C, CONSTANT_COLOR1).input(1, RGB, D, ZERO, UNSIGNED_INVERT)
    cfg.output(1, RGB, sum=SPARE1, mux=True)
    cfg.final_input(A, SPARE1).final_input(B, CONSTANT_COLOR0).final_input(D, CONSTANT_COLOR1)
    cfg.final_input(G, SPARE0)
    return cfg.build()


def color_sum_config(clamp: bool) -> CombinerConfig:
    """Signed spare0 (expand) into SPARE0_PLUS_SECONDARY_COLOR: both summands max(·, 0)."""
    cfg = CombinerSetup(GEFORCE3).color_sum_clamp(clamp)
    cfg.input(0, RGB, A, TEXTURE0, EXPAND_NORMAL).input(0, RGB, B, ZERO, UNSIGNED_INVERT)
    cfg.output(0, RGB, ab=SPARE0)
    cfg.final_input(D, SPARE0_PLUS_SECONDARY_COLOR).final_input(C, SPARE0_PLUS_SECONDARY_COLOR)
    return cfg.final_input(A, TEXTURE1, usage=ALPHA).build()


CONFIGS = (
    [(f"mapping-{m.name}", mapping_config(m)) for m in Mapping]
    + [(f"output-{s.name}-{b.name}-{dots}-{'mux' if mux else 'sum'}",
        output_config(s, b, dots == "ab_dot", dots == "cd_dot", mux))
       for s, b in SCALE_BIAS for dots in ("none", "ab_dot", "cd_dot") for mux in (False, True)]
    + [(f"final-{v}", final_config(v)) for v in range(6)]
    + [(f"color-sum-clamp-{c}", color_sum_config(c)) for c in (True, False)]
    + [(f"random-{seed}", random_config(seed)) for seed in range(12)]
    + [(f"stage-constants-{v}", stage_constants_config(v)) for v in range(2)]
)


# ------------------------------------------------------------------------ GPU harness


@pytest.fixture
def ctx(gl_ctx):  # noqa: ANN001, ANN201
    """The one shared GL context (tests/conftest.py's ``gl_ctx``: current, skipped
    without a backend, a failure under CI=true); :func:`render` draws into its own
    framebuffer."""
    return gl_ctx


def lattice(values: np.ndarray) -> np.ndarray:
    """Values an 8-bit texture holds: k/255 (clamped to [0, 1])."""
    return np.round(np.clip(values, 0, 1) * 255) / 255


# ------------------------------------------------------------------------- GPU tests


@pytest.mark.parametrize(("name", "config"), CONFIGS, ids=[n for n, _ in CONFIGS])
def test_glsl_agrees_with_numpy_in_float(ctx, name, config):
    rng = np.random.default_rng(zlib.crc32(name.encode()))
    regs = random_registers(rng)
    gpu = render(ctx, config, regs)
    cpu = evaluate(config, regs)
    np.testing.assert_allclose(gpu, cpu, atol=1e-4, rtol=0, err_msg=name)


@pytest.mark.parametrize(("name", "config"), CONFIGS, ids=[n for n, _ in CONFIGS])
def test_glsl_agrees_with_numpy_in_geforce_precision(ctx, name, config):
    rng = np.random.default_rng(zlib.crc32(name.encode()) + 1)
    regs = {reg: lattice(v) for reg, v in random_registers(rng, -0.25, 1.25).items()}
    gpu = render(ctx, config, regs, precision="geforce")
    cpu = evaluate(config, regs, precision="geforce")
    assert np.all(np.abs(gpu * 255 - np.round(gpu * 255)) < 1e-3), "8-bit results"
    diff = np.abs(gpu - cpu)
    assert np.mean(diff > 1e-4) <= 1e-3, f"{name}: {np.mean(diff > 1e-4):.3%} differ"
    assert diff.max() <= 2 / 255 + 1e-6


def test_cube_map_targets_sample_with_xyz(ctx):
    import moderngl

    faces = np.array([[1, 0, 0, 1], [0, 1, 0, 1], [0, 0, 1, 1], [1, 1, 0, 1], [0, 1, 1, 1],
                      [1, 0, 1, 1]], dtype="f4") * 0.75  # +X, −X, +Y, −Y, +Z, −Z
    cube = ctx.texture_cube((1, 1), 4, faces.tobytes(), dtype="f4")
    cube.filter = (moderngl.NEAREST, moderngl.NEAREST)
    cfg = CombinerSetup(GEFORCE3).final_input(A, TEXTURE1).final_input(
        B, ZERO, UNSIGNED_INVERT).final_input(G, TEXTURE1)
    rng = np.random.default_rng(3)
    directions = rng.normal(size=(SIZE, SIZE, 3))
    coords = np.concatenate([directions, np.ones((SIZE, SIZE, 1))], -1)
    axis = np.argmax(np.abs(directions), -1)
    face = 2 * axis + (np.take_along_axis(directions, axis[..., None], -1)[..., 0] < 0)
    expected_tex1 = faces[face].astype(np.float64)
    gpu = render(ctx, cfg, {}, targets=(None, "cube", None, None), cubes={1: cube},
                 coords1=coords)
    cube.release()
    np.testing.assert_allclose(gpu, evaluate(cfg, {TEXTURE1: expected_tex1}), atol=1e-6)


def _dot3_registers(rng) -> dict[Register, np.ndarray]:
    """8-bit lattice inputs as the Dot3 passes see them (normal map, cube maps, colours)."""
    def unit_vectors():
        v = rng.normal(size=(SIZE, SIZE, 3))
        v[..., 2] = np.abs(v[..., 2]) * 2
        return v / np.linalg.norm(v, axis=-1, keepdims=True)

    def encoded(v, alpha):
        return np.concatenate([np.round(128 + 127 * v) / 255, alpha], -1)

    ones = np.ones((SIZE, SIZE, 1))
    regs = {
        TEXTURE0: encoded(unit_vectors(), lattice(rng.uniform(size=(SIZE, SIZE, 1)))),
        TEXTURE1: encoded(unit_vectors(), ones),
        TEXTURE2: encoded(unit_vectors(), ones),
        TEXTURE3: lattice(rng.uniform(size=(SIZE, SIZE, 4))),
        CONSTANT_COLOR0: lattice(rng.uniform(0.5, 1.0, 4)),
        CONSTANT_COLOR1: lattice(rng.uniform(0.0, 0.3, 4)),
    }
    regs[PRIMARY_COLOR], regs[SECONDARY_COLOR] = regs[TEXTURE1], regs[TEXTURE2]
    return regs


def _dot3_passes():
    from bumpdemo.techniques.dot3.program import GEFORCE256, build_passes

    for profile in (GEFORCE3, GEFORCE256):
        for specular in (True, False):
            for normalize in ("cubemap", "interpolated"):
                for number, p in enumerate(build_passes(profile, specular=specular,
                                                        normalize=normalize)):
                    yield f"{profile.name}-{specular}-{normalize}-{number}", p


DOT3_PASSES = list(_dot3_passes())


@pytest.mark.parametrize(("name", "dot3_pass"), DOT3_PASSES, ids=[n for n, _ in DOT3_PASSES])
def test_dot3_passes_agree_on_the_gpu(ctx, name, dot3_pass):
    regs = _dot3_registers(np.random.default_rng(11))
    config = dot3_pass.config
    for precision in ("float", "geforce"):
        gpu = render(ctx, config, regs, precision=precision)
        cpu = evaluate(config, regs, precision=precision)
        np.testing.assert_allclose(gpu, cpu, atol=1e-4, rtol=0, err_msg=f"{name} {precision}")
    # The real shader (cube-map samplers) compiles and declares what the pass says.
    program = ctx.program(vertex_shader=VERTEX_SHADER, fragment_shader=dot3_pass.fragment_shader())
    resources = dot3_pass.resources()
    assert {*resources.samplers, *resources.uniforms} == set(program) - {"in_pixel", "u_size",
                                                                         "in_primary",
                                                                         "in_secondary",
                                                                         "in_coords1"}
    program.release()


# ------------------------------------------------------- parsed setups (C and RC1.0)

ROUND_TRIP = CONFIGS + [(f"dot3-{n}", p.config) for n, p in DOT3_PASSES]


@pytest.mark.parametrize(("name", "config"), ROUND_TRIP, ids=[n for n, _ in ROUND_TRIP])
def test_printed_setups_parse_back_to_the_same_configuration(name, config):
    c_text = "\n".join(gl_calls(config))
    assert parse_c(c_text, profile=config.profile) == config, name
    try:
        rc_text = rc_source(config)
    except CombinerError as exc:  # GL takes it, nvparse's grammar has no form for it
        assert "has no RC1.0 form" in str(exc), name
        return
    assert parse_rc(rc_text, profile=config.profile) == config, name


SHIPPED = {"dot3.rc": 2, "dot3.c": 2, "dot3_onepass.rc": 4, "stage_constants_mux.rc": 2,
           "mappings.c": 1}
"""Each shipped example and the texture units it reads."""


def _shipped(name: str) -> CombinerConfig:
    from bumpdemo.maps.assets import asset_path

    text = asset_path(f"combiners/{name}").read_text()
    return parse_rc(text) if name.endswith(".rc") else parse_c(text)


@pytest.mark.parametrize("name", sorted(SHIPPED))
def test_parsed_examples_agree_with_numpy_on_the_gpu(ctx, name):
    """As for built setups: the shipped files, parsed, compile to GLSL that computes what
    the interpreter computes. Unit 1 is a cube map (one colour per face, random
    directions) where the example reads it, the other units 2D data textures."""
    import moderngl

    config = _shipped(name)
    units = SHIPPED[name]
    targets = tuple(("cube" if u == 1 else "2d") if u < units else None for u in range(4))
    regs = _dot3_registers(np.random.default_rng(5))
    cubes, coords = {}, None
    if units > 1:
        faces = lattice(np.random.default_rng(1).uniform(size=(6, 4))).astype("f4")
        cubes[1] = ctx.texture_cube((1, 1), 4, faces.tobytes(), dtype="f4")
        cubes[1].filter = (moderngl.NEAREST, moderngl.NEAREST)
        directions = np.random.default_rng(7).normal(size=(SIZE, SIZE, 3))
        coords = np.concatenate([directions, np.ones((SIZE, SIZE, 1))], -1)
        axis = np.argmax(np.abs(directions), -1)
        face = 2 * axis + (np.take_along_axis(directions, axis[..., None], -1)[..., 0] < 0)
        regs[TEXTURE1] = faces[face].astype(np.float64)
    gpu = render(ctx, config, regs, targets=targets, cubes=cubes, coords1=coords)
    for cube in cubes.values():
        cube.release()
    cpu = evaluate(config, regs)
    np.testing.assert_allclose(gpu, cpu, atol=1e-4, rtol=0, err_msg=name)
    assert np.ptp(cpu[..., :3]) > 0.1, "the setup computes something that varies"
