"""The vocabulary and state of NV_texture_shader / NV_texture_shader2, defined once.

The 23 shader operations, cull modes, dot-product mappings and previous-texture inputs
with their ``GL_*`` names and enum values, one immutable :class:`StageState` per texture
unit and :class:`TextureShaderState` (the enable and four stages); :func:`initial_state`
is the spec's "New State" table. docs/texture-shaders.md describes the model.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

from ..combiners.registers import EXPAND_NORMAL, TEXTURES, UNSIGNED_IDENTITY, Mapping, Register
from .gl_enum import GLEnum

#: Texture units (and so texture shader stages) of a GeForce3 / GeForce4 Ti.
NUM_UNITS = 4


class Operation(GLEnum):
    """``GL_SHADER_OPERATION_NV`` values: (C spelling, enum value)."""

    NONE = ("GL_NONE", 0x0000)
    TEXTURE_1D = ("GL_TEXTURE_1D", 0x0DE0)
    TEXTURE_2D = ("GL_TEXTURE_2D", 0x0DE1)
    TEXTURE_RECTANGLE = ("GL_TEXTURE_RECTANGLE_NV", 0x84F5)
    TEXTURE_CUBE_MAP = ("GL_TEXTURE_CUBE_MAP_ARB", 0x8513)
    TEXTURE_3D = ("GL_TEXTURE_3D", 0x806F)  # NV_texture_shader2
    PASS_THROUGH = ("GL_PASS_THROUGH_NV", 0x86E6)
    CULL_FRAGMENT = ("GL_CULL_FRAGMENT_NV", 0x86E7)
    OFFSET_TEXTURE_2D = ("GL_OFFSET_TEXTURE_2D_NV", 0x86E8)
    # "OFFSET_TEXTURE_2D_SCALE_NV  see above, note aliasing": = OFFSET_TEXTURE_SCALE_NV
    OFFSET_TEXTURE_2D_SCALE = ("GL_OFFSET_TEXTURE_2D_SCALE_NV", 0x86E2)
    OFFSET_TEXTURE_RECTANGLE = ("GL_OFFSET_TEXTURE_RECTANGLE_NV", 0x864C)
    OFFSET_TEXTURE_RECTANGLE_SCALE = ("GL_OFFSET_TEXTURE_RECTANGLE_SCALE_NV", 0x864D)
    DEPENDENT_AR_TEXTURE_2D = ("GL_DEPENDENT_AR_TEXTURE_2D_NV", 0x86E9)
    DEPENDENT_GB_TEXTURE_2D = ("GL_DEPENDENT_GB_TEXTURE_2D_NV", 0x86EA)
    DOT_PRODUCT = ("GL_DOT_PRODUCT_NV", 0x86EC)
    DOT_PRODUCT_DEPTH_REPLACE = ("GL_DOT_PRODUCT_DEPTH_REPLACE_NV", 0x86ED)
    DOT_PRODUCT_TEXTURE_2D = ("GL_DOT_PRODUCT_TEXTURE_2D_NV", 0x86EE)
    DOT_PRODUCT_TEXTURE_RECTANGLE = ("GL_DOT_PRODUCT_TEXTURE_RECTANGLE_NV", 0x864E)
    DOT_PRODUCT_TEXTURE_3D = ("GL_DOT_PRODUCT_TEXTURE_3D_NV", 0x86EF)  # NV_texture_shader2
    DOT_PRODUCT_TEXTURE_CUBE_MAP = ("GL_DOT_PRODUCT_TEXTURE_CUBE_MAP_NV", 0x86F0)
    DOT_PRODUCT_DIFFUSE_CUBE_MAP = ("GL_DOT_PRODUCT_DIFFUSE_CUBE_MAP_NV", 0x86F1)
    DOT_PRODUCT_REFLECT_CUBE_MAP = ("GL_DOT_PRODUCT_REFLECT_CUBE_MAP_NV", 0x86F2)
    DOT_PRODUCT_CONST_EYE_REFLECT_CUBE_MAP = ("GL_DOT_PRODUCT_CONST_EYE_REFLECT_CUBE_MAP_NV",
                                              0x86F3)


class CullMode(GLEnum):
    """``GL_CULL_MODES_NV`` values: a coordinate passes if ``>= 0`` (GEQUAL) or ``< 0``."""

    LESS = ("GL_LESS", 0x0201)
    GEQUAL = ("GL_GEQUAL", 0x0206)


OPERATIONS: tuple[Operation, ...] = tuple(Operation)
OPERATIONS_BY_GL_NAME: dict[str, Operation] = {op.gl_name: op for op in Operation}
OPERATIONS_BY_ENUM: dict[int, Operation] = {op.gl_enum: op for op in Operation}
CULL_MODES_BY_GL_NAME: dict[str, CullMode] = {m.gl_name: m for m in CullMode}

#: ``GL_RGBA_UNSIGNED_DOT_PRODUCT_MAPPING_NV`` values (the combiners' tokens) → enum value.
DOT_PRODUCT_MAPPINGS: dict[Mapping, int] = {UNSIGNED_IDENTITY: 0x8536, EXPAND_NORMAL: 0x8538}
#: ``GL_PREVIOUS_TEXTURE_INPUT_NV`` values: ``GL_TEXTUREi_ARB`` (the combiners' registers,
#: TEXTURE0_ARB = 0x84C0 + i); a stage stores the unit number i.
PREVIOUS_INPUTS: tuple[Register, ...] = TEXTURES
TEXTURE0_ARB_ENUM = 0x84C0

#: TexEnv targets and parameters (New Tokens): C spelling → enum value.
PARAMETERS: dict[str, int] = {
    "GL_TEXTURE_SHADER_NV": 0x86DE,
    "GL_RGBA_UNSIGNED_DOT_PRODUCT_MAPPING_NV": 0x86D9,
    "GL_SHADER_OPERATION_NV": 0x86DF,
    "GL_CULL_MODES_NV": 0x86E0,
    "GL_OFFSET_TEXTURE_MATRIX_NV": 0x86E1,
    "GL_OFFSET_TEXTURE_SCALE_NV": 0x86E2,
    "GL_OFFSET_TEXTURE_BIAS_NV": 0x86E3,
    "GL_PREVIOUS_TEXTURE_INPUT_NV": 0x86E4,
    "GL_CONST_EYE_NV": 0x86E5,
    "GL_SHADER_CONSISTENT_NV": 0x86DD,
}
#: The spec's aliases of the parameters above ("alias", "deprecated alias").
PARAMETER_ALIASES: dict[str, str] = {
    "GL_OFFSET_TEXTURE_2D_SCALE_NV": "GL_OFFSET_TEXTURE_SCALE_NV",
    "GL_OFFSET_TEXTURE_2D_BIAS_NV": "GL_OFFSET_TEXTURE_BIAS_NV",
    "GL_OFFSET_TEXTURE_2D_MATRIX_NV": "GL_OFFSET_TEXTURE_MATRIX_NV",
}

Matrix2 = tuple[tuple[float, float], tuple[float, float]]
Vec3 = tuple[float, float, float]
IDENTITY2: Matrix2 = ((1.0, 0.0), (0.0, 1.0))


@dataclass(frozen=True)
class StageState:
    """One texture unit's ``GL_TEXTURE_SHADER_NV`` environment (initial values: New State).

    ``offset_texture_matrix`` is ((a1, a2), (a3, a4)): GL's four values in the order
    glTexEnvfv takes them, so that ds' = a1·ds + a3·dt, dt' = a2·ds + a4·dt (section
    3.8.13.1.9). ``previous_texture_input`` is the unit number i of ``GL_TEXTUREi_ARB``.
    """

    operation: Operation = Operation.NONE
    cull_modes: tuple[CullMode, CullMode, CullMode, CullMode] = (CullMode.GEQUAL,) * 4
    rgba_unsigned_dot_product_mapping: Mapping = UNSIGNED_IDENTITY
    previous_texture_input: int = 0
    offset_texture_matrix: Matrix2 = IDENTITY2
    offset_texture_scale: float = 1.0
    offset_texture_bias: float = 0.0
    const_eye: Vec3 = (0.0, 0.0, -1.0)

    def __post_init__(self) -> None:
        # Lists from a reader become tuples of floats: the record stays hashable and equal
        # states compare equal.
        set_ = object.__setattr__
        set_(self, "cull_modes", tuple(self.cull_modes))
        (a1, a2), (a3, a4) = self.offset_texture_matrix
        set_(self, "offset_texture_matrix", ((float(a1), float(a2)), (float(a3), float(a4))))
        set_(self, "offset_texture_scale", float(self.offset_texture_scale))
        set_(self, "offset_texture_bias", float(self.offset_texture_bias))
        if len(self.const_eye) != 3:
            raise ValueError(f"const_eye is three floats, not {self.const_eye!r}")
        set_(self, "const_eye", tuple(float(v) for v in self.const_eye))
        if not isinstance(self.operation, Operation):
            raise TypeError(f"operation must be an Operation, not {self.operation!r}")
        if len(self.cull_modes) != 4 or not all(isinstance(m, CullMode)
                                                for m in self.cull_modes):
            raise TypeError(f"cull_modes must be four CullModes, not {self.cull_modes!r}")
        if self.rgba_unsigned_dot_product_mapping not in DOT_PRODUCT_MAPPINGS:
            raise ValueError("rgba_unsigned_dot_product_mapping must be UNSIGNED_IDENTITY or "
                             f"EXPAND_NORMAL, not {self.rgba_unsigned_dot_product_mapping}")
        if not 0 <= self.previous_texture_input < len(PREVIOUS_INPUTS):
            raise ValueError(f"previous_texture_input {self.previous_texture_input} is no "
                             "texture unit (0-7)")

    @property
    def previous_input_register(self) -> Register:
        """``GL_TEXTUREi_ARB`` as the combiners' register."""
        return PREVIOUS_INPUTS[self.previous_texture_input]


INITIAL_STAGE = StageState()


@dataclass(frozen=True)
class TextureShaderState:
    """``GL_TEXTURE_SHADER_NV`` enabled or not, and the four stages' state."""

    enabled: bool = False
    stages: tuple[StageState, ...] = field(default_factory=lambda: (INITIAL_STAGE,) * NUM_UNITS)

    def __post_init__(self) -> None:
        object.__setattr__(self, "stages", tuple(self.stages))
        if len(self.stages) != NUM_UNITS:
            raise ValueError(f"a texture shader state has {NUM_UNITS} stages, "
                             f"not {len(self.stages)}")

    def with_stage(self, unit: int, **changes: object) -> TextureShaderState:
        """This state with unit ``unit``'s stage changed (``StageState`` field names)."""
        stages = list(self.stages)
        stages[unit] = replace(stages[unit], **changes)  # type: ignore[arg-type]
        return replace(self, stages=tuple(stages))

    @property
    def operations(self) -> tuple[Operation, ...]:
        return tuple(s.operation for s in self.stages)


def initial_state() -> TextureShaderState:
    """GL's initial state: "the texture shaders enable is disabled; the constant eye vector
    is (0,0,-1); all the texture shader operations are NONE; the RGBA unsigned dot product
    mapping mode is UNSIGNED_IDENTITY_NV; all the cull mode values are GEQUAL; all the
    previous texture units are TEXTURE0_ARB; each texture offset matrix is an identity
    matrix; all texture offset scales are 1.0; and all texture offset biases are 0.0."
    """
    return TextureShaderState()


def stages(*operations: Operation, enabled: bool = True, **common: object) -> TextureShaderState:
    """A state with these operations on units 0, 1, … (the rest NONE) and ``common``
    stage fields on every stage; a shorthand for tests and examples."""
    if len(operations) > NUM_UNITS:
        raise ValueError(f"at most {NUM_UNITS} operations, not {len(operations)}")
    padded = operations + (Operation.NONE,) * (NUM_UNITS - len(operations))
    return TextureShaderState(enabled, tuple(replace(INITIAL_STAGE, operation=op, **common)  # type: ignore[arg-type]
                                             for op in padded))
