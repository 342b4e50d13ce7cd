"""The bridge's start-up checks and settings, all with torque off: every servo there and of
the configured model, its EEPROM and RAM settings written from the config, fit to start,
and whether Fast Sync Read works. Each raises HardwareFault naming every servo at fault."""

from __future__ import annotations

from typing import Any

import numpy as np

from controller.config.schema import Bus, Config
from controller.errors import HardwareFault
from controller.stroke.servo_model import PWM_FULL
from firmware_bridge.control_table import (
    CURRENT_MODE,
    CURRENT_POSITION_MODE,
    HEALTH_ITEMS,
    health_problems,
)
from firmware_bridge.servo_bus import STARTUP_TRIES, ServoBus
from firmware_bridge.units import JointUnits


def check_servos(s: ServoBus, units: JointUnits, bus: Bus) -> list[int]:
    """Ping every id; raise naming every missing or wrong servo. Returns firmware versions."""
    problems, firmware = [], []
    for k, i in enumerate(units.ids):
        number = s.ping(k)
        want = units.tables[k]
        if number is None:
            problems.append(f"id {i} ({s.joints[k]}) does not answer")
            continue
        if number != want.model_number:
            problems.append(
                f"id {i} ({s.joints[k]}) is model number {number}, "
                f"config says {units.models[k]} ({want.model_number})"
            )
            continue
        firmware.append(s.read_item(k, "Firmware Version"))
    if problems:
        raise HardwareFault(
            f"servo check failed on {s.port_name} at {bus.baudrate} baud: "
            + "; ".join(problems)
            + f" (`dynswim bus scan --port {s.port_name}` lists what answers)"
        )
    return firmware


def configure(
    s: ServoBus,
    config: Config,
    units: JointUnits,
    lo_ticks: np.ndarray[Any, Any],
    hi_ticks: np.ndarray[Any, Any],
    current_limit: np.ndarray[Any, Any],
) -> None:
    """EEPROM (written only where it differs) and RAM settings from the config: the
    joint limits (ticks) and current limits (Goal Current units) as the bridge computed them."""
    # servo_pd runs current-based position control: the servo's own PID, with the current
    # (so the torque) capped by Goal Current; plain position mode would cap only the duty
    assert config.bus is not None
    mode = CURRENT_MODE if config.bus.control_mode == "host_pd" else CURRENT_POSITION_MODE
    for k in range(len(units.ids)):
        hinge = config.robot.hinges[k]
        assert hinge.servo is not None
        eeprom = {
            "Return Delay Time": 0,
            "Operating Mode": mode,
            "Min Position Limit": int(lo_ticks[k]),
            "Max Position Limit": int(hi_ticks[k]),
            "Current Limit": int(current_limit[k]),
            "PWM Limit": int(PWM_FULL),
        }
        for name, value in eeprom.items():
            if s.read_item(k, name) != value:
                s.write_item(k, name, value)
        p, i_gain, d = hinge.servo.position_gains
        if (
            config.bus.control_mode == "servo_pd"
        ):  # the current cap of current-based position control
            s.write_item(k, "Goal Current", int(current_limit[k]))
        for name, value in (("Position P Gain", p), ("Position I Gain", i_gain),
                            ("Position D Gain", d), ("Profile Velocity", 0),
                            ("Profile Acceleration", 0),
                            ("Bus Watchdog", config.bus.watchdog_ms // 20)):  # fmt: skip
            s.write_item(k, name, value)


def check_hardware_errors(s: ServoBus, units: JointUnits, bus: Bus) -> None:
    """Every servo fit to start: no hardware error, supply voltage and temperature sane
    (:func:`health_problems`)."""
    problems = []
    for k, i in enumerate(units.ids):
        values = {name: s.read_item(k, name) for name in HEALTH_ITEMS}
        for problem in health_problems(units.tables[k], values, bus.supply_voltage):
            problems.append(f"id {i} ({s.joints[k]}): {problem}")
    if problems:
        raise HardwareFault(
            "servo not fit to start (a hardware error clears on reboot): " + "; ".join(problems)
        )


def choose_fast_sync_read(s: ServoBus, bus: Bus, address: int, length: int) -> bool:
    """``on``/``off`` as configured; ``auto`` tries Fast Sync Read (not every firmware has
    it) and keeps it if every servo answered it, else plain Sync Read (``address``,
    ``length``: the status block)."""
    if bus.fast_sync_read != "auto":
        return bus.fast_sync_read == "on"
    for _ in range(STARTUP_TRIES):
        raw, _errors, _missing = s.sync_read(address, length, True)
        if raw is not None:
            return True
    return False
