"""``python -m bumpdemo`` — the same as the ``bumpdemo`` command."""

from .cli import run

run()
