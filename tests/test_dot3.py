"""The dot3 technique on the GPU: profiles agree, nothing unneeded exists, bump sign."""

from __future__ import annotations

import numpy as np
import pytest

from bumpdemo import Scene
from bumpdemo.maps.normalmap import normal_map
from bumpdemo.techniques.dot3.program import specular_power


@pytest.mark.parametrize("heightfield", ["bricks", "rivets", "stone"])
@pytest.mark.parametrize("precision", ["float", "geforce"])
def test_geforce256_multipass_equals_geforce3_single_pass(renderer, heightfield, precision):
    """Three blended passes (destination alpha keeps s, DST_COLOR modulates last) give the
    one-pass picture. Tolerance 2/255 per channel everywhere: the multipass rounds the
    framebuffer to 8 bits after each pass (and s to 8 bits in destination alpha), the
    single pass once; measured max 1/255. Shininess 8 = both profiles' exponent."""
    scene = Scene(shininess=8.0, heightfield=heightfield, precision=precision)
    one = renderer.render(scene, "dot3", (192, 192)).astype(int)
    three = renderer.render(scene.replace(profile="geforce256"), "dot3", (192, 192)).astype(int)
    assert one.std() > 10
    assert np.abs(one - three).max() <= 2


def test_specular_power_is_a_reachable_power_of_two():
    assert specular_power(Scene(shininess=32.0)) == 32
    assert specular_power(Scene(shininess=200.0)) == 64  # GeForce3: 8 stages → 64
    assert specular_power(Scene(shininess=200.0, profile="geforce256")) == 8
    assert specular_power(Scene(shininess=0.0)) == 1


def _program_sources(tech, scene):
    return [(c.recipe, c.program) for c in tech.passes(scene)]


def test_specular_off_computes_and_samples_no_half_vector(make_renderer):
    with make_renderer() as r:
        scene = Scene(specular=False)
        r.render(scene, "dot3", (32, 32))
        tech = r.technique("dot3")
        for recipe, prog in _program_sources(tech, scene):
            source = recipe.fragment
            assert "u_texture2" not in source and "v_texcoord2" not in source
            assert "v_secondary" not in source
            assert "u_texture2" not in prog
            defines = recipe.vertex_defines
            assert not defines["NEED_H"] and "v_texcoord2" not in defines["TEXCOORD_OUTPUTS"]
            assert "half_t" not in defines["TEXCOORD_ASSIGNMENTS"]
        # One pass on the GeForce3 without specular; and the GeForce 256 needs two.
        assert len(tech.passes(scene)) == 1
        assert len(tech.passes(scene.replace(profile="geforce256"))) == 2


def test_cube_map_off_makes_no_cube_map(make_renderer):
    with make_renderer() as r:
        r.render(Scene(cube_map=False), "dot3", (32, 32))
        assert "cube_map" not in r.resources.filled()
        assert "float_normal_map" not in r.resources.filled()
        r.render(Scene(), "dot3", (32, 32))
        assert "cube_map" in r.resources.filled()


def test_changing_settings_replaces_gl_objects_instead_of_adding(make_renderer):
    with make_renderer() as r:
        scenes = [Scene(), Scene(specular=False), Scene(profile="geforce256"),
                  Scene(cube_map=False), Scene(mipmaps="naive"), Scene(cube_size=16)]
        tech = r.technique("dot3")
        for s in scenes * 3:
            r.render(s, "dot3", (32, 32))
        # At most MAX_PLANS plans of at most 3 passes stay compiled.
        assert len(tech._programs) <= tech.MAX_PLANS * 3
        assert len(tech._vaos) <= len(tech._programs)


def dome(n: int = 64) -> np.ndarray:
    y, x = np.mgrid[0:n, 0:n] + 0.5
    return np.exp(-((x - n / 2) ** 2 + (y - n / 2) ** 2) / (n / 5) ** 2).astype(np.float32)


def test_dome_lit_from_one_side_is_brighter_on_that_side(renderer):
    """The sign chain height → normal map → tangent frame → combiners is right.

    NumPy side: on a dome, the normal map leans toward +s on the +s flank. GPU side:
    with the light along +T (model +y at the torus' front), the dot3 bump detail
    (bumped / flat) correlates with the reference's, and both brighten the lit flank.
    """
    field = dome()
    vec = normal_map(field, 4.0).vectors
    assert vec[32, 44, 0] > 0.2 and vec[32, 20, 0] < -0.2  # +s flank leans toward +s
    grey = np.full((4, 4, 3), 200, np.uint8)
    scene = Scene(heightfield=field, texture=grey, specular=False, texture_repeat=(6, 2),
                  light=(-3.0, 0.5, 2.0), model_rotation=(-20.0, 0.0, 0.0))
    flat = scene.replace(heightfield=np.full_like(field, 0.5))
    images = {(t, k): renderer.render(s, t, (160, 160)).astype(float).mean(-1)
              for t in ("dot3", "reference") for k, s in (("bump", scene), ("flat", flat))}
    lit = (images["reference", "flat"] > 40) & (images["dot3", "flat"] > 40)
    detail = {t: images[t, "bump"][lit] / images[t, "flat"][lit] - 1 for t in
              ("dot3", "reference")}
    assert np.std(detail["reference"]) > 0.05  # the domes are visible
    assert np.corrcoef(detail["dot3"], detail["reference"])[0, 1] > 0.9
