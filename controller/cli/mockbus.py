"""``dynswim mockbus``: serve a robot's virtual servos on a pseudo-terminal.

The first line of stdout is the device path; any Dynamixel client (the official SDK, the
Dynamixel Wizard, ``dynswim bus ...``, ``dynswim swim --backend dynamixel --port ...``) can
open it. The servos move with the twin's physics, or ideally (``--plant ideal``).
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from controller.app.mockbus import MockBusRequest, serve
from controller.cli.common import BUS_ROBOT, add_config_options
from controller.cli.faults import add_fault_options, fault_options


def add_parser(verbs: Any) -> None:
    """Register ``mockbus``."""
    p = verbs.add_parser("mockbus", help="serve virtual servos of a robot on a pty")
    add_config_options(p, BUS_ROBOT)
    p.add_argument(
        "--plant",
        choices=["twin", "ideal"],
        default="twin",
        help="what moves the shafts: the twin's physics or an ideal first-order lag",
    )
    p.add_argument(
        "--seconds", type=float, default=None, help="stop after S s (default: on signal)"
    )
    p.add_argument("--baud", type=int, default=None,
                   help="the servos' baud rate (default: the config's bus.baudrate)")  # fmt: skip
    p.add_argument("--mount-error", action="append", default=[], metavar="JOINT=DEG",
                   help="this hinge's horn sits DEG (joint angle) off the config's zero: it "
                   "reads DEG at the zero pose (repeatable; bus calibrate finds it)")  # fmt: skip
    p.add_argument("--only", default=None, metavar="JOINT[,JOINT...]",
                   help="serve only these hinges' servos (needs --plant ideal)")  # fmt: skip
    p.add_argument("--factory-new", action="store_true",
                   help="the servo is as shipped: id 1 at 57600 bps (with --only, one "
                   "hinge; what bus setup sets up)")  # fmt: skip
    add_fault_options(p)
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Serve until SIGINT/SIGTERM (or ``--seconds``); print bus counters as JSON at the end."""
    request = MockBusRequest(
        robot=str(args.robot), overrides=tuple(args.overrides), plant=args.plant,
        trusted_flow_modules=tuple(args.trust_flow_module),
        seconds=args.seconds, baud=args.baud, mount_error=tuple(args.mount_error),
        only=args.only, factory_new=args.factory_new, faults=fault_options(args),
    )  # fmt: skip

    def device(path: str) -> None:
        sys.stdout.write(path + "\n")
        sys.stdout.flush()

    counters = serve(request, device)
    try:
        sys.stdout.write(json.dumps(counters) + "\n")
        sys.stdout.flush()
    except BrokenPipeError:
        pass  # whoever started us stopped listening
    return 0
