"""Readers of period pixel-pipeline code: C calls (:func:`parse_c`, :func:`read_c`,
:func:`read_pipeline_c`), nvparse ``!!RC1.0`` / ``!!TS1.0`` scripts (:func:`parse_rc`,
:func:`parse_ts`) and several in order (:func:`read_setup`). The C front end (``c_*``)
knows no GL call; call tables (:mod:`.combiner_calls`, :mod:`.ts_calls`) plug into it.
Nothing on a frame's path imports this package; printing is the models' part.
"""

from __future__ import annotations

from ..combiners.error import CSourceError
from .combiner_calls import ParsedC, evaluate_expression, parse_c, read_c
from .combiner_state import GLState, initial_state
from .ps10_parser import is_ps, parse_ps
from .rc10_parser import parse_rc
from .rc10_scripts import embedded_scripts, is_rc
from .rc10_tokens import RCSourceError
from .setup_reader import SetupError, SetupRead, read_setup
from .ts10_parser import ParsedTS, is_ts, parse_ts
from .ts_calls import ParsedPipelineC, read_pipeline_c
from .ts_texenv import TSError, TSSourceError

__all__ = [
    "CSourceError", "GLState", "ParsedC", "ParsedPipelineC", "ParsedTS", "RCSourceError",
    "SetupError", "SetupRead", "TSError", "TSSourceError", "embedded_scripts",
    "evaluate_expression", "initial_state", "is_ps", "is_rc", "is_ts", "parse_c",
    "parse_ps", "parse_rc", "parse_ts", "read_c", "read_pipeline_c", "read_setup",
]
