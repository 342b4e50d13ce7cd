"""``dynswim bus scan|check|setup|calibrate``: look at a Dynamixel bus and do the lab's chores.

``scan`` and ``check`` only read; ``setup`` writes a new servo's ID and Baud Rate (EEPROM,
torque off); ``calibrate`` reads the zero pose with torque off and writes the robot's
zero-offset file. None of them turns torque on. The chores themselves are in
:mod:`controller.app.chores`; the servos are imported only when a verb runs.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from controller.cli.common import BUS_ROBOT, add_config_options, config_from_args
from controller.errors import HardwareFault


def add_parser(verbs: Any) -> None:
    """Register ``bus scan``, ``bus check``, ``bus setup`` and ``bus calibrate``."""
    from controller.cli.parsing import Parser

    p = verbs.add_parser("bus", help="look at a Dynamixel bus, set up servos, measure zero offsets")
    sub = p.add_subparsers(dest="bus_verb", required=True, parser_class=Parser)
    scan = sub.add_parser("scan", help="find every servo on a port, across baud rates")
    scan.add_argument("--port", default=None, help="serial port, e.g. /dev/ttyUSB0 "
                      "(default: every U2D2/FTDI adapter plugged in)")  # fmt: skip
    scan.add_argument(
        "--baud",
        type=int,
        action="append",
        default=None,
        help="baud rate to try (repeatable; default: every rate an X-series servo takes, "
        "9600 bps to 4.5 Mbps)",
    )
    scan.add_argument("--json", action="store_true", help="print JSON")
    scan.set_defaults(run=run_scan)

    check = sub.add_parser("check", help="check a robot's servos against its config")
    add_config_options(check, BUS_ROBOT)
    check.add_argument("--port", default=None, help="serial port (default: the config's bus.port; "
                       "if that does not exist, the one U2D2/FTDI adapter plugged in)")  # fmt: skip
    check.add_argument("--json", action="store_true", help="print JSON")
    check.set_defaults(run=run_check)

    setup = sub.add_parser("setup", help="give the one servo connected its id and baud rate")
    setup.add_argument("--port", default=None, help="serial port (default: the one U2D2/FTDI "
                       "adapter plugged in)")  # fmt: skip
    setup.add_argument("--id", type=int, default=None, help="the id to give it (0-252)")
    setup.add_argument("--baud", type=int, default=None,
                       help="the baud rate to give it, any an X-series servo takes (default: "
                       "the robot's bus.baudrate with --robot, else the rate it has)")  # fmt: skip
    setup.add_argument("--robot", default=None, metavar="NAME|FILE",
                       help="take the id, rate and model from this robot's config")  # fmt: skip
    setup.add_argument("--set", dest="overrides", action="append", default=[],
                       metavar="KEY=VALUE", help="with --robot: override a config key by "
                       "dotted path, e.g. bus.baudrate=1000000 (repeatable)")  # fmt: skip
    setup.add_argument("--joint", default=None,
                       help="with --robot: the hinge whose servo this is (its id)")  # fmt: skip
    setup.add_argument("--json", action="store_true", help="print JSON")
    setup.set_defaults(run=run_setup)

    cal = sub.add_parser("calibrate", help="measure each joint's zero offset (torque stays off)")
    add_config_options(cal, BUS_ROBOT)
    cal.add_argument("--port", default=None, help="serial port (default: the config's bus.port; "
                     "if that does not exist, the one U2D2/FTDI adapter plugged in)")  # fmt: skip
    cal.add_argument("--out", type=Path, default=None, help="write the offsets here (default: "
                     "<robot>.zero.yaml beside the config; for a shipped robot in "
                     "~/.config/dynswim)")  # fmt: skip
    cal.add_argument(
        "--yes", action="store_true", help="do not wait for Enter: the robot is in its zero pose"
    )
    cal.add_argument("--json", action="store_true", help="print JSON")
    cal.set_defaults(run=run_calibrate)


def run_scan(args: argparse.Namespace) -> int:
    """Print every servo found on ``--port`` (or on every adapter found); exit 1 if none
    answered."""
    from controller.app.chores.scan import find_servos, scan_json, scan_lines

    try:
        ports, found = find_servos(args.port, args.baud)
    except HardwareFault as exc:
        sys.stderr.write(f"dynswim: bus scan: {exc}\n")
        return 1
    if args.json:
        sys.stdout.write(scan_json(found) + "\n")
    else:
        for line in scan_lines(ports, found):
            print(line)
    return 0 if found else 1


def run_check(args: argparse.Namespace) -> int:
    """Print one line per configured servo; exit 0 only if every servo is fine. Servos that
    do not answer at the config's rate are looked for at the others."""
    from controller.app.chores.check import check_json, check_lines, check_robot

    config = config_from_args(args)  # a dangling symlink for a zero file is refused here
    try:
        report, zero = check_robot(config, Path(args.robot), args.port)
    except HardwareFault as exc:
        sys.stderr.write(f"dynswim: bus check: {exc}\n")
        return 1
    if args.json:
        sys.stdout.write(json.dumps(check_json(report, zero)) + "\n")
    else:
        for line in check_lines(report, zero):
            print(line)
    return 0 if report.ok else 1


def run_setup(args: argparse.Namespace) -> int:
    """Give the one servo on the port its id and baud rate; exit 1 if it cannot (none or
    several answer, it does not take the change), 130 when stopped."""
    from controller.app.chores.setup import set_up, setup_target

    robot = None if args.robot is None else str(args.robot)
    target = setup_target(args.port, args.id, args.baud, robot, tuple(args.overrides), args.joint)
    return set_up(target, args.json)


def run_calibrate(args: argparse.Namespace) -> int:
    """Measure and write the robot's zero offsets (torque stays off); see
    :func:`controller.app.chores.calibrate.calibrate`."""
    from controller.app.chores.calibrate import calibrate

    config = config_from_args(args, zero=False)  # measured against the config alone
    return calibrate(config, Path(args.robot), args.port, args.out, tuple(args.overrides),
                     args.yes, args.json, tuple(args.trust_flow_module))  # fmt: skip
