"""The error budget's shares of the mean squared error (:mod:`bumpdemo.report.shares`,
:mod:`bumpdemo.report.budget`, :func:`bumpdemo.report.stages.measure_budget`).

The closed form is checked against the Shapley value computed the long way (every
subset of the steps, factorial weights) on synthetic step changes; the shares add up to
the MSE and do not move when the steps are listed in another order, while the in-order
differences do; the rendered budget against RMSEs of the same frames taken with
:func:`bumpdemo.compare.rmse`.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from bumpdemo.compare import rmse
from bumpdemo.report.budget import (
    PERIOD_CHAINS,
    budget_finding,
    budget_markdown,
    percent,
    period_budget_finding,
    with_budget,
)
from bumpdemo.report.cases import BUDGET, DOT3_CHAIN, EMBOSS_CHAIN, Plan, View
from bumpdemo.report.shares import additive_shapley, chain_shares


def _shapley_oracle(value, n: int) -> list[float]:
    """The Shapley value the long way: φ_i = Σ_S |S|!(n−|S|−1)!/n! (v(S∪{i}) − v(S))."""
    out = []
    for i in range(n):
        others = [j for j in range(n) if j != i]
        total = 0.0
        for size in range(n):
            weight = math.factorial(size) * math.factorial(n - size - 1) / math.factorial(n)
            for subset in itertools.combinations(others, size):
                total += weight * (value(frozenset(subset) | {i}) - value(frozenset(subset)))
        out.append(total)
    return out


def _deltas(seed: int, k: int = 5, n: int = 300) -> list[np.ndarray]:
    """``k`` synthetic step changes of ``n`` channel values: of different sizes, some
    correlated with one another (cross terms of both signs)."""
    rng = np.random.default_rng(seed)
    base = rng.normal(size=n)
    return [rng.normal(scale=1 + k_, size=n) + (-1) ** k_ * 0.7 * base for k_ in range(k)]


def _cumulative(deltas: list[np.ndarray]) -> list[np.ndarray]:
    return list(itertools.accumulate(deltas))


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_closed_form_is_the_shapley_value_and_adds_up_to_the_mse(seed):
    deltas = _deltas(seed)

    def value(subset: frozenset) -> float:  # the MSE with the steps of ``subset`` on
        total = sum((deltas[j] for j in subset), np.zeros_like(deltas[0]))
        return float(np.mean(total ** 2))

    shares = additive_shapley(_cumulative(deltas))
    assert shares == pytest.approx(_shapley_oracle(value, len(deltas)), rel=1e-9, abs=1e-12)
    assert shares.sum() == pytest.approx(value(frozenset(range(len(deltas)))), rel=1e-12)


@pytest.mark.parametrize("seed", [3, 4])
def test_shares_do_not_depend_on_the_order_of_the_steps_but_in_order_ones_do(seed):
    deltas = _deltas(seed)
    names = [f"step {k}" for k in range(len(deltas))]
    first = dict(zip(names, additive_shapley(_cumulative(deltas)), strict=True))

    def in_order(ds: list[np.ndarray]) -> list[float]:
        mses = [float(np.mean(e ** 2)) for e in _cumulative(ds)]
        return list(np.diff(mses, prepend=0.0))

    plain = dict(zip(names, in_order(deltas), strict=True))
    moved = 0
    for order in itertools.islice(itertools.permutations(range(len(deltas))), 1, None, 7):
        ds = [deltas[i] for i in order]
        shares = dict(zip([names[i] for i in order], additive_shapley(_cumulative(ds)),
                          strict=True))
        assert shares == pytest.approx(first, rel=1e-9)
        other = dict(zip([names[i] for i in order], in_order(ds), strict=True))
        assert sum(other.values()) == pytest.approx(sum(plain.values()))  # both add up
        moved += other != pytest.approx(plain, rel=1e-3)
    assert moved > 0  # … but the in-order split moves with the order


def test_chain_shares_weigh_every_view_alike():
    chain = DOT3_CHAIN
    k = len(chain.steps)
    views = [_cumulative(_deltas(5, k, 200)), _cumulative(_deltas(6, k, 50))]
    found = chain_shares(chain, views)
    mses = [float(np.mean(e[-1] ** 2)) for e in views]
    assert found.mse == pytest.approx(np.mean(mses))
    assert sum(st.share for st in found.steps) == pytest.approx(found.mse)
    assert sum(st.in_order for st in found.steps) == pytest.approx(found.mse)
    assert sum(found.fraction(st) for st in found.steps) == pytest.approx(1.0)
    expected = np.mean([additive_shapley(e) for e in views], axis=0)
    assert [st.share for st in found.steps] == pytest.approx(list(expected))
    assert found.steps[-1].rmse == pytest.approx(np.mean(np.sqrt(mses)))
    with pytest.raises(ValueError, match="error images per view"):
        chain_shares(chain, [views[0][:-1]])


def _synthetic_budgets():
    out = []
    for n, chain in enumerate(BUDGET):
        k = len(chain.steps)
        out.append(chain_shares(chain, [_cumulative(_deltas(10 + n, k, 120))]))
    return tuple(out)


def test_the_finding_and_the_section_give_the_shares():
    budgets = _synthetic_budgets()
    sentence = budget_finding(budgets)
    assert sentence is not None and "Shapley" in sentence
    dot3 = budgets[0]
    assert dot3.chain.name == DOT3_CHAIN.name
    assert f"dot3 GeForce3 (MSE {dot3.mse:.2f}" in sentence
    assert f"mesh faceting {percent(dot3.fraction(dot3.steps[0]))}" in sentence
    assert EMBOSS_CHAIN.name + " (MSE" in sentence
    md = "\n".join(budget_markdown(budgets, plot=False))
    assert md.count("| share % |") == len(BUDGET) and "error_budget.png" not in md
    assert "order" in md and "2^k" in md  # the method and why not the rendered subsets
    assert budget_finding(()) is None and budget_markdown((), plot=True) == []
    period = period_budget_finding(budgets)
    for name, against in PERIOD_CHAINS:
        found = next(b for b in budgets if b.chain.name == name)
        top = max(found.steps, key=found.fraction)
        assert f"{name} against {against} RMSE {found.steps[-1].rmse:.2f}, most of it " \
            f"{top.source} {percent(found.fraction(top))}" in period
    assert period_budget_finding(()) is None
    assert percent(0.884) == "88%" and percent(0.0081) == "0.8%"
    assert percent(-0.003) == "-0.3%"


def test_with_budget_puts_the_section_before_the_sweep_and_appends_the_finding():
    budgets = _synthetic_budgets()
    md = "# r\n\n## Findings\n\n1. one.\n\n## Tessellation sweep\n\nx\n"
    files, sentences = with_budget({"report.md": md.encode()}, ["one."], budgets, "t")
    text = files["report.md"].decode()
    assert text.index("## Error budget") < text.index("## Tessellation sweep")
    assert sentences[0] == "one." and sentences[1] == budget_finding(budgets)
    assert sentences[2] == period_budget_finding(budgets)
    assert "error_budget.png" not in files  # no plots in this report: none for the budget
    same, again = with_budget({"report.md": md.encode()}, ["one."], (), "t")
    assert same["report.md"] == md.encode() and again == ("one.",)


def test_rendered_budget_adds_up_and_matches_the_frames_rmse(renderer):
    """Two chains on one small view: the shares add up to the chain's MSE, and the RMSE
    after the last step is the technique's, taken with compare.rmse on the same frames."""
    from bumpdemo.report.stages import measure_budget

    view = View("front", "f")
    plan = Plan((view,), (), (48, 48), 1)
    budgets = measure_budget(plan, renderer, (DOT3_CHAIN, EMBOSS_CHAIN))
    for found in budgets:
        assert sum(st.share for st in found.steps) == pytest.approx(found.mse, rel=1e-9)
        last = found.chain.steps[-1].config
        ref = renderer.render(last.reference_scene(view), "reference", plan.size)
        covered = renderer.target.read_coverage()
        cand = renderer.render(last.candidate_scene(view), last.technique, plan.size)
        covered = covered | renderer.target.read_coverage()
        assert found.steps[-1].rmse == pytest.approx(rmse(ref, cand, covered), rel=1e-6)
        assert found.mse == pytest.approx(rmse(ref, cand, covered) ** 2, rel=1e-6)
        assert found.steps[0].share > 0
