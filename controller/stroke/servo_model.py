"""How a Dynamixel X-series servo turns a command into shaft torque, in SI units.

Used by the twin (to model the servos of a servo-built robot) and by the virtual servos on
the mock bus, so both move the same way. The motor is a DC motor behind a gearbox: at duty
d in [-1, 1] and shaft speed w it gives stall_torque · (d - w / no_load_speed), and its
current is torque / torque_constant, capped by the Current Limit.

- Current mode (``host_pd``): the servo's current loop tracks the goal current; the torque
  is torque_constant · current, but never beyond what full duty gives at this speed.
- Current-based position mode (``servo_pd``, operating mode 5): the servo's position PID
  (e-manual: P/128, I/65536, D/16 per tick of error, output in PWM units of 1/885 duty) sets
  the duty, and the current stays under Goal Current (set to the current limit).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from controller.config.schema import Config
from controller.interfaces import F64

TICKS_PER_TURN = 4096  # X series: 12-bit absolute encoder
RAD_PER_TICK = 2.0 * math.pi / TICKS_PER_TURN
PWM_FULL = 885.0  # PWM units at 100 % duty
VELOCITY_UNIT = 0.229 * 2.0 * math.pi / 60.0  # rad/s per Present Velocity unit
PID_PERIOD_S = 0.001  # the D term's de/dt is taken per ms


@dataclass(frozen=True)
class ServoModel:
    """Per-joint motor figures, in the robot's joint order (SI units)."""

    stall_torque: F64  # N·m at full duty
    no_load_speed: F64  # rad/s at full duty
    torque_constant: F64  # N·m/A
    current_limit: F64  # A, from each hinge's torque_limit
    kp: F64  # duty per rad of error
    ki: F64  # duty per rad·s of integrated error
    kd: F64  # duty per rad/s of error rate

    @classmethod
    def from_config(cls, config: Config) -> ServoModel:
        """The model of every hinge's servo; the config must describe a servo robot."""
        hs = config.robot.hinges
        specs = []
        for h in hs:
            if h.servo is None:
                raise ValueError(f"hinge {h.name!r} has no servo")
            specs.append((h, config.servo_models[h.servo.model], h.servo.position_gains))
        per_rad = 1.0 / RAD_PER_TICK / PWM_FULL
        return cls(
            stall_torque=np.array([s.stall_torque_nm for _, s, _ in specs]),
            no_load_speed=np.array([s.no_load_speed for _, s, _ in specs]),
            torque_constant=np.array([s.torque_constant for _, s, _ in specs]),
            current_limit=np.array([h.torque_limit / s.torque_constant for h, s, _ in specs]),
            kp=np.array([g[0] / 128.0 * per_rad for _, _, g in specs]),
            ki=np.array([g[1] / 65536.0 * per_rad / PID_PERIOD_S for _, _, g in specs]),
            kd=np.array([g[2] / 16.0 * per_rad * PID_PERIOD_S for _, _, g in specs]),
        )

    def envelope(self, torque: F64, w: F64) -> F64:
        """``torque`` (N·m) clipped to what full duty gives at speed ``w`` (rad/s)."""
        back = self.stall_torque * w / self.no_load_speed
        out: F64 = np.clip(torque, -self.stall_torque - back, self.stall_torque - back)
        return out

    def from_current(self, current: F64, w: F64) -> F64:
        """Shaft torque (N·m) for a goal current (A) at speed ``w`` (rad/s)."""
        i = np.clip(current, -self.current_limit, self.current_limit)
        return self.envelope(self.torque_constant * i, w)

    def from_duty(self, duty: F64, w: F64) -> F64:
        """Shaft torque (N·m) at ``duty`` (-1..1) and speed ``w``, current-limited."""
        d = np.clip(duty, -1.0, 1.0)
        tau = self.stall_torque * (d - w / self.no_load_speed)
        cap = self.torque_constant * self.current_limit
        out: F64 = np.clip(tau, -cap, cap)
        return out

    def position_duty(self, error: F64, integral: F64, w: F64) -> F64:
        """The servo PID's duty for angle ``error`` (rad), its time integral (rad·s) and the
        shaft speed ``w`` (rad/s; the goal is held, so de/dt = -w)."""
        out: F64 = self.kp * error + self.ki * integral - self.kd * w
        return out
