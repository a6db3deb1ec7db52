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


def test_the_box_dimples_are_round_not_diagonal_waves():
    """Each dimple of rounded_box's height field is a bowl around its cell's centre: the
    same height at the same distance along an axis and along a diagonal, and a light
    along a diagonal shows dimples, not stripes: the slope along (1, −1) is not a
    function of s − t alone (cos s · cos t is two diagonal waves, and this slope sees one)."""
    tool = load_tool()
    side, count = 64, 4
    h = tool.dimples(side, count).astype(np.float64)
    cell = side // count
    c = cell // 2
    bowl = h[c:cell, c:cell]  # a dimple's quadrant: texel (i, j) at (i + ½, j + ½) from it
    assert np.allclose(bowl, bowl.T, atol=1e-6)  # symmetric about the diagonal
    r = np.hypot(*np.meshgrid(np.arange(c) + 0.5, np.arange(c) + 0.5, indexing="ij"))
    order = np.argsort(r, axis=None, kind="stable")
    rising = bowl.ravel()[order]
    assert (np.diff(rising) >= -1e-6).all()  # a function of the distance, rising
    same_r = np.isclose(np.diff(r.ravel()[order]), 0)  # the same distance, the same height
    assert np.allclose(np.diff(rising)[same_r], 0, atol=1e-6)
    assert np.allclose(h, np.tile(h[:cell, :cell], (count, count)))  # every cell alike
    assert h.min() < 0.05 and h.max() == pytest.approx(1.0)
    slope = np.roll(h, (-1, 1), (0, 1)) - np.roll(h, (1, -1), (0, 1))  # along (1, −1)
    along_stripe = np.roll(slope, (1, 1), (0, 1)) - slope  # zero for a function of s − t
    assert np.abs(along_stripe).mean() > 0.3 * np.abs(slope).mean()
