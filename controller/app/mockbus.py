"""The ``mockbus`` service: a robot's virtual servos on a pseudo-terminal, moved by the
twin's physics or by an ideal first-order lag, until a signal or a time limit.

Part of the mock backend's composition (with :mod:`controller.app.hil` and
:mod:`controller.app.faults`): the production modules allowed to import
``firmware_bridge.sim``."""

from __future__ import annotations

import signal
import threading
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from types import FrameType
from typing import Any

from controller.app.backends import require_bus
from controller.app.faults import faults_from_options, servo_ids
from controller.app.inputs import load_inputs
from controller.app.priority import raise_priority
from controller.app.request import REQUEST, FaultOptions
from controller.config.schema import Config
from controller.errors import InputError

PLANTS = ("twin", "ideal")


@dataclass(frozen=True)
class MockBusRequest:
    """What to serve: the robot (name or file) with ``overrides``, the ``plant`` that moves
    the shafts, how long (s; None: until a signal), the servos' ``baud`` rate (None: the
    config's), mount errors ``JOINT=DEG``, ``only`` these hinges (comma-separated), a
    ``factory_new`` servo, and the faults to inject; ``trusted_flow_modules`` as a swim's
    (the twin plant's flow function)."""

    robot: str | Path = "tankbot"
    overrides: tuple[str, ...] = ()
    trusted_flow_modules: tuple[str, ...] = ()
    plant: str = "twin"
    seconds: float | None = None
    baud: int | None = None
    mount_error: tuple[str, ...] = ()
    only: str | None = None
    factory_new: bool = False
    faults: FaultOptions = field(default_factory=FaultOptions)


def servo_options(req: MockBusRequest, config: Config) -> dict[str, Any]:
    """``virtual_servos`` keywords from ``baud``, ``mount_error``, ``only`` and
    ``factory_new``; InputError naming the field."""
    from firmware_bridge.control_table import BAUD_RATES

    hinges = config.robot.hinge_names
    if req.baud is not None and req.baud not in BAUD_RATES.values():
        rates = ", ".join(map(str, sorted(BAUD_RATES.values())))
        raise InputError(REQUEST, "baud", f"{req.baud} is not a Dynamixel baud rate ({rates})")
    mount: dict[str, float] = {}
    for item in req.mount_error:
        name, eq, value = item.partition("=")
        if not eq or name not in hinges:
            raise InputError(REQUEST, "mount_error", f"{item!r}: give JOINT=DEG with a hinge "
                             f"of {config.robot.name} ({', '.join(hinges)})")  # fmt: skip
        if name in mount:
            raise InputError(REQUEST, "mount_error", f"{item!r}: {name} given twice")
        try:
            deg = float(value)
        except ValueError:
            raise InputError(REQUEST, "mount_error", f"{item!r}: DEG {value!r} is not a "
                             "number") from None  # fmt: skip
        if not abs(deg) <= 180:
            raise InputError(REQUEST, "mount_error", f"{item!r}: DEG must be within ±180")
        mount[name] = deg
    joints = None
    if req.only is not None:
        joints = [j.strip() for j in req.only.split(",") if j.strip()]
        unknown = [j for j in joints if j not in hinges]
        if unknown or not joints:
            bad = unknown[0] if unknown else ""
            raise InputError(REQUEST, "only", f"{req.only!r}: no hinge named {bad!r} in "
                             f"{config.robot.name}")  # fmt: skip
        twice = sorted({j for j in joints if joints.count(j) > 1})
        if twice:
            raise InputError(REQUEST, "only", f"{req.only!r}: {twice[0]} given twice")
        if req.plant != "ideal":
            raise InputError(REQUEST, "only", "needs `plant` ideal (the twin moves the "
                             "whole robot)")  # fmt: skip
    if req.factory_new and (joints is None or len(joints) != 1):
        raise InputError(REQUEST, "factory_new", "serves one servo (factory-new servos "
                         "all have id 1): give `only` JOINT")  # fmt: skip
    if req.factory_new and req.baud is not None:
        raise InputError(REQUEST, "baud", "a factory-new servo is at 57600 bps: give "
                         "`factory_new` or `baud`, not both")  # fmt: skip
    return {"baudrate": req.baud, "mount_deg": mount, "joints": joints,
            "factory_new": req.factory_new}  # fmt: skip


def serve(req: MockBusRequest, on_device: Callable[[str], None]) -> dict[str, int]:
    """Serve until SIGINT/SIGTERM (or ``seconds``); ``on_device(path)`` once the pty is up.
    Returns the bus counters (packets, replies, CRC errors, dropped, corrupted)."""
    from firmware_bridge.sim.transports import PtyServer
    from firmware_bridge.sim.virtual_bus import FirstOrderPlant, VirtualBus
    from firmware_bridge.sim.virtual_robot import virtual_servos

    if req.plant not in PLANTS:
        raise InputError(REQUEST, "plant", f"{req.plant!r}: one of {', '.join(PLANTS)}")
    # the servos as mounted: a zero-offset file describes them, it does not move them
    inputs = load_inputs(req.robot, None, req.overrides, zero=False, with_poses=False,
                         trusted=req.trusted_flow_modules)  # fmt: skip
    config, source = inputs.config, str(inputs.robot)
    require_bus(config, source)
    faults = faults_from_options(req.faults, servo_ids(config))
    if req.seconds is not None and not 0 < req.seconds < 1e9:  # inf/NaN overflow a wait
        raise InputError(REQUEST, "seconds", "must be a positive number")
    options = servo_options(req, config)
    raise_priority()  # the servos it stands in for are never late: ahead of other programs
    if req.plant == "twin":
        from controller.app.hil import MockBus  # the twin: MuJoCo, only when it is asked for

        mock = MockBus(config, source, faults, options["baudrate"], options["mount_deg"])
        mock.start()
        server, stop_fn = mock.server, mock.stop
    else:
        bus = VirtualBus(virtual_servos(config, **options), faults)
        server = PtyServer(bus, FirstOrderPlant(), thread_setup=raise_priority).start()
        stop_fn = server.stop
    done = threading.Event()

    def _stop(signum: int, frame: FrameType | None) -> None:
        done.set()

    signal.signal(signal.SIGTERM, _stop)
    signal.signal(signal.SIGINT, _stop)
    on_device(server.device)
    done.wait(req.seconds)
    stop_fn()
    stats = server.bus.stats
    return {"packets": stats.packets, "replies": stats.replies, "crc_errors": stats.crc_errors,
            "dropped": stats.dropped, "corrupted": stats.corrupted}  # fmt: skip
