"""Raw servo units <-> SI, the only place they are converted.

Per joint: angle (rad) = direction · (tick - zero) · 2π/ticks_per_turn, zero = zero_tick +
zero_offset_ticks + direction · zero_offset_deg/360 · ticks_per_turn (the measured zero);
velocity (rad/s) = direction · raw · 0.229 rpm; current (A) = direction · raw · unit (mA);
torque (N·m) = current · torque_constant.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from controller.config.schema import Config
from controller.errors import InputError
from controller.interfaces import F64
from controller.stroke.servo_model import VELOCITY_UNIT
from firmware_bridge.control_table import ControlTable, load_table


@dataclass(frozen=True)
class JointUnits:
    """Conversions for every joint of a servo robot, in the robot's joint order."""

    ids: tuple[int, ...]
    models: tuple[str, ...]
    tables: tuple[ControlTable, ...]
    direction: F64
    zero: F64  # tick at angle 0
    rad_per_tick: F64
    amp_per_unit: F64
    torque_constant: F64  # N·m/A
    lower: F64  # rad
    upper: F64  # rad

    @classmethod
    def from_config(cls, config: Config) -> JointUnits:
        """Conversions from the robot description; raises KeyError for an unknown model."""
        hs = config.robot.hinges
        maps = [h.servo for h in hs]
        if None in maps:
            raise ValueError("every hinge needs a servo")
        servos = [m for m in maps if m is not None]
        tables = tuple(load_table(m.model) for m in servos)
        specs = [config.servo_models[m.model] for m in servos]
        return cls(
            ids=tuple(m.id for m in servos),
            models=tuple(m.model for m in servos),
            tables=tables,
            direction=np.array([m.direction for m in servos], dtype=float),
            zero=np.array(
                [
                    t.zero_tick
                    + m.zero_offset_ticks
                    + m.direction * m.zero_offset_deg / 360.0 * t.ticks_per_turn
                    for t, m in zip(tables, servos, strict=True)
                ],
                dtype=float,
            ),
            rad_per_tick=np.array([2 * math.pi / t.ticks_per_turn for t in tables]),
            amp_per_unit=np.array([s.current_unit_ma / 1000.0 for s in specs]),
            torque_constant=np.array([s.torque_constant for s in specs]),
            lower=np.array([h.range_rad[0] for h in hs]),
            upper=np.array([h.range_rad[1] for h in hs]),
        )

    def angle(self, ticks: F64) -> F64:
        """Present Position ticks -> rad."""
        out: F64 = self.direction * (ticks - self.zero) * self.rad_per_tick
        return out

    def ticks(self, angle: F64) -> F64:
        """rad -> Goal Position ticks (rounded)."""
        out: F64 = np.round(self.direction * angle / self.rad_per_tick + self.zero)
        return out

    def velocity(self, raw: F64) -> F64:
        """Present Velocity units -> rad/s."""
        out: F64 = self.direction * raw * VELOCITY_UNIT
        return out

    def velocity_units(self, rate: F64) -> F64:
        """rad/s -> Present Velocity units (rounded)."""
        out: F64 = np.round(self.direction * rate / VELOCITY_UNIT)
        return out

    def current(self, raw: F64) -> F64:
        """Present Current units -> A."""
        out: F64 = self.direction * raw * self.amp_per_unit
        return out

    def torque(self, raw_current: F64) -> F64:
        """Present Current units -> N·m."""
        out: F64 = self.current(raw_current) * self.torque_constant
        return out

    def current_units(self, torque: F64) -> F64:
        """N·m -> Goal Current units (rounded)."""
        out: F64 = np.round(self.direction * torque / self.torque_constant / self.amp_per_unit)
        return out

    def limit_ticks(self) -> tuple[F64, F64]:
        """(Min, Max) Position Limit ticks of each joint's range."""
        a, b = self.ticks(self.lower), self.ticks(self.upper)
        return np.minimum(a, b), np.maximum(a, b)


def check_models(config: Config, source: str) -> None:
    """Every servo model of the robot has a control table; InputError naming the key."""
    for key, h in config.robot.hinge_keys():
        if h.servo is None:
            continue
        try:
            load_table(h.servo.model)
        except KeyError:
            raise InputError(
                source, f"{key}.servo.model", f"no control table for {h.servo.model!r} in "
                "dynamixel_easy_sdk (see `dynswim bus scan` for what your servos are)"
            ) from None  # fmt: skip
