"""The UDP tracker pose source: packets parsed and judged on a virtual clock (stale, out of
order, malformed, a restarted tracker clock), the frame offset, real packets on loopback
(garbage, silence, reordering), ``tracker replay`` back into a tracker, and swims whose body
pose comes from a replayed run (twin backend, and the dynamixel backend on a virtual bus,
as in the tank)."""

from __future__ import annotations

import contextlib
import csv
import json
import math
import os
import socket
import subprocess
import sys
import threading
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
import pytest

from controller.app.pose_replay import MAX_WAIT_S, POSE_COLUMNS, read_poses, replay
from controller.cli.main import main
from controller.config.schema import Tracker
from controller.errors import InputError
from controller.interfaces import BodyPose
from controller.quaternions import heading_of, quat_mul, quat_rotate
from controller.records.reader import load_run
from controller.steering.primitives import PRIMITIVES
from controller.tracker import (
    MAX_DATAGRAM,
    FrameMap,
    PacketError,
    UdpTracker,
    parse_packet,
)
from firmware_bridge.sim.transports import PtyServer
from firmware_bridge.sim.virtual_bus import FirstOrderPlant
from firmware_bridge.sim.virtual_robot import virtual_bus
from tests.bus_helpers import REPO, TANKBOT, TANKBOT_POSES, VirtualClock, tankbot

IDENTITY = [1.0, 0.0, 0.0, 0.0]
# the bus swim here tests the tracker, not the scheduler: a host stall on this shared machine
# must not trip the servos' Bus Watchdog (its own tests are in test_hil.py)
ROOMY = ("--set", "bus.watchdog_ms=1000", "--set", "control.degraded_budget=1.0")


def pkt(t: float, p: Any = (0.0, 0.0, 0.0), q: Any = IDENTITY) -> bytes:
    return json.dumps({"t": t, "p": list(p), "q": list(q)}).encode()


def settings(**kw: Any) -> Tracker:
    return Tracker.model_validate({"port": 1, **kw})


def yaw(deg: float) -> list[float]:
    a = math.radians(deg)
    return [math.cos(a / 2), 0.0, 0.0, math.sin(a / 2)]


def free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        port: int = s.getsockname()[1]
    return port


def wait_until(cond: Callable[[], bool], timeout: float = 5.0) -> None:
    t0 = time.monotonic()
    while not cond():
        if time.monotonic() - t0 > timeout:
            raise AssertionError(f"not within {timeout} s")
        time.sleep(0.002)


# -- packets and their judgement, on a virtual clock ------------------------------------------


def test_a_good_packet_is_parsed_and_its_quaternion_normalised() -> None:
    p = parse_packet(pkt(1.5, (1, 2, 3), [1.004, 0, 0, 0]))
    assert p.t == 1.5 and p.p.tolist() == [1.0, 2.0, 3.0] and p.q.tolist() == IDENTITY


GARBAGE = {
    "not JSON": b"hello",
    "not UTF-8": b"\xff\xfe\x00garbage",
    "a list": b"[1, 2, 3]",
    "no t": json.dumps({"p": [0, 0, 0], "q": IDENTITY}).encode(),
    "t a string": json.dumps({"t": "1", "p": [0, 0, 0], "q": IDENTITY}).encode(),
    "t a bool": json.dumps({"t": True, "p": [0, 0, 0], "q": IDENTITY}).encode(),
    "p too short": pkt(1.0, (0, 0)),
    "q too long": pkt(1.0, q=[1, 0, 0, 0, 0]),
    "p a string": json.dumps({"t": 1, "p": "0,0,0", "q": IDENTITY}).encode(),
    "p NaN": b'{"t": 1, "p": [NaN, 0, 0], "q": [1, 0, 0, 0]}',
    "t Infinity": b'{"t": Infinity, "p": [0, 0, 0], "q": [1, 0, 0, 0]}',
    "overflowing": b'{"t": 1e400, "p": [0, 0, 0], "q": [1, 0, 0, 0]}',
    "huge int": b'{"t": 1' + b"0" * 400 + b', "p": [0, 0, 0], "q": [1, 0, 0, 0]}',
    "q not unit": pkt(1.0, q=[0.5, 0, 0, 0]),
    "q zero": pkt(1.0, q=[0, 0, 0, 0]),
    "deep": b"[" * 1000 + b"]" * 1000,
    "oversize": pkt(1.0)[:-1] + b', "pad": "' + b"x" * MAX_DATAGRAM + b'"}',
}


@pytest.mark.parametrize("name", sorted(GARBAGE))
def test_garbage_is_refused(name: str) -> None:
    with pytest.raises(PacketError):
        parse_packet(GARBAGE[name])


def test_garbage_stale_and_reordered_packets_are_counted_and_the_last_good_pose_kept() -> None:
    tr = UdpTracker(settings(max_age_s=0.1), clock=lambda: 0.0)
    assert math.isnan(tr.pose().com[0]) and not tr.fresh()
    tr.feed(pkt(10.0, (1, 2, 3)), now=100.0)
    for data in GARBAGE.values():
        tr.feed(data, now=100.01)
    tr.feed(pkt(9.99, (9, 9, 9)), now=100.02)  # older than the last: out of order
    tr.feed(pkt(10.0, (9, 9, 9)), now=100.02)  # the same t again: out of order
    tr.feed(pkt(10.01, (1, 2, 3.01)), now=100.5)  # 0.49 s late on the tracker's clock: stale
    tr.feed(pkt(10.5, (1.5, 2, 3)), now=100.52)  # this one arrived in time again
    s = tr.stats()
    assert (s["packets"], s["good"], s["malformed"], s["out_of_order"], s["stale"]) == (
        len(GARBAGE) + 5, 2, len(GARBAGE), 2, 1,
    )  # fmt: skip
    assert tr.pose().com.tolist() == [1.5, 2.0, 3.0]
    assert s["max_gap_s"] == pytest.approx(0.52)


def test_fresh_only_while_the_last_good_pose_is_younger_than_max_age() -> None:
    now = [0.0]
    tr = UdpTracker(settings(max_age_s=0.2), clock=lambda: now[0])
    tr.feed(pkt(0.0), now=0.0)
    now[0] = 0.19
    assert tr.fresh()
    now[0] = 0.21
    assert not tr.fresh()
    s = tr.stats()
    assert s["fresh_at_end"] is False and s["last_age_s"] == pytest.approx(0.21)
    assert s["max_gap_s"] == pytest.approx(0.21)  # the silence up to now counts as a gap
    now[0] = 0.3
    tr.feed(pkt(0.3), now=0.3)
    assert tr.fresh()


def test_a_tracker_that_restarts_its_clock_is_followed_after_resync_s() -> None:
    tr = UdpTracker(settings(resync_s=0.495), clock=lambda: 0.0)
    for i in range(100):
        tr.feed(pkt(500.0 + 0.01 * i, (1, 0, 0)), now=0.01 * i)
    for i in range(100):  # restarted at t = 0: out of order until resync_s of it
        tr.feed(pkt(0.01 * i, (2, 0, 0)), now=1.0 + 0.01 * i)
    s = tr.stats()
    assert s["resyncs"] == 1 and s["out_of_order"] == 50 and s["stale"] == 0
    assert tr.pose().com[0] == 2.0


def test_a_replayed_old_packet_never_resyncs() -> None:
    tr = UdpTracker(settings(resync_s=0.1), clock=lambda: 0.0)
    tr.feed(pkt(5.0), now=0.0)
    for i in range(100):  # the same stale packet over and over: not increasing, no resync
        tr.feed(pkt(1.0, (7, 7, 7)), now=0.01 * i)
    assert tr.stats()["resyncs"] == 0 and tr.stats()["out_of_order"] == 100


def test_a_packet_from_the_far_future_is_refused_and_the_good_ones_still_taken() -> None:
    tr = UdpTracker(settings(max_age_s=0.2, max_ahead_s=0.5), clock=lambda: 0.0)
    for i in range(10):
        tr.feed(pkt(50.0 + 0.01 * i, (0.001 * i, 0, 0)), now=10.0 + 0.01 * i)
    tr.feed(pkt(1e9, (0.01, 0, 0)), now=10.1)  # well formed, but 1e9 s ahead of the clock
    tr.feed(pkt(50.7, (0.01, 0, 0)), now=10.105)  # 0.6 s ahead: a clock cannot run that fast
    for i in range(10, 20):
        tr.feed(pkt(50.0 + 0.01 * i, (0.001 * i, 0, 0)), now=10.0 + 0.01 * i + 0.003)
    s = tr.stats()
    assert (s["ahead"], s["out_of_order"], s["stale"], s["good"]) == (2, 0, 0, 20)
    assert s["last_problem"].startswith("ahead")
    assert tr.pose().com == pytest.approx([0.019, 0, 0])


def test_a_jump_faster_than_max_speed_is_refused_and_the_course_held() -> None:
    now = [0.0]
    tr = UdpTracker(settings(max_age_s=0.2, max_speed_mps=2.0, resync_s=1.0),
                    clock=lambda: now[0])  # fmt: skip
    tr.feed(pkt(0.0, (0, 0, 0)), now=0.0)
    tr.feed(pkt(0.1, (0.15, 0, 0)), now=0.1)  # 1.5 m/s: plausible
    tr.feed(pkt(0.2, (5, 0, 0)), now=0.2)  # 48.5 m/s: a marker swapped, or a reflection
    tr.feed(pkt(0.3, (0.35, 0, 0)), now=0.3)  # plausible again from the last good one
    s = tr.stats()
    assert (s["good"], s["jumped"]) == (3, 1) and tr.pose().com[0] == pytest.approx(0.35)
    for i in range(1, 6):  # only jumps (each from a different place): never fresh again
        now[0] = 0.3 + 0.1 * i
        tr.feed(pkt(now[0], (10.0 * i, 0, 0)), now=now[0])
    assert tr.stats()["jumped"] == 6 and tr.pose().com[0] == pytest.approx(0.35)
    assert not tr.fresh() and tr.stats()["resyncs"] == 0


def test_a_consistent_run_of_refused_packets_is_followed_after_resync_s() -> None:
    """The robot lifted out and put back 3 m away while the tracker was blind, and a
    tracker whose clock jumped 100 s forward: followed once resync_s of them agree."""
    tr = UdpTracker(settings(resync_s=0.5, max_speed_mps=1.0), clock=lambda: 0.0)
    tr.feed(pkt(0.0, (0, 0, 0)), now=0.0)
    for i in range(1, 101):
        tr.feed(pkt(0.01 * i, (3 + 0.001 * i, 0, 0)), now=0.01 * i)
    s = tr.stats()
    assert s["resyncs"] == 1 and s["jumped"] == 50 and tr.pose().com[0] == pytest.approx(3.1)
    for i in range(101, 201):
        tr.feed(pkt(100 + 0.01 * i, (3.1 + 0.001 * (i - 100), 0, 0)), now=0.01 * i)
    s = tr.stats()
    assert s["resyncs"] == 2 and s["ahead"] == 50 and tr.pose().com[0] == pytest.approx(3.2)
    assert s["out_of_order"] == 0 and s["stale"] == 0


def test_a_tracker_clock_running_slow_is_followed_not_taken_for_a_growing_delay() -> None:
    """A tracker clock 500 ppm slow (within DRIFT_ALLOWANCE): over 200 s its packets seem to
    arrive 0.1 s later and later, yet none is stale at max_age_s 0.05; a packet that really
    is 0.08 s late still is."""
    tr = UdpTracker(settings(max_age_s=0.05), clock=lambda: 0.0)
    n = 2000
    for i in range(n):  # 10 Hz on the host clock, the tracker's clock 0.9995 s per s
        now = 0.1 * i
        tr.feed(pkt(1000.0 + 0.9995 * now), now=now)
    s = tr.stats()
    assert (s["good"], s["stale"]) == (n, 0)
    now = 0.1 * n
    tr.feed(pkt(1000.0 + 0.9995 * (now - 0.08)), now=now)  # sent 0.08 s before it arrived
    assert tr.stats()["stale"] == 1


# -- frames -----------------------------------------------------------------------------------


def test_frame_offset_rotates_then_translates_and_body_q_turns_the_body_axes() -> None:
    # the tracker's x is the world's y; its origin is at world (1, 0, 0.5)
    tr = UdpTracker(settings(offset_p=[1, 0, 0.5], offset_q=yaw(90)), clock=lambda: 0.0)
    tr.feed(pkt(0.0, (2, 0, 0), IDENTITY), now=0.0)
    pose = tr.pose()
    assert pose.com == pytest.approx([1.0, 2.0, 0.5])
    assert math.degrees(pose.heading) == pytest.approx(90.0)
    # a y-up tracker (+90 deg about x takes its y to world z); the rigid body's axes are the
    # swimmer's turned by -30 deg about z
    c = math.sqrt(0.5)
    fm = FrameMap(np.zeros(3), np.array([c, c, 0, 0]), np.array(yaw(30)))
    p_w, q_w = fm.apply(np.array([0.0, 1.0, 2.0]), np.array([c, -c, 0, 0]))
    assert p_w == pytest.approx([0.0, -2.0, 1.0])
    assert q_w == pytest.approx(yaw(30))
    # tracked body level in the tracker: the swimmer's x axis is 30 deg off the body's x,
    # the tracker's horizontal plane is the world's xz plane
    _, q_w = fm.apply(np.zeros(3), np.array(IDENTITY))
    a = math.radians(30)
    assert quat_rotate(q_w, np.array([1.0, 0, 0])) == pytest.approx([math.cos(a), 0, math.sin(a)])


@pytest.mark.parametrize("mode", ["position", "heading"])
def test_zero_at_start_makes_the_first_good_pose_the_origin(mode: str) -> None:
    tr = UdpTracker(settings(zero_at_start=mode), clock=lambda: 0.0)
    tr.feed(b"garbage first", now=0.0)
    tr.feed(pkt(0.0, (3, 4, 1), yaw(40)), now=0.0)
    first = tr.pose()
    assert first.com == pytest.approx([0, 0, 0], abs=1e-12)
    assert math.degrees(first.heading) == pytest.approx(40.0 if mode == "position" else 0.0)
    # 1 m along the body's own x axis (heading 40 deg in the tracker frame)
    a = math.radians(40)
    tr.feed(pkt(0.5, (3 + math.cos(a), 4 + math.sin(a), 1), yaw(40)), now=0.5)
    moved = tr.pose().com
    expect = [math.cos(a), math.sin(a), 0] if mode == "position" else [1, 0, 0]
    assert moved == pytest.approx(expect, abs=1e-12)


def test_heading_is_the_body_x_axis_in_world_xy_as_in_the_twin() -> None:
    rng = np.random.default_rng(1)
    for _ in range(20):
        q = rng.normal(size=4)
        q /= np.linalg.norm(q)
        R = np.zeros(9)
        mujoco.mju_quat2Mat(R, q)
        assert heading_of(q) == pytest.approx(math.atan2(R[3], R[0]))
    assert quat_mul(np.array(yaw(30)), np.array(yaw(60))) == pytest.approx(yaw(90))


def test_config_section_is_validated_naming_the_key(tmp_path: Path) -> None:
    for override, key in [
        ("tracker.port=0", "tracker.port"),
        ("tracker.max_age_s=-1", "tracker.max_age_s"),
        ("tracker.offset_q=[1, 1, 0, 0]", "tracker.offset_q"),
        ("tracker.zero_at_start=always", "tracker.zero_at_start"),
        ("tracker.colour=red", "tracker.colour"),
    ]:
        with pytest.raises(InputError) as exc:
            tankbot("tracker.port=5005", override)
        assert exc.value.key == key, override
    assert tankbot().tracker is None
    assert tankbot("tracker.port=5005").tracker == Tracker(port=5005)


# -- real packets on loopback -----------------------------------------------------------------


@contextlib.contextmanager
def listening(
    clock: VirtualClock | None = None, **kw: Any
) -> Iterator[tuple[UdpTracker, Callable[[bytes], None]]]:
    """A tracker on loopback; its receive clock is ``clock`` if given (moved by the test
    alone, so a packet's age is what the test made it, however late a loaded machine
    delivers it), else the real one."""
    now = clock.now if clock is not None else time.monotonic
    with (
        UdpTracker(settings(host="127.0.0.1", **kw), clock=now, port=0) as tr,
        socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as tx,
    ):

        def send(data: bytes) -> None:
            tx.sendto(data, ("127.0.0.1", tr.port))

        yield tr, send


def test_loopback_good_garbage_reordered_stale_and_silence() -> None:
    clock = VirtualClock(0.0)
    with listening(clock, max_age_s=0.1) as (tr, send):
        send(pkt(1000.0, (1, 2, 3), yaw(45)))
        wait_until(lambda: tr.stats()["good"] == 1)
        assert tr.fresh() and tr.pose().com.tolist() == [1.0, 2.0, 3.0]
        assert math.degrees(tr.pose().heading) == pytest.approx(45.0)
        for data in GARBAGE.values():
            send(data)
        send(b"x" * 60000)  # a datagram far beyond the receive buffer
        wait_until(lambda: tr.stats()["malformed"] == len(GARBAGE) + 1)
        send(pkt(999.0, (9, 9, 9)))
        wait_until(lambda: tr.stats()["out_of_order"] == 1)
        clock.sleep(0.3)  # silence: the pose gets old, and a packet sent now is 0.3 s late
        assert not tr.fresh()
        send(pkt(1000.001, (1, 2, 3.004)))  # (within marker noise of the last good point)
        wait_until(lambda: tr.stats()["stale"] == 1)
        assert tr.pose().com.tolist() == [1.0, 2.0, 3.0] and not tr.fresh()
        s = tr.stats()
        assert s["good"] == 1 and s["packets"] == len(GARBAGE) + 4
        assert s["fresh_at_end"] is False and s["max_gap_s"] >= 0.3


def test_loopback_a_far_future_packet_and_a_jump_do_not_take_over() -> None:
    clock = VirtualClock(0.0)
    with listening(clock, max_age_s=0.5) as (tr, send):
        t0 = 1000.0

        def at(x: float) -> bytes:
            """A packet 10 ms after the last, stamped on the tracker's clock."""
            clock.sleep(0.01)
            return pkt(t0 + clock.now(), (x, 0, 0))

        def good(x: float) -> None:
            send(at(x))

        good(0.0)
        wait_until(lambda: tr.stats()["good"] == 1)
        send(pkt(1e9, (0.0, 0, 0)))  # a tracker bug: t = 1e9
        wait_until(lambda: tr.stats()["ahead"] == 1)
        send(at(50.0))  # a reflection 50 m away
        wait_until(lambda: tr.stats()["jumped"] == 1)
        for _ in range(3):
            good(0.001)
        wait_until(lambda: tr.stats()["good"] == 4)
        s = tr.stats()
        assert s["out_of_order"] == 0 and s["resyncs"] == 0 and tr.fresh()
        assert tr.pose().com.tolist() == [0.001, 0.0, 0.0]


def test_a_port_in_use_is_bad_input_and_close_frees_it() -> None:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as other:
        other.bind(("127.0.0.1", 0))
        port = other.getsockname()[1]
        with pytest.raises(InputError) as exc:
            UdpTracker(settings(port=port), source="robot.yaml").open()
        assert exc.value.key == "tracker.port" and "in use" in exc.value.problem
    tr = UdpTracker(settings(port=port))
    tr.open()
    tr.close()
    tr.close()  # twice is fine
    UdpTracker(settings(port=port)).close()  # never opened: fine too
    with UdpTracker(settings(port=port)):
        pass  # the port was released


# -- tracker replay ---------------------------------------------------------------------------


def write_run(run_dir: Path, seconds: float, rate: float = 100.0, vy: float = 0.2) -> np.ndarray:
    """A telemetry.csv whose body slides sideways at ``vy`` (m/s), yawing 10 deg/s."""
    run_dir.mkdir(parents=True)
    t = np.arange(int(seconds * rate)) / rate
    rows = np.zeros((len(t), len(POSE_COLUMNS)))
    rows[:, 0] = t
    rows[:, 2] = vy * t
    rows[:, 3] = -0.05
    half = np.radians(10.0 * t) / 2
    rows[:, 4], rows[:, 7] = np.cos(half), np.sin(half)
    with (run_dir / "telemetry.csv").open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["t", "state", "com_x", "com_y", "com_z", "heading", "qw", "qx", "qy", "qz"])
        for r in rows:
            w.writerow([r[0], 0, r[1], r[2], r[3], 0.0, *r[4:]])
    return rows


def test_replay_sends_each_row_at_its_time_and_a_tracker_receives_them(tmp_path: Path) -> None:
    rows = write_run(tmp_path / "run", seconds=0.5)
    poses = read_poses(tmp_path / "run")
    assert poses == pytest.approx(rows)
    with (
        socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as rx,
        socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as tx,
    ):
        rx.bind(("127.0.0.1", 0))
        rx.settimeout(5.0)
        sent, errors = replay(poses, tx, rx.getsockname(), speed=10.0)
        got = [json.loads(rx.recv(MAX_DATAGRAM)) for _ in range(sent)]
    assert (sent, errors) == (len(rows), 0)
    assert np.array([g["p"] for g in got]) == pytest.approx(rows[:, 1:4])
    assert np.array([g["q"] for g in got]) == pytest.approx(rows[:, 4:8])
    assert np.array([g["t"] for g in got]) == pytest.approx(rows[:, 0] / 10.0)  # --speed 10
    # a receive clock that stands still: each packet arrives on time, however late a loaded
    # machine hands it over (what is checked is what the replay sent, not its timing)
    with listening(VirtualClock(0.0)) as (tr, _):
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as tx:
            replay(poses, tx, ("127.0.0.1", tr.port), speed=10.0)
        wait_until(lambda: tr.stats()["packets"] == len(rows))
        s = tr.stats()
        assert s["good"] == len(rows) and s["out_of_order"] == 0 and s["malformed"] == 0
        assert tr.pose().com == pytest.approx(rows[-1, 1:4])
        assert tr.pose().quat == pytest.approx(rows[-1, 4:8])


def test_looped_replay_keeps_its_time_increasing(tmp_path: Path) -> None:
    poses = write_run(tmp_path / "run", seconds=0.05)  # 5 rows, 10 ms apart
    clock = [0.0]
    sent_t: list[float] = []

    class Sock:
        def sendto(self, data: bytes, address: Any) -> None:
            sent_t.append(json.loads(data)["t"])

    def sleep(dt: float) -> None:
        clock[0] += dt

    replay(poses, Sock(), ("x", 1), speed=1.0, laps=3, clock=lambda: clock[0], sleep=sleep)  # type: ignore[arg-type]
    assert sent_t == pytest.approx([0.01 * i for i in range(15)])
    assert clock[0] == pytest.approx(0.14)


def test_a_time_jump_in_the_run_waits_at_most_a_second(tmp_path: Path) -> None:
    """A run whose clock jumps 0 -> 1e9 s: the replay waits MAX_WAIT_S there (on a virtual
    clock), sends the jump in t as the run has it, and keeps the rows after it 10 ms apart."""
    poses = write_run(tmp_path / "run", seconds=0.05)  # 5 rows, 10 ms apart
    poses[2:, 0] += 1e9
    clock = [0.0]
    sent: list[tuple[float, float]] = []  # (wall time sent, t carried)

    class Sock:
        def sendto(self, data: bytes, address: Any) -> None:
            sent.append((clock[0], json.loads(data)["t"]))

    def sleep(dt: float) -> None:
        assert dt <= MAX_WAIT_S
        clock[0] += dt

    replay(poses, Sock(), ("x", 1), clock=lambda: clock[0], sleep=sleep)  # type: ignore[arg-type]
    wall = [w for w, _ in sent]
    assert wall == pytest.approx([0.0, 0.01, 0.01 + MAX_WAIT_S, 0.02 + MAX_WAIT_S,
                                  0.03 + MAX_WAIT_S])  # fmt: skip
    assert [t for _, t in sent] == pytest.approx(list(poses[:, 0]))


def test_replay_of_a_fifo_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    fifo = tmp_path / "telemetry.csv"
    os.mkfifo(fifo)
    line = bad_replay(capsys, str(fifo), "--port", "5005")
    assert line == f"dynswim: {fifo}: -: not a regular file (a FIFO, device or directory?)"
    run = tmp_path / "run"
    run.mkdir()
    os.mkfifo(run / "telemetry.f64")  # a killed run's rows, recovered first: a FIFO too
    assert "not a regular file" in bad_replay(capsys, str(run), "--port", "5005")


def bad_replay(capsys: pytest.CaptureFixture[str], *argv: str) -> str:
    assert main(["tracker", "replay", *argv]) == 2
    out, err = capsys.readouterr()
    lines = err.strip().splitlines()
    assert out == "" and len(lines) == 1 and "Traceback" not in err, err
    return lines[0]


def test_replay_bad_input_is_one_line_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert "not found" in bad_replay(capsys, str(tmp_path / "nope"), "--port", "5005")
    # the port and the speed are checked before the run is read
    assert "--port" in bad_replay(capsys, str(tmp_path / "nope"), "--port", "0")
    assert "--speed" in bad_replay(capsys, str(tmp_path / "nope"), "--port", "1", "--speed", "-1")
    assert "no telemetry.csv" in bad_replay(capsys, str(tmp_path), "--port", "5005")
    (tmp_path / "r").mkdir()
    (tmp_path / "r" / "telemetry.csv").write_text("t,com_x,com_y,com_z,qw,qx,qy\n0,0,0,0,1,0,0\n")
    assert "qz: missing column" in bad_replay(capsys, str(tmp_path / "r"), "--port", "5005")
    write_run(tmp_path / "ok", seconds=0.1)
    line = bad_replay(capsys, str(tmp_path / "ok"), "--port", "0")
    assert "--port" in line
    assert "--speed" in bad_replay(capsys, str(tmp_path / "ok"), "--port", "5005", "--speed", "0")


# -- swims with the tracker in the loop -------------------------------------------------------


@contextlib.contextmanager
def replaying(run_dir: Path, port: int) -> Iterator[None]:
    """``dynswim tracker replay RUN_DIR --port PORT --loop`` in its own process."""
    proc = subprocess.Popen(
        [sys.executable, "-m", "controller.cli.main", "tracker", "replay", str(run_dir),
         "--port", str(port), "--loop"],
        cwd=REPO, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )  # fmt: skip
    try:
        assert proc.stdout is not None
        assert proc.stdout.readline().startswith("replaying"), proc.stderr
        yield
    finally:
        proc.terminate()
        proc.wait(timeout=5)


def tank_swim(out: Path, *args: str) -> tuple[int, dict[str, Any]]:
    argv = ["swim", "--robot", str(TANKBOT), "--poses", str(TANKBOT_POSES), "--seconds", "1",
            "--set", "bus.lead_in_s=0", "--out", str(out), "--json", *args]  # fmt: skip
    code = main(argv)
    return code, json.loads((out / "summary.json").read_text())


def record_poses(monkeypatch: pytest.MonkeyPatch) -> list[BodyPose]:
    """Every pose the swim reads from its tracker, in order (the first is the stroke's
    start, the last its end: the summary's distances are between them)."""
    read: list[BodyPose] = []
    pose = UdpTracker.pose

    def recorded(self: UdpTracker) -> BodyPose:
        p = pose(self)
        read.append(p)
        return p

    monkeypatch.setattr(UdpTracker, "pose", recorded)
    return read


def check_tracked(s: dict[str, Any], vy: float, read: list[BodyPose]) -> None:
    """The summary's distances are the replayed run's (sideways at ``vy``, turning 10 deg/s)
    between the poses the swim read at its start and at its end (``read``), not the twin's
    (which swims forward) nor the replay's whole path. (This was a bound on the wall time,
    ``lateral_m < vy (wall_time_s + 1)``, which a loaded machine broke: the first pose a
    starved receiver hands over can be older than that.)"""
    assert s["status"] == "ok" and s["pose_source"] == "tracker"
    trk = s["tracker"]
    assert trk["good"] > 10 and trk["malformed"] == trk["out_of_order"] == 0
    assert trk["fresh_at_end"] is True
    assert s["forward_m"] == 0.0 and s["vertical_m"] == 0.0
    start, end = read[0].com, read[-1].com
    assert np.all(np.isfinite(start)) and np.all(np.isfinite(end))
    assert s["lateral_m"] == pytest.approx(end[1] - start[1], abs=2e-6)
    assert s["lateral_m"] > 0.0  # the replay moved on while the swim ran
    rows = s["lateral_m"] / (vy * 0.01)  # the replay's rows are 10 ms apart
    assert rows == pytest.approx(round(rows), abs=1e-3)
    expect = 10.0 * s["lateral_m"] / vy
    assert s["heading_change_deg"] == pytest.approx(expect, rel=1e-3, abs=1e-3)


def test_twin_swim_with_a_replayed_run_as_its_pose_source(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """On the twin (faster than real time) the tracked distances are the replay's between
    the stroke's start and end; the twin's own truth would have swum forward."""
    write_run(tmp_path / "played", seconds=30.0)
    port = free_port()
    read = record_poses(monkeypatch)
    with replaying(tmp_path / "played", port):
        code, s = tank_swim(
            tmp_path / "twin", "--seconds", "8", "--pose-source", "tracker",
            "--set", f"tracker.port={port}", "--set", "tracker.max_age_s=2",
        )  # fmt: skip
    assert code == 0, s
    check_tracked(s, 0.2, read)
    assert s["sim_time_s"] == pytest.approx(8.0, abs=0.02)
    with UdpTracker(settings(port=port)):
        pass  # the swim closed its socket


def test_dynamixel_swim_with_a_tracker_reports_distances(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The tank robot: a tracker section makes the tracker its pose source by default."""
    write_run(tmp_path / "played", seconds=30.0)
    port = free_port()
    read = record_poses(monkeypatch)
    with (
        PtyServer(virtual_bus(tankbot()), FirstOrderPlant()) as server,
        replaying(tmp_path / "played", port),
    ):
        code, s = tank_swim(
            tmp_path / "dxl", "--backend", "dynamixel", "--port", server.device,
            "--set", f"tracker.port={port}", "--set", "tracker.max_age_s=2", *ROOMY,
        )  # fmt: skip
    assert code == 0, s
    check_tracked(s, 0.2, read)
    assert s["bus"]["failed_cycles"] == 0


def test_pose_source_choices_and_their_bad_input(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code, s = tank_swim(tmp_path / "none", "--pose-source", "none")
    assert code == 0 and s["pose_source"] == "none" and s["forward_m"] is None
    assert s["tracker"] is None  # no tracker: null, as on every backend without one
    code, s = tank_swim(tmp_path / "twin")
    assert code == 0 and s["pose_source"] == "twin" and s["forward_m"] > 0.05

    def bad(*args: str) -> str:
        with pytest.raises(SystemExit) as exc, pytest.MonkeyPatch.context() as mp:
            mp.chdir(tmp_path)
            argv = ["swim", "--robot", str(TANKBOT), "--poses", str(TANKBOT_POSES),
                    "--out", str(tmp_path / "bad"), *args]  # fmt: skip
            raise SystemExit(main(argv))
        assert exc.value.code == 2
        lines = capsys.readouterr().err.strip().splitlines()
        assert len(lines) == 1 and not (tmp_path / "bad").exists()
        return lines[0]

    assert "needs a tracker section" in bad("--pose-source", "tracker")
    assert "has no twin" in bad("--backend", "dynamixel", "--pose-source", "twin")
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as other:
        other.bind(("127.0.0.1", 0))
        busy = other.getsockname()[1]
        line = bad("--pose-source", "tracker", "--set", f"tracker.port={busy}")
        assert f"tracker.port: cannot listen on 127.0.0.1:{busy}: in use" in line
    # bound first, then the bad serial port: the tracker socket is closed again
    port = free_port()
    line = bad("--backend", "dynamixel", "--port", "/dev/ttyNOPE9", "--set", f"tracker.port={port}")
    assert "/dev/ttyNOPE9" in line
    with UdpTracker(settings(port=port)):
        pass


def test_tracker_thread_stops_on_close() -> None:
    def receivers() -> int:
        return sum(t.name == "udp-tracker" for t in threading.enumerate())

    before = receivers()
    with listening():
        assert receivers() == before + 1
    assert receivers() == before


def test_steering_holds_course_while_the_tracker_is_silent(tmp_path: Path) -> None:
    """A course steered by a tracker that never sends: every tick holds course (k = 0), so
    the run is the straight stroke, and nothing crashes or steers on a NaN pose."""
    port = free_port()
    code, s = tank_swim(
        tmp_path / "silent", "--seconds", "3", "--pose-source", "tracker",
        "--set", f"tracker.port={port}", "--target", "0,3,0",
    )  # fmt: skip
    assert code == 1 and s["status"] == "degraded", s  # it ended ok, steering on nothing
    assert s["reason"] == (
        "the tracker never gave a good pose; steering held for want of a fresh pose on "
        f"{s['ticks'] + 1} of {s['ticks'] + 1} ticks (100.0%, budget 5%)"
    )
    assert s["tracker"]["good"] == 0 and s["waypoints_reached"] == 0
    assert s["steering_held_ticks"] == s["ticks"] + 1  # and the ask before the first tick
    run = load_run(tmp_path / "silent")
    assert not any(np.any(run[f"k_{p}"]) for p in PRIMITIVES)


@pytest.mark.parametrize("fresh", [False, True])
def test_steering_holds_course_on_a_pose_the_tracker_says_is_old(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, fresh: bool
) -> None:
    """A tracker whose last pose is finite but older than max_age_s (it went quiet): the
    swim asks the source whether it is fresh and holds its course (k = 0) on every tick;
    the same pose fresh is steered on (the target is to the left: yaw+)."""
    level = BodyPose(com=np.zeros(3), heading=0.0, quat=np.array([1.0, 0.0, 0.0, 0.0]))
    monkeypatch.setattr(UdpTracker, "pose", lambda self: level)
    monkeypatch.setattr(UdpTracker, "fresh", lambda self: fresh)
    code, s = tank_swim(
        tmp_path / "old", "--seconds", "1.5", "--pose-source", "tracker",
        "--set", f"tracker.port={free_port()}", "--target", "0,3,0",
    )  # fmt: skip
    assert code == 1 and s["status"] == "degraded", s  # no packet came: the pose is a stand-in
    run = load_run(tmp_path / "old")
    if fresh:
        assert s["reason"] == "the tracker never gave a good pose"
        assert s["steering_held_ticks"] == 0 and np.max(run["k_yaw+"]) > 0.5
    else:
        assert "steering held for want of a fresh pose" in s["reason"]
        assert s["steering_held_ticks"] >= s["ticks"]
        assert not any(np.any(run[f"k_{p}"]) for p in PRIMITIVES)


# -- a flood of packets: past the packet budget they are dropped unread ------------------------


def test_packets_past_the_rate_budget_are_counted_as_flood_not_parsed() -> None:
    tr = UdpTracker(settings(max_packet_rate_hz=1000.0))
    taken = [tr.admit(i / 5000) for i in range(5000)]  # 5000 packets in 1 s
    # the bucket's 0.1 s of room, then 1000 a second
    assert 1000 <= sum(taken) <= 1101 and tr.stats()["flood"] == 5000 - sum(taken)
    assert tr.stats()["last_problem"].startswith("flood: more than 1000 packets/s")
    assert taken[:100] == [True] * 100 and not all(taken[100:200])


@pytest.mark.parametrize(("rate_hz", "stream_hz"), [(1000.0, 1000.0), (1000.0, 900.0),
                                                    (25.0, 25.0), (0.5, 0.5)])  # fmt: skip
def test_a_tracker_streaming_within_the_budget_loses_nothing(
    rate_hz: float, stream_hz: float
) -> None:
    tr = UdpTracker(settings(max_packet_rate_hz=rate_hz))
    assert all(tr.admit(i / stream_hz) for i in range(int(20 * stream_hz)))  # 20 s
    assert tr.stats()["flood"] == 0


@pytest.mark.parametrize("rate_hz", [0.5, 5.0, 15.0, 25.0])
def test_a_low_budget_takes_its_own_rate_from_a_flood(rate_hz: float) -> None:
    tr = UdpTracker(settings(max_packet_rate_hz=rate_hz))
    taken = sum(tr.admit(i / 1000) for i in range(20_000))  # 1000 packets/s for 20 s
    assert rate_hz * 20 <= taken <= rate_hz * 20 + max(1.0, rate_hz * 0.1) + 1


def test_loopback_a_flood_is_received_and_dropped_unread_past_the_budget() -> None:
    """The receive clock stands still: one window, so 10 packets parsed of the 100 sent (few
    enough for the socket buffer to hold them all)."""
    with contextlib.ExitStack() as stack:
        tr = UdpTracker(settings(host="127.0.0.1", max_packet_rate_hz=100.0),
                        clock=lambda: 50.0, port=0)  # fmt: skip
        stack.enter_context(tr)
        tx = stack.enter_context(socket.socket(socket.AF_INET, socket.SOCK_DGRAM))
        for i in range(100):
            tx.sendto(pkt(1000.0 + i / 1000), ("127.0.0.1", tr.port))
        wait_until(lambda: tr.stats()["packets"] + tr.stats()["flood"] == 100)
        s = tr.stats()
        assert (s["packets"], s["flood"]) == (10, 90)


def test_a_replay_whose_times_overflow_is_refused(tmp_path: Path) -> None:
    """Times -1e308 .. 1.7e308: the span is inf, and the replay sent 25,852 packets in 2 s,
    all with t NaN (not JSON). Refused naming ``t``."""
    run = tmp_path / "inf"
    run.mkdir()
    rows = ["t,com_x,com_y,com_z,qw,qx,qy,qz"]
    rows += [f"{t},0,0,0,1,0,0,0" for t in ("-1e308", "1e308", "1.7e308")]
    (run / "telemetry.csv").write_text("\n".join(rows) + "\n")
    with pytest.raises(InputError) as err:
        read_poses(run)
    assert err.value.key == "t" and "span more than a float holds" in err.value.problem
