"""``dynswim compare RUN_A RUN_B``: two runs of one robot side by side (a mock-bus or tank
run against its twin), compared by :mod:`controller.experiments.compare`: a PNG, a table,
and with ``--json`` one JSON object of the figures."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any


def add_parser(verbs: Any) -> None:
    """Register ``compare``."""
    p = verbs.add_parser("compare", help="compare two runs of one robot")
    p.add_argument("run_a", type=Path, metavar="RUN_A", help="a run directory")
    p.add_argument("run_b", type=Path, metavar="RUN_B", help="another run of the same robot")
    p.add_argument("--out", type=Path, default=None, help="where to write the PNG "
                   "(default RUN_A/plots)")  # fmt: skip
    p.add_argument("--json", action="store_true", help="print only the JSON figures")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Read both runs, compute the figures, write the PNG, print."""
    from controller.experiments.compare import compare, compare_lines

    figures = compare(args.run_a, args.run_b, args.out)
    if args.json:
        sys.stdout.write(json.dumps(figures, allow_nan=False) + "\n")
    else:
        for line in compare_lines(figures):
            print(line)
    return 0
