"""Measuring one (view, configuration): error against ``reference``, frame time and GL
memory, for every case of a plan (``run_report``), in one or more processes.

How each number is taken (covered pixels, the median's stopping rule, what memory
counts) is in docs/report/method.md. Nothing here words or writes the results.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import multiprocessing
import os
import platform
import signal
import time
from collections.abc import Callable, Hashable, Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor
from contextlib import AbstractContextManager, contextmanager, nullcontext
from dataclasses import dataclass
from multiprocessing import resource_tracker
from typing import Any

import moderngl
import numpy as np

from ..compare import rmse
from ..errors import BumpdemoError, interruption
from ..gl.scene_cache import SceneResources, release_all
from ..maps.mipmaps import mip_level_shapes
from ..rendering import Renderer
from ..scene import Scene
from .cases import TEXTURED, Config, Plan, View
from .stages import install as install_steps
from .timing import Timing, time_cases

#: Scene fields the ``reference`` technique does not read (it ray-casts the analytic
#: torus, so the mesh's rings and sides too): reference renders of scenes that differ
#: only in these are the same picture and are rendered once.
REFERENCE_IGNORES = frozenset({"cube_map", "cube_size", "mipmaps", "precision", "profile",
                               "emboss_strength", "emboss_path", "rings", "sides"})

_MIPMAP_FILTERS = frozenset({moderngl.NEAREST_MIPMAP_NEAREST, moderngl.LINEAR_MIPMAP_NEAREST,
                             moderngl.NEAREST_MIPMAP_LINEAR, moderngl.LINEAR_MIPMAP_LINEAR})


@dataclass(frozen=True)
class Measurement:
    """The one result record: a configuration measured on one view, or — with ``view``
    ``"all"`` — the aggregate over the views (:func:`bumpdemo.report.analysis.summarise`:
    mean errors and times, total pixels, largest memory, ``pareto`` marked)."""

    view: str
    config: Config
    rmse: float
    p99: float
    flip: float | None
    covered: int
    frame_ms: float
    texture_bytes: int
    buffer_bytes: int
    pareto: bool = False
    #: Timed frames behind ``frame_ms`` (0: not recorded; "all" rows: the fewest of a view).
    frames: int = 0
    #: How sure ``frame_ms`` is: interval, bound, settled, ratio to the floor (None: not
    #: recorded); rows of one setup share one (:meth:`~.cases.Config.setup`).
    timing: Timing | None = None

    @property
    def gl_bytes(self) -> int:
        return self.texture_bytes + self.buffer_bytes


@dataclass(frozen=True)
class Report:
    """All per-view measurements of a run, with the plan and the machine they were
    measured on."""

    plan: Plan
    results: tuple[Measurement, ...]
    machine: dict[str, str]


# ---- error ------------------------------------------------------------------------
def error_stats(reference: np.ndarray, candidate: np.ndarray, covered: np.ndarray
                ) -> tuple[float, float]:
    """(RMSE, 99th-percentile max-channel error) in 8-bit units over ``covered`` pixels.

    ``reference`` and ``candidate`` are (h, w, 3) uint8, ``covered`` (h, w) bool. No
    covered pixel means both pictures are background only: error 0.
    """
    if reference.shape != candidate.shape or reference.shape[:2] != covered.shape:
        raise ValueError(f"shapes differ: {reference.shape}, {candidate.shape}, "
                         f"{covered.shape}")
    diff = np.abs(reference.astype(np.int16) - candidate.astype(np.int16))[covered]
    if diff.size == 0:
        return 0.0, 0.0
    p99 = float(np.percentile(diff.max(axis=1), 99, method="higher"))
    return rmse(reference, candidate, covered), p99


@functools.cache
def _flip_module() -> Any:
    """The ``flip_evaluator`` module, or None (looked up once: a failed import is not cached)."""
    try:
        import flip_evaluator
    except ImportError as exc:
        if interruption(exc) is not None:  # a Ctrl-C in its import: not a missing package
            raise
        return None
    return flip_evaluator


def flip_error(reference: np.ndarray, candidate: np.ndarray, covered: np.ndarray
               ) -> float | None:
    """Mean FLIP over ``covered`` pixels, or None without the ``flip_evaluator`` package.

    (The PyPI package named ``flip`` is an unrelated logic framework, so only
    ``flip_evaluator`` — NVIDIA's — is tried.)
    """
    flip_evaluator = _flip_module()
    if flip_evaluator is None:
        return None
    if not covered.any():
        return 0.0
    ref = np.ascontiguousarray(reference, dtype=np.float32) / 255.0
    test = np.ascontiguousarray(candidate, dtype=np.float32) / 255.0
    error_map = np.asarray(flip_evaluator.evaluate(ref, test, "LDR", applyMagma=False,
                                                   computeMeanError=False)[0])
    return float(error_map.reshape(covered.shape)[covered].mean())


# ---- GL memory ----------------------------------------------------------------------
@contextmanager
def recording_slots(resources: SceneResources) -> Iterator[dict[str, Any]]:
    """Record every slot value ``resources`` hands out while the block runs.

    Every accessor of :class:`SceneResources` goes through its ``slot`` method, so
    wrapping that one method on this instance (and restoring it afterwards) sees
    exactly what a draw reads, whether the slot was built now or earlier.
    """
    seen: dict[str, Any] = {}
    original = resources.slot

    def slot(name: str, key: Hashable, build: Callable[[], Any]) -> Any:
        value = original(name, key, build)
        seen[name] = value
        return value

    resources.slot = slot  # type: ignore[method-assign]
    try:
        yield seen
    finally:
        _restore_slot(resources, original)


def _restore_slot(resources: SceneResources, previous: Any) -> None:
    """Put back ``resources.slot`` as it was: the class's method, or an instance wrapper
    (:func:`keeping_every_slot` under :func:`recording_slots`)."""
    if getattr(previous, "__self__", None) is resources:
        del resources.slot  # the class's method again
    else:
        resources.slot = previous  # type: ignore[method-assign]


@contextmanager
def keeping_every_slot(resources: SceneResources) -> Iterator[None]:
    """Keep every slot value ``resources`` builds while the block runs, by (slot, key).

    A :class:`SceneResources` slot holds one value and rebuilds it when the key changes
    (right for the viewer: one scene at a time). The report visits dozens of settings
    and comes back to each in every timing pass; keeping them all (a few tens of MiB
    of GL memory for the full sweep) builds each map, mesh and cube map once. The
    values are the ones a slot would build, so the pictures are the same bytes. All
    are released when the block ends.
    """
    kept: dict[tuple[str, Hashable], Any] = {}
    original = resources.slot

    def slot(name: str, key: Hashable, build: Callable[[], Any]) -> Any:
        held = kept.get((name, key), kept)
        if held is kept:
            held = kept[name, key] = build()
        return held

    resources.slot = slot  # type: ignore[method-assign]
    try:
        yield
    finally:
        _restore_slot(resources, original)
        release_all(list(kept.values()))


def texture_bytes(tex: moderngl.Texture | moderngl.TextureCube) -> int:
    """Logical bytes of a 2-D or cube texture, with its full mip chain if it filters with one."""
    w, h = tex.size
    per_texel = tex.components * int(tex.dtype[1:])  # "f1" → 1 byte, "f4" → 4
    if tex.filter[0] in _MIPMAP_FILTERS:
        texels = sum(rows * cols for rows, cols in mip_level_shapes(h, w))
    else:
        texels = w * h
    faces = 6 if isinstance(tex, moderngl.TextureCube) else 1
    return faces * texels * per_texel


def gl_memory(values: Any) -> tuple[int, int]:
    """(texture bytes, buffer bytes) of the GL objects in ``values`` (nested containers,
    dataclasses such as the mesh; NumPy arrays and other CPU data are skipped; an
    object reached twice counts once)."""
    textures = buffers = 0
    seen: set[int] = set()
    stack = [values]
    while stack:
        item = stack.pop()
        if id(item) in seen:
            continue
        seen.add(id(item))
        if isinstance(item, (moderngl.Texture, moderngl.TextureCube)):
            textures += texture_bytes(item)
        elif isinstance(item, moderngl.Buffer):
            buffers += item.size
        elif isinstance(item, dict):
            stack.extend(item.values())
        elif isinstance(item, (list, tuple)):
            stack.extend(item)
        elif dataclasses.is_dataclass(item) and not isinstance(item, type):
            stack.extend(getattr(item, f.name) for f in dataclasses.fields(item))
    return textures, buffers


# ---- rendering and timing ---------------------------------------------------------------
@dataclass(frozen=True)
class Capture:
    """One drawn frame: colour (h, w, 3) uint8, coverage (h, w) bool, slots it read."""

    rgb: np.ndarray
    covered: np.ndarray
    slots: dict[str, Any]


def capture(renderer: Renderer, scene: Scene, technique: str, size: tuple[int, int]
            ) -> Capture:
    """Draw one frame offscreen and read back its colour and coverage (the renderer's
    one read-back, :class:`~bumpdemo.gl.target.OffscreenTarget`; row 0 at the top)."""
    fbo = renderer.framebuffer(size)
    with recording_slots(renderer.resources) as slots:
        renderer.draw(scene, technique, fbo, size)
    return Capture(renderer.target.read(), renderer.target.read_coverage(), slots)


def frame_times_ms(renderer: Renderer, scene: Scene, technique: str, size: tuple[int, int],
                   frames: int, warm_up: bool = True) -> list[float]:
    """Wall times (ms) of ``frames`` frames, each draw to ``ctx.finish()``, after an
    untimed warm-up frame (``warm_up=False`` when the frame before drew with the same
    programs and maps: this very scene's capture, or the same configuration on another
    view; docs/report/method.md)."""
    fbo = renderer.framebuffer(size)
    ctx = renderer.ctx
    if warm_up:
        renderer.draw(scene, technique, fbo, size)
        ctx.finish()
    times = []
    for _ in range(frames):
        start = time.perf_counter()
        renderer.draw(scene, technique, fbo, size)
        ctx.finish()
        times.append((time.perf_counter() - start) * 1e3)
    return times


def reference_key(view: View, scene: Scene) -> tuple:
    """Identifies a reference picture: the view and every scene field it depends on."""
    return (view.name, tuple((f.name, repr(getattr(scene, f.name)))
                             for f in dataclasses.fields(scene)
                             if f.name not in REFERENCE_IGNORES))


def cpu_name() -> str:
    """The CPU model (Linux ``/proc/cpuinfo``), else what :mod:`platform` knows."""
    try:
        with open("/proc/cpuinfo", encoding="utf-8", errors="replace") as fh:
            for line in fh:
                if line.lower().startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def load_text() -> str:
    """The machine's load averages over 1, 5 and 15 minutes ("?" where unknown)."""
    try:
        return " ".join(f"{v:.2f}" for v in os.getloadavg())
    except (AttributeError, OSError):
        return "?"


def machine_info(renderer: Renderer) -> dict[str, str]:
    """Where the times were measured: OS, CPU, Python and the GL implementation (the
    load before and after timing is added by :func:`run_report`)."""
    info = renderer.ctx.info
    return {
        "platform": platform.platform(),
        "cpu": cpu_name(),
        "cpu_count": str(os.cpu_count()),
        "python": platform.python_version(),
        "gl_renderer": str(info.get("GL_RENDERER", "?")),
        "gl_version": str(info.get("GL_VERSION", "?")),
    }


def accuracy(renderer: Renderer, view: View, config: Config, size: tuple[int, int],
             reference: Capture) -> Measurement:
    """Error and GL memory of ``config`` on ``view`` against the given reference capture
    (``frame_ms`` is left NaN: the times are collected separately)."""
    cand = capture(renderer, config.candidate_scene(view), config.technique, size)
    covered = reference.covered | cand.covered
    rmse, p99 = error_stats(reference.rgb, cand.rgb, covered)
    flip = flip_error(reference.rgb, cand.rgb, covered)
    tex, buf = gl_memory(cand.slots)
    return Measurement(view.name, config, rmse, p99, flip, int(covered.sum()), math.nan,
                       tex, buf)


ConfigDone = Callable[[int, int, Config, list[Measurement]], None]
RoundDone = Callable[[int, int, int], None]
Case = tuple[int, int]  # (configuration index, view index) in the plan


def _case_accuracy(renderer: Renderer, plan: Plan, references: dict[tuple, Capture],
                   case: Case) -> Measurement:
    """The error of one case, its reference rendered once per distinct reference scene."""
    config, view = plan.configs[case[0]], plan.views[case[1]]
    ref_scene = config.reference_scene(view)
    key = reference_key(view, ref_scene)
    if key not in references:
        ref = capture(renderer, ref_scene, "reference", plan.size)
        references[key] = dataclasses.replace(ref, slots={})
    return accuracy(renderer, view, config, plan.size, references[key])


def accuracy_part(plan: Plan, backend: str, cases: Sequence[Case]) -> dict[Case, Measurement]:
    """The errors of ``cases`` in a renderer of its own (a worker process' share)."""
    with Renderer(backend=backend) as renderer, keeping_every_slot(renderer.resources):
        install_steps(renderer)
        references: dict[tuple, Capture] = {}
        return {case: _case_accuracy(renderer, plan, references, case) for case in cases}


def default_jobs() -> int:
    """Processes for the errors when ``--jobs`` is not given: 1. Measured on the 2-core
    machine the report was written on, a second process made the quick report slower
    (its start-up — imports, GL context, shader compiles, maps built again — costs
    more than the errors it takes over), so it is there for machines with free cores."""
    return 1


def _shares(cases: Sequence[Case], jobs: int) -> list[list[Case]]:
    """``cases`` cut into ``jobs`` contiguous shares of about equal size (contiguous:
    neighbouring configurations share maps, so each process builds fewer)."""
    size = math.ceil(len(cases) / jobs)
    return [list(cases[k:k + size]) for k in range(0, len(cases), size)]


def using(renderer: Renderer | None, backend: str) -> AbstractContextManager[Renderer]:
    """``renderer`` itself, left open for its owner to close, or a new renderer on
    ``backend`` that the ``with`` block closes. The report measures and then draws its
    heat maps in one renderer: a second would open a GL context and compile the
    techniques' programs again (0.16 s of the quick report's 1.2-1.5 s after measuring)."""
    return nullcontext(renderer) if renderer is not None else Renderer(backend=backend)


def setups(plan: Plan) -> dict[Case, Case]:
    """Each case's timed case: the first case of the plan with the same setup on the same
    view (:meth:`~.cases.Config.setup`), itself where it is the first."""
    first: dict[tuple, Case] = {}
    out = {}
    for ci, config in enumerate(plan.configs):
        for vi, view in enumerate(plan.views):
            out[ci, vi] = first.setdefault((vi, config.setup(view)), (ci, vi))
    return out


def floors(plan: Plan, timed: dict[Case, Case]) -> dict[Case, Case]:
    """Each timed case's floor: the ``textured`` "no bumps" case of its view (none where
    the plan has no such row)."""
    floor = next((ci for ci, c in enumerate(plan.configs) if c.key == TEXTURED.key), None)
    if floor is None:
        return {}
    return {case: timed[floor, case[1]] for case in set(timed.values())}


def _named(plan: Plan, unit: Case, timing: Timing) -> Timing:
    """``timing`` named by the row whose case was timed (the setup's first row)."""
    return dataclasses.replace(timing, setup=plan.configs[unit[0]].name)


def run_report(plan: Plan, backend: str = "auto", on_config: ConfigDone | None = None,
               on_round: RoundDone | None = None, jobs: int = 1,
               renderer: Renderer | None = None) -> Report:
    """Measure every configuration of ``plan`` on every view.

    Errors are measured first (with ``jobs`` > 1, in that many processes), each setup
    once where its rows' references agree; frame times are then collected in rounds
    (:func:`~.timing.time_cases`, docs/report/method.md), each setup once, with the
    ``textured`` floor of each view timed between the segments of every round.
    ``on_round(r, rounds, cases left)`` is called after each round that leaves cases to
    time; ``on_config(k, count, config, its results)`` as the k-th configuration's
    numbers are complete. ``renderer``: draw in this one (:func:`using`) instead of a
    new one on ``backend``.
    """
    cases = [(ci, vi) for ci in range(len(plan.configs)) for vi in range(len(plan.views))]
    timed_as = setups(plan)
    units = list(dict.fromkeys(timed_as.values()))  # the timed cases; the others share
    shares = _shares(units, jobs) if jobs > 1 and len(units) > 1 else [units]
    acc: dict[Case, Measurement] = {}
    with using(renderer, backend) as renderer, keeping_every_slot(renderer.resources):
        install_steps(renderer)
        machine = machine_info(renderer)
        machine["load_before"] = load_text()
        references: dict[tuple, Capture] = {}
        if len(shares) > 1:
            _quiet_resource_tracker()
            pool = ProcessPoolExecutor(len(shares) - 1, initializer=_worker_signals,
                                       mp_context=multiprocessing.get_context("spawn"))
            try:
                with _signals_blocked():  # the workers start with them blocked
                    futures = [pool.submit(accuracy_part, plan, backend, share)
                               for share in shares[1:]]
                for case in shares[0]:
                    acc[case] = _case_accuracy(renderer, plan, references, case)
                for future, share in zip(futures, shares[1:], strict=True):
                    acc.update(_worker_result(future, share, renderer, plan, references))
            except BaseException:  # a Ctrl-C, an error: the workers' shares are not wanted
                _end_workers(pool)
                raise
            pool.shutdown()
        else:
            for case in units:
                acc[case] = _case_accuracy(renderer, plan, references, case)
        # Every texture and program the timed frames use is built now: the frames
        # measure drawing only. Cases whose errors a worker measured were not drawn here.
        drawn_here = set(shares[0])
        fbo = renderer.framebuffer(plan.size)
        scenes = {u: plan.configs[u[0]].candidate_scene(plan.views[u[1]]) for u in units}
        previous: list[int | None] = [None]  # the configuration drawn just before

        def draw(unit: Case) -> None:
            renderer.draw(scenes[unit], plan.configs[unit[0]].technique, fbo, plan.size)
            renderer.ctx.finish()

        def begin(unit: Case) -> None:
            """The untimed frame before a run of ``unit``'s frames: a warm-up where the
            frame before drew another configuration, or the case was never drawn in
            this process (docs/report/method.md)."""
            if unit not in drawn_here or previous[0] != unit[0]:
                draw(unit)
            drawn_here.add(unit)
            previous[0] = unit[0]

        timings: dict[Case, Timing] = {}
        reported: list[int] = []

        def result(case: Case) -> Measurement:
            unit = timed_as[case]
            if case not in acc:  # a row that shares its setup: the same error where its
                config, view = plan.configs[case[0]], plan.views[case[1]]  # target agrees
                if config.reference_scene(view) == plan.configs[unit[0]].reference_scene(view):
                    acc[case] = dataclasses.replace(acc[unit], config=config)
                else:
                    acc[case] = _case_accuracy(renderer, plan, references, case)
                    previous[0] = None  # the next timed case warms up again
            t = timings[unit]
            return dataclasses.replace(acc[case], frame_ms=t.median_ms, frames=t.frames,
                                       timing=t)

        def announce() -> None:
            """``on_config`` for each configuration whose every case is timed now."""
            for ci, config in enumerate(plan.configs):
                views = range(len(plan.views))
                if ci in reported or any(timed_as[ci, vi] not in timings for vi in views):
                    continue
                reported.append(ci)
                if on_config is not None:
                    on_config(len(reported), len(plan.configs), config,
                              [result((ci, vi)) for vi in views])

        def round_end(index: int, done: dict[Case, Timing], left: int) -> None:
            timings.update({u: _named(plan, u, t) for u, t in done.items()})
            if left and on_round is not None:
                on_round(index + 1, plan.rounds, left)
            announce()

        got = time_cases(units, draw, plan.rule, floor_of=floors(plan, timed_as),
                         begin=begin, on_round=round_end)
        timings.update({u: _named(plan, u, t) for u, t in got.items()})
        announce()
        machine["load_after"] = load_text()
        out = tuple(result(case) for case in cases)
    return Report(plan, out, machine)


#: The signals a terminal or a session sends the whole process group.
_GROUP_SIGNALS = tuple(getattr(signal, name) for name in ("SIGINT", "SIGTERM", "SIGHUP")
                       if hasattr(signal, name))


@contextmanager
def _signals_blocked() -> Iterator[None]:
    """The group's signals blocked in this thread while the block runs (a process
    started then inherits them blocked, and a signal that comes waits until after)."""
    mask = getattr(signal, "pthread_sigmask", None)
    if mask is None:
        yield
        return
    old = mask(signal.SIG_BLOCK, _GROUP_SIGNALS)
    try:
        yield
    finally:
        mask(signal.SIG_SETMASK, old)


def _worker_signals() -> None:
    """A worker's first call, after its imports (made with the signals blocked): Ctrl-C
    and hang-ups are the report's to act on (it ends the workers), SIGTERM ends it."""
    for number in _GROUP_SIGNALS:
        if number != signal.SIGTERM:
            signal.signal(number, signal.SIG_IGN)
    mask = getattr(signal, "pthread_sigmask", None)
    if mask is not None:
        mask(signal.SIG_UNBLOCK, _GROUP_SIGNALS)


def _end_workers(pool: ProcessPoolExecutor) -> None:
    """Stop ``pool``'s workers now, without waiting for their shares: nothing of theirs
    is kept (they write no file)."""
    processes = list((getattr(pool, "_processes", None) or {}).values())  # no public handle
    pool.shutdown(wait=False, cancel_futures=True)
    for process in processes:
        process.kill()
    for process in processes:
        process.join()
    pool.shutdown(wait=True)  # its thread sees them gone and ends


def _quiet_resource_tracker() -> None:
    """Start multiprocessing's resource tracker (a process that unlinks the named
    semaphores of the pool's queues if this process leaves them) with the null device
    as its stderr: the command line ends with ``os._exit``, so after an interrupted
    report it would find them, unlink them, and warn of "leaked semaphore objects".
    (It inherits descriptor 2 as it is, so that is the null device for the moment.)"""
    if os.name != "posix":
        return
    try:
        saved = os.dup(2)
    except OSError:  # no descriptor 2: nothing to warn on
        resource_tracker.ensure_running()
        return
    null = os.open(os.devnull, os.O_WRONLY | os.O_CLOEXEC)
    try:
        os.dup2(null, 2)
        resource_tracker.ensure_running()
    finally:
        os.dup2(saved, 2)
        os.close(saved)
        os.close(null)


def _worker_result(future: Any, share: Sequence[Case], renderer: Renderer, plan: Plan,
                   references: dict[tuple, Capture]) -> dict[Case, Measurement]:
    """A worker's errors; if the worker process could not run (no GL there, killed),
    the same errors measured here instead. A :class:`BumpdemoError` (a problem with the
    input, which this process would meet too) is raised as it is."""
    try:
        return future.result()
    except BumpdemoError:
        raise
    except Exception:  # noqa: BLE001 - the work is redone here, identically
        return {case: _case_accuracy(renderer, plan, references, case) for case in share}
