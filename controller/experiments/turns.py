"""Turning in the twin: one twin, built once, swims a pose graph holding fixed rotation
scales k_j, and the mean body rates and speed over its whole stroke cycles are measured
(what the steering experiments, calibrate and find, are made of)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from controller.app.request import REQUEST
from controller.config.schema import Config
from controller.errors import InputError
from controller.interfaces import F64, BodyPose
from controller.records.writer import TelemetryWriter
from controller.steering.pilot import FixedTurn
from controller.steering.primitives import AXES
from controller.steering.rotation import RotationLayer
from controller.steering.turn_rates import mean_body_rates
from controller.stroke.loop import run_loop, telemetry_columns
from controller.stroke.pd import PDGains
from controller.stroke.pose_graph import PoseGraph, PoseGraphRunner

if TYPE_CHECKING:
    from twin.plant import TwinHardware


@dataclass(frozen=True)
class TurnMeasure:
    """What one fixed-k run did over its whole stroke cycles after the first: mean body
    rates (deg/s about body x, y, z: roll, pitch, yaw) and COM speed (m/s)."""

    status: str
    rates: F64
    speed: float
    velocity: F64 = field(default_factory=lambda: np.full(3, math.nan))  # mean COM velocity, m/s


class _Recorder(FixedTurn):
    """A fixed turn that keeps every pose it is shown."""

    def __init__(self, k: F64) -> None:
        super().__init__(k)
        self.t: list[float] = []
        self.quat: list[F64] = []
        self.com: list[F64] = []

    def update(self, pose: BodyPose, t: float) -> F64:
        self.t.append(t)
        self.quat.append(pose.quat.copy())
        self.com.append(pose.com.copy())
        return self.k


class TwinTurns:
    """Runs a pose graph with fixed k_j on one twin (built once) and measures the turn."""

    def __init__(self, config: Config, source: str) -> None:
        from controller.app.backends import command_mode
        from twin.plant import TwinHardware

        self.config = config
        self.twin: TwinHardware = TwinHardware(config, source)
        self.gains = PDGains.from_robot(config.robot)
        self.mode = command_mode(config)

    def measure(self, graph: PoseGraph, k: F64, seconds: float) -> TurnMeasure:
        """Swim ``seconds`` (s) from the stroke's first pose holding ``k``; the mean rates
        are taken over whole cycles from the second cycle start to the last one (NaN if the
        run failed)."""
        if seconds < 2.0 * graph.cycle_period:
            raise InputError(REQUEST, "seconds", "too short: needs two stroke cycles")
        hw = self.twin
        hw.open()
        try:
            hw.set_pose(graph.matrix[graph.initial])
            hw.arm()
            rotation = RotationLayer.from_graph(graph, self.gains.lower, self.gains.upper)
            rec = _Recorder(np.asarray(k, dtype=float))
            runner = PoseGraphRunner(graph)
            telemetry = TelemetryWriter(None, telemetry_columns(hw.joints, []))
            result = run_loop(hw, runner, self.gains, seconds, telemetry, hw, (), self.mode,
                              0.0, (rotation, rec))  # fmt: skip
            telemetry.close()
        finally:
            hw.close()
        t, quat, com = np.array(rec.t), np.array(rec.quat), np.array(rec.com)
        starts = runner.cycle_starts
        if result.status != "ok" or len(starts) < 3:
            return TurnMeasure(result.status, np.full(3, math.nan), math.nan)
        t0, t1 = starts[1], starts[-1]
        sel = (t >= t0 - 1e-9) & (t <= t1 + 1e-9)
        span = float(t[sel][-1] - t[sel][0])
        velocity = (com[sel][-1] - com[sel][0]) / span
        speed = float(np.linalg.norm(velocity))
        return TurnMeasure(result.status, mean_body_rates(t, quat, t0, t1), speed, velocity)


def own_rate(prim: str, rates: F64) -> float:
    """The rate (deg/s) about the primitive's own axis, positive in its own direction."""
    axis, sign = AXES.index(prim[:-1]), 1.0 if prim.endswith("+") else -1.0
    return sign * float(rates[axis])
