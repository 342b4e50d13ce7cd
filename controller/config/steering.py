"""The ``steering`` section of a config: the trajectory layer's settings."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, StrictFloat

from controller.config.robot import Frozen


class Steering(Frozen):
    """The trajectory layer (paper, section 4.3): how it turns the swimmer toward a target."""

    turn_time_s: Annotated[StrictFloat, Field(ge=0, le=60)] = 0.0
    """An angle error is asked to close at error / turn_time, s (a first-order approach: no
    overshoot); 0 = two stroke cycles, long enough against the cycle-long averaging of the
    pose."""
    smoothing_s: Annotated[StrictFloat, Field(ge=0, le=30)] = 0.0
    """The body's orientation is averaged over this time before the errors are taken, s, so
    the stroke's own rocking is not steered against (0 = one stroke cycle)."""
    mode: Literal["auto", "direct", "bank"] = "auto"
    """``direct`` yaws and pitches toward the target and rolls to stay level; ``bank`` rolls
    into the turn and pitches round it, as fish and aircraft do; ``auto`` banks when the
    calibration shows pitch turning more than ``bank_ratio`` times faster than yaw."""
    max_bank_deg: Annotated[StrictFloat, Field(ge=0, le=90)] = 60.0
    """``bank``: the steepest roll into a turn, deg."""
    bank_ratio: Annotated[StrictFloat, Field(ge=1, le=100)] = 2.0
    """``auto``: how many times faster pitch must turn than yaw to bank."""
    relax_s: Annotated[StrictFloat, Field(gt=0, le=60)] = 3.0
    """A teleop nudge of the target decays over this time, s."""
    max_climb_deg: Annotated[StrictFloat, Field(gt=0, le=90)] = 30.0
    """The steepest climb or dive it steers along toward a target, deg."""
    default_radius_m: Annotated[StrictFloat, Field(gt=0, le=100)] = 0.5
    """The radius of a waypoint that gives none, m: how near counts as passed."""
    roll_time_s: Annotated[StrictFloat, Field(ge=0, le=60)] = 0.0
    """Like ``turn_time_s`` for the roll back to level (or into a bank), s; 0 =
    ``turn_time_s``."""
    wide_turns: bool = True
    """Where a target lies inside the tightest turn toward it (the calibration's turn rate
    and turning speed), swim on before turning onto it."""
