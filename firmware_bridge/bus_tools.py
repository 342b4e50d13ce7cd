"""Bus tools: scan a port for servos, check a robot's servos against its config (and find
them at another baud rate), give a new servo its id and baud rate, read the zero pose, and
read joint angles for teach mode. Nothing here enables torque."""

from __future__ import annotations

import contextlib
import math
import typing
from collections.abc import Callable, Iterator
from contextlib import AbstractContextManager
from dataclasses import dataclass, field

import numpy as np
from dynamixel_sdk import COMM_SUCCESS, PacketHandler

from controller.config.schema import Bus, Config
from controller.interfaces import F64
from firmware_bridge.control_table import (
    BAUD_RATES,
    HEALTH_ITEMS,
    ControlTable,
    health_problems,
    load_table,
    model_by_number,
    model_name,
)
from firmware_bridge.port import open_port, use_latency_timer
from firmware_bridge.sdk import Packets, Port
from firmware_bridge.servo_bus import STARTUP_TRIES, BusError, ServoBus, ServoRefused
from firmware_bridge.units import JointUnits

SCAN_RATES = (57_600, 115_200, 1_000_000, 2_000_000, 3_000_000, 4_000_000)
ALL_RATES = tuple(sorted(BAUD_RATES.values()))  # every rate an X-series servo can be set to
FACTORY_ID, FACTORY_BAUD = 1, 57_600  # a servo as it ships (e-manual)
# every rate an X-series servo takes, the most used first: the factory's, Dynamixel's 1 Mbps,
# the fast ones, then the rare ones (9600 bps: each broadcast ping there waits ~4.5 s)
LOOK_ORDER = (FACTORY_BAUD, 1_000_000, 4_000_000, 2_000_000, 3_000_000, 115_200, 4_500_000,
              9_600)  # fmt: skip
assert sorted(LOOK_ORDER) == list(ALL_RATES)
CONFIG_RATES: tuple[int, ...] = typing.get_args(Bus.model_fields["baudrate"].annotation)

# A critical section: inside it a stop request (SIGINT, SIGTERM) is recorded, not raised, so
# a change to a servo and its confirmation finish together; it yields the signals that came.
# The CLI passes its own; in-process callers get none.
Hold = Callable[[], AbstractContextManager[list[int]]]


def no_hold() -> AbstractContextManager[list[int]]:
    """A critical section that holds nothing (for callers that handle no signals)."""
    return contextlib.nullcontext([])


def rate_text(bps: int) -> str:
    """``4 Mbps``, ``57600 bps``: a baud rate as people say it."""
    return f"{bps / 1e6:g} Mbps" if bps >= 1_000_000 else f"{bps} bps"


@dataclass(frozen=True)
class Found:
    """A servo that answered a broadcast ping."""

    baudrate: int
    dxl_id: int
    model_number: int
    firmware: int

    @property
    def model(self) -> str:
        """Model name, e.g. ``XW540-T260``, or ``unknown``."""
        stem = model_by_number(self.model_number)
        return model_name(stem) if stem else "unknown"


def scan(
    port_name: str, rates: tuple[int, ...] = SCAN_RATES, port: Port | None = None
) -> list[Found]:
    """Broadcast-ping at each baud rate; every servo that answers, by rate then id."""
    p = open_port(port_name, rates[0], port)
    try:
        return ping_rates(p, rates)
    finally:
        p.closePort()


def ping_rates(p: Port, rates: tuple[int, ...]) -> list[Found]:
    """Broadcast-ping at each of ``rates`` on the open port ``p`` (left at the last rate);
    every servo that answers, by rate then id."""
    ph: Packets = PacketHandler(2.0)
    found: list[Found] = []
    for rate in rates:
        if not p.setBaudRate(rate):
            continue
        try:
            answers, result = ph.broadcastPing(p)
        except OSError as exc:  # serial.SerialException included: the adapter went away
            p.is_using = False
            raise BusError(f"the port failed: {exc}") from exc
        if result != COMM_SUCCESS and not answers:
            continue
        for dxl_id, (number, fw) in sorted(answers.items()):
            found.append(Found(rate, dxl_id, number, fw))
    return found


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


def servo_bus(config: Config, port: Port, port_name: str) -> ServoBus:
    """The configured servos of ``config`` on an open ``port``, each transfer tried as often
    as at a swim's start-up (a lost reply must not make a present servo look absent)."""
    units = JointUnits.from_config(config)
    bus = ServoBus(port, port_name, units.ids, units.tables, config.robot.hinge_names)
    bus.tries = STARTUP_TRIES
    return bus


def check(config: Config, port_name: str, port: Port | None = None) -> CheckReport:
    """Check every configured servo, read only: presence, model, voltage, temperature,
    hardware errors; and the port's USB latency timer."""
    assert config.bus is not None
    units = JointUnits.from_config(config)
    p = open_port(port_name, config.bus.baudrate, port)
    latency = use_latency_timer(p, port_name)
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


@dataclass(frozen=True)
class SetupResult:
    """What ``bus setup`` changed on the one servo connected."""

    model: str
    old_id: int
    old_baudrate: int
    new_id: int
    new_baudrate: int
    interrupted: bool = False  # a stop request came while the change was being made


@dataclass
class SetupJournal:
    """What :func:`setup_servo` has done so far, for a caller stopped part way: whether a write
    to the servo was begun, and the outcome once it is known (set inside the critical
    section, so a stop request after it still finds it)."""

    writing: bool = False
    result: SetupResult | None = None
    refused: SetupRefused | None = None


class SetupRefused(Exception):
    """``bus setup`` will not go on (no servo, several servos, it did not take the change);
    the message says why, ``changed`` what was changed on the servo before it stopped
    (empty: nothing). Exit 1."""

    def __init__(self, message: str, changed: str = "", interrupted: bool = False) -> None:
        super().__init__(message)
        self.changed = changed
        self.interrupted = interrupted
        self.old: tuple[int, int] | None = None  # the servo's id and rate before, once found


def setup_servo(
    port_name: str,
    new_id: int,
    new_baudrate: int | None,
    model: str | None = None,
    port: Port | None = None,
    rates: tuple[int, ...] = LOOK_ORDER,
    hold: Hold = no_hold,
    journal: SetupJournal | None = None,
) -> SetupResult:
    """Give the one servo on ``port_name`` the id ``new_id`` and the baud rate ``new_baudrate``
    (None: keep its own). It is looked for at each of ``rates``; exactly one servo must
    answer (``model``: and be that model). Torque off, then ID (7) and Baud Rate (8) written
    to EEPROM, then pinged at the new id and rate to confirm. SetupRefused says what was
    changed when it stops half way (the id written, the rate not). From the first write to
    the confirmation (or the look at where the servo answers) runs inside ``hold()``: a stop
    request there waits, and the result (or SetupRefused) says ``interrupted``; before the
    first write a stop request changes nothing. ``journal`` records how far it got."""
    journal = SetupJournal() if journal is None else journal
    p = open_port(port_name, rates[0], port)
    try:
        found = ping_rates(p, rates)
        if not found:
            said = ", ".join(rate_text(r) for r in rates)
            raise SetupRefused(f"no servo answers on {port_name} at {said} "
                               "(power on? cable?)")  # fmt: skip
        if len(found) > 1:
            listed = ", ".join(f"id {f.dxl_id} at {rate_text(f.baudrate)}" for f in found)
            raise SetupRefused(f"{len(found)} servos answer ({listed}): connect one servo "
                               "at a time")  # fmt: skip
        f = found[0]
        if model is not None and f.model != model:
            raise SetupRefused(f"the servo is {f.model}, the config says {model}")
        stem = model_by_number(f.model_number)
        if stem is None:
            raise SetupRefused(f"unknown model number {f.model_number}")
        table = load_table(model_name(stem))
        rate = f.baudrate if new_baudrate is None else new_baudrate
        p.setBaudRate(f.baudrate)
        with hold() as held:
            journal.writing = True
            try:
                _change(p, port_name, f, table, new_id, rate)
            except SetupRefused as exc:
                exc.interrupted, exc.old = bool(held), (f.dxl_id, f.baudrate)
                journal.refused = exc
                raise
            result = SetupResult(f.model, f.dxl_id, f.baudrate, new_id, rate, bool(held))
            journal.result = result
        return result
    finally:
        p.closePort()


def _change(p: Port, port_name: str, f: Found, table: ControlTable, new_id: int, rate: int) -> None:
    """Torque off, write ID and Baud Rate, ping at the new id and rate; SetupRefused saying
    what changed when the servo did not take it all."""
    value = {v: k for k, v in BAUD_RATES.items()}[rate]
    bus = ServoBus(p, port_name, [f.dxl_id], [table], ["the servo"])
    bus.tries = 5
    changed = ""  # what the servo took so far, for a stop half way
    try:
        bus.write_item(0, "Torque Enable", 0)  # EEPROM takes writes only with torque off
        if new_id != f.dxl_id:
            try:
                bus.write_item(0, "ID", new_id)
            except BusError:  # no reply: it may have taken the id and its reply been lost
                moved = ServoBus(p, port_name, [new_id], [table], ["the servo"])
                if moved.ping(0, tries=3) == f.model_number:
                    changed = f"id changed {f.dxl_id} -> {new_id}"
                raise
            changed = f"id changed {f.dxl_id} -> {new_id}"
            bus = ServoBus(p, port_name, [new_id], [table], ["the servo"])
            bus.tries = 5
        if rate != f.baudrate:
            with contextlib.suppress(BusError):  # it may answer at the new rate already
                bus.write_item(0, "Baud Rate", value)
    except (BusError, ServoRefused) as exc:
        rate_kept = f", {rate_text(f.baudrate)} kept" if changed else ""
        raise SetupRefused(str(exc), changed + rate_kept) from None
    p.setBaudRate(rate)
    number = bus.ping(0, tries=5)
    if number != f.model_number:
        raise SetupRefused(
            f"the servo does not answer at id {new_id}, {rate_text(rate)} after the "
            "change (power it off and on, then `dynswim bus scan`)",
            _what_changed(p, bus, f, new_id, rate),
        )


def _what_changed(p: Port, bus: ServoBus, old: Found, new_id: int, rate: int) -> str:
    """After a change that did not confirm: where the servo answers now (the new id at the
    old rate, or the old id at the old rate), as what changed; "" when nothing did."""
    if rate == old.baudrate:
        return f"id changed {old.dxl_id} -> {new_id}" if new_id != old.dxl_id else ""
    p.setBaudRate(old.baudrate)
    if bus.ping(0, tries=3) == old.model_number:  # the new id, still at the old rate
        if new_id == old.dxl_id:
            return ""
        return f"id changed {old.dxl_id} -> {new_id}, {rate_text(old.baudrate)} kept"
    if new_id != old.dxl_id:
        back = ServoBus(p, bus.port_name, [old.dxl_id], bus.tables, ["the servo"])
        if back.ping(0, tries=3) == old.model_number:
            return ""
        return f"id {new_id} written, then the servo was not found at either rate"
    return "the servo was not found at either rate"


@dataclass(frozen=True)
class ZeroReading:
    """A hinge's servo in the zero pose: the angle it reads (deg) with the config's zero."""

    joint: str
    dxl_id: int
    angle_deg: float


def torque_off_all(config: Config, port_name: str, port: Port | None = None) -> None:
    """Turn torque off on every configured servo and confirm it (retried), before anyone
    holds the robot: BusError naming a servo that does not answer or does not confirm."""
    with _robot_bus(config, port_name, port) as bus:
        _torque_off_confirmed(bus, bus_rate(config))


def bus_rate(config: Config) -> int:
    """The robot's bus rate (bps)."""
    assert config.bus is not None
    return config.bus.baudrate


@contextlib.contextmanager
def _robot_bus(config: Config, port_name: str, port: Port | None) -> Iterator[ServoBus]:
    """The robot's servos on ``port_name`` at its rate (latency timer checked, transfers
    tried as often as at start-up); the port closed after."""
    p = open_port(port_name, bus_rate(config), port)
    try:
        use_latency_timer(p, port_name)
        bus = servo_bus(config, p, port_name)
        bus.tries = 5
        yield bus
    finally:
        p.closePort()


def _torque_off_confirmed(bus: ServoBus, baudrate: int) -> None:
    """Every servo answers at ``baudrate`` and confirms torque off; BusError naming one that
    does not."""
    _all_answer(bus, baudrate)
    failed = bus.torque_off()
    if failed:
        raise BusError(f"torque off not confirmed by id {', '.join(map(str, failed))}")


def _all_answer(bus: ServoBus, baudrate: int) -> None:
    for k in range(len(bus.ids)):
        if bus.ping(k) is None:
            raise BusError(
                f"servo {bus.name(k)} does not answer at {rate_text(baudrate)} "
                "(see `dynswim bus check`)"
            )


def read_zero_pose(config: Config, port_name: str, port: Port | None = None) -> list[ZeroReading]:
    """Turn torque off on every configured servo (it stays off) and read the angle each joint
    reads (deg, with ``config``'s zero): BusError naming a servo that does not answer."""
    units = JointUnits.from_config(config)
    with _robot_bus(config, port_name, port) as bus:
        _torque_off_confirmed(bus, bus_rate(config))
        angles = read_angles(bus, units)
    return [
        ZeroReading(j, i, math.degrees(a))
        for j, i, a in zip(config.robot.hinge_names, units.ids, angles.tolist(), strict=True)
    ]


def read_angles(bus: ServoBus, units: JointUnits) -> F64:
    """Present joint angles (rad) of every servo, one read each (retried); BusError naming
    the servo that did not answer."""
    ticks = np.array([bus.read_item(k, "Present Position") for k in range(len(bus.ids))], float)
    return units.angle(ticks)
