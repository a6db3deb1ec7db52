"""Golden images of every technique's main settings (tolerance: tests.imagecompare).

Regenerate only deliberately, with ``pytest --update-goldens``, after looking at the
old and new pictures side by side; say why in the commit message.
"""

from __future__ import annotations

import pytest

from bumpdemo import Scene

SIZE = (256, 256)

CASES = {
    "wireframe": ("wireframe", Scene()),
    "textured": ("textured", Scene()),
    "textured_rivets_side_light": ("textured", Scene(heightfield="rivets", light=(-3, 0.5, 1))),
    "dot3": ("dot3", Scene()),
    "dot3_geforce256": ("dot3", Scene(profile="geforce256")),
    "dot3_no_specular": ("dot3", Scene(specular=False)),
    "dot3_no_cube_map": ("dot3", Scene(cube_map=False, heightfield="rivets")),
    "dot3_naive_mipmaps_far": ("dot3", Scene(mipmaps="naive", camera_distance=8.0)),
    "dot3_geforce_precision": ("dot3", Scene(precision="geforce", heightfield="stone")),
    "emboss": ("emboss", Scene()),
    "emboss_multitexture": ("emboss", Scene(emboss_path="multitexture")),
    "emboss_stone": ("emboss", Scene(heightfield="stone", light=(-2, 1, 2))),
    "perpixel": ("perpixel", Scene()),
    "perpixel_rivets": ("perpixel", Scene(heightfield="rivets")),
    "reference": ("reference", Scene()),
    "reference_rivets": ("reference", Scene(heightfield="rivets")),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_golden(name, renderer, golden):
    technique, scene = CASES[name]
    golden(name, renderer.render(scene, technique, SIZE))
