"""The layering rules of docs/architecture.md, checked on the source.

The layer table is read from that file; the NumPy layers import with moderngl and glfw
unavailable; no import cycle; function-level imports only for moderngl, glfw, extras
and the documented lazy-import tables; each vocabulary spelled out once."""

from __future__ import annotations

import ast
import functools
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "bumpdemo"

#: Top-level modules a function may import lazily: the GL bindings, the window library,
#: and optional extras (plot, perceptual metric), and ctypes for the report's workers.
LAZY_ALLOWED = {"moderngl", "glcontext", "glfw", "matplotlib", "flip_evaluator", "ctypes"}


def module_name(path: Path) -> str:
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES = {module_name(p): p for p in sorted(PACKAGE.rglob("*.py"))}


@functools.cache
def syntax(name: str) -> ast.Module:
    """Module ``name``'s syntax tree, parsed once per session (every test here reads
    the same files; callers must not change the tree)."""
    return ast.parse(MODULES[name].read_text(encoding="utf-8"))


@functools.cache
def imports(name: str) -> tuple[tuple[str, bool], ...]:
    """(imported bumpdemo module, at function level?) for every import in module ``name``."""
    path = MODULES[name]
    tree = syntax(name)
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found: list[tuple[str, bool]] = []

    def visit(node: ast.AST, in_function: bool) -> None:
        for child in ast.iter_child_nodes(node):
            nested = in_function or isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef))
            if isinstance(child, ast.Import):
                found.extend((a.name, nested) for a in child.names)
            elif isinstance(child, ast.ImportFrom):
                if child.level:
                    base = package.split(".")[: len(package.split(".")) - child.level + 1]
                    target = ".".join(base + ([child.module] if child.module else []))
                else:
                    target = child.module or ""
                for alias in child.names:
                    sub = f"{target}.{alias.name}"
                    found.append((sub if sub in MODULES else target, nested))
            visit(child, nested)

    visit(tree, False)
    found.extend((target, True) for target in lazy_table(name))
    return tuple(found)


#: The documented lazy-import tables (docs/architecture.md): module → the name of a dict
#: literal whose values are modules of bumpdemo that it imports on demand, through
#: importlib. Their edges count as function-level imports (for the cycle check too), and
#: are the only function-level imports of bumpdemo's own modules allowed.
LAZY_TABLES = {"bumpdemo.cli": "SUBCOMMANDS"}
#: The entry modules, which import in their functions (issue 32): ``bumpdemo`` loads
#: each name on first use, and ``bumpdemo.cli`` holds the signals (``run``) before it
#: imports anything of the command line.
ENTRY_MODULES = {"bumpdemo", "bumpdemo.cli"}


def lazy_table(name: str) -> list[str]:
    """The modules listed in ``name``'s lazy-import table (none if it has none)."""
    if name not in LAZY_TABLES:
        return []
    for node in ast.walk(syntax(name)):
        target = (node.targets[0] if isinstance(node, ast.Assign) else node.target
                  if isinstance(node, ast.AnnAssign) else None)
        if isinstance(target, ast.Name) and target.id == LAZY_TABLES[name]:
            assert isinstance(node.value, ast.Dict), f"{name}.{target.id} is no dict literal"
            return [v.value.partition(":")[0] for v in node.value.values  # "module:function"
                    if isinstance(v, ast.Constant)]
    raise AssertionError(f"{name} has no {LAZY_TABLES[name]} table")


def test_lazy_tables_name_existing_modules():
    for name in LAZY_TABLES:
        listed = lazy_table(name)
        assert listed, name
        missing = [m for m in listed if m not in MODULES]
        assert not missing, f"{name}.{LAZY_TABLES[name]} names missing modules {missing}"


def test_no_import_cycles():
    graph = {name: {t for t, _ in imports(name) if t in MODULES and t != name}
             for name in MODULES}
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    cycles: list[list[str]] = []

    def strongconnect(v: str) -> None:  # Tarjan
        index[v] = low[v] = len(index)
        stack.append(v)
        for w in graph[v]:
            if w not in index:
                strongconnect(w)
                low[v] = min(low[v], low[w])
            elif w in stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                cycles.append(sorted(component))

    limit = sys.getrecursionlimit()
    sys.setrecursionlimit(10_000)
    try:
        for v in graph:
            if v not in index:
                strongconnect(v)
    finally:  # a raised limit would change later tests in this process (deep TOML)
        sys.setrecursionlimit(limit)
    assert not cycles, f"import cycles: {cycles}"


def test_function_level_imports_only_for_gl_window_and_extras():
    lazy = [(name, target) for name in MODULES for target, nested in imports(name)
            if nested and target.split(".")[0] not in LAZY_ALLOWED
            and target not in lazy_table(name) and name not in ENTRY_MODULES]
    assert not lazy, f"function-level imports of other modules: {lazy}"


NUMPY_LAYERS = ["bumpdemo.scene", "bumpdemo.geometry", "bumpdemo.transforms",
                "bumpdemo.compare", "bumpdemo.surfaces", "bumpdemo.models"] + sorted(
    n for n in MODULES if n.startswith(("bumpdemo.maps", "bumpdemo.shading",
                                        "bumpdemo.combiners", "bumpdemo.files",
                                        "bumpdemo.texture_shaders", "bumpdemo.readers",
                                        "bumpdemo.meshes")))

EXERCISE = """
import sys
sys.modules["moderngl"] = None  # any import of it now raises ImportError
sys.modules["glfw"] = None
import importlib
for name in {names!r}:
    importlib.import_module(name)
import numpy as np
from bumpdemo import Scene, torus
from bumpdemo.combiners import compile_glsl, evaluate
from bumpdemo.maps.cubemap import normalization_cubemap
from bumpdemo.maps.emboss import emboss_maps
from bumpdemo.maps.heightfield import load_heightfield
from bumpdemo.maps.mipmaps import normal_map_mip_chain
from bumpdemo.maps.normalmap import normal_map_rgba
from bumpdemo.shading.blending import composite
from bumpdemo.shading.per_pixel import shade_dot3
from bumpdemo.techniques import registry
from bumpdemo.techniques.dot3.program import GEFORCE256, build_passes, evaluate_passes
assert "dot3" in registry() and registry()["dot3"].switches
scene = Scene(heightfield="rivets")
assert scene.light_model_space().shape == (3,)
mesh = torus(1.0, 0.4, rings=8, sides=4)
height = load_heightfield("rivets")
rgba = normal_map_rgba(height, 4.0)
levels = normal_map_mip_chain(rgba, "signed")
cube = normalization_cubemap(8)
bump, inverted = emboss_maps(height)
c = shade_dot3([0, 0, 1], 1.0, [0, 0, 1], [0, 0, 1], 1.0, 1.0, 0.1, 8)
passes = build_passes(GEFORCE256)
from bumpdemo.compare import heat_map, measure
img = np.zeros((4, 4, 3), np.uint8)
assert measure(img, img).max == 0 and heat_map(img, img).shape == (4, 4, 3)
assert "void main" in passes[0].fragment_shader()
from bumpdemo.maps.assets import asset_path
from bumpdemo.meshes import load_mesh
from bumpdemo.readers import parse_ts
from bumpdemo.surfaces import surface
from bumpdemo.texture_shaders import run
state = parse_ts("!!TS1.0\\npass_through();\\n").state
out = run(state, np.full((2, 4, 4), 0.5), [None] * 4)
assert out.rgba.shape == (2, 4, 4)
model, _ = load_mesh(asset_path("meshes/knot.obj"))
assert model.triangle_count > 0 and surface(scene, True) is not None
print("ok", len(levels), cube.shape, float(np.max(c)))
"""


def test_numpy_layers_work_without_moderngl_and_glfw():
    code = EXERCISE.format(names=NUMPY_LAYERS)
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          cwd=ROOT, timeout=60)
    assert proc.returncode == 0 and proc.stdout.startswith("ok"), proc.stderr[-2000:]
    assert "moderngl" not in proc.stderr


#: vocabulary → (the one module that spells it out, its words).
VOCABULARIES = {
    "technique names": ("bumpdemo.techniques", {"wireframe", "textured", "dot3", "emboss",
                                                "reference", "perpixel"}),
    "profiles": ("bumpdemo.combiners.profiles", {"geforce3", "geforce256"}),
    "precisions": ("bumpdemo.combiners.precision", {"float", "geforce"}),
    "mipmap modes": ("bumpdemo.maps.mipmaps", {"signed", "naive", "none"}),
    "emboss paths": ("bumpdemo.scene", {"three-pass", "multitexture"}),
    "backends": ("bumpdemo.gl.context", {"egl", "osmesa", "native", "glfw"}),
}


def spellings(name: str, words: set[str]) -> tuple[int, int]:
    """(sequences, tables) in module ``name`` that list *every* word of a vocabulary:
    tuple/list/set literals (a respelled list of choices) and dict literals keyed by
    all of them (a table, which is how a vocabulary with data is defined). Subsets —
    a selection such as the techniques a sweep covers — are not a definition.
    ``TechniqueInfo("name", …)`` calls that register every word are a table too."""
    registered, literals = _literals(name)
    tables = int(words <= registered)
    sequences = 0
    for is_table, strings in literals:
        if words <= strings:
            tables += is_table
            sequences += not is_table
    return sequences, tables


@functools.cache
def _literals(name: str) -> tuple[frozenset[str], tuple[tuple[bool, frozenset[str]], ...]]:
    """Module ``name``'s ``TechniqueInfo`` names, and the strings of each of its
    collection literals (is it a dict?, its string keys or items)."""
    tree = syntax(name)
    registered = frozenset(
        node.args[0].value for node in ast.walk(tree)
        if isinstance(node, ast.Call) and getattr(node.func, "id", "") == "TechniqueInfo"
        and node.args and isinstance(node.args[0], ast.Constant))
    literals = []
    for node in ast.walk(tree):
        is_table = isinstance(node, ast.Dict)
        items = (node.keys if is_table else node.elts
                 if isinstance(node, (ast.Tuple, ast.List, ast.Set)) else [])
        strings = frozenset(i.value for i in items if isinstance(i, ast.Constant)
                            and isinstance(i.value, str))
        if strings:
            literals.append((is_table, strings))
    return registered, tuple(literals)


@pytest.mark.parametrize("vocabulary", sorted(VOCABULARIES))
def test_each_vocabulary_is_defined_once(vocabulary):
    home, words = VOCABULARIES[vocabulary]
    respelled = {name: n for name in MODULES if name != home
                 and (n := spellings(name, words)[0])}
    assert not respelled, f"{vocabulary} respelled in {respelled} (import it from {home})"
    assert sum(spellings(home, words)) == 1, f"{home} must define {vocabulary} once"


def test_golden_comparison_skips_off_llvmpipe():
    from tests.helpers import golden_renderer_problem

    class Ctx:
        def __init__(self, renderer: str) -> None:
            self.info = {"GL_RENDERER": renderer}

    assert golden_renderer_problem(Ctx("llvmpipe (LLVM 15.0.6, 256 bits)")) is None
    problem = golden_renderer_problem(Ctx("NVIDIA GeForce RTX 4090/PCIe/SSE2"))
    assert problem and "NVIDIA GeForce RTX 4090" in problem


ARCHITECTURE = ROOT / "docs" / "architecture.md"


def documented_layers(text: str) -> dict[str, set[str]]:
    """The "Who may import whom" table of docs/architecture.md: each layer (a row may
    name several) → the layers it may import (besides ``bumpdemo.errors``, which every
    part may use). Only backticked names count; remarks in parentheses do not. The
    ``cli`` row ("everything") is the top and has no entry."""
    section = text.split("## Who may import whom", 1)[1].split("\n## ", 1)[0]
    layers: dict[str, set[str]] = {}
    for line in section.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) != 2 or not cells[0].startswith("`"):
            continue
        names = re.findall(r"`([\w.]+)`", cells[0])
        if cells[1].startswith("everything"):
            continue
        allowed = {f"bumpdemo.{n}" for n in re.findall(r"`([\w.]+)`",
                                                       re.sub(r"\([^)]*\)", "", cells[1]))}
        for name in names:
            layers[f"bumpdemo.{name}"] = allowed
    return layers


#: docs/architecture.md's layers, read from it.
LAYERS = documented_layers(ARCHITECTURE.read_text(encoding="utf-8"))


def test_the_layer_table_is_read_and_covers_every_module():
    assert {"bumpdemo.gl", "bumpdemo.techniques", "bumpdemo.rendering", "bumpdemo.report",
            "bumpdemo.viewer"} <= set(LAYERS)
    assert LAYERS["bumpdemo.transforms"] == set() and "bumpdemo.gl" in LAYERS["bumpdemo.rendering"]
    for allowed in LAYERS.values():
        assert allowed <= set(LAYERS), allowed - set(LAYERS)  # no typo, no unknown layer
    top = {"bumpdemo", "bumpdemo.__main__", "bumpdemo.errors"}
    unplaced = [n for n in MODULES if n not in top and not n.startswith("bumpdemo.cli")
                and part(n) not in LAYERS]
    assert not unplaced, f"modules no row of docs/architecture.md names: {unplaced}"


def test_gl_holds_only_what_techniques_stand_on():
    """The renderer imports the techniques; gl/ is below them, so it must not."""
    wrong = [f"{n} -> {t}" for n in MODULES if n.startswith("bumpdemo.gl")
             for t, _ in imports(n) if t.startswith(("bumpdemo.techniques",
                                                     "bumpdemo.rendering"))]
    assert not wrong, wrong


def part(name: str) -> str:
    """The LAYERS entry a module belongs to (the longest matching prefix)."""
    return max((p for p in LAYERS if name == p or name.startswith(p + ".")), key=len,
               default=name)


def test_layers_import_only_what_docs_architecture_allows():
    wrong = []
    for name in MODULES:
        home = part(name)
        if home not in LAYERS:
            continue  # the package root, __main__ and the CLI sit on top of everything
        for target, _ in imports(name):
            there = part(target)
            if (target in MODULES and there != home and target != "bumpdemo.errors"
                    and there not in LAYERS[home]
                    and not any(there.startswith(p + ".") for p in LAYERS[home])):
                wrong.append(f"{name} -> {target}")
    assert not wrong, wrong
