"""Normal-map files (issue 36, item 1): 8- and 16-bit PNG, gl/dx, the checks, the
integration that gives emboss its heights, the mip chains and the scene fields. No GL.

16-bit PNGs are written here by hand (Pillow writes none in colour), with the Sub
filter on some rows so that the decoder's unfiltering is exercised too."""

from __future__ import annotations

import struct
import zlib
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from bumpdemo import Scene
from bumpdemo.errors import BumpdemoError
from bumpdemo.maps import cached, normal_file
from bumpdemo.maps.deep_png import read_deep_colour
from bumpdemo.maps.heightfield import load_heightfield
from bumpdemo.maps.images import encode_png
from bumpdemo.maps.integrate import central_slopes, integrate_normals, integrate_slopes
from bumpdemo.maps.mipmaps import float_mip_chain, signed_mip_chain
from bumpdemo.maps.normal_file import load_normal_map
from bumpdemo.maps.normalmap import normal_map
from bumpdemo.maps.pngcheck import check_png
from bumpdemo.techniques.unused import unused_settings
from tests.helpers import run_bumpdemo


def png16(samples: np.ndarray) -> bytes:
    """A 16-bit RGB or RGBA PNG of uint16 (h, w, 3|4) samples, file row order; odd rows
    use the Sub filter."""
    h, w, c = samples.shape
    raw = samples.astype(">u2").view(np.uint8).reshape(h, w * c * 2).astype(np.int16)
    bpp = 2 * c
    sub = raw.copy()
    sub[:, bpp:] = (raw[:, bpp:] - raw[:, :-bpp]) % 256
    rows = np.where(np.arange(h)[:, None] % 2 == 1, sub, raw).astype(np.uint8)
    kinds = (np.arange(h) % 2).astype(np.uint8)[:, None]
    body = zlib.compress(np.concatenate([kinds, rows], axis=1).tobytes())

    def chunk(kind: bytes, data: bytes) -> bytes:
        return (struct.pack(">I", len(data)) + kind + data
                + struct.pack(">I", zlib.crc32(kind + data)))

    header = struct.pack(">IIBBBBB", w, h, 16, {3: 2, 4: 6}[c], 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", body)
            + chunk(b"IEND", b""))


ADAM7 = ((0, 0, 8, 8), (4, 0, 8, 8), (0, 4, 4, 8), (2, 0, 4, 4), (0, 2, 2, 4), (1, 0, 2, 2),
         (0, 1, 1, 2))


def png16_interlaced(samples: np.ndarray) -> bytes:
    """The same as :func:`png16`, Adam7-interlaced (filter None)."""
    h, w, c = samples.shape
    rows = b""
    for x0, y0, dx, dy in ADAM7:
        sub = samples[y0::dy, x0::dx]
        if sub.size:
            raw = sub.astype(">u2").view(np.uint8).reshape(sub.shape[0], -1)
            rows += np.concatenate([np.zeros((len(raw), 1), np.uint8), raw], 1).tobytes()
    plain = png16(samples)
    header = plain[8:33]
    ihdr = header[8:20] + b"\x01"  # the interlace flag
    chunk = struct.pack(">I", 13) + b"IHDR" + ihdr + struct.pack(">I", zlib.crc32(b"IHDR" + ihdr))
    body = zlib.compress(rows)
    idat = (struct.pack(">I", len(body)) + b"IDAT" + body
            + struct.pack(">I", zlib.crc32(b"IDAT" + body)))
    return plain[:8] + chunk + idat + plain[-12:]


@pytest.mark.parametrize("shape", [(13, 11, 3), (16, 16, 4)])
@pytest.mark.parametrize("write", [png16, png16_interlaced])
def test_the_16_bit_reader_gives_every_sample_exactly(shape, write) -> None:  # noqa: ANN001
    samples = np.random.default_rng(5).integers(0, 65536, shape).astype(np.uint16)
    data = write(samples)
    assert check_png(data) is None
    assert np.array_equal(read_deep_colour(data), samples)


def unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def bumpy_normals(size: int = 32, seed: int = 3) -> np.ndarray:
    """Unit float64 normals leaning up to ~40°, file row order."""
    rng = np.random.default_rng(seed)
    xy = rng.uniform(-0.6, 0.6, (size, size, 2))
    return unit(np.concatenate([xy, np.ones((size, size, 1))], axis=-1))


def to16(normals: np.ndarray) -> np.ndarray:
    return np.rint((normals + 1) / 2 * 65535).astype(np.uint16)


# ---- reading -----------------------------------------------------------------------
@pytest.mark.parametrize("channels", [3, 4])
def test_16_bit_maps_keep_their_16_bits(tmp_path: Path, channels: int) -> None:
    n = bumpy_normals()
    samples = to16(n)
    # a twin whose red samples differ from these in the low byte only: within one 8-bit step
    twin = samples.copy()
    twin[..., 0] = (samples[..., 0] & 0xFF00) | (0xFF - (samples[..., 0] & 0xFF))
    if channels == 4:
        alpha = np.full((*samples.shape[:2], 1), 65535, np.uint16)
        samples, twin = (np.concatenate([a, alpha], axis=-1) for a in (samples, twin))
    (tmp_path / "a.png").write_bytes(png16(samples))
    (tmp_path / "b.png").write_bytes(png16(twin))
    a, notes = load_normal_map(tmp_path / "a.png")
    b, _ = load_normal_map(tmp_path / "b.png")
    assert notes == ()
    # the file's normals to 16-bit precision (GL row order: the rows flipped)
    assert np.abs(a - n[::-1]).max() < 5e-5
    # the twin's normals differ: below an 8-bit step, but read
    assert np.abs(a - b).max() > 1e-3
    # Pillow alone reads both as the same 8-bit picture
    with Image.open(tmp_path / "a.png") as pa, Image.open(tmp_path / "b.png") as pb:
        assert np.array_equal(np.asarray(pa), np.asarray(pb))


def test_8_bit_rgb_and_rgba_give_bumpdemos_own_normals_back(tmp_path: Path) -> None:
    made = normal_map(load_heightfield("rivets"), 4.0)
    (tmp_path / "rgb.png").write_bytes(encode_png(made.rgb, flip=True))
    (tmp_path / "rgba.png").write_bytes(encode_png(made.rgba, flip=True))
    rgb, notes = load_normal_map(tmp_path / "rgb.png")
    rgba, _ = load_normal_map(tmp_path / "rgba.png")
    assert notes == () and np.array_equal(rgb, rgba)
    # 8-bit codes hold a normal to half a step (≤ 0.0068 in length): angle ≤ 0.4°
    cos = np.sum(rgb * made.vectors, axis=-1)
    assert np.degrees(np.arccos(np.clip(cos, -1, 1))).max() < 0.4


def test_bytes_and_arrays_read_as_files_do(tmp_path: Path) -> None:
    n = bumpy_normals(16)
    data = png16(to16(n))
    from_bytes, _ = load_normal_map(data, name="model.glb image 0")
    from_array, _ = load_normal_map(np.ascontiguousarray(to16(n)[::-1]))
    from_floats, _ = load_normal_map(np.ascontiguousarray(n[::-1]))
    assert np.array_equal(from_bytes, from_array)
    assert np.abs(from_floats - n[::-1]).max() < 1e-6


def test_scale_multiplies_the_slopes_as_gltf_says() -> None:
    n = bumpy_normals(16)
    plain, _ = load_normal_map(n)
    twice, _ = load_normal_map(n, scale=2.0)
    np.testing.assert_allclose(twice[..., :2] / twice[..., 2:], 2 * plain[..., :2]
                               / plain[..., 2:], rtol=1e-5)


def test_dx_is_gl_with_green_flipped() -> None:
    n = bumpy_normals()
    gl_map, _ = load_normal_map(to16(n))
    flipped = to16(n)
    flipped[..., 1] = 65535 - flipped[..., 1]
    dx_map, _ = load_normal_map(flipped, convention="dx")
    np.testing.assert_allclose(dx_map, gl_map, atol=1e-6)
    assert np.abs(load_normal_map(flipped)[0] - gl_map).max() > 0.5  # it does matter
    with pytest.raises(BumpdemoError, match="gl or dx"):
        load_normal_map(n, convention="up")


def test_a_non_power_of_two_map_is_resampled_with_a_note() -> None:
    normals, notes = load_normal_map(bumpy_normals(24))
    assert normals.shape == (32, 32, 3) and len(notes) == 1 and "resampled" in notes[0]
    np.testing.assert_allclose(np.linalg.norm(normals, axis=-1), 1, atol=1e-5)


# ---- validation --------------------------------------------------------------------
def scaled_lengths(n: np.ndarray, factors: np.ndarray) -> np.ndarray:
    return np.clip(n * factors[..., None], -1, 1)


def test_quantisation_is_renormalised_without_a_word() -> None:
    n = bumpy_normals()
    n = scaled_lengths(n, np.full(n.shape[:2], 1 - normal_file.UNIT_TOLERANCE / 2))
    normals, notes = load_normal_map(n)
    assert notes == ()
    np.testing.assert_allclose(np.linalg.norm(normals, axis=-1), 1, atol=1e-5)


def test_short_texels_are_renormalised_with_one_line_saying_how_much() -> None:
    n = bumpy_normals(16)  # 256 texels
    factors = np.ones(n.shape[:2])
    factors.flat[:32] = 0.9  # 32 texels 10 % short
    normals, notes = load_normal_map(n, name="short.png")
    assert notes == ()
    normals, notes = load_normal_map(scaled_lengths(n, factors), name="short.png")
    assert len(notes) == 1
    assert notes[0].startswith("short.png: renormalised 32 of 256 texels (12.5%)")
    assert "mean 10.0%" in notes[0] and "up to 10% off" in notes[0]
    np.testing.assert_allclose(np.linalg.norm(normals, axis=-1), 1, atol=1e-5)


def test_texels_far_from_unit_length_are_refused_above_one_percent() -> None:
    n = bumpy_normals(20)  # 400 texels: 1 % is 4
    factors = np.ones(n.shape[:2])
    factors.flat[:4] = 0.4  # 60 % short: far from unit length
    load_normal_map(scaled_lengths(n, factors))  # 1 %: accepted, renormalised
    factors.flat[:5] = 0.4
    with pytest.raises(BumpdemoError, match=r"1% of the texels are far from unit length.*"
                                            r"--heightfield"):
        load_normal_map(scaled_lengths(n, factors))


def test_maps_that_point_into_the_surface_are_refused() -> None:
    n = bumpy_normals(20)
    n[:2, :, 2] *= -1  # 10 % of the texels: an object-space map, say
    with pytest.raises(BumpdemoError, match="point into the surface.*tangent-space"):
        load_normal_map(n)


def test_grey_images_are_refused_with_a_pointer_to_heightfield(tmp_path: Path) -> None:
    grey = (load_heightfield("bricks") * 255).astype(np.uint8)
    (tmp_path / "grey.png").write_bytes(encode_png(grey, flip=True))
    (tmp_path / "grey_rgb.png").write_bytes(encode_png(np.repeat(grey[..., None], 3, 2),
                                                       flip=True))
    for name in ("grey.png", "grey_rgb.png"):
        with pytest.raises(BumpdemoError, match=f"--heightfield .*{name}"):
            load_normal_map(tmp_path / name)
    proc = run_bumpdemo("shot", "-s", "16", "--normalmap", tmp_path / "grey_rgb.png",
                        "-o", tmp_path / "x.png")
    assert proc.returncode == 2 and len(proc.stderr.strip().splitlines()) == 1
    assert "is a grey picture" in proc.stderr and "--heightfield" in proc.stderr
    assert not (tmp_path / "x.png").exists()


# ---- integration (emboss's heights) ------------------------------------------------
def test_frankot_chellappa_recovers_an_analytic_height_field() -> None:
    """A sum of sines on a 128² tiling map, its exact normals integrated: the heights
    come back up to a constant within 0.1 % of their range, RMS (0.07 % measured):
    the central difference's symbol i·sin ω stands for i·ω, a relative error of ω²/6
    per frequency, 0.6 % at the highest one here (ω = 2π·5/128)."""
    size = 128
    s, t = np.meshgrid(np.arange(size), np.arange(size))
    w = 2 * np.pi / size
    terms = ((3.0, 1, 2, 0.3), (2.0, 3, 1, 1.1), (1.0, 4, 5, 2.0))  # amplitude, m, n, phase
    h = sum(a * np.sin(w * (m * s + k * t) + p) for a, m, k, p in terms)
    hs = sum(a * w * m * np.cos(w * (m * s + k * t) + p) for a, m, k, p in terms)
    ht = sum(a * w * k * np.cos(w * (m * s + k * t) + p) for a, m, k, p in terms)
    normals = unit(np.stack([-hs, -ht, np.ones_like(h)], axis=-1))
    found = integrate_normals(normals)
    back = found.heights * found.relief  # heights in texel widths again, up to a constant
    error = (back - back.mean()) - (h - h.mean())
    spread = h.max() - h.min()
    assert np.sqrt(np.mean(error ** 2)) / spread < 1e-3
    assert np.abs(error).max() / spread < 2e-3
    assert found.rms_degrees < 0.05


def test_integration_is_exact_for_central_difference_slopes() -> None:
    rng = np.random.default_rng(7)
    h = rng.normal(size=(32, 64))
    spectrum = np.fft.fft2(h)
    spectrum[16, :] = spectrum[:, 32] = 0  # the Nyquist rows and columns: see below
    h = np.fft.ifft2(spectrum).real
    back = integrate_slopes(*central_slopes(h))
    # everything but the checkerboards the central differences cannot see, exactly
    np.testing.assert_allclose(back, h - h.mean(), atol=1e-9)


def test_heights_integrated_from_a_shipped_map_match_its_height_field() -> None:
    """The figure the error budget and docs/normal-maps.md state: bricks at the default
    scale, through its 8-bit normal map, integrated back."""
    height = load_heightfield("bricks").astype(np.float64)
    made = normal_map(height, 4.0)
    found = integrate_normals(made.rgb.astype(np.float32) / 127 - 128 / 127)
    back = found.heights * found.relief / 4.0  # texel widths → heights in [0, 1]
    error = (back - back.mean()) - (height - height.mean())
    assert np.sqrt(np.mean(error ** 2)) < 0.002 and np.abs(error).max() < 0.01


# ---- mip chains and the cache ------------------------------------------------------
def test_a_files_signed_chain_is_the_height_fields_chain(tmp_path: Path) -> None:
    """A normal map made from a height field gives (nearly) that field's chain: its
    normals are re-encoded byte for byte but for 8-bit rounding."""
    made = normal_map(load_heightfield("stone"), 4.0)
    path = tmp_path / "stone_normal.png"
    path.write_bytes(encode_png(made.rgb, flip=True))
    cached.forget()
    from_file = cached.file_normal_chain(path, "gl", None, "signed")
    from_height = signed_mip_chain(made.rgba)
    assert len(from_file) == len(from_height)
    for a, b in zip(from_file, from_height, strict=True):
        d = np.abs(a.astype(int) - b)
        assert d.max() <= 2 and np.mean(d == 0) > 0.97
    floats = cached.file_float_normal_chain(path, "gl", None)
    reference = float_mip_chain(made.vectors)
    assert all(np.abs(a - b).max() < 0.01 for a, b in zip(floats, reference, strict=True))
    heights, figures = cached.file_heights(path, "gl", None)
    assert heights.min() == 0 and heights.max() == 1 and figures[1] < 1.0


# ---- the scene and what it leaves out ----------------------------------------------
def test_scene_fields(tmp_path: Path) -> None:
    a = Scene(normalmap=str(tmp_path / "n.png"), normal_convention="dx")
    assert a == Scene(normalmap=tmp_path / "n.png", normal_convention="dx")
    assert a != a.replace(normal_convention="gl") and Scene().normalmap is None
    arr = to16(bumpy_normals(8))
    assert hash(Scene(normalmap=arr)) == hash(Scene(normalmap=arr.copy()))
    assert Scene.from_text({"normalmap": "default"}).normalmap is None
    with pytest.raises(BumpdemoError, match="gl, dx"):
        Scene(normal_convention="up")


def test_a_normal_map_leaves_the_height_field_and_its_scale_unread() -> None:
    scene = Scene(normalmap="n.png", heightfield="rivets", bump_scale=8)
    lines = unused_settings(scene, ["normalmap", "heightfield", "bump_scale"], ["dot3"])
    assert lines == [f"no technique reads {f} with a normal map: the map's own normals "
                     "replace the height field's" for f in ("heightfield=rivets",
                                                            "bump_scale=8")]
    assert unused_settings(Scene(heightfield="rivets"), ["heightfield"], ["dot3"]) == []
    assert unused_settings(Scene(normal_convention="dx"), ["normal_convention"], ["dot3"]) == [
        "no technique reads normal_convention=dx without a normal map (--normalmap)"]
    assert unused_settings(scene.replace(normal_convention="dx"), ["normal_convention"],
                           ["dot3"]) == []


def test_the_error_budget_states_the_integration_error() -> None:
    from bumpdemo.maps.integrate import round_trip_error
    from bumpdemo.report.budget import budget_markdown, integration_sentence
    from bumpdemo.report.cases import BUDGET, EMBOSS_CHAIN
    from bumpdemo.report.shares import chain_shares

    rms, worst = round_trip_error(load_heightfield("bricks"), 4.0)
    assert 0 < rms < 0.002 and rms < worst < 0.01  # the figures docs/normal-maps.md gives
    sentence = integration_sentence()
    assert f"RMS {rms:.2%}, at most {worst:.2%}" in sentence
    zeros = [[np.zeros(3)] * len(chain.steps) for chain in BUDGET]
    budgets = [chain_shares(chain, [z]) for chain, z in zip(BUDGET, zeros, strict=True)]
    md = budget_markdown(budgets, plot=False)
    assert md.count(sentence) == 1
    assert md.index(sentence) > md.index(f"### {EMBOSS_CHAIN.name}")


def test_a_damaged_16_bit_map_is_one_line(tmp_path: Path) -> None:
    data = bytearray(png16(to16(bumpy_normals(16))))
    data[60] ^= 0xFF  # inside the image data: its CRC no longer holds
    with pytest.raises(BumpdemoError, match="damaged or truncated .*CRC"):
        load_normal_map(bytes(data), name="bad.png")
    with pytest.raises(BumpdemoError, match="damaged or truncated"):
        load_normal_map(bytes(data[:-30]), name="short.png")


def test_the_viewer_names_the_map_and_its_h_key_leaves_it() -> None:
    from bumpdemo.viewer import controls as c
    from bumpdemo.viewer.hud import hud_lines

    s = c.ViewState(scene=Scene(normalmap="maps/mine.png"), technique="dot3",
                    techniques=("dot3",), heightfields=("bricks", "rivets"))
    assert hud_lines(s)[0] == "dot3   -   normal map mine.png"
    after = c.apply_key(s, c.KEY_H, 0)
    assert after.scene.normalmap is None and after.scene.heightfield == "rivets"
    assert hud_lines(after)[0] == "dot3   -   height field rivets"
