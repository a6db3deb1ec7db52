"""The report's plots drawn in helper processes, alongside the heat maps.

Drawing the three plots takes longer than anything the report does after measuring
(matplotlib's import alone is 0.7-1.0 s on this project's machines, each figure
0.5-0.8 s). A helper process imports matplotlib while frames are timed and then draws
the plots all at once, in processes forked for them, while the report renders its heat
maps: on two cores they cost about the time of the longest plot, instead of the import
and the sum of all. (:class:`PlotWorkers` makes ``count`` helpers, each drawing its
share that way; the report uses one, so that matplotlib is imported once.)

The helpers are forked *before* measuring, while the process has no GL context (a
fork of a process with a driver's threads is unsafe). Meanwhile each prepares (imports
matplotlib, draws a throwaway figure) in a thread of the lowest priority there is
(Linux's ``SCHED_IDLE``: it runs only on a core nothing else wants, so the frames timed
meanwhile are not slowed; at normal priority they were, up to 2×), then waits, asleep,
on a pipe. After the measuring, each gets its share of the plots to draw (the
summaries and titles, pickled), draws them at normal priority and sends back PNG bytes
— the very bytes drawing them here gives (``tests/test_report_plots.py``). A helper
whose preparation has not finished :data:`PREPARE_GRACE` seconds after its share
arrived (a machine with no idle core all along: the thread may never run) sends
nothing, and its plots are drawn here. A helper that cannot
draw (it died, matplotlib raised) sends nothing for its plots and they are drawn here
instead, so an error surfaces as it would without helpers; so are those of a helper
that has not answered after :data:`RESULT_TIMEOUT` (it is killed). Ctrl-C and SIGTERM are
the report's to handle: the helpers ignore SIGINT, die quietly on SIGTERM and exit
when their pipe closes (the report ended, however it ended). Without ``os.fork``
(Windows) or where it fails, everything is drawn here.
"""

from __future__ import annotations

import os
import pickle
import select
import signal
import sys
import threading
import time
import warnings
from collections.abc import Callable, Sequence
from typing import Any

#: What the helpers handle their own way (blocked across the fork, see _fork).
_SIGNALS = {signal.SIGINT, signal.SIGTERM} | ({signal.SIGHUP} if hasattr(signal, "SIGHUP")
                                              else set())

#: A plot: its file name, the function drawing it (PNG bytes or None) and its arguments.
PlotJob = tuple[str, Callable[..., "bytes | None"], tuple[Any, ...]]


#: How long the report waits for its helpers' plots before drawing them itself (they
#: take a few seconds; a helper that hangs must not hang the report).
RESULT_TIMEOUT = 120.0
#: How long a helper waits for its idle-priority preparation once its plots arrived
#: (it takes about a second of idle time; a thread starved of it would keep its share of
#: the plots waiting at no benefit: the report draws them itself instead).
PREPARE_GRACE = 5.0


def _prepare_idle(prepare: Callable[[], object]) -> None:
    """Run ``prepare`` in this thread at idle priority (where the platform has it)."""
    try:
        os.sched_setscheduler(0, os.SCHED_IDLE, os.sched_param(0))  # this thread only
    except (AttributeError, OSError):
        return  # no idle class: prepared when the plots arrive, at normal priority
    try:
        prepare()
    except Exception:  # noqa: BLE001 - drawing will raise it again, where it is reported
        pass


def _prepared(prepare: Callable[[], object] | None) -> threading.Thread | None:
    """A started thread preparing at idle priority, or None."""
    if prepare is None:
        return None
    thread = threading.Thread(target=_prepare_idle, args=(prepare,), daemon=True)
    thread.start()
    return thread


def _read_all(fd: int, deadline: float | None = None) -> bytes:
    """Everything until end of file; TimeoutError once ``deadline`` (monotonic) passes."""
    chunks = []
    while True:
        if deadline is not None:
            ready, _, _ = select.select([fd], [], [], max(0.0, deadline - time.monotonic()))
            if not ready:
                raise TimeoutError("a plot helper did not answer")
        chunk = os.read(fd, 1 << 20)
        if not chunk:
            return b"".join(chunks)
        chunks.append(chunk)


def _write_all(fd: int, data: bytes) -> None:
    view = memoryview(data)
    while view:
        view = view[os.write(fd, view):]


def _draw(jobs: Sequence[PlotJob]) -> dict[str, bytes | None]:
    """``{name: bytes | None}`` of each job (one that raised is left out: the parent
    draws it again and reports it)."""
    results: dict[str, bytes | None] = {}
    for name, draw, args in jobs:
        try:
            results[name] = draw(*args)
        except Exception:  # noqa: BLE001 - the parent draws it again and reports it
            pass
    return results


def _end_with_parent(parent: int) -> None:
    """This process is killed when ``parent`` dies (Linux; elsewhere it ends when its
    pipe to the parent breaks, after its plot)."""
    try:
        import ctypes

        ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass
    if os.getppid() != parent:  # it died before the line above
        os._exit(0)


def _draw_in_parallel(jobs: Sequence[PlotJob], ours: Sequence[int] = ()
                      ) -> dict[str, bytes | None]:
    """The jobs drawn at once, the first here and each other one in a process forked
    for it (matplotlib is imported by now: a fork costs milliseconds); a job whose
    process failed is left out (the report draws it). ``ours``: this helper's pipe ends,
    which a drawer closes (a copy kept would hide this helper's end from the report)."""
    me, children = os.getpid(), []
    for job in jobs[1:]:
        read, write = os.pipe()
        try:
            pid = os.fork()
        except OSError:
            os.close(read)
            os.close(write)
            children.append((None, -1, job))
            continue
        if pid == 0:
            code = 0
            try:
                for fd in (read, *ours, *(fd for _, fd, _ in children if fd >= 0)):
                    os.close(fd)
                _end_with_parent(me)
                _write_all(write, pickle.dumps(_draw([job])))
            except BaseException:  # noqa: BLE001 - quietly: the report draws it
                code = 1
            finally:
                os._exit(code)
        os.close(write)
        children.append((pid, read, job))
    results = _draw(jobs[:1])
    for pid, read, job in children:
        if pid is None:
            results.update(_draw([job]))
            continue
        try:
            data = _read_all(read)
            results.update(pickle.loads(data) if data else {})
        except (OSError, pickle.UnpicklingError, EOFError, ValueError):
            pass
        finally:
            os.close(read)
            os.waitpid(pid, 0)
    return results


def _serve(jobs_fd: int, out_fd: int, preparing: threading.Thread | None = None) -> None:
    """The helper: wait for a list of jobs, draw them (at once, see
    :func:`_draw_in_parallel`), send ``{name: bytes | None}``. ``preparing``: the
    idle-priority thread preparing, waited for at most :data:`PREPARE_GRACE` s."""
    data = _read_all(jobs_fd)
    if not data:  # the report ended without plots
        return
    if preparing is not None:
        preparing.join(PREPARE_GRACE)
        if preparing.is_alive():  # starved of idle time: the report draws these itself
            return
    _write_all(out_fd, pickle.dumps(_draw_in_parallel(pickle.loads(data), (jobs_fd, out_fd))))


class PlotWorkers:
    """Helper processes forked now, given their plots later by :meth:`send`.

    Use as a context manager: leaving it ends the helpers (by closing their pipes) and
    reaps them, whatever happened.
    """

    def __init__(self, count: int = 2, prepare: Callable[[], object] | None = None) -> None:
        """``count`` helpers, each running ``prepare`` (no arguments) at idle priority
        while it waits (see the module's docstring)."""
        self._workers: list[tuple[int, int, int]] = []  # (pid, jobs write end, results read end)
        self._jobs: list[PlotJob] = []
        if not hasattr(os, "fork"):
            return
        for _ in range(count):
            try:
                worker = self._fork(self._workers, prepare)
            except OSError:  # no processes left, no memory: draw here instead
                break
            self._workers.append(worker)

    @staticmethod
    def _fork(siblings: Sequence[tuple[int, int, int]],
              prepare: Callable[[], object] | None = None) -> tuple[int, int, int]:
        """One helper. It closes its copies of the earlier helpers' pipe ends: a copy
        of a sibling's job pipe kept open would keep that sibling from ever seeing
        the end of its jobs."""
        jobs_r, jobs_w = os.pipe()
        out_r, out_w = os.pipe()
        for stream in (sys.stdout, sys.stderr):  # nothing buffered is written twice
            try:
                stream.flush()
            except (OSError, ValueError, AttributeError):
                pass
        # No signal between the fork and the helper's own dispositions: a Ctrl-C then
        # would raise KeyboardInterrupt in the child's copy of the caller (its at-fork
        # hooks, or before the try below) and print a traceback or run on as a copy.
        old_mask = signal.pthread_sigmask(signal.SIG_BLOCK, _SIGNALS)
        try:
            with warnings.catch_warnings():
                # Python 3.12+ warns of fork() in a process with threads (here only
                # OpenBLAS's, which it handles); the helper runs no GL and no locks.
                warnings.simplefilter("ignore", DeprecationWarning)
                pid = os.fork()
        except BaseException:
            signal.pthread_sigmask(signal.SIG_SETMASK, old_mask)
            for fd in (jobs_r, jobs_w, out_r, out_w):
                os.close(fd)
            raise
        if pid == 0:  # the helper: never returns
            code = 0
            try:
                signal.signal(signal.SIGINT, signal.SIG_IGN)  # the report handles Ctrl-C
                for number in _SIGNALS - {signal.SIGINT}:
                    signal.signal(number, signal.SIG_DFL)  # SIGTERM, SIGHUP: end quietly
                signal.pthread_sigmask(signal.SIG_SETMASK, old_mask)
                for fd in (jobs_w, out_r, *(f for _, *ends in siblings for f in ends)):
                    os.close(fd)
                _serve(jobs_r, out_w, _prepared(prepare))
            except BaseException:  # noqa: BLE001 - quietly: the parent draws instead
                code = 1
            finally:
                os._exit(code)
        signal.pthread_sigmask(signal.SIG_SETMASK, old_mask)
        os.close(jobs_r)
        os.close(out_w)
        return pid, jobs_w, out_r

    def send(self, jobs: Sequence[PlotJob]) -> None:
        """Hand ``jobs`` to the helpers in contiguous shares (three plots, two helpers:
        the first plot, then the other two) and return at once; collect with
        :meth:`results`. Without helpers, nothing happens until then."""
        self._jobs = list(jobs)
        n, w = len(self._jobs), len(self._workers)
        shares = [self._jobs[k * n // w:(k + 1) * n // w] for k in range(w)]
        for _pid, jobs_w, _ in self._workers:
            share = shares.pop(0)
            if not share:  # nothing to draw: the helper sees the end at once and exits
                continue
            try:
                _write_all(jobs_w, pickle.dumps(share))
            except (OSError, pickle.PicklingError, AttributeError, TypeError):
                pass  # the helper gets EOF and exits; its plots are drawn here
        for k, (pid, jobs_w, out_r) in enumerate(self._workers):
            os.close(jobs_w)
            self._workers[k] = (pid, -1, out_r)

    def results(self) -> dict[str, bytes | None]:
        """Every sent job's PNG bytes (or None: nothing to plot, no matplotlib), from the
        helpers where they drew it, drawn here otherwise."""
        results: dict[str, bytes | None] = {}
        if not self._jobs:  # nothing was sent: no helper has anything to answer
            self.close(kill=True)
            return results
        deadline = time.monotonic() + RESULT_TIMEOUT
        for _, _, out_r in self._workers:
            try:
                data = _read_all(out_r, deadline)
                results.update(pickle.loads(data) if data else {})
            except (OSError, pickle.UnpicklingError, EOFError, ValueError):  # TimeoutError too
                pass
        self.close(kill=True)  # each has answered or is past its time
        for name, draw, args in self._jobs:
            if name not in results:
                results[name] = draw(*args)
        return {name: results[name] for name, _, _ in self._jobs}

    def close(self, kill: bool = False) -> None:
        """End and reap the helpers: closing its pipe ends a waiting one; ``kill`` ends
        one that may still be drawing (the report is being interrupted)."""
        workers, self._workers = self._workers, []
        for pid, jobs_w, out_r in workers:
            for fd in (jobs_w, out_r):
                if fd >= 0:
                    try:
                        os.close(fd)
                    except OSError:
                        pass
            if kill:
                try:
                    os.kill(pid, signal.SIGKILL)
                except OSError:
                    pass
        for pid, _, _ in workers:
            try:
                os.waitpid(pid, 0)
            except (ChildProcessError, InterruptedError):
                pass

    def __enter__(self) -> PlotWorkers:
        return self

    def __exit__(self, exc_type: type[BaseException] | None, *exc: object) -> None:
        self.close(kill=exc_type is not None)
