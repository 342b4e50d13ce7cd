"""The Dynamixel bridge: :class:`controller.interfaces.Hardware` on the official dynamixel-sdk.

Start-up (``open``), all with torque off: open the port, check the USB latency timer, ping
every configured servo and compare model numbers, turn torque off, write Return Delay Time 0,
the operating mode, position and current limits, the servo PID gains and the Bus Watchdog,
and refuse to go on if any servo reports a hardware error. ``arm`` then holds every servo
where it stands and enables torque. Each tick is one sync read of the contiguous present
current/velocity/position block (Fast Sync Read where the firmware has it) and one sync
write of goal current (host PD) or goal position (servo PD). ``close`` turns torque off on
every servo, going on through failures, and is safe to call at any time and twice.
"""

from __future__ import annotations

import contextlib
import logging
import struct
import time
from collections.abc import Callable
from typing import Any

import numpy as np
from dynamixel_sdk import COMM_SUCCESS

from controller.config.schema import Bus, Config
from controller.errors import HardwareFault, InputError
from controller.interfaces import JointCommand, JointState
from firmware_bridge.bus_counters import BusCounters, BusProbe
from firmware_bridge.control_table import ControlTable
from firmware_bridge.link import LinkClock, retry_outlasts_budget
from firmware_bridge.port import (
    DEFAULT_LATENCY_MS,
    latency_advice,
    open_port,
    use_latency_timer,
)
from firmware_bridge.sdk import Port, SyncWriter
from firmware_bridge.servo_bus import (
    STARTUP_PATIENCE_S,
    STARTUP_TRIES,
    TRIES,
    BusError,
    ServoBus,
)
from firmware_bridge.startup import (
    check_hardware_errors,
    check_servos,
    choose_fast_sync_read,
    configure,
)
from firmware_bridge.status import check_driven, decode_status, status_block
from firmware_bridge.units import JointUnits

__all__ = ["BusCounters", "BusProbe", "DynamixelHardware"]  # BusProbe: where backends find it

log = logging.getLogger("dynswim.bridge")  # -q, -v and run.log apply (controller.records.messages)

TORQUE_ON_WINDOW_S = 0.2  # s of retrying torque-on (and its read-back) before it fails


class DynamixelHardware:
    """The tank robot (or the mock bus) through the official SDK; SI at its interface.

    This class holds the safety sequence (what is checked and written, in which order, and
    what stops a run); the transfers themselves are :class:`ServoBus`'s. ``clock`` (s, any
    origin, increasing) and ``sleep`` (s) time the ticks: the deadlines, the tick gaps and
    the bus's silences (tests pass a virtual clock). ``reply_latency_ms`` sizes the reply
    timeouts of a port with no USB latency timer to read (a pty)."""

    def __init__(
        self,
        config: Config,
        source: str,
        port_name: str | None = None,
        port: Port | None = None,
        clock: Callable[[], float] = time.perf_counter,
        sleep: Callable[[float], None] = time.sleep,
        reply_latency_ms: float = DEFAULT_LATENCY_MS,
    ) -> None:
        if config.bus is None:
            raise InputError(source, "bus", "the robot has no servo bus")
        self.config = config
        self.clock = clock
        self.sleep = sleep
        self.bus: Bus = config.bus
        self.source = source
        self.port_name = port_name or config.bus.port
        self.joints: tuple[str, ...] = config.robot.hinge_names
        try:
            self.units = JointUnits.from_config(config)
        except KeyError as exc:
            raise InputError(source, "servo.model", str(exc.args[0])) from None
        self.ids = self.units.ids
        self.mode = config.bus.control_mode
        self.period = 1.0 / config.control.rate_hz
        self.counters = BusCounters()
        self.last_read_s = self.last_write_s = 0.0  # s, the latest tick's transfers
        self.last_failed = False
        self.info: dict[str, Any] = {}
        self._port_arg = port
        self._reply_latency_ms = reply_latency_ms
        self.servos: ServoBus | None = None
        self._writer: SyncWriter | None = None
        self._fast = False
        self._armed = False
        self._last: JointState | None = None
        self._fails = 0
        self._heard = 0  # in a failed streak: how many servos (in bus order) were heard
        self._status: np.ndarray[Any, Any] | None = None  # the latest cycle's STATUS rows
        self._torque_asked = False  # a Torque Enable 1 was sent (so close must confirm off)
        self._missing: int | None = None  # the servo the latest failed read waited for
        hs = config.robot.hinges
        self._torque_limit = np.array([h.torque_limit for h in hs])
        self._cur_limit_units = np.round(
            self._torque_limit / self.units.torque_constant / self.units.amp_per_unit
        )
        self._lo_ticks, self._hi_ticks = self.units.limit_ticks()
        self._indirect, self._read_start, self._mapping = status_block(self.units.tables, source)
        self._read_length = len(self._mapping) // 2
        budget_ms = config.bus.max_tick_gap_ms
        self.counters.gap_budget_s = (
            budget_ms if budget_ms is not None else config.bus.watchdog_ms / 2
        ) / 1000.0
        self.link = LinkClock(self.period, self.counters, config.bus.watchdog_ms, clock, sleep)
        margin = np.radians(config.bus.limit_margin_deg)
        self._guard_lo, self._guard_hi = self.units.lower - margin, self.units.upper + margin

    # -- Hardware ---------------------------------------------------------------------------

    def open(self) -> None:
        """Connect and configure every servo; torque stays off. Raises HardwareFault naming
        every missing or wrong servo, InputError for a bad port."""
        port = open_port(self.port_name, self.bus.baudrate, self._port_arg)
        servos = ServoBus(port, self.port_name, self.ids, self.units.tables, self.joints,
                          clock=self.clock, sleep=self.sleep)  # fmt: skip
        self.servos = servos
        servos.tries, servos.patience_s = STARTUP_TRIES, STARTUP_PATIENCE_S
        try:
            latency = use_latency_timer(port, self.port_name, self._reply_latency_ms)
            self.info["latency_timer_ms"] = latency
            if latency is not None and latency != 1:
                log.warning("warning: %s", latency_advice(self.port_name, latency))
            self._warn_if_a_retry_outlasts_the_budget(port)
            firmware = check_servos(servos, self.units, self.bus)
            self.info["firmware"] = sorted(set(firmware))
            for k in range(len(self.ids)):
                servos.write_item(k, "Torque Enable", 0)
                servos.write_item(k, "Bus Watchdog", 0)  # also clears a watchdog error
            configure(servos, self.config, self.units, self._lo_ticks, self._hi_ticks,
                      self._cur_limit_units)  # fmt: skip
            for k in range(len(self.ids)):  # each cycle's read: status and present values at once
                servos.write_bytes(k, self._indirect, self._mapping, "Indirect Address")
            check_hardware_errors(servos, self.units, self.bus)
            self._fast = choose_fast_sync_read(servos, self.bus, self._read_start,
                                               self._read_length)  # fmt: skip
        finally:
            self.counters.retries += servos.retries  # the transfers start-up tried again
        self.info["fast_sync_read"] = self._fast
        self._writer = servos.sync_writer(
            "Goal Current" if self.mode == "host_pd" else "Goal Position"
        )
        self._last = self.refresh()

    def _warn_if_a_retry_outlasts_the_budget(self, port: Port) -> None:
        latency = getattr(port, "latency_ms", None)
        problem = retry_outlasts_budget(latency, self.counters.gap_budget_s)
        if problem is not None:
            log.warning("warning: %s: %s", self.port_name, problem)

    def refresh(self) -> JointState:
        """Re-read the present state (after open, before arm), retried as start-up is;
        HardwareFault if it fails."""
        for _ in range(STARTUP_TRIES - 1):
            state = self._read_once(False)
            if state is not None:
                break
            self.counters.retries += 1
        else:
            state = self._read_once(True)
        assert state is not None
        self._last = state
        return state

    def arm(self) -> None:
        """Hold every servo where it stands, then enable torque on all (or none). Refuses if
        a joint stands outside its range (torque would snap it back)."""
        if self.servos is None or self._last is None:
            raise HardwareFault("arm() before open()")
        self._check_range(self.refresh().q, "move it by hand into range before arming")
        if self.mode == "host_pd":
            self.write(JointCommand("torque", np.zeros(len(self.ids))))
        else:
            self.write(JointCommand("position", self._last.q))
        self._torque_asked = True
        try:
            self._torque_on()
        except HardwareFault:
            self.close()
            raise
        self._servos().tries, self._servos().patience_s = TRIES, 0.0
        self._armed = True
        self.link.arm()
        self._heard = len(self.ids)  # the arming read was good

    def read(self) -> JointState:
        """One sync read of every servo; failed cycles keep the last good state, within the
        link budget.

        The read returns each servo's Hardware Error Status, Torque Enable and Bus Watchdog
        with its present values, so every cycle checks, with no second transfer: a servo the
        Bus Watchdog stopped, or whose torque went off, stops the run naming the servos; so
        do a hardware error, a joint beyond its range by more than ``bus.limit_margin_deg``,
        and the link budget (``bus.max_tick_gap_ms``, in time): the host silent for longer
        (a stalled loop), or no good cycle for longer (failed cycles ridden out until then),
        naming the servos not heard from."""
        t_start = self.link.read_started()
        state = self._read_once(False)
        if state is None:
            self._heard_from(self._missing)
            self.counters.retries += 1
            # in a failed streak, a Fast Sync Read cut short by a silent servo may not show
            # which it is; a plain one does (one reply per servo, in order)
            known = self._missing is not None or self._fails == 0
            self.link.sent(self.clock())
            state = self._read_once(False, fast=self._fast and known)
        self.counters.cycles += 1
        self.last_failed = state is None
        waiting = None
        if state is None:
            self._heard_from(self._missing)
            self._fails += 1
            self.counters.failed_cycles += 1
            waiting = None if self._missing is None else self._servo_names([self._missing])[0]
            self.info["failed_streak_waiting_for"] = waiting
            assert self._last is not None
            state = JointState(self._now(), self._last.q, self._last.dq, self._last.effort)
        else:
            self._last = state
            if self._armed:
                self._check_driven(self.link.silence_s)
            self._check_range(state.q, "stopping")
        if waiting is None and self._fails:  # a good read ends a streak: name what it waited for
            waiting = self.info.get("failed_streak_waiting_for")
        self.link.check(t_start, self.last_failed, self._fails, waiting, self._not_heard)
        if not self.last_failed:  # checked: the next read looks at what comes after it
            self._fails, self._heard = 0, len(self.ids)
        self.last_read_s = self.clock() - t_start
        self.counters.cycle_time_s += self.last_read_s
        return state

    def _heard_from(self, missing: int | None) -> None:
        """A failed read heard the servos before ``missing`` (None: none of them); over a
        failed streak, :attr:`_heard` is how many (in bus order) any of its reads heard."""
        if self._heard == len(self.ids):  # the cycle before was good: a streak begins
            self._heard = 0
        self._heard = max(self._heard, missing or 0)

    def _not_heard(self) -> list[str]:
        """The servos the failed streak never heard from (they are put in the summary)."""
        names = self._servo_names(range(self._heard, len(self.ids)))
        self.info["not_heard_from"] = names
        return names

    def write(self, cmd: JointCommand) -> None:
        """Sync-write goal currents (from torques, N·m) or goal positions (rad), clamped to
        the torque and joint limits of the config."""
        if self._writer is None or self.servos is None:
            raise HardwareFault("write() before open()")
        if cmd.mode == "torque":
            if self.mode != "host_pd":
                raise HardwareFault("torque command on a bus in servo_pd mode")
            tau = np.clip(cmd.values, -self._torque_limit, self._torque_limit)
            raw = np.clip(
                self.units.current_units(tau), -self._cur_limit_units, self._cur_limit_units
            )
            size = 2
        else:
            if self.mode != "servo_pd":
                raise HardwareFault("position command on a bus in host_pd mode")
            raw = np.clip(self.units.ticks(cmd.values), self._lo_ticks, self._hi_ticks)
            size = 4
        packed = struct.pack(
            f"<{len(self.ids)}{'h' if size == 2 else 'i'}", *raw.astype(int).tolist()
        )
        for k, i in enumerate(self.ids):
            self._writer.changeParam(i, list(packed[k * size : (k + 1) * size]))
        t_start = self.clock()
        self.link.sent(t_start)
        result = self.servos.guarded(self._writer.txPacket)
        self.last_write_s = self.clock() - t_start
        self.counters.cycle_time_s += self.last_write_s
        if result != COMM_SUCCESS:
            self.counters.errors += 1

    def wait(self) -> float:
        """Sleep to the next control deadline; the time (s) since arming (see
        :meth:`LinkClock.wait`: late ticks and missed periods are counted)."""
        return self.link.wait()

    def close(self) -> None:
        """Torque off on every servo (retrying each, going on past failures); close the port.
        Safe before open() and twice."""
        servos = self.servos
        if servos is None:
            return
        self._armed = False
        self.link.disarm()
        # once torque was asked for, a bus back from an outage within the watchdog's time is
        # still turned off (past it the servos' own watchdog has stopped them)
        window = self.bus.watchdog_ms / 1000.0 if self._torque_asked else 0.0
        failed = servos.torque_off(window_s=window)
        if self._torque_asked:  # else torque was never on: nothing to confirm or warn about
            if failed:
                log.warning("warning: could not confirm torque off on servo id %s; their Bus "
                            "Watchdog stops them", ", ".join(map(str, failed)))  # fmt: skip
            self.info["torque_off_unconfirmed"] = failed
        with contextlib.suppress(Exception):  # closing a dead port: nothing more to do
            servos.port.closePort()
        self.servos = None

    # -- checks -----------------------------------------------------------------------------

    def _torque_on(self) -> None:
        """Torque Enable 1 on every servo in one sync write (all at once: none waits, its
        watchdog running, while the others are asked), confirmed by the status read; sent
        again to those still off (each packet feeds the watchdogs of those already on), at
        least :data:`STARTUP_TRIES` times and for :data:`TORQUE_ON_WINDOW_S` of bus time, so
        a loaded host or a noisy line is ridden out. The fault says whether the servos
        answered and stayed off, or could not be read back at all."""
        s = self._servos()
        writer = s.sync_writer("Torque Enable")
        for i in self.ids:
            writer.changeParam(i, [1])
        off = np.ones(len(self.ids), dtype=bool)
        heard = False
        t0 = self.clock()
        attempt = 0
        while attempt < STARTUP_TRIES or self.clock() - t0 < TORQUE_ON_WINDOW_S:
            if attempt:
                self.counters.retries += 1
            attempt += 1
            s.guarded(writer.txPacket)
            if self._read_once(False) is not None:
                assert self._status is not None
                heard = True
                off = self._status["torque"] != 1
                if not off.any():
                    return
        if not heard:
            raise HardwareFault(
                f"could not confirm torque on: {attempt} status reads in "
                f"{(self.clock() - t0) * 1000:.0f} ms failed (all turned off again)"
            )
        names = ", ".join(self._servo_names(np.flatnonzero(off)))
        raise HardwareFault(f"torque did not go on on servo {names} after {attempt} tries "
                            "(all turned off again)")  # fmt: skip

    def _check_range(self, q: np.ndarray[Any, Any], then: str) -> None:
        if (q >= self._guard_lo).all() and (q <= self._guard_hi).all():
            return
        out = np.flatnonzero((q < self._guard_lo) | (q > self._guard_hi))
        if out.size:
            k = int(out[0])
            lo, hi = self.config.robot.hinges[k].range_deg
            raise HardwareFault(
                f"joint {self.joints[k]} (id {self.ids[k]}) at {np.degrees(q[k]):.1f} deg, "
                f"outside its range [{lo:g}, {hi:g}] by more than {self.bus.limit_margin_deg:g} "
                f"deg; {then}"
            )

    def _check_driven(self, silence: float) -> None:  # silence: s, the longest since a good read
        """HardwareFault naming every servo the latest read shows no longer driven (see
        :func:`firmware_bridge.status.check_driven`)."""
        assert self._status is not None
        check_driven(self._status, self._servo_names, silence, self.bus.watchdog_ms)

    def _servo_names(self, ks: Any) -> list[str]:
        return [f"id {self.ids[k]} ({self.joints[k]})" for k in ks]

    # -- bus access -------------------------------------------------------------------------

    def _servos(self) -> ServoBus:
        if self.servos is None:
            raise HardwareFault("the bus is not open")
        return self.servos

    def _table(self, k: int) -> ControlTable:
        return self.units.tables[k]

    def _now(self) -> float:
        return self.link.now()

    def _read_once(self, strict: bool, fast: bool | None = None) -> JointState | None:
        """One sync read (Fast Sync Read if ``fast``, default as chosen at start-up); None
        (counted) on a communication error, HardwareFault on a servo reporting a hardware
        error (or, if ``strict``, on any failure)."""
        raw, errors, self._missing = self._servos().sync_read(
            self._read_start, self._read_length, self._fast if fast is None else fast
        )
        if raw is None or errors is None:
            self.counters.errors += 1
            if strict:
                raise BusError(f"sync read of the present state failed on {self.port_name}")
            return None
        self._status, q, dq, effort = decode_status(raw, errors, self.units, self.joints)
        return JointState(self._now(), q, dq, effort)

    def bus_summary(self) -> dict[str, Any]:
        """The summary's ``bus`` field."""
        out = self.counters.summary()
        keep = ("fast_sync_read", "latency_timer_ms", "torque_off_unconfirmed",
                "failed_streak_waiting_for", "not_heard_from")  # fmt: skip
        out.update({k: v for k, v in self.info.items() if k in keep})
        out["control_mode"] = self.mode
        out["baudrate"] = self.bus.baudrate
        return out
