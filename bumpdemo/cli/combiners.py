"""``bumpdemo combiners FILE...``: period pixel-pipeline code, read, shown and rendered.

A FILE holds C calls or an nvparse ``!!RC1.0`` / ``!!TS1.0`` script (told apart by its
content; shipped examples by name); several apply in order. ``--print`` shows C, RC1.0,
TS1.0 or GLSL; ``--out`` and ``--view`` draw it on the torus (texture shaders:
:mod:`.texture_shaders`). Errors are one line, exit status 2.
"""

from __future__ import annotations

import argparse
import os
import re
import shlex
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import NoReturn

import numpy as np

from ..combiners import (
    PROFILE_NAMES,
    PROFILES_BY_NAME,
    CombinerConfig,
    CombinerError,
    c_source,
    compile_glsl,
    rc_source,
    used_resources,
)
from ..combiners.bindings import (
    DEFAULT_BINDINGS,
    SOURCES,
    check_bindings,
    source_name,
    texture_targets,
)
from ..combiners.registers import TEXTURES
from ..errors import BumpdemoError, clip
from ..files.inputs import read_input
from ..files.outputs import (
    check_output,
    refuse_overwriting_inputs,
    write_text,
)
from ..gl.context import BACKENDS
from ..maps.assets import asset_path
from ..readers import embedded_scripts, is_rc, parse_rc, read_c
from ..readers.combiner_calls import CALLS
from ..rendering import Renderer
from ..scene import Scene, parse_float
from ..techniques.combiner_setup import PRIMARY_ALPHAS, CombinerSetupTechnique
from . import texture_shaders
from .common import (
    BACKEND_HELP,
    PROG,
    OneLineParser,
    add_scene_arguments,
    one_line,
    parse_size,
    scene_from_args,
    scene_inputs,
    tell,
)

EXAMPLES = "combiners"  # the folder of assets/ holding the shipped setups

DESCRIPTION = (
    "Read register-combiner and texture-shader code as written in 2000-2003 - C calls "
    "(glCombinerInputNV, glTexEnvi(GL_TEXTURE_SHADER_NV, ...), ...) or nvparse !!RC1.0 and "
    "!!TS1.0 scripts, several files applied in the order given - and print it as C, RC1.0, "
    "TS1.0 or GLSL, render it on the torus or open it in the viewer. Without texture "
    "shaders, texture units default to the Dot3 layout 0=normalmap 1=cube:L 2=cube:H "
    "3=colour (--bind); with them, each unit binds the map its operation wants (--tex) "
    "and reads the texture coordinates period programs gave it (--coords). The primary "
    "and secondary colours are per-vertex lighting. Shipped examples: "
)


def shipped_examples() -> list[str]:
    try:
        return sorted(p.name for p in asset_path(EXAMPLES).iterdir() if p.is_file())
    except FileNotFoundError:
        return []


def parse_binding(text: str) -> tuple[int, str]:
    """argparse type: ``UNIT=SOURCE`` (``1=cube:L``, ``tex0=colour``)."""
    unit, sep, source = text.partition("=")
    unit = unit.strip().removeprefix("tex")
    last = len(TEXTURES) - 1  # the register table's units; the profile checks its own count
    if not sep or not unit.isascii() or not unit.isdigit() or not 0 <= int(unit) <= last:
        raise argparse.ArgumentTypeError(f"expected UNIT=SOURCE with UNIT 0..{last}, "
                                         f"got {text!r}")
    try:
        return int(unit), source_name(source)
    except BumpdemoError as exc:
        raise argparse.ArgumentTypeError(f"{exc} (in {text!r})") from None


def parse_alias(text: str) -> tuple[str, str]:
    """argparse type: ``NAME=glCall`` (``rc::parameter=glCombinerParameterfvNV``)."""
    name, sep, call = text.partition("=")
    if not sep or not name.strip() or call.strip() not in CALLS:
        raise argparse.ArgumentTypeError(
            f"expected NAME=glCall with one of {', '.join(sorted(CALLS))}, got {clip(text)}")
    return name.strip(), call.strip()


def parse_define(text: str) -> tuple[str, float]:
    """argparse type: ``NAME=VALUE``, a C identifier and a number."""
    name, sep, value = text.partition("=")
    if not sep or not name.strip().isidentifier():
        raise argparse.ArgumentTypeError(f"expected NAME=VALUE, got {clip(text)}")
    try:
        number = parse_float(value.strip())  # the command line's one number grammar
    except ValueError:
        raise argparse.ArgumentTypeError(f"{name.strip()}: VALUE must be a number, got "
                                         f"{clip(value)}") from None
    return name.strip(), number


def _add_setup_options(p: argparse.ArgumentParser) -> None:
    """The options a setup file may also give in its ``bumpdemo:`` comment line (every
    default None or empty, so that what the command line gives can win)."""
    p.add_argument("--profile", choices=PROFILE_NAMES, default=None,
                   help="card whose limits the setup must fit (default: geforce3)")
    p.add_argument("--bind", action="append", type=parse_binding, default=[],
                   metavar="UNIT=SOURCE",
                   help=f"texture unit (0.. the profile's last) bound to one of "
                        f"{', '.join(SOURCES)} (repeatable)")
    p.add_argument("--alias", action="append", type=parse_alias, default=[],
                   metavar="NAME=glCall",
                   help="C: read calls of the wrapper NAME (rc::parameter) as the GL call "
                        "glCall (repeatable)")
    p.add_argument("--define", action="append", type=parse_define, default=[],
                   metavar="NAME=VALUE",
                   help="C: the value of a variable that if/else tests (repeatable)")
    p.add_argument("--size", type=parse_size, default=None, metavar="WxH",
                   help="picture size in pixels for --out (default: 512x512)")
    p.add_argument("--backend", choices=("auto", *BACKENDS), default=None,
                   help=BACKEND_HELP)
    p.add_argument("--primary-alpha", choices=PRIMARY_ALPHAS, default=None,
                   help="the primary colour's alpha: one (default, as fixed-function "
                        "lighting gives it) or self-shadow, lut's ramp clamp(8 L_z, 0, 1)")
    add_scene_arguments(p)


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register the ``combiners`` subcommand on ``bumpdemo``'s subparsers."""
    p = subparsers.add_parser(
        "combiners", help="read period combiner and texture-shader code (C, RC1.0, TS1.0), "
        "print or render it",
        description=DESCRIPTION + ", ".join(shipped_examples()) + ". A file may give its "
        "own options in a comment line such as `// bumpdemo: --bind 1=height` (or `# "
        "bumpdemo: ...`): --profile, --bind, --size, --backend and the scene options; "
        "those given on the command line win.")
    source = p.add_argument("files", metavar="FILE", nargs="+",
                            help="C, RC1.0 or TS1.0 files applied in the order given (- reads "
                            "standard input), or shipped example names")
    source.completions = shipped_examples()  # type: ignore[attr-defined]  # for Tab
    p.add_argument("--print", dest="form", choices=("c", "rc", "ts", "glsl"),
                   help="print the setup as C calls (texture shaders too), an RC1.0 or TS1.0 "
                   "script or the compiled GLSL")
    p.add_argument("--out", metavar="PATH", help="render the setup on the torus to a picture "
                   "(format by extension; - writes PNG to stdout)")
    p.add_argument("--view", action="store_true", help="open the setup in the viewer (orbit, "
                   "light and difference view as in bumpdemo view)")
    texture_shaders.add_arguments(p)
    _add_setup_options(p)
    return p


#: Setups are small texts; a larger FILE is refused before it is read.
MAX_SOURCE_BYTES = 16 << 20
#: ``// bumpdemo: OPTIONS`` or ``# bumpdemo: OPTIONS``, a line of its own.
_OPTION_LINE = re.compile(r"^[ \t]*(?://|#)[ \t]*bumpdemo:(.*)$", re.M)
_MAX_OPTION_LINES = 8


def resolve(name: str) -> Path:
    """FILE as given (``-``: standard input), else the shipped example of that name."""
    path = Path(name)
    if name == "-" or os.path.lexists(path):
        return path
    if "/" not in name and name in shipped_examples():
        return asset_path(f"{EXAMPLES}/{name}")
    raise BumpdemoError(f"{name}: no such file, and no shipped example of that name "
                        f"(shipped: {', '.join(shipped_examples())})")


def label(path: Path) -> str:
    """How messages name FILE."""
    return "stdin" if str(path) == "-" else path.name


#: What a setup file may hold, as the errors about unreadable files say.
EXPECTED = "expected C, RC1.0 or TS1.0"


def read_text(path: Path) -> str:
    """FILE's text (a regular file or stdin, bounded, never blocking on a FIFO), without a
    UTF-8 byte order mark; empty input is an error saying so."""
    data = read_input(path, MAX_SOURCE_BYTES)
    try:
        text = data.decode("utf-8").removeprefix("\ufeff")
    except UnicodeDecodeError:
        raise BumpdemoError(f"{label(path)}: is not a text file ({EXPECTED})"
                            ) from None
    if not text.strip():
        if str(path) == "-":
            raise BumpdemoError("stdin: no data (pipe a C, RC1.0 or TS1.0 setup into "
                                "bumpdemo combiners -)")
        raise BumpdemoError(f"{label(path)}: is empty ({EXPECTED})")
    return text


class _FileOptionParser(OneLineParser):
    """The options of a ``bumpdemo:`` comment line; an error names the file and line."""

    where = ""

    def error(self, message: str) -> NoReturn:  # type: ignore[override]
        raise BumpdemoError(f"{self.where}: {one_line(message)}")


def file_options(text: str, name: str) -> tuple[argparse.Namespace, list[str]] | None:
    """The options FILE's ``bumpdemo:`` comment lines give, and those lines (as
    ``line N: TEXT``); None if it has none."""
    found = []
    for match in _OPTION_LINE.finditer(text):
        found.append((text.count("\n", 0, match.start()) + 1, match.group(1).strip()))
        if len(found) > _MAX_OPTION_LINES:
            raise BumpdemoError(f"{name}: more than {_MAX_OPTION_LINES} 'bumpdemo:' option "
                                "lines; put the options on one line")
    if not found:
        return None
    parser = _FileOptionParser(prog=f"{PROG} combiners", add_help=False)
    _add_setup_options(parser)
    namespace = argparse.Namespace(bind=[], assignments=[], alias=[], define=[])
    for line, options in found:
        parser.where = f"{name} line {line}: bumpdemo: options"
        try:
            words = shlex.split(options)
        except ValueError as exc:
            parser.error(str(exc))
        parser.parse_args(words, namespace=namespace)
    return namespace, [f"line {line}: {options}" for line, options in found]


def merge_file_options(args: argparse.Namespace, given: argparse.Namespace) -> None:
    """The file's options under the command line's: a flag given on the command line wins;
    --bind and --set add up (the command line's last)."""
    for name in ("profile", "size", "backend", "primary_alpha", "scene", "light", "heightfield",
                 "texture"):
        if getattr(args, name, None) is None:
            setattr(args, name, getattr(given, name, None))
    args.bind = list(getattr(given, "bind", [])) + list(args.bind)
    args.alias = list(getattr(given, "alias", [])) + list(args.alias)
    args.define = list(getattr(given, "define", [])) + list(args.define)
    args.assignments = list(getattr(given, "assignments", [])) + list(args.assignments)


def load(path: Path, profile_name: str) -> tuple[CombinerConfig, str, list[str]]:
    """(configuration, "RC1.0" | "C", notes about skipped statements)."""
    return load_text(read_text(path), path, profile_name)


def load_text(text: str, path: Path, profile_name: str,
              aliases: Sequence[tuple[str, str]] = (),
              variables: Sequence[tuple[str, float]] = ()
              ) -> tuple[CombinerConfig, str, list[str]]:
    """(configuration, "RC1.0" | "C", notes about skipped statements); ``aliases`` and
    ``variables`` are the C reader's (``--alias``, ``--define``)."""
    name = label(path)
    profile = PROFILES_BY_NAME[profile_name]
    try:
        if is_rc(text):
            return parse_rc(text, profile=profile), "RC1.0", []
        parsed = read_c(text, profile=profile, aliases=dict(aliases),
                        variables=dict(variables))
    except CombinerError as exc:
        raise BumpdemoError(f"{name}: {exc}") from None
    scripts = embedded_scripts(text)
    if parsed.calls == 0 and scripts:  # nvparse("!!RC1.0 ...") in C: read the script
        line, script = scripts[0]
        try:
            config = parse_rc(script, profile=profile)
        except CombinerError as exc:
            raise BumpdemoError(f"{name}: the RC1.0 string at line {line}: {exc}") from None
        notes = [f"{name}: read the RC1.0 script in the string at line {line}"]
        if len(scripts) > 1:
            notes.append(f"{name}: {len(scripts) - 1} more RC1.0 string(s) not read "
                         f"(lines {', '.join(str(n) for n, _ in scripts[1:])})")
        return config, "RC1.0 in C strings", notes
    if parsed.calls == 0:
        raise NoCombinerCalls(f"{name}: no register-combiner calls found (an RC1.0 script "
                              "starts with !!RC1.0)")
    notes = []
    if parsed.ignored:
        notes.append(f"{name}: skipped {len(parsed.ignored)} statement(s) that set no "
                     f"combiner state (line {parsed.ignored_lines()})")
    return parsed.config, "C", notes


class NoCombinerCalls(BumpdemoError):
    """A C file with no register-combiner call (it may still set texture shaders)."""


def bindings_from(args: argparse.Namespace, config: CombinerConfig) -> dict[int, str]:
    """The Dot3 layout on the profile's units, overridden by ``--bind``."""
    bindings = {u: s for u, s in DEFAULT_BINDINGS.items() if u < config.profile.texture_units}
    bindings.update(dict(args.bind))
    check_bindings(config, bindings)
    return bindings


def read_files(args: argparse.Namespace, paths: Sequence[Path]
               ) -> list[tuple[Path, str, list[str] | None]]:
    """Every FILE's text and its ``bumpdemo:`` option lines (merged into ``args`` in
    order; the command line wins)."""
    texts = []
    for path in paths:
        text = read_text(path)
        options = file_options(text, label(path))
        if options is not None:
            merge_file_options(args, options[0])
        texts.append((path, text, None if options is None else options[1]))
    return texts


def run(args: argparse.Namespace) -> int:
    paths = [resolve(name) for name in args.files]
    out = None if args.out is None else check_output(args.out)  # format by extension
    written = [None if out is None else out.path]  # --out's file; stdout is always checked
    refuse_overwriting_inputs(written, [("combiner setup", path) for path in paths])
    name = ", ".join(label(path) for path in paths)
    try:
        texts = read_files(args, paths)
        profile = args.profile or "geforce3"
        if len(texts) == 1 and not texture_shaders.mentions_texture_shaders(texts[0][1]):
            path, text, _ = texts[0]
            config, kind, notes = load_text(text, path, profile, args.alias, args.define)
            setup = None
        else:
            setup = texture_shaders.read_texts(texts, profile, args.alias, args.define)
            config, kind, notes = setup.pipeline.combiners, " + ".join(setup.kinds), []
    except MemoryError:
        raise BumpdemoError(f"{label(paths[-1])}: out of memory reading the setup; give a "
                            "smaller file") from None
    scene = scene_from_args(args)
    refuse_overwriting_inputs(written, scene_inputs(scene, args)
                              + [("texture image", Path(source)) for _, source, _ in
                                 args.tex if source not in texture_shaders.MAPS])
    for note in notes:
        tell(f"bumpdemo: note: {note}")
    if setup is not None and texture_shaders.sets_texture_shaders(setup.pipeline):
        return texture_shaders.run_pipeline(args, setup, scene, out, name)
    if config is None:
        raise BumpdemoError(f"{name}: sets neither texture shaders nor register combiners")
    options = [lines for _, _, lines in texts if lines is not None]
    try:
        bindings = bindings_from(args, config)
        targets = texture_targets(bindings)
        for lines in options:
            units = " ".join(f"{u}={s}" for u, s in sorted(bindings.items()))
            tell(f"bumpdemo: note: {name}: options from the file ({'; '.join(lines)}), "
                 f"command-line flags win; texture units {units}")
        if args.form == "c":
            write_text(c_source(config), end="")
        elif args.form == "rc":
            write_text(rc_source(config), end="")
        elif args.form == "glsl":
            write_text(compile_glsl(config, targets), end="")
        elif args.form == "ts":
            raise BumpdemoError(f"{name}: sets no texture shaders; --print ts prints a TS1.0 "
                                "script of texture-shader state")
        reads = used_resources(config, targets)
    except CombinerError as exc:
        raise BumpdemoError(f"{name}: {exc}") from None
    if args.form is None and out is None and not args.view:
        units = ", ".join(f"{s.removeprefix('u_texture')}={bindings[int(s[-1])]}"
                          for s in reads.samplers) or "none"
        write_text(f"{name}: {kind}, {config.num_stages} general combiner stage(s) on "
                   f"{config.profile.name}; texture units read: {units}"
                   f"{'; per-stage constants' if config.per_stage_constants else ''}. "
                   "Show it with --print c|rc|glsl, draw it with --out PNG.")
    alpha = args.primary_alpha or "one"
    return texture_shaders.draw_and_view(
        args, out, scene,
        lambda size: render_setup(config, bindings, scene, size, args.backend or "auto",
                                  primary_alpha=alpha),
        lambda ctx, resources: CombinerSetupTechnique(ctx, resources, config, bindings,
                                                      primary_alpha=alpha))


def render_setup(config: CombinerConfig, bindings: Mapping[int, str] | None = None,
                 scene: Scene | None = None, size: tuple[int, int] = (512, 512),
                 backend: str = "auto", *, primary_alpha: str = "one") -> np.ndarray:
    """``config`` drawn on the scene's torus: (h, w, 3) uint8, row 0 on top."""
    bindings = DEFAULT_BINDINGS if bindings is None else bindings
    with Renderer(backend=backend) as renderer:
        technique = CombinerSetupTechnique(renderer.ctx, renderer.resources, config, bindings,
                                           primary_alpha=primary_alpha)
        renderer.add_technique(technique)
        return renderer.render(scene or Scene(), technique.name, size)
