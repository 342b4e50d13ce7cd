"""Scanning a port: broadcast pings across baud rates, and the servos that answer."""

from __future__ import annotations

from dataclasses import dataclass

from dynamixel_sdk import COMM_SUCCESS, PacketHandler

from firmware_bridge import port as bridge_port
from firmware_bridge.bus_rates import SCAN_RATES
from firmware_bridge.control_table import model_by_number, model_name
from firmware_bridge.sdk import Packets, Port
from firmware_bridge.servo_bus import BusError


@dataclass(frozen=True)
class Found:
    """A servo that answered a broadcast ping (at ``baudrate``, bps)."""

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
    """Broadcast-ping at each baud rate (bps); every servo that answers, by rate then id."""
    p = bridge_port.open_port(port_name, rates[0], port)
    try:
        return ping_rates(p, rates)
    finally:
        p.closePort()


def ping_rates(p: Port, rates: tuple[int, ...]) -> list[Found]:
    """Broadcast-ping at each of ``rates`` (bps) on the open port ``p`` (left at the last
    rate); every servo that answers, by rate then id."""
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
