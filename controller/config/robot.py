"""Robot description: box bodies in a tree, joints made of one or more hinges.

Parsed once from YAML into frozen, validated objects; the rest of the code never sees a dict.
Frames: every body frame is aligned with the world at the reference pose (all hinge angles 0),
with the swimmer prone, facing +x, z up. Lengths in m, masses in kg, angles in the file in deg.
"""

from __future__ import annotations

import math
from functools import cached_property
from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from controller.config.yamlio import KeyedError

# Every float of every config object must be finite (``allow_inf_nan=False`` in Frozen);
# these add the bounds. A bound is where no robot or fluid we could run lies beyond it, so
# a typo (an exponent too many) is refused instead of overflowing or hanging a run.
MAX_COORD_M = 100.0  # m, any position or offset in a robot or flow description
Positive = Annotated[float, Field(gt=0, allow_inf_nan=False)]
NonNegative = Annotated[float, Field(ge=0, allow_inf_nan=False)]
Coord = Annotated[float, Field(ge=-MAX_COORD_M, le=MAX_COORD_M, allow_inf_nan=False)]
Vec3 = tuple[Coord, Coord, Coord]  # m, or a direction (only its sign and ratios matter)
Length = Annotated[float, Field(gt=0, le=10)]  # m, a box edge
Gain = Annotated[float, Field(ge=0, le=1e6)]  # N·m/rad or N·m·s/rad
MAX_ANGLE_DEG = 92_160.0  # deg: 256 turns, the X series' extended position range
Angle = Annotated[float, Field(ge=-MAX_ANGLE_DEG, le=MAX_ANGLE_DEG)]  # deg, a joint limit
# A name becomes a telemetry.csv column and a MuJoCo element name: an identifier only.
Name = Annotated[str, Field(pattern=r"^[A-Za-z_][A-Za-z0-9_]*$", max_length=64)]
MAX_ZERO_OFFSET_TICKS = 1_044_479  # the X series' Homing Offset range (e-manual, item 20)
MAX_ZERO_OFFSET_DEG = 180.0  # a zero pose reads within half a turn of the config's zero


ROOT_JOINT_NAME = "root"  # the twin's free joint of the root body


class Frozen(BaseModel):
    """Base for config objects: unknown keys are errors, objects are immutable, and no
    float anywhere (fields, tuples, dict values) may be NaN or infinite."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


class ServoMap(Frozen):
    """Which Dynamixel servo drives a hinge, and how its ticks map to the hinge angle.

    angle (rad) = direction · (tick - zero_tick - zero_offset_ticks) · 2π / ticks_per_turn
    - zero_offset_deg (in rad): ``zero_offset_deg`` is the zero offset ``bus calibrate``
    measured, the angle the joint read in its zero pose before (applied from the robot's
    zero-offset file on load).
    ``position_gains`` are the servo's own raw Position P, I, D gains (control table 84, 82,
    80), written at start-up and used in ``servo_pd`` mode.
    """

    id: Annotated[int, Field(ge=0, le=252)]
    model: str = Field(min_length=1)  # e.g. XW540-T260, a key of the config's servo_models
    direction: Literal[1, -1] = 1
    zero_offset_ticks: Annotated[
        int, Field(ge=-MAX_ZERO_OFFSET_TICKS, le=MAX_ZERO_OFFSET_TICKS)
    ] = 0
    # deg of joint angle the servo reads at the true zero: set from `bus calibrate`'s file
    zero_offset_deg: Annotated[float, Field(ge=-MAX_ZERO_OFFSET_DEG, le=MAX_ZERO_OFFSET_DEG)] = 0.0
    position_gains: tuple[
        Annotated[int, Field(ge=0, le=16383)],
        Annotated[int, Field(ge=0, le=16383)],
        Annotated[int, Field(ge=0, le=16383)],
    ] = (900, 0, 0)


class Hinge(Frozen):
    """One actuated rotational degree of freedom with its PD servo.

    ``axis`` is in the child body's frame; a positive angle turns the child about it.
    ``servo`` maps it to a Dynamixel servo on robots built from them.
    """

    name: Name
    axis: Vec3
    range_deg: tuple[Angle, Angle]
    kp: Gain  # N·m/rad
    kd: Gain  # N·m·s/rad
    torque_limit: Annotated[float, Field(gt=0, le=1e5)]  # N·m
    armature: Annotated[float, Field(ge=0, le=100)] = 0.0  # kg·m², reflected rotor inertia
    damping: Annotated[float, Field(ge=0, le=1e5)] = 0.0  # N·m·s/rad, passive joint friction
    servo: ServoMap | None = None

    @field_validator("axis")
    @classmethod
    def _axis_nonzero(cls, v: Vec3) -> Vec3:
        if math.sqrt(sum(c * c for c in v)) < 1e-9:
            raise ValueError("axis must not be the zero vector")
        return v

    @field_validator("range_deg")
    @classmethod
    def _range_ordered(cls, v: tuple[float, float]) -> tuple[float, float]:
        if not v[0] < v[1]:
            raise ValueError(f"lower limit {v[0]} must be below upper limit {v[1]}")
        return v

    @property
    def range_rad(self) -> tuple[float, float]:
        """Joint limits in rad."""
        return (math.radians(self.range_deg[0]), math.radians(self.range_deg[1]))


class Joint(Frozen):
    """A joint between a body and its parent: one hinge, or 2-3 for a ball-like joint."""

    name: Name
    hinges: tuple[Hinge, ...] = Field(min_length=1)


class Body(Frozen):
    """A rigid box.

    ``anchor`` places this body's frame (its joint) in the parent's frame; ``center`` places the
    box centre in this body's frame. ``size`` is the box's full extent along x, y, z (m).
    """

    name: Name
    parent: str | None = None
    anchor: Vec3 = (0.0, 0.0, 0.0)
    center: Vec3 = (0.0, 0.0, 0.0)
    size: tuple[Length, Length, Length]
    mass_share: Annotated[float, Field(gt=0, le=1)]
    joint: Joint | None = None

    @property
    def volume(self) -> float:
        """Box volume in m³."""
        return self.size[0] * self.size[1] * self.size[2]


class Robot(Frozen):
    """A swimmer: a tree of box bodies rooted at one free-floating body."""

    name: Name
    total_mass_kg: Annotated[float, Field(gt=0, le=10_000)]
    bodies: tuple[Body, ...] = Field(min_length=1)

    @model_validator(mode="after")
    def _check_tree(self) -> Robot:
        seen: set[str] = set()
        hinge_names: set[str] = set()
        joint_names: set[str] = set()
        for i, body in enumerate(self.bodies):
            key = f"bodies[{i}]"
            if body.name in seen:
                raise KeyedError(f"{key}.name", f"body name {body.name!r} is used twice")
            if i == 0:
                if body.parent is not None or body.joint is not None:
                    raise KeyedError(key, "the first body is the free root: no parent/joint")
            else:
                if body.parent is None:
                    raise KeyedError(f"{key}.parent", "only the first body may lack a parent")
                if body.parent not in seen:
                    raise KeyedError(
                        f"{key}.parent", f"parent {body.parent!r} must be listed before it"
                    )
                if body.joint is None:
                    raise KeyedError(f"{key}.joint", "a child body needs a joint")
                if body.joint.name in joint_names:
                    raise KeyedError(
                        f"{key}.joint.name", f"joint name {body.joint.name!r} is used twice"
                    )
                joint_names.add(body.joint.name)
                for k, h in enumerate(body.joint.hinges):
                    where = f"{key}.joint.hinges[{k}].name"
                    if h.name == ROOT_JOINT_NAME:
                        raise KeyedError(where, f"{h.name!r} is the name of the free joint")
                    if h.name in hinge_names:
                        raise KeyedError(where, f"hinge name {h.name!r} is used twice")
                    hinge_names.add(h.name)
            seen.add(body.name)
        total = sum(b.mass_share for b in self.bodies)
        if abs(total - 1.0) > 1e-6:
            raise KeyedError("bodies", f"mass_share values sum to {total:.6f}, not 1")
        return self

    @cached_property
    def hinges(self) -> tuple[Hinge, ...]:
        """Every hinge in body order: the robot's joint order for commands and state."""
        return tuple(h for b in self.bodies if b.joint for h in b.joint.hinges)

    def hinge_keys(self) -> list[tuple[str, Hinge]]:
        """(dotted config key, hinge) for every hinge, e.g. ``robot.bodies[2].joint.hinges[0]``."""
        out = []
        for i, b in enumerate(self.bodies):
            if b.joint is not None:
                for k, h in enumerate(b.joint.hinges):
                    out.append((f"robot.bodies[{i}].joint.hinges[{k}]", h))
        return out

    @cached_property
    def hinge_names(self) -> tuple[str, ...]:
        """Names of :attr:`hinges`, in the same order."""
        return tuple(h.name for h in self.hinges)

    def mass_of(self, body: Body) -> float:
        """Mass of ``body`` in kg."""
        return body.mass_share * self.total_mass_kg

    @property
    def root(self) -> Body:
        """The free-floating root body."""
        return self.bodies[0]
