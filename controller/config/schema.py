"""One config file: the top-level ``Config`` (the robot plus the settings to run it, and the
checks across its sections) and its loading helpers.

This is the public place the rest of the code imports the config models from: the sections
live in modules of their own (fluid, simulation, bus, steering, tracker, variation) and are
re-exported here, so a caller need not know which module holds which section.
"""

from __future__ import annotations

import math
from collections.abc import Collection
from pathlib import Path
from typing import Any

from pydantic import model_validator

from controller.config.bus import Bus, ServoSpec
from controller.config.fluid import Flow, FlowKind, Fluid, FluidModel, trusted_flow
from controller.config.robot import Frozen, Robot
from controller.config.simulation import MIN_RATE_HZ, MIN_TIMESTEP_S, Control, Sim
from controller.config.steering import Steering
from controller.config.tracker import QUAT_TOLERANCE, Quat, Tracker
from controller.config.variation import Variation, apply_variation
from controller.config.yamlio import KeyedError, load_yaml, validate_with_overrides
from controller.config.zero import with_zero_file

__all__ = [
    "MIN_RATE_HZ",
    "MIN_TIMESTEP_S",
    "QUAT_TOLERANCE",
    "Bus",
    "Config",
    "Control",
    "Flow",
    "FlowKind",
    "Fluid",
    "FluidModel",
    "Quat",
    "ServoSpec",
    "Sim",
    "Steering",
    "Tracker",
    "Variation",
    "apply_variation",
    "config_dict",
    "load_config",
]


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


def load_config(
    path: Path,
    overrides: tuple[str, ...] = (),
    zero: bool = True,
    trusted_flow_modules: Collection[str] = (),
) -> Config:
    """Load and validate a config file, applying ``--set KEY=VALUE`` overrides first, then
    (``zero``) the robot's zero-offset file if it has one (see controller.config.zero). A
    flow function must name a file (made absolute here) or a module of
    ``trusted_flow_modules`` (see :func:`controller.config.fluid.trusted_flow`)."""
    config = validate_with_overrides(Config, load_yaml(path), overrides, str(path))
    flow = trusted_flow(config.fluid.flow, path, trusted_flow_modules)
    if flow is not config.fluid.flow:
        fluid = config.fluid.model_copy(update={"flow": flow})
        config = config.model_copy(update={"fluid": fluid})
    if zero and config.bus is not None:  # only a servo robot has zero offsets
        robot, found = with_zero_file(config.robot, path)
        if found is not None:
            config = config.model_copy(update={"robot": robot})
    return config


def config_dict(config: Config) -> dict[str, Any]:
    """The resolved config as plain data (for the run directory)."""
    return config.model_dump(mode="json")
