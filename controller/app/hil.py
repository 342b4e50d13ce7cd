"""Hardware-in-loop wiring for the ``mock`` backend: twin physics -> virtual servos -> pty ->
the real bridge -> the controller. Lives at the composition root because it joins the two
adapters (``twin`` and ``firmware_bridge``), which never import each other."""

from __future__ import annotations

import threading
from collections.abc import Mapping, Sequence

from controller.app.priority import raise_priority
from controller.config.schema import Config
from controller.errors import HardwareFault
from controller.interfaces import F64, BodyPose, JointCommand, JointState
from firmware_bridge.bridge import DynamixelHardware
from firmware_bridge.sim.faults import Faults
from firmware_bridge.sim.transports import PtyServer
from firmware_bridge.sim.virtual_bus import VirtualBus
from firmware_bridge.sim.virtual_robot import ServoShafts, virtual_bus
from firmware_bridge.sim.virtual_servo import VirtualServo
from twin.plant import SimulationDiverged, TwinHardware

# physics steps per plant call before the twin drops time: a call holds the bus lock, so the
# servos' replies wait for it (at 50, a loaded machine's catch-up outlasted reply timeouts)
MAX_CATCH_UP_STEPS = 20


class TwinPlant:
    """Moves the virtual servos' shafts with the twin, in real time on the bus clock.

    Each call reads the servos' goals (goal current or goal position, torque enable), holds
    them on the twin's servo model, steps physics up to bus time and stores the joints'
    angles, rates and torques as the servos' present values.
    """

    def __init__(self, twin: TwinHardware, shafts: ServoShafts) -> None:
        self.twin = twin
        self.shafts = shafts
        self.offset: float | None = None  # bus time - simulated time
        self.dropped_s = 0.0  # time the physics could not keep up with
        self.error: HardwareFault | None = None

    def step(self, servos: Sequence[VirtualServo], now: float) -> None:
        """Advance the twin to bus time ``now`` (s) under the servos' commands."""
        twin = self.twin
        if self.error is not None:
            return
        if self.offset is None:
            self.offset = now - float(twin.data.time)
        mode, values, enabled = self.shafts.command()
        twin.enabled[:] = enabled
        twin.write(JointCommand(mode, values))
        dt = float(twin.model.opt.timestep)
        steps = 0
        try:
            while float(twin.data.time) + 0.5 * dt < now - self.offset:
                if steps == MAX_CATCH_UP_STEPS:
                    late = now - self.offset - float(twin.data.time)
                    self.dropped_s += late
                    self.offset += late
                    break
                twin.step()
                steps += 1
            if steps:
                twin.check()
        except SimulationDiverged as exc:
            self.error = exc
            twin.enabled[:] = 0.0
            return
        st = twin.read()
        self.shafts.update(st.q, st.dq, twin.motor_torques())  # Present Current: this instant


class LockedPose:
    """The twin's body pose, read under the bus lock (the plant steps it in another thread)."""

    def __init__(self, twin: TwinHardware, lock: threading.RLock) -> None:
        self.twin = twin
        self.lock = lock

    def pose(self) -> BodyPose:
        """Whole-body centre of mass (m) and heading (rad), twin truth."""
        with self.lock:
            return self.twin.pose()


class MockBus:
    """A robot's virtual servos on a pty, their shafts moved by the twin in real time."""

    def __init__(
        self,
        config: Config,
        source: str,
        faults: Faults | None = None,
        baudrate: int | None = None,
        mount_deg: Mapping[str, float] | None = None,
    ) -> None:
        self.twin = TwinHardware(config, source)
        self.bus: VirtualBus = virtual_bus(config, faults, baudrate, mount_deg)
        self.plant = TwinPlant(self.twin, ServoShafts(config, self.bus))
        self.server = PtyServer(self.bus, self.plant, period_s=float(self.twin.model.opt.timestep),
                                thread_setup=raise_priority)  # fmt: skip
        self.started = False

    def start(self) -> None:
        """Start the twin and serve the bus (once)."""
        if not self.started:
            self.twin.open()
            self.twin.arm()  # the virtual servos' torque enable gates each motor
            # the first physics step loads the compiled fluid kernels (0.1 s, more on a loaded
            # machine): take it here, not in the bus clock while the bridge's pings wait
            self.twin.step()
            self.twin.check()
            self.server.start()
            self.started = True

    def stop(self) -> None:
        """Stop serving."""
        if self.started:
            self.server.stop()
            self.started = False


# the mock stands for a rig whose U2D2 has its USB latency timer at 1 ms (as the bridge
# advises): a lost reply costs ~4 ms, as there, not the 34 ms of the FTDI default
MOCK_LATENCY_MS = 1.0


class MockRobot:
    """The bridge on a pty served by virtual servos that move with the twin.

    The bridge sees only the pty, as it would see a U2D2; a physics failure in the plant
    surfaces as a HardwareFault from :meth:`wait`.
    """

    def __init__(
        self,
        config: Config,
        source: str,
        faults: Faults | None = None,
        faults_from: str = "arm",
    ) -> None:
        # faults_from "arm": the bus is clean through start-up; the faults begin once torque
        # is on, their @S counted from the stroke's start (arming + the lead-in)
        self._later = faults if faults_from == "arm" else None
        self.mock = MockBus(config, source, None if self._later else faults)
        self.twin, self.bus, self.plant = self.mock.twin, self.mock.bus, self.mock.plant
        self.server = self.mock.server
        self.bridge = DynamixelHardware(config, source, port_name=self.server.device,
                                        reply_latency_ms=MOCK_LATENCY_MS)  # fmt: skip
        self.joints = self.bridge.joints
        assert config.bus is not None
        self.lead_in_s = config.bus.lead_in_s

    def open(self) -> None:
        """Start the twin and the bus, then open the bridge on the pty."""
        self.mock.start()
        self.bridge.open()

    def prepare(self, q0: F64) -> None:
        """Place the twin in the stroke's first pose (torque is still off)."""
        with self.bus.lock:
            self.twin.set_pose(q0)
            st = self.twin.read()
            self.plant.shafts.update(st.q, st.dq, st.effort)
            self.plant.offset = None
        self.bridge.refresh()

    def arm(self) -> None:
        """Torque on through the bridge; then the faults begin (with ``faults_from`` arm)."""
        self.bridge.arm()
        if self._later is not None:
            self.bus.set_faults(self._later, self.bus.now + self.lead_in_s)
            self._later = None

    def read(self) -> JointState:
        """Through the bridge."""
        return self.bridge.read()

    def write(self, cmd: JointCommand) -> None:
        """Through the bridge."""
        self.bridge.write(cmd)

    def wait(self) -> float:
        """Through the bridge; a physics failure on the plant side stops the run."""
        t = self.bridge.wait()
        if self.plant.error is not None:
            raise HardwareFault(f"twin behind the mock bus: {self.plant.error}")
        if self.server.error is not None:
            raise HardwareFault(f"mock bus stopped: {self.server.error!r}")
        return t

    def close(self) -> None:
        """Torque off through the bridge, then stop the bus."""
        try:
            self.bridge.close()
        finally:
            self.mock.stop()
