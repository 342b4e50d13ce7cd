"""Virtual buses for the bridge tests: in process (fast), on a virtual clock (the ``mock``
backend, deterministic) or on a pty (a real serial client)."""

from __future__ import annotations

import functools
import subprocess
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest

from controller.config.robot import Hinge, ServoMap
from controller.config.schema import Bus, Config, load_config
from firmware_bridge.bridge import DynamixelHardware
from firmware_bridge.port import BridgePort
from firmware_bridge.sim.faults import Faults
from firmware_bridge.sim.transports import InProcessPort
from firmware_bridge.sim.virtual_bus import FirstOrderPlant, VirtualBus
from firmware_bridge.sim.virtual_robot import virtual_bus

REPO = Path(__file__).resolve().parent.parent
TANKBOT = REPO / "config" / "tankbot.yaml"
TANKBOT_POSES = REPO / "poses" / "tankbot_breaststroke.yaml"

# a real-time controller process's settings where the test is not about timing: a 500 ms
# watchdog, a 450 ms link budget and no degraded budget, so a loaded machine's scheduling
# gaps and late ticks are not what ends the run or makes it degraded (the defaults are
# tested on a virtual clock, and degraded runs by faults far past the budget)
SLACK_WATCHDOG_MS = 500
SLACK = ("--set", f"bus.watchdog_ms={SLACK_WATCHDOG_MS}", "--set", "bus.max_tick_gap_ms=450",
         "--set", "bus.lead_in_s=0.2", "--set", "control.degraded_budget=1.0")  # fmt: skip
# and on ideal shafts (FirstOrderPlant: in current mode a shaft turns at a speed set by its
# goal current, with nothing to slow it), servo PD: a goal position held through such a gap
# holds the joint, where a held goal current ran one 80 deg past its range (the range guard
# then stopped the run)
IDEAL_SHAFTS = ("--set", "bus.control_mode=servo_pd")


def tankbot(*overrides: str) -> Config:
    """The tank robot's config, with ``--set`` style overrides."""
    return load_config(TANKBOT, overrides)


def sv(h: Hinge) -> ServoMap:
    """The servo of a hinge of a servo robot."""
    assert h.servo is not None
    return h.servo


def bus_of(config: Config) -> Bus:
    """The bus settings of a servo robot."""
    assert config.bus is not None
    return config.bus


@dataclass
class Rig:
    """A bridge wired in process to a virtual bus with ideal shafts, on a virtual clock."""

    config: Config
    bus: VirtualBus
    port: InProcessPort
    bridge: DynamixelHardware
    clock: VirtualClock


def inprocess(
    config: Config | None = None,
    faults: Faults | None = None,
    clock: VirtualClock | None = None,
    wire: bool = True,
) -> Rig:
    """Bridge + virtual bus of the tank robot, no pty, on ``clock`` (a new
    :class:`VirtualClock` if None): the bridge's deadlines, tick gaps and silences, the
    bus's watchdog, the bytes on the wire, the replies' delay and the SDK's reply timeouts
    all run on it (:class:`VirtualWirePort`), so nothing a test judges depends on how fast
    the machine is. ``wire=False``: only the bridge runs on the clock, which then moves by
    the test's hand and the bridge's sleeps alone (the bus replies at once, in real time)."""
    cfg = config or tankbot()
    clock = clock or VirtualClock()
    bus = virtual_bus(cfg, faults)
    port: InProcessPort
    if wire:
        bus.clock, bus.t0 = clock.now, clock.now()
        port = VirtualWirePort(bus, FirstOrderPlant(), clock, timeouts=True)
    else:
        port = InProcessPort(bus, FirstOrderPlant())
    bridge = DynamixelHardware(cfg, str(TANKBOT), "inprocess", port=port, clock=clock.now,
                               sleep=clock.sleep)  # fmt: skip
    return Rig(cfg, bus, port, bridge, clock)


def torque_states(bus: VirtualBus) -> list[bool]:
    """Torque Enable of every servo, by id."""
    with bus.lock:
        return [s.torque_on for _, s in sorted(bus.servos.items())]


@contextmanager
def mockbus_process(*args: str) -> Iterator[tuple[str, subprocess.Popen[str]]]:
    """``dynswim mockbus`` in a subprocess; yields (device path, process)."""
    proc = subprocess.Popen(
        [sys.executable, "-m", "controller.cli.main", "mockbus", "--robot", str(TANKBOT), *args],
        cwd=REPO,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        assert proc.stdout is not None
        device = proc.stdout.readline().strip()
        assert device.startswith("/dev/"), proc.stderr.read() if proc.stderr else device
        yield device, proc
    finally:
        proc.terminate()
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


class VirtualClock:
    """Time (s) that moves only when something takes it: a sleep, bytes on the wire, or a
    test moving :attr:`t` by hand."""

    def __init__(self, start: float = 1000.0) -> None:
        self.t = start

    def now(self) -> float:
        """The current virtual time (s)."""
        return self.t

    def sleep(self, seconds: float) -> None:
        """Move time on by ``seconds`` at once."""
        if seconds > 0:
            self.t += seconds


LINK_TURNAROUND_S = 0.0005  # s per packet: the USB adapter's share of a transfer
POLL_S = 0.0001  # s a read of an empty port takes (the SDK polls until its reply timeout)


class VirtualWirePort(InProcessPort):
    """The in-process port on a :class:`VirtualClock`: a packet takes its bytes' time on the
    wire (10 bits a byte at the port's baud rate) and the adapter's turnaround, and the bus's
    firmware and plant run at the clock's time before it is answered. Nothing else moves
    time, so a run through it is the same run every time, however loaded the machine.
    A slow-reply fault delays a reply on the clock. ``timeouts``: the SDK's reply timeouts
    run on the clock too (each read of an empty port takes :data:`POLL_S`), so a lost reply
    costs its timeout in virtual time, not real."""

    def __init__(
        self,
        bus: VirtualBus,
        plant: Any,
        clock: VirtualClock,
        timeouts: bool = False,
        latency_ms: float = 1.0,
    ) -> None:
        super().__init__(bus, plant)
        self.clock = clock
        self.timeouts = timeouts
        self.latency_ms = latency_ms  # the USB latency timer a lab sets (the bridge's advice)

    # as the bridge's port: the reply timeout from the adapter's latency timer
    setPacketTimeout = BridgePort.setPacketTimeout  # noqa: N815 - SDK name

    def writePort(self, packet: Any) -> int:  # noqa: N802 - SDK name
        """Send a packet; its replies are waiting when this returns."""
        data = bytes(packet)
        self.clock.sleep(len(data) * 10 / self.baudrate)
        self.bus.tick(self.plant)
        reply = self.bus.handle(data, self.baudrate)
        self.clock.sleep(LINK_TURNAROUND_S + len(reply) * 10 / self.baudrate)
        if self.bus.reply_delay_s > 0:  # the slow-reply fault: readable that much later
            self._pending.append((self.clock.now() + self.bus.reply_delay_s, reply))
        else:
            self._rx += reply
        return len(data)

    def _arrived(self) -> None:
        now = self.clock.now()
        while self._pending and self._pending[0][0] <= now:
            self._rx += self._pending.pop(0)[1]

    def readPort(self, length: int) -> bytes:  # noqa: N802 - SDK name
        """Up to ``length`` waiting bytes; an empty read takes :data:`POLL_S` of the clock."""
        out = super().readPort(length)
        if not out and self.timeouts:
            self.clock.sleep(POLL_S)
        return out

    def getCurrentTime(self) -> float:  # noqa: N802 - SDK name
        """The SDK's time (ms): the clock's with ``timeouts``, else the real one."""
        if self.timeouts:
            return self.clock.now() * 1000.0
        return float(super().getCurrentTime())


class _NoServer:
    """Stands in for the mock's pty server: the bus is reached in process instead."""

    device = "inprocess"
    error: BaseException | None = None

    def start(self) -> _NoServer:
        return self

    def stop(self) -> None:
        pass


def virtual_time_mock_robot(
    config: Config,
    source: str,
    faults: Faults | None = None,
    faults_from: str = "arm",
    *,
    clock: VirtualClock,
    cls: Any,
) -> Any:
    """The real ``MockRobot`` (``cls``), rewired: its bus runs on ``clock`` and its bridge
    reaches the servos through a :class:`VirtualWirePort` instead of a pty served by
    threads in real time."""
    robot = cls(config, source, faults, faults_from=faults_from)
    robot.mock.server.stop()  # never started: closes its pty
    robot.server = robot.mock.server = _NoServer()
    bus = robot.bus
    bus.clock, bus.t0 = clock.now, clock.now()
    port = VirtualWirePort(bus, robot.plant, clock)
    robot.bridge = DynamixelHardware(config, source, port_name="inprocess", port=port,
                                     clock=clock.now, sleep=clock.sleep)  # fmt: skip
    robot.joints = robot.bridge.joints
    return robot


class _VirtualTime:
    """A stand-in for the ``time`` module: the clock's time and sleep, the rest real."""

    def __init__(self, clock: VirtualClock) -> None:
        self.perf_counter = self.monotonic = clock.now
        self.sleep = clock.sleep

    def __getattr__(self, name: str) -> Any:
        return getattr(time, name)


def use_virtual_time_mock(monkeypatch: pytest.MonkeyPatch) -> VirtualClock:
    """Make ``swim --backend mock`` run on a virtual clock for this test: the bridge's
    clock (its waits, deadlines and bus timings; injected), the bus's clock and the time
    of the virtual servos' modules (their return delay) are one :class:`VirtualClock`,
    and the bus is reached in process. Returns the clock."""
    import controller.app.hil as hil

    clock = VirtualClock()
    robot = functools.partial(virtual_time_mock_robot, clock=clock, cls=hil.MockRobot)
    monkeypatch.setattr(hil, "MockRobot", robot)
    fake = _VirtualTime(clock)
    for name, module in list(sys.modules.items()):
        if name.startswith("firmware_bridge") and getattr(module, "time", None) is time:
            monkeypatch.setattr(module, "time", fake)
    return clock
