"""The twin's physics step (``sim``) and the control loop's rate (``control``) of a config."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, StrictFloat

from controller.config.robot import Frozen

MIN_TIMESTEP_S = 1e-5  # s: a smaller step takes hours per simulated second
MIN_RATE_HZ = 1.0  # Hz: a slower loop is not a controller (and simulates for ever)


class Sim(Frozen):
    """Physics settings of the twin."""

    timestep: Annotated[StrictFloat, Field(ge=MIN_TIMESTEP_S, le=0.01)] = 0.002
    """Physics step, s."""
    integrator: Literal["implicitfast", "implicit", "Euler"] = "implicitfast"
    """MuJoCo's integrator."""
    max_speed: Annotated[StrictFloat, Field(gt=0, le=1e4)] = 50.0
    """A joint rate (rad/s), spin (rad/s) or root speed relative to the centre of mass (m/s)
    above this ends the run as diverged."""


class Control(Frozen):
    """Control loop settings."""

    rate_hz: Annotated[StrictFloat, Field(ge=MIN_RATE_HZ, le=2000)] = 250.0
    """The outer rate, Hz: how often the pose graph sets new desired angles (and a servo
    robot's host PD or servos get a command); its period may not be below ``sim.timestep``."""
