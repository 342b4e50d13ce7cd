"""Robot description: box bodies in a tree, joints made of one or more hinges.

Parsed once from YAML into frozen, validated objects; the rest of the code never sees a dict.
Frames: every body frame is aligned with the world at the reference pose (all hinge angles 0),
with the swimmer prone, facing +x, z up. Lengths in m, masses in kg, angles in the file in deg.
"""

from __future__ import annotations

import math
from functools import cached_property
from typing import Annotated, Literal

from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    StrictFloat,
    StrictInt,
    field_validator,
    model_validator,
)

from controller.config.yamlio import KeyedError

# Every float of every config object must be finite (``allow_inf_nan=False`` in Frozen);
# these add the bounds. A bound is where no robot or fluid we could run lies beyond it, so
# a typo (an exponent too many) is refused instead of overflowing or hanging a run.
MAX_COORD_M = 100.0  # m, any position or offset in a robot or flow description
Positive = Annotated[StrictFloat, Field(gt=0, allow_inf_nan=False)]
NonNegative = Annotated[StrictFloat, Field(ge=0, allow_inf_nan=False)]
Coord = Annotated[StrictFloat, Field(ge=-MAX_COORD_M, le=MAX_COORD_M, allow_inf_nan=False)]
Vec3 = tuple[Coord, Coord, Coord]  # m, or a direction (only its sign and ratios matter)
Length = Annotated[StrictFloat, Field(gt=0, le=10)]  # m, a box edge
Gain = Annotated[StrictFloat, Field(ge=0, le=1e6)]  # N·m/rad or N·m·s/rad
MAX_ANGLE_DEG = 92_160.0  # deg: 256 turns, the X series' extended position range
Angle = Annotated[StrictFloat, Field(ge=-MAX_ANGLE_DEG, le=MAX_ANGLE_DEG)]  # deg, a joint limit
# A name becomes a telemetry.csv column and a MuJoCo element name: an identifier only.
Name = Annotated[str, Field(pattern=r"^[A-Za-z_][A-Za-z0-9_]*$", max_length=64)]
MAX_ZERO_OFFSET_TICKS = 1_044_479  # the X series' Homing Offset range (e-manual, item 20)
MAX_ZERO_OFFSET_DEG = 180.0  # a zero pose reads within half a turn of the config's zero


ROOT_JOINT_NAME = "root"  # the twin's free joint of the root body


class Frozen(BaseModel):
    """Base for config objects: unknown keys are errors, objects are immutable, and no
    float anywhere (fields, tuples, dict values) may be NaN or infinite. A string literal under
    a field is its description (docs/config.md is generated from them)."""

    model_config = ConfigDict(
        extra="forbid", frozen=True, allow_inf_nan=False, use_attribute_docstrings=True
    )


class ServoMap(Frozen):
    """Which Dynamixel servo drives a hinge, and how its ticks map to the hinge angle.

    angle (rad) = direction · (tick - zero_tick - zero_offset_ticks) · 2π / ticks_per_turn
    minus zero_offset_deg (in rad).
    """

    id: Annotated[StrictInt, Field(ge=0, le=252)]
    """The servo's Dynamixel id on the bus."""
    model: str = Field(min_length=1)
    """The servo model, e.g. XW540-T260: a key of the config's ``servo_models``."""
    direction: Literal[1, -1] = 1
    """+1 if a positive servo tick turns the hinge positively about its axis, else -1."""
    zero_offset_ticks: Annotated[
        StrictInt, Field(ge=-MAX_ZERO_OFFSET_TICKS, le=MAX_ZERO_OFFSET_TICKS)
    ] = 0
    """Servo ticks (4096 a turn) the horn is mounted off the joint's zero."""
    zero_offset_deg: Annotated[
        StrictFloat, Field(ge=-MAX_ZERO_OFFSET_DEG, le=MAX_ZERO_OFFSET_DEG)
    ] = 0.0
    """Deg of joint angle the servo reads at the true zero: the zero offset ``bus calibrate``
    measured, set on load from the robot's zero-offset file."""
    position_gains: tuple[
        Annotated[StrictInt, Field(ge=0, le=16383)],
        Annotated[StrictInt, Field(ge=0, le=16383)],
        Annotated[StrictInt, Field(ge=0, le=16383)],
    ] = (900, 0, 0)
    """The servo's own raw Position P, I, D gains (control table 84, 82, 80), written at
    start-up and used in ``servo_pd`` mode."""


class Hinge(Frozen):
    """One actuated rotational degree of freedom with its PD servo:
    tau = kp (q_des - q) - kd dq, clamped to the torque limit."""

    name: Name
    """The hinge's name: a telemetry column suffix (``q_<name>``) and a pose file's key."""
    axis: Vec3
    """Rotation axis in the child body's frame; a positive angle turns the child about it."""
    range_deg: tuple[Angle, Angle]
    """Joint limits [lower, upper], deg."""
    kp: Gain
    """PD stiffness, N·m/rad."""
    kd: Gain
    """PD damping, N·m·s/rad."""
    torque_limit: Annotated[StrictFloat, Field(gt=0, le=1e5)]
    """Largest torque the PD may ask for, N·m (with a bus: at most the servo's stall torque)."""
    armature: Annotated[StrictFloat, Field(ge=0, le=100)] = 0.0
    """Reflected rotor inertia, kg·m²."""
    damping: Annotated[StrictFloat, Field(ge=0, le=1e5)] = 0.0
    """Passive joint friction, N·m·s/rad."""
    servo: ServoMap | None = None
    """The Dynamixel servo that drives it, on robots built from them."""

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
    """The joint's name."""
    hinges: tuple[Hinge, ...] = Field(min_length=1)
    """Its hinges, applied in order (the paper's section 7 ball-joint approximation)."""


class Body(Frozen):
    """A rigid box, its frame aligned with the world at the reference pose."""

    name: Name
    """The body's name (``drag_<name>_x`` in telemetry)."""
    parent: str | None = None
    """The parent body's name, listed before it; none for the first body (the free root)."""
    anchor: Vec3 = (0.0, 0.0, 0.0)
    """This body's frame (its joint) in the parent's frame, m."""
    center: Vec3 = (0.0, 0.0, 0.0)
    """The box centre in this body's frame, m."""
    size: tuple[Length, Length, Length]
    """The box's full extent along x, y, z, m."""
    mass_share: Annotated[StrictFloat, Field(gt=0, le=1)]
    """This body's share of ``total_mass_kg`` (the shares sum to 1)."""
    joint: Joint | None = None
    """The joint to the parent; required for every body but the root."""

    @property
    def volume(self) -> float:
        """Box volume in m³."""
        return self.size[0] * self.size[1] * self.size[2]


class Robot(Frozen):
    """A swimmer: a tree of box bodies rooted at one free-floating body."""

    name: Name
    """The robot's name (a pose file's ``robot:`` must match it)."""
    total_mass_kg: Annotated[StrictFloat, Field(gt=0, le=10_000)]
    """Whole-body mass, kg."""
    bodies: tuple[Body, ...] = Field(min_length=1)
    """The boxes, parent first; the first is the free-floating root."""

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
