"""``--normalmap`` drawn (issue 36, item 1): a normal map made from a height field
looks like that height field with every technique, and gl/dx agree once green is
flipped.

Tolerances, on 8-bit frames of the torus at 128² (measured: perpixel max 1, RMSE
0.12; reference 2, 0.12; emboss 2, 0.23; dot3 3, 0.04): perpixel, reference and emboss
within 3 levels everywhere, RMSE under 0.35; dot3 within 2 levels on 99.9 % of the
pixels and 4 on all (its 8-bit normals are re-encoded from the decoded file, which
moves a few codes by one); textured the same frame (it has no bumps).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from bumpdemo import Scene
from bumpdemo.maps.heightfield import load_heightfield
from bumpdemo.maps.images import encode_png
from bumpdemo.maps.normalmap import normal_map

SIZE = (128, 128)
GREY = np.full((4, 4, 3), 200, np.uint8)  # the colour a normal map alone gets


@pytest.fixture(scope="module")
def bricks_normals(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The normal map ``bumpdemo normalmap bricks`` writes, as a file."""
    path = tmp_path_factory.mktemp("normals") / "bricks_normal.png"
    path.write_bytes(encode_png(normal_map(load_heightfield("bricks"), 4.0).rgb, flip=True))
    return path


def difference(renderer, technique: str, a: Scene, b: Scene) -> np.ndarray:  # noqa: ANN001
    return np.abs(renderer.render(a, technique, SIZE).astype(int)
                  - renderer.render(b, technique, SIZE).astype(int))


@pytest.mark.parametrize("technique", ["perpixel", "reference", "emboss", "dot3", "textured"])
def test_a_normal_map_looks_like_the_height_field_it_was_made_from(
        renderer, bricks_normals: Path, technique: str) -> None:  # noqa: ANN001
    from_heights = Scene(heightfield="bricks", texture=GREY)
    from_file = Scene(normalmap=bricks_normals)
    d = difference(renderer, technique, from_file, from_heights)
    if technique == "textured":
        assert d.max() == 0
    elif technique == "dot3":
        assert np.mean(d <= 2) >= 0.999 and d.max() <= 4 and np.sqrt(np.mean(d ** 2.0)) < 0.35
    else:
        assert d.max() <= 3 and np.sqrt(np.mean(d ** 2.0)) < 0.35
    # and the bumps are drawn: a flat normal map gives another picture
    if technique != "textured":
        flat = np.zeros((8, 8, 3), np.uint8) + np.array([128, 128, 255], np.uint8)
        assert difference(renderer, technique, from_file,
                          from_file.replace(normalmap=flat)).max() > 40


@pytest.mark.parametrize("technique", ["perpixel", "dot3"])
def test_dx_with_green_flipped_lights_as_gl(renderer, technique: str) -> None:  # noqa: ANN001
    """A synthetic map of slanted stripes (it leans in both x and y), flipped."""
    s, t = np.meshgrid(np.arange(64), np.arange(64))
    lean = np.sin(2 * np.pi * (s + 2 * t) / 16)
    v = np.stack([0.5 * lean, 0.7 * lean, np.ones_like(lean)], axis=-1)
    v /= np.linalg.norm(v, axis=-1, keepdims=True)
    gl_map = np.rint((v + 1) / 2 * 65535).astype(np.uint16)
    dx_map = gl_map.copy()
    dx_map[..., 1] = 65535 - dx_map[..., 1]
    gl_scene = Scene(normalmap=gl_map, light=(-2.0, 3.0, 2.0))
    dx_scene = gl_scene.replace(normalmap=dx_map, normal_convention="dx")
    assert difference(renderer, technique, gl_scene, dx_scene).max() == 0
    # the convention is read: the dx file taken as gl is lit otherwise
    assert difference(renderer, technique, gl_scene,
                      dx_scene.replace(normal_convention="gl")).max() > 40


def test_the_readme_command_draws_a_normal_map_of_ones_own(tmp_path: Path) -> None:
    """README's one command, after docs/normal-maps.md's way of making a map to try."""
    import re
    import shlex

    from PIL import Image

    from tests.helpers import run_bumpdemo

    root = Path(__file__).resolve().parents[1]
    line = next(x for x in re.findall(r"^bumpdemo shot .*$", (root / "README.md").read_text(),
                                      re.M) if "--normalmap" in x)
    words = shlex.split(line, comments=True)
    made = run_bumpdemo("normalmap", "bricks", words[words.index("--normalmap") + 1],
                        cwd=tmp_path)
    assert made.returncode == 0, made.stderr
    proc = run_bumpdemo(*words[1:], "--size", "64x64", cwd=tmp_path)
    assert proc.returncode == 0 and proc.stderr == "", proc.stderr
    with Image.open(tmp_path / words[words.index("--out") + 1]) as img:
        assert img.size == (64, 64) and np.asarray(img).std() > 10


def test_a_scene_file_names_the_map_relative_to_itself(renderer, tmp_path: Path,  # noqa: ANN001
                                                        bricks_normals: Path) -> None:
    from PIL import Image

    from tests.helpers import run_bumpdemo

    folder = tmp_path / "scene"
    folder.mkdir()
    (folder / "n.png").write_bytes(bricks_normals.read_bytes())
    (folder / "s.toml").write_text('normalmap = "n.png"\nnormal_convention = "dx"\n')
    proc = run_bumpdemo("shot", "-t", "perpixel", "-s", "64", "--scene", folder / "s.toml",
                        "-o", tmp_path / "x.png")
    assert proc.returncode == 0, proc.stderr
    api = renderer.render(Scene(normalmap=folder / "n.png", normal_convention="dx"),
                          "perpixel", (64, 64))
    with Image.open(tmp_path / "x.png") as img:
        assert np.array_equal(np.asarray(img.convert("RGB")), api)


def test_a_renormalised_map_is_drawn_with_one_warning_line(tmp_path: Path) -> None:
    from bumpdemo.maps.normalmap import encode_normals
    from tests.helpers import run_bumpdemo

    vectors = normal_map(load_heightfield("rivets"), 4.0).vectors.copy()
    vectors[:64] *= 0.85  # a quarter of the rows 15 % short
    (tmp_path / "short.png").write_bytes(encode_png(encode_normals(vectors), flip=True))
    proc = run_bumpdemo("shot", "-t", "all", "-s", "32", "--normalmap", tmp_path / "short.png",
                        "-o", tmp_path / "x.png")
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr.splitlines() == [
        f"bumpdemo: warning: {tmp_path / 'short.png'}: renormalised 16384 of 65536 texels "
        "(25.0%) that were more than 2% from unit length (mean 15.0%, up to 16% off)"]
