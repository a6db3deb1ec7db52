"""Headless contexts: EGL and OSMesa both work and render the same picture."""

from __future__ import annotations

import numpy as np
import pytest

from bumpdemo import Scene
from bumpdemo.errors import BackendUnavailable
from bumpdemo.gl.context import context_backend, create_headless_context
from tests.conftest import require_backend
from tests.imagecompare import compare_images


@pytest.mark.parametrize("backend", ["egl", "osmesa"])
def test_backend_gives_core_33_context(backend):
    with require_backend(backend) as r:
        assert r.ctx.version_code >= 330
        assert context_backend(r.ctx) == backend
        assert "core" in r.ctx.info["GL_VERSION"].lower() or r.ctx.version_code >= 330


@pytest.mark.parametrize("technique", ["wireframe", "textured"])
def test_egl_and_osmesa_render_the_same_image(technique):
    scene = Scene()
    with require_backend("egl") as r:
        a = r.render(scene, technique, (160, 120))
    with require_backend("osmesa") as r:
        b = r.render(scene, technique, (160, 120))
    assert a.std() > 2
    result = compare_images(a, b)
    assert result.ok, result.summary


def test_unknown_backend_is_a_one_line_error():
    with pytest.raises(BackendUnavailable, match="unknown GL backend 'vulkan'"):
        create_headless_context("vulkan")


def test_failure_names_every_backend_and_the_fix(monkeypatch):
    import bumpdemo.gl.context as context

    def broken(name):
        raise OSError(f"lib{name} not found")

    monkeypatch.setattr(context, "_create", broken)
    with pytest.raises(BackendUnavailable) as info:
        context.create_headless_context("auto")
    msg = str(info.value)
    assert "\n" not in msg
    for needle in ("egl: libegl not found", "osmesa: libosmesa not found", "libosmesa6",
                   "libegl1"):
        assert needle in msg


def test_render_is_deterministic(renderer):
    a = renderer.render(Scene(), "textured", (96, 96))
    b = renderer.render(Scene(), "textured", (96, 96))
    assert np.array_equal(a, b)


@pytest.mark.parametrize("size", ["64", (64.0, 64), (True, 8), (8,), None, (2**70, 8)])
def test_render_size_must_be_two_integers(renderer, size):
    from bumpdemo.errors import BumpdemoError

    with pytest.raises(BumpdemoError, match="size"):
        renderer.render(Scene(), "wireframe", size)


def test_a_closed_renderer_says_so_and_closes_once():
    from bumpdemo.errors import BumpdemoError

    with require_backend("auto") as r:
        r.render(Scene(), "wireframe", (8, 8))
    r.close()  # a second close does nothing
    with pytest.raises(BumpdemoError, match="this Renderer is closed"):
        r.render(Scene(), "wireframe", (8, 8))
