"""The sample models (issue 36): assets/meshes/ is what tools/make_sample_meshes.py
makes, byte for byte, small, and each model loads with its normal map and a mapping
that keeps its orientation (MikkTSpace: w = +1 everywhere), normals along the winding."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import numpy as np
import pytest

from bumpdemo.meshes import ensure_tangents, load_mesh

ROOT = Path(__file__).resolve().parents[1]
ASSETS = ROOT / "assets" / "meshes"


def load_tool():  # noqa: ANN201
    spec = importlib.util.spec_from_file_location(
        "make_sample_meshes", ROOT / "tools" / "make_sample_meshes.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


def test_the_shipped_samples_are_what_the_tool_makes():
    made = load_tool().sample_files()
    shipped = {p.name: p.read_bytes() for p in ASSETS.iterdir()}
    assert shipped == made
    assert sum(map(len, shipped.values())) < 200_000


@pytest.mark.parametrize("name", ["knot.obj", "rounded_box.glb"])
def test_each_sample_loads_with_a_normal_map(name):
    mesh, notes = load_mesh(ASSETS / name)
    assert mesh.maps.normal is not None and mesh.uvs is not None and not notes
    tri = mesh.positions[mesh.indices]
    face = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    assert (np.einsum("ij,ij->i", face, mesh.normals[mesh.indices].sum(1)) > 0).all()
    with_tangents, note = ensure_tangents(mesh)
    assert note and (with_tangents.tangents[:, 3] == 1).all()
