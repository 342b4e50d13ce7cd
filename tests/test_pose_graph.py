"""Pose control graph: timing, transitions, ramps, cycle counting, validation."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from controller.config.schema import load_config
from controller.errors import InputError
from controller.stroke.pose_graph import (
    PoseFile,
    PoseGraph,
    PoseGraphRunner,
    build_pose_graph,
    load_pose_graph,
)
from tests.helpers import ROOT

ROBOT = load_config(ROOT / "config" / "humanoid.yaml").robot


def spec(**states: dict[str, Any]) -> dict[str, Any]:
    return {"name": "t", "initial": next(iter(states)), "states": states}


def graph(data: dict[str, Any]) -> PoseGraph:
    return build_pose_graph(PoseFile.model_validate(data), ROBOT, "test.yaml")


THREE = spec(
    a={"duration": 0.5, "next": "b", "angles": {"knee_l": 10}},
    b={"duration": 0.25, "next": "c", "ramp": 0.1, "angles": {"knee_l": 30}},
    c={"duration": 1.0, "next": "a", "angles": {"elbow_r": 90}},
)


def test_states_follow_their_durations() -> None:
    r = PoseGraphRunner(graph(THREE))
    r.start(0.0)
    seen = []
    for t in np.arange(0.0, 3.5, 0.01):
        r.advance(float(t))
        seen.append((round(float(t), 2), r.graph.states[r.state]))
    changes = [(t, s) for (t, s), (_, prev) in zip(seen[1:], seen, strict=False) if s != prev]
    assert changes == [(0.5, "b"), (0.75, "c"), (1.75, "a"), (2.25, "b"), (2.5, "c")]
    assert r.cycles == 1 and r.cycle_starts == pytest.approx([0.0, 1.75])


def test_transitions_keep_time_when_ticks_are_coarse() -> None:
    """A tick that skips past several states takes every transition, without drift."""
    r = PoseGraphRunner(graph(THREE))
    r.start(0.0)
    r.advance(1.8)
    assert r.graph.states[r.state] == "a" and r.entered_at == pytest.approx(1.75)


def test_ramp_blends_from_previous_state() -> None:
    g = graph(THREE)
    knee = g.joints.index("knee_l")
    r = PoseGraphRunner(g)
    r.start(0.0)
    assert math.degrees(r.desired(0.2)[knee]) == pytest.approx(10)
    r.advance(0.55)  # 0.05 s into b's 0.1 s ramp from 10 to 30 deg
    assert math.degrees(r.desired(0.55)[knee]) == pytest.approx(20)
    assert math.degrees(r.desired(0.7)[knee]) == pytest.approx(30)


def test_unlisted_joints_take_neutral() -> None:
    data = dict(THREE, neutral={"wrist_l": 5})
    g = graph(data)
    assert math.degrees(g.matrix[0, g.joints.index("wrist_l")]) == pytest.approx(5)
    assert g.matrix[0, g.joints.index("wrist_r")] == 0


@pytest.mark.parametrize(
    ("data", "key", "problem"),
    [
        (spec(a={"duration": 1, "next": "a", "angles": {"tail": 3}}), "states.a.angles.tail",
         "unknown joint"),
        (spec(a={"duration": 1, "next": "zz"}), "states.a.next", "no state named 'zz'"),
        (spec(a={"duration": 1, "next": "a"}, b={"duration": 1, "next": "a"}), "states.b",
         "unreachable"),
        (spec(a={"duration": 1, "next": "a", "angles": {"knee_l": 170}}), "states.a.angles.knee_l",
         "outside the limits"),
    ],
)  # fmt: skip
def test_bad_graphs_name_the_key(data: dict[str, Any], key: str, problem: str) -> None:
    with pytest.raises(InputError) as err:
        graph(data)
    assert err.value.key == key and problem in err.value.problem


def test_non_positive_duration_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "p.yaml"
    path.write_text("name: t\ninitial: a\nstates:\n  a: {duration: 0, next: a}\n")
    with pytest.raises(InputError) as err:
        load_pose_graph(path, ROBOT)
    assert (
        err.value.key == "states.a.duration"
        and "greater than or equal to 0.001" in err.value.problem
    )


def test_breaststroke_file_is_one_loop_of_the_paper_phases() -> None:
    g = load_pose_graph(ROOT / "poses" / "breaststroke.yaml", ROBOT)
    order, s = [], g.initial
    for _ in g.states:
        order.append(g.states[s])
        s = g.next_state[s]
    assert s == g.initial
    assert order == ["glide", "outsweep", "insweep", "arm_recovery", "leg_recovery", "kick"]
    assert 0.5 <= 1 / g.cycle_period <= 1.0  # strokes per second, as real swimmers
