"""The pipeline object and the twin feeding the register combiners; the package's layer
(NumPy only: it imports with moderngl and glfw unavailable)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from bumpdemo.combiners import (
    GEFORCE3,
    RGB,
    SIGNED_IDENTITY,
    SPARE0,
    TEXTURE0,
    TEXTURE1,
    UNSIGNED_IDENTITY,
    A,
    B,
    CombinerSetup,
    D,
)
from bumpdemo.texture_shaders import (
    Filter,
    InternalFormat,
    Operation,
    Pipeline,
    Target,
    Texture,
    run_pipeline,
    stages,
)

ROOT = Path(__file__).resolve().parents[1]


def dot3_combiners():
    """spare0 = TEXTURE0 · TEXTURE1 (signed identity: signed registers as they are);
    the final combiner's D = spare0, so rgb = max(0, dot)."""
    cfg = CombinerSetup(GEFORCE3)
    cfg.input(0, RGB, A, TEXTURE0, SIGNED_IDENTITY, RGB)
    cfg.input(0, RGB, B, TEXTURE1, SIGNED_IDENTITY, RGB)
    cfg.output(0, RGB, ab=SPARE0, ab_dot=True)
    cfg.final_input(D, SPARE0, UNSIGNED_IDENTITY, RGB)
    return cfg.build()


def test_signed_texture_results_reach_the_combiners_signed():
    normal = Texture(Target.TEXTURE_2D, InternalFormat.SIGNED_RGB8,
                     (np.tile([0.6, 0.0, -0.8], (2, 2, 1)),), mag_filter=Filter.NEAREST)
    light = "light-map"  # a name the drawer resolves
    resolved = Texture(Target.TEXTURE_2D, InternalFormat.SIGNED_RGB8,
                       (np.tile([0.0, 0.6, -0.8], (2, 2, 1)),), mag_filter=Filter.NEAREST)
    pipe = Pipeline(stages(Operation.TEXTURE_2D, Operation.TEXTURE_2D), dot3_combiners(),
                    (normal, light, None, None))
    texcoords = np.full((3, 4, 4), 0.5)
    twin, final = run_pipeline(pipe, texcoords, resolve={light: resolved}.__getitem__)
    np.testing.assert_allclose(twin.rgba[:, 0, :3], [[0.6, 0.0, -0.8]] * 3)
    # (0.6, 0, -0.8)·(0, 0.6, -0.8) = 0.64; had the negative z been clamped away: 0
    assert final is not None
    np.testing.assert_allclose(final[:, :3], 0.64)
    with pytest.raises(ValueError, match="resolve="):
        run_pipeline(pipe, texcoords)


def test_a_pipeline_binds_four_units():
    with pytest.raises(ValueError, match="4 units"):
        Pipeline(textures=(None,))
    with pytest.raises(TypeError, match="a Texture, a map name or None"):
        Pipeline(textures=(None, None, 3, None))
    assert Pipeline().combiners is None and not Pipeline().texture_shaders.enabled


def test_the_package_needs_no_gl():
    code = ("import sys; sys.modules['moderngl'] = None; sys.modules['glfw'] = None\n"
            "import bumpdemo.texture_shaders as t, numpy as np\n"
            "r = t.run(t.stages(t.Operation.PASS_THROUGH), np.zeros((2, 4, 4)), [None] * 4)\n"
            "print('ok', r.rgba.shape)")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          cwd=ROOT, timeout=60)
    assert proc.returncode == 0 and proc.stdout.startswith("ok"), proc.stderr[-2000:]
