"""Everything one frame depends on, in one value: :class:`Scene`.

The renderers read a scene and nothing else, so the same scene gives the same
picture in the window, headless, in a test and in the report. The scene also
exposes the matrices it implies, and brings the light into model space the way the
article does: with the *inverse model-view matrix* applied to the light's eye-space
position (``glGetFloatv(GL_MODELVIEW_MATRIX)`` inverted), not by a shortcut.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np

from .combiners.precision import PRECISIONS
from .combiners.profiles import PROFILE_NAMES
from .errors import BumpdemoError
from .maps.mipmaps import MIPMAP_MODES
from .transforms import euler_xyz, look_at, perspective

Vec3 = tuple[float, float, float]
ImageSource = str | Path | np.ndarray

#: The emboss technique's two ways to draw: three blended passes, or passes 1 + 2 in one
#: on two texture units.
EMBOSS_PATHS: tuple[str, ...] = ("three-pass", "multitexture")


#: No number in a scene may exceed this in magnitude: the GPU computes in 32-bit float
#: (max 3.4e38), and a light 1e30 away is already a directional light in effect.
MAX_MAGNITUDE = 1e30
#: The smallest tube radius and camera distance: vectors below 1e-15 count as zero
#: (:data:`bumpdemo.shading.per_pixel.ZERO_LENGTH`), so a scene needs to be many orders above it.
MIN_LENGTH = 1e-9
#: The most quads a torus may have (rings × sides): 4 Mi quads are ~230 MB of vertices.
MAX_QUADS = 1 << 22


class SceneError(BumpdemoError, ValueError):
    """A scene parameter is out of range (one line: which, and what is allowed)."""


def _finite_vec(name: str, value: Any, size: int = 3) -> tuple[float, ...]:
    try:
        vec = tuple(float(x) for x in value)
    except (TypeError, ValueError):
        raise SceneError(f"scene: {name} must be {size} numbers, got {value!r}") from None
    if len(vec) != size or not all(math.isfinite(x) for x in vec):
        raise SceneError(f"scene: {name} must be {size} finite numbers, got {value!r}")
    if max(abs(x) for x in vec) > MAX_MAGNITUDE:
        raise SceneError(f"scene: {name} must lie within ±{MAX_MAGNITUDE:g}, got {value!r}")
    return vec


@dataclass(frozen=True, eq=False)
class Scene:
    """A frame's complete description. Defaults give the demo's default picture.

    Geometry: the torus (see :func:`bumpdemo.geometry.torus`). Camera: orbiting the
    origin at ``camera_distance``, ``camera_azimuth`` about +y and
    ``camera_elevation`` above the xz plane (degrees), looking at the origin with a
    vertical field of view ``fov``. Light: a point light at ``light`` in *world*
    space with colour ``light_color``. Surface: ``heightfield`` and ``texture``
    are a shipped asset name ("bricks", "rivets", "stone"), a file path, or an
    array; ``texture=None`` takes the colour texture that belongs to the asset.
    The technique switches (``specular`` … ``emboss_path``) are part of the scene
    because they change the frame; each technique reads only the ones it knows.
    """

    # torus
    major_radius: float = 1.0
    minor_radius: float = 0.4
    rings: int = 64
    sides: int = 32
    texture_repeat: tuple[float, float] = (3.0, 1.0)
    # model and camera
    model_rotation: Vec3 = (-62.0, 0.0, 18.0)
    camera_distance: float = 3.8
    camera_azimuth: float = 0.0
    camera_elevation: float = 0.0
    fov: float = 45.0
    # light
    light: Vec3 = (1.2, 2.2, 3.4)
    light_color: Vec3 = (1.0, 1.0, 1.0)
    # surface
    heightfield: ImageSource = "bricks"
    texture: ImageSource | None = None
    bump_scale: float = 4.0
    shininess: float = 32.0
    ambient: float = 0.12
    # technique switches
    specular: bool = True
    cube_map: bool = True
    cube_size: int = 64
    mipmaps: str = "signed"
    precision: str = "float"
    profile: str = "geforce3"
    emboss_strength: float = 0.01
    emboss_path: str = "three-pass"

    def __post_init__(self) -> None:
        for name in ("model_rotation", "light", "light_color"):
            object.__setattr__(self, name, _finite_vec(name, getattr(self, name)))
        object.__setattr__(self, "texture_repeat", _finite_vec("texture_repeat",
                                                               self.texture_repeat, 2))
        for name in ("major_radius", "minor_radius", "camera_distance", "camera_azimuth",
                     "camera_elevation", "fov", "bump_scale", "shininess", "ambient",
                     "emboss_strength"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float, np.number)):
                raise SceneError(f"scene: {name} must be a number, got {value!r}")
            if not math.isfinite(value):
                raise SceneError(f"scene: {name} must be finite, got {value!r}")
            if abs(value) > MAX_MAGNITUDE:
                raise SceneError(f"scene: {name} must lie within ±{MAX_MAGNITUDE:g}, "
                                 f"got {value!r}")
        if self.minor_radius <= 0 or self.major_radius < 0:
            raise SceneError("scene: torus radii must be major_radius >= 0, minor_radius > 0")
        for name in ("minor_radius", "camera_distance"):
            if 0 < getattr(self, name) < MIN_LENGTH:
                raise SceneError(f"scene: {name} must be at least {MIN_LENGTH:g}, "
                                 f"got {getattr(self, name)!r}")
        for name in ("rings", "sides"):
            count = getattr(self, name)
            if isinstance(count, bool) or not isinstance(count, (int, np.integer)) or count < 3:
                raise SceneError(f"scene: {name} must be an integer >= 3, got {count!r}")
        if int(self.rings) * int(self.sides) > MAX_QUADS:
            raise SceneError(f"scene: rings × sides must be at most {MAX_QUADS}, "
                             f"got {self.rings} × {self.sides}")
        if not 0 < self.fov < 180:
            raise SceneError(f"scene: fov must be between 0 and 180 degrees, got {self.fov}")
        if self.camera_distance <= 0:
            raise SceneError(f"scene: camera_distance must be > 0, got {self.camera_distance}")
        if min(self.light_color) < 0 or self.shininess < 0 or self.ambient < 0:
            raise SceneError("scene: light_color, shininess and ambient must be >= 0")
        if not (isinstance(self.cube_size, int) and 1 <= self.cube_size <= 4096):
            raise SceneError(f"scene: cube_size must be an integer 1..4096, got {self.cube_size}")
        for name, allowed in (("mipmaps", MIPMAP_MODES), ("profile", PROFILE_NAMES),
                              ("precision", PRECISIONS), ("emboss_path", EMBOSS_PATHS)):
            if getattr(self, name) not in allowed:
                raise SceneError(f"scene: {name} must be one of {', '.join(allowed)}, "
                                 f"got {getattr(self, name)!r}")

    def replace(self, **changes: Any) -> Scene:
        """A copy with some fields changed (``dataclasses.replace``)."""
        return dataclasses.replace(self, **changes)

    # ---- matrices -------------------------------------------------------------
    def model_matrix(self) -> np.ndarray:
        """Model → world: the torus' rotation."""
        return euler_xyz(self.model_rotation)

    def eye_position(self) -> np.ndarray:
        """The camera position in world space."""
        return _eye(self.camera_distance, self.camera_azimuth, self.camera_elevation)

    def view_matrix(self) -> np.ndarray:
        """World → eye space (camera at :meth:`eye_position`, looking at the origin)."""
        return self._matrices()[0].copy()

    def modelview_matrix(self) -> np.ndarray:
        return self._matrices()[1].copy()

    def _matrices(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(view, model-view, inverse model-view), read-only, shared between scenes.

        They depend on the model rotation and the camera only, so scenes that differ in
        anything else (the viewer makes a new scene every frame the light animates)
        share one computation.
        """
        return _view_matrices(self.model_rotation, self.camera_distance,
                              self.camera_azimuth, self.camera_elevation)

    def clip_planes(self) -> tuple[float, float]:
        """Near and far planes around the torus, wherever the camera is, at any scale.

        Near is half a lower bound of the eye's distance to the surface, but at least
        1e-4 of the torus' size; far lies beyond its farthest point. With ρ₋ and ρ₊
        the eye's distances to the nearest and farthest point of the tube's centre
        circle: for R ≥ r the surface is everything at distance r from that circle,
        so the eye is exactly ``|ρ₋ − r|`` from it; a spindle torus (R < r) also has
        the inner "lemon", at distance r from the circle's far side, so only
        ``min |t − r|`` over t in [ρ₋, ρ₊] is sure. Both planes scale with the scene,
        so far/near stays small enough for the 24-bit depth buffer also with the
        camera in the hole or in the tube (a near plane tied to the camera's distance
        to the origin made the torus vanish from the hole's centre).
        """
        R, r, d = self.major_radius, self.minor_radius, self.camera_distance
        extent = R + r
        e = self.eye_model_space()
        axial = math.hypot(e[0], e[1])
        rho_near, rho_far = math.hypot(axial - R, e[2]), math.hypot(axial + R, e[2])
        if R >= r:
            gap = abs(rho_near - r)
        elif rho_near <= r <= rho_far:
            gap = 0.0
        else:
            gap = min(abs(rho_near - r), abs(rho_far - r))
        near = max(0.5 * gap, 1e-4 * extent)
        return near, 1.1 * (d + extent)

    def projection_matrix(self, aspect: float = 1.0) -> np.ndarray:
        """Eye → clip space for a viewport of width/height ``aspect``."""
        near, far = self.clip_planes()
        return perspective(self.fov, aspect, near, far)

    # ---- the article's transforms ---------------------------------------------
    def light_model_space(self) -> np.ndarray:
        """The light position in model space, via the inverse model-view matrix.

        The article: transform the light (placed in the world, hence known in eye
        space) with the inverse of the model-view matrix to get its model-space
        position; then per vertex ``L = light − vertex`` is dotted with the tangent
        frame. ``L`` is left unnormalised here; the renderers decide when to normalise.
        """
        view, _, inverse_modelview = self._matrices()
        light_eye = view @ np.append(self.light, 1.0)
        return (inverse_modelview @ light_eye)[:3]

    def eye_model_space(self) -> np.ndarray:
        """The camera position in model space (for the half-angle vector H)."""
        return (self._matrices()[2] @ np.array([0.0, 0.0, 0.0, 1.0]))[:3]


def _eye(distance: float, azimuth: float, elevation: float) -> np.ndarray:
    az, el = math.radians(azimuth), math.radians(elevation)
    return np.array([distance * math.cos(el) * math.sin(az), distance * math.sin(el),
                     distance * math.cos(el) * math.cos(az)])


@lru_cache(maxsize=64)
def _view_matrices(model_rotation: Vec3, distance: float, azimuth: float,
                   elevation: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    el = math.radians(elevation)
    eye = _eye(distance, azimuth, elevation)
    up = (0.0, 1.0, 0.0) if math.cos(el) > 1e-6 else (0.0, 0.0, -math.copysign(1.0, el))
    view = look_at(eye, np.zeros(3), np.array(up))
    modelview = view @ euler_xyz(model_rotation)
    matrices = (view, modelview, np.linalg.inv(modelview))
    for m in matrices:
        m.setflags(write=False)
    return matrices
