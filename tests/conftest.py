"""Shared test fixtures: GL contexts, renderers and the golden-image check.

GL tests need EGL or OSMesa. Without them a test is skipped on a developer's
machine, but *fails* when ``CI=true``: CI installs both, so a missing backend there
is a broken CI, not a reason to skip.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np
import pytest

from bumpdemo.errors import BackendUnavailable
from tests.imagecompare import GOLDEN_TOLERANCE, Tolerance, compare_images, diff_image

GOLDEN_DIR = Path(__file__).parent / "golden"
FAILURE_DIR = Path(__file__).parent / "_failures"
IN_CI = os.environ.get("CI") == "true"


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption("--update-goldens", action="store_true", default=False,
                     help="rewrite tests/golden/*.png from the current renders (review them!)")


def require_backend(backend: str = "auto"):  # noqa: ANN201
    """A headless renderer on ``backend``, or skip (fail under CI=true)."""
    from bumpdemo.gl.renderer import Renderer

    try:
        return Renderer(backend=backend)
    except BackendUnavailable as exc:
        if IN_CI:
            pytest.fail(f"GL backend {backend} missing in CI: {exc}")
        pytest.skip(f"GL backend {backend} unavailable: {exc}")


@pytest.fixture(scope="session")
def renderer() -> Iterator:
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
    from bumpdemo.gl.context import make_current

    make_current(renderer.ctx)
    renderer.framebuffer((1, 1)).use()
    return renderer.ctx


@pytest.fixture
def golden(request: pytest.FixtureRequest) -> Callable[..., None]:
    """``golden(name, image)``: compare with tests/golden/<name>.png (see imagecompare)."""
    from bumpdemo.maps.images import encode_png, write_png

    update = request.config.getoption("--update-goldens")

    def check(name: str, image: np.ndarray, tol: Tolerance = GOLDEN_TOLERANCE) -> None:
        from PIL import Image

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
