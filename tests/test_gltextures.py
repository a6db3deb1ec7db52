"""Uploading maps to GL: every level reads back (and samples) as uploaded."""

from __future__ import annotations

import os

import numpy as np
import pytest

from bumpdemo.maps.mipmaps import float_mip_chain, signed_mip_chain
from bumpdemo.maps.normalmap import decode_normals
from tests.helpers import shade_row


@pytest.fixture
def ctx(gl_ctx):  # noqa: ANN001, ANN201
    """The session's shared GL context (tests/conftest.py: skipped without a backend,
    failed under CI=true). One context per process: a second one made and released
    here would leave the shared one no longer current."""
    return gl_ctx


def read_level(tex, level: int, shape, dtype=np.uint8) -> np.ndarray:
    from bumpdemo.gl.textures import read_level as read

    out = read(tex.ctx, tex, level)
    assert out.dtype == dtype
    return out.reshape(shape)


VERT = """#version 330
void main() {
    vec2 p = vec2(gl_VertexID == 1 ? 3.0 : -1.0, gl_VertexID == 2 ? 3.0 : -1.0);
    gl_Position = vec4(p, 0.0, 1.0);
}
"""
FRAG = """#version 330
uniform sampler2D tex;
uniform vec3 probes[8];   // (s, t, lod)
out vec4 color;
void main() {
    vec3 p = probes[int(gl_FragCoord.x)];
    color = textureLod(tex, p.xy, p.z);
}
"""


def sample(ctx, tex, probes: list[tuple[float, float, float]]) -> np.ndarray:
    """What shaders see: ``textureLod`` at (s, t, lod), into a float target."""
    return shade_row(ctx, VERT, FRAG, len(probes), [tex], tex=0,
                     probes=probes + [(0.0, 0.0, 0.0)] * (8 - len(probes)))


def test_signed_chain_reads_back_level_by_level(ctx):
    import moderngl

    from bumpdemo.gl.textures import upload_mipmapped_2d

    rng = np.random.default_rng(0)
    chain = signed_mip_chain(rng.integers(1, 256, (8, 16, 4), dtype=np.uint8))
    tex = upload_mipmapped_2d(ctx, chain)
    try:
        assert tex.filter == (moderngl.LINEAR_MIPMAP_LINEAR, moderngl.LINEAR)
        assert tex.repeat_x and tex.repeat_y
        for i, lvl in enumerate(chain):
            assert np.array_equal(read_level(tex, i, lvl.shape), lvl), i  # not GL's mipmaps
        # Shaders see it the same way: row 0 is t ≈ 0, level 1 is our level 1.
        tex.filter = (moderngl.NEAREST_MIPMAP_NEAREST, moderngl.NEAREST)
        got = sample(ctx, tex, [(0.5 / 16, 0.5 / 8, 0.0), (15.5 / 16, 0.5 / 8, 0.0),
                                (0.5 / 16, 7.5 / 8, 0.0), (0.5 / 8, 0.5 / 4, 1.0),
                                (0.5, 0.5, 4.0)])
        want = [chain[0][0, 0], chain[0][0, 15], chain[0][7, 0], chain[1][0, 0], chain[4][0, 0]]
        assert np.array_equal(np.rint(got * 255).astype(np.uint8), np.array(want))
    finally:
        tex.release()


def test_float_reference_chain(ctx):
    from bumpdemo.gl.textures import upload_mipmapped_2d

    v = decode_normals(np.random.default_rng(1).integers(1, 256, (4, 4, 3), dtype=np.uint8))
    chain = float_mip_chain(v)
    tex = upload_mipmapped_2d(ctx, chain)
    try:
        assert tex.dtype == "f4"
        for i, lvl in enumerate(chain):
            assert np.array_equal(read_level(tex, i, lvl.shape, np.float32), lvl)
    finally:
        tex.release()


def test_partial_chain_and_bad_levels(ctx):
    from bumpdemo.gl.textures import upload_mipmapped_2d
    from bumpdemo.maps.mipmaps import MIPMAP_MODES, normal_map_mip_chain

    chain = signed_mip_chain(np.full((4, 4, 4), 128, np.uint8))
    tex = upload_mipmapped_2d(ctx, chain[:2])
    tex.release()
    with pytest.raises(ValueError, match="level 1"):
        upload_mipmapped_2d(ctx, [chain[0], chain[2]])
    with pytest.raises(ValueError, match="level 1"):
        upload_mipmapped_2d(ctx, [chain[0], chain[1].astype(np.float32)])
    with pytest.raises(ValueError):
        upload_mipmapped_2d(ctx, [])
    for mode in MIPMAP_MODES:
        upload_mipmapped_2d(ctx, normal_map_mip_chain(chain[0], mode)).release()
    with pytest.raises(ValueError):
        normal_map_mip_chain(chain[0], "gl")


def test_cubemap_faces_read_back(ctx):
    from bumpdemo.gl.textures import upload_cubemap
    from bumpdemo.maps.cubemap import normalization_cubemap

    faces = normalization_cubemap(16)
    cube = upload_cubemap(ctx, faces)
    try:
        for f in range(6):
            assert np.array_equal(np.frombuffer(cube.read(f), np.uint8).reshape(16, 16, 3),
                                  faces[f]), f
    finally:
        cube.release()
    with pytest.raises(ValueError):
        upload_cubemap(ctx, faces[:5])


def test_colour_and_grey(ctx):
    import moderngl

    from bumpdemo.gl.textures import upload_color, upload_mipmapped_2d

    rgb = np.random.default_rng(2).integers(0, 256, (8, 8, 3), dtype=np.uint8)
    tex = upload_color(ctx, rgb)
    try:
        assert np.array_equal(read_level(tex, 0, rgb.shape), rgb)
        assert read_level(tex, 3, (1, 1, 3)).shape == (1, 1, 3)  # the chain goes to 1x1
        assert tex.filter == (moderngl.LINEAR_MIPMAP_LINEAR, moderngl.LINEAR)
    finally:
        tex.release()
    gray = np.arange(16, dtype=np.uint8).reshape(4, 4) * 16
    tex = upload_mipmapped_2d(ctx, [gray], swizzle="RRR1")
    try:
        tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
        got = sample(ctx, tex, [(2.5 / 4, 1.5 / 4, 0.0)])[0]
        assert np.allclose(got, [gray[1, 2] / 255] * 3 + [1.0], atol=1e-6)  # (L, L, L, 1)
    finally:
        tex.release()


COLOUR_SHAPES = [(8, 8, 3), (64, 16, 4), (1, 8, 4), (16, 1, 1), (32, 128, 2)]


@pytest.mark.parametrize("shape", COLOUR_SHAPES)
def test_colour_levels_are_ours_on_both_upload_paths(ctx, shape, monkeypatch):
    """upload_color's levels are color_mip_chain's, byte for byte, whether they go
    through glTexImage2D or (a context without a raw loader) moderngl's allocate-and-
    overwrite; and no 8-bit power-of-two texture asks the driver for mipmaps."""
    import moderngl

    from bumpdemo.gl import textures
    from bumpdemo.maps.mipmaps import color_mip_chain

    def refuse(*_a, **_k):  # noqa: ANN002, ANN003, ANN202
        raise AssertionError("glGenerateMipmap called")

    rgb = np.random.default_rng(sum(shape)).integers(0, 256, shape, dtype=np.uint8)
    chain = color_mip_chain(rgb)
    assert [c.shape[:2] for c in chain] == [(max(1, shape[0] >> k), max(1, shape[1] >> k))
                                            for k in range(len(chain))]

    def uploaded_levels_are_the_chain() -> None:
        tex = textures.upload_color(ctx, rgb)
        try:
            for k, level in enumerate(chain):
                assert np.array_equal(textures.read_level(ctx, tex, k), level), k
        finally:
            tex.release()

    with monkeypatch.context() as m:
        m.setattr(moderngl.Texture, "build_mipmaps", refuse)
        uploaded_levels_are_the_chain()
    monkeypatch.setattr(textures, "_raw_gl", lambda _ctx: None)
    uploaded_levels_are_the_chain()


def test_colour_chain_is_a_box_filter():
    """Against a float64 box mean of the level-0 texels each texel covers: each halving
    rounds half up, so a level made by n halvings is at most n/2 steps above the exact
    mean and never below it; a flat texture stays flat."""
    from bumpdemo.maps.mipmaps import color_mip_chain

    rng = np.random.default_rng(7)
    rgb = rng.integers(0, 256, (64, 32, 3), dtype=np.uint8)
    for k, level in enumerate(color_mip_chain(rgb)):
        h, w = level.shape[:2]
        exact = rgb.astype(np.float64).reshape(h, 64 // h, w, 32 // w, 3).mean(axis=(1, 3))
        halvings = (64 // h).bit_length() - 1 + (32 // w).bit_length() - 1
        error = level - exact
        assert error.max() <= 0.5 * halvings + 1e-9 and error.min() >= -1e-9, k
    for value in (0, 1, 127, 255):
        flat = np.full((16, 8, 4), value, np.uint8)
        assert all((lv == value).all() for lv in color_mip_chain(flat))
    with pytest.raises(ValueError, match="power-of-two"):
        color_mip_chain(np.zeros((6, 8, 3), np.uint8))
    with pytest.raises(ValueError, match="uint8"):
        color_mip_chain(np.zeros((8, 8, 3), np.float32))


def test_colour_chain_matches_llvmpipe(ctx):
    """On llvmpipe, color_mip_chain is what glGenerateMipmap makes, bit for bit: the
    colour goldens did not move when the driver stopped making these levels."""
    if "llvmpipe" not in ctx.info["GL_RENDERER"]:
        pytest.skip("the rounding compared is llvmpipe's")
    from bumpdemo.maps.mipmaps import color_mip_chain

    rgb = np.random.default_rng(11).integers(0, 256, (64, 128, 4), dtype=np.uint8)
    tex = ctx.texture((128, 64), 4, rgb)
    try:
        tex.build_mipmaps()
        for k, level in enumerate(color_mip_chain(rgb)):
            got = np.frombuffer(tex.read(level=k), np.uint8).reshape(level.shape)
            assert np.array_equal(got, level), k
    finally:
        tex.release()


@pytest.mark.parametrize("backend", ["egl", "osmesa"])
def test_both_headless_loaders_give_the_raw_level_upload(gl_ctx, backend):
    """EGL's glcontext loader and our OSMesa loader both hand out glTexImage2D, so
    neither backend falls back to build_mipmaps (and its per-format shader compile).
    In a process of its own: an OSMesa context released here would leave the shared
    EGL one unusable (the two Mesa front ends share one GL dispatch)."""
    import subprocess
    import sys

    code = ("import sys\n"
            "from bumpdemo.errors import BackendUnavailable\n"
            "from bumpdemo.gl.context import create_headless_context\n"
            "from bumpdemo.gl.textures import _raw_gl\n"
            "try:\n"
            "    ctx = create_headless_context(sys.argv[1])\n"
            "except BackendUnavailable as exc:\n"
            "    print(exc); sys.exit(3)\n"
            "sys.exit(0 if _raw_gl(ctx) is not None else 1)\n")
    done = subprocess.run([sys.executable, "-c", code, backend], capture_output=True,
                          text=True, timeout=60)
    if done.returncode == 3 and os.environ.get("CI") != "true":
        pytest.skip(done.stdout.strip())
    assert done.returncode == 0, done.stdout + done.stderr


def test_a_failed_raw_call_is_a_moderngl_error(ctx):
    """The raw path checks glGetError as moderngl does for its own calls: a level the
    texture cannot have is an error, not an array of whatever memory held."""
    import moderngl

    from bumpdemo.gl.textures import read_level, upload_color, upload_mipmapped_2d
    from bumpdemo.maps.mipmaps import color_mip_chain

    tex = upload_color(ctx, np.zeros((8, 8, 3), np.uint8))
    try:
        with pytest.raises(moderngl.Error, match="reading mip level 40"):
            read_level(ctx, tex, 40)
        partial = upload_mipmapped_2d(ctx, color_mip_chain(np.ones((8, 8, 3), np.uint8))[:2])
        try:  # a level inside GL's range that this chain stops before
            with pytest.raises(moderngl.Error, match="no such level"):
                read_level(ctx, partial, 2)
        finally:
            partial.release()
        assert read_level(ctx, tex, 3).shape == (1, 1, 3)  # and the next call is clean
    finally:
        tex.release()


def test_a_level_gl_refuses_is_one_line_and_writes_nothing(ctx, monkeypatch, tmp_path):
    """An upload GL refuses (here: a bad pixel format, standing in for an allocation
    that fails) is a BumpdemoError; from the command line one line, exit 2, no file."""
    from bumpdemo.errors import BumpdemoError
    from bumpdemo.gl import textures
    from tests.helpers import assert_one_line_error, run_bumpdemo

    monkeypatch.setattr(textures, "_FORMATS", {n: 0x1234 for n in range(1, 5)})
    with pytest.raises(BumpdemoError, match=r"cannot make a 8x8 texture .*GL error 0x0500"):
        textures.upload_color(ctx, np.zeros((8, 8, 3), np.uint8))
    out = tmp_path / "x.png"
    proc = run_bumpdemo("shot", "--technique", "dot3", "--size", "16x16", "--no-cache",
                        "--out", out)
    assert_one_line_error(proc, "texture")
    assert not out.exists() and list(tmp_path.iterdir()) == []
