"""The report's fixed, documented inputs: the views, the settings sweep, the error
budget's chains and the tessellation sweep, all plain data.

Rows are named by the constants here (``Config.key``: technique and settings); what
each view and axis is for is in docs/report/method.md. Nothing here renders.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from ..errors import BumpdemoError
from ..maps.assets import asset_path
from ..scene import Scene
from ..techniques import technique_names
from .timing import Rule

#: The scene every view starts from (docs/report/method.md says why shininess 32).
BASE = Scene(heightfield="bricks", shininess=32.0)


@dataclass(frozen=True)
class View:
    """A camera, model pose and light: the scene fields that set what is seen."""

    name: str
    description: str
    changes: Mapping[str, Any] = field(default_factory=dict)

    def scene(self) -> Scene:
        return BASE.replace(**self.changes)


@dataclass(frozen=True)
class Config:
    """One row of the sweep: a technique with some scene settings (docs/report/method.md).

    ``label`` is short and unique within the technique; ``group`` names the sweep
    axis the row belongs to (rows of one group differ only in that axis).
    """

    technique: str
    label: str
    group: str
    settings: Mapping[str, Any] = field(default_factory=dict)
    candidate_only: Mapping[str, Any] = field(default_factory=dict)

    @property
    def name(self) -> str:
        return f"{self.technique} {self.label}"

    @property
    def key(self) -> tuple[str, tuple[tuple[str, Any], ...], tuple[tuple[str, Any], ...]]:
        """What defines the row: its technique and settings, never its label (findings
        and the budget look rows up by it, so a renamed label loses nothing)."""
        return (self.technique, tuple(sorted(self.settings.items())),
                tuple(sorted(self.candidate_only.items())))

    def reference_scene(self, view: View) -> Scene:
        """The exact target for this configuration on ``view``."""
        return view.scene().replace(**self.settings)

    def candidate_scene(self, view: View) -> Scene:
        """What the technique is asked to draw on ``view``."""
        return self.reference_scene(view).replace(**self.candidate_only)

    def setup(self, view: View) -> tuple[str, Scene]:
        """What is drawn on ``view``, so what is timed: the technique and its scene. Rows
        of one setup draw the same frames; a run times them once (``cube=64`` and the
        sweep's ``mesh=64x32`` of dot3 are one setup)."""
        return self.technique, self.candidate_scene(view)

    def settings_text(self) -> str:
        """``key=value;...`` of every setting, for the CSV (machine-checkable)."""
        merged = {**self.settings, **{f"candidate.{k}": v for k, v in
                                      self.candidate_only.items()}}
        return ";".join(f"{k}={_text(v)}" for k, v in sorted(merged.items()))


def _text(value: Any) -> str:
    if isinstance(value, bool):
        return "on" if value else "off"
    return str(value)


#: The minified view, where mipmaps decide the result (a finding reads it).
FAR = View("far", "default pose from 14 units: minified textures", {"camera_distance": 14.0})
VIEWS: tuple[View, ...] = (
    View("front", "default pose, light up right"),
    View("side", "torus turned away, low light from the left",
         {"model_rotation": (-30.0, 40.0, 10.0), "light": (-3.0, 1.0, 2.5)}),
    View("grazing", "torus facing the camera, light skimming its front face",
         {"model_rotation": (0.0, 0.0, 0.0), "light": (0.0, 4.5, 0.6)}),
    View("close", "point light just in front of the lower tube",
         {"model_rotation": (-20.0, 0.0, 0.0), "light": (0.0, -1.1, 1.0)}),
    FAR,
)

#: The mesh case (issue 36; report/mesh_case.py measures it against perpixel).
MESH_VIEW = View("mesh", "The sample torus knot (assets/meshes/knot.obj) with its normal "
                 "map of studs, turned a little", {"mesh": str(asset_path("meshes/knot.obj")),
                                                    "model_rotation": (-30.0, 20.0, 0.0)})

CUBE_SIZES = (8, 16, 32, 64, 128, 256, 512)
QUICK_CUBE_SIZES = (8, 64, 256)
EMBOSS_STRENGTHS = (0.005, 0.01, 0.02, 0.04)
QUICK_EMBOSS_STRENGTHS = (0.01, 0.04)
#: (rings, sides) of the tessellation sweep; 64×32 is the Scene default. The quick
#: sweep keeps every mesh a main-table row of a sweep technique draws (16×8, 64×32):
#: those rows are sweep points too, so every technique's line has the same meshes.
SWEEP_MESHES = ((8, 4), (16, 8), (32, 16), (64, 32), (128, 64), (256, 128), (512, 256))
QUICK_SWEEP_MESHES = ((8, 4), (16, 8), (32, 16), (64, 32), (128, 64))
#: The techniques of the tessellation sweep.
SWEEP_TECHNIQUES = ("perpixel", "dot3", "emboss")
#: The groups of rows that belong to the budget and the sweep, not the main table.
BUDGET_GROUP, SWEEP_GROUP = "error budget", "tessellation sweep"
#: The main table's cube-map axis, and the rows measured against a diffuse-only target.
CUBE_GROUP, DIFFUSE_GROUP = "cube map size", "diffuse target"
#: The main-table group of a report technique no row below names: its default settings.
DEFAULT_GROUP = "default settings"

#: Settings shared by the dot3 rows (the baseline), spelled out so the CSV says them.
DOT3_BASE = {"profile": "geforce3", "cube_map": True, "cube_size": 64, "mipmaps": "signed",
             "precision": "float"}
EMBOSS_BASE = {"emboss_path": "three-pass", "emboss_strength": 0.01}
#: embm rows are measured against the reference's offset mode (its exact mirror).
EMBM_BASE = {"reference_mode": "offset", "embm_form": "offset"}


def _dot3(label: str, group: str, candidate_only: Mapping[str, Any] | None = None,
          **changes: Any) -> Config:
    return Config("dot3", label, group, {**DOT3_BASE, **changes}, dict(candidate_only or {}))


def _emboss(label: str, group: str, **changes: Any) -> Config:
    return Config("emboss", label, group, {**EMBOSS_BASE, **changes})


def _mesh(rings: int, sides: int) -> str:
    return f"mesh={rings}x{sides}"


# The rows that findings, the budget and the heat maps name: each is also a row of the
# sweep below, and they are looked up by their key (technique and settings).
REFERENCE = Config("reference", "self", "ground truth")
TEXTURED = Config("textured", "no bumps", "floor")
PERPIXEL = Config("perpixel", _mesh(64, 32), "faceting", {"rings": 64, "sides": 32})
DOT3 = _dot3("cube=64", CUBE_GROUP, cube_size=64)  # the dot3 baseline
DOT3_NO_CUBE = _dot3("cube=off", "normalisation", cube_map=False)
DOT3_NO_CUBE_COARSE = _dot3("cube=off mesh=16x8", "normalisation", cube_map=False,
                            rings=16, sides=8)
DOT3_COARSE = _dot3(_mesh(16, 8), "normalisation", rings=16, sides=8)
DOT3_NAIVE_MIPS = _dot3("mip=naive", "mipmaps", mipmaps="naive")
DOT3_NO_MIPS = _dot3("mip=none", "mipmaps", mipmaps="none")
DOT3_GEFORCE256 = _dot3("geforce256", "profile", profile="geforce256")
DOT3_GEFORCE256_9BIT = _dot3("geforce256 precision=geforce", "profile",
                             profile="geforce256", precision="geforce")
DOT3_EXPONENT_8 = _dot3("geforce3 n=8", "specular exponent",
                        candidate_only={"shininess": 8.0})
EMBOSS = _emboss("k=0.01", "strength", emboss_strength=0.01)  # the emboss baseline
EMBOSS_MULTITEXTURE = _emboss("multitexture", "path", emboss_path="multitexture")
#: reflect's rows, measured against the mirror (its exact counterpart).
MIRROR = {"reference_mode": "mirror"}
REFLECT = Config("reflect", "local eye", "eye vector", {**MIRROR, "reflect_eye": "local"})
REFLECT_CONST = Config("reflect", "const eye", "eye vector", {**MIRROR, "reflect_eye": "const"})
EMBM = Config("embm", "offset", "form", dict(EMBM_BASE))  # the embm baseline
EMBM_LUMINANCE = Config("embm", "luminance", "form", {**EMBM_BASE, "embm_form": "luminance"})
#: lut's rows: measured against reference's brdf mode (the exact BRDF).
LUT_BASE = {"reference_mode": "brdf", "brdf": "blinn", "lut_size": 256}
LUT_SIZES, QUICK_LUT_SIZES = (16, 32, 64, 128, 512, 1024), (32,)
LUT = Config("lut", "blinn n=32", "lut BRDF", LUT_BASE)
LUT_COOK_TORRANCE = Config("lut", "cook-torrance m=0.3", "lut BRDF",
                           {**LUT_BASE, "brdf": "cook-torrance", "roughness": 0.3})


def sweep(*, quick: bool) -> tuple[Config, ...]:
    """The main table's configurations, in report order (quick: fewer values per axis).

    Every axis appears in the quick sweep too, so the test of the quick report
    covers every group. The rows are those of the techniques registered for the
    report; one the rows below do not name gets one row of its default settings.
    """
    cubes = QUICK_CUBE_SIZES if quick else CUBE_SIZES
    strengths = QUICK_EMBOSS_STRENGTHS if quick else EMBOSS_STRENGTHS
    configs: list[Config] = [
        REFERENCE,
        Config("wireframe", "lines", "no shading"),
        TEXTURED,
        Config("textured", "diffuse", DIFFUSE_GROUP, {"specular": False}),
        PERPIXEL,
    ]
    configs += [_dot3(f"cube={n}", CUBE_GROUP, cube_size=n) for n in cubes]
    configs += [
        DOT3_NO_CUBE, DOT3_NO_CUBE_COARSE, DOT3_COARSE, DOT3_NAIVE_MIPS, DOT3_NO_MIPS,
        _dot3("precision=geforce", "precision", precision="geforce"),
        DOT3_GEFORCE256, DOT3_GEFORCE256_9BIT, DOT3_EXPONENT_8,
        _dot3("diffuse", DIFFUSE_GROUP, specular=False),
    ]
    configs += [_emboss(f"k={k:g}", "strength", emboss_strength=k) for k in strengths]
    configs += [
        EMBOSS_MULTITEXTURE,
        _emboss("diffuse", DIFFUSE_GROUP, specular=False),
        EMBM, EMBM_LUMINANCE,
        LUT, LUT_COOK_TORRANCE,
    ]
    configs += [REFLECT, REFLECT_CONST]
    configs += [Config("lut", f"table={n}", "lut table size", {**LUT_BASE, "lut_size": n})
                for n in (QUICK_LUT_SIZES if quick else LUT_SIZES)]
    wanted = technique_names(where="in_report")
    configs = [c for c in configs if c.technique in wanted]
    named = {c.technique for c in configs}
    configs += [Config(t, "default", DEFAULT_GROUP) for t in wanted if t not in named]
    return tuple(configs)


@dataclass(frozen=True)
class Step:
    """One step of a budget chain: the approximation it switches on, and the result."""

    source: str
    config: Config


@dataclass(frozen=True)
class Chain:
    """A budget bar: from the exact picture (error 0) through ``steps`` to ``name``."""

    name: str
    steps: tuple[Step, ...]


def _step(technique: str, label: str, **candidate: Any) -> Config:
    return Config(technique, label, BUDGET_GROUP, dict(DOT3_BASE), candidate)


FACETING = Step("mesh faceting", PERPIXEL)
PER_VERTEX = Step("per-vertex L/H", _step("step:per-vertex", "float map"))
EIGHT_BIT = Step("8-bit normal map", _step("step:8-bit", "signed mips"))
CUBE = Step("cube map 64², 8-bit", _step("step:cube", "signed mips"))


def _budget() -> tuple[Chain, ...]:
    """The budget chains (docs/report/method.md); the last step is the technique."""
    gf3 = (FACETING, PER_VERTEX, EIGHT_BIT, CUBE,
           Step("power-of-two exponent", _step("step:exponent", "geforce3")),
           Step("register combiners", DOT3))
    naive = (FACETING, PER_VERTEX, EIGHT_BIT,
             Step("naive mipmaps", _step("step:8-bit", "naive mips", mipmaps="naive")),
             Step("cube map 64², 8-bit", _step("step:cube", "naive mips", mipmaps="naive")),
             Step("power-of-two exponent", _step("step:exponent", "naive mips",
                                                  mipmaps="naive")),
             Step("register combiners", DOT3_NAIVE_MIPS))
    gf256 = (FACETING, PER_VERTEX, EIGHT_BIT, CUBE,
             Step("power-of-two exponent", _step("step:exponent", "geforce256",
                                                  profile="geforce256")),
             Step("three passes (GeForce 256)", DOT3_GEFORCE256),
             Step("9-bit registers", DOT3_GEFORCE256_9BIT))
    no_spec = {"specular": False}
    emboss = (FACETING,
              Step("no specular", Config("perpixel", "no specular", BUDGET_GROUP, {},
                                         no_spec)),
              Step("per-vertex lighting", Config("step:per-vertex", "no specular",
                                                 BUDGET_GROUP, {}, no_spec)),
              Step("first-order slope, shift", Config("step:emboss-float", "float heights",
                                                      BUDGET_GROUP, dict(EMBOSS_BASE))),
              Step("8-bit heights", EMBOSS))
    embm = tuple(Step(source, Config(f"step:embm-{k}", "offset", BUDGET_GROUP,
                                     dict(EMBM_BASE)))
                 for k, source in enumerate(EMBM_SOURCES[:-1], start=1)) + (
        Step(EMBM_SOURCES[-1], EMBM),)
    reflect = tuple(Step(source, Config(f"step:reflect-{step}", "local eye", BUDGET_GROUP,
                                        dict(REFLECT.settings)))
                    for source, step in (("mesh, per-vertex L", "mesh"),
                                         ("per-vertex Fresnel", "fresnel"),
                                         ("8-bit normal map", "8-bit"),
                                         ("environment 128², 8-bit", "cube")))
    return (Chain("dot3 GeForce3", gf3), Chain("dot3 naive mipmaps", naive),
            Chain("dot3 GeForce 256", gf256), Chain("emboss", emboss),
            Chain("reflect", (*reflect, Step("texture shaders, combiners", REFLECT))),
            Chain("reflect const eye", (*reflect, Step("constant eye", REFLECT_CONST))),
            Chain("embm", embm),
            _lut_chain("lut Blinn", LUT), _lut_chain("lut Cook-Torrance", LUT_COOK_TORRANCE))

#: embm's error sources in its chain's order (steps 1-5 of the reference's offset mode,
#: shaders/embm/offset_mode.glsl, then embm itself).
EMBM_SOURCES = ("sphere map 256², 8-bit", "first-order offset", "one 2×2 matrix (no "
                "tangent-space rotation)", "DSDT base level only", "8-bit DSDT",
                "mesh, per-vertex sphere texgen")


def _lut_chain(name: str, final: Config) -> Chain:
    """lut's chain from the exact BRDF (reference's brdf mode) to lut; the two-variable
    step only where the BRDF needs it (Blinn's is exact)."""
    def step(source: str, technique: str) -> Step:
        return Step(source, Config(technique, final.label, BUDGET_GROUP, final.settings))

    reduced = () if final.settings["brdf"] == "blinn" else (
        step("two-variable BRDF (N·V = N·L)", "step:lut-reduced"),)
    return Chain(name, (
        step("mesh faceting", "step:lut-mesh"),
        step("per-vertex L/V/H, interpolated", "step:lut-vertex"),
        step("8-bit normal map", "step:lut-8bit"), *reduced,
        step(f"table {final.settings['lut_size']}², cell means", "step:lut-table"),
        step("8-bit table", "step:lut-table8"),
        Step("register combiners", final)))


BUDGET: tuple[Chain, ...] = _budget()
#: The chains a finding names: dot3 on the GeForce3, and emboss.
DOT3_CHAIN, EMBOSS_CHAIN = BUDGET[0], BUDGET[3]


def tessellation_sweep(*, quick: bool) -> tuple[Config, ...]:
    """The sweep's configurations: every technique of :data:`SWEEP_TECHNIQUES` per mesh."""
    meshes = QUICK_SWEEP_MESHES if quick else SWEEP_MESHES
    base = {"perpixel": {}, "dot3": DOT3_BASE, "emboss": EMBOSS_BASE}
    return tuple(Config(t, _mesh(r, s), SWEEP_GROUP, {**base[t], "rings": r, "sides": s})
                 for t in SWEEP_TECHNIQUES for r, s in meshes)


def all_configs(*, quick: bool) -> tuple[Config, ...]:
    """Every configuration a run measures, each once by its key (the budget and the
    tessellation sweep reuse main rows)."""
    seen: dict[tuple[Any, ...], Config] = {}
    for c in (*sweep(quick=quick), *(s.config for ch in BUDGET for s in ch.steps),
              *tessellation_sweep(quick=quick)):
        seen.setdefault(c.key, c)
    return tuple(seen.values())


def views(*, quick: bool) -> tuple[View, ...]:
    """The views: all of them, or (quick) the default, the grazing and the minified one."""
    if not quick:
        return VIEWS
    return tuple(v for v in VIEWS if v.name in ("front", "grazing", "far"))


@dataclass(frozen=True)
class Plan:
    """What one report run renders, and how it times it.

    Each (view, configuration) — a *case* — is timed by the :class:`~.timing.Rule` of
    :attr:`rule`: at least ``min_frames`` frames, then more until the ``confidence``
    interval of its median lies within ±``tolerance`` of it (the bound), but never more
    than ``frames`` frames nor (once ``min_frames`` are in) more than ``case_seconds`` of
    timed frames; a case that stops before its interval is within the bound is marked
    as not settled. The frames are collected in up to ``rounds`` rounds over the cases
    (docs/report/method.md). ``min_frames`` 0 means ``frames``: a fixed count, no
    settling. ``quick``: the quick run, whose times are indicative only.
    """

    views: tuple[View, ...]
    configs: tuple[Config, ...]
    size: tuple[int, int]
    frames: int
    rounds: int = 1
    min_frames: int = 0
    tolerance: float = 0.05
    confidence: float = 0.95
    case_seconds: float = math.inf
    quick: bool = False

    @property
    def rule(self) -> Rule:
        return Rule(bound=self.tolerance, confidence=self.confidence,
                    min_frames=self.min_frames, max_frames=self.frames,
                    case_seconds=self.case_seconds, rounds=self.rounds)

    @property
    def indicative(self) -> bool:
        """Whether the times only indicate: a quick run, or a fixed few frames per case
        with no settling (no interval to judge them by)."""
        return self.quick or self.rule.fixed

    @property
    def first_frames(self) -> int:
        """The frames every case gets in the first round (``min_frames``, at most ``frames``)."""
        return self.rule.first_frames

    def frames_in_round(self, round_index: int) -> int:
        """How many frames a case still timed gets in round ``round_index`` (from 0)."""
        return self.rule.frames_in_round(round_index)


#: Full run: 384×384 keeps the far torus about 90 pixels wide, big enough for its
#: mipmaps to show. Each case is timed until the 95 % confidence interval of its
#: median is within ±5 % (the bound), with 8 to 60 frames and, once the first 8 are
#: in, at most 0.2 s of timed frames: a case of 3 ms or less may take all 60, the
#: ray-cast reference and the 512×256 meshes stop at 8. A case that stops before its
#: interval is within the bound is marked "did not settle" (CSV column ``settled``).
FULL_SIZE, FULL_FRAMES, FULL_ROUNDS = (384, 384), 60, 10
FULL_MIN_FRAMES, FULL_CASE_SECONDS, TOLERANCE, CONFIDENCE = 8, 0.2, 0.05, 0.95
QUICK_SIZE, QUICK_FRAMES = (128, 128), 3
#: The smallest frame side a report measures: below it the torus covers no pixel in
#: some view (1x1, 400x1: every error 0, nothing to plot on a log axis), and the error
#: figures of a few pixels say nothing.
MIN_SIDE = 16


def check_size(size: tuple[int, int]) -> tuple[int, int]:
    """``size`` if a report can measure at it, else BumpdemoError naming the minimum."""
    if min(size) < MIN_SIDE:
        raise BumpdemoError(f"a report needs frames of at least {MIN_SIDE}x{MIN_SIDE}, "
                            f"got {size[0]}x{size[1]}; give a larger --size")
    return size


def plan(*, quick: bool, size: tuple[int, int] | None = None,
         frames: int | None = None) -> Plan:
    """The run's plan; ``size`` and ``frames`` (the most frames a case gets) override
    the quick/full defaults.

    Quick runs time a fixed ``frames`` in one round (speed matters more than steady
    times there).
    """
    size = check_size(size or (QUICK_SIZE if quick else FULL_SIZE))
    chosen = views(quick=quick), all_configs(quick=quick)
    if quick:
        return Plan(*chosen, size, frames or QUICK_FRAMES, quick=True)
    frames = frames or FULL_FRAMES
    first = min(FULL_MIN_FRAMES, frames)
    return Plan(*chosen, size, frames, rounds=min(FULL_ROUNDS, 1 + frames - first),
                min_frames=first, tolerance=TOLERANCE, confidence=CONFIDENCE,
                case_seconds=FULL_CASE_SECONDS)
