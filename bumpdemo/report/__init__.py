"""``bumpdemo report``: how accurate and how fast each technique is, measured.

``run_report`` is the whole measurement without the command line, for tests and
notebooks; ``bumpdemo report`` (:mod:`bumpdemo.cli.report`) is its front end. How it
measures is in docs/report/method.md.
"""

from __future__ import annotations

from .cases import BUDGET, Chain, Config, Plan, Step, View, plan
from .measure import Measurement, Report, run_report

__all__ = ["BUDGET", "Chain", "Config", "Measurement", "Plan", "Report", "Step", "View",
           "plan", "run_report"]
