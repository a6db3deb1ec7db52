"""The scene: matrices and the article's light transform (no GL)."""

from __future__ import annotations

import numpy as np
import pytest

from bumpdemo import Scene
from bumpdemo.errors import BumpdemoError
from bumpdemo.shading.per_vertex import fixed_function_light, safe_normalize, to_tangent_space
from bumpdemo.transforms import rotation


def transform_point(m: np.ndarray, p: np.ndarray) -> np.ndarray:
    """A 4×4 matrix applied to one 3-D point, with the perspective divide."""
    h = m @ np.append(np.asarray(p, dtype=np.float64), 1.0)
    return h[:3] / h[3]


@pytest.mark.parametrize("rot", [(0, 0, 0), (-62, 0, 18), (10, 200, -33), (90, 90, 90)])
@pytest.mark.parametrize("cam", [(3.8, 0, 0), (2.0, 45, 30), (9.0, -120, -80)])
def test_light_in_model_space_via_inverse_modelview_matches_direct(rot, cam):
    scene = Scene(model_rotation=rot, camera_distance=cam[0], camera_azimuth=cam[1],
                  camera_elevation=cam[2], light=(1.5, -2.0, 4.0))
    # Direct computation, independent of the view: undo the model rotation only.
    rx, ry, rz = (np.radians(a) for a in rot)
    def rot_axis(axis, a):
        c, s = np.cos(a), np.sin(a)
        i, j = (axis + 1) % 3, (axis + 2) % 3  # cyclic: right-handed about axis
        m = np.eye(3)
        m[i, i], m[i, j], m[j, i], m[j, j] = c, -s, s, c
        return m
    model = rot_axis(2, rz) @ rot_axis(1, ry) @ rot_axis(0, rx)
    direct = model.T @ np.array(scene.light)
    np.testing.assert_allclose(scene.light_model_space(), direct, atol=1e-9)
    np.testing.assert_allclose(scene.model_matrix()[:3, :3], model, atol=1e-12)
    eye_direct = model.T @ scene.eye_position()
    np.testing.assert_allclose(scene.eye_model_space(), eye_direct, atol=1e-9)


def test_view_puts_origin_in_front_and_eye_at_origin():
    scene = Scene(camera_distance=5.0, camera_azimuth=30, camera_elevation=20)
    v = scene.view_matrix()
    np.testing.assert_allclose(transform_point(v, scene.eye_position()), 0, atol=1e-12)
    np.testing.assert_allclose(transform_point(v, np.zeros(3)), [0, 0, -5.0], atol=1e-12)
    np.testing.assert_allclose(v[:3, :3] @ v[:3, :3].T, np.eye(3), atol=1e-12)


def test_projection_maps_near_and_far_to_depth_range():
    scene = Scene()
    near, far = scene.clip_planes()
    p = scene.projection_matrix(1.5)
    assert transform_point(p, np.array([0, 0, -near]))[2] == pytest.approx(-1)
    assert transform_point(p, np.array([0, 0, -far]))[2] == pytest.approx(1)
    # The whole torus is between the planes from the default camera.
    extent = scene.major_radius + scene.minor_radius
    assert near < scene.camera_distance - extent and far > scene.camera_distance + extent


def test_rotation_is_gl_rotate():
    np.testing.assert_allclose(rotation((0, 0, 1), 90)[:3, :3] @ [1, 0, 0], [0, 1, 0],
                               atol=1e-12)


@pytest.mark.parametrize("bad", [dict(light=(1, 2)), dict(light=(0, float("nan"), 1)),
                                 dict(fov=0), dict(fov=180), dict(minor_radius=0),
                                 dict(camera_distance=-1), dict(mipmaps="auto"),
                                 dict(profile="voodoo"), dict(cube_size=0),
                                 dict(shininess=float("inf")), dict(ambient="x")])
def test_bad_scene_values_are_one_line_errors(bad):
    with pytest.raises(BumpdemoError) as info:
        Scene(**bad)
    assert "\n" not in str(info.value) and str(info.value).startswith("scene:")


def test_replace_keeps_the_rest():
    s = Scene().replace(light=(0, 0, 9))
    assert s.light == (0.0, 0.0, 9.0) and s.rings == Scene().rings


def test_fixed_function_light_matches_gl_equation():
    pos = np.array([[0.0, 0, 0], [1, 0, 0], [0, 0, 0]])
    nrm = np.array([[0.0, 0, 1], [0, 0, 1], [1, 0, 0]])
    c = fixed_function_light(pos, nrm, np.array([0.0, 0, 2]), np.array([1.0, 0.5, 2.0]), 0.1)
    np.testing.assert_allclose(c[0], np.clip([1.1, 0.55, 2.2], 0, 1))
    np.testing.assert_allclose(c[1], np.clip(np.array([1, 0.5, 2]) * (0.1 + 2 / np.sqrt(5)),
                                             0, 1))
    np.testing.assert_allclose(c[2], [0.1, 0.05, 0.2])  # light along the surface: ambient
    assert np.all(safe_normalize(np.zeros((2, 3))) == 0)


def test_to_tangent_space_is_dot_with_frame():
    t, b, n = np.eye(3)
    v = np.array([[2.0, -3.0, 5.0]])
    np.testing.assert_allclose(to_tangent_space(v, t[None], b[None], n[None]), v)


@pytest.mark.parametrize("bad", [
    dict(light=(10**400, 0, 0)), dict(light="123"), dict(light={"x": 1, "y": 2, "z": 3}),
    dict(texture_repeat=(0, 0)), dict(specular="no"), dict(cube_map=1),
    dict(heightfield=None), dict(heightfield=123), dict(heightfield=[[0.0, 1.0]]),
    dict(texture=3.5), dict(light=np.zeros((3, 3))), dict(rings=2.0), dict(fov=10**400),
    dict(camera_distance="3"), dict(emboss_path="two-pass"), dict(rings=4096, sides=2048),
])
def test_every_field_is_checked_at_construction_in_one_line(bad):
    from bumpdemo.scene import SceneError

    with pytest.raises(SceneError) as info:
        Scene(**bad)
    message = str(info.value)
    assert "\n" not in message and message.startswith("scene: ") and len(message) < 200


def test_field_table_is_the_scene():
    import dataclasses

    from bumpdemo.scene import FIELDS

    assert [f.name for f in dataclasses.fields(Scene)] == [f.name for f in FIELDS]
    scene = Scene()
    for f in FIELDS:
        assert getattr(scene, f.name) == f.default
        text = f.format(f.default)
        assert f.parse(text) == f.default, f.name  # text round-trips
        assert f.range_text() and f.help and f.type_name


def test_fields_from_text_and_back():
    from bumpdemo.scene import SceneError
    from bumpdemo.scene_text import assignments

    scene = Scene.from_text({"profile": "geforce256", "specular": "off", "light": "1,-2,3e2",
                             "rings": "24", "texture": "default", "shininess": "0.1"})
    assert (scene.profile, scene.specular, scene.light, scene.rings) == (
        "geforce256", False, (1.0, -2.0, 300.0), 24)
    written, skipped = assignments(scene)
    assert skipped == [] and "profile=geforce256" in written and "specular=off" in written
    again = Scene.from_text(dict(item.split("=", 1) for item in written))
    assert again.changed_fields() == scene.changed_fields()
    with pytest.raises(SceneError, match="unknown field 'colour'; `bumpdemo list` shows every"):
        Scene.from_text({"colour": "red"})
    with pytest.raises(SceneError, match="specular takes on or off"):
        Scene.from_text({"specular": "maybe"})


def test_scenes_compare_and_hash_by_value():
    from pathlib import Path

    assert Scene() == Scene() and hash(Scene()) == hash(Scene())
    assert Scene(shininess=8.0) != Scene() and Scene().replace(shininess=8.0) == Scene(
        shininess=8.0)
    assert len({Scene(), Scene(), Scene(profile="geforce256")}) == 2
    assert Scene(light=[1, 2, 3]) == Scene(light=(1.0, 2.0, 3.0))  # normalised first
    # An image path compares by its text: a Path equals the str spelling it.
    assert Scene(heightfield=Path("h.png")) == Scene(heightfield="h.png")
    assert hash(Scene(heightfield=Path("h.png"))) == hash(Scene(heightfield="h.png"))
    assert Scene(heightfield="h.png") != Scene(heightfield="./h.png")
    assert Scene() != "Scene()" and Scene().__eq__(42) is NotImplemented


def test_an_image_array_compares_by_content_and_the_scene_keeps_its_own_copy():
    h = np.linspace(0, 1, 64).reshape(8, 8)
    a, b = Scene(heightfield=h), Scene(heightfield=h.copy())
    assert a == b and hash(a) == hash(b)
    assert a != Scene(heightfield=h.astype(np.float32))  # same values, another dtype
    assert a != Scene(heightfield=h.T) and a != Scene()
    before = hash(a)
    h[0, 0] = 5.0  # the caller's array changes; the scene does not
    assert a.heightfield[0, 0] == 0.0 and hash(a) == before and a == b
    assert not a.heightfield.flags.writeable
    with pytest.raises(ValueError):
        a.heightfield[0, 0] = 1.0
    assert Scene(texture=np.zeros((4, 4, 3))) != Scene(texture=np.ones((4, 4, 3)))


def test_scene_attributes_are_the_fields_with_their_types_and_defaults():
    """``Scene`` keeps its attributes written out (for readers, ``help`` and editors'
    type checking); ``scene.FIELDS`` decides names, order and defaults, and each
    attribute's type hint is the one its field's kind holds."""
    import dataclasses

    from bumpdemo.scene import FIELDS

    hints = {"number": "float", "integer": "int", "switch": "bool", "choice": "str",
             "vector": "tuple[float, float] | Vec3", "image": "ImageSource",
             "mesh": "Mesh"}
    attributes = dataclasses.fields(Scene)
    assert [a.name for a in attributes] == [f.name for f in FIELDS]
    for a, f in zip(attributes, FIELDS, strict=True):
        assert a.default is f.default or a.default == f.default, f.name
        expected = hints[f.kind] + (" | None" if f.optional else "")
        if f.kind == "vector":
            expected = "tuple[float, float]" if f.size == 2 else "Vec3"
        assert a.type == expected, (f"Scene.{f.name} is annotated {a.type!r}; its kind "
                                    f"{f.kind!r} holds {expected!r}")


def test_a_field_in_fields_without_a_scene_attribute_fails_at_import(monkeypatch):
    from bumpdemo import scene as module

    shipped = module.FIELDS
    extra = module.Field("throwaway", "number", 1.0, "a throwaway field")
    monkeypatch.setattr(module, "FIELDS", (*shipped, extra))
    with pytest.raises(TypeError, match="FIELDS declares .throwaway., but Scene has no "
                                        "attribute for it: add `throwaway: <type> = "):
        module._check_attributes()
    monkeypatch.setattr(module, "FIELDS", shipped[:-1])
    monkeypatch.setattr(module, "FIELDS_BY_NAME", {f.name: f for f in module.FIELDS})
    with pytest.raises(TypeError, match=f"Scene.{shipped[-1].name} has no entry in FIELDS"):
        module._check_attributes()
