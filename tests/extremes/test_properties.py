"""Property tests of the pure-maths layer over its whole valid range (hypothesis).

Small ``max_examples`` and no deadline: these run in the normal suite. What is drawn
and what must hold:

* height fields of any dtype the loader takes (uint8, uint16, float32 in [0, 1]),
  sides 1..16 (non-powers of two are resampled), bump scales from ±1e-6 to ±1e30 and
  0, every method → finite unit normals (|n| − 1 ≤ 1e-5) with n_z ≥ 0; the signed
  mip chain decodes to unit vectors within the 8-bit step or to the flat normal
  with mag 0; the float chain and the emboss chains are finite, and bump + inverted
  is exactly 128 at every level. (tests/test_normalmap.py and test_mipmaps.py draw
  moderate scales and raw arrays; this adds the extremes and the loader.)
* tori with scale 1e-5..1e5 (camera and light scaled along), r/R from 1e-4 to 10 and
  R = 0, 3..64 rings and sides → orthonormal frames (1e-6) and every vertex between
  the near and the far plane (the clip planes enclose the torus wherever the camera
  is, including inside the tube and the hole).
* vectors of magnitude 1e-14 .. 1e30 → :func:`bumpdemo.shading.per_pixel.normalize` and the
  shaders' ``safe_normalize`` (run by transform feedback) agree to 1e-6 and give unit
  vectors; below ``ZERO_LENGTH`` both give 0.
* random register-combiner setups (every feature; the generator of
  tests/test_combiner_glsl.py, with seeds it does not use) → the compiled GLSL and
  the NumPy interpreter agree to 1e-4 (float32 against float64, as there).
"""

from __future__ import annotations

import warnings

import numpy as np
from hypothesis import HealthCheck, assume, example, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from bumpdemo import Scene
from bumpdemo.geometry import torus
from bumpdemo.maps.emboss import emboss_mip_chains
from bumpdemo.maps.heightfield import ResampledWarning, load_heightfield
from bumpdemo.maps.mipmaps import float_mip_chain, signed_mip_chain
from bumpdemo.maps.normalmap import METHODS, decode_normals, normal_map
from bumpdemo.shading.per_pixel import ZERO_LENGTH, normalize

STEP = np.sqrt(3) * 0.5 / 127
SETTINGS = settings(max_examples=25, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow])

sides = st.integers(1, 16)


@st.composite
def height_fields(draw):  # noqa: ANN001, ANN201
    shape = (draw(sides), draw(sides))
    kind = draw(st.sampled_from(["uint8", "uint16", "float32"]))
    if kind == "float32":
        return draw(hnp.arrays(np.float32, shape, elements=st.floats(0, 1, width=32)))
    return draw(hnp.arrays(np.dtype(kind), shape))


def _spikes() -> np.ndarray:
    """The example Hypothesis found: a steep field whose 2×1 sums nearly cancel, so a
    texel's mag rounds to 0 while its sum is not zero (its direction is kept)."""
    h = np.full((3, 16), 0.5, np.float32)
    h[0, 0] = h[0, 12] = 0.0
    h[1, 14] = 1.0
    return h


@SETTINGS
@given(height=height_fields(), log_scale=st.floats(-6, 30), negative=st.booleans(),
       zero=st.booleans(), method=st.sampled_from(METHODS))
@example(height=_spikes(), log_scale=5.0, negative=False, zero=False, method="central")
def test_any_height_field_gives_unit_normals_and_sound_chains(height, log_scale, negative,
                                                               zero, method):
    scale = 0.0 if zero else (-1.0 if negative else 1.0) * 10.0 ** log_scale
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ResampledWarning)
        h = load_heightfield(height)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no overflow or invalid-value warnings either
        m = normal_map(h, scale, method=method)
        chain = signed_mip_chain(m.rgba)
        floats = float_mip_chain(m.vectors)
        bumps, inverted = emboss_mip_chains(h)
    assert np.isfinite(m.vectors).all()
    assert np.abs(np.linalg.norm(m.vectors, axis=-1) - 1).max() <= 1e-5
    assert (m.vectors[..., 2] >= 0).all()
    for above, level in zip(chain[:-1], chain[1:], strict=True):
        length = np.linalg.norm(decode_normals(level), axis=-1)
        assert (np.abs(length - 1) <= STEP + 1e-6).all()
        # The children's mag-weighted sum, exactly (docs: "a sum of zero ... flat"):
        # where it cancels, the texel is the flat normal with mag 0. (A sum that does
        # not cancel but whose mean rounds to mag 0 keeps its direction: mag 0 makes
        # it count for nothing either way.)
        weighted = (above[..., :3].astype(np.int64) - 128) * above[..., 3:4]
        fh, fw = (2 if above.shape[0] > 1 else 1), (2 if above.shape[1] > 1 else 1)
        sums = weighted.reshape(level.shape[0], fh, level.shape[1], fw, 3).sum(axis=(1, 3))
        cancelled = (sums == 0).all(axis=-1)
        assert (level[cancelled] == (128, 128, 255, 0)).all()
        # mag 0 otherwise only for a mean weighted vector shorter than half a step.
        small = np.linalg.norm(sums, axis=-1) < 0.5 * 127 * fh * fw * (1 + 1e-6)
        assert (small[(level[..., 3] == 0) & ~cancelled]).all()
    assert all(np.isfinite(level).all() for level in floats)
    assert all(((b.astype(int) + i) == 128).all() for b, i in zip(bumps, inverted, strict=True))


@SETTINGS
@given(log_scale=st.floats(-5, 5), log_ratio=st.floats(-4, 1), spindle_or_sphere=st.booleans(),
       rings=st.integers(3, 64), sides_=st.integers(3, 64),
       azimuth=st.floats(-180, 180), elevation=st.floats(-90, 90),
       log_distance=st.floats(-3, 1.5))
def test_any_valid_torus_has_orthonormal_frames_inside_the_clip_planes(
        log_scale, log_ratio, spindle_or_sphere, rings, sides_, azimuth, elevation,
        log_distance):
    k = 10.0 ** log_scale
    R = 0.0 if spindle_or_sphere and log_ratio > 0.5 else k
    r = k * 10.0 ** log_ratio
    mesh = torus(R, r, rings, sides_)
    n, t, b = (np.asarray(x, np.float64) for x in (mesh.normal, mesh.tangent, mesh.binormal))
    assert np.isfinite(mesh.interleaved()).all()
    for x, y in ((n, t), (n, b), (t, b)):
        assert np.abs(np.sum(x * y, axis=1)).max() <= 1e-6
    for v in (n, t, b):
        assert np.abs(np.linalg.norm(v, axis=1) - 1).max() <= 1e-6
    assert np.abs(np.cross(t, b) - n).max() <= 2e-6
    scene = Scene(major_radius=R, minor_radius=r, rings=rings, sides=sides_,
                  camera_distance=(R + r) * 10.0 ** log_distance, camera_azimuth=azimuth,
                  camera_elevation=elevation, light=(1.2 * k, 2.2 * k, 3.4 * k))
    near, far = scene.clip_planes()
    eye = scene.eye_model_space()
    distance = np.linalg.norm(mesh.position.astype(np.float64) - eye, axis=1)
    slack = 1e-6 * (R + r)  # float32 vertex positions
    assert 0 < near <= distance.min() + slack and distance.max() <= far
    assert np.isfinite(scene.projection_matrix() @ scene.modelview_matrix()).all()


magnitudes = st.floats(-14, 30)
directions = hnp.arrays(np.float64, 3, elements=st.floats(-1, 1))

NORMALIZE_VS = """
in vec3 in_v;
out vec3 v_unit;
void main() { v_unit = safe_normalize(in_v); }
"""


@SETTINGS
@given(vectors=st.lists(st.tuples(directions, magnitudes), min_size=1, max_size=32))
def test_normalize_is_scale_free_on_the_cpu_and_the_gpu(renderer, vectors):
    from bumpdemo.gl.context import make_current
    from bumpdemo.gl.programs import preprocess

    v = np.array([d * 10.0 ** e for d, e in vectors], np.float32)
    biggest = np.abs(v.astype(np.float64)).max(axis=-1)
    assume(not np.any(np.abs(biggest / ZERO_LENGTH - 1) < 1e-6))  # float32 vs float64 there
    cpu = normalize(v.astype(np.float64))
    zero = biggest <= ZERO_LENGTH
    assert (cpu[zero] == 0).all()
    assert np.abs(np.linalg.norm(cpu[~zero], axis=-1) - 1).max(initial=0) <= 1e-12
    make_current(renderer.ctx)
    renderer.framebuffer((1, 1)).use()  # surfaceless EGL: transform feedback needs an FBO
    ctx = renderer.ctx
    body, _ = preprocess("common/lighting.glsl")
    prog = ctx.program(vertex_shader="#version 330 core\n" + body + NORMALIZE_VS,
                       varyings=("v_unit",))
    src = ctx.buffer(v.tobytes())
    out = ctx.buffer(reserve=v.nbytes)
    vao = ctx.vertex_array(prog, [(src, "3f", "in_v")])
    try:
        vao.transform(out, vertices=len(v))
        gpu = np.frombuffer(out.read(), np.float32).reshape(-1, 3)
    finally:
        for obj in (vao, out, src, prog):
            obj.release()
    np.testing.assert_allclose(gpu, cpu, atol=1e-6)


@settings(max_examples=6, deadline=None)
@given(seed=st.integers(1000, 2**31 - 1))
def test_random_combiner_setups_agree_on_gpu_and_in_numpy(renderer, seed):
    import zlib

    from bumpdemo.combiners import evaluate
    from bumpdemo.gl.context import make_current
    from tests.helpers import random_config, random_registers
    from tests.helpers import render as render_combiners

    make_current(renderer.ctx)
    config = random_config(seed)
    regs = random_registers(np.random.default_rng(zlib.crc32(str(seed).encode())))
    gpu = render_combiners(renderer.ctx, config, regs)
    np.testing.assert_allclose(gpu, evaluate(config, regs), atol=1e-4, rtol=0)
