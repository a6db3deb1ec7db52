"""The stiff and extreme cases, defined once: each a scene, a frame size and what must hold.

``bumpdemo report --stiff`` measures them (:mod:`.stiff`), tests/test_report_stiff.py
asserts them, and tests/extremes/ takes its scenes from here. NumPy and scenes only:
no GL. The predicates and why each case is stiff: docs/limits.md, "The stiff cases".
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np

from ..scene import Scene

#: The frame size of every case that is not about the size.
SIZE = (64, 64)
#: A speckle is a pixel whose 8 neighbours are all covered and whose brightest channel
#: is more than this many 8-bit levels below the second-darkest of theirs: a dark dot of
#: one or two pixels, not a line (docs/limits.md, "The stiff cases").
SPECKLE_LEVELS = 64
#: Each technique's bound on RMSE (8-bit levels) against its exact counterpart over the
#: pixels either covers, silhouette included; None: not compared (wireframe draws lines,
#: reference is the exact answer). Measured worst over the cases: docs/limits.md.
RMSE_BOUND: Mapping[str, float | None] = MappingProxyType({
    "wireframe": None, "textured": 28.0, "dot3": 24.0, "emboss": 28.0,
    "perpixel": 8.0, "reference": None,
    "reflect": 12.0,  # against its counterpart, the mirror (the registry's counterpart)
    "embm": 66.0,  # against its counterpart, the offset mode
    "lut": 20.0,  # against its counterpart, the exact BRDF
})
#: Speckles a technique may draw in every case, as a fraction of the frame's pixels
#: (above it a case's own ``speckles``). embm reads its DSDT at the base level, so at
#: 64² its slopes alias and a texel reflecting the dark ground shows as a dark dot;
#: none is black (tests/test_embm.py: no pixel below the environment's darkest).
SPECKLE_FRACTION: Mapping[str, float] = MappingProxyType({"embm": 0.02})


@dataclass(frozen=True)
class StiffCase:
    """One stiff case: ``scene`` drawn at ``size`` by every report technique.

    What must hold, per technique: no NaN (colour or depth), no more speckles than
    ``speckles`` allows (default none), and RMSE against ``reference`` within
    :data:`RMSE_BOUND` or the case's ``bounds`` (None: not compared), ``why`` saying
    why a bound differs. ``stiff`` says what is extreme about it; ``known_defect``
    names a failure found and not yet fixed.
    """

    name: str
    group: str
    scene: Scene
    stiff: str
    size: tuple[int, int] = SIZE
    bounds: Mapping[str, float | None] = field(default_factory=dict)
    speckles: Mapping[str, int] = field(default_factory=dict)
    why: str = ""
    #: A defect this case shows and that is not fixed yet (the report says it, the
    #: test expects the failure): empty when everything must hold.
    known_defect: str = ""

    def rmse_bound(self, technique: str) -> float | None:
        """The RMSE ``technique`` must stay within here (None: not compared)."""
        own = CASE_BOUNDS.get(technique, {})
        return self.bounds.get(technique, own.get(self.name, RMSE_BOUND.get(technique)))

    def speckle_bound(self, technique: str) -> int:
        """How many speckles ``technique`` may draw here."""
        share = SPECKLE_FRACTION.get(technique, 0.0) * self.size[0] * self.size[1]
        return self.speckles.get(technique, CASE_SPECKLES.get(technique, {}).get(
            self.name, int(np.ceil(share))))


#: The issue-35 techniques' bounds where a case's differ from RMSE_BOUND, by technique
#: and case name, measured against their counterparts (docs/limits.md says why).
CASE_BOUNDS: Mapping[str, Mapping[str, float]] = MappingProxyType({
    # reflect: the thin tube and coarse mesh are far from the exact torus; huge bump
    # scales and cancelling normals are the 8-bit normal map's; a light above white is
    # clamped in the combiners' constants; the 1024 frame minifies the cube at level 0.
    "reflect": {"thinnest tube allowed, r = 1e-9 R": 72.0, "3 × 3 mesh": 80.0,
                "bump scale 1e6": 64.0, "bump scale 1e30": 64.0,
                "checkerboard of 2-texel squares": 32.0,
                "normals that cancel in a mip level": 64.0,
                "light brighter than white": 24.0, "1024 × 1024 frame": 20.0},
    # embm: its offset is linear in the slope and clamps at the sphere map's rim where
    # the exact mirror tilts with the normal (huge bump scales, the checkerboard,
    # cancelling normals); one 2×2 matrix for a frame whose every pixel sees the tube at
    # another angle (camera at the surface, the coarse mesh); the light's glow below
    # the torus, seen through the steepest offsets (light behind the surface).
    "embm": {"3 × 3 mesh": 110.0, "camera 1e-3 from the surface": 90.0,
             "light behind the surface": 75.0, "bump scale 1e6": 85.0,
             "bump scale 1e30": 85.0, "checkerboard of 2-texel squares": 82.0,
             "normals that cancel in a mip level": 92.0},
})
#: Speckles allowed where a case's differ from none, by technique and case name: single
#: pixels where a bump tilts the reflection onto the dark ground (the mirror has them too).
CASE_SPECKLES: Mapping[str, Mapping[str, int]] = MappingProxyType({
    "reflect": {"inside the spindle's lemon": 1, "3 × 3 mesh": 1, "1024 × 1024 frame": 1},
})


#: The cases' own light, fixed so that a new default look does not move their bounds
#: (they were measured under it).
BASE = Scene(light=(1.2, 2.2, 3.4))
FLAT = Scene(model_rotation=(0.0, 0.0, 0.0))  # torus in the xy plane, camera on +z
SIDE = (0.0, -90.0, 10.0)  # model +x faces the camera: the eye on the outer equator


def scaled(scene: Scene, k: float) -> Scene:
    """The same picture at k times the size: radii, camera and light scaled together."""
    return scene.replace(major_radius=scene.major_radius * k,
                         minor_radius=scene.minor_radius * k,
                         camera_distance=scene.camera_distance * k,
                         light=tuple(float(x) for x in np.asarray(scene.light) * k))


def surface_point(u: float, v: float, R: float = 1.0, r: float = 0.4) -> tuple[float, ...]:
    """The torus point at angles (u, v), in model space."""
    ring = R + r * np.cos(v)
    return (float(ring * np.cos(u)), float(ring * np.sin(u)), float(r * np.sin(v)))


def light_on_a_vertex() -> Scene:
    """The light exactly on vertex 100 of the default 64 × 32 mesh (ring 3, side 1):
    L = 0 there."""
    vertex = np.array(surface_point(2 * np.pi * 3 / 64, 2 * np.pi / 32))
    return BASE.replace(light=tuple(float(x) for x in BASE.model_matrix()[:3, :3] @ vertex))


def light_opposite_the_viewer() -> Scene:
    """The light straight behind the top vertex (u = 0, v = π/2) seen from the eye: H = 0."""
    p = np.array(surface_point(0.0, np.pi / 2))
    eye = FLAT.eye_position()
    return FLAT.replace(light=tuple(float(x) for x in p - (eye - p)))


def stripes_that_cancel() -> np.ndarray:
    """Heights 0 0 1 1 along s: central slopes −½ +½ +½ −½, so with a huge bump scale the
    normals are (±1, 0, ≈0) in pairs and each pair sums to zero in mip level 1."""
    return np.tile(np.array([0, 0, 1, 1], np.float32), (8, 2))


def checkerboard(n: int, square: int) -> np.ndarray:
    """A 0/255 height field of ``square``-texel squares, ``n`` texels a side."""
    return ((np.indices((n, n)) // square).sum(0) % 2 * 255).astype(np.uint8)


_COARSE = "a coarse mesh is far from the exact torus (docs/limits.md, Coarse tori)"
_NO_BUMP_SCALE = ("textured has no bumps and emboss ignores bump_scale: the exact answer "
                  "changes, they do not (docs/limits.md, Emboss)")
_TOO_SMALL = ("textured has no bumps, and emboss cannot follow bumps smaller than its "
              "shift: noise and double edges (docs/limits.md, Emboss)")
_NOT_BUMPED = {"textured": None, "emboss": None}
#: lut's Cook–Torrance cases: lut is measured against its counterpart, the exact BRDF
#: (the registry's ``counterpart``), the others against the exact formula.
_CT = {"brdf": "cook-torrance"}

CASES: tuple[StiffCase, ...] = (
    # ---- degenerate tori
    StiffCase("horn torus, r = R", "torus", BASE.replace(minor_radius=1.0, camera_distance=6.0),
              "the tube touches the axis: a pinch point where dP/du = 0"),
    StiffCase("spindle torus, r = 2R", "torus",
              BASE.replace(major_radius=0.5, minor_radius=1.0, camera_distance=6.0),
              "the tube passes through the axis: a self-intersecting surface and a lemon"),
    StiffCase("inside the spindle's lemon", "torus",
              Scene(major_radius=0.5, minor_radius=1.0, model_rotation=(0.0, -90.0, 0.0),
                    camera_distance=0.1, light=(0.3, 0.5, -5.0)),
              "the lemon faces inward: seen only from inside it (lit from beyond it), as on "
              "the mesh"),
    StiffCase("ring radius 0 (a sphere)", "torus",
              BASE.replace(major_radius=0.0, minor_radius=1.0, camera_distance=6.0),
              "R = 0: the whole ring collapses onto the axis (the ray cast uses R = 1e-9)"),
    StiffCase("hair-thin tube, r = 1e-4 R", "torus",
              Scene(minor_radius=1e-4, model_rotation=(90, 0, 0), camera_distance=1.0005,
                    fov=1.0, light=(0.3, 0.5, 2.0)),
              "a tube 1e-4 of the ring thick, seen from 5e-4 away through a 1° view"),
    StiffCase("thinnest tube allowed, r = 1e-9 R", "torus",
              Scene(minor_radius=1e-9, model_rotation=(90, 0, 0), camera_distance=1.0002,
                    fov=float(np.degrees(2 * np.arctan(1e-5))), light=(0.3, 0.5, 2.0)),
              "the least tube radius a scene accepts, seen from 2e-4 away",
              known_defect="below r ≈ 1e-8 of R + r the reference's double quartic cannot "
              "resolve the tube (Q ≈ 8R²r·δ against the rounding of its O(1) terms): its "
              "coverage and shading differ from the mesh's. The mesh is inexact there too "
              "(float32 vertices move radially in steps of 6e-8 at radius 1) and the tests' "
              "caster gives out below 1e-6, so nothing here is the exact answer; reference "
              "and mesh agree down to r = 1e-7 R, seen the same way."),
    StiffCase("3 × 3 mesh", "torus", BASE.replace(rings=3, sides=3),
              "triangles spanning 120° of the tube", bounds={
                  "textured": 80.0, "dot3": 80.0, "emboss": 80.0, "perpixel": 80.0,
                  "lut": 80.0},
              why=_COARSE),
    StiffCase("scale 1e-5", "torus", scaled(BASE, 1e-5),
              "radii, camera and light 1e-5: near the float32 rounding of small numbers"),
    StiffCase("scale 1e5", "torus", scaled(BASE, 1e5),
              "radii, camera and light 1e5: large coordinates, the same picture"),
    # ---- views
    StiffCase("grazing view, 0.5° off edge-on", "view", Scene(model_rotation=(89.5, 0.0, 0.0)),
              "the torus' plane 0.5° from the line of sight: grazing incidence"),
    StiffCase("edge-on", "view", Scene(model_rotation=(90.0, 0.0, 0.0)),
              "the eye in the torus' plane: rays parallel to it"),
    StiffCase("camera 1e5 away", "view", Scene(camera_distance=1e5, fov=0.0018),
              "a 0.0018° telephoto view: far/near of 1e5"),
    StiffCase("camera 1e8 away", "view",
              Scene(camera_distance=1e8, fov=float(np.degrees(2 * np.arctan(
                  np.tan(np.radians(0.0018) / 2) * 1e-3)))),
              "far/near of 1e8, the view narrowed to keep the torus' size"),
    StiffCase("camera 1e-3 from the surface", "view",
              Scene(model_rotation=SIDE, camera_distance=1.4 + 1e-3),
              "the near plane 5e-4 from the surface"),
    StiffCase("camera inside the tube", "view",
              Scene(model_rotation=(0.0, -90.0, 0.0), camera_distance=1.0),
              "the near wall is culled: the far side of the torus shows"),
    StiffCase("camera in the hole", "view",
              BASE.replace(model_rotation=(90, 0, 0), camera_distance=1e-6, fov=90.0),
              "the camera 1e-6 from the centre: the inner wall all around"),
    # ---- lights
    StiffCase("light at 1e30", "light", BASE.replace(light=(0.3e30, 0.55e30, 0.85e30)),
              "|L|² overflows float32: must act as a directional light"),
    StiffCase("light on a vertex (L = 0)", "light", light_on_a_vertex(),
              "L = 0 at that vertex: normalising it is undefined"),
    StiffCase("light opposite the viewer (H = 0)", "light", light_opposite_the_viewer(),
              "L̂ + V̂ = 0 at one point: H is undefined there"),
    StiffCase("light on the surface", "light",
              FLAT.replace(light=surface_point(np.pi / 64, np.pi / 2 + np.pi / 32)),
              "the light between vertices on the surface: L → 0 nearby"),
    StiffCase("light inside the tube", "light", FLAT.replace(light=(1.0, 0.0, 0.0)),
              "the light on the tube's centre circle: every point lit from behind"),
    StiffCase("light behind the surface", "light", FLAT.replace(light=(0.0, 0.0, -100.0)),
              "every lit point self-shadowed: only ambient may show"),
    StiffCase("grazing light", "light",
              FLAT.replace(camera_elevation=60.0, light=(100.0, 0.0, 0.5)),
              "the light 0.3° above the torus' plane"),
    StiffCase("black light", "light", BASE.replace(light_color=(0.0, 0.0, 0.0)),
              "light colour 0: every covered pixel black"),
    StiffCase("light brighter than white", "light", BASE.replace(light_color=(2.0, 1.5, 3.0)),
              "light colour above 1: each technique clamps where its hardware did",
              bounds={"textured": None, "dot3": None, "emboss": None, "lut": None},
              why="dot3, textured, emboss and lut clamp D_l (or D_l·(a + N·L)) to 1, the "
                  "exact answer does not (docs/limits.md)"),
    # ---- bumps
    StiffCase("bump scale 0", "bumps", BASE.replace(bump_scale=0.0),
              "a flat normal map", bounds={"emboss": None},
              why="emboss ignores bump_scale: its relief stays (docs/limits.md, Emboss)"),
    StiffCase("bump scale 1e6", "bumps", BASE.replace(bump_scale=1e6),
              "every sloped normal lies in the surface", bounds=_NOT_BUMPED,
              why=_NO_BUMP_SCALE),
    StiffCase("bump scale 1e30", "bumps", BASE.replace(bump_scale=1e30),
              "slope² overflows float32 unless clamped", bounds=_NOT_BUMPED,
              why=_NO_BUMP_SCALE),
    StiffCase("checkerboard of 2-texel squares", "bumps",
              BASE.replace(heightfield=checkerboard(64, 2)),
              "maximal slopes: 63° tilts flipping every two texels", bounds=_NOT_BUMPED,
              speckles={"emboss": 4}, why=_TOO_SMALL),
    StiffCase("normals that cancel in a mip level", "bumps",
              BASE.replace(heightfield=stripes_that_cancel(), bump_scale=1e6,
                           camera_distance=12.0),
              "pairs of opposite normals: mip level 1 averages them to zero length",
              bounds=_NOT_BUMPED, why=_NO_BUMP_SCALE),
    StiffCase("checkerboard of 1-texel squares", "bumps",
              BASE.replace(heightfield=checkerboard(64, 1)),
              "the Nyquist pattern: central differences see no slope",
              speckles={"emboss": 4}, why=_TOO_SMALL),
    # ---- specular
    StiffCase("shininess 0", "specular", BASE.replace(shininess=0.0),
              "x^0 = 1 everywhere, pow(0, 0) included; dot3 draws exponent 1",
              bounds=_NOT_BUMPED, why="textured and emboss have no specular term, and "
              "x^0 = 1 makes the exact answer's the full light colour everywhere"),
    StiffCase("shininess 128", "specular", BASE.replace(shininess=128.0),
              "above the GeForce3's stage budget: dot3 draws exponent 64"),
    StiffCase("shininess 10 000", "specular", BASE.replace(shininess=1e4),
              "a highlight less than a pixel wide; dot3 draws exponent 64"),
    StiffCase("GeForce 256, shininess 10 000", "specular",
              BASE.replace(profile="geforce256", shininess=1e4),
              "two squaring stages: dot3 draws exponent 8 for 10 000"),
    StiffCase("cube map of 1 texel a face", "specular", BASE.replace(cube_size=1),
              "the normalisation cube map at its coarsest: 6 directions",
              bounds={"dot3": 32.0}, why="dot3 normalises L and H to one of 6 directions "
              "(its default bound is for the default 64² cube map)"),
    # ---- lut: the exponent and the BRDF as a table
    StiffCase("lut: shininess 1e6", "lut", BASE.replace(shininess=1e6),
              "a highlight 1e-3 of a texel of the 256² table wide: its cell mean keeps it"),
    StiffCase("lut: table of 2 × 2 texels", "lut", BASE.replace(lut_size=2),
              "the coarsest table: the lighting is bilinear in (N·L, N·H)"),
    StiffCase("lut: Cook–Torrance, roughness 0.05", "lut",
              BASE.replace(roughness=0.05, **_CT),
              "a BRDF peak of 1/m² = 400 in one texel: the table clamps it at 1"),
    StiffCase("lut: Cook–Torrance, grazing light", "lut",
              FLAT.replace(camera_elevation=60.0, light=(100.0, 0.0, 0.5), **_CT),
              "N·L → 0 where N·V = N·L is least true; G and 1/N·V are stiff"),
    StiffCase("lut: Cook–Torrance, grazing view", "lut",
              Scene(model_rotation=(89.5, 0.0, 0.0), **_CT),
              "N·V → 0 at the silhouette: the exact 1/(4 N·V) grows, the table's does not"),
    # ---- sizes
    StiffCase("16 × 16 frame", "size", BASE, "the whole torus in 256 pixels: deep minification",
              size=(16, 16)),
    StiffCase("1024 × 1024 frame", "size", BASE, "1 Mi pixels: the texture magnified, "
              "each ray step 1/1024 of the view", size=(1024, 1024)),
)

CASES_BY_NAME: Mapping[str, StiffCase] = MappingProxyType({c.name: c for c in CASES})
