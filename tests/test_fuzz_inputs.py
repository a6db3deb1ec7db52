"""Fuzzed image inputs (issue 12): 200 mutated PNG, TIFF and PGM files, fixed seed.

Every case goes through the height-field loader, the colour-texture loader and
``bumpdemo normalmap`` (in-process, stderr captured at the file descriptor, so what C
decoders print counts too). Each result must be a picture or one line with exit 2:
never a traceback, a hang or partial output (see ``tools/fuzz_inputs.py``, which runs
thousands with any seed).
"""

from __future__ import annotations

from functools import partial

from tests.helpers import load_tool as _load_tool

load_tool = partial(_load_tool, "fuzz_inputs", "fuzz_inputs_tool")


def test_fuzzed_inputs_are_pictures_or_one_line(tmp_path):
    figures = load_tool().run_cases(200, seed=12, folder=tmp_path)
    print("\n".join(figures.lines()))
    assert not figures.broken, "\n".join(figures.lines())
    assert sum(figures.outcomes.values()) == 600
    # Both outcomes occur, and every mutation was tried: the fuzz is not vacuous.
    assert figures.outcomes["picture"] > 50 and figures.outcomes["refused"] > 200
    assert len(figures.mutations) == 11


def test_fuzzed_rc_scripts_are_configurations_or_one_line():
    """Issue 20: 300 nvparse RC1.0 scripts, generated from the grammar and mutated from
    the shipped examples, through parse_rc and rc_source on both profiles."""
    figures = load_tool().run_rc_cases(300, seed=20, huge=False)
    print("\n".join(figures.lines()))
    assert not figures.broken, "\n".join(figures.lines())
    assert figures.outcomes["parsed"] > 30 and figures.outcomes["refused"] > 100
    assert figures.sources["grammar"] > 100 and len(figures.sources) == 12


def test_fuzzed_ts_scripts_are_states_or_one_line():
    """Issue 34: 300 nvparse TS1.0 scripts, generated from nvparse's grammar and mutated,
    through parse_ts, ts_source and the texture-shader C printer and reader; a quarter
    as C calls, damaged as C, through read_pipeline_c."""
    figures = load_tool().run_ts_cases(300, seed=34)
    print("\n".join(figures.lines()))
    assert not figures.broken, "\n".join(figures.lines())
    assert figures.outcomes["parsed"] > 20 and figures.outcomes["refused"] > 100
    assert figures.sources["grammar"] > 100 and figures.sources["C calls"] > 10
    assert sum(k.startswith("mutation") for k in figures.sources) == 4
