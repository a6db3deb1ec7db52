"""Hostile round three (issue 32), the environment: Mesa's shader cache and the home.

Each reproducer of the issue's kinds A (a full disk under ``XDG_CACHE_HOME``) and E
(Mesa's messages, ``cache info`` on a place that stores nothing, a missing ``$HOME``)
is a test that failed before the fix, followed by one variant the issue did not list.
Mesa reads its settings when a context starts, so those cases run as processes; the
full disks are 64 KiB tmpfs mounts (skipped where mounting is not allowed).

| kind | what is tried                                            | promise               |
|------|----------------------------------------------------------|-----------------------|
| A    | a full tmpfs as XDG_CACHE_HOME / MESA_SHADER_CACHE_DIR   | a picture, no SIGBUS  |
|      | (Mesa then uses a private temporary folder, or none)     |                       |
| E    | XDG_CACHE_HOME a file, /proc, a FIFO                     | nothing on stderr     |
| E    | cache folder: 300-byte name, full disk, path > PATH_MAX  | info says why not     |
| E    | HOME missing (also under XDG_CACHE_HOME)                 | nothing created       |
"""

from __future__ import annotations

import os
import stat
import subprocess
import sys
import tempfile
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

from bumpdemo.files import cache
from tests.helpers import ROOT, run_bumpdemo


def _mesa_env(**changes: str | None) -> dict[str, str]:
    """This environment with Mesa left to its own lookup (the suite's conftest points
    MESA_SHADER_CACHE_DIR at the user's cache), then ``changes`` (None removes)."""
    env = {k: v for k, v in os.environ.items()
           if k not in ("MESA_SHADER_CACHE_DIR", "MESA_GLSL_CACHE_DIR",
                        "MESA_SHADER_CACHE_DISABLE", "MESA_GLSL_CACHE_DISABLE")}
    env["PYTHONPATH"] = str(ROOT)
    for name, value in changes.items():
        if value is None:
            env.pop(name, None)
        else:
            env[name] = value
    return env


def _shot(out: Path, env: dict[str, str], *extra: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "bumpdemo", "shot", "-t", "textured",
                           "--size", "64x64", "-o", str(out), *extra],
                          env=env, cwd=out.parent, capture_output=True, text=True, timeout=120,
                          stdin=subprocess.DEVNULL)


def _assert_clean_picture(proc: subprocess.CompletedProcess, out: Path) -> None:
    assert proc.returncode == 0, (proc.returncode, proc.stderr[-500:])
    assert proc.stderr == ""
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.fixture
def full_disk(tmp_path: Path) -> Iterator[Path]:
    """A 64 KiB tmpfs, filled to the last byte (skips where mounting is not allowed)."""
    where = tmp_path / "full"
    where.mkdir()
    try:
        mounted = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64k", "tmpfs",
                                  str(where)], capture_output=True, timeout=20)
    except (OSError, subprocess.TimeoutExpired):
        pytest.skip("mount cannot be run here")
    if mounted.returncode != 0:
        pytest.skip(f"a tmpfs cannot be mounted here: {mounted.stderr.decode().strip()}")
    try:
        fd = os.open(where / "fill", os.O_WRONLY | os.O_CREAT, 0o600)
        try:
            while os.write(fd, b"\0" * 4096):
                pass
        except OSError:
            pass
        finally:
            os.close(fd)
        assert os.statvfs(where).f_bavail == 0
        yield where
    finally:
        subprocess.run(["umount", "-l", str(where)], capture_output=True, timeout=20)


# A: a full disk where Mesa keeps its shader cache ----------------------------------

def test_a_full_xdg_cache_home_gives_a_picture_not_sigbus(full_disk, tmp_path):
    """Issue: SIGBUS (exit 135) whatever BUMPDEMO_CACHE_DIR says; Mesa maps its index
    file there, sparse."""
    out = tmp_path / "o.png"
    proc = _shot(out, _mesa_env(XDG_CACHE_HOME=str(full_disk),
                                BUMPDEMO_CACHE_DIR=str(tmp_path / "c")))
    _assert_clean_picture(proc, out)


def test_a_variant_full_mesa_shader_cache_dir_with_osmesa(full_disk, tmp_path):
    """Not listed: Mesa's own variable on the full disk, the other backend."""
    out = tmp_path / "o.png"
    proc = _shot(out, _mesa_env(MESA_SHADER_CACHE_DIR=str(full_disk),
                                BUMPDEMO_BACKEND="osmesa"), "--no-cache")
    _assert_clean_picture(proc, out)


@pytest.fixture
def mesa_lookup(tmp_path, monkeypatch) -> Path:
    """Mesa's variables cleared for an in-process check (set, then removed, so that
    monkeypatch restores what the check sets), a temporary folder of the test's own."""
    for name in ("MESA_SHADER_CACHE_DIR", "MESA_GLSL_CACHE_DIR",
                 "MESA_SHADER_CACHE_DISABLE", "MESA_GLSL_CACHE_DISABLE"):
        monkeypatch.setenv(name, "")
        monkeypatch.delenv(name)
    temp = tmp_path / "tmp"
    temp.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(temp))
    return temp


def test_a_full_disk_found_by_its_free_space(tmp_path, monkeypatch, mesa_lookup):
    """Without a mount: a place whose file system reports no free block is not used (nor
    is a full temporary folder: Mesa's cache is off); with room, it is left as it is."""
    from bumpdemo.gl import mesa_cache

    real = os.statvfs
    free = {"blocks": 0}

    def statvfs(path):  # noqa: ANN001, ANN202
        st = real(path)
        return os.statvfs_result((st.f_bsize, st.f_frsize, st.f_blocks, free["blocks"],
                                  free["blocks"], st.f_files, st.f_ffree, st.f_favail,
                                  st.f_flag, st.f_namemax))

    monkeypatch.setattr(os, "statvfs", statvfs)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    assert "free" in mesa_cache.use_usable_shader_cache()
    assert os.environ["MESA_SHADER_CACHE_DISABLE"] == "true"
    assert "MESA_SHADER_CACHE_DIR" not in os.environ
    assert sorted(p.name for p in tmp_path.iterdir()) == ["tmp"]  # nothing created
    assert list(mesa_lookup.iterdir()) == []
    monkeypatch.delenv("MESA_SHADER_CACHE_DISABLE")
    free["blocks"] = 2**40 // real(tmp_path).f_frsize
    assert mesa_cache.use_usable_shader_cache() is None
    assert "MESA_SHADER_CACHE_DISABLE" not in os.environ
    assert "MESA_SHADER_CACHE_DIR" not in os.environ


def test_a_unusable_place_moves_mesa_to_a_private_temporary_folder(tmp_path, monkeypatch,
                                                                   mesa_lookup):
    """Where the place cannot work, Mesa keeps a cache (off, `shot -t all` takes 1.2 s
    more) in a folder made here, 0700; one that is a link is not used."""
    from bumpdemo.gl import mesa_cache

    (tmp_path / "afile").write_text("x")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "afile"))
    assert "not a folder" in mesa_cache.use_usable_shader_cache()
    private = Path(os.environ["MESA_SHADER_CACHE_DIR"])
    assert private.parent == mesa_lookup and private.is_dir() and not private.is_symlink()
    assert stat.S_IMODE(private.stat().st_mode) == 0o700
    assert "MESA_SHADER_CACHE_DISABLE" not in os.environ
    private.rmdir()
    (tmp_path / "theirs").mkdir()
    private.symlink_to(tmp_path / "theirs")
    monkeypatch.delenv("MESA_SHADER_CACHE_DIR")
    assert mesa_cache.use_usable_shader_cache()
    assert os.environ["MESA_SHADER_CACHE_DISABLE"] == "true"
    assert "MESA_SHADER_CACHE_DIR" not in os.environ


# E: Mesa's messages on stderr ------------------------------------------------------

def _file(folder: Path) -> Path:
    (folder / "afile").write_text("x")
    return folder / "afile"


def _fifo(folder: Path) -> Path:
    os.mkfifo(folder / "fifo")
    return folder / "fifo"


@pytest.mark.parametrize("place", [
    pytest.param(_file, id="a-file"),
    pytest.param(lambda t: Path("/proc"), id="read-only-proc"),
    pytest.param(_fifo, id="variant-fifo"),
])
def test_e_no_mesa_message_when_xdg_cache_home_cannot_hold_its_cache(place, tmp_path):
    """Issue: "Cannot use …/afile for shader cache (not a directory)---disabling." and
    "Failed to create …mesa_shader_cache…" (a read-only one) on stderr; not listed: a
    FIFO."""
    if not Path("/proc").is_dir():
        pytest.skip("no /proc")
    out = tmp_path / "o.png"
    proc = _shot(out, _mesa_env(XDG_CACHE_HOME=str(place(tmp_path)),
                                BUMPDEMO_CACHE_DIR=str(tmp_path / "c")))
    _assert_clean_picture(proc, out)


# E: cache info on a place that can store nothing -----------------------------------

def _info(folder: Path) -> str:
    proc = run_bumpdemo("cache", "info", env={"BUMPDEMO_CACHE_DIR": str(folder),
                                               "BUMPDEMO_CACHE": None})
    assert proc.returncode == 0 and proc.stderr == ""
    return proc.stdout.splitlines()[-1]


def test_e_cache_info_names_a_folder_name_too_long(tmp_path):
    """Issue: "state: on" with 0 entries for a 300-byte folder name."""
    state = _info(tmp_path / ("a" * 300))
    assert state.startswith("state:   on, but nothing can be stored (")
    assert "300 bytes" in state and "255" in state


def test_e_cache_info_names_a_full_disk(full_disk):
    """Issue: "state: on" on a full disk."""
    state = _info(full_disk / "c")
    assert "nothing can be stored" in state and "free" in state


def test_e_variant_cache_info_names_a_path_too_long(tmp_path):
    """Not listed: every name short, the whole path longer than the system allows."""
    state = _info(tmp_path.joinpath(*["b" * 200] * 25))
    assert "nothing can be stored" in state and "path is" in state


# E: a missing home is never created ------------------------------------------------

@pytest.fixture
def missing_home(tmp_path, monkeypatch) -> Path:
    home = tmp_path / "nonexistent"
    monkeypatch.setenv("HOME", str(home))
    for name in ("BUMPDEMO_CACHE_DIR", "XDG_CACHE_HOME", "BUMPDEMO_CACHE"):
        monkeypatch.delenv(name, raising=False)
    monkeypatch.setattr(cache, "_disabled", False)
    return home


def test_e_missing_home_is_not_created(missing_home):
    """Issue: HOME=/nonexistent made /nonexistent (as root)."""
    cache.store("k", [np.zeros(10, np.uint8)])
    assert not missing_home.exists()
    assert cache.load("k") is None
    assert "home folder" in cache.info().state and "does not exist" in cache.info().state


def test_e_variant_no_cache_folder_inside_a_missing_home(missing_home, monkeypatch):
    """Not listed: XDG_CACHE_HOME inside the missing home."""
    monkeypatch.setenv("XDG_CACHE_HOME", str(missing_home / ".cache"))
    cache.store("k", [np.zeros(10, np.uint8)])
    assert not missing_home.exists()
    assert "nothing can be stored" in cache.info().state


def test_e_shot_with_a_missing_home_creates_nothing(tmp_path):
    """Guard (held before too: Mesa 22 takes the home from the password database): a
    whole shot, Mesa's cache included, creates nothing of a missing $HOME."""
    home = tmp_path / "nonexistent"
    out = tmp_path / "o.png"
    proc = _shot(out, _mesa_env(HOME=str(home), XDG_CACHE_HOME=None,
                                BUMPDEMO_CACHE_DIR=None))
    _assert_clean_picture(proc, out)
    assert not home.exists()
