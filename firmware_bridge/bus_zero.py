"""Reading a robot's zero pose: torque off on every servo, then the angle each joint reads."""

from __future__ import annotations

import math
from dataclasses import dataclass

from controller.config.schema import Config
from firmware_bridge.robot_bus import bus_rate, read_angles, robot_bus, torque_off_confirmed
from firmware_bridge.sdk import Port
from firmware_bridge.units import JointUnits


@dataclass(frozen=True)
class ZeroReading:
    """A hinge's servo in the zero pose: the angle it reads (deg) with the config's zero."""

    joint: str
    dxl_id: int
    angle_deg: float


def read_zero_pose(config: Config, port_name: str, port: Port | None = None) -> list[ZeroReading]:
    """Turn torque off on every configured servo (it stays off) and read the angle each joint
    reads (deg, with ``config``'s zero): BusError naming a servo that does not answer."""
    units = JointUnits.from_config(config)
    with robot_bus(config, port_name, port) as bus:
        torque_off_confirmed(bus, bus_rate(config))
        angles = read_angles(bus, units)
    return [
        ZeroReading(j, i, math.degrees(a))
        for j, i, a in zip(config.robot.hinge_names, units.ids, angles.tolist(), strict=True)
    ]
