"""The composition root: backends by name, each wired lazily from its own package."""

from __future__ import annotations

import argparse
import contextlib
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from controller.cli.common import require_bus
from controller.config.schema import Config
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


def _twin(config: Config, source: str, args: argparse.Namespace) -> Rig:
    from twin.kernels.stepper import kernels_cached
    from twin.plant import DragProbe, TwinHardware

    _no_faults(args)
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


def _mock(config: Config, source: str, args: argparse.Namespace) -> Rig:
    from controller.app.hil import LockedPose, MockRobot
    from controller.cli.faults import faults_from_args, servo_ids
    from firmware_bridge.bridge import BusProbe

    bus = require_bus(config, source)
    robot = MockRobot(config, source, faults_from_args(args, servo_ids(config)),
                      faults_from=getattr(args, "faults_from", "arm"))  # fmt: skip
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


def _dynamixel(config: Config, source: str, args: argparse.Namespace) -> Rig:
    from firmware_bridge.bridge import BusProbe, DynamixelHardware
    from firmware_bridge.port import probe_port

    bus = require_bus(config, source)
    _no_faults(args)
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


def _no_faults(args: argparse.Namespace) -> None:
    from controller.cli.faults import any_faults, faults_from_args

    if any_faults(faults_from_args(args)):
        raise InputError(
            "argument",
            next(
                f"--{n}".replace("_", "-")
                for n in ("drop", "corrupt", "delay_ms", "fault", "seed")
                if getattr(args, n)
            ),
            "fault injection needs --backend mock",
        )


BACKENDS: dict[str, Callable[[Config, str, argparse.Namespace], Rig]] = {
    "twin": _twin,
    "mock": _mock,
    "dynamixel": _dynamixel,
}


POSE_SOURCES = ("twin", "tracker", "none")
TWIN_TRUTH = frozenset({"twin", "mock"})  # backends whose rig carries the twin's own body pose


def pose_source_choice(backend: str, config: Config, source: str, choice: str | None) -> str:
    """Which pose source a run uses: ``choice`` (``--pose-source``) if given, else the twin's
    truth where there is a twin, else the tracker if the config has a ``tracker`` section,
    else none. InputError for twin truth without a twin, or a tracker without its section."""
    if choice is None:
        choice = "twin" if backend in TWIN_TRUTH else ("tracker" if config.tracker else "none")
    if choice == "twin" and backend not in TWIN_TRUTH:
        raise InputError(
            "argument", "--pose-source", f"the {backend} backend has no twin: use tracker or none"
        )
    if choice == "tracker" and config.tracker is None:
        raise InputError(
            source, "tracker", "--pose-source tracker needs a tracker section (at least "
            "tracker.port; e.g. --set tracker.port=5005)"
        )  # fmt: skip
    return choice


def build_rig(backend: str, config: Config, source: str, args: argparse.Namespace) -> Rig:
    """The backend's rig with the pose source ``args.pose_source`` asks for. A tracker is
    bound first (a port in use is bad input before anything else is built); ``rig.close``
    closes it, and the summary's ``tracker`` object (``rig.report``) has its counters."""
    choice = pose_source_choice(backend, config, source, getattr(args, "pose_source", None))
    tracker = None
    if choice == "tracker" and config.tracker is not None:
        tracker = UdpTracker(config.tracker, source)
        tracker.open()
    try:
        rig = BACKENDS[backend](config, source, args)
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
