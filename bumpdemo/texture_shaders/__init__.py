"""NVIDIA texture shaders (NV_texture_shader, NV_texture_shader2), emulated: the GL
vocabulary and state as immutable records, texture formats and objects, the consistency
rules and a NumPy twin that samples textures itself. It imports only
:mod:`bumpdemo.combiners`; docs/texture-shaders.md describes the model.
"""

from __future__ import annotations

from .formats import (
    EXTERNAL_FORMATS,
    FORMATS_BY_ENUM,
    FORMATS_BY_GL_NAME,
    BaseFormat,
    FormatType,
    InternalFormat,
)
from .pipeline import Binding, Pipeline
from .state import (
    DOT_PRODUCT_MAPPINGS,
    NUM_UNITS,
    OPERATIONS,
    OPERATIONS_BY_ENUM,
    OPERATIONS_BY_GL_NAME,
    PARAMETER_ALIASES,
    PARAMETERS,
    PREVIOUS_INPUTS,
    CullMode,
    Operation,
    StageState,
    TextureShaderState,
    initial_state,
    stages,
)
from .texture import CUBE_FACES, Filter, Target, Texture, Wrap, texture_problem

__all__ = [
    "CUBE_FACES", "DOT_PRODUCT_MAPPINGS", "EXTERNAL_FORMATS", "FORMATS_BY_ENUM",
    "FORMATS_BY_GL_NAME", "NUM_UNITS", "OPERATIONS", "OPERATIONS_BY_ENUM",
    "OPERATIONS_BY_GL_NAME", "PARAMETERS", "PARAMETER_ALIASES", "PREVIOUS_INPUTS",
    "BaseFormat", "Binding", "CullMode", "Filter", "FormatType", "InternalFormat",
    "Operation", "Pipeline", "StageState", "Target", "Texture", "TextureShaderState",
    "Wrap", "initial_state", "stages", "texture_problem",
]
