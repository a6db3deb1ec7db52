"""``bumpdemo combiners FILE``: the command, run as a user runs it (subprocesses), plus
the rest of its errors in-process (same parser, same one-line error printing)."""

from __future__ import annotations

import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from bumpdemo.cli import main
from bumpdemo.combiners import GEFORCE256, compile_glsl, parse_c, parse_rc
from bumpdemo.scene import Scene
from bumpdemo.techniques.dot3.program import build_passes


def bumpdemo(*argv: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "bumpdemo", *argv], capture_output=True,
                          text=True, timeout=120)


def test_print_forms_read_back_to_the_setup(capsys):
    expected = replace(build_passes(GEFORCE256)[0].config, constant_color1=(0.12, 0.12, 0.12, 1))
    rc = bumpdemo("combiners", "dot3.c", "--print", "rc", "--profile", "geforce256")
    assert rc.returncode == 0, rc.stderr
    assert parse_rc(rc.stdout, profile=GEFORCE256) == expected
    assert "skipped 1 statement(s)" in rc.stderr  # the function header
    assert main(["combiners", "dot3.rc", "--print", "c", "--profile", "geforce256"]) == 0
    c = capsys.readouterr()
    assert c.out.startswith("glEnable(GL_REGISTER_COMBINERS_NV);\n") and c.err == ""
    assert parse_c(c.out, profile=GEFORCE256) == expected
    assert main(["combiners", "dot3.rc", "--print", "glsl", "--profile", "geforce256"]) == 0
    assert capsys.readouterr().out == compile_glsl(expected, ("2d", "cube"))


def test_out_renders_the_one_pass_example_as_the_dot3_technique(tmp_path, renderer):
    out = tmp_path / "onepass.png"
    run = bumpdemo("combiners", "dot3_onepass.rc", "--out", str(out))
    assert run.returncode == 0, run.stderr
    assert run.stdout.strip() == str(out)
    image = np.asarray(Image.open(out).convert("RGB"))
    reference = renderer.render(Scene(), "dot3", (512, 512))
    assert image.std() > 20, "a picture, not a blank frame"
    np.testing.assert_array_equal(image, reference)  # same arithmetic, same GPU, exactly


def test_errors_are_one_line_and_write_nothing(tmp_path):
    broken = tmp_path / "broken.rc"
    broken.write_text("!!RC1.0\n{\n  rgb { spare0 = expand(tex0) . expand(tex1) }\n}\n")
    out = tmp_path / "never.png"
    run = bumpdemo("combiners", str(broken), "--out", str(out))
    assert run.returncode == 2
    assert run.stderr == ("bumpdemo: error: broken.rc: line 3, column 46: expected ';', "
                          "found '}'\n")
    assert not out.exists()
    variable = tmp_path / "setup.cpp"
    variable.write_text("void f() {\n  glCombinerInputNV(GL_COMBINER0_NV, GL_RGB,\n"
                        "      GL_VARIABLE_A_NV, unit, GL_EXPAND_NORMAL_NV, GL_RGB);\n}\n")
    run = bumpdemo("combiners", str(variable))
    assert run.returncode == 2 and run.stderr.count("\n") == 1
    assert "setup.cpp: line 2: glCombinerInputNV: argument 4 (input) is 'unit'" in run.stderr


@pytest.mark.parametrize(("argv", "message"), [
    (["nothing-here.rc"], "nothing-here.rc: no such file, and no shipped example"),
    (["dot3.rc", "--bind", "1=none"], "the setup reads TEXTURE1, but unit 1 is bound to none"),
    (["dot3.rc", "--bind", "3=colour", "--profile", "geforce256"],
     "texture unit 3: GeForce 256 / GeForce2 has 2 texture units"),
    (["dot3_onepass.rc", "--profile", "geforce256"], "TEXTURE2 needs texture unit 2"),
    (["stage_constants_mux.rc", "--profile", "geforce256"], "NV_register_combiners2"),
    (["dot3.rc", "--out", "picture.xyz"], "extension .xyz; a picture can be written as"),
])
def test_more_errors(capsys, argv, message):
    assert main(["combiners", *argv]) == 2
    err = capsys.readouterr().err
    assert err.startswith("bumpdemo: error: ") and message in err and err.count("\n") == 1


def test_bind_and_summary(capsys, tmp_path):
    assert main(["combiners", "stage_constants_mux.rc", "--bind", "1=height"]) == 0
    out = capsys.readouterr().out
    assert "RC1.0, 2 general combiner stage(s) on GeForce3" in out
    assert "0=normalmap, 1=height" in out and "per-stage constants" in out
    with pytest.raises(SystemExit) as exc:
        main(["combiners", "dot3.rc", "--bind", "4=colour"])
    assert exc.value.code == 2
    assert "UNIT 0..3" in capsys.readouterr().err
    not_c = tmp_path / "notes.txt"
    not_c.write_text("Just some text; nothing to see.\n")
    assert main(["combiners", str(not_c)]) == 2
    assert "no register-combiner calls found" in capsys.readouterr().err


def test_examples_are_listed_in_the_help(capsys):
    names = sorted(p.name for p in (Path(__file__).parents[1] / "assets" / "combiners").iterdir())
    with pytest.raises(SystemExit) as exc:
        main(["combiners", "--help"])
    assert exc.value.code == 0
    text = " ".join(capsys.readouterr().out.split())
    assert all(name in text for name in names)


def test_an_nvparse_string_in_c_is_read(capsys, tmp_path):
    source = tmp_path / "engine.cpp"
    source.write_text('void init() {\n  nvparse("!!RC1.0\\n"\n'
                      '          "out.rgb = tex0 * col0;\\n");\n}\n')
    assert main(["combiners", str(source), "--print", "rc"]) == 0
    captured = capsys.readouterr()
    assert "read the RC1.0 script in the string at line 2" in captured.err
    assert "out.rgb = tex0 * col0;" in captured.out
