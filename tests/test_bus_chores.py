"""The bus chores' own outputs, without a bus: what ``bus check`` says of a report, and the
undo command ``bus setup`` prints."""

from __future__ import annotations

import math

from controller.app.chores.check import check_json, check_lines
from firmware_bridge.bus_check import CheckReport, ServoReport
from firmware_bridge.bus_journal import SetupRefused, SetupResult, undo_command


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
