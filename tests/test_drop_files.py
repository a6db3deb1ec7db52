"""Files dropped onto the viewer (issue 36, item 8): the drop handler called with paths,
as glfw calls it. A model becomes the mesh (the torus-only reference gives way to
perpixel); an image becomes the height field, colour texture or normal map by what it
is; anything else is a HUD message. In a window: the drop draws, and the heat map of a
mesh measures against perpixel and says so."""

from __future__ import annotations

import json
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
from PIL import Image

from bumpdemo.maps.assets import asset_path
from bumpdemo.scene import Scene
from bumpdemo.techniques import technique_names
from bumpdemo.viewer.controls import ViewState
from bumpdemo.viewer.drops import apply_drop, image_role
from tests.helpers import display_env

DATA = Path(__file__).resolve().parent / "data" / "meshes"
BOX = DATA / "gltf_boxtextured_embedded" / "BoxTextured.gltf"
NORMAL_PNG = asset_path("meshes/knot_normal.png")


def state(technique: str = "dot3") -> ViewState:
    return ViewState(scene=Scene(), technique=technique, techniques=technique_names())


def test_images_are_told_apart_by_what_they_are(tmp_path):
    grey = tmp_path / "grey.png"
    Image.fromarray(np.random.default_rng(1).integers(0, 255, (32, 32), np.uint8)).save(grey)
    rgb_grey = tmp_path / "rgb_grey.png"  # an RGB file holding a grey picture
    Image.open(grey).convert("RGB").save(rgb_grey)
    assert image_role(grey) == image_role(rgb_grey) == "heightfield"
    assert image_role(asset_path("bricks_color.png")) == "texture"
    assert image_role(NORMAL_PNG) == "normalmap"


def test_a_dropped_model_becomes_the_mesh_and_reference_gives_way():
    dropped = apply_drop(state("reference"), [str(BOX)])
    assert dropped.scene == Scene(mesh=BOX)
    assert dropped.technique == "perpixel"
    assert "mesh BoxTextured.gltf" in dropped.message and "perpixel" in dropped.message
    kept = apply_drop(state("emboss"), [str(BOX)])
    assert kept.technique == "emboss"


def test_dropped_images_and_several_files_at_once(tmp_path):
    grey = tmp_path / "h.png"
    Image.fromarray(np.full((16, 16), 90, np.uint8)).save(grey)
    junk = tmp_path / "notes.txt"
    junk.write_text("not an image")
    dropped = apply_drop(state(), [str(NORMAL_PNG), str(asset_path("stone_color.png")),
                                   str(grey), str(junk)])
    scene = dropped.scene
    assert scene.heightfield == str(grey) and scene.normalmap is None  # the later wins
    assert scene.texture == str(asset_path("stone_color.png"))
    assert "notes.txt not used" in dropped.message
    assert apply_drop(state(), [str(NORMAL_PNG)]).scene.normalmap == str(NORMAL_PNG)
    assert apply_drop(state(), []) == state()


def drive(folder: str) -> None:
    """Run in a viewer process: drop files through the window's handler, draw, report."""
    from bumpdemo.viewer.app import Viewer
    from bumpdemo.viewer.controls import KEY_3, KEY_6, KEY_D, apply_key
    from bumpdemo.viewer.options import ViewerOptions

    viewer = Viewer(ViewerOptions(scene=Scene(), technique="reference", size=(96, 80),
                                  vsync=False, paused=True, folder=Path(folder)))
    try:
        viewer.draw()
        viewer._on_drop(viewer.window, [str(BOX)])  # what glfw's drop callback passes
        drew = viewer.draw()
        switched = viewer.state.technique
        viewer.set_state(apply_key(viewer.state, KEY_6))  # reference: refused, a message
        refused = viewer.state.message
        for key in (KEY_3, KEY_D):
            viewer.set_state(apply_key(viewer.state, key))
            viewer.draw()
        while viewer.diff.pending:
            time.sleep(viewer.diff.due_in(time.perf_counter()) + 0.01)
            viewer.draw()
        viewer.draw()
        hud = viewer.hud._key[0] if viewer.hud._key else ()
        out = {"drew": drew, "switched": switched, "refused": refused,
               "technique": viewer.state.technique,
               "mesh": viewer.state.scene.mesh is not None,
               "hud": [line for line in hud if "heat map" in line]}
    finally:
        viewer.close()
    print(json.dumps(out), flush=True)


def test_a_drop_onto_the_window_draws_the_model(display, tmp_path):
    code = f"from tests.test_drop_files import drive; drive({str(tmp_path)!r})"
    proc = subprocess.run([sys.executable, "-c", code], cwd=Path(__file__).parents[1],
                          env=display_env(display), capture_output=True, text=True,
                          timeout=180)
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout.strip().splitlines()[-1])
    assert out["drew"] and out["mesh"] and out["switched"] == "perpixel"
    assert out["technique"] == "dot3" and "reference draws the torus alone" in out["refused"]
    assert out["hud"] and "heat map vs perpixel" in out["hud"][0], out


def test_the_hud_names_the_mesh():
    from bumpdemo.viewer.hud import hud_lines

    dropped = apply_drop(state(), [str(BOX)])
    assert hud_lines(dropped)[0].startswith("dot3   -   mesh BoxTextured.gltf   -   ")
    assert "mesh" not in hud_lines(state())[0]
