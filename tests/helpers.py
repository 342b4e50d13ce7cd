"""Small robots and settings for physics tests."""

from __future__ import annotations

import contextlib
import logging
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
import pytest

from controller.app.backends import command_mode
from controller.config.schema import Config, load_config
from controller.interfaces import JointCommand
from controller.stroke.pd import PDGains
from controller.stroke.pose_graph import PoseGraphRunner, load_pose_graph
from twin.plant import TwinHardware

ROOT = Path(__file__).resolve().parent.parent  # the repository: tests run from any directory
WATER = 1000.0  # kg/m³


@contextlib.contextmanager
def dynswim_log(caplog: pytest.LogCaptureFixture) -> Iterator[list[logging.LogRecord]]:
    """The records of the ``dynswim`` loggers while the block runs (the ``dynswim`` logger
    does not propagate to the root, where caplog listens, once the CLI has set it up)."""
    log = logging.getLogger("dynswim")
    level, propagate = log.level, log.propagate
    log.addHandler(caplog.handler)
    log.setLevel(logging.DEBUG)
    log.propagate = False  # caplog's handler also sits on the root: one copy of each record
    try:
        yield caplog.records
    finally:
        log.removeHandler(caplog.handler)
        log.setLevel(level)
        log.propagate = propagate


def box_config(
    size: tuple[float, float, float],
    density: float,
    fluid: dict[str, Any] | None = None,
    panels: int = 2,
    timestep: float = 0.001,
) -> Config:
    """A one-box "robot" of the given size (m) and density (kg/m³)."""
    mass = size[0] * size[1] * size[2] * density
    return Config.model_validate(
        {
            "robot": {
                "name": "box",
                "total_mass_kg": mass,
                "bodies": [{"name": "box", "size": list(size), "mass_share": 1.0}],
            },
            # the drag laws alone: a lone free body cannot carry added mass (test_added_mass)
            "fluid": {"panels": panels, "added_mass": False, **(fluid or {})},
            "sim": {"timestep": timestep},
            "control": {"rate_hz": 1.0 / timestep},
        }
    )


def twin_at_rest(config: Config) -> TwinHardware:
    """An opened twin with its root at the origin, at rest."""
    tw = TwinHardware(config)
    tw.open()
    return tw


def set_root_velocity(tw: TwinHardware, lin: Any, ang: Any = (0.0, 0.0, 0.0)) -> None:
    """Set the free root's world linear velocity (m/s) and body-frame angular velocity."""
    adr = tw.model.joint("root").dofadr[0]
    tw.data.qvel[adr : adr + 3] = np.asarray(lin, dtype=float)
    tw.data.qvel[adr + 3 : adr + 6] = np.asarray(ang, dtype=float)


def fluid_wrench(tw: TwinHardware) -> np.ndarray:
    """Drag force and torque (world, about the COM) on body 0 from the current state."""
    mujoco.mj_step1(tw.model, tw.data)
    tw.apply_fluid()
    fl = tw.fluid
    assert fl is not None
    out: np.ndarray = fl.drag[0].copy()
    return out


def fluid_wrench_total(tw: TwinHardware) -> np.ndarray:
    """Fluid force (N, world) summed over every body, from the current state."""
    mujoco.mj_step1(tw.model, tw.data)
    tw.apply_fluid()
    fl = tw.fluid
    assert fl is not None
    out: np.ndarray = fl.drag[:, :3].sum(axis=0)
    return out


def stroke(
    overrides: tuple[str, ...] = (),
    seconds: float = 1.0,
    config_path: Path = ROOT / "config" / "humanoid.yaml",
    poses_path: Path = ROOT / "poses" / "breaststroke.yaml",
) -> TwinHardware:
    """Swim the pose graph on the twin for ``seconds``; return the twin, kinematics fresh."""
    config = load_config(config_path, overrides)
    graph = load_pose_graph(poses_path, config.robot)
    tw = TwinHardware(config)
    tw.open()
    tw.set_pose(graph.matrix[graph.initial])
    tw.arm()
    runner, gains = PoseGraphRunner(graph), PDGains.from_robot(config.robot)
    mode = command_mode(config)
    runner.start(0.0)
    while tw.data.time < seconds - 1e-9:
        st = tw.read()
        runner.advance(st.t)
        q_des = runner.desired(st.t)
        if mode == "torque":
            tw.write(JointCommand("torque", gains.torque(q_des, st.q, st.dq)))
        else:
            tw.write(JointCommand("position", q_des))
        tw.wait()
    mujoco.mj_forward(tw.model, tw.data)
    return tw
