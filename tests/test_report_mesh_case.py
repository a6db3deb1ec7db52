"""The report's mesh case (issue 36): each technique that can draw the sample model,
measured against perpixel (the ray-cast reference draws the torus alone), and the
section and CSV that say so."""

from __future__ import annotations

import numpy as np

from bumpdemo.report.cases import MESH_VIEW
from bumpdemo.report.measure import capture
from bumpdemo.report.mesh_case import measure_mesh_case, mesh_csv, with_mesh_case

SIZE = (64, 64)


def test_the_mesh_case_measures_against_perpixel(renderer):
    rows = measure_mesh_case(renderer, SIZE, frames=1)
    by_name = {r.technique: r for r in rows}
    assert "reference" not in by_name and {r.base for r in rows} == {"perpixel"}
    assert {"textured", "dot3", "emboss", "perpixel"} <= set(by_name)
    assert by_name["perpixel"].rmse == 0.0  # itself
    # dot3 approximates the same normal-mapped surface; textured shows no bumps
    assert 0 < by_name["dot3"].rmse < by_name["textured"].rmse
    # an independent recomputation of one row's error (float64 NumPy)
    scene = MESH_VIEW.scene()
    a, b = (capture(renderer, scene, t, SIZE) for t in ("perpixel", "dot3"))
    covered = a.covered | b.covered
    diff = a.rgb[covered].astype(np.float64) - b.rgb[covered]
    assert np.isclose(by_name["dot3"].rmse, np.sqrt((diff ** 2).mean()), atol=1e-6)
    assert by_name["dot3"].covered == int(covered.sum())


def test_the_section_and_csv_name_the_comparison(renderer):
    rows = measure_mesh_case(renderer, SIZE, frames=1)
    files = with_mesh_case({"report.md": b"# Report\n\n## All configurations\n\nrows\n"},
                           rows)
    md = files["report.md"].decode()
    assert md.index("## A mesh: techniques against perpixel") < md.index(
        "## All configurations")
    assert "| RMSE vs perpixel |" in md and "reference draws the analytic torus" in md
    lines = files["mesh_case.csv"].decode().splitlines()
    assert lines[0].split(",")[2] == "compared_with"
    assert all(line.split(",")[2] == "perpixel" for line in lines[1:])
    assert mesh_csv(rows) == files["mesh_case.csv"].decode()
