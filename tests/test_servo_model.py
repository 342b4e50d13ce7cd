"""The servos as the twin models them, checked against the DC-motor line they follow:
stall torque at rest, no-load speed, the e-manual's position gain units, encoder ticks."""

from __future__ import annotations

import json
import math
import tempfile
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from controller.cli.main import main
from controller.config.schema import Config
from controller.interfaces import JointCommand
from controller.stroke.servo_model import RAD_PER_TICK, ServoModel
from tests.bus_helpers import TANKBOT, TANKBOT_POSES, tankbot
from twin.plant import TwinHardware

STALL, I_STALL, RPM = 9.5, 4.9, 40.0


def spinner(damping: float, torque_limit: float = 9.0, gains: tuple[int, int, int] = (900, 0, 0),
            mode: str = "host_pd") -> Config:  # fmt: skip
    """A hull with one paddle on a hinge that can turn many times, in vacuum."""
    hinge: dict[str, Any] = {
        "name": "spin", "axis": [0, 0, 1], "range_deg": [-36000, 36000], "kp": 1, "kd": 0,
        "torque_limit": torque_limit, "armature": 0.002, "damping": damping,
        "servo": {"id": 1, "model": "XW540-T260", "position_gains": list(gains)},
    }  # fmt: skip
    return Config.model_validate({
        "robot": {"name": "spinner", "total_mass_kg": 10.0, "bodies": [
            {"name": "hull", "size": [0.4, 0.4, 0.2], "mass_share": 0.99},
            {"name": "paddle", "parent": "hull", "anchor": [0.2, 0, 0], "center": [0.05, 0, 0],
             "size": [0.1, 0.02, 0.02], "mass_share": 0.01,
             "joint": {"name": "j", "hinges": [hinge]}},
        ]},
        "servo_models": {"XW540-T260": {"stall_torque_nm": STALL, "stall_current_a": I_STALL,
                                        "no_load_speed_rpm": RPM}},
        "bus": {"control_mode": mode},
        "fluid": {"model": "none", "buoyancy": False},
        "sim": {"timestep": 0.001},
        "control": {"rate_hz": 100},
    })  # fmt: skip


def run(tw: TwinHardware, cmd: JointCommand, seconds: float) -> None:
    tw.open()
    tw.arm()
    for _ in range(round(seconds * 100)):
        tw.write(cmd)
        tw.wait()


@pytest.mark.parametrize("damping", [0.0, 0.5])
def test_full_current_spins_up_to_the_speed_the_motor_line_allows(damping: float) -> None:
    tw = TwinHardware(spinner(damping))
    run(tw, JointCommand("torque", np.array([9.0])), 3.0)
    w0 = RPM * 2 * math.pi / 60
    # steady state: stall (1 - w / w0) = damping w  (no inertia term left)
    expect = STALL / (damping + STALL / w0)
    w = float(tw.data.qvel[tw._dadr[0]])
    assert w == pytest.approx(expect, rel=0.01)


def test_current_limit_caps_the_torque_at_rest() -> None:
    m = ServoModel.from_config(spinner(0.0, torque_limit=3.0))
    assert float(m.from_current(np.array([100.0]), np.array([0.0]))[0]) == pytest.approx(3.0)
    assert float(m.from_duty(np.array([1.0]), np.array([0.0]))[0]) == pytest.approx(3.0)
    m = ServoModel.from_config(spinner(0.0, torque_limit=STALL))
    w0 = float(m.no_load_speed[0])
    # half the no-load speed leaves half the stall torque at full duty
    assert float(m.from_duty(np.array([1.0]), np.array([w0 / 2]))[0]) == pytest.approx(STALL / 2)
    assert float(m.envelope(np.array([STALL]), np.array([w0]))[0]) == pytest.approx(0.0, abs=1e-12)


def test_position_gain_is_the_emanual_unit() -> None:
    # Position P Gain 900: KPP = 900/128 PWM units per tick of error, 885 units = full duty
    m = ServoModel.from_config(spinner(0.0, gains=(900, 0, 0)))
    assert float(m.kp[0]) * RAD_PER_TICK == pytest.approx(900 / 128 / 885)
    # a quarter of a right angle off is 512 of the encoder's 4096 ticks a turn
    duty = m.position_duty(np.array([math.pi / 4]), np.array([0.0]), np.array([0.0]))
    assert float(duty[0]) == pytest.approx(900 / 128 * 512 / 885, rel=1e-12)


def test_servo_pd_holds_a_goal_to_within_a_tick_or_two() -> None:
    tw = TwinHardware(spinner(0.3, mode="servo_pd", gains=(1600, 0, 0)))
    run(tw, JointCommand("position", np.array([1.0])), 2.0)
    assert float(tw.read().q[0]) == pytest.approx(1.0, abs=3 * RAD_PER_TICK)


def test_encoder_reads_whole_ticks() -> None:
    tw = TwinHardware(tankbot("fluid.model=none"))
    tw.open()
    tw.set_pose(np.full(12, 0.1234567))
    q = tw.read().q
    tick = 2 * math.pi / 4096  # the X series' 12-bit encoder
    np.testing.assert_allclose(q / tick, np.round(q / tick), atol=1e-9)
    assert np.all(np.abs(q - 0.1234567) <= tick / 2 + 1e-12)


@pytest.mark.parametrize("mode", ["host_pd", "servo_pd"])
def test_tank_robot_twin_swims_forward_in_water(mode: str) -> None:
    """The issue's goal: the tank robot's twin, in water, swims forward with its stroke."""
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "run"
        assert main(["swim", "--robot", str(TANKBOT), "--poses", str(TANKBOT_POSES),
                     "--seconds", "8", "--set", f"bus.control_mode={mode}",
                     "--out", str(out), "--json"]) == 0  # fmt: skip
        s = json.loads((out / "summary.json").read_text())
    assert s["fluid_model"] == "quadratic"
    assert s["forward_m"] > 0.2
    assert all(a > 0.05 for a in s["cycle_advance_m"])
    assert abs(s["lateral_m"]) < 1e-3 and abs(s["heading_change_deg"]) < 0.5
