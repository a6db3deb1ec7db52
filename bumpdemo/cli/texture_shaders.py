"""``bumpdemo combiners`` with texture shaders: what each unit binds and reads, drawing.

A unit binds a map of the project (:data:`bumpdemo.gl.ts_sources.MAPS`) or an image
(``--tex 0=bumps.png:SIGNED_RGB8``) and reads the texture coordinates its source
names (``--coords 1=row0``); unnamed units get what period programs gave them
(:func:`~bumpdemo.gl.ts_sources.default_maps`, ``default_coordinates``).
"""

from __future__ import annotations

import argparse
from collections.abc import Callable, Sequence
from pathlib import Path

import moderngl
import numpy as np

from ..combiners import GEFORCE3, PROFILES_BY_NAME, CombinerConfig, CombinerError, rc_source
from ..errors import BumpdemoError, did_you_mean
from ..files.outputs import OutputTarget, emit, write_image, write_text
from ..gl.scene_cache import SceneResources
from ..gl.ts_harness import pipeline_fragment_shader
from ..gl.ts_sources import MAPS, default_maps, image_texture, load_image, map_texture
from ..readers import SetupRead, is_ts, parse_rc, read_setup
from ..rendering import Renderer
from ..scene import Scene
from ..techniques.base import Technique
from ..techniques.combiner_setup import (
    COORDINATE_SOURCES,
    PipelineTechnique,
    default_coordinates,
)
from ..texture_shaders.consistency import check
from ..texture_shaders.formats import FORMATS_BY_GL_NAME, BaseFormat
from ..texture_shaders.pipeline import Pipeline
from ..texture_shaders.state import NUM_UNITS, Operation, TextureShaderState
from ..texture_shaders.texture import Texture
from ..texture_shaders.ts_printer import pipeline_c_source, ts_source
from ..viewer import ViewerOptions
from ..viewer.app import Viewer
from .common import tell

#: Operations whose unit RGBA result is (0,0,0,0) and whose texture function is NONE
#: (section 3.8.9): GL's default MODULATE leaves the colour as it is for them.
_NO_COLOUR = ("NONE", "CULL_FRAGMENT", "DOT_PRODUCT", "DOT_PRODUCT_DEPTH_REPLACE")


def _unit(text: str, whole: str, what: str) -> int:
    unit = text.strip().removeprefix("tex")
    if not unit.isascii() or not unit.isdigit() or not 0 <= int(unit) < NUM_UNITS:
        raise argparse.ArgumentTypeError(f"expected UNIT={what} with UNIT 0..{NUM_UNITS - 1}, "
                                         f"got {whole!r}")
    return int(unit)


def parse_texture(text: str) -> tuple[int, str, str | None]:
    """argparse type: ``UNIT=MAP`` or ``UNIT=IMAGE[:FORMAT]`` → (unit, map or path, format)."""
    unit, sep, source = text.partition("=")
    if not sep or not source:
        raise argparse.ArgumentTypeError(f"expected UNIT=MAP or UNIT=IMAGE[:FORMAT], got "
                                         f"{text!r}")
    number = _unit(unit, text, "MAP")
    if source in MAPS:
        return number, source, None
    path, colon, fmt = source.rpartition(":")
    key = fmt.upper() if fmt.upper().startswith("GL_") else f"GL_{fmt.upper()}"
    if colon and (key in FORMATS_BY_GL_NAME or f"{key}_NV" in FORMATS_BY_GL_NAME):
        return number, path, fmt
    return number, source, None


def parse_coords(text: str) -> tuple[int, str]:
    """argparse type: ``UNIT=SOURCE``, SOURCE one of :data:`COORDINATE_SOURCES`."""
    unit, sep, source = text.partition("=")
    number = _unit(unit, text, "SOURCE")
    if not sep or source not in COORDINATE_SOURCES:
        hint = did_you_mean(source, list(COORDINATE_SOURCES)) if sep else ""
        raise argparse.ArgumentTypeError(f"unknown coordinate source in {text!r}{hint}; "
                                         f"choose one of {', '.join(COORDINATE_SOURCES)}")
    return number, source


def add_arguments(p: argparse.ArgumentParser) -> None:
    """The texture-shader options of ``bumpdemo combiners``."""
    p.add_argument("--tex", action="append", type=parse_texture, default=[],
                   metavar="UNIT=MAP|IMAGE[:FORMAT]",
                   help="with texture shaders: unit 0-3 binds one of the maps "
                        f"{', '.join(MAPS)} or an image file (RGBA8, or an internal format "
                        "such as SIGNED_RGB8, HILO16, DSDT8; repeatable)")
    p.add_argument("--coords", action="append", type=parse_coords, default=[],
                   metavar="UNIT=SOURCE",
                   help="with texture shaders: unit 0-3's texture coordinates, one of "
                        f"{', '.join(COORDINATE_SOURCES)} (repeatable; default: what period "
                        "programs used for the unit's operation)")


def modulate_combiners() -> CombinerConfig:
    """GL's default texture environment (MODULATE on every unit) as combiners: the
    primary colour times each unit's RGBA result, skipping units whose operation has no
    colour (texture function NONE). What a pipeline without a combiner setup draws."""
    return _modulate_config(["col0", "tex0", "tex1", "tex2", "tex3"])


def _modulate_config(factors: list[str]) -> CombinerConfig:
    """``col0 · tex…`` in two general stages and the final combiner."""
    padded = factors + ["unsigned_invert(zero)"] * (5 - len(factors))
    script = ("!!RC1.0\n"
              f"{{ rgb {{ spare0 = {padded[0]} * {padded[1]}; "
              f"spare1 = {padded[2]} * {padded[3]}; }} }}\n"
              f"{{ rgb {{ spare0 = spare0 * spare1; }} }}\n"
              f"out.rgb = spare0 * {padded[4]};\n")
    return parse_rc(script, profile=GEFORCE3)


def default_combiners(state: TextureShaderState, textures: Sequence[Texture | None]
                      ) -> CombinerConfig:
    """:func:`modulate_combiners` over the units whose texture function is not NONE:
    section 3.8.9 makes it NONE (the colour passes unchanged) for the operations NONE,
    CULL_FRAGMENT, DOT_PRODUCT and DOT_PRODUCT_DEPTH_REPLACE, for an inconsistent stage
    (it operates as NONE) and for a HILO, DSDT or DSDT_MAG texture."""
    reports = check(state, textures) if state.enabled else None
    units = []
    for u, (stage, tex) in enumerate(zip(state.stages, textures, strict=True)):
        op = stage.operation if reports is None else reports[u].effective
        if state.enabled and op.name in _NO_COLOUR:
            continue
        if tex is None or tex.internal_format.base in _NO_COLOUR_FORMATS:
            continue
        units.append(u)
    return _modulate_config(["col0", *(f"tex{u}" for u in units)])


_NO_COLOUR_FORMATS = (BaseFormat.HILO, BaseFormat.DSDT, BaseFormat.DSDT_MAG)


def bound_textures(state: TextureShaderState, scene: Scene,
                   given: Sequence[tuple[int, str, str | None]],
                   ) -> tuple[tuple[Texture | None, ...], tuple[str, ...]]:
    """Each unit's Texture (the defaults, then ``--texture``) and how it is named."""
    names: list[str | None] = list(default_maps(state))
    formats: list[str | None] = [None] * NUM_UNITS
    for unit, source, fmt in given:
        names[unit], formats[unit] = source, fmt
    textures: list[Texture | None] = []
    for unit, name in enumerate(names):
        if name is None:
            textures.append(None)
        elif name in MAPS:
            textures.append(map_texture(name, scene))
        else:
            pixels = load_image(Path(name))
            textures.append(image_texture(pixels, formats[unit], Path(name).name))
    labels = tuple("none" if n is None else n if n in MAPS else Path(n).name
                   + (f":{formats[u]}" if formats[u] else "") for u, n in enumerate(names))
    return tuple(textures), labels


def coordinates(state: TextureShaderState, given: Sequence[tuple[int, str]]) -> tuple[str, ...]:
    coords = list(default_coordinates(state))
    for unit, source in given:
        coords[unit] = source
    return tuple(coords)


def render_pipeline(pipeline: Pipeline, coords: Sequence[str], scene: Scene,
                    size: tuple[int, int], backend: str = "auto", *,
                    primary_alpha: str = "one") -> np.ndarray:
    """``pipeline`` drawn on the scene's torus: (h, w, 3) uint8, row 0 on top."""
    with Renderer(backend=backend) as renderer:
        technique = PipelineTechnique(renderer.ctx, renderer.resources, pipeline, coords,
                                      primary_alpha=primary_alpha)
        renderer.add_technique(technique)
        return renderer.render(scene, technique.name, size)


def view(make: Callable[[moderngl.Context, SceneResources], Technique], scene: Scene,
         size: tuple[int, int] | None) -> int:
    """Open the viewer on the technique ``make`` builds (orbit, light, the difference view:
    keys as for ``bumpdemo view``); it is one more technique, on the next free number key."""
    viewer = Viewer(ViewerOptions(scene=scene, technique="dot3", size=size or (800, 600)))
    try:
        technique = make(viewer.renderer.ctx, viewer.renderer.resources)
        viewer.renderer.add_technique(technique, name=SETUP_TECHNIQUE)
        state = viewer.state
        viewer.set_state(state.replace(technique=SETUP_TECHNIQUE,
                                       techniques=(*state.techniques, SETUP_TECHNIQUE)))
        return viewer.run()
    finally:
        viewer.close()


#: The name the viewer shows for the setup being viewed.
SETUP_TECHNIQUE = "setup"


def draw_and_view(args: argparse.Namespace, out: OutputTarget | None, scene: Scene,
                  render: Callable[[tuple[int, int]], np.ndarray],
                  make: Callable[[moderngl.Context, SceneResources], Technique]) -> int:
    """The end of a setup command: with --out, ``render`` at --size (512x512 by default;
    out of memory is one line) and write the picture; with --view, open the viewer."""
    if out is not None:
        size = args.size or (512, 512)
        try:
            image = render(size)
        except MemoryError:
            raise BumpdemoError(f"out of memory rendering {size[0]}x{size[1]}; use a "
                                "smaller --size") from None
        write_image(image, out)
        if not out.stdout:
            emit(str(out))
    if args.view:
        return view(make, scene, args.size)
    return 0


def check_no_bind(bind: Sequence[object]) -> None:
    if bind:
        raise BumpdemoError("--bind names the sources of combiner-only setups; with texture "
                            "shaders, bind a unit with --tex UNIT=MAP|IMAGE[:FORMAT]")


def mentions_texture_shaders(text: str) -> bool:
    """Whether a text may set texture shaders (a TS1.0 script, or C naming them): such
    texts, and several files, go through :func:`bumpdemo.readers.read_setup`."""
    return is_ts(text) or "TEXTURE_SHADER_NV" in text or "!!TS1.0" in text


def read_texts(texts: Sequence[tuple[Path, str, object]], profile: str,
               aliases: Sequence[tuple[str, str]], variables: Sequence[tuple[str, float]]
               ) -> SetupRead:
    """The files' pipeline, in order (each continuing from the state the ones before left);
    nvparse's behaviours met are warnings, the reader's notes notes."""
    try:
        setup = read_setup([(label_of(path), text) for path, text, _ in texts],
                           profile=PROFILES_BY_NAME[profile], aliases=dict(aliases),
                           variables=dict(variables))
    except CombinerError as exc:
        raise BumpdemoError(str(exc)) from None
    for warning in setup.warnings:
        tell(f"bumpdemo: warning: {warning}")
    for note in setup.notes:
        tell(f"bumpdemo: note: {note}")
    return setup


def label_of(path: Path) -> str:
    return "stdin" if str(path) == "-" else path.name


def sets_texture_shaders(pipeline: Pipeline) -> bool:
    """Whether the texture shaders take part: enabled, or any operation set."""
    state = pipeline.texture_shaders
    return state.enabled or any(op is not Operation.NONE for op in state.operations)


def run_pipeline(args: argparse.Namespace, setup: SetupRead, scene: Scene,  # noqa: PLR0912
                 out: OutputTarget | None, name: str) -> int:
    """``bumpdemo combiners`` for files that set texture shaders."""
    check_no_bind(args.bind)
    state, config = setup.pipeline.texture_shaders, setup.pipeline.combiners
    textures, labels = bound_textures(state, scene, args.tex)
    combiners = config if config is not None else default_combiners(state, textures)
    coords = coordinates(state, args.coords)
    pipeline = Pipeline(state, combiners, textures)
    reports = check(state, textures) if state.enabled else ()
    for report in reports:
        if not report.consistent:
            tell(f"bumpdemo: note: {name}: {report.describe()}; it operates as NONE")
    try:
        if args.form == "c":
            write_text(pipeline_c_source(Pipeline(state, config)), end="")
        elif args.form == "rc" and config is None:
            raise BumpdemoError(f"{name}: sets no register combiners (drawn with GL's default "
                                "MODULATE texture environment); --print ts shows the texture "
                                "shaders")
        elif args.form == "rc":
            write_text(rc_source(config), end="")
        elif args.form == "ts":
            write_text(ts_source(state), end="")
        elif args.form == "glsl":
            write_text(pipeline_fragment_shader(pipeline), end="")
    except CombinerError as exc:
        raise BumpdemoError(f"{name}: {exc}") from None
    if args.form is None and out is None and not args.view:
        units = ", ".join(f"{u}={stage.operation.name}({labels[u]}, {coords[u]})"
                          for u, stage in enumerate(state.stages)
                          if stage.operation is not Operation.NONE)
        enable = "" if state.enabled else " (disabled: conventional texturing)"
        write_text(f"{name}: {' + '.join(setup.kinds)}; texture shaders{enable}: "
                   f"{units or 'all NONE'}; {combiners.num_stages} general combiner stage(s)"
                   f"{'' if config is not None else ' (GL default MODULATE)'}. Show it with "
                   "--print c|rc|ts|glsl, draw it with --out PNG.")
    alpha = args.primary_alpha or "one"
    return draw_and_view(
        args, out, scene,
        lambda size: render_pipeline(pipeline, coords, scene, size, args.backend or "auto",
                                     primary_alpha=alpha),
        lambda ctx, resources: PipelineTechnique(ctx, resources, pipeline, coords,
                                                 primary_alpha=alpha))
