"""The report's mesh case (issue 36): a model of one's own, each technique that can draw
it measured against ``perpixel``, the exact formula on the same mesh and maps (the
ray-cast ``reference`` draws the torus alone). A section of report.md and its CSV; the
view is :data:`~.cases.MESH_VIEW`."""

from __future__ import annotations

import statistics
from collections.abc import Sequence
from dataclasses import dataclass

from ..rendering import Renderer
from ..techniques import technique_names
from ..techniques.drawable import comparison_base, drawable
from .cases import MESH_VIEW, View
from .measure import capture, error_stats, frame_times_ms

#: Timed frames per technique (the median is shown): the case is one view, a side note.
MESH_FRAMES = 5
#: The files the case adds to a report's folder.
MESH_FILES = ("mesh_case.csv",)
#: The heading of the section in report.md.
TITLE = "## A mesh: techniques against perpixel"


@dataclass(frozen=True)
class MeshRow:
    """One technique on the mesh view: error against the comparison, and frame time."""

    technique: str
    base: str
    rmse: float
    p99: float
    covered: int
    frame_ms: float


def measure_mesh_case(renderer: Renderer, size: tuple[int, int], view: View = MESH_VIEW,
                      frames: int = MESH_FRAMES) -> list[MeshRow]:
    """Every report technique that can draw the view's mesh, against its comparison."""
    scene = view.scene()
    base = comparison_base(scene)
    expected = capture(renderer, scene, base, size)
    rows = []
    for name in drawable(scene, technique_names(where="in_report")):
        got = capture(renderer, scene, name, size)
        covered = expected.covered | got.covered
        rmse, p99 = error_stats(expected.rgb, got.rgb, covered)
        ms = statistics.median(frame_times_ms(renderer, scene, name, size, frames,
                                              warm_up=False))
        rows.append(MeshRow(name, base, rmse, p99, int(covered.sum()), ms))
    return rows


def mesh_markdown(rows: Sequence[MeshRow], view: View = MESH_VIEW) -> str:
    """The section of report.md: what the case is, and the table (errors in 8-bit levels
    against perpixel, over the pixels either frame covers)."""
    base = rows[0].base if rows else "perpixel"
    lines = [TITLE, "",
             f"{view.description}. The ray-cast reference draws the analytic torus alone, "
             f"so a mesh is measured against **{base}**: the exact formula per pixel on "
             "the same mesh and maps. RMSE and p99 in 8-bit levels against "
             f"{base}, over the pixels either frame covers; frame time the median of "
             f"{MESH_FRAMES} frames.", "",
             f"| technique | RMSE vs {base} | p99 vs {base} | pixels | ms/frame |",
             "|---|---|---|---|---|"]
    lines += [f"| {r.technique} | {r.rmse:.2f} | {r.p99:.1f} | {r.covered} | "
              f"{r.frame_ms:.2f} |" for r in rows]
    return "\n".join(lines) + "\n"


def mesh_csv(rows: Sequence[MeshRow], view: View = MESH_VIEW) -> str:
    """The case as CSV: one row per technique, the comparison named in every row."""
    out = ["view,technique,compared_with,rmse,p99,covered_pixels,frame_ms"]
    out += [f"{view.name},{r.technique},{r.base},{r.rmse:.4f},{r.p99:.2f},{r.covered},"
            f"{r.frame_ms:.3f}" for r in rows]
    return "\n".join(out) + "\n"


def with_mesh_case(files: dict[str, bytes], rows: Sequence[MeshRow]) -> dict[str, bytes]:
    """The report's files with the mesh case: its section in report.md (before "All
    configurations", else at the end) and ``mesh_case.csv``."""
    out = dict(files)
    section = mesh_markdown(rows)
    if "report.md" in out:
        text = out["report.md"].decode()
        marker = "## All configurations"
        text = (text.replace(marker, section + "\n" + marker, 1) if marker in text
                else text + "\n" + section)
        out["report.md"] = text.encode()
    out["mesh_case.csv"] = mesh_csv(rows).encode()
    return out


__all__ = ["MESH_FILES", "MESH_FRAMES", "MeshRow", "measure_mesh_case", "mesh_csv", "mesh_markdown",
           "with_mesh_case"]
