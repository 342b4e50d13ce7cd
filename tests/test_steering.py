"""Rotation layer, trajectory-layer geometry, courses and calibrations (no physics)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from controller.config.schema import Steering, load_config
from controller.errors import InputError
from controller.interfaces import BodyPose
from controller.quaternions import quat_matrix
from controller.steering.course import load_calibration, load_waypoints, parse_target
from controller.steering.pilot import parse_turns
from controller.steering.primitives import PRIMITIVES
from controller.steering.rotation import RotationLayer
from controller.steering.trajectory import (
    Calibration,
    Waypoint,
    WaypointPilot,
    orthonormal,
)
from controller.steering.turn_rates import body_rotation, mean_body_rates
from controller.stroke.pose_graph import PoseFile, PoseGraph, build_pose_graph
from tests.helpers import ROOT

ROBOT = load_config(ROOT / "config" / "humanoid.yaml").robot
LIMITS = np.radians([h.range_deg for h in ROBOT.hinges])
KNEE = ROBOT.hinge_names.index("knee_l")
ELBOW = ROBOT.hinge_names.index("elbow_r")


def graph(turns: dict[str, Any]) -> PoseGraph:
    data = {
        "name": "t",
        "initial": "a",
        "states": {
            "a": {"duration": 0.5, "next": "b", "angles": {"knee_l": 10}},
            "b": {"duration": 0.5, "next": "a", "angles": {"knee_l": 30}},
        },
        "turns": turns,
    }
    return build_pose_graph(PoseFile.model_validate(data), ROBOT, "t.yaml")


def k_of(**named: float) -> np.ndarray:
    k = np.zeros(len(PRIMITIVES))
    for name, v in named.items():
        k[PRIMITIVES.index(name.replace("_p", "+").replace("_m", "-"))] = v
    return k


def test_rotation_layer_adds_scaled_deltas_and_clamps() -> None:
    g = graph({"yaw+": {"a": {"knee_l": 20}}, "roll-": {"b": {"elbow_r": 40}}})
    rot = RotationLayer.from_graph(g, LIMITS[:, 0], LIMITS[:, 1])
    assert rot.available == ("roll-", "yaw+")
    np.testing.assert_allclose(rot.matrix(np.zeros(6)), g.matrix)
    m = rot.matrix(k_of(yaw_p=0.5, roll_m=2.0))
    assert math.degrees(m[0, KNEE]) == pytest.approx(15.0)  # 10 + 0.5 * (20 - 10)
    assert math.degrees(m[1, KNEE]) == pytest.approx(30.0)  # no delta in state b
    assert math.degrees(m[1, ELBOW]) == pytest.approx(80.0)  # 0 + 2 * 40
    # k beyond 2 acts as 2; the sum is clamped to the joint limits (knee 0 .. 150 deg)
    big = rot.matrix(k_of(yaw_p=50.0))
    assert math.degrees(big[0, KNEE]) == pytest.approx(30.0)
    neg = graph({"yaw+": {"a": {"knee_l": 0}}})
    low = RotationLayer.from_graph(neg, LIMITS[:, 0], LIMITS[:, 1]).matrix(k_of(yaw_p=2.0))
    assert math.degrees(low[0, KNEE]) == pytest.approx(0.0)  # 10 - 2*10 = -10, clamped


@pytest.mark.parametrize(
    ("turns", "key", "problem"),
    [
        ({"spin": {"a": {"knee_l": 1}}}, "turns.spin", "unknown primitive"),
        ({"yaw+": {"zz": {"knee_l": 1}}}, "turns.yaw+.zz", "no state"),
        ({"yaw+": {"a": {"tail": 1}}}, "turns.yaw+.a.tail", "unknown joint"),
        ({"yaw+": {"a": {"knee_l": 170}}}, "turns.yaw+.a.knee_l", "outside the limits"),
    ],
)
def test_bad_turns_name_the_key(turns: dict[str, Any], key: str, problem: str) -> None:
    with pytest.raises(InputError) as err:
        graph(turns)
    assert err.value.key == key and problem in err.value.problem


@pytest.mark.parametrize("item", ["yaw", "yaw+", "yaw+=x", "yaw+=-1", "yaw+=2.5", "spin=1",
                                  "yaw+=nan"])  # fmt: skip
def test_bad_turn_arguments(item: str) -> None:
    with pytest.raises(InputError):
        parse_turns([item])


@pytest.mark.parametrize("items", [["yaw+=0", "yaw+=1.5"], ["yaw+=1.5", "yaw+=0"],
                                   ["pitch+=1", "yaw+=1", "pitch+=1"]])  # fmt: skip
def test_a_primitive_given_twice_is_refused_even_at_zero(items: list[str]) -> None:
    """``--turn yaw+=0 --turn yaw+=1.5`` is two answers for one primitive, not a sum."""
    with pytest.raises(InputError) as err:
        parse_turns(items)
    name = items[-1].partition("=")[0]
    assert (err.value.source, err.value.key) == ("argument", "--turn")
    assert err.value.problem == f"{items[-1]!r}: {name} given twice"


def quat_about(axis: int, angle: float) -> np.ndarray:
    q = np.zeros(4)
    q[0] = math.cos(angle / 2)
    q[1 + axis] = math.sin(angle / 2)
    return q


def test_body_rotation_integrates_body_rates() -> None:
    # a yaw of 0.3 rad/s then, in the yawed frame, a roll: each lands on its own body axis
    t = np.linspace(0.0, 2.0, 201)
    yaw = np.array([quat_about(2, 0.3 * ti) for ti in t])
    np.testing.assert_allclose(mean_body_rates(t, yaw, 0.0, 2.0), [0, 0, math.degrees(0.3)],
                               atol=1e-9)  # fmt: skip
    assert body_rotation(yaw)[2] == pytest.approx(0.6)


def test_quaternion_matrix_and_orthonormal() -> None:
    R = quat_matrix(quat_about(2, math.pi / 2))
    np.testing.assert_allclose(R @ [1, 0, 0], [0, 1, 0], atol=1e-12)
    noisy = 0.5 * (R + quat_matrix(quat_about(2, math.pi / 2 + 0.2)))
    Rn = orthonormal(noisy)
    np.testing.assert_allclose(Rn.T @ Rn, np.eye(3), atol=1e-12)


CAL = Calibration(
    np.array([0.0, 0.5, 1.0, 1.5, 2.0]),
    {p: np.array([0.0, 2.0, 5.0, 8.0, 10.0]) for p in PRIMITIVES},
)


def test_calibration_inverts_rate_to_k() -> None:
    assert CAL.k_for("yaw+", 5.0) == pytest.approx(1.0)
    assert CAL.k_for("yaw+", 3.5) == pytest.approx(0.75)
    assert CAL.k_for("yaw+", 50.0) == 2.0
    assert CAL.k_for("yaw+", -1.0) == 0.0
    dip = Calibration(CAL.ks, {"yaw+": np.array([1.0, 3.0, 2.0, 4.0, 5.0])})
    assert dip.k_for("yaw+", 1.5) == pytest.approx(0.375)  # rise [0, 2, 2, 3, 4]
    assert dip.k_for("yaw+", 2.5) == pytest.approx(1.25)  # the dip is flattened, k rises
    assert dip.max_rate("yaw+") == 4.0 and dip.max_rate("roll+") == 0.0


def pilot(waypoints: list[Waypoint], mode: str = "direct") -> WaypointPilot:
    return WaypointPilot(waypoints, CAL, Steering(mode=mode, turn_time_s=1.0), window_s=0.5)


def pose(com: Any, q: Any = (1.0, 0.0, 0.0, 0.0)) -> BodyPose:
    return BodyPose(np.asarray(com, dtype=float), 0.0, np.asarray(q, dtype=float))


def k_after(p: WaypointPilot, q: Any = (1.0, 0.0, 0.0, 0.0)) -> dict[str, float]:
    """k after a second of swimming straight along +x at 1 m/s with orientation q."""
    k = np.zeros(6)
    for i in range(101):
        k = p.update(pose([0.01 * i, 0, 0], q), 0.01 * i)
    return dict(zip(PRIMITIVES, k, strict=True))


@pytest.mark.parametrize(
    ("target", "on", "off"),
    [
        ((10, 3, 0), "yaw+", "yaw-"),  # on the left: turn left
        ((10, -3, 0), "yaw-", "yaw+"),
        ((10, 0, -3), "pitch+", "pitch-"),  # below: dip the nose
        ((10, 0, 3), "pitch-", "pitch+"),
    ],
)
def test_pilot_turns_toward_the_target(target: Any, on: str, off: str) -> None:
    k = k_after(pilot([Waypoint(np.array(target, dtype=float), 0.5)]))
    assert k[on] > 0.1 and k[off] == 0.0
    assert k["roll+"] == k["roll-"] == 0.0


def test_pilot_turns_hard_for_a_target_behind_and_levels_a_roll() -> None:
    k = k_after(pilot([Waypoint(np.array([-10.0, 0.0, 0.0]), 0.5)]))
    assert max(k["yaw+"], k["yaw-"]) == 2.0
    rolled = k_after(pilot([Waypoint(np.array([10.0, 0.0, 0.0]), 0.5)]), quat_about(0, 0.3))
    assert rolled["roll-"] > 0.5 and rolled["roll+"] == 0.0  # left side up: roll back


def test_pilot_banks_into_a_turn_in_bank_mode() -> None:
    k = k_after(pilot([Waypoint(np.array([10.0, 5.0, 0.0]), 0.5)], mode="bank"))
    assert k["roll-"] > 0.5  # turning left: the right side goes up, the back faces the turn


def test_pilot_passes_waypoints_in_order_and_finishes() -> None:
    p = pilot([Waypoint(np.array([1.0, 0, 0]), 0.3), Waypoint(np.array([2.0, 0, 0]), 0.3)])
    np.testing.assert_allclose(p.target(), [1, 0, 0])
    p.update(pose([0.8, 0, 0]), 0.0)
    np.testing.assert_allclose(p.target(), [2, 0, 0])
    assert not p.done
    p.update(pose([1.9, 0, 0]), 1.1)
    assert p.done and p.log.reached_at == [0.0, 1.1]
    assert np.all(np.isnan(p.target()))
    assert p.log.path_length_m == pytest.approx(1.1)


def test_pilot_holds_course_without_a_fresh_pose() -> None:
    p = pilot([Waypoint(np.array([10.0, 5.0, 0.0]), 0.5)])
    p.fresh = lambda: False
    assert not np.any(p.update(pose([0, 0, 0]), 0.0))
    p.fresh = lambda: True
    assert not np.any(p.update(pose([math.nan, 0, 0]), 0.01))
    assert p.log.held_ticks == 2


def test_quarter_turn_radius_of_a_circle() -> None:
    p = pilot([Waypoint(np.array([100.0, 100.0, 0.0]), 0.5)])
    r, w = 3.0, 0.5  # m, rad/s: a circle swum at 1.5 m/s
    for i in range(1000):
        t = 0.01 * i
        p.update(pose([r * math.sin(w * t), r * (1 - math.cos(w * t)), 0]), t)
    assert p.log.turn_radius_90() == pytest.approx(r, rel=0.05)
    assert p.log.max_turn_rate(0.5) == pytest.approx(math.degrees(w), rel=0.02)


def test_target_and_waypoint_files(tmp_path: Path) -> None:
    assert parse_target("1,-2,0.5", 0.5).radius == 0.5
    for bad in ("1,2", "a,b,c", "1,2,inf", ""):
        with pytest.raises(InputError):
            parse_target(bad, 0.5)
    y = tmp_path / "c.yaml"
    y.write_text("waypoints:\n  - {x: 1, y: 2, z: 0}\n  - {x: 3, y: 0, z: -1, radius: 2}\n")
    wps = load_waypoints(y, 0.7)
    assert [w.radius for w in wps] == [0.7, 2.0]
    np.testing.assert_allclose(wps[1].position, [3, 0, -1])
    c = tmp_path / "c.csv"
    c.write_text("x,y,z,radius\n1,2,3,0.4\n4,5,6\n")
    assert [w.radius for w in load_waypoints(c, 0.5)] == [0.4, 0.5]
    for name, text, key in [
        ("e.yaml", "waypoints: []\n", "waypoints"),
        ("r.yaml", "waypoints:\n  - {x: 1, y: 2, z: 0, radius: -1}\n", "waypoints[0].radius"),
        ("m.yaml", "waypoints:\n  - {x: 1, y: 2}\n", "waypoints[0].z"),
        ("b.csv", "1,2\n", "row 1"),
        ("n.csv", "1,2,x\n", "row 1"),
        ("i.csv", "1,2,nan\n", "row 1"),
        ("z.csv", "x,y,z\n", "-"),
    ]:
        f = tmp_path / name
        f.write_text(text)
        with pytest.raises(InputError) as err:
            load_waypoints(f, 0.5)
        assert err.value.key == key, (name, err.value)


def test_calibration_file_is_checked(tmp_path: Path) -> None:
    good = ("robot: humanoid\nfluid_model: quadratic\nks: [0, 1, 2]\nrates: {yaw+: [0, 3, 6], "
            "yaw-: [0, 3, 6], pitch+: [0, 3, 6], pitch-: [0, 3, 6]}\n")  # fmt: skip
    f = tmp_path / "c.yaml"
    f.write_text(good)
    cal, fluid = load_calibration(f, "humanoid")
    assert fluid == "quadratic" and cal.k_for("yaw+", 3.0) == pytest.approx(1.0)
    with pytest.raises(InputError) as err:
        load_calibration(f, "tankbot")
    assert err.value.key == "robot"
    for text, key in [
        (good.replace("[0, 1, 2]", "[1, 0, 2]"), "ks"),
        (good.replace("yaw+", "spin"), "rates.spin"),
        (good.replace("[0, 3, 6]", "[0, 3]"), "rates.yaw+"),
    ]:
        f.write_text(text)
        with pytest.raises(InputError) as err:
            load_calibration(f, "humanoid")
        assert err.value.key == key


def test_course_and_calibration_files_refuse_what_cannot_steer(tmp_path: Path) -> None:
    f = tmp_path / "w.yaml"
    for text, key in [
        ("waypoints:\n  - {x: true, y: 0, z: 0}\n", "waypoints[0].x"),
        ("waypoints:\n  - {x: '1', y: 0, z: 0}\n", "waypoints[0].x"),
        ("waypoints:\n  - {x: 1, y: 0, z: 0, radius: 1e9}\n", "waypoints[0].radius"),
    ]:
        f.write_text(text)
        with pytest.raises(InputError) as err:
            load_waypoints(f, 0.5)
        assert err.value.key == key, text
    c = tmp_path / "c.csv"
    c.write_text("\ufeffx,y,z,radius\n1,2,3,0.4\n")  # a spreadsheet's export
    assert load_waypoints(c, 0.5)[0].radius == 0.4
    cal = tmp_path / "cal.yaml"
    good = {p: "[0, 3, 6]" for p in ("yaw+", "yaw-", "pitch+", "pitch-")}
    for rates, key in [({}, "rates.yaw+"), ({**good, "pitch-": "[0, -3, -6]"}, "rates.pitch-")]:
        body = ", ".join(f"{p}: {r}" for p, r in rates.items())
        cal.write_text(
            f"robot: humanoid\nfluid_model: quadratic\nks: [0, 1, 2]\nrates: {{{body}}}\n"
        )
        with pytest.raises(InputError) as err:
            load_calibration(cal, "humanoid")
        assert err.value.key == key
    body = ", ".join(f"{p}: {r}" for p, r in good.items())
    cal.write_text(f"robot: humanoid\nfluid_model: banana\nks: [0, 1, 2]\nrates: {{{body}}}\n")
    with pytest.raises(InputError) as err:
        load_calibration(cal, "humanoid")
    assert err.value.key == "fluid_model"
    with pytest.raises(InputError):
        parse_turns(["yaw+=1", "yaw+=2"])


def test_pilot_slews_k_and_goes_around_a_point_it_circles() -> None:
    p = pilot([Waypoint(np.array([-10.0, 0.0, 0.0]), 0.5)])
    k = p.update(pose([0, 0, 0]), 0.0)
    k = p.update(pose([0.01, 0, 0]), 0.01)
    assert max(k) <= 2.0 * 0.01 / (0.5 * 0.5) + 1e-12  # at most k_max per half window
    # a point inside the turning circle: swum round and round, then a go-around
    circ = pilot([Waypoint(np.array([0.0, 1.0, 0.0]), 0.01)])
    r, w = 3.0, 1.0
    for i in range(1500):
        t = 0.01 * i
        circ.update(pose([r * math.sin(w * t), r * (1 - math.cos(w * t)), 0]), t)
    assert circ.log.go_arounds >= 1


def test_pilot_uses_the_pitch_table_for_pitch_and_averages_the_body_axes() -> None:
    cal = Calibration(CAL.ks, {**CAL.rates, "pitch+": np.array([0.0, 20, 50, 80, 100])})
    p = WaypointPilot([Waypoint(np.array([10.0, 0, -3.0]), 0.5)], cal, Steering(mode="direct",
                      turn_time_s=1.0), window_s=0.5)  # fmt: skip
    k = k_after(p)
    assert 0.05 < k["pitch+"] < 0.5  # the steep pitch table asks for a small k
    # the stroke's rocking: the body pitched +-0.3 rad every other tick averages out
    rock = pilot([Waypoint(np.array([10.0, 0.0, 0.0]), 0.5)])
    for i in range(101):
        q = quat_about(1, 0.3 if i % 2 else -0.3)
        kk = rock.update(pose([0.01 * i, 0, 0], q), 0.01 * i)
    assert max(kk) < 0.1


def test_auto_mode_banks_only_when_pitch_is_much_faster_than_yaw() -> None:
    slow_yaw = Calibration(CAL.ks, {**CAL.rates, "yaw+": CAL.rates["yaw+"] / 4,
                                    "yaw-": CAL.rates["yaw-"] / 4})  # fmt: skip
    assert WaypointPilot([], slow_yaw, Steering(mode="auto"), 1.0).bank
    assert not WaypointPilot([], CAL, Steering(mode="auto"), 1.0).bank


def test_current_speed_is_over_the_last_cycle_not_the_whole_run() -> None:
    p = pilot([Waypoint(np.array([100.0, 0.0, 0.0]), 0.5)])  # window 0.5 s
    for i in range(200):  # 1 s standing still, then 1 s at 2 m/s
        t = 0.01 * i
        p.update(pose([0.0 if t < 1.0 else 2.0 * (t - 1.0), 0, 0]), t)
    assert p.current_speed() == pytest.approx(2.0, rel=0.02)


def test_a_course_file_holds_at_most_10000_waypoints(tmp_path: Path) -> None:
    """A course of 10 000 points loads; one row more is bad input naming the file (a course
    that long is a mistake, and each point costs the pilot nothing but memory)."""
    rows = "".join(f"{i % 100},{i // 100},0\n" for i in range(10_000))  # within 100 m
    c = tmp_path / "long.csv"
    c.write_text("x,y,z\n" + rows)
    assert len(load_waypoints(c, 0.5)) == 10_000
    c.write_text("x,y,z\n" + rows + "1,1,1\n")
    with pytest.raises(InputError) as err:
        load_waypoints(c, 0.5)
    assert (err.value.source, err.value.key) == (str(c), "-")
    assert "more than 10000 waypoints" in err.value.problem


@pytest.mark.parametrize("missing", ["yaw+", "yaw-", "pitch+", "pitch-"])
def test_steering_refuses_a_pose_file_without_a_turn_it_steers_by(
    tmp_path: Path, missing: str
) -> None:
    """--target needs the yaw and pitch primitives (roll is optional: it only levels), and
    says which one the pose file lacks, before any run directory exists."""
    import yaml

    from controller.cli.main import build_parser
    from controller.cli.swim import execute

    data = yaml.safe_load((ROOT / "poses" / "breaststroke.yaml").read_text())
    del data["turns"][missing]
    poses = tmp_path / "p.yaml"
    poses.write_text(yaml.safe_dump(data))
    args = build_parser().parse_args([
        "swim", "--poses", str(poses), "--target", "3,0,0", "--out", str(tmp_path / "run"),
        "--calibration", str(ROOT / "poses" / "breaststroke.calibration.yaml"),
    ])  # fmt: skip
    with pytest.raises(InputError) as err:
        execute(args)
    assert (err.value.source, err.value.key) == (str(poses), f"turns.{missing}")
    assert not (tmp_path / "run").exists()


def test_a_rolled_swimmer_turns_level_with_pitch_and_yaw_in_their_ratio() -> None:
    """The turn is asked in the world and taken into the body: rolled 30 deg (left side up),
    a turn to the right is a yaw right and a nose-up pitch (the back faces right) in the
    ratio tan 30; the yaw saturating slows both, so the pitch share does not climb."""
    p = pilot([Waypoint(np.array([-10.0, -3.0, 0.0]), 0.5)])
    k = k_after(p, quat_about(0, math.radians(30)))
    assert k["yaw-"] == 2.0 and k["yaw+"] == k["pitch+"] == 0.0
    # yaw gives its 10 deg/s at most; pitch is asked 10 tan 30 = 5.8 deg/s, not 10
    assert k["pitch-"] == pytest.approx(CAL.k_for("pitch-", 10.0 * math.tan(math.radians(30))),
                                        abs=0.02)  # fmt: skip
    level = k_after(pilot([Waypoint(np.array([-10.0, -3.0, 0.0]), 0.5)]))
    assert level["pitch-"] == level["pitch+"] == 0.0  # level: the same turn is all yaw


def test_pilot_swims_on_before_turning_onto_a_point_inside_its_tightest_turn() -> None:
    """At 1 m/s and 10 deg/s the tightest turn has a radius of 5.7 m: a point 3 m to the
    left lies inside it, and turning toward it would circle it; the pilot swims on. With
    the calibration's slower speed when turning (0.2 m/s: a 1.15 m radius) it turns."""
    near = [Waypoint(np.array([1.0, 3.0, 0.0]), 0.5)]
    assert k_after(pilot(near))["yaw+"] == 0.0
    naive = WaypointPilot(near, CAL, Steering(mode="direct", turn_time_s=1.0, wide_turns=False),
                          window_s=0.5)  # fmt: skip
    assert k_after(naive)["yaw+"] > 0.5
    slowed = Calibration(CAL.ks, CAL.rates, {p: np.linspace(1.0, 0.2, 5) for p in PRIMITIVES})
    turning = WaypointPilot(near, slowed, Steering(mode="direct", turn_time_s=1.0),
                            window_s=0.5)  # fmt: skip
    assert k_after(turning)["yaw+"] > 0.5
    assert slowed.turn_speed("yaw+") == 0.2 and math.isnan(CAL.turn_speed("yaw+"))


def test_k_slews_at_k_max_per_half_cycle_in_and_out() -> None:
    """A turning variant fades in at K_MAX per half averaging window and fades out at the
    same rate when the pose goes stale: k steps 2.0 * 0.01 / 0.25 = 0.08 a 10 ms tick (the
    2-5 minute courses were the only check of this rate)."""
    p = pilot([Waypoint(np.array([-10.0, 0.0, 0.0]), 0.5)])  # behind: yaw asked at k 2.0
    yaw = PRIMITIVES.index("yaw+")
    step = 2.0 * 0.01 / (0.5 * 0.5)
    got = [p.update(pose([0.01 * i, 0, 0]), 0.01 * i)[yaw] for i in range(30)]
    np.testing.assert_allclose(got, [min(2.0, step * i) for i in range(30)], atol=1e-9)
    p.fresh = lambda: False  # held: k goes back to 0 at the same rate
    out = [p.update(pose([0.01 * i, 0, 0]), 0.01 * i)[yaw] for i in range(30, 60)]
    np.testing.assert_allclose(out, [max(0.0, 2.0 - step * (i + 1)) for i in range(30)],
                               atol=1e-9)  # fmt: skip
    # the step is per second of pose time, not per update: a 20 ms gap moves k twice as far
    q = pilot([Waypoint(np.array([-10.0, 0.0, 0.0]), 0.5)])
    q.update(pose([0, 0, 0]), 0.0)
    assert q.update(pose([0.02, 0, 0]), 0.02)[yaw] == pytest.approx(2 * step)


def circle(t: float, r: float = 3.0, w: float = 2.0) -> list[float]:
    """The centre of mass at time ``t`` (s) on a circle of radius ``r`` (m) round (0, r, 0),
    swum from the origin along +x at ``w`` rad/s (anticlockwise)."""
    return [r * math.sin(w * t), r * (1 - math.cos(w * t)), 0.0]


def swim_circle(p: WaypointPilot, ticks: range, dt: float = 0.02) -> None:
    """Feed ``p`` the poses of :func:`circle` at ticks of ``dt`` (s)."""
    for i in ticks:
        p.update(pose(circle(dt * i)), dt * i)


def test_the_turn_counter_restarts_at_each_waypoint_and_each_go_around() -> None:
    """A go-around starts after a full turn (360 deg of travel direction) without passing
    the waypoint being steered to: the turning done before a waypoint was passed, or before
    the last go-around, does not count. (The travel direction is over the last 0.5 s
    window, so it lags the circle by about 0.5 rad; 0.04 rad a 20 ms tick.)"""
    circ = pilot([Waypoint(np.array([0.0, 1.0, 0.0]), 0.01)])  # inside the circle: never met
    swim_circle(circ, range(250))  # 10 rad round: one full turn, exactly one go-around
    assert circ.log.go_arounds == 1  # (not one every tick once past 360 deg)
    swim_circle(circ, range(250, 400))  # 16 rad: a second, no third
    assert circ.log.go_arounds == 2
    # a waypoint on the circle 330 deg (5.76 rad) round is passed about 300 deg turned, before
    # a full turn; the next, never met, is circled 200 deg more: no go-around (500 deg since
    # the start), then 400 deg after the first waypoint: one
    first = np.array(circle(0.02 * 144))
    p = pilot([Waypoint(first, 0.05), Waypoint(np.array([0.0, 1.0, 0.0]), 0.01)])
    swim_circle(p, range(145))
    assert p.index == 1 and p.log.go_arounds == 0
    swim_circle(p, range(145, 145 + 87))  # 3.5 rad more
    assert p.log.go_arounds == 0
    swim_circle(p, range(145 + 87, 145 + 175))  # 7 rad after the first waypoint
    assert p.log.go_arounds == 1


@pytest.mark.parametrize("max_climb", [10.0, 20.0])
def test_the_climb_or_dive_steered_along_is_held_to_max_climb_deg(max_climb: float) -> None:
    """Toward a point far below, the pilot dives along ``max_climb_deg``: it asks the pitch
    primitive for max_climb / turn_time deg/s (turn_time 10 s: 1 or 2 deg/s, within what
    pitch gives); toward one 5 deg below, for the whole 5 deg."""
    # seen from where it ends, (1, 0, 0): 48 deg below, and 5 deg below
    shallow = (10.0, 0.0, -9.0 * math.tan(math.radians(5.0)))
    for target, dive in (((10.0, 0.0, -10.0), max_climb), (shallow, 5.0)):
        p = WaypointPilot([Waypoint(np.array(target), 0.5)], CAL,
                          Steering(mode="direct", turn_time_s=10.0, max_climb_deg=max_climb),
                          window_s=0.5)  # fmt: skip
        k = k_after(p)
        assert k["pitch+"] == pytest.approx(CAL.k_for("pitch+", dive / 10.0), rel=1e-6)
        assert k["pitch-"] == k["yaw+"] == k["yaw-"] == 0.0


def test_the_steering_table_text_has_each_k_of_each_primitive() -> None:
    from controller.experiments.calibrate import CalibrationRun, calibration_lines
    from controller.experiments.turns import TurnMeasure

    ok = TurnMeasure("ok", np.array([1.0, -2.0, -12.5]), 0.25)
    failed = TurnMeasure("failed", np.full(3, math.nan), math.nan)
    done = CalibrationRun({"yaw-": [ok, ok, ok, ok, failed]}, {}, ["yaw- k=2"], "water",
                          Path("cal.png"), Path("t.yaml"))  # fmt: skip
    lines = calibration_lines(done)
    assert lines[0].split() == ["primitive", "k", "own", "deg/s", "roll", "pitch", "yaw",
                                "speed", "m/s"]  # fmt: skip
    assert lines[1].split() == ["yaw-", "0.0", "12.50", "1.00", "-2.00", "-12.50", "0.250"]
    assert lines[4].split()[1] == "1.5" and lines[5].split()[1] == "2.0"
    assert lines[5].endswith(" FAILED") and not lines[4].endswith("FAILED")
    assert lines[6:] == ["fluid       water", "plot        cal.png", "saved       t.yaml"]
    done = CalibrationRun({}, {}, [], "", Path("cal.png"), None)
    assert calibration_lines(done)[1:] == ["plot        cal.png"]
