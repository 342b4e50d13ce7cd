"""Steering end to end: calibration rates, waypoint courses in the twin and on the mock bus
(on a virtual clock), a target behind the swimmer, and a quarter turn's radius."""

from __future__ import annotations

import itertools
import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

from controller.cli.main import build_parser, main
from controller.cli.swim import execute
from controller.steering.course import calibration_path
from controller.steering.primitives import PRIMITIVES
from tests.bus_helpers import use_virtual_time_mock
from tests.helpers import ROOT

WATER = ["--set", "fluid.model=quadratic"]
TANK = [
    "--robot",
    str(ROOT / "config" / "tankbot.yaml"),
    "--poses",
    str(ROOT / "poses" / "tankbot_breaststroke.yaml"),
]


def swim(tmp_path: Path, *argv: str) -> dict[str, Any]:
    args = build_parser().parse_args(["swim", *argv, "--out", str(tmp_path / "run"), "--json"])
    code, summary = execute(args)
    assert code == 0, summary
    return summary


def course(path: Path, points: Sequence[tuple[float, float, float]], radius: float) -> Path:
    path.write_text(
        "waypoints:\n" + "".join(f"  - {{x: {x}, y: {y}, z: {z}, radius: {radius}}}\n"
                                 for x, y, z in points)
    )  # fmt: skip
    return path


# left, right, up, down, level again: (m, world frame, the start facing +x)
HUMANOID_COURSE = [(3, 0, 0), (6, 2.5, 0), (9, 0, 0), (12, 0, 1.5), (15, 0, -0.5), (18, 0, 0)]
TANK_COURSE = [(1.2, 0, 0), (2.4, 0.5, 0), (3.6, 0, 0), (4.8, 0, 0.4), (6.0, 0, -0.1),
               (7.2, 0, 0)]  # fmt: skip


# a tank's worth: 7 points inside 4 m x 2 m x 1.5 m (x -0.5..3.5, y -1..1, z -0.75..0.75,
# the robot starting at the origin facing +x), legs of 0.9-1.3 m: a right then a left turn,
# a climb, a U-turn left, a dive, a turn back right, climbing, and round left again
TANK_BOX = np.array([[-0.5, -1.0, -0.75], [3.5, 1.0, 0.75]])
TIGHT_TANK_COURSE = [(1.3, -0.3, 0.0), (2.6, 0.0, 0.3), (2.9, 0.8, 0.3), (1.9, 0.8, -0.2),
                     (0.9, 0.4, -0.2), (0.3, -0.3, 0.2), (1.3, -0.6, 0.0)]  # fmt: skip


def test_humanoid_swims_a_course_in_water(tmp_path: Path) -> None:
    wp = course(tmp_path / "c.yaml", HUMANOID_COURSE, 1.0)
    s = swim(tmp_path, *WATER, "--waypoints", str(wp), "--seconds", "60")
    assert s["waypoints_reached"] == s["waypoints_total"] == 6
    assert s["sim_time_s"] < 59  # it ended when the last one was passed
    times = s["waypoint_times_s"]
    assert times == sorted(times)
    assert s["path_length_m"] > 18


@pytest.mark.parametrize(
    ("backend", "mode"), [("twin", "direct"), ("twin", "bank"), ("mock", "auto")]
)
def test_tank_robot_swims_a_course(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, backend: str, mode: str
) -> None:
    if backend == "mock":
        use_virtual_time_mock(monkeypatch)  # the same run every time, however loaded
    wp = course(tmp_path / "c.yaml", TANK_COURSE, 0.45)
    s = swim(tmp_path, *TANK, "--backend", backend, "--waypoints", str(wp), "--seconds", "60",
             "--set", f"steering.mode={mode}")  # fmt: skip
    assert s["waypoints_reached"] == s["waypoints_total"] == 6, s
    if mode != "auto":
        assert s["steering_mode"] == mode


@pytest.mark.parametrize("backend", ["twin", "mock"])
def test_tank_robot_swims_a_tight_tank_course(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, backend: str
) -> None:
    """Legs barely longer than its turning circle: it banks (auto mode picks it for this
    robot, whose pitch turns twice as fast as its yaw) and swims on before turning where a
    point lies inside its tightest turn, so it passes all seven in order, none circled."""
    pts = np.array(TIGHT_TANK_COURSE)
    assert np.all(pts >= TANK_BOX[0]) and np.all(pts <= TANK_BOX[1])
    if backend == "mock":
        use_virtual_time_mock(monkeypatch)
    wp = course(tmp_path / "c.yaml", TIGHT_TANK_COURSE, 0.45)
    s = swim(tmp_path, *TANK, "--backend", backend, "--waypoints", str(wp), "--seconds", "70")
    assert s["waypoints_reached"] == s["waypoints_total"] == 7, s
    assert s["steering_mode"] == "bank" and s["go_arounds"] == 0


def test_humanoid_turns_round_for_a_target_behind(tmp_path: Path) -> None:
    s = swim(tmp_path, *WATER, "--target=-3,0,0", "--seconds", "40")
    assert s["waypoints_reached"] == 1
    assert s["turned_deg"] > 150


def test_humanoid_quarter_turn_is_tight(tmp_path: Path) -> None:
    s = swim(tmp_path, *WATER, "--target", "0,6,0", "--seconds", "30")
    assert s["waypoints_reached"] == 1
    assert s["turn_radius_90_m"] is not None and s["turn_radius_90_m"] < 3.0


@pytest.mark.parametrize(
    ("robot_args", "poses"),
    [
        ([], ROOT / "poses" / "breaststroke.yaml"),  # the default: the calibration's own fluid
        (TANK, ROOT / "poses" / "tankbot_breaststroke.yaml"),
    ],
)
def test_calibration_rates_grow_with_k_and_match_the_saved_table(
    robot_args: list[str], poses: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["steer", "calibrate", *robot_args, "--out", str(tmp_path), "--json"]) == 0
    rates = json.loads(capsys.readouterr().out)
    assert sorted(rates) == sorted(PRIMITIVES)
    saved = yaml.safe_load(calibration_path(poses).read_text())["rates"]
    for prim, row in rates.items():
        ks, r = zip(*row, strict=True)
        assert ks == (0.0, 0.5, 1.0, 1.5, 2.0)
        assert all(b > a for a, b in itertools.pairwise(r)), (prim, r)
        assert abs(r[0]) < 0.1 * r[-1], (prim, r)
        # the table the trajectory layer steers by is what the twin measures today
        np.testing.assert_allclose(r, saved[prim], rtol=0.02, atol=0.2, err_msg=prim)
    assert (tmp_path / "calibration.png").stat().st_size > 10_000


def test_calibrate_measures_in_the_fluid_its_table_was_made_in(tmp_path: Path) -> None:
    """No --set fluid.model: the humanoid (Stokes in its robot file) is measured in the
    water its saved table records; an explicit fluid.model is obeyed; no table, the file's."""
    from controller.app.request import SwimRequest
    from controller.experiments.calibrate import calibration_fluid

    def fluid(*argv: str) -> tuple[str, str]:
        args = build_parser().parse_args(["steer", "calibrate", *argv])
        request = SwimRequest(robot=args.robot, poses=args.poses, overrides=tuple(args.overrides))
        _, inputs, note = calibration_fluid(request)
        return inputs.config.fluid.model, note

    model, note = fluid()
    assert model == "quadratic" and "breaststroke.calibration.yaml" in note
    assert fluid("--set", "fluid.model=stokes") == ("stokes", "")
    assert fluid(*TANK) == ("quadratic", "")  # its robot file's fluid already
    bare = tmp_path / "p.yaml"
    bare.write_text((ROOT / "poses" / "breaststroke.yaml").read_text())  # no calibration beside it
    assert fluid("--poses", str(bare)) == ("stokes", "")
