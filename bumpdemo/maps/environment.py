"""The environment ``embm`` and ``reflect`` mirror: a generated sky, or the user's own.

:func:`sky` is the generated one (an analytic function of the world direction, with
the scene's light as its sun); :func:`read_environment` loads ``--environment PATH``:
a folder of six faces, a horizontal or vertical cross, or a sphere map. Faces follow
the GL cube-map convention (docs/techniques.md, "Environment"). NumPy and Pillow only.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import numpy as np

from ..errors import BumpdemoError
from ..files.inputs import display_name
from .cubemap import cube_face_coords, face_directions
from .images import decode, image_bytes, open_image

#: The face file names a folder may hold, in GL order +X, −X, +Y, −Y, +Z, −Z.
FACE_NAMES: tuple[tuple[str, ...], ...] = (("px", "nx", "py", "ny", "pz", "nz"),
                                           ("posx", "negx", "posy", "negy", "posz", "negz"))
#: The image suffixes a face file may have (case does not matter).
FACE_SUFFIXES = (".png", ".jpg", ".jpeg", ".tga", ".bmp", ".tif", ".tiff")
#: The largest face side read (a 1024² cube is 72 MB of float texels).
MAX_FACE = 1024
#: Texels per face side of the generated sky's cube map (the card's copy).
SKY_SIZE = 128

#: Where each face sits in a horizontal cross (4 × 3 faces), by (row, column), GL order;
#: and in a vertical one (3 × 4), where −Z hangs below −Y upside down.
HORIZONTAL_CROSS = ((1, 2), (1, 0), (0, 1), (2, 1), (1, 1), (1, 3))
VERTICAL_CROSS = ((1, 2), (1, 0), (0, 1), (2, 1), (1, 1), (3, 1))

# The generated sky's colours (linear RGB in [0, 1]).
ZENITH = np.array([0.20, 0.40, 0.80])
HORIZON = np.array([0.80, 0.87, 0.96])
GROUND_NEAR = np.array([0.55, 0.50, 0.42])
GROUND_FAR = np.array([0.27, 0.24, 0.20])
SUN_GLOW = np.array([1.0, 0.85, 0.6])
SUN_DISC = np.array([1.0, 0.97, 0.9])


def sun_direction(light: np.ndarray) -> np.ndarray:
    """The sun of the generated sky: the world direction of the scene's light (the sky
    is at infinity, the light seen from the origin); +y for a light at the origin."""
    v = np.asarray(light, dtype=np.float64)
    n = float(np.linalg.norm(v))
    return v / n if n > 0 else np.array([0.0, 1.0, 0.0])


def _smoothstep(a: float, b: float, x: np.ndarray) -> np.ndarray:
    t = np.clip((x - a) / (b - a), 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


def sky(directions: np.ndarray, sun: np.ndarray, light_color: np.ndarray) -> np.ndarray:
    """float64 (..., 3) RGB in [0, 1] of the generated sky along world ``directions``.

    Blue from the horizon to the zenith, brown ground below, blended over ±0.02 of
    the horizon; a glow ``0.6·exp(8(c − 1))`` and a disc (smoothstep of c over
    [0.9965, 0.9990]) about the sun, c = d·sun; all lit by the light's colour (a black
    light, a black sky). Smooth everywhere: shaders/reference/mirror.glsl is its twin.
    """
    d = _unit(directions)
    return _sunlit(d, _sky_base(d), sun, light_color)


def _unit(directions: np.ndarray) -> np.ndarray:
    d = np.asarray(directions, dtype=np.float64)
    return d / np.maximum(np.linalg.norm(d, axis=-1, keepdims=True), 1e-300)


def _sky_base(d: np.ndarray) -> np.ndarray:
    """The sky without its sun along unit directions ``d``: air above, ground below."""
    y = d[..., 1:2]
    up = np.clip(y, 0.0, 1.0)
    down = np.clip(-y, 0.0, 1.0)
    air = HORIZON + (ZENITH - HORIZON) * (up * (2.0 - up))
    ground = GROUND_NEAR + (GROUND_FAR - GROUND_NEAR) * (down * (2.0 - down))
    return ground + (air - ground) * _smoothstep(-0.02, 0.02, y)


def _sunlit(d: np.ndarray, base: np.ndarray, sun: np.ndarray, light_color: np.ndarray
            ) -> np.ndarray:
    """``base`` with the sun's glow and disc added, lit by the light's colour."""
    c = (d @ np.asarray(sun, dtype=np.float64))[..., None]
    glow = 0.6 * np.exp(8.0 * (c - 1.0))
    disc = _smoothstep(0.9965, 0.9990, c)
    lit = (base + glow * SUN_GLOW + disc * SUN_DISC) * np.asarray(light_color, np.float64)
    return np.clip(lit, 0.0, 1.0)


def sky_base(directions: np.ndarray) -> list[np.ndarray]:
    """[unit directions, the sunless sky along them]: what :func:`sunlit_sky` lights,
    kept by a caller whose directions outlive a moving light (embm's sphere map)."""
    d = _unit(directions)
    return [d, _sky_base(d)]


def sunlit_sky(parts: list[np.ndarray], sun: np.ndarray, light_color: np.ndarray
               ) -> np.ndarray:
    """:func:`sky` from :func:`sky_base`'s parts: the same numbers, the sun's terms only."""
    return _sunlit(parts[0], parts[1], sun, light_color)


@cache
def _face_sky(size: int) -> tuple[np.ndarray, np.ndarray]:
    """The cube's unit texel directions and the sunless sky there, kept per size
    (read-only): a moving light recomputes only the sun's terms (21 → 5 ms a face set
    at 128², the viewer's animated light)."""
    d = _unit(face_directions(size).astype(np.float64))
    base = _sky_base(d)
    d.flags.writeable = base.flags.writeable = False
    return d, base


def sky_faces(size: int, sun: np.ndarray, light_color: np.ndarray) -> np.ndarray:
    """float32 (6, size, size, 3): the generated sky sampled at the texel centres."""
    d, base = _face_sky(size)
    return _sunlit(d, base, sun, light_color).astype(np.float32)


@dataclass(frozen=True)
class Environment:
    """A read environment: ``faces`` float32 (6, n, n, 3) in [0, 1], GL order, rows in
    upload order (row 0 at t = 0, the top of the face image); or ``sphere`` float32
    (n, n, 3), GL row order (row 0 at t = 0, the image's bottom). ``source`` names it."""

    source: str
    faces: np.ndarray | None = None
    sphere: np.ndarray | None = None


def _rgb(path: str | os.PathLike[str]) -> np.ndarray:
    """float32 (h, w, 3) in [0, 1], top row first, of an image file (one-line errors)."""
    data = image_bytes(path)
    img = open_image(path, data)
    w, h = img.size
    if max(w, h) > 4 * MAX_FACE:
        img.close()
        raise BumpdemoError(f"{display_name(path)}: environment image is {w}x{h}, above "
                            f"{4 * MAX_FACE} on a side; scale it down")
    rgb = decode(path, img, data, lambda im: np.asarray(im.convert("RGB")))
    return rgb.astype(np.float32) / np.float32(255.0)


def _check_face(name: str, side: int) -> None:
    if side > MAX_FACE:
        raise BumpdemoError(f"{name}: environment faces are {side} texels on a side, above "
                            f"{MAX_FACE}; scale them down")


def _face_files(folder: Path) -> list[Path]:
    """The six face files of ``folder`` (px … nz or posx … negz), in GL order."""
    files = {p.stem.lower(): p for p in folder.iterdir()
             if p.suffix.lower() in FACE_SUFFIXES and p.is_file()}
    for names in FACE_NAMES:
        if any(n in files for n in names):
            missing = [n for n in names if n not in files]
            if missing:
                raise BumpdemoError(
                    f"{folder}: cube-map folder lacks face{'s' if len(missing) > 1 else ''} "
                    f"{', '.join(missing)}; it needs all of {', '.join(names)} (.png, .jpg …)")
            return [files[n] for n in names]
    raise BumpdemoError(f"{folder}: no cube-map faces in the folder; name six images "
                        f"{'/'.join(FACE_NAMES[0])} or {'/'.join(FACE_NAMES[1])} (.png …)")


def faces_from_folder(folder: Path) -> np.ndarray:
    files = _face_files(folder)
    faces = [_rgb(p) for p in files]
    for p, face in zip(files, faces, strict=True):
        h, w = face.shape[:2]
        if h != w:
            raise BumpdemoError(f"{p}: cube-map face is {w}x{h}, not square; every face "
                                "must be n×n")
    sides = {face.shape[0] for face in faces}
    if len(sides) > 1:
        listed = ", ".join(f"{p.name} {f.shape[0]}" for p, f in zip(files, faces, strict=True))
        raise BumpdemoError(f"{folder}: cube-map faces of different sizes ({listed}); make "
                            "them all one size")
    _check_face(str(folder), faces[0].shape[0])
    return np.stack(faces)


def faces_from_cross(name: str, image: np.ndarray) -> np.ndarray:
    """The six faces of a horizontal (4:3) or vertical (3:4) cross image."""
    h, w = image.shape[:2]
    horizontal = w * 3 == h * 4
    cells = (4, 3) if horizontal else (3, 4)  # w·3 = h·4: w = 4m, h = 3m (or 3:4)
    n = w // cells[0]
    _check_face(name, n)
    layout = HORIZONTAL_CROSS if horizontal else VERTICAL_CROSS
    faces = [image[row * n:(row + 1) * n, col * n:(col + 1) * n] for row, col in layout]
    if not horizontal:
        faces[5] = faces[5][::-1, ::-1]  # −Z hangs upside down below −Y
    return np.stack(faces)


def _array_rgb(array: np.ndarray) -> np.ndarray:
    """An image array (h, w[, 3|4]), top row first, uint8 or floats in [0, 1], as RGB."""
    a = np.asarray(array)
    if a.ndim == 2:
        a = np.repeat(a[..., None], 3, axis=2)
    if a.ndim != 3 or a.shape[2] not in (3, 4):
        raise BumpdemoError(f"environment array must be (h, w), (h, w, 3) or (h, w, 4), "
                            f"got {a.shape}")
    a = a[..., :3]
    if a.dtype == np.uint8:
        return a.astype(np.float32) / np.float32(255.0)
    if not np.isfinite(a).all() or a.min() < 0 or a.max() > 1:
        raise BumpdemoError("environment array: float values must be finite in [0, 1]")
    return a.astype(np.float32)


def read_environment(source: str | os.PathLike[str] | np.ndarray) -> Environment:
    """The environment at ``source``: a folder of six faces, or one image whose aspect
    says what it is (4:3 horizontal cross, 3:4 vertical cross, 1:1 sphere map). Any
    other shape, non-square or unequal faces: a one-line :class:`BumpdemoError`."""
    if isinstance(source, np.ndarray):
        name, image = "environment array", _array_rgb(source)
    elif Path(source).is_dir():
        return Environment(display_name(source), faces=faces_from_folder(Path(source)))
    else:
        name, image = display_name(source), _rgb(source)
    h, w = image.shape[:2]
    if w == h:
        _check_face(name, w)
        return Environment(name, sphere=np.ascontiguousarray(image[::-1]))
    if w * 3 == h * 4 or w * 4 == h * 3:
        return Environment(name, faces=faces_from_cross(name, image))
    raise BumpdemoError(f"{name}: environment image is {w}x{h}, the wrong aspect: give a "
                        "4:3 horizontal or 3:4 vertical cross, a square sphere map, or a "
                        "folder of six faces")


def check_environment_path(source: str | os.PathLike[str]) -> None:
    """Refuse a ``--environment`` that cannot be read (the one-line error), as ``--set``
    checks an image field before drawing."""
    read_environment(source)


def sphere_coords(directions: np.ndarray) -> np.ndarray:
    """GL's sphere-map (s, t) of world ``directions`` (..., 3): the map seen from +z,
    ``m = 2·|d + (0, 0, 1)|``, ``(s, t) = (d_x, d_y)/m + ½`` (d unit)."""
    d = np.asarray(directions, dtype=np.float64)
    d = d / np.maximum(np.linalg.norm(d, axis=-1, keepdims=True), 1e-300)
    m = 2.0 * np.sqrt(d[..., 0] ** 2 + d[..., 1] ** 2 + (d[..., 2] + 1.0) ** 2)
    m = np.maximum(m, 1e-300)
    return np.stack([d[..., 0] / m + 0.5, d[..., 1] / m + 0.5], axis=-1)


def bilinear(image: np.ndarray, s: np.ndarray, t: np.ndarray) -> np.ndarray:
    """GL_LINEAR of ``image`` (h, w, c), row 0 at t = 0, at (s, t), clamped to the edge."""
    h, w = image.shape[:2]
    x = np.clip(np.asarray(s) * w - 0.5, 0.0, w - 1.0)
    y = np.clip(np.asarray(t) * h - 0.5, 0.0, h - 1.0)
    x0, y0 = np.floor(x).astype(int), np.floor(y).astype(int)
    x1, y1 = np.minimum(x0 + 1, w - 1), np.minimum(y0 + 1, h - 1)
    fx, fy = (x - x0)[..., None], (y - y0)[..., None]
    img = image.astype(np.float64)
    top = img[y0, x0] * (1 - fx) + img[y0, x1] * fx
    bottom = img[y1, x0] * (1 - fx) + img[y1, x1] * fx
    return top * (1 - fy) + bottom * fy


def sample(environment: Environment, directions: np.ndarray) -> np.ndarray:
    """float64 (..., 3): ``environment`` looked up along world ``directions`` (bilinear
    within the face; the texels next to a cube edge are clamped, not blended across)."""
    if environment.sphere is not None:
        st = sphere_coords(directions)
        return bilinear(environment.sphere, st[..., 0], st[..., 1])
    assert environment.faces is not None
    face, s, t = cube_face_coords(np.asarray(directions, dtype=np.float64))
    out = np.empty((*np.shape(face), 3))
    for k in range(6):
        pick = face == k
        if pick.any():
            out[pick] = bilinear(environment.faces[k], s[pick], t[pick])
    return out


def cube_faces_of(environment: Environment, size: int = SKY_SIZE) -> np.ndarray:
    """float32 (6, n, n, 3): the environment as cube faces (a sphere map resampled at
    ``size`` texels a side)."""
    if environment.faces is not None:
        return environment.faces
    return sample(environment, face_directions(size).astype(np.float64)).astype(np.float32)


__all__ = ["FACE_NAMES", "HORIZONTAL_CROSS", "SKY_SIZE", "VERTICAL_CROSS", "Environment",
           "bilinear", "check_environment_path", "cube_faces_of", "faces_from_cross",
           "read_environment", "sample", "sky", "sky_faces", "sphere_coords", "sun_direction"]
