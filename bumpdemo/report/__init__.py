"""``bumpdemo report``: how accurate and how fast each technique is, measured.

The article claims Dot3 with register combiners looks better than emboss, that the
normalisation cube map and signed mipmaps matter, and that a GeForce3 does in one
pass what a GeForce 256 needs three for. This package turns those claims into
numbers: it renders a fixed set of views (:mod:`.cases`) with every technique and a
sweep of settings, measures each picture's error against the exact ``reference``
and its frame time and GL memory (:mod:`.measure`), and writes a CSV, a Markdown
table, an error-vs-time plot and three sentences of findings (:mod:`.output`).

``run_report`` is the whole pipeline without the command line, for tests and
notebooks; ``bumpdemo report`` (:mod:`bumpdemo.cli.report`) is its front end.
"""

from __future__ import annotations

from .cases import Config, Plan, View, plan
from .measure import Report, Result, run_report

__all__ = ["Config", "Plan", "Report", "Result", "View", "plan", "run_report"]
