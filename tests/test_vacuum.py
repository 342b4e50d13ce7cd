"""Propulsion comes from the fluid alone: stroking in a vacuum, internal forces never move the
centre of mass. Gravity and buoyancy are the only external forces, so the COM must follow
the analytic buoyancy-gravity balance exactly and horizontal momentum must stay zero."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pytest

from controller.config.schema import load_config
from tests.helpers import stroke
from twin.plant import TwinHardware

G = 9.81
RUN_S = 200 / 30  # the default run
ROBOTS = [
    (Path("config/humanoid.yaml"), Path("poses/breaststroke.yaml")),
    (Path("config/tankbot.yaml"), Path("poses/tankbot_breaststroke.yaml")),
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
