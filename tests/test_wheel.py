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
from pathlib import Path

import numpy as np
from PIL import Image

ROOT = Path(__file__).resolve().parents[1]


def test_wheel_install_renders_a_shot(tmp_path):
    dist = tmp_path / "dist"
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation",
                    "-q", "-w", str(dist), str(ROOT)], check=True, timeout=120)
    wheel = next(dist.glob("bumpdemo-*.whl"))
    import bumpdemo

    assert wheel.name.startswith(f"bumpdemo-{bumpdemo.__version__}-")  # hatchling read it
    import zipfile

    names = zipfile.ZipFile(wheel).namelist()
    assert "bumpdemo/_data/shaders/common/transform.glsl" in names
    assert any(n.startswith("bumpdemo/_data/assets/") and n.endswith(".png") for n in names)

    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True)
    py = venv / "bin" / "python"
    subprocess.run([sys.executable, "-m", "pip", "--python", str(py), "install", "-q",
                    "--no-deps", "--no-index", str(wheel)], check=True, timeout=120)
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
