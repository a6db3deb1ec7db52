"""``bumpdemo list``: the techniques, the shipped assets and every scene field.

Fields come from :data:`bumpdemo.scene.FIELDS` and who reads them from the technique
registry, so the list cannot go out of date; it must not need GL. It fits :data:`WIDTH`
columns (``--wide``: one field a line, in full); :func:`markdown_table` is the same
table for docs/scene.md.
"""

from __future__ import annotations

import argparse
import textwrap

from ..files.outputs import write_text
from ..maps.assets import asset_names
from ..scene import FIELDS, MAX_MAGNITUDE, Field
from ..techniques import readers, registry

#: The columns ``bumpdemo list`` fits without ``--wide``.
WIDTH = 100
#: What "read by" says for a field no technique lists among its switches.
EVERY = "scene"


def brief_range(f: Field) -> str:
    """The allowed values, short (the default listing): ranges without the ±1e30 bound
    every number has (``--wide`` and the error messages say it in full)."""
    if f.kind in ("choice", "switch", "integer"):
        return f.range_text()
    if f.kind == "image":
        return "folder or file" if f.folder else "name or file"
    low = None if f.low in (None, -MAX_MAGNITUDE) else f.low
    high = None if f.high in (None, MAX_MAGNITUDE) else f.high
    if low is None and high is None:
        text = "any"
    elif high is None:
        text = f"{'>' if f.low_open else '>='} {low:g}"
    elif low is None:
        text = f"{'<' if f.high_open else '<='} {high:g}"
    else:
        text = (f"{'(' if f.low_open else '['}{low:g}, {high:g}"
                f"{')' if f.high_open else ']'}")
    if f.kind == "vector":
        text = ("each " + text if text != "any" else text) + (", none 0" if f.nonzero else "")
    return text


def read_by(f: Field) -> str:
    """The techniques that read ``f`` as a switch, or :data:`EVERY` (a field of the
    scene: the torus, camera, light and surface, drawn by each technique that shows
    them)."""
    return ", ".join(readers(f.name)) or EVERY


def _default(f: Field) -> str:
    """The default as ``--set`` takes it, short (``-62,0,18`` for ``-62.0,0.0,18.0``)."""
    if f.kind in ("number", "vector"):
        values = f.default if f.kind == "vector" else (f.default,)
        return ",".join(f"{float(x):g}" for x in values)
    return str(f.format(f.default))


def _table(header: tuple[str, ...], rows: list[tuple[str, ...] | str], width: int | None
           ) -> list[str]:
    """Rows in aligned columns, indented two spaces (a plain string is a group heading);
    with ``width``, the last column wraps to fit it (continuation lines indented to
    that column)."""
    cells = [r for r in rows if not isinstance(r, str)]
    widths = [max(len(r[i]) for r in (*cells, header)) for i in range(len(header) - 1)]
    indent = 2 + sum(w + 2 for w in widths)
    out = []
    for row in (header, *rows):
        if isinstance(row, str):
            out.append(f"  {row}")
            continue
        head = "  " + "".join(c.ljust(w + 2) for c, w in zip(row[:-1], widths, strict=True))
        if width is None:
            out.append((head + row[-1]).rstrip())
            continue
        wrapped = textwrap.wrap(row[-1], max(20, width - indent)) or [""]
        out.append((head + wrapped[0]).rstrip())
        out += [" " * indent + more for more in wrapped[1:]]
    return out


def field_rows(wide: bool) -> tuple[tuple[str, ...], list[tuple[str, ...] | str]]:
    """(header, rows) of the scene-field table. ``wide``: every column, one row a field,
    in :data:`~bumpdemo.scene.FIELDS` order; else the short columns, grouped under a
    heading per set of readers (the scene first, then the switches)."""
    if wide:
        header = ("field", "type", "default", "allowed", "read by", "what")
        return header, [(f.name, f.type_name, str(f.format(f.default)), f.range_text(),
                         read_by(f), f.help) for f in FIELDS]
    groups: dict[str, list[Field]] = {}
    for f in FIELDS:
        groups.setdefault(read_by(f), []).append(f)
    rows: list[tuple[str, ...] | str] = []
    for who, members in sorted(groups.items(), key=lambda g: g[0] != EVERY):
        rows.append("- the scene: torus, camera, light, surface:" if who == EVERY
                    else f"- switches read by {who}:")
        rows += [(f.name, _default(f), brief_range(f), f.help) for f in members]
    return ("field", "default", "allowed", "what"), rows


def lines(wide: bool = False) -> list[str]:
    """The whole listing, as lines of text (at most :data:`WIDTH` columns unless
    ``wide``)."""
    out = ["techniques (shot --technique NAME, view --technique NAME):"]
    techniques = registry()
    width = max(map(len, techniques))
    out += [f"  {name:<{width}}  {info.summary}" for name, info in techniques.items()]
    out += ["", "shipped assets (--heightfield NAME, --texture NAME, --set heightfield=NAME):"]
    out += [f"  {name:<{width}}  height field {name}_height.png, colour texture "
            f"{name}_color.png" for name in asset_names()]
    out += ["", "scene fields (--set FIELD=VALUE, or FIELD = value in a --scene FILE.toml):"]
    header, rows = field_rows(wide)
    out += _table(header, rows, None if wide else WIDTH)
    if not wide:
        out += ["", "bumpdemo list --wide: one field a line, with its type and full range."]
    return out


def markdown_table() -> str:
    """The scene-field table in Markdown, for docs/scene.md (tests/test_docs.py checks
    the file holds exactly this)."""
    rows = ["| field | type | default | allowed | read by | what |",
            "|---|---|---|---|---|---|"]
    for f in FIELDS:
        cells = (f"`{f.name}`", f.type_name, f"`{f.format(f.default)}`", f.range_text(),
                 read_by(f), f.help)
        rows.append("| " + " | ".join(c.replace("|", "\\|") for c in cells) + " |")
    return "\n".join(rows)


def run(args: argparse.Namespace) -> int:
    # One writer: a closed pipe is a quiet exit, a full or closed stdout one line.
    write_text(markdown_table() if args.markdown else "\n".join(lines(wide=args.wide)))
    return 0


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    """Register ``list``."""
    p = subparsers.add_parser("list", help="list the techniques, shipped assets and scene "
                              "fields (default, allowed values, what, read by)",
                              description="List the techniques, the shipped assets and every "
                                          "scene field with its default, allowed values, "
                                          "description and the techniques that read it, "
                                          f"in {WIDTH} columns.")
    form = p.add_mutually_exclusive_group()
    form.add_argument("--wide", action="store_true",
                      help="every column in full (type, full ranges), one field a line")
    form.add_argument("--markdown", action="store_true",
                      help="the scene-field table in Markdown (as docs/scene.md holds it)")
