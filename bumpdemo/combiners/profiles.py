"""Hardware profiles: the implementation limits that a setup must fit.

NV_register_combiners leaves two numbers to the implementation,
``GL_MAX_GENERAL_COMBINERS_NV`` (general combiner stages) and, through the texture
environment, ``GL_MAX_TEXTURE_UNITS_ARB``. The article targets the GeForce 256 /
GeForce2 (two stages, two texture units); the GeForce3 (eight stages, four units) is
the second profile, on which the whole Dot3 program fits in one pass. A configuration
is validated against its profile, and :meth:`~.config.CombinerConfig.retarget` checks it
against another.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class HardwareProfile:
    """What a card offers: general combiner stages and texture units."""

    name: str
    general_combiners: int  # GL_MAX_GENERAL_COMBINERS_NV
    texture_units: int  # GL_MAX_TEXTURE_UNITS_ARB

    def __str__(self) -> str:
        return self.name


GEFORCE256 = HardwareProfile("GeForce 256 / GeForce2", general_combiners=2, texture_units=2)
GEFORCE3 = HardwareProfile("GeForce3", general_combiners=8, texture_units=4)
PROFILES: tuple[HardwareProfile, ...] = (GEFORCE256, GEFORCE3)
#: The profiles by the names a scene uses (``Scene(profile=...)``).
PROFILES_BY_NAME: dict[str, HardwareProfile] = {"geforce3": GEFORCE3, "geforce256": GEFORCE256}
