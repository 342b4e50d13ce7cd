"""The virtual servos of a servo robot, set up as the real robot is (ids, models, baud rate),
and an SI view of them for a plant that moves them with physics."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np

from controller.config.schema import Config
from controller.interfaces import F64, CommandMode
from firmware_bridge.control_table import BAUD_RATES
from firmware_bridge.sim.faults import Faults
from firmware_bridge.sim.virtual_bus import VirtualBus
from firmware_bridge.sim.virtual_servo import VirtualServo
from firmware_bridge.units import JointUnits


def virtual_servos(
    config: Config,
    baudrate: int | None = None,
    mount_deg: Mapping[str, float] | None = None,
    joints: Sequence[str] | None = None,
    factory_new: bool = False,
) -> list[VirtualServo]:
    """One virtual servo per hinge, with the robot's id and bus baud rate, each shaft at the
    robot's zero pose.

    ``baudrate``: the servos' rate instead of the config's (bits/s); ``mount_deg``: per hinge,
    how far (joint angle, deg) its horn sits off the config's zero, so it reads that at the
    true zero pose; ``joints``: only these hinges' servos; ``factory_new``: as shipped, id 1
    at 57600 bps (whatever the config says)."""
    if config.bus is None:
        raise ValueError("the robot has no servo bus")
    rate_value = {v: k for k, v in BAUD_RATES.items()}
    baud_value = rate_value[baudrate if baudrate is not None else config.bus.baudrate]
    units = JointUnits.from_config(config)
    zero_ticks = units.ticks(np.zeros(len(units.ids)))
    mount = dict(mount_deg or {})
    servos = []
    for k, h in enumerate(config.robot.hinges):
        assert h.servo is not None
        if joints is not None and h.name not in joints:
            continue
        s = VirtualServo(h.servo.id, h.servo.model)
        s.mount_ticks = round(h.servo.direction * math.radians(mount.get(h.name, 0.0))
                              / units.rad_per_tick[k])  # fmt: skip
        s.set("Present Position", int(zero_ticks[k]) + s.mount_ticks)
        s.set("Goal Position", s.get("Present Position"))
        if not factory_new:
            s.set("Baud Rate", baud_value)
        else:
            s.set("ID", 1)
        s.set("Present Input Voltage", round(config.bus.supply_voltage * 10))
        servos.append(s)
    return servos


def virtual_bus(
    config: Config,
    faults: Faults | None = None,
    baudrate: int | None = None,
    mount_deg: Mapping[str, float] | None = None,
) -> VirtualBus:
    """A bus of the robot's virtual servos (see :func:`virtual_servos`)."""
    return VirtualBus(virtual_servos(config, baudrate, mount_deg), faults)


class ServoShafts:
    """The servos of a bus in the robot's joint order, seen in SI units: what each is told
    to do, and where to put what the physics did."""

    def __init__(self, config: Config, bus: VirtualBus) -> None:
        self.units = JointUnits.from_config(config)
        self.bus = bus
        self.servos: Sequence[VirtualServo] = [bus.servo(i) for i in self.units.ids]

    def command(self) -> tuple[CommandMode, F64, F64]:
        """(mode, values, enabled): the servos' goals as a joint command (torque in N·m from
        goal current, or angles in rad from goal position) and which motors are driven.
        Call with the bus lock held."""
        u = self.units
        alive = [s.dxl_id not in self.bus.vanished for s in self.servos]
        enabled = np.array(
            [a and s.output_enabled for a, s in zip(alive, self.servos, strict=True)], dtype=float
        )
        if self.servos[0].current_mode:
            raw = np.array([s.get("Goal Current") for s in self.servos], dtype=float)
            return "torque", u.torque(raw), enabled
        raw = np.array([s.get("Goal Position") - s.mount_ticks for s in self.servos], float)
        return "position", u.angle(raw), enabled

    def update(self, q: F64, dq: F64, effort: F64) -> None:
        """Store the shafts' angles (rad), rates (rad/s) and torques (N·m) as the servos'
        present position, velocity and current. Call with the bus lock held."""
        u = self.units
        pos = u.ticks(q)
        vel = u.velocity_units(dq)
        cur = u.current_units(effort)
        for s, p, v, c in zip(self.servos, pos.tolist(), vel.tolist(), cur.tolist(), strict=True):
            s.set("Present Position", int(p) + s.mount_ticks)  # a horn mounted off its zero
            s.set("Present Velocity", int(v))
            s.set("Present Current", int(c))
