"""``dynswim mockbus``: serve a robot's virtual servos on a pseudo-terminal.

The first line of stdout is the device path; any Dynamixel client (the official SDK, the
Dynamixel Wizard, ``dynswim bus ...``, ``dynswim swim --backend dynamixel --port ...``) can
open it. The servos move with the twin's physics, or ideally (``--plant ideal``).
"""

from __future__ import annotations

import argparse
import json
import signal
import sys
import threading
from types import FrameType
from typing import Any

from controller.app.priority import raise_priority
from controller.cli.common import BUS_ROBOT, add_config_options, config_from_args, require_bus
from controller.cli.faults import add_fault_options, faults_from_args, servo_ids
from controller.errors import InputError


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


def servo_options(args: argparse.Namespace, config: Any) -> dict[str, Any]:
    """``virtual_servos`` keywords from ``--baud``, ``--mount-error``, ``--only`` and
    ``--factory-new``; InputError naming the option."""
    from firmware_bridge.control_table import BAUD_RATES

    hinges = config.robot.hinge_names
    if args.baud is not None and args.baud not in BAUD_RATES.values():
        rates = ", ".join(map(str, sorted(BAUD_RATES.values())))
        raise InputError(
            "argument", "--baud", f"{args.baud} is not a Dynamixel baud rate ({rates})"
        )
    mount: dict[str, float] = {}
    for item in args.mount_error:
        name, eq, value = item.partition("=")
        if not eq or name not in hinges:
            raise InputError("argument", "--mount-error", f"{item!r}: give JOINT=DEG with a hinge "
                             f"of {config.robot.name} ({', '.join(hinges)})")  # fmt: skip
        if name in mount:
            raise InputError("argument", "--mount-error", f"{item!r}: {name} given twice")
        try:
            deg = float(value)
        except ValueError:
            raise InputError("argument", "--mount-error", f"{item!r}: DEG {value!r} is not a "
                             "number") from None  # fmt: skip
        if not abs(deg) <= 180:
            raise InputError("argument", "--mount-error", f"{item!r}: DEG must be within ±180")
        mount[name] = deg
    joints = None
    if args.only is not None:
        joints = [j.strip() for j in args.only.split(",") if j.strip()]
        unknown = [j for j in joints if j not in hinges]
        if unknown or not joints:
            bad = unknown[0] if unknown else ""
            raise InputError("argument", "--only", f"{args.only!r}: no hinge named {bad!r} in "
                             f"{config.robot.name}")  # fmt: skip
        twice = sorted({j for j in joints if joints.count(j) > 1})
        if twice:
            raise InputError("argument", "--only", f"{args.only!r}: {twice[0]} given twice")
        if args.plant != "ideal":
            raise InputError("argument", "--only", "needs --plant ideal (the twin moves the "
                             "whole robot)")  # fmt: skip
    if args.factory_new and (joints is None or len(joints) != 1):
        raise InputError("argument", "--factory-new", "serves one servo (factory-new servos "
                         "all have id 1): give --only JOINT")  # fmt: skip
    if args.factory_new and args.baud is not None:
        raise InputError("argument", "--baud", "a factory-new servo is at 57600 bps: give "
                         "--factory-new or --baud, not both")  # fmt: skip
    return {"baudrate": args.baud, "mount_deg": mount, "joints": joints,
            "factory_new": args.factory_new}  # fmt: skip


def run(args: argparse.Namespace) -> int:
    """Serve until SIGINT/SIGTERM (or ``--seconds``); print bus counters as JSON at the end."""
    from firmware_bridge.sim.transports import PtyServer
    from firmware_bridge.sim.virtual_bus import FirstOrderPlant, VirtualBus
    from firmware_bridge.sim.virtual_robot import virtual_servos

    # the servos as mounted: a zero-offset file describes them, it does not move them
    config = config_from_args(args, zero=False)
    require_bus(config, str(args.robot))
    faults = faults_from_args(args, servo_ids(config))
    if args.seconds is not None and not 0 < args.seconds < 1e9:  # inf/NaN overflow a wait
        raise InputError("argument", "--seconds", "must be a positive number")
    options = servo_options(args, config)
    raise_priority()  # the servos it stands in for are never late: ahead of other programs
    if args.plant == "twin":
        from controller.app.hil import MockBus  # the twin: MuJoCo, only when it is asked for

        mock = MockBus(config, str(args.robot), faults, options["baudrate"], options["mount_deg"])
        mock.start()
        server, stop_fn = mock.server, mock.stop
    else:
        bus = VirtualBus(virtual_servos(config, **options), faults)
        server = PtyServer(bus, FirstOrderPlant()).start()
        stop_fn = server.stop
    done = threading.Event()

    def _stop(signum: int, frame: FrameType | None) -> None:
        done.set()

    signal.signal(signal.SIGTERM, _stop)
    signal.signal(signal.SIGINT, _stop)
    sys.stdout.write(server.device + "\n")
    sys.stdout.flush()
    done.wait(args.seconds)
    stop_fn()
    stats = server.bus.stats
    counters = {"packets": stats.packets, "replies": stats.replies, "crc_errors": stats.crc_errors,
                "dropped": stats.dropped, "corrupted": stats.corrupted}  # fmt: skip
    try:
        sys.stdout.write(json.dumps(counters) + "\n")
        sys.stdout.flush()
    except BrokenPipeError:
        pass  # whoever started us stopped listening
    return 0
