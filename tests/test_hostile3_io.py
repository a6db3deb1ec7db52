"""Hostile round three (issue 32), parts B and C of the pictures: standard output onto an
input, ``compare``'s odd pictures, and output formats that cannot hold the frame.

Each reproducer of the issue is a test here that failed on the commit before the fix,
followed by one variant the issue did not list. What needs a real descriptor 1 (stdout
appended to, or opened read-write on, an input) runs as a process; the rest in-process.

| kind | what is tried                                                     | promise        |
|------|-------------------------------------------------------------------|----------------|
| B    | ``-o - >> h.png``, ``1<>s.toml``, ``--out - >> exp.png``, a line   | refused, one   |
|      | of text onto the input, stdin and stdout one file, every command   | line, nothing  |
| C    | 16-bit RGB / RGBA PNG, 16-bit PPM; an empty mask (also from stdin); | refused / an   |
|      | an alpha-only difference; ICO above 256, small ICO, PFM, PGM, ICNS; | error / found  |
|      | every writable extension at 600x600 read back                     |                |
"""

from __future__ import annotations

import io
import os
import struct
import subprocess
import sys
import zlib
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from bumpdemo.errors import BumpdemoError
from bumpdemo.files import outputs
from tests.helpers import assert_one_line_error, png_chunk, run_bumpdemo, run_process

ROOT = Path(__file__).resolve().parents[1]
HEIGHT = ROOT / "assets" / "bricks_height.png"
SETUP = ROOT / "assets" / "combiners" / "dot3.rc"


def run_onto(stdout: Path, *args: object, mode: str = "ab",
             stdin: Path | None = None) -> subprocess.CompletedProcess:
    """``bumpdemo ARGS`` in a process whose stdout is ``stdout`` opened in ``mode``
    (``ab``: ``>>``; ``r+b``: ``1<>``) and stdin ``stdin`` (or /dev/null)."""
    with open(stdout, mode) as out, open(stdin or os.devnull, "rb") as inp:
        return run_process([sys.executable, "-m", "bumpdemo", *map(str, args)], cwd=ROOT,
                           stdout=out, stdin=inp, stderr=subprocess.PIPE, text=True,
                           timeout=120)


def refused_unchanged(path: Path, proc: subprocess.CompletedProcess, before: bytes) -> None:
    assert_one_line_error(proc, "stdout is the input")
    assert path.read_bytes() == before


def copy(src: Path, dst: Path) -> Path:
    dst.write_bytes(src.read_bytes())
    return dst


def save(path: Path, array: np.ndarray) -> Path:
    Image.fromarray(array).save(path)
    return path


# ---------------------------------------------------------------- B: stdout onto an input
def test_B_shot_picture_appended_to_the_height_field(tmp_path):
    h = copy(HEIGHT, tmp_path / "h.png")
    before = h.read_bytes()
    refused_unchanged(h, run_onto(h, "shot", "--heightfield", h, "-o", "-", "-t", "dot3",
                                  "--size", "32x32"), before)


def test_B_variant_shot_to_a_file_prints_its_name_onto_the_texture(tmp_path):
    """Not the picture but the line naming it would land in the colour texture."""
    t = copy(ROOT / "assets" / "bricks_color.png", tmp_path / "t.png")
    before = t.read_bytes()
    proc = run_onto(t, "shot", "--texture", t, "-o", tmp_path / "out.png", "-t", "textured",
                    "--size", "32x32")
    refused_unchanged(t, proc, before)
    assert not (tmp_path / "out.png").exists()


def test_B_shot_overwrites_the_scene_through_a_read_write_stdout(tmp_path):
    scene = tmp_path / "s.toml"
    scene.write_text("fov = 40\n" + "# padding\n" * 200)
    before = scene.read_bytes()
    refused_unchanged(scene, run_onto(scene, "shot", "--scene", scene, "-o", "-", "-t",
                                      "dot3", "--size", "32x32", mode="r+b"), before)


def test_B_variant_turntable_appends_to_its_scene(tmp_path):
    scene = tmp_path / "s.toml"
    scene.write_text("fov = 40\n")
    before = scene.read_bytes()
    refused_unchanged(scene, run_onto(scene, "turntable", "--scene", scene, "-o", "-",
                                      "--size", "16x16", "--frames", "2"), before)


@pytest.fixture
def pictures(tmp_path):
    rng = np.random.default_rng(32)
    a = rng.integers(0, 256, (12, 16, 3), dtype=np.uint8)
    return save(tmp_path / "exp.png", a), save(tmp_path / "act.png", 255 - a)


def test_B_compare_heat_map_appended_to_expected(pictures):
    expected, actual = pictures
    before = expected.read_bytes()
    refused_unchanged(expected, run_onto(expected, "compare", expected, actual, "--out",
                                         "-"), before)


@pytest.mark.parametrize("how", ["line", "stdin"])
def test_B_variant_compare_line_or_stdin_onto_an_input(pictures, how):
    """The statistics line appended to ACTUAL; EXPECTED given as stdin (``- < exp.png``)
    with stdout appended to that same file."""
    expected, actual = pictures
    before = expected.read_bytes() if how == "stdin" else actual.read_bytes()
    if how == "line":
        proc = run_onto(actual, "compare", expected, actual)
        refused_unchanged(actual, proc, before)
    else:
        proc = run_onto(expected, "compare", "-", actual, "--out", "-", stdin=expected)
        refused_unchanged(expected, proc, before)
        assert "(stdin)" in proc.stderr


@pytest.mark.parametrize("command", ["normalmap", "combiners-print", "combiners-out"])
def test_B_every_other_command_writing_stdout_refuses(tmp_path, command):
    if command == "normalmap":
        victim = copy(HEIGHT, tmp_path / "h.png")
        args: tuple[object, ...] = ("normalmap", victim, "-")
    else:
        victim = copy(SETUP, tmp_path / "p.rc")
        args = ("combiners", victim, *(("--print", "rc") if command == "combiners-print"
                                       else ("--out", "-", "--size", "16x16")))
    before = victim.read_bytes()
    refused_unchanged(victim, run_onto(victim, *args), before)


def test_B_report_lines_onto_its_readme(tmp_path):
    readme = tmp_path / "R.md"
    readme.write_text("a\n<!-- report:findings -->\nx\n<!-- /report:findings -->\n")
    before = readme.read_bytes()
    refused_unchanged(readme, run_onto(readme, "report", "--quick", "--readme", readme,
                                       "--out", tmp_path / "rep"), before)
    assert not (tmp_path / "rep").exists()


def test_B_stdout_elsewhere_still_works(tmp_path, pictures):
    expected, actual = pictures
    out = tmp_path / "line.txt"
    proc = run_onto(out, "compare", expected, expected)
    assert proc.returncode == 0, proc.stderr
    assert "within" in out.read_text()


# ---------------------------------------------------------------- C: compare's pictures
def png16(array: np.ndarray) -> bytes:
    """A 16-bit PNG of a (h, w, 3 or 4) uint16 array (colour type 2 or 6)."""
    h, w, c = array.shape
    raw = b"".join(b"\0" + row.astype(">u2").tobytes() for row in array)
    ihdr = struct.pack(">IIBBBBB", w, h, 16, {3: 2, 4: 6}[c], 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + png_chunk(b"IHDR", ihdr)
            + png_chunk(b"IDAT", zlib.compress(raw)) + png_chunk(b"IEND", b""))


@pytest.mark.parametrize("channels", [3, 4])  # 3: the reproducer; 4: RGBA, a variant
def test_C_compare_refuses_16_bit_colour_png(tmp_path, channels):
    a, b = tmp_path / "a.png", tmp_path / "b.png"
    a.write_bytes(png16(np.full((4, 4, channels), 0x8000, np.uint16)))
    b.write_bytes(png16(np.full((4, 4, channels), 0x80FF, np.uint16)))
    proc = run_bumpdemo("compare", a, b, "--tolerance", "max=0")
    assert_one_line_error(proc, "16-bit")
    assert "8 bits" in proc.stderr


def test_C_variant_compare_refuses_a_16_bit_ppm(tmp_path):
    """Pillow scales a PPM of maxval 65535 to 8 bits without a word."""
    ppm = b"P6 2 2 65535\n" + np.full((2, 2, 3), 0x80FF, ">u2").tobytes()
    (tmp_path / "a.ppm").write_bytes(ppm)
    assert_one_line_error(run_bumpdemo("compare", tmp_path / "a.ppm", tmp_path / "a.ppm"),
                          "16-bit")


def test_C_empty_mask_is_an_error(pictures, tmp_path):
    expected, actual = pictures
    mask = save(tmp_path / "m.png", np.zeros((12, 16), np.uint8))
    assert_one_line_error(run_bumpdemo("compare", expected, actual, "--mask", mask),
                          "no light pixel")


def test_C_variant_mask_just_below_light_from_stdin(pictures, tmp_path):
    expected, _ = pictures
    buf = io.BytesIO()
    Image.fromarray(np.full((12, 16), 127, np.uint8)).save(buf, "PNG")
    proc = run_bumpdemo("compare", expected, expected, "--mask", "-", stdin=buf.getvalue())
    assert_one_line_error(proc, "no light pixel")


def test_C_alpha_only_difference_is_found(tmp_path):
    a = np.full((8, 8, 4), 200, np.uint8)
    b = a.copy()
    b[..., 3] = 100
    proc = run_bumpdemo("compare", save(tmp_path / "a.png", a), save(tmp_path / "b.png", b),
                        "--tolerance", "max=0")
    assert proc.returncode == 1, proc.stderr
    assert "max 100" in proc.stdout


def test_C_variant_transparent_palette_against_opaque_rgb(tmp_path):
    """A palette picture whose colour 0 is transparent (tRNS) against the same colours
    opaque: the transparent pixels differ by 255 in alpha."""
    rgb = np.zeros((8, 8, 3), np.uint8)
    rgb[:4] = (10, 20, 30)
    pal = Image.fromarray(rgb).convert("P", palette=Image.Palette.ADAPTIVE, colors=2)
    index = int(np.asarray(pal)[0, 0])
    pal.save(tmp_path / "p.png", transparency=index)
    proc = run_bumpdemo("compare", tmp_path / "p.png", save(tmp_path / "o.png", rgb),
                        "--tolerance", "max=0")
    assert proc.returncode == 1, proc.stderr
    assert "max 255" in proc.stdout


def test_C_opaque_alpha_compares_as_rgb(tmp_path):
    """Alpha that is 255 everywhere changes nothing: the same figures as without it."""
    rng = np.random.default_rng(3)
    a = rng.integers(0, 256, (8, 8, 3), dtype=np.uint8)
    b = rng.integers(0, 256, (8, 8, 3), dtype=np.uint8)
    opaque = np.concatenate([b, np.full((8, 8, 1), 255, np.uint8)], axis=-1)
    plain = run_bumpdemo("compare", save(tmp_path / "a.png", a), save(tmp_path / "b.png", b))
    rgba = run_bumpdemo("compare", tmp_path / "a.png", save(tmp_path / "ba.png", opaque))
    assert plain.returncode == rgba.returncode == 1
    assert plain.stdout == rgba.stdout


# ---------------------------------------------------------------- C: output formats
def test_C_big_ico_is_refused_before_rendering(tmp_path, monkeypatch):
    from bumpdemo import rendering

    def no_render(*args, **kwargs):  # noqa: ANN002, ANN003, ANN202
        raise AssertionError("rendered before refusing")

    monkeypatch.setattr(rendering.Renderer, "render", no_render)
    proc = run_bumpdemo("shot", "-t", "dot3", "--size", "600x600", "-o", tmp_path / "big.ico")
    assert_one_line_error(proc, "256x256")
    assert not (tmp_path / "big.ico").exists()


def test_C_variant_small_ico_holds_the_frame_and_a_big_heat_map_is_refused(tmp_path,
                                                                            pictures):
    frame = np.random.default_rng(5).integers(0, 256, (60, 100, 3), dtype=np.uint8)
    outputs.write_image(frame, tmp_path / "s.ico")
    with Image.open(tmp_path / "s.ico") as im:
        assert im.size == (100, 60)
        assert (np.asarray(im.convert("RGB")) == frame).all()
    big = save(tmp_path / "big.png", np.zeros((300, 300, 3), np.uint8))
    assert_one_line_error(run_bumpdemo("compare", big, big, "--out", tmp_path / "d.ico"),
                          "ICO holds at most 256x256")
    assert not (tmp_path / "d.ico").exists()


@pytest.mark.parametrize("ext", [".pfm", ".pgm", ".pbm", ".bw", ".rgba", ".icns"])
def test_C_formats_not_holding_the_frame_as_named_are_refused(tmp_path, ext):
    """.pfm is the reproducer (a P6 PPM under PFM's name); the others are variants."""
    proc = run_bumpdemo("shot", "-t", "dot3", "--size", "32x32", "-o", tmp_path / f"o{ext}")
    assert_one_line_error(proc, ext)
    assert not (tmp_path / f"o{ext}").exists()


#: What a file under these names must start with to be what the name says.
NAMED_MAGIC = {".pfm": (b"PF", b"Pf"), ".pbm": (b"P1", b"P4"), ".pgm": (b"P2", b"P5")}
#: The channels an SGI file under these names must hold (its header's ZSIZE).
SGI_CHANNELS = {".bw": 1, ".rgba": 4}
#: Lossy formats: the size must hold, the content only nearly.
LOSSY = {"JPEG", "MPO", "AVIF", "PDF", "EPS"}


def _read_back(data: bytes, fmt: str) -> tuple[tuple[int, int], np.ndarray | None]:
    """(size, RGB pixels or None) of written bytes; PDF and EPS (Pillow cannot read them
    without Ghostscript) from the sizes they state."""
    if fmt == "PDF":
        text = data.decode("latin-1")
        w = int(text.split("/Width ")[1].split()[0])
        h = int(text.split("/Height ")[1].split()[0].rstrip("/>"))
        return (w, h), None
    if fmt == "EPS":
        box = data.decode("latin-1").split("%%BoundingBox: ")[1].split()[:4]
        return (int(box[2]) - int(box[0]), int(box[3]) - int(box[1])), None
    with Image.open(io.BytesIO(data)) as im:
        assert im.mode in ("RGB", "P"), im.mode  # P: GIF's palette, exact for few colours
        return im.size, np.asarray(im.convert("RGB"))


@pytest.mark.filterwarnings("ignore:IM image format:DeprecationWarning")
def test_C_every_writable_extension_holds_a_600x600_frame(tmp_path):
    """Each extension ``check_output`` accepts writes the frame at its size and (but for
    lossy formats) its exact pixels, as the format its name says; the rest are refused
    in one line."""
    frame = np.zeros((600, 600, 3), np.uint8)
    frame[:, :, 0] = (np.arange(600) // 75 * 32)[None]
    frame[:, :, 1] = (np.arange(600) // 150 * 64)[:, None]
    frame[100:200, 300:500] = (250, 10, 120)  # 33 colours: a GIF holds them exactly
    checked = 0
    for ext in [*outputs.writable_extensions(), *NAMED_MAGIC, *SGI_CHANNELS, ".ico",
                ".icns"]:
        path = tmp_path / f"f{ext}"
        try:
            target = outputs.check_output(path)
            outputs.write_image(frame, target)
        except BumpdemoError as exc:
            assert "\n" not in str(exc)
            assert not path.exists()
            continue
        data = path.read_bytes()
        for magic in NAMED_MAGIC.get(ext, ()):
            if data.startswith(magic):
                break
        else:
            assert ext not in NAMED_MAGIC, f"{ext} written as {data[:2]!r}"
        if ext in SGI_CHANNELS:
            assert struct.unpack(">H", data[10:12])[0] == SGI_CHANNELS[ext], ext
        size, pixels = _read_back(data, target.format)
        assert size == (600, 600), (ext, size)
        if pixels is not None:
            if target.format in LOSSY:
                assert np.abs(pixels.astype(int) - frame).mean() < 8, ext
            else:
                assert (pixels == frame).all(), ext
        checked += 1
    assert checked >= 20


@pytest.mark.parametrize(("option", "technique"), [("--heightfield", "dot3"),
                                                   ("--texture", "textured")])
def test_C_variant_16_bit_colour_inputs_of_a_shot_are_refused(tmp_path, option, technique):
    """Wherever images are read: a 16-bit colour height field or texture is refused in
    one line, never read at 8 bits; 16-bit grey stays a 16-bit height field."""
    path = tmp_path / "deep.png"
    path.write_bytes(png16(np.full((8, 8, 3), 0x80FF, np.uint16)))
    proc = run_bumpdemo("shot", "-t", technique, "-s", "16x16", option, path,
                        "-o", tmp_path / "o.png")
    assert_one_line_error(proc, "16-bit colour")
    assert not (tmp_path / "o.png").exists()


def test_C_variant_16_bit_grey_height_field_is_read_at_16_bits(tmp_path):
    path = tmp_path / "grey16.png"
    Image.fromarray(np.full((8, 8), 0x80FF, np.uint16)).save(path)
    from bumpdemo.maps.heightfield import load_heightfield
    assert abs(float(load_heightfield(path)[0, 0]) - 0x80FF / 65535) < 1e-6
