"""Setting up a new servo: the one servo on a port given its id and baud rate (EEPROM,
torque off), confirmed at the new id and rate, and what changed when it stops half way."""

from __future__ import annotations

import contextlib
from collections.abc import Callable
from contextlib import AbstractContextManager

from firmware_bridge import port as bridge_port
from firmware_bridge.bus_journal import SetupJournal, SetupRefused, SetupResult
from firmware_bridge.bus_rates import LOOK_ORDER, rate_text
from firmware_bridge.bus_scan import Found, ping_rates
from firmware_bridge.control_table import (
    BAUD_RATES,
    ControlTable,
    load_table,
    model_by_number,
    model_name,
)
from firmware_bridge.sdk import Port
from firmware_bridge.servo_bus import BusError, ServoBus, ServoRefused

# A critical section: inside it a stop request (SIGINT, SIGTERM) is recorded, not raised, so
# a change to a servo and its confirmation finish together; it yields the signals that came.
# The CLI passes its own; in-process callers get none.
Hold = Callable[[], AbstractContextManager[list[int]]]


def no_hold() -> AbstractContextManager[list[int]]:
    """A critical section that holds nothing (for callers that handle no signals)."""
    return contextlib.nullcontext([])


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
    p = bridge_port.open_port(port_name, rates[0], port)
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
