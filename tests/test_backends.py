"""Headless contexts: EGL and OSMesa both work and render the same picture."""

from __future__ import annotations

import numpy as np
import pytest

from bumpdemo import Scene
from bumpdemo.errors import BackendUnavailable
from bumpdemo.gl.context import context_backend, create_headless_context
from tests.helpers import display_env
from tests.imagecompare import compare_images


@pytest.mark.parametrize("backend", ["egl", "osmesa"])
def test_backend_gives_core_33_context(make_renderer, backend):
    with make_renderer(backend) as r:
        assert r.ctx.version_code >= 330
        assert context_backend(r.ctx) == backend
        assert "core" in r.ctx.info["GL_VERSION"].lower() or r.ctx.version_code >= 330


@pytest.mark.parametrize("technique", ["wireframe", "textured"])
def test_egl_and_osmesa_render_the_same_image(make_renderer, technique):
    scene = Scene()
    with make_renderer("egl") as r:
        a = r.render(scene, technique, (160, 120))
    with make_renderer("osmesa") as r:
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


def test_a_closed_renderer_says_so_and_closes_once(make_renderer):
    from bumpdemo.errors import BumpdemoError

    with make_renderer("auto") as r:
        r.render(Scene(), "wireframe", (8, 8))
    r.close()  # a second close does nothing
    for use in (lambda: r.render(Scene(), "wireframe", (8, 8)), lambda: r.technique("dot3"),
                lambda: r.framebuffer((8, 8))):
        with pytest.raises(BumpdemoError, match="this Renderer is closed"):
            use()


def _hide_egl_and_osmesa(folder):
    """A folder of files named like libEGL and libOSMesa that are not libraries: first on
    LD_LIBRARY_PATH, the dynamic loader finds them before the real ones and fails, as on
    a machine where neither is installed (ctypes.util.find_library still names them)."""
    folder.mkdir()
    for name in ("libEGL.so", "libEGL.so.1", "libOSMesa.so", "libOSMesa.so.6",
                 "libOSMesa.so.8"):
        (folder / name).write_text("hidden by tests/test_backends.py\n")
    return str(folder)


_RENDER = """
import sys, numpy as np
from bumpdemo import Renderer, Scene
from bumpdemo.gl.context import context_backend
with Renderer() as r:
    print(context_backend(r.ctx), r.ctx.version_code)
    np.save(sys.argv[1], r.render(Scene(), "dot3", (128, 96)))
"""


def test_native_context_renders_like_egl_where_egl_and_osmesa_are_missing(display, renderer,
                                                                          tmp_path):
    import subprocess
    import sys

    hidden = _hide_egl_and_osmesa(tmp_path / "hidden")
    env = dict(display_env(display), LD_LIBRARY_PATH=hidden)
    env.pop("BUMPDEMO_BACKEND", None)
    proc = subprocess.run([sys.executable, "-c", _RENDER, str(tmp_path / "native.npy")],
                          env=env, capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    backend, version = proc.stdout.split()
    assert backend == "native" and int(version) >= 330
    native = np.load(tmp_path / "native.npy")
    egl = renderer.render(Scene(), "dot3", (128, 96))
    assert egl.std() > 5
    result = compare_images(native, egl)
    assert result.ok, result.summary
    # With no display either, every backend is named in one line with a fix.
    env.pop("DISPLAY")
    proc = subprocess.run([sys.executable, "-m", "bumpdemo", "shot", "--out", "x.png"],
                          cwd=tmp_path, env=env, capture_output=True, text=True, timeout=60)
    lines = proc.stderr.strip().splitlines()
    assert proc.returncode == 2 and len(lines) == 1, proc.stderr
    for name in ("egl:", "osmesa:", "native:", "glfw:", "DISPLAY"):
        assert name in lines[0], lines[0]
    assert not (tmp_path / "x.png").exists()


def test_fix_is_apt_only_on_debian_like_systems(tmp_path, monkeypatch):
    import bumpdemo.gl.context as context

    debian, fedora = tmp_path / "debian", tmp_path / "fedora"
    debian.write_text('ID=ubuntu\nID_LIKE=debian\n')
    fedora.write_text('ID="fedora"\n')
    assert context.debian_like(debian) and not context.debian_like(fedora)
    monkeypatch.setattr(context, "debian_like", lambda *a: False)
    monkeypatch.setattr(context, "_create", lambda name: (_ for _ in ()).throw(OSError("no")))
    with pytest.raises(BackendUnavailable) as info:
        context.create_headless_context("auto")
    assert "apt-get" not in str(info.value) and "package manager" in str(info.value)


def test_a_named_backend_that_fails_gives_its_own_fix_only(monkeypatch):
    """`--backend glfw` without a display: start an X server, or use auto; not the
    apt-get line of the other backends (installed or not, they were not asked for)."""
    import bumpdemo.gl.context as context

    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.setattr(context, "_create",
                        lambda name: (_ for _ in ()).throw(OSError("no display")))
    with pytest.raises(BackendUnavailable) as info:
        context.create_headless_context("glfw")
    msg = str(info.value)
    assert "apt-get" not in msg and "glfw: no display" in msg, msg
    assert "Xvfb" in msg and "--backend auto" in msg, msg
