"""Fault options (plain data, :class:`FaultOptions`) turned into the virtual bus's faults.

Part of the mock backend's composition: with :mod:`controller.app.hil` and
:mod:`controller.app.mockbus`, the only production modules that import
``firmware_bridge.sim`` (the import-linter contract names them)."""

from __future__ import annotations

import math
import re
from collections.abc import Collection

from controller.app.request import REQUEST, FaultOptions
from controller.config.schema import Config
from controller.errors import InputError
from firmware_bridge.sim.faults import FAULT_KINDS, Faults, ScheduledFault

__all__ = ["FAULTS_FROM", "FAULT_KINDS", "MAX_DELAY_MS", "faults_from_options", "servo_ids"]

MAX_DELAY_MS = 1000.0  # ms: a slower reply is a vanished servo, which a vanish fault says
FAULTS_FROM = ("arm", "start")
_FAULT = re.compile(r"^(?P<kind>[a-z]+):(?P<id>\d+)(@(?P<at>\d+(\.\d*)?|\.\d+))?$")


def faults_from_options(opts: FaultOptions, ids: Collection[int] | None = None) -> Faults:
    """The faults ``opts`` ask for; InputError naming the bad field (``faults.drop`` ...).
    ``ids``: the servo ids on the bus, which a scheduled fault must name."""
    for name in ("drop", "corrupt"):
        v = getattr(opts, name)
        if not 0.0 <= v <= 1.0:
            raise InputError(REQUEST, f"faults.{name}", f"{v:g} is not a probability in [0, 1]")
    if not (math.isfinite(opts.delay_ms) and 0 <= opts.delay_ms <= MAX_DELAY_MS):
        raise InputError(REQUEST, "faults.delay_ms",
                         f"must be a number of ms in [0, {MAX_DELAY_MS:g}]")  # fmt: skip
    if opts.faults_from not in FAULTS_FROM:
        raise InputError(REQUEST, "faults.faults_from", f"{opts.faults_from!r}: arm or start")
    scheduled = []
    for text in opts.fault:
        m = _FAULT.match(text)
        if m is None or m["kind"] not in FAULT_KINDS:
            raise InputError(REQUEST, "faults.fault", f"{text!r} is not KIND:ID[@SECONDS], "
                             "KIND one of " + ", ".join(FAULT_KINDS))  # fmt: skip
        if ids is not None and int(m["id"]) not in ids:
            known = ", ".join(map(str, sorted(ids)))
            raise InputError(REQUEST, "faults.fault",
                             f"{text!r}: no servo id {m['id']} (ids: {known})")  # fmt: skip
        scheduled.append(ScheduledFault(m["kind"], int(m["id"]), float(m["at"] or 0.0)))
    return Faults(opts.drop, opts.corrupt, opts.delay_ms / 1000.0, scheduled, opts.seed)


def servo_ids(config: Config) -> set[int]:
    """The servo ids of a servo robot's hinges."""
    return {h.servo.id for h in config.robot.hinges if h.servo is not None}
