"""The emboss technique: shift, lighting, depth-equal passes, variants, sign."""

from __future__ import annotations

import numpy as np
import pytest

from bumpdemo import Scene
from bumpdemo.geometry import torus
from bumpdemo.gl.programs import load_program
from bumpdemo.rendering import BACKGROUND, Renderer
from bumpdemo.shading.per_vertex import emboss_shift, fixed_function_light
from tests.imagecompare import compare_images


def _feedback(ctx, vertex_shader: str, varying: str, mesh, uniforms: dict) -> np.ndarray:
    """Run a vertex shader over the mesh with transform feedback; one vec per vertex."""
    from bumpdemo.techniques.base import set_uniforms, vertex_format_for

    prog = load_program(ctx, vertex_shader, varyings=(varying,))
    set_uniforms(prog, **uniforms)
    vbo = ctx.buffer(mesh.interleaved().tobytes())
    fmt, names = vertex_format_for(prog)
    vao = ctx.vertex_array(prog, [(vbo, fmt, *names)])
    n = len(mesh.position)
    width = 2 if "texcoord" in varying else 3
    out = ctx.buffer(reserve=n * width * 4)
    vao.transform(out, vertices=n)
    result = np.frombuffer(out.read(), dtype=np.float32).reshape(n, width)
    for obj in (out, vao, vbo, prog):
        obj.release()
    return result


@pytest.mark.parametrize("light", [(2.0, 1.0, 3.0), (0.0, 0.0, 0.0), (-5, 2, -1)])
def test_vertex_shader_shift_matches_numpy(gl_ctx, light):
    mesh = torus(1.0, 0.4, 24, 12)
    k = 0.01
    gpu = _feedback(gl_ctx, "emboss/emboss.vert", "v_texcoord_shifted", mesh,
                    dict(u_light_model=np.array(light), u_strength=k, u_mvp=np.eye(4)))
    cpu = mesh.texcoord + emboss_shift(mesh.position, mesh.tangent, mesh.binormal, mesh.normal,
                                       np.array(light), k)
    np.testing.assert_allclose(gpu, cpu, atol=2e-6)


def test_pass3_vertex_lighting_matches_numpy(gl_ctx):
    mesh = torus(1.0, 0.4, 24, 12)
    light, color, ambient = np.array([1.5, -2.0, 0.7]), np.array([1.0, 0.8, 0.5]), 0.15
    gpu = _feedback(gl_ctx, "textured/textured.vert", "v_color", mesh,
                    dict(u_light_model=light, u_light_color=color, u_ambient=ambient,
                         u_mvp=np.eye(4)))
    cpu = fixed_function_light(mesh.position, mesh.normal, light, color, ambient)
    np.testing.assert_allclose(gpu, cpu, atol=2e-6)


@pytest.mark.parametrize("size", [(97, 61), (200, 200)])
@pytest.mark.parametrize("rotation", [(-62, 0, 18), (10, 70, -30), (85, 5, 0)])
def test_depth_equal_passes_leave_no_holes(renderer, size, rotation):
    """Every pixel that pass 1 covers also receives passes 2 and 3 (GL_EQUAL works)."""
    flat_half = np.full((16, 16), 0.5, dtype=np.float32)
    red = np.zeros((4, 4, 3), np.uint8)
    red[..., 0] = 255
    scene = Scene(model_rotation=rotation, heightfield=flat_half, texture=red,
                  emboss_strength=0.02)
    emboss = renderer.technique("emboss")
    bg = np.round(np.array(BACKGROUND) * 255)
    try:
        emboss.last_pass = 1
        pass1 = renderer.render(scene, "emboss", size).astype(int)
        emboss.last_pass = 2
        pass12 = renderer.render(scene, "emboss", size).astype(int)
    finally:
        emboss.last_pass = 3
    full = renderer.render(scene, "emboss", size).astype(int)
    covered = np.any(np.abs(pass1 - bg) > 1, axis=-1)
    assert covered.mean() > 0.1
    # Pass 1 alone: H0/2 = 0.25; with pass 2 added: 0.25 + (1 − 0.5)/2 = 0.5.
    assert np.all(np.abs(pass1[covered] - 64) <= 1)
    assert np.all(np.abs(pass12[covered] - 128) <= 2)
    # Pass 3 with a pure red texture: no green or blue left anywhere it landed.
    assert np.all(full[covered][:, 1:] == 0) and full[covered][:, 0].mean() > 10


def test_multitexture_matches_three_pass(renderer):
    scene = Scene(emboss_strength=0.01)
    three = renderer.render(scene, "emboss", (256, 256))
    multi = renderer.render(scene.replace(emboss_path="multitexture"), "emboss", (256, 256))
    result = compare_images(multi, three)
    assert result.ok, result.summary


def test_no_shift_gives_the_flat_lit_textured_picture(renderer):
    """Strength 0: passes 1 + 2 add up to exactly 128/255 (the maps are complementary at
    every mip level; llvmpipe's 8-bit filtering adds at most 1/255), so the result is the
    textured view within (1 + 1/255)·2 ≈ 1 % of the value: at most 3/255."""
    scene = Scene(emboss_strength=0.0)
    emboss = renderer.render(scene, "emboss", (128, 128)).astype(int)
    textured = renderer.render(scene, "textured", (128, 128)).astype(int)
    assert np.abs(emboss - textured).max() <= 3


def test_light_exactly_on_a_vertex_is_no_special_case(renderer):
    """L = 0 at that vertex: no shift there (safe normalise), no NaN, a normal picture."""
    mesh = torus()
    on_vertex = Scene().model_matrix()[:3, :3] @ mesh.position[100]
    scene = Scene(light=tuple(on_vertex))
    shift = emboss_shift(mesh.position, mesh.tangent, mesh.binormal, mesh.normal,
                         scene.light_model_space(), 0.01)
    assert np.isfinite(shift).all() and np.abs(shift[100]).max() < 1e-6
    image = renderer.render(scene, "emboss", (96, 96))
    assert image.std() > 5


def test_emboss_builds_no_normal_map_or_cube_map(make_renderer):
    with make_renderer() as r:
        r.render(Scene(), "emboss", (32, 32))
        assert set(r.resources.filled()) == {"mesh", "emboss_maps", "color_texture"}


def test_bump_detail_has_the_sign_of_the_reference():
    """A slope rising toward the light is darker: the emboss detail (emboss / textured)
    correlates positively with the exact reference's detail (bumped / flat)."""
    s = np.linspace(0, 1, 64, endpoint=False)
    waves = (0.5 + 0.5 * np.sin(2 * np.pi * 4 * s))[None, :].repeat(64, 0).astype(np.float32)
    flat = np.full_like(waves, 0.5)
    scene = Scene(heightfield=waves, texture=np.full((4, 4, 3), 200, np.uint8),
                  emboss_strength=0.01, specular=False, light=(3.0, 1.0, 2.0))
    with Renderer() as r:
        emb = r.render(scene, "emboss", (160, 160)).astype(float)
        tex = r.render(scene, "textured", (160, 160)).astype(float)
        ref = r.render(scene, "reference", (160, 160)).astype(float)
        ref_flat = r.render(scene.replace(heightfield=flat), "reference", (160, 160))
    ref_flat = ref_flat.astype(float)
    lit = (tex.mean(-1) > 30) & (ref_flat.mean(-1) > 30)
    d_emboss = (emb / np.maximum(tex, 1)).mean(-1)[lit] - 1
    d_ref = (ref / np.maximum(ref_flat, 1)).mean(-1)[lit] - 1
    corr = np.corrcoef(d_emboss, d_ref)[0, 1]
    assert corr > 0.5, corr
