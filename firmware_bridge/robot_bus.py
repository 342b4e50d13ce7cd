"""A robot's configured servos on a port, for the bus chores: the bus opened at the robot's
rate, torque turned off and confirmed, the joint angles read. Nothing here enables torque."""

from __future__ import annotations

import contextlib
from collections.abc import Iterator

import numpy as np

from controller.config.schema import Config
from controller.interfaces import F64
from firmware_bridge import port as bridge_port
from firmware_bridge.bus_rates import rate_text
from firmware_bridge.sdk import Port
from firmware_bridge.servo_bus import STARTUP_TRIES, BusError, ServoBus
from firmware_bridge.units import JointUnits


def servo_bus(config: Config, port: Port, port_name: str) -> ServoBus:
    """The configured servos of ``config`` on an open ``port``, each transfer tried as often
    as at a swim's start-up (a lost reply must not make a present servo look absent)."""
    units = JointUnits.from_config(config)
    bus = ServoBus(port, port_name, units.ids, units.tables, config.robot.hinge_names)
    bus.tries = STARTUP_TRIES
    return bus


def bus_rate(config: Config) -> int:
    """The robot's bus rate (bps)."""
    assert config.bus is not None
    return config.bus.baudrate


@contextlib.contextmanager
def robot_bus(config: Config, port_name: str, port: Port | None = None) -> Iterator[ServoBus]:
    """The robot's servos on ``port_name`` at its rate (latency timer checked, transfers
    tried as often as at start-up); the port closed after."""
    p = bridge_port.open_port(port_name, bus_rate(config), port)
    try:
        bridge_port.use_latency_timer(p, port_name)
        bus = servo_bus(config, p, port_name)
        bus.tries = 5
        yield bus
    finally:
        p.closePort()


def torque_off_confirmed(bus: ServoBus, baudrate: int) -> None:
    """Every servo answers at ``baudrate`` (bps) and confirms torque off; BusError naming one
    that does not."""
    for k in range(len(bus.ids)):
        if bus.ping(k) is None:
            raise BusError(
                f"servo {bus.name(k)} does not answer at {rate_text(baudrate)} "
                "(see `dynswim bus check`)"
            )
    failed = bus.torque_off()
    if failed:
        raise BusError(f"torque off not confirmed by id {', '.join(map(str, failed))}")


def torque_off_all(config: Config, port_name: str, port: Port | None = None) -> None:
    """Turn torque off on every configured servo and confirm it (retried), before anyone
    holds the robot: BusError naming a servo that does not answer or does not confirm."""
    with robot_bus(config, port_name, port) as bus:
        torque_off_confirmed(bus, bus_rate(config))


def read_angles(bus: ServoBus, units: JointUnits) -> F64:
    """Present joint angles (rad) of every servo, one read each (retried); BusError naming
    the servo that did not answer."""
    ticks = np.array([bus.read_item(k, "Present Position") for k in range(len(bus.ids))], float)
    return units.angle(ticks)
