"""The twin's physics step (``sim``) and the control loop's rate (``control``) of a config."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, StrictFloat

from controller.config.robot import Frozen

MIN_TIMESTEP_S = 1e-5  # s: a smaller step takes hours per simulated second
MIN_RATE_HZ = 1.0  # Hz: a slower loop is not a controller (and simulates for ever)


class Sim(Frozen):
    """Physics settings of the twin."""

    timestep: Annotated[StrictFloat, Field(ge=MIN_TIMESTEP_S, le=0.01)] = 0.0005
    """Physics step, s (the default is the humanoid's, checked within 1% of a converged
    reference: check a new robot's own before trusting a coarser one)."""
    integrator: Literal["implicitfast", "implicit", "Euler"] = "Euler"
    """MuJoCo's integrator (Euler: as accurate as implicitfast at 0.5 ms on the humanoid,
    for less)."""
    max_speed: Annotated[StrictFloat, Field(gt=0, le=1e4)] = 50.0
    """A joint rate (rad/s), spin (rad/s) or root speed relative to the centre of mass (m/s)
    above this ends the run as diverged."""


class Control(Frozen):
    """Control loop settings."""

    rate_hz: Annotated[StrictFloat, Field(ge=MIN_RATE_HZ, le=2000)] = 250.0
    """The outer rate, Hz: how often the pose graph sets new desired angles (and a servo
    robot's host PD or servos get a command); its period may not be below ``sim.timestep``."""
    degraded_budget: Annotated[StrictFloat, Field(ge=0, le=1)] = 0.05
    """A bus or mock run whose late ticks, missed control periods or failed bus cycles pass
    this fraction of its control periods, or any run whose steering was held for want of a
    fresh pose on more than this fraction of its ticks, ends ``degraded`` (exit 1)."""
