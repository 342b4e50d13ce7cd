"""Numbers that are not numbers: YAML's booleans (yes/no/on/off/true/false) and quoted
strings are refused wherever a config, pose file or course wants a number, with one line
naming the key; and a control rate that is not a whole number of physics steps is refused
naming the nearest rates that are."""

from __future__ import annotations

import typing
from pathlib import Path
from typing import Any

import pytest
from pydantic import BaseModel, Strict

from controller.cli.main import main
from controller.config.schema import Config, load_config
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
        ("fluid.density='1000'", "fluid.density", "not the string '1000' (quoted, a number is"),
        ("fluid.model_x=1", "fluid.model_x", "unknown key"),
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


@pytest.mark.parametrize(
    ("override", "value"),
    [("sim.timestep=5e-4", 5e-4), ("fluid.viscosity=2E-1", 0.2), ("fluid.density=1e3", 1000.0),
     ("fluid.viscosity=1.5e-1", 0.15)],
)  # fmt: skip
def test_numbers_in_exponent_form_are_numbers(override: str, value: float) -> None:
    """``5e-4`` is a number (YAML 1.2; YAML 1.1 would read it as text without a dot)."""
    config = load_config(HUMANOID, (override,))
    key, _ = override.split("=")
    section, name = key.split(".")
    assert getattr(getattr(config, section), name) == value


def test_a_control_period_shorter_than_the_timestep_names_the_rate() -> None:
    with pytest.raises(InputError) as info:
        load_config(HUMANOID, ("sim.timestep=0.005",))
    assert info.value.key == "control.rate_hz"
    assert info.value.problem.startswith("the control period 0.004 s (250 Hz) is shorter than")


def test_the_rates_a_refusal_suggests_are_taken() -> None:
    with pytest.raises(InputError) as info:
        load_config(TANKBOT, ("sim.timestep=0.002", "control.rate_hz=189"))
    assert "take 250 Hz (2 steps) or 166.667 Hz (3 steps)" in info.value.problem
    for rate in ("250", "166.667"):
        load_config(TANKBOT, ("sim.timestep=0.002", f"control.rate_hz={rate}"))
    with pytest.raises(InputError) as info:
        load_config(TANKBOT, ("sim.timestep=0.0025", "control.rate_hz=300"))
    assert "take 400 Hz (1 step) or 200 Hz (2 steps)" in info.value.problem


def _numbers_not_strict(annotation: Any, where: str, strict: bool = False) -> list[str]:
    """Every bare ``float`` or ``int`` in ``annotation`` (nested in tuples, lists, dicts,
    unions, Annotated) that carries no ``Strict`` marker."""
    if annotation in (float, int):
        return [] if strict else [where]
    if typing.get_origin(annotation) is typing.Annotated:
        base, *meta = typing.get_args(annotation)
        return _numbers_not_strict(base, where, strict or any(isinstance(m, Strict) for m in meta))
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return []  # a model of its own: looked at by the walk
    return [x for a in typing.get_args(annotation) for x in _numbers_not_strict(a, where)]


def _models(root: type[BaseModel]) -> set[type[BaseModel]]:
    """``root`` and every model its fields hold, however nested."""
    seen: set[type[BaseModel]] = set()
    todo = [root]
    while todo:
        m = todo.pop()
        if m in seen:
            continue
        seen.add(m)
        for info in m.model_fields.values():
            stack = [info.annotation]
            while stack:
                a = stack.pop()
                if isinstance(a, type) and issubclass(a, BaseModel):
                    todo.append(a)
                stack.extend(typing.get_args(a))
    return seen


def test_every_number_of_every_input_file_is_strict() -> None:
    """Each float or int field of a config, robot, pose file, zero file, course or steering
    table refuses booleans and strings: the check is the type, so a field added as a plain
    ``float`` fails here (a sample of fields would not see it)."""
    from controller.config.zero import ZeroFile
    from controller.steering.course import _CalibrationFile, _CourseFile
    from controller.stroke.pose_graph import PoseFile

    loose = []
    for root in (Config, ZeroFile, PoseFile, _CourseFile, _CalibrationFile):
        for model in _models(root):
            for name, info in model.model_fields.items():
                strict = any(isinstance(m, Strict) for m in info.metadata)
                loose += _numbers_not_strict(info.annotation, f"{model.__name__}.{name}", strict)
    assert loose == []
