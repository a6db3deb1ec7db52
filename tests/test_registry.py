"""The techniques registry is the one place a technique is named.

A throwaway technique registered at test time with :func:`register_technique` shows
up in ``bumpdemo list``, the viewer's keys and help, the soak, the sheet, the report,
the extremes suite and the goldens' cases, with no other file edited."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from bumpdemo import Scene
from bumpdemo.errors import BumpdemoError
from bumpdemo.techniques import (
    TechniqueInfo,
    register_technique,
    registry,
    technique_class,
    technique_info,
    technique_names,
    unregister_technique,
)
from bumpdemo.techniques.simple import SinglePass


class Throwaway(SinglePass):
    """The textured view under another name (its shaders are textured's)."""

    name = "throwaway"
    shader = "textured/textured"
    textures = (("u_color_map", "color_texture"),)


INFO = TechniqueInfo("throwaway", "a technique registered by a test",
                     "tests.test_registry:Throwaway", switches=("specular",),
                     plot_color="#123456", goldens={"throwaway": {"heightfield": "stone"}})


@pytest.fixture
def throwaway():  # noqa: ANN201
    register_technique(INFO)
    try:
        yield INFO
    finally:
        unregister_technique(INFO.name)
    assert "throwaway" not in registry()


def _number_key_row(controls) -> tuple[str, str]:  # noqa: ANN001
    """The help panel's number-key row: its label and its text, wrapped lines joined."""
    rows = controls.help_rows()
    at = next(k for k, row in enumerate(rows) if row[0].startswith("1 .. "))
    end = next((k for k in range(at + 1, len(rows)) if rows[k][0]), len(rows))
    return rows[at][0], " ".join(text for _, text in rows[at:end])


def test_a_registered_technique_appears_everywhere(throwaway, renderer):
    import bumpdemo
    from bumpdemo.cli.list import lines
    from bumpdemo.cli.sheet import sheet_tiles
    from bumpdemo.report.cases import sweep
    from bumpdemo.report.plots import plot_colors
    from bumpdemo.viewer import controls as c
    from tests.extremes.harness import all_techniques
    from tests.helpers import golden_cases
    from tests.soak import soak_keys

    assert technique_names()[-1] == "throwaway" and technique_class("throwaway") is Throwaway
    assert "throwaway" in bumpdemo.TECHNIQUES  # a live view, not a copy made at import
    assert any(line.split()[:1] == ["throwaway"] and "registered by a test" in line
               for line in lines())
    # the viewer: the first free number key if the registry leaves one (none past the
    # ninth), its help row; 0 steps through every technique in list order, so it
    # reaches it either way; the soak presses both
    digits = c.digit_techniques()
    state = c.ViewState(scene=Scene(), technique="dot3", techniques=technique_names())
    if "throwaway" in digits:
        key = digits.index("throwaway") + 1
        assert key >= 7 and key == len(digits)
        assert c.apply_key(state, c.KEY_1 + key - 1).technique == "throwaway"
        assert c.KEY_1 + key - 1 in soak_keys()
        label, _ = _number_key_row(c)
        assert label == f"1 .. {key}, 0"
    else:
        assert len([d for d in digits if d]) == 9
    seen = []
    for _ in technique_names():
        state = c.apply_key(state, c.KEY_0)
        seen.append(state.technique)
    assert sorted(seen) == sorted(technique_names()) and seen[-1] == "dot3"
    assert c.KEY_0 in soak_keys()
    # the sheet: a tile, captioned with its switches
    tiles = {t.name: t for t in sheet_tiles(renderer, Scene(), (32, 32))}
    assert list(tiles) == list(technique_names(where="in_sheet"))
    assert tiles["throwaway"].settings == "specular on" and tiles["throwaway"].rmse > 0
    assert np.array_equal(tiles["throwaway"].image, tiles["textured"].image)
    # the report, the extremes suite, the goldens
    assert [cfg.name for cfg in sweep(quick=True) if cfg.technique == "throwaway"] == [
        "throwaway default"]
    assert plot_colors()["throwaway"] == "#123456"
    assert "throwaway" in all_techniques()
    technique, scene = golden_cases()["throwaway"]
    assert technique == "throwaway" and scene.changed_fields() == {"heightfield": "stone"}


def test_nine_number_keys_keep_the_hud_key_panel_off_the_torus(renderer):
    """With every number key taken (long names), the help panel at 640×480 still covers
    none of the torus' pixels: the key row stays short as techniques are added."""
    from bumpdemo.viewer import controls as c
    from bumpdemo.viewer.hud import MARGIN, hud_lines, layout, rasterise

    extra = [f"throwaway{k}" for k in range(9 - len(c.digit_techniques()))]
    for name in extra:
        register_technique(TechniqueInfo(name, "x", INFO.implementation))
    try:
        assert len(c.digit_techniques()) == 9
        state = c.ViewState(scene=Scene(), technique="dot3", techniques=technique_names(),
                            hud="help")
        text = rasterise(hud_lines(state, fps=60.0))
        size = (640, 480)
        view, (x, y, w, h) = layout(size, (text.shape[1], text.shape[0]), "help")
        renderer.render(Scene(), "dot3", (view[2], view[3]))
        torus = np.zeros(size[::-1], bool)
        torus[view[1]:view[1] + view[3], view[0]:view[0] + view[2]] = \
            renderer.target.read_coverage()
        assert not torus[y:y + h + MARGIN, x:x + w + MARGIN].any()
    finally:
        for name in extra:
            unregister_technique(name)


def test_flags_leave_a_technique_out(throwaway):
    from bumpdemo.report.cases import sweep
    from tests.extremes.harness import all_techniques

    unregister_technique("throwaway")
    register_technique(TechniqueInfo("throwaway", "x", INFO.implementation, in_sheet=False,
                                     in_report=False, in_extremes=False))
    assert "throwaway" in technique_names()
    assert "throwaway" not in technique_names(where="in_sheet")
    assert all(cfg.technique != "throwaway" for cfg in sweep(quick=True))
    assert "throwaway" not in all_techniques()


@pytest.mark.parametrize(("changes", "message"), [
    ({"name": "dot3"}, "already registered"),
    ({"name": "all"}, "other than 'all'"),
    ({"name": "a,b"}, "other than 'all'"),
    ({"key": 3}, "viewer key 3 is dot3's"),
    ({"key": 10}, "not 1 .. 9"),
    ({"switches": ("shinyness",)}, "unknown scene field"),
    ({"implementation": "tests.test_registry"}, "'module:Class'"),
    ({"effective": "tests.test_registry"}, "'module:function'"),
    ({"switches": ("cube_size",), "needs": {"cube_size": "cube_map"}}, "two of its"),
    ({"switches": ("cube_size", "profile"), "needs": {"cube_size": "profile"}}, "on/off"),
])
def test_registration_refuses_what_would_break_later(changes, message):
    import dataclasses

    bad = dataclasses.replace(INFO, **changes)
    with pytest.raises(BumpdemoError, match=message):
        register_technique(bad)
    assert "throwaway" not in registry()


SHIPPED = ("wireframe", "textured", "dot3", "emboss", "perpixel", "reference")


def test_shipped_entries():
    assert technique_names()[:len(SHIPPED)] == SHIPPED  # the sheet's order
    keys = {name: technique_info(name).key for name in SHIPPED}
    assert keys == {"wireframe": 1, "textured": 2, "dot3": 3, "emboss": 4, "perpixel": 5,
                    "reference": 6}  # `bumpdemo list`'s order
    for name in technique_names():
        assert technique_class(name).name == name  # the class and its entry agree


def test_the_registry_imports_without_moderngl():
    code = ("import sys; sys.modules['moderngl'] = None; sys.modules['glfw'] = None\n"
            "from bumpdemo.techniques import registry\n"
            "print(' '.join(registry()), registry()['dot3'].switches[0])")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=60)
    assert proc.returncode == 0, proc.stderr
    names = proc.stdout.split()
    assert names[:len(SHIPPED)] == list(SHIPPED) and names[-1] == "profile"
