"""``dynswim sweep``: one twin run per value of config keys, in parallel, with a table, CSV,
JSON and a plot of the results (the engine is :mod:`controller.experiments.sweep`)."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from controller import extras
from controller.app.session import check_out_dir
from controller.cli import swim
from controller.cli.bounds import check_workers
from controller.cli.parsing import Parser
from controller.errors import InputError
from controller.experiments.sweep import (
    Axis,
    linear,
    logarithmic,
    parse_axis,
    parse_values,
    sweep_object,
)
from controller.experiments.sweep.grid import check_size

EXIT_FAILED = 1
EXIT_INTERRUPTED = 130


def add_parser(verbs: Any) -> None:
    """Register ``sweep``; it takes every ``swim`` option besides its own."""
    p = verbs.add_parser(
        "sweep",
        parents=[_swim_options()],
        conflict_handler="resolve",  # --out and --json are the sweep's own here
        help="run the twin over values of config keys, in parallel",
        description="One twin run per value: KEY START STOP --points N [--scale log], "
        "KEY --values a,b,c, or a grid of repeated --sweep KEY=START:STOP:N[:log] / "
        "KEY=a,b,c (the positional form first, if both). Every swim option applies to "
        "every point.",
    )
    p.add_argument("spec", nargs="*", metavar="KEY [START STOP]",
                   help="config key by dotted path, and the bounds of its values")  # fmt: skip
    p.add_argument(
        "--points",
        type=int,
        default=None,
        help="values between START and STOP (no default: needed with START STOP)",
    )
    p.add_argument("--scale", choices=("lin", "log"), default=None, help="spacing (default lin)")
    p.add_argument("--values", default=None, metavar="A,B,C", help="the key's values, as YAML")
    p.add_argument("--sweep", dest="axes", action="append", default=[],
                   metavar="KEY=START:STOP:N[:log]|KEY=A,B,C",
                   help="one axis of a grid (repeatable; the first varies slowest)")  # fmt: skip
    p.add_argument("--workers", type=int, default=None, help="local processes (default: cores)")
    p.add_argument("--cluster", default=None, metavar="ADDRESS",
                   help="run on a Dask scheduler, e.g. tcp://host:8786")  # fmt: skip
    p.add_argument("--out", type=Path, default=None, help="sweep directory (runs/sweep-<time>)")
    p.add_argument("--json", action="store_true", help="print only the sweep's JSON object")
    p.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")
    p.set_defaults(run=run)


def _swim_options() -> argparse.ArgumentParser:
    """A parser holding every ``swim`` option, the parent of ``sweep``'s."""
    parent = Parser(add_help=False)
    swim.add_swim_options(parent)
    return parent


def grid_from_args(args: argparse.Namespace) -> list[Axis]:
    """The axes the positional form and ``--sweep`` ask for; InputError for a bad shape."""
    grid: list[Axis] = []
    spec: list[str] = args.spec
    if len(spec) not in (0, 1, 3):
        raise InputError("argument", "KEY", "give KEY START STOP --points N or KEY --values a,b,c")
    if spec:
        grid.append(_positional_axis(args, spec))
    else:
        for name, value in (("--points", args.points), ("--scale", args.scale),
                            ("--values", args.values)):  # fmt: skip
            if value is not None:
                raise InputError("argument", name, "goes with a positional KEY")
    grid += [parse_axis(s) for s in args.axes]
    if not grid:
        raise InputError("argument", "KEY", "nothing to sweep: give KEY and values or --sweep")
    check_size(grid)
    return grid


def _positional_axis(args: argparse.Namespace, spec: list[str]) -> Axis:
    key = spec[0]
    if len(spec) == 1:
        if args.values is None:
            raise InputError("argument", key, "give START STOP --points N or --values a,b,c")
        if args.points is not None or args.scale is not None:
            raise InputError("argument", "--values", "takes no --points or --scale")
        return Axis(key, parse_values(args.values, key))
    if args.values is not None:
        raise InputError("argument", "--values", "give either START STOP or --values")
    if args.points is None:
        raise InputError("argument", "--points", "START STOP need --points N")
    start, stop = (_float(s, name) for s, name in zip(spec[1:], ("START", "STOP"), strict=True))
    if args.scale == "log":
        return Axis(key, logarithmic(start, stop, args.points), "log")
    return Axis(key, linear(start, stop, args.points), "lin")


def _float(text: str, name: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise InputError("argument", name, f"{text!r} is not a number") from None


def run(args: argparse.Namespace) -> int:
    """Check the sweep, run it, write its files; 0 if every point is ok, 1 if any failed,
    130 on Ctrl-C (the files are written with the points not run marked failed)."""
    from controller.experiments.sweep.study import new_sweep_dir, sweep_to_files, table_lines

    grid = grid_from_args(args)
    check_workers(args.workers, args.cluster)
    extras.require("sweep", "sweep", ["matplotlib"] + ([] if args.no_progress else ["rich"]))
    if args.cluster is not None:
        extras.require("sweep", "--cluster", ("dask", "distributed"))
    out: Path = args.out if args.out is not None else new_sweep_dir()
    check_out_dir(out, must_be_new=True)  # a file, under a file, read-only, not empty
    base = swim.request_from_args(args).replace(out=None)  # --out is the sweep's own here
    done = sweep_to_files(base, grid, out, args.workers, args.cluster, not args.no_progress)
    if args.json:
        sys.stdout.write(json.dumps({**sweep_object(grid, done.results), "out": str(done.out)},
                                    default=str) + "\n")  # fmt: skip
    else:
        for line in table_lines(grid, done.results, done.out):
            print(line)
    if done.interrupted:
        return EXIT_INTERRUPTED
    return 0 if done.ok else EXIT_FAILED
