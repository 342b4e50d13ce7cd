"""Propulsion comes from the fluid alone: stroking in a vacuum conserves horizontal momentum,
and the centre of mass moves only by the integrator's O(dt) position error."""

from __future__ import annotations

import mujoco
import numpy as np

from tests.helpers import stroke
from twin.hardware import TwinHardware


def momentum(tw: TwinHardware) -> np.ndarray:
    """Total linear momentum of the swimmer (kg·m/s, world)."""
    total = np.zeros(3)
    vel = np.zeros(6)
    for b in range(1, tw.model.nbody):
        mujoco.mj_objectVelocity(tw.model, tw.data, mujoco.mjtObj.mjOBJ_BODY, b, vel, 0)
        total += tw.model.body_mass[b] * vel[3:]
    return total


VACUUM = ("fluid.model=none", "fluid.buoyancy=false")


def test_vacuum_momentum_and_com_drift_are_integration_error() -> None:
    """Stroking in a vacuum, the only external force is gravity, so horizontal momentum and
    COM position would stay zero; semi-implicit Euler in joint coordinates keeps them only to
    O(dt), so both shrink in proportion as the step is halved."""
    runs = [stroke((*VACUUM, f"sim.timestep={dt}"), 2.0) for dt in (0.002, 0.001, 0.0005)]
    drift = [abs(float(tw.pose().com[0])) for tw in runs]
    px = [abs(float(momentum(tw)[0])) for tw in runs]
    assert drift[0] < 0.03  # m over 2 s at the default step, vs ~0.2 m swum in the fluid
    for err in (drift, px):
        assert err[0] / err[1] > 1.5 and err[1] / err[2] > 1.5
    assert all(abs(float(momentum(tw)[1])) < 1e-6 for tw in runs)  # mirror symmetry: no y
    assert momentum(runs[0])[2] < -1000  # falling: gravity acts
