"""Servos on one port, by joint: item reads and writes with retries, sync reads and writes,
torque off with retries. The bridge's run and the read-only bus tools (``bus check``,
``poses record``) talk to the servos through this one class; a transfer that does not get
through raises :class:`BusError`, naming the servo and the item."""

from __future__ import annotations

import contextlib
import time
from collections.abc import Callable, Iterator, Sequence
from typing import Any

import numpy as np
from dynamixel_sdk import COMM_SUCCESS, GroupSyncWrite, PacketHandler
from dynamixel_sdk.robotis_def import BROADCAST_ID

from controller.errors import HardwareFault
from firmware_bridge.control_table import ALERT, ControlTable
from firmware_bridge.sdk import Packets, Port, SyncWriter

TRIES = 2  # transfers per item read or write in the run (one retry)
STARTUP_TRIES = 5  # at start-up: as much loss as the loop rides through must not stop it
STARTUP_PATIENCE_S = 0.5  # at start-up each transfer is also retried for this long (s)
TORQUE_OFF_TRIES = 3
ROUND_PAUSE_S = 0.002  # s between two rounds of torque-off retries (a dead port fails at once)


class BusError(HardwareFault):
    """A transfer on the servo bus did not get through: no reply, a damaged reply, or the
    port itself failed (USB unplugged). Ends a run ``failed``; a bus tool exits 1."""


class ServoRefused(HardwareFault):
    """A servo answered a write with an error (the value is out of range, EEPROM is locked)."""


class ServoBus:
    """The servos ``ids`` (with control ``tables``, named ``joints``) on ``port``.

    ``retries`` counts every transfer tried again; ``tries`` is how many transfers an item
    read or write gets unless told, and ``patience_s`` how long (s of ``clock``) it is
    retried at the least (start-up: a loaded host or a noisy line is ridden out, whatever
    the reply timeout). ``k`` arguments index the servos in joint order."""

    def __init__(
        self,
        port: Port,
        port_name: str,
        ids: Sequence[int],
        tables: Sequence[ControlTable],
        joints: Sequence[str],
        packets: Packets | None = None,
        clock: Callable[[], float] = time.monotonic,
        sleep: Callable[[float], None] = time.sleep,
    ) -> None:
        self.port = port
        self.clock = clock
        self.sleep = sleep
        self.patience_s = 0.0
        self.port_name = port_name
        self.ids = tuple(ids)
        self.tables = tuple(tables)
        self.joints = tuple(joints)
        self.ph: Packets = packets if packets is not None else PacketHandler(2.0)
        self.retries = 0
        self.tries = TRIES
        self._ids_bytes = bytes(self.ids)

    def name(self, k: int) -> str:
        """``id 3 (elbow_l)``: how messages name servo ``k``."""
        return f"id {self.ids[k]} ({self.joints[k]})"

    def guarded(self, fn: Any, *args: Any) -> Any:
        """Call ``fn``; a port that fails at the OS level (USB unplugged) is a BusError."""
        try:
            return fn(*args)
        except OSError as exc:  # serial.SerialException included
            self.port.is_using = False
            raise BusError(f"port {self.port_name} failed: {exc}") from exc

    def _attempts(self, tries: int) -> Iterator[int]:
        """0, 1, 2, ...: at least ``tries`` attempts, and for :attr:`patience_s`."""
        t0, n = self.clock(), 0
        while n < tries or self.clock() - t0 < self.patience_s:
            if n:
                self.retries += 1
            yield n
            n += 1

    # -- one servo ---------------------------------------------------------------------------

    def ping(self, k: int, tries: int | None = None) -> int | None:
        """Model number of servo ``k``, None if it does not answer in ``tries`` pings."""
        for _ in self._attempts(self.tries if tries is None else tries):
            number, result, _ = self.guarded(self.ph.ping, self.port, self.ids[k])
            if result == COMM_SUCCESS:
                return int(number)
        return None

    def read_item(self, k: int, name: str, tries: int | None = None) -> int:
        """Item ``name`` of servo ``k`` (signed items sign-extended); BusError after
        ``tries`` failed transfers."""
        it = self.tables[k][name]
        result = COMM_SUCCESS
        for _ in self._attempts(self.tries if tries is None else tries):
            data, result, _err = self.guarded(
                self.ph.readTxRx, self.port, self.ids[k], it.address, it.size
            )
            if result == COMM_SUCCESS and len(data) == it.size:
                return int.from_bytes(bytes(data), "little", signed=it.signed)
        raise BusError(
            f"servo {self.name(k)}: reading {name} failed: {self.ph.getTxRxResult(result)}"
        )

    def write_item(self, k: int, name: str, value: int, tries: int | None = None) -> None:
        """Write item ``name`` of servo ``k`` and check the reply: BusError after ``tries``
        failed transfers, ServoRefused if the servo answers with an error (its alert bit, a
        hardware error, is not a refusal)."""
        it = self.tables[k][name]
        self.write_bytes(k, it.address, int(value).to_bytes(it.size, "little", signed=value < 0),
                         f"{name}={value}", tries)  # fmt: skip

    def write_bytes(
        self, k: int, address: int, data: bytes, what: str, tries: int | None = None
    ) -> None:
        """Write raw ``data`` at ``address`` of servo ``k`` (see :meth:`write_item`)."""
        result, err = COMM_SUCCESS, 0
        for _ in self._attempts(self.tries if tries is None else tries):
            result, err = self.guarded(
                self.ph.writeTxRx, self.port, self.ids[k], address, len(data), list(data)
            )
            if result == COMM_SUCCESS:
                break
        if result != COMM_SUCCESS:
            raise BusError(
                f"servo {self.name(k)}: writing {what} failed: {self.ph.getTxRxResult(result)}"
            )
        if err & ~ALERT:
            raise ServoRefused(
                f"servo {self.name(k)}: writing {what} refused: {self.ph.getRxPacketError(err)}"
            )

    # -- every servo -------------------------------------------------------------------------

    def sync_writer(self, item: str) -> SyncWriter:
        """A sync write of item ``item`` to every servo, parameters zeroed."""
        it = self.tables[0][item]
        writer: SyncWriter = GroupSyncWrite(self.port, self.ph, it.address, it.size)
        for i in self.ids:
            writer.addParam(i, [0] * it.size)
        return writer

    def sync_read(
        self, address: int, length: int, fast: bool
    ) -> tuple[np.ndarray[Any, Any] | None, np.ndarray[Any, Any] | None, int | None]:
        """One (Fast) Sync Read of ``length`` bytes at ``address`` from every servo.

        Returns ``(data, errors, missing)``: data an (n, length) uint8 array in joint order and
        each servo's status error byte, or ``(None, None, k)`` when the transfer failed, ``k``
        the first servo whose answer did not arrive if the reply shows it (else None)."""
        port, ph, ids = self.port, self.ph, self.ids
        n = len(ids)
        result = self.guarded(ph.syncReadTx, port, address, length, list(ids), n, fast)
        if result != COMM_SUCCESS:
            port.is_using = False
            return None, None, None
        if fast:
            stride = 2 + length + 2  # error, id, data, CRC
            size = stride * n
            data, result, _ = self.guarded(ph.fastSyncReadRx, port, BROADCAST_ID, size)
            got = bytes(data)
            if result != COMM_SUCCESS or len(got) < size - 2:
                # a chain cut short: the servos that answered are there, in order
                return None, None, self._first_missing(got[1::stride]) if got else None
            raw = (got + b"\x00\x00")[:size]  # the last CRC may be cut off
            if raw[1::stride] != self._ids_bytes:
                return None, None, self._first_missing(raw[1::stride])
            table = np.frombuffer(raw, dtype=np.uint8).reshape(n, stride)
            return table[:, 2 : 2 + length], table[:, 0], None
        out = np.zeros((n, length), dtype=np.uint8)
        errors = np.zeros(n, dtype=np.uint8)
        for k, i in enumerate(ids):
            data, result, err = self.guarded(ph.readRx, port, i, length)
            if result != COMM_SUCCESS or len(data) != length:
                port.is_using = False
                return None, None, k
            errors[k] = err
            out[k] = data
        return out, errors, None

    def _first_missing(self, answered: bytes) -> int | None:
        for k, i in enumerate(self.ids):
            if k >= len(answered) or answered[k] != i:
                return k
        return None

    def torque_off(
        self, tries: int = TORQUE_OFF_TRIES, broadcast: bool = True, window_s: float = 0.0
    ) -> list[int]:
        """Torque Enable 0 on every servo: first one broadcast packet (every servo at once,
        if they share the address), then each servo confirmed, in rounds over those not yet
        confirmed, at least ``tries`` rounds and for ``window_s`` (s of ``clock``: a bus
        back from a short outage is still turned off), going on past failures (a lost port
        included). Returns the ids that did not confirm."""
        port, ph = self.port, self.ph
        port.is_using = False  # an interrupted SDK call leaves the port marked busy
        addresses = {t["Torque Enable"].address for t in self.tables}
        if broadcast and len(addresses) == 1:
            with contextlib.suppress(Exception):  # the confirmed writes below report
                ph.write1ByteTxOnly(port, BROADCAST_ID, next(iter(addresses)), 0)
            port.is_using = False
        pending = list(range(len(self.ids)))
        t0, rounds = self.clock(), 0
        while pending and (rounds < tries or self.clock() - t0 < window_s):
            if rounds >= tries:
                self.sleep(ROUND_PAUSE_S)
            rounds += 1
            still = []
            for k in pending:
                address = self.tables[k]["Torque Enable"].address
                try:
                    result, _err = ph.write1ByteTxRx(port, self.ids[k], address, 0)
                except Exception:  # a dead port: try the rest, report them
                    result = -1
                if result != COMM_SUCCESS:
                    port.is_using = False
                    still.append(k)
            pending = still
        return [self.ids[k] for k in pending]
