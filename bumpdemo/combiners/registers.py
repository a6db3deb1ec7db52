"""The vocabulary of NV_register_combiners: the ``GL_*`` names a setup is written in.

Each family of enumerants is an :class:`~enum.Enum` whose :attr:`gl_name` is the C
spelling, so a setup prints back as the original calls. Module-level aliases
(``TEXTURE0``, ``EXPAND_NORMAL``, ``A``, ``RGB``, …) let a setup read like the article;
the register groups at the end are the extension's placement rules (:mod:`.validation`).
"""

from __future__ import annotations

from enum import Enum


class Register(Enum):
    """Combiner registers (``GL_*`` names in :attr:`gl_name`)."""

    ZERO = "GL_ZERO"
    CONSTANT_COLOR0 = "GL_CONSTANT_COLOR0_NV"
    CONSTANT_COLOR1 = "GL_CONSTANT_COLOR1_NV"
    FOG = "GL_FOG"
    PRIMARY_COLOR = "GL_PRIMARY_COLOR_NV"
    SECONDARY_COLOR = "GL_SECONDARY_COLOR_NV"
    TEXTURE0 = "GL_TEXTURE0_ARB"
    TEXTURE1 = "GL_TEXTURE1_ARB"
    TEXTURE2 = "GL_TEXTURE2_ARB"
    TEXTURE3 = "GL_TEXTURE3_ARB"
    TEXTURE4 = "GL_TEXTURE4_ARB"
    TEXTURE5 = "GL_TEXTURE5_ARB"
    TEXTURE6 = "GL_TEXTURE6_ARB"
    TEXTURE7 = "GL_TEXTURE7_ARB"
    SPARE0 = "GL_SPARE0_NV"
    SPARE1 = "GL_SPARE1_NV"
    # Final combiner only:
    E_TIMES_F = "GL_E_TIMES_F_NV"
    SPARE0_PLUS_SECONDARY_COLOR = "GL_SPARE0_PLUS_SECONDARY_COLOR_NV"
    # Output only:
    DISCARD = "GL_DISCARD_NV"

    @property
    def gl_name(self) -> str:
        return self.value

    @property
    def texture_unit(self) -> int | None:
        """The texture unit of a TEXTUREi register, else None."""
        return TEXTURES.index(self) if self in TEXTURES else None


class Component(Enum):
    """``GL_RGB`` / ``GL_ALPHA`` / ``GL_BLUE``: a portion (RGB, ALPHA) or a component usage."""

    RGB = "GL_RGB"
    ALPHA = "GL_ALPHA"
    BLUE = "GL_BLUE"

    @property
    def gl_name(self) -> str:
        return self.value


class Variable(Enum):
    """Combiner variables: A–D in general stages, A–G in the final combiner."""

    A = "GL_VARIABLE_A_NV"
    B = "GL_VARIABLE_B_NV"
    C = "GL_VARIABLE_C_NV"
    D = "GL_VARIABLE_D_NV"
    E = "GL_VARIABLE_E_NV"
    F = "GL_VARIABLE_F_NV"
    G = "GL_VARIABLE_G_NV"

    @property
    def gl_name(self) -> str:
        return self.value


class Mapping(Enum):
    """Input mappings, applied to each element of an input (formulas: :mod:`.mappings`)."""

    UNSIGNED_IDENTITY = "GL_UNSIGNED_IDENTITY_NV"
    UNSIGNED_INVERT = "GL_UNSIGNED_INVERT_NV"
    EXPAND_NORMAL = "GL_EXPAND_NORMAL_NV"
    EXPAND_NEGATE = "GL_EXPAND_NEGATE_NV"
    HALF_BIAS_NORMAL = "GL_HALF_BIAS_NORMAL_NV"
    HALF_BIAS_NEGATE = "GL_HALF_BIAS_NEGATE_NV"
    SIGNED_IDENTITY = "GL_SIGNED_IDENTITY_NV"
    SIGNED_NEGATE = "GL_SIGNED_NEGATE_NV"

    @property
    def gl_name(self) -> str:
        return self.value

    @property
    def is_unsigned(self) -> bool:
        """The two mappings the final combiner accepts."""
        return self in (Mapping.UNSIGNED_IDENTITY, Mapping.UNSIGNED_INVERT)


class Scale(Enum):
    """Output scale; the value is the factor."""

    NONE = 1.0
    BY_TWO = 2.0
    BY_FOUR = 4.0
    BY_ONE_HALF = 0.5

    @property
    def gl_name(self) -> str:
        return "GL_NONE" if self is Scale.NONE else f"GL_SCALE_{self.name}_NV"


class Bias(Enum):
    """Output bias; the value is the addend."""

    NONE = 0.0
    BY_NEGATIVE_ONE_HALF = -0.5

    @property
    def gl_name(self) -> str:
        return "GL_NONE" if self is Bias.NONE else "GL_BIAS_BY_NEGATIVE_ONE_HALF_NV"


# Aliases so that configurations read like the C calls (GL_TEXTURE0_ARB → TEXTURE0, …).
ZERO = Register.ZERO
CONSTANT_COLOR0 = Register.CONSTANT_COLOR0
CONSTANT_COLOR1 = Register.CONSTANT_COLOR1
FOG = Register.FOG
PRIMARY_COLOR = Register.PRIMARY_COLOR
SECONDARY_COLOR = Register.SECONDARY_COLOR
TEXTURE0 = Register.TEXTURE0
TEXTURE1 = Register.TEXTURE1
TEXTURE2 = Register.TEXTURE2
TEXTURE3 = Register.TEXTURE3
TEXTURE4 = Register.TEXTURE4
TEXTURE5 = Register.TEXTURE5
TEXTURE6 = Register.TEXTURE6
TEXTURE7 = Register.TEXTURE7
SPARE0 = Register.SPARE0
SPARE1 = Register.SPARE1
E_TIMES_F = Register.E_TIMES_F
SPARE0_PLUS_SECONDARY_COLOR = Register.SPARE0_PLUS_SECONDARY_COLOR
DISCARD = Register.DISCARD
RGB = Component.RGB
ALPHA = Component.ALPHA
BLUE = Component.BLUE
A, B, C, D, E, F, G = Variable
UNSIGNED_IDENTITY = Mapping.UNSIGNED_IDENTITY
UNSIGNED_INVERT = Mapping.UNSIGNED_INVERT
EXPAND_NORMAL = Mapping.EXPAND_NORMAL
EXPAND_NEGATE = Mapping.EXPAND_NEGATE
HALF_BIAS_NORMAL = Mapping.HALF_BIAS_NORMAL
HALF_BIAS_NEGATE = Mapping.HALF_BIAS_NEGATE
SIGNED_IDENTITY = Mapping.SIGNED_IDENTITY
SIGNED_NEGATE = Mapping.SIGNED_NEGATE
SCALE_BY_TWO = Scale.BY_TWO
SCALE_BY_FOUR = Scale.BY_FOUR
SCALE_BY_ONE_HALF = Scale.BY_ONE_HALF
BIAS_BY_NEGATIVE_ONE_HALF = Bias.BY_NEGATIVE_ONE_HALF

TEXTURES: tuple[Register, ...] = tuple(r for r in Register if r.name.startswith("TEXTURE"))
"""The TEXTUREi registers in unit order: the most texture units a profile may have."""
GENERAL_VARIABLES: tuple[Variable, ...] = (A, B, C, D)
FINAL_VARIABLES: tuple[Variable, ...] = (A, B, C, D, E, F, G)
FINAL_ONLY: frozenset[Register] = frozenset({E_TIMES_F, SPARE0_PLUS_SECONDARY_COLOR})
CONSTANTS: tuple[Register, Register] = (CONSTANT_COLOR0, CONSTANT_COLOR1)
READ_ONLY: frozenset[Register] = frozenset({ZERO, CONSTANT_COLOR0, CONSTANT_COLOR1, FOG})
"""Registers the general stages may read but never write (plus the final-only ones)."""
