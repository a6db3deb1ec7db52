"""Everything one frame depends on, in one value: :class:`Scene`, and its fields.

:data:`FIELDS` declares each setting (type, default, range, who reads it) once;
:class:`Scene` checks every value against it. The scene also gives the matrices, and
brings the light into model space as the article does (the inverse model-view
matrix). NumPy only: nothing here may import moderngl, glfw or a technique."""

from __future__ import annotations

import dataclasses
import functools
import math
import os
import re
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np

from .combiners.precision import PRECISIONS
from .combiners.profiles import PROFILE_NAMES
from .errors import BumpdemoError, clip, did_you_mean
from .maps.assets import asset_names, asset_path
from .maps.mipmaps import MIPMAP_MODES
from .maps.normal_file import CONVENTIONS as NORMAL_CONVENTIONS
from .meshes import TANGENT_SOURCES, Mesh
from .models import load_model, model_path, normalising_matrix
from .transforms import euler_xyz, look_at, perspective

Vec3 = tuple[float, float, float]
ImageSource = str | Path | np.ndarray

#: The emboss technique's two ways to draw: three blended passes, or passes 1 + 2 in one
#: on two texture units.
EMBOSS_PATHS: tuple[str, ...] = ("three-pass", "multitexture")
#: The BRDFs lut tabulates and reference's brdf mode draws exactly (maps/brdf_tables.py).
BRDFS: tuple[str, ...] = ("blinn", "cook-torrance")
#: What the ``reference`` technique draws: the exact formula (today's ground truth), or
#: the exact counterpart of a technique of issue 35 (techniques/reference/<mode>.py).
REFERENCE_MODES: tuple[str, ...] = (
    "exact",  # the exact per-pixel formula
    "mirror",  # the true mirror reflection of the environment (reflect)
    "offset",  # embm's: the mirror reflection of its environment, exact (no 2×2 matrix)
    "brdf",  # the exact BRDF, N·H^n or Cook–Torrance (lut)
)
#: Where ``reflect``'s eye vector comes from: per vertex (texture coordinate q), or one
#: constant direction (the const-eye variant of DOT_PRODUCT_REFLECT_CUBE_MAP).
REFLECT_EYES: tuple[str, ...] = ("local", "const")
#: embm's two forms: OFFSET_TEXTURE_2D on a DSDT map, or _SCALE on DSDT_MAG (luminance).
EMBM_FORMS: tuple[str, ...] = ("offset", "luminance")


#: No number in a scene may exceed this in magnitude: the GPU computes in 32-bit float
#: (max 3.4e38), and a light 1e30 away is already a directional light in effect.
MAX_MAGNITUDE = 1e30
#: The smallest tube radius and camera distance: vectors below 1e-15 count as zero
#: (:data:`bumpdemo.shading.per_pixel.ZERO_LENGTH`), so a scene needs to be many orders above it.
MIN_LENGTH = 1e-9
#: The most quads a torus may have (rings × sides): 4 Mi quads are ~230 MB of vertices.
MAX_QUADS = 1 << 22
#: How a mesh is turned while ``model_rotation`` is at its default (the torus' pose):
#: seen a little from above and from its right (x, then y, z, degrees).
MESH_POSE = (20.0, -30.0, 0.0)
#: Words a switch accepts on the command line and in a scene file.
SWITCH_WORDS = {"on": True, "off": False, "true": True, "false": False, "yes": True,
                "no": False, "1": True, "0": False}


class SceneError(BumpdemoError, ValueError):
    """A scene parameter is out of range (one line: which, and what is allowed)."""


class SceneTypeError(SceneError, TypeError):
    """A scene used the wrong way: an unknown field passed to :class:`Scene` or
    :meth:`Scene.replace`, or something that is not a scene (or not a mapping of text)
    where one is needed. A :class:`TypeError` too, as Python's convention expects."""


def show(value: Any, limit: int = 60) -> str:
    """``repr(value)`` on one line and at most about ``limit`` characters (for error
    messages; a longer one is cut with "…" and its length, see :func:`.errors.clip`)."""
    return clip(" ".join(repr(value).split()), limit)


#: The one grammar of a number on the command line and in a scene file's strings:
#: ASCII digits, an optional sign, decimal point and exponent, or inf / nan (refused
#: later, with the reason). No ``1_000``, no spaces inside, no other scripts' digits —
#: what ``float()`` would also take, but ``--size`` would not.
NUMBER_PATTERN = re.compile(r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?"
                            r"|[+-]?(?:inf|infinity|nan)", re.IGNORECASE)
INTEGER_PATTERN = re.compile(r"[+-]?[0-9]+")


def parse_float(text: str) -> float:
    """``text`` as a float under :data:`NUMBER_PATTERN`; ValueError if it is not one."""
    if not isinstance(text, str) or NUMBER_PATTERN.fullmatch(text) is None:
        raise ValueError(f"not a number: {show(text)}")
    return float(text)


def parse_int(text: str) -> int:
    """``text`` as a whole number in ASCII digits (at most 18 of them); ValueError if not."""
    if not isinstance(text, str) or INTEGER_PATTERN.fullmatch(text) is None \
            or len(text.lstrip("+-")) > 18:
        raise ValueError(f"not a whole number: {show(text)}")
    return int(text, 10)


def _number(name: str, value: Any) -> float:
    """A finite real number within ±MAX_MAGNITUDE (bools, strings and the like refused)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.integer,
                                                                     np.floating)):
        raise SceneError(f"scene: {name} must be a number, got {show(value)}")
    try:
        x = float(value)
    except OverflowError:
        x = math.inf
    if math.isnan(x) or (math.isinf(x) and isinstance(value, (float, np.floating))):
        raise SceneError(f"scene: {name} must be finite, got {show(value)}")
    if not abs(x) <= MAX_MAGNITUDE:
        raise SceneError(f"scene: {name} must lie within ±{MAX_MAGNITUDE:g}, got {show(value)}")
    return x


@dataclass(frozen=True)
class Field:
    """One scene setting: its type, default, allowed values and a line of help.

    The one table of settings (:data:`FIELDS`) checks every :class:`Scene` at
    construction, parses ``--set FIELD=VALUE`` and scene files, and is what
    ``bumpdemo list`` prints and the viewer writes back as a ``shot`` command.
    ``kind`` is one of "number", "integer", "switch", "choice", "vector", "image",
    "mesh" (None: the torus; a model file, held as its loaded Mesh).
    ``shared``: part of what every technique draws (torus, camera, light, surface);
    otherwise a technique switch, read only by the techniques whose ``switches`` list
    it (``tests/test_switches.py`` traces who reads what). ``viewer_range``: the
    range the viewer's keys and mouse keep it in.
    """

    name: str
    kind: str
    default: Any
    help: str
    low: float | None = None  # inclusive, unless low_open
    high: float | None = None  # inclusive, unless high_open
    low_open: bool = False
    high_open: bool = False
    size: int = 0  # vectors: how many numbers
    choices: tuple[str, ...] = ()
    nonzero: bool = False  # vectors: no component may be 0
    optional: bool = False  # images: None (= "default") allowed
    folder: bool = False  # images: a folder of images allowed too (an environment)
    assets: bool = True  # images: a shipped asset's name allowed
    shared: bool = False
    viewer_range: tuple[float, float] | None = None

    # ---- describing ---------------------------------------------------------------
    @property
    def type_name(self) -> str:
        if self.folder:
            return "path"
        return {"number": "float", "integer": "int", "switch": "on|off", "choice": "name",
                "vector": f"{self.size} floats",
                "image": "name|path" if self.assets else "path", "mesh": "path"}[self.kind]

    def range_text(self) -> str:
        """The allowed values, as ``bumpdemo list`` shows them."""
        if self.kind == "choice":
            return " | ".join(self.choices)
        if self.kind == "switch":
            return "on | off"
        if self.kind == "mesh":
            return "OBJ, .gltf or .glb file (default: the torus)"
        if self.folder:
            return "folder of six faces, cross or sphere image (default: generated)"
        if self.kind == "image" and not self.assets:
            return "image file" + (" (default: none)" if self.optional else "")
        if self.kind == "image":
            return "shipped name or image file" + (" (default: the asset's)" if self.optional
                                                   else "")
        low = self.low if self.low is not None else -MAX_MAGNITUDE
        high = self.high if self.high is not None else MAX_MAGNITUDE
        if self.kind == "integer":
            text = f"{low:.0f}..{high:.0f}"
        elif low == -MAX_MAGNITUDE and high == MAX_MAGNITUDE:
            text = f"|x| <= {MAX_MAGNITUDE:g}"
        else:
            text = (f"{'(' if self.low_open else '['}{low:g}, {high:g}"
                    f"{')' if self.high_open else ']'}")
        if self.kind == "vector":
            text = f"each {'' if text.startswith('|') else 'in '}{text}" + (
                ", none 0" if self.nonzero else "")
        return text

    # ---- checking -----------------------------------------------------------------
    def _in_range(self, label: str, x: float, value: Any) -> None:
        low_bad = self.low is not None and (x <= self.low if self.low_open else x < self.low)
        high_bad = self.high is not None and (x >= self.high if self.high_open
                                              else x > self.high)
        if low_bad or high_bad:
            text = self.range_text()  # "[0, 1e+30]", "|x| <= 1e+30", "each in [0, 1]"
            if self.kind == "vector":
                rule = "have " + text.replace("each ", "each component ", 1)
            else:
                rule = f"satisfy {text}" if text.startswith("|") else f"be in {text}"
            raise SceneError(f"scene: {label} must {rule}, got {show(value)}")

    def check(self, value: Any) -> Any:
        """``value`` normalised (floats, tuples, bools), or a one-line :class:`SceneError`."""
        name = self.name
        if type(value) is float and self.kind == "number" and not (self.low_open
                                                                   or self.high_open):
            # The common case, fast (the viewer makes a scene a frame): a float in range.
            if (self.low if self.low is not None else -MAX_MAGNITUDE) <= value <= (
                    self.high if self.high is not None else MAX_MAGNITUDE):
                return value
        if self.kind == "number":
            x = _number(name, value)
            self._in_range(name, x, value)
            return x
        if self.kind == "integer":
            if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
                raise SceneError(f"scene: {name} must be an integer, got {show(value)}")
            self._in_range(name, int(value), value)
            return int(value)
        if self.kind == "switch":
            if not isinstance(value, (bool, np.bool_)):
                raise SceneError(f"scene: {name} must be True or False, got {show(value)}")
            return bool(value)
        if self.kind == "choice":
            if not isinstance(value, str) or value not in self.choices:
                raise SceneError(f"scene: {name} must be one of {', '.join(self.choices)}, "
                                 f"got {show(value)}")
            return value
        if self.kind == "vector":
            if not isinstance(value, (tuple, list, np.ndarray)) or len(value) != self.size \
                    or (isinstance(value, np.ndarray) and value.ndim != 1):
                raise SceneError(f"scene: {name} must be {self.size} numbers, got {show(value)}")
            vec = tuple(_number(name, x) for x in value)
            for x in vec:
                self._in_range(name, x, value)
                if self.nonzero and x == 0:
                    raise SceneError(f"scene: {name} must have no zero component, "
                                     f"got {show(value)}")
            return vec
        if self.kind == "mesh":
            return _check_mesh(self.name, value)
        return self._check_image(value)

    def _check_image(self, value: Any) -> Any:
        if value is None and self.optional:
            return None
        if isinstance(value, np.ndarray):
            if value.ndim not in (2, 3) or value.size == 0 or not (
                    np.issubdtype(value.dtype, np.number) or value.dtype == np.bool_):
                raise SceneError(f"scene: {self.name} array must be a non-empty 2-D or 3-D "
                                 f"numeric image, got {value.dtype} {value.shape}")
            return frozen_image(value)
        if isinstance(value, str) and value.strip():
            return value
        if isinstance(value, Path) or (isinstance(value, os.PathLike)
                                       and isinstance(os.fspath(value), str)):
            return value
        allowed = "a shipped asset name, a file path or an image array"
        raise SceneError(f"scene: {self.name} must be {allowed}"
                         f"{' (or None)' if self.optional else ''}, got {show(value)}")

    # ---- text (command line, scene files) -------------------------------------------
    def parse(self, text: str) -> Any:
        """The value ``text`` spells (``--set``), checked; a one-line SceneError if not."""
        if not isinstance(text, str):
            raise SceneTypeError(f"scene: {self.name} is parsed from text, got {show(text)}")
        word = text.strip()
        try:
            if self.kind == "number":
                value: Any = parse_float(word)
            elif self.kind == "integer":
                value = parse_int(word)
            elif self.kind == "switch":
                if word.lower() not in SWITCH_WORDS:
                    raise ValueError
                value = SWITCH_WORDS[word.lower()]
            elif self.kind == "vector":
                value = tuple(parse_float(p.strip()) for p in word.split(","))
            elif self.kind in ("image", "mesh"):
                value = None if self.optional and word == "default" else text
            else:
                value = word
        except ValueError:
            raise SceneError(f"scene: {self.name} takes {self.example()}, got {show(text)}"
                             ) from None
        return self.check(value)

    def example(self) -> str:
        """How a value is spelled on the command line, e.g. ``X,Y,Z``."""
        return {"number": "a number", "integer": "an integer", "switch": "on or off",
                "choice": " | ".join(self.choices),
                "vector": ",".join("XYZW"[: self.size]) + " (numbers)",
                "image": ("a folder or an image path" if self.folder
                          else "a shipped name or an image path" if self.assets
                          else "an image path") + (" (or default)" if self.optional
                                                   else ""),
                "mesh": "a model path (or default)"}[self.kind]

    def format(self, value: Any) -> str | None:
        """``value`` as :meth:`parse` reads it back; None where text cannot hold it (arrays)."""
        if self.kind == "number":
            return repr(float(value))
        if self.kind == "integer":
            return str(int(value))
        if self.kind == "switch":
            return "on" if value else "off"
        if self.kind == "vector":
            return ",".join(repr(float(x)) for x in value)
        if self.kind == "image":
            if value is None:
                return "default"
            return None if isinstance(value, np.ndarray) else os.fspath(value)
        if self.kind == "mesh":
            return "default" if value is None else model_path(value)
        return str(value)

    def is_default(self, value: Any) -> bool:
        if isinstance(value, np.ndarray):
            return False
        return bool(value == self.default)


def _check_mesh(name: str, value: Any) -> Mesh | None:
    """None (the torus), a :class:`Mesh`, or a model path, read into its Mesh."""
    if value is None or isinstance(value, Mesh):
        return value
    if (isinstance(value, str) and value.strip()) or isinstance(value, os.PathLike):
        try:
            return load_model(value)
        except BumpdemoError as exc:  # a SceneError, as every field's, in the reader's words
            raise SceneError(str(exc)) from None
    raise SceneError(f"scene: {name} must be a model file path, a Mesh or None (the "
                     f"torus), got {show(value)}")


def frozen_image(array: np.ndarray) -> np.ndarray:
    """``array`` as a scene holds it: a read-only copy (the array itself if it is one
    already), so a scene cannot change after it is made and its hash stays valid."""
    if not array.flags.writeable and array.base is None:
        return array
    copy = np.array(array, copy=True)
    copy.setflags(write=False)
    return copy


def value_key(value: Any) -> Any:
    """What a field's value compares and hashes by: an image array by its content
    (shape, dtype and bytes, bit for bit), an image path or name by its text (a
    ``Path`` and the ``str`` that spells it are the same source), anything else as is."""
    if isinstance(value, np.ndarray):
        return ("array", value.shape, value.dtype.str, value.tobytes())
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    return value


_ANY = dict(low=-MAX_MAGNITUDE, high=MAX_MAGNITUDE)

#: Every scene setting, in the order of :class:`Scene`'s attributes (checked below).
FIELDS: tuple[Field, ...] = (
    # torus
    Field("major_radius", "number", 1.0, "torus: radius of the centre circle", low=0.0,
          high=MAX_MAGNITUDE, shared=True),
    Field("minor_radius", "number", 0.4, "torus: radius of the tube", low=MIN_LENGTH,
          high=MAX_MAGNITUDE, shared=True),
    Field("rings", "integer", 64, "rings of quads; rings × sides <= 4 Mi", low=3,
          high=MAX_QUADS // 3, shared=True),
    Field("sides", "integer", 32, "quads per ring (around the tube)", low=3,
          high=MAX_QUADS // 3, shared=True),
    Field("texture_repeat", "vector", (3.0, 1.0), "texture repeats around the torus, tube",
          size=2, nonzero=True, **_ANY, shared=True),
    Field("mesh", "mesh", None, "model file drawn instead of the torus (OBJ, glTF 2.0)",
          optional=True, shared=True),
    Field("tangents", "choice", "file", "a model's tangents: the file's, or mikktspace",
          choices=TANGENT_SOURCES, shared=True),
    # model and camera
    Field("model_rotation", "vector", (-62.0, 0.0, 18.0),
          "torus rotation: x, then y, z (degrees)", size=3, **_ANY, shared=True),
    Field("camera_distance", "number", 3.8,
          "camera distance from the centre (a mesh: in its radii)", low=MIN_LENGTH,
          high=MAX_MAGNITUDE, shared=True, viewer_range=(1.6, 15.0)),
    Field("camera_azimuth", "number", 0.0, "camera angle about +y (degrees)", **_ANY,
          shared=True),
    Field("camera_elevation", "number", 0.0, "camera angle above xz plane (degrees)",
          **_ANY, shared=True, viewer_range=(-89.0, 89.0)),
    Field("fov", "number", 45.0, "vertical field of view (degrees)", low=0.0, high=180.0,
          low_open=True, high_open=True, shared=True),
    # light
    Field("light", "vector", (-3.2, 2.7, 0.6),
          "point light in world space (a mesh: in its radii)", size=3, **_ANY, shared=True),
    Field("light_color", "vector", (1.0, 1.0, 1.0), "light colour (RGB, 1 = white)", size=3,
          low=0.0, high=MAX_MAGNITUDE, shared=True),
    # surface
    Field("heightfield", "image", "bricks", "height field: shipped name or grey image",
          shared=True),
    Field("texture", "image", None, "colour texture (default: the asset's)",
          optional=True, shared=True),
    Field("normalmap", "image", None, "tangent-space normal map, used instead of the "
          "height field", optional=True, assets=False, shared=True),
    Field("normal_convention", "choice", "gl", "the normal map's green: gl = up, dx = down",
          choices=NORMAL_CONVENTIONS, shared=True),
    Field("bump_scale", "number", 4.0, "slope of the bumps (normal-map scale)", **_ANY,
          viewer_range=(0.25, 32.0)),
    Field("shininess", "number", 32.0, "specular exponent (dot3: a power of 2)",
          low=0.0, high=MAX_MAGNITUDE, viewer_range=(1.0, 256.0)),
    Field("ambient", "number", 0.12, "ambient light", low=0.0, high=MAX_MAGNITUDE,
          shared=True),
    # technique switches
    Field("specular", "switch", True, "specular highlight"),
    Field("cube_map", "switch", True, "normalisation cube map for L and H"),
    Field("cube_size", "integer", 64, "cube-map texels per face side", low=1, high=4096,
          viewer_range=(8, 256)),
    Field("mipmaps", "choice", "signed", "normal-map mipmaps", choices=MIPMAP_MODES),
    Field("precision", "choice", "float", "combiner arithmetic (geforce: 9-bit)",
          choices=PRECISIONS),
    Field("profile", "choice", "geforce3", "hardware profile (geforce256: 3 passes)",
          choices=PROFILE_NAMES),
    Field("emboss_strength", "number", 0.01, "texture-coordinate shift of the bumps",
          **_ANY, viewer_range=(0.0005, 0.05)),
    Field("emboss_path", "choice", "three-pass", "three blended passes, or multitexture",
          choices=EMBOSS_PATHS),
    Field("environment", "image", None, "cube map (folder, cross) or sphere map "
          "(default: the generated sky)", optional=True, folder=True, assets=False),
    Field("reference_mode", "choice", "exact", "what reference draws: the exact formula, "
          "or a technique's exact counterpart", choices=REFERENCE_MODES),
    Field("reflect_eye", "choice", "local", "reflect: eye vector per vertex, or constant",
          choices=REFLECT_EYES),
    Field("fresnel_base", "number", 0.3, "reflect: reflectance facing the eye (Fresnel F0)",
          low=0.0, high=1.0, viewer_range=(0.0, 1.0)),
    Field("reflect_color", "vector", (0.62, 0.52, 0.4), "reflect: diffuse colour (RGB)",
          size=3, low=0.0, high=1.0),
    Field("embm_form", "choice", "offset", "embm: offset lookup, or luminance-scaled",
          choices=EMBM_FORMS),
    Field("brdf", "choice", "blinn", "lut's BRDF: Blinn N·H^n or Cook-Torrance", choices=BRDFS),
    Field("roughness", "number", 0.3, "Cook-Torrance: Beckmann slope RMS m", low=0.0,
          high=1.0, low_open=True, viewer_range=(0.05, 1.0)),
    Field("lut_size", "integer", 256, "lut: table texels per side", low=2, high=1024,
          viewer_range=(8, 1024)),
)
FIELDS_BY_NAME: dict[str, Field] = {f.name: f for f in FIELDS}


class _Defaults(dict):
    """FIELDS' defaults by name, for Scene's attribute lines: one without its Field
    fails at import, saying where to declare it."""

    def __missing__(self, name: str) -> Any:
        raise TypeError(f"bumpdemo/scene.py: Scene.{name} has no entry in FIELDS: add its "
                        "Field(...) there (type, default, range, help)")


_D = _Defaults({f.name: f.default for f in FIELDS})


def field(name: str) -> Field:
    """The field ``name``; an unknown name is one line suggesting close ones (``bumpdemo
    list`` shows them all)."""
    try:
        return FIELDS_BY_NAME[name]
    except (KeyError, TypeError):  # TypeError: an unhashable "name"
        hint = did_you_mean(name, FIELDS_BY_NAME) if isinstance(name, str) else ""
        raise SceneTypeError(f"scene: unknown field {show(name)}{hint}; `bumpdemo list` "
                             "shows every field") from None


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
    ``normalmap``, an image file or array, replaces the height field (and its colour):
    docs/normal-maps.md.
    The technique switches (``specular`` … ``emboss_path``) are part of the scene
    because they change the frame; each technique reads only the ones it knows
    (``bumpdemo list`` says which; :func:`bumpdemo.techniques.effective_settings` gives
    the values a technique really draws with, e.g. dot3's power-of-two exponent).
    Every field's type, default and range are in :data:`FIELDS`, which checks each
    value at construction (one-line :class:`SceneError`).

    Sizes are (width, height) everywhere (``--size``, ``Renderer.render``), while
    image arrays, as NumPy holds them, are (height, width) or (height, width, 3).

    Scenes compare and hash by value: two scenes are equal when every field is;
    an image array by its content, bit for bit (the scene keeps a read-only copy, so
    changing the array afterwards changes neither the scene nor its hash); an image
    name or path by its text — the scene describes *which* file, so an edited file
    does not make a scene unequal to itself. Scenes are therefore fine as dict keys.
    """

    # torus
    major_radius: float = _D["major_radius"]
    minor_radius: float = _D["minor_radius"]
    rings: int = _D["rings"]
    sides: int = _D["sides"]
    texture_repeat: tuple[float, float] = _D["texture_repeat"]
    mesh: Mesh | None = _D["mesh"]
    tangents: str = _D["tangents"]
    # model and camera
    model_rotation: Vec3 = _D["model_rotation"]
    camera_distance: float = _D["camera_distance"]
    camera_azimuth: float = _D["camera_azimuth"]
    camera_elevation: float = _D["camera_elevation"]
    fov: float = _D["fov"]
    # light
    light: Vec3 = _D["light"]
    light_color: Vec3 = _D["light_color"]
    # surface
    heightfield: ImageSource = _D["heightfield"]
    texture: ImageSource | None = _D["texture"]
    normalmap: ImageSource | None = _D["normalmap"]
    normal_convention: str = _D["normal_convention"]
    bump_scale: float = _D["bump_scale"]
    shininess: float = _D["shininess"]
    ambient: float = _D["ambient"]
    # technique switches
    specular: bool = _D["specular"]
    cube_map: bool = _D["cube_map"]
    cube_size: int = _D["cube_size"]
    mipmaps: str = _D["mipmaps"]
    precision: str = _D["precision"]
    profile: str = _D["profile"]
    emboss_strength: float = _D["emboss_strength"]
    emboss_path: str = _D["emboss_path"]
    environment: ImageSource | None = _D["environment"]
    reference_mode: str = _D["reference_mode"]
    reflect_eye: str = _D["reflect_eye"]
    fresnel_base: float = _D["fresnel_base"]
    reflect_color: Vec3 = _D["reflect_color"]
    embm_form: str = _D["embm_form"]
    brdf: str = _D["brdf"]
    roughness: float = _D["roughness"]
    lut_size: int = _D["lut_size"]

    def __post_init__(self) -> None:
        for f in FIELDS:
            object.__setattr__(self, f.name, f.check(getattr(self, f.name)))
        self._check_together()

    def _key(self) -> tuple[Any, ...]:
        return tuple(value_key(getattr(self, f.name)) for f in FIELDS)

    def __eq__(self, other: object) -> bool:
        if other is self:
            return True
        if not isinstance(other, Scene):
            return NotImplemented
        return all(_same(getattr(self, f.name), getattr(other, f.name)) for f in FIELDS)

    def __hash__(self) -> int:
        return hash(self._key())

    @classmethod
    def from_text(cls, assignments: dict[str, str], base: Scene | None = None) -> Scene:
        """``base`` (default: the default scene) with fields set from their text spelling."""
        if not hasattr(assignments, "items"):
            raise SceneTypeError("scene: from_text takes a mapping of field names to text, "
                                 f"got {show(assignments)}")
        if base is not None and not isinstance(base, Scene):
            raise SceneTypeError(f"scene: base must be a Scene, got {show(base)}")
        changes = {name: field(name).parse(text) for name, text in assignments.items()}
        return (base or cls()).replace(**changes)

    def changed_fields(self) -> dict[str, Any]:
        """The fields that differ from the defaults, by name (in :data:`FIELDS` order)."""
        return {f.name: getattr(self, f.name) for f in FIELDS
                if not f.is_default(getattr(self, f.name))}

    def replace(self, **changes: Any) -> Scene:
        """A copy with some fields changed, like ``dataclasses.replace``; only the changed
        fields are checked again (this scene's are already), so the viewer's scene per
        frame stays cheap."""
        new = object.__new__(Scene)
        new.__dict__.update(self.__dict__)
        for name, value in changes.items():
            if not isinstance(name, str) or name not in FIELDS_BY_NAME:
                raise SceneTypeError(f"scene: unknown field {show(name)}; valid fields: "
                                     f"{', '.join(FIELDS_BY_NAME)}")
            object.__setattr__(new, name, field(name).check(value))
        new._check_together()
        return new

    def _check_together(self) -> None:
        """The limits that involve more than one field."""
        if self.rings * self.sides > MAX_QUADS:
            raise SceneError(f"scene: rings × sides must be at most {MAX_QUADS}, "
                             f"got {self.rings} × {self.sides}")

    # ---- matrices -------------------------------------------------------------
    def model_matrix(self) -> np.ndarray:
        """Model → world: the rotation (of a mesh framed: its bounding sphere's centre
        at the origin, its radius 1, so distances count in its radii)."""
        return self._matrices()[3].copy()

    def eye_position(self) -> np.ndarray:
        """The camera position in world space."""
        return _eye(self.camera_distance, self.camera_azimuth, self.camera_elevation)

    def view_matrix(self) -> np.ndarray:
        """World → eye space (camera at :meth:`eye_position`, looking at the origin)."""
        return self._matrices()[0].copy()

    def modelview_matrix(self) -> np.ndarray:
        return self._matrices()[1].copy()

    def _matrices(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(view, model-view, inverse model-view, model), read-only, shared between scenes.

        They depend on the model rotation and the camera only, so scenes that differ in
        anything else (the viewer makes a new scene every frame the light animates)
        share one computation.
        """
        return _view_matrices(self.pose(), self.camera_distance,
                              self.camera_azimuth, self.camera_elevation, self.mesh)

    def pose(self) -> Vec3:
        """The rotation drawn: ``model_rotation``; for a mesh at the default (the torus'
        pose, meaningless for a y-up model) :data:`MESH_POSE` instead."""
        if self.mesh is not None and self.model_rotation == _D["model_rotation"]:
            return MESH_POSE
        return self.model_rotation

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
        if self.mesh is not None:  # framed: the bounding sphere is the unit sphere
            d = self.camera_distance  # (inside it: a near plane of 1e-3 radii)
            return max(0.5 * (d - 1.0), 1e-3), 1.1 * (d + 1.0)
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
        view, _, inverse_modelview, _ = self._matrices()
        light_eye = view @ np.append(self.light, 1.0)
        return (inverse_modelview @ light_eye)[:3]

    def eye_model_space(self) -> np.ndarray:
        """The camera position in model space (for the half-angle vector H)."""
        return (self._matrices()[2] @ np.array([0.0, 0.0, 0.0, 1.0]))[:3]


def _check_attributes() -> None:
    """:class:`Scene`'s attributes are :data:`FIELDS`, in order, with their defaults: a
    field declared in one and not the other fails at import, naming it."""
    attributes = {f.name: f.default for f in dataclasses.fields(Scene)}
    for f in FIELDS:
        if f.name not in attributes:
            raise TypeError(f"bumpdemo/scene.py: FIELDS declares {f.name!r}, but Scene has "
                            f"no attribute for it: add `{f.name}: <type> = _D[{f.name!r}]`")
        if attributes[f.name] is not f.default and attributes[f.name] != f.default:
            raise TypeError(f"bumpdemo/scene.py: Scene.{f.name}'s default is not FIELDS' "
                            f"({f.default!r}): write it `= _D[{f.name!r}]`")
    extra = [name for name in attributes if name not in FIELDS_BY_NAME]
    if extra:
        raise TypeError(f"bumpdemo/scene.py: Scene.{extra[0]} has no entry in FIELDS: add "
                        "its Field(...) there (type, default, range, help)")
    if list(attributes) != list(FIELDS_BY_NAME):
        raise TypeError("bumpdemo/scene.py: Scene's attributes are not in FIELDS' order")


_check_attributes()


def _same(a: Any, b: Any) -> bool:
    """One field's values are equal (by :func:`value_key`; the same array object without
    reading its bytes)."""
    return a is b or bool(value_key(a) == value_key(b))


def fields_doc() -> str:
    """The field table as text for :class:`Scene`'s docstring (``help(Scene)``)."""
    lines = ["Fields (name: type = default -- what; see FIELDS for the ranges):", ""]
    lines += [f"    {f.name}: {f.type_name} = {f.format(f.default)} -- {f.help}"
              for f in FIELDS]
    return "\n".join(lines)


Scene.__doc__ = f"{Scene.__doc__.rstrip()}\n\n    " + fields_doc().replace("\n", "\n    ")


def normal_mapped(scene: Scene) -> bool:
    """Whether the scene's bumps come from a normal map (its ``normalmap``, or its mesh's
    where it names no height field of its own) rather than from a height field."""
    return scene.normalmap is not None or (
        scene.mesh is not None and scene.mesh.maps.normal is not None
        and FIELDS_BY_NAME["heightfield"].is_default(scene.heightfield))


def color_source(scene: Scene) -> ImageSource:
    """The scene's colour texture: explicit, or the one shipped with its height field."""
    if scene.texture is not None:
        return scene.texture
    if scene.normalmap is None and isinstance(scene.heightfield, str) \
            and scene.heightfield in asset_names():
        return asset_path(f"{scene.heightfield}_color.png")
    # A user height field or normal map without a colour texture: a light grey surface.
    return np.full((4, 4, 3), 200, dtype=np.uint8)


def _checked_init(init: Any) -> Any:
    """The dataclass ``__init__`` with its misuses as :class:`SceneTypeError`: an unknown
    field, as :meth:`Scene.replace` says it (``Scene(bogus=1)`` would otherwise be a bare
    TypeError of another wording), or more positional values than fields."""

    @functools.wraps(init)
    def __init__(self: Scene, *args: Any, **changes: Any) -> None:
        if len(args) > len(FIELDS):
            raise SceneTypeError(f"scene: Scene takes at most {len(FIELDS)} values, got "
                                 f"{len(args)}; pass fields by name")
        for name in changes:
            if name not in FIELDS_BY_NAME:
                raise SceneTypeError(f"scene: unknown field {show(name)}; valid fields: "
                                     f"{', '.join(FIELDS_BY_NAME)}")
        init(self, *args, **changes)

    return __init__


Scene.__init__ = _checked_init(Scene.__init__)  # type: ignore[method-assign]


def check_scene(scene: Any) -> Scene:
    """``scene`` if it is a :class:`Scene`, else a one-line :class:`SceneTypeError` (what a
    renderer is given, so ``render(None, …)`` says what it needs)."""
    if not isinstance(scene, Scene):
        raise SceneTypeError(f"expected a bumpdemo Scene, got {show(scene)}; make one with "
                             "Scene(...)")
    return scene


def _eye(distance: float, azimuth: float, elevation: float) -> np.ndarray:
    az, el = math.radians(azimuth), math.radians(elevation)
    return np.array([distance * math.cos(el) * math.sin(az), distance * math.sin(el),
                     distance * math.cos(el) * math.cos(az)])


@lru_cache(maxsize=64)
def _view_matrices(model_rotation: Vec3, distance: float, azimuth: float, elevation: float,
                   mesh: Mesh | None = None
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    el = math.radians(elevation)
    eye = _eye(distance, azimuth, elevation)
    up = (0.0, 1.0, 0.0) if math.cos(el) > 1e-6 else (0.0, 0.0, -math.copysign(1.0, el))
    view = look_at(eye, np.zeros(3), np.array(up))
    model = euler_xyz(model_rotation)
    if mesh is not None:
        model = model @ normalising_matrix(mesh)
    modelview = view @ model
    matrices = (view, modelview, np.linalg.inv(modelview), model)
    for m in matrices:
        m.setflags(write=False)
    return matrices
