"""NVIDIA texture shaders (NV_texture_shader, NV_texture_shader2), emulated: the GL
vocabulary and state as immutable records, texture formats and objects, the consistency
rules and a NumPy twin that samples textures itself. It imports only
:mod:`bumpdemo.combiners`; docs/texture-shaders.md describes the model.
"""

from __future__ import annotations

from .consistency import (
    OPERATION_TARGETS,
    PREVIOUS_INPUT_OPS,
    UNIT_RESTRICTIONS,
    StageReport,
    check,
    gl_errors,
    restriction_error,
)
from .formats import (
    EXTERNAL_FORMATS,
    FORMATS_BY_ENUM,
    FORMATS_BY_GL_NAME,
    BaseFormat,
    FormatType,
    InternalFormat,
    quantize,
)
from .pipeline import Binding, Pipeline
from .results import ResultKind, ResultType, ShaderResult
from .sampling import cube_edge_distance, cube_face, sample, texel_edge_distance
from .state import (
    CULL_MODES_BY_GL_NAME,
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
from .twin import TwinResult, run, run_pipeline

__all__ = [
    "OPERATION_TARGETS", "PREVIOUS_INPUT_OPS", "UNIT_RESTRICTIONS", "ResultKind",
    "ResultType", "ShaderResult", "StageReport", "TwinResult", "check", "cube_face",
    "gl_errors", "restriction_error", "run", "run_pipeline", "sample",
    "cube_edge_distance", "quantize", "texel_edge_distance", "CULL_MODES_BY_GL_NAME",
    "CUBE_FACES", "DOT_PRODUCT_MAPPINGS", "EXTERNAL_FORMATS", "FORMATS_BY_ENUM",
    "FORMATS_BY_GL_NAME", "NUM_UNITS", "OPERATIONS", "OPERATIONS_BY_ENUM",
    "OPERATIONS_BY_GL_NAME", "PARAMETERS", "PARAMETER_ALIASES", "PREVIOUS_INPUTS",
    "BaseFormat", "Binding", "CullMode", "Filter", "FormatType", "InternalFormat",
    "Operation", "Pipeline", "StageState", "Target", "Texture", "TextureShaderState",
    "Wrap", "initial_state", "stages", "texture_problem",
]
