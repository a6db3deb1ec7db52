"""The one place that loads shader programs.

Shader files live in ``shaders/`` (one folder per technique, shared pieces in
``shaders/common/``). ``#include`` is spliced in with ``#line`` markers so that a
compile error names the real file and line; ``#version 330 core`` and the requested
switches' ``#define`` lines are prepended.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from functools import cache
from pathlib import Path

import moderngl

from ..files.data import data_dir

_INCLUDE = re.compile(r'^\s*#include\s+"([^"]+)"\s*$')
_ERROR_LINE = re.compile(r"(\d+):(\d+)\(\d+\)|ERROR:\s*(\d+):(\d+)")


def shader_path(name: str) -> Path:
    """Path of a shader file, ``name`` relative to ``shaders/`` (e.g. "textured/main.vert")."""
    return data_dir("shaders") / name


@cache
def _read(name: str) -> str:
    return shader_path(name).read_text(encoding="utf-8")


def preprocess(name: str, files: list[str] | None = None) -> tuple[str, list[str]]:
    """Source of shader file ``name`` with includes resolved; also the file table.

    Source-string number k in ``#line`` directives refers to ``files[k]``.
    """
    files = [] if files is None else files
    if name not in files:
        files.append(name)
    index = files.index(name)
    out = [f"#line 1 {index}"]
    for lineno, line in enumerate(_read(name).splitlines(), start=1):
        match = _INCLUDE.match(line)
        if match:
            body, files = preprocess(match.group(1), files)
            out.append(body)
            out.append(f"#line {lineno + 1} {index}")
        else:
            out.append(line)
    return "\n".join(out), files


def _header(defines: Mapping[str, object] | None) -> str:
    lines = ["#version 330 core"]
    for key, value in (defines or {}).items():
        if value is None:
            continue
        lines.append(f"#define {key} {int(value) if isinstance(value, bool) else value}")
    return "\n".join(lines) + "\n"


def _explain(exc: Exception, stage: str, files: list[str]) -> str:
    """Rewrite Mesa's "0:12(3): error" positions into file names."""
    text = str(exc)

    def name(m: re.Match[str]) -> str:
        num, line = (m.group(1), m.group(2)) if m.group(1) else (m.group(3), m.group(4))
        k = int(num)
        return f"{files[k] if k < len(files) else '?'}:{line}"

    return f"{stage} shader failed to compile:\n" + _ERROR_LINE.sub(name, text)


def build_source(name: str, defines: Mapping[str, object] | None = None) -> tuple[str, list[str]]:
    body, files = preprocess(name)
    return _header(defines) + body + "\n", files


def load_program(
    ctx: moderngl.Context,
    vertex: str,
    fragment: str | None = None,
    *,
    fragment_source: str | None = None,
    defines: Mapping[str, object] | None = None,
    varyings: tuple[str, ...] = (),
) -> moderngl.Program:
    """Compile and link a program from shader files (or a generated fragment source).

    ``vertex``/``fragment`` are paths relative to ``shaders/``. ``fragment_source``
    is used instead of a file for generated shaders (the register-combiner compiler).
    """
    vs, vs_files = build_source(vertex, defines)
    if fragment_source is not None:
        fs, fs_files = fragment_source, ["<generated fragment shader>"]
    elif fragment is not None:
        fs, fs_files = build_source(fragment, defines)
    else:
        fs, fs_files = None, []
    try:
        program = ctx.program(vertex_shader=vs, fragment_shader=fs, varyings=varyings)
    except moderngl.Error as exc:
        text = str(exc)
        stage, files = ("fragment", fs_files) if "fragment" in text.lower() else ("vertex",
                                                                                   vs_files)
        raise RuntimeError(_explain(exc, stage, files)) from None
    # What the program is, for errors about it (techniques.base.set_uniforms).
    program.extra = {"label": " + ".join([vertex, *(fs_files[:1])])}
    return program
