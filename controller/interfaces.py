"""The hardware interface that the controller drives; backends implement it.

Every quantity is SI, in the robot's joint order (``Robot.hinge_names``).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Literal, Protocol

import numpy as np
from numpy.typing import NDArray

F64 = NDArray[np.float64]  # the array type of every real quantity, one name across packages
I64 = NDArray[np.int64]  # index arrays (joint, body, dof addresses)
CommandMode = Literal["torque", "position"]


@dataclass(frozen=True)
class JointState:
    """Measured joint state at time ``t`` (s): angles (rad), rates (rad/s), efforts (N·m),
    and each joint's mechanical power (W): the mean over the last control period where the
    backend knows it, else ``None`` (then effort x rate is the best estimate)."""

    t: float
    q: F64
    dq: F64
    effort: F64
    power: F64 | None = None


@dataclass(frozen=True)
class JointCommand:
    """One command per joint: torques (N·m) under host PD, or angles (rad) under servo PD."""

    mode: CommandMode
    values: F64


@dataclass(frozen=True)
class BodyPose:
    """Where the swimmer is: whole-body centre of mass (m, world), heading (rad about z, of
    the body's forward axis), and the root body's orientation as a unit quaternion
    ``(w, x, y, z)`` taking body axes (x forward, y left, z up when prone) to world axes."""

    com: F64
    heading: float
    quat: F64 = field(default_factory=lambda: np.array([1.0, 0.0, 0.0, 0.0]))


class Hardware(Protocol):
    """A robot to drive: the twin, virtual servos on a mock bus, or the real tank robot.

    The backend owns the clock: :meth:`wait` steps physics on the twin and sleeps to the next
    deadline on hardware, so one control loop serves every backend.
    """

    joints: tuple[str, ...]

    def open(self) -> None:
        """Connect and verify everything; torque stays off."""

    def arm(self) -> None:
        """Enable torque; only after :meth:`open` succeeded."""

    def read(self) -> JointState:
        """Read the joints."""

    def write(self, cmd: JointCommand) -> None:
        """Send one command; it holds until the next write."""

    def wait(self) -> float:
        """Advance one control period; return the time (s) since the run began."""

    def close(self) -> None:
        """Torque off; always safe to call, twice too."""


class PoseSource(Protocol):
    """Where the swimmer's body is (twin truth, an external tracker, ...)."""

    def pose(self) -> BodyPose:
        """The current body pose."""


class Probe(Protocol):
    """Extra per-tick telemetry columns from a backend (e.g. fluid force on each body)."""

    columns: tuple[str, ...]

    def sample(self) -> Sequence[float]:
        """Values for :attr:`columns`, this tick."""
