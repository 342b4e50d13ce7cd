"""``dynswim plot RUN_DIR``: PNGs of one run (joint tracking, COM path, speed, fluid force,
bus timing), drawn by :mod:`controller.experiments.plots`."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any


def add_parser(verbs: Any) -> None:
    """Register ``plot``."""
    p = verbs.add_parser("plot", help="write PNG plots of a run directory")
    p.add_argument("run_dir", type=Path, metavar="RUN_DIR", help="a run directory")
    p.add_argument("--out", type=Path, default=None, help="where to write (default RUN_DIR/plots)")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Read the run, write every plot its data allow, print each file written."""
    from controller.experiments.plots import plot_run

    for path in plot_run(args.run_dir, args.out):
        print(path)
    return 0
