"""The composition root: backends by name, each wired lazily from its own package."""

from __future__ import annotations

import contextlib
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from controller.app.request import REQUEST, FaultOptions
from controller.config.schema import Bus, Config
from controller.errors import InputError
from controller.interfaces import F64, CommandMode, Hardware, PoseSource, Probe
from controller.records.messages import log
from controller.tracker import UdpTracker


@dataclass
class Rig:
    """A wired backend: the hardware, where the body is, extra telemetry, and how to start.

    ``prepare(q0)`` runs after ``open()`` and before ``arm()``; on the twin it places the
    swimmer in the stroke's first pose, on hardware it does nothing.
    """

    hardware: Hardware
    pose_source: PoseSource | None
    probes: list[Probe] = field(default_factory=list)
    prepare: Callable[[F64], None] = lambda q0: None
    info: dict[str, object] = field(default_factory=dict)
    mode: CommandMode = "torque"
    report: Callable[[], dict[str, object]] = dict  # extra summary fields, after the run
    lead_in_s: float = 0.0  # ramp from the standing pose to the stroke's first pose first
    close: Callable[[], None] = lambda: None  # release what the rig holds (a tracker socket)
    # the twin's MuJoCo model, data and the lock that guards them (mock: the bus thread
    # steps them), for a live viewer; None on real hardware
    view: tuple[Any, Any, Any] | None = None


def command_mode(config: Config) -> CommandMode:
    """``position`` when the servos run their own PID (bus.control_mode servo_pd), or when
    there are no servos (the twin runs the PD at every physics step); else ``torque``."""
    if config.bus is None:
        return "position"
    return "position" if config.bus.control_mode == "servo_pd" else "torque"


def _twin(config: Config, source: str, faults: FaultOptions) -> Rig:
    from twin.kernels.stepper import kernels_cached
    from twin.plant import DragProbe, TwinHardware

    _no_faults(faults)
    hw = TwinHardware(config, source)
    log.debug("twin: %d bodies, %d dof, step %g s x %d per tick (%s), %s drag, %s",
              hw.model.nbody, hw.model.nv, config.sim.timestep, hw.substeps,
              config.sim.integrator, config.fluid.model,
              "one compiled call a tick" if hw.compiled else "stepped from Python")  # fmt: skip
    if hw.compiled and not kernels_cached():
        log.info("compiling the twin's kernels: the first run after an install or update "
                 "takes 10-30 s longer (then they are cached)")  # fmt: skip
    return Rig(
        view=(hw.model, hw.data, contextlib.nullcontext()),
        hardware=hw,
        pose_source=hw,
        probes=[DragProbe(hw)],
        prepare=hw.set_pose,
        info={
            "fluid_model": config.fluid.model,
            "physics_steps_per_tick": hw.substeps,
            "timestep_s": config.sim.timestep,
            "integrator": config.sim.integrator,
        },
        mode=command_mode(config),
        report=lambda: {"energy_j": hw.ledger.budget()},
    )


def _mock(config: Config, source: str, faults: FaultOptions) -> Rig:
    from controller.app.faults import faults_from_options, servo_ids
    from controller.app.hil import LockedPose, MockRobot
    from firmware_bridge.bridge import BusProbe

    bus = require_bus(config, source)
    robot = MockRobot(config, source, faults_from_options(faults, servo_ids(config)),
                      faults_from=faults.faults_from)  # fmt: skip
    return Rig(
        view=(robot.twin.model, robot.twin.data, robot.bus.lock),
        hardware=robot,
        pose_source=LockedPose(robot.twin, robot.bus.lock),
        probes=[BusProbe(robot.bridge)],
        prepare=robot.prepare,
        info={"fluid_model": config.fluid.model, "port": robot.server.device},
        mode=command_mode(config),
        report=lambda: {
            "bus": robot.bridge.bus_summary(),
            "twin_dropped_s": round(robot.plant.dropped_s, 6),
        },
        lead_in_s=bus.lead_in_s,
    )


def _dynamixel(config: Config, source: str, faults: FaultOptions) -> Rig:
    from firmware_bridge.bridge import BusProbe, DynamixelHardware
    from firmware_bridge.port import probe_port

    bus = require_bus(config, source)
    _no_faults(faults)
    probe_port(bus.port, bus.baudrate)  # a bad port is bad input: before any run dir
    hw = DynamixelHardware(config, source)
    return Rig(
        hardware=hw,
        pose_source=None,
        probes=[BusProbe(hw)],
        info={"port": hw.port_name},
        mode=command_mode(config),
        report=lambda: {"bus": hw.bus_summary()},
        lead_in_s=bus.lead_in_s,
    )


def _no_faults(faults: FaultOptions) -> None:
    if faults.any():
        raise InputError(REQUEST, faults.first_given(), "fault injection needs `backend` mock")
    if faults.seed != 0:  # the seed and start alone inject nothing, yet mean nothing here
        raise InputError(REQUEST, "faults.seed", "applies to `backend` mock only")
    if faults.faults_from != "arm":
        raise InputError(REQUEST, "faults.faults_from", "applies to `backend` mock only")


def require_bus(config: Config, source: str) -> Bus:
    """The bus of a servo robot whose every servo model has a control table; InputError
    naming the key otherwise."""
    from firmware_bridge.units import check_models

    if config.bus is None:
        raise InputError(source, "bus", "needs a servo robot with a bus section")
    check_models(config, source)
    return config.bus


BACKENDS: dict[str, Callable[[Config, str, FaultOptions], Rig]] = {
    "twin": _twin,
    "mock": _mock,
    "dynamixel": _dynamixel,
}


POSE_SOURCES = ("twin", "tracker", "none")
TWIN_TRUTH = frozenset({"twin", "mock"})  # backends whose rig carries the twin's own body pose


def pose_source_choice(backend: str, config: Config, source: str, choice: str | None) -> str:
    """Which pose source a run uses: ``choice`` (``pose_source``) if given, else the twin's
    truth where there is a twin, else the tracker if the config has a ``tracker`` section,
    else none. InputError for twin truth without a twin, or a tracker without its section."""
    if choice is None:
        choice = "twin" if backend in TWIN_TRUTH else ("tracker" if config.tracker else "none")
    if choice == "twin" and backend not in TWIN_TRUTH:
        raise InputError(
            REQUEST, "pose_source", f"the {backend} backend has no twin: use tracker or none"
        )
    if choice == "tracker" and config.tracker is None:
        raise InputError(
            source, "tracker", "`pose_source` tracker needs a tracker section (at least "
            "tracker.port; e.g. `overrides` tracker.port=5005)"
        )  # fmt: skip
    return choice


def build_rig(
    backend: str,
    config: Config,
    source: str,
    pose_source: str | None = None,
    faults: FaultOptions | None = None,
) -> Rig:
    """The backend's rig with the pose source ``pose_source`` asks for (None: the
    backend's default) and, on the mock backend, the ``faults``. A tracker is
    bound first (a port in use is bad input before anything else is built); ``rig.close``
    closes it, and the summary's ``tracker`` object (``rig.report``) has its counters."""
    if backend not in BACKENDS:
        raise InputError(REQUEST, "backend", f"{backend!r}: one of {', '.join(sorted(BACKENDS))}")
    choice = pose_source_choice(backend, config, source, pose_source)
    tracker = None
    if choice == "tracker" and config.tracker is not None:
        tracker = UdpTracker(config.tracker, source)
        tracker.open()
    try:
        rig = BACKENDS[backend](config, source, faults or FaultOptions())
    except BaseException:
        if tracker is not None:
            tracker.close()
        raise
    rig.info["pose_source"] = choice
    if choice == "none":
        rig.pose_source = None
    elif tracker is not None:
        _attach(rig, tracker)
    return rig


def _attach(rig: Rig, tracker: UdpTracker) -> None:
    """Make ``tracker`` the rig's pose source, its stats part of the report, closed with it."""
    report, close = rig.report, rig.close

    def report_with_tracker() -> dict[str, object]:
        return {**report(), "tracker": tracker.stats()}

    def close_both() -> None:
        try:
            tracker.close()
        finally:
            close()

    rig.pose_source, rig.report, rig.close = tracker, report_with_tracker, close_both
