"""Fault-injection options for the virtual servo bus (``mockbus`` and ``swim --backend mock``)."""

from __future__ import annotations

import argparse
import math
import re
from collections.abc import Collection

from controller.config.schema import Config
from controller.errors import InputError
from firmware_bridge.sim.faults import FAULT_KINDS, Faults, ScheduledFault

MAX_DELAY_MS = 1000.0  # ms: a slower reply is a vanished servo, which --fault vanish says
_FAULT = re.compile(r"^(?P<kind>[a-z]+):(?P<id>\d+)(@(?P<at>\d+(\.\d*)?|\.\d+))?$")


def add_fault_options(p: argparse.ArgumentParser) -> None:
    """``--drop``, ``--corrupt``, ``--delay-ms``, repeatable ``--fault KIND:ID[@SECONDS]``."""
    g = p.add_argument_group("fault injection (virtual bus)")
    g.add_argument("--drop", type=float, default=0.0, help="probability a reply is lost")
    g.add_argument("--corrupt", type=float, default=0.0, help="probability a reply is damaged")
    g.add_argument("--delay-ms", type=float, default=0.0, help="extra delay before each reply")
    g.add_argument(
        "--fault",
        action="append",
        default=[],
        metavar="KIND:ID[@S]",
        help=f"{'|'.join(FAULT_KINDS)} of servo ID, at S seconds of bus time (repeatable)",
    )
    g.add_argument("--seed", type=int, default=0, help="random seed of drop/corrupt")


FAULTS_FROM = ("arm", "start")


def add_faults_from_option(p: argparse.ArgumentParser) -> None:
    """``--faults-from``: when a swim's injected faults begin (the mock backend)."""
    p.add_argument(
        "--faults-from",
        choices=FAULTS_FROM,
        default="arm",
        help="arm (default): faults begin once torque is on, @S counted from the stroke's "
        "start (after the lead-in); start: from the first byte of start-up, @S from then",
    )


def faults_from_args(args: argparse.Namespace, ids: Collection[int] | None = None) -> Faults:
    """The faults the options ask for; InputError naming the bad option. ``ids``: the servo
    ids on the bus, which a ``--fault`` must name."""
    for name in ("drop", "corrupt"):
        v = getattr(args, name)
        if not 0.0 <= v <= 1.0:
            raise InputError("argument", f"--{name}", f"{v:g} is not a probability in [0, 1]")
    if not (math.isfinite(args.delay_ms) and 0 <= args.delay_ms <= MAX_DELAY_MS):
        raise InputError(
            "argument", "--delay-ms", f"must be a number of ms in [0, {MAX_DELAY_MS:g}]"
        )
    scheduled = []
    for text in args.fault:
        m = _FAULT.match(text)
        if m is None or m["kind"] not in FAULT_KINDS:
            raise InputError(
                "argument",
                "--fault",
                f"{text!r} is not KIND:ID[@SECONDS], KIND one of " + ", ".join(FAULT_KINDS),
            )
        if ids is not None and int(m["id"]) not in ids:
            known = ", ".join(map(str, sorted(ids)))
            raise InputError(
                "argument", "--fault", f"{text!r}: no servo id {m['id']} (ids: {known})"
            )
        scheduled.append(ScheduledFault(m["kind"], int(m["id"]), float(m["at"] or 0.0)))
    return Faults(args.drop, args.corrupt, args.delay_ms / 1000.0, scheduled, args.seed)


def servo_ids(config: Config) -> set[int]:
    """The servo ids of a servo robot's hinges."""
    return {h.servo.id for h in config.robot.hinges if h.servo is not None}


def any_faults(f: Faults) -> bool:
    """True if ``f`` injects anything."""
    return bool(f.drop or f.corrupt or f.delay_s or f.scheduled)
