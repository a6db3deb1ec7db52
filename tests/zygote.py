"""``python -m bumpdemo`` as a real process, forked from a warm interpreter.

A test that needs a process of its own (closed or full descriptors, pipes, signals, an
exit status, ``os._exit``) used to pay for a new interpreter each time: 0.25-0.45 s of
start-up and imports on this project's machines, about a hundred times a suite. The
zygote is one interpreter per test worker that has imported NumPy, moderngl, Pillow and
bumpdemo's command line, and forks a child for each run. The child is set up as the
interpreter would set up ``python -m bumpdemo ARGS`` (its descriptors 0-2 and new
``sys.std*`` on them as ``Python/pylifecycle.c`` makes them, the environment, the
working directory, ``sys.argv``, the signal dispositions, nothing else inherited) and
then runs ``bumpdemo.__main__`` as ``-m`` runs it.

:class:`ZygotePopen` is a :class:`subprocess.Popen` whose child comes from the zygote:
pipes, ``communicate``, timeouts, ``send_signal`` and the return code (``-N`` for a
signal) behave as Popen's. :func:`popen` and :func:`run` pick it where it gives the same
process as a new interpreter, and a real one otherwise: a different interpreter or
module, ``preexec_fn``, a new session or process group, passed descriptors, or an
environment that differs in what an interpreter reads while it starts (``PYTHON*``,
the locale, the BLAS thread pools) or in ``PYTHONPATH``. What it cannot show, and what
the tests that need it keep a new interpreter for (``fresh=True`` or ``-c``): the
imports a command makes (``tests/test_startup.py``) and the interpreter's own start-up.

Protocol: the test worker holds one end of a SOCK_SEQPACKET pair; per run it sends a
pickled request with the run's socket and the child's descriptors attached. The zygote
forks a nanny per run (so that the zygote never waits), the nanny forks the child,
sends its pid and then its wait status. The zygote runs as ``python -c`` (its
``__main__`` is the child's to run bumpdemo's in).
"""

from __future__ import annotations

import atexit
import errno
import inspect
import os
import pickle
import select
import signal
import socket
import struct
import subprocess
import sys
import threading
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
#: What the zygote imports before it forks: the libraries every command needs and the
#: command line's modules (none of them opens a GL driver at import).
PRELOAD = ("numpy", "moderngl", "PIL.Image", "PIL.PngImagePlugin", "bumpdemo.cli",
           "bumpdemo.cli.common", "bumpdemo.rendering", "bumpdemo.files.outputs")
#: Variables an interpreter (or a library it imports) reads while it starts: a child
#: forked from the zygote would miss a change of them, so such a run gets a real process.
_STARTUP_PREFIXES = ("PYTHON", "LC_", "OPENBLAS", "OMP_", "MKL_", "GOTO", "NUMPY")
_STARTUP_NAMES = ("LANG", "LANGUAGE")
#: What the zygote runs: bumpdemo, and the probe that checks it is a new interpreter's run.
MODULES = ("bumpdemo", "tests.zygote_probe")
_MAX_MESSAGE = 1 << 20
_PID, _STATUS = struct.Struct("=q"), struct.Struct("=qi")


# ---- the zygote (its own process) ----------------------------------------------------------
def _serve(control: socket.socket) -> None:
    """Fork a nanny per request until the test worker closes its end."""
    signal.signal(signal.SIGCHLD, signal.SIG_IGN)  # nannies are reaped by the kernel
    while True:
        try:
            data, fds, _, _ = socket.recv_fds(control, _MAX_MESSAGE, 8)
        except InterruptedError:
            continue
        if not data:
            return
        if os.fork() == 0:
            try:
                _nanny(control, pickle.loads(data), fds)
            finally:
                os._exit(70)
        for fd in fds:
            os.close(fd)


def _nanny(control: socket.socket, request: dict[str, Any], fds: list[int]) -> None:
    """Fork the child, then tell the worker its pid and, when it ends, its wait status."""
    control.close()
    signal.signal(signal.SIGCHLD, signal.SIG_DFL)
    report, stdio = socket.socket(fileno=fds[0]), fds[1:]
    pid = os.fork()
    if pid == 0:
        report.close()
        _child(request, stdio)
    for fd in stdio:
        os.close(fd)
    report.sendall(_PID.pack(pid))
    while True:
        try:
            _, status = os.waitpid(pid, 0)
            break
        except InterruptedError:
            continue
    report.sendall(_STATUS.pack(pid, status))
    os._exit(0)


def _stream(fd: int, write: bool, like: Any, *, errors: str | None = None) -> Any:
    """``sys.std*`` on ``fd`` as the interpreter makes it (None: the descriptor is not
    open), with ``like``'s encoding; stderr is line-buffered, the others when a tty, none
    of them with PYTHONUNBUFFERED (then writes go straight to the descriptor)."""
    import io

    try:
        os.fstat(fd)
    except OSError:
        return None
    unbuffered = bool(os.environ.get("PYTHONUNBUFFERED"))
    raw = io.FileIO(fd, "wb" if write else "rb", closefd=False)
    buf: Any = raw if (write and unbuffered) else (
        io.BufferedWriter(raw) if write else io.BufferedReader(raw))
    stream = io.TextIOWrapper(buf, like.encoding, errors or like.errors, newline="\n",
                              line_buffering=not unbuffered and (raw.isatty() or fd == 2),
                              write_through=unbuffered)
    stream.mode = "w" if write else "r"
    return stream


def _child(request: dict[str, Any], stdio: list[int]) -> None:
    """Become ``python -m MODULE ARGS``; never returns."""
    import runpy

    code = 1
    try:
        signal.pthread_sigmask(signal.SIG_SETMASK, [])
        for target, fd in enumerate(stdio):
            if fd != target:
                os.dup2(fd, target)
        for target in request["closed"]:
            os.close(target)
        os.closerange(3, 1 << 16)  # the received copies and anything else of the zygote's
        os.environ.clear()
        os.environ.update(request["env"])
        os.chdir(request["cwd"])
        sys.path[0] = os.getcwd()  # what -m puts first
        old = (sys.stdin, sys.stdout, sys.stderr)
        _keep.append(old)  # their descriptors are 0-2: never closed by a collector
        sys.stdin = sys.__stdin__ = _stream(0, False, old[0])
        sys.stdout = sys.__stdout__ = _stream(1, True, old[1])
        sys.stderr = sys.__stderr__ = _stream(2, True, old[2], errors="backslashreplace")
        sys.argv = ["-m", *request["args"]]
        try:
            runpy._run_module_as_main(request["module"],  # type: ignore[attr-defined]
                                      alter_argv=True)
            code = 0
        except SystemExit as exc:
            code = _exit_code(exc.code)
        except KeyboardInterrupt:
            _print_exception()
            _finish()
            signal.signal(signal.SIGINT, signal.SIG_DFL)  # as the interpreter exits on it
            os.kill(os.getpid(), signal.SIGINT)
        except BaseException:  # noqa: BLE001 - printed as the interpreter prints it
            _print_exception()
            code = 1
        code = _finish(code)
    finally:
        os._exit(code)


_keep: list[object] = []


def _print_exception() -> None:
    """The traceback as ``python -m`` prints it: from runpy's frame on, not ours."""
    kind, value, tb = sys.exc_info()
    tb = tb.tb_next if tb is not None else None
    sys.excepthook(kind, value.with_traceback(tb), tb)  # type: ignore[arg-type, union-attr]


def _exit_code(value: object) -> int:
    """The status the interpreter gives ``SystemExit(value)``."""
    if value is None:
        return 0
    if isinstance(value, int):
        return value & 0xFF
    print(value, file=sys.stderr)
    return 1


def _finish(code: int = 1) -> int:
    """The interpreter's exit: other threads joined, atexit run, stdout and stderr
    flushed (a failed flush of stdout is status 120, as there)."""
    threading._shutdown()  # type: ignore[attr-defined]
    atexit._run_exitfuncs()
    for name in ("stdout", "stderr"):
        stream = getattr(sys, name)
        try:
            if stream is not None:
                stream.flush()
        except Exception:  # noqa: BLE001
            if name == "stdout":
                code = 120
    return code


def _main() -> None:
    for name in PRELOAD:
        __import__(name)
    _serve(socket.socket(fileno=int(sys.argv[1])))


# ---- the test worker's side ---------------------------------------------------------------
class ZygoteUnavailable(OSError):
    """The zygote cannot start this child (it could not start, or it is gone): the
    caller starts a real process instead."""


class _Zygote:
    """The zygote this process started (one per process, started on first use, started
    again after it died). Where it cannot start at all (no SOCK_SEQPACKET, as on macOS),
    every run gets a real process."""

    def __init__(self) -> None:
        self.lock = threading.Lock()
        self.control: socket.socket | None = None
        self.proc: subprocess.Popen[bytes] | None = None
        self.env: dict[str, str] = {}
        self.owner = 0
        self.impossible = False

    def start(self) -> None:
        """Start the zygote now (it imports while the caller goes on)."""
        with self.lock:
            if self.impossible or (self.control is not None and self.owner == os.getpid()):
                return
            try:
                ours, theirs = socket.socketpair(socket.AF_UNIX, socket.SOCK_SEQPACKET)
            except (OSError, AttributeError):
                self.impossible = True
                return
            self.env = dict(os.environ)
            try:
                self.proc = subprocess.Popen(
                    [sys.executable, "-c", "from tests.zygote import _main; _main()",
                     str(theirs.fileno())],
                    pass_fds=(theirs.fileno(),), cwd=ROOT, env=self.env,
                    stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL)
            except OSError:
                ours.close()
                self.impossible = True
                return
            finally:
                theirs.close()
            if self.owner != os.getpid():
                atexit.register(self.stop)
            self.control, self.owner = ours, os.getpid()

    def stop(self) -> None:
        """Close the zygote's socket (it exits) and wait for it."""
        if self.control is not None and self.owner == os.getpid():
            self.control.close()
            self.control = None
            if self.proc is not None:
                try:
                    self.proc.wait(timeout=10)
                except subprocess.TimeoutExpired:
                    self.proc.kill()
                    self.proc.wait()

    def send(self, request: dict[str, Any], fds: Sequence[int]) -> None:
        self.start()
        with self.lock:
            if self.control is None:
                raise ZygoteUnavailable(errno.ECHILD, "the test zygote is not running")
            try:
                socket.send_fds(self.control, [pickle.dumps(request)], list(fds))
            except OSError as exc:  # it died: the next run starts a new one
                self.control.close()
                self.control = None
                if self.proc is not None:
                    self.proc.poll()  # reaped
                raise ZygoteUnavailable(exc.errno, "the test zygote is gone") from exc

    def compatible(self, env: Mapping[str, str]) -> bool:
        """Whether a child with ``env`` starts as a new interpreter with it would."""
        self.start()
        if self.impossible:
            return False
        names = {n for n in (*env, *self.env)
                 if n.startswith(_STARTUP_PREFIXES) or n in _STARTUP_NAMES}
        return all(_same(n, env.get(n), self.env.get(n)) for n in names)


def _same(name: str, asked: str | None, ours: str | None) -> bool:
    if name == "PYTHONPATH":  # the checkout itself, given or not, is the same import path
        return {p for p in (asked or "").split(os.pathsep) if p} - {str(ROOT)} == \
               {p for p in (ours or "").split(os.pathsep) if p} - {str(ROOT)}
    return asked == ours


_ZYGOTE = _Zygote()
start = _ZYGOTE.start


class ZygotePopen(subprocess.Popen):
    """:class:`subprocess.Popen` for ``[sys.executable, "-m", MODULE, *ARGS]`` whose
    child the zygote forks (MODULE: one of :data:`MODULES`).
    ``closed``: descriptors (0-2) the child starts without, as ``>&-`` in a shell."""

    def __init__(self, args: Sequence[str], *, closed: Sequence[int] = (),
                 **kwargs: Any) -> None:
        self._closed = tuple(closed)
        self._report: socket.socket | None = None
        super().__init__(args, **kwargs)

    def _execute_child(self, *args: Any) -> None:  # noqa: D401 - Popen's hook
        given = dict(zip(_CHILD_PARAMETERS, args, strict=True))
        env = dict(os.environ if given["env"] is None else given["env"])
        cwd = os.fspath(given["cwd"]) if given["cwd"] is not None else os.getcwd()
        stdio = [given["p2cread"], given["c2pwrite"], given["errwrite"]]
        stdio = [i if fd == -1 else fd for i, fd in enumerate(stdio)]  # -1: inherited
        ours, theirs = socket.socketpair()
        try:
            _ZYGOTE.send({"module": given["args"][2], "args": list(given["args"][3:]),
                          "env": env, "cwd": cwd,
                          "closed": self._closed}, [theirs.fileno(), *stdio])
        except BaseException:
            ours.close()
            raise
        finally:
            theirs.close()
        self._report = ours
        pid = _recv_exact(ours, _PID.size)
        if pid is None:
            ours.close()
            raise ZygoteUnavailable(errno.ECHILD, "the test zygote did not start the child")
        self.pid = _PID.unpack(pid)[0]
        self._close_pipe_fds(*(given[n] for n in ("p2cread", "p2cwrite", "c2pread",
                                                  "c2pwrite", "errread", "errwrite")))

    def _try_wait(self, wait_flags: int) -> tuple[int, int]:
        report = self._report
        if report is None:
            return self.pid, 0
        if wait_flags & os.WNOHANG and not select.select([report], [], [], 0)[0]:
            return 0, 0
        data = _recv_exact(report, _STATUS.size)
        report.close()
        self._report = None
        if data is None:  # the nanny died: report what a vanished child reports
            return self.pid, 0
        pid, status = _STATUS.unpack(data)
        return pid, status

    def _internal_poll(self, _deadstate: int | None = None, **_: Any) -> int | None:
        if self.returncode is None and self._waitpid_lock.acquire(False):
            try:
                if self.returncode is None:
                    pid, status = self._try_wait(os.WNOHANG)
                    if pid == self.pid:
                        self._handle_exitstatus(status)
            finally:
                self._waitpid_lock.release()
        return self.returncode


_CHILD_PARAMETERS = tuple(p for p in inspect.signature(
    subprocess.Popen._execute_child).parameters if p != "self")  # type: ignore[attr-defined]


def _recv_exact(sock: socket.socket, size: int) -> bytes | None:
    data = b""
    while len(data) < size:
        chunk = sock.recv(size - len(data))
        if not chunk:
            return None
        data += chunk
    return data


_FRESH_ONLY = {"preexec_fn", "start_new_session", "process_group", "pass_fds", "user",
               "group", "extra_groups", "umask", "executable", "shell", "close_fds"}


def popen(args: Sequence[str], *, fresh: bool = False, closed: Sequence[int] = (),
          **kwargs: Any) -> subprocess.Popen:
    """``subprocess.Popen(args, **kwargs)``: from the zygote where that is the same
    process (``[sys.executable, "-m", MODULE, ...]`` for one of :data:`MODULES`, and
    nothing only a new interpreter gives), else a real one; ``fresh=True`` always a real
    one."""
    args = [os.fspath(a) for a in args]
    env = kwargs.get("env")
    if (not fresh and list(args[:2]) == [sys.executable, "-m"] and len(args) > 2
            and args[2] in MODULES
            and not _FRESH_ONLY & kwargs.keys() and os.name == "posix"
            and _ZYGOTE.compatible(os.environ if env is None else env)):
        try:
            return ZygotePopen(args, closed=closed, **kwargs)
        except ZygoteUnavailable:
            pass  # a real process, below
    if closed:
        kwargs["preexec_fn"] = lambda: [os.close(fd) for fd in closed]
    return subprocess.Popen(args, **kwargs)


def run(args: Sequence[str], *, input: Any = None, timeout: float | None = None,  # noqa: A002
        check: bool = False, capture_output: bool = False, fresh: bool = False,
        closed: Sequence[int] = (), **kwargs: Any) -> subprocess.CompletedProcess:
    """:func:`subprocess.run` through :func:`popen`."""
    if input is not None:
        kwargs["stdin"] = subprocess.PIPE
    if capture_output:
        kwargs["stdout"] = kwargs["stderr"] = subprocess.PIPE
    with popen(args, fresh=fresh, closed=closed, **kwargs) as process:
        try:
            stdout, stderr = process.communicate(input, timeout=timeout)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()
            raise
        except BaseException:
            process.kill()
            raise
        code = process.poll()
    if check and code:
        raise subprocess.CalledProcessError(code, process.args, stdout, stderr)
    return subprocess.CompletedProcess(process.args, code, stdout, stderr)
