"""Checking a robot's servos against its config, read only: presence, model, voltage,
temperature, hardware errors, the USB latency timer; servos missing at the config's rate
looked for at the others, and where they are said in a line."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from controller.config.schema import Config
from firmware_bridge import port as bridge_port
from firmware_bridge.bus_rates import CONFIG_RATES, FACTORY_BAUD, FACTORY_ID, LOOK_ORDER, rate_text
from firmware_bridge.bus_scan import Found, ping_rates
from firmware_bridge.control_table import HEALTH_ITEMS, health_problems, model_by_number, model_name
from firmware_bridge.robot_bus import servo_bus
from firmware_bridge.sdk import Port
from firmware_bridge.servo_bus import BusError
from firmware_bridge.units import JointUnits


@dataclass
class ServoReport:
    """What ``bus check`` learned about one configured servo."""

    joint: str
    dxl_id: int
    model: str
    present: bool = False
    model_ok: bool = False
    found_model: str = ""
    voltage_v: float = math.nan
    temperature_c: float = math.nan
    hardware_error: str = ""
    torque_on: bool = False
    zero_offset_deg: float = 0.0  # the measured zero offset (deg) the config loaded
    elsewhere: list[Found] = field(default_factory=list)  # answering at another rate
    problems: list[str] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        """No problem found."""
        return not self.problems


@dataclass
class CheckReport:
    """The whole bus: every servo and the port."""

    port: str
    baudrate: int
    latency_timer_ms: float | None
    servos: list[ServoReport]
    warnings: list[str] = field(default_factory=list)
    others: list[Found] = field(default_factory=list)  # servos found at other baud rates
    hint: str = ""  # where the servos are, when not where the config says

    @property
    def ok(self) -> bool:
        """Every servo present, right model, no hardware error, sane voltage and temperature."""
        return all(s.ok for s in self.servos)


def check(config: Config, port_name: str, port: Port | None = None) -> CheckReport:
    """Check every configured servo, read only: presence, model, voltage, temperature,
    hardware errors; and the port's USB latency timer."""
    assert config.bus is not None
    units = JointUnits.from_config(config)
    p = bridge_port.open_port(port_name, config.bus.baudrate, port)
    latency = bridge_port.use_latency_timer(p, port_name)
    report = CheckReport(port_name, config.bus.baudrate, latency, [])
    if latency is not None and latency != 1:
        report.warnings.append(f"USB latency timer is {latency:g} ms, not 1 ms")
    supply = config.bus.supply_voltage
    bus = servo_bus(config, p, port_name)
    try:
        for k, joint in enumerate(config.robot.hinge_names):
            dxl_id, table = units.ids[k], units.tables[k]
            r = ServoReport(joint, dxl_id, units.models[k])
            servo = config.robot.hinges[k].servo
            r.zero_offset_deg = servo.zero_offset_deg if servo is not None else 0.0
            report.servos.append(r)
            number = bus.ping(k)
            if number is None:
                r.problems.append(f"does not answer at {rate_text(config.bus.baudrate)}")
                continue
            r.present = True
            stem = model_by_number(number)
            r.found_model = model_name(stem) if stem else f"model number {number}"
            r.model_ok = number == table.model_number
            if not r.model_ok:
                r.problems.append(f"is {r.found_model}, config says {units.models[k]}")
                continue
            try:
                values = {name: bus.read_item(k, name) for name in (*HEALTH_ITEMS, "Torque Enable")}
            except BusError as exc:
                r.problems.append(str(exc).split(": ", 1)[-1])
                continue
            r.voltage_v = values["Present Input Voltage"] / 10.0
            r.temperature_c = float(values["Present Temperature"])
            r.torque_on = values["Torque Enable"] == 1
            bits = values["Hardware Error Status"]
            r.hardware_error = table.hardware_errors(bits) if bits else ""
            r.problems += health_problems(table, values, supply)
        if any(not r.present for r in report.servos):
            report.others = look_elsewhere(p, report, config.bus.baudrate)
            report.hint = _where(report, config.bus.baudrate)
    finally:
        p.closePort()
    return report


def look_elsewhere(p: Port, report: CheckReport, config_rate: int) -> list[Found]:
    """Broadcast-ping at every X-series rate other than ``config_rate``, the most used first
    (:data:`LOOK_ORDER`), until every servo missing from ``report`` has been found (each
    rate costs the SDK's broadcast ping wait, ~0.8 s, more at slow rates)."""
    missing = {r.dxl_id for r in report.servos if not r.present}
    found: list[Found] = []
    for rate in LOOK_ORDER:
        if rate == config_rate:
            continue
        found += ping_rates(p, (rate,))
        if missing <= {f.dxl_id for f in found}:
            break
    return sorted(found, key=lambda f: (f.baudrate, f.dxl_id))


def _where(report: CheckReport, config_rate: int) -> str:
    """Where the missing servos are, in a line: at another rate, with factory settings, or
    nowhere; and the fix. Notes on each missing servo where it answered (``elsewhere``)."""
    missing = [r for r in report.servos if not r.present]
    for r in missing:
        r.elsewhere = [f for f in report.others if f.dxl_id == r.dxl_id]
    rates = sorted({f.baudrate for f in report.others})
    said = rate_text(config_rate)
    if not report.others:
        who = "no servo answers" if len(missing) == len(report.servos) else "nor do the others"
        return (f"{who} at any baud rate an X-series servo takes (9600 bps to 4.5 Mbps): "
                "power on? cable? the right port?")  # fmt: skip
    everyone = len(missing) == len(report.servos) and all(r.elsewhere for r in missing)
    if everyone and len(rates) == 1:
        fix = (
            f"set bus.baudrate: {rates[0]}, or `dynswim bus setup` each servo"
            if rates[0] in CONFIG_RATES
            else "no robot config takes that rate: `dynswim bus setup` each servo"
        )
        return f"the servos answer at {rate_text(rates[0])}, the config says {said} ({fix})"
    parts = [
        f"id {f.dxl_id} at {rate_text(f.baudrate)}"
        + (" (factory settings)" if (f.dxl_id, f.baudrate) == (FACTORY_ID, FACTORY_BAUD) else "")
        for f in report.others
    ]
    return (
        f"answering at other baud rates than the config's {said}: {', '.join(parts)} "
        "(give each its id and rate with `dynswim bus setup`, one servo at a time)"
    )
