"""The energy books at the joint limits in a vacuum: a limb swung into its limit loses its
energy to the limit constraint, and the books say so."""

from __future__ import annotations

import math

import numpy as np
import pytest

from controller.config.schema import Config
from controller.interfaces import JointCommand
from twin.plant import TwinHardware


def limb(h: float) -> Config:
    """A base and a 0.4 m limb on a +-30 degree hinge with an undamped PD spring, each box
    of water's density (buoyancy holds each where it is), in a vacuum: no drag, no damping."""
    hinge = {"name": "j", "axis": [0, 1, 0], "range_deg": [-30, 30], "kp": 30, "kd": 0,
             "torque_limit": 50}  # fmt: skip
    bodies = [
        {"name": "base", "size": [0.3, 0.2, 0.1], "mass_share": 6 / 7},
        {"name": "arm", "parent": "base", "anchor": [0.15, 0, 0], "center": [0.2, 0, 0],
         "size": [0.4, 0.05, 0.05], "mass_share": 1 / 7, "joint": {"name": "j", "hinges": [hinge]}},
    ]  # fmt: skip
    return Config.model_validate(
        {
            "robot": {"name": "limb", "total_mass_kg": 7.0, "bodies": bodies},
            "fluid": {"model": "none", "buoyancy": True},
            "sim": {"timestep": h},
            "control": {"rate_hz": 1 / h},
        }
    )


@pytest.mark.parametrize("h", [0.0005, 0.0007, 0.002])
def test_a_limb_swung_into_its_limit_books_the_limit_work(h: float) -> None:
    """The PD spring pulls the limb to a target at its limit, which it reaches at speed and
    runs into: the limit's soft constraint (MuJoCo's default, critically damped) takes
    energy every time, and its work h f·(v0 + v1)/2 of qfrc_constraint closes the books
    within 5% of it: measured 0.08% (0.5 ms), 0.11% (0.7 ms), 0.26% (2 ms) of the 4.1 J
    it takes. Without it the residual is the whole limit work.

    (The humanoid's vacuum stroke leaves 10.8 J at 0.5 ms, but not at its limits: with
    MuJoCo's limits switched off it leaves 10.77 J, and it falls with the step, 3.0 J at
    0.25 ms and 1.5 J at 0.125 ms: the Euler integrator's own error in the fast swings, where
    the hips' rates alternate step to step near their gimbal lock. The Stokes run leaves
    about the same, 10.3 J, but on 1989 J of net joint work; in a vacuum the limbs give back
    what the joints put in, 8.65 J net of 13.6 kJ moved through them.)"""
    tw = TwinHardware(limb(h))
    tw.open()
    tw.arm()
    tw.write(JointCommand("position", np.array([math.radians(30)])))  # the upper limit
    constrained = 0
    for _ in range(round(1.0 / h)):
        tw.step()
        constrained += tw.data.nefc > 0
    b = tw.ledger.budget()
    assert b is not None
    assert constrained > 10  # it sat in its limit for many steps
    assert b["limits"] < -1.0  # J: the spring's energy, 1/2 kp (30 deg)² = 4.1 J, drains
    assert abs(b["residual"]) <= 0.05 * abs(b["limits"])
