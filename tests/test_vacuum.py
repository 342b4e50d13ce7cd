"""Propulsion comes from the fluid alone: stroking in a vacuum, internal forces never move the
centre of mass. Gravity and buoyancy are the only external forces, so the COM must follow
the analytic buoyancy-gravity balance exactly and horizontal momentum must stay zero."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pytest

from controller.app.backends import command_mode
from controller.config.schema import load_config
from controller.interfaces import JointCommand
from controller.stroke.pd import PDGains
from controller.stroke.pose_graph import load_pose_graph
from tests.helpers import ROOT, stroke
from twin.plant import TwinHardware

G = 9.81
RUN_S = 200 / 30  # the default run
ROBOTS = [
    (ROOT / "config" / "humanoid.yaml", ROOT / "poses" / "breaststroke.yaml"),
    (ROOT / "config" / "tankbot.yaml", ROOT / "poses" / "tankbot_breaststroke.yaml"),
]


def momentum(tw: TwinHardware) -> np.ndarray:
    """Total linear momentum of the swimmer (kg·m/s, world), from MuJoCo's body velocities."""
    total = np.zeros(3)
    vel = np.zeros(6)
    for b in range(1, tw.model.nbody):
        mujoco.mj_objectVelocity(tw.model, tw.data, mujoco.mjtObj.mjOBJ_BODY, b, vel, 0)
        total += tw.model.body_mass[b] * vel[3:]
    return total


def analytic_rise(config_path: Path, overrides: tuple[str, ...], t: float, h: float) -> float:
    """COM height (m) after ``t`` s from rest under net buoyancy minus weight, integrated by
    the semi-implicit Euler rule the twin steps with: z = a t (t + h) / 2."""
    robot = load_config(config_path, overrides).robot
    volume = sum(b.volume for b in robot.bodies)
    a = G * (1000.0 * volume / robot.total_mass_kg - 1.0)
    return 0.5 * a * t * (t + h)


@pytest.mark.parametrize(("config_path", "poses_path"), ROBOTS, ids=["humanoid", "tankbot"])
def test_vacuum_com_follows_buoyancy_and_gravity_only(config_path: Path, poses_path: Path) -> None:
    """Default settings, the whole default run: horizontal COM drift <= 1 mm (it was 0.23 m
    on the humanoid before the momentum balance), height as the analytic balance says."""
    overrides = ("fluid.model=none",)
    tw = stroke(overrides, RUN_S, config_path, poses_path)
    com = tw.pose().com
    assert np.hypot(com[0], com[1]) <= 1e-3
    h = float(tw.model.opt.timestep)
    expected = analytic_rise(config_path, overrides, float(tw.data.time), h)
    assert abs(com[2] - expected) <= 1e-4
    mass = float(tw.model.body_subtreemass[1])
    # what is left is the last step's own error (the balance takes it out one step later)
    np.testing.assert_allclose(momentum(tw)[:2], 0.0, atol=1e-4 * mass)  # 0.1 mm/s


@pytest.mark.parametrize("integrator", ["Euler", "implicit"])
def test_every_integrator_keeps_the_com_in_a_vacuum(integrator: str) -> None:
    """The other integrator choices, at the default step (implicit drifted 4.2 m before)."""
    tw = stroke(("fluid.model=none", f"sim.integrator={integrator}"), RUN_S)
    assert np.hypot(*tw.pose().com[:2]) <= 1e-3


def test_free_fall_is_not_a_blow_up() -> None:
    """Without buoyancy the swimmer falls freely past sim.max_speed (50 m/s) within the run;
    only relative motion counts toward the divergence check."""
    tw = stroke(("fluid.model=none", "fluid.buoyancy=false"), RUN_S)
    assert momentum(tw)[2] / tw.model.body_subtreemass[1] < -60.0  # m/s, falling
    assert np.hypot(*tw.pose().com[:2]) <= 1e-3


@pytest.mark.parametrize(("config_path", "poses_path"), ROBOTS, ids=["humanoid", "tankbot"])
def test_a_sudden_internal_motion_does_not_move_the_com_even_for_one_step(
    config_path: Path, poses_path: Path
) -> None:
    """Every joint's rate jumps by 1 rad/s at once (what an impact or a servo that snaps does
    inside the body): the momentum keeper takes the spurious momentum out at the next step,
    and the centre of mass, which the state already moved with it during that step, is put
    back too (the dt·ΔP/M part of the shift). Horizontal COM within 1 µm of where it was at
    every step; it jumped 38-50 µm in the first step without that part."""
    config = load_config(config_path, ("fluid.model=none", "fluid.buoyancy=false"))
    graph = load_pose_graph(poses_path, config.robot)
    tw = TwinHardware(config)
    tw.open()
    q0 = graph.matrix[graph.initial]
    tw.set_pose(q0)
    tw.arm()
    if command_mode(config) == "torque":  # hold the pose
        st = tw.read()
        tw.write(JointCommand("torque", PDGains.from_robot(config.robot).torque(q0, st.q, st.dq)))
    else:
        tw.write(JointCommand("position", q0))
    mujoco.mj_forward(tw.model, tw.data)
    root = tw.model.joint("root").id
    body = int(tw.model.jnt_bodyid[root])
    com0 = tw.data.subtree_com[body, :2].copy()
    dofs = [int(tw.model.jnt_dofadr[j]) for j in range(tw.model.njnt) if j != root]
    tw.data.qvel[dofs] += 1.0  # rad/s
    for _ in range(20):  # physics steps, each with its momentum correction
        tw.step()
        mujoco.mj_forward(tw.model, tw.data)
        assert np.hypot(*(tw.data.subtree_com[body, :2] - com0)) <= 1e-6
