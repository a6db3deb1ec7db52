"""The viewer's controls: keys and mouse → a new :class:`ViewState`, as pure functions.

One key table, :func:`key_table`, drives :func:`apply_key`, the HUD help and ``bumpdemo
view --help``, so they cannot disagree. Ranges come from ``scene.FIELDS``. Nothing
here may open a window, touch GL or import glfw: the key codes are spelled out as
GLFW's values (a test checks them against glfw)."""

from __future__ import annotations

import dataclasses
import math
import textwrap
from collections.abc import Callable
from dataclasses import dataclass

from ..combiners.precision import PRECISIONS
from ..combiners.profiles import PROFILES_BY_NAME
from ..maps.mipmaps import MIPMAP_MODES
from ..scene import BRDFS, EMBOSS_PATHS, FIELDS_BY_NAME, MAX_MAGNITUDE, REFERENCE_MODES, Scene
from ..techniques import (
    DIGITS,
    Setting,
    effective_settings,
    readers,
    registry,
    unread_by_choice,
)
from ..techniques.drawable import MESH_REFERENCE
from ..transforms import rotate_about

# ---- GLFW key, modifier and button codes (values of glfw.KEY_* etc.) ---------------
KEY_SPACE = 32
KEY_COMMA = 44
KEY_PERIOD = 46
KEY_SLASH = 47  # "?" is Shift + "/" on a US keyboard
KEY_MINUS = 45
KEY_EQUAL = 61  # "+" is Shift + "=" on a US keyboard
KEY_1, KEY_2, KEY_3, KEY_4, KEY_5, KEY_6, KEY_7, KEY_8, KEY_9 = range(49, 58)
KEY_B = 66
KEY_C = 67
KEY_D = 68
KEY_E = 69
KEY_G = 71
KEY_H = 72
KEY_K = 75
KEY_L = 76
KEY_M = 77
KEY_P = 80
KEY_R = 82
KEY_S = 83
KEY_T = 84
KEY_V = 86
KEY_W = 87
KEY_X = 88
KEY_Y = 89
KEY_LEFT_BRACKET = 91
KEY_RIGHT_BRACKET = 93
KEY_ESCAPE = 256
KEY_ENTER = 257
KEY_TAB = 258
KEY_F1 = 290
KEY_F12 = 301
KEY_KP_1 = 321  # KP_1 .. KP_9 are 321 .. 329
KEY_0, KEY_KP_0 = 48, 320  # 0: the next technique, past the nine number keys too
KEY_KP_SUBTRACT = 333
KEY_KP_ADD = 334
KEY_KP_ENTER = 335
MOD_SHIFT = 0x1
MOD_CONTROL = 0x2
MOD_ALT = 0x4
MOD_SUPER = 0x8
MOUSE_BUTTON_LEFT = 0
MOUSE_BUTTON_RIGHT = 1

#: Space / Tab cycles through the bump-mapping techniques in this order: the article's
#: two programs, then the texture-shader ones; those not registered are skipped.
BUMP_TECHNIQUES = ("dot3", "emboss", "embm", "reflect", "lut")
#: HUD modes, cycled by the help key: status lines, status + key table, nothing.
HUD_MODES = ("status", "help", "off")
#: Compare modes: the technique alone, its heat map against reference (D), the two side
#: by side with a divider (W); see bumpdemo.viewer.diffview.
COMPARE_MODES = ("off", "diff", "split")

BUMP_FACTOR = 1.25  # one + or − press multiplies or divides the strength by this
ORBIT_DEG_PER_PIXEL = 0.4
LIGHT_DEG_PER_PIXEL = 0.4
LIGHT_ELEVATION_LIMIT = 85.0
ZOOM_PER_STEP = 0.9  # one scroll step multiplies camera_distance by this
LIGHT_SPEED = 40.0  # light animation, degrees per second about the camera's view axis


@dataclass(frozen=True)
class ViewState:
    """Everything the viewer shows, as one value; every control returns a new one.

    ``requests`` carries one-shot actions for the window ("screenshot", "quit",
    "vsync", "print-command"); the app performs and clears them. ``message`` is a short
    line for the HUD, for what the status lines do not show (a missing technique, a
    saved screenshot). ``home`` is the scene the viewer started with: R returns the
    camera to it.
    """

    scene: Scene
    technique: str
    techniques: tuple[str, ...]
    heightfields: tuple[str, ...] = ()
    animate: bool = True
    hud: str = "status"
    message: str = ""
    requests: tuple[str, ...] = ()
    vsync: bool = True
    home: Scene | None = None
    compare: str = "off"  # one of COMPARE_MODES
    divider: float = 0.5  # split view: the divider, 0..1 of the frame's width

    def replace(self, **changes: object) -> ViewState:
        return dataclasses.replace(self, **changes)  # type: ignore[arg-type]

    def with_scene(self, **changes: object) -> ViewState:
        return self.replace(scene=self.scene.replace(**changes))

    def request(self, what: str) -> ViewState:
        return self.replace(requests=(*self.requests, what))


# ---- actions: (state, key) → state ------------------------------------------------
Action = Callable[[ViewState, int], ViewState]


def digit_techniques(techniques: tuple[str, ...] = ()) -> tuple[str, ...]:
    """The technique on each number key 1, 2, … ("" for a key without one): each
    registered technique on its registry key, then those without one (registered, or
    only in ``techniques``) on the free keys, in order; at most nine."""
    keys: dict[int, str] = {}
    unkeyed = []
    for name, info in registry().items():
        if info.key is None:
            unkeyed.append(name)
        else:
            keys[info.key] = name
    unkeyed += [t for t in techniques if t not in registry()]
    free = iter(d for d in DIGITS if d not in keys)
    for name, digit in zip(unkeyed, free, strict=False):  # past the ninth: no key
        keys[digit] = name
    return tuple(keys.get(d, "") for d in range(1, max(keys, default=0) + 1))


def select_technique(state: ViewState, name: str) -> ViewState:
    """Switch to technique ``name``, or say that this build does not have it."""
    if name not in state.techniques:
        return state.replace(message=f"{name} is not available in this build")
    if state.scene.mesh is not None and name in registry() and registry()[name].torus_only:
        return state.replace(message=f"{name} draws the torus alone; {MESH_REFERENCE} is "
                                     "the mesh's comparison")
    return state.replace(technique=name, message="")


def _digit(state: ViewState, key: int) -> ViewState:
    if key in (KEY_0, KEY_KP_0):
        return _next_technique(state)
    index = key - (KEY_KP_1 if key >= KEY_KP_1 else KEY_1)
    names = digit_techniques(state.techniques)
    if not 0 <= index < len(names) or not names[index]:
        return state
    return select_technique(state, names[index])


def _next_technique(state: ViewState) -> ViewState:
    """0: the technique after this one in the list (every technique, however many are
    registered; those that cannot draw the scene's mesh are passed over)."""
    names = [n for n in state.techniques if not (
        state.scene.mesh is not None and n in registry() and registry()[n].torus_only)]
    if not names:
        return state
    at = names.index(state.technique) if state.technique in names else -1
    return select_technique(state, names[(at + 1) % len(names)])


def bump_cycle(techniques: tuple[str, ...]) -> tuple[str, ...]:
    """The techniques Space / Tab steps through: :data:`BUMP_TECHNIQUES` that are
    registered and in ``techniques`` (this build's), in that order."""
    return tuple(t for t in BUMP_TECHNIQUES if t in registry() and t in techniques)


def _toggle_programs(state: ViewState, key: int) -> ViewState:
    """The next bump technique after the current one (the first from any other); where
    that is the current one, the HUD names the ones this build lacks."""
    ring = bump_cycle(state.techniques)
    if not ring:
        return select_technique(state, BUMP_TECHNIQUES[0])
    target = (ring[(ring.index(state.technique) + 1) % len(ring)]
              if state.technique in ring else ring[0])
    if target == state.technique:
        missing = [t for t in BUMP_TECHNIQUES if t in registry() and t not in ring]
        return state.replace(message=f"{', '.join(missing) or 'no other'} not available "
                                     "in this build")
    return select_technique(state, target)


def set_switch(state: ViewState, name: str, value: object) -> ViewState:
    """Set scene switch ``name``; where the HUD does not show it (the technique does not
    read it, or not now), a HUD message says what changed and who uses it, e.g.
    "profile -> geforce256 (used by dot3)", so no key press goes unanswered."""
    new = state.with_scene(**{name: value})
    technique = new.technique
    if technique in registry():
        shown = {s.field for s in effective_settings(new.scene, technique)}
        if name in shown:
            return new
        info = registry()[technique]
        choice = unread_by_choice(new.scene, technique).get(name)
        if choice is not None:  # not read in the mode chosen
            return new.replace(message=f"{Setting(name, value).text()} (not read with "
                                       f"{choice})")
        if name in info.switches:  # read, but without effect now
            needed = info.needs.get(name, "")
            return new.replace(message=f"{Setting(name, value).text()} (no effect while "
                                       f"{needed.replace('_', ' ')} is off)")
    users = ", ".join(readers(name)) or "no technique"
    return new.replace(message=f"{Setting(name, value).label} -> "
                               f"{Setting(name, value).shown} (used by {users})")


def _specular(state: ViewState, key: int) -> ViewState:
    return set_switch(state, "specular", not state.scene.specular)


def _cube_map(state: ViewState, key: int) -> ViewState:
    return set_switch(state, "cube_map", not state.scene.cube_map)


def _mipmaps(state: ViewState, key: int) -> ViewState:
    return set_switch(state, "mipmaps", cycle(MIPMAP_MODES, state.scene.mipmaps))


def _clamp(x: float, lo_hi: tuple[float, float]) -> float:
    return min(max(x, lo_hi[0]), lo_hi[1])


def viewer_range(name: str) -> tuple[float, float]:
    """The range the viewer keeps scene field ``name`` in (``scene.FIELDS``)."""
    lo_hi = FIELDS_BY_NAME[name].viewer_range
    assert lo_hi is not None, f"scene.FIELDS gives {name} no viewer_range"
    return lo_hi


#: The fields + and − can change, the bumps' strength as each technique reads it.
STRENGTH_FIELDS = ("emboss_strength", "bump_scale")


def strength_field(technique: str) -> str:
    """What + and − change for ``technique``: the first of its switches that is one of
    :data:`STRENGTH_FIELDS` (emboss: ``emboss_strength``), else ``bump_scale``."""
    info = registry().get(technique)
    switches = info.switches if info is not None else ()
    return next((s for s in switches if s in STRENGTH_FIELDS), "bump_scale")


def change_bump(state: ViewState, steps: int) -> ViewState:
    """Bump strength × ``BUMP_FACTOR**steps``: the technique's :func:`strength_field`."""
    name = strength_field(state.technique)
    value = getattr(state.scene, name) * BUMP_FACTOR ** steps
    return set_switch(state, name, _clamp(value, viewer_range(name)))


def _bump_up(state: ViewState, key: int) -> ViewState:
    return change_bump(state, +1)


def _bump_down(state: ViewState, key: int) -> ViewState:
    return change_bump(state, -1)


def powers_of_two(name: str) -> tuple[int, ...]:
    """The powers of two in field ``name``'s viewer range, ascending: the values the
    shininess and cube-size keys step through."""
    low, high = viewer_range(name)
    first, last = math.ceil(math.log2(low)), math.floor(math.log2(high))
    return tuple(2 ** k for k in range(first, last + 1))


def _drawn(scene: Scene, technique: str, name: str) -> object:
    """The value of switch ``name`` that ``technique`` draws ``scene`` with (None: it
    does not read it, or not now)."""
    if technique not in registry():
        return None
    return next((s.value for s in effective_settings(scene, technique) if s.field == name),
                None)


def step_power_of_two(state: ViewState, name: str, steps: int) -> ViewState:
    """Field ``name`` to the next power of two up (``steps`` > 0) or down in its viewer
    range that the technique draws differently: dot3 draws only powers of two up to its
    profile's maximum (``effective_settings``), so no press leaves its picture as it
    was. Where no value ahead changes the picture, the HUD says so and nothing changes."""
    current = getattr(state.scene, name)
    values = powers_of_two(name)
    ahead = [v for v in values if v > current] if steps > 0 else \
        [v for v in reversed(values) if v < current]
    drawn = _drawn(state.scene, state.technique, name)
    for value in ahead:
        if drawn is None or _drawn(state.scene.replace(**{name: value}), state.technique,
                                   name) != drawn:
            return set_switch(state, name, type(current)(value))
    where = "highest" if steps > 0 else "lowest"
    who = f"{state.technique} draws" if ahead else "the keys set"
    return state.replace(message=f"{Setting(name, drawn).text()} is the {where} {who}"
                         if drawn is not None else
                         f"{Setting(name, current).text()} is the {where} the keys set")


def _shininess_up(state: ViewState, key: int) -> ViewState:
    return step_power_of_two(state, "shininess", +1)


def _shininess_down(state: ViewState, key: int) -> ViewState:
    return step_power_of_two(state, "shininess", -1)


def _cube_size(state: ViewState, key: int) -> ViewState:
    """The next cube-map size of :func:`powers_of_two`, round."""
    sizes = powers_of_two("cube_size")
    bigger = [s for s in sizes if s > state.scene.cube_size]
    return set_switch(state, "cube_size", bigger[0] if bigger else sizes[0])


def _emboss_path(state: ViewState, key: int) -> ViewState:
    return set_switch(state, "emboss_path", cycle(EMBOSS_PATHS, state.scene.emboss_path))


def _brdf(state: ViewState, key: int) -> ViewState:
    return set_switch(state, "brdf", cycle(BRDFS, state.scene.brdf))


def _reference_mode(state: ViewState, key: int) -> ViewState:
    modes = FIELDS_BY_NAME["reference_mode"].choices or REFERENCE_MODES
    return set_switch(state, "reference_mode", cycle(modes, state.scene.reference_mode))


def _lut_size(state: ViewState, key: int) -> ViewState:
    """The next table size of :func:`powers_of_two`, round."""
    sizes = powers_of_two("lut_size")
    bigger = [s for s in sizes if s > state.scene.lut_size]
    return set_switch(state, "lut_size", bigger[0] if bigger else sizes[0])


def change_roughness(state: ViewState, steps: int) -> ViewState:
    """Roughness × ``BUMP_FACTOR**steps``, kept in its viewer range."""
    value = state.scene.roughness * BUMP_FACTOR ** steps
    return set_switch(state, "roughness", _clamp(value, viewer_range("roughness")))


def _rough_up(state: ViewState, key: int) -> ViewState:
    return change_roughness(state, +1)


def _rough_down(state: ViewState, key: int) -> ViewState:
    return change_roughness(state, -1)


def _next_heightfield(state: ViewState, key: int) -> ViewState:
    names = state.heightfields
    if not names:
        return state.replace(message="no shipped height fields found")
    return state.with_scene(heightfield=cycle(names, state.scene.heightfield), texture=None,
                            normalmap=None)


def cycle(values: tuple[str, ...], current: object) -> str:
    """The value after ``current`` in ``values``, round; the first if ``current`` is not
    one of them (a height-field array, a name from another list)."""
    k = values.index(current) if isinstance(current, str) and current in values else -1
    return values[(k + 1) % len(values)]


def _profile(state: ViewState, key: int) -> ViewState:
    return set_switch(state, "profile", cycle(tuple(PROFILES_BY_NAME), state.scene.profile))


def _precision(state: ViewState, key: int) -> ViewState:
    return set_switch(state, "precision", cycle(PRECISIONS, state.scene.precision))


def _vsync(state: ViewState, key: int) -> ViewState:
    vsync = not state.vsync
    return state.replace(vsync=vsync, message=f"vsync {'on' if vsync else 'off'}"
                         ).request("vsync")


#: The fields R puts back as they were at the start: where the camera is and looks.
VIEW_FIELDS = ("camera_distance", "camera_azimuth", "camera_elevation", "model_rotation",
               "fov")


def _reset_view(state: ViewState, key: int) -> ViewState:
    home = state.home or Scene()
    return state.with_scene(**{name: getattr(home, name) for name in VIEW_FIELDS}
                            ).replace(message="view reset")


def _print_command(state: ViewState, key: int) -> ViewState:
    return state.request("print-command")


def _toggle_compare(state: ViewState, mode: str) -> ViewState:
    return state.replace(compare="off" if state.compare == mode else mode)


def _heat_map(state: ViewState, key: int) -> ViewState:
    return _toggle_compare(state, "diff")


def _split(state: ViewState, key: int) -> ViewState:
    return _toggle_compare(state, "split")


def _pause(state: ViewState, key: int) -> ViewState:
    return state.replace(animate=not state.animate)


def _screenshot(state: ViewState, key: int) -> ViewState:
    return state.request("screenshot")


def _hud(state: ViewState, key: int) -> ViewState:
    return state.replace(hud=cycle(HUD_MODES, state.hud))


def _quit(state: ViewState, key: int) -> ViewState:
    return state.request("quit")


@dataclass(frozen=True)
class Binding:
    """One row of the key table: the keys, how they read, what they do."""

    keys: tuple[int, ...]
    label: str
    help: str
    action: Action
    repeat: bool = False  # also act on auto-repeat while the key is held
    joined: bool = False  # shown on the row before, after ", " (keeps the panel short)


#: The number keys the help row shows as a range ("wireframe .. reference"): the
#: article's demo had five; the rest are named one by one.
RANGE_KEYS = 5
#: The longest description that stays on one row of the key panel at 640×480.
ROW_CHARS = 38


def _digit_binding() -> Binding:
    """The number keys' row, from the techniques registry as it is now. Short enough
    for the HUD's key panel to stay clear of the torus at 640×480 with nine keys."""
    names = [n for n in digit_techniques() if n]
    if len(names) >= RANGE_KEYS:
        named = [f"{names[0]} .. {names[RANGE_KEYS - 1]}", *names[RANGE_KEYS:]]
        names = named if len(", ".join(named)) <= ROW_CHARS - 8 else [
            f"{names[0]} .. {names[-1]} in list order"]  # one row, whatever the count
    text = ", ".join(names) + "; 0 next"
    return Binding((*range(KEY_1, KEY_9 + 1), *range(KEY_KP_1, KEY_KP_1 + 9), KEY_0,
                    KEY_KP_0), f"1 .. {len(digit_techniques())}, 0", text, _digit)


def _toggle_binding() -> Binding:
    """Space / Tab's row: the bump techniques registered now, in cycle order."""
    ring = [t for t in BUMP_TECHNIQUES if t in registry()]
    text = f"next of {' / '.join(ring)}"
    if len(text) > ROW_CHARS:
        text = f"next: {'/'.join(ring)}"
    return Binding((KEY_SPACE, KEY_TAB), "Space / Tab", text,
                   _toggle_programs)


#: Every row after the number keys'.
_FIXED_KEYS: tuple[Binding, ...] = (
    Binding((KEY_S,), "S", "specular", _specular),
    Binding((KEY_C,), "C", "cube map on / off", _cube_map, joined=True),
    Binding((KEY_K,), "K", f"cube size {' / '.join(map(str, powers_of_two('cube_size')))}",
            _cube_size),
    Binding((KEY_LEFT_BRACKET,), "[ / ]", "shininess (x2)", _shininess_down, repeat=True),
    Binding((KEY_RIGHT_BRACKET,), "", "", _shininess_up, repeat=True),
    Binding((KEY_COMMA,), "< / >", "roughness down / up", _rough_down, repeat=True,
            joined=True),
    Binding((KEY_PERIOD,), "", "", _rough_up, repeat=True),
    Binding((KEY_M,), "M", f"mipmaps {' / '.join(MIPMAP_MODES)}", _mipmaps),
    Binding((KEY_EQUAL, KEY_KP_ADD), "+ / -", "bump strength up / down", _bump_up, repeat=True),
    Binding((KEY_MINUS, KEY_KP_SUBTRACT), "", "", _bump_down, repeat=True),
    Binding((KEY_T,), "T", f"emboss path {' / '.join(EMBOSS_PATHS)}", _emboss_path),
    Binding((KEY_B,), "B", "BRDF", _brdf),
    Binding((KEY_L,), "L", "table size", _lut_size, joined=True),
    Binding((KEY_Y,), "Y", "reference mode", _reference_mode, joined=True),
    Binding((KEY_G,), "G", f"profile {' / '.join(PROFILES_BY_NAME)}", _profile),
    Binding((KEY_E,), "E", f"precision {' / '.join(PRECISIONS)}", _precision),
    Binding((KEY_H,), "H", "next height field", _next_heightfield),
    Binding((KEY_D,), "D", "heat map of the error vs reference", _heat_map),
    Binding((KEY_W,), "W", "split technique | reference; drag line", _split),
    Binding((KEY_P,), "P", "pause the light", _pause),
    Binding((KEY_R,), "R", "reset camera", _reset_view, joined=True),
    Binding((KEY_V,), "V", "vsync", _vsync, joined=True),
    Binding((KEY_ENTER, KEY_KP_ENTER), "Enter", "print the shot command", _print_command),
    Binding((KEY_F12, KEY_X), "F12 / X", "screenshot bumpdemo-NNNN.png", _screenshot),
    Binding((KEY_F1, KEY_SLASH), "F1 / ?", "HUD: status / keys / off", _hud),
    Binding((KEY_ESCAPE,), "Esc", "quit", _quit, joined=True),
)


def key_table() -> tuple[Binding, ...]:
    """The key table, in help order; built when asked, so the number keys' row names
    the techniques registered now."""
    return (_toggle_binding(), _digit_binding(), *_FIXED_KEYS)

#: The mouse, for the help texts (the functions below implement it).
MOUSE_TABLE: tuple[tuple[str, str], ...] = (
    ("left drag, wheel", "orbit the camera, zoom"),
    ("right / shift drag", "move the light"),
)

#: Key → binding, for the actions only (the number keys' action reads the registry when
#: pressed; the labels are read from :func:`key_table` when shown).
_BY_KEY: dict[int, Binding] = {key: b for b in key_table() for key in b.keys}


#: The longest "what it does" line of the help; a longer one (the number keys' with
#: many techniques) continues on the next rows, so the HUD's key panel stays narrow.
HELP_WIDTH = 40


def help_rows() -> list[tuple[str, str]]:
    """(keys, what they do) for every documented key and mouse control; a ``joined``
    binding shares the row before ("S, C"), a long description continues on rows with
    no keys."""
    entries: list[tuple[str, str]] = []
    for b in key_table():
        if b.label and b.joined and entries:
            keys, what = entries[-1]
            entries[-1] = (f"{keys}, {b.label}", f"{what}, {b.help}")
        elif b.label:
            entries.append((b.label, b.help))
    rows = []
    for keys, what in entries:
        lines = textwrap.wrap(what, HELP_WIDTH) or [""]
        rows += [(keys, lines[0]), *(("", more) for more in lines[1:])]
    return rows + list(MOUSE_TABLE)


def help_text(indent: str = "  ") -> str:
    """The key and mouse table as aligned plain text (``view --help``, the HUD)."""
    rows = help_rows()
    width = max(len(k) for k, _ in rows)
    return "\n".join(f"{indent}{k.ljust(width)}  {v}" for k, v in rows)


def apply_key(state: ViewState, key: int, mods: int = 0, repeat: bool = False) -> ViewState:
    """The state after pressing ``key`` (a GLFW key code) with modifier bits ``mods``.

    Unknown keys and keys held with Ctrl, Alt or Super (shortcuts of the desktop)
    change nothing; ``repeat`` marks an auto-repeat event, which only the bump
    strength keys follow.
    """
    if mods & (MOD_CONTROL | MOD_ALT | MOD_SUPER):
        return state
    binding = _BY_KEY.get(key)
    if binding is None or (repeat and not binding.repeat):
        return state
    return binding.action(state, key)


# ---- mouse and time ---------------------------------------------------------------
def _rotate_y(v: tuple[float, float, float], degrees: float) -> tuple[float, float, float]:
    c, s = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))
    x, y, z = v
    return (c * x + s * z, y, -s * x + c * z)


def fit_light(light: tuple[float, ...], fallback: tuple[float, float, float]
              ) -> tuple[float, float, float]:
    """``light`` scaled down (direction kept) until every component is within the scene's
    range: rotating a light of (1e30, 1e30, 1e30) puts up to 1.7e30 into one axis, and
    a range error must never end the viewer. ``fallback`` if it is not finite."""
    if len(light) != 3 or not all(math.isfinite(x) for x in light):
        return fallback
    biggest = max(abs(x) for x in light)
    if biggest > MAX_MAGNITUDE:
        k = MAX_MAGNITUDE / biggest
        light = tuple(min(max(x * k, -MAX_MAGNITUDE), MAX_MAGNITUDE) for x in light)
    return light  # type: ignore[return-value]


def move_light(state: ViewState, d_azimuth: float, d_elevation: float) -> ViewState:
    """Turn the light about the world's +y axis, and raise it (degrees); keeps its distance."""
    light = _rotate_y(state.scene.light, d_azimuth)
    if d_elevation:
        x, y, z = light
        r, h = math.sqrt(x * x + y * y + z * z), math.hypot(x, z)
        if r > 0:
            az = math.atan2(x, z)
            el = math.radians(_clamp(math.degrees(math.atan2(y, h)) + d_elevation,
                                     (-LIGHT_ELEVATION_LIMIT, LIGHT_ELEVATION_LIMIT)))
            light = (r * math.cos(el) * math.sin(az), r * math.sin(el),
                     r * math.cos(el) * math.cos(az))
    return state.with_scene(light=fit_light(light, state.scene.light))


def drag(state: ViewState, button: int, dx: float, dy: float, mods: int = 0) -> ViewState:
    """A mouse drag by (dx, dy) screen units (y down): orbit (left) or light (right, shift)."""
    if dx == 0 and dy == 0:
        return state
    if button == MOUSE_BUTTON_RIGHT or (button == MOUSE_BUTTON_LEFT and mods & MOD_SHIFT):
        return move_light(state, dx * LIGHT_DEG_PER_PIXEL, -dy * LIGHT_DEG_PER_PIXEL)
    if button == MOUSE_BUTTON_LEFT:
        scene = state.scene
        azimuth = (scene.camera_azimuth - dx * ORBIT_DEG_PER_PIXEL + 180.0) % 360.0 - 180.0
        elevation = _clamp(scene.camera_elevation + dy * ORBIT_DEG_PER_PIXEL,
                           viewer_range("camera_elevation"))
        return state.with_scene(camera_azimuth=azimuth, camera_elevation=elevation)
    return state


def scroll(state: ViewState, steps: float) -> ViewState:
    """Wheel ``steps`` (positive: away from you, zooms in) → camera distance, clamped."""
    if steps == 0:
        return state
    distance = _clamp(state.scene.camera_distance * ZOOM_PER_STEP ** steps,
                      viewer_range("camera_distance"))
    return state.with_scene(camera_distance=distance)


def advance(state: ViewState, dt: float) -> ViewState:
    """Let ``dt`` seconds pass: the light circles unless paused (same object if not).

    It turns about the axis from the torus toward the camera, so it stays on the
    viewer's side and sweeps the bumps from every direction (an orbit about +y would
    spend half its time behind the torus, where only the ambient is left to see).
    """
    if not state.animate or dt <= 0:
        return state
    eye = state.scene.eye_position()
    axis = eye / max(math.sqrt(float(eye @ eye)), 1e-12)
    light = rotate_about(state.scene.light, axis, LIGHT_SPEED * dt)
    return state.with_scene(light=fit_light(light, state.scene.light))
