"""The texture half of nvparse's Direct3D ps.1.0 / ps.1.1 front end: each address
instruction's operation (ps1.0_program.cpp, set_texture_shaders), its quirks as warnings,
the arithmetic half named as not read, and one-line refusals."""

from __future__ import annotations

import pytest

from bumpdemo.combiners import EXPAND_NORMAL, UNSIGNED_IDENTITY
from bumpdemo.readers import TSSourceError, is_ps, parse_ps, read_setup
from bumpdemo.texture_shaders import Operation, initial_state

Op = Operation

CASES = [  # (shader lines after the header, units 0..3 as set_texture_shaders sets them)
    ("tex t0", (Op.TEXTURE_2D, Op.NONE, Op.NONE, Op.NONE)),
    ("tex t0\ntexbem t1, t0", (Op.TEXTURE_2D, Op.OFFSET_TEXTURE_2D, Op.NONE, Op.NONE)),
    ("tex t0\ntexbeml t1, t0", (Op.TEXTURE_2D, Op.OFFSET_TEXTURE_2D_SCALE, Op.NONE, Op.NONE)),
    ("texcoord t0\ntexkill t1", (Op.PASS_THROUGH, Op.CULL_FRAGMENT, Op.NONE, Op.NONE)),
    ("tex t0\ntexm3x2pad t1, t0_bx2\ntexm3x2tex t2, t0_bx2",
     (Op.TEXTURE_2D, Op.DOT_PRODUCT, Op.DOT_PRODUCT_TEXTURE_2D, Op.NONE)),
    ("tex t0\ntexm3x3pad t1, t0\ntexm3x3pad t2, t0\ntexm3x3tex t3, t0",
     (Op.TEXTURE_2D, Op.DOT_PRODUCT, Op.DOT_PRODUCT, Op.DOT_PRODUCT_TEXTURE_CUBE_MAP)),
    ("tex t0\ntexm3x3pad t1, t0\ntexm3x3pad t2, t0\ntexm3x3vspec t3, t0",
     (Op.TEXTURE_2D, Op.DOT_PRODUCT, Op.DOT_PRODUCT, Op.DOT_PRODUCT_REFLECT_CUBE_MAP)),
    ("def c0, 0, 0.5, -1, 0\ntex t0\ntexm3x3pad t1, t0\ntexm3x3pad t2, t0\n"
     "texm3x3spec t3, t0, c0",
     (Op.TEXTURE_2D, Op.DOT_PRODUCT, Op.DOT_PRODUCT, Op.DOT_PRODUCT_CONST_EYE_REFLECT_CUBE_MAP)),
    ("tex t0\ntexreg2ar t1, t0\ntexreg2gb t2, t0",
     (Op.TEXTURE_2D, Op.DEPENDENT_AR_TEXTURE_2D, Op.DEPENDENT_GB_TEXTURE_2D, Op.NONE)),
]


@pytest.mark.parametrize(("body", "expected"), CASES, ids=[c[0].split("\n")[-1] for c in CASES])
def test_each_address_instruction(body, expected):
    read = parse_ps("ps.1.1\n" + body + "\n")
    assert read.state.operations == expected
    for unit, stage in enumerate(read.state.stages[1:], start=1):
        if stage.operation not in (Op.NONE, Op.PASS_THROUGH, Op.CULL_FRAGMENT):
            assert stage.previous_texture_input == 0, unit


def test_bx2_sets_the_expand_mapping_and_spec_takes_the_eye_from_c0():
    read = parse_ps("ps.1.1\ndef c0, 0, 0.5, -1, 0\ntex t0\ntexm3x3pad t1, t0_bx2\n"
                    "texm3x3pad t2, t0\ntexm3x3spec t3, t0_bx2, c0\n")
    mappings = [s.rgba_unsigned_dot_product_mapping for s in read.state.stages]
    assert mappings == [UNSIGNED_IDENTITY, EXPAND_NORMAL, UNSIGNED_IDENTITY, EXPAND_NORMAL]
    assert read.state.stages[3].const_eye == (0.0, 0.5, -1.0)


def test_nvparse_s_behaviours_are_warnings():
    # No eye in c0: texm3x3spec leaves its unit NONE and the next instruction takes it.
    read = parse_ps("ps.1.1\ntex t0\ntexm3x3spec t1, t0, c1\ntexreg2ar t1, t0\n")
    assert read.state.operations[:2] == (Op.TEXTURE_2D, Op.DEPENDENT_AR_TEXTURE_2D)
    assert any("leaves the unit NONE" in w for w in read.warnings)
    # texbem sets no matrix: it keeps GL's (here a given one).
    start = initial_state().with_stage(1, offset_texture_matrix=((2.0, 0.0), (0.0, 2.0)))
    read = parse_ps("ps.1.0\ntex t0\ntexbem t1, t0\nmul r0, t1, v0\n", start)
    assert read.state.stages[1].offset_texture_matrix == ((2.0, 0.0), (0.0, 2.0))
    assert any("sets no offset matrix" in w for w in read.warnings)
    assert any("1 arithmetic instruction(s)" in w for w in read.warnings)
    # Every unit starts NONE, whatever it ran before; tex takes the target given.
    cube = initial_state().with_stage(3, operation=Op.TEXTURE_2D)
    read = parse_ps("ps.1.1\ntex t0\n", cube, targets={0: "cube"})
    assert read.state.operations == (Op.TEXTURE_CUBE_MAP, Op.NONE, Op.NONE, Op.NONE)


@pytest.mark.parametrize(("text", "message"), [
    ("ps.2.0\ntex t0", r"starts with ps\.1\.0 or ps\.1\.1"),
    ("ps.1.1\ntexld t0", r"line 2: unknown instruction 'texld'"),
    ("ps.1.1\ntex q0", r"line 2: tex: 'q0' is not a register"),
    ("ps.1.1\ndef c0, 1, 2", r"line 2: def takes cN, x, y, z, w"),
    ("ps.1.1\ntex t0\0", r"line 2: a NUL byte"),
])
def test_bad_shaders_are_one_line(text, message):
    with pytest.raises(TSSourceError, match=message):
        parse_ps(text)


def test_read_setup_tells_a_pixel_shader_apart():
    assert is_ps("; bump\nps.1.1\ntex t0\n") and not is_ps("!!TS1.0 nop();")
    read = read_setup([("water.psh", "ps.1.1 // EMBM\ntex t0\ntexbem t1, t0\nmov r0, t1\n")])
    assert read.kinds == ("ps.1.x",)
    assert read.pipeline.texture_shaders.enabled  # as the program around nvparse enables it
