#!/usr/bin/env python3
"""Read the period texture-shader setups found in public code (issue 34) from their text.

    python tools/ts_period_setups.py [FOLDER]     (default /tmp/period-ts)

The texts stay out of the repository (their licences vary): FOLDER holds them, one file
each, as fetched from the stored index of public code (the file names below). This table
says where each came from (the index's file id, readable with its read_file tool, the
character offset of the setup in that file and, where found, the repository, path, commit
and lines), what it is, and what the reader is told
(``aliases`` for an engine's wrappers, ``variables`` for branch conditions, ``constants``
for colour arrays defined elsewhere, a ``prelude`` text for state set up before). Each is
read with :func:`bumpdemo.readers.read_setup`; the outcome (the four operations, the
enable, combiners, warnings and notes, or the one-line refusal) is printed, and
``FOLDER/manifest.json`` is written. docs/texture-shader-readers.md lists the results.
"""

from __future__ import annotations

import json
import sys
from dataclasses import asdict, dataclass, field
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import numpy as np  # noqa: E402

from bumpdemo.errors import BumpdemoError  # noqa: E402
from bumpdemo.readers import read_setup  # noqa: E402
from bumpdemo.texture_shaders import twin  # noqa: E402
from bumpdemo.texture_shaders.consistency import OFFSET_OPS, PREVIOUS_INPUT_OPS  # noqa: E402
from bumpdemo.texture_shaders.formats import InternalFormat  # noqa: E402
from bumpdemo.texture_shaders.state import Operation, TextureShaderState  # noqa: E402
from bumpdemo.texture_shaders.texture import Target, Texture  # noqa: E402


@dataclass(frozen=True)
class Setup:
    file: str
    index_id: str  # the stored file version's id (read_file id=…)
    offset: int  # a matched string of the setup in that file (characters); -1: not measured
    source: str  # the project, as the code names or shows itself
    what: str
    aliases: dict[str, str] = field(default_factory=dict)
    variables: dict[str, float] = field(default_factory=dict)
    constants: dict[str, tuple[float, ...]] = field(default_factory=dict)
    prelude: str = ""  # one C line put first: state an earlier function set
    replace: tuple[tuple[str, str], ...] = ()  # textual edits, named in the results
    repo: str = ""  # GitHub owner/name holding the file
    path: str = ""  # the file's path in that repository
    commit: str = ""  # the commit of the version the lines count in
    lines: str = ""  # the setup's lines in that file ("" where not counted)
    # located: "id" (repo/path/commit read back with this very index id), "text" (the
    # setup's statements read in repo/path/commit, the index's own version not identified),
    # "index" (repository not identified; lines counted in the index's stored version)
    located: str = ""


UNIT = "glActiveTextureIndex"
#: The wrappers of MrG's waterwarp in the Quake engines of the QMB line.
_MRG_WRAPPERS = {"GL_SelectTexture": "glActiveTextureARB", "GL_EnableTMU": "glActiveTextureARB"}
#: Repository versions (repo, path, commit) that several setups were read in.
_SIMIAN, _SIMIAN_COMMIT = "ouyting/simian-spacemonkey", "39c132c10c671bdea081bc0171325f2c85815b10"
_SIMIAN_3D = (_SIMIAN, "NV20VolRen3D-old.cpp", _SIMIAN_COMMIT)
_SIMIAN_2D = (_SIMIAN, "NV20VolRen.cpp", _SIMIAN_COMMIT)
_VENGEANCE = ("OrphicAbyss/Vengeance-r2", "gl_warp.c", "25a8f9949cdfeb9135d74964965a47e7264bc417")


def _located(repo: str, path: str, commit: str, lines: str) -> dict[str, str]:
    """A setup's fields where its index id was read back in repo/path at commit."""
    return {"repo": repo, "path": path, "commit": commit, "lines": lines, "located": "id"}


SETUPS = [
    Setup("01-sdk-dsdt-offset.cpp", "26655331394", 7180,
          "NVIDIA OpenGL SDK demo (glh, nvparse; DSDT offset bump)",
          "nvparse TS1.0 string in a display list: texture_2d, texture_2d, nop, offset_2d",
          lines="229-238", located="index"),
    Setup("02-sdk-bumpy-reflect.cpp", "26328223653", 10465,
          "NVIDIA OpenGL SDK demo bumpy_shiny_patch (Cass Everitt, 8-30-00; glh, nvparse)",
          "TS1.0 'reflection shader config' (# comment): eye_from_qs reflect group",
          lines="373-382", located="index"),
    Setup("03-sdk-bumpy-refract.cpp", "26328223653", 10900,
          "the same demo, the next string", "TS1.0 'refraction shader config': cube map group",
          lines="384-393", located="index"),
    Setup("04-nvparse-two-textures.cpp", "47928058291", 7073,
          "a C++ program using nvparse (nvparse(…, 0) form)",
          "TS1.0 string: texture_2d, texture_2d, nop, nop"),
    Setup("05-material-ts-rc-a.txt", "78579780075", 0,
          "a material/shader text file holding both scripts",
          "!!TS1.0 texture_2d + three nop, then !!RC1.0 tex0·col0",
          lines="1-17", located="index"),
    Setup("06-material-ts-rc-b.txt", "49855714590", 0,
          "another such file", "!!TS1.0 then !!RC1.0 (spare0.a = one)",
          lines="1-20", located="index"),
    Setup("07-quake-qmb-waterwarp.c", "46206995775", 6687,
          "a Quake engine (\"qmb: water wave\", MrG's texture shader water warp)",
          "C: unit 0 TEXTURE_2D, unit 1 OFFSET_TEXTURE_2D of unit 0, matrix args",
          aliases={"GL_EnableTMU": "glActiveTextureARB"}, variables={"gl_shader": 1}),
    Setup("08-darkplaces-water-a.c", "10893232918", 22735,
          "DarkPlaces (gl_rsurf.c of a 2004-5 version: R_Mesh_State, GL_ActiveTexture(i))",
          "C water distortion: unit 1 OFFSET_TEXTURE_2D",
          aliases={"GL_ActiveTexture": UNIT},
          constants={"args": (0.05, 0.0, 0.0, 0.04)}),  # args as in the later version (09)
    Setup("09-darkplaces-water-b.c", "4609672857", 18388,
          "DarkPlaces (a later gl_rmain.c: 'NVIDIA Geforce3 distortion texture shader')",
          "C water distortion with args[4] = {0.05f,0,0,0.04f} in the text",
          aliases={"GL_ActiveTexture": UNIT}),
    Setup("10-quake2-warp-combine.c", "17040379011", 5797,
          "a Quake II engine (r_RefDef, qgl…, GL_COMBINE_ARB water)",
          "C: TEXTURE_2D then OFFSET_TEXTURE_2D on the unit selected before the excerpt",
          constants={"args": (0.05, 0.0, 0.0, 0.05)},
          prelude="glActiveTextureARB(GL_TEXTURE1_ARB);"),
    Setup("11-quake-mrg-waterwarp.c", "20521792448", 8705,
          "Vengeance r2, a Quake engine of the QMB line (DoWater_Multi, MrG's waterwarp)",
          "C water warp, GL_EnableTMU selecting unit 1",
          aliases=_MRG_WRAPPERS,
          variables={"gl_shader": 1},
          constants={"args": (0.05, 0.0, 0.0, 0.02)},  # the array, at line 316
          **_located(*_VENGEANCE, "322-355")),
    Setup("12-quake2-texshaderwarp.c", "8963629344", 8770,
          "KMQuake2 (RB_RenderWarpSurface: texShaderWarpNV, Psychospaz's lighting)",
          "C: &args[1] (the matrix after the array's first value)",
          aliases={"GL_SelectTexture": UNIT, "GL_EnableTexture": UNIT, "GL_Enable": "glEnable"},
          variables={"texShaderWarpNV": 1, "light": 1},
          prelude="float args[7] = {0,0.05,0,0,0.04,0,0};",  # line 304 of that file
          repo="mczero80/KMQuake2", path="renderer/r_warp.c",
          commit="4c235193d96d538ce05209bf9e75b7da6e8527b3", lines="344-365", located="text"),
    Setup("13-dsdt3d-turbulence.cpp", "12011892116", 8223,
          "a GeForce3 3D-DSDT turbulence test (SHCONST consistency probes)",
          "C: unit 3 OFFSET_TEXTURE_2D reading unit 0, a function-like #define between"),
    Setup("14-bump-reflect-demo.cpp", "8049185036", 1699,
          "Alex Boreskov's per-pixel reflective bump-mapping sample (steps3d; libExt, Torus)",
          "C: TEXTURE_2D, DOT_PRODUCT, DOT_PRODUCT, DOT_PRODUCT_REFLECT_CUBE_MAP + combiners",
          lines="52-85", located="index"),
    Setup("15-engine-shader-bump.cpp", "77299539903", 95547,
          "an engine's model shader switch (GLRender::SetActiveTexture(i))",
          "C: the bump-reflect case, expand mapping (case label left out: the reader "
          "refuses switch)", aliases={"GLRender::SetActiveTexture": UNIT}),
    Setup("16-lookup-specular.cpp", "31457250733", 22898,
          "a per-pixel lighting demo (SetLookUpSpecularStates, vertex program)",
          "C: DOT_PRODUCT + DOT_PRODUCT_TEXTURE_2D into a specular ramp, combiners after",
          variables={"showBumps": 1}),
    Setup("17-coin3d-sorted-layers.cpp", "3860403667", 76530,
          "Coin3D (SoGLRenderActionP::setupRegisterCombinersNV, sorted-layers blend)",
          "C: DOT_PRODUCT, DOT_PRODUCT_DEPTH_REPLACE on HILO",
          replace=(("cc_glglue_glActiveTexture(glue, ", "glActiveTexture("),)),
    Setup("18-cmgui-depth-replace.c", "25245445309", 29212,
          "cmgui (render_scene_from_camera_view: per-pixel z/w for shadow maps)",
          "C: TEXTURE_2D, DOT_PRODUCT, DOT_PRODUCT_DEPTH_REPLACE"),
    Setup("19-bumpref-vp-hilo.c", "21853103703", 14863,
          "a bump-reflection program with NV vertex programs (bumpref, hilo switch)",
          "C: reflect group with 'if (!hilo)' expand mappings", variables={"hilo": 0}),
    Setup("20-palette-dependent-ar.c", "42288921442", 1730,
          "glpallet.c of an SDL/GLEW visualiser (draw_palleted_NV; gl_maxsrc.h, pixmisc.h)",
          "C: TEXTURE_2D, DEPENDENT_AR_TEXTURE_2D palette lookup",
          lines="55-69", located="index"),
    Setup("21-volume-dependent-ar.cpp", "1654190466", 22097,
          "a medical volume renderer (density tile, intensity range texture)",
          "C: TEXTURE_2D, DEPENDENT_AR_TEXTURE_2D transfer function"),
    Setup("22-virvo-enable-nv-shaders.cpp", "38778113301", 87184,
          "Virvo / DeskVOX (vvTexRend::enableNVShaders)",
          "C: DEPENDENT_AR on unit 1, NONE on units 2, 3"),
    Setup("23-dependent-ar-noop-combiners.cpp", "15243612873", 11401,
          "a volume/colour-table program with combiners",
          "C: DEPENDENT_AR, then GL_NOOP given as a shader operation"),
    Setup("24-nv20volren-setup.cpp", "17675941033", 19088,
          "Simian / gluvv (NV20VolRen3D::setupShaders)",
          "C: TEXTURE_3D, DEPENDENT_AR; unit 2 under if (gluvv.shade == …) (unit 3's switch, "
          "553-580, left out)",
          **_located(*_SIMIAN_3D, "523-552")),
    Setup("25-volume-post-classification.cpp", "32454342276", 42819,
          "a volume renderer (#ifdef POST_CLASSIFICATION)",
          "C: TEXTURE_3D and DEPENDENT_AR_TEXTURE_2D under #ifdef",
          variables={"POST_CLASSIFICATION": 1}),
    Setup("26-sdk-bumpy-gloss.cpp", "26328223653", 11331,
          "the same demo (bumpy_shiny_patch), the third string",
          "TS1.0 'gloss pass shader config': nop, nop, nop, texture_2d",
          lines="395-404", located="index"),
    Setup("27-qmb-waterwarp.c", "46443738358", -1,
          "QMB, a Quake engine (EmitWaterPolysMulti, MrG's texture-shader waterwarp)",
          "C: args[4] declared, unit 0 TEXTURE_2D, unit 1 OFFSET_TEXTURE_2D; else branch unread",
          aliases=_MRG_WRAPPERS,
          variables={"gl_shader": 1},
          **_located("OrphicAbyss/QMB", "gl_warp.c", "2a49e0efc2ae2010bd75f43940e727524e110409",
                     "259-309")),
    Setup("28-nv20volren-cull-clip.cpp", "17675941033", 10980,
          "Simian / gluvv (NV20VolRen3D::drawClip, the clip-plane case)",
          "C: unit 2 CULL_FRAGMENT, GL's initial cull modes (the switch's case labels left out)",
          **_located(*_SIMIAN_3D, "332-337")),
    Setup("29-nv20volren-dependent-gb.cpp", "17675941033", 18541,
          "Simian / gluvv (NV20VolRen3D::setupShaders, the 3rd/4th-axis case)",
          "C: TEXTURE_3D, DEPENDENT_AR; unit 3 DEPENDENT_GB (body of case GDM_VGH … GDM_V4)",
          **_located(*_SIMIAN_3D, "525-539, 553, 562-566")),
    Setup("30-nv20volren2d-dependent-gb.cpp", "17648519494", 10759,
          "Simian / gluvv (NV20VolRen::drawVolume, the 2D-texture renderer)",
          "C: TEXTURE_2D, DEPENDENT_GB transfer function; unit 2 CULL_FRAGMENT for a clip plane",
          variables={"shade": 0, "clip": 1},
          replace=(("(gluvv.shade == gluvvShadeDiff) || (gluvv.shade == gluvvShadeDSpec)", "shade"),
                   ("gluvv.clip.on && (!gluvv.clip.ortho)", "clip")),
          **_located(*_SIMIAN_2D, "286-322")),
    Setup("31-pointools-clipbox-cull.cpp", "79406428", 1952,
          "Pointools Vortex API (ptgl ClipBox: a clip box by two culling units)",
          "C: units 1 and 2 CULL_FRAGMENT, glTexEnviv(GL_CULL_MODES_NV) from GLint arrays",
          lines="52-95", located="index"),
    Setup("32-vengeance-emitwaterpolys.c", "20521792448", -1,
          "Vengeance r2 (EmitWaterPolys, the same file as 11: a second copy of the warp)",
          "C: args[4] declared (line 870), TEXTURE_2D, OFFSET_TEXTURE_2D (871-878 left out)",
          aliases=_MRG_WRAPPERS,
          variables={"gl_shader": 1},
          **_located(*_VENGEANCE, "870, 879-909")),
]


_TARGETS = {Operation.TEXTURE_1D: Target.TEXTURE_1D, Operation.TEXTURE_3D: Target.TEXTURE_3D,
            Operation.TEXTURE_RECTANGLE: Target.TEXTURE_RECTANGLE}
_CUBE_OPS = {Operation.TEXTURE_CUBE_MAP, Operation.DOT_PRODUCT_TEXTURE_CUBE_MAP,
             Operation.DOT_PRODUCT_DIFFUSE_CUBE_MAP, Operation.DOT_PRODUCT_REFLECT_CUBE_MAP,
             Operation.DOT_PRODUCT_CONST_EYE_REFLECT_CUBE_MAP}


def _texture(state: TextureShaderState, unit: int, rng: np.random.Generator) -> Texture | None:
    """What a period program bound: a signed normal map under dot products, a DSDT map
    under offset reads, a cube map for the cube operations, RGBA8 otherwise."""
    op = state.stages[unit].operation
    if op in (Operation.NONE, Operation.PASS_THROUGH, Operation.CULL_FRAGMENT,
              Operation.DOT_PRODUCT, Operation.DOT_PRODUCT_DEPTH_REPLACE):
        return None
    readers = [s for s in state.stages if s.operation in PREVIOUS_INPUT_OPS
               and s.previous_texture_input == unit]
    fmt = InternalFormat.RGBA8
    if any(s.operation in OFFSET_OPS for s in readers):
        fmt = InternalFormat.DSDT8
    elif readers:
        fmt = InternalFormat.SIGNED_RGB8 if any(
            s.operation.name.startswith("DOT_PRODUCT") for s in readers) else fmt
    target = Target.TEXTURE_CUBE_MAP if op in _CUBE_OPS else _TARGETS.get(op, Target.TEXTURE_2D)
    shape = {Target.TEXTURE_1D: (8,), Target.TEXTURE_3D: (4, 8, 8),
             Target.TEXTURE_CUBE_MAP: (6, 8, 8)}.get(target, (8, 8))
    values = rng.uniform(-1, 1, (*shape, len(fmt.components)))
    return Texture(target, fmt, (values,))


def twin_check(state: TextureShaderState) -> str:
    """The state through the NumPy twin on 256 fragments with such textures: each
    stage's consistency, and that every result is finite."""
    rng = np.random.default_rng(34)
    textures = [_texture(state, u, rng) for u in range(4)]
    coords = rng.uniform(-1, 1, (256, 4, 4))
    coords[..., 3] = rng.uniform(0.5, 1.5, (256, 4))
    result = twin.run(TextureShaderState(True, state.stages), coords, textures,
                      depth=np.full(256, 0.5))
    finite = bool(np.isfinite(result.rgba).all())
    stages = "; ".join(r.describe() for r in result.reports
                       if r.operation is not Operation.NONE)
    return f"twin: {'finite' if finite else 'NOT FINITE'}; {stages}"


def read_one(folder: Path, setup: Setup) -> dict[str, object]:
    path = folder / setup.file
    if not path.is_file():
        return {"outcome": "missing", "detail": f"{path} is not there"}
    text = path.read_text()
    for old, new in setup.replace:
        text = text.replace(old, new)
    if setup.prelude:  # one line before the text (its line numbers shift by one)
        text = setup.prelude + "\n" + text
    try:
        read = read_setup([(setup.file, text)], aliases=setup.aliases, variables=setup.variables,
                          constants=setup.constants)
    except BumpdemoError as exc:
        return {"outcome": "refused", "detail": str(exc)}
    ts = read.pipeline.texture_shaders
    combiners = read.pipeline.combiners
    return {"outcome": "read", "kinds": list(read.kinds), "twin": twin_check(ts),
            "operations": [op.name for op in ts.operations], "enabled": ts.enabled,
            "combiner_stages": None if combiners is None else combiners.num_stages,
            "warnings": list(read.warnings), "notes": list(read.notes)}


def where(setup: Setup) -> str:
    """The setup's citation: repository, path, commit and lines, or the index's id."""
    lines = f", lines {setup.lines}" if setup.lines else ""
    if setup.repo:
        return (f"{setup.repo} {setup.path} @{setup.commit[:7]}{lines} "
                f"({'this index version' if setup.located == 'id' else 'same statements'})")
    return f"index file {setup.index_id}{lines} (repository not identified)"


def main(argv: list[str]) -> int:
    folder = Path(argv[0]) if argv else Path("/tmp/period-ts")
    results = []
    for setup in SETUPS:
        result = read_one(folder, setup)
        results.append({**asdict(setup), **result})
        head = f"{setup.file}: {result['outcome']}"
        if result["outcome"] == "read":
            head += (f" ({', '.join(result['kinds'])}): {' '.join(result['operations'])}, "  # type: ignore[arg-type]
                     f"{'enabled' if result['enabled'] else 'not enabled'}, combiner stages "
                     f"{result['combiner_stages']}, {len(result['warnings'])} warning(s)")  # type: ignore[arg-type]
        else:
            head += f": {result['detail']}"
        print(head)
        print(f"    {where(setup)}")
        if result["outcome"] == "read":
            print(f"    {result['twin']}")
    (folder / "manifest.json").write_text(json.dumps(results, indent=1) + "\n")
    read = sum(r["outcome"] == "read" for r in results)
    print(f"{read} of {len(results)} read; {folder / 'manifest.json'} written")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
