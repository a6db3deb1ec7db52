"""GL entry points that draw or read on a given context make that context current first.

The suite shares renderers across tests, and a test may make its own context current in
between; a read-back then must still go to the context whose objects it names.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from bumpdemo.gl.context import make_current
from bumpdemo.gl.ts_cases import build_case
from bumpdemo.gl.ts_harness import Harness
from bumpdemo.gl.ts_sources import map_texture
from bumpdemo.readers import parse_rc
from bumpdemo.scene import Scene
from bumpdemo.techniques.combiner_setup import default_coordinates, read_fragments
from bumpdemo.texture_shaders.formats import InternalFormat as F
from bumpdemo.texture_shaders.pipeline import Pipeline
from bumpdemo.texture_shaders.state import Operation as O
from bumpdemo.texture_shaders.state import stages
from bumpdemo.texture_shaders.texture import Filter, Wrap


def _pipeline(scene: Scene) -> Pipeline:
    state = stages(O.TEXTURE_2D)
    return Pipeline(state, parse_rc("!!RC1.0\nout.rgb = tex0 * col0;\n"),
                    (map_texture("normal-rgb", scene), None, None, None))


def test_read_fragments_after_another_context_was_made_current(renderer, gl_ctx,
                                                                make_renderer):
    scene = Scene()
    pipeline = _pipeline(scene)
    coords = default_coordinates(pipeline.texture_shaders)
    expected = read_fragments(renderer.ctx, renderer.resources, pipeline, coords, scene,
                              (48, 48))
    other = make_renderer()
    try:
        make_current(other.ctx)
        # Objects of its own there, under the same names as the shared renderer's: a
        # thinner torus of as many vertices (a draw on the wrong context reads these).
        other.render(replace(scene, major_radius=0.6, minor_radius=0.1), "dot3", (8, 8))
        got = read_fragments(renderer.ctx, renderer.resources, pipeline, coords, scene,
                             (48, 48))
    finally:
        other.close()
    assert got.texcoords.shape == expected.texcoords.shape
    assert got.texcoords.shape[0] > 0.3 * 48 * 48
    assert np.array_equal(got.units, expected.units)


def test_harness_runs_after_another_context_was_made_current(renderer, gl_ctx,
                                                             make_renderer):
    case = build_case(O.TEXTURE_2D, F.RGBA8, "fetch", seed=3, filter=Filter.LINEAR,
                      wrap=Wrap.REPEAT)
    harness = Harness(renderer.ctx)
    try:
        expected = harness.run(case.pipeline, case.coords)
        other = make_renderer()
        try:
            make_current(other.ctx)
            other.render(Scene(), "dot3", (8, 8))
            got = harness.run(case.pipeline, case.coords)
        finally:
            other.close()
    finally:
        make_current(renderer.ctx)
        harness.release()
    assert np.array_equal(got.units, expected.units)


def test_the_renderers_target_after_another_context_was_made_current(renderer, gl_ctx,
                                                                      make_renderer):
    # report.measure.capture: renderer.framebuffer(size), draw, target.read*()
    scene = Scene()
    fbo = renderer.framebuffer((40, 40))
    renderer.draw(scene, "dot3", fbo, (40, 40))
    expected, covered = renderer.target.read(), renderer.target.read_coverage()
    other = make_renderer()
    try:
        make_current(other.ctx)
        other.render(replace(scene, major_radius=0.6, minor_radius=0.1), "dot3", (40, 40))
        got = renderer.target.read()
        assert np.array_equal(got, expected)
        assert np.array_equal(renderer.target.read_coverage(), covered)
        make_current(other.ctx)
        fbo = renderer.framebuffer((36, 36))  # a new size: made on the renderer's context
        make_current(other.ctx)
        renderer.draw(scene, "dot3", fbo, (36, 36))
        make_current(other.ctx)
        small = renderer.target.read()
    finally:
        other.close()
    assert small.shape == (36, 36, 3)
    assert np.array_equal(small, renderer.render(scene, "dot3", (36, 36)))
