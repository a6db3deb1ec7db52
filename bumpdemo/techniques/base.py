"""The small interface every technique implements, and what they share.

A technique is created once per GL context (it compiles its programs then), draws into
whatever framebuffer is bound and releases what it made. It must not know whether it
draws into a window or a headless framebuffer, and takes scene-derived GL data only
from :class:`~bumpdemo.gl.scene_cache.SceneResources`.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable, Sequence
from dataclasses import dataclass
from typing import Any, ClassVar

import moderngl
import numpy as np

from ..errors import BumpdemoError
from ..geometry import VERTEX_ATTRIBUTES, VERTEX_FORMAT
from ..gl.scene_cache import GpuMesh, SceneResources
from ..scene import Scene
from ..transforms import as_uniform


@dataclass(frozen=True)
class Frame:
    """Per-frame values derived from the scene and the viewport size.

    The matrices and the light and eye in model space depend on a few scene fields
    only (:data:`VIEW_FIELDS`, plus ``light``): :meth:`of` computes them once per
    change of those fields and hands out the same read-only arrays while they hold
    (the viewer makes a new scene every frame the light animates, and draws the same
    camera frame after frame).
    """

    scene: Scene
    size: tuple[int, int]
    mvp: np.ndarray
    light_model: np.ndarray  # light position, model space
    eye_model: np.ndarray  # camera position, model space

    @classmethod
    def of(cls, scene: Scene, size: tuple[int, int]) -> Frame:
        w, h = size
        aspect = w / max(h, 1)
        view = tuple(getattr(scene, name) for name in VIEW_FIELDS)
        mvp, eye = _DERIVED.get(("view", view, aspect), lambda: (
            scene.projection_matrix(aspect) @ scene.modelview_matrix(),
            scene.eye_model_space()))
        (light,) = _DERIVED.get(("light", view, scene.light),
                                lambda: (scene.light_model_space(),))
        return cls(scene, size, mvp, light, eye)


#: The scene fields the model-view and projection matrices (hence the MVP and the eye
#: in model space) are computed from: the pose, the camera, the torus' size (the clip
#: planes wrap it) and the field of view. The light in model space adds ``light``.
VIEW_FIELDS = ("model_rotation", "camera_distance", "camera_azimuth", "camera_elevation",
               "major_radius", "minor_radius", "fov", "mesh")


class _Derived:
    """A small cache of read-only arrays by key (the last :data:`SIZE` keys)."""

    SIZE = 64

    def __init__(self) -> None:
        self._values: dict[Hashable, tuple[np.ndarray, ...]] = {}

    def get(self, key: Hashable, compute: Callable[[], tuple[np.ndarray, ...]]
            ) -> tuple[np.ndarray, ...]:
        values = self._values.get(key)
        if values is None:
            values = tuple(np.array(v, dtype=np.float64) for v in compute())
            for v in values:
                v.setflags(write=False)
            if len(self._values) >= self.SIZE:
                del self._values[next(iter(self._values))]  # the oldest
            self._values[key] = values
        return values


_DERIVED = _Derived()


#: The scene's parameters of the exact formula (``shaders/common/exact_shading.glsl``,
#: NumPy twin :mod:`bumpdemo.shading.per_pixel`) and of fixed-function lighting, by
#: uniform name. A scene field that a shader starts to read is one entry here; every
#: technique and the report's budget steps receive it through :func:`frame_uniforms`.
SCENE_UNIFORMS: dict[str, Callable[[Scene], Any]] = {
    "u_light_color": lambda scene: np.asarray(scene.light_color),
    "u_ambient": lambda scene: scene.ambient,
    "u_shininess": lambda scene: scene.shininess,
    "u_specular": lambda scene: scene.specular,
}


def frame_uniforms(frame: Frame, **overrides: Any) -> dict[str, Any]:
    """The uniforms every technique's programs share, by their one name in GLSL.

    The one list: the matrices, the light and the eye in model space, and
    :data:`SCENE_UNIFORMS`. A technique adds its own values (samplers, pass constants)
    next to these; ``overrides`` replaces shared ones it draws differently (a budget
    step's power-of-two exponent, fixed-function's clamped light colour).
    :func:`set_uniforms` accepts values a program does not declare and refuses to
    leave out one it does.
    """
    scene = frame.scene
    values: dict[str, Any] = {"u_mvp": frame.mvp, "u_light_model": frame.light_model,
                              "u_eye_model": frame.eye_model}
    values.update((name, get(scene)) for name, get in SCENE_UNIFORMS.items())
    unknown = sorted(set(overrides) - set(values))
    if unknown:  # an override of a name nobody shares is a typo, not an addition
        raise TypeError(f"frame_uniforms() overrides unknown uniforms {unknown}")
    values.update(overrides)
    return values


class MissingUniform(BumpdemoError):
    """A program declares an active uniform (sampler included) that nobody gave a value.

    moderngl would leave it at zero: a black or unlit picture and no error.
    """


def active_uniforms(program: moderngl.Program) -> tuple[str, ...]:
    """The names of the uniforms (samplers included) the linked ``program`` really reads."""
    return tuple(name for name in program if isinstance(program[name], moderngl.Uniform))


def set_uniforms(program: moderngl.Program, **values: Any) -> None:
    """Set ``program``'s uniforms; every uniform it declares must be among ``values``.

    A value for a uniform the GLSL compiler optimised away is skipped, so one shared
    set (:func:`frame_uniforms`) serves every program. A declared uniform missing
    from ``values`` raises :class:`MissingUniform` naming it, before anything is set:
    each call gives a program all its values, so no pass depends on what an earlier
    one left behind. The name → member lookup is cached on the program
    (``program.extra``): the viewer sets a handful of uniforms per pass every frame,
    and so is the last value written to each, so an unchanged value is not written
    again (the check for missing values still runs on every call).
    """
    cache = program.extra
    if not isinstance(cache, dict):
        cache = program.extra = {}
    if "active" not in cache:
        cache.update(active=active_uniforms(program), members={})
    missing = [name for name in cache["active"] if name not in values]
    if missing:
        label = cache.get("label", "the shader program")
        raise MissingUniform(
            f"{label} declares uniform{'s' if len(missing) > 1 else ''} "
            f"{', '.join(missing)} but the technique gave no value (it would read 0); "
            "a scene value every technique shares goes into SCENE_UNIFORMS "
            "(techniques/base.py), anything else into the technique's own values")
    members, last = cache["members"], cache.setdefault("written", {})
    for name, value in values.items():
        member = members.get(name, False)
        if member is False:
            member = members[name] = program.get(name, None)
        if member is None:
            continue
        if isinstance(value, np.ndarray) and value.shape in ((4, 4), (3, 3)):
            data: Any = as_uniform(value)
        elif isinstance(value, np.ndarray):
            data = tuple(float(x) for x in value.ravel())
        else:
            data = value
        # The program keeps its uniforms: a value equal to the one this function wrote
        # last is not written again (the viewer's frames mostly repeat them).
        held = last.get(name, last)
        if held is not last and type(held) is type(data) and held == data:
            continue
        if isinstance(data, bytes):
            member.write(data)
        else:
            member.value = data
        last[name] = data


def source_texture(resources: SceneResources, source: str, scene: Scene
                   ) -> moderngl.Texture | moderngl.TextureCube:
    """The texture of a named texture source (:data:`bumpdemo.combiners.bindings.SOURCES`):
    what dot3's units and a pasted setup's units are bound to."""
    if source == "normalmap":
        return resources.normal_map(scene)
    if source == "colour":
        return resources.color_texture(scene)
    if source == "height":
        return resources.height_texture(scene)
    if source in ("cube:L", "cube:H"):  # one normalisation cube map serves both
        return resources.cube_map(scene.cube_size)
    raise ValueError(f"texture source {source!r} has no texture")


def texcoord_defines(sources: Sequence[str | None]) -> dict[str, str]:
    """The ``TEXCOORD_OUTPUTS`` and ``TEXCOORD_ASSIGNMENTS`` defines of the combiner
    vertex shaders (``dot3/dot3.vert``, ``combiner_setup/setup.vert``): an ``out vec4
    v_texcoord<i>`` per unit whose source is not None, set to ``sources[i]`` (``uv``,
    ``light_t`` or ``half_t``). As many units as the caller's profile has: the shaders
    name no count."""
    used = [(unit, source) for unit, source in enumerate(sources) if source is not None]
    return {
        "TEXCOORD_OUTPUTS": " ".join(f"out vec4 v_texcoord{unit};" for unit, _ in used),
        "TEXCOORD_ASSIGNMENTS": " ".join(f"v_texcoord{unit} = {source};"
                                         for unit, source in used),
    }


def vertex_format_for(program: moderngl.Program) -> tuple[str, list[str]]:
    """The torus buffer format for ``program``: attributes it does not read are padding."""
    fmt, names = [], []
    for part, name in zip(VERTEX_FORMAT.split(), VERTEX_ATTRIBUTES, strict=True):
        if name in program:
            fmt.append(part)
            names.append(name)
        else:
            fmt.append(f"{int(part[:-1]) * 4}x")  # "12x": skip 3 floats
    return " ".join(fmt), names


class Technique:
    """Base class: subclasses set ``name`` and implement :meth:`draw`; what the rest of
    the program knows about a technique (summary, switches, key …) is its registry entry,
    :class:`bumpdemo.techniques.TechniqueInfo`."""

    name: ClassVar[str] = ""
    #: What it reads of a model besides positions and normals: the registry's
    #: ``surface``, set by the renderer (a technique outside the registry reads all).
    surface: tuple[str, ...] = ("uvs", "tangents")

    def __init__(self, ctx: moderngl.Context, resources: SceneResources) -> None:
        self.ctx = ctx
        self.resources = resources
        self._programs: list[moderngl.Program] = []
        self._vaos: dict[tuple[int, str], tuple[GpuMesh, moderngl.VertexArray]] = {}

    def program(self, program: moderngl.Program) -> moderngl.Program:
        """Register a program so :meth:`release` frees it."""
        self._programs.append(program)
        return program

    def mesh(self, scene: Scene) -> GpuMesh:
        """The scene's surface (the torus or a model: one path for every technique);
        a model's tangent space is made only for a technique that reads it."""
        return self.resources.mesh(scene, tangents="tangents" in self.surface)

    def vao(self, program: moderngl.Program, mesh: GpuMesh, index: str = "triangles"
            ) -> moderngl.VertexArray:
        """The vertex array binding ``program`` to ``mesh`` (rebuilt when the mesh changes)."""
        key = (id(program), index)
        held = self._vaos.get(key)
        if held is not None and held[0] is mesh:
            return held[1]
        if held is not None:
            held[1].release()
        fmt, names = vertex_format_for(program)
        vao = self.ctx.vertex_array(
            program, [(mesh.vbo, fmt, *names)],
            index_buffer=mesh.ibo if index == "triangles" else mesh.edge_ibo,
            index_element_size=4,
        )
        self._vaos[key] = (mesh, vao)
        return vao

    def draw(self, frame: Frame) -> None:
        raise NotImplementedError

    def release(self) -> None:
        for _, vao in self._vaos.values():
            vao.release()
        self._vaos.clear()
        for program in self._programs:
            program.release()
        self._programs.clear()
