"""The combiners' one error type, in a module of its own: the light modules a scene
needs (precision, profiles) raise it without importing the validation rules and the
records they check (:mod:`.validation` re-exports it, where it is documented)."""

from __future__ import annotations

from ..errors import BumpdemoError


class CombinerError(BumpdemoError):
    """A combiner configuration that the extension (or the hardware profile) rejects."""
