"""Fuzzed models (issue 36): 100 mutated OBJ and glTF files (fixed seed) through
load_mesh, both tangent choices. Each load is a valid Mesh or one line, never another
exception, a hang or a read outside the model's folder (``tools/fuzz_inputs.py --kind
mesh`` runs thousands with any seed)."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

TOOL = Path(__file__).resolve().parents[1] / "tools" / "fuzz_inputs.py"


def load_tool():  # noqa: ANN201
    spec = importlib.util.spec_from_file_location("fuzz_inputs_mesh_tool", TOOL)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # its dataclasses look themselves up there
    spec.loader.exec_module(module)
    return module


def test_fuzzed_models_are_meshes_or_one_line(tmp_path):
    figures = load_tool().run_mesh_cases(100, seed=36, folder=tmp_path)
    print("\n".join(figures.lines()))
    assert not figures.broken, "\n".join(figures.lines())
    assert sum(figures.outcomes.values()) == 200
    # Both outcomes occur, and the structural mutations were tried: not vacuous.
    assert figures.outcomes["mesh"] > 20 and figures.outcomes["refused"] > 100
    assert {"gltf field", "gltf uri", "obj statement"} <= set(figures.mutations)
