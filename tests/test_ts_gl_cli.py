"""``bumpdemo combiners FILE...`` with texture shaders: TS1.0 and RC1.0 scripts and C
blocks applied in order, printed, and drawn on the torus with the maps each unit binds."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from bumpdemo.cli import main
from bumpdemo.cli.texture_shaders import default_combiners, render_pipeline
from bumpdemo.gl.ts_sources import default_maps, map_texture
from bumpdemo.readers import parse_ts, read_setup
from bumpdemo.scene import Scene
from bumpdemo.techniques.combiner_setup import default_coordinates
from bumpdemo.texture_shaders.pipeline import Pipeline
from bumpdemo.texture_shaders.state import Operation as O

SHINY_TS = ("!!TS1.0\ntexture_2d();\n"
            + "".join(f"dot_product_reflect_cube_map_eye_from_qs_{k}of3(tex0);\n"
                      for k in (1, 2, 3)))
SHINY_RC = "!!RC1.0\nout.rgb = tex3;\n"
OFFSET_C = """void setup(void) {
    glActiveTextureARB(GL_TEXTURE0_ARB);
    glTexEnvi(GL_TEXTURE_SHADER_NV, GL_SHADER_OPERATION_NV, GL_TEXTURE_2D);
    glActiveTextureARB(GL_TEXTURE1_ARB);
    glTexEnvi(GL_TEXTURE_SHADER_NV, GL_SHADER_OPERATION_NV, GL_OFFSET_TEXTURE_2D_NV);
    glTexEnvi(GL_TEXTURE_SHADER_NV, GL_PREVIOUS_TEXTURE_INPUT_NV, GL_TEXTURE0_ARB);
    GLfloat m[4] = {0.08f, 0.0f, 0.0f, 0.08f};
    glTexEnvfv(GL_TEXTURE_SHADER_NV, GL_OFFSET_TEXTURE_MATRIX_NV, m);
    glEnable(GL_TEXTURE_SHADER_NV);
    glFinalCombinerInputNV(GL_VARIABLE_A_NV, GL_TEXTURE1_ARB, GL_UNSIGNED_IDENTITY_NV, GL_RGB);
    glFinalCombinerInputNV(GL_VARIABLE_B_NV, GL_PRIMARY_COLOR_NV, GL_UNSIGNED_IDENTITY_NV,
                           GL_RGB);
    glFinalCombinerInputNV(GL_VARIABLE_C_NV, GL_ZERO, GL_UNSIGNED_IDENTITY_NV, GL_RGB);
    glFinalCombinerInputNV(GL_VARIABLE_D_NV, GL_ZERO, GL_UNSIGNED_IDENTITY_NV, GL_RGB);
}
"""


@pytest.fixture
def files(tmp_path: Path) -> dict[str, Path]:
    made = {}
    for name, text in (("shiny.ts", SHINY_TS), ("shiny.rc", SHINY_RC), ("offset.c", OFFSET_C)):
        made[name] = tmp_path / name
        made[name].write_text(text)
    return made


def test_scripts_in_order_summary_and_prints(files, capsys):
    ts, rc = str(files["shiny.ts"]), str(files["shiny.rc"])
    assert main(["combiners", ts, rc]) == 0
    captured = capsys.readouterr()
    assert captured.out.startswith("shiny.ts, shiny.rc: TS1.0 + RC1.0; texture shaders: "
                                   "0=TEXTURE_2D(normal-signed, uv), 1=DOT_PRODUCT(none, row0)")
    assert "3=DOT_PRODUCT_REFLECT_CUBE_MAP(cube:env, row2)" in captured.out
    assert "nvparse never enables GL_TEXTURE_SHADER_NV" in captured.err
    assert main(["combiners", ts, rc, "--print", "ts"]) == 0
    printed = capsys.readouterr().out
    assert parse_ts(printed).state.operations == read_setup([SHINY_TS]).pipeline \
        .texture_shaders.operations
    assert main(["combiners", ts, rc, "--print", "c"]) == 0
    c = capsys.readouterr().out
    assert "GL_DOT_PRODUCT_REFLECT_CUBE_MAP_NV" in c and "glFinalCombinerInputNV" in c
    assert read_setup([c]).pipeline == read_setup([SHINY_TS, SHINY_RC]).pipeline
    assert main(["combiners", ts, rc, "--print", "glsl"]) == 0
    assert "vec4 tex3 = ts_rgba3;" in capsys.readouterr().out


def test_out_draws_the_pipeline_on_the_torus(files, tmp_path):
    out = tmp_path / "shiny.png"
    assert main(["combiners", str(files["shiny.ts"]), str(files["shiny.rc"]), "--size",
                 "64x64", "--out", str(out)]) == 0
    image = np.asarray(Image.open(out).convert("RGB"))
    state = read_setup([SHINY_TS]).pipeline.texture_shaders
    scene = Scene()
    textures = tuple(None if m is None else map_texture(m, scene) for m in default_maps(state))
    expected = render_pipeline(Pipeline(state, read_setup([SHINY_RC]).pipeline.combiners,
                                        textures), default_coordinates(state), scene, (64, 64))
    np.testing.assert_array_equal(image, expected)  # same pipeline, same GPU
    assert image.std() > 10


def test_c_block_texture_options_and_coordinates(files, tmp_path, capsys):
    offset = str(files["offset.c"])
    assert main(["combiners", offset]) == 0
    assert "1=OFFSET_TEXTURE_2D(colour, uv)" in capsys.readouterr().out  # 0: dsdt
    picture = tmp_path / "bumps.png"
    Image.fromarray(np.random.default_rng(1).integers(0, 256, (32, 32, 3), np.uint8)).save(
        picture)
    pictures = []
    for extra in ([], ["--tex", f"1={picture}"], ["--coords", "1=light_t"],
                  ["--tex", f"0={picture}:DSDT8"]):
        out = tmp_path / f"o{len(pictures)}.png"
        assert main(["combiners", offset, "--size", "48x48", "--out", str(out), *extra]) == 0
        pictures.append(np.asarray(Image.open(out).convert("RGB")).astype(int))
    for other in pictures[1:]:
        assert np.abs(other - pictures[0]).mean() > 1


def test_a_texture_shader_file_alone_modulates_as_gl_does(files, capsys):
    assert main(["combiners", str(files["shiny.ts"])]) == 0
    assert "(GL default MODULATE)" in capsys.readouterr().out
    state = read_setup([SHINY_TS]).pipeline.texture_shaders
    from bumpdemo.combiners import rc_source
    scene = Scene()
    textures = [None if m is None else map_texture(m, scene) for m in default_maps(state)]
    text = rc_source(default_combiners(state, textures))  # units 0 and 3 have colours
    assert "col0 * tex0" in text and "tex3" in text and "tex1" not in text
    # A DSDT texture's texture function is NONE (section 3.8.9): it passes the colour on.
    offset = read_setup(["!!TS1.0\ntexture_2d();\noffset_2d(tex0, 1, 0, 0, 1);\n"])
    state = offset.pipeline.texture_shaders
    textures = [None if m is None else map_texture(m, scene) for m in default_maps(state)]
    text = rc_source(default_combiners(state, textures))
    assert "col0 * tex1" in text and "tex0" not in text


@pytest.mark.parametrize(("argv", "message"), [
    (["--bind", "0=colour"], "with texture shaders, bind a unit with --tex"),
    (["--tex", "0=nothing.png"], "nothing.png"),
    (["--print", "rc"], None),
])
def test_errors_are_one_line(files, capsys, argv, message):
    assert main(["combiners", str(files["shiny.ts"]), *argv]) == 2
    err = capsys.readouterr().err.splitlines()
    assert err[-1].startswith("bumpdemo: error: ") and len([e for e in err
                                                             if "error" in e]) == 1
    assert message is None or message in err[-1]


def test_bad_scripts_and_options_exit_2(tmp_path, capsys):
    bad = tmp_path / "bad.ts"
    bad.write_text("!!TS1.0\ntexture_4d();\n")
    assert main(["combiners", str(bad)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "bad.ts" in err and "texture_4d" in err
    for option in (["--tex", "9=colour"], ["--coords", "1=sideways"]):
        with pytest.raises(SystemExit) as exc:
            main(["combiners", str(bad), *option])
        assert exc.value.code == 2
        assert capsys.readouterr().err.count("\n") <= 2


def test_default_maps_and_coordinates_follow_the_operations():
    state = read_setup([SHINY_TS]).pipeline.texture_shaders
    assert default_maps(state) == ("normal-signed", None, None, "cube:env")
    assert default_coordinates(state) == ("uv", "row0", "row1", "row2")
    lut = read_setup(["!!TS1.0\ntexture_2d();\ndot_product_2d_1of2(expand(tex0));\n"
                      "dot_product_2d_2of2(expand(tex0));\n"]).pipeline.texture_shaders
    assert lut.operations[2] is O.DOT_PRODUCT_TEXTURE_2D
    assert default_maps(lut) == ("normal-rgb", None, "lut", None)
    assert default_coordinates(lut) == ("uv", "light_t", "half_t", "uv")


_VIEW_SCRIPT = """
import sys
from bumpdemo.cli import main
from bumpdemo.viewer.app import Viewer
from bumpdemo.viewer.controls import COMPARE_MODES

seen = {}


class Driver:
    result = 0
    frames = 0

    def step(self, viewer):
        self.frames += 1
        if self.frames == 2:
            seen["technique"] = viewer.state.technique
            viewer.set_state(viewer.state.replace(compare=COMPARE_MODES[1]))
        if self.frames == 4:
            seen["compare"] = viewer.state.compare
            seen["frames"] = viewer.frames_drawn
            return True
        return False


original = Viewer.run
Viewer.run = lambda self, driver=None: original(self, Driver())
code = main(["combiners", *sys.argv[1:], "--view", "--size", "160x120"])
print(code, seen["technique"], seen["compare"], seen["frames"])
"""


def test_view_opens_the_setup_with_orbit_light_and_difference_view(display, files):
    """In a process of its own (a glfw window after EGL contexts fails in one process),
    driven: the setup is the viewer's technique, and the difference view draws it."""
    env = {**os.environ, "DISPLAY": display}
    run = subprocess.run([sys.executable, "-c", _VIEW_SCRIPT, str(files["shiny.ts"]),
                          str(files["shiny.rc"])], capture_output=True, text=True, env=env,
                         timeout=120)
    assert run.returncode == 0, run.stderr
    code, technique, compare, frames = run.stdout.split()
    assert (code, technique, compare) == ("0", "setup", "diff") and int(frames) >= 2
