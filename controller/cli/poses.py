"""``dynswim poses record``: teach mode. Torque off, a person poses the robot by hand, each
Enter stores the joint angles as one state of a new pose file (the paper's hand-posed
skeleton, on the real robot): :mod:`controller.app.chores.teach`."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from controller.cli.common import BUS_ROBOT, add_config_options, config_from_args


def add_parser(verbs: Any) -> None:
    """Register ``poses record``."""
    from controller.cli.parsing import Parser

    p = verbs.add_parser("poses", help="pose files: record poses from the robot by hand")
    sub = p.add_subparsers(dest="poses_verb", required=True, parser_class=Parser)
    rec = sub.add_parser("record", help="teach mode: pose the robot by hand, Enter stores a state")
    add_config_options(rec, BUS_ROBOT)
    rec.add_argument("--port", default=None, help="serial port (default: the config's bus.port)")
    rec.add_argument("--out", type=Path, required=True, help="pose file to write")
    rec.add_argument("--duration", type=float, default=0.5, help="each state's duration (s)")
    rec.set_defaults(run=run_record)


def run_record(args: argparse.Namespace) -> int:
    """Record states until an empty line, ``q`` or end of input; write the pose file."""
    from controller.app.chores.teach import record

    config = config_from_args(args)
    return record(config, Path(args.robot), args.port, args.out, args.duration)
