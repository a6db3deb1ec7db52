"""The disk cache of slow maps (bumpdemo.files.cache) and the memo (bumpdemo.maps.cached).

Promises: a picture from cached maps is byte-identical to one from fresh maps; a
damaged entry is rebuilt, never trusted; a cache that cannot be used (read-only, a
file in its place, a full disk, two writers at once) changes nothing but the time —
same picture, no traceback, nothing on stderr; ``--no-cache`` and ``BUMPDEMO_CACHE=off``
neither read nor write; only maps slower than MIN_DISK_SECONDS are written, never
shader text; the tests never touch the user's real cache.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from bumpdemo.cli import main as cli_main
from bumpdemo.files import cache
from bumpdemo.maps import cached
from bumpdemo.maps.cubemap import normalization_cubemap
from bumpdemo.maps.emboss import emboss_mip_chains
from bumpdemo.maps.heightfield import load_color_texture, load_heightfield
from bumpdemo.maps.mipmaps import normal_map_mip_chain
from bumpdemo.maps.normalmap import normal_map_rgba
from bumpdemo.scene import Scene
from bumpdemo.techniques import TECHNIQUES
from tests.helpers import run_bumpdemo

ROOT = Path(__file__).resolve().parents[1]
IS_ROOT = hasattr(os, "geteuid") and os.geteuid() == 0


@pytest.fixture(autouse=True)
def every_map_stored(monkeypatch) -> Iterator[None]:
    """Every map is stored whatever its build time (so that the store's promises are
    tested on small, fast maps), with an empty memo before and after each test."""
    monkeypatch.setattr(cached, "MIN_DISK_SECONDS", 0.0)
    cached.forget()
    yield
    cached.forget()


@pytest.fixture
def folder(tmp_path, monkeypatch) -> Path:
    """A cache of its own for one test, turned on."""
    where = tmp_path / "cache"
    monkeypatch.setenv("BUMPDEMO_CACHE_DIR", str(where))
    monkeypatch.delenv("BUMPDEMO_CACHE", raising=False)
    monkeypatch.setattr(cache, "_disabled", False)
    return where


def entries(where: Path) -> list[Path]:
    return sorted(where.glob("*.npc")) if where.is_dir() else []


def test_the_tests_do_not_use_the_real_cache():
    real = Path.home() / ".cache" / "bumpdemo"
    assert cache.cache_folder() != real
    assert "bumpdemo-test-cache-" in os.environ["BUMPDEMO_CACHE_DIR"]
    code = "from bumpdemo.files.cache import cache_folder; print(cache_folder())"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.strip()
    assert out == os.environ["BUMPDEMO_CACHE_DIR"]  # subprocesses inherit it


def test_cache_folder_follows_the_platform_rules(monkeypatch, tmp_path):
    monkeypatch.delenv("BUMPDEMO_CACHE_DIR")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    assert cache.cache_folder() == tmp_path / "bumpdemo"
    monkeypatch.setenv("XDG_CACHE_HOME", "relative/path")  # ignored, as the spec says
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    if sys.platform.startswith("linux"):
        assert cache.cache_folder() == tmp_path / "home" / ".cache" / "bumpdemo"


def test_every_cached_map_equals_the_fresh_one_cold_and_warm(folder):
    height = load_heightfield("rivets")
    fresh = {
        "height": [height],
        "color": [load_color_texture(
            ROOT / "assets" / "rivets_color.png")],
        "normal": normal_map_mip_chain(normal_map_rgba(height, 4.0), "signed"),
        "cube": [normalization_cubemap(32)],
        "emboss": [*sum(emboss_mip_chains(height), [])],
    }

    def through_cache() -> dict[str, list[np.ndarray]]:
        return {"height": [cached.heightfield_of("rivets")],
                "color": [cached.color_texture_of(ROOT / "assets" / "rivets_color.png")],
                "normal": cached.normal_map_chain("rivets", None, 4.0, "signed"),
                "cube": [cached.cube_map_faces(32)],
                "emboss": [*sum(cached.emboss_chains("rivets", None), [])]}

    for run in ("cold", "warm", "memo"):
        if run != "memo":
            cached.forget()  # a new process: "warm" reads every map back from disk
        got = through_cache()
        for name, arrays in fresh.items():
            assert len(got[name]) == len(arrays), (run, name)
            for a, b in zip(got[name], arrays, strict=True):
                assert a.dtype == b.dtype and a.shape == b.shape, (run, name)
                assert a.tobytes() == b.tobytes(), (run, name)
                assert not a.flags.writeable, (run, name)  # shared: read-only
        assert len(entries(folder)) == 5, run


def test_a_fast_map_is_not_written_and_a_slow_one_is(folder, monkeypatch):
    monkeypatch.setattr(cached, "MIN_DISK_SECONDS", 3600.0)
    cached.cube_map_faces(16)
    assert entries(folder) == []
    cached.forget()
    monkeypatch.setattr(cached, "MIN_DISK_SECONDS", 0.0)
    cached.cube_map_faces(16)
    assert len(entries(folder)) == 1


def test_the_memo_builds_each_value_once_and_keeps_it(folder, monkeypatch):
    builds = []
    real = cached.cubemap.normalization_cubemap
    monkeypatch.setattr(cached.cubemap, "normalization_cubemap",
                        lambda size: builds.append(size) or real(size))
    monkeypatch.setenv("BUMPDEMO_CACHE", "off")
    first = cached.cube_map_faces(8)
    assert cached.cube_map_faces(8) is first and builds == [8]
    cached.cube_map_faces(4)
    assert builds == [8, 4]
    monkeypatch.setattr(cached, "MAX_MEMORY", first.nbytes)  # room for one of them
    cached.cube_map_faces(2)
    assert cached.cube_map_faces(8) is not first and builds == [8, 4, 2, 8]


def render_pictures() -> list[bytes]:
    from bumpdemo import Renderer

    cached.forget()  # as in a new process: maps from the disk cache or built
    with Renderer() as r:  # a fresh context: nothing kept from an earlier render
        return [r.render(Scene(heightfield=h), t, (48, 40)).tobytes()
                for h in ("rivets", "stone") for t in TECHNIQUES]


def test_pictures_from_cached_maps_are_bit_identical(folder, renderer, monkeypatch):
    monkeypatch.setenv("BUMPDEMO_CACHE", "off")
    uncached = render_pictures()
    assert entries(folder) == []  # off: nothing written
    monkeypatch.delenv("BUMPDEMO_CACHE")
    cold = render_pictures()
    assert entries(folder)
    warm = render_pictures()
    assert uncached == cold == warm


def shot(tmp_path: Path, name: str, *extra: str, env: dict[str, str] | None = None
         ) -> subprocess.CompletedProcess:
    """A 40×32 dot3 shot, in-process (tests.helpers.run_bumpdemo) after emptying the memo:
    nothing of an earlier shot is kept in memory, the cache is on disk only; ``env``
    for this shot."""
    out = tmp_path / name
    cached.forget()
    return run_bumpdemo("shot", "--technique", "dot3", "--size", "40x32", "--out", str(out),
                        *extra, env=env)


def pixels(path: Path) -> bytes:
    with Image.open(path) as im:
        return im.tobytes()


@pytest.fixture(scope="module")
def reference_shot(tmp_path_factory, renderer) -> bytes:
    """The pixels of the shot made without the cache (once for the module: the same
    shot every test compares with)."""
    where = tmp_path_factory.mktemp("reference")
    proc = shot(where, "ref.png", "--no-cache")
    assert proc.returncode == 0 and proc.stderr == "", proc.stderr
    return pixels(where / "ref.png")


def assert_clean_shot(tmp_path: Path, name: str, expected: bytes, **kw: object) -> None:
    proc = shot(tmp_path, name, **kw)  # type: ignore[arg-type]
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr == "", proc.stderr  # silent: no traceback, no warning
    assert pixels(tmp_path / name) == expected


def test_no_cache_option_and_environment_neither_read_nor_write(tmp_path, folder,
                                                                 reference_shot):
    proc = shot(tmp_path, "no.png", "--no-cache")
    assert proc.returncode == 0 and proc.stderr == "", proc.stderr
    assert pixels(tmp_path / "no.png") == reference_shot
    assert entries(folder) == []  # --no-cache: nothing written
    assert_clean_shot(tmp_path, "off.png", reference_shot, env={"BUMPDEMO_CACHE": "off"})
    assert entries(folder) == []
    assert_clean_shot(tmp_path, "on.png", reference_shot)
    assert entries(folder)


@pytest.mark.parametrize("damage", ["truncated", "bit-flipped", "empty", "garbage",
                                    "wrong-shape", "wrong-key", "fifo", "folder"])
def test_a_damaged_entry_is_rebuilt_never_trusted(tmp_path, folder, reference_shot, damage):
    assert_clean_shot(tmp_path, "first.png", reference_shot)
    files = entries(folder)
    assert files
    for path in files:
        data = path.read_bytes()
        if damage == "truncated":
            path.write_bytes(data[: len(data) // 2])
        elif damage == "bit-flipped":
            flipped = bytearray(data)
            flipped[-7] ^= 0x10
            path.write_bytes(bytes(flipped))
        elif damage == "empty":
            path.write_bytes(b"")
        elif damage == "garbage":
            path.write_bytes(os.urandom(len(data)))
        elif damage in ("wrong-shape", "wrong-key"):  # well-formed, checksum right
            key = "another key" if damage == "wrong-key" else None
            header_key = key or _entry_key(data)
            path.write_bytes(cache.encode_entry(header_key, [np.zeros((3, 5), np.uint8)]
                                                if damage == "wrong-shape" else
                                                [np.zeros((2, 2), np.float32)]))
        elif damage == "fifo":
            path.unlink()
            os.mkfifo(path)
        elif damage == "folder":
            path.unlink()
            path.mkdir()
    assert_clean_shot(tmp_path, "again.png", reference_shot)
    if damage not in ("fifo", "folder"):  # those cannot be replaced by a file: skipped
        assert_clean_shot(tmp_path, "rebuilt.png", reference_shot)
        assert all(cache.decode_entry(p.read_bytes(), _entry_key(p.read_bytes()))
                   is not None for p in entries(folder))


def _entry_key(data: bytes) -> str:
    start = len(cache.MAGIC) + 4
    length = int.from_bytes(data[len(cache.MAGIC):start], "little")
    return json.loads(data[start:start + length])["key"]


def test_decode_refuses_what_it_cannot_check():
    good = cache.encode_entry("k", [np.arange(6, dtype=np.float32).reshape(2, 3)])
    assert cache.decode_entry(good, "k")[0].tolist() == [[0, 1, 2], [3, 4, 5]]
    assert cache.decode_entry(good, "other") is None
    assert cache.decode_entry(good + b"x", "k") is None
    assert cache.decode_entry(good[:-1], "k") is None
    pickled = good.replace(b'"<f4"', b'"|O8"')
    assert cache.decode_entry(pickled, "k") is None


def test_cache_folder_is_a_regular_file(tmp_path, folder, reference_shot):
    folder.write_bytes(b"not a folder")
    assert_clean_shot(tmp_path, "x.png", reference_shot)
    assert folder.read_bytes() == b"not a folder"
    code = cli_main(["cache", "info"])
    assert code == 0


def test_cache_folder_under_a_regular_file(tmp_path, monkeypatch, reference_shot):
    (tmp_path / "file").write_bytes(b"x")
    monkeypatch.setenv("BUMPDEMO_CACHE_DIR", str(tmp_path / "file" / "cache"))
    assert_clean_shot(tmp_path, "x.png", reference_shot)


def test_read_only_cache_folder(tmp_path, folder, reference_shot):
    if IS_ROOT:
        mnt = tmp_path / "ro"
        small_tmpfs(mnt, "1m")
        try:
            subprocess.run(["mount", "-o", "remount,ro", str(mnt)], check=True)
            with pytest.MonkeyPatch.context() as mp:
                mp.setenv("BUMPDEMO_CACHE_DIR", str(mnt / "cache"))
                assert_clean_shot(tmp_path, "x.png", reference_shot,
                                  env={"BUMPDEMO_CACHE_DIR": str(mnt / "cache")})
        finally:
            subprocess.run(["umount", str(mnt)], check=False)
    else:
        folder.mkdir()
        folder.chmod(0o500)
        try:
            assert_clean_shot(tmp_path, "x.png", reference_shot)
            assert entries(folder) == []
        finally:
            folder.chmod(0o700)


def small_tmpfs(mnt: Path, size: str) -> None:
    """Mount a tmpfs of ``size`` on ``mnt`` (root), or skip (as tests/test_hostile.py)."""
    mnt.mkdir()
    if not IS_ROOT or subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs",
                                      str(mnt)], capture_output=True).returncode != 0:
        pytest.skip("cannot mount a tmpfs here")


def test_full_disk(tmp_path, reference_shot):
    mnt = tmp_path / "full"
    small_tmpfs(mnt, "32k")  # a 256 KB height field's entry cannot fit
    try:
        assert_clean_shot(tmp_path, "x.png", reference_shot,
                          env={"BUMPDEMO_CACHE_DIR": str(mnt / "cache")})
        assert not [p for p in (mnt / "cache").iterdir() if p.suffix != ".npc"]  # no temps
    finally:
        subprocess.run(["umount", str(mnt)], check=False)


def test_two_processes_writing_the_same_keys_at_once(tmp_path, folder, reference_shot):
    every_map = ("import bumpdemo.maps.cached as c; c.MIN_DISK_SECONDS = 0.0; "
                 "from bumpdemo.cli import main; raise SystemExit(main(["
                 "'shot', '--technique', 'dot3', '--size', '40x32', '--out', {!r}]))")
    procs = [subprocess.Popen(
        [sys.executable, "-c", every_map.format(str(tmp_path / f"p{i}.png"))],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True) for i in range(3)]
    for i, p in enumerate(procs):
        _, err = p.communicate(timeout=120)
        assert p.returncode == 0 and err == "", err
        assert pixels(tmp_path / f"p{i}.png") == reference_shot
    names = sorted(p.name for p in folder.iterdir())
    assert names and all(n.endswith(".npc") for n in names)  # no temporaries left
    assert_clean_shot(tmp_path, "after.png", reference_shot)


def test_size_cap_evicts_least_recently_used(folder):
    folder.mkdir()
    paths = []
    for i in range(4):
        cache.store(f"k{i}", [np.full(1000, i, np.uint8)])
        path = folder / (cache.key_digest(f"k{i}") + cache.SUFFIX)
        os.utime(path, ns=(i * 10**9, i * 10**9))
        paths.append(path)
    assert cache.load("k0") is not None  # used now: the most recent
    size = paths[0].stat().st_size
    cache.evict(folder, 2 * size)
    assert sorted(p.exists() for p in paths) == [False, False, True, True]
    assert paths[0].exists() and paths[3].exists()


def test_cache_info_and_clear(folder, capsys):
    cache.store("k", [np.zeros(10, np.uint8)])
    assert cli_main(["cache", "info"]) == 0
    out = capsys.readouterr().out
    assert str(folder) in out and "entries: 1" in out and "state:   on" in out
    assert cli_main(["cache", "clear"]) == 0
    assert "removed 1 cache entry" in capsys.readouterr().out
    assert entries(folder) == []
    assert cli_main(["cache", "clear"]) == 0  # clearing an empty (or absent) cache is fine
    with pytest.raises(SystemExit) as exc:  # an action is required: a usage error
        cli_main(["cache"])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "error" in err


def test_resampled_image_is_not_stored_and_warns_in_every_process(folder, tmp_path):
    Image.fromarray(np.full((24, 40), 90, np.uint8)).save(tmp_path / "h.png")
    for _ in range(2):
        cached.forget()  # a new process
        with pytest.warns(UserWarning, match="resampl"):
            h = cached.heightfield_of(tmp_path / "h.png")
        assert h.shape == (32, 64)
    assert entries(folder) == []


def test_a_changed_file_is_a_new_key(folder, tmp_path):
    path = tmp_path / "h.png"
    Image.fromarray(np.full((8, 8), 10, np.uint8)).save(path)
    assert cached.heightfield_of(path).max() == pytest.approx(10 / 255)
    Image.fromarray(np.full((8, 8), 200, np.uint8)).save(path)
    assert cached.heightfield_of(path).max() == pytest.approx(200 / 255)


def test_dot3_passes_are_compiled_in_process_once_and_never_stored(folder, tmp_path):
    """dot3's pass recipes (GLSL and draw state) are compiled once per settings and
    process, equal to freshly compiled ones, and the disk never holds them: a dot3 shot
    whose every map is on disk writes nothing more."""
    from bumpdemo.techniques.dot3 import recipes

    settings = [(profile, specular, cube, precision, 8 if specular else None)
                for profile in ("geforce3", "geforce256") for specular in (True, False)
                for cube in (True, False) for precision in ("float", "geforce")][::3]
    for s in settings:
        first = recipes.pass_recipes(*s)
        assert first == recipes.compile_recipes(*s)
        assert recipes.pass_recipes(*s) is first
    assert entries(folder) == []
    assert shot(tmp_path, "a.png").returncode == 0
    stored = entries(folder)
    assert stored and shot(tmp_path, "b.png", "--set", "specular=false").returncode == 0
    assert entries(folder) == stored  # the same maps: no recipe entry
