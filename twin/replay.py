"""A finished run replayed from its run directory: the pose and forces at each video frame.

The telemetry logs, per control tick, the whole-body centre of mass (``com_x/y/z``), the root
body's orientation (``qw..qz``), every hinge angle (``q_<hinge>``) and, on the twin, the mean
fluid force on each body (``drag_<body>_x/y/z``). That is the whole configuration of the
swimmer: the hinges and the root's orientation fix the shape, and the root's position is the
one that puts the model's centre of mass at ``com``. Nothing here touches a running physics.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np
from numpy.typing import NDArray

from controller.config.schema import Config, load_config
from controller.config.yamlio import load_yaml
from controller.errors import InputError
from controller.interfaces import F64, I64
from controller.records.reader import CONFIG, TELEMETRY, Run, load_run
from twin.builder import ROOT_JOINT

LEAD_IN_STATE = -1  # telemetry state of the bus backends' ramp to the first pose


def columns(run: Run, names: list[str]) -> F64:
    """Several telemetry columns side by side, shape (ticks, len(names)); InputError naming
    telemetry.csv and the first missing column."""
    missing = [n for n in names if n not in run.columns]
    if missing:
        raise InputError(str(run.path / TELEMETRY), missing[0], "column missing")
    return np.stack([run[n] for n in names], axis=1)


def frame_rows(t: F64, fps: float) -> I64:
    """Telemetry row shown by each video frame: frame k shows time t[0] + k/fps (s), the
    nearest tick; frames run while that time is within half a tick of the last row."""
    if len(t) == 1:
        return np.zeros(1, dtype=np.int64)
    tick = float(np.median(np.diff(t)))
    span = float(t[-1] - t[0]) + 0.5 * tick
    count = math.floor(span * fps + 1e-9) + 1
    times = t[0] + np.arange(count) / fps
    right = np.clip(np.searchsorted(t, times), 1, len(t) - 1)
    nearer_left = (times - t[right - 1]) <= (t[right] - times)
    out: I64 = np.where(nearer_left, right - 1, right).astype(np.int64)
    return out


def held_pose_rows(posed: NDArray[np.bool_]) -> I64:
    """For each tick, the latest tick at or before it with a body pose (a tracker that lost
    the body for a while: the body is drawn where it was last seen), or the first posed
    tick before any pose arrived. ``posed`` must have at least one True."""
    index = np.where(posed, np.arange(len(posed)), -1)
    latest = np.maximum.accumulate(index)
    out: I64 = np.where(latest < 0, int(np.argmax(posed)), latest).astype(np.int64)
    return out


@dataclass(frozen=True)
class Replay:
    """A run, frame by frame: per frame the time (s), pose and forces (N, world)."""

    run_dir: Path
    run: Run  # the run directory as read, every telemetry column at every tick
    config: Config
    fps: float
    state_names: tuple[str, ...]
    t: F64  # (frames,) s
    state: I64  # (frames,) index into state_names, -1 in a lead-in
    com: F64  # (frames, 3) m, whole-body centre of mass
    quat: F64  # (frames, 4) root body orientation (w, x, y, z)
    q: F64  # (frames, hinges) rad, in the robot's hinge order
    forces: F64 | None  # (frames, bodies, 3) N, mean fluid force; None without a drag probe
    target: F64  # (frames, 3) m, the steering target; NaN where there is none
    com_path: F64  # (ticks, 3) m, every tick's centre of mass (the trail)

    @property
    def frames(self) -> int:
        """Number of video frames."""
        return len(self.t)

    def state_name(self, frame: int) -> str:
        """The pose graph state shown at ``frame`` ('lead-in' on a bus backend's ramp)."""
        s = int(self.state[frame])
        if s == LEAD_IN_STATE:
            return "lead-in"
        return self.state_names[s] if 0 <= s < len(self.state_names) else ""


def load_replay(run_dir: Path, fps: float, trusted: tuple[str, ...] = ()) -> Replay:
    """Read ``run_dir`` (config.yaml, poses.yaml, telemetry.csv; see
    :func:`controller.records.reader.load_run`)
    into frames at ``fps``; ``trusted``: the installed modules its flow function may name
    (``--trust-flow-module``: a run directory's config is a config like any other).

    Raises InputError for a missing directory or file, a missing column, or telemetry without
    a body pose (a backend with no body tracker logs the centre of mass as NaN).
    """
    run = load_run(run_dir)
    config = load_config(run_dir / CONFIG, trusted_flow_modules=trusted)
    poses_file = run_dir / "poses.yaml"
    states = load_yaml(poses_file).get("states") if poses_file.exists() else None
    names = tuple(str(k) for k in states) if isinstance(states, dict) else ()
    t = run.t
    rows = frame_rows(t, fps)
    com_all = columns(run, ["com_x", "com_y", "com_z"])
    quat_all = columns(run, ["qw", "qx", "qy", "qz"])
    finite = np.isfinite(np.concatenate([com_all, quat_all], axis=1))
    posed: NDArray[np.bool_] = np.asarray(finite.all(axis=1), dtype=np.bool_)
    if not posed.any():
        raise InputError(
            str(run_dir / TELEMETRY),
            "com_x",
            "no body pose logged (this backend has no body tracker)",
        )
    held = held_pose_rows(posed)[rows]
    com, quat = com_all[held], quat_all[held]
    q = columns(run, [f"q_{h}" for h in config.robot.hinge_names])[rows]
    bodies = [b.name for b in config.robot.bodies]
    forces = None
    if all(f"drag_{b}_x" in run.columns for b in bodies):
        cols = [f"drag_{b}_{a}" for b in bodies for a in "xyz"]
        block = columns(run, cols)[rows].reshape(len(rows), len(bodies), 3)
        forces = np.nan_to_num(block) if np.isfinite(block).any() else None
    if all(c in run.columns for c in ("target_x", "target_y", "target_z")):
        target = columns(run, ["target_x", "target_y", "target_z"])[rows]
    else:
        target = np.full((len(rows), 3), math.nan)
    return Replay(
        run_dir=run_dir,
        run=run,
        config=config,
        fps=fps,
        state_names=names,
        t=t[rows] - t[0],
        state=columns(run, ["state"])[rows, 0].astype(np.int64),
        com=com,
        quat=quat,
        q=q,
        forces=forces,
        target=target,
        com_path=com_all[posed],
    )


class Poser:
    """Puts a MuJoCo model of the robot in a logged pose (hinges, root orientation, COM)."""

    def __init__(self, model: mujoco.MjModel, config: Config) -> None:
        self.model = model
        self.data = mujoco.MjData(model)
        root = model.joint(ROOT_JOINT)
        self._root = int(root.qposadr[0])
        self._root_body = int(model.body(config.robot.root.name).id)
        self._qadr = np.array(
            [model.joint(h).qposadr[0] for h in config.robot.hinge_names], dtype=np.int64
        )

    def set(self, com: F64, quat: F64, q: F64) -> None:
        """Set hinges ``q`` (rad) and root orientation ``quat`` (w, x, y, z), and move the
        root so that the whole-body centre of mass is at ``com`` (m); kinematics updated."""
        m, d = self.model, self.data
        d.qpos[self._qadr] = q
        d.qpos[self._root : self._root + 3] = 0.0
        d.qpos[self._root + 3 : self._root + 7] = quat / np.linalg.norm(quat)
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        d.qpos[self._root : self._root + 3] = com - d.subtree_com[self._root_body]
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)

    def com(self) -> F64:
        """The model's whole-body centre of mass now (m)."""
        out: F64 = self.data.subtree_com[self._root_body].copy()
        return out
