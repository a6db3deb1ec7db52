"""``--environment PATH``: folders of six faces, crosses and sphere maps read in the GL
cube-map convention, and every bad image refused in one line (no GL here but the CLI)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from bumpdemo.errors import BumpdemoError
from bumpdemo.maps.cubemap import face_directions
from bumpdemo.maps.environment import (
    FACE_NAMES,
    HORIZONTAL_CROSS,
    VERTICAL_CROSS,
    read_environment,
    sample,
    sphere_coords,
)
from bumpdemo.scene import Scene
from tests.helpers import assert_one_line_error, run_bumpdemo

N = 8


def marked_faces(n: int = N) -> np.ndarray:
    """uint8 (6, n, n, 3): face k's colour is (40k, 255 − 40k, 0) with blue = the row
    (so each face says which it is and which way is up)."""
    faces = np.zeros((6, n, n, 3), np.uint8)
    for k in range(6):
        faces[k, ..., 0] = 40 * k
        faces[k, ..., 1] = 255 - 40 * k
        faces[k, ..., 2] = (np.arange(n) * (255 // (n - 1)))[:, None]
    return faces


def write_folder(folder: Path, faces: np.ndarray, names: tuple[str, ...] = FACE_NAMES[0],
                 suffix: str = ".png") -> Path:
    folder.mkdir(exist_ok=True)
    for name, face in zip(names, faces, strict=True):
        Image.fromarray(face).save(folder / f"{name}{suffix}")
    return folder


def cross(faces: np.ndarray, vertical: bool) -> np.ndarray:
    n = faces.shape[1]
    layout = VERTICAL_CROSS if vertical else HORIZONTAL_CROSS
    image = np.zeros(((4 if vertical else 3) * n, (3 if vertical else 4) * n, 3), faces.dtype)
    for k, (row, col) in enumerate(layout):
        face = faces[k][::-1, ::-1] if vertical and k == 5 else faces[k]
        image[row * n:(row + 1) * n, col * n:(col + 1) * n] = face
    return image


@pytest.mark.parametrize("names", FACE_NAMES, ids=lambda n: n[0])
def test_a_folder_of_six_faces_is_read_in_gl_order(tmp_path, names):
    faces = marked_faces()
    env = read_environment(write_folder(tmp_path / "env", faces, names, ".PNG"))
    assert env.faces is not None and env.faces.shape == (6, N, N, 3)
    assert np.array_equal(np.round(env.faces * 255).astype(np.uint8), faces)


def test_faces_follow_the_gl_convention_top_row_up():
    """+X's face: the direction (1, y, 0) reads the top rows for y > 0 (t' = −y), the
    face's centre column; the six axes read their own faces' centres."""
    faces = marked_faces()
    from bumpdemo.maps.environment import Environment

    env = Environment("t", faces=faces.astype(np.float32) / 255)
    axes = np.array([(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)], float)
    got = sample(env, axes)
    assert np.allclose(got[:, 0] * 255, 40 * np.arange(6), atol=1e-6)
    up, down = sample(env, np.array([(1.0, 0.9, 0.0), (1.0, -0.9, 0.0)]))
    assert up[2] < 0.15 < 0.85 < down[2]  # blue counts rows: row 0 (top) is up


@pytest.mark.parametrize("vertical", [False, True], ids=["horizontal", "vertical"])
def test_a_cross_gives_the_folder_s_faces(tmp_path, vertical):
    faces = marked_faces()
    path = tmp_path / "cross.png"
    Image.fromarray(cross(faces, vertical)).save(path)
    env = read_environment(path)
    assert env.faces is not None
    assert np.array_equal(np.round(env.faces * 255).astype(np.uint8), faces)


def test_a_cross_s_faces_meet_along_their_shared_edges():
    """Faces holding their texels' directions (d/2 + ½), cut into both crosses: the
    texels on either side of every seam inside a cross look along directions less
    than two texels (2·2/n rad) apart, so the layouts tile the sphere."""
    n = 32
    d = face_directions(n).astype(np.float64)
    d /= np.linalg.norm(d, axis=-1, keepdims=True)
    for vertical in (False, True):
        image = cross((d * 0.5 + 0.5).astype(np.float32), vertical) * 2 - 1  # type: ignore[arg-type]
        layout = VERTICAL_CROSS if vertical else HORIZONTAL_CROSS
        cells = {cell for cell in layout}
        seams = 0
        for row, col in cells:
            for dr, dc in ((0, 1), (1, 0)):
                if (row + dr, col + dc) not in cells:
                    continue
                if dc:
                    a, b = image[row * n:(row + 1) * n, (col + 1) * n - 1], \
                        image[row * n:(row + 1) * n, (col + 1) * n]
                else:
                    a, b = image[(row + 1) * n - 1, col * n:(col + 1) * n], \
                        image[(row + 1) * n, col * n:(col + 1) * n]
                cos = (a * b).sum(-1) / np.linalg.norm(a, axis=-1) / np.linalg.norm(b, axis=-1)
                assert np.arccos(np.clip(cos, -1, 1)).max() < 2 * 2 / n, (vertical, row, col)
                seams += 1
        assert seams == 5


def test_a_square_image_is_a_sphere_map_in_gl_s_convention(tmp_path):
    rgb = np.zeros((16, 16, 3), np.uint8)
    rgb[:8, :, 0] = 255  # the top half red: directions with y > 0 (t > ½)
    path = tmp_path / "sphere.png"
    Image.fromarray(rgb).save(path)
    env = read_environment(path)
    assert env.sphere is not None and env.faces is None
    st = sphere_coords(np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0]]))
    assert np.allclose(st, [[0.5, 0.5], [0.5, 0.5 + 1 / (2 * np.sqrt(2))]])
    up, down = sample(env, np.array([(0.0, 0.6, 0.8), (0.0, -0.6, 0.8)]))
    assert up[0] == 1.0 and down[0] == 0.0


# ---- bad images: one line each ---------------------------------------------------
def test_the_wrong_aspect_is_one_line(tmp_path):
    path = tmp_path / "wide.png"
    Image.fromarray(np.zeros((30, 50, 3), np.uint8)).save(path)
    with pytest.raises(BumpdemoError, match=r"50x30, the wrong aspect: give a 4:3 horizontal"):
        read_environment(path)


def test_faces_of_different_sizes_are_one_line(tmp_path):
    faces = marked_faces()
    folder = write_folder(tmp_path / "env", faces)
    Image.fromarray(np.zeros((4, 4, 3), np.uint8)).save(folder / "nz.png")
    with pytest.raises(BumpdemoError, match=r"faces of different sizes \(.*nz\.png 4\)"):
        read_environment(folder)


def test_a_non_square_face_is_one_line(tmp_path):
    folder = write_folder(tmp_path / "env", marked_faces())
    Image.fromarray(np.zeros((8, 6, 3), np.uint8)).save(folder / "py.png")
    with pytest.raises(BumpdemoError, match=r"py\.png: cube-map face is 6x8, not square"):
        read_environment(folder)


def test_a_folder_missing_faces_names_them(tmp_path):
    folder = write_folder(tmp_path / "env", marked_faces())
    (folder / "ny.png").unlink()
    with pytest.raises(BumpdemoError, match=r"lacks face ny; it needs all of px, nx"):
        read_environment(folder)
    empty = tmp_path / "empty"
    empty.mkdir()
    with pytest.raises(BumpdemoError, match=r"no cube-map faces in the folder"):
        read_environment(empty)


@pytest.mark.parametrize("shape", [(30, 50), "uneven", "non-square"])
def test_the_command_line_refuses_a_bad_environment_in_one_line(tmp_path, shape):
    if shape == "uneven":
        target = write_folder(tmp_path / "env", marked_faces())
        Image.fromarray(np.zeros((4, 4, 3), np.uint8)).save(target / "px.png")
        needle = "faces of different sizes"
    elif shape == "non-square":
        target = write_folder(tmp_path / "env", marked_faces())
        Image.fromarray(np.zeros((8, 4, 3), np.uint8)).save(target / "px.png")
        needle = "not square"
    else:
        target = tmp_path / "wide.png"
        Image.fromarray(np.zeros((*shape, 3), np.uint8)).save(target)
        needle = "the wrong aspect"
    proc = run_bumpdemo("shot", "-t", "reflect", "-s", "16", "-o", tmp_path / "x.png",
                        "--environment", target)
    assert_one_line_error(proc, needle)
    scene_file = tmp_path / "s.toml"
    scene_file.write_text(f'environment = "{target}"\n')
    proc = run_bumpdemo("shot", "-t", "reflect", "-s", "16", "-o", tmp_path / "x.png",
                        "--scene", scene_file)
    assert_one_line_error(proc, needle)


def test_the_api_takes_a_path_or_an_array():
    assert Scene(environment="some/folder").environment == "some/folder"
    assert Scene(environment=np.zeros((6, 8, 3))).environment.shape == (6, 8, 3)
    assert Scene().environment is None  # the generated sky
    env = read_environment(cross(marked_faces(), vertical=False))
    assert env.faces is not None and env.faces.shape == (6, N, N, 3)
