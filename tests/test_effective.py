"""What the HUD, the sheet and the viewer's command say is in effect is what is drawn.

Each technique renders through a Renderer while the uniforms, uploaded textures and
compiled GLSL are recorded; every value :func:`effective_settings` shows must be
measured there: by its SCENE_UNIFORMS uniform, by the normal map, or by the
technique's entry in :data:`MEASURES` (dot3's exponent: on its compiled plan)."""

from __future__ import annotations

import functools
import sys
from typing import Any

import numpy as np
import pytest

from bumpdemo.combiners.profiles import PROFILES_BY_NAME
from bumpdemo.maps.mipmaps import float_mip_chain, normal_map_mip_chain
from bumpdemo.maps.normalmap import normal_map, normal_map_rgba
from bumpdemo.scene import FIELDS_BY_NAME, Scene
from bumpdemo.techniques import effective_settings, registry, technique_class, technique_names
from bumpdemo.techniques.base import active_uniforms
from bumpdemo.techniques.dot3.program import build_passes, evaluate_passes, max_specular_exponent
from tests.scene_reads import uniform_carriers, uniform_fields

SIZE = (40, 32)

#: Scenes that move every shown value off its default, and the cases where the value
#: drawn is not the scene's (dot3's exponent) or a switch has no effect.
SCENES = {
    "default": Scene(),
    "geforce256": Scene(profile="geforce256"),
    "shininess-20": Scene(shininess=20.0),
    "geforce256-shininess-20": Scene(profile="geforce256", shininess=20.0),
    "shininess-below-1": Scene(shininess=0.5),
    "shininess-1000": Scene(shininess=1000.0),
    "no-specular": Scene(specular=False, shininess=20.0),
    "no-cube-map": Scene(cube_map=False, cube_size=16),
    "cube-16": Scene(cube_size=16),
    "geforce-precision": Scene(precision="geforce", mipmaps="naive", bump_scale=2.0),
    "no-mipmaps": Scene(mipmaps="none", bump_scale=7.5),
    "geforce256-bare": Scene(profile="geforce256", cube_map=False, specular=False),
    "multitexture": Scene(emboss_path="multitexture", emboss_strength=0.02),
    "embm-luminance": Scene(embm_form="luminance", bump_scale=2.0),
}


class Record:
    """What one frame sent to the GPU."""

    def __init__(self) -> None:
        self.uniforms: list[tuple[Any, dict[str, Any]]] = []  # (program, GL's values)
        self.fragment: dict[int, str] = {}  # id(program) -> generated fragment shader
        self.uploads: list[list[np.ndarray]] = []  # mipmapped 2-D textures, level by level
        self.cube_sizes: list[int] = []

    def values(self, name: str) -> list[Any]:
        """Every value GL held for uniform ``name`` after a set_uniforms call."""
        return [held[name] for _, held in self.uniforms if name in held]


@pytest.fixture(scope="module")
def probe(make_renderer):  # noqa: ANN001, ANN201
    r = make_renderer()
    yield r
    r.close()


def draw(r, scene: Scene, technique: str, monkeypatch: pytest.MonkeyPatch) -> tuple[Record, Any]:  # noqa: ANN001
    """Render ``scene`` with a freshly made ``technique`` on empty scene caches, recording."""
    import bumpdemo.gl.scene_cache as cache
    from bumpdemo.techniques import base

    record = Record()
    cls = technique_class(technique)  # its modules imported before any is patched
    real_set = base.set_uniforms

    def set_uniforms(program: Any, **values: Any) -> None:
        real_set(program, **values)
        record.uniforms.append((program, {n: program[n].value for n in active_uniforms(program)
                                          if n in values}))

    for module in list(sys.modules.values()):
        if (getattr(module, "__name__", "").startswith("bumpdemo.techniques.")
                and module is not base and getattr(module, "set_uniforms", None) is real_set):
            monkeypatch.setattr(module, "set_uniforms", set_uniforms)
    real_upload, real_cube = cache.upload_mipmapped_2d, cache.upload_cubemap

    def upload(ctx: Any, levels: Any, **kw: Any) -> Any:
        record.uploads.append([np.array(level) for level in levels])
        return real_upload(ctx, levels, **kw)

    def cube(ctx: Any, faces: Any, **kw: Any) -> Any:
        record.cube_sizes.append(int(np.asarray(faces).shape[1]))
        return real_cube(ctx, faces, **kw)

    monkeypatch.setattr(cache, "upload_mipmapped_2d", upload)
    monkeypatch.setattr(cache, "upload_cubemap", cube)
    if technique == "dot3":
        import bumpdemo.techniques.dot3.technique as dot3

        real_load = dot3.load_program

        def load(ctx: Any, *args: Any, fragment_source: str | None = None, **kw: Any) -> Any:
            program = real_load(ctx, *args, fragment_source=fragment_source, **kw)
            record.fragment[id(program)] = fragment_source
            return program

        monkeypatch.setattr(dot3, "load_program", load)
    r.resources.release()  # every texture this frame uses is made (and recorded) anew
    if r.has_technique(technique):
        r.technique(technique).release()
    tech = cls(r.ctx, r.resources)
    r.add_technique(tech, technique)
    r.render(scene, technique, SIZE)
    monkeypatch.undo()
    return record, tech


def measured_exponent(passes: list) -> int:  # noqa: ANN001
    """The specular exponent a dot3 pass plan computes (see the module docstring)."""
    cosines = np.array([0.0, 0.75, 0.85])  # N'·H per pixel (sums stay below 1: no clamp)
    n = len(cosines)
    light = np.array([np.sqrt(1 - 0.125 ** 2), 0.0, 0.125])
    half = np.stack([np.sqrt(1 - cosines ** 2), np.zeros(n), cosines], axis=-1)
    encoded_l = np.tile(np.append(0.5 + 0.5 * light, 1.0), (n, 1))
    encoded_h = np.concatenate([0.5 + 0.5 * half, np.ones((n, 1))], axis=-1)
    inputs = {"normalmap": np.tile([0.5, 0.5, 1.0, 1.0], (n, 1)),
              "cube:L": encoded_l, "light_t_rc": encoded_l,
              "cube:H": encoded_h, "half_t_rc": encoded_h,
              "colour": np.ones((n, 4)), "light_color": np.ones((n, 3)),
              "ambient": np.zeros((n, 3))}
    out = evaluate_passes(passes, inputs)[:, 0]
    assert out[0] == pytest.approx(0.125, abs=1e-12)  # diffuse alone
    exponents = np.log(out[1:] - out[0]) / np.log(cosines[1:])
    assert np.allclose(exponents, np.round(exponents[0]), atol=1e-6), exponents
    return int(np.round(exponents[0]))


@functools.cache
def dot3_plans() -> tuple[tuple[tuple[str, ...], tuple[Any, ...], str], ...]:
    """Every dot3 pass plan the settings can ask for (profile, specular, cube map or
    interpolated L, exponent), with each precision's fragment shaders: to tell which
    plan the renderer drew from the shaders it compiled (its cached recipes hold GLSL,
    not the plan)."""
    out = []
    for profile in PROFILES_BY_NAME.values():
        powers = [2 ** k for k in range(max_specular_exponent(profile).bit_length())]
        for specular, exponents in ((True, powers), (False, [None])):
            for normalize in ("cubemap", "interpolated"):
                for n in exponents:
                    passes = tuple(build_passes(profile, specular=specular,
                                                normalize=normalize, exponent=n))
                    for precision in ("float", "geforce"):
                        out.append((tuple(p.fragment_shader(precision) for p in passes),
                                    passes, precision))
    return tuple(out)


def measure_dot3(r, scene: Scene, record: Record, tech: Any, shown: dict[str, Any]  # noqa: ANN001
                 ) -> dict[str, Any]:
    compiled = tech.passes(scene)  # the plan just drawn (cached: nothing is recompiled)
    drawn = tuple(record.fragment[id(c.program)] for c in compiled)
    matches = [(plan, precision) for fragments, plan, precision in dot3_plans()
               if fragments == drawn]
    assert len(matches) == 1, len(matches)
    plan, precision = matches[0]
    roles = {role for c in compiled for role in c.recipe.texture_bindings if role}
    assert [c.recipe.texture_bindings for c in compiled] == [p.texture_bindings for p in plan]
    reads_h = "cube:H" in roles or any(p.secondary == "half_t_rc" for p in plan)
    received: dict[str, Any] = {
        "profile": next(name for name, profile in PROFILES_BY_NAME.items()
                        if profile == plan[0].config.profile),
        "specular": reads_h,
        "cube_map": "cube:L" in roles,
        "precision": precision,
    }
    if reads_h:
        received["shininess"] = measured_exponent(plan)
    if "cube:L" in roles or "cube:H" in roles:
        assert len(record.cube_sizes) == 1
        received["cube_size"] = record.cube_sizes[0]
    else:
        assert record.cube_sizes == []  # no cube map made at all
    (levels,) = [u for u in record.uploads if u[0].dtype == np.uint8]
    expected = normal_map_mip_chain(normal_map_rgba(r.resources.height(scene),
                                                    shown["bump_scale"]), shown["mipmaps"])
    assert len(levels) == len(expected)
    assert all(np.array_equal(a, b) for a, b in zip(levels, expected, strict=True))
    received["mipmaps"] = shown["mipmaps"]
    return received


def measure_normal_map(r, scene: Scene, record: Record) -> dict[str, Any]:  # noqa: ANN001
    """The bump scale of the normal map a frame uploaded: the float one (vectors, box
    filtered mips) or the 8-bit one's full-size level (its mips are the ``mipmaps``
    switch's, dot3's); which bump scale made it is found by rebuilding it at the scene's
    and the shown value."""
    height = r.resources.height(scene)
    for levels in record.uploads:
        if levels[0].dtype == np.float32 and levels[0].shape[-1] == 3:
            def make(scale: float, levels: list = levels) -> bool:  # noqa: ANN001
                chain = float_mip_chain(normal_map(height, scale).vectors)
                return all(np.array_equal(a, np.asarray(b, np.float32))
                           for a, b in zip(levels, chain, strict=True))
        elif levels[0].dtype == np.uint8 and levels[0].shape[-1] == 4:
            def make(scale: float, levels: list = levels) -> bool:  # noqa: ANN001
                return np.array_equal(levels[0], normal_map_rgba(height, scale))
        else:
            continue
        return {"bump_scale": scene.bump_scale if make(scene.bump_scale) else None}
    return {}


def measure_emboss(r, scene: Scene, record: Record, tech: Any, shown: dict[str, Any]  # noqa: ANN001
                   ) -> dict[str, Any]:
    programs = {id(p) for p, _ in record.uniforms}
    multi = tech._multi_prog is not None and id(tech._multi_prog) in programs
    strengths = [held["u_strength"] for p, held in record.uniforms
                 if "u_strength" in held and held["u_strength"] != 0.0]
    assert len(set(strengths)) == 1
    return {"emboss_path": "multitexture" if multi else "three-pass",
            "emboss_strength": strengths[0]}


def measure_reference(r, scene: Scene, record: Record, tech: Any, shown: dict[str, Any]  # noqa: ANN001
                      ) -> dict[str, Any]:
    """The mode whose program drew (the exact one is the technique's own)."""
    programs = {id(p) for p, _ in record.uniforms}
    drawn = [name for name, mode in tech._modes.items() if id(mode.prog) in programs]
    return {"reference_mode": drawn[0] if drawn else "exact"}


def measure_reflect(r, scene: Scene, record: Record, tech: Any, shown: dict[str, Any]  # noqa: ANN001
                    ) -> dict[str, Any]:
    """The eye variant of the program drawn, the Fresnel base and the diffuse colour it
    received, and what the uploaded normal map and environment were made from."""
    from bumpdemo.maps.environment import SKY_SIZE, sky_faces, sun_direction
    from bumpdemo.techniques.reflect.setup import halved

    programs = {id(p) for p, _ in record.uniforms}
    (eye,) = [e for e, p in tech._programs_by_eye.items() if id(p) in programs]
    (held,) = [h for p, h in record.uniforms if id(p) in programs]
    colour = np.asarray(held["u_constant0"][:3]) / np.asarray(scene.light_color)
    (cube,) = [t for t, _ in tech.uploads._held.values()]
    (levels,) = [u for u in record.uploads if u[0].dtype == np.uint8]  # the normal map
    expected = normal_map_mip_chain(normal_map_rgba(r.resources.height(scene),
                                                    shown["bump_scale"]), shown["mipmaps"])
    same = len(levels) == len(expected) and all(
        np.array_equal(a, b) for a, b in zip(levels, expected, strict=True))
    sky = halved(sky_faces(SKY_SIZE, sun_direction(scene.light), np.asarray(scene.light_color))
                 .astype(np.float64))
    return {"reflect_eye": eye, "fresnel_base": held["u_fresnel_base"],
            # float32 constants: the shown colour where they hold it to float32 precision
            "reflect_color": tuple(shown["reflect_color"]) if np.allclose(
                colour, shown["reflect_color"], rtol=1e-6, atol=0) else tuple(colour),
            "mipmaps": shown["mipmaps"] if same else None,
            "environment": None if np.allclose(cube.levels[0], np.round(sky * 255) / 255)
            else "given"}


def measure_lut(r, scene: Scene, record: Record, tech: Any, shown: dict[str, Any]  # noqa: ANN001
                ) -> dict[str, Any]:
    """Each switch whose shown value rebuilds the very table and normal map drawn."""
    from bumpdemo.techniques.lut.setup import normal_texture, table_texture

    normal, _, table, _ = tech._last[0].textures
    received: dict[str, Any] = {}
    for field in ("brdf", "specular", "shininess", "roughness", "lut_size"):
        if field in shown:
            again = table_texture(scene.replace(**{field: shown[field]}))
            same = np.array_equal(again.levels[0], table.levels[0])
            received[field] = shown[field] if same else getattr(scene, field)
    again = normal_texture(scene.replace(bump_scale=shown["bump_scale"]))
    same = np.array_equal(again.levels[0], normal.levels[0])
    received["bump_scale"] = shown["bump_scale"] if same else None
    return received


#: How a technique's frame shows the switches that neither a SCENE_UNIFORMS uniform
#: carries nor the normal map (those are measured for every technique, by
#: :func:`measure_uniforms` and :func:`measure_normal_map`): technique → function
#: returning {field: the value the frame was drawn with}.
def measure_embm(r, scene: Scene, record: Record, tech: Any, shown: dict[str, Any]  # noqa: ANN001
                 ) -> dict[str, Any]:
    """The form whose program (OFFSET_TEXTURE_2D or _SCALE) drew the frame, and the bump
    scale whose offset matrix it received."""
    from bumpdemo.techniques.embm.setup import offset_matrix, surface

    programs = {id(p) for p, _ in record.uniforms}
    (a1, a2), (a3, a4) = offset_matrix(scene, surface(scene).tilt_gain)
    (matrix,) = {tuple(np.ravel(v)) for v in record.values("u_offset_matrix")}
    same = np.allclose(matrix, (a1, a2, a3, a4), rtol=1e-6, atol=0.0)
    # The sphere map uploaded: the generated sky's, resampled for this camera, or not.
    from bumpdemo.maps.environment import sky, sun_direction
    from bumpdemo.maps.sphere_env import sphere_map
    from bumpdemo.techniques.embm.setup import eye_to_world

    (sphere,) = [t for t, _ in tech.uploads._held.values() if t.name == "sphere-env"]
    generated = sphere_map(eye_to_world(scene), lambda d: sky(
        d, sun_direction(scene.light), np.asarray(scene.light_color)))
    return {"embm_form": next(f for f, p in tech._programs_by_form.items()
                              if id(p) in programs),
            "bump_scale": scene.bump_scale if same else None,
            "environment": None if np.allclose(sphere.levels[0][..., :3],
                                               np.round(generated * 255) / 255) else "given"}


MEASURES = {"dot3": measure_dot3, "emboss": measure_emboss, "reference": measure_reference,
            "reflect": measure_reflect, "embm": measure_embm, "lut": measure_lut}


def measure_uniforms(technique: str, record: Record, shown: dict[str, Any]) -> dict[str, Any]:
    """The technique switches carried by a SCENE_UNIFORMS uniform a program was drawn
    with (which uniform carries which field: traced, tests/test_switches.py), except
    those its ``needs`` leave without effect now."""
    info = registry()[technique]
    received = {}
    for uniform, fields in uniform_fields().items():
        values = record.values(uniform)
        for field in fields - {f for f in fields if FIELDS_BY_NAME[f].shared}:
            if not values or (field in info.switches and field not in shown):
                continue
            assert all(np.array_equal(v, values[0]) for v in values), uniform
            received[field] = values[0]
    return received


@pytest.mark.parametrize("scene_name", SCENES)
@pytest.mark.parametrize("technique", technique_names())
def test_shown_values_are_what_the_shaders_receive(probe, monkeypatch, technique, scene_name):
    scene = SCENES[scene_name]
    settings = effective_settings(scene, technique)
    shown = {s.field: s.value for s in settings}
    assert list(shown) == [f for f in registry()[technique].switches if f in shown]
    record, tech = draw(probe, scene, technique, monkeypatch)
    received = {**measure_uniforms(technique, record, shown),
                **measure_normal_map(probe, scene, record)}
    if technique in MEASURES:
        received.update(MEASURES[technique](probe, scene, record, tech, shown))
    carriers = uniform_carriers()
    for field in shown:
        unmeasured = (f"its uniform {carriers[field]} (SCENE_UNIFORMS) reached none of its "
                      "programs: read it in the shader, or add" if field in carriers
                      else "add")
        assert field in received, (
            f"{technique} shows {field} (effective_settings), but tests/test_effective.py "
            f"cannot tell from the frame what {field} it drew with: {unmeasured} its "
            f"measurement to what MEASURES[{technique!r}] returns (a SCENE_UNIFORMS "
            "uniform is measured alone)")
    for field in received:
        assert field in shown, (
            f"{technique} draws with {field} ({scene_name}), but effective_settings does not "
            f"show it: add {field!r} to its switches in bumpdemo/techniques/__init__.py")
        expected = shown[field]
        if isinstance(expected, float):  # float32 uniforms
            expected = pytest.approx(expected, rel=1e-7)
        assert received[field] == expected, (
            f"{technique} shows {field} {shown[field]!r} but drew with {received[field]!r}")
    for s in settings:  # a note exactly where the value drawn is not the scene's
        assert bool(s.note) == (s.value != getattr(scene, s.field)), s


def test_the_cases_the_issue_names():
    """geforce256 caps dot3's exponent at 8; dot3 rounds 20 down to 16; the cube size is
    not shown while the cube map is off; perpixel and reference show the scene's value."""
    def text(scene: Scene, technique: str) -> str:
        return " · ".join(s.text() for s in effective_settings(scene, technique))

    assert "shininess 8 (set 32, geforce256 max 8)" in text(SCENES["geforce256"], "dot3")
    assert "shininess 8 (set 20, geforce256 max 8)" in text(
        SCENES["geforce256-shininess-20"], "dot3")
    assert "shininess 16 (set 20, a power of 2)" in text(SCENES["shininess-20"], "dot3")
    assert "shininess 20 " in text(SCENES["shininess-20"], "perpixel") + " "
    assert "cube size" not in text(SCENES["no-cube-map"], "dot3")
    assert "cube map off" in text(SCENES["no-cube-map"], "dot3")
    assert "shininess" not in text(SCENES["no-specular"], "dot3")
    assert text(Scene(), "emboss") == "emboss path three-pass · emboss strength 0.01"


def test_sheet_captions_come_from_the_same_function():
    from bumpdemo.cli.sheet import settings_text

    for scene in SCENES.values():
        for technique in registry():
            expected = " · ".join(s.text() for s in effective_settings(scene, technique))
            assert settings_text(scene, technique) == (expected or "no technique switches")
