"""Hostile round two (issue 20): the new surfaces (``--scene``, ``turntable``, ``report
--readme``) keep every promise, and no command overwrites one of its own inputs.

Each reproducer of the issue is a test here that failed before the fix, followed by one
variant the issue did not list (the C and RC readers' kinds are tested with them, in
test_combiner_parse.py and test_cli_combiners.py). Most commands run in-process
(:func:`tests.helpers.bumpdemo_main`); what needs a
process of its own (a stream encoding, stdin, the stderr of NumPy warnings) runs as a
subprocess.

| kind | what is tried                                                  | promise           |
|------|----------------------------------------------------------------|-------------------|
| A    | 500 nested TOML arrays / tables; WebP, GIF and sheet size      | one line, before  |
|      | limits; frames' memory; README markers out of order; an ASCII  | any work          |
|      | stdout and stderr                                              |                   |
| B    | a FIFO, a device, stdin and a BOM as the scene file            | no hang / works   |
| C    | --out = the scene file, texture (symlink, hard link); report   | refused, nothing  |
|      | --out '' and a README hard-linked into the report              | overwritten       |
| D    | a linked folder in the middle of --out (shot, turntable,       | written through   |
|      | report), also behind a link to a link                          |                   |
| E    | fov down to 5e-324, with a far camera                          | no NumPy lines    |
| F    | turntable --orbit light with the light at 1e30                 | scaled as viewer  |
| G    | Scene / replace / from_text / render / torus misuse, nested    | BumpdemoError,    |
|      | ``with``, another thread                                       | one true line     |
| M    | 100 KB arguments, grammar of range messages, scene-file image  | bounded, true,    |
|      | paths, number spelling                                         | consistent        |
"""

from __future__ import annotations

import math
import os
import signal
import subprocess
import sys
import threading
import warnings
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from bumpdemo.errors import BumpdemoError
from bumpdemo.scene import MAX_MAGNITUDE, Scene, SceneError
from tests.helpers import (
    assert_one_line,
    contents,
    fake_measurement,
    old_report,
    run_bumpdemo,
    run_process,
)
from tests.helpers import bumpdemo_main as main  # in-process: (status, stdout, stderr)

ROOT = Path(__file__).resolve().parents[1]


README_OK = "intro\n<!-- report:findings -->\nold\n<!-- /report:findings -->\nend\n"


def bumpdemo(*args: str, cwd: Path, timeout: float = 60, env: dict[str, str] | None = None,
             stdin: bytes | None = None) -> subprocess.CompletedProcess:
    """``python -m bumpdemo ARGS`` as a process of its own (no display)."""
    full = dict(os.environ, PYTHONPATH=str(ROOT), **(env or {}))
    full.pop("DISPLAY", None)
    return run_process([sys.executable, "-m", "bumpdemo", *args], cwd=cwd, env=full,
                       input=stdin, capture_output=True, timeout=timeout,
                       **({} if stdin is not None else {"stdin": subprocess.DEVNULL}))


def no_alarm_hang(seconds: int = 10):  # noqa: ANN201
    """A context that fails the test instead of hanging it (SIGALRM)."""
    class _Alarm:
        def __enter__(self):  # noqa: ANN204
            def hung(signum, frame):  # noqa: ANN001, ANN202
                raise AssertionError("blocked")
            self.old = signal.signal(signal.SIGALRM, hung)
            signal.alarm(seconds)

        def __exit__(self, *exc):  # noqa: ANN002, ANN204
            signal.alarm(0)
            signal.signal(signal.SIGALRM, self.old)
    return _Alarm()


@pytest.fixture
def no_rendering(monkeypatch):  # noqa: ANN001, ANN201
    """Fail at once if a command starts rendering (what must be refused before it)."""
    from bumpdemo import Renderer  # wherever the layout keeps it

    def refuse(*args, **kwargs):  # noqa: ANN002, ANN003, ANN202
        raise AssertionError("rendering started before the refusal")

    monkeypatch.setattr(Renderer, "__init__", refuse)


# ------------------------------------------------------------- A: one line, before work
@pytest.mark.parametrize("nested", ["x = " + "[" * 500 + "]" * 500,
                                    "x = " + "{a = " * 500 + "1" + "}" * 500],
                         ids=["arrays", "variant-inline-tables"])
def test_A_deeply_nested_toml_is_one_line(capsys, tmp_path, nested):
    scene = tmp_path / "deep.toml"
    scene.write_text(nested)
    code, _, err = main(capsys, "shot", "--scene", str(scene), "--out", str(tmp_path / "o.png"))
    assert_one_line(code, err, "nested too deeply")
    assert not (tmp_path / "o.png").exists()


@pytest.mark.parametrize("args, needle", [
    (("--technique", "dot3,emboss", "--size", "8192x16", "--out", "t.webp"), "16383"),
    (("--technique", ",".join(["dot3"] * 9), "--size", "8192x4", "--out", "t.gif"), "65535"),
], ids=["webp-width", "gif-width"])
def test_A_turntable_checks_the_format_limits_before_rendering(capsys, tmp_path, monkeypatch,
                                                               no_rendering, args, needle):
    monkeypatch.chdir(tmp_path)
    code, _, err = main(capsys, "turntable", *args)
    line = assert_one_line(code, err, needle)
    assert "turntable 1/" not in err and "--size" in line  # refused before rendering
    assert list(tmp_path.iterdir()) == []


def test_A_variant_all_techniques_just_past_webp_width(capsys, tmp_path, no_rendering):
    from bumpdemo.techniques import TECHNIQUES

    side = 16383 // len(TECHNIQUES) + 1
    out = tmp_path / "t.webp"
    code, _, err = main(capsys, "turntable", "--technique", "all", "--size", f"{side}x8",
                        "--out", str(out))
    assert_one_line(code, err, f"{side * len(TECHNIQUES)}x8")
    assert "turntable 1/" not in err and not out.exists()


@pytest.mark.parametrize("args", [("--frames", "3600", "--size", "1024x1024"),
                                  ("--technique", "all", "--frames", "1", "--size",
                                   "8192x8192")],
                         ids=["many-frames", "variant-one-huge-frame"])
def test_A_turntable_checks_the_frames_memory_before_rendering(capsys, tmp_path,
                                                               no_rendering, args):
    code, _, err = main(capsys, "turntable", *args, "--out", str(tmp_path / "t.png"))
    line = assert_one_line(code, err, "MiB limit")
    assert "turntable 1/" not in err
    assert ("--frames 1" in line) == (args[0] == "--frames")  # the fix offered is real


@pytest.mark.parametrize("body", [
    "a\n<!-- /report:findings -->\nb\n<!-- report:findings -->\nc\n",
    # variant: two begin markers, the end marker before both
    "<!-- /report:findings -->\n<!-- report:findings -->\nx <!-- report:findings -->\n",
], ids=["end-before-begin", "variant-begin-twice-after-end"])
def test_A_readme_markers_out_of_order_are_refused_before_measuring(capsys, tmp_path,
                                                                    monkeypatch, body):
    readme = tmp_path / "r.md"
    readme.write_text(body)
    measured = []
    import bumpdemo.cli.report as report_cli
    monkeypatch.setattr(report_cli, "run_report", lambda *a, **k: measured.append(1))
    code, _, err = main(capsys, "report", "--quick", "--out", str(tmp_path / "rep"),
                        "--readme", str(readme))
    assert_one_line(code, err, "before")
    assert measured == [] and readme.read_text() == body
    assert not (tmp_path / "rep").exists()


def test_A_variant_readme_reordered_while_measuring_is_one_line_and_writes_nothing(
        capsys, tmp_path, monkeypatch):
    readme = tmp_path / "r.md"
    readme.write_text(README_OK)
    out = tmp_path / "rep"
    old = old_report(out)
    fake_measurement(monkeypatch)
    import bumpdemo.cli.report as report_cli
    real = report_cli.run_report

    def measure(*a, **k):  # noqa: ANN002, ANN003, ANN202
        readme.write_text("<!-- /report:findings --> <!-- report:findings -->")
        return real(*a, **k)

    monkeypatch.setattr(report_cli, "run_report", measure)
    code, _, err = main(capsys, "report", "--quick", "--out", str(out), "--readme", str(readme))
    assert_one_line(code, err, "before")
    assert contents(out) == old


@pytest.mark.parametrize("args", [("list",), ("shot", "--help"), ("normalmap", "--help"),
                                  ("shot", "--set", "light=1e31,0,0", "--out", "o.png")],
                         ids=["list", "shot-help", "variant-normalmap-help",
                              "guard-error-on-strict-ascii-stderr"])
def test_A_any_stream_encoding_takes_every_text(tmp_path, args):
    proc = bumpdemo(*args, cwd=tmp_path, env={"PYTHONIOENCODING": "ascii:strict"})
    assert b"Traceback" not in proc.stderr, proc.stderr.decode(errors="replace")
    if args[0] == "list":
        assert proc.returncode == 0 and b"rings \\xd7 sides" in proc.stdout
    elif args[1] == "--help":
        assert proc.returncode == 0 and b"\\u2026" in proc.stdout
        assert proc.stdout.isascii()
    else:  # "±" on an ASCII stderr: escaped, still one line
        assert proc.returncode == 2 and proc.stderr.count(b"\n") == 1
        assert b"\\xb11e+30" in proc.stderr


def test_A_guard_a_non_ascii_file_name_keeps_its_bytes_on_an_ascii_stdout(tmp_path):
    """Held before this round: the escaping of other text must not change it."""
    proc = bumpdemo("shot", "--technique", "dot3", "--size", "8x8", "--out", "é.png",
                    cwd=tmp_path, env={"PYTHONIOENCODING": "ascii"})
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout == "é.png\n".encode() and (tmp_path / "é.png").exists()


# ------------------------------------------------------ B: scene files read as inputs
@pytest.mark.parametrize("command", ["shot", "turntable", "view"])
def test_B_a_fifo_scene_file_is_refused_at_once(capsys, tmp_path, command):
    fifo = tmp_path / "s.toml"
    os.mkfifo(fifo)
    out = () if command == "view" else ("--out", str(tmp_path / "o.png"))
    with no_alarm_hang():
        code, _, err = main(capsys, command, "--scene", str(fifo), *out)
    assert_one_line(code, err, "FIFO")


@pytest.mark.parametrize("special", ["/dev/zero", "folder"], ids=["device", "folder"])
def test_B_variant_devices_and_folders_as_the_scene_file(capsys, tmp_path, special):
    path = tmp_path if special == "folder" else special
    with no_alarm_hang():
        code, _, err = main(capsys, "shot", "--scene", str(path), "--out", str(tmp_path / "o.png"))
    assert_one_line(code, err, "folder" if special == "folder" else "device")


def test_B_scene_from_stdin(tmp_path, noise_png):  # noqa: F811
    toml = f'fov = 30.0\nheightfield = "{noise_png.name}"\n'.encode()
    proc = bumpdemo("shot", "--technique", "textured", "--size", "16x16", "--scene", "-",
                    "--out", "o.png", cwd=tmp_path, stdin=toml)
    assert proc.returncode == 0, proc.stderr
    assert Image.open(tmp_path / "o.png").size == (16, 16)


def test_B_variant_scene_from_a_terminal_stdin_is_one_line(tmp_path):
    import pty

    parent, child = pty.openpty()
    try:
        proc = run_process([sys.executable, "-m", "bumpdemo", "shot", "--scene", "-",
                            "--out", "o.png"], cwd=tmp_path, stdin=child,
                           env=dict(os.environ, PYTHONPATH=str(ROOT)),
                           capture_output=True, timeout=60)
    finally:
        os.close(parent)
        os.close(child)
    assert proc.returncode == 2 and proc.stderr.count(b"\n") == 1, proc.stderr
    assert b"stdin: no data" in proc.stderr and not (tmp_path / "o.png").exists()


@pytest.mark.parametrize("text", ["\ufefffov = 30\n", "\ufeff[scene]\nfov = 30\n"],
                         ids=["bom", "variant-bom-and-table"])
def test_B_a_utf8_bom_is_accepted(tmp_path, text):
    scene = tmp_path / "s.toml"
    scene.write_bytes(text.encode("utf-8"))
    from bumpdemo.scene_text import read_scene_file
    assert read_scene_file(scene) == {"fov": 30.0}


def test_B_variant_a_utf16_scene_file_says_what_it_is(capsys, tmp_path):
    scene = tmp_path / "s.toml"
    scene.write_bytes("fov = 30\n".encode("utf-16"))
    code, _, err = main(capsys, "shot", "--scene", str(scene), "--out", str(tmp_path / "o.png"))
    assert_one_line(code, err, "not UTF-8")


# ------------------------------------------------ C: no output is one of the inputs
@pytest.mark.parametrize("command", ["shot", "turntable"])
def test_C_out_is_never_the_scene_file(capsys, tmp_path, command):
    scene = tmp_path / "sc.png"
    scene.write_text("fov = 30\n")
    code, _, err = main(capsys, command, "--scene", str(scene), "--out", str(scene))
    assert_one_line(code, err, "input scene file")
    assert scene.read_text() == "fov = 30\n"


@pytest.mark.parametrize("how", ["symlink", "hardlink", "dot-spelling"])
def test_C_variant_the_scene_file_under_another_name(capsys, tmp_path, monkeypatch, how):
    monkeypatch.chdir(tmp_path)
    scene = tmp_path / "sc.gif"
    scene.write_text("fov = 30\n")
    other = tmp_path / "other.gif"
    if how == "symlink":
        other.symlink_to(scene.name)
    elif how == "hardlink":
        os.link(scene, other)
    else:
        other = Path("./.") / scene.name
    code, _, err = main(capsys, "turntable", "--scene", "sc.gif", "--out", str(other))
    assert_one_line(code, err, "input scene file")
    assert scene.read_text() == "fov = 30\n"


def test_C_guard_out_hard_linked_to_the_texture(capsys, tmp_path, noise_png):  # noqa: F811
    """Held before this round too: kept so the shared check keeps it."""
    before = noise_png.read_bytes()
    link = tmp_path / "out.png"
    os.link(noise_png, link)
    code, _, err = main(capsys, "shot", "--texture", str(noise_png), "--out", str(link))
    assert_one_line(code, err, "input colour texture")
    assert noise_png.read_bytes() == before


@pytest.mark.parametrize("args", [("--out", ""), ("--out", "r", "--readme", "")],
                         ids=["out", "variant-readme"])
def test_C_report_refuses_an_empty_path(capsys, tmp_path, monkeypatch, args):
    monkeypatch.chdir(tmp_path)
    fake_measurement(monkeypatch)
    code, _, err = main(capsys, "report", "--quick", *args)
    line = assert_one_line(code, err, "empty")
    assert "folder" not in line.split("empty")[0]  # not "./: is a folder"
    assert list(tmp_path.iterdir()) == []


def test_C_guard_readme_hard_linked_into_the_report_folder(capsys, tmp_path, monkeypatch):
    """Held before this round too: kept so the shared check keeps it."""
    out = tmp_path / "rep"
    old_report(out)
    readme = tmp_path / "README.md"
    (out / "findings.md").unlink()
    readme.write_text(README_OK)
    os.link(readme, out / "findings.md")
    fake_measurement(monkeypatch)
    code, _, err = main(capsys, "report", "--quick", "--out", str(out), "--readme", str(readme))
    assert_one_line(code, err, "README")
    assert readme.read_text() == README_OK


def test_C_the_shared_check_is_one_documented_function(tmp_path):
    from bumpdemo.files.outputs import check_output, refuse_overwriting_inputs

    script = tmp_path / "my.rc"
    script.write_text("!!RC1.0\n")
    out = tmp_path / "out.png"
    out.symlink_to(script)
    with pytest.raises(BumpdemoError, match="input script"):
        refuse_overwriting_inputs([check_output(out)], [("script", script)])
    # a new file, nothing, stdin and no input: nothing to refuse
    refuse_overwriting_inputs([check_output(tmp_path / "new.png"), None],
                              [("script", script), ("stdin", "-"), ("none", None)])


# ------------------------------------------- D: every component of the output path
# Until issue 31 another user's link in a sticky folder was refused here (a copy of the
# kernel's protected_symlinks rule); that promise is retired: every link is followed.
@pytest.mark.parametrize("args,made", [
    (("shot", "--technique", "dot3", "--size", "8x8", "--out", "{l}/x.png"), "x.png"),
    (("turntable", "--frames", "1", "--size", "8x8", "--out", "{l}/x.gif"), "x.gif"),
    (("report", "--quick", "--out", "{l}"), "report.md"),
    (("report", "--quick", "--out", "{l}/new"), "new/report.md"),
    (("shot", "--technique", "dot3", "--size", "8x8", "--out", "{own}/x.png"), "x.png"),
], ids=["shot", "turntable", "report", "report-new-folder", "behind-a-link-to-a-link"])
def test_D_a_linked_folder_inside_the_out_path_is_written_through(capsys, tmp_path,
                                                                  monkeypatch, args, made):
    real = tmp_path / "real"
    real.mkdir()
    link, own = tmp_path / "l", tmp_path / "own"
    link.symlink_to(real)
    own.symlink_to(link)
    fake_measurement(monkeypatch)
    code, _, err = main(capsys, *(a.format(l=link, own=own) for a in args))
    assert code == 0, err
    assert (real / made).is_file() and link.is_symlink() and own.is_symlink()


# ------------------------------------------------------------ E: no NumPy warnings
@pytest.mark.parametrize("sets", [("fov=1e-300",), ("fov=1e-41",),
                                  ("fov=5e-324", "camera_distance=1e30",
                                   "major_radius=1e30")],
                         ids=["fov-1e-300", "fov-1e-41", "variant-5e-324-far"])
def test_E_tiny_fields_of_view_print_nothing(tmp_path, sets):
    args = [a for s in sets for a in ("--set", s)]
    # In-process (tests.helpers.run_bumpdemo: a fresh interpreter's warning filters and
    # NumPy's default error handling, so any NumPy warning reaches stderr as it would).
    proc = run_bumpdemo("shot", "--technique", "all", "--size", "16x16", *args, "--out",
                        "o.png", cwd=tmp_path, text=False)
    assert proc.returncode == 0 and proc.stderr == b"", proc.stderr.decode()


def test_E_the_matrices_stay_finite_and_saturate():
    from bumpdemo.transforms import FLOAT32_MAX, as_uniform

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for fov in (1e-300, 5e-324, 1e-41):
            scene = Scene(fov=fov, camera_distance=1e30, major_radius=1e30)
            m = scene.projection_matrix() @ scene.modelview_matrix()
            assert np.isfinite(m).all()
            u = np.frombuffer(as_uniform(m), np.float32)
            assert np.isfinite(u).all() and np.abs(u).max() <= FLOAT32_MAX


def test_E_any_other_warning_is_one_line(capsys):
    from bumpdemo.cli.common import guarded

    def noisy() -> int:
        np.float32(1e39)  # overflow in a cast: a NumPy RuntimeWarning
        warnings.warn("two\nlines", RuntimeWarning, stacklevel=1)
        return 0

    with warnings.catch_warnings():
        warnings.simplefilter("always")
        assert guarded(noisy) == 0
    err = capsys.readouterr().err
    assert err.count("\n") == err.count("bumpdemo: warning: ") >= 1, err


# ------------------------------------------------- F: the orbiting light stays in range
def test_F_turntable_light_orbit_at_1e30(capsys, tmp_path):
    out = tmp_path / "t.gif"
    code, _, err = main(capsys, "turntable", "--orbit", "light", "--light", "1e30,1e30,0",
                        "--frames", "4", "--size", "16x16", "--out", str(out))
    assert code == 0, err
    assert Image.open(out).n_frames == 4


def test_F_variant_every_fraction_keeps_range_and_direction():
    from bumpdemo.cli.turntable import orbit_scene, rotate_about

    scene = Scene(light=(-1e30, 1e30, 1e30), camera_azimuth=33.0, camera_elevation=-20.0)
    eye = scene.eye_position()
    axis = eye / np.linalg.norm(eye)
    for k in range(24):
        light = np.array(orbit_scene(scene, "light", k / 24).light)
        exact = np.array(rotate_about(scene.light, axis, 360.0 * k / 24))
        assert np.abs(light).max() <= MAX_MAGNITUDE
        np.testing.assert_allclose(light / np.linalg.norm(light),
                                   exact / np.linalg.norm(exact), atol=1e-12)
        assert np.linalg.norm(light) >= MAX_MAGNITUDE  # still (nearly) at infinity


# ----------------------------------------------------------------------- G: the API
def test_G_unknown_fields_are_scene_errors_both_ways():
    for make in (lambda: Scene(bogus=1), lambda: Scene().replace(bogus=1)):
        with pytest.raises(SceneError, match="unknown field 'bogus'") as info:
            make()
        assert isinstance(info.value, TypeError) and "\n" not in str(info.value)


def test_G_variant_too_many_positional_values_and_odd_names():
    with pytest.raises(SceneError, match="pass fields by name"):
        Scene(*range(40))
    with pytest.raises(SceneError, match="unknown field"):
        Scene().replace(**{"": 1})


@pytest.mark.parametrize("call", [
    lambda: __import__("bumpdemo").render(None, "dot3", (8, 8)),
    lambda: Scene.from_text(5),
    lambda: Scene.from_text({"fov": 5}),  # variant: a value that is not text
    lambda: Scene.from_text({"fov": "30"}, base="scene"),  # variant: a base that is no scene
], ids=["render-None", "from_text-5", "variant-from_text-value", "variant-base"])
def test_G_misuse_is_one_line_bumpdemo_error(call):
    with pytest.raises(BumpdemoError) as info:
        call()
    assert isinstance(info.value, TypeError) and "\n" not in str(info.value)


@pytest.mark.parametrize("kwargs, needle", [
    (dict(rings=2), "rings"),
    (dict(rings=10**6, sides=10**6), "at most 4194304"),
    (dict(texture_repeat=5), "two numbers"),  # variant
    (dict(major_radius=10**400), "finite"),  # variant
], ids=["few-rings", "huge", "variant-repeat", "variant-huge-int"])
def test_G_torus_raises_bumpdemo_errors(kwargs, needle):
    from bumpdemo.geometry import MAX_QUADS, torus
    from bumpdemo.scene import MAX_QUADS as SCENE_MAX_QUADS

    assert MAX_QUADS == SCENE_MAX_QUADS
    with pytest.raises(BumpdemoError, match=needle) as info:
        torus(**kwargs)
    assert isinstance(info.value, ValueError) and len(str(info.value)) < 200


def test_G_nested_with_keeps_the_renderer_open(renderer):
    from bumpdemo import Renderer

    r = Renderer()
    with r:
        with r:
            r.render(Scene(), "wireframe", (8, 8))
        assert r.render(Scene(), "wireframe", (8, 8)).shape == (8, 8, 3)
    with pytest.raises(BumpdemoError, match="closed"):
        r.render(Scene(), "wireframe", (8, 8))


def test_G_variant_an_exception_in_the_inner_block_still_closes_at_the_outer(renderer):
    from bumpdemo import Renderer

    r = Renderer()
    with pytest.raises(RuntimeError), r:
        try:
            with r:
                raise RuntimeError
        finally:
            assert r.render(Scene(), "wireframe", (8, 8)).shape == (8, 8, 3)
    with pytest.raises(BumpdemoError, match="closed"), r:
        pass


def test_G_a_renderer_from_another_thread_says_so(renderer):
    errors: list[BaseException] = []

    def draw() -> None:
        try:
            renderer.render(Scene(), "wireframe", (16, 16))
        except BaseException as exc:  # noqa: BLE001
            errors.append(exc)

    thread = threading.Thread(target=draw)
    thread.start()
    thread.join()
    assert len(errors) == 1 and isinstance(errors[0], BumpdemoError)
    assert "another thread" in str(errors[0]) and "memory" not in str(errors[0])
    assert renderer.render(Scene(), "wireframe", (8, 8)).shape == (8, 8, 3)  # still fine here


# ----------------------------------------------------------------------- M: messages
@pytest.mark.parametrize("args", [
    ("shot", "--set", "fov=" + "x" * 100_000, "--out", "o.png"),
    ("shot", "--out", "x" * 100_000 + ".png"),
    ("shot", "--light", "1," * 50_000, "--out", "o.png"),  # variant: many short words
    ("report", "--out", "r" * 100_000),  # variant
], ids=["set", "out", "variant-light", "variant-report"])
def test_M_error_lines_are_bounded(capsys, tmp_path, monkeypatch, args):
    monkeypatch.chdir(tmp_path)
    code, _, err = main(capsys, *args)
    line = assert_one_line(code, err)
    assert len(line) < 600 and "characters)" in line, line


def test_M_clip_keeps_short_text_and_says_the_length():
    from bumpdemo.errors import clip

    assert clip("short") == "short"
    cut = clip("x" * 1000, 80)
    assert len(cut) <= 100 and cut.endswith("… (1000 characters)")


def test_M_vector_range_messages_read_right(capsys, tmp_path):
    code, _, err = main(capsys, "shot", "--set", "light_color=-1,0,0", "--out",
                        str(tmp_path / "o.png"))
    line = assert_one_line(code, err, "light_color")
    assert "be in each" not in line
    assert "must have each component in [0, 1e+30], got (-1.0, 0.0, 0.0)" in line


def test_M_variant_the_api_says_it_the_same_way():
    with pytest.raises(SceneError) as info:
        Scene(light_color=(0.5, -1e-9, 0.0))
    assert str(info.value) == ("scene: light_color must have each component in [0, 1e+30], "
                               "got (0.5, -1e-09, 0.0)")


@pytest.mark.parametrize("entry, technique", [("heightfield", "textured"),
                                              ("texture", "wireframe")],
                         ids=["etc-passwd", "variant-missing-texture"])
def test_M_scene_file_images_are_checked_as_set_checks_them(capsys, tmp_path, entry,
                                                            technique):
    path = "/etc/passwd" if entry == "heightfield" else str(tmp_path / "missing.png")
    scene = tmp_path / "s.toml"
    scene.write_text(f'{entry} = "{path}"\n')
    out = str(tmp_path / "o.png")
    code, _, err = main(capsys, "shot", "--technique", technique, "--scene", str(scene),
                        "--out", out)
    assert_one_line(code, err, "s.toml")  # refused although the technique never reads it
    code, _, err2 = main(capsys, "shot", "--technique", technique, "--set",
                         f"{entry}={path}", "--out", out)
    assert_one_line(code, err2)
    assert err.split("s.toml: ", 1)[1].split(" (see")[0] in err2  # the same reason
    assert not (tmp_path / "o.png").exists()


@pytest.mark.parametrize("args", [
    ("shot", "--set", "fov=1_0"), ("shot", "--set", "rings=٦٤"),
    ("shot", "--light", "1_0,0,0"), ("turntable", "--frames", "1_0"),  # variants
    ("turntable", "--fps", "١٢"), ("normalmap", "bricks", "--scale", "٢"),
], ids=["set-underscore", "set-arabic-digits", "variant-light", "variant-frames",
        "variant-fps", "variant-normalmap-scale"])
def test_M_one_number_grammar_on_the_command_line(capsys, tmp_path, args):
    out = ("--out", str(tmp_path / "o.png")) if args[0] != "normalmap" else (
        str(tmp_path / "o.png"),)
    code, _, err = main(capsys, *args, *out)
    assert_one_line(code, err)
    assert not (tmp_path / "o.png").exists()


def test_M_the_number_grammar_still_takes_every_ordinary_spelling():
    from bumpdemo.scene import parse_float, parse_int

    for text in ("1", "-2.5", "+.5", "5.", "1e3", "1E-3", "inf", "-Infinity", "nan"):
        value = parse_float(text)
        assert value == float(text) or (math.isnan(value) and math.isnan(float(text)))
    assert parse_int("-64") == -64
    for bad in ("1_000", " 1", "1 ", "٣", "0x10", "1e", ".", ""):
        with pytest.raises(ValueError):
            parse_float(bad)
