"""A scene around a mesh (issue 36, items 4 and 7): its identity by content, the camera
framing its bounding sphere, the maps' order of precedence, what each technique needs
and what is left out, through the API and the command line."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

from bumpdemo import models, surfaces
from bumpdemo.meshes import Mesh
from bumpdemo.meshes.mesh import MaterialMaps
from bumpdemo.rendering import BACKGROUND
from bumpdemo.scene import Scene, SceneError
from bumpdemo.scene_text import read_scene_file, shot_command
from bumpdemo.techniques.drawable import NotDrawable, comparison_base, drawable
from bumpdemo.techniques.unused import unused_settings
from tests.helpers import bumpdemo_main

DATA = Path(__file__).resolve().parent / "data" / "meshes"
NTT = DATA / "gltf_ntt_embedded" / "NormalTangentTest.gltf"
BOX = DATA / "gltf_boxtextured_embedded" / "BoxTextured.gltf"
SIZE = (96, 96)


def plane(n: int = 6, uvs: bool = True, scale: float = 1.0,
          offset: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> Mesh:
    """A wavy n × n grid facing +z, made of arrays (the API's way in)."""
    s, t = np.meshgrid(np.linspace(0, 1, n), np.linspace(0, 1, n))
    z = 0.1 * np.sin(3 * s) * np.cos(2 * t)
    p = np.stack([s - 0.5, t - 0.5, z], axis=-1).reshape(-1, 3) * scale + offset
    k = np.arange(n * n).reshape(n, n)
    a, b, c, d = k[:-1, :-1], k[:-1, 1:], k[1:, :-1], k[1:, 1:]
    tri = np.concatenate([np.stack([a, b, c], -1), np.stack([c, b, d], -1)]).reshape(-1, 3)
    normals = np.tile([0.0, 0.0, 1.0], (n * n, 1))
    return Mesh(positions=p, normals=normals,
                uvs=np.stack([s, t], -1).reshape(-1, 2) if uvs else None, tangents=None,
                indices=tri.astype(np.int64))


# ---- identity --------------------------------------------------------------------
def test_a_scene_with_a_mesh_compares_and_hashes_by_the_files_content(tmp_path):
    copy = tmp_path / "elsewhere"
    shutil.copytree(NTT.parent, copy)
    here, there = Scene(mesh=NTT), Scene(mesh=copy / NTT.name)
    assert here == there and hash(here) == hash(there)  # another path, the same bytes
    assert here != Scene() and here != here.replace(tangents="mikktspace")
    assert {here: 1}[there] == 1
    changed = copy / NTT.name
    changed.write_text(changed.read_text().replace('"doubleSided": true',
                                                   '"doubleSided" : true'))
    assert Scene(mesh=changed) != here  # one byte more: another mesh
    # each scene names the file it was given
    assert models.model_path(there.mesh) == str(copy / NTT.name)
    assert models.model_path(here.mesh) == str(NTT)


def test_a_mesh_field_is_a_path_a_mesh_or_none_and_round_trips_as_text(tmp_path):
    scene = Scene(mesh=str(NTT), tangents="mikktspace")
    line = shot_command(scene, "dot3", (64, 64))
    assert f"--set mesh={NTT}" in line and "--set tangents=mikktspace" in line
    toml = tmp_path / "s.toml"
    shutil.copytree(NTT.parent, tmp_path / "m")
    toml.write_text(f'mesh = "m/{NTT.name}"\n')  # relative to the scene file
    assert Scene(**read_scene_file(toml)) == Scene(mesh=NTT)
    assert Scene(mesh=plane()).mesh.vertex_count == 36
    assert Scene(mesh=plane()).replace(mesh=None) == Scene()
    with pytest.raises(SceneError, match="mesh must be a model file path"):
        Scene(mesh=3)
    with pytest.raises(SceneError, match="missing.obj: no such file"):
        Scene(mesh=tmp_path / "missing.obj")
    with pytest.raises(SceneError, match="unknown model extension"):
        Scene(mesh=tmp_path)


# ---- framing ---------------------------------------------------------------------
def test_the_camera_frames_the_bounding_sphere_in_its_radii(renderer):
    """The same mesh ten times larger and moved away gives the same picture: the camera
    and the light distances count in the bounding sphere's radii."""
    small = Scene(mesh=plane(), model_rotation=(-30.0, 20.0, 0.0))
    large = small.replace(mesh=plane(scale=10.0, offset=(40.0, -7.0, 3.0)))
    assert models.framing(large.mesh)[1] == pytest.approx(10 * models.framing(small.mesh)[1])
    for technique in ("wireframe", "textured", "dot3", "perpixel"):
        a, b = (renderer.render(s, technique, SIZE) for s in (small, large))
        assert np.abs(a.astype(int) - b).max() <= 2, technique
    # the framed sphere fills the frame as camera_distance says (unit sphere at 3.8)
    centre, radius = models.framing(small.mesh)
    framed = (small.modelview_matrix() @ np.r_[centre, 1.0])[:3]
    assert np.linalg.norm(framed) == pytest.approx(small.camera_distance)


def test_a_model_facing_one_way_is_turned_toward_the_camera():
    mesh = Scene(mesh=NTT).mesh  # its root node turns it to face −z
    assert abs(models.facing_yaw(mesh)) == pytest.approx(180.0, abs=1e-3)
    assert models.facing_yaw(Scene(mesh=BOX).mesh) == 0.0  # a closed box faces every way


# ---- maps -----------------------------------------------------------------------
def test_maps_named_in_the_scene_override_the_models_which_override_the_defaults():
    scene = Scene(mesh=NTT)
    normal, convention = surfaces.normal_source(scene)
    assert convention == "gl" and normal.shape == (2048, 2048, 3)
    assert surfaces.surface_color(scene).shape == (2048, 2048, 3)  # its base colour
    named = scene.replace(heightfield="rivets", texture="stone")
    assert surfaces.normal_source(named) is None  # the scene's height field wins
    assert surfaces.height_source(named) == "rivets"
    assert surfaces.surface_color(named) == "stone"
    plain = Scene(mesh=plane())  # no material maps: the defaults
    assert surfaces.normal_source(plain) is None
    assert surfaces.height_source(plain) == "bricks"
    assert str(surfaces.surface_color(plain)).endswith("bricks_color.png")


def test_a_models_normal_scale_multiplies_x_and_y():
    rgb = np.full((4, 4, 3), (200, 128, 200), np.uint8)
    flat = plane()
    mesh = Mesh(flat.positions, flat.normals, flat.uvs, None, flat.indices,
                maps=MaterialMaps(normal=rgb, normal_scale=0.5))
    v, _ = surfaces.normal_source(Scene(mesh=mesh))
    x, y, z = 200 * 2 / 255 - 1, 128 * 2 / 255 - 1, 200 * 2 / 255 - 1  # glTF's decoding
    expected = np.array([0.5 * x, 0.5 * y, z])  # normalize(n · (scale, scale, 1))
    assert np.allclose(v[0, 0], expected / np.linalg.norm(expected), atol=1e-6)


# ---- what each technique needs, and what is left out -------------------------------
def test_views_that_read_no_tangent_space_build_none(renderer, monkeypatch):
    made = []
    real = models.with_mikktspace
    monkeypatch.setattr(models, "with_mikktspace", lambda m: made.append(m) or real(m))
    monkeypatch.setattr(models, "ensure_tangents",
                        lambda m: (made.append(m) or real(m), "made"))
    models.with_tangents.cache_clear()
    scene = Scene(mesh=plane(n=7))
    for technique in ("wireframe", "textured"):
        renderer.render(scene, technique, SIZE)
    assert made == []
    renderer.render(scene, "dot3", SIZE)
    assert len(made) == 1
    models.with_tangents.cache_clear()


def test_a_mesh_without_uvs_draws_as_wireframe_and_refuses_the_rest(renderer):
    scene = Scene(mesh=plane(uvs=False), model_rotation=(0.0, 0.0, 0.0))
    image = renderer.render(scene, "wireframe", SIZE)
    assert (np.abs(image.astype(int) - np.round(np.array(BACKGROUND) * 255)).max(-1)
            > 30).sum() > 100
    for technique in ("textured", "dot3", "emboss", "perpixel"):
        with pytest.raises(NotDrawable, match=f"{technique} needs texture coordinates"):
            renderer.render(scene, technique, SIZE)
    assert drawable(scene) == ("wireframe",)


def test_reference_is_the_torus_alone_and_perpixel_measures_a_mesh(renderer):
    scene = Scene(mesh=plane())
    with pytest.raises(NotDrawable, match="reference ray-casts the analytic torus.*"
                                          "compare with perpixel"):
        renderer.render(scene, "reference", SIZE)
    assert comparison_base(scene) == "perpixel" and comparison_base(Scene()) == "reference"
    assert "reference" not in drawable(scene)


def test_torus_fields_are_named_unread_with_a_mesh():
    scene = Scene(mesh=plane(), rings=12, texture_repeat=(2.0, 2.0))
    lines = unused_settings(scene, ["rings", "texture_repeat", "light"], ["dot3"])
    assert lines == ["the mesh is drawn instead of the torus: rings and texture_repeat "
                     "are not read"]
    assert unused_settings(Scene(tangents="mikktspace"), ["tangents"], ["dot3"]) == [
        "tangents=mikktspace is not read: the torus has its own tangent frame (it "
        "applies to --mesh)"]


# ---- the command line ------------------------------------------------------------
def test_shot_with_a_mesh_and_its_refusals(capsys, tmp_path):
    out = tmp_path / "a.png"
    code, _, err = bumpdemo_main(capsys, "shot", "--mesh", NTT, "-t", "textured", "-s",
                                 "64", "-o", out, "--set", "sides=8")
    assert code == 0 and out.exists()
    assert "sides is not read" in err
    code, _, err = bumpdemo_main(capsys, "shot", "--mesh", NTT, "-t", "reference", "-o",
                                 tmp_path / "r.png")
    assert code == 2 and err.count("\n") == 1 and "compare with perpixel" in err
    assert not (tmp_path / "r.png").exists()
    code, _, err = bumpdemo_main(capsys, "shot", "--mesh", tmp_path / "nothing.glb", "-o",
                                 tmp_path / "n.png")
    assert code == 2 and "nothing.glb: no such file" in err
    code, _, err = bumpdemo_main(capsys, "shot", "--mesh", NTT, "-o", NTT.parent / NTT.name)
    assert code == 2 and "mesh" in err  # --out may not replace the model


def test_shot_diff_measures_a_mesh_against_perpixel(capsys, tmp_path, monkeypatch):
    seen = []
    from bumpdemo.cli import sheet
    real = sheet.render_diff
    monkeypatch.setattr(sheet, "render_diff", lambda r, s, name, base, size:
                        seen.append(base) or real(r, s, name, base, size))
    code, _, _ = bumpdemo_main(capsys, "shot", "--mesh", BOX, "-t", "dot3", "--diff",
                               "-s", "48", "-o", tmp_path / "d.png", "-q")
    assert code == 0 and seen == ["perpixel"]


def test_missing_normals_are_computed_with_one_line(capsys, tmp_path):
    obj = tmp_path / "tri.obj"
    obj.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvt 1 1\n"
                   "f 1/1 2/2 4/4 3/3\n")
    code, _, err = bumpdemo_main(capsys, "shot", "--mesh", obj, "-t", "wireframe", "-s",
                                 "32", "-o", tmp_path / "t.png")
    notes = [line for line in err.splitlines() if "normal" in line]
    assert code == 0 and len(notes) == 1 and notes[0].startswith("bumpdemo: note:")


def test_list_shows_the_sample_models(capsys):
    code, out, _ = bumpdemo_main(capsys, "list")
    assert code == 0 and "sample models" in out
    for path in models.sample_models():
        assert str(path) in out
    assert {p.name for p in models.sample_models()} >= {"knot.obj", "rounded_box.glb"}


def test_the_notes_say_where_bumps_and_tangents_come_from(capsys, tmp_path):
    out = tmp_path / "b.png"
    code, _, err = bumpdemo_main(capsys, "shot", "--mesh", BOX, "-t", "dot3", "-s", "32",
                                 "-o", out)
    assert code == 0
    assert "has no normal or height map; dot3 bumps it with the default height field " \
           "bricks" in err
    assert "has no tangents; made with MikkTSpace" in err
    code, _, err = bumpdemo_main(capsys, "shot", "--mesh", BOX, "-t", "textured", "-s",
                                 "32", "-o", out, "--tangents", "mikktspace",
                                 "--heightfield", "rivets")
    assert code == 0 and "MikkTSpace" not in err and "default height" not in err
    code, _, err = bumpdemo_main(capsys, "shot", "--mesh", BOX, "-t", "perpixel", "-s",
                                 "32", "-o", out, "--tangents", "mikktspace")
    assert code == 0 and "tangents regenerated with MikkTSpace" in err


def test_view_refuses_reference_with_a_mesh_before_opening_a_window(capsys):
    code, _, err = bumpdemo_main(capsys, "view", "--mesh", BOX, "-t", "reference")
    assert code == 2 and err.count("\n") == 1 and "compare with perpixel" in err


def test_the_surface_frame_is_orthonormal_with_the_models_handedness():
    """The vertex buffer's T, B, N: unit, orthogonal, B = w·N×T (w from the tangent),
    also for a file's tangents that are not quite orthogonal to its normals."""
    base = plane()
    rng = np.random.default_rng(7)
    w = np.where(rng.random(len(base.positions)) < 0.5, -1.0, 1.0)
    skew = np.c_[np.tile([1.0, 0.0, 0.3], (len(w), 1)), w]  # 0.3 along N
    mesh = Mesh(base.positions, base.normals, base.uvs, skew, base.indices)
    v = surfaces.surface(Scene(mesh=mesh), tangents=True).vertices.astype(np.float64)
    n, t, b = v[:, 3:6], v[:, 6:9], v[:, 9:12]
    assert np.allclose(np.linalg.norm(t, axis=1), 1, atol=1e-6)
    assert np.allclose((t * n).sum(1), 0, atol=1e-6)
    assert np.allclose(b, w[:, None] * np.cross(n, t), atol=1e-6)
    bare = surfaces.surface(Scene(mesh=mesh), tangents=False).vertices
    assert not bare[:, 6:12].any()  # no tangent space asked: none in the buffer


def _plane_obj(folder: Path, material: str) -> Path:
    """A 4 × 4 quad plane facing +z with UVs and normals, and a material library."""
    n = 5
    lines = ["mtllib m.mtl", "usemtl bumps"]
    lines += [f"v {x / 4 - 0.5} {y / 4 - 0.5} 0" for y in range(n) for x in range(n)]
    lines += [f"vt {x / 4} {y / 4}" for y in range(n) for x in range(n)]
    lines += ["vn 0 0 1"]
    for y in range(n - 1):
        for x in range(n - 1):
            a = y * n + x + 1
            lines.append(f"f {a}/{a}/1 {a + 1}/{a + 1}/1 {a + n + 1}/{a + n + 1}/1 "
                         f"{a + n}/{a + n}/1")
    (folder / "plane.obj").write_text("\n".join(lines) + "\n")
    (folder / "m.mtl").write_text(f"newmtl bumps\n{material}\n")
    return folder / "plane.obj"


def test_a_models_height_map_draws_as_the_same_file_named_with_its_multiplier(
        renderer, tmp_path):
    """OBJ's ``bump -bm 2 h.png`` draws exactly as ``heightfield=h.png`` with twice the
    bump scale: the model's map is the scene's default, its multiplier the slope's."""
    rng = np.random.default_rng(3)
    heights = (rng.random((32, 32)) * 255).astype(np.uint8)
    from PIL import Image
    Image.fromarray(heights).save(tmp_path / "h.png")
    obj = _plane_obj(tmp_path, "bump -bm 2 h.png")
    model = Scene(mesh=obj, model_rotation=(0.0, 0.0, 0.0), camera_distance=2.0)
    assert surfaces.bump_scale(model) == 2 * model.bump_scale
    named = model.replace(heightfield=str(tmp_path / "h.png"), bump_scale=8.0)
    for technique in ("dot3", "perpixel", "emboss"):
        a, b = (renderer.render(s, technique, SIZE) for s in (model, named))
        assert np.array_equal(a, b), technique
    flat = model.replace(heightfield="rivets")  # named: the model's map gives way
    assert not np.array_equal(renderer.render(flat, "dot3", SIZE),
                              renderer.render(model, "dot3", SIZE))


@pytest.mark.parametrize("distance", [0.3, 1.0, 1.5, 3.8, 40.0])
def test_a_meshs_clip_planes_hold_its_bounding_sphere(distance):
    """Near lies before every point of the unit sphere the camera can see (or at 1e-3
    inside it), far beyond the farthest: the whole mesh is inside the depth range."""
    scene = Scene(mesh=plane(), camera_distance=distance)
    near, far = scene.clip_planes()
    assert near <= max(distance - 1.0, 1e-3) and far >= distance + 1.0
    assert far / near < 1e5  # the 24-bit depth buffer still resolves it


def test_a_mesh_at_the_default_rotation_takes_the_mesh_pose_and_turns_from_it():
    from bumpdemo.cli.turntable import orbit_scene
    from bumpdemo.scene import MESH_POSE
    from bumpdemo.transforms import euler_xyz

    torus, mesh = Scene(), Scene(mesh=plane())
    assert torus.pose() == torus.model_rotation and mesh.pose() == MESH_POSE
    turned = mesh.replace(model_rotation=(0.0, 0.0, 0.0))
    assert turned.pose() == (0.0, 0.0, 0.0)  # set: drawn as set
    assert np.allclose(mesh.model_matrix(),
                       euler_xyz(MESH_POSE) @ models.normalising_matrix(mesh.mesh), atol=1e-12)
    # the turntable turns a mesh from the pose it shows, without a jump
    first, second = (orbit_scene(mesh, "model", k / 12) for k in (0, 1))
    assert first.pose() == MESH_POSE
    assert second.pose() == (MESH_POSE[0], MESH_POSE[1] + 30.0, MESH_POSE[2])


def test_a_models_normal_map_leaves_bump_scale_unread_as_the_scenes_does():
    from bumpdemo.scene import normal_mapped
    from bumpdemo.techniques import effective_settings

    knot = Scene(mesh=models.sample_models()[0])  # knot.obj: its material's norm map
    assert knot.mesh.maps.normal is not None and normal_mapped(knot)
    assert "bump_scale" not in {s.field for s in effective_settings(knot, "dot3")}
    assert unused_settings(knot.replace(bump_scale=8.0), ["bump_scale"], ["dot3"]) == [
        "no technique reads bump_scale=8 with a normal map: the map's own normals replace "
        "the height field's"]
    named = knot.replace(heightfield="rivets")  # a height field named: it is drawn
    assert not normal_mapped(named)
    assert "bump_scale" in {s.field for s in effective_settings(named, "dot3")}
