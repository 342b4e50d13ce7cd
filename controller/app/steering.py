"""A swim's steering from its request: a fixed turn, a course to steer by the calibration
table, a teleop pilot (made by the caller's factory), or none."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from controller.app.request import REQUEST, SwimRequest
from controller.config.schema import Config, Steering
from controller.errors import InputError
from controller.steering.course import (
    calibration_path,
    load_calibration,
    load_waypoints,
    parse_target,
)
from controller.steering.pilot import FixedTurn, Pilot, parse_turns
from controller.steering.primitives import PRIMITIVES
from controller.steering.rotation import RotationLayer
from controller.steering.trajectory import Calibration, WaypointPilot
from controller.stroke.pd import PDGains
from controller.stroke.pose_graph import PoseGraph

# makes a key-steered pilot from the calibration, the steering config and its window (s)
PilotFactory = Callable[[Calibration, Steering, float], WaypointPilot]
STEERED_BY = ("yaw+", "yaw-", "pitch+", "pitch-")  # the primitives a course needs


def steering_for(
    request: SwimRequest,
    config: Config,
    graph: PoseGraph,
    poses: Path,
    robot: Path,
    teleop: PilotFactory | None = None,
) -> tuple[RotationLayer, Pilot] | None:
    """The rotation layer and its pilot: a fixed turn (``turn``), a course (``target``,
    ``waypoints``, with the calibration), a teleop pilot (``teleop``), or None (straight
    ahead). InputError naming the field for a conflict or a missing piece."""
    options = (
        ("target", request.target is not None),
        ("waypoints", request.waypoints is not None),
        ("turn", bool(request.turn)),
    )
    given = [name for name, on in options if on]
    if teleop is not None and given:
        raise InputError(REQUEST, given[0], f"teleop steers by keys: no `{given[0]}`")
    if len(given) > 1:
        raise InputError(REQUEST, given[1], "give one of `target`, `waypoints`, `turn` (not "
                         + " and ".join(f"`{g}`" for g in given) + ")")  # fmt: skip
    if request.calibration is not None and (bool(request.turn) or not (given or teleop)):
        raise InputError(REQUEST, "calibration", "is for `target`, `waypoints`, teleop")
    if not given and teleop is None:
        return None
    gains = PDGains.from_robot(config.robot)
    rotation = RotationLayer.from_graph(graph, gains.lower, gains.upper)
    if request.turn:
        k = parse_turns(list(request.turn), REQUEST, "turn")
        missing = [
            p for p, kj in zip(PRIMITIVES, k, strict=True) if kj > 0 and p not in graph.turns
        ]
        if missing:
            raise InputError(str(poses), f"turns.{missing[0]}", "not in the pose file")
        return rotation, FixedTurn(k)
    radius = config.steering.default_radius_m
    waypoints = []
    if request.target is not None:
        waypoints = [parse_target(request.target, radius)]
    elif request.waypoints is not None:
        waypoints = load_waypoints(request.waypoints, radius)
    calibration, fluid = _calibration(request, config, graph, poses, robot)
    pilot = (
        teleop(calibration, config.steering, graph.cycle_period)
        if teleop is not None
        else WaypointPilot(waypoints, calibration, config.steering, graph.cycle_period)
    )
    pilot.calibration_fluid = fluid
    return rotation, pilot


def _calibration(
    request: SwimRequest, config: Config, graph: PoseGraph, poses: Path, robot: Path
) -> tuple[Calibration, str]:
    """The rate-vs-k table to steer by and the fluid model it was measured in; InputError
    if it or a needed primitive is missing."""
    if request.calibration is not None and not request.calibration.exists():
        raise InputError(str(request.calibration), "calibration", "file not found")
    cal_path = request.calibration or calibration_path(poses)
    if not cal_path.exists():
        raise InputError(str(cal_path), "-", "no calibration: run dynswim steer calibrate "
                         f"--robot {robot} --poses {poses} --write")  # fmt: skip
    calibration, fluid = load_calibration(cal_path, config.robot.name)
    for prim in STEERED_BY:
        if prim not in graph.turns:
            raise InputError(str(poses), f"turns.{prim}", "steering needs it")
    return calibration, fluid
