"""`reference`: the ground truth — the analytic torus ray-cast per pixel, exactly lit.

No triangles: every fragment of a screen quad intersects its view ray with the torus
(:class:`Reference`). ``perpixel`` is the same formula on the mesh, so the two differ
by the mesh's faceting only. :func:`ray_uniforms` brings the scene into torus units.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from importlib import import_module

import moderngl
import numpy as np

from ...gl.programs import load_program
from ...scene import Scene
from ..base import Frame, Technique, frame_uniforms, set_uniforms
from .mode import ReferenceMode

FP64_EXTENSION = "GL_ARB_gpu_shader_fp64"
#: The modes (``Scene.reference_mode``) besides "exact", each "module:Class" of a
#: :class:`~.mode.ReferenceMode` (imported when first drawn).
MODES: dict[str, str] = {
    "mirror": "bumpdemo.techniques.reference.mirror:Mirror",
    "offset": "bumpdemo.techniques.reference.offset:Offset",
    "brdf": "bumpdemo.techniques.reference.brdf:Brdf",
}


@dataclass(frozen=True)
class RayUniforms:
    """The reference shader's uniforms for one frame (torus units, model space)."""

    R: float
    r: float
    eye: np.ndarray
    forward: np.ndarray
    right: np.ndarray
    up: np.ndarray
    center: tuple[float, float]
    clip: tuple[float, float]
    depth: tuple[float, float]
    light: np.ndarray
    bounds: tuple[float, float, float, float]


#: The least ring radius the ray cast uses, in torus units (see ray_uniforms).
MIN_RING = 1e-9


def ray_uniforms(scene: Scene, size: tuple[int, int]) -> RayUniforms:
    """The rays of every pixel of a ``size`` frame of ``scene``, in torus units.

    Pixel (x, y) (window coordinates, centres at +0.5) looks along
    ``forward + (x − w/2)·right + (y − h/2)·up``, whose component along ``forward`` is
    1, so the ray parameter of that direction is the eye depth. ``bounds`` is the
    torus' bounding box projected to NDC (the whole viewport when a corner is behind
    the near plane).
    """
    w, h = size
    aspect = w / max(h, 1)
    unit = scene.major_radius + scene.minor_radius
    inverse_modelview = np.linalg.inv(scene.modelview_matrix())
    right_axis, up_axis, back_axis = (inverse_modelview[:3, k] for k in range(3))
    tan_half = math.tan(math.radians(scene.fov) / 2)
    right = right_axis * (2.0 * tan_half * aspect / w)
    up = up_axis * (2.0 * tan_half / h)
    near, far = scene.clip_planes()
    depth = ((far + near) / (far - near), 2.0 * far * near / ((far - near) * unit))
    return RayUniforms(
        # R = 0 (a sphere) makes the torus quartic a square whose root is double, so
        # rounding decides hit or miss; 1e-9 of the size is a simple root and invisible.
        R=max(scene.major_radius / unit, MIN_RING), r=scene.minor_radius / unit,
        eye=scene.eye_model_space() / unit, forward=-back_axis, right=right, up=up,
        center=(w / 2, h / 2), clip=(near / unit, far / unit), depth=depth,
        light=light_torus_units(scene), bounds=screen_bounds(scene, aspect, size),
    )


def light_torus_units(scene: Scene) -> np.ndarray:
    """The light in model space and torus units: the shader's ``u_light``."""
    return scene.light_model_space() / (scene.major_radius + scene.minor_radius)


def screen_bounds(scene: Scene, aspect: float, size: tuple[int, int]
                  ) -> tuple[float, float, float, float]:
    """The NDC rectangle (x0, y0, x1, y1) that holds the torus, a pixel wider each side."""
    R, r = scene.major_radius, scene.minor_radius
    e = R + r
    corners = np.array([(x, y, z, 1.0) for x in (-e, e) for y in (-e, e) for z in (-r, r)])
    clip = corners @ (scene.projection_matrix(aspect) @ scene.modelview_matrix()).T
    near = scene.clip_planes()[0]
    if (clip[:, 3] <= near).any():
        return (-1.0, -1.0, 1.0, 1.0)
    ndc = clip[:, :2] / clip[:, 3:4]
    pad = 2.0 / np.array(size, dtype=np.float64)
    lo = np.clip(ndc.min(axis=0) - pad, -1.0, 1.0)
    hi = np.clip(ndc.max(axis=0) + pad, -1.0, 1.0)
    return (float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1]))


class Reference(Technique):
    """A quad over the torus' screen bounds; each fragment intersects its view ray with
    the torus (R, r) itself (``shaders/reference/reference.frag`` explains the method)
    and evaluates the exact formula (``shaders/common/exact_shading.glsl``) at the hit:
    exact (u, v) and tangent frame, L and H from the hit point, the float normal map
    with box-filtered float mips at the level of the exact coordinate derivatives, depth
    from the hit. Back faces are culled like the mesh techniques'. Rays are in float64
    and passed as double uniforms where the context has ``GL_ARB_gpu_shader_fp64``."""

    name = "reference"

    def __init__(self, ctx: moderngl.Context, resources, fp64: bool | None = None  # noqa: ANN001
                 ) -> None:
        super().__init__(ctx, resources)
        self.fp64 = FP64_EXTENSION in ctx.extensions if fp64 is None else fp64
        self.prog = self.program(load_program(
            ctx, "reference/reference.vert", "reference/reference.frag",
            defines={"REFERENCE_FP64": True if self.fp64 else None}))
        self.proxy = ctx.vertex_array(self.prog, [])
        self._modes: dict[str, ReferenceMode] = {}

    def draw(self, frame: Frame) -> None:
        scene = frame.scene
        if scene.reference_mode != "exact":
            self.mode(scene.reference_mode).draw(frame)
            return
        self.resources.float_normal_map(scene).use(location=0)
        self.resources.color_texture(scene).use(location=1)
        self.ray_cast(self.prog, self.proxy, frame, u_normal_map=0, u_color_map=1)

    def ray_cast(self, prog: moderngl.Program, proxy: moderngl.VertexArray, frame: Frame,
                 **values: object) -> None:
        """Draw ``proxy`` with ``prog`` (the ray cast of reference.frag) and ``values``
        besides the frame's and the rays' uniforms."""
        scene = frame.scene
        rays = ray_uniforms(scene, frame.size)
        # The ray values are double uniforms with fp64 and float ones without; the
        # uniform's own type does the conversion, as glUniform would.
        set_uniforms(prog, **frame_uniforms(frame),
                     u_R=rays.R, u_r=rays.r, u_eye=rays.eye, u_forward=rays.forward,
                     u_right=rays.right, u_up=rays.up, u_light=rays.light,
                     u_bounds=np.asarray(rays.bounds), u_center=rays.center,
                     u_clip=rays.clip, u_depth=rays.depth,
                     u_repeat=tuple(float(x) for x in scene.texture_repeat), **values)
        self.ctx.enable(moderngl.DEPTH_TEST)
        proxy.render(moderngl.TRIANGLE_STRIP, vertices=4)

    def mode(self, name: str) -> ReferenceMode:
        """The mode ``name`` of :data:`MODES`, compiled on first use."""
        held = self._modes.get(name)
        if held is None:
            module, _, attr = MODES[name].partition(":")
            held = self._modes[name] = getattr(import_module(module), attr)(self)
        return held

    def release(self) -> None:
        for mode in self._modes.values():
            mode.release()
        self._modes.clear()
        self.proxy.release()
        super().release()
