"""The muscle layer's PD servos: tau = kp (theta_d - theta) - kd dtheta, torque-limited."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from controller.config.robot import Robot
from controller.interfaces import F64


@dataclass(frozen=True)
class PDGains:
    """Per-joint gains and limits, in the robot's joint order.

    kp in N·m/rad, kd in N·m·s/rad, torque limit in N·m, angle limits in rad.
    """

    kp: F64
    kd: F64
    torque_limit: F64
    lower: F64
    upper: F64

    @classmethod
    def from_robot(cls, robot: Robot) -> PDGains:
        """Gains and limits as the robot description gives them."""
        hs = robot.hinges
        return cls(
            kp=np.array([h.kp for h in hs]),
            kd=np.array([h.kd for h in hs]),
            torque_limit=np.array([h.torque_limit for h in hs]),
            lower=np.array([h.range_rad[0] for h in hs]),
            upper=np.array([h.range_rad[1] for h in hs]),
        )

    def clamp_angles(self, q_des: F64) -> F64:
        """Desired angles clamped into the joint limits (rad)."""
        out: F64 = np.clip(q_des, self.lower, self.upper)
        return out

    def torque(self, q_des: F64, q: F64, dq: F64) -> F64:
        """PD torque (N·m) toward ``q_des`` (clamped to limits), saturated at the torque limit."""
        tau = self.kp * (self.clamp_angles(q_des) - q) - self.kd * dq
        out: F64 = np.clip(tau, -self.torque_limit, self.torque_limit)
        return out
