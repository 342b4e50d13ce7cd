"""``dynswim figure NAME``: one of the paper's figures (or our extensions), as sweeps."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from controller import extras
from controller.app.request import SwimRequest
from controller.app.session import check_out_dir
from controller.cli.bounds import check_workers
from controller.errors import InputError
from controller.experiments import figures

FPS = 30.0  # --frames counts frames at swim's default rate


def add_parser(verbs: Any) -> None:
    """Register ``figure``."""
    p = verbs.add_parser("figure", help="reproduce a figure: fig7 (viscosity), fig8 (hand "
                         "size), rate (stroke rate, water), gains (kp/kd, water)")  # fmt: skip
    p.add_argument("name", choices=figures.NAMES)
    p.add_argument(
        "--points",
        type=int,
        default=None,
        help="points per curve (default: 14 for fig7, 6 for the others)",
    )
    p.add_argument(
        "--workers", type=int, default=None, help="local worker processes (default: cores)"
    )
    p.add_argument(
        "--cluster",
        default=None,
        metavar="ADDRESS",
        help="a Dask scheduler (default: none, local workers)",
    )
    p.add_argument("--out", type=Path, default=None, help="default runs/figure-NAME-<time>")
    p.add_argument("--frames", type=int, default=None, help="frames per run (default 200)")
    p.add_argument("--json", action="store_true", help="print only the figure's JSON")
    p.add_argument("--no-progress", action="store_true")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Run the figure's sweeps, write its PNG/CSV/JSON; 0 if every point ran ok."""
    if args.points is not None and not 2 <= args.points <= 200:
        raise InputError("argument", "--points", "must be between 2 and 200")
    check_workers(args.workers, args.cluster)
    base = SwimRequest(command_line=tuple(args.command_line))
    if args.frames is not None:
        if args.frames <= 0:
            raise InputError("argument", "--frames", "must be a positive integer")
        base = base.replace(seconds=args.frames / FPS)
    extras.require("sweep", "figure", ["matplotlib"] + ([] if args.no_progress else ["rich"]))
    if args.cluster is not None:
        extras.require("sweep", "--cluster", ("dask", "distributed"))
    fig = figures.build(args.name, args.points)
    out = figures.figure_dir(args.name, args.out)
    check_out_dir(out, must_be_new=True)  # a file, under a file, read-only, not empty
    obj = figures.make(fig, out, args.workers, args.cluster, not args.no_progress, base)
    if args.json:
        sys.stdout.write(json.dumps(obj) + "\n")
    else:
        for line in figures.figure_lines(fig, obj, out):
            print(line)
    failed = any(p["y"] is None for cv in obj["curves"] for p in cv["points"])
    return 1 if failed else 0
