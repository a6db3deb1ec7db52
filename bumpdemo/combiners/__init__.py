"""NVIDIA register combiners (NV_register_combiners, NV_register_combiners2), emulated:
the GL vocabulary, the state as immutable records, validation, a builder, a NumPy
interpreter, a GLSL compiler, and printers of C and RC1.0. Reading C and RC1.0 is
:mod:`bumpdemo.readers`; nothing here imports it. docs/combiners.md lists the modules.
"""

from __future__ import annotations

from .builder import CombinerSetup
from .c_printer import c_source, gl_calls
from .config import CombinerConfig, validate
from .error import CombinerError
from .glsl import compile_glsl
from .interpreter import evaluate
from .mappings import MAPPINGS, InputMapping
from .precision import PRECISIONS, Precision
from .profiles import (
    GEFORCE3,
    GEFORCE256,
    PROFILE_NAMES,
    PROFILES,
    PROFILES_BY_NAME,
    HardwareProfile,
)
from .rc_printer import rc_source
from .reads import initial_reads
from .records import (
    CombinerInput,
    CombinerOutput,
    FinalCombiner,
    GeneralStage,
    PortionState,
)
from .registers import (
    ALPHA,
    BIAS_BY_NEGATIVE_ONE_HALF,
    BLUE,
    CONSTANT_COLOR0,
    CONSTANT_COLOR1,
    DISCARD,
    E_TIMES_F,
    EXPAND_NEGATE,
    EXPAND_NORMAL,
    FOG,
    HALF_BIAS_NEGATE,
    HALF_BIAS_NORMAL,
    PRIMARY_COLOR,
    RGB,
    SCALE_BY_FOUR,
    SCALE_BY_ONE_HALF,
    SCALE_BY_TWO,
    SECONDARY_COLOR,
    SIGNED_IDENTITY,
    SIGNED_NEGATE,
    SPARE0,
    SPARE0_PLUS_SECONDARY_COLOR,
    SPARE1,
    TEXTURE0,
    TEXTURE1,
    TEXTURE2,
    TEXTURE3,
    TEXTURE4,
    TEXTURE5,
    TEXTURE6,
    TEXTURE7,
    UNSIGNED_IDENTITY,
    UNSIGNED_INVERT,
    ZERO,
    A,
    B,
    Bias,
    C,
    Component,
    D,
    E,
    F,
    G,
    Mapping,
    Register,
    Scale,
    Variable,
)
from .shader_inputs import ShaderResources, uniform_values, used_resources

__all__ = [
    "A", "ALPHA", "B", "BIAS_BY_NEGATIVE_ONE_HALF", "BLUE", "C", "CONSTANT_COLOR0",
    "CONSTANT_COLOR1", "D", "DISCARD", "E", "EXPAND_NEGATE", "EXPAND_NORMAL", "E_TIMES_F", "F",
    "FOG", "G", "GEFORCE256", "GEFORCE3", "HALF_BIAS_NEGATE", "HALF_BIAS_NORMAL", "MAPPINGS",
    "PRECISIONS", "PRIMARY_COLOR", "PROFILES", "PROFILES_BY_NAME", "PROFILE_NAMES", "RGB",
    "SCALE_BY_FOUR", "SCALE_BY_ONE_HALF", "SCALE_BY_TWO", "SECONDARY_COLOR", "SIGNED_IDENTITY",
    "SIGNED_NEGATE", "SPARE0", "SPARE0_PLUS_SECONDARY_COLOR", "SPARE1", "TEXTURE0", "TEXTURE1",
    "TEXTURE2", "TEXTURE3", "TEXTURE4", "TEXTURE5", "TEXTURE6", "TEXTURE7",
    "UNSIGNED_IDENTITY", "UNSIGNED_INVERT", "ZERO", "Bias",
    "CombinerConfig", "CombinerError", "CombinerInput", "CombinerOutput",
    "CombinerSetup", "Component", "FinalCombiner", "GeneralStage", "HardwareProfile",
    "InputMapping", "Mapping", "PortionState", "Precision",
    "Register", "Scale", "ShaderResources", "Variable", "compile_glsl",
    "c_source", "evaluate", "gl_calls",
    "initial_reads", "rc_source", "uniform_values",
    "used_resources", "validate",
]
