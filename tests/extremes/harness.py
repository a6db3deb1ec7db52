"""Shared machinery of the extreme-case tests: render every technique, compare by statistics.

Every GPU case renders a small frame (:data:`SIZE`) of each technique with the
session's one renderer, and reads the depth buffer of the ``perpixel`` frame to
know which pixels the torus covers (the mesh techniques draw the same mesh with the
same transform, so they cover the same pixels; ``reference`` ray-casts the analytic
torus, whose silhouette a coarse mesh does not share, so it must only draw here and
is checked against a NumPy ray caster in tests/extremes/test_raycast.py).
Comparisons are statistics over those pixels, in 8-bit levels: the **mean** |Δ|
over all channels, and the **99th percentile** of the per-pixel largest channel
|Δ| (so that silhouette pixels, whose mip level and coverage are the least stable,
may differ more, but no more than 1 % of them).

What each technique is compared with, and why (:func:`comparable_reference`) — always
``perpixel``, the article's exact formula on the *same mesh* (until issue 13 this was
the ``reference`` technique; the bounds below were measured against it), so that
these bounds measure the technique's shading, not the mesh's faceting:

* ``dot3`` — with ``reference`` at the *exponent dot3 actually uses*
  (:func:`bumpdemo.techniques.dot3.program.specular_power`: the largest power of two ≤ the
  shininess that the stages reach, at least 1) and with the light colour and the
  ambient clamped to [0, 1] (the combiners' constant registers hold [0, 1]). The
  rest of the difference is legitimate and bounded by :data:`TOLERANCE`: 8-bit
  normal map (±0.5/127 per component) with 8-bit signed mipmaps instead of float
  ones; 64² cube map with 8-bit texels, linearly filtered (≈ 1° of direction); the
  combiners' EXPAND_NORMAL bias ``2x − 1`` on ``(128 + 127n)/255`` bytes (≈ 1 % on
  a dot product); L and H formed *per vertex* and interpolated in tangent space
  instead of per pixel. The specular power amplifies the direction errors
  (d(x^n) = n·x^(n−1)·dx): at n = 64 a 1° error in H moves a highlight pixel by
  tens of levels, which is why the 99th percentile bound is wide while the mean is
  tight.
* ``textured`` — with ``reference`` without specular and with a *flat* normal map
  (``bump_scale = 0``): both are the same diffuse formula, per vertex (Gouraud)
  against per pixel, and the reference has Kilgard's self-shadowing ramp
  ``clamp(8·L_z, 0, 1)``, which darkens a band at the terminator.
* ``emboss`` — with ``reference`` without specular (emboss is diffuse only): emboss
  is a first-order approximation (height difference along a shift of
  ``emboss_strength`` texture units instead of the normal), lit per vertex, so only a
  loose bound holds. Emboss has no bump scale, so it is compared only where the
  scene keeps the default one.
* textured and emboss are not compared for a light colour above 1: their
  fixed-function vertex lighting clamps ``D_l·(a + N·L)`` to 1 as OpenGL 1.x did,
  the reference modulates by ``D_l`` unclamped (tests/extremes/test_shading.py checks
  them another way).
* ``wireframe`` — lines, nothing to compare; it must draw and be stable.

Stability (:func:`assert_stable`): a small perturbation of the input (the light
moved by 1e-3 of the torus' size) may change a frame only a little — mean ≤
:data:`STABLE_MEAN`, 99th percentile ≤ :data:`STABLE_P99` levels — away from true
discontinuities (a highlight of power 10 000 is one pixel wide and jumps: the
tests say where they skip it). A NaN, a branch that flips (a cliff) or a
normalisation that collapses shows as far more.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bumpdemo import Scene
from bumpdemo.techniques import technique_names
from bumpdemo.techniques.dot3.program import specular_power

SIZE = (64, 64)


def all_techniques() -> tuple[str, ...]:
    """The techniques the extremes suite draws: those registered for it, read now."""
    return technique_names(where="in_extremes")


DEFAULT_BUMP_SCALE = Scene().bump_scale


@dataclass(frozen=True)
class Bound:
    """Allowed difference in 8-bit levels: mean |Δ| and 99th percentile of max-channel |Δ|."""

    mean: float
    p99: float


#: Bounds against the comparable reference (module docstring), in 8-bit levels.
#: Measured on llvmpipe over every case of tests/extremes that uses them, the worst
#: values were dot3 1.3 / 21.5, textured 0.9 / 8, emboss 6.2 / 40 (mean / p99);
#: the bounds leave 1.5× to 2× of room for another rasteriser's filtering and
#: rounding. They hold from about 24×12 quads up (at 64×32 the default scene gives
#: 0.5 / 7, 0.4 / 5 and 5.8 / 30); coarser tori are not compared (see test_geometry).
TOLERANCE = {
    "dot3": Bound(mean=2.5, p99=32.0),
    "textured": Bound(mean=2.0, p99=16.0),
    "emboss": Bound(mean=10.0, p99=56.0),
}
#: Stability bounds: measured worst 0.04 / 2 levels for a nudge of 1e-3 of the size.
STABLE_MEAN = 0.25
STABLE_P99 = 4.0


@dataclass(frozen=True)
class Shot:
    image: np.ndarray  # (h, w, 3) uint8, row 0 on top
    covered: np.ndarray  # (h, w) bool: the torus is drawn there


@dataclass(frozen=True)
class Stats:
    mean: float
    p99: float
    pixels: int

    def within(self, bound: Bound) -> bool:
        return self.mean <= bound.mean and self.p99 <= bound.p99

    def __str__(self) -> str:
        return f"mean |Δ| {self.mean:.2f}, p99 {self.p99:.1f} over {self.pixels} pixels"


def render(renderer, scene: Scene, technique: str, size: tuple[int, int] = SIZE) -> Shot:  # noqa: ANN001
    """One frame and the pixels its depth buffer says are covered."""
    image = renderer.render(scene, technique, size)
    depth = renderer.framebuffer(size).read(attachment=-1, components=1, dtype="f4")
    depth = np.frombuffer(depth, dtype=np.float32).reshape(size[1], size[0])[::-1]
    assert image.dtype == np.uint8 and image.shape == (size[1], size[0], 3)
    assert np.isfinite(depth).all()
    return Shot(image, depth < 1.0)


def stats(a: np.ndarray, b: np.ndarray, mask: np.ndarray) -> Stats:
    """Mean |Δ| over the channels of the masked pixels, and the 99th percentile of the
    per-pixel largest channel |Δ|, in 8-bit levels."""
    diff = np.abs(a.astype(np.int16) - b.astype(np.int16))[mask]
    if diff.size == 0:
        return Stats(0.0, 0.0, 0)
    return Stats(float(diff.mean()), float(np.percentile(diff.max(axis=-1), 99)),
                 int(mask.sum()))


def comparable_reference(scene: Scene, technique: str) -> Scene | None:
    """The ``perpixel`` scene a technique's frame should be close to (module docstring),
    or None where no comparison is meaningful."""
    if technique == "dot3":
        power = float(specular_power(scene)) if scene.specular else scene.shininess
        changes = dict(shininess=power, ambient=min(scene.ambient, 1.0),
                       light_color=tuple(float(c) for c in np.clip(scene.light_color, 0, 1)))
        if all(getattr(scene, k) == v for k, v in changes.items()):
            return scene  # the reference frame itself
        return scene.replace(**changes)
    if max(scene.light_color) > 1.0:
        return None  # fixed-function lighting clamps D_l·(a + N·L), the reference does not
    if technique == "textured":
        return scene.replace(specular=False, bump_scale=0.0)
    if technique == "emboss" and scene.bump_scale == DEFAULT_BUMP_SCALE:
        return scene.replace(specular=False)
    return None


def check_all(renderer, scene: Scene, *, techniques=None,  # noqa: ANN001
              tolerance: dict[str, Bound] | None = None, size=SIZE,
              min_covered: float = 0.02) -> dict[str, Shot]:
    """Render ``scene`` with every technique; each must draw, and each must lie within
    its bound of its comparable reference. Returns the frames."""
    tolerance = TOLERANCE if tolerance is None else tolerance
    frames = {name: render(renderer, scene, name, size)
              for name in (all_techniques() if techniques is None else techniques)}
    reference = frames.get("perpixel") or render(renderer, scene, "perpixel", size)
    covered = reference.covered
    assert covered.mean() >= min_covered, f"the torus covers only {covered.mean():.1%}"
    failures = []
    for name, frame in frames.items():
        if name in ("wireframe", "reference"):
            assert frame.covered.any(), f"{name} drew nothing"
            continue
        assert np.array_equal(frame.covered, covered), f"{name} covers other pixels"
        truth = comparable_reference(scene, name)
        if truth is None or name not in tolerance:
            continue
        expected = (reference if truth is scene else render(renderer, truth, "perpixel",
                                                             size)).image
        result = stats(frame.image, expected, covered)
        if not result.within(tolerance[name]):
            failures.append(f"{name}: {result} (allowed {tolerance[name]})")
    assert not failures, "; ".join(failures)
    return frames


def assert_stable(renderer, scene: Scene, perturbed: Scene, *,  # noqa: ANN001
                  techniques=None, mean: float = STABLE_MEAN,
                  p99: float = STABLE_P99, size=SIZE) -> None:
    """A small change of the input changes every technique's frame only a little."""
    failures = []
    for name in all_techniques() if techniques is None else techniques:
        a, b = render(renderer, scene, name, size), render(renderer, perturbed, name, size)
        result = stats(a.image, b.image, a.covered | b.covered)
        if result.mean > mean or result.p99 > p99:
            failures.append(f"{name}: {result}")
    assert not failures, "unstable: " + "; ".join(failures)


def nudge_light(scene: Scene, amount: float = 1e-3) -> Scene:
    """The scene with the light moved by ``amount`` × the torus' size."""
    size = scene.major_radius + scene.minor_radius
    step = amount * size * np.array([0.6, -0.5, 0.62])
    return scene.replace(light=tuple(np.asarray(scene.light) + step))


def numpy_side(scene: Scene, mesh=None) -> dict[str, np.ndarray]:  # noqa: ANN001
    """Every NumPy result a frame of ``scene`` depends on, each checked to be finite.

    The mesh and its frame, the matrices, the light and eye in model space, the
    per-vertex tangent-space L and H, the fixed-function colours, the emboss shift,
    the cube-map face coordinates of L, the Dot3 formula on the flat normal, the
    height field, its normal map, both mip chains and the emboss maps.
    """
    from bumpdemo.geometry import torus
    from bumpdemo.maps.cubemap import cube_face_coords
    from bumpdemo.maps.emboss import emboss_mip_chains
    from bumpdemo.maps.heightfield import load_heightfield
    from bumpdemo.maps.mipmaps import float_mip_chain, signed_mip_chain
    from bumpdemo.maps.normalmap import normal_map
    from bumpdemo.shading.per_pixel import shade_dot3
    from bumpdemo.shading.per_vertex import (
        emboss_shift,
        fixed_function_light,
        safe_normalize,
        to_tangent_space,
    )
    from tests.helpers import twin_arguments

    if mesh is None:
        mesh = torus(scene.major_radius, scene.minor_radius, scene.rings, scene.sides,
                     scene.texture_repeat)
    p, n, t, b = (np.asarray(x, np.float64) for x in
                  (mesh.position, mesh.normal, mesh.tangent, mesh.binormal))
    light, eye = scene.light_model_space(), scene.eye_model_space()
    to_l, to_v = light - p, eye - p
    light_t = to_tangent_space(to_l, t, b, n)
    half_t = to_tangent_space(safe_normalize(safe_normalize(to_l) + safe_normalize(to_v)),
                              t, b, n)
    flat = np.broadcast_to([0.0, 0.0, 1.0], light_t.shape)
    height = load_heightfield(scene.heightfield)
    nmap = normal_map(height, scene.bump_scale)
    bumps, inverted = emboss_mip_chains(height)
    out = {
        "mesh": mesh.interleaved(),
        "matrices": np.stack([scene.model_matrix(), scene.view_matrix(),
                              scene.projection_matrix(1.0)]),
        "light_eye": np.stack([light, eye]),
        "light_t": light_t, "half_t": half_t,
        "fixed_function": fixed_function_light(p, n, light, np.asarray(scene.light_color),
                                               scene.ambient),
        "emboss_shift": emboss_shift(p, t, b, n, light, scene.emboss_strength),
        "cube_st": np.stack(cube_face_coords(light_t.astype(np.float32))[1:]),
        "dot3_flat": shade_dot3(flat, 1.0, light_t, half_t, 1.0, **twin_arguments(scene)),
        "height": height, "normals": nmap.vectors,
        "signed_mips": np.concatenate([m.reshape(-1) for m in signed_mip_chain(nmap.rgba)]),
        "float_mips": np.concatenate([m.reshape(-1) for m in float_mip_chain(nmap.vectors)]),
        "emboss_mips": np.concatenate([m.reshape(-1) for m in bumps + inverted]),
    }
    bad = [name for name, value in out.items() if not np.isfinite(value).all()]
    assert not bad, f"NaN or inf in {', '.join(bad)}"
    return out


def check_case(renderer, scene: Scene) -> None:  # noqa: ANN001
    """The NumPy side, every technique against the reference, and stability under a
    light nudge: the whole check of one extreme scene."""
    numpy_side(scene)
    check_all(renderer, scene)
    assert_stable(renderer, scene, nudge_light(scene))
