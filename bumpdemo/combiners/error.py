"""The combiners' one error type, in a module of its own: the light modules a scene
needs (precision, profiles) raise it without importing the validation rules and the
records they check (:mod:`.validation` re-exports it, where it is documented)."""

from __future__ import annotations

from ..errors import BumpdemoError


class CombinerError(BumpdemoError):
    """A combiner configuration that the extension (or the hardware profile) rejects."""


class CSourceError(CombinerError):
    """C source that cannot be read as register-combiner calls (names the line)."""


class CArgumentError(CSourceError, ValueError):
    """A value given to the C reader or printer (constants, variables, aliases, state, a
    function name) that it cannot use."""
