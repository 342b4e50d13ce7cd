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
from dataclasses import dataclass
from typing import Any

import numpy as np
from dynamixel_sdk import COMM_SUCCESS

from controller.config.schema import Bus, Config
from controller.errors import HardwareFault, InputError
from controller.interfaces import JointCommand, JointState
from controller.stroke.servo_model import PWM_FULL
from firmware_bridge.control_table import (
    ALERT,
    CURRENT_MODE,
    CURRENT_POSITION_MODE,
    HEALTH_ITEMS,
    ControlTable,
    health_problems,
)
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
from firmware_bridge.units import JointUnits

log = logging.getLogger("dynswim.bridge")  # -q, -v and run.log apply (controller.records.messages)

# What each cycle's one sync read returns, through the Indirect Data block: the servo's
# state (hardware error, torque, Bus Watchdog) and its present current/velocity/position.
STATUS_ITEMS = ("Hardware Error Status", "Torque Enable", "Bus Watchdog", "Present Current",
                "Present Velocity", "Present Position")  # fmt: skip
STATUS = np.dtype(
    [("hardware_error", "u1"), ("torque", "u1"), ("watchdog", "i1"), ("current", "<i2"),
     ("velocity", "<i4"), ("position", "<i4")]
)  # fmt: skip
WATCHDOG_TRIPPED = -1  # Bus Watchdog value once it has stopped the servo
TORQUE_ON_WINDOW_S = 0.2  # s of retrying torque-on (and its read-back) before it fails


@dataclass
class BusCounters:
    """What the bus did during a run (the summary's ``bus`` field)."""

    cycles: int = 0
    errors: int = 0
    retries: int = 0
    failed_cycles: int = 0
    overruns: int = 0  # ticks that started after their deadline
    missed_periods: int = 0  # control periods that passed with no tick at all
    cycle_time_s: float = 0.0
    max_gap_s: float = 0.0  # the longest time between the starts of two cycles
    max_silence_s: float = 0.0  # the longest time between two packets the host sent
    max_unheard_s: float = 0.0  # the longest time without a good cycle (armed)
    gap_budget_s: float = 0.0  # a longer silence, or time without a good cycle, stops the run

    def summary(self) -> dict[str, Any]:
        """Plain-data view, times in ms."""
        mean = self.cycle_time_s / self.cycles if self.cycles else 0.0
        return {
            "cycles": self.cycles,
            "errors": self.errors,
            "retries": self.retries,
            "failed_cycles": self.failed_cycles,
            "overruns": self.overruns,
            "missed_periods": self.missed_periods,
            "mean_cycle_ms": round(mean * 1000.0, 4),
            "max_tick_gap_ms": round(self.max_gap_s * 1000.0, 3),
            "max_silence_ms": round(self.max_silence_s * 1000.0, 3),
            "max_gap_ms": round(self.max_unheard_s * 1000.0, 3),
            "tick_gap_budget_ms": round(self.gap_budget_s * 1000.0, 3),
        }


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
        self._t0 = 0.0
        self._deadline = 0.0
        self._fails = 0
        self._last_good_s = 0.0  # clock time of the latest good read's start (armed)
        self._heard = 0  # in a failed streak: how many servos (in bus order) were heard
        self._last_tx = 0.0  # clock time when the latest packet went out
        self._silence_s = 0.0  # the longest time between two packets since the last good read
        self._last_read_start = 0.0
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
        margin = np.radians(config.bus.limit_margin_deg)
        self._guard_lo, self._guard_hi = self.units.lower - margin, self.units.upper + margin

    # -- Hardware ---------------------------------------------------------------------------

    def open(self) -> None:
        """Connect and configure every servo; torque stays off. Raises HardwareFault naming
        every missing or wrong servo, InputError for a bad port."""
        port = open_port(self.port_name, self.bus.baudrate, self._port_arg)
        self.servos = ServoBus(port, self.port_name, self.ids, self.units.tables, self.joints,
                               clock=self.clock, sleep=self.sleep)  # fmt: skip
        self.servos.tries, self.servos.patience_s = STARTUP_TRIES, STARTUP_PATIENCE_S
        latency = use_latency_timer(port, self.port_name, self._reply_latency_ms)
        self.info["latency_timer_ms"] = latency
        if latency is not None and latency != 1:
            log.warning("warning: %s", latency_advice(self.port_name, latency))
        firmware = self._check_servos()
        self.info["firmware"] = sorted(set(firmware))
        for k in range(len(self.ids)):
            self._write(k, "Torque Enable", 0)
            self._write(k, "Bus Watchdog", 0)  # also clears a watchdog error
        self._configure()
        for k in range(len(self.ids)):  # each cycle's read: status and present values at once
            self._servos().write_bytes(k, self._indirect, self._mapping, "Indirect Address")
        self._check_hardware_errors()
        self._fast = self._choose_fast_sync_read()
        self.info["fast_sync_read"] = self._fast
        self._writer = self.servos.sync_writer(
            "Goal Current" if self.mode == "host_pd" else "Goal Position"
        )
        self._last = self.refresh()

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
        self._t0 = self.clock()
        self._deadline = self._t0 + self.period
        self._last_tx, self._silence_s = self._t0, 0.0
        self._last_good_s, self._heard = self._t0, len(self.ids)  # the arming read was good
        self._last_read_start = 0.0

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
        t_start = self.clock()
        gap = t_start - self._last_read_start if self._armed and self._last_read_start else 0.0
        self.counters.max_gap_s = max(self.counters.max_gap_s, gap)
        self._last_read_start = t_start
        self._sent(t_start)
        state = self._read_once(False)
        if state is None:
            self._heard_from(self._missing)
            self.counters.retries += 1
            # in a failed streak, a Fast Sync Read cut short by a silent servo may not show
            # which it is; a plain one does (one reply per servo, in order)
            known = self._missing is not None or self._fails == 0
            self._sent(self.clock())
            state = self._read_once(False, fast=self._fast and known)
        self.counters.cycles += 1
        self.last_failed = state is None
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
                self._check_driven(self._silence_s)
            self._check_range(state.q, "stopping")
        self._check_link(t_start)
        if not self.last_failed:  # checked: the next read looks at what comes after it
            self._fails, self._heard, self._silence_s = 0, len(self.ids), 0.0
            if self._armed:
                self._last_good_s = t_start
        self.last_read_s = self.clock() - t_start
        self.counters.cycle_time_s += self.last_read_s
        return state

    def _heard_from(self, missing: int | None) -> None:
        """A failed read heard the servos before ``missing`` (None: none of them); over a
        failed streak, :attr:`_heard` is how many (in bus order) any of its reads heard."""
        if self._heard == len(self.ids):  # the cycle before was good: a streak begins
            self._heard = 0
        self._heard = max(self._heard, missing or 0)

    def _check_link(self, t_start: float) -> None:
        """The link budget: HardwareFault if the host sent nothing for longer than the budget
        (a stalled loop) or, since arming, went longer without a good cycle."""
        budget = self.counters.gap_budget_s
        where = (f"budget {budget * 1000:g} ms, bus.max_tick_gap_ms; watchdog "
                 f"{self.bus.watchdog_ms} ms")  # fmt: skip
        if self._silence_s > budget:
            waiting = self.info.get("failed_streak_waiting_for") if self._fails else None
            raise HardwareFault(
                f"the control loop stalled: the bus was silent for {self._silence_s * 1000:.0f} "
                f"ms ({where})"
                + (
                    f", in {self._fails} failed cycles waiting for servo {waiting}"
                    if waiting
                    else ""
                )
                + "; stopping"
            )
        if not self._armed:
            return
        now = self.clock() if self.last_failed else t_start
        unheard = now - self._last_good_s
        self.counters.max_unheard_s = max(self.counters.max_unheard_s, unheard)
        if unheard > budget:
            names = self._servo_names(range(self._heard, len(self.ids)))
            self.info["not_heard_from"] = names
            raise HardwareFault(
                f"bus: no good cycle for {unheard * 1000:.0f} ms ({where}): {self._fails} "
                "cycles in a row failed"
                + (f"; not heard from servo {', '.join(names)}" if names else "")
                + "; stopping"
            )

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
        self._sent(t_start)
        result = self.servos.guarded(self._writer.txPacket)
        self.last_write_s = self.clock() - t_start
        self.counters.cycle_time_s += self.last_write_s
        if result != COMM_SUCCESS:
            self.counters.errors += 1

    def _sent(self, t: float) -> None:
        """A packet goes out at ``t`` (clock s): the silence before it is measured
        (a host stalled anywhere, inside a transfer too, shows here)."""
        if self._armed:
            quiet = t - self._last_tx
            self._silence_s = max(self._silence_s, quiet)
            self.counters.max_silence_s = max(self.counters.max_silence_s, quiet)
        self._last_tx = t

    def wait(self) -> float:
        """Sleep to the next control deadline; return the time (s) since arming. Deadlines
        stay on the grid of the control period: a tick that starts late counts as an
        overrun, and every deadline that passed with no tick at all as a missed period."""
        now = self.clock()
        if now < self._deadline:
            self.sleep(self._deadline - now)
            self._deadline += self.period
        else:
            passed = int((now - self._deadline) / self.period)  # deadlines behind this one
            self.counters.overruns += 1
            self.counters.missed_periods += passed
            self._deadline += (passed + 1) * self.period
        return self._now()

    def close(self) -> None:
        """Torque off on every servo (retrying each, going on past failures); close the port.
        Safe before open() and twice."""
        servos = self.servos
        if servos is None:
            return
        self._armed = False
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

    def _check_servos(self) -> list[int]:
        """Ping every id; raise naming every missing or wrong servo. Returns firmware versions."""
        s = self._servos()
        problems, firmware = [], []
        for k, i in enumerate(self.ids):
            number = s.ping(k)
            want = self.units.tables[k]
            if number is None:
                problems.append(f"id {i} ({self.joints[k]}) does not answer")
                continue
            if number != want.model_number:
                problems.append(
                    f"id {i} ({self.joints[k]}) is model number {number}, "
                    f"config says {self.units.models[k]} ({want.model_number})"
                )
                continue
            firmware.append(self._read_item(k, "Firmware Version"))
        if problems:
            raise HardwareFault(
                f"servo check failed on {self.port_name} at {self.bus.baudrate} baud: "
                + "; ".join(problems)
                + f" (`dynswim bus scan --port {self.port_name}` lists what answers)"
            )
        return firmware

    def _configure(self) -> None:
        """EEPROM (written only where it differs) and RAM settings from the config."""
        # servo_pd runs current-based position control: the servo's own PID, with the current
        # (so the torque) capped by Goal Current; plain position mode would cap only the duty
        mode = CURRENT_MODE if self.mode == "host_pd" else CURRENT_POSITION_MODE
        for k in range(len(self.ids)):
            hinge = self.config.robot.hinges[k]
            assert hinge.servo is not None
            eeprom = {
                "Return Delay Time": 0,
                "Operating Mode": mode,
                "Min Position Limit": int(self._lo_ticks[k]),
                "Max Position Limit": int(self._hi_ticks[k]),
                "Current Limit": int(self._cur_limit_units[k]),
                "PWM Limit": int(PWM_FULL),
            }
            for name, value in eeprom.items():
                if self._read_item(k, name) != value:
                    self._write(k, name, value)
            p, i_gain, d = hinge.servo.position_gains
            if self.mode == "servo_pd":  # the current cap of current-based position control
                self._write(k, "Goal Current", int(self._cur_limit_units[k]))
            for name, value in (("Position P Gain", p), ("Position I Gain", i_gain),
                                ("Position D Gain", d), ("Profile Velocity", 0),
                                ("Profile Acceleration", 0),
                                ("Bus Watchdog", self.bus.watchdog_ms // 20)):  # fmt: skip
                self._write(k, name, value)

    def _choose_fast_sync_read(self) -> bool:
        """``on``/``off`` as configured; ``auto`` tries Fast Sync Read (not every firmware has
        it) and keeps it if every servo answered it, else plain Sync Read."""
        if self.bus.fast_sync_read != "auto":
            return self.bus.fast_sync_read == "on"
        for _ in range(STARTUP_TRIES):
            raw, _errors, _missing = self._servos().sync_read(
                self._read_start, self._read_length, True
            )
            if raw is not None:
                return True
        return False

    def _check_driven(self, silence: float) -> None:  # silence: s, the longest since a good read
        """HardwareFault naming every servo the latest read shows no longer driven: its Bus
        Watchdog tripped (it stopped its motor and refuses goals until the watchdog is reset)
        or its torque went off; so no run in which a servo stopped being driven ends ``ok``."""
        st = self._status
        assert st is not None
        tripped = st["watchdog"] == WATCHDOG_TRIPPED
        off = st["torque"] == 0
        if not (tripped.any() or off.any()):
            return
        names = self._servo_names
        if tripped.any():
            stopped = ", ".join(names(np.flatnonzero(tripped)))
            raise HardwareFault(
                f"the Bus Watchdog stopped servo {stopped}: the bus was silent for "
                f"{silence * 1000:.0f} ms (watchdog {self.bus.watchdog_ms} ms), so they stopped "
                "being driven; stopping"
            )
        raise HardwareFault(
            f"torque went off on servo {', '.join(names(np.flatnonzero(off)))} (a reboot or a "
            "power loss?), so they stopped being driven; stopping"
        )

    def _servo_names(self, ks: Any) -> list[str]:
        return [f"id {self.ids[k]} ({self.joints[k]})" for k in ks]

    def _check_hardware_errors(self) -> None:
        """Every servo fit to start: no hardware error, supply voltage and temperature sane
        (:func:`health_problems`)."""
        problems = []
        for k, i in enumerate(self.ids):
            values = {name: self._read_item(k, name) for name in HEALTH_ITEMS}
            for problem in health_problems(self._table(k), values, self.bus.supply_voltage):
                problems.append(f"id {i} ({self.joints[k]}): {problem}")
        if problems:
            raise HardwareFault(
                "servo not fit to start (a hardware error clears on reboot): " + "; ".join(problems)
            )

    # -- bus access -------------------------------------------------------------------------

    def _servos(self) -> ServoBus:
        if self.servos is None:
            raise HardwareFault("the bus is not open")
        return self.servos

    def _table(self, k: int) -> ControlTable:
        return self.units.tables[k]

    def _now(self) -> float:
        return self.clock() - self._t0 if self._armed else 0.0

    def _write(self, k: int, name: str, value: int) -> None:
        s = self._servos()
        before = s.retries
        try:
            s.write_item(k, name, value)
        finally:
            self.counters.retries += s.retries - before

    def _read_item(self, k: int, name: str) -> int:
        s = self._servos()
        before = s.retries
        try:
            return s.read_item(k, name)
        finally:
            self.counters.retries += s.retries - before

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
        block = np.ascontiguousarray(raw).view(STATUS)[:, 0]
        bad = np.flatnonzero((errors & ALERT) | block["hardware_error"])
        if bad.size:
            self._raise_hardware_error([int(k) for k in bad], block["hardware_error"])
        self._status = block
        u = self.units
        return JointState(
            self._now(),
            u.angle(block["position"].astype(float)),
            u.velocity(block["velocity"].astype(float)),
            u.torque(block["current"].astype(float)),
        )

    def _raise_hardware_error(self, alerts: list[int], bits: np.ndarray[Any, Any]) -> None:
        problems = []
        for k in alerts:
            i = self.ids[k]
            what = self._table(k).hardware_errors(int(bits[k])) if bits[k] else "alert bit set"
            problems.append(f"id {i} ({self.joints[k]}): {what}")
        raise HardwareFault("hardware error: " + "; ".join(problems))

    def bus_summary(self) -> dict[str, Any]:
        """The summary's ``bus`` field."""
        out = self.counters.summary()
        keep = ("fast_sync_read", "latency_timer_ms", "torque_off_unconfirmed",
                "failed_streak_waiting_for", "not_heard_from")  # fmt: skip
        out.update({k: v for k, v in self.info.items() if k in keep})
        out["control_mode"] = self.mode
        out["baudrate"] = self.bus.baudrate
        return out


def status_block(tables: tuple[ControlTable, ...], source: str) -> tuple[int, int, bytes]:
    """Where each cycle's read goes, from the control tables: (address of Indirect Address 1,
    address of Indirect Data 1, the Indirect Address entries to write there: one 2-byte
    address per byte of :data:`STATUS_ITEMS`). InputError if a model has no indirect
    addressing or the models disagree on the layout."""
    layouts = set()
    for t in tables:
        missing = [n for n in (*STATUS_ITEMS, "Indirect Address 1", "Indirect Data 1")
                   if n not in t.items]  # fmt: skip
        if missing:
            raise InputError(source, "servo.model", f"{t.model}: no {missing[0]} to read each "
                             "servo's status and present state in one sync read")  # fmt: skip
        sizes = tuple(t[n].size for n in STATUS_ITEMS)
        if sizes != (1, 1, 1, 2, 4, 4):  # as STATUS lays them out
            raise InputError(source, "servo.model", f"{t.model}: status item sizes {sizes}")
        addresses = [t[n].address + j for n in STATUS_ITEMS for j in range(t[n].size)]
        layouts.add((t["Indirect Address 1"].address, t["Indirect Data 1"].address,
                     b"".join(a.to_bytes(2, "little") for a in addresses)))  # fmt: skip
    if len(layouts) != 1:
        raise InputError(source, "servo.model", "models disagree on the status addresses")
    return layouts.pop()


class BusProbe:
    """Telemetry: each tick's bus time (the previous write and this read, ms) and whether the
    read failed (the tick kept the last good state)."""

    columns: tuple[str, ...] = ("bus_cycle_ms", "bus_failed")

    def __init__(self, bridge: DynamixelHardware) -> None:
        self.bridge = bridge

    def sample(self) -> list[float]:
        """Values for :attr:`columns`."""
        b = self.bridge
        return [round((b.last_read_s + b.last_write_s) * 1000.0, 4), float(b.last_failed)]
