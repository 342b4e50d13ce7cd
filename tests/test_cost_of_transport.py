"""Mechanical cost of transport: the joints' positive work over weight times forward
distance. Net work would let a joint that brakes (negative power) pay for one that pushes,
so the loop's positive work and the summary's figure are checked against values computed
here: by hand for a made-up backend, and from the telemetry of a real swim."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np
import pytest

from controller.cli.main import main
from controller.config.schema import load_config
from controller.interfaces import BodyPose, JointCommand, JointState
from controller.records.writer import TelemetryWriter
from controller.stroke.loop import run_loop, telemetry_columns
from controller.stroke.pd import PDGains
from controller.stroke.pose_graph import PoseGraphRunner, load_pose_graph
from tests.helpers import ROOT

GRAVITY = 9.81  # m/s², as the summary takes it
TANKBOT = ROOT / "config" / "tankbot.yaml"
TANKBOT_POSES = ROOT / "poses" / "tankbot_breaststroke.yaml"
DT = 0.01  # s: the made-up backend's control period


class PushAndBrake:
    """A backend whose first joint pushes at +2 W and whose second brakes at -1.5 W every
    tick (the others idle), while its body moves forward at 0.1 m/s."""

    def __init__(self, joints: tuple[str, ...], q: np.ndarray) -> None:
        self.joints = joints
        self.t = 0.0
        self.q = q.copy()
        self.power = np.zeros(len(joints))
        self.power[:2] = (2.0, -1.5)

    def open(self) -> None:
        pass

    def arm(self) -> None:
        pass

    def read(self) -> JointState:
        zeros = np.zeros_like(self.q)
        return JointState(self.t, self.q.copy(), zeros, zeros, self.power.copy())

    def write(self, cmd: JointCommand) -> None:
        pass

    def wait(self) -> float:
        self.t = round(self.t + DT, 9)
        return self.t

    def close(self) -> None:
        pass

    def pose(self) -> BodyPose:
        return BodyPose(com=np.array([0.1 * self.t, 0.0, 0.0]), heading=0.0)


def test_the_loop_counts_positive_work_only_where_a_joint_pushes() -> None:
    """2 s of +2 W on one joint and -1.5 W on another: 4 J of positive work (the braking
    joint's -3 J does not pay for it), 1 J net."""
    config = load_config(TANKBOT)
    graph = load_pose_graph(TANKBOT_POSES, config.robot)
    hw = PushAndBrake(tuple(graph.joints), graph.matrix[graph.initial])
    telemetry = TelemetryWriter(None, telemetry_columns(graph.joints, ()))
    result = run_loop(hw, PoseGraphRunner(graph), PDGains.from_robot(config.robot), 2.0,
                      telemetry, pose_source=hw)  # fmt: skip
    assert result.ticks == 200
    assert result.positive_joint_work_j == pytest.approx(4.0, rel=1e-9)
    assert result.joint_work_j == pytest.approx(1.0, rel=1e-9)


def test_the_summary_cost_of_transport_is_positive_work_from_the_telemetry(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A real swim on the twin: its summary's cost of transport equals the one computed from
    its telemetry (sum over stroke ticks of dt x each joint's positive mean power, over
    m g x forward distance), and is clearly not the net-work figure."""
    out = tmp_path / "run"
    code = main(["swim", "--robot", str(TANKBOT), "--poses", str(TANKBOT_POSES),
                 "--seconds", "2", "--out", str(out), "--json"])  # fmt: skip
    assert code == 0
    summary = json.loads(capsys.readouterr().out)
    with (out / "telemetry.csv").open() as f:
        rows = list(csv.DictReader(f))
    stroke = [r for r in rows if float(r["state"]) >= 0]
    pows = [k for k in stroke[0] if k.startswith("pow_")]
    t = np.array([float(r["t"]) for r in stroke])
    power = np.array([[float(r[k]) for k in pows] for r in stroke])
    # row i holds the state read at t[i]: its power is the mean over (t[i-1], t[i]]
    dt = np.diff(t)
    positive = float((dt * np.maximum(power[1:], 0.0).sum(axis=1)).sum())
    net = float((dt * power[1:].sum(axis=1)).sum())
    # the last tick's state is read after the last row is logged: at most one tick more
    last = float(dt[-1] * np.maximum(power, 0.0).sum(axis=1).max())
    mass = load_config(TANKBOT).robot.total_mass_kg
    weight_distance = mass * GRAVITY * summary["forward_m"]
    assert summary["forward_m"] > 0 and math.isfinite(positive)
    cot = summary["cost_of_transport"]
    assert positive / weight_distance <= cot + 1e-6
    assert cot <= (positive + last) / weight_distance + 1e-6
    assert net < 0.9 * positive  # the joints brake enough that the two definitions differ
    assert cot > net / weight_distance + last / weight_distance
