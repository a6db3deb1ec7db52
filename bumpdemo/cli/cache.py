"""``bumpdemo cache``: where the disk cache of slow maps is, what it holds; ``clear``.

The cache itself is silent; ``bumpdemo cache info`` is where a problem with it shows.
"""

from __future__ import annotations

import argparse

from ..files.cache import clear, info
from ..files.outputs import write_text


def run_info(args: argparse.Namespace) -> int:
    """Print the folder, the number and size of entries, the cap and the state."""
    state = info()
    write_text(f"folder:  {state.folder if state.folder is not None else '(none)'}")
    write_text(f"entries: {state.entries} ({state.size / 2**20:.1f} MB of at most "
               f"{state.limit / 2**20:.0f} MB)")
    write_text(f"state:   {state.state}")
    return 0


def run_clear(args: argparse.Namespace) -> int:
    """Remove every entry; print how many."""
    folder, removed = clear()
    write_text(f"removed {removed} cache entr{'y' if removed == 1 else 'ies'}"
               + (f" from {folder}" if folder is not None else ""), required=False)
    return 0


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    """Register ``cache`` with its two actions."""
    cache = subparsers.add_parser(
        "cache", help="show or clear the cache of built maps",
        description="The disk cache of maps that take at least 100 ms to build (large "
                    "normal-map mip chains, cube maps, emboss chains, decoded images), "
                    "reused by later runs; BUMPDEMO_CACHE=off or --no-cache turns it off.")
    actions = cache.add_subparsers(dest="action", metavar="ACTION", required=True,
                                   parser_class=type(cache))
    actions.add_parser("info", help="where the cache is, its size and state")
    actions.add_parser("clear", help="remove every cache entry")


def run(args: argparse.Namespace) -> int:
    """``bumpdemo cache ACTION``: the action's function."""
    return {"info": run_info, "clear": run_clear}[args.action](args)
