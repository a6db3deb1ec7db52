"""The techniques, by name: one :class:`TechniqueInfo` each, as data (the registry).

Everything that lists techniques (``bumpdemo list``, the viewer's keys, the sheet,
the report, the extremes suite, the goldens) reads this registry when it runs. It
must import neither moderngl nor a technique's module: the class ``implementation``
names is imported when the technique first draws."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from importlib import import_module
from types import MappingProxyType
from typing import TYPE_CHECKING, Any, NamedTuple

from ..errors import BumpdemoError, did_you_mean
from ..scene import FIELDS_BY_NAME, Scene, normal_mapped

if TYPE_CHECKING:  # the base class pulls in moderngl; naming techniques should not
    from .base import Technique

#: The viewer's number keys: 1 .. 9 (and the keypad's).
DIGITS = range(1, 10)


@dataclass(frozen=True)
class TechniqueInfo:
    """What the rest of the program knows about one technique.

    ``implementation`` is ``"package.module:Class"`` (a :class:`~.base.Technique`
    subclass). ``switches`` are the scene's technique switches it reads, in the order
    the HUD and the sheet's caption show them (the torus, camera, light and surface
    fields are read by all). ``needs`` maps a switch to the on/off switch without
    which it has no effect (dot3's ``cube_size`` needs ``cube_map``): shown only while
    that is on. ``effective`` is ``"package.module:function"``, ``function(scene) ->
    {field: (value, note)}``, for switches it draws with another value than the
    scene's (dot3's power-of-two exponent), ``note`` saying why; it reads only the
    technique's switches (the HUD caches its text by them) and must import without
    moderngl. ``key`` is its viewer number key (None: the first free
    one). ``goldens`` maps golden-image names (``tests/golden/<name>.png``) to the
    scene fields that differ from the default scene. :func:`effective_settings`
    reads ``switches``, ``needs`` and ``effective``. ``surface`` is what it reads of a
    model besides positions and normals ("uvs", "tangents"); ``torus_only``: it draws
    the torus alone (``techniques/drawable.py`` says so for a scene with a mesh).
    """

    name: str
    summary: str
    implementation: str
    switches: tuple[str, ...] = ()
    needs: Mapping[str, str] = field(default_factory=dict)
    effective: str | None = None
    key: int | None = None
    plot_color: str = "#555555"
    in_sheet: bool = True
    in_report: bool = True
    in_extremes: bool = True
    goldens: Mapping[str, Mapping[str, Any]] = field(default_factory=dict)
    surface: tuple[str, ...] = ("uvs", "tangents")
    torus_only: bool = False
    #: The scene fields with which ``reference`` draws this technique's exact
    #: counterpart (reflect: ``reference_mode="mirror"``); none: the exact formula.
    counterpart: Mapping[str, Any] = field(default_factory=dict)
    #: Switches read only while one field has one value, by (field, value): the
    #: reference's mirror mode reads reflect's settings. The HUD and the notes show them
    #: then (:func:`effective_settings`); ``switches`` are what the default draws.
    chosen_switches: Mapping[tuple[str, Any], tuple[str, ...]] = field(default_factory=dict)
    #: Switches of ``switches`` not read while one field has one value, by (field,
    #: value): reference's mirror and offset modes draw no specular term. The HUD and
    #: the notes leave them out then (:func:`effective_settings`, :func:`unread_by_choice`).
    chosen_unread: Mapping[tuple[str, Any], tuple[str, ...]] = field(default_factory=dict)


_REGISTRY: dict[str, TechniqueInfo] = {}


def register_technique(info: TechniqueInfo) -> TechniqueInfo:
    """Add ``info`` to the registry (after the ones there: the sheet's order).

    Checks what can be checked without importing it: a new name (no comma or
    space, not "all"), a free viewer key in 1 .. 9, known scene switches and a
    ``module:Class`` implementation. Returns ``info``.
    """
    name = info.name
    if not name or name == "all" or any(c in name for c in ", \t\n"):
        raise BumpdemoError(f"technique name {name!r} must be a word other than 'all'")
    if name in _REGISTRY:
        raise BumpdemoError(f"technique {name!r} is already registered")
    if info.key is not None:
        if info.key not in DIGITS:
            raise BumpdemoError(f"technique {name!r}: viewer key {info.key!r} is not 1 .. 9")
        taken = {i.key: i.name for i in _REGISTRY.values()}
        if info.key in taken:
            raise BumpdemoError(f"technique {name!r}: viewer key {info.key} is "
                                f"{taken[info.key]}'s")
    chosen = (*info.chosen_switches.items(), *info.chosen_unread.items())
    unknown = [s for s in (*info.switches, *(n for (f, _), names in chosen for n in (f, *names)))
               if s not in FIELDS_BY_NAME]
    if unknown:
        raise BumpdemoError(f"technique {name!r}: unknown scene field(s) {', '.join(unknown)}")
    stray = [n for names in info.chosen_unread.values() for n in names
             if n not in info.switches]
    if stray:
        raise BumpdemoError(f"technique {name!r}: chosen_unread names {', '.join(stray)}, "
                            "not among its switches")
    shared = [s for s in info.switches if FIELDS_BY_NAME[s].shared]
    if shared:
        raise BumpdemoError(f"technique {name!r}: {', '.join(shared)} is drawn by every "
                            "technique (shared=True in scene.FIELDS), not a switch")
    for switch, needed in info.needs.items():
        if switch not in info.switches or needed not in info.switches \
                or FIELDS_BY_NAME[needed].kind != "switch":
            raise BumpdemoError(f"technique {name!r}: needs {switch!r} -> {needed!r} must "
                                "name two of its switches, the second an on/off one")
    for what, spec, shape in (("implementation", info.implementation, "module:Class"),
                              ("effective", info.effective or "m:f", "module:function")):
        module, _, attr = spec.partition(":")
        if not module or not attr:
            raise BumpdemoError(f"technique {name!r}: {what} must be {shape!r}, "
                                f"got {spec!r}")
    _REGISTRY[name] = info
    return info


def unregister_technique(name: str) -> None:
    """Take technique ``name`` out of the registry (tests that registered one)."""
    _REGISTRY.pop(check_technique(name))


def registry() -> Mapping[str, TechniqueInfo]:
    """The registry as it is now (read-only), by name, in registration order."""
    return MappingProxyType(_REGISTRY)


def technique_names(*, where: str | None = None) -> tuple[str, ...]:
    """Every technique's name, in order; ``where``: only those with that flag set
    (``"in_sheet"``, ``"in_report"``, ``"in_extremes"``)."""
    return tuple(n for n, i in _REGISTRY.items() if where is None or getattr(i, where))


def technique_info(name: str) -> TechniqueInfo:
    """The registry entry of ``name`` (BumpdemoError for an unknown name)."""
    return _REGISTRY[check_technique(name)]


def check_technique(name: str, *, allow_all: bool = False) -> str:
    """The technique ``name`` names, in its one spelling (case does not matter: ``Dot3``
    is dot3), or "all" where a sheet of all is meant; otherwise a one-line
    BumpdemoError suggesting close names and listing them all."""
    names = [*_REGISTRY, *(("all",) if allow_all else ())]
    by_case = {n.lower(): n for n in names}
    if isinstance(name, str) and name.lower() in by_case:
        return by_case[name.lower()]
    choices = ", ".join(_REGISTRY) + (" or all" if allow_all else "")
    raise BumpdemoError(f"unknown technique {name!r}{did_you_mean(name, names)}; choose one "
                        f"of {choices}")


def technique_class(name: str) -> type[Technique]:
    """The class implementing technique ``name`` (BumpdemoError for an unknown name)."""
    return _named(technique_info(name).implementation)


def _named(spec: str) -> Any:
    """The object ``"package.module:name"`` names (the module imported on first use)."""
    module, _, attr = spec.partition(":")
    return getattr(import_module(module), attr)


class Setting(NamedTuple):
    """One switch as a technique draws with it: the value in effect and, where that is
    not the scene's, why (``note``, e.g. "set 32, geforce256 max 8")."""

    field: str
    value: Any
    note: str = ""

    @property
    def label(self) -> str:
        """The field's name as the HUD and the captions spell it (``_`` → space)."""
        return self.field.replace("_", " ")

    @property
    def shown(self) -> str:
        """The value as text: numbers to 4 significant digits, on/off, names."""
        kind = FIELDS_BY_NAME[self.field].kind
        if kind == "number":
            return f"{self.value:.4g}"
        return FIELDS_BY_NAME[self.field].format(self.value) or str(self.value)

    def text(self) -> str:
        """``"label value"``, and ``" (note)"`` where the value is not the scene's."""
        return f"{self.label} {self.shown}" + (f" ({self.note})" if self.note else "")


#: The fields a normal map (``Scene.normalmap``) makes unread: the height field it
#: replaces, and the scale of that field's slopes (a normal map's are its own).
HEIGHT_FIELD_ONLY = ("heightfield", "bump_scale")


def effective_settings(scene: Scene, technique: str) -> tuple[Setting, ...]:
    """The switches ``technique`` reads, as it really draws ``scene``: in the order of
    its ``switches``, without those that have no effect (their ``needs`` is off, or a
    normal map replaces them: :data:`HEIGHT_FIELD_ONLY`; a mode does not read them:
    :func:`unread_by_choice`), and with the values its ``effective`` function
    substitutes. The one source of what the HUD, the sheet's captions and the viewer's
    printed command say is in effect; tests/test_effective.py checks it against what the
    shaders receive."""
    info = technique_info(technique)
    changed: Mapping[str, tuple[Any, str]] = {}
    if info.effective is not None:
        function: Callable[[Scene], Mapping[str, tuple[Any, str]]] = _named(info.effective)
        changed = function(scene)
    settings = []
    unread = unread_by_choice(scene, technique)
    for name in info.switches:
        if name in unread:
            continue
        needed = info.needs.get(name)
        if needed is not None and not getattr(scene, needed):
            continue
        if name in HEIGHT_FIELD_ONLY and normal_mapped(scene):  # a mesh's too
            continue
        value, note = changed.get(name, (getattr(scene, name), ""))
        settings.append(Setting(name, value, note))
    for (chooser, chosen), extra in info.chosen_switches.items():
        if getattr(scene, chooser) == chosen:
            settings += [Setting(name, getattr(scene, name)) for name in extra
                         if name not in info.switches]
    return tuple(settings)


def unread_by_choice(scene: Scene, technique: str) -> dict[str, str]:
    """The switches of ``technique`` that ``scene``'s choice of a field leaves unread
    (its ``chosen_unread``), each with that choice as ``field=value``."""
    info = technique_info(technique)
    return {name: f"{chooser}={Setting(chooser, chosen).shown}"
            for (chooser, chosen), names in info.chosen_unread.items()
            if getattr(scene, chooser) == chosen for name in names}


def counterpart_scene(scene: Scene, technique: str) -> Scene:
    """What ``reference`` draws as ``technique``'s exact answer for ``scene``: the scene
    with its ``counterpart`` fields (the difference view, ``shot --diff``, the stiff
    cases); ``scene`` itself for the techniques the exact formula is the answer of, and
    for one drawn outside the registry (the viewer's pasted setup)."""
    info = _REGISTRY.get(technique)
    return scene.replace(**info.counterpart) if info is not None and info.counterpart \
        else scene


def readers(field_name: str) -> tuple[str, ...]:
    """The techniques whose switches include ``field_name``, in registry order (none:
    a field of the scene every technique draws, such as the torus and the light)."""
    return tuple(n for n, i in _REGISTRY.items() if field_name in i.switches)


def __getattr__(attr: str) -> Any:
    """``TECHNIQUES``: the names as a tuple, read from the registry on every access."""
    if attr == "TECHNIQUES":
        return technique_names()
    raise AttributeError(f"module {__name__!r} has no attribute {attr!r}")


# ---- the shipped techniques; the order is the order of the comparison sheet ---------
#: The lighting switches of the exact per-pixel formula.
_EXACT = ("specular", "shininess", "bump_scale")
#: The exponent does nothing without the specular term.
_SHININESS_NEEDS = {"shininess": "specular"}

register_technique(TechniqueInfo(
    "wireframe", "the torus' edges, unlit: the tessellation every technique draws",
    "bumpdemo.techniques.simple:Wireframe", key=1, plot_color="#000000",
    goldens={"wireframe": {}}, surface=()))
register_technique(TechniqueInfo(
    "textured", "colour texture with per-vertex (Gouraud) diffuse light, no bumps",
    "bumpdemo.techniques.simple:Textured", key=2, plot_color="#999999", surface=("uvs",),
    goldens={"textured": {},
             "textured_rivets_side_light": {"heightfield": "rivets", "light": (-3, 0.5, 1)}}))
register_technique(TechniqueInfo(
    "dot3", "Dot3 bump mapping with emulated register combiners (the article's first program)",
    "bumpdemo.techniques.dot3.technique:Dot3",
    switches=("profile", "precision", "specular", "shininess", "cube_map", "cube_size",
              "mipmaps", "bump_scale"),
    needs={**_SHININESS_NEEDS, "cube_size": "cube_map"},
    effective="bumpdemo.techniques.dot3.exponent:effective_values",
    key=3, plot_color="#0072B2",
    goldens={"dot3": {}, "dot3_geforce256": {"profile": "geforce256"},
             "dot3_no_specular": {"specular": False},
             "dot3_no_cube_map": {"cube_map": False, "heightfield": "rivets"},
             "dot3_naive_mipmaps_far": {"mipmaps": "naive", "camera_distance": 8.0},
             "dot3_geforce_precision": {"precision": "geforce", "heightfield": "stone"}}))
register_technique(TechniqueInfo(
    "emboss", "emboss bump mapping: three blended passes on any card (the second program)",
    "bumpdemo.techniques.emboss.technique:Emboss",
    switches=("emboss_path", "emboss_strength"), key=4, plot_color="#D55E00",
    goldens={"emboss": {}, "emboss_multitexture": {"emboss_path": "multitexture"},
             "emboss_stone": {"heightfield": "stone", "light": (-2, 1, 2)}}))
register_technique(TechniqueInfo(
    "perpixel", "the exact formula per pixel on the triangle mesh: what one writes today",
    "bumpdemo.techniques.perpixel.technique:PerPixel", switches=_EXACT,
    needs=_SHININESS_NEEDS, key=5,
    plot_color="#CC79A7", goldens={"perpixel": {}, "perpixel_rivets": {"heightfield": "rivets"}}))
register_technique(TechniqueInfo(
    "reference", "the analytic torus ray-cast per pixel, lit exactly: the ground truth",
    "bumpdemo.techniques.reference.technique:Reference",
    switches=(*_EXACT, "reference_mode"),
    chosen_switches={("reference_mode", "mirror"): ("environment", "fresnel_base",
                                                    "reflect_color"),
                     ("reference_mode", "offset"): ("environment", "embm_form"),
                     ("reference_mode", "brdf"): ("brdf", "roughness")},
    chosen_unread={("reference_mode", "mirror"): ("specular", "shininess"),
                   ("reference_mode", "offset"): ("specular", "shininess")},
    needs=_SHININESS_NEEDS, key=6, torus_only=True,
    plot_color="#009E73",
    goldens={"reference": {}, "reference_rivets": {"heightfield": "rivets"},
             "reference_mirror": {"reference_mode": "mirror"},
             "reference_offset": {"reference_mode": "offset"},
             "reference_offset_luminance": {"reference_mode": "offset",
                                            "embm_form": "luminance"},
             "reference_brdf_cook_torrance": {"reference_mode": "brdf",
                                              "brdf": "cook-torrance"}}))

register_technique(TechniqueInfo(
    "reflect", "bumpy shiny reflection: the GeForce3's dot-product reflect cube map",
    "bumpdemo.techniques.reflect.technique:Reflect",
    switches=("bump_scale", "mipmaps", "environment", "reflect_eye", "fresnel_base",
              "reflect_color"),
    plot_color="#56B4E9", counterpart={"reference_mode": "mirror"},
    goldens={"reflect": {}, "reflect_const_eye": {"reflect_eye": "const",
                                                  "heightfield": "rivets"}}))
register_technique(TechniqueInfo(
    "embm", "offset (environment-mapped) bump mapping: DSDT offsets a sphere-map lookup",
    "bumpdemo.techniques.embm.technique:Embm",
    switches=("embm_form", "bump_scale", "environment"),
    plot_color="#E69F00", counterpart={"reference_mode": "offset"},
    goldens={"embm": {}, "embm_luminance": {"embm_form": "luminance"}}))

register_technique(TechniqueInfo(
    "lut", "lookup-table lighting: DOT_PRODUCT + DOT_PRODUCT_TEXTURE_2D, any exponent or BRDF",
    "bumpdemo.techniques.lut.technique:Lut",
    switches=("brdf", "specular", "shininess", "roughness", "lut_size", "bump_scale"),
    needs=_SHININESS_NEEDS, plot_color="#7B3294", counterpart={"reference_mode": "brdf"},
    goldens={"lut": {}, "lut_cook_torrance": {"brdf": "cook-torrance"}}))

#: The ground truth: what a heat map (``shot --diff``, the sheet's errors) compares with
#: unless told otherwise.
REFERENCE = "reference"

__all__ = ["HEIGHT_FIELD_ONLY", "REFERENCE", "TECHNIQUES", "Setting", "TechniqueInfo",
           "check_technique", "counterpart_scene", "effective_settings", "readers",
           "register_technique", "registry", "unread_by_choice",
           "technique_class", "technique_info", "technique_names", "unregister_technique"]
