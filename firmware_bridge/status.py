"""What each bus cycle reads: the status block every servo returns with its present state.

One sync read a cycle returns, through the Indirect Data block, each servo's Hardware Error
Status, Torque Enable and Bus Watchdog with its present current, velocity and position, so
every cycle checks the servos are still driven with no second transfer.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from controller.errors import HardwareFault, InputError
from firmware_bridge.control_table import ALERT, ControlTable
from firmware_bridge.units import JointUnits

Array = np.ndarray[Any, Any]

# What each cycle's one sync read returns, through the Indirect Data block: the servo's
# state (hardware error, torque, Bus Watchdog) and its present current/velocity/position.
STATUS_ITEMS = ("Hardware Error Status", "Torque Enable", "Bus Watchdog", "Present Current",
                "Present Velocity", "Present Position")  # fmt: skip
STATUS = np.dtype(
    [("hardware_error", "u1"), ("torque", "u1"), ("watchdog", "i1"), ("current", "<i2"),
     ("velocity", "<i4"), ("position", "<i4")]
)  # fmt: skip
WATCHDOG_TRIPPED = -1  # Bus Watchdog value once it has stopped the servo


def status_block(tables: tuple[ControlTable, ...], source: str) -> tuple[int, int, bytes]:
    """Where each cycle's read goes, from the control tables: (address of Indirect Address 1,
    address of Indirect Data 1, the Indirect Address entries to write there: one 2-byte
    address per byte of :data:`STATUS_ITEMS`). InputError if a model has no indirect
    addressing or the models disagree on the layout."""
    layouts = set()
    for t in tables:
        missing = [n for n in (*STATUS_ITEMS, "Indirect Address 1", "Indirect Data 1")
                   if n not in t.items]  # fmt: skip
        if missing:
            raise InputError(source, "servo.model", f"{t.model}: no {missing[0]} to read each "
                             "servo's status and present state in one sync read")  # fmt: skip
        sizes = tuple(t[n].size for n in STATUS_ITEMS)
        if sizes != (1, 1, 1, 2, 4, 4):  # as STATUS lays them out
            raise InputError(source, "servo.model", f"{t.model}: status item sizes {sizes}")
        addresses = [t[n].address + j for n in STATUS_ITEMS for j in range(t[n].size)]
        layouts.add((t["Indirect Address 1"].address, t["Indirect Data 1"].address,
                     b"".join(a.to_bytes(2, "little") for a in addresses)))  # fmt: skip
    if len(layouts) != 1:
        raise InputError(source, "servo.model", "models disagree on the status addresses")
    return layouts.pop()


def decode_status(
    raw: Array, errors: Array, units: JointUnits, joints: Sequence[str]
) -> tuple[Array, Array, Array, Array]:
    """A cycle's read (``raw``: one row of :data:`STATUS` bytes per servo, ``errors``: each
    status packet's error byte) as (the :data:`STATUS` rows, q rad, dq rad/s, effort N·m);
    HardwareFault naming every servo that reports a hardware error (or its alert bit)."""
    block = np.ascontiguousarray(raw).view(STATUS)[:, 0]
    bits = block["hardware_error"]
    bad = np.flatnonzero((errors & ALERT) | bits)
    if bad.size:
        problems = []
        for k in (int(k) for k in bad):
            what = units.tables[k].hardware_errors(int(bits[k])) if bits[k] else "alert bit set"
            problems.append(f"id {units.ids[k]} ({joints[k]}): {what}")
        raise HardwareFault("hardware error: " + "; ".join(problems))
    return (
        block,
        units.angle(block["position"].astype(float)),
        units.velocity(block["velocity"].astype(float)),
        units.torque(block["current"].astype(float)),
    )


def check_driven(
    status: Array, names: Callable[[Any], list[str]], silence_s: float, watchdog_ms: int
) -> None:
    """HardwareFault naming every servo ``status`` (the latest :data:`STATUS` rows) shows no
    longer driven: its Bus Watchdog tripped (it stopped its motor and refuses goals until
    the watchdog is reset; ``silence_s``, the longest silence since the last good read, is
    said) or its torque went off; so no run in which a servo stopped being driven ends
    ``ok``. ``names(indices)``: how the messages name servos."""
    tripped = status["watchdog"] == WATCHDOG_TRIPPED
    off = status["torque"] == 0
    if tripped.any():
        stopped = ", ".join(names(np.flatnonzero(tripped)))
        raise HardwareFault(
            f"the Bus Watchdog stopped servo {stopped}: the bus was silent for "
            f"{silence_s * 1000:.0f} ms (watchdog {watchdog_ms} ms), so they stopped being "
            "driven; stopping"
        )
    if off.any():
        raise HardwareFault(
            f"torque went off on servo {', '.join(names(np.flatnonzero(off)))} (a reboot or a "
            "power loss?), so they stopped being driven; stopping"
        )
