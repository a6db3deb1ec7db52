"""Readers of period register-combiner code: C calls (:func:`parse_c`, :func:`read_c`) and
nvparse ``!!RC1.0`` scripts (:func:`parse_rc`). The C front end (``c_*`` modules) knows
no GL call; a call table (:mod:`.combiner_calls`) plugs the calls into it. Nothing on a
frame's path imports this package; printing C and RC1.0 is :mod:`bumpdemo.combiners`'.
"""

from __future__ import annotations

from ..combiners.error import CSourceError
from .combiner_calls import ParsedC, evaluate_expression, parse_c, read_c
from .combiner_state import GLState, initial_state
from .rc10_parser import parse_rc
from .rc10_scripts import embedded_scripts, is_rc
from .rc10_tokens import RCSourceError

__all__ = [
    "CSourceError", "GLState", "ParsedC", "RCSourceError", "embedded_scripts",
    "evaluate_expression", "initial_state", "is_rc", "parse_c", "parse_rc", "read_c",
]
