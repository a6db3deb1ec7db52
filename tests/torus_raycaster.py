"""An independent float64 NumPy ray caster of the analytic torus: the test oracle of `reference`.

It shares nothing with ``shaders/reference/`` but the definitions: the scene's
matrices, the torus' (u, v) parametrisation and tangent frame
(:mod:`bumpdemo.geometry`), the normal and colour maps' texels, and the formula
(:func:`bumpdemo.shading.per_pixel.shade_dot3`). The method is different on every step:

* rays: each pixel centre unprojected through the inverse of projection × model-view
  (the shader builds forward + x·right + y·up instead);
* hits: the torus quartic ``(|p|² + R² − r²)² − 4R²ρ² = 0`` in torus units, with the
  ray origin moved to the bounding sphere, solved for all four roots at once as the
  eigenvalues of its companion matrices, each real root polished by Newton's method
  on the exact implicit function of its sheet (the shader sphere-traces a distance);
* culling: of the roots in front of the near plane, the first whose sheet faces the
  eye — the outer sheet ``(ρ − R)² + z² = r²`` where the ray enters it, the spindle's
  lemon ``(ρ + R)² + z² = r²`` where it leaves it (what the mesh's back-face culling
  shows, see ``shaders/reference/reference.frag``);
* level of detail: the neighbouring pixels' rays intersected with the hit's tangent
  plane (finite differences, the shader differentiates analytically), then OpenGL's
  ``λ = log2 ρ`` with trilinear filtering between box-filtered levels done in NumPy.

``cast`` returns the hits; ``shade`` the 8-bit picture the reference should draw.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from bumpdemo.maps.heightfield import load_color_texture, load_heightfield
from bumpdemo.maps.mipmaps import float_mip_chain, naive_mip_chain
from bumpdemo.maps.normalmap import normal_map
from bumpdemo.scene import Scene, color_source
from bumpdemo.shading.per_pixel import shade_dot3
from tests.helpers import twin_arguments


@dataclass(frozen=True)
class Hits:
    """Per pixel (rows top to bottom): coverage, and at covered pixels the hit (torus units)."""

    covered: np.ndarray   # (h, w) bool
    point: np.ndarray     # (h, w, 3)
    direction: np.ndarray  # (h, w, 3) unit ray direction
    t: np.ndarray         # (h, w) distance from the eye
    sheet: np.ndarray     # (h, w) +1 outer, -1 lemon
    origin: np.ndarray    # (3,) the eye
    unit: float           # R + r: scene units per torus unit


#: A block of a frame's pixels: (x0, y0, w, h), rows counted from the top.
Window = tuple[int, int, int, int]


def pixel_rays(scene: Scene, size: tuple[int, int], offset: tuple[float, float] = (0.0, 0.0),
               window: Window | None = None) -> tuple[np.ndarray, np.ndarray, float]:
    """Eye (torus units) and unit directions (h, w, 3) of the pixel centres (+ offset px),
    of the whole frame or of ``window``'s pixels only (sampling a large frame)."""
    w, h = size
    x0, y0, ww, wh = (0, 0, w, h) if window is None else window
    unit = scene.major_radius + scene.minor_radius
    mvp = scene.projection_matrix(w / h) @ scene.modelview_matrix()
    inv = np.linalg.inv(mvp)
    x = (np.arange(x0, x0 + ww) + 0.5 + offset[0]) / w * 2 - 1
    y = ((h - np.arange(y0, y0 + wh) - 0.5 - offset[1]) / h * 2 - 1)  # row 0 on top
    ndc = np.stack(np.broadcast_arrays(x[None, :], y[:, None], 0.0, 1.0), axis=-1)
    world = ndc @ inv.T
    points = world[..., :3] / world[..., 3:4]
    eye = scene.eye_model_space()
    d = points - eye
    d /= np.linalg.norm(d, axis=-1, keepdims=True)
    return eye / unit, d, unit


def _sheet_g(p: np.ndarray, R: float, r: float, sheet: np.ndarray) -> np.ndarray:
    rho = np.hypot(p[..., 0], p[..., 1])
    return (rho - sheet * R) ** 2 + p[..., 2] ** 2 - r * r


def _sheet_grad(p: np.ndarray, R: float, sheet: np.ndarray) -> np.ndarray:
    rho = np.hypot(p[..., 0], p[..., 1])
    safe = np.where(rho > 0, rho, 1.0)
    radial = np.where((rho > 0)[..., None], p[..., :2] / safe[..., None], [1.0, 0.0])
    q = rho - sheet * R
    return np.concatenate([2 * q[..., None] * radial, 2 * p[..., 2:3]], axis=-1)


def cast(scene: Scene, size: tuple[int, int], offset: tuple[float, float] = (0.0, 0.0),
         window: Window | None = None) -> Hits:
    """The first visible hit of every pixel's ray (see the module docstring)."""
    eye, d, unit = pixel_rays(scene, size, offset, window)
    R, r = scene.major_radius / unit, scene.minor_radius / unit
    near, far = (x / unit for x in scene.clip_planes())
    forward = -np.linalg.inv(scene.modelview_matrix())[:3, 2]
    depth_per_t = d @ forward  # eye depth per unit t
    # Move the origin to the bounding sphere (radius 1) to keep the quartic tame.
    b = d @ eye
    perp = eye - b[..., None] * d
    disc = 1.0 - np.sum(perp * perp, axis=-1)
    t_in = np.where(disc >= 0, -b - np.sqrt(np.maximum(disc, 0)), np.inf)
    shift = np.where(np.isfinite(t_in), np.maximum(t_in, 0.0), 0.0)
    o = eye + shift[..., None] * d
    # Quartic in s (t = shift + s): A(s) = s² + 2βs + k, ρ² = a2 s² + 2γs + c0.
    beta = np.sum(o * d, axis=-1)
    k = np.sum(o * o, axis=-1) + R * R - r * r
    a2 = d[..., 0] ** 2 + d[..., 1] ** 2
    gamma = o[..., 0] * d[..., 0] + o[..., 1] * d[..., 1]
    c0 = o[..., 0] ** 2 + o[..., 1] ** 2
    coeffs = np.stack([4 * beta, 4 * beta ** 2 + 2 * k - 4 * R * R * a2,
                       4 * beta * k - 8 * R * R * gamma, k * k - 4 * R * R * c0], axis=-1)
    flat = coeffs.reshape(-1, 4)
    companion = np.zeros((flat.shape[0], 4, 4))
    companion[:, 0, :] = -flat
    companion[:, 1, 0] = companion[:, 2, 1] = companion[:, 3, 2] = 1.0
    roots = np.linalg.eigvals(companion).reshape(*d.shape[:2], 4)
    s = roots.real
    plausible = (np.abs(roots.imag) <= 1e-6) & (disc[..., None] >= 0)
    # Newton on the sheet's implicit function, from each root (sheet by proximity).
    t = shift[..., None] + s
    dd = d[..., None, :]
    p = eye + t[..., None] * dd
    sheet = np.where(np.abs(_sheet_g(p, R, r, 1.0)) <= np.abs(_sheet_g(p, R, r, -1.0)),
                     1.0, -1.0)
    for _ in range(8):
        g = _sheet_g(p, R, r, sheet)
        slope = np.sum(_sheet_grad(p, R, sheet) * dd, axis=-1)
        step = np.divide(g, slope, out=np.zeros_like(g), where=np.abs(slope) > 1e-300)
        step = np.clip(step, -1e-3, 1e-3)
        t = t - step
        p = eye + t[..., None] * dd
    facing = np.sum(_sheet_grad(p, R, sheet) * dd, axis=-1) * sheet < 0
    depth = t * depth_per_t[..., None]
    valid = plausible & facing & (depth >= near) & (depth <= far)
    valid &= np.abs(_sheet_g(p, R, r, sheet)) <= 1e-9
    t_hit = np.where(valid, t, np.inf).min(axis=-1)
    pick = np.where(valid, t, np.inf).argmin(axis=-1)
    covered = np.isfinite(t_hit)
    sheet_hit = np.take_along_axis(sheet, pick[..., None], -1)[..., 0]
    t_hit = np.where(covered, t_hit, 0.0)
    point = eye + t_hit[..., None] * d
    return Hits(covered, point, d, t_hit, np.where(covered, sheet_hit, 1.0), eye, unit)


def surface_frame(point: np.ndarray, sheet: np.ndarray, R: float
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(u, v, T, B, N) of the mesh parametrisation at hit points (geometry's convention)."""
    rho = np.hypot(point[..., 0], point[..., 1])
    azimuth = np.arctan2(point[..., 1], point[..., 0])
    # The lemon's points have ring radius R + r·cos v < 0: mesh u = azimuth − π.
    u = np.mod(np.where(sheet > 0, azimuth, azimuth - np.pi), 2 * np.pi)
    cos_v_times_r = np.where(sheet > 0, rho - R, -(rho + R))
    v = np.mod(np.arctan2(point[..., 2], cos_v_times_r), 2 * np.pi)
    cu, su, cv, sv = np.cos(u), np.sin(u), np.cos(v), np.sin(v)
    zero = np.zeros_like(u)
    T = np.stack([-su, cu, zero], -1)
    B = np.stack([-sv * cu, -sv * su, cv], -1)
    N = np.stack([cv * cu, cv * su, sv], -1)
    return u, v, T, B, N


def box_chain(rgb: np.ndarray) -> list[np.ndarray]:
    """A colour texture's mip chain as a driver's box filter makes it (float, [0, 1])."""
    return [level.astype(np.float64) / 255.0 for level in naive_mip_chain(rgb)]


def bilinear(tex: np.ndarray, st: np.ndarray) -> np.ndarray:
    """GL_LINEAR + GL_REPEAT lookup of a (h, w, c) level at (n, 2) coordinates."""
    h, w = tex.shape[:2]
    x = st[:, 0] * w - 0.5
    y = st[:, 1] * h - 0.5
    x0, y0 = np.floor(x), np.floor(y)
    fx, fy = (x - x0)[:, None], (y - y0)[:, None]
    x0, y0 = x0.astype(np.int64) % w, y0.astype(np.int64) % h
    x1, y1 = (x0 + 1) % w, (y0 + 1) % h
    return ((tex[y0, x0] * (1 - fx) + tex[y0, x1] * fx) * (1 - fy)
            + (tex[y1, x0] * (1 - fx) + tex[y1, x1] * fx) * fy)


def trilinear(chain: list[np.ndarray], st: np.ndarray, lod: np.ndarray) -> np.ndarray:
    """GL_LINEAR_MIPMAP_LINEAR (magnification: GL_LINEAR on level 0) at level ``lod``."""
    lod = np.clip(lod, 0.0, len(chain) - 1)
    lo = np.floor(lod).astype(int)
    frac = (lod - lo)[:, None]
    out = np.zeros((st.shape[0], chain[0].shape[2]))
    for level in np.unique(lo):
        sel = lo == level
        a = bilinear(chain[level], st[sel])
        if level + 1 < len(chain):
            a = a * (1 - frac[sel]) + bilinear(chain[level + 1], st[sel]) * frac[sel]
        out[sel] = a
    return out


#: A shading formula for :func:`shade`: (normal, mag, l_hat, v_hat, material) → colour.
Formula = Callable[[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray], np.ndarray]


def scene_formula(scene: Scene) -> Formula | None:
    """The formula reference draws ``scene`` with, if not the article's: the brdf mode's
    exact BRDF (:func:`bumpdemo.maps.brdf_tables.shade_brdf`)."""
    if scene.reference_mode != "brdf":
        return None
    from bumpdemo.maps.brdf_tables import shade_brdf

    def formula(normal: np.ndarray, mag: np.ndarray, l_hat: np.ndarray, v_hat: np.ndarray,
                material: np.ndarray) -> np.ndarray:
        return shade_brdf(normal, mag, l_hat, v_hat, material, np.asarray(scene.light_color),
                          scene.ambient, brdf=scene.brdf, shininess=scene.shininess,
                          roughness=scene.roughness, specular_on=scene.specular)
    return formula


@dataclass(frozen=True)
class Picture:
    image: np.ndarray     # (h, w, 3) uint8, background where not covered
    covered: np.ndarray   # (h, w) bool
    lod: np.ndarray       # (h, w) the normal map's level of detail (NaN where uncovered)


def texture_lod(scene: Scene, size: tuple[int, int], hits: Hits, N: np.ndarray,
                T: np.ndarray, B: np.ndarray, cos_v: np.ndarray, texels: tuple[int, int],
                window: Window | None = None) -> np.ndarray:
    """OpenGL's λ = log2 ρ at covered pixels, from neighbouring rays met in the tangent plane."""
    R = scene.major_radius / hits.unit
    r = scene.minor_radius / hits.unit
    rep = np.asarray(scene.texture_repeat, dtype=np.float64) / (2 * np.pi)
    sel = hits.covered
    p, n = hits.point[sel], N[sel]
    rho_axes = []
    for offset in ((1.0, 0.0), (0.0, 1.0)):
        _, d2, _ = pixel_rays(scene, size, offset, window)
        d2 = d2[sel]
        t2 = np.sum(n * (p - hits.origin), -1) / np.sum(n * d2, -1)
        dp = hits.origin + t2[:, None] * d2 - p
        ds = rep[0] * np.sum(T[sel] * dp, -1) / (R + r * cos_v[sel])
        dt = rep[1] * np.sum(B[sel] * dp, -1) / r
        rho_axes.append(np.hypot(ds * texels[0], dt * texels[1]))
    return np.log2(np.maximum(np.maximum(*rho_axes), 1e-30))


@dataclass(frozen=True)
class Surface:
    """What every shading of the caster starts from: the hits, the exact frame, the
    covered pixels' texture coordinates, and the float normal map filtered there."""

    hits: Hits
    T: np.ndarray
    B: np.ndarray
    N: np.ndarray
    cos_v: np.ndarray
    sel: np.ndarray
    st: np.ndarray
    filtered: np.ndarray  # the trilinear float normal map at the covered pixels
    lod: np.ndarray


def bumped_surface(scene: Scene, size: tuple[int, int], window: Window | None) -> Surface:
    """The hits of ``scene``'s pixels and its float normal map filtered at the caster's
    own λ (:func:`texture_lod`, the box-filtered float chain)."""
    hits = cast(scene, size, window=window)
    R = scene.major_radius / hits.unit
    u, v, T, B, N = surface_frame(hits.point, hits.sheet, R)
    rep = np.asarray(scene.texture_repeat, dtype=np.float64)
    sel = hits.covered
    st = (np.stack([u, v], -1) / (2 * np.pi) * rep)[sel]
    vectors = normal_map(load_heightfield(scene.heightfield), scene.bump_scale).vectors
    normals = [level.astype(np.float64) for level in float_mip_chain(vectors)]
    lod = texture_lod(scene, size, hits, N, T, B, np.cos(v), normals[0].shape[1::-1], window)
    return Surface(hits, T, B, N, np.cos(v), sel, st, trilinear(normals, st, lod), lod)


def picture(surface: Surface, color: np.ndarray) -> Picture:
    """The 8-bit picture: ``color`` at the covered pixels over the background."""
    sel = surface.sel
    h, w = sel.shape
    image = np.zeros((h, w, 3), np.uint8)
    image[:] = np.round(np.asarray((0.07, 0.08, 0.10)) * 255).astype(np.uint8)
    image[sel] = np.round(np.clip(color, 0, 1) * 255).astype(np.uint8)
    lods = np.full((h, w), np.nan)
    lods[sel] = surface.lod
    return Picture(image, sel, lods)


def shade(scene: Scene, size: tuple[int, int], color_levels: list[np.ndarray] | None = None,
          window: Window | None = None, formula: Formula | None = None) -> Picture:
    """The picture `reference` should draw, rounded to 8 bits (background uncovered).

    ``color_levels``: the colour texture's mip levels (uint8) as the GPU holds them.
    They are bumpdemo's ``color_mip_chain`` (each halving rounded half up, llvmpipe's
    own rounding), whose levels come out 0.1–0.5 of a level brighter per level than a
    box filter rounded to nearest — so tests pass the levels read back from GL (texels,
    not shading); without them a box filter (:func:`box_chain`) stands in. ``window``:
    only that block of the frame's pixels (the picture is the block). ``formula``:
    another shading formula than the article's (reference's other modes), called as
    ``formula(normal, mag, l_hat, v_hat, material)`` with unit tangent-space vectors.
    """
    surface = bumped_surface(scene, size, window)
    hits, T, B, N, sel, st = surface.hits, surface.T, surface.B, surface.N, surface.sel, \
        surface.st
    colors = (box_chain(load_color_texture(color_source(scene))) if color_levels is None
              else [level.astype(np.float64) / 255.0 for level in color_levels])
    lod_c = texture_lod(scene, size, hits, N, T, B, surface.cos_v, colors[0].shape[1::-1],
                        window)
    filtered = surface.filtered
    material = trilinear(colors, st, lod_c)
    frame = np.stack([T[sel], B[sel], N[sel]], 1)  # rows T, B, N
    light = scene.light_model_space() / hits.unit - hits.point[sel]
    light_t = np.einsum("nij,nj->ni", frame, light)
    view_t = np.einsum("nij,nj->ni", frame, -hits.direction[sel])
    l_hat = light_t / np.linalg.norm(light_t, axis=1, keepdims=True)
    v_hat = view_t / np.linalg.norm(view_t, axis=1, keepdims=True)
    mag = np.linalg.norm(filtered, axis=1)
    normal = np.where(mag[:, None] > 0, filtered / np.where(mag > 0, mag, 1)[:, None],
                      [0.0, 0.0, 1.0])
    if formula is None:
        color = shade_dot3(normal, mag, light_t, l_hat + v_hat, material,
                           **twin_arguments(scene))
    else:
        color = formula(normal, mag, l_hat, v_hat, material)
    return picture(surface, color)


# ---- comparing a render with the caster ---------------------------------------------------
def grow(mask: np.ndarray, steps: int = 1) -> np.ndarray:
    """``mask`` dilated by ``steps`` pixels (4-neighbourhood)."""
    out = mask.copy()
    for _ in range(steps):
        o = out.copy()
        o[1:] |= out[:-1]
        o[:-1] |= out[1:]
        o[:, 1:] |= out[:, :-1]
        o[:, :-1] |= out[:, 1:]
        out = o
    return out


@dataclass(frozen=True)
class Comparison:
    """A render against the caster: coverage and colour statistics (8-bit levels)."""

    coverage_mismatch: int   # pixels covered by exactly one of the two
    neighbourhood: int       # pixels within 2 px of the caster's silhouette
    stray: int               # mismatches outside that neighbourhood: holes, speckles
    interior: np.ndarray     # (h, w) both covered with all 4 neighbours
    diff: np.ndarray         # (h, w, 3) |render − caster|

    @property
    def mismatch_fraction(self) -> float:
        return self.coverage_mismatch / max(self.neighbourhood, 1)

    def stats(self, mask: np.ndarray) -> tuple[float, float, int]:
        """(mean over channels, 99th percentile of the max channel, max) over ``mask``."""
        d = self.diff[mask]
        return float(d.mean()), float(np.percentile(d.max(-1), 99)), int(d.max())


def compare(image: np.ndarray, covered: np.ndarray, picture: Picture) -> Comparison:
    """Compare a render (uint8 image, coverage from its depth buffer) with the caster's."""
    truth = picture.covered
    edge = grow(truth) & grow(~truth)
    hood = grow(edge, 2)
    mismatch = covered ^ truth
    interior = ~grow(~(covered & truth))
    diff = np.abs(image.astype(np.int16) - picture.image.astype(np.int16))
    return Comparison(int(mismatch.sum()), int(hood.sum()), int((mismatch & ~hood).sum()),
                      interior, diff)


# ---- the mirror mode's picture (reference_mode=mirror, issue 35) -----------------------
def shade_mirror(scene: Scene, size: tuple[int, int], window: Window | None = None) -> Picture:
    """The picture ``reference_mode=mirror`` should draw, from the same hits and filtered
    float normal map as :func:`shade`: the bumped normal in the exact frame, the exact
    reflection of the eye vector, rotated into the world and looked up in the generated
    sky (:func:`bumpdemo.maps.environment.sky` in float64) or the given environment
    (bilinear within its faces), blended by Schlick's weight with the diffuse term
    ``c_d·L_c·(a + max(N·L, 0))``."""
    from bumpdemo.maps.environment import read_environment, sample, sky, sun_direction

    surface = bumped_surface(scene, size, window)
    hits, T, B, N, sel, filtered = surface.hits, surface.T, surface.B, surface.N, \
        surface.sel, surface.filtered
    mag = np.linalg.norm(filtered, axis=1, keepdims=True)
    n = np.where(mag > 0, filtered / np.where(mag > 0, mag, 1.0), [0.0, 0.0, 1.0])
    bumped = n[:, :1] * T[sel] + n[:, 1:2] * B[sel] + n[:, 2:] * N[sel]
    bumped /= np.linalg.norm(bumped, axis=1, keepdims=True)
    e = -hits.direction[sel]
    to_light = scene.light_model_space() / hits.unit - hits.point[sel]
    l_hat = to_light / np.linalg.norm(to_light, axis=1, keepdims=True)
    ne = np.sum(bumped * e, axis=1, keepdims=True)
    world = (2.0 * ne * bumped - e) @ np.asarray(scene.model_matrix())[:3, :3].T
    light_color = np.asarray(scene.light_color, dtype=np.float64)
    env = (sky(world, sun_direction(scene.light), light_color) if scene.environment is None
           else sample(read_environment(scene.environment), world))
    f = scene.fresnel_base + (1.0 - scene.fresnel_base) * (1.0 - np.clip(ne, 0.0, 1.0)) ** 5
    diffuse = np.asarray(scene.reflect_color) * light_color * (
        scene.ambient + np.maximum(np.sum(bumped * l_hat, 1, keepdims=True), 0))
    color = (1.0 - f) * diffuse + f * env
    return picture(surface, color)


# ---- embm's exact counterpart: the reference's offset mode ----------------------------
def shade_offset(scene: Scene, size: tuple[int, int], window: Window | None = None
                 ) -> Picture:
    """The picture the reference's ``offset`` mode should draw: the generated sky
    (bumpdemo.maps.environment.sky, float64) along the mirror reflection of each pixel's
    ray off the bumped surface (float normals, trilinear at the caster's own λ), world
    space; times clamp(bias + scale·n_z) in the luminance form. 8-bit, as ``shade``."""
    from bumpdemo.maps.environment import sky, sun_direction
    from bumpdemo.techniques.embm.setup import LUMINANCE_BIAS, LUMINANCE_SCALE

    surface = bumped_surface(scene, size, window)
    hits, T, B, N, sel = surface.hits, surface.T, surface.B, surface.N, surface.sel
    f = surface.filtered / np.linalg.norm(surface.filtered, axis=1, keepdims=True)
    bumped = f[:, :1] * T[sel] + f[:, 1:2] * B[sel] + f[:, 2:] * N[sel]
    bumped /= np.linalg.norm(bumped, axis=1, keepdims=True)
    ray = hits.direction[sel]
    mirror = ray - 2.0 * bumped * np.sum(bumped * ray, axis=1, keepdims=True)
    world = mirror @ scene.model_matrix()[:3, :3].T
    color = sky(world, sun_direction(scene.light), np.asarray(scene.light_color))
    if scene.embm_form == "luminance":
        color = color * np.clip(LUMINANCE_BIAS + LUMINANCE_SCALE * f[:, 2:], 0.0, 1.0)
    return picture(surface, color)
