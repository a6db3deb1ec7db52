"""A non-editable wheel install finds its shaders and assets and renders a shot.

The wheel is built from the checkout, installed into a fresh virtual environment in
a temporary folder (dependencies are borrowed from the test environment through a
.pth file, so no network is needed), and run from a folder outside the checkout.
"""

from __future__ import annotations

import os
import site
import subprocess
import sys
import sysconfig
import venv as venv_module
from pathlib import Path

import numpy as np
from PIL import Image

ROOT = Path(__file__).resolve().parents[1]


def test_wheel_install_renders_a_shot(tmp_path, monkeypatch):
    # The wheel from the build backend's PEP 517 hook, called here as pip (without
    # build isolation) calls it in a process of its own; pip then installs it.
    from hatchling.build import build_wheel

    dist = tmp_path / "dist"
    monkeypatch.chdir(ROOT)
    wheel = dist / build_wheel(str(dist))
    monkeypatch.undo()
    import bumpdemo

    assert wheel.name.startswith(f"bumpdemo-{bumpdemo.__version__}-")  # hatchling read it
    import zipfile

    names = zipfile.ZipFile(wheel).namelist()
    assert "bumpdemo/_data/shaders/common/transform.glsl" in names
    assert any(n.startswith("bumpdemo/_data/assets/") and n.endswith(".png") for n in names)

    venv = tmp_path / "venv"
    venv_module.create(venv, with_pip=False)
    py = venv / "bin" / "python"
    # --no-compile: the shot below compiles what it imports anyway; pip's byte-compiling
    # of every installed file was 0.5-0.7 s of this test.
    subprocess.run([sys.executable, "-m", "pip", "--python", str(py), "install", "-q",
                    "--no-deps", "--no-index", "--no-compile", str(wheel)], check=True,
                   timeout=120)
    # Dependencies (numpy, moderngl, pillow, glfw) come from this environment. A .pth
    # path line does not process that folder's own .pth files, so the checkout's
    # editable hook stays out.
    new_site = subprocess.run([str(py), "-c", "import sysconfig;print(sysconfig.get_paths()"
                               "['purelib'])"], capture_output=True, text=True,
                              check=True).stdout.strip()
    ours = {sysconfig.get_paths()["purelib"], *site.getsitepackages()}
    Path(new_site, "_deps_from_test_env.pth").write_text("\n".join(sorted(ours)) + "\n")

    run_dir = tmp_path / "elsewhere"
    run_dir.mkdir()
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    where = subprocess.run([str(py), "-c", "import bumpdemo;print(bumpdemo.__file__)"],
                           capture_output=True, text=True, cwd=run_dir, env=env, check=True)
    assert Path(where.stdout.strip()).is_relative_to(venv), where.stdout
    proc = subprocess.run([str(venv / "bin" / "bumpdemo"), "shot", "--technique", "textured",
                           "--size", "64x64", "--out", "shot.png"], capture_output=True,
                          text=True, cwd=run_dir, env=env, timeout=120)
    assert proc.returncode == 0, proc.stderr
    img = np.asarray(Image.open(run_dir / "shot.png"))
    assert img.shape == (64, 64, 3) and img.std() > 5
