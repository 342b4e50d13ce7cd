"""Added mass against analytic cases: a plate accelerating broadside and obliquely, its added
inertia in rotation, and a free body whose kinetic energy plus the water's is conserved."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from controller.config.schema import Config
from tests.helpers import WATER, twin_at_rest
from twin.added_mass import body_added_mass, plate_added_mass
from twin.panels import box_panels
from twin.plant import TwinHardware

G = 9.81
PLATE = (0.4, 0.3, 0.01)  # m
NO_DRAG = {"model": "quadratic", "drag_coefficient": 0.0, "skin_friction": 0.0}


def plate_robot(size: tuple[float, float, float], fluid: dict[str, object]) -> Config:
    """A plate of water's density with a 2 mm, 0.1 g tag on a limp hinge: a lone free body
    has 'simple' dofs that MuJoCo's sparse inertia cannot couple."""
    mass = size[0] * size[1] * size[2] * WATER
    hinge = {"name": "tag", "axis": [0, 0, 1], "range_deg": [-90, 90], "kp": 0, "kd": 0,
             "torque_limit": 1}  # fmt: skip
    bodies = [
        {"name": "plate", "size": list(size), "mass_share": 1 - 1e-4},
        {"name": "tag", "parent": "plate", "size": [0.002] * 3, "mass_share": 1e-4,
         "joint": {"name": "tag", "hinges": [hinge]}},
    ]  # fmt: skip
    return Config.model_validate(
        {
            "robot": {"name": "plate", "total_mass_kg": mass, "bodies": bodies},
            "fluid": fluid,
            "sim": {"timestep": 0.001},
            "control": {"rate_hz": 1000},
        }
    )


def test_plate_coefficients() -> None:
    """C_A rho pi (a/2)² b with DNV-RP-H103's C_A: 0.579 for a square, 1 for a long strip."""
    assert plate_added_mass(0.2, 0.2, WATER) == pytest.approx(0.579 * WATER * math.pi * 0.01 * 0.2)
    strip = plate_added_mass(0.01, 100.0, WATER)
    assert strip == pytest.approx(WATER * math.pi * 0.005**2 * 100.0, rel=1e-3)


def test_plate_falls_broadside_with_its_added_mass() -> None:
    """Weight alone (no buoyancy, no drag) on a plate falling broadside: a = g m / (m + m_a),
    here 0.06 g (m_a is 15x the plate's mass)."""
    tw = twin_at_rest(plate_robot(PLATE, {**NO_DRAG, "buoyancy": False}))
    tw.arm()
    for _ in range(200):
        tw.step()
    m = float(tw.model.body_subtreemass[1])
    expected = -G * m / (m + plate_added_mass(PLATE[0], PLATE[1], WATER))
    assert tw.data.qvel[2] / tw.data.time == pytest.approx(expected, rel=1e-3)


def test_tilted_plate_accelerates_along_the_added_mass_tensor() -> None:
    """Tilted 30 degrees, the same plate accelerates as (m I + R diag(m_a) Rᵀ) a = m g says:
    mostly along its own plane, where the water barely follows."""
    tw = TwinHardware(plate_robot(PLATE, {**NO_DRAG, "buoyancy": False}))
    tw.open()
    a = math.radians(30)
    tw.data.qpos[3:7] = [math.cos(a / 2), 0.0, math.sin(a / 2), 0.0]
    tw._settle()
    tw.arm()
    for _ in range(200):
        tw.step()
    m = float(tw.model.body_subtreemass[1])
    L, W, T = PLATE
    diag = [plate_added_mass(W, T, WATER), plate_added_mass(L, T, WATER),
            plate_added_mass(L, W, WATER)]  # fmt: skip
    R = tw.data.xmat[1].reshape(3, 3)
    mass = m * np.eye(3) + R @ np.diag(diag) @ R.T
    expected = np.linalg.solve(mass, [0.0, 0.0, -m * G])
    np.testing.assert_allclose(tw.data.qvel[:3] / tw.data.time, expected, rtol=2e-3, atol=1e-4)


def test_added_inertia_of_a_plate_turning_about_its_midline() -> None:
    """Each point carries its share of the face's added mass, so a plate turning about an
    in-plane axis drags m_a L²/12 of water inertia (the 2x2 Gauss points are exact here)."""
    L, W, T = PLATE
    body = plate_robot(PLATE, NO_DRAG).robot.bodies[0]
    A = body_added_mass(body, box_panels(PLATE, (0.0, 0.0, 0.0), 2), 0, WATER)
    broad, edge = plate_added_mass(L, W, WATER), plate_added_mass(W, T, WATER)
    assert A[1, 1] == pytest.approx(broad * L**2 / 12 + edge * T**2 / 12, rel=1e-9)
    assert A[5, 5] == pytest.approx(broad, rel=1e-12)  # translation along the normal
    np.testing.assert_allclose(A, A.T, atol=1e-12)


def test_free_plate_keeps_body_plus_water_energy() -> None:
    """Neutrally buoyant, no drag, set tumbling: the water's kinetic energy 1/2 xiᵀ A xi and
    the plate's trade back and forth, their sum stays put (the velocity part of the force,
    -A·(cdof_dot v), is what makes this hold)."""
    tw = TwinHardware(plate_robot(PLATE, NO_DRAG))
    tw.open()
    tw.data.qvel[:6] = [0.3, -0.1, 0.2, 1.0, 2.0, 0.5]
    tw._settle()
    tw.arm()

    def energy() -> float:
        mujoco.mj_forward(tw.model, tw.data)
        mujoco.mj_energyVel(tw.model, tw.data)
        am = tw.added
        assert am is not None
        am.before_step2(tw.data)  # refresh the com-based added mass at this pose
        water = sum(
            0.5 * xi @ A @ xi for xi, A in zip(tw.data.cvel[am.body_ids], am.A_com, strict=True)
        )
        return float(tw.data.energy[1] + water)

    e0 = energy()
    for _ in range(1000):
        tw.step()
    assert energy() == pytest.approx(e0, rel=2e-3)
