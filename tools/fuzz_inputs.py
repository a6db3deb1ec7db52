#!/usr/bin/env python3
"""Fuzz bumpdemo's image inputs: mutated PNG, TIFF and PGM files, thousands of them.

    python tools/fuzz_inputs.py --cases 5000 --seed 12 [--keep DIR]

Each case is a valid seed file (made here: 8- and 16-bit grey, RGB, palette and
interlaced PNGs, grey / float / RGB TIFFs, binary and ASCII PGMs) mutated the way a
damaged or hostile file is: flipped bytes, truncation, inserted junk, a chunk length,
a CRC, the dimensions (with the CRC fixed so that the size itself is what is tried),
bit depth and colour type, strips and tags of a TIFF, the header of a PGM, a text
chunk that inflates to megabytes. Every case goes through the height-field loader,
the colour-texture loader (both with the GL's largest texture side, 16384) and
``bumpdemo normalmap`` in-process. The promise checked:

* a result is a picture (the right dtype, power-of-two sides, values in range) or a
  one-line :class:`~bumpdemo.errors.BumpdemoError` (``normalmap``: exit 2, one line on
  stderr, no output file and no temporary left);
* never another exception (a traceback), never a hang (10 s per case), never partial
  output.

Prints the figures (cases, seed, outcomes, mutations) and exits 1 if any case broke
the promise, listing the first few (``--keep`` saves them for a bug report).
``tests/test_fuzz_inputs.py`` runs 200 cases of the same generator.

    python tools/fuzz_inputs.py --rc 20000 --seed 19

runs nvparse RC1.0 scripts instead (its own section below: the shipped examples
mutated as text and scripts generated from nvparse's grammar, through ``parse_rc`` and
``rc_source``).

    python tools/fuzz_inputs.py --kind ts --cases 20000 --seed 34

runs nvparse TS1.0 scripts (generated from nvparse's grammar and mutated) through
``parse_ts``, ``ts_source`` and the texture-shader C printer and reader.
"""

from __future__ import annotations

import argparse
import contextlib
import functools
import io
import os
import random
import re
import shutil
import signal
import struct
import sys
import tempfile
import time
import warnings
import zlib
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from PIL import Image

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from bumpdemo.cli import main as cli_main  # noqa: E402
from bumpdemo.errors import BumpdemoError  # noqa: E402
from bumpdemo.maps.heightfield import load_color_texture, load_heightfield  # noqa: E402

MAX_SIDE = 16384
CASE_SECONDS = 10


# ---------------------------------------------------------------------------- seeds
def _save(img: Image.Image, fmt: str, **options: object) -> bytes:
    buf = io.BytesIO()
    img.save(buf, format=fmt, **options)
    return buf.getvalue()


def seed_files(rng: np.random.Generator) -> dict[str, bytes]:
    """Small valid files of every kind the mutations start from."""
    grey = rng.integers(0, 256, (16, 16), dtype=np.uint8)
    rgb = rng.integers(0, 256, (10, 12, 3), dtype=np.uint8)
    words = rng.integers(0, 65536, (8, 8), dtype=np.uint16)
    unit = rng.random((8, 8), dtype=np.float32)
    return {
        "grey.png": _save(Image.fromarray(grey), "PNG"),
        "rgb.png": _save(Image.fromarray(rgb), "PNG"),
        "grey16.png": _save(Image.fromarray(words), "PNG"),
        "palette.png": _save(Image.fromarray(rgb).convert("P"), "PNG"),
        "interlaced.png": _save(Image.fromarray(grey), "PNG", interlace=1),
        "grey.tif": _save(Image.fromarray(grey), "TIFF"),
        "float.tif": _save(Image.fromarray(unit, mode="F"), "TIFF"),
        "rgb.tif": _save(Image.fromarray(rgb), "TIFF", compression="tiff_lzw"),
        "grey.pgm": _save(Image.fromarray(grey), "PPM"),
        "grey16.pgm": b"P5\n8 8\n65535\n" + words.astype(">u2").tobytes(),
        "ascii.pgm": b"P2\n4 4\n255\n" + " ".join(str(v) for v in grey[:4, :4].ravel()).encode(),
    }


# ------------------------------------------------------------------------ mutations
def _chunks(data: bytes) -> list[tuple[int, int, bytes]]:
    """(offset, length, type) of every PNG chunk that fits in ``data``."""
    out, pos = [], 8
    while pos + 8 <= len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        out.append((pos, length, kind))
        if kind == b"IEND" or length > len(data):
            break
        pos += 12 + length
    return out


def _chunk(kind: bytes, body: bytes) -> bytes:
    return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body))


def _fix_crc(data: bytearray, pos: int, length: int) -> None:
    end = pos + 8 + length
    if end + 4 <= len(data):
        data[end:end + 4] = struct.pack(">I", zlib.crc32(bytes(data[pos + 4:end])))


def _dimension(rng: random.Random) -> int:
    return rng.choice([0, 1, 2, 3, 7, 15, 17, 255, 4097, 16385, 65535, 65536, 99999,
                       2**31 - 1, 2**31, 2**32 - 1, rng.randrange(1, 70000)])


def flip_bytes(data: bytes, rng: random.Random) -> bytes:
    b = bytearray(data)
    for _ in range(rng.randint(1, 8)):
        b[rng.randrange(len(b))] ^= 1 << rng.randrange(8)
    return bytes(b)


def truncate(data: bytes, rng: random.Random) -> bytes:
    return data[:rng.randrange(len(data))]


def insert_junk(data: bytes, rng: random.Random) -> bytes:
    at = rng.randrange(len(data))
    junk = bytes(rng.randrange(256) for _ in range(rng.randint(1, 64)))
    return data[:at] + junk + data[at:]


def duplicate_slice(data: bytes, rng: random.Random) -> bytes:
    a = rng.randrange(len(data))
    b = min(len(data), a + rng.randint(1, 256))
    return data[:b] + data[a:b] * rng.randint(1, 4) + data[b:]


def png_chunk_length(data: bytes, rng: random.Random) -> bytes:
    chunks = _chunks(data)
    if not chunks:
        return flip_bytes(data, rng)
    pos, length, _ = rng.choice(chunks)
    new = rng.choice([0, length - 1, length + 1, 2**31 - 1, 2**32 - 1, rng.randrange(2**32)])
    return data[:pos] + struct.pack(">I", max(0, new) % 2**32) + data[pos + 4:]


def png_crc(data: bytes, rng: random.Random) -> bytes:
    chunks = _chunks(data)
    if not chunks:
        return flip_bytes(data, rng)
    pos, length, _ = rng.choice(chunks)
    at = pos + 8 + length
    b = bytearray(data)
    if at + 4 <= len(b):
        b[at + rng.randrange(4)] ^= 0xFF
    return bytes(b)


def png_dimensions(data: bytes, rng: random.Random) -> bytes:
    """New width/height (and sometimes depth and colour type), CRC fixed."""
    b = bytearray(data)
    if len(b) < 33 or b[12:16] != b"IHDR":
        return flip_bytes(data, rng)
    b[16:20] = struct.pack(">I", _dimension(rng) % 2**32)
    if rng.random() < 0.7:
        b[20:24] = struct.pack(">I", _dimension(rng) % 2**32)
    if rng.random() < 0.3:
        b[24] = rng.choice([0, 1, 2, 4, 8, 16, 3, 32])
        b[25] = rng.choice([0, 2, 3, 4, 6, 1, 7])
    _fix_crc(b, 8, 13)
    return bytes(b)


def png_rows(data: bytes, rng: random.Random) -> bytes:
    """The image data recompressed with rows missing or extra (a clean stream, CRC fixed)."""
    try:
        img = Image.open(io.BytesIO(data))
        img.load()
    except Exception:  # noqa: BLE001  # a seed only
        return flip_bytes(data, rng)
    raw = _save(img, "PNG", compress_level=0)
    idat = [c for c in _chunks(raw) if c[2] == b"IDAT"]
    if not idat:
        return flip_bytes(data, rng)
    pos, length, _ = idat[0]
    stream = zlib.decompress(raw[pos + 8:pos + 8 + length])
    cut = rng.choice([len(stream) // 2, len(stream) - 1, len(stream) + 17, 0])
    new = stream[:cut] if cut <= len(stream) else stream + bytes(cut - len(stream))
    return raw[:pos] + _chunk(b"IDAT", zlib.compress(new)) + raw[pos + 12 + length:]


@functools.cache
def _compressed_zeros(size: int) -> bytes:
    """``size`` zero bytes, deflated: the same three bombs every time, compressed once
    (0.1 s each; the fuzz test draws a few dozen)."""
    return zlib.compress(b"\0" * size)


def png_text_bomb(data: bytes, rng: random.Random) -> bytes:
    kind = rng.choice([b"zTXt", b"iCCP", b"iTXt"])
    blob = _compressed_zeros(rng.choice([1 << 20, 4 << 20, 16 << 20]))
    body = {b"zTXt": b"k\0\0" + blob, b"iCCP": b"p\0\0" + blob,
            b"iTXt": b"k\0\1\0\0\0" + blob}[kind]
    return data[:33] + _chunk(kind, body) + data[33:]


def tiff_tags(data: bytes, rng: random.Random) -> bytes:
    """A random value in a random IFD entry (width, length, bits, strips, …)."""
    b = bytearray(data)
    if len(b) < 8 or b[:2] not in (b"II", b"MM"):
        return flip_bytes(data, rng)
    end = "<" if b[:2] == b"II" else ">"
    (ifd,) = struct.unpack(end + "I", b[4:8])
    if ifd + 2 > len(b):
        return flip_bytes(data, rng)
    (count,) = struct.unpack(end + "H", b[ifd:ifd + 2])
    if count == 0 or ifd + 2 + 12 * count > len(b):
        return flip_bytes(data, rng)
    k = rng.randrange(count)
    entry = ifd + 2 + 12 * k
    value = rng.choice([0, 1, 3, 16, 32, 64, 65535, 2**31, 2**32 - 1, rng.randrange(2**32)])
    b[entry + 8:entry + 12] = struct.pack(end + "I", value % 2**32)
    if rng.random() < 0.3:  # the type and count too
        b[entry + 2:entry + 8] = struct.pack(end + "HI", rng.randrange(20), rng.randrange(2**32))
    return bytes(b)


def pgm_header(data: bytes, rng: random.Random) -> bytes:
    if not data.startswith((b"P2", b"P5")):
        return flip_bytes(data, rng)
    parts = data.split(maxsplit=4)
    if len(parts) < 4:
        return flip_bytes(data, rng)
    magic, body = parts[0], parts[4] if len(parts) > 4 else b""
    dims = [str(rng.choice([_dimension(rng), -3, 4])).encode() for _ in range(2)]
    maxval = str(rng.choice([0, 1, 255, 256, 65535, 65536, -1, 10**12])).encode()
    junk = rng.choice([b"", b"#c\n", b"x"])
    return magic + b"\n" + junk + dims[0] + b" " + dims[1] + b"\n" + maxval + b"\n" + body


MUTATIONS: dict[str, Callable[[bytes, random.Random], bytes]] = {
    f.__name__: f for f in (flip_bytes, truncate, insert_junk, duplicate_slice,
                            png_chunk_length, png_crc, png_dimensions, png_rows,
                            png_text_bomb, tiff_tags, pgm_header)
}
_FOR = {".png": ("png_chunk_length", "png_crc", "png_dimensions", "png_rows", "png_text_bomb"),
        ".tif": ("tiff_tags",), ".pgm": ("pgm_header",)}


def make_case(seeds: dict[str, bytes], rng: random.Random) -> tuple[str, str, bytes]:
    """(seed name, mutation name, mutated bytes)."""
    name = rng.choice(sorted(seeds))
    own = _FOR[Path(name).suffix]
    mutation = rng.choice(own * 2 + ("flip_bytes", "truncate", "insert_junk",
                                     "duplicate_slice"))
    data = seeds[name]
    if not data:
        return name, mutation, data
    return name, mutation, MUTATIONS[mutation](data, rng)


# --------------------------------------------------------------------------- oracle
@dataclass
class Outcome:
    kind: str  # "picture", "refused" or "broken"
    detail: str = ""


class _Hang(Exception):
    pass


@contextlib.contextmanager
def _deadline(seconds: int):  # noqa: ANN202
    def alarm(signum, frame):  # noqa: ANN001, ANN202
        raise _Hang(f"no answer within {seconds} s")

    old = signal.signal(signal.SIGALRM, alarm)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)


def _check_picture(a: np.ndarray, colour: bool) -> str | None:
    h, w = a.shape[:2]
    if h & (h - 1) or w & (w - 1) or max(h, w) > MAX_SIDE:
        return f"bad size {w}x{h}"
    if colour:
        return None if a.dtype == np.uint8 and a.ndim == 3 and a.shape[2] == 3 else "bad rgb"
    if a.dtype != np.float32 or a.ndim != 2:
        return "bad height array"
    if not np.isfinite(a).all() or a.min() < 0 or a.max() > 1:
        return "height values outside [0, 1]"
    return None


def try_loader(load: Callable, path: Path, colour: bool) -> Outcome:
    try:
        with _deadline(CASE_SECONDS), warnings.catch_warnings():
            warnings.simplefilter("ignore")  # the resampling notice
            a = load(str(path), max_side=MAX_SIDE)
    except BumpdemoError as exc:
        text = str(exc)
        if not text or "\n" in text:
            return Outcome("broken", f"{load.__name__}: error is not one line: {text!r}")
        return Outcome("refused", text)
    except _Hang as exc:
        return Outcome("broken", f"{load.__name__}: hang: {exc}")
    except Exception as exc:  # noqa: BLE001  # exactly what the promise forbids
        return Outcome("broken", f"{load.__name__}: {type(exc).__name__}: {exc}")
    problem = _check_picture(a, colour)
    return Outcome("broken", f"{load.__name__}: {problem}") if problem else Outcome("picture")


@contextlib.contextmanager
def _fd2_into(sink: io.StringIO):  # noqa: ANN202
    """Everything written to stderr, by Python or by C libraries (libtiff), into ``sink``."""
    sys.stderr.flush()
    saved = os.dup(2)
    with tempfile.TemporaryFile() as tmp:
        os.dup2(tmp.fileno(), 2)
        try:
            with contextlib.redirect_stderr(sink):
                yield
        finally:
            sys.stderr.flush()
            os.dup2(saved, 2)
            os.close(saved)
            tmp.seek(0)
            sink.write(tmp.read().decode(errors="replace"))


def try_normalmap(path: Path, out: Path) -> Outcome:
    err = io.StringIO()
    try:
        with _deadline(CASE_SECONDS), _fd2_into(err), contextlib.redirect_stdout(io.StringIO()):
            code = cli_main(["normalmap", str(path), str(out)])
    except _Hang as exc:
        return Outcome("broken", f"normalmap: hang: {exc}")
    except BaseException as exc:  # noqa: BLE001
        return Outcome("broken", f"normalmap: {type(exc).__name__}: {exc}")
    lines = err.getvalue().strip().splitlines()
    lines = [x for x in lines if ": warning: " not in x]
    temps = [p.name for p in out.parent.iterdir() if p.name.startswith(".bumpdemo-")]
    if temps:
        return Outcome("broken", f"normalmap left temporaries {temps}")
    if code == 0:
        try:
            with Image.open(out) as im:
                im.load()
        except Exception as exc:  # noqa: BLE001
            return Outcome("broken", f"normalmap wrote a bad file: {exc}")
        out.unlink()
        return Outcome("picture")
    if code == 2 and len(lines) == 1 and not out.exists():
        return Outcome("refused", lines[0])
    return Outcome("broken", f"normalmap: exit {code}, stderr {lines!r}, "
                             f"output {'exists' if out.exists() else 'absent'}")


@dataclass
class Figures:
    cases: int
    seed: int
    outcomes: Counter
    mutations: Counter
    broken: list[tuple[str, str, str]]
    seconds: float

    def lines(self) -> list[str]:
        runs = sum(self.outcomes.values())
        out = [f"fuzz: {self.cases} cases (seed {self.seed}), {runs} runs (3 per case: "
               f"height field, colour texture, normalmap) in {self.seconds:.1f} s",
               "fuzz: outcomes " + ", ".join(f"{k} {v}" for k, v in sorted(self.outcomes.items())),
               "fuzz: mutations " + ", ".join(f"{k} {v}" for k, v in
                                              sorted(self.mutations.items()))]
        out += [f"fuzz: BROKEN {seed} / {mutation}: {detail}"
                for seed, mutation, detail in self.broken[:20]]
        return out


def run_cases(count: int, seed: int, folder: Path, keep: Path | None = None) -> Figures:
    """``count`` cases from ``seed`` in ``folder``; the figures (see the module docstring)."""
    rng = random.Random(seed)
    seeds = seed_files(np.random.default_rng(seed))
    outcomes: Counter = Counter()
    mutations: Counter = Counter()
    broken = []
    started = time.perf_counter()
    out_dir = folder / "out"
    out_dir.mkdir(exist_ok=True)
    for k in range(count):
        name, mutation, data = make_case(seeds, rng)
        mutations[mutation] += 1
        path = folder / f"case{Path(name).suffix}"
        path.write_bytes(data)
        results = (try_loader(load_heightfield, path, False),
                   try_loader(load_color_texture, path, True),
                   try_normalmap(path, out_dir / "n.png"))
        for r in results:
            outcomes[r.kind] += 1
            if r.kind == "broken":
                broken.append((name, mutation, r.detail))
                if keep is not None:
                    keep.mkdir(parents=True, exist_ok=True)
                    (keep / f"{k:05d}-{mutation}-{name}").write_bytes(data)
    return Figures(count, seed, outcomes, mutations, broken, time.perf_counter() - started)


# ====================================================================== RC1.0 scripts
# nvparse !!RC1.0 scripts (issue 20): the shipped examples mutated as text, and scripts
# generated from nvparse's grammar (rc1.0_grammar.y), valid and invalid. Each goes
# through parse_rc on both profiles; a script that parses must print back with
# rc_source to the same configuration (or be one of the setups rc_source says it has
# no RC1.0 form for). The promise: a configuration or one bounded line of
# BumpdemoError, never another exception, never a hang.

RC_CASE_SECONDS = 10  # of CPU time: a busy loop is caught, a busy machine is not blamed


@contextlib.contextmanager
def _cpu_deadline(seconds: int):  # noqa: ANN202
    """Like _deadline, on the process's CPU time (the readers do no I/O)."""
    def alarm(signum, frame):  # noqa: ANN001, ANN202
        raise _Hang(f"no answer within {seconds} s of CPU time")

    old = signal.signal(signal.SIGVTALRM, alarm)
    signal.setitimer(signal.ITIMER_VIRTUAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_VIRTUAL, 0)
        signal.signal(signal.SIGVTALRM, old)
_RC_REGISTERS = ("tex0", "tex1", "tex2", "tex3", "col0", "col1", "spare0", "spare1",
                 "const0", "const1", "fog", "zero", "one", "discard")
_RC_WORDS = (*_RC_REGISTERS, "final_product", "color_sum", "expand", "half_bias",
             "unsigned", "unsigned_invert", "sum", "mux", "rgb", "alpha", "out.rgb",
             "out.a", "lerp", "clamp_color_sum", "bias_by_negative_one_half_scale_by_two",
             "bias_by_negative_one_half", "scale_by_one_half", "scale_by_two",
             "scale_by_four", "!!RC1.0", "{", "}", "(", ")", ";", ",", ".", "*", "-", "+",
             "=", "0.5", "-1", ".25", "1.", "1e999", "9" * 400, "#", "//", "/*", "*/",
             "\ufeff", "\0", "\r\n", "é", "tex0.rgb", "spare0.a", "col1.b")


def rc_seed_scripts() -> dict[str, str]:
    """The shipped RC1.0 examples, the mutations' starting points."""
    folder = Path(__file__).resolve().parent.parent / "assets" / "combiners"
    return {p.name: p.read_text() for p in sorted(folder.glob("*.rc"))}


_RC_SANE = ("tex0", "tex1", "col0", "col1", "spare0", "spare1", "const0", "const1", "zero",
            "one")
_rc_sane = [False]  # the case being generated reads only registers that are always valid
_rc_sizes = [(1000, 50_000, 400_000)]  # how often a repeated piece comes (huge cases)


def _rc_register(rng: random.Random, final: bool = False) -> str:
    if _rc_sane[0]:
        return rng.choice(_RC_SANE)
    name = rng.choice(_RC_REGISTERS + (("final_product", "color_sum") if final else ()))
    return name + rng.choice(("", "", "", ".rgb", ".a", ".b"))


def _rc_general_input(rng: random.Random) -> str:
    reg = _rc_register(rng)
    form = rng.randrange(8)
    return [reg, f"-{reg}", f"expand({reg})", f"-expand({reg})", f"half_bias({reg})",
            f"-half_bias({reg})", f"unsigned({reg})", f"unsigned_invert({reg})"][form]


def _rc_final_input(rng: random.Random) -> str:
    reg = _rc_register(rng, final=True)
    return rng.choice((reg, f"unsigned({reg})", f"unsigned_invert({reg})"))


def _rc_op(rng: random.Random, kind: str) -> str:
    dest = rng.choice(("discard", "spare0", "spare1", "tex0", "tex1", "discard",
                       _rc_register(rng) if not _rc_sane[0] else "discard"))
    if kind in ("sum", "mux"):
        return f"{dest} = {kind}();"
    x = _rc_general_input(rng)
    if kind == "one":
        return f"{dest} = {x};"
    return f"{dest} = {x} {'.' if kind == 'dot' else '*'} {_rc_general_input(rng)};"


def _rc_constant(rng: random.Random) -> str:
    values = ", ".join(rng.choice(("0", "1", "0.5", ".25", "-1", "2.", "+0.75"))
                       for _ in range(4))
    return f"const{rng.randrange(2)} = ({values});"


def rc_generate(rng: random.Random) -> str:
    """A script from nvparse's grammar: its productions picked at random, their operands
    random registers (so that many are valid and many break one of nvparse's checks)."""
    _rc_sane[0] = rng.random() < 0.5
    lines = ["!!RC1.0"]
    lines += [_rc_constant(rng) for _ in range(rng.choice((0, 0, 1, 2)))]
    for _ in range(rng.choice((0, 1, 1, 2, 3, 8, 9))):
        body = [_rc_constant(rng) for _ in range(rng.choice((0, 0, 0, 1, 2)))]
        for designator in rng.sample(("rgb", "alpha"), rng.choice((1, 1, 2))):
            function = rng.choice((("dot", "dot"), ("dot", "mul"), ("mul", "dot"), ("dot",),
                                   ("mul", "mul"), ("mul", "mul", "mux"),
                                   ("mul", "mul", "sum"), ("mul",), ("one",),
                                   ("one", "one", "sum")))
            ops = [_rc_op(rng, kind) for kind in function]
            if rng.random() < 0.4:
                ops.append(rng.choice(("bias_by_negative_one_half_scale_by_two();",
                                       "bias_by_negative_one_half();", "scale_by_one_half();",
                                       "scale_by_two();", "scale_by_four();")))
            body.append(f"{designator} {{ {' '.join(ops)} }}")
        lines.append("{ " + " ".join(body) + " }")
    final = []
    if rng.random() < 0.3:
        final.append("clamp_color_sum();")
    if rng.random() < 0.5:
        final.append(f"final_product = {_rc_final_input(rng)} * {_rc_final_input(rng)};")
        if rng.random() < 0.5:
            final.reverse()
    f = [_rc_final_input(rng) for _ in range(4)]
    rgb = rng.choice((f"lerp({f[0]}, {f[1]}, {f[2]}) + {f[3]}", f"{f[3]} + lerp({f[0]}, "
                      f"{f[1]}, {f[2]})", f"lerp({f[0]}, {f[1]}, {f[2]})", f"{f[0]} * {f[1]}",
                      f"{f[0]} * {f[1]} + {f[3]}", f[3], f"{f[0]} + {f[3]}"))
    functions = [f"out.rgb = {rgb};", f"out.a = {_rc_final_input(rng)};"]
    rng.shuffle(functions)
    final += functions[:rng.choice((1, 2, 2))]
    lines += final
    return "\n".join(lines) + "\n"


def _rc_tokens(text: str) -> list[str]:
    return text.replace("(", " ( ").replace(")", " ) ").replace(";", " ; ").split(" ")


def rc_mutate(text: str, rng: random.Random) -> tuple[str, str]:
    """(mutation name, ``text`` damaged the way a hand-edited or hostile script is)."""
    mutation = rng.choice(("flip_char", "delete_span", "duplicate_span", "insert_word",
                           "swap_words", "truncate", "repeat_huge", "deep_nesting",
                           "odd_number", "line_endings", "drop_punctuation"))
    n = len(text)
    i, j = sorted((rng.randrange(n + 1), rng.randrange(n + 1)))
    if mutation == "flip_char":
        chars = list(text)
        for _ in range(rng.randint(1, 4)):
            chars[rng.randrange(n)] = chr(rng.choice((rng.randrange(32, 127),
                                                      rng.randrange(0, 0x3000))))
        return mutation, "".join(chars)
    if mutation == "delete_span":
        return mutation, text[:i] + text[j:]
    if mutation == "duplicate_span":
        return mutation, text[:j] + text[i:j] + text[j:]
    if mutation == "insert_word":
        return mutation, text[:i] + f" {rng.choice(_RC_WORDS)} " + text[i:]
    if mutation == "swap_words":
        words = _rc_tokens(text)
        a, b = rng.randrange(len(words)), rng.randrange(len(words))
        words[a], words[b] = words[b], words[a]
        return mutation, " ".join(words)
    if mutation == "truncate":
        return mutation, text[:i]
    if mutation == "repeat_huge":
        piece = text[i:i + rng.randint(1, 40)] or "{"
        return mutation, text[:i] + piece * rng.choice(_rc_sizes[0]) + text[i:]
    if mutation == "deep_nesting":
        opener = rng.choice(("{", "(", "-", "unsigned(", "rgb {", "/*", "//"))
        return mutation, text[:i] + opener * (rng.choice(_rc_sizes[0]) // 2) + text[i:]
    if mutation == "odd_number":
        number = rng.choice(("1e999", "9" * 400, "-0", "nan", "inf", "0x10", "1.5.5", "--1",
                             "+-1", "." * 3, "1" * 20000))
        return mutation, re_sub_number(text, number, rng)
    if mutation == "line_endings":
        return mutation, text.replace("\n", rng.choice(("\r\n", "\r", "\u2028", "\f", "")))
    words = _rc_tokens(text)
    drop = rng.choice((";", "(", ")", "{", "}", ",", "="))
    return mutation, " ".join(w for w in words if w != drop or rng.random() < 0.5)


def re_sub_number(text: str, number: str, rng: random.Random) -> str:
    import re

    spots = [m.span() for m in re.finditer(r"\d+\.?\d*", text)]
    if not spots:
        return text + number
    a, b = rng.choice(spots)
    return text[:a] + number + text[b:]


def try_rc(text: str) -> tuple[str, str]:
    """(outcome, detail) of one script through parse_rc and rc_source, both profiles."""
    from bumpdemo.combiners import GEFORCE3, GEFORCE256, CombinerError, rc_source
    from bumpdemo.readers import parse_rc

    kinds = []
    for profile in (GEFORCE3, GEFORCE256):
        try:
            with _cpu_deadline(RC_CASE_SECONDS):
                config = parse_rc(text, profile=profile)
                try:
                    printed = rc_source(config)
                except CombinerError as exc:
                    if "has no RC1.0 form" not in str(exc):
                        return "broken", f"rc_source: {exc}"
                    kinds.append("parsed")
                    continue
                again = parse_rc(printed, profile=profile)
        except BumpdemoError as exc:
            message = str(exc)
            if not message or "\n" in message or len(message) > 400:
                return "broken", f"error is not one bounded line: {message[:200]!r}"
            kinds.append("refused")
            continue
        except _Hang as exc:
            return "broken", f"hang: {exc}"
        except Exception as exc:  # noqa: BLE001  # exactly what the promise forbids
            return "broken", f"{type(exc).__name__}: {str(exc)[:200]}"
        if again != config:
            return "broken", "rc_source did not print back to the same configuration"
        kinds.append("parsed")
    return kinds[0], ""


@dataclass
class RCFigures:
    cases: int
    seed: int
    outcomes: Counter
    sources: Counter
    broken: list[tuple[str, str, str]]
    seconds: float

    def lines(self) -> list[str]:
        out = [f"fuzz rc: {self.cases} RC1.0 cases (seed {self.seed}) in {self.seconds:.1f} s",
               "fuzz rc: outcomes " + ", ".join(f"{k} {v}" for k, v in
                                                 sorted(self.outcomes.items())),
               "fuzz rc: sources " + ", ".join(f"{k} {v}" for k, v in
                                                sorted(self.sources.items()))]
        out += [f"fuzz rc: BROKEN {source}: {detail}" for source, detail, _ in self.broken[:20]]
        return out


def run_rc_cases(count: int, seed: int, keep: Path | None = None, huge: bool = True
                 ) -> RCFigures:
    """``count`` RC1.0 cases from ``seed``: half generated from the grammar, half mutated
    (shipped examples and generated scripts); ``huge=False`` keeps repeated pieces to
    thousands (the suite's quick sample) instead of up to 16 MB."""
    _rc_sizes[0] = (1000, 50_000, 400_000) if huge else (100, 1000, 4000)
    rng = random.Random(seed)
    seeds = rc_seed_scripts()
    outcomes: Counter = Counter()
    sources: Counter = Counter()
    broken = []
    started = time.perf_counter()
    for k in range(count):
        if rng.random() < 0.5:
            source, text = "grammar", rc_generate(rng)
        else:
            base = seeds[rng.choice(sorted(seeds))] if rng.random() < 0.5 else rc_generate(rng)
            mutation, text = rc_mutate(base, rng)
            source = f"mutation {mutation}"
        sources[source] += 1
        kind, detail = try_rc(text)
        outcomes[kind] += 1
        if kind == "broken":
            broken.append((source, detail, text))
            if keep is not None:
                keep.mkdir(parents=True, exist_ok=True)
                (keep / f"rc{k:05d}.rc").write_text(text, errors="surrogatepass")
    return RCFigures(count, seed, outcomes, sources, broken, time.perf_counter() - started)


# ------------------------------------------------------------------ C source (--kind c)
# The C reader (bumpdemo.readers): mutations of the shipped examples and of
# printed configurations, and texts generated from the calls' grammar, each read with
# random constants=, variables=, aliases= and profile. The promise: a configuration
# (which c_source() prints and parse_c() reads back to the same one) or a one-line
# BumpdemoError of bounded length; never another exception, never a hang.

C_CASE_SECONDS = 5
_C_HOSTILE = ["1/0", "1e999", "1e999*0", "-1e999", "0xFFFFFFFF*0xFFFFFFFF*0xFFFFFFFF",
              "9" * 400, "0x" + "F" * 40, "(" * 300 + "1" + ")" * 300, "- " * 300 + "1",
              "1f", "08", "1 % 0", "1 << 99", "~1.5", "(GLenum)1e30", "nan", "'a'", '"s"',
              "GL_ZERO +", ")", "{", "}", ";", "", "\\", "/*", "#", "\u00e9", "0x8536u",
              "2.0f", ".5", "1e-3f", "(GLfloat[]){1/0,0,0,1}", "{1,2}", "&c[0]", "c"]


def _c_names(rng: random.Random) -> str:
    from bumpdemo.readers.combiner_calls import GL_NAMES

    return rng.choice(sorted(GL_NAMES))


def _c_expression(rng: random.Random, depth: int = 0) -> str:
    roll = rng.random()
    if depth > 3 or roll < 0.35:
        return _c_names(rng)
    if roll < 0.5:
        return rng.choice(["0", "1", "2", "0.5f", "1.0f", "0x852E", "34094", "-1", "3"])
    if roll < 0.6:
        return rng.choice(_C_HOSTILE)
    if roll < 0.8:
        op = rng.choice(["+", "-", "*", "/", "%", "|", "&", "<<", "==", "&&"])
        return f"{_c_expression(rng, depth + 1)} {op} {_c_expression(rng, depth + 1)}"
    if roll < 0.9:
        return f"({_c_expression(rng, depth + 1)})"
    return f"(GLenum){_c_expression(rng, depth + 1)}"


def _c_vector(rng: random.Random) -> str:
    roll = rng.random()
    items = ", ".join(_c_expression(rng, 2) if rng.random() < 0.3 else f"{rng.random():.3f}f"
                      for _ in range(rng.choice([1, 3, 4, 4, 4, 5])))
    if roll < 0.4:
        return "{" + items + "}"
    if roll < 0.7:
        return "(const GLfloat[4]){" + items + "}"
    return rng.choice(["c", "&c[0]", "light", "tint", "params", "(const GLfloat *)c"])


def _c_call(rng: random.Random) -> str:
    from bumpdemo.readers.combiner_calls import SIGNATURES

    name = rng.choice(sorted(SIGNATURES))
    args = []
    for param in SIGNATURES[name]:
        args.append(_c_vector(rng) if param == "params" else _c_expression(rng))
    if rng.random() < 0.1:
        args = args[:rng.randrange(len(args) + 1)]
    prefix = rng.choice(["", "", "", "q", "r->", "obj.", "GL::"])
    if rng.random() < 0.1:
        return f"GLCALL({name}, {', '.join(args)});"
    if rng.random() < 0.1:
        return f"rc::call({', '.join(args)});"
    return f"{prefix}{name}({', '.join(args)});"


def c_structured(rng: random.Random) -> str:
    """A text from the grammar: calls, arrays, #define, if/else, other statements."""
    lines = ["static const GLfloat c[4] = {" + ", ".join(
        rng.choice(["0.5f", "1", "1/0", "1e999", "0x7FFFFFFF"]) for _ in range(4)) + "};"]
    for _ in range(rng.randrange(1, 30)):
        roll = rng.random()
        if roll < 0.6:
            lines.append(_c_call(rng))
        elif roll < 0.7:
            lines.append(f"#define {rng.choice(['N', 'STAGE', 'X', 'c'])} {_c_expression(rng)}")
        elif roll < 0.8:
            cond = rng.choice(["power > 8", "useFog", "1", "0", "N", "1/0", "unknownVar"])
            lines.append(f"if ({cond}) {{ {_c_call(rng)} }} else {_c_call(rng)}")
        elif roll < 0.85:
            lines.append(rng.choice(["for (;;) {}", "while (x) x--;", "switch (x) {}",
                                     "goto end;", "do {} while (0);", "#ifdef _WIN32",
                                     "#endif", "#if N > 1", "#else"]))
        else:
            lines.append(rng.choice(["int i = 0;", "glBindTexture(GL_TEXTURE_2D, t);",
                                     "void f(void) {", "}", "return;", "x = y;"]))
    return "\n".join(lines)


def c_seed_texts() -> list[str]:
    """The shipped C examples and every shipped example printed back as C."""
    from bumpdemo.combiners import c_source
    from bumpdemo.maps.assets import asset_path
    from bumpdemo.readers import parse_c, parse_rc

    texts = []
    for path in sorted(asset_path("combiners").iterdir()):
        text = path.read_text()
        texts.append(text)
        try:
            config = parse_rc(text) if path.suffix == ".rc" else parse_c(text)
            texts.append(c_source(config))
        except BumpdemoError:
            pass
    return texts


def c_mutate(text: str, rng: random.Random) -> tuple[str, str]:
    """``text`` damaged one way (its name and the result)."""
    kind = rng.choice(["delete", "duplicate", "insert", "hostile", "truncate", "repeat",
                       "swap"])
    n = len(text)
    i, j = sorted((rng.randrange(n + 1), rng.randrange(n + 1)))
    if kind == "delete":
        return kind, text[:i] + text[j:]
    if kind == "duplicate":
        return kind, text[:j] + text[i:j] * rng.randrange(1, 4) + text[j:]
    if kind == "insert":
        junk = rng.choice(["(", ")", "{", "}", ";", ",", '"', "'", "/*", "*/", "//", "\\\n",
                           "#define GL_ZERO 1/0\n", "if (", "else ", "for", "\n#if 0\n",
                           "\n#endif\n", "\x00", "\u2028", "0x", "e+", "->", "::"])
        return kind, text[:i] + junk + text[i:]
    if kind == "hostile":
        numbers = [m.span() for m in re.finditer(r"\b(?:GL_\w+|\d[\w.]*)", text)]
        if numbers:
            a, b = rng.choice(numbers)
            return kind, text[:a] + rng.choice(_C_HOSTILE) + text[b:]
        return kind, text
    if kind == "truncate":
        return kind, text[:i]
    if kind == "repeat":
        return kind, text[:i] + rng.choice("({-!\"\\/*#;") * rng.choice([10, 300, 3000]) + text[i:]
    words = text.split(" ")
    if len(words) > 2:
        a, b = rng.randrange(len(words)), rng.randrange(len(words))
        words[a], words[b] = words[b], words[a]
    return kind, " ".join(words)


def _c_api(rng: random.Random) -> dict[str, object]:
    """Random keyword arguments for read_c, hostile ones among them."""
    from bumpdemo.combiners import GEFORCE3, GEFORCE256

    kwargs: dict[str, object] = {"profile": rng.choice([GEFORCE3, GEFORCE256])}
    roll = rng.random()
    if roll < 0.5:
        kwargs["constants"] = {"light": (0.5, 0.5, 0.5, 1.0), "tint": (1, 0, 0, 1)}
    elif roll < 0.6:
        kwargs["constants"] = rng.choice([5, {"k": "abcd"}, {"k": None}, {"k": 5},
                                          {"k": [10**400, 0, 0, 1]}, {"k": "1234"},
                                          {"k": [float("nan")] * 4}, {"k": [float("inf")] * 4},
                                          {"k": []}, {"k": range(10**9)}, {1: (1, 1, 1, 1)}])
    if rng.random() < 0.5:
        kwargs["variables"] = rng.choice([{"power": 10, "useFog": 0, "x": 1}, {"N": 2},
                                          {"power": float("nan")}, {"x": 10**400}, 7,
                                          {"x": "1"}])
    if rng.random() < 0.3:
        kwargs["aliases"] = rng.choice([{"rc::call": "glCombinerInputNV"},
                                        {"rc::call": "glBogus"}, {"": "glEnable"}, 3])
    return kwargs


def try_c(text: str, kwargs: dict[str, object]) -> Outcome:
    """One read of ``text``: "ok", "error" (a one-line BumpdemoError) or "broken"."""
    from bumpdemo.combiners import c_source
    from bumpdemo.readers import parse_c, read_c

    try:
        with _deadline(C_CASE_SECONDS):
            parsed = read_c(text, **kwargs)  # type: ignore[arg-type]
            back = parse_c(c_source(parsed.config), profile=parsed.config.profile)
    except BumpdemoError as exc:
        message = str(exc)
        if "\n" in message or len(message) > 600 or not message:
            return Outcome("broken", f"a bad message ({len(message)} chars): {message[:200]!r}")
        return Outcome("error", "")
    except _Hang as exc:
        return Outcome("broken", f"hang: {exc}")
    except Exception as exc:  # noqa: BLE001 - the promise is that nothing else escapes
        return Outcome("broken", f"{type(exc).__name__}: {str(exc)[:200]}")
    if back != parsed.config:
        return Outcome("broken", "c_source() did not read back to the same configuration")
    return Outcome("ok", "")


def run_c_cases(count: int, seed: int, keep: Path | None = None) -> Figures:
    """``count`` C cases from ``seed`` (half mutated examples, half generated)."""
    rng = random.Random(seed)
    seeds = c_seed_texts()
    outcomes: Counter = Counter()
    mutations: Counter = Counter()
    broken = []
    started = time.perf_counter()
    for k in range(count):
        if rng.random() < 0.5:
            kind, text = c_mutate(rng.choice(seeds), rng)
            for _ in range(rng.randrange(3)):
                kind, text = c_mutate(text, rng)
        else:
            kind, text = "structured", c_structured(rng)
        mutations[kind] += 1
        result = try_c(text, _c_api(rng))
        outcomes[result.kind] += 1
        if result.kind == "broken":
            broken.append(("c", kind, result.detail))
            if keep is not None:
                keep.mkdir(parents=True, exist_ok=True)
                (keep / f"{k:05d}-{kind}.c").write_text(text, errors="replace")
    return Figures(count, seed, outcomes, mutations, broken, time.perf_counter() - started)


# ------------------------------------------------------------------ nvparse TS1.0 scripts

TS_CASE_SECONDS = 10
_TS_WORDS = ("tex0", "tex1", "tex2", "tex3", "expand", "GEQUAL_TO_ZERO", "LESS_THAN_ZERO",
             "!!TS1.0", "(", ")", ";", ",", "0.5", "-1", ".25", "1.", "1e9", "9" * 300, "#",
             "//", "/*", "*/", "\ufeff", "\0", "\r\n", "é", "{", "texture_2dd", "nop")


def ts_generate(rng: random.Random) -> str:
    """A script from nvparse's TS1.0 grammar: 1 to 5 instructions, arguments mostly right."""
    from bumpdemo.readers.ts10_parser import INSTRUCTIONS

    names = sorted(INSTRUCTIONS)
    lines = ["!!TS1.0"]
    follow = None  # the next instruction of a group begun, most times taken
    for unit in range(rng.randrange(1, 6)):
        name = follow if follow and rng.random() < 0.9 else rng.choice(names)
        inst = INSTRUCTIONS[name]
        follow = None
        if inst.position + 1 < inst.group_size:
            stem = name.rsplit("_", 1)[0]
            follow = f"{stem}_{inst.position + 2}of{inst.group_size}"
        elif unit == 0 and rng.random() < 0.7:
            inst = INSTRUCTIONS[rng.choice(["texture_2d", "texture_cube_map", "nop"])]
        tex = f"tex{rng.randrange(max(1, unit)) if rng.random() < 0.9 else rng.randrange(4)}"
        if inst.args in ("mapped", "mapped_eye") and rng.random() < 0.5:
            tex = f"expand({tex})"
        numbers = [repr(round(rng.uniform(-4, 4), rng.randrange(5))) for _ in range(6)]
        args = {"": [], "cull": [rng.choice(("GEQUAL_TO_ZERO", "LESS_THAN_ZERO"))
                                 for _ in range(4)],
                "tex": [tex], "offset": [tex, *numbers[:4]], "offset_scale": [tex, *numbers],
                "mapped": [tex], "mapped_eye": [tex, *numbers[:3]]}[inst.args]
        lines.append(f"{inst.name}({', '.join(args)});")
    return "\n".join(lines) + "\n"


def ts_mutate(text: str, rng: random.Random) -> tuple[str, str]:
    """(mutation, text): a word inserted, a piece cut or repeated, a character flipped."""
    pos = rng.randrange(len(text) + 1)
    kind = rng.choice(("insert", "cut", "repeat", "flip"))
    if kind == "insert":
        return kind, text[:pos] + rng.choice(_TS_WORDS) + text[pos:]
    end = min(len(text), pos + rng.randrange(1, 30))
    if kind == "cut":
        return kind, text[:pos] + text[end:]
    if kind == "repeat":
        return kind, text[:pos] + text[pos:end] * rng.choice((2, 10, 1000)) + text[end:]
    if pos >= len(text):
        return kind, text
    return kind, text[:pos] + chr(rng.randrange(1, 0x250)) + text[pos + 1:]


def _ts_case(check: Callable[[], tuple[str, str]], longest: int) -> tuple[str, str]:
    """``check``'s (outcome, detail) within the case's CPU time; a BumpdemoError is
    "refused" when it is one line of at most ``longest`` characters, else "broken", as is
    a hang or any other exception."""
    try:
        with _cpu_deadline(TS_CASE_SECONDS):
            return check()
    except BumpdemoError as exc:
        message = str(exc)
        if not message or "\n" in message or len(message) > longest:
            return "broken", f"error is not one bounded line: {message[:200]!r}"
        return "refused", ""
    except _Hang as exc:
        return "broken", f"hang: {exc}"
    except Exception as exc:  # noqa: BLE001 - exactly what the promise forbids
        return "broken", f"{type(exc).__name__}: {str(exc)[:200]}"


def try_ts(text: str) -> tuple[str, str]:
    """(outcome, detail) of one script: parse_ts, then ts_source and the C printer read
    back ("parsed"), or one bounded line ("refused"); anything else is "broken"."""
    from bumpdemo.combiners import CombinerError
    from bumpdemo.readers import parse_ts, read_pipeline_c
    from bumpdemo.texture_shaders.ts_printer import effective, ts_gl_calls, ts_source

    def check() -> tuple[str, str]:
        state = parse_ts(text).state
        if read_pipeline_c("\n".join(ts_gl_calls(state))).texture_shaders != state:
            return "broken", "ts_gl_calls did not read back to the same state"
        try:
            printed = ts_source(state)
        except CombinerError as exc:
            if "\n" in str(exc):
                return "broken", f"ts_source: {str(exc)[:200]!r}"
            return "parsed", ""
        if effective(parse_ts(printed, None).state) != effective(
                type(state)(False, state.stages)):
            return "broken", "ts_source did not print back to the same state"
        return "parsed", ""

    return _ts_case(check, 400)


def try_ts_c(text: str) -> tuple[str, str]:
    """(outcome, detail) of C texture-shader calls through read_pipeline_c: a state that
    prints back to itself ("parsed"), or one bounded line ("refused")."""
    from bumpdemo.readers import read_pipeline_c
    from bumpdemo.texture_shaders.ts_printer import ts_gl_calls

    def check() -> tuple[str, str]:
        state = read_pipeline_c(text, variables={"k": 1}).texture_shaders
        if read_pipeline_c("\n".join(ts_gl_calls(state))).texture_shaders != state:
            return "broken", "ts_gl_calls did not read back to the same state"
        return "parsed", ""

    return _ts_case(check, 600)


def run_ts_cases(count: int, seed: int, keep: Path | None = None) -> TSFigures:
    """``count`` texture-shader cases from ``seed``: TS1.0 scripts generated and mutated,
    and (a quarter) the C calls of a script's state, mutated as C."""
    rng = random.Random(seed)
    outcomes: Counter = Counter()
    sources: Counter = Counter()
    broken = []
    started = time.perf_counter()
    for k in range(count):
        text, source = ts_generate(rng), "grammar"
        if rng.random() < 0.25:
            kind, detail = _ts_as_c(text, rng)
            source = f"C {kind}"
            sources[source] += 1
            outcomes[detail[0]] += 1
            if detail[0] == "broken":
                broken.append((source, detail[1], text))
            continue
        if rng.random() < 0.5:
            for _ in range(rng.randrange(1, 4)):
                mutation, text = ts_mutate(text, rng)
            source = f"mutation {mutation}"
        sources[source] += 1
        kind, detail = try_ts(text)
        outcomes[kind] += 1
        if kind == "broken":
            broken.append((source, detail, text))
            if keep is not None:
                keep.mkdir(parents=True, exist_ok=True)
                (keep / f"ts{k:05d}.ts").write_text(text, errors="surrogatepass")
    return TSFigures(count, seed, outcomes, sources, broken, time.perf_counter() - started)


def _ts_as_c(script: str, rng: random.Random) -> tuple[str, tuple[str, str]]:
    """A generated script's state as C calls (when it reads), damaged as C once or more."""
    from bumpdemo.readers import parse_ts
    from bumpdemo.texture_shaders.ts_printer import ts_gl_calls

    try:
        calls = ts_gl_calls(parse_ts(script).state)
    except BumpdemoError:
        calls = ["glTexEnvi(GL_TEXTURE_SHADER_NV, GL_SHADER_OPERATION_NV, GL_TEXTURE_2D);"]
    text, kind = "\n".join(calls), "calls"
    for _ in range(rng.randrange(0, 3)):
        kind, text = c_mutate(text, rng)
    return kind, try_ts_c(text)


class TSFigures(RCFigures):
    def lines(self) -> list[str]:
        return [line.replace("fuzz rc:", "fuzz ts:").replace("RC1.0", "TS1.0")
                for line in super().lines()]
# ================================================================ meshes (--kind mesh)
# Models (issue 36): OBJ (with a material library and maps) and glTF 2.0 (.gltf with a
# data URI or a .bin beside it, .glb) made here, mutated as bytes, as OBJ statements
# and as glTF JSON fields (counts, offsets, strides, types, modes, indices, URIs
# pointing out of the folder). Each goes through load_mesh (both tangent choices) with
# a memory limit of 64 MiB. The promise: a Mesh whose arrays are finite and in range
# and within the limit, or one bounded line of BumpdemoError; never another exception,
# never a hang, and nothing read outside the case's folder (every read is checked).

MESH_CASE_SECONDS = 10
MESH_MEMORY = 64 << 20
_MESH_HOSTILE_NUMBERS = [-1, 0, 1, 3, 4, 5, 6, 7, 252, 255, 256, 4097, 65535, 2**31 - 1,
                         2**31, 2**32, 2**53, 10**12, -(2**31), 1.5, 1e308, "7", None, [],
                         {}, True]
_MESH_HOSTILE_URIS = ["../outside.bin", "/etc/passwd", "file:///etc/passwd",
                      "https://example.com/x.bin", "sub/../../outside.bin", "%2e%2e/outside.bin",
                      "data:application/octet-stream;base64,!!!", "data:,abc", "", ".",
                      "nowhere.bin", "C:\\x.bin", "\0x", "outside_link.bin"]
_OBJ_HOSTILE = ["nan", "inf", "-1e999", "0", "-1", "-99999", "99999", "1/", "//", "1//",
                "a", "9" * 5000, "1e-320", "-0", "1/2/3/4", "\\", "#", "\ufeff"]


def _mesh_png() -> bytes:
    return _save(Image.new("RGB", (4, 4), (128, 128, 255)), "PNG")


def _gltf_parts(rng: random.Random) -> tuple[dict, bytes]:
    """A small glTF document (a grid of quads, indexed, with a material) and its buffer."""
    n = rng.randint(1, 4)
    x, y = np.meshgrid(np.arange(n + 1, dtype=np.float32), np.arange(n + 1, dtype=np.float32))
    p = np.stack([x.ravel(), y.ravel(), np.zeros(x.size, np.float32)], 1)
    k = (np.arange(n)[:, None] * (n + 1) + np.arange(n)).ravel()
    tri = np.concatenate([np.stack([k, k + 1, k + n + 2], 1),
                          np.stack([k, k + n + 2, k + n + 1], 1)]).astype(np.uint16)
    uv = (p[:, :2] / n).astype(np.float32)
    normal = np.tile(np.array([0, 0, 1], np.float32), (len(p), 1))
    tangent = np.tile(np.array([1, 0, 0, 1], np.float32), (len(p), 1))
    blobs = [p.tobytes(), normal.tobytes(), uv.tobytes(), tangent.tobytes(), tri.tobytes()]
    views, offset, blob = [], 0, b""
    for data in blobs:
        views.append({"buffer": 0, "byteOffset": offset, "byteLength": len(data)})
        blob += data + bytes(-len(data) % 4)
        offset = len(blob)
    count = len(p)
    accessors = [{"bufferView": 0, "componentType": 5126, "count": count, "type": "VEC3"},
                 {"bufferView": 1, "componentType": 5126, "count": count, "type": "VEC3"},
                 {"bufferView": 2, "componentType": 5126, "count": count, "type": "VEC2"},
                 {"bufferView": 3, "componentType": 5126, "count": count, "type": "VEC4"},
                 {"bufferView": 4, "componentType": 5123, "count": tri.size, "type": "SCALAR"}]
    if rng.random() < 0.3:  # a sparse accessor moving one vertex
        idx = len(blob)
        blob += np.array([0], "<u2").tobytes() + bytes(2)
        val = len(blob)
        blob += np.array([0.5, 0.5, 0.0], "<f4").tobytes()
        views += [{"buffer": 0, "byteOffset": idx, "byteLength": 2},
                  {"buffer": 0, "byteOffset": val, "byteLength": 12}]
        accessors[0]["sparse"] = {"count": 1, "indices": {"bufferView": 5, "componentType": 5123},
                                  "values": {"bufferView": 6}}
    attributes = {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2}
    if rng.random() < 0.5:
        attributes["TANGENT"] = 3
    doc = {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
           "nodes": [{"children": [1], "translation": [1, 2, 3]},
                     {"mesh": 0, "rotation": [0, 0, 0.7071, 0.7071], "scale": [2, 2, 2]}],
           "meshes": [{"primitives": [{"attributes": attributes, "indices": 4,
                                       "material": 0}]}],
           "materials": [{"normalTexture": {"index": 0, "scale": 0.5},
                          "pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}],
           "textures": [{"source": 0}], "images": [{"uri": "map.png"}],
           "accessors": accessors, "bufferViews": views,
           "buffers": [{"byteLength": len(blob)}]}
    return doc, blob


def _glb_bytes(doc: dict, blob: bytes) -> bytes:
    import json

    text = json.dumps(doc).encode()
    text += b" " * (-len(text) % 4)
    blob += bytes(-len(blob) % 4)
    body = (struct.pack("<II", len(text), 0x4E4F534A) + text
            + struct.pack("<II", len(blob), 0x004E4942) + blob)
    return struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body


def mesh_seed(rng: random.Random) -> tuple[str, dict[str, bytes]]:
    """A valid model: (its kind, {file name: bytes}) with the files it names."""
    import base64
    import json

    kind = rng.choice(["obj", "gltf-embedded", "gltf-external", "glb"])
    files = {"map.png": _mesh_png()}
    if kind == "obj":
        n = rng.randint(1, 4)
        lines = ["mtllib m.mtl", "o grid"]
        lines += [f"v {i} {j} 0" for j in range(n + 1) for i in range(n + 1)]
        lines += [f"vt {i / n} {j / n}" for j in range(n + 1) for i in range(n + 1)]
        lines += ["vn 0 0 1", "usemtl a", "g g"]
        for j in range(n):
            for i in range(n):
                a = j * (n + 1) + i + 1
                corners = (a, a + 1, a + n + 2, a + n + 1)
                if rng.random() < 0.3:  # negative indices
                    total = (n + 1) ** 2
                    corners = tuple(c - total - 1 for c in corners)
                lines.append("f " + " ".join(f"{c}/{c}/1" for c in corners))
        files["model.obj"] = ("\n".join(lines) + "\n").encode()
        files["m.mtl"] = b"newmtl a\nmap_Kd map.png\nbump -bm 0.5 map.png\nnorm map.png\n"
        return kind, files
    doc, blob = _gltf_parts(rng)
    if kind == "glb":
        files["model.glb"] = _glb_bytes(doc, blob)
    elif kind == "gltf-external":
        doc["buffers"][0]["uri"] = "model.bin"
        files["model.bin"] = blob
        files["model.gltf"] = json.dumps(doc).encode()
    else:
        doc["buffers"][0]["uri"] = ("data:application/octet-stream;base64,"
                                    + base64.b64encode(blob).decode())
        files["model.gltf"] = json.dumps(doc).encode()
    return kind, files


def _json_paths(node: object, path: tuple = ()) -> list[tuple]:
    """Every (key path) to a value in a JSON tree, the buffers' data URIs left whole."""
    out = [path] if path else []
    if isinstance(node, dict):
        for key, value in node.items():
            out += _json_paths(value, path + (key,))
    elif isinstance(node, list):
        for k, value in enumerate(node):
            out += _json_paths(value, path + (k,))
    return out


def _set(doc: object, path: tuple, value: object) -> None:
    for key in path[:-1]:
        doc = doc[key]  # type: ignore[index]
    doc[path[-1]] = value  # type: ignore[index]


def gltf_mutate(doc: dict, rng: random.Random) -> str:
    """Change ``doc`` in place one hostile way; the mutation's name."""
    paths = _json_paths(doc)
    roll = rng.random()
    if roll < 0.45:
        path = rng.choice([p for p in paths if not isinstance(p[-1], str) or p[-1] != "uri"])
        _set(doc, path, rng.choice(_MESH_HOSTILE_NUMBERS))
        return "gltf field"
    if roll < 0.6:
        uris = [p for p in paths if p[-1] == "uri"] or [("buffers", 0, "uri")]
        path = rng.choice(uris)
        _set(doc, path, rng.choice(_MESH_HOSTILE_URIS))
        return "gltf uri"
    if roll < 0.7:
        path = rng.choice(paths)
        parent = doc
        for key in path[:-1]:
            parent = parent[key]
        if isinstance(parent, dict):
            del parent[path[-1]]
        elif isinstance(parent, list):
            parent.pop(path[-1])
        return "gltf delete"
    if roll < 0.8:
        prim = doc["meshes"][0]["primitives"][0]
        prim["mode"] = rng.choice([0, 1, 2, 3, 5, 6, 7, -1])
        return "gltf mode"
    if roll < 0.9:
        doc["nodes"][1]["children"] = rng.choice([[0], [1], [5], [-1], "x", [0, 1]])
        return "gltf nodes"
    acc = doc["accessors"][rng.randrange(len(doc["accessors"]))]
    acc["count"] = rng.choice([2**31, 10**9, 10**15, 0, -5, acc.get("count", 1) + 1])
    return "gltf count"


def obj_mutate(text: bytes, rng: random.Random) -> str | bytes:
    lines = text.split(b"\n")
    roll = rng.random()
    k = rng.randrange(len(lines))
    if roll < 0.4:
        tokens = lines[k].split(b" ")
        if len(tokens) > 1:
            tokens[rng.randrange(1, len(tokens))] = rng.choice(_OBJ_HOSTILE).encode()
        lines[k] = b" ".join(tokens)
    elif roll < 0.55:
        lines.insert(k, rng.choice([b"l 1 2", b"p 1", b"f 1", b"f", b"mtllib ../outside.mtl",
                                    b"mtllib /etc/passwd", b"usemtl nothing", b"curv 0 1 1 2",
                                    b"v", b"vt", b"vn 0 0 0", b"f 1/1/1/1 2 3"]))
    elif roll < 0.7:
        lines = lines[:k] + lines[k:k + 1] * rng.choice([2, 100, 5000]) + lines[k + 1:]
    else:
        del lines[k]
    return b"\n".join(lines)


def make_mesh_case(rng: random.Random) -> tuple[str, str, dict[str, bytes]]:
    """(seed kind, mutation, {file name: bytes})."""
    import json

    kind, files = mesh_seed(rng)
    model = next(n for n in files if n.startswith("model.") and not n.endswith(".bin"))
    roll = rng.random()
    if roll < 0.3:
        mutation = rng.choice(["flip_bytes", "truncate", "insert_junk", "duplicate_slice"])
        target = rng.choice([n for n in files if n != "map.png"])
        files[target] = MUTATIONS[mutation](files[target], rng)
        return kind, f"bytes {mutation}", files
    if kind == "obj":
        if rng.random() < 0.3:
            files["m.mtl"] = rng.choice([b"newmtl a\nmap_Kd ../outside.png\n",
                                         b"newmtl a\nmap_Kd /etc/hostname\n",
                                         b"newmtl a\nbump -bm nan map.png\n",
                                         b"newmtl a\nnorm -o 1 2 3\n",
                                         b"newmtl a\nmap_Kd missing.png\n"])
            return kind, "mtl", files
        files[model] = obj_mutate(files[model], rng)  # type: ignore[assignment]
        return kind, "obj statement", files
    if kind == "glb":
        data = files[model]
        (jlen,) = struct.unpack_from("<I", data, 12)
        doc = json.loads(data[20:20 + jlen])
        blob = data[28 + jlen:]
        mutation = gltf_mutate(doc, rng)
        files[model] = _glb_bytes(doc, blob)
        return kind, mutation, files
    doc = json.loads(files[model])
    mutation = gltf_mutate(doc, rng)
    files[model] = json.dumps(doc).encode()
    return kind, mutation, files


def _check_mesh(mesh: object) -> str | None:
    from bumpdemo.meshes import Mesh

    if not isinstance(mesh, Mesh):
        return f"not a Mesh: {type(mesh).__name__}"
    arrays = [mesh.positions, mesh.normals, mesh.uvs, mesh.tangents]
    if any(a is not None and not np.isfinite(a).all() for a in arrays):
        return "non-finite values"
    if mesh.indices.size and (mesh.indices.min() < 0
                              or mesh.indices.max() >= mesh.vertex_count):
        return "an index out of range"
    if sum(a.nbytes for a in arrays + [mesh.indices] if a is not None) > MESH_MEMORY:
        return "arrays above the memory limit"
    if not np.allclose(np.linalg.norm(mesh.normals, axis=1), 1):
        return "normals not unit"
    return None


def try_mesh(path: Path, tangents: str) -> Outcome:
    import bumpdemo.meshes.source as mesh_source
    from bumpdemo.meshes import load_mesh

    folder = path.parent.resolve()
    reads_outside: list[str] = []
    original = mesh_source.read_input

    def watched(source, limit):  # noqa: ANN001, ANN202
        if not Path(source).resolve().is_relative_to(folder):
            reads_outside.append(str(source))
        return original(source, limit=limit)

    mesh_source.read_input = watched
    try:
        with _deadline(MESH_CASE_SECONDS), warnings.catch_warnings():
            warnings.simplefilter("error")  # a NumPy warning is a missed check
            mesh, notes = load_mesh(path, tangents=tangents, max_memory=MESH_MEMORY)
    except BumpdemoError as exc:
        text = str(exc)
        if not text or "\n" in text or len(text) > 600:
            return Outcome("broken", f"error is not one bounded line: {text[:200]!r}")
        if reads_outside:
            return Outcome("broken", f"read outside the folder: {reads_outside}")
        return Outcome("refused", text)
    except _Hang as exc:
        return Outcome("broken", f"hang: {exc}")
    except Exception as exc:  # noqa: BLE001  # exactly what the promise forbids
        return Outcome("broken", f"{type(exc).__name__}: {str(exc)[:200]}")
    finally:
        mesh_source.read_input = original
    if reads_outside:
        return Outcome("broken", f"read outside the folder: {reads_outside}")
    if any("\n" in n for n in notes):
        return Outcome("broken", "a note is not one line")
    problem = _check_mesh(mesh)
    return Outcome("broken", problem) if problem else Outcome("mesh")


def run_mesh_cases(count: int, seed: int, folder: Path, keep: Path | None = None) -> Figures:
    """``count`` model cases from ``seed`` in ``folder`` (two loads each: the file's
    tangents and MikkTSpace's)."""
    rng = random.Random(seed)
    outcomes: Counter = Counter()
    mutations: Counter = Counter()
    broken = []
    started = time.perf_counter()
    (folder / "outside.bin").write_bytes(bytes(4096))  # what an escaping URI would find
    (folder / "outside.mtl").write_bytes(b"newmtl a\n")
    (folder / "outside.png").write_bytes(_mesh_png())
    for k in range(count):
        kind, mutation, files = make_mesh_case(rng)
        mutations[mutation] += 1
        case = folder / f"case{k:05d}"
        case.mkdir()
        for name, data in files.items():
            (case / name).write_bytes(data)
        if rng.random() < 0.05:
            (case / "outside_link.bin").symlink_to(folder / "outside.bin")
        model = next(case / n for n in files if n.startswith("model.") and n != "model.bin")
        for tangents in ("file", "mikktspace"):
            result = try_mesh(model, tangents)
            outcomes[result.kind] += 1
            if result.kind == "broken":
                broken.append((kind, mutation, result.detail))
                if keep is not None:
                    shutil.copytree(case, keep / case.name, dirs_exist_ok=True)
        shutil.rmtree(case)
    return Figures(count, seed, outcomes, mutations, broken, time.perf_counter() - started)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--cases", type=int, default=3000)
    parser.add_argument("--seed", type=int, default=12)
    parser.add_argument("--keep", type=Path, default=None,
                        help="save the files that broke the promise here")
    parser.add_argument("--kind", choices=["images", "c", "rc", "ts", "mesh"],
                        default="images",
                        help="what to fuzz: image files (default), C combiner source, "
                             "nvparse RC1.0 or TS1.0 scripts, or models (OBJ, glTF)")
    parser.add_argument("--rc", type=int, default=None, metavar="CASES",
                        help="the same as --kind rc --cases CASES")
    args = parser.parse_args(argv)
    if args.rc is not None:
        args.kind, args.cases = "rc", args.rc
    if args.kind in ("rc", "ts"):
        run = run_rc_cases if args.kind == "rc" else run_ts_cases
        rc_figures = run(args.cases, args.seed, args.keep)
        print("\n".join(rc_figures.lines()))
        return 1 if rc_figures.broken else 0
    if args.kind == "c":
        figures = run_c_cases(args.cases, args.seed, args.keep)
        print(f"fuzz: {figures.cases} C cases (seed {figures.seed}) in {figures.seconds:.1f} s")
        for line in figures.lines()[1:]:
            print(line)
        return 1 if figures.broken else 0
    if args.kind == "mesh":
        with tempfile.TemporaryDirectory(prefix="bumpdemo-fuzz-") as tmp:
            figures = run_mesh_cases(args.cases, args.seed, Path(tmp), args.keep)
        print(f"fuzz mesh: {figures.cases} model cases (seed {figures.seed}), "
              f"{sum(figures.outcomes.values())} loads in {figures.seconds:.1f} s")
        for line in figures.lines()[1:]:
            print(line.replace("fuzz:", "fuzz mesh:"))
        return 1 if figures.broken else 0
    with tempfile.TemporaryDirectory(prefix="bumpdemo-fuzz-") as tmp:
        figures = run_cases(args.cases, args.seed, Path(tmp), args.keep)
    for line in figures.lines():
        print(line)
    return 1 if figures.broken else 0


if __name__ == "__main__":
    sys.exit(main())
