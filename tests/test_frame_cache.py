"""The viewer frame's caches: derived values once per change, no file lookup per frame,
uniforms written only when they change — each against the uncached computation.

:meth:`Frame.of` hands out cached matrices keyed by the fields they depend on: a field
missing from the key would leave a stale picture, so every field of the key, and the
light and the size, is changed here and the values compared with the scene's own
methods. :meth:`SceneResources.source_key` looks at the file only when the scene names
another one (or after ``reload``); after a scene's first frame no cache touches the
disk; :func:`set_uniforms` skips a write of the value it wrote last, but still refuses
a missing uniform.
"""

from __future__ import annotations

import builtins
import os

import numpy as np
import pytest
from PIL import Image

from bumpdemo.files import cache as disk
from bumpdemo.gl import scene_cache
from bumpdemo.maps import cached
from bumpdemo.scene import Scene
from bumpdemo.techniques import TECHNIQUES
from bumpdemo.techniques.base import VIEW_FIELDS, Frame, MissingUniform, set_uniforms

CHANGES = {
    "model_rotation": (10.0, -20.0, 5.0), "camera_distance": 9.0, "camera_azimuth": 33.0,
    "camera_elevation": -12.0, "major_radius": 1.4, "minor_radius": 0.3, "fov": 60.0,
    "light": (-2.0, 0.5, 3.0),
    "mesh": "tests/data/meshes/gltf_ntt_embedded/NormalTangentTest.gltf",
}


def direct(scene: Scene, size: tuple[int, int]) -> tuple[np.ndarray, ...]:
    aspect = size[0] / max(size[1], 1)
    return (scene.projection_matrix(aspect) @ scene.modelview_matrix(),
            scene.light_model_space(), scene.eye_model_space())


@pytest.mark.parametrize("name", sorted(CHANGES))
def test_frame_values_follow_every_field_they_depend_on(name):
    assert set(VIEW_FIELDS) | {"light"} == set(CHANGES)
    base = Scene()
    for scene, size in ((base, (64, 48)), (base.replace(**{name: CHANGES[name]}), (64, 48)),
                        (base, (64, 48)), (base, (32, 64))):
        frame = Frame.of(scene, size)
        for got, want in zip((frame.mvp, frame.light_model, frame.eye_model),
                             direct(scene, size), strict=True):
            np.testing.assert_array_equal(got, want)
            assert not got.flags.writeable  # shared between frames: read-only


def test_frame_values_are_computed_once_per_change():
    scene = Scene(camera_azimuth=17.25)
    first = Frame.of(scene, (40, 30))
    again = Frame.of(scene.replace(ambient=0.3), (40, 30))  # a field they do not read
    assert again.mvp is first.mvp and again.light_model is first.light_model
    moved = Frame.of(scene.replace(light=(1.0, 1.0, 1.0)), (40, 30))
    assert moved.mvp is first.mvp and moved.light_model is not first.light_model


def test_source_key_looks_at_the_file_only_when_the_source_changes(tmp_path, monkeypatch,
                                                                   gl_ctx):
    path = tmp_path / "h.png"
    Image.fromarray(np.zeros((8, 8), np.uint8)).save(path)
    other = tmp_path / "g.png"
    Image.fromarray(np.ones((8, 8), np.uint8)).save(other)
    calls = []
    real = scene_cache.source_key
    monkeypatch.setattr(scene_cache, "source_key", lambda s: calls.append(s) or real(s))
    resources = scene_cache.SceneResources(gl_ctx)
    first = resources.source_key("heightfield", str(path))
    for _ in range(5):
        assert resources.source_key("heightfield", str(path)) == first
    assert len(calls) == 1  # once, not per frame
    Image.fromarray(np.full((8, 8), 9, np.uint8)).save(path)
    path.touch()
    assert resources.source_key("heightfield", str(path)) == first  # not looked at
    assert resources.source_key("heightfield", str(other)) != first  # another file
    assert resources.source_key("heightfield", str(path)) != first  # changed: seen now
    resources.reload()
    assert resources.source_key("heightfield", str(path)) == real(str(path))
    assert len(calls) == 4


def test_after_the_first_frame_no_cache_touches_the_disk(make_renderer, monkeypatch,
                                                         tmp_path):
    """Every technique's second frame, and every frame of a second renderer in the same
    process, draw without a file lookup, a disk-cache read or write."""
    monkeypatch.setenv("BUMPDEMO_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.delenv("BUMPDEMO_CACHE", raising=False)
    monkeypatch.setattr(disk, "_disabled", False)
    monkeypatch.setattr(cached, "MIN_DISK_SECONDS", 0.0)  # every map on disk too
    cached.forget()
    scene = Scene(heightfield="stone", cube_size=16)
    first = make_renderer()
    for technique in TECHNIQUES:
        first.render(scene, technique, (24, 16))
    assert os.listdir(tmp_path / "cache")  # the maps were stored
    calls: list[tuple] = []

    def spy(module: object, name: str) -> None:
        real = getattr(module, name)
        monkeypatch.setattr(module, name, lambda *a, **k: calls.append((name, a))
                            or real(*a, **k))

    for module, name in ((disk, "load"), (disk, "store"), (os, "open"), (os, "stat"),
                         (builtins, "open"), (cached, "file_digest")):
        spy(module, name)
    try:
        for technique in TECHNIQUES:
            first.render(scene, technique, (24, 16))
        assert calls == []
        second = make_renderer()
        for technique in TECHNIQUES:
            second.render(scene, technique, (24, 16))
        assert not [c for c in calls if c[0] in ("load", "store", "file_digest")], calls
        second.close()
    finally:
        first.close()
        monkeypatch.undo()
        cached.forget()


def test_set_uniforms_writes_only_changes_and_still_refuses_a_missing_one(gl_ctx):
    prog = gl_ctx.program(
        vertex_shader="#version 330\nuniform mat4 u_mvp; uniform float u_ambient;\n"
                      "void main() { gl_Position = u_mvp * vec4(u_ambient); }",
        fragment_shader="#version 330\nout vec4 c; void main() { c = vec4(1.0); }")
    try:
        writes = []
        set_uniforms(prog, u_mvp=np.eye(4), u_ambient=0.25)
        members = prog.extra["members"]

        class Spy:
            def __init__(self, member):  # noqa: ANN001
                self.member = member

            def write(self, data: bytes) -> None:
                writes.append("u_mvp")
                self.member.write(data)

            @property
            def value(self):  # noqa: ANN202
                return self.member.value

            @value.setter
            def value(self, v) -> None:  # noqa: ANN001
                writes.append("u_ambient")
                self.member.value = v

        for name in ("u_mvp", "u_ambient"):
            members[name] = Spy(members[name])
        set_uniforms(prog, u_mvp=np.eye(4), u_ambient=0.25)
        assert writes == []  # the same values: nothing written
        set_uniforms(prog, u_mvp=2 * np.eye(4), u_ambient=0.25)
        assert writes == ["u_mvp"]
        set_uniforms(prog, u_mvp=2 * np.eye(4), u_ambient=0.5)
        assert writes == ["u_mvp", "u_ambient"]
        assert prog["u_ambient"].value == 0.5
        with pytest.raises(MissingUniform, match="u_ambient"):
            set_uniforms(prog, u_mvp=2 * np.eye(4))  # checked although unchanged
    finally:
        prog.release()
