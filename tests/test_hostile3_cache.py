"""Issue 32, forged disk-cache entries: each rewritten under its real key with a right
checksum. Promise: an entry is used only if it is what its builder makes (dtype, every
level's shape from the source, value range; maps/expected.py), else it is rebuilt and
replaced, silently; a header is refused before json could recurse on it; no entry holds
shader text (dot3's passes are in-memory only since issue 31).
"""

from __future__ import annotations

import json
import time
import warnings
from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from bumpdemo.files import cache
from bumpdemo.maps import cached
from tests.helpers import run_bumpdemo

Arrays = list[np.ndarray]


@pytest.fixture(autouse=True)
def folder(tmp_path, monkeypatch) -> Iterator[Path]:
    """A cache of its own, on, storing every map whatever its build time, memo empty."""
    where = tmp_path / "cache"
    monkeypatch.setenv("BUMPDEMO_CACHE_DIR", str(where))
    monkeypatch.delenv("BUMPDEMO_CACHE", raising=False)
    monkeypatch.setattr(cache, "_disabled", False)
    monkeypatch.setattr(cached, "MIN_DISK_SECONDS", 0.0)
    cached.forget()
    yield where
    cached.forget()


def entry_key(data: bytes) -> str:
    start = len(cache.MAGIC) + 4
    length = int.from_bytes(data[len(cache.MAGIC):start], "little")
    return json.loads(data[start:start + length])["key"]


def entry_of(where: Path, name: str) -> Path:
    """The one entry of map ``name`` (the key's second word)."""
    found = [p for p in where.glob("*.npc") if entry_key(p.read_bytes()).split(" ")[1] == name]
    assert len(found) == 1, (name, found)
    return found[0]


def forge(path: Path, arrays: Arrays) -> None:
    """Rewrite the entry with other arrays under its real key, checksum right."""
    path.write_bytes(cache.encode_entry(entry_key(path.read_bytes()), arrays))


def same(a: Arrays, b: Arrays) -> bool:
    return len(a) == len(b) and all(x.dtype == y.dtype and x.shape == y.shape and
                                    x.tobytes() == y.tobytes() for x, y in zip(a, b, strict=True))


def stored(path: Path) -> Arrays | None:
    data = path.read_bytes()
    return cache.decode_entry(data, entry_key(data))


MAPS: dict[str, Callable[[object], Arrays]] = {
    "height": lambda s: [cached.heightfield_of(s)],
    "color": lambda s: [cached.color_texture_of(s)],
    "normal-chain": lambda s: cached.normal_map_chain(s, None, 4.0, "signed"),
    "float-normal-chain": lambda s: cached.float_normal_chain(s, None, 4.0),
    "emboss": lambda s: [*sum(cached.emboss_chains(s, None), [])],
    "cube": lambda s: [cached.cube_map_faces(16)],
}


def assert_rebuilt(folder: Path, name: str, damage: Callable[[Arrays], Arrays],
                   source: object = "rivets", capsys: pytest.CaptureFixture | None = None
                   ) -> None:
    """Build ``name`` (stored), forge its entry as ``damage`` of the right arrays; in a
    "new process" the map is the right one, silently, and its entry is right again."""
    fresh = [a.copy() for a in MAPS[name](source)]
    path = entry_of(folder, name)
    forge(path, damage(fresh))
    cached.forget()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        got = MAPS[name](source)
    assert same(got, fresh), name
    assert same(stored(path), fresh), "the doubtful entry is replaced"
    if capsys is not None:
        out, err = capsys.readouterr()
        assert out == err == ""


# ---------------------------------------------------------------- a deep header


def reheader(entry: bytes, edit: Callable[[bytes], bytes]) -> bytes:
    """``entry`` with its header text edited (the length field kept right)."""
    start = len(cache.MAGIC) + 4
    length = int.from_bytes(entry[len(cache.MAGIC):start], "little")
    text = edit(entry[start:start + length])
    return cache.MAGIC + len(text).to_bytes(4, "little") + text + entry[start + length:]


def nested_entry(key: str, arrays: Arrays, depth: int) -> bytes:
    """An entry whose header holds one more field nested ``depth`` lists deep."""
    return reheader(cache.encode_entry(key, arrays),
                    lambda t: t[:-1] + b',"x":' + b"[" * depth + b"]" * depth + b"}")


@pytest.mark.parametrize("depth", [200_000, 2_000])  # the issue's; inside the length cap
def test_a_deeply_nested_header_is_a_miss(folder, capsys, depth):
    fresh = [cached.heightfield_of("rivets").copy()]
    path = entry_of(folder, "height")
    key = entry_key(path.read_bytes())
    path.write_bytes(nested_entry(key, fresh, depth))
    start = time.perf_counter()
    assert cache.decode_entry(path.read_bytes(), key) is None
    assert time.perf_counter() - start < 0.5  # refused cheaply
    cached.forget()
    assert same([cached.heightfield_of("rivets")], fresh)
    assert same(stored(path), fresh)
    assert capsys.readouterr() == ("", "")


def test_a_header_not_as_encode_entry_writes_it_is_a_miss():
    a = [np.zeros((1, 8), np.float32)]
    good = cache.encode_entry("k", a)
    assert same(cache.decode_entry(good, "k"), a)
    boolean = reheader(good, lambda t: t.replace(b'"shape":[1,', b'"shape":[true,'))
    assert cache.decode_entry(boolean, "k") is None
    extra = reheader(good, lambda t: t[:-1] + b',"x":1}')
    assert cache.decode_entry(extra, "k") is None  # a field encode_entry never writes
    odd = 'k [[[[[\\" {{ \\\\"'  # brackets, quotes, backslashes in a string: not nesting
    assert same(cache.decode_entry(cache.encode_entry(odd, a), odd), a)


# ------------------------------------------------------ values a builder never makes


@pytest.mark.parametrize("value", [np.nan, np.inf, 1.5, -0.25])  # NaN is the issue's
def test_a_height_field_of_impossible_values_is_rebuilt(folder, capsys, value):
    fresh = cached.heightfield_of("rivets").copy()
    bumps = [a.copy() for a in cached.emboss_chains("rivets", None)[0]]
    forged = fresh.copy()
    forged[7, 9:40] = value
    forge(entry_of(folder, "height"), [forged])
    entry_of(folder, "emboss").unlink()  # built again, from the height field
    cached.forget()
    assert same([cached.heightfield_of("rivets")], [fresh])
    assert same(cached.emboss_chains("rivets", None)[0], bumps)  # the ValueError
    assert capsys.readouterr() == ("", "")


# ------------------------------------------------------------------ wrong shapes


def test_a_256_height_stored_as_128x512_is_rebuilt(folder, capsys):
    assert_rebuilt(folder, "height", lambda a: [a[0].reshape(128, 512)], capsys=capsys)


def test_a_colour_texture_of_another_shape_is_rebuilt(folder, capsys):
    assert_rebuilt(folder, "color", lambda a: [a[0].reshape(128, 512, 3)],
                   source=Path("assets/rivets_color.png").resolve(), capsys=capsys)


def test_a_height_of_an_array_stored_at_another_power_of_two_is_rebuilt(folder):
    source = np.linspace(0, 1, 64 * 32, dtype=np.float32).reshape(64, 32)
    assert_rebuilt(folder, "height", lambda a: [np.zeros((32, 64), np.float32)], source)


# ------------------------------------------------------------ chains and cube maps


def test_a_normal_chain_of_one_level_is_rebuilt(folder, capsys):
    assert_rebuilt(folder, "normal-chain", lambda a: a[:1], capsys=capsys)


CHAIN_DAMAGE: dict[str, tuple[str, Callable[[Arrays], Arrays]]] = {
    "float chain cut short": ("float-normal-chain", lambda a: a[:3]),
    "float chain with NaN": ("float-normal-chain",
                             lambda a: [np.full_like(a[0], np.nan), *a[1:]]),
    "normal chain of zero bytes": ("normal-chain", lambda a: [np.zeros_like(x) for x in a]),
    "emboss chains as float64": ("emboss", lambda a: [x.astype(np.float64) for x in a]),
    "emboss chains not complementary": ("emboss", lambda a: [np.full_like(x, 100) for x in a]),
    "cube map of zero bytes": ("cube", lambda a: [np.zeros_like(a[0])]),
    "cube map with swapped faces": ("cube", lambda a: [a[0][::-1].copy()]),
}


@pytest.mark.parametrize("case", CHAIN_DAMAGE)
def test_a_chain_or_cube_map_its_builder_never_makes_is_rebuilt(folder, capsys, case):
    name, damage = CHAIN_DAMAGE[case]
    assert_rebuilt(folder, name, damage, capsys=capsys)


# ------------------------------------------------------ the shots, end to end


def shot_pixels(tmp_path: Path, name: str) -> bytes:
    cached.forget()
    proc = run_bumpdemo("shot", "--technique", "dot3", "--size", "40x32",
                        "--out", str(tmp_path / name))
    assert proc.returncode == 0 and proc.stderr == "", proc.stderr
    with Image.open(tmp_path / name) as im:
        return im.tobytes()


@pytest.mark.parametrize("forgery", ["height of NaN", "normal chain of one level"])
def test_a_shot_from_forged_entries_is_the_true_picture(tmp_path, folder, renderer,
                                                        forgery):
    expected = shot_pixels(tmp_path, "first.png")
    if forgery == "height of NaN":
        path = entry_of(folder, "height")
        forge(path, [np.full_like(stored(path)[0], np.nan)])
        entry_of(folder, "normal-chain").unlink()
    else:
        path = entry_of(folder, "normal-chain")
        forge(path, stored(path)[:1])
    assert shot_pixels(tmp_path, "again.png") == expected


# ------------------------------------------------- what is kept must still be used


def test_every_fresh_map_meets_its_own_expectation(folder, tmp_path, monkeypatch):
    """Otherwise the disk store would silently never be used: each map built cold is
    read back warm, its builder not called again and its entry not rewritten."""
    grey16 = tmp_path / "g16.png"
    Image.fromarray((np.arange(64 * 16, dtype=np.uint16) * 61).reshape(16, 64)).save(grey16)
    rgb = tmp_path / "rgb.png"
    Image.fromarray(np.full((8, 4, 3), 255, np.uint8)).save(rgb)
    calls = [lambda: cached.heightfield_of(grey16), lambda: cached.heightfield_of(rgb),
             lambda: cached.color_texture_of(rgb), lambda: cached.color_texture_of(grey16),
             lambda: cached.heightfield_of(np.ones((1, 1), bool))]
    calls += [lambda m=m: cached.normal_map_chain(grey16, 64, 9.0, m)
              for m in ("signed", "naive", "none")]
    calls += [lambda: cached.float_normal_chain("stone", None, 40.0)]
    calls += [lambda h=h, q=q: cached.emboss_chains(rgb, None, h, quantized=q)
              for h in (True, False) for q in (True, False)]
    calls += [lambda s=s: cached.cube_map_faces(s) for s in (1, 2, 3, 64)]
    for call in calls:
        call()
    before = {p: p.read_bytes() for p in folder.glob("*.npc")}
    assert len(before) == len(calls) + 2  # and the height fields of two of them
    cached.forget()

    def refuse(*_: object, **__: object) -> None:
        raise AssertionError("built again: its entry did not pass")

    for module, name in ((cached.mipmaps, "normal_map_mip_chain"),
                         (cached.mipmaps, "float_mip_chain"),
                         (cached.emboss, "emboss_mip_chains"),
                         (cached.cubemap, "normalization_cubemap"),
                         (cached, "load_heightfield"), (cached, "load_color_texture")):
        monkeypatch.setattr(module, name, refuse)
    for call in calls:
        call()
    assert {p: p.read_bytes() for p in folder.glob("*.npc")} == before


# --------------------------------------------------- the layer issue 31 removed


def test_no_entry_holds_shader_text_or_a_pass(tmp_path, folder, renderer):
    """The dot3-passes cases (JSON nested 100,000 deep, a fragment that does not
    compile, a valid but different one) went with the stored-shader layer: every entry
    after shots of every technique is a map's arrays, with no shader text in it."""
    from bumpdemo.techniques import TECHNIQUES

    for technique in TECHNIQUES:
        cached.forget()
        proc = run_bumpdemo("shot", "--technique", technique, "--size", "24x16",
                            "--out", str(tmp_path / f"{technique}.png"))
        assert proc.returncode == 0, proc.stderr
    paths = list(folder.glob("*.npc"))
    assert paths
    for path in paths:
        data = path.read_bytes()
        assert entry_key(data).split(" ")[1] in MAPS
        assert all(a.dtype.kind in "uif" for a in stored(path))
        for word in (b"void main", b"#version", b"uniform", b"passes"):
            assert word not in data, (path, word)
