"""The dot3 program's specular exponent: what a profile's stages reach by repeated
squaring, and the power of two a scene's shininess becomes.

Apart from the program (:mod:`.program`): the registry's ``effective`` values and the
report need the exponent without importing the combiner compiler.
"""

from __future__ import annotations

import math

from ...combiners.error import CombinerError
from ...combiners.profiles import PROFILES_BY_NAME, HardwareProfile
from ...maps.mipmaps import is_power_of_two
from ...scene import Scene


def single_pass(profile: HardwareProfile) -> bool:
    """Four texture units and four stages hold the whole program in one pass."""
    return profile.texture_units >= 4 and profile.general_combiners >= 4


def max_specular_exponent(profile: HardwareProfile) -> int:
    """The largest power of two that the profile's stage budget squares to.

    One pass: stage 0 forms N'·H, each later stage squares once, and the last stage
    must multiply by ``s`` and add the diffuse sum → ``2^(stages − 2)`` (64 on a
    GeForce3). Multipass: stage 0 forms N'·H, the other stages square, and the final
    combiner squares twice more (E×F, then A·B), since ``s`` and the colour come from
    blending → ``2^(stages + 1)`` (8 on a GeForce 256).
    """
    stages = profile.general_combiners
    return 2 ** (stages - 2) if single_pass(profile) else 2 ** (stages + 1)


def specular_exponent(profile: HardwareProfile, requested: int | None = None) -> int:
    """The exponent used: the profile's maximum, or a smaller power of two asked for."""
    limit = max_specular_exponent(profile)
    if requested is None:
        return limit
    n = int(requested)
    if n != requested or not is_power_of_two(n) or n > limit:
        raise CombinerError(
            f"specular exponent {requested} is not a power of two in 1..{limit} "
            f"(the most repeated squaring reaches on {profile.name})"
        )
    return n


def specular_power(scene: Scene) -> int:
    """The power of two used for the scene's shininess: the largest 2^k ≤ shininess that
    the profile's stage budget reaches (at least 1)."""
    limit = max_specular_exponent(PROFILES_BY_NAME[scene.profile])
    wanted = 2 ** int(math.floor(math.log2(scene.shininess))) if scene.shininess >= 1 else 1
    return max(1, min(limit, wanted))


def effective_values(scene: Scene) -> dict[str, tuple[int, str]]:
    """The switches dot3 draws with another value than the scene's, with why (its
    registry entry's ``effective``): the exponent, which repeated squaring makes a
    power of two, at most what the profile's stages reach (:func:`specular_power`)."""
    if not scene.specular:
        return {}
    n, asked = specular_power(scene), scene.shininess
    if n == asked:
        return {}
    limit = max_specular_exponent(PROFILES_BY_NAME[scene.profile])
    why = (f"{scene.profile} max {limit}" if asked > limit else
           "at least 1" if asked < 1 else "a power of 2")
    return {"shininess": (n, f"set {asked:.4g}, {why}")}
