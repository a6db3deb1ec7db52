"""Hostile input and hostile places (issue 12): every promise of docs/promises.md holds.

Each numbered kind of the issue has a test here that failed before the fix; the
hostile files are made inside the tests (none is shipped). The viewer's kinds (3, 4)
are in tests/test_viewer_window.py (the window) and at the end of this module (the
pure parts). Most commands run in-process through ``cli.main`` (fast); what needs a
process of its own (signals, a closed or full stdout, a deleted current folder, a
memory limit, a FIFO that could block) runs as a subprocess with a timeout.

| kind | what is tried                                              | promise            |
|------|------------------------------------------------------------|--------------------|
| 1    | --out on a device, FIFO, socket, folder, symlink, dangling | refused / through  |
|      | link; - to stdout; formats by extension; frames            |                    |
| 2    | 65535x1024 header as height field and texture              | refused by GL size |
| 5    | Pillow ValueErrors, non-UTF-8 README, deleted cwd, long    | one line, exit 2   |
|      | names, full / closed stdout, a memory limit                |                    |
| 6    | FIFO as every input, /dev/zero as README, bounded reads    | no hang, one line  |
| 7    | report: blocked report.md, bad README, ENOSPC, SIGTERM in  | all or nothing     |
|      | the write phase, no empty --out left                       |                    |
| 8    | 4097x8193 header (resampled past the limit)                | refused by header  |
| 9    | half the rows, bad IDAT CRC, float / 16-bit / every mode   | refused / correct  |
| 10   | SIGTERM and SIGKILL while writing; SIGTERM among renames   | old or new file    |
| 12   | warnings, -inf, loops, sizes, trailing /, /dev/stdin,      | one line / works   |
|      | OSMesa message, an unreadable sheet                        |                    |
"""

from __future__ import annotations

import errno
import io
import os
import re
import signal
import socket
import stat
import struct
import subprocess
import sys
import time
import zlib
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from bumpdemo.errors import BumpdemoError
from bumpdemo.maps.heightfield import load_color_texture, load_heightfield
from tests.helpers import (
    IS_ROOT,
    assert_one_line,
    contents,
    fake_measurement,
    old_report,
    run_bumpdemo,
    run_process,
)
from tests.helpers import bumpdemo_main as main  # in-process: (status, stdout, stderr)

ROOT = Path(__file__).resolve().parents[1]


# ------------------------------------------------------------------------ helpers
def chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))


def png_raw(width: int, height: int, rows: bytes | None = None, *, depth: int = 8,
            color: int = 0, extra: bytes = b"") -> bytes:
    """A hand-made PNG: the IHDR for (width, height), then ``extra`` chunks, then one IDAT
    of ``rows`` (already filtered), or none at all: a header-only file (nothing to
    decode, so only a check from the header can refuse it quickly)."""
    ihdr = struct.pack(">IIBBBBB", width, height, depth, color, 0, 0, 0)
    idat = chunk(b"IDAT", zlib.compress(rows)) if rows is not None else b""
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + extra + idat + chunk(b"IEND", b"")


def grey_rows(width: int, height: int, value: int = 200) -> bytes:
    return b"".join(b"\0" + bytes([value]) * width for _ in range(height))


def run(*args: str, cwd: Path | None = None, timeout: float = 30,
        **kw) -> subprocess.CompletedProcess:
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    env.pop("DISPLAY", None)
    return run_process([sys.executable, "-m", "bumpdemo", *args], cwd=cwd, env=env,
                       timeout=timeout, capture_output=kw.pop("capture_output", True), **kw)


def leftovers(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir() if p.name.startswith(".bumpdemo-"))


def only_temporaries(folder: Path) -> bool:
    """What a SIGKILL may leave beside its target: ``.bumpdemo-XXXXXXXX.tmp`` files."""
    return all(re.fullmatch(r"\.bumpdemo-[0-9a-f]{8}\.tmp", n) for n in leftovers(folder))


# ------------------------------------------------------------- 1: output targets
def test_1_special_outputs_are_refused_and_left_alone(capsys, tmp_path, noise_png):
    fifo = tmp_path / "fifo.png"
    os.mkfifo(fifo)
    sock_path = tmp_path / "sock.png"
    sock = socket.socket(socket.AF_UNIX)
    sock.bind(str(sock_path))
    folder = tmp_path / "folder.png"
    folder.mkdir()
    targets = [fifo, sock_path, folder]
    if IS_ROOT:  # the issue's /dev/null, made here: a character device node 1,3
        dev = tmp_path / "null.png"
        os.mknod(dev, stat.S_IFCHR | 0o666, os.makedev(1, 3))
        targets.append(dev)
    try:
        before = {p: os.lstat(p).st_mode for p in targets}
        for target in targets:
            code, _, err = main(capsys, "normalmap", str(noise_png), str(target))
            assert_one_line(code, err, str(target))
        assert {p: os.lstat(p).st_mode for p in targets} == before  # nothing replaced
    finally:
        sock.close()
    assert leftovers(tmp_path) == []


def test_1_a_target_swapped_for_a_special_file_after_the_check_is_left_alone(tmp_path):
    """The write checks every target once more just before its rename: a FIFO put in
    place of a checked output (a race) is refused in one line, not replaced."""
    from bumpdemo.files.atomic import write_files

    fifo, other = tmp_path / "o.png", tmp_path / "p.png"
    other.write_bytes(b"old")
    os.mkfifo(fifo)
    with pytest.raises(BumpdemoError, match="became a FIFO") as info:
        write_files({other: b"new", fifo: b"new"})
    assert "\n" not in str(info.value) and stat.S_ISFIFO(os.lstat(fifo).st_mode)
    assert other.read_bytes() == b"old" and leftovers(tmp_path) == []


def test_1_a_symlink_is_written_through(capsys, tmp_path, noise_png):
    real = tmp_path / "real.png"
    real.write_bytes(b"old")
    real.chmod(0o640)
    link = tmp_path / "link.png"
    link.symlink_to(real.name)
    code, out, err = main(capsys, "normalmap", str(noise_png), str(link))
    assert code == 0, err
    assert link.is_symlink() and os.readlink(link) == "real.png"  # the link stays
    assert Image.open(real).size == (16, 16)  # its target was replaced
    assert stat.S_IMODE(real.stat().st_mode) == 0o640  # keeping its mode
    dangling = tmp_path / "dangling.png"
    dangling.symlink_to("made.png")
    assert main(capsys, "normalmap", str(noise_png), str(dangling))[0] == 0
    assert dangling.is_symlink() and Image.open(tmp_path / "made.png").size == (16, 16)
    assert leftovers(tmp_path) == []


def test_1_dash_writes_png_to_stdout(tmp_path, noise_png):
    proc = run_bumpdemo("normalmap", str(noise_png), "-", text=False)
    assert proc.returncode == 0, proc.stderr
    assert Image.open(io.BytesIO(proc.stdout)).size == (16, 16)
    assert proc.stdout.startswith(b"\x89PNG")


def test_1_dash_refuses_a_terminal(capsys, noise_png, monkeypatch):
    from bumpdemo.files import outputs

    monkeypatch.setattr(outputs.os, "isatty", lambda fd: fd == 1)
    code, _, err = main(capsys, "normalmap", str(noise_png), "-")
    assert_one_line(code, err, "terminal")


@pytest.mark.parametrize("ext,fmt", [(".jpg", "JPEG"), (".bmp", "BMP"), (".tga", "TGA"),
                                     (".webp", "WEBP"), (".tif", "TIFF")])
def test_1_the_format_follows_the_extension(capsys, tmp_path, noise_png, ext, fmt):
    out = tmp_path / f"n{ext}"
    code, _, err = main(capsys, "normalmap", str(noise_png), str(out))
    assert code == 0, err
    assert Image.open(out).format == fmt


def test_1_an_unknown_extension_is_one_line_and_writes_nothing(capsys, tmp_path, noise_png):
    for name in ("n.xyz", "noext"):
        code, _, err = main(capsys, "normalmap", str(noise_png), str(tmp_path / name))
        assert_one_line(code, err, ".png")
        code, _, err = main(capsys, "shot", "--technique", "textured", "--size", "8x8",
                            "--out", str(tmp_path / name))
        assert_one_line(code, err, ".png")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["h.png"]


def test_1_frames_are_written_as_an_animation(tmp_path):
    from bumpdemo.files import outputs

    frames = [np.full((8, 8, 3), v, np.uint8) for v in (0, 120, 240)]
    for name in ("a.gif", "a.png", "a.webp"):
        outputs.write_image(frames, tmp_path / name)
        assert getattr(Image.open(tmp_path / name), "n_frames", 1) == 3
    with pytest.raises(BumpdemoError, match="animation"):
        outputs.write_image(frames, tmp_path / "a.bmp")


# ----------------------------------------------------- 2, 8: sizes from the header
def test_2_images_beyond_gl_max_texture_size_are_refused_from_the_header(renderer, tmp_path):
    from bumpdemo.scene import Scene

    limit = int(renderer.ctx.info["GL_MAX_TEXTURE_SIZE"])
    wide = tmp_path / "wide.png"
    wide.write_bytes(png_raw(65535, 1024))  # 1 KB; within the pixel limit once resampled
    real = tmp_path / "real.png"
    Image.new("L", (65535, 2), 128).save(real)  # a real one, decodable: was drawn wrong
    for scene in (Scene(heightfield=str(wide)), Scene(texture=str(wide)),
                  Scene(heightfield=str(real))):
        started = time.perf_counter()
        with pytest.raises(BumpdemoError, match=f"GL_MAX_TEXTURE_SIZE.*|.*{limit}"):
            renderer.render(scene, "textured" if scene.texture else "emboss", (8, 8))
        assert time.perf_counter() - started < 1.0  # nothing was decoded
    assert renderer.resources.max_texture_size == limit  # asked from the context


def test_8_resampling_past_the_pixel_limit_is_refused_from_the_header(tmp_path):
    npot = tmp_path / "npot.png"
    npot.write_bytes(png_raw(4097, 8193))  # would become 8192x16384
    for load in (load_heightfield, load_color_texture):
        started = time.perf_counter()
        with pytest.raises(BumpdemoError, match="resampled to 8192x16384"):
            load(str(npot))
        assert time.perf_counter() - started < 1.0


# ---------------------------------------------------- 5: one line, never a traceback
def pillow_value_errors(folder: Path) -> dict[str, Path]:
    """Files Pillow rejects with ValueError (or worse) rather than OSError."""
    text = zlib.compress(b"\0" * (2 << 20))  # a zTXt chunk that inflates to 2 MB
    files = {
        "ztxt.png": png_raw(4, 4, grey_rows(4, 4), extra=chunk(b"zTXt", b"k\0\0" + text)),
        "ihdr.png": b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", b"\0\0\0\4\0\0"),
        "header.pgm": b"P5\n4 -4\n255\n" + bytes(16),
        "dims.pgm": b"P5\n99999999999 4\n255\n" + bytes(16),
    }
    tif = io.BytesIO()
    Image.new("L", (4, 4)).save(tif, format="TIFF")
    data = bytearray(tif.getvalue())
    # ImageWidth (tag 256) → 0: the TIFF says it has no columns.
    at = data.find(struct.pack("<HH", 256, 3))
    data[at + 8:at + 10] = b"\0\0"
    files["dims.tif"] = bytes(data)
    paths = {}
    for name, blob in files.items():
        paths[name] = folder / name
        paths[name].write_bytes(blob)
    return paths


def test_5_files_pillow_rejects_with_value_error_are_one_line(capsys, tmp_path):
    for name, path in pillow_value_errors(tmp_path).items():
        code, _, err = main(capsys, "normalmap", str(path), str(tmp_path / "o.png"))
        assert_one_line(code, err, name)
        code, _, err = main(capsys, "shot", "--heightfield", str(path), "--out",
                            str(tmp_path / "o.png"))
        line = assert_one_line(code, err, name)
        assert "invalid existing_image value" not in line
        code, _, err = main(capsys, "view", "--texture", str(path))
        assert "invalid existing_image value" not in assert_one_line(code, err, name)
        for load in (load_heightfield, load_color_texture):  # the API: BumpdemoError
            with pytest.raises(BumpdemoError):
                load(str(path))
    assert not (tmp_path / "o.png").exists()


def test_5_non_utf8_readme_is_one_line_before_measuring(capsys, tmp_path):
    readme = tmp_path / "README.md"
    readme.write_bytes(b"<!-- report:findings -->\n\xff\xfe\n<!-- /report:findings -->\n")
    code, _, err = main(capsys, "report", "--quick", "--out", str(tmp_path / "r"),
                        "--readme", str(readme))
    assert_one_line(code, err, "UTF-8")
    assert not (tmp_path / "r").exists()


def test_5_a_deleted_current_folder_is_one_line(tmp_path):
    gone = tmp_path / "gone"
    gone.mkdir()
    script = ("import os, sys; os.chdir(sys.argv[1]); os.rmdir(sys.argv[1]); "
              "from bumpdemo.cli import main; sys.exit(main(['shot', '--out', 'x.png']))")
    proc = subprocess.run([sys.executable, "-c", script, str(gone)], capture_output=True,
                          text=True, timeout=30, env=dict(os.environ, PYTHONPATH=str(ROOT)))
    assert_one_line(proc.returncode, proc.stderr, "current folder")


def test_5_long_names(capsys, tmp_path, noise_png):
    legal = tmp_path / ("n" * 246 + ".png")  # 250 bytes: legal, so it must work
    code, _, err = main(capsys, "normalmap", str(noise_png), str(legal))
    assert code == 0, err
    assert legal.exists() and leftovers(tmp_path) == []
    code, _, err = main(capsys, "normalmap", str(noise_png), str(tmp_path / ("n" * 300 + ".png")))
    assert_one_line(code, err, "too long")
    code, _, err = main(capsys, "normalmap", str(tmp_path / ("m" * 300 + ".png")), "o.png")
    assert_one_line(code, err, "too long")


@pytest.mark.parametrize("where", ["full", "closed", "broken"])
def test_5_stdout_full_closed_or_broken(tmp_path, noise_png, where):
    out = tmp_path / "o.png"
    args = ["normalmap", str(noise_png), str(out)]
    if where == "full":
        with open("/dev/full", "wb") as full:
            proc = run(*args, stdout=full, stderr=subprocess.PIPE, capture_output=False)
        assert_one_line(proc.returncode, proc.stderr.decode(), "stdout")
        with open("/dev/full", "wb") as full:  # stderr full too: the status still says it
            proc = run("normalmap", str(noise_png), str(tmp_path / "no" / "o.png"),
                       stderr=full, capture_output=False)
        assert proc.returncode == 2
    elif where == "closed":
        proc = run(*args, closed=(1,))
        assert proc.returncode == 0 and proc.stderr == b"", proc.stderr
        proc = run("normalmap", str(noise_png), "-", closed=(1,))
        assert_one_line(proc.returncode, proc.stderr.decode(), "stdout is closed")
    else:
        read, write = os.pipe()
        os.close(read)
        proc = run("normalmap", str(noise_png), "-", stdout=write, stderr=subprocess.PIPE,
                   capture_output=False)
        os.close(write)
        assert_one_line(proc.returncode, proc.stderr.decode(), "stdout")
    assert Image.open(out).size == (16, 16) if where != "broken" else True


def test_5_a_really_full_disk(capsys, tmp_path):
    mnt = tmp_path / "full"
    small_tmpfs(mnt, "32k")
    try:
        (mnt / "o.png").write_bytes(b"old")
        code, _, err = main(capsys, "normalmap", "bricks", str(mnt / "o.png"))  # ~150 KB
        assert_one_line(code, err, "No space left")
        assert (mnt / "o.png").read_bytes() == b"old" and leftovers(mnt) == []
    finally:
        subprocess.run(["umount", str(mnt)], check=False)


def test_5_memory_error_under_a_memory_limit_is_one_line(tmp_path):
    import resource

    big = tmp_path / "big.png"
    Image.new("L", (8192, 4096)).save(big)  # 32 Mi pixels; its normal map needs GBs

    def limit() -> None:
        resource.setrlimit(resource.RLIMIT_AS, (450 << 20, 450 << 20))  # needs ~650 MB

    proc = run("normalmap", str(big), str(tmp_path / "o.png"), preexec_fn=limit, timeout=60)
    assert_one_line(proc.returncode, proc.stderr.decode(), "memory")
    assert not (tmp_path / "o.png").exists() and leftovers(tmp_path) == []


# ----------------------------------------------------------- 6: hangs, bounded reads
def test_6_a_fifo_as_any_input_is_refused_without_blocking(capsys, tmp_path):
    fifo = tmp_path / "in.png"
    os.mkfifo(fifo)
    readme = tmp_path / "README.md"
    os.mkfifo(readme)
    cases = [("normalmap", str(fifo), str(tmp_path / "o.png")),
             ("shot", "--heightfield", str(fifo), "--out", str(tmp_path / "o.png")),
             ("shot", "--texture", str(fifo), "--out", str(tmp_path / "o.png")),
             ("report", "--quick", "--out", str(tmp_path / "r"), "--readme", str(readme))]
    def hung(signum, frame):  # noqa: ANN001, ANN202  # a regression must not hang the suite
        raise AssertionError("blocked on a FIFO")

    old = signal.signal(signal.SIGALRM, hung)
    try:
        for args in cases:
            signal.alarm(10)
            code, _, err = main(capsys, *args)
            signal.alarm(0)
            assert_one_line(code, err, "FIFO")
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)


def test_6_reads_are_bounded(capsys, tmp_path):
    from bumpdemo.files.inputs import read_input

    code, _, err = main(capsys, "report", "--quick", "--out", str(tmp_path / "r"),
                        "--readme", "/dev/zero")
    assert_one_line(code, err, "character device")
    big = tmp_path / "big.bin"
    big.write_bytes(bytes(2048))
    with pytest.raises(BumpdemoError, match="limit"):
        read_input(big, limit=1024)
    assert read_input(big, limit=4096) == bytes(2048)


# ------------------------------------------------------- 7: report, all or nothing
def test_7_every_target_is_checked_before_measuring(capsys, tmp_path):
    out = tmp_path / "r"
    old = old_report(out)
    (out / "report.md").unlink()
    (out / "report.md").mkdir()  # a blocked target
    del old["report.md"]
    code, _, err = main(capsys, "report", "--quick", "--out", str(out))
    line = assert_one_line(code, err, "report.md")
    assert "bumpdemo report:" not in err, line  # refused before measuring
    assert contents(out) == old  # report.csv untouched
    for bad_out in (str(tmp_path / "file"), "/proc/bumpdemo-report"):
        (tmp_path / "file").write_bytes(b"x")
        code, _, err = main(capsys, "report", "--quick", "--out", bad_out)
        assert_one_line(code, err)
    plain = tmp_path / "plain.md"
    plain.write_text("no markers")
    code, _, err = main(capsys, "report", "--quick", "--out", str(tmp_path / "new"),
                        "--readme", str(plain))
    assert_one_line(code, err, "report:findings")
    assert not (tmp_path / "new").exists()  # no empty folder left


def small_tmpfs(mnt: Path, size: str) -> None:
    """Mount a tmpfs of ``size`` on ``mnt`` (root), or skip."""
    mnt.mkdir()
    if not IS_ROOT or subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs",
                                      str(mnt)], capture_output=True).returncode != 0:
        pytest.skip("cannot mount a tmpfs here")


def test_7_read_only_readme_found_before_measuring(capsys, tmp_path):
    if not IS_ROOT:  # a user: the permission bits say it
        readme = tmp_path / "README.md"
        readme.write_text("<!-- report:findings -->\n<!-- /report:findings -->\n")
        readme.chmod(0o444)
        code, _, err = main(capsys, "report", "--quick", "--out", str(tmp_path / "r"),
                            "--readme", str(readme))
        assert_one_line(code, err, "README.md")
        return
    mnt = tmp_path / "ro"  # root: only a read-only file system says no
    small_tmpfs(mnt, "64k")
    try:
        (mnt / "README.md").write_text("<!-- report:findings -->\n<!-- /report:findings -->\n")
        subprocess.run(["mount", "-o", "remount,ro", str(mnt)], check=True)
        code, _, err = main(capsys, "report", "--quick", "--out", str(tmp_path / "r"),
                            "--readme", str(mnt / "README.md"))
        assert_one_line(code, err, "README.md")
        assert not (tmp_path / "r").exists()
    finally:
        subprocess.run(["umount", str(mnt)], check=False)


def test_7_a_failure_in_the_write_phase_changes_nothing(capsys, tmp_path, monkeypatch):
    from bumpdemo.files import atomic

    out = tmp_path / "r"
    old = old_report(out)
    readme = tmp_path / "README.md"
    readme.write_text("a\n<!-- report:findings -->\n1. old\n<!-- /report:findings -->\nb\n")
    before = readme.read_bytes()
    fake_measurement(monkeypatch)
    real_write = atomic.write_all
    calls = []

    def disk_fills_up(fd: int, data: bytes) -> None:
        calls.append(1)
        if len(calls) == 3:  # the third file: the disk is full
            raise OSError(errno.ENOSPC, "No space left on device")
        real_write(fd, data)

    monkeypatch.setattr(atomic, "write_all", disk_fills_up)
    code, _, err = main(capsys, "report", "--out", str(out), "--readme", str(readme))
    assert_one_line(code, err, "No space left")
    assert contents(out) == old and readme.read_bytes() == before
    assert leftovers(out) == [] and leftovers(tmp_path) == []
    monkeypatch.setattr(atomic, "write_all", real_write)  # and when the disk has room:
    code, out_text, err = main(capsys, "report", "--out", str(out), "--readme", str(readme))
    assert code == 0, err
    assert contents(out)["report.md"] == b"new md"
    assert "1. One.\n2. Two." in readme.read_text()
    # A new --out folder whose write fails is removed again.
    calls.clear()
    monkeypatch.setattr(atomic, "write_all", disk_fills_up)
    code, _, err = main(capsys, "report", "--out", str(tmp_path / "a" / "b"))
    assert code == 2 and not (tmp_path / "a").exists()


def test_7_and_10_sigterm_in_the_write_phase_leaves_the_old_report(tmp_path):
    out = tmp_path / "r"
    old = old_report(out)
    script = f"""
import contextlib, sys, time, types
sys.path.insert(0, {str(ROOT)!r})
import bumpdemo.cli.report as rc, bumpdemo.files.atomic as a
machine = {{"gl_renderer": "x", "cpu_count": "1"}}
rc.Renderer = lambda *a, **k: contextlib.nullcontext()
rc.run_report = lambda *a, **k: types.SimpleNamespace(machine=machine)
names = ("report.csv", "report.md", "findings.md")
rc.plot_jobs = lambda r: []
rc.report_files = lambda r, c, plots: ({{n: b"new" for n in names}}, (), False)
# (the heat maps too, as in fake_measurement: else they render for real, and their map
# cache's writes would be among the writes counted here)
rc.measure_where = lambda *a, **k: None
rc.with_where = lambda files, findings, where: (files, tuple(findings))
rc.measure_mesh_case = lambda *a, **k: []  # the mesh case renders too
rc.with_mesh_case = lambda files, rows: files
real, n = a.write_all, [0]
def slow(fd, data):
    real(fd, data)
    n[0] += 1
    if n[0] == 2:
        print("writing", flush=True)
        time.sleep(30)
a.write_all = slow
from bumpdemo.cli import main
sys.exit(main(["report", "--out", {str(out)!r}]))
"""
    for sig in (signal.SIGTERM, signal.SIGKILL):
        proc = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True)
        assert proc.stdout.readline() == "writing\n"
        proc.send_signal(sig)
        _, err = proc.communicate(timeout=20)
        if sig == signal.SIGTERM:
            assert proc.returncode == 128 + signal.SIGTERM
            assert "Traceback" not in err
            assert err.strip().splitlines()[-1] == f"bumpdemo: terminated (signal {int(sig)})"
        kept = {n: d for n, d in contents(out).items() if n not in leftovers(out)}
        assert kept == old
        # SIGTERM cleans up; SIGKILL may leave the temporaries (the promise since issue 31)
        assert leftovers(out) == [] if sig == signal.SIGTERM else only_temporaries(out)


def test_7_and_10_a_signal_among_the_renames_waits_until_all_are_in_place(tmp_path):
    out = tmp_path / "r"
    old_report(out)
    script = f"""
import contextlib, os, signal, sys, types
sys.path.insert(0, {str(ROOT)!r})
import bumpdemo.cli.report as rc
rc.Renderer = lambda *a, **k: contextlib.nullcontext()
rc.run_report = lambda *a, **k: types.SimpleNamespace(machine={{"gl_renderer": "x"}})
rc.plot_jobs = lambda r: []
names = ("report.csv", "report.md", "findings.md")
rc.report_files = lambda r, c, plots: ({{n: b"new" for n in names}}, (), False)
rc.measure_where = lambda *a, **k: None
rc.with_where = lambda files, findings, where: (files, tuple(findings))
rc.measure_mesh_case = lambda *a, **k: []  # the mesh case renders too
rc.with_mesh_case = lambda files, rows: files
real = os.replace
def replace(src, dst):
    real(src, dst)
    if os.path.basename(dst) == "report.csv":  # the first of the set: SIGTERM now
        os.kill(os.getpid(), signal.SIGTERM)
os.replace = replace
from bumpdemo.cli import main
sys.exit(main(["report", "--out", {str(out)!r}]))
"""
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                          timeout=30)
    assert proc.returncode == 128 + signal.SIGTERM, proc.stderr
    assert contents(out) == dict.fromkeys(("report.csv", "report.md", "findings.md"), b"new")
    assert leftovers(out) == []


# ------------------------------------------------------------------- 9: bad data
def test_9_damaged_pngs_are_refused(tmp_path):
    half = tmp_path / "half.png"
    half.write_bytes(png_raw(16, 16, grey_rows(16, 8)))  # a clean stream of 8 of 16 rows
    data = bytearray(png_raw(16, 16, grey_rows(16, 16)))
    at = data.find(b"IDAT")
    data[at + 8] ^= 0x01  # one bit of the compressed data; the CRC no longer matches
    crc = tmp_path / "crc.png"
    crc.write_bytes(bytes(data))
    good = tmp_path / "good.png"
    good.write_bytes(png_raw(16, 16, grey_rows(16, 16)))
    assert float(load_heightfield(str(good)).min()) == pytest.approx(200 / 255)
    for path, needle in ((half, "rows are missing"), (crc, "CRC")):
        for load in (load_heightfield, load_color_texture):
            with pytest.raises(BumpdemoError, match=needle):
                load(str(path))


def test_9_every_accepted_mode_converts_correctly(tmp_path):
    grey = np.array([[0.0, 0.25], [0.5, 1.0]], np.float32)
    words = (grey * 65535).astype(np.uint16)  # 16-bit grey: 0, 16383, 32767, 65535
    octets = (grey * 255).astype(np.uint8)
    cases = {
        "f.tif": (Image.fromarray(grey, mode="F"), grey),
        "i16.png": (Image.fromarray(words), words / np.float32(65535)),
        "i32.tif": (Image.fromarray(words.astype(np.int32), mode="I"), words / np.float32(65535)),
        "l.png": (Image.fromarray(octets), octets / np.float32(255)),
        "la.png": (Image.fromarray(octets).convert("LA"), octets / np.float32(255)),
        "one.png": (Image.fromarray(grey >= 0.5), (grey >= 0.5).astype(np.float32)),
    }
    for name, (img, expected) in cases.items():
        path = tmp_path / name
        img.save(path)
        rgb = load_color_texture(str(path))[::-1]  # back to file row order
        want = np.floor(expected * 255 + 0.5).astype(np.uint8)
        np.testing.assert_array_equal(rgb, np.repeat(want[..., None], 3, axis=2), name)
        np.testing.assert_allclose(load_heightfield(str(path))[::-1], expected, atol=1 / 255)
    colour = np.array([[[255, 0, 0], [0, 255, 0]], [[0, 0, 255], [10, 20, 30]]], np.uint8)
    for mode in ("RGB", "RGBA", "P", "CMYK"):
        path = tmp_path / f"c_{mode}.tif"
        img = Image.fromarray(colour)
        (img.convert("P", palette=Image.Palette.ADAPTIVE) if mode == "P"
         else img.convert(mode)).save(path)
        got = load_color_texture(str(path))[::-1].astype(int)
        assert np.abs(got - colour).max() <= (2 if mode != "P" else 0), mode
    nan = tmp_path / "nan.tif"
    Image.fromarray(np.array([[np.nan, 0.5], [0.5, 0.5]], np.float32), mode="F").save(nan)
    with pytest.raises(BumpdemoError, match="NaN"):
        load_color_texture(str(nan))  # was: rendered black


# ------------------------------------------------------------- 10: no temp files
def test_10_sigterm_and_sigkill_while_shot_writes(tmp_path):
    """SIGTERM mid-write: the old file, nothing beside it. SIGKILL (since issue 31): the
    old file or, once renamed, the complete new one; at most one temporary beside it."""
    out = tmp_path / "o.png"
    script = f"""
import os, sys, time
sys.path.insert(0, {str(ROOT)!r})
import bumpdemo.files.atomic as a
def stop(*args):
    print("writing", flush=True)
    time.sleep(30)
real_write, real_replace = a.write_all, os.replace
if sys.argv[1] == "write":
    a.write_all = lambda fd, data: (real_write(fd, data[:10]), stop())
else:
    os.replace = lambda src, dst: (real_replace(src, dst), stop())
from bumpdemo.cli import main
sys.exit(main(["normalmap", "bricks", {str(out)!r}]))
"""
    for sig, when in ((signal.SIGTERM, "write"), (signal.SIGKILL, "renamed"),
                      (signal.SIGKILL, "write")):
        out.write_bytes(b"old")
        proc = subprocess.Popen([sys.executable, "-c", script, when], stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True)
        assert proc.stdout.readline() == "writing\n"
        proc.send_signal(sig)
        _, err = proc.communicate(timeout=20)
        if when == "renamed":
            assert Image.open(out).size == (256, 256) and leftovers(tmp_path) == []
            continue
        assert out.read_bytes() == b"old"
        if sig == signal.SIGTERM:
            assert proc.returncode == 143 and err.strip() == "bumpdemo: terminated (signal 15)"
            assert leftovers(tmp_path) == []
        else:
            assert proc.returncode == -signal.SIGKILL
            assert only_temporaries(tmp_path) and len(leftovers(tmp_path)) == 1
    from bumpdemo.files.outputs import write_bytes

    write_bytes(out, b"new")  # a temporary left behind is in no one's way
    assert out.read_bytes() == b"new" and len(leftovers(tmp_path)) == 1


# ---------------------------------------------------------------- 12: smaller ones
def test_12_npot_notice_is_one_clean_line_in_shot(capsys, tmp_path):
    npot = tmp_path / "npot.png"
    Image.fromarray(np.full((12, 20), 128, np.uint8)).save(npot)
    code, _, err = main(capsys, "shot", "--technique", "emboss", "--size", "16x16",
                        "--heightfield", str(npot), "--out", str(tmp_path / "o.png"))
    assert code == 0
    assert err.strip().splitlines() == [f"bumpdemo: warning: {npot}: 20x12 is not a power "
                                        "of two; resampled to 32x16"]


def test_12_argument_spelling(capsys, tmp_path):
    code, _, err = main(capsys, "shot", "--light", "-inf,0,0", "--out", "o.png")
    assert_one_line(code, err, "finite")
    for size in ("512 x 512", "1_000x512", "\uff15\uff11\uff12x512", " 64x64", "64x64\n"):
        code, _, err = main(capsys, "shot", "--size", size, "--out", "o.png")
        assert_one_line(code, err, "512x512")
    loop = tmp_path / "loop.png"
    loop.symlink_to("loop2.png")
    (tmp_path / "loop2.png").symlink_to("loop.png")
    code, _, err = main(capsys, "normalmap", str(loop), str(tmp_path / "o.png"))
    assert_one_line(code, err, "symlink loop")
    code, _, err = main(capsys, "shot", "--heightfield", str(loop), "--out", "o.png")
    assert_one_line(code, err, "symlink loop")


def test_12_trailing_slash_outputs(capsys, tmp_path, noise_png):
    existing = tmp_path / "existing.png"
    existing.write_bytes(b"keep")
    for out in (f"{existing}/", f"{tmp_path / 'new'}/"):
        code, _, err = main(capsys, "normalmap", str(noise_png), out)
        assert_one_line(code, err, "folder")
    assert existing.read_bytes() == b"keep" and not (tmp_path / "new").exists()


def test_12_dev_stdin_from_a_pipe_is_read_once(tmp_path, noise_png):
    for name in ("/dev/stdin", "-"):
        proc = run("normalmap", name, str(tmp_path / "o.png"), input=noise_png.read_bytes())
        assert proc.returncode == 0, proc.stderr
        assert Image.open(tmp_path / "o.png").size == (16, 16)


def test_12_osmesa_error_names_the_real_failure(monkeypatch):
    import ctypes
    import ctypes.util

    from bumpdemo.errors import BackendUnavailable
    from bumpdemo.gl import context

    def cdll(name, *a, **k):
        raise OSError(f"{name}: undefined symbol: glapi_broken")

    monkeypatch.setattr(ctypes.util, "find_library", lambda name: "libOSMesa.so.8")
    monkeypatch.setattr(ctypes, "CDLL", cdll)
    with pytest.raises(BackendUnavailable) as info:
        context.create_headless_context("osmesa")
    assert "undefined symbol: glapi_broken" in str(info.value)
    assert "so.6" not in str(info.value)


def test_12_a_sheet_bumpdemo_cannot_read_back_is_refused_first(capsys, tmp_path):
    code, _, err = main(capsys, "shot", "--technique", "all", "--size", "8192x8192",
                        "--out", str(tmp_path / "s.png"))
    assert_one_line(code, err, "pixel limit")
    assert list(tmp_path.iterdir()) == []


# --------------------------------------------------- 3, 4: the viewer's pure parts
def test_3_the_canvas_is_clamped_to_the_gl_limit():
    from bumpdemo.viewer.app import canvas_size

    assert canvas_size((800, 600), 8192) == (800, 600)
    assert canvas_size((17000, 64), 16384) == (16384, 62)
    assert canvas_size((100, 40000), 8192) == (20, 8192)
    assert canvas_size((40000, 1), 8192) == (8192, 1)


def test_4_the_light_never_leaves_the_scene_range():
    from bumpdemo.scene import MAX_MAGNITUDE, Scene
    from bumpdemo.viewer.controls import (
        MOUSE_BUTTON_RIGHT,
        ViewState,
        advance,
        drag,
    )

    state = ViewState(scene=Scene(light=(1e30, 1e30, 1e30)), technique="dot3",
                      techniques=("dot3",), heightfields=("bricks",), animate=True)
    for step in range(200):  # animation and right-drags, as a user would
        state = advance(state, 0.1)
        state = drag(state, MOUSE_BUTTON_RIGHT, 37.0, -23.0 if step % 2 else 41.0)
        assert max(abs(x) for x in state.scene.light) <= MAX_MAGNITUDE
    assert np.linalg.norm(state.scene.light) > 1e29  # still (nearly) at infinity


# ------------------------------------------------ attacks on the promises themselves
def test_a_newline_in_a_name_keeps_the_error_one_line(capsys, tmp_path, noise_png):
    code, _, err = main(capsys, "normalmap", str(noise_png), str(tmp_path / "no\ndir" / "o.png"))
    assert_one_line(code, err, "no\\ndir")
    code, _, err = main(capsys, "shot", "--heightfield", "bad\nname.png", "--out", "o.png")
    assert_one_line(code, err, "bad\\nname")


@pytest.mark.skipif(not IS_ROOT, reason="planting another user's symlink needs root")
def test_a_foreign_symlink_in_a_shared_folder_is_followed_like_any(capsys, tmp_path, noise_png):
    """Until issue 31 this link was refused (a copy of the kernel's protected_symlinks
    rule); that promise is retired: an output's symlink is followed wherever it points,
    whoever owns it, and the file it points to keeps its mode and owner."""
    shared = tmp_path / "tmp"
    shared.mkdir()
    shared.chmod(0o1777)  # like /tmp
    victim = tmp_path / "target.png"
    victim.write_bytes(b"old")
    os.chown(victim, 4343, 4343)
    victim.chmod(0o640)
    planted = shared / "o.png"
    planted.symlink_to(victim)
    os.lchown(planted, 4242, 4242)  # another user's link
    assert main(capsys, "normalmap", str(noise_png), str(planted))[0] == 0
    st = victim.stat()
    assert Image.open(victim).size == (16, 16) and planted.is_symlink()
    assert (st.st_uid, stat.S_IMODE(st.st_mode)) == (4343, 0o640)


@pytest.mark.skipif(not IS_ROOT, reason="only root can replace another user's file")
def test_1_a_replaced_file_keeps_its_owner_and_mode(capsys, tmp_path, noise_png):
    out = tmp_path / "theirs.png"
    out.write_bytes(b"old")
    os.chown(out, 4242, 4343)
    out.chmod(0o604)
    assert main(capsys, "normalmap", str(noise_png), str(out))[0] == 0
    st = out.stat()
    assert (st.st_uid, st.st_gid, stat.S_IMODE(st.st_mode)) == (4242, 4343, 0o604)


# ------------------------------------------------------- the report's plot helpers
def _live_in_group(pgid: int) -> bool:
    """Whether a process of group ``pgid`` still runs. A zombie does not count: an
    orphaned helper that has exited waits for the machine's init to reap it, which
    some containers' init never does."""
    proc = Path("/proc")
    if not (proc / "self" / "stat").exists():  # no procfs: any member, zombies too
        try:
            os.killpg(pgid, 0)
        except ProcessLookupError:
            return False
        return True
    for stat_file in proc.glob("[0-9]*/stat"):
        try:
            fields = stat_file.read_text().rsplit(")", 1)[1].split()
        except (OSError, IndexError):
            continue  # gone meanwhile
        if int(fields[2]) == pgid and fields[0] != "Z":  # fields: state, ppid, pgrp, ...
            return True
    return False


def test_ctrl_c_or_a_kill_of_the_report_leaves_no_process(tmp_path):
    """Ctrl-C after the report's first line (SIGINT to the whole process group, as a
    terminal sends it) is one line, status 130, no traceback; after it or a SIGKILL of
    the report alone no process of the group is left (the plots are drawn in-process
    since issue 31, so there is no plot helper to outlive it)."""

    for sig, whole_group in ((signal.SIGINT, True), (signal.SIGKILL, False)):
        proc = subprocess.Popen([sys.executable, "-m", "bumpdemo", "report", "--quick",
                                 "--out", str(tmp_path / f"r{int(sig)}")],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                start_new_session=True, cwd=ROOT)
        try:
            while not proc.stderr.readline().startswith("bumpdemo report: "):
                assert proc.poll() is None, proc.stderr.read()
            (os.killpg if whole_group else os.kill)(proc.pid, sig)
            _, err = proc.communicate(timeout=30)
            deadline = time.monotonic() + 10
            while _live_in_group(proc.pid):  # any child (same group) is gone too
                assert time.monotonic() < deadline, "a process outlived the report"
                time.sleep(0.02)
        finally:
            if proc.poll() is None:
                os.killpg(proc.pid, signal.SIGKILL)
        if sig == signal.SIGINT:
            assert proc.returncode == 130, err
            assert "Traceback" not in err and err.strip().splitlines()[-1] == \
                "bumpdemo: interrupted", err
        assert not (tmp_path / f"r{int(sig)}").exists()
