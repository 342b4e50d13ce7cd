"""The control loop: read, pose graph, PD, write, wait; the backend owns the clock."""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from controller.errors import HardwareFault
from controller.interfaces import (
    F64,
    BodyPose,
    CommandMode,
    Hardware,
    JointCommand,
    JointState,
    PoseSource,
    Probe,
)
from controller.records.writer import TelemetryWriter
from controller.steering.pilot import Pilot
from controller.steering.primitives import PRIMITIVES
from controller.steering.rotation import RotationLayer
from controller.stroke.pd import PDGains
from controller.stroke.pose_graph import PoseGraphRunner

PROGRESS_S = 1.0  # wall seconds between progress calls


@dataclass
class LoopResult:
    """What a run did: status ``ok`` or ``failed`` (with ``reason``), ticks, times, poses.

    Work is summed over the stroke's ticks from each joint's mean mechanical power over the
    tick (W, the backend's ``JointState.power``, else effort x rate): ``joint_work_j`` net,
    ``positive_joint_work_j`` only where a joint pushes (its power > 0). The mechanical cost
    of transport is ``positive_joint_work_j / (m g forward distance)``: positive work, since
    a joint that brakes does not give back what another spent."""

    status: str = "ok"
    reason: str | None = None
    ticks: int = 0
    sim_time_s: float = 0.0
    wall_time_s: float = 0.0
    start: BodyPose | None = None
    end: BodyPose | None = None
    cycle_com_x: list[float] = field(default_factory=list)  # COM x (m) at each cycle start
    cycle_t: list[float] = field(default_factory=list)  # time (s) of each cycle start
    cycles: int = 0
    interrupted: bool = False  # Ctrl-C or SIGTERM ended it (status failed, what ran is kept)
    joint_work_j: float = 0.0  # net mechanical work of all joints (J)
    positive_joint_work_j: float = 0.0  # the same, counting only where a joint pushes (J)


def telemetry_columns(joints: Sequence[str], probes: Sequence[Probe]) -> list[str]:
    """Header of telemetry.csv: time, state index, COM, heading, the root body's orientation
    quaternion (qw, qx, qy, qz), total joint power, the steering target and each rotation
    primitive's k, per joint q/dq/q_des/tau (commanded)/eff (measured)/pow (mechanical
    power), then the probes' columns. Units: s, m, rad, W, rad/s, N·m, N."""
    cols = ["t", "state", "com_x", "com_y", "com_z", "heading", "qw", "qx", "qy", "qz", "power"]
    cols += ["target_x", "target_y", "target_z", *(f"k_{p}" for p in PRIMITIVES)]
    for j in joints:
        cols += [f"q_{j}", f"dq_{j}", f"qdes_{j}", f"tau_{j}", f"eff_{j}", f"pow_{j}"]
    for p in probes:
        cols += list(p.columns)
    return cols


def run_loop(
    hw: Hardware,
    runner: PoseGraphRunner,
    gains: PDGains,
    duration_s: float,
    telemetry: TelemetryWriter,
    pose_source: PoseSource | None = None,
    probes: Sequence[Probe] = (),
    mode: CommandMode = "torque",
    lead_in_s: float = 0.0,
    steering: tuple[RotationLayer, Pilot] | None = None,
    progress: Callable[[LoopResult, float, BodyPose], None] | None = None,
    result: LoopResult | None = None,
) -> LoopResult:
    """Drive ``hw`` through the pose graph for ``duration_s`` (s) of backend time.

    The hardware must already be open and armed; the caller closes it. A
    :class:`HardwareFault` ends the run as ``failed`` with its message, an interrupt
    (Ctrl-C, SIGTERM) as ``failed`` and ``interrupted``, both keeping what the run measured;
    anything else propagates after the result is filled in.

    ``mode``: ``torque`` sends the host PD torque; ``position`` sends the desired angles
    (clamped to the joint limits) for the servos' own PID, and logs tau as NaN.
    ``lead_in_s``: first ramp the desired angles from where the joints stand to the stroke's
    first pose over this time (telemetry state -1); the stroke and its measures start after.
    ``steering``: the rotation layer and the pilot choosing its k_j after each pose update;
    the run ends early (``ok``) when the pilot is done. ``progress(result, t, pose)`` is
    called about once a second of wall time during the stroke (stroke time ``t``, s).
    ``result``: the caller's object to fill (and return), so that what the run measured is
    the caller's even if an exception (a second interrupt) leaves this function early; its
    ticks and stroke time are kept current tick by tick.
    """
    result = LoopResult() if result is None else result
    wall0 = time.perf_counter()
    nan_pose = BodyPose(com=np.full(3, math.nan), heading=math.nan)
    state = hw.read()
    pose = nan_pose
    k = np.zeros(len(PRIMITIVES))
    target = np.full(3, math.nan)

    def tick(q_des: F64, state_index: int) -> JointState:
        if mode == "torque":
            tau = gains.torque(q_des, state.q, state.dq)
            hw.write(JointCommand("torque", tau))
        else:
            tau = np.full(len(q_des), math.nan)
            hw.write(JointCommand("position", gains.clamp_angles(q_des)))
        power = state.power if state.power is not None else state.effort * state.dq
        row = [state.t, state_index, *pose.com, pose.heading, *pose.quat, float(power.sum())]
        row += [*target, *k]
        row += (
            np.stack((state.q, state.dq, q_des, tau, state.effort, power), axis=1).ravel().tolist()
        )
        for p in probes:
            row += p.sample()
        telemetry.row(row)
        if state_index >= 0:  # a stroke tick (not the lead-in), counted as its row is logged:
            result.ticks += 1  # an interrupt or fault in the wait or read keeps the count true
        hw.wait()
        return hw.read()

    t0 = state.t
    try:
        if lead_in_s > 0:
            q_from, q_to = state.q.copy(), runner.graph.matrix[runner.graph.initial]
            t_lead = state.t
            while state.t - t_lead < lead_in_s - 1e-9:
                frac = (state.t - t_lead) / lead_in_s
                pose = pose_source.pose() if pose_source else nan_pose
                state = tick(q_from + frac * (q_to - q_from), -1)
        t0 = state.t
        wall0 = time.perf_counter()  # the stroke's own wall time, after any lead-in
        runner.start(t0)
        last_said = time.perf_counter()
        pose = pose_source.pose() if pose_source else nan_pose
        result.start = pose
        result.cycle_com_x.append(float(pose.com[0]))
        result.cycle_t.append(state.t)
        matrix = None
        if steering is not None:
            rotation, pilot = steering
            k = pilot.update(pose, state.t)
            target = pilot.target()
            matrix = rotation.matrix(k)
        while state.t - t0 < duration_s - 1e-9:
            t_before = state.t
            state = tick(runner.desired(state.t, matrix), runner.state)
            result.sim_time_s = state.t - t0
            if progress is not None and time.perf_counter() - last_said >= PROGRESS_S:
                last_said = time.perf_counter()
                result.sim_time_s = state.t - t0
                progress(result, state.t - t0, pose)
            power = state.power if state.power is not None else state.effort * state.dq
            dt = state.t - t_before
            result.joint_work_j += dt * float(power.sum())
            result.positive_joint_work_j += dt * float(np.maximum(power, 0.0).sum())
            cycles_before = runner.cycles
            runner.advance(state.t)
            pose = pose_source.pose() if pose_source else nan_pose
            if runner.cycles > cycles_before:
                result.cycle_com_x.append(float(pose.com[0]))
                result.cycle_t.append(state.t)
            if steering is not None:
                k = pilot.update(pose, state.t)
                target = pilot.target()
                matrix = rotation.matrix(k)
                if pilot.done:
                    break
    except HardwareFault as exc:
        result.status, result.reason = "failed", str(exc)
    except KeyboardInterrupt:
        result.status, result.reason = "failed", "interrupted (Ctrl-C or SIGTERM)"
        result.interrupted = True
    finally:
        result.sim_time_s = state.t - t0
        result.wall_time_s = time.perf_counter() - wall0
        result.end = pose
        result.cycles = runner.cycles
        try:
            telemetry.flush()
        except HardwareFault as exc:  # the disk filled at the last flush: the run failed
            if result.status == "ok":
                result.status, result.reason = "failed", str(exc)
    return result
