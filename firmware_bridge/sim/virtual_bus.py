"""The virtual servo bus: Protocol 2.0 served by virtual servos, with fault injection.

:class:`VirtualBus` answers instruction packets as a bus of real servos would (status packets
in ID order, status return levels, return delay, broadcast, sync/bulk/fast reads, reg write
and action, reboot, factory reset). A plant moves the servos' shafts: :class:`FirstOrderPlant`
(ideal, for unit tests) here, the twin's physics for hardware-in-loop (wired by the CLI).
Transports are in :mod:`firmware_bridge.sim.transports`.
"""

from __future__ import annotations

import random
import threading
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, replace
from typing import Protocol

from controller.stroke.servo_model import RAD_PER_TICK, VELOCITY_UNIT
from firmware_bridge.control_table import (
    ALERT,
    CURRENT_POSITION_MODE,
    EXTENDED_POSITION_MODE,
    HW_OVERHEATING,
    HW_OVERLOAD,
    POSITION_MODE,
)
from firmware_bridge.sim.faults import FAULT_KINDS, Faults
from firmware_bridge.sim.protocol import (
    BROADCAST_ID,
    HEADER,
    STATUS,
    Err,
    Framer,
    Inst,
    Packet,
    crc16,
    status,
)
from firmware_bridge.sim.virtual_servo import VirtualServo

POSITION_MODES = (POSITION_MODE, EXTENDED_POSITION_MODE, CURRENT_POSITION_MODE)


@dataclass
class BusStats:
    """Counters of what the bus saw and did."""

    packets: int = 0
    crc_errors: int = 0
    replies: int = 0
    dropped: int = 0
    corrupted: int = 0


class Plant(Protocol):
    """What moves the shafts of the virtual servos."""

    def step(self, servos: Sequence[VirtualServo], now: float) -> None:
        """Advance the shafts to bus time ``now`` (s); called with the bus lock held."""


class VirtualBus:
    """Servos on one bus; every method is thread safe (one lock for the whole bus)."""

    def __init__(
        self,
        servos: Iterable[VirtualServo],
        faults: Faults | None = None,
        clock: Callable[[], float] = time.monotonic,
        fast_reads: bool = True,
    ) -> None:
        self.servos = {s.dxl_id: s for s in servos}
        self.fast_reads = fast_reads  # False: firmware without Fast Sync/Bulk Read (silent)
        self.faults = faults or Faults()
        self.clock = clock
        self.t0 = clock()
        self.lock = threading.RLock()
        self.stats = BusStats()
        self.vanished: set[int] = set()
        self._rng = random.Random(self.faults.seed)
        self._framer = Framer()

    @property
    def now(self) -> float:
        """Bus time (s) since the bus was made."""
        return self.clock() - self.t0

    # -- the wire ---------------------------------------------------------------------------

    def handle(self, data: bytes, baudrate: int | None = None) -> bytes:
        """Bytes from the host in, the status bytes the servos send back out.

        ``baudrate``: the host's line speed if the transport knows it; servos set to another
        rate do not hear the packet.
        """
        with self.lock:
            out = bytearray()
            for packet in self._framer.feed(data):
                out += self._dispatch(packet, baudrate)
        return bytes(out)

    @property
    def reply_delay_s(self) -> float:
        """How late replies leave (the slow-reply fault); transports apply it."""
        return self.faults.delay_s

    def tick(self, plant: Plant | None = None, host_waiting: bool = False) -> None:
        """Run scheduled faults, the plant and every servo's firmware checks at bus time;
        ``host_waiting``: host bytes are on the line, unread (see VirtualServo.tick)."""
        with self.lock:
            now = self.now
            self._apply_scheduled(now)
            alive = [s for i, s in self.servos.items() if i not in self.vanished]
            if plant is not None:
                plant.step(alive, now)
            for s in alive:
                s.tick(now, host_waiting)

    def servo(self, dxl_id: int) -> VirtualServo:
        """The servo with ``dxl_id`` (KeyError if there is none)."""
        return self.servos[dxl_id]

    # -- faults -----------------------------------------------------------------------------

    def set_faults(self, faults: Faults, offset_s: float = 0.0) -> None:
        """From now on, ``faults``: their scheduled times counted from bus time ``offset_s``
        (s), drop and corrupt drawn afresh from their seed."""
        with self.lock:
            self.faults = replace(
                faults,
                scheduled=[replace(f, at=f.at + offset_s) for f in faults.scheduled],
            )
            self._rng = random.Random(faults.seed)

    def inject(self, kind: str, dxl_id: int) -> None:
        """Make fault ``kind`` (vanish, overheat, overload) happen to ``dxl_id`` now."""
        with self.lock:
            s = self.servos[dxl_id]
            if kind == "vanish":
                self.vanished.add(dxl_id)
                s.set("Torque Enable", 0)  # unplugged: unpowered
            elif kind == "overheat":
                s.set("Present Temperature", s.get("Temperature Limit") + 5)
                s.raise_hardware_error(HW_OVERHEATING)
            elif kind == "overload":
                s.raise_hardware_error(HW_OVERLOAD)
            else:
                raise ValueError(f"unknown fault {kind!r}; one of {', '.join(FAULT_KINDS)}")

    def _apply_scheduled(self, now: float) -> None:
        due = [f for f in self.faults.scheduled if f.at <= now]
        for f in due:
            self.faults.scheduled.remove(f)
            self.inject(f.kind, f.dxl_id)

    # -- instruction handling ---------------------------------------------------------------

    def _listening(self, baudrate: int | None) -> dict[int, VirtualServo]:
        return {
            i: s
            for i, s in sorted(self.servos.items())
            if i not in self.vanished and (baudrate is None or s.baudrate == baudrate)
        }

    def _dispatch(self, p: Packet, baudrate: int | None) -> bytes:
        self.stats.packets += 1
        now = self.now
        here = self._listening(baudrate)
        if not p.crc_ok:
            self.stats.crc_errors += 1
            s = here.get(p.dxl_id)
            return self._reply(s, Err.CRC) if s is not None else b""
        if p.dxl_id == BROADCAST_ID:
            for s in here.values():
                s.heard(now)
            out = self._broadcast(p, here)
            if any(i != s.dxl_id for i, s in self.servos.items()):
                self._rekey()
            return out
        s = here.get(p.dxl_id)
        if s is None:
            return b""
        s.heard(now)
        reply = self._unicast(p, s)
        if s.dxl_id != p.dxl_id:  # a write of ID (7): from now on it answers to the new one
            self._rekey()
        return reply

    def _rekey(self) -> None:
        """Index the servos by their IDs again, after one changed its own."""
        moved = {i: s.dxl_id for i, s in self.servos.items() if s.dxl_id != i}
        self.servos = {s.dxl_id: s for s in self.servos.values()}
        self.vanished = {moved.get(i, i) for i in self.vanished}

    def _unicast(self, p: Packet, s: VirtualServo) -> bytes:
        inst, prm = p.instruction, p.params
        if inst == Inst.PING:
            return self._ping_reply(s)
        if inst == Inst.READ:
            if len(prm) != 4:
                return self._reply(s, Err.DATA_LENGTH, level=1)
            err, data = s.read(_u16(prm, 0), _u16(prm, 2))
            return self._reply(s, err, data, level=1)
        if inst in (Inst.WRITE, Inst.REG_WRITE):
            if len(prm) < 3:
                return self._reply(s, Err.DATA_LENGTH)
            answers = s.get("Status Return Level") >= 2  # as set when the packet arrived
            fn = s.write if inst == Inst.WRITE else s.reg_write
            sent_to = s.dxl_id  # the status of an ID write still comes from the old ID
            err = fn(_u16(prm, 0), prm[2:])
            return self._reply(s, err, level=0, dxl_id=sent_to) if answers else b""
        if inst == Inst.ACTION:
            return self._reply(s, s.action())
        if inst == Inst.REBOOT:
            reply = self._reply(s, Err.NONE)
            s.reboot()
            return reply
        if inst == Inst.FACTORY_RESET:
            option = prm[0] if prm else 0xFF
            if option not in (0x01, 0x02, 0xFF):
                return self._reply(s, Err.DATA_RANGE)
            if s.torque_on:
                return self._reply(s, Err.ACCESS)
            reply = self._reply(s, Err.NONE)
            s.factory_reset(keep_id=option in (0x01, 0x02), keep_baud=option == 0x02)
            return reply
        if inst == Inst.CLEAR:
            return self._reply(s, Err.NONE)
        return self._reply(s, Err.INSTRUCTION)

    def _broadcast(self, p: Packet, here: dict[int, VirtualServo]) -> bytes:
        inst, prm = p.instruction, p.params
        out = bytearray()
        if inst in (Inst.FAST_SYNC_READ, Inst.FAST_BULK_READ) and not self.fast_reads:
            return b""  # an unknown broadcast instruction: nobody answers
        if inst == Inst.PING:
            for s in here.values():
                out += self._ping_reply(s)
        elif inst == Inst.ACTION:
            for s in here.values():
                s.action()
        elif inst in (Inst.WRITE, Inst.REG_WRITE) and len(prm) >= 3:
            for s in here.values():  # a broadcast write reaches every servo; none answers
                (s.write if inst == Inst.WRITE else s.reg_write)(_u16(prm, 0), prm[2:])
        elif inst == Inst.FACTORY_RESET and prm and prm[0] in (0x01, 0x02):
            for s in here.values():  # broadcast "reset all" (0xFF) is ignored (e-manual)
                if not s.torque_on:
                    s.factory_reset(keep_id=True, keep_baud=prm[0] == 0x02)
        elif inst in (Inst.SYNC_WRITE, Inst.SYNC_READ, Inst.FAST_SYNC_READ) and len(prm) >= 4:
            address, length = _u16(prm, 0), _u16(prm, 2)
            if inst == Inst.SYNC_WRITE:
                step = 1 + length
                for k in range(4, len(prm) - step + 1, step):
                    target = here.get(prm[k])
                    if target is not None:
                        target.write(address, prm[k + 1 : k + step])
            else:
                reads = [(i, address, length) for i in prm[4:]]
                out += self._reads(reads, here, fast=inst == Inst.FAST_SYNC_READ)
        elif inst == Inst.BULK_WRITE:
            k = 0
            while k + 5 <= len(prm):
                dxl_id, address, length = prm[k], _u16(prm, k + 1), _u16(prm, k + 3)
                target = here.get(dxl_id)
                if target is not None:
                    target.write(address, prm[k + 5 : k + 5 + length])
                k += 5 + length
        elif inst in (Inst.BULK_READ, Inst.FAST_BULK_READ):
            reads = [
                (prm[k], _u16(prm, k + 1), _u16(prm, k + 3)) for k in range(0, len(prm) - 4, 5)
            ]
            out += self._reads(reads, here, fast=inst == Inst.FAST_BULK_READ)
        elif inst == Inst.REBOOT:
            for s in here.values():
                s.reboot()
        return bytes(out)

    def _reads(
        self, reads: list[tuple[int, int, int]], here: dict[int, VirtualServo], fast: bool
    ) -> bytes:
        """Each listed servo's data in list order; a fast read chains them into one packet
        that stops at the first servo that is not there."""
        if not fast:
            out = bytearray()
            for dxl_id, address, length in reads:
                s = here.get(dxl_id)
                if s is not None:
                    err, data = s.read(address, length)
                    out += self._reply(s, err, data, level=1)
            return bytes(out)
        entries: list[bytes] = []
        delays = []
        for dxl_id, address, length in reads:
            s = here.get(dxl_id)
            if s is None:
                break
            err, data = s.read(address, length)
            entries.append(bytes((self._error_byte(s, err), dxl_id)) + data)
            delays.append(s.get("Return Delay Time"))
        if not entries:
            return b""
        self._return_delay(max(delays))
        # Each servo appends its entry and the running CRC of the packet so far; the last
        # servo's CRC is therefore the packet's own CRC. Fast replies are not byte-stuffed.
        n = 1 + sum(len(e) + 2 for e in entries)
        packet = bytearray(HEADER + bytes((BROADCAST_ID, n & 0xFF, n >> 8, STATUS)))
        for e in entries:
            packet += e
            crc = crc16(packet)
            packet += bytes((crc & 0xFF, crc >> 8))
        return self._deliver(bytes(packet), count=len(entries))

    def _ping_reply(self, s: VirtualServo) -> bytes:
        model = s.get("Model Number")
        return self._reply(s, Err.NONE, bytes((model & 0xFF, model >> 8, s.firmware)), level=0)

    def _error_byte(self, s: VirtualServo, err: int) -> int:
        return int(err) | (ALERT if s.hardware_error else 0)

    def _reply(
        self,
        s: VirtualServo,
        err: int,
        data: bytes = b"",
        level: int = 2,
        dxl_id: int | None = None,
    ) -> bytes:
        """A status packet, if the servo's Status Return Level sends one for this level;
        ``dxl_id``: the ID it answers as (the one the instruction was sent to)."""
        if s.get("Status Return Level") < level:
            return b""
        self._return_delay(s.get("Return Delay Time"))
        answer_id = s.dxl_id if dxl_id is None else dxl_id
        return self._deliver(status(answer_id, self._error_byte(s, err), data))

    def _return_delay(self, units: int) -> None:
        if units > 0:
            time.sleep(units * 2e-6)

    def _deliver(self, packet: bytes, count: int = 1) -> bytes:
        """Apply the drop / corrupt faults to one outgoing status packet."""
        self.stats.replies += count
        if self.faults.drop and self._rng.random() < self.faults.drop:
            self.stats.dropped += 1
            return b""
        if self.faults.corrupt and self._rng.random() < self.faults.corrupt:
            self.stats.corrupted += 1
            k = self._rng.randrange(7, len(packet))
            flipped = bytearray(packet)
            flipped[k] ^= 0x5A
            return bytes(flipped)
        return packet


def _u16(b: bytes, k: int) -> int:
    return b[k] | (b[k + 1] << 8)


class FirstOrderPlant:
    """Ideal shafts for unit tests: in position mode the position follows the goal with time
    constant ``tau_s``; in current mode the shaft turns at ``rad_s_per_unit`` per current unit.
    Present Current echoes the goal current."""

    def __init__(self, tau_s: float = 0.02, ticks_per_s_per_unit: float = 2.0) -> None:
        self.tau_s = tau_s
        self.rate = ticks_per_s_per_unit
        self._last: float | None = None
        self._pos: dict[int, float] = {}

    def step(self, servos: Sequence[VirtualServo], now: float) -> None:
        """Move every driven shaft to bus time ``now`` (s)."""
        dt = 0.0 if self._last is None else max(0.0, now - self._last)
        self._last = now
        for s in servos:
            present = s.get("Present Position")
            pos = self._pos.get(s.dxl_id, float(present))
            if round(pos) != present:  # moved by someone else (a test, a reboot): follow it
                pos = float(present)
            vel = 0.0
            if s.output_enabled and s.get("Operating Mode") in POSITION_MODES:
                goal = s.get("Goal Position")
                alpha = 1.0 - pow(2.718281828459045, -dt / self.tau_s) if dt > 0 else 0.0
                new = pos + (goal - pos) * alpha
                vel = (new - pos) / dt if dt > 0 else 0.0
                pos = new
            elif s.output_enabled and s.current_mode:
                vel = s.get("Goal Current") * self.rate
                pos += vel * dt
            self._pos[s.dxl_id] = pos
            s.set("Present Position", round(pos))
            s.set("Present Velocity", round(vel * RAD_PER_TICK / VELOCITY_UNIT))
            if "Present Current" in s.table.items:
                s.set("Present Current", s.get("Goal Current") if s.output_enabled else 0)
