"""The bus chores' own outputs, without a bus: what ``bus check`` says of a report, and the
undo command ``bus setup`` prints, and teach mode's states."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

from controller.app.chores.check import check_json, check_lines
from controller.app.chores.setup import SetupTarget, setup_target
from controller.app.chores.teach import pose_file, record_states
from controller.errors import InputError
from firmware_bridge.bus_check import CheckReport, ServoReport
from firmware_bridge.bus_journal import SetupRefused, SetupResult, undo_command
from tests.bus_helpers import tankbot


def report(*problems: str) -> CheckReport:
    """A bus of one present servo (12 V, 30 °C) with ``problems``."""
    servo = ServoReport("knee_r", 12, "XW540-T260", present=True, model_ok=True,
                        voltage_v=12.0, temperature_c=30.0, problems=list(problems))  # fmt: skip
    return CheckReport("/dev/ttyUSB0", 4_000_000, 1.0, [servo])


def test_check_says_its_verdict_last() -> None:
    assert check_lines(report(), None)[-1] == "all servos ok"
    lines = check_lines(report("input voltage 9.0 V is low"), "robot.zero.yaml")
    assert lines[-1] == "PROBLEMS FOUND"
    assert lines[0].endswith("zero offsets from robot.zero.yaml")
    assert "input voltage 9.0 V is low" in lines[1]


def test_check_json_has_no_nan() -> None:
    r = report()
    r.servos[0].voltage_v = math.nan
    out = check_json(r, None)
    assert out["ok"] is True and out["servos"][0]["voltage_v"] is None


def test_the_undo_command_puts_back_the_old_id_and_rate() -> None:
    done = SetupResult("XW540-T260", 1, 57_600, 12, 4_000_000)
    assert undo_command("/dev/ttyUSB0", done) == (
        "; to undo: dynswim bus setup --port /dev/ttyUSB0 --id 1 --baud 57600"
    )
    assert undo_command("p", SetupResult("XW540-T260", 12, 57_600, 12, 57_600)) == ""
    refused = SetupRefused("no answer", changed="id changed 1 -> 12")
    assert undo_command("p", refused) == ""  # where it was is not known
    refused.old = (1, 57_600)
    assert undo_command("p", refused).endswith("--id 1 --baud 57600")
    assert undo_command("p", SetupRefused("no servo")) == ""  # nothing changed


def test_teach_mode_clamps_a_hand_posed_angle_to_the_joints_range(
    capsys: pytest.CaptureFixture[str],
) -> None:
    config = tankbot()
    first = config.robot.hinges[0]
    lo, hi = first.range_deg
    q = np.zeros(len(config.robot.hinges))
    q[0] = math.radians(hi + 20.0)  # held past its limit by hand
    lines = iter(["open", "bad name", "open", "", "never read"])
    states = record_states(config, lambda: q, input_line=lambda: next(lines))
    assert [name for name, _ in states] == ["open"]  # a bad and a repeated name are refused
    assert states[0][1][first.name] == hi
    assert all(v == 0.0 for k, v in states[0][1].items() if k != first.name)
    err = capsys.readouterr().err
    assert f"{first.name}: {hi + 20:.1f} deg outside [{lo:g}, {hi:g}], clamped" in err
    assert "letters, digits and _ only" in err and "'open' exists" in err
    written = pose_file(config, "taught", states, 0.5)
    assert written["initial"] == "open" and written["states"]["open"]["next"] == "open"


@pytest.mark.parametrize(
    ("given", "key", "problem"),
    [
        ({"joint": "knee_r"}, "joint", "needs `robot`"),
        ({"overrides": ("bus.baudrate=57600",)}, "overrides", "needs `robot`"),
        ({"robot": "tankbot", "joint": "fin"}, "joint", "tankbot has no hinge 'fin'"),
        ({"robot": "tankbot", "new_id": 99}, "id", "tankbot's config has no servo with id 99"),
        ({}, "id", "give the id"),
        ({"new_id": 300}, "id", "300 is not a servo id (0-252)"),
        ({"new_id": 3, "rate": 12345}, "baud", "12345 is not a rate"),
        ({"new_id": 3, "port": " "}, "port", "empty"),
    ],
)
def test_setup_refuses_a_target_before_any_port_is_opened(
    given: dict[str, Any], key: str, problem: str
) -> None:
    args: dict[str, Any] = {"port": "/dev/none", "new_id": None, "rate": None,
                            "robot_file": None, "overrides": (), "joint": None}  # fmt: skip
    args.update({("robot_file" if k == "robot" else k): v for k, v in given.items()})
    with pytest.raises(InputError) as caught:
        setup_target(**args)
    assert caught.value.key == key and problem in caught.value.problem


def test_setup_takes_a_hinges_id_rate_and_model_from_its_robot() -> None:
    config = tankbot()
    hinge = next(h for h in config.robot.hinges if h.name == "knee_r")
    assert hinge.servo is not None and config.bus is not None
    target = setup_target("/dev/none", None, None, "tankbot", (), "knee_r")
    assert target == SetupTarget("/dev/none", hinge.servo.id, config.bus.baudrate,
                                 hinge.servo.model, config.bus, "tankbot")  # fmt: skip
