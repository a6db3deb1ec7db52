"""``bumpdemo combiners FILE``: the command and its errors, in-process (the same
``main``, its streams on files: ``tests.helpers.run_bumpdemo``); a closed stdin in a
real process."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from bumpdemo.cli import main
from bumpdemo.combiners import GEFORCE256, compile_glsl
from bumpdemo.readers import RCSourceError, parse_c, parse_rc
from bumpdemo.scene import Scene
from bumpdemo.techniques.dot3.program import build_passes
from tests.helpers import run_bumpdemo


def bumpdemo(*argv: str) -> subprocess.CompletedProcess[str]:
    return run_bumpdemo(*argv)


def test_print_forms_read_back_to_the_setup(capsys):
    expected = replace(build_passes(GEFORCE256)[0].config, constant_color1=(0.12, 0.12, 0.12, 1))
    rc = bumpdemo("combiners", "dot3.c", "--print", "rc", "--profile", "geforce256")
    assert rc.returncode == 0, rc.stderr
    assert parse_rc(rc.stdout, profile=GEFORCE256) == expected
    assert "skipped 1 statement(s)" in rc.stderr  # the function header
    assert main(["combiners", "dot3.rc", "--print", "c", "--profile", "geforce256"]) == 0
    c = capsys.readouterr()
    # A complete C function now (it compiles: test_combiner_c), enabling the combiners.
    assert c.out.startswith("/* Register-combiner setup") and c.err == ""
    assert "    glEnable(GL_REGISTER_COMBINERS_NV);\n" in c.out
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
    # The unit count is the profile's: unit 4 parses, and the GeForce3 refuses it.
    assert main(["combiners", "dot3.rc", "--bind", "4=colour"]) == 2
    assert "texture unit 4: GeForce3 has 4 texture units" in capsys.readouterr().err
    with pytest.raises(SystemExit) as exc:
        main(["combiners", "dot3.rc", "--bind", "8=colour"])
    assert exc.value.code == 2
    assert "UNIT 0..7" in capsys.readouterr().err
    from bumpdemo.cli.combiners import parse_binding
    assert parse_binding("3=color") == parse_binding("tex3=colour") == (3, "colour")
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


# ------------------------------------------------ files carry their options (issue 19)


def test_a_file_gives_its_bindings_and_the_command_line_wins(capsys):
    assert main(["combiners", "stage_constants_mux.rc"]) == 0
    captured = capsys.readouterr()
    assert "texture units read: 0=normalmap, 1=height" in captured.out
    note = [line for line in captured.err.splitlines() if "options from the file" in line]
    assert len(note) == 1 and "line 8: --bind 1=height" in note[0], captured.err
    assert main(["combiners", "stage_constants_mux.rc", "--bind", "1=colour"]) == 0
    assert "0=normalmap, 1=colour" in capsys.readouterr().out
    assert main(["combiners", "mappings.c"]) == 0
    assert "texture units read: 0=colour" in capsys.readouterr().out


def test_file_options_take_the_scene_options_and_errors_name_the_line(tmp_path, capsys):
    script = tmp_path / "s.rc"
    script.write_text("!!RC1.0\n# bumpdemo: --size 40x30 --set fov=10 --light 0,0,9\n"
                      "out.rgb = col0;\n")
    assert main(["combiners", str(script), "--out", str(tmp_path / "s.png")]) == 0
    assert Image.open(tmp_path / "s.png").size == (40, 30)
    assert main(["combiners", str(script), "--out", str(tmp_path / "t.png"),
                 "--size", "20x10"]) == 0
    assert Image.open(tmp_path / "t.png").size == (20, 10)
    capsys.readouterr()
    script.write_text("!!RC1.0\n// bumpdemo: --bind 1=height --out /tmp/x.png\nout.a = zero;\n")
    assert main(["combiners", str(script)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "s.rc line 2: bumpdemo: options: " in err
    assert "unknown option --out" in err and "did you mean" not in err
    script.write_text("!!RC1.0\n// bumpdemo: --set 'fov=10\nout.a = zero;\n")
    assert main(["combiners", str(script)]) == 2
    assert "s.rc line 2: bumpdemo: options: No closing quotation" in capsys.readouterr().err


@pytest.mark.parametrize("option", [["--set", "fov=1e9"], ["--light", "1,2"],
                                    ["--size", "0x10"], ["--heightfield", "nothing.png"],
                                    ["--backend", "vulkan"], ["--set", "bogus=1"],
                                    ["--scene", "missing.toml"]])
def test_the_scene_options_parse_and_fail_as_for_shot(capsys, option, tmp_path):
    outputs = []
    for command in (["shot", "--out", str(tmp_path / "a.png")],
                    ["combiners", "dot3.rc", "--out", str(tmp_path / "b.png")]):
        with pytest.raises(SystemExit) as exc:
            main([*command, *option])
        assert exc.value.code == 2
        err = capsys.readouterr().err
        outputs.append(err.split("error: ", 1)[1].replace("bumpdemo combiners", "bumpdemo shot"))
    assert outputs[0] == outputs[1]
    assert not (tmp_path / "b.png").exists()


def test_the_scene_options_change_the_picture(tmp_path):
    pictures = []
    for extra in ([], ["--light", "-3,2,-1"], ["--set", "major_radius=0.5"]):
        out = tmp_path / f"p{len(pictures)}.png"
        assert main(["combiners", "dot3.rc", "--size", "96x64", "--out", str(out), *extra]) == 0
        pictures.append(np.asarray(Image.open(out).convert("RGB")).astype(int))
    assert pictures[0].shape == (64, 96, 3) and pictures[0].std() > 10
    assert np.abs(pictures[0] - pictures[1]).mean() > 1
    assert np.abs(pictures[0] - pictures[2]).mean() > 1


# ------------------------------------------- hostile (issue 20): inputs are never outputs


def _script(path: Path) -> Path:
    path.write_text("!!RC1.0\nout.rgb = col0;\n")
    return path


@pytest.mark.parametrize("link", ["symlink", "hardlink", "same", "spelled"])
def test_the_script_is_never_the_output(tmp_path, capsys, monkeypatch, link):
    monkeypatch.chdir(tmp_path)
    script = _script(tmp_path / ("s.png" if link in ("same", "spelled") else "my.rc"))
    before = script.read_bytes()
    out = {"symlink": "out.png", "hardlink": "out.png", "same": "s.png",
           "spelled": f"../{tmp_path.name}/./s.png"}[link]
    if link == "symlink":
        (tmp_path / out).symlink_to(script.name)
    elif link == "hardlink":
        os.link(script, tmp_path / out)
    assert main(["combiners", script.name, "--out", out]) == 2
    err = capsys.readouterr().err
    # The path is named where it is spelled differently from --out.
    assert re.search(r"is the input combiner setup( \(.*\))?; refusing to overwrite it", err), err
    assert err.count("\n") == 1 and script.read_bytes() == before


def test_a_bound_image_is_never_the_output(tmp_path, capsys):
    height = tmp_path / "h.png"
    Image.fromarray((np.arange(64 * 64).reshape(64, 64) % 251).astype(np.uint8)).save(height)
    before = height.read_bytes()
    for out in (height, tmp_path / "link.png"):
        if out != height:
            out.symlink_to(height)
        assert main(["combiners", "stage_constants_mux.rc", "--heightfield", str(height),
                     "--out", str(out)]) == 2
        assert "is the input height field; refusing" in capsys.readouterr().err
    assert height.read_bytes() == before


# ------------------------------------------------ hostile (issue 20): odd and huge input


@pytest.mark.parametrize("stdin", ["devnull", "closed"])
def test_empty_or_closed_stdin_says_no_data(stdin):
    if stdin == "devnull":
        run = run_bumpdemo("combiners", "-", stdin=b"")
    else:
        run = subprocess.run(f"exec '{sys.executable}' -m bumpdemo combiners - <&-",
                             shell=True, capture_output=True, text=True, timeout=120)
    assert run.returncode == 2
    assert run.stderr == ("bumpdemo: error: stdin: no data (pipe a C, RC1.0 or TS1.0 setup "
                          "into bumpdemo combiners -)\n")


@pytest.mark.parametrize("text", ["!!RC1.0\nout.rgb = col0;\n",
                                  "glFinalCombinerInputNV(GL_VARIABLE_D_NV, "
                                  "GL_PRIMARY_COLOR_NV, GL_UNSIGNED_IDENTITY_NV, GL_RGB);\n"])
def test_a_byte_order_mark_is_accepted(tmp_path, capsys, text):
    path = tmp_path / "bom.txt"
    path.write_bytes(b"\xef\xbb\xbf" + text.encode())
    assert main(["combiners", str(path), "--print", "rc"]) == 0
    # The C block sets only D: GL's initial A, B, C (fog and the colour sum) stay.
    assert ("out.rgb = col0;" if text.startswith("!!") else
            "out.rgb = lerp(fog.a, color_sum, fog) + col0;") in capsys.readouterr().out


def test_blank_files_say_they_are_empty(tmp_path, capsys):
    path = tmp_path / "blank.rc"
    path.write_text(" \n\t\n")
    assert main(["combiners", str(path)]) == 2
    assert "blank.rc: is empty (expected C, RC1.0 or TS1.0)" in capsys.readouterr().err


@pytest.mark.parametrize("text", [
    "!!RC1.0" + "{" * 1_500_000,                                 # issue 20's reproducer
    "!!RC1.0\nout.rgb = " + "unsigned(" * 500_000,               # variant: deep calls
    "Just prose, not a script. " * 40_000,                        # 1 MB that is not RC1.0
    "!!RC1.0\n" + "// comment\n" * 100_000 + "{ rgb { spare0 = tex0; } } " * 9,
])
def test_the_rc_reader_fails_fast_in_bounded_memory(text):
    import time
    import tracemalloc

    start = time.perf_counter()
    with pytest.raises(RCSourceError) as info:
        parse_rc(text)
    seconds = time.perf_counter() - start  # linear: 1.5 MB in well under a second
    tracemalloc.start()  # (slows Python down several times: measured apart)
    with pytest.raises(RCSourceError):
        parse_rc(text)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert seconds < 2.0 and peak < 1 << 20, (seconds, peak)  # bounded: not the text's size
    assert str(info.value).startswith("line ") and len(str(info.value)) < 300


def test_out_of_memory_says_something_true_for_combiners(capsys, monkeypatch, tmp_path):
    from bumpdemo.cli import combiners as command

    def no_memory(*args, **kwargs):
        raise MemoryError

    monkeypatch.setattr(command, "render_setup", no_memory)
    assert main(["combiners", "dot3.rc", "--size", "64x64",
                 "--out", str(tmp_path / "x.png")]) == 2
    assert capsys.readouterr().err == ("bumpdemo: error: out of memory rendering 64x64; use "
                                       "a smaller --size\n")
    monkeypatch.setattr(command, "parse_rc", no_memory)
    assert main(["combiners", "dot3.rc"]) == 2
    assert capsys.readouterr().err == ("bumpdemo: error: dot3.rc: out of memory reading the "
                                       "setup; give a smaller file\n")


def test_alias_and_define_reach_the_c_reader(tmp_path, capsys):
    """--alias NAME=glCall and --define NAME=VALUE are parse_c's aliases= and variables=,
    from the command line or from the file's own bumpdemo: line."""
    src = tmp_path / "engine.c"
    src.write_text(
        "// bumpdemo: --alias rc::input=glCombinerInputNV\n"
        "void setup(int specularPower) {\n"
        "  if (specularPower > 8) {\n"
        "    rc::input(GL_COMBINER0_NV, GL_RGB, GL_VARIABLE_B_NV, GL_TEXTURE1_ARB,"
        " GL_EXPAND_NORMAL_NV, GL_RGB);\n"
        "  } else {\n"
        "    rc::input(GL_COMBINER0_NV, GL_RGB, GL_VARIABLE_B_NV, GL_TEXTURE2_ARB,"
        " GL_EXPAND_NORMAL_NV, GL_RGB);\n"
        "  }\n}\n")
    for power, unit in (("10", "TEXTURE1"), ("2", "TEXTURE2")):
        assert main(["combiners", str(src), "--define", f"specularPower={power}",
                     "--print", "c"]) == 0
        printed = capsys.readouterr().out
        assert f"GL_VARIABLE_B_NV, GL_{unit}_ARB" in printed
    assert main(["combiners", str(src), "--print", "c"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == err.count("bumpdemo: ") and "--define specularPower=VALUE" in err
    with pytest.raises(SystemExit):
        main(["combiners", str(src), "--alias", "x=glNotACombinerCall"])
    assert "expected NAME=glCall" in capsys.readouterr().err


def test_print_c_is_a_complete_function(capsys):
    assert main(["combiners", "dot3.c", "--print", "c"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("/*") and "#include <GL/glext.h>" in out
    assert "void setup_combiners(void)" in out and "1f}" not in out and ", 1f" not in out
