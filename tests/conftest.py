"""Shared test fixtures: GL contexts, renderers and the golden-image check.

GL tests need EGL or OSMesa. Without them a test is skipped on a developer's
machine, but *fails* when ``CI=true``: CI installs both, so a missing backend there
is a broken CI, not a reason to skip.
"""

from __future__ import annotations

import atexit
import compileall
import importlib.util
import os
import shutil
import signal
import sys
import tempfile
from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from bumpdemo.errors import BackendUnavailable
from bumpdemo.gl.context import make_current
from bumpdemo.maps.images import encode_png, write_png
from bumpdemo.rendering import Renderer
from tests.helpers import golden_renderer_problem, start_xvfb, stop
from tests.imagecompare import GOLDEN_TOLERANCE, Tolerance, compare_images, diff_image

# Before hypothesis is imported: pytest's assertion rewriting keeps each module it
# rewrites in __pycache__ only while bytecode writing is on, and rewrites them all again
# in every session otherwise (PYTHONDONTWRITEBYTECODE=1 on this project's machines). It
# rewrites the test modules, imported after this file, and every module of a pytest
# plugin's distribution too: hypothesis is 87 of them, 3.6 s in each xdist worker.
sys.dont_write_bytecode = False


def _hypothesis_profiles() -> None:
    """Property tests explore new examples on a developer's machine; in CI they replay a
    fixed set, so that a submission's result does not depend on the draw."""
    from hypothesis import settings  # only now: see sys.dont_write_bytecode above

    settings.register_profile("ci", derandomize=True, print_blob=True)
    if os.environ.get("CI") == "true":
        settings.load_profile("ci")


_hypothesis_profiles()

# Never the user's real cache of built maps: one fresh folder for this test session, in
# the environment so that every subprocess a test starts inherits it too (and an
# inherited BUMPDEMO_CACHE=off does not hide the cache from the tests that need it).
TEST_CACHE = Path(tempfile.mkdtemp(prefix="bumpdemo-test-cache-"))
os.environ["BUMPDEMO_CACHE_DIR"] = str(TEST_CACHE / "bumpdemo")
# Mesa keeps its compiled shaders in $XDG_CACHE_HOME/mesa_shader_cache; pointing
# XDG_CACHE_HOME at the fresh folder would hide that cache too, and llvmpipe would JIT
# every shader variant again (50-90 ms each, hundreds of them: a third of the suite).
# MESA_SHADER_CACHE_DIR keeps Mesa where it was (it appends mesa_shader_cache itself).
os.environ.setdefault("MESA_SHADER_CACHE_DIR", os.environ.get("XDG_CACHE_HOME")
                      or str(Path.home() / ".cache"))
os.environ["XDG_CACHE_HOME"] = str(TEST_CACHE)
os.environ.pop("BUMPDEMO_CACHE", None)
atexit.register(shutil.rmtree, TEST_CACHE, ignore_errors=True)

# Where the environment sets PYTHONDONTWRITEBYTECODE (this project's machines do),
# every `python -m bumpdemo` a test starts would compile the package from source again
# (0.1-0.3 s each). Compile it once per session; py_compile writes each file atomically,
# so the xdist workers doing the same at once is safe, and up-to-date files are skipped.
for _package in ("bumpdemo", "tests"):
    compileall.compile_dir(Path(__file__).resolve().parents[1] / _package, quiet=1)


def pytest_configure(config: pytest.Config) -> None:
    """Let Ctrl-C reach the processes the tests start."""
    # A suite started as a background job (`pytest &` in a script: no job control)
    # inherits SIGINT ignored, and so would every process a test starts (an ignored
    # signal stays ignored across exec): the Ctrl-C tests would see a command run on.
    if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
        signal.signal(signal.SIGINT, signal.default_int_handler)


GOLDEN_DIR = Path(__file__).parent / "golden"
FAILURE_DIR = Path(__file__).parent / "_failures"
IN_CI = os.environ.get("CI") == "true"


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption("--update-goldens", action="store_true", default=False,
                     help="rewrite tests/golden/*.png from the current renders (review them!)")


def require_backend(backend: str = "auto") -> Renderer:
    """A headless renderer on ``backend``, or skip (fail under CI=true)."""
    try:
        return Renderer(backend=backend)
    except BackendUnavailable as exc:
        if IN_CI:
            pytest.fail(f"GL backend {backend} missing in CI: {exc}")
        pytest.skip(f"GL backend {backend} unavailable: {exc}")


@pytest.fixture(scope="session")
def make_renderer() -> Callable[..., Renderer]:
    """``make_renderer(backend="auto")``: a new headless renderer (the caller closes it),
    or skip (fail under CI=true)."""
    return require_backend


@pytest.fixture(scope="session")
def renderer() -> Iterator[Renderer]:
    """One shared headless renderer (EGL, else OSMesa) for the whole session."""
    r = require_backend("auto")
    yield r
    r.close()


@pytest.fixture
def gl_ctx(renderer):  # noqa: ANN001, ANN201
    """The shared renderer's moderngl context, current, with a 1×1 framebuffer bound.

    Made current for each test because other tests create and release contexts of
    their own. A bound framebuffer is needed even for transform feedback: a
    surfaceless EGL context has no default one (GL_INVALID_FRAMEBUFFER_OPERATION).
    """
    make_current(renderer.ctx)
    renderer.framebuffer((1, 1)).use()
    return renderer.ctx


@pytest.fixture
def golden(request: pytest.FixtureRequest, renderer: Renderer) -> Callable[..., None]:
    """``golden(name, image)``: compare with tests/golden/<name>.png (see imagecompare).

    Skips (with the renderer's name) where the goldens' rasteriser is not the one here.
    """
    update = request.config.getoption("--update-goldens")
    problem = golden_renderer_problem(renderer.ctx)
    if problem and not update:
        pytest.skip(problem)

    def check(name: str, image: np.ndarray, tol: Tolerance = GOLDEN_TOLERANCE) -> None:
        path = GOLDEN_DIR / f"{name}.png"
        assert image.dtype == np.uint8 and image.ndim == 3
        assert image.std() > 2.0, f"{name}: the render is a flat image (black?) — not a test"
        if update:
            path.write_bytes(encode_png(image, flip=False))
            return
        assert path.exists(), f"no golden {path}; run pytest --update-goldens and review it"
        expected = np.asarray(Image.open(path).convert("RGB"))
        result = compare_images(image, expected, tol)
        if not result.ok:
            FAILURE_DIR.mkdir(exist_ok=True)
            files = {kind: FAILURE_DIR / f"{name}_{kind}.png" for kind in
                     ("actual", "expected", "diff")}
            write_png(files["actual"], image, flip=False)
            write_png(files["expected"], expected, flip=False)
            if image.shape == expected.shape:
                write_png(files["diff"], diff_image(image, expected), flip=False)
            pytest.fail(f"{name}: {result.summary}; see {', '.join(map(str, files.values()))}")

    return check


def need(what: str) -> None:
    if IN_CI:
        pytest.fail(f"{what} (CI must provide it: see tools/bootstrap.sh)")
    pytest.skip(what)


@pytest.fixture(scope="module")
def display() -> Iterator[str]:
    """A private Xvfb server ``-screen 0 800x600x24``; stopped after the module."""
    missing = [tool for tool in ("Xvfb", "xdotool") if shutil.which(tool) is None]
    if missing:
        need(f"{' and '.join(missing)} not installed (apt-get install xvfb xdotool)")
    if importlib.util.find_spec("glfw") is None:
        need("the glfw Python package is not installed")
    try:
        proc, name = start_xvfb()
    except RuntimeError as exc:
        pytest.fail(str(exc))
    try:
        yield name
    finally:
        stop(proc)


@pytest.fixture
def noise_png(tmp_path: Path) -> Path:
    """A 16×16 grey PNG of seeded noise (the hostile tests' height field)."""
    path = tmp_path / "h.png"
    rng = np.random.default_rng(12)
    Image.fromarray(rng.integers(0, 256, (16, 16), dtype=np.uint8)).save(path)
    return path
