"""The error budget's split of a technique's mean squared error (MSE) over its steps:
each step's Shapley value in the game where every step adds its measured pixel change.
The shares add up to the MSE and do not depend on the order the steps are listed in.

NumPy only. Why this split and not 2^k rendered subsets: docs/report/method.md.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .cases import Chain, Config


def additive_shapley(errors: Sequence[np.ndarray]) -> np.ndarray:
    """Each step's share of the final MSE from the error images after each step.

    ``errors[k]``: candidate − reference (float64, the counted channel values) with steps
    0..k switched on. With the step changes ``d_k = errors[k] − errors[k-1]`` the game
    ``v(S) = mean((Σ_{k∈S} d_k)²)`` is quadratic, and its Shapley value is
    ``φ_k = mean(d_k · E)`` with ``E = errors[-1]``: each step's own square plus half of
    every cross term it shares with another step. ``Σ φ_k = mean(E²)`` exactly.
    """
    if not errors:
        return np.zeros(0)
    final = np.asarray(errors[-1], np.float64).ravel()
    if final.size == 0:
        return np.zeros(len(errors))
    before = np.zeros_like(final)
    out = []
    for error in errors:
        now = np.asarray(error, np.float64).ravel()
        out.append(float((now - before) @ final) / final.size)
        before = now
    return np.asarray(out)


def mse(error: np.ndarray) -> float:
    """Mean of the squares of ``error`` (0 for no counted value)."""
    flat = np.asarray(error, np.float64).ravel()
    return float(flat @ flat) / flat.size if flat.size else 0.0


@dataclass(frozen=True)
class StepShare:
    """One budget step: what it switches on, the errors after it, and its shares.

    ``rmse``: after the step, the mean over the views of each view's RMSE (as the
    report's tables); ``mse``: the mean over the views of each view's MSE; ``in_order``:
    ``mse`` minus the step before's (what the chain's order gives it); ``share``: its
    order-free share of the chain's MSE (:func:`additive_shapley`, mean over views).
    """

    source: str
    config: Config
    rmse: float
    mse: float
    in_order: float
    share: float


@dataclass(frozen=True)
class ChainShares:
    """A budget chain's steps with their shares; they add up to :attr:`mse`."""

    chain: Chain
    steps: tuple[StepShare, ...]

    @property
    def mse(self) -> float:
        """The technique's MSE (mean over the views), the sum of the shares."""
        return self.steps[-1].mse if self.steps else 0.0

    def fraction(self, step: StepShare) -> float:
        """``step``'s share as a fraction (0.9: 90 %) of the chain's MSE."""
        return step.share / self.mse if self.mse > 0 else 0.0


def chain_shares(chain: Chain, views: Sequence[Sequence[np.ndarray]]) -> ChainShares:
    """``chain``'s shares from each view's error images (``views[v][k]``: after step k).
    Every view weighs alike, as in the report's means over the views."""
    k = len(chain.steps)
    if not views or any(len(errors) != k for errors in views):
        raise ValueError(f"need {k} error images per view for {chain.name!r}")
    mses = np.asarray([[mse(e) for e in errors] for errors in views])  # (views, steps)
    shares = np.asarray([additive_shapley(errors) for errors in views]).mean(axis=0)
    after = mses.mean(axis=0)
    rmse = np.sqrt(mses).mean(axis=0)
    in_order = np.diff(after, prepend=0.0)
    return ChainShares(chain, tuple(
        StepShare(step.source, step.config, float(rmse[i]), float(after[i]),
                  float(in_order[i]), float(shares[i]))
        for i, step in enumerate(chain.steps)))
