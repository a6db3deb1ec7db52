"""The report's three plots read right: on the committed full run's numbers
(``docs/report/report.csv``) and on synthetic ones, no point label, value label or
legend overlaps another or leaves the axes, no text leaves the figure, log axes are
labelled in plain numbers, and the tessellation ring marks only a mesh where the
technique really stops being mesh-limited. Label boxes come from matplotlib's own
renderer (``get_window_extent``), as drawn into the PNG."""

from __future__ import annotations

import os
import re
import sys
from pathlib import Path

import pytest

from bumpdemo.report.cases import tessellation_sweep
from bumpdemo.report.measure import Measurement
from bumpdemo.report.output import (
    MESH_LIMITED,
    budget_figure,
    error_time_figure,
    findings,
    mesh_of,
    sweep_figure,
    sweep_markdown,
    tessellation,
)
from tests.helpers import check_layout, check_plain_ticks, summaries_from_csv

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def plt():
    pytest.importorskip("matplotlib")
    from bumpdemo.report.output import _pyplot

    return _pyplot()


@pytest.fixture(scope="module")
def real():
    return summaries_from_csv()


@pytest.mark.parametrize("make", [error_time_figure, budget_figure, sweep_figure])
def test_plots_of_the_committed_run_have_no_clashing_labels(plt, real, make):
    fig = make(plt, real, "bumpdemo: a title as long as the report's (384×384, llvmpipe "
                          "(LLVM 15.0.6, 256 bits))")
    try:
        check_layout(fig)
        check_plain_ticks(fig)
    finally:
        plt.close(fig)


def _sweep(errors: dict[str, list[float]], ms: list[float]) -> list[Measurement]:
    configs = tessellation_sweep(quick=False)
    out = []
    for technique, values in errors.items():
        mine = [c for c in configs if c.technique == technique]
        out += [Measurement("all", c, e, e, None, 1, t, 0, 0)
                for c, e, t in zip(mine, values, ms, strict=True)]
    return out


#: Three techniques whose coarse meshes are (nearly) equal in error and time: the
#: labels "8×4" and "16×8" of each line fall on each other unless placed apart.
CROWDED = _sweep({"perpixel": [31.4, 19.0, 7.8, 2.8, 1.09, 0.52, 0.28],
                  "dot3": [31.9, 19.2, 7.9, 3.0, 1.49, 1.12, 1.04],
                  "emboss": [31.2, 18.8, 12.1, 10.64, 10.48, 10.46, 10.45]},
                 [2.4, 2.8, 3.9, 5.9, 9.5, 19.5, 54.5])


def test_crowded_sweep_labels_are_apart(plt):
    fig = sweep_figure(plt, CROWDED, "t")
    try:
        check_layout(fig)
        check_plain_ticks(fig)
    finally:
        plt.close(fig)


def test_the_ring_marks_only_where_the_mesh_stops_limiting(plt):
    lines = {line.technique: line for line in tessellation(CROWDED)}
    # emboss: 10.64 at 64×32 is within 5 % of 10.45; perpixel and dot3 still gain more
    # than 5 % on their last refinement (0.52 → 0.28, 1.12 → 1.04): no knee.
    assert mesh_of(lines["emboss"].knee) == "64×32"
    assert lines["perpixel"].knee is None and lines["dot3"].knee is None
    assert lines["dot3"].last_gain == pytest.approx(1 - 1.04 / 1.12)
    assert lines["dot3"].last_gain > MESH_LIMITED
    fig = sweep_figure(plt, CROWDED, "t")
    try:
        ax = fig.axes[0]
        legend = [t.get_text() for t in ax.get_legend().get_texts()]
        assert any(t.startswith("ring: mesh stops limiting") for t in legend)
        assert any(t.startswith("still mesh-limited at the finest") for t in legend)
        rings = [c for c in ax.collections if c.get_sizes().size and c.get_sizes()[0] == 160
                 and len(c.get_offsets())]
        assert [tuple(c.get_offsets()[0]) for c in rings] == [(5.9, 10.64)]
    finally:
        plt.close(fig)


def test_findings_and_table_say_what_the_ring_says():
    from bumpdemo.report.cases import Plan, View
    from bumpdemo.report.measure import Report

    report = Report(Plan((View("front", "f"),), (), (64, 64), 3), (), {})
    sentence = findings(report, CROWDED)[-1]
    assert "perpixel is still mesh-limited at 512×256" in sentence
    assert "by 46%" in sentence  # 0.52 → 0.28
    assert "emboss stops at 64×32" in sentence
    table = "\n".join(sweep_markdown(CROWDED, plot=False))
    bold = re.findall(r"\*\*([\d.]+)\*\*", table)
    assert bold == ["10.64"]  # only emboss has a knee


def test_labels_crowding_the_legend_corner_move_the_legend_out():
    """Measured times can pile points into the legend's corner, where no offset keeps a
    label clear of it (the quick report did, now and then): the legend then moves out
    of the axes and every label is placed again, clear of everything."""
    from bumpdemo.report.output import PlotLabel, _pyplot, place_labels

    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(4, 3), dpi=100)
    try:
        xs = [9.0 + 0.08 * i for i in range(12)]
        ys = [9.0 - 0.05 * i for i in range(12)]
        ax.scatter(xs, ys, label="many points in the corner")
        ax.scatter([1, 2], [1, 2], label="two more")
        ax.set_xlim(0, 10)
        ax.set_ylim(0, 10)
        ax.legend(loc="upper right", fontsize=8)
        fig.tight_layout()
        place_labels(fig, ax, [PlotLabel(x, y, f"case {i}") for i, (x, y)
                               in enumerate(zip(xs, ys, strict=True))])
        check_layout(fig)
        fig.canvas.draw()
        renderer = fig.canvas.get_renderer()
        assert ax.get_legend().get_window_extent(renderer).x0 >= \
            ax.get_window_extent(renderer).x1  # moved out, to the right
    finally:
        plt.close(fig)


# ---- the helper processes that draw the plots (bumpdemo.report.plot_workers) -----------
def _doubled(data: bytes) -> bytes:
    return data * 2


def _nothing() -> None:
    return None


def _fails_in_a_helper(parent: int) -> bytes:
    if os.getpid() != parent:
        raise RuntimeError("only in the helper")
    return b"drawn here"


def _kills_its_helper(parent: int) -> bytes:
    if os.getpid() != parent:
        os._exit(3)
    return b"drawn here after the helper died"


def test_plot_workers_give_what_drawing_here_gives():
    """Every job's result in job order, whichever process drew it: a job that raises in
    a helper, or kills it, is drawn here; the helpers are reaped at the end."""
    from bumpdemo.report.plot_workers import PlotWorkers

    me = os.getpid()
    jobs = [("a", _doubled, (b"x",)), ("b", _nothing, ()), ("c", _fails_in_a_helper, (me,)),
            ("d", _kills_its_helper, (me,)), ("e", _doubled, (b"yz",))]
    with PlotWorkers(2) as workers:
        pids = [pid for pid, _, _ in workers._workers]
        assert len(pids) == 2
        workers.send(jobs)
        got = workers.results()
    assert got == {"a": b"xx", "b": None, "c": b"drawn here",
                   "d": b"drawn here after the helper died", "e": b"yzyz"}
    assert list(got) == list("abcde")
    for pid in pids:  # reaped: no zombie left behind
        with pytest.raises(ChildProcessError):
            os.waitpid(pid, os.WNOHANG)


def test_plot_workers_ignore_ctrl_c_and_end_with_the_report():
    """A helper survives the SIGINT a Ctrl-C sends the whole process group (the report
    handles it), and leaving the block ends a waiting helper at once, and one still
    drawing too when the block is left by an exception."""
    import signal
    import time

    from bumpdemo.report.plot_workers import PlotWorkers

    start = time.perf_counter()
    with PlotWorkers(1) as workers:
        (pid, _, _), = workers._workers
        os.kill(pid, signal.SIGINT)
        time.sleep(0.05)
        assert os.waitpid(pid, os.WNOHANG) == (0, 0)  # still there
    with pytest.raises(ChildProcessError):
        os.waitpid(pid, os.WNOHANG)
    with pytest.raises(KeyboardInterrupt), PlotWorkers(1) as workers:
        workers.send([("slow", time.sleep, (30,))])
        raise KeyboardInterrupt
    assert time.perf_counter() - start < 5


def _hangs_in_a_helper(parent: int) -> bytes:
    import time

    if os.getpid() != parent:
        time.sleep(60)
    return b"drawn here: the helper did not answer"


def test_a_helper_that_hangs_is_killed_and_its_plots_drawn_here(monkeypatch):
    import time

    from bumpdemo.report import plot_workers

    monkeypatch.setattr(plot_workers, "RESULT_TIMEOUT", 0.3)
    start = time.perf_counter()
    with plot_workers.PlotWorkers(1) as workers:
        (pid, _, _), = workers._workers
        workers.send([("hang", _hangs_in_a_helper, (os.getpid(),))])
        assert workers.results() == {"hang": b"drawn here: the helper did not answer"}
    assert time.perf_counter() - start < 10
    with pytest.raises(ChildProcessError):
        os.waitpid(pid, os.WNOHANG)


def _policy_to(path: str) -> None:
    Path(path).write_text(str(os.sched_getscheduler(0)))


def _policy() -> bytes:
    return str(os.sched_getscheduler(0)).encode()


def _slow(path: str) -> None:
    import time

    time.sleep(30)


def _pid_after(seconds: float, parent: int) -> bytes:
    import time

    time.sleep(seconds)
    return str(os.getpid()).encode() if os.getpid() != parent else b"here"


def _pid_to_then_hang(path: str, parent: int) -> bytes:
    import time

    if os.getpid() != parent:
        Path(path).write_text(str(os.getpid()))
        time.sleep(60)
    return b"drawn here"


@pytest.mark.skipif(not hasattr(os, "SCHED_IDLE"), reason="no idle scheduling class")
def test_helpers_prepare_at_idle_priority_and_draw_at_normal(tmp_path):
    """The preparation runs in a thread of SCHED_IDLE (frames timed meanwhile are not
    slowed); the plots are drawn at normal priority."""
    from bumpdemo.report.plot_workers import PlotWorkers

    record = tmp_path / "policy"
    with PlotWorkers(1, prepare=lambda: _policy_to(str(record))) as workers:
        workers.send([("policy", _policy, ())])
        got = workers.results()
    assert record.read_text() == str(os.SCHED_IDLE)
    assert got == {"policy": str(os.SCHED_OTHER).encode()}


def test_a_starved_preparation_leaves_the_plots_to_the_report(monkeypatch, tmp_path):
    """A preparation still running PREPARE_GRACE after the plots arrived (no idle core
    all along) does not keep the report waiting: the helper sends nothing and the plots
    are drawn here."""
    import time

    from bumpdemo.report import plot_workers

    monkeypatch.setattr(plot_workers, "PREPARE_GRACE", 0.2)
    start = time.perf_counter()
    with plot_workers.PlotWorkers(1, prepare=lambda: _slow(str(tmp_path))) as workers:
        workers.send([("late", _pid_after, (0.0, os.getpid()))])
        assert workers.results() == {"late": b"here"}
    assert time.perf_counter() - start < 10


def test_no_plots_to_draw_leave_nothing_to_wait_for(tmp_path):
    """A report with nothing to plot (no summaries, tests that fake the measuring) does
    not wait on a helper still preparing: it answered in seconds before."""
    import time

    from bumpdemo.report.plot_workers import PlotWorkers

    start = time.perf_counter()
    with PlotWorkers(1, prepare=lambda: _slow(str(tmp_path))) as workers:
        workers.send([])
        assert workers.results() == {}
    assert time.perf_counter() - start < 1.0


def test_one_helper_draws_its_plots_at_once_in_processes_of_their_own():
    """Three jobs of 0.6 s each, one helper: all three drawn in parallel (well under
    the 1.8 s one after another), each in a process of its own, none here."""
    import time

    from bumpdemo.report.plot_workers import PlotWorkers

    me = os.getpid()
    with PlotWorkers(1) as workers:
        start = time.perf_counter()
        workers.send([(name, _pid_after, (0.6, me)) for name in "abc"])
        got = workers.results()
        took = time.perf_counter() - start
    pids = set(got.values())
    assert len(pids) == 3 and b"here" not in pids, got
    assert took < 1.5, took


def test_a_plot_process_ends_with_its_helper(monkeypatch, tmp_path):
    """A helper killed while its forked drawers still draw (it hung: the report's
    timeout) takes them with it; nothing is left running."""
    import time

    from bumpdemo.report import plot_workers

    monkeypatch.setattr(plot_workers, "RESULT_TIMEOUT", 0.5)
    pid_file = tmp_path / "drawer"
    me = os.getpid()
    with plot_workers.PlotWorkers(1) as workers:
        workers.send([("a", _pid_to_then_hang, (str(tmp_path / "first"), me)),
                      ("b", _pid_to_then_hang, (str(pid_file), me))])
        assert workers.results() == {"a": b"drawn here", "b": b"drawn here"}
    drawer = int(pid_file.read_text())
    deadline = time.monotonic() + 5
    while Path(f"/proc/{drawer}").exists() and time.monotonic() < deadline:
        time.sleep(0.02)
    if sys.platform.startswith("linux"):
        status = Path(f"/proc/{drawer}/status")
        assert not status.exists() or "zombie" in status.read_text()


def test_the_prepared_helper_draws_the_report_s_own_bytes(plt):
    """The warm-up leaves no trace in the pixels: the error-vs-time plot of the committed
    run, drawn by a prepared helper, is the PNG drawing it here gives."""
    from bumpdemo.report.output import plot_png, prepare_plots
    from bumpdemo.report.plot_workers import PlotWorkers

    job = ("plot", plot_png, (summaries_from_csv(), "bumpdemo: error vs frame time"))
    with PlotWorkers(1, prepare=prepare_plots) as workers:
        workers.send([job])
        sent = workers.results()["plot"]
    assert sent is not None and sent == plot_png(*job[2])


def _small_figure(plt, title: str):  # noqa: ANN001, ANN202
    fig, ax = plt.subplots(figsize=(2, 1.5), dpi=50)
    ax.plot([1, 2, 3], [3, 1, 2], marker="o")
    ax.set_title(title)
    return fig


def test_a_plot_drawn_by_a_helper_is_the_same_png(plt):
    """The bytes a helper sends are the bytes drawing the figure here gives (a small
    figure through the report's own figure-to-PNG path)."""
    from bumpdemo.report.output import _figure_png
    from bumpdemo.report.plot_workers import PlotWorkers

    job = ("small", _figure_png, (_small_figure, "drawn twice"))
    with PlotWorkers(1) as workers:
        workers.send([job])
        sent = workers.results()["small"]
    assert sent is not None and sent.startswith(b"\x89PNG")
    assert sent == _figure_png(*job[2])


def test_the_png_path_skips_only_a_draw_that_changes_no_pixel(plt):
    """``_png`` drops the placeholder layout engine ``tight_layout`` leaves (savefig would
    draw the figure once more for it): the PNG is byte for byte matplotlib's own savefig
    of the same figure, a figure laid out as the report's are (tight layout, a legend in
    a corner, annotations placed by measuring their text)."""
    import io

    from bumpdemo.report.output import PlotLabel, _png, place_labels

    def figure():  # noqa: ANN202
        fig = _small_figure(plt, "laid out")
        ax = fig.axes[0]
        ax.set_yscale("log")
        ax.legend(["line"], loc="upper right", fontsize=6)
        fig.tight_layout()
        place_labels(fig, ax, [PlotLabel(2, 1, "low"), PlotLabel(1, 3, "high", True)])
        return fig

    ours, theirs = figure(), figure()
    try:
        assert ours.get_layout_engine() is not None  # what tight_layout leaves behind
        buf = io.BytesIO()
        theirs.savefig(buf, format="png")
        assert _png(ours) == buf.getvalue()
    finally:
        plt.close(ours)
        plt.close(theirs)
