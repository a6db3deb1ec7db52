"""Fuzzed models (issue 36): 100 mutated OBJ and glTF files (fixed seed) through
load_mesh, both tangent choices. Each load is a valid Mesh or one line, never another
exception, a hang or a read outside the model's folder (``tools/fuzz_inputs.py --kind
mesh`` runs thousands with any seed)."""

from __future__ import annotations

from functools import partial

from tests.helpers import load_tool as _load_tool

load_tool = partial(_load_tool, "fuzz_inputs", "fuzz_inputs_mesh_tool")


def test_fuzzed_models_are_meshes_or_one_line(tmp_path):
    figures = load_tool().run_mesh_cases(100, seed=36, folder=tmp_path)
    print("\n".join(figures.lines()))
    assert not figures.broken, "\n".join(figures.lines())
    assert sum(figures.outcomes.values()) == 200
    # Both outcomes occur, and the structural mutations were tried: not vacuous.
    assert figures.outcomes["mesh"] > 20 and figures.outcomes["refused"] > 100
    assert {"gltf field", "gltf uri", "obj statement"} <= set(figures.mutations)
