"""The error budget's outputs: its finding, its section of report.md and its plot, all
from the chains' shares (:mod:`.shares`), added to the report's files by
:func:`with_budget`. Nothing here renders (that is :func:`.stages.measure_budget`).
"""

from __future__ import annotations

from collections.abc import Sequence

from ..maps.cached import heightfield_of
from ..maps.integrate import round_trip_error
from .cases import BASE, DOT3_CHAIN, EMBOSS_CHAIN
from .plots import BUDGET_PLOT, PLOT_NAME, budget_png
from .shares import ChainShares

#: How the shares are taken, in the words of report.md (the finding says it shorter).
METHOD = (
    "Each chain starts at the exact picture (error 0) and switches on one more "
    "approximation per step; every step is rendered and compared with `reference` on "
    "every view. What is split is the mean squared error (MSE: per view the mean of the "
    "squared per-channel differences over the pixels any step or the reference covers, "
    "then the mean over the views), because squares add where RMSEs do not. **Share**: "
    "the step's Shapley value, its marginal MSE averaged over every order of the steps, "
    "in the game where each step adds the change in the picture it was measured to make: "
    "its own squared change plus half of every cross term it has with another step. "
    "The shares add up to the MSE exactly, and listing the steps in another order gives "
    "the same shares. The Shapley value over all 2^k rendered subsets of the steps is "
    "not to be had: the steps are nested (the register combiners do all of dot3's "
    "approximations at once; per-vertex lighting needs the mesh), so most subsets are "
    "no picture that any technique draws. **In order**: the MSE after the step minus "
    "the MSE before it, which depends on the order (a step listed later is charged its "
    "cross terms with every step before it), shown for comparison. `step:*` rows are "
    "the report's intermediate techniques (`bumpdemo/report/stages.py`).")


def percent(fraction: float) -> str:
    """A share in percent: whole ones from 10 %, one decimal below ("0.8%", "-0.3%")."""
    return f"{fraction:.0%}" if abs(fraction) >= 0.095 else f"{fraction:.1%}"


def integration_sentence() -> str:
    """What emboss adds with a normal map: the heights integrated from it (a step no
    chain here draws, so a figure of its own, measured on the report's height field)."""
    rms, worst = round_trip_error(heightfield_of(BASE.heightfield), BASE.bump_scale)
    return ("With a normal map (`--normalmap`), emboss integrates its heights from the "
            "normals (least squares, Frankot–Chellappa; `bumpdemo/maps/integrate.py`): on "
            f"this report's height field, through its 8-bit normal map, they differ from the "
            f"field by RMS {rms:.2%}, at most {worst:.2%} of its range, up to a constant "
            "(docs/normal-maps.md).")


def budget_finding(budgets: Sequence[ChainShares]) -> str | None:
    """The error budgets of dot3 on the GeForce3 and of emboss: each step's share of the
    MSE (None: the report has neither chain)."""
    parts = []
    for chain in (DOT3_CHAIN, EMBOSS_CHAIN):
        found = next((b for b in budgets if b.chain.name == chain.name), None)
        if found is None:
            continue
        shares = ", ".join(f"{st.source} {percent(found.fraction(st))}"
                           for st in found.steps)
        parts.append(f"{chain.name} (MSE {found.mse:.2f}, RMSE "
                     f"{found.steps[-1].rmse:.2f}): {shares}")
    if not parts:
        return None
    return ("Error budget, each approximation's share of the mean squared error (its "
            "Shapley value over the steps: the shares add up to the MSE and do not depend "
            "on the order the steps are listed in): " + "; ".join(parts) + ".")


#: The texture-shader techniques' chains, with the exact counterpart each is measured
#: against (a mode of ``reference``).
PERIOD_CHAINS = (("reflect", "the mirror"), ("embm", "the exact offset lookup"),
                 ("lut Blinn", "the exact BRDF"), ("lut Cook-Torrance", "the exact BRDF"))


def period_budget_finding(budgets: Sequence[ChainShares]) -> str | None:
    """The texture-shader techniques' budgets, each against its own exact counterpart:
    its error and the two largest shares (None: the report has none of their chains)."""
    parts = []
    for name, against in PERIOD_CHAINS:
        found = next((b for b in budgets if b.chain.name == name), None)
        if found is None:
            continue
        top = sorted(found.steps, key=found.fraction, reverse=True)[:2]
        shares = " and ".join(f"{st.source} {percent(found.fraction(st))}" for st in top)
        parts.append(f"{name} against {against} RMSE {found.steps[-1].rmse:.2f}, most of "
                     f"it {shares}")
    if not parts:
        return None
    return ("The GeForce3's texture-shader techniques, each against its exact counterpart "
            "(shares of the MSE as above): " + "; ".join(parts) + ".")


def budget_markdown(budgets: Sequence[ChainShares], plot: bool) -> list[str]:
    """The error budget section: one table per chain (nothing without a chain)."""
    if not budgets:
        return []
    lines = ["## Error budget", "", METHOD, ""]
    if plot:
        lines += [f"![error budget]({BUDGET_PLOT})", ""]
    for found in budgets:
        lines += [f"### {found.chain.name}", "",
                  f"MSE {found.mse:.2f} (8-bit levels²), the sum of the shares.", "",
                  "| step | approximation switched on | measured as | RMSE after | MSE after "
                  "| in order | share | share % |", "|---:|---|---|---:|---:|---:|---:|---:|"]
        for k, st in enumerate(found.steps, start=1):
            lines.append(f"| {k} | {st.source} | `{st.config.name}` | {st.rmse:.2f} | "
                         f"{st.mse:.2f} | {st.in_order:+.2f} | {st.share:+.2f} | "
                         f"{percent(found.fraction(st))} |")
        lines.append("")
        if found.chain.name == EMBOSS_CHAIN.name:
            lines += [integration_sentence(), ""]
    return lines


#: The report.md sections the budget's goes before, the first one present.
BEFORE = ("## Tessellation sweep", "## RMSE per view")


def with_budget(files: dict[str, bytes], sentences: Sequence[str],
                budgets: Sequence[ChainShares], title: str
                ) -> tuple[dict[str, bytes], tuple[str, ...]]:
    """The report's files and findings with the budget: its plot (where the report has
    its other plots, i.e. matplotlib), its section in ``report.md`` and its finding
    appended to ``sentences`` (report.md's numbered list and findings.md are the
    caller's to rewrite, :func:`.heatmaps.with_where`)."""
    out = dict(files)
    sentence = budget_finding(budgets)
    png = budget_png(budgets, title) if budgets and PLOT_NAME in out else None
    if png is not None:
        out[BUDGET_PLOT] = png
    section = "\n".join(budget_markdown(budgets, plot=png is not None))
    if section and "report.md" in out:
        text = out["report.md"].decode()
        marker = next((m for m in BEFORE if m in text), None)
        text = (text.replace(marker, section + "\n" + marker, 1) if marker
                else text + "\n" + section)
        out["report.md"] = text.encode()
    extra = tuple(t for t in (sentence, period_budget_finding(budgets)) if t)
    return out, (*sentences, *extra)
