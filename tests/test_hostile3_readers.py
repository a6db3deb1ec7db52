"""Issue 32 D: the C and RC1.0 readers stay linear in time and bounded in memory on
hostile texts (1 MiB here, seeded; tools/reader_limits.py runs the 16 MiB cases)."""

from __future__ import annotations

import random
import re
import time
import tracemalloc
from collections.abc import Callable

import pytest

from bumpdemo.readers import CSourceError, parse_rc, read_c

MiB = 1 << 20
SETUP = ("glCombinerInputNV(GL_COMBINER0_NV, GL_RGB, GL_VARIABLE_A_NV, GL_TEXTURE0_ARB, "
         "GL_UNSIGNED_IDENTITY_NV, GL_RGB);\nglFinalCombinerInputNV(GL_VARIABLE_D_NV, "
         "GL_SPARE0_NV, GL_UNSIGNED_IDENTITY_NV, GL_RGB);\n")
RC_TAIL = ("\nconst0 = (0.5, 0, 0, 1);\n{ rgb { spare0 = tex0 * const0; } }\n"
           "out.rgb = spare0;\nout.a = spare0;\n")


def _fill(unit: str, size: int, head: str = "", tail: str = "") -> str:
    return head + unit * ((size - len(head) - len(tail)) // len(unit)) + tail


def _read(text: str) -> object:
    try:
        if text.startswith("!!RC1.0"):
            return parse_rc(text)
        return read_c(text)
    except CSourceError as exc:
        return exc


def _cpu(text: str, tries: int = 2) -> float:
    best = float("inf")
    for _ in range(tries):
        started = time.process_time()
        _read(text)
        best = min(best, time.process_time() - started)
    return best


def _peak(text: str) -> int:
    tracemalloc.start()
    try:
        _read(text)
        return tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()


# (name, text of about `size` characters): D's reproducer and its variants.
SHAPES: dict[str, Callable[[int], str]] = {
    "x=1;": lambda size: _fill("x=1;", size),
    "int a = 1; lines": lambda size: _fill("int a = 1;\n", size),
    "empty statements": lambda size: _fill(";\n", size, head="x;"),
    "x=1; then a setup": lambda size: _fill("x=1;", size, tail="\n" + SETUP),
    "huge comment": lambda size: _fill("c", size, head="/*", tail="*/ x = 1;"),
    "line comments": lambda size: _fill("x = 1; // note\n", size),
    "rc comments": lambda size: _fill("// comment\n", size, head="!!RC1.0\n", tail=RC_TAIL),
    "rc long number": lambda size: _fill("1", size, head="!!RC1.0\nconst1 = (0.",
                                         tail=", 0, 0, 1);" + RC_TAIL),
}


@pytest.mark.parametrize("name", list(SHAPES))
def test_readers_memory_is_bounded_by_the_text(name):
    """D: 1 MiB of `x=1;` peaked at 315 MB (a tuple per token, a record per statement)."""
    text = SHAPES[name](MiB)
    assert _peak(text) < 3 * len(text) + 2 * MiB


@pytest.mark.parametrize("name", ["x=1;", "int a = 1; lines", "rc comments"])
def test_readers_time_is_linear_and_small(name):
    one, two = (SHAPES[name](size) for size in (MiB, 2 * MiB))
    first, second = _cpu(one), _cpu(two)
    assert second / max(first, 0.02) < 3, (first, second)
    assert second < 1.5, second  # was 7 s of CPU for the 2 MiB of `x=1;`


@pytest.mark.parametrize("unit", ["#ifdef GL_ARB_multitexture\n", "goto done;\n"])
def test_nested_ifdefs_and_gotos_are_linear(unit):
    """The #if region was recomputed over every open #if (56 s for 1 MiB of #ifdef), and
    every goto scanned the whole text for a combiner call."""
    small, large = (_fill(unit, size) for size in (MiB // 16, MiB // 8))
    first, second = _cpu(small, tries=3), _cpu(large, tries=3)
    assert second / max(first, 0.02) < 3, (first, second)


def test_the_statements_skipped_read_as_before():
    """A run of plain statements is one token; its statements are written out on demand,
    in order, with their lines, as one by one."""
    parsed = read_c("x = 1;\n" * 5000 + "glEnable(GL_BLEND);\n" + SETUP)
    ignored = parsed.ignored
    assert len(ignored) == 5001 and parsed.calls == 2
    assert ignored[0].text == "x = 1" and ignored[0].line == 1
    assert ignored[4999].line == 5000 and ignored[-1].text == "glEnable(GL_BLEND)"
    assert [s.line for s in ignored[1020:1030:3]] == [1021, 1024, 1027, 1030]
    assert list(ignored) == list(ignored[:]) and ignored == tuple(ignored)
    assert parsed.ignored_lines(limit=3) == "1, 2, 3 and 4998 more"
    with pytest.raises(IndexError):
        ignored[5001]


def test_a_seeded_mix_of_runs_and_real_statements_reads_the_same_as_one_by_one():
    """The same text with and without runs of plain statements (an empty macro after
    each ';' keeps every statement out of a run): the same setup, calls, skipped lines."""
    rnd = random.Random(32)
    pieces = ["x = 1;", "y = (2);", "if (k) z = 3;", "int a[2] = {1, 2};", "{ w = 4; }",
              "s = 'a';", "/* c */ v = 6; // d", "#define M 5\n", "m = M;", ";", SETUP,
              "goto out;", "else q = 7;", "u = (8; 9);", "} r = 0;"]
    for _ in range(40):
        plain = "\n" + "\n".join(rnd.choice(pieces) * rnd.randint(1, 30)
                                 for _ in range(rnd.randint(1, 12)))
        apart = "#define NORUN" + plain.replace(";", "; NORUN ")  # the same lines
        results = []
        for text in (plain, apart):
            try:
                parsed = read_c(text, variables={"k": 1})
                results.append((parsed.config, parsed.calls, len(parsed.ignored),
                                [s.line for s in parsed.ignored]))
            except CSourceError as exc:
                results.append(re.sub(r", column \d+", "", str(exc)))
        assert results[0] == results[1], plain[:200]


def test_text_inside_if_0_is_passed_over_in_bulk():
    """16 MiB inside an #if 0 took 18 s: each token was lexed to be dropped."""
    text = _fill("x=1; f(y); /* c */ s = \"#endif\";\n", 2 * MiB, head="#if 0\n",
                 tail="\n#endif\n" + SETUP)
    started = time.process_time()
    parsed = read_c(text)
    assert time.process_time() - started < 0.25  # was 1 s
    assert parsed.calls == 2 and len(parsed.ignored) == 0
    with pytest.raises(CSourceError, match="line 3, column 1: a /\\* comment that never ends"):
        read_c("#if 0\nx;\n/* open\n#endif\n")


def test_tokens_outside_plain_statements_are_bounded(monkeypatch):
    """Brackets are never plain: 16 MiB of `{` held 16 million tokens (4.3 GB). Past
    MAX_TOKENS (2 million; 1000 here) the reader stops with one line, expansions too."""
    from bumpdemo.readers import c_preprocessor

    monkeypatch.setattr(c_preprocessor, "MAX_TOKENS", 1000)
    doubling = "#define A x x x x\n#define B A A A A\n#define C B B B B\n#define D C C C C\n"
    for text in ("{" * 1001, "x = (1);\n" * 300, doubling + "D D D D D;"):
        with pytest.raises(CSourceError, match="more than 1000 tokens outside plain "
                                               "statements") as info:
            read_c(text)
        assert "\n" not in str(info.value)
    assert read_c("x = 1;\n" * 5000 + SETUP).calls == 2  # plain statements do not count
