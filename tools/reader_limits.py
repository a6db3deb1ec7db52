#!/usr/bin/env python3
"""Time and peak memory of ``bumpdemo combiners FILE --print rc`` on hostile texts.

    python tools/reader_limits.py [--size 16] [--only x=1,rc-comments] [--timeout 120]

Each case is a text of about SIZE MiB (16: just under the reader's 16 MiB bound) of
one shape (``x=1;`` repeated, deep parentheses, a #define chain, a huge comment,
unbalanced braces, RC1.0 scripts of comments or long numbers…), written to a temporary
file and read by the command in a child process. Prints one row per case: its size,
the seconds the command took (wall and CPU), its peak resident memory (the child's own,
from ``wait4``), its exit status and the first words of its last line, plus the load
average, as the figures are from a shared machine. Exits 1 if a case went past
``--max-seconds`` or ``--max-mib`` (defaults: 10 s and 1024 MiB, the readers' promise).
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BOUND = 16 << 20  # MAX_SOURCE_BYTES of bumpdemo.cli.combiners
CALL = ("glCombinerInputNV(GL_COMBINER0_NV, GL_RGB, GL_VARIABLE_A_NV, GL_TEXTURE0_ARB, "
        "GL_UNSIGNED_IDENTITY_NV, GL_RGB);\n")
SETUP = (CALL + "glFinalCombinerInputNV(GL_VARIABLE_D_NV, GL_SPARE0_NV, "
         "GL_UNSIGNED_IDENTITY_NV, GL_RGB);\n")
RC_TAIL = ("\nconst0 = (0.5, 0, 0, 1);\n{ rgb { spare0 = tex0 * const0; } }\n"
           "out.rgb = spare0;\nout.a = spare0;\n")


def _fill(unit: str, size: int, head: str = "", tail: str = "") -> str:
    room = max(size - len(head) - len(tail), 0)
    return head + unit * (room // len(unit)) + tail


def _chain(size: int) -> str:
    lines = ["#define A0 1\n"]
    total, i = len(lines[0]), 1
    while total < size - 64:
        line = f"#define A{i} A{i - 1}\n"
        lines.append(line)
        total += len(line)
        i += 1
    return "".join(lines) + f"x = A{i - 1};\n"


def _macros(size: int) -> str:
    parts, total, i = [], 0, 0
    while total < size:
        part = f"#define M{i} {i}\nx = M{i};\n"
        parts.append(part)
        total += len(part)
        i += 1
    return "".join(parts)


def _parens(size: int) -> str:
    depth = (size - 8) // 2
    return "x = " + "(" * depth + "1" + ")" * depth + ";"


CASES: dict[str, Callable[[int], str]] = {
    "x=1": lambda s: _fill("x=1;", s),
    "x=1+setup": lambda s: _fill("x=1;", s, tail="\n" + SETUP),
    "int a = 1": lambda s: _fill("int a = 1;", s),
    "short lines": lambda s: _fill("x;\n", s),
    "empty statements": lambda s: _fill(";\n", s, head="x;"),
    "one long line": lambda s: _fill("1 + ", s, head="int v = ", tail="1;"),
    "deep parentheses": _parens,
    "define chain": _chain,
    "many macros": _macros,
    "huge comment": lambda s: _fill("x", s, head="/*", tail="*/ x = 1;"),
    "line comments": lambda s: _fill("x = 1; // note\n", s),
    "strings": lambda s: _fill('s = "a;b{c}";\n', s),
    "open braces": lambda s: _fill("{", s),
    "close braces": lambda s: _fill("}", s),
    "brace pairs": lambda s: _fill("{}", s),
    "calls": lambda s: _fill(CALL, s),
    "nested ifdef": lambda s: _fill("#ifdef GL_ARB_multitexture\n", s),
    "if 0 region": lambda s: _fill("x=1;", s, head="#if 0\n", tail="\n#endif\nx;"),
    "unknown ifs": lambda s: _fill("if (u) x = 1;\n", s),
    "rc comments": lambda s: _fill("// comment\n", s, head="!!RC1.0\n", tail=RC_TAIL),
    "rc block comments": lambda s: _fill("/* c */", s, head="!!RC1.0\n", tail=RC_TAIL),
    "rc long number": lambda s: _fill("1", s, head="!!RC1.0\nconst1 = (0.",
                                      tail=", 0, 0, 1);" + RC_TAIL),
    "rc constants": lambda s: _fill("const1 = (0.5, 0, 0, 1);\n", s, head="!!RC1.0\n",
                                    tail=RC_TAIL),
    "rc stage lines": lambda s: _fill("discard = tex0;\n", s, head="!!RC1.0\n{ rgb {\n",
                                      tail="spare0 = tex0; } }\nout.rgb = spare0;\n"),
    "rc braces": lambda s: _fill("{", s, head="!!RC1.0\n"),
    "rc headers": lambda s: _fill("!!RC1.0\n", s, tail=RC_TAIL),
    "rc in C strings": lambda s: _fill('"// c\\n"\n', s, head='nvparse("!!RC1.0\\n"\n',
                                       tail='"out.rgb = tex0;\\n");\n'),
}


def run_case(path: Path, timeout: float) -> tuple[float, float, float, int, str]:
    """(wall seconds, CPU seconds, peak RSS in MiB, exit status, last line) of one run."""
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    started = time.perf_counter()
    with tempfile.TemporaryFile() as err:
        proc = subprocess.Popen([sys.executable, "-m", "bumpdemo", "combiners", str(path),
                                 "--print", "rc"], stdout=subprocess.DEVNULL, stderr=err,
                                env=env, cwd=ROOT)
        deadline = started + timeout
        while True:
            pid, status, usage = os.wait4(proc.pid, os.WNOHANG)
            if pid:
                break
            if time.perf_counter() > deadline:
                proc.kill()
                pid, status, usage = os.wait4(proc.pid, 0)
                break
            time.sleep(0.02)
        wall = time.perf_counter() - started
        proc.returncode = os.waitstatus_to_exitcode(status)
        err.seek(0)
        lines = err.read().decode(errors="replace").strip().splitlines()
    last = lines[-1][:60] if lines else ""
    cpu = usage.ru_utime + usage.ru_stime
    return wall, cpu, usage.ru_maxrss / 1024, proc.returncode, last


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--size", type=float, default=16, help="MiB per case (default 16)")
    parser.add_argument("--only", default="", help="comma-separated case names")
    parser.add_argument("--timeout", type=float, default=120, help="seconds per case")
    parser.add_argument("--max-seconds", type=float, default=10)
    parser.add_argument("--max-mib", type=float, default=1024)
    args = parser.parse_args(argv)
    size = int(args.size * (1 << 20))
    if size >= BOUND:
        size = BOUND - 64  # just under the bound
    names = [n.strip() for n in args.only.split(",") if n.strip()] or list(CASES)
    unknown = [n for n in names if n not in CASES]
    if unknown:
        parser.error(f"no case {unknown[0]!r}; cases: {', '.join(CASES)}")
    print(f"load average {' '.join(f'{x:.2f}' for x in os.getloadavg())}, "
          f"{os.cpu_count()} CPUs, Python {sys.version.split()[0]}")
    print(f"{'case':18} {'MiB':>6} {'wall s':>7} {'CPU s':>7} {'peak MiB':>8} {'exit':>4}  "
          "last line")
    broken = 0
    with tempfile.TemporaryDirectory() as folder:
        for name in names:
            text = CASES[name](size)
            path = Path(folder) / "case.txt"
            path.write_text(text, encoding="utf-8")
            wall, cpu, mib, code, last = run_case(path, args.timeout)
            over = wall > args.max_seconds or mib > args.max_mib or code not in (0, 2)
            broken += over
            print(f"{name:18} {len(text) / (1 << 20):6.2f} {wall:7.2f} {cpu:7.2f} {mib:8.0f} "
                  f"{code:4}  {last}{'  <-- over' if over else ''}", flush=True)
    print(f"load average {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    return 1 if broken else 0


if __name__ == "__main__":
    sys.exit(main())
