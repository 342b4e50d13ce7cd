"""``bus scan``: every servo on a port (or on every adapter plugged in), across baud rates,
and how it is said (lines or JSON)."""

from __future__ import annotations

import json

from controller.app.chores.ports import adapter_ports, given_port
from controller.errors import InputError
from firmware_bridge.bus_rates import ALL_RATES
from firmware_bridge.bus_scan import Found, scan

Sighting = tuple[str, Found]  # the port a servo answered on, and the servo


def scan_rates(bauds: list[int] | None) -> tuple[int, ...]:
    """The rates (bps) to scan: ``bauds`` (``--baud``), or every X-series rate; InputError
    for one a servo does not take."""
    rates = tuple(bauds) if bauds else ALL_RATES
    bad = [r for r in rates if r not in ALL_RATES]
    if bad:
        raise InputError("argument", "baud", f"{bad[0]} is not a Dynamixel baud rate")
    return rates


def find_servos(port: str | None, bauds: list[int] | None) -> tuple[list[str], list[Sighting]]:
    """The ports scanned (``port``, else every adapter found, said on stderr) and every servo
    that answered on them at ``bauds`` (bps); HardwareFault when a port fails."""
    rates = scan_rates(bauds)
    given = given_port(port)
    ports = [given] if given is not None else adapter_ports("bus scan")
    return ports, [(p, f) for p in ports for f in scan(p, rates)]


def scan_json(found: list[Sighting]) -> str:
    """The servos found as one JSON list (a line)."""
    rows = [
        {
            "port": port,
            "baudrate": f.baudrate,
            "id": f.dxl_id,
            "model": f.model,
            "model_number": f.model_number,
            "firmware": f.firmware,
        }
        for port, f in found
    ]
    return json.dumps(rows)


def scan_lines(ports: list[str], found: list[Sighting]) -> list[str]:
    """One line per servo found, then a count per port."""
    lines = []
    for port in ports:
        here = [f for p, f in found if p == port]
        for f in here:
            lines.append(
                f"{f.baudrate:>8} baud  id {f.dxl_id:>3}  {f.model:<14} "
                f"(model number {f.model_number}, firmware {f.firmware})"
            )
        lines.append(f"{len(here)} servo(s) on {port}")
    return lines
