#!/usr/bin/env python3
"""normalmapgen HEIGHT OUT — the article's NVIDIA tool (``normalmapgen height.tga bump.tga``).

A stand-alone front end to ``bumpdemo normalmap`` with the same arguments, for a
checkout without installing bumpdemo::

    python tools/normalmapgen.py assets/bricks_height.png bricks_normal.png --scale 4
"""

from __future__ import annotations

import sys
from pathlib import Path

# Run from a checkout: the repository root holds the bumpdemo package.
sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from bumpdemo.cli.common import OneLineParser, guarded  # noqa: E402
from bumpdemo.cli.normalmap import DESCRIPTION, add_arguments, run  # noqa: E402

PROG = "normalmapgen"


def main(argv: list[str] | None = None) -> int:
    parser = OneLineParser(prog=PROG, description=DESCRIPTION)
    add_arguments(parser)
    parser.set_defaults(prog_name=PROG)
    args = parser.parse_args(argv)
    return guarded(lambda: run(args), PROG)


if __name__ == "__main__":
    sys.exit(main())
