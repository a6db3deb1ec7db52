"""The speed figures README, docs/speed.md and the findings quote, all from the
report's rows: each technique's frame time as a multiple of the ``textured`` floor
timed in the same rounds, beside its milliseconds. Built from the measured rows or
from report.csv alike, rounded the CSV's way first, so the texts cannot disagree.
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from ..errors import BumpdemoError
from ..scene import Scene
from .cases import (
    DOT3,
    DOT3_GEFORCE256,
    EMBM,
    EMBOSS,
    EMBOSS_MULTITEXTURE,
    LUT,
    PERPIXEL,
    REFERENCE,
    REFLECT,
    TEXTURED,
    VIEWS,
    Config,
)
from .measure import Measurement, Report

#: The rows quoted, by what they draw, with the words for them.
QUOTED: tuple[tuple[Config, str], ...] = (
    (DOT3, "dot3"), (PERPIXEL, "perpixel"), (EMBOSS, "three-pass emboss"),
    (EMBOSS_MULTITEXTURE, "multitexture emboss"), (DOT3_GEFORCE256, "dot3 GeForce 256"),
    (REFERENCE, "the ray-cast reference"), (REFLECT, "reflect"), (EMBM, "embm"),
    (LUT, "lut"))
BEGIN, END = "<!-- report:speed -->", "<!-- /report:speed -->"


def _csv_value(value: float) -> float:
    """``value`` as report.csv holds it (4 decimals), NaN kept."""
    return value if math.isnan(value) else float(f"{value:.4f}")


@dataclass(frozen=True)
class Speed:
    """One quoted row: mean ms over the views, × floor with its interval, settled views."""

    config: Config
    ms: float
    ratio: float
    ratio_low: float
    ratio_high: float
    frames: int
    settled: str  # "5/5" (views settled of views), "" where not recorded


@dataclass(frozen=True)
class Speeds:
    """The quoted rows of one run, and how they were timed."""

    rows: dict[tuple, Speed]
    indicative: bool
    renderer: str
    size: str
    load: str

    def __getitem__(self, config: Config) -> Speed:
        return self.rows[config.key]


def speeds_from_rows(summaries: Iterable[Measurement], indicative: bool, renderer: str,
                     size: str, load: str) -> Speeds:
    """The quoted rows from measured aggregate rows."""
    wanted = {c.key for c, _ in (*QUOTED, (TEXTURED, ""))}
    rows: dict[tuple, Speed] = {}
    for s in summaries:
        config = s.config
        if config.key not in wanted:
            continue
        t = s.timing
        nan = math.nan
        rows[config.key] = Speed(
            config, _csv_value(s.frame_ms),
            *(_csv_value(v) for v in ((t.ratio, t.ratio_low, t.ratio_high) if t else
                                      (nan, nan, nan))),
            t.frames if t else 0, f"{t.settled_cases}/{t.cases}" if t else "")
    return _with_ratios(rows, indicative, renderer, size, load)


def speeds_of(report: Report, summaries: Iterable[Measurement]) -> Speeds:
    """The quoted rows of a measured run."""
    m = report.machine
    load = f"{m['load_before']} → {m.get('load_after', '?')}" if m.get("load_before") else ""
    return speeds_from_rows(summaries, report.plan.indicative, m.get("gl_renderer", ""),
                            f"{report.plan.size[0]}×{report.plan.size[1]}", load)


def speed_sentence(report: Report, summaries: Iterable[Measurement]) -> str:
    """The findings' speed sentence of a measured run (:func:`sentence`)."""
    return sentence(speeds_of(report, summaries))


def _value(text: str) -> object:
    """A setting's value as the CSV spells it (``on``/``off``, numbers, names)."""
    if text in ("on", "off"):
        return text == "on"
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


def row_setup(technique: str, settings: str) -> tuple[str, Scene]:
    """What a CSV row drew (:meth:`~.cases.Config.setup` on the first view), from its
    ``settings`` column: rows are matched by setup, whatever their label or spelling."""
    mine: dict[str, object] = {}
    candidate: dict[str, object] = {}
    for item in filter(None, settings.split(";")):
        key, _, text = item.partition("=")
        if key.startswith("candidate."):
            candidate[key.removeprefix("candidate.")] = _value(text)
        else:
            mine[key] = _value(text)
    return Config(technique, "", "", mine, candidate).setup(VIEWS[0])


class _Setups(dict):
    """Quoted configurations by setup."""

    def get_row(self, technique: str, settings: str) -> Config | None:
        try:
            return self.get(row_setup(technique, settings))
        except (TypeError, ValueError, BumpdemoError):  # a setting this version lacks
            return None


def speeds_from_csv(text: str) -> Speeds:
    """The quoted rows from report.csv's text (its ``view = all`` rows, matched by what
    they drew, :func:`row_setup`; a CSV from before the ratio columns: ratios of the
    means)."""
    configs = _Setups({c.setup(VIEWS[0]): c for c, _ in (*QUOTED, (TEXTURED, ""))})
    rows: dict[tuple, Speed] = {}
    first: dict[str, str] = {}
    for r in csv.DictReader(io.StringIO(text)):
        first = first or r
        if r["view"] != "all" or (config := configs.get_row(r["technique"],
                                                            r["settings"])) is None:
            continue
        if config.key in rows:  # one setup, two rows (an older CSV timed them apart)
            continue
        rows[config.key] = Speed(config, *(_number(r, c) for c in (
            "frame_ms", "floor_ratio", "ratio_low", "ratio_high")),
                                 int(r.get("frames") or 0), "")
    settled = _settled_views(text, configs)
    rows = {k: Speed(s.config, s.ms, s.ratio, s.ratio_low, s.ratio_high, s.frames,
                     settled.get(k, "")) for k, s in rows.items()}
    load = f"{first.get('load_before', '')} → {first.get('load_after', '')}" \
        if first.get("load_before") else ""
    return _with_ratios(rows, first.get("times") == "indicative",
                        first.get("gl_renderer", ""),
                        f"{first.get('width', '?')}×{first.get('height', '?')}", load)


def _number(row: dict[str, str], column: str) -> float:
    value = row.get(column) or ""
    return float(value) if value else math.nan


def _settled_views(text: str, configs: _Setups) -> dict[tuple, str]:
    """"settled/views" per quoted row, from the per-view rows' ``settled`` column."""
    counts: dict[tuple, list[int]] = {}
    for r in csv.DictReader(io.StringIO(text)):
        if r["view"] == "all" or not r.get("settled"):
            continue
        config = configs.get_row(r["technique"], r["settings"])
        if config is None:
            continue
        got = counts.setdefault(config.key, [0, 0])
        got[0] += int(r["settled"])
        got[1] += 1
    return {k: f"{a}/{b}" for k, (a, b) in counts.items()}


def _with_ratios(rows: dict[tuple, Speed], indicative: bool, renderer: str, size: str,
                 load: str) -> Speeds:
    """Rows without a recorded ratio get the ratio of the means (no interval)."""
    floor = rows.get(TEXTURED.key)
    if floor is not None:
        rows = {k: s if not math.isnan(s.ratio) else
                Speed(s.config, s.ms, _csv_value(s.ms / floor.ms), math.nan, math.nan,
                      s.frames, s.settled) for k, s in rows.items()}
    return Speeds(rows, indicative, renderer, size, load)


# ---- the words ------------------------------------------------------------------------------
def _x(s: Speed, interval: bool = True) -> str:
    text = f"{s.ratio:.2f}×"
    if interval and not math.isnan(s.ratio_low):
        text += f" ({s.ratio_low:.2f}–{s.ratio_high:.2f})"
    return text


def sentence(speeds: Speeds) -> str:
    """The findings' and README's sentence: each quoted row × floor, with intervals."""
    floor = speeds[TEXTURED]
    parts = ", ".join(f"{words} {_x(speeds[c])}" for c, words in QUOTED
                      if c.key in speeds.rows)
    dot3, perpixel = speeds[DOT3], speeds[PERPIXEL]
    head = ("Indicative frame times (a quick run: a few frames a case, no intervals; "
            "compare speed with a full run)" if speeds.indicative else "Frame times")
    brackets = any(not math.isnan(s.ratio_low) for s in speeds.rows.values())
    return (f"{head}, as multiples of `textured` without bumps timed in the same rounds "
            f"(floor {floor.ms:.2f} ms at {speeds.size} on {speeds.renderer or 'this GL'}"
            + ("; 95 % intervals in brackets" if brackets else "") + f"): {parts}; dot3 costs "
            f"{dot3.ratio / perpixel.ratio:.2f}× perpixel.")


def speed_block(speeds: Speeds, source: str) -> str:
    """docs/speed.md's frame-time block: a table of the quoted rows from ``source``."""
    floor = speeds[TEXTURED]
    said = [f"{speeds.size}", speeds.renderer or "GL unknown"]
    if speeds.load:
        said.append(f"load average (1, 5, 15 min) {speeds.load}")
    lines = [
        f"Frame times from `{source}`, written by `bumpdemo report` ({', '.join(said)})"
        + (", **indicative only** (a quick run)" if speeds.indicative else "")
        + ". Each is the mean over the report's views of a case's median; × floor divides "
        "it by `textured` without bumps timed in the same rounds, with the 95 % interval "
        "the two medians' intervals allow; settled: views whose interval came within the "
        "report's bound.",
        "",
        "| technique | × floor | interval | ms/frame | settled |",
        "|---|---:|---:|---:|---:|",
        f"| **textured, no bumps** (the floor) | 1.00 | | {floor.ms:.2f} | {floor.settled} |",
    ]
    for config, words in QUOTED:
        s = speeds.rows.get(config.key)
        if s is None:
            continue
        interval = "" if math.isnan(s.ratio_low) else f"{s.ratio_low:.2f}–{s.ratio_high:.2f}"
        lines.append(f"| {words} (`{config.name}`) | {s.ratio:.2f} | {interval} | "
                     f"{s.ms:.2f} | {s.settled} |")
    dot3, perpixel = speeds[DOT3], speeds[PERPIXEL]
    emboss, multi = speeds[EMBOSS], speeds[EMBOSS_MULTITEXTURE]
    ref = speeds[REFERENCE]
    lines += ["", f"Between techniques: dot3 costs {dot3.ratio / perpixel.ratio:.2f}× perpixel "
              f"(the exact formula on the same mesh); the ray-cast reference "
              f"{ref.ratio / perpixel.ratio:.2f}× perpixel and {ref.ratio / dot3.ratio:.2f}× "
              f"dot3; multitexture emboss {multi.ratio / emboss.ratio:.2f}× three-pass."]
    return "\n".join(lines)


def with_block(text: str, block: str, begin: str = BEGIN, end: str = END) -> str:
    """``text`` with its one ``begin`` … ``end`` block replaced by ``block``; ValueError
    where it has no single such block."""
    if text.count(begin) != 1 or text.count(end) != 1 or text.index(begin) > text.index(end):
        raise ValueError(f"no single {begin} … {end} block")
    head, rest = text.split(begin, 1)
    _, tail = rest.split(end, 1)
    return f"{head}{begin}\n{block}\n{end}{tail}"


def block_of(text: str, begin: str = BEGIN, end: str = END) -> str | None:
    """The block between the markers of ``text``, or None without them."""
    if begin not in text or end not in text:
        return None
    return text.split(begin, 1)[1].split(end, 1)[0].strip("\n")


__all__: Sequence[str] = ("Speeds", "sentence", "speed_block", "speeds_from_csv",
                          "speeds_from_rows", "with_block", "block_of")
