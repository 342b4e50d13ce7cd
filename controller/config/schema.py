"""Run settings that live beside the robot in one config file: fluid, simulation, control.

Units: SI unless a comment says otherwise. ``fluid.viscosity`` is the paper's eta in kN·s/m³:
the Stokes-law force on a face of area A (m²) moving at V (m/s) is 1000·eta·A·V newtons.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import (
    Field,
    StrictFloat,
    StrictInt,
    ValidationError,
    field_validator,
    model_validator,
)

from controller.config.robot import MAX_COORD_M, Frozen, Robot, Vec3
from controller.config.yamlio import KeyedError, load_yaml, validate_with_overrides
from controller.config.zero import with_zero_file

FluidModel = Literal["stokes", "quadratic", "mujoco", "none"]
FlowKind = Literal["still", "uniform", "shear", "vortex", "function"]


class Flow(Frozen):
    """Background flow u(x, t) of the fluid (m/s); it is not changed by the swimmer.

    - ``still``: u = 0.
    - ``uniform``: u = velocity.
    - ``shear``: u = velocity + shear_rate · (x · gradient_axis) · shear_direction.
    - ``vortex``: a Rankine line vortex of ``circulation`` (m²/s) about ``axis`` through ``center``
      with core radius ``core_radius``, plus ``velocity``.
    - ``function``: ``function`` = "module:function" taking (positions (N, 3) m, t s) and
      returning velocities (N, 3) m/s.
    """

    kind: FlowKind = "still"
    """Which flow (see above)."""
    velocity: Vec3 = (0.0, 0.0, 0.0)
    """Uniform part of the flow, m/s (world)."""
    shear_rate: Annotated[StrictFloat, Field(ge=-1e3, le=1e3)] = 0.0
    """``shear``: the flow's gradient, 1/s."""
    shear_direction: Vec3 = (1.0, 0.0, 0.0)
    """``shear``: the direction the sheared flow moves in."""
    gradient_axis: Vec3 = (0.0, 0.0, 1.0)
    """``shear``: the direction along which the flow changes."""
    center: Vec3 = (0.0, 0.0, 0.0)
    """``vortex``: a point on its axis, m (world)."""
    axis: Vec3 = (0.0, 0.0, 1.0)
    """``vortex``: its axis direction (right-handed with a positive circulation)."""
    circulation: Annotated[StrictFloat, Field(ge=-1e4, le=1e4)] = 0.0
    """``vortex``: its circulation, m²/s."""
    core_radius: Annotated[StrictFloat, Field(gt=0, le=MAX_COORD_M)] = 0.2
    """``vortex``: radius of the solid-body core, m."""
    function: str | None = None
    """``function``: "module:function" of (positions (N, 3) m, t s) -> velocities (N, 3) m/s."""

    @model_validator(mode="after")
    def _function_named(self) -> Flow:
        if self.kind == "function" and not self.function:
            raise ValueError("kind 'function' needs function: 'module:function'")
        if self.function is not None and ":" not in self.function:
            raise ValueError(f"function {self.function!r} must look like 'module:function'")
        return self


class Fluid(Frozen):
    """The fluid around the swimmer and the drag law that acts on every box face."""

    model: FluidModel = "stokes"
    """``stokes`` (the paper, F = -eta A V), ``quadratic`` (water: cross-flow pressure and skin
    friction), ``mujoco`` (MuJoCo's ellipsoid model, a baseline) or ``none``."""
    viscosity: Annotated[StrictFloat, Field(ge=0, le=1e4)] = 0.2
    """``stokes``: the paper's eta, kN·s/m³ (a face of area A at V feels 1000·eta·A·V N)."""
    density: Annotated[StrictFloat, Field(ge=0, le=25_000)] = 1000.0
    """Fluid density, kg/m³ (mercury is 13,500): buoyancy, ``quadratic`` and ``mujoco``."""
    drag_coefficient: Annotated[StrictFloat, Field(ge=0, le=100)] = 1.1
    """``quadratic``: pressure drag coefficient Cd of a flat face."""
    body_drag_coefficients: dict[str, Annotated[StrictFloat, Field(ge=0, le=100)]] = {}
    """``quadratic``: Cd per body name, over ``drag_coefficient``."""
    skin_friction: Annotated[StrictFloat, Field(ge=0, le=10)] = 0.004
    """``quadratic``: skin friction coefficient Cf of every wetted face."""
    added_mass: bool = True
    """``quadratic``: the water a face accelerates moves with it (added mass)."""
    dynamic_viscosity: Annotated[StrictFloat, Field(ge=0, le=1e4)] = 0.0009
    """``mujoco``: the fluid's dynamic viscosity, Pa·s."""
    panels: Annotated[StrictInt, Field(ge=1, le=8)] = 2
    """Panels per face edge; each panel has 2 x 2 Gauss points (2: the humanoid's stroke
    within 1% of a converged reference)."""
    buoyancy: bool = True
    """Archimedes force at each box's centre of volume."""
    shield_joined_faces: bool = True
    """Faces glued together at a joint feel no fluid."""
    flow: Flow = Flow()
    """The background flow u(x, t)."""

    @model_validator(mode="after")
    def _mujoco_flow(self) -> Fluid:
        if self.model == "mujoco" and self.flow.kind not in ("still", "uniform"):
            raise ValueError("the mujoco model takes only a still or uniform flow (its wind)")
        return self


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


class ServoSpec(Frozen):
    """Datasheet figures of a servo model (at the supply voltage the robot runs on).

    The motor is modelled as a DC motor: the torque it can give at speed w is
    stall_torque · (duty - w / no_load_speed), and torque = torque_constant · current.
    """

    stall_torque_nm: Annotated[StrictFloat, Field(gt=0, le=1000)]
    """Stall torque, N·m."""
    stall_current_a: Annotated[StrictFloat, Field(gt=0, le=1000)]
    """Stall current, A."""
    no_load_speed_rpm: Annotated[StrictFloat, Field(gt=0, le=100_000)]
    """No-load speed, rpm."""
    current_unit_ma: Annotated[StrictFloat, Field(ge=0.01, le=100)] = 2.69
    """mA per Goal/Present Current unit (X series 2.69; the smallest of any series is 1)."""

    @property
    def torque_constant(self) -> float:
        """N·m per A."""
        return self.stall_torque_nm / self.stall_current_a

    @property
    def no_load_speed(self) -> float:
        """rad/s."""
        return self.no_load_speed_rpm * 2.0 * math.pi / 60.0


class Bus(Frozen):
    """The Dynamixel bus of a servo-built robot (every hinge then needs a ``servo``)."""

    port: str = "/dev/ttyUSB0"
    """The serial device of the U2D2 (RS-485)."""
    baudrate: Literal[57_600, 115_200, 1_000_000, 2_000_000, 3_000_000, 4_000_000] = 4_000_000
    """Bus rate, bps."""
    control_mode: Literal["host_pd", "servo_pd"] = "host_pd"
    """``host_pd``: servos in current mode, the host sends the PD torque as goal current;
    ``servo_pd``: servos in current-based position mode with their own PID."""
    watchdog_ms: Annotated[StrictInt, Field(ge=20, le=2540, multiple_of=20)] = 100
    """The servos' Bus Watchdog, ms (a multiple of 20): a silent host stops them."""
    fast_sync_read: Literal["auto", "on", "off"] = "auto"
    """Fast Sync Read: ``auto`` tries it at start-up and keeps it if every servo answers."""
    supply_voltage: Annotated[StrictFloat, Field(ge=9.5, le=16.0)] = 12.0
    """The servos' supply, V, checked at start-up."""
    limit_margin_deg: Annotated[StrictFloat, Field(ge=0, le=45)] = 10.0
    """A joint this far past its range stops the run (and the robot is not armed if one
    stands there), deg: current mode has no servo-side position limit."""
    lead_in_s: Annotated[StrictFloat, Field(ge=0, le=30)] = 2.0
    """Bus backends: the desired angles first ramp from where the robot stands to the
    stroke's first pose over this time, s."""
    max_tick_gap_ms: Annotated[StrictFloat, Field(gt=0, le=10_000)] | None = None
    """The link budget, ms of bus time: the run stops ``failed`` when the host sent nothing
    for longer, or went longer without a good bus cycle (every servo heard; failed cycles
    in between keep the last good state), naming the servos not heard from (null: half of
    ``watchdog_ms``, so the servos are still driven when it does)."""

    @model_validator(mode="before")
    @classmethod
    def _no_cycle_counts(cls, data: Any) -> Any:
        if isinstance(data, dict) and "comm_grace_ticks" in data:
            raise ValueError("comm_grace_ticks (a count of failed cycles) was replaced by "
                             "max_tick_gap_ms, a time: remove it")  # fmt: skip
        return data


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


Quat = tuple[StrictFloat, StrictFloat, StrictFloat, StrictFloat]  # unit quaternion (w, x, y, z)
QUAT_TOLERANCE = 1e-3  # a configured quaternion's norm must be this close to 1


class Tracker(Frozen):
    """An external motion-capture tracker sending the body pose as UDP datagrams (see
    :mod:`controller.tracker`).

    Frames: a tracked pose (p, q) in the tracker's frame maps to the world as
    p_w = R(offset_q) p + offset_p, q_w = offset_q * q * body_q. Plausibility: a refused
    packet (``ahead``, ``jumped``) is counted; a run of such packets consistent among
    themselves for ``resync_s`` is taken as the truth (a resync).
    """

    host: str = Field(default="127.0.0.1", min_length=1)
    """Where to listen (loopback unless set; 0.0.0.0 for a tracker on another machine)."""
    port: Annotated[StrictInt, Field(ge=1, le=65535)]
    """The UDP port to listen on."""
    max_age_s: Annotated[StrictFloat, Field(gt=0, le=10)] = 0.2
    """A pose older than this is stale (not steered on: k = 0), s."""
    offset_p: Vec3 = (0.0, 0.0, 0.0)
    """The tracker's origin in the world, m."""
    offset_q: Quat = (1.0, 0.0, 0.0, 0.0)
    """Unit quaternion [w, x, y, z] turning tracker axes into world axes (z up); for a y-up
    tracker [0.7071, 0.7071, 0, 0]."""
    body_q: Quat = (1.0, 0.0, 0.0, 0.0)
    """Unit quaternion [w, x, y, z]: the swimmer's body axes (x forward, y left, z up when
    prone) in the tracked rigid body's axes."""
    zero_at_start: Literal["none", "position", "heading"] = "none"
    """``position`` moves the first good pose to the origin; ``heading`` also turns the world
    about z so that the first pose faces +x; ``none`` keeps the offset frame."""
    quat_tolerance: Annotated[StrictFloat, Field(gt=0, le=0.5)] = 0.01
    """A packet's quaternion norm may differ from 1 by this much (q is normalised)."""
    resync_s: Annotated[StrictFloat, Field(gt=0, le=60)] = 1.0
    """After this long of only refused (out-of-order, ahead or jumped) packets, increasing and
    plausible among themselves, they are taken as the truth (a restarted clock), s."""
    max_packet_rate_hz: Annotated[StrictFloat, Field(gt=0, le=100_000)] = 1000.0
    """Packets a second read and parsed at most (Hz); more than that (a flood, or a tracker
    set to stream far faster than a swim needs) are received and dropped unread, counted
    as ``flood``, so that parsing them cannot starve the control loop."""
    max_ahead_s: Annotated[StrictFloat, Field(gt=0, le=3600)] = 1.0
    """A packet's t further ahead than this of where the tracker's clock should be is
    implausible, s."""
    max_speed_mps: Annotated[StrictFloat, Field(gt=0, le=1000)] = 3.0
    """A tracked point that moved faster than this from the last good one is implausible
    (jumped), m/s."""

    @field_validator("offset_p")
    @classmethod
    def _finite(cls, v: Vec3) -> Vec3:
        if not all(math.isfinite(x) for x in v):
            raise KeyedError("", "must be finite")
        return v

    @field_validator("offset_q", "body_q")
    @classmethod
    def _unit(cls, q: Quat) -> Quat:
        norm = math.sqrt(sum(x * x for x in q)) if all(math.isfinite(x) for x in q) else math.nan
        if not abs(norm - 1.0) <= QUAT_TOLERANCE:
            raise KeyedError("", f"must be a unit quaternion [w, x, y, z] (norm {norm:.6g})")
        w, x, y, z = (c / norm for c in q)
        return (w, x, y, z)


class Variation(Frozen):
    """Experiment knobs (the paper's section 6 and beyond), applied to the robot when the
    config loads, so every backend and every consumer sees the varied robot. A run
    directory's config.yaml holds the varied robot, with the applied deltas and gain scale
    reset, so it reloads to the same robot.
    """

    hand_bodies: tuple[str, ...] = ()
    """Names of the bodies the hand deltas apply to."""
    hand_length_delta_m: Annotated[StrictFloat, Field(ge=-0.5, le=0.5)] = 0.0
    """Added to the box size along x of each hand body, m, its mass unchanged (so the
    experiment varies the area the fluid acts on)."""
    hand_width_delta_m: Annotated[StrictFloat, Field(ge=-0.5, le=0.5)] = 0.0
    """Added to the box size along y of each hand body, m, its mass unchanged."""
    gain_scale: Annotated[StrictFloat, Field(gt=0, le=100)] = 1.0
    """Multiplies every hinge's kp and kd (the host PD and the twin's; a servo's own
    position PID is not changed)."""
    stroke_time_scale: Annotated[StrictFloat, Field(gt=0, le=100)] = 1.0
    """Multiplies every pose-graph state's duration and ramp (2 = half the stroke rate)."""


def apply_variation(data: Any) -> Any:
    """Apply a raw config mapping's ``variation`` to its robot (before validation); raise
    KeyedError naming the key for an unknown hand body or a hand that would vanish."""
    if not isinstance(data, dict) or not isinstance(data.get("variation"), dict):
        return data
    try:
        var = Variation.model_validate(data["variation"])
    except ValidationError as exc:
        err = exc.errors()[0]
        where = "".join(f"[{p}]" if isinstance(p, int) else f".{p}" for p in err["loc"])
        raise KeyedError(f"variation{where}", err["msg"]) from None
    robot = data.get("robot")
    if not isinstance(robot, dict) or not isinstance(robot.get("bodies"), list):
        return data
    bodies = [dict(b) if isinstance(b, dict) else b for b in robot["bodies"]]
    names = {b.get("name"): i for i, b in enumerate(bodies) if isinstance(b, dict)}
    for k, hand in enumerate(var.hand_bodies):
        if hand not in names:
            raise KeyedError(f"variation.hand_bodies[{k}]", f"no body named {hand!r}")
    changes = var.hand_length_delta_m or var.hand_width_delta_m or var.gain_scale != 1.0
    if not changes:
        return data
    for hand in var.hand_bodies:
        b = bodies[names[hand]]
        size = list(b.get("size", ()))
        if len(size) == 3:
            size[0] = float(size[0]) + var.hand_length_delta_m
            size[1] = float(size[1]) + var.hand_width_delta_m
            if min(size[0], size[1]) <= 0:
                raise KeyedError("variation", f"the deltas leave {hand} with no size: {size}")
            b["size"] = size
    if var.gain_scale != 1.0:
        for b in bodies:
            joint = b.get("joint") if isinstance(b, dict) else None
            if isinstance(joint, dict) and isinstance(joint.get("hinges"), list):
                hinges = [dict(h) if isinstance(h, dict) else h for h in joint["hinges"]]
                for h in hinges:
                    if isinstance(h, dict):
                        for gain in ("kp", "kd"):
                            if isinstance(h.get(gain), (int, float)):
                                h[gain] = float(h[gain]) * var.gain_scale
                b["joint"] = {**joint, "hinges": hinges}
    applied = var.model_dump(mode="json")
    applied.update(hand_length_delta_m=0.0, hand_width_delta_m=0.0, gain_scale=1.0)
    return {**data, "robot": {**robot, "bodies": bodies}, "variation": applied}


class Config(Frozen):
    """One config file: the robot description plus the settings to run it.

    Numbers are numbers: YAML's booleans (yes/no/on/off/true/false) and quoted text are
    refused wherever one is wanted; ``5e-4`` and ``1E3`` are numbers. Across sections: the
    control period (1 / ``control.rate_hz``) may not be shorter than ``sim.timestep`` and
    must be a whole number of them (the refusal names the nearest rates that are);
    ``fluid.body_drag_coefficients`` names only bodies of the robot; with a
    ``bus``, every hinge has a ``servo`` with an id of its own and a model of
    ``servo_models``, and its ``torque_limit`` is at most that model's stall torque.
    """

    robot: Robot
    """The robot description: a tree of boxes."""
    stroke: str | None = None
    """The default pose file: a shipped stroke's name, or a path from this file."""
    fluid: Fluid = Fluid()
    """The fluid and its drag law."""
    sim: Sim = Sim()
    """The twin's physics."""
    control: Control = Control()
    """The control loop."""
    servo_models: dict[str, ServoSpec] = {}
    """Datasheet figures per servo model name (at the robot's supply voltage)."""
    bus: Bus | None = None
    """The Dynamixel bus, on a robot built from servos."""
    steering: Steering = Steering()
    """The trajectory layer."""
    variation: Variation = Variation()
    """Experiment knobs applied to the robot on load."""

    @model_validator(mode="before")
    @classmethod
    def _vary(cls, data: Any) -> Any:
        return apply_variation(data)

    tracker: Tracker | None = None
    """A motion-capture pose source over UDP (the tank robot)."""

    @model_validator(mode="after")
    def _rates(self) -> Config:
        rate, step = self.control.rate_hz, self.sim.timestep
        period = 1.0 / rate
        if period < step * (1 - 1e-9):
            raise KeyedError(
                "control.rate_hz",
                f"the control period {period:g} s ({rate:g} Hz) is shorter than the physics "
                f"timestep {step:g} s (sim.timestep)",
            )
        steps = period / step
        # the twin ticks on whole physics steps; 1e-4 takes a rate written to 6 digits
        if abs(steps - round(steps)) > 1e-4 * steps:
            below, above = max(1, math.floor(steps)), math.floor(steps) + 1

            def rate_of(n: int) -> str:
                return f"{1 / (n * step):.6g} Hz ({n} step{'s' if n > 1 else ''})"

            raise KeyedError(
                "control.rate_hz",
                f"{rate:g} Hz is not a whole number of {step * 1000:g} ms physics steps "
                f"({steps:.3f} a tick): take {rate_of(below)} or {rate_of(above)}, or change "
                "sim.timestep",
            )
        return self

    @model_validator(mode="after")
    def _body_drag(self) -> Config:
        names = {b.name for b in self.robot.bodies}
        for name in self.fluid.body_drag_coefficients:
            if name not in names:
                raise KeyedError(f"fluid.body_drag_coefficients.{name}", f"no body named {name!r}")
        return self

    @model_validator(mode="after")
    def _servos(self) -> Config:
        if self.bus is None:
            return self
        ids: dict[int, str] = {}
        for key, h in self.robot.hinge_keys():
            if h.servo is None:
                raise KeyedError(
                    f"{key}.servo", "missing: the robot has a bus, every hinge needs a servo"
                )
            if h.servo.id in ids:
                raise KeyedError(
                    f"{key}.servo.id", f"id {h.servo.id} is already {ids[h.servo.id]!r}'s"
                )
            ids[h.servo.id] = h.name
            spec = self.servo_models.get(h.servo.model)
            if spec is None:
                raise KeyedError(f"{key}.servo.model", f"{h.servo.model!r} is not in servo_models")
            if h.torque_limit > spec.stall_torque_nm * (1 + 1e-9):
                raise KeyedError(
                    f"{key}.torque_limit",
                    f"{h.torque_limit:g} N·m is above the {h.servo.model} stall torque "
                    f"{spec.stall_torque_nm:g} N·m",
                )
        return self

    @property
    def substeps(self) -> int:
        """Physics steps per control tick."""
        return round(1.0 / (self.control.rate_hz * self.sim.timestep))  # whole: see _rates


def load_config(path: Path, overrides: tuple[str, ...] = (), zero: bool = True) -> Config:
    """Load and validate a config file, applying ``--set KEY=VALUE`` overrides first, then
    (``zero``) the robot's zero-offset file if it has one (see controller.config.zero)."""
    config = validate_with_overrides(Config, load_yaml(path), overrides, str(path))
    if zero and config.bus is not None:  # only a servo robot has zero offsets
        robot, found = with_zero_file(config.robot, path)
        if found is not None:
            config = config.model_copy(update={"robot": robot})
    return config


def config_dict(config: Config) -> dict[str, Any]:
    """The resolved config as plain data (for the run directory)."""
    return config.model_dump(mode="json")
