"""The controller as a separate process on a pty bus served here: a missing servo fails before
torque, a busy port is refused (what signals and kills leave: ``test_kill_matrix.py``);
the ``mock`` backend end to end (in process on a virtual clock, so each run is the same run);
teach mode."""

from __future__ import annotations

import csv
import itertools
import json
import os
import re
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import pytest
import yaml

from controller.cli.main import main
from controller.stroke.pose_graph import load_pose_graph
from firmware_bridge.bridge import DynamixelHardware
from firmware_bridge.sim.protocol import Inst
from firmware_bridge.sim.transports import PtyServer
from firmware_bridge.sim.virtual_bus import FirstOrderPlant, VirtualBus
from firmware_bridge.sim.virtual_robot import virtual_bus
from tests.bus_helpers import (
    IDEAL_SHAFTS,
    REPO,
    SLACK,
    TANKBOT,
    TANKBOT_POSES,
    VirtualClock,
    sv,
    tankbot,
    torque_states,
    use_virtual_time_mock,
)
from tests.helpers import dynswim_log


@contextmanager
def served(bus: VirtualBus) -> Iterator[PtyServer]:
    with PtyServer(bus, FirstOrderPlant()) as server:
        yield server


def dynamixel_argv(device: str, *extra: str) -> list[str]:
    """``dynswim swim`` on the tank robot through the bridge on ``device``."""
    return ["swim", "--backend", "dynamixel", "--robot", str(TANKBOT), "--poses",
            str(TANKBOT_POSES), "--port", device, *extra]  # fmt: skip


def controller(device: str, out: Path, seconds: float = 30.0) -> subprocess.Popen[str]:
    """The controller in its own process (so it can be killed), with :data:`SLACK`, on the
    ideal shafts of :func:`served` (:data:`IDEAL_SHAFTS`)."""
    argv = dynamixel_argv(device, "--seconds", str(seconds), "--out", str(out), "--json", *SLACK,
                          *IDEAL_SHAFTS)  # fmt: skip
    return subprocess.Popen(
        [sys.executable, "-m", "controller.cli.main", *argv],
        cwd=REPO,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


def wait_until(cond, timeout: float, step: float = 0.002) -> float:
    """Seconds until ``cond()`` held; fails after ``timeout``."""
    t0 = time.monotonic()
    while not cond():
        if time.monotonic() - t0 > timeout:
            raise AssertionError(f"not within {timeout} s")
        time.sleep(step)
    return time.monotonic() - t0


@contextmanager
def reaped(proc: subprocess.Popen[str]) -> Iterator[subprocess.Popen[str]]:
    """``proc``, killed and waited for on the way out if it still runs (a failed assertion
    or a timeout must not leave a controller swimming on after the test)."""
    try:
        yield proc
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.communicate()


def test_missing_servo_fails_the_run_before_any_torque(tmp_path: Path) -> None:
    bus = virtual_bus(tankbot())
    del bus.servos[9]
    with served(bus) as server, reaped(controller(server.device, tmp_path / "run", 2)) as proc:
        out, err = proc.communicate(timeout=30)
    assert proc.returncode == 1, err
    summary = json.loads(out)
    assert summary["status"] == "failed"
    assert "id 9 (knee_l) does not answer" in summary["reason"]
    assert all(s.torque_enables == 0 for s in bus.servos.values())


def test_bad_port_is_bad_input(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code = main(dynamixel_argv("/dev/ttyNOPE9", "--out", str(tmp_path / "r")))
    assert code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "/dev/ttyNOPE9" in err[0] and "no such device" in err[0]
    assert not (tmp_path / "r").exists()


def mock_swim(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, *args: str, clock: VirtualClock | None = None
) -> tuple[int, dict[str, Any]]:
    """``swim --backend mock`` in process on a virtual clock (the same run every time; the
    pty path is covered by the tests above, which run the controller as its own process).
    ``clock``: the one :func:`use_virtual_time_mock` already set up, if a test did."""
    if clock is None:
        use_virtual_time_mock(monkeypatch)
    out = tmp_path / "run"
    code = main(
        [
            "swim",
            "--backend",
            "mock",
            "--robot",
            str(TANKBOT),
            "--poses",
            str(TANKBOT_POSES),
            "--out",
            str(out),
            "--json",
            *args,
        ]
    )
    return code, json.loads((out / "summary.json").read_text())


@pytest.mark.parametrize("mode", ["host_pd", "servo_pd"])
def test_mock_backend_swims_like_the_twin(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, mode: str
) -> None:
    code, s = mock_swim(
        tmp_path, monkeypatch, "--seconds", "3", "--set", f"bus.control_mode={mode}"
    )
    assert code == 0 and s["status"] == "ok"
    bus = s["bus"]
    assert isinstance(bus, dict)
    assert bus["cycles"] >= s["ticks"] and bus["failed_cycles"] == 0
    code, t = 0, None
    twin = tmp_path / "twin"
    assert (
        main(
            [
                "swim",
                "--robot",
                str(TANKBOT),
                "--poses",
                str(TANKBOT_POSES),
                "--seconds",
                "3",
                "--set",
                f"bus.control_mode={mode}",
                "--out",
                str(twin),
                "--json",
            ]
        )
        == 0
    )
    t = json.loads((twin / "summary.json").read_text())
    assert s["forward_m"] > 0.05
    # same physics behind the bus (goals held for a 10 ms tick, read back in whole ticks):
    # the mock's forward distance is within 25 %
    assert abs(s["forward_m"] - t["forward_m"]) < 0.25 * t["forward_m"]


def test_mock_backend_stops_on_an_overheating_servo(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    code, s = mock_swim(tmp_path, monkeypatch, "--seconds", "4", "--fault", "overheat:4@2.0")
    assert code == 1 and s["status"] == "failed"
    assert "id 4 (shoulder_r_sweep): overheating" in str(s["reason"])
    assert s["bus"]["cycles"] > 50  # it ran before the fault


def test_faults_begin_at_arming_and_at_count_from_the_stroke(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """By default the faults spare start-up and ``@S`` counts from the stroke's start (after
    the lead-in): an overheat at 0.3 s hits once the stroke runs, not during start-up or
    the 0.5 s lead-in (it did: bus time counted from before start-up)."""
    code, s = mock_swim(tmp_path, monkeypatch, "--seconds", "3", "--set", "bus.lead_in_s=0.5",
                        "--fault", "overheat:4@0.3")  # fmt: skip
    assert code == 1 and "id 4 (shoulder_r_sweep): overheating" in s["reason"]
    assert "start-up" not in s["reason"]
    assert s["ticks"] > 0  # the stroke had begun
    rows = list(csv.DictReader((tmp_path / "run" / "telemetry.csv").open()))
    assert len([r for r in rows if r["state"] == "-1"]) >= 45  # the whole lead-in ran


@pytest.mark.parametrize("faults_from", ["arm", "start"])
def test_lost_replies_from_arming_or_from_start_up_ride_through(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, faults_from: str
) -> None:
    code, s = mock_swim(tmp_path, monkeypatch, "--seconds", "1", "--set", "bus.lead_in_s=0",
                        "--drop", "0.05", "--seed", "2", "--faults-from", faults_from)  # fmt: skip
    assert code == 0 and s["status"] == "ok", s["reason"]
    assert s["bus"]["errors"] > 0  # the loop saw the loss


def test_teach_mode_records_hand_posed_states(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    config = tankbot()
    bus = virtual_bus(config)
    poses = {"spread": 30.0, "tucked": -5.0}
    answers = iter(["spread", "tucked", ""])

    def pose_and_answer() -> str:
        name = next(answers)
        if name:
            with bus.lock:
                for h in config.robot.hinges:
                    ticks = 2048 + sv(h).direction * round(poses[name] / 360 * 4096)
                    bus.servo(sv(h).id).set("Present Position", ticks)
                    bus.servo(sv(h).id).set("Goal Position", ticks)
        return name + "\n"

    monkeypatch.setattr("sys.stdin", type("In", (), {"readline": staticmethod(pose_and_answer)}))
    out = tmp_path / "taught.yaml"
    with served(bus) as server:
        bus.servo(1).set("Torque Enable", 1)  # left on by a previous run
        assert (
            main(
                [
                    "poses",
                    "record",
                    "--robot",
                    str(TANKBOT),
                    "--port",
                    server.device,
                    "--out",
                    str(out),
                ]
            )
            == 0
        )
    assert not any(torque_states(bus))
    data = yaml.safe_load(out.read_text())
    assert list(data["states"]) == ["spread", "tucked"]
    graph = load_pose_graph(out, config.robot)
    assert graph.matrix[0] == pytest.approx(30 * 3.14159265 / 180, abs=2e-3)
    assert graph.matrix[1] == pytest.approx(-5 * 3.14159265 / 180, abs=2e-3)


def test_a_servo_lost_mid_teach_is_one_line_and_nothing_written(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """A servo that stops answering while poses are taught ends ``poses record`` with exit 1
    and one line naming it (it was a traceback), torque still off, no pose file."""
    bus = virtual_bus(tankbot())
    answers = iter(["spread", "tucked"])

    def answer_then_unplug() -> str:
        name = next(answers)
        if name == "tucked":
            bus.inject("vanish", 7)
        return name + "\n"

    monkeypatch.setattr("sys.stdin", type("In", (), {"readline": staticmethod(answer_then_unplug)}))
    out = tmp_path / "taught.yaml"
    with served(bus) as server:
        code = main(["poses", "record", "--robot", str(TANKBOT), "--port", server.device,
                     "--out", str(out)])  # fmt: skip
    err = [line for line in capsys.readouterr().err.splitlines() if "dynswim: " in line]
    assert code == 1 and len(err) == 1, err
    assert "id 7 (hip_l_sweep): reading Present Position failed" in err[0]
    assert not out.exists()
    assert not any(torque_states(bus))


def test_bus_runs_lead_in_from_the_standing_pose(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    nice = os.getpriority(os.PRIO_PROCESS, 0)
    code, s = mock_swim(tmp_path, monkeypatch, "--seconds", "1", "--set", "bus.lead_in_s=0.5")
    assert code == 0
    assert os.getpriority(os.PRIO_PROCESS, 0) == nice  # a bus run's priority is put back
    rows = list(csv.DictReader((tmp_path / "run" / "telemetry.csv").open()))
    lead = [r for r in rows if r["state"] == "-1"]
    assert len(lead) == 50  # 0.5 s at 100 Hz
    assert int(rows[len(lead)]["state"]) >= 0
    assert s["ticks"] == len(rows) - len(lead)


def test_bus_scan_finds_the_servos_only_at_their_baud_rate(
    capsys: pytest.CaptureFixture[str],
) -> None:
    with served(virtual_bus(tankbot())) as server:
        code = main(["bus", "scan", "--port", server.device, "--baud", "57600",
                     "--baud", "4000000", "--json"])  # fmt: skip
    rows = json.loads(capsys.readouterr().out)
    assert code == 0
    assert {r["baudrate"] for r in rows} == {4_000_000}
    assert sorted(r["id"] for r in rows) == list(range(1, 13))
    assert {r["model"] for r in rows} == {"XW540-T260", "XW430-T200"}


def test_bus_check_names_the_servo_that_is_wrong(capsys: pytest.CaptureFixture[str]) -> None:
    bus = virtual_bus(tankbot())
    bus.inject("overheat", 6)
    with served(bus) as server:
        code = main(["bus", "check", "--robot", str(TANKBOT), "--port", server.device, "--json"])
    report = json.loads(capsys.readouterr().out)
    assert code == 1 and not report["ok"]
    bad = [s for s in report["servos"] if s["problems"]]
    assert [s["id"] for s in bad] == [6]
    assert "overheating" in bad[0]["hardware_error"]
    assert all(s["voltage_v"] == 12.0 for s in report["servos"])


def test_latency_timer_warning_gives_the_fix(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    from firmware_bridge import port as bridge

    sysfs = tmp_path / "sys"
    (sysfs / "ttyUSB7").mkdir(parents=True)
    (sysfs / "ttyUSB7" / "latency_timer").write_text("16\n")
    monkeypatch.setattr(bridge, "USB_SERIAL_SYSFS", sysfs)
    device = tmp_path / "ttyUSB7"
    device.write_text("")
    assert bridge.latency_timer_ms(str(device)) == 16.0
    advice = bridge.latency_advice(str(device), 16.0)
    assert "16 ms, not 1 ms" in advice and "echo 1 | sudo tee" in advice
    assert str(sysfs / "ttyUSB7" / "latency_timer") in advice
    (sysfs / "ttyUSB7" / "latency_timer").write_text("1\n")
    assert bridge.latency_timer_ms(str(device)) == 1.0
    assert bridge.latency_timer_ms("/dev/pts/0") is None


def test_bus_telemetry_has_measured_effort_and_bus_timing(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    code, _ = mock_swim(tmp_path, monkeypatch, "--seconds", "1", "--set", "bus.lead_in_s=0")
    assert code == 0
    rows = list(csv.DictReader((tmp_path / "run" / "telemetry.csv").open()))
    assert {"eff_shoulder_l_sweep", "bus_cycle_ms", "bus_failed"} <= set(rows[0])
    assert all(float(r["bus_failed"]) == 0 for r in rows)
    cycle = [float(r["bus_cycle_ms"]) for r in rows[1:]]
    assert min(cycle) > 0 and max(cycle) < 50
    # host PD through current units: the effort read on a tick is one of the last two ticks'
    # commands (the previous one, or the one before if the bus clock's plant step had not run
    # since the write), in 2.69 mA steps; the motor's speed-torque line can only take some away
    tau = [abs(float(r["tau_shoulder_l_sweep"])) for r in rows[4:-1]]
    eff = [abs(float(r["eff_shoulder_l_sweep"])) for r in rows[6:]]
    last_two = [max(a, b) for a, b in itertools.pairwise(tau)]
    assert max(eff) > 0.5 and max(e - t for e, t in zip(eff, last_two, strict=True)) < 0.05


@pytest.mark.parametrize(
    ("overrides", "key", "words"),
    [
        (["--set", "robot.bodies.1.joint.hinges.0.servo.id=2"],
         "robot.bodies[1].joint.hinges[1].servo.id", "id 2 is already 'shoulder_l_sweep'"),
        (["--set", "robot.bodies.2.joint.hinges.0.servo.model=XW999-Z000"],
         "robot.bodies[2].joint.hinges[0].servo.model", "not in servo_models"),
        (["--set", "servo_models.XW999-Z000={stall_torque_nm: 9, stall_current_a: 4, "
          "no_load_speed_rpm: 30}",
          "--set", "robot.bodies.2.joint.hinges.0.servo.model=XW999-Z000"],
         "robot.bodies[2].joint.hinges[0].servo.model", "no control table"),
        (["--set", "robot.bodies.1.joint.hinges.0.torque_limit=20"],
         "robot.bodies[1].joint.hinges[0].torque_limit", "above the XW540-T260 stall torque"),
        (["--set", "bus.watchdog_ms=30"], "bus.watchdog_ms", "multiple of 20"),
        (["--drop", "1.5"], "--drop", "probability"),
        (["--fault", "melt:3"], "--fault", "KIND:ID"),
    ],
)  # fmt: skip
def test_bad_servo_config_is_one_line_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], overrides: list[str], key: str, words: str
) -> None:
    out = tmp_path / "r"
    code = main(["swim", "--backend", "mock", "--robot", str(TANKBOT), "--poses",
                 str(TANKBOT_POSES), "--out", str(out), *overrides])  # fmt: skip
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1, err
    assert key in err[0] and words in err[0], err[0]
    assert not out.exists()


def test_bus_backends_need_a_servo_robot(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code = main(["swim", "--backend", "mock", "--out", str(tmp_path / "r")])
    err = capsys.readouterr().err.strip()
    assert code == 2 and "config/humanoid.yaml: bus:" in err and "servo robot" in err


def stall_host(monkeypatch: pytest.MonkeyPatch, seconds: float, tick: int = 60) -> VirtualClock:
    """Make the host stop for ``seconds`` once, at control tick ``tick`` (0.6 s in), on the
    virtual clock it returns (pass it to :func:`mock_swim`)."""
    clock = use_virtual_time_mock(monkeypatch)
    real_wait = DynamixelHardware.wait
    ticks = [0]

    def stalling_wait(self: DynamixelHardware) -> float:
        ticks[0] += 1
        if ticks[0] == tick:
            clock.sleep(seconds)
        return real_wait(self)

    monkeypatch.setattr(DynamixelHardware, "wait", stalling_wait)
    return clock


def test_a_host_stall_that_trips_the_watchdog_fails_the_run(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The host stops for 0.3 s mid-run (as under SIGSTOP or a CPU hog): the servos' 100 ms
    Bus Watchdog stops them. The run must not end ``ok`` (it did: 332 of 671 rows limp), and
    the reason names the servos."""
    clock = stall_host(monkeypatch, 0.3)
    code, s = mock_swim(
        tmp_path, monkeypatch, "--seconds", "2", "--set", "bus.lead_in_s=0", clock=clock
    )
    assert code == 1 and s["status"] == "failed"
    assert "Bus Watchdog stopped servo id 1 (shoulder_l_sweep)" in s["reason"]
    assert "silent for" in s["reason"]
    assert s["bus"]["max_tick_gap_ms"] >= 300.0


def test_a_short_stall_within_the_watchdog_rides_through(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A 25 ms hiccup is within the budget (half the 100 ms watchdog): every servo is still
    driven, the run ends ok, the gap and the missed periods are in the summary."""
    clock = stall_host(monkeypatch, 0.025)
    code, s = mock_swim(
        tmp_path, monkeypatch, "--seconds", "2", "--set", "bus.lead_in_s=0", clock=clock
    )
    assert code == 0 and s["status"] == "ok", s["reason"]
    assert s["bus"]["max_tick_gap_ms"] >= 25.0 and s["bus"]["max_silence_ms"] >= 25.0
    assert s["bus"]["missed_periods"] >= 1 and s["bus"]["tick_gap_budget_ms"] == 50.0


def test_a_stall_past_the_budget_fails_before_the_watchdog_trips(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """70 ms off the bus: past the budget (50 ms), within the watchdog (100 ms): the run
    stops, failed, while the servos are still driven (and the close turns them off)."""
    clock = stall_host(monkeypatch, 0.07)
    code, s = mock_swim(
        tmp_path, monkeypatch, "--seconds", "2", "--set", "bus.lead_in_s=0", clock=clock
    )
    assert code == 1 and s["status"] == "failed"
    assert "control loop stalled" in s["reason"] and "budget 50 ms" in s["reason"]


@pytest.mark.parametrize(
    ("argv", "words"),
    [
        (["--fault", "vanish:99"], "no servo id 99"),
        (["--delay-ms", "inf"], "--delay-ms"),
        (["--delay-ms", "5000"], "--delay-ms"),
    ],
)
def test_bad_fault_options_are_one_line_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], argv: list[str], words: str
) -> None:
    """A fault naming no servo of the robot, or an endless reply delay, is bad input (they
    killed the bus clock thread with a KeyError, or were accepted)."""
    for verb in (["swim", "--backend", "mock", "--poses", str(TANKBOT_POSES)], ["mockbus"]):
        with pytest.raises(SystemExit) as exc:
            raise SystemExit(main([*verb, "--robot", str(TANKBOT), *argv]))
        assert exc.value.code == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and words in err[0] and "Traceback" not in err[0]


# a second dynswim, its imports done before the port is busy: it starts the verb as soon as
# it reads its arguments (a JSON list) on stdin, so a loaded machine's slow start cannot
# carry it past the end of the swim it is meant to meet
SECOND = """
import json, sys
import controller.cli.main as cli, controller.cli.swim, controller.cli.bus
import firmware_bridge.bridge, firmware_bridge.bus_check, controller.app.chores.check
print("ready", flush=True)
sys.exit(cli.main(json.loads(sys.stdin.readline())))
"""


def test_a_second_controller_on_a_busy_port_is_refused(tmp_path: Path) -> None:
    """While a swim holds the port, a second swim or ``bus check`` on it is bad input: exit 2,
    one line naming the pid that holds the port, no run directory, and nothing sent: while
    they try, the servos hear only the running swim's cycle (sync reads and sync writes, no
    ping, read or write of their own), and it keeps its torque and swims on. The running
    swim has no end of its own in the test (it ran 3 s, which a loaded machine's slow
    second start outlasted): it is stopped by a SIGINT once it has swum on after them, so
    the interrupt is the one thing that ends it."""
    bus = virtual_bus(tankbot())
    heard: list[int] = []  # the instruction of each packet while the second ones try
    after: list[int] = []  # and after they gave up
    dispatch = bus._dispatch

    def listening(packet: Any, baudrate: int | None) -> bytes:
        if listen:
            heard.append(packet.instruction if packet.crc_ok else -1)
        else:
            after.append(packet.instruction)
        return dispatch(packet, baudrate)

    listen = False
    bus._dispatch = listening  # type: ignore[method-assign,assignment]
    seconds = [subprocess.Popen([sys.executable, "-c", SECOND], cwd=REPO, text=True,
                                stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE) for _ in range(2)]  # fmt: skip
    with served(bus) as server, reaped(seconds[0]), reaped(seconds[1]):
        for second in seconds:
            assert second.stdout is not None and second.stdout.readline() == "ready\n"
        argv = [dynamixel_argv(server.device, "--seconds", "1", "--out", str(tmp_path / "2")),
                ["bus", "check", "--robot", str(TANKBOT), "--port", server.device]]  # fmt: skip
        with reaped(controller(server.device, tmp_path / "first", 600.0)) as first:
            wait_until(lambda: all(torque_states(bus)), timeout=60)
            listen = True
            results = [s.communicate(json.dumps(a) + "\n", timeout=60) for s, a in
                       zip(seconds, argv, strict=True)]  # fmt: skip
            after.clear()
            listen = False
            assert all(torque_states(bus))  # the running swim was not touched
            # and it swims on: 50 more cycles (a read and a write each) heard after them
            wait_until(lambda: after.count(Inst.SYNC_WRITE) >= 50, timeout=60)
            assert first.poll() is None and all(torque_states(bus))
            first.send_signal(signal.SIGINT)
            out, err = first.communicate(timeout=60)
    for second, (_out, second_err) in zip(seconds, results, strict=True):
        assert second.returncode == 2, second_err
        lines = second_err.strip().splitlines()
        assert len(lines) == 1 and f"{server.device}: --port: port busy" in lines[0], lines
        assert f"held by pid {first.pid})" in lines[0], lines[0]
    assert not (tmp_path / "2").exists()
    assert first.returncode == 130, err  # ended by the interrupt, and by nothing before it
    s = json.loads(out)
    assert s["status"] == "failed" and s["reason"] == "interrupted (Ctrl-C or SIGTERM)", s
    assert s["bus"]["tick_gap_budget_ms"] == 450
    assert heard and set(heard) <= {Inst.SYNC_READ, Inst.FAST_SYNC_READ, Inst.SYNC_WRITE}
    assert not any(torque_states(bus))  # the interrupted swim turned torque off


HOLD = """
import sys, time
from firmware_bridge.port import open_port
port = open_port(sys.argv[1], 4_000_000)  # kept: its collection would close it
print("open", flush=True)
time.sleep(60)
"""


def test_a_port_is_held_exclusively_and_a_killed_holders_flag_is_cleared() -> None:
    """An open port has TIOCEXCL set (other programs cannot open the tty) and keeps its lock
    across the baud-rate change (the SDK closed and reopened it); a normal close clears the
    flag, and the mock's pty clears one that a SIGKILLed holder left (it would refuse every
    later open but root's)."""
    from firmware_bridge.port import BridgePort, open_port, port_holders

    with served(virtual_bus(tankbot())) as server:
        port = open_port(server.device, 57_600)
        assert isinstance(port, BridgePort)
        device = port.ser
        port.setBaudRate(4_000_000)
        assert port.ser is device and device.is_open and server.is_exclusive()
        port.closePort()
        assert not server.is_exclusive()
        holder = subprocess.Popen([sys.executable, "-c", HOLD, server.device], cwd=REPO,
                                  stdout=subprocess.PIPE, text=True)  # fmt: skip
        with reaped(holder):
            assert holder.stdout is not None and holder.stdout.readline() == "open\n"
            assert server.is_exclusive() and port_holders(server.device) == [holder.pid]
            holder.kill()
            holder.wait()
            wait_until(lambda: not server.is_exclusive(), timeout=30)
        open_port(server.device, 4_000_000).closePort()  # free again


def test_a_stall_in_a_failed_streak_names_the_servo_it_waited_for(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Servo 5 leaves the bus, and while the cycles fail waiting for it the host stalls past
    the budget: the stall ends the run, and its reason still names the servo the link lost
    (it named only the stall: a loaded kill-matrix run)."""
    clock = stall_host(monkeypatch, 0.07, tick=33)
    code, s = mock_swim(tmp_path, monkeypatch, "--seconds", "2", "--set", "bus.lead_in_s=0",
                        "--fault", "vanish:5@0.3", clock=clock)  # fmt: skip
    assert code == 1 and "control loop stalled" in s["reason"], s["reason"]
    assert "failed cycles waiting for servo id 5 (shoulder_r_roll)" in s["reason"], s["reason"]


# -- degraded: the link held, but not well enough for the run to be what was asked ------------


def test_a_clean_mock_run_is_ok_with_its_link_counts(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """On a virtual clock nothing is late: ``ok``, and the summary's ``link`` says so."""
    code, s = mock_swim(tmp_path, monkeypatch, "--seconds", "1", "--set", "bus.lead_in_s=0")
    assert code == 0 and s["status"] == "ok", s["reason"]
    link = s["link"]
    assert link["problems"] == [] and link["budget_fraction"] == 0.05
    assert link["late_ticks"] == link["missed_periods"] == link["failed_cycles"] == 0
    assert link["periods"] == link["cycles"] == s["bus"]["cycles"] >= s["ticks"] == 100
    assert link["gap_budget_ms"] == 50.0 and 0 < link["max_gap_ms"] <= 10.5  # one 100 Hz period


def test_dropping_a_fifth_of_the_replies_is_degraded_never_ok(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, caplog: pytest.LogCaptureFixture
) -> None:
    """``--drop 0.2`` (it ended ``ok`` with 47% of the periods missed): the retries ride it
    out within the link budget, but a fifth of the transfers failed, past the 5% budget:
    ``degraded``, exit 1, the reason and the ``link`` object give the counts, and a warning
    came while it ran. The same run with the budget at 100% is ``ok``: the budget decides."""
    clock = use_virtual_time_mock(monkeypatch)
    with dynswim_log(caplog) as records:
        code, s = mock_swim(tmp_path, monkeypatch, "--seconds", "3", "--drop", "0.2",
                            "--seed", "3", "--set", "bus.lead_in_s=0", clock=clock)  # fmt: skip
    assert code == 1 and s["status"] == "degraded", s["reason"]
    link = s["link"]
    assert link["bus_errors"] == s["bus"]["errors"] > 0.05 * link["cycles"]
    assert re.search(r"^\d+ of \d+ bus transfers failed \(lost or damaged replies, "
                     r"retried\) \(\d+\.\d%, budget 5%\)", s["reason"])  # fmt: skip
    assert s["reason"].split("; ") == link["problems"]
    warned = [r.getMessage() for r in records if "link degraded so far" in r.getMessage()]
    assert warned and "bus transfers failed" in warned[0]
    code, s = mock_swim(tmp_path / "b", monkeypatch, "--seconds", "3", "--drop", "0.2",
                        "--seed", "3", "--set", "bus.lead_in_s=0",
                        "--set", "control.degraded_budget=1.0", clock=clock)  # fmt: skip
    assert code == 0 and s["status"] == "ok" and s["link"]["problems"] == []
