"""Numbers that are not numbers: YAML's booleans (yes/no/on/off/true/false) and quoted
strings are refused wherever a config, pose file or course wants a number, with one line
naming the key; and a control rate that is not a whole number of physics steps is refused
naming the nearest rates that are."""

from __future__ import annotations

from pathlib import Path

import pytest

from controller.cli.main import main
from controller.config.schema import load_config
from controller.errors import InputError
from controller.stroke.pose_graph import load_pose_graph
from tests.bus_helpers import REPO

HUMANOID = REPO / "config" / "humanoid.yaml"
TANKBOT = REPO / "config" / "tankbot.yaml"


@pytest.mark.parametrize(
    ("override", "key", "said"),
    [
        ("robot.total_mass_kg=yes", "robot.total_mass_kg", "not the boolean true (YAML reads"),
        ("robot.total_mass_kg=on", "robot.total_mass_kg", "not the boolean true"),
        ("fluid.density='1000'", "fluid.density", "not the string '1000' (write it without"),
        ("fluid.panels=true", "fluid.panels", "must be a whole number, not the boolean true"),
        ("fluid.panels=2.5", "fluid.panels", "must be an integer (no decimal point), not 2.5"),
        ("control.rate_hz=yes", "control.rate_hz", "not the boolean true"),
        ("fluid.flow.velocity=[0, 'x', 0]", "fluid.flow.velocity[1]", "not the string 'x'"),
        ("robot.bodies.0.size=[yes, 0.2, 0.2]", "robot.bodies[0].size[0]", "not the boolean"),
    ],
)
def test_a_boolean_or_string_is_never_a_number_in_a_config(
    override: str, key: str, said: str
) -> None:
    with pytest.raises(InputError) as info:
        load_config(HUMANOID, (override,))
    assert info.value.key == key and said in info.value.problem


@pytest.mark.parametrize(
    ("written", "field"), [("kp: 20,", "kp"), ("torque_limit: 6,", "torque_limit")]
)
def test_a_hinges_gains_refuse_yaml_booleans(written: str, field: str, tmp_path: Path) -> None:
    bad = tmp_path / "tankbot.yaml"
    text = TANKBOT.read_text()
    assert written in text
    bad.write_text(text.replace(written, f"{field}: yes,", 1))
    with pytest.raises(InputError) as info:
        load_config(bad)
    assert info.value.key.endswith(f"hinges[0].{field}") and "boolean" in info.value.problem


def test_a_pose_files_durations_and_angles_refuse_booleans(tmp_path: Path) -> None:
    text = (REPO / "poses" / "breaststroke.yaml").read_text()
    assert "duration: 0.138" in text
    bad = tmp_path / "bad.yaml"
    bad.write_text(text.replace("duration: 0.138", "duration: on", 1))
    with pytest.raises(InputError) as info:
        load_pose_graph(bad, load_config(HUMANOID).robot)
    assert "duration" in info.value.key and "not the boolean true" in info.value.problem


def test_a_swim_with_a_boolean_mass_is_one_line_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code = main(["swim", "--set", "robot.total_mass_kg=yes", "--seconds", "0.1",
                 "--out", str(tmp_path / "run")])  # fmt: skip
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and "robot.total_mass_kg" in err
    assert not (tmp_path / "run").exists()


@pytest.mark.parametrize(
    ("rate", "said"),
    [
        (337, "337 Hz is not a whole number of 0.5 ms physics steps (5.935 a tick): take "
              "400 Hz (5 steps) or 333.333 Hz (6 steps)"),
        (300, "take 333.333 Hz (6 steps) or 285.714 Hz (7 steps)"),
    ],
)  # fmt: skip
def test_a_control_rate_between_whole_physics_steps_is_refused_naming_the_nearest(
    rate: int, said: str
) -> None:
    with pytest.raises(InputError) as info:
        load_config(HUMANOID, (f"control.rate_hz={rate}",))
    assert info.value.key == "control.rate_hz" and said in info.value.problem


def test_a_timestep_that_breaks_the_control_rate_is_refused_too() -> None:
    with pytest.raises(InputError) as info:
        load_config(TANKBOT, ("sim.timestep=0.0007",))
    assert "100 Hz is not a whole number of 0.7 ms physics steps" in info.value.problem


@pytest.mark.parametrize(("rate", "substeps"), [(250, 8), (500, 4), (400, 5), (2000, 1)])
def test_rates_on_whole_physics_steps_take_that_many_steps(rate: int, substeps: int) -> None:
    assert load_config(HUMANOID, (f"control.rate_hz={rate}",)).substeps == substeps
