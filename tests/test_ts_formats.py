"""Every internal format through the twin: its texel stored (clamped to its components'
ranges), filtered, and turned into the unit's RGBA colour and shader result, against
table 3.E and the HILO / texture-offset rules written out by hand here."""

from __future__ import annotations

import numpy as np
import pytest

from bumpdemo.texture_shaders import (
    Filter,
    InternalFormat,
    Operation,
    ResultType,
    Target,
    Texture,
    run,
    stages,
)

F = InternalFormat
#: The stored components are (-0.5, 0.25, 0.75, 0.5)[:n]: unsigned components clamp the
#: -0.5 to 0 ("Unsigned components are clamped to [0,1]; signed ... to [-1,1]").
V = (-0.5, 0.25, 0.75, 0.5)
Z = (0.0, 0.0, 0.0, 0.0)
#: format → (unit RGBA result by table 3.E, shader result type, shader result values)
EXPECTED = {
    "ALPHA": ((1, 1, 1, 0), "RGBA", None), "ALPHA8": ((1, 1, 1, 0), "RGBA", None),
    "SIGNED_ALPHA": ((1, 1, 1, -0.5), "RGBA", None),
    "SIGNED_ALPHA8": ((1, 1, 1, -0.5), "RGBA", None),
    "LUMINANCE": ((0, 0, 0, 1), "RGBA", None), "LUMINANCE8": ((0, 0, 0, 1), "RGBA", None),
    "SIGNED_LUMINANCE": ((-0.5, -0.5, -0.5, 1), "RGBA", None),
    "SIGNED_LUMINANCE8": ((-0.5, -0.5, -0.5, 1), "RGBA", None),
    "LUMINANCE_ALPHA": ((0, 0, 0, 0.25), "RGBA", None),
    "LUMINANCE8_ALPHA8": ((0, 0, 0, 0.25), "RGBA", None),
    "SIGNED_LUMINANCE_ALPHA": ((-0.5, -0.5, -0.5, 0.25), "RGBA", None),
    "SIGNED_LUMINANCE8_ALPHA8": ((-0.5, -0.5, -0.5, 0.25), "RGBA", None),
    "INTENSITY": (Z, "RGBA", None), "INTENSITY8": (Z, "RGBA", None),
    "SIGNED_INTENSITY": ((-0.5,) * 4, "RGBA", None),
    "SIGNED_INTENSITY8": ((-0.5,) * 4, "RGBA", None),
    "RGB": ((0, 0.25, 0.75, 1), "RGBA", None), "RGB8": ((0, 0.25, 0.75, 1), "RGBA", None),
    "SIGNED_RGB": ((-0.5, 0.25, 0.75, 1), "RGBA", None),
    "SIGNED_RGB8": ((-0.5, 0.25, 0.75, 1), "RGBA", None),
    "RGBA": ((0, 0.25, 0.75, 0.5), "RGBA", None), "RGBA8": ((0, 0.25, 0.75, 0.5), "RGBA", None),
    "SIGNED_RGBA": ((-0.5, 0.25, 0.75, 0.5), "RGBA", None),
    "SIGNED_RGBA8": ((-0.5, 0.25, 0.75, 0.5), "RGBA", None),
    "SIGNED_RGB_UNSIGNED_ALPHA": ((-0.5, 0.25, 0.75, 0.5), "RGBA", None),
    "SIGNED_RGB8_UNSIGNED_ALPHA8": ((-0.5, 0.25, 0.75, 0.5), "RGBA", None),
    # HILO, DSDT and DSDT_MAG: "Always as the value (0,0,0,0)"; the values go on.
    "HILO": (Z, "HILO", (0, 0.25)), "HILO16": (Z, "HILO", (0, 0.25)),
    "SIGNED_HILO": (Z, "HILO", (-0.5, 0.25)), "SIGNED_HILO16": (Z, "HILO", (-0.5, 0.25)),
    "DSDT": (Z, "OFFSET", (-0.5, 0.25, 0, 0)), "DSDT8": (Z, "OFFSET", (-0.5, 0.25, 0, 0)),
    "DSDT_MAG": (Z, "OFFSET", (-0.5, 0.25, 0.75, 0)),
    "DSDT8_MAG8": (Z, "OFFSET", (-0.5, 0.25, 0.75, 0)),
    # the intensity (vibrance) "becomes the intensity of the fetched texture"
    "DSDT_MAG_INTENSITY": ((0.5,) * 4, "OFFSET", (-0.5, 0.25, 0.75, 0.5)),
    "DSDT8_MAG8_INTENSITY8": ((0.5,) * 4, "OFFSET", (-0.5, 0.25, 0.75, 0.5)),
}
#: The same for a texel of all ones (nothing clamps): the other end of the LINEAR test.
ONES = {"HILO": (Z, (1, 1)), "DSDT": (Z, (1, 1, 0, 0)), "DSDT_MAG": (Z, (1, 1, 1, 0)),
        "DSDT_MAG_INTENSITY": ((1,) * 4, (1, 1, 1, 1))}


def test_the_table_covers_every_format():
    assert set(EXPECTED) == {f.name for f in InternalFormat}


def fetch(fmt: InternalFormat, s: float, filt: Filter):
    n = len(fmt.components)
    level = np.array([[V[:n], (1.0,) * n]])  # 2 wide, 1 high: texel 0 = V, texel 1 = ones
    tex = Texture(Target.TEXTURE_2D, fmt, (level,), min_filter=filt, mag_filter=filt)
    texcoords = np.zeros((1, 4, 4))
    texcoords[0, 0] = (s, 0.5, 0.0, 1.0)
    return run(stages(Operation.TEXTURE_2D), texcoords, [tex, None, None, None])


@pytest.mark.parametrize("fmt", list(InternalFormat), ids=lambda f: f.name)
def test_format_nearest_and_linear(fmt):
    rgba, kind, values = EXPECTED[fmt.name]
    near = fetch(fmt, 0.25, Filter.NEAREST)  # texel 0's centre
    np.testing.assert_allclose(near.rgba[0, 0], rgba)
    assert near.results[0].type is ResultType[kind]
    if values is not None:
        np.testing.assert_allclose(near.results[0].values[0], values)
    # LINEAR halfway between the texel centres: the mean of the two texels' values
    base = fmt.base.name
    ones_rgba, ones_values = ONES.get(base, ((1, 1, 1, 1), None))
    mid = fetch(fmt, 0.5, Filter.LINEAR)
    np.testing.assert_allclose(mid.rgba[0, 0], (np.array(rgba) + ones_rgba) / 2)
    if values is not None:
        np.testing.assert_allclose(mid.results[0].values[0],
                                   (np.array(values) + ones_values) / 2)


def test_signed_rgb_unsigned_alpha_clamps_only_alpha():
    level = np.array([[[-0.5, -0.25, 2.0, -0.25]]])
    tex = Texture(Target.TEXTURE_2D, F.SIGNED_RGB8_UNSIGNED_ALPHA8, (level,))
    np.testing.assert_allclose(tex.levels[0][0, 0], [-0.5, -0.25, 1.0, 0.0])


def test_border_values_follow_the_format():
    """TEXTURE_BORDER_VALUES: HILO takes the first two, offset groups ds, dt, mag, vib;
    "clamped appropriately depending on the signedness" of each component."""
    def border(fmt: InternalFormat, values) -> np.ndarray:
        n = len(fmt.components)
        return Texture(Target.TEXTURE_2D, fmt, (np.zeros((1, 1, n)),),
                       border_values=values).border

    np.testing.assert_allclose(border(F.SIGNED_HILO16, (0.5, -2.0, 0.3, 0.4)), [0.5, -1.0])
    np.testing.assert_allclose(border(F.HILO16, (0.5, -2.0, 0.3, 0.4)), [0.5, 0.0])
    np.testing.assert_allclose(border(F.DSDT8_MAG8_INTENSITY8, (-0.5, 0.5, 2.0, 0.25)),
                               [-0.5, 0.5, 1.0, 0.25])
    np.testing.assert_allclose(border(F.ALPHA8, (0.1, 0.2, 0.3, 0.4)), [0.4])
    np.testing.assert_allclose(border(F.SIGNED_LUMINANCE8_ALPHA8, (-3, 0, 0, 0.5)),
                               [-1.0, 0.5])


def test_quantize_to_the_stored_precision():
    from bumpdemo.texture_shaders import quantize

    # unsigned 8 bits: c/255; signed 8 bits: max(c/127, -1); 16-bit HILO: c/32767
    np.testing.assert_allclose(quantize(F.RGBA8, [0.5, 0.2, -1.0, 2.0]),
                               [128 / 255, 51 / 255, 0.0, 1.0])
    np.testing.assert_allclose(quantize(F.SIGNED_RGB8, [-1.2, 0.5, 1.0]), [-1.0, 64 / 127, 1.0])
    np.testing.assert_allclose(quantize(F.SIGNED_HILO16, [0.3, -0.3]),
                               [9830 / 32767, -9830 / 32767])
