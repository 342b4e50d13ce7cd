"""The Dynamixel side of a config: servo datasheet figures (``servo_models``) and the ``bus``."""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal

from pydantic import Field, StrictFloat, StrictInt, model_validator

from controller.config.robot import Frozen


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
