"""Hostile texts for the texture-shader readers (issue 34): a 10 MB script and NUL bytes
are one line, reading stays linear in the text and bounded in memory, C blocks full of
texture-shader calls too; the CLI-facing setup reader names the text."""

from __future__ import annotations

import time
import tracemalloc

import pytest

from bumpdemo.errors import BumpdemoError
from bumpdemo.readers import TSSourceError, parse_ts, read_pipeline_c, read_setup

MiB = 1 << 20
ENV = "glTexEnvi(GL_TEXTURE_SHADER_NV, GL_SHADER_OPERATION_NV, GL_TEXTURE_2D);\n"


def _cpu(call, *args) -> float:  # noqa: ANN001
    best = float("inf")
    for _ in range(2):
        started = time.process_time()
        try:
            call(*args)
        except BumpdemoError:
            pass
        best = min(best, time.process_time() - started)
    return best


def test_a_10_mb_script_is_refused_in_one_line_at_once():
    text = "!!TS1.0\n" + "// padding\n" * (10 * MiB // 11) + "texture_2d();\n"
    started = time.process_time()
    with pytest.raises(TSSourceError, match=r"^the script is \d+ characters; .*limit") as info:
        parse_ts(text)
    assert time.process_time() - started < 0.05 and "\n" not in str(info.value)


@pytest.mark.parametrize("text", ["!!TS1.0\ntexture_2d();\0\n", "\0!!TS1.0 nop();",
                                  "!!TS1.0 /* \0 */ nop();"])
def test_nul_bytes_are_refused_in_one_line(text):
    with pytest.raises(TSSourceError, match=r"line \d: a NUL byte") as info:
        parse_ts(text)
    assert "\n" not in str(info.value)


@pytest.mark.parametrize("unit", ["// comment\n", "/* c */ ", "# nvparse comment\n", " \t\r\n"])
def test_script_reading_is_linear(unit):
    def script(size: int) -> str:
        return "!!TS1.0\n" + unit * (size // len(unit)) + "texture_2d();\n"

    first, second = _cpu(parse_ts, script(MiB // 4)), _cpu(parse_ts, script(MiB // 2))
    assert second / max(first, 0.01) < 3, (first, second)
    assert second < 0.5


def test_c_blocks_of_texture_shader_calls_are_linear_and_bounded():
    small, large = ENV * (MiB // 32 // len(ENV)), ENV * (MiB // 16 // len(ENV))
    first, second = _cpu(read_pipeline_c, small), _cpu(read_pipeline_c, large)
    assert second / max(first, 0.02) < 3, (first, second)
    peaks = []
    for text in (small, large):  # memory grows with the calls, linearly
        tracemalloc.start()
        try:
            read_pipeline_c(text)
            peaks.append(tracemalloc.get_traced_memory()[1])
        finally:
            tracemalloc.stop()
    assert peaks[1] / peaks[0] < 2.5, peaks


def test_many_instructions_stop_at_the_fifth():
    text = "!!TS1.0\n" + "nop();\n" * 140_000
    started = time.process_time()
    with pytest.raises(TSSourceError, match="line 6, column 1: a fifth instruction"):
        parse_ts(text)
    assert time.process_time() - started < 0.05  # the rest is never tokenised


def test_setup_errors_name_the_text():
    with pytest.raises(BumpdemoError, match=r"^scene\.ts: line 1: a NUL byte"):
        read_setup([("scene.ts", "!!TS1.0 nop();\0")])
