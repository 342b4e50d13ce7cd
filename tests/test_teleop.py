"""Teleop: scripted keystrokes (a tap turns less than a held key and levels off), the key
script's bad input, and the terminal path on a pseudo-terminal (arrow keys, quit)."""

from __future__ import annotations

import json
import math
import os
import re
import shutil
import subprocess
import sys
import termios
import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from controller.cli.main import main
from controller.config.schema import Steering
from controller.errors import InputError
from controller.interfaces import BodyPose
from controller.records.reader import load_run
from controller.steering.course import load_calibration
from controller.steering.primitives import PRIMITIVES
from controller.steering.teleop import (
    REPEAT_HZ,
    ScriptedKeys,
    TeleopPilot,
    TerminalKeys,
    ViewerKeys,
    parse_keys,
)
from tests.bus_helpers import use_virtual_time_mock
from tests.helpers import ROOT

WATER = ["--set", "fluid.model=quadratic"]
TANK = [
    "--robot",
    str(ROOT / "config" / "tankbot.yaml"),
    "--poses",
    str(ROOT / "poses" / "tankbot_breaststroke.yaml"),
]


def teleop(tmp_path: Path, name: str, keys: str, seconds: float,
           capsys: pytest.CaptureFixture[str]) -> dict[str, Any]:  # fmt: skip
    out = tmp_path / name
    argv = ["teleop", *WATER, "--keys", keys, "--seconds", str(seconds), "--out", str(out),
            "--json"]  # fmt: skip
    assert main(argv) == 0
    return dict(json.loads(capsys.readouterr().out))


def test_a_tap_turns_a_little_and_levels_off_a_held_key_keeps_turning(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    tap = teleop(tmp_path, "tap", "2:left", 14.0, capsys)
    held = teleop(tmp_path, "held", "2-13:left", 14.0, capsys)
    assert tap["key_presses"] == 1 and held["key_presses"] > 300
    assert 3.0 < tap["heading_change_deg"] < 30.0  # turned left, a little
    assert held["turned_deg"] > 180.0 > tap["turned_deg"]
    # levelled off: after the nudge relaxed, the heading holds (same stroke phase, 4 s apart)
    run = load_run(tmp_path / "tap")
    t, heading = run["t"], np.degrees(np.unwrap(run["heading"]))
    h10, h14 = np.interp([10.0, 13.9], t, heading)
    assert abs(h14 - h10) < 3.0, (h10, h14)
    # the scripted nudge shows in the telemetry's target: left of the path, then back
    y_rel = run["target_y"] - run["com_y"]
    assert np.nanmax(y_rel[(t > 2.0) & (t < 3.0)]) > 0.5
    assert abs(np.interp(13.5, t, y_rel)) < 0.5


def test_quit_key_ends_the_run_ok(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    s = teleop(tmp_path, "quit", "1:up 2:quit", 30.0, capsys)
    assert s["status"] == "ok" and s["sim_time_s"] < 2.2 and s["key_presses"] == 1


def test_held_keys_repeat_at_the_terminal_rate() -> None:
    keys = ScriptedKeys(parse_keys("1-2:left,0.5:up"))
    assert keys.poll(0.4) == []
    assert keys.poll(0.5) == ["up"]
    presses = keys.poll(3.0)
    assert len(presses) == int(REPEAT_HZ) + 1 and set(presses) == {"left"}


@pytest.mark.parametrize("text", ["", "left", "1:spin", "x:left", "2-1:left", "-1:left",
                                  "nan:up", "1-inf:up"])  # fmt: skip
def test_bad_key_scripts(text: str) -> None:
    with pytest.raises(InputError):
        parse_keys(text)


def test_bad_teleop_arguments_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    for extra in (["--lead", "0"], ["--step", "nan"], ["--target", "1,2,3"], ["--keys", "1:zz"]):
        assert main(["teleop", "--keys", "1:left", "--out", str(tmp_path / "x"), *extra]) == 2
        err = capsys.readouterr().err
        assert err.startswith("dynswim: ") and err.count("\n") == 1
    assert not (tmp_path / "x").exists()


@pytest.mark.skipif(sys.platform == "win32", reason="needs a pseudo-terminal")
def test_terminal_keys_on_a_pty(tmp_path: Path) -> None:
    master, slave = os.openpty()
    proc = subprocess.Popen(
        [sys.executable, "-m", "controller.cli.main", "teleop", "--seconds", "60",
         "--out", str(tmp_path / "pty"), "--json", "--no-status"],
        stdin=slave, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
    )  # fmt: skip
    os.close(slave)
    try:
        # keys typed before the teleop puts its terminal in cbreak mode are flushed by it
        # (a fixed 4 s wait lost both keys when a loaded machine's start-up took longer)
        deadline = time.monotonic() + 60
        while termios.tcgetattr(master)[3] & termios.ICANON:
            assert proc.poll() is None and time.monotonic() < deadline, proc.returncode
            time.sleep(0.01)
        os.write(master, b"\x1b[D")  # left arrow
        time.sleep(0.5)
        os.write(master, b"x")
        out, err = proc.communicate(timeout=60)
    finally:
        proc.kill()
        os.close(master)
    assert proc.returncode == 0, err
    s = json.loads(out)
    assert s["status"] == "ok" and s["key_presses"] == 1
    # paced to the wall clock: it ran about as long as the keys took, not 60 s
    assert s["sim_time_s"] < 20.0 and s["realtime_factor"] < 1.3


def test_viewer_keys_map_glfw_codes() -> None:
    keys = ViewerKeys()
    for code in (
        263,
        65,
        262,
        265,
        264,
        81,
        69,
        88,
        32,
    ):  # left, A, right, up, down, Q, E, X, space
        keys._key(code)
    assert keys.poll(0.0) == ["left", "left", "right", "up", "down", "roll-left",
                              "roll-right", "quit"]  # fmt: skip
    with pytest.raises(InputError):
        keys.attach(None)  # a rig without a twin (real hardware)


@pytest.mark.skipif(not (shutil.which("Xvfb") and shutil.which("xdotool")),
                    reason="needs Xvfb and xdotool (.ci/run installs them)")  # fmt: skip
@pytest.mark.xdist_group("x_display")  # one virtual X server at a time (two at once: "Failed
# to open display :0", once in a suite run)
def test_teleop_in_mujocos_viewer_under_a_virtual_display(tmp_path: Path) -> None:
    """A real window on a virtual X display: an arrow key typed into it steers, X quits."""
    read, write = os.pipe()
    xvfb = subprocess.Popen(["Xvfb", "-displayfd", str(write), "-screen", "0", "800x600x24"],
                            pass_fds=(write,), stderr=subprocess.DEVNULL)  # fmt: skip
    os.close(write)
    try:
        display = ":" + os.read(read, 16).decode().strip()
        env = {k: v for k, v in os.environ.items() if k != "MUJOCO_GL"} | {"DISPLAY": display}
        proc = subprocess.Popen(
            [sys.executable, "-m", "controller.cli.main", "teleop", "--viewer", *WATER,
             "--seconds", "60", "--out", str(tmp_path / "viewer"), "--json", "--no-status"],
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env,
        )  # fmt: skip
        try:
            xdo = ["xdotool"]
            for _ in range(100):  # wait for the window
                if subprocess.run([*xdo, "search", "--name", "MuJoCo"], env=env,
                                  capture_output=True).returncode == 0:  # fmt: skip
                    break
                time.sleep(0.2)
            time.sleep(1.0)
            subprocess.run([*xdo, "mousemove", "400", "300"], env=env, check=True)
            subprocess.run([*xdo, "key", "Left"], env=env, check=True)
            time.sleep(1.0)
            subprocess.run([*xdo, "key", "x"], env=env, check=True)
            out, err = proc.communicate(timeout=60)
        finally:
            proc.kill()
    finally:
        xvfb.kill()
        os.close(read)
    assert proc.returncode == 0, err
    s = json.loads(out)
    assert s["status"] == "ok" and s["key_presses"] == 1 and s["sim_time_s"] < 30


def pilot(keys: str = "0:quit") -> TeleopPilot:
    cal, _ = load_calibration(ROOT / "poses" / "tankbot_breaststroke.calibration.yaml", "tankbot")
    return TeleopPilot(ScriptedKeys(parse_keys(keys)), cal, Steering(), 1.0)


def test_status_line_shows_bus_health_on_a_bus_backend_only() -> None:
    p = pilot()
    k = np.zeros(len(PRIMITIVES))
    assert "bus" not in p.status_line(1.0, k)  # the twin: no bus
    counters = [
        {"cycles": 100, "mean_cycle_ms": 1.0, "errors": 0, "failed_cycles": 0,
         "missed_periods": 0},
        {"cycles": 200, "mean_cycle_ms": 1.5, "errors": 3, "failed_cycles": 1,
         "missed_periods": 7},
    ]  # fmt: skip
    p.bus = lambda: counters.pop(0)
    assert p.status_line(1.0, k).endswith("bus 1.00 ms, 0 errors, 0 failed, 0 missed")
    # the cycle time since the last line (100 cycles took 200 ms), the counts over the run
    assert p.status_line(2.0, k).endswith("bus 2.00 ms, 3 errors, 1 failed, 7 missed")


def test_teleop_on_the_mock_bus_shows_the_bus_in_its_status_line(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    use_virtual_time_mock(monkeypatch)
    argv = ["teleop", *TANK, "--backend", "mock", "--keys", "0.5:left 1.5:quit",
            "--seconds", "5", "--out", str(tmp_path / "mock")]  # fmt: skip
    assert main(argv) == 0
    lines = [x for x in capsys.readouterr().err.split("\r") if x.startswith("t ")]
    assert lines and all(" missed" in x for x in lines), lines
    last = re.search(r"bus ([\d.]+) ms, (\d+) errors, (\d+) failed, (\d+) missed", lines[-1])
    assert last is not None and 0 < float(last[1]) < 10, lines[-1]


LEVEL = BodyPose(com=np.zeros(3), heading=0.0, quat=np.array([1.0, 0.0, 0.0, 0.0]))


def drive(p: TeleopPilot, seconds: float = 0.6) -> np.ndarray:
    """Tick the pilot at 100 Hz, the swimmer level at the origin facing +x; the last k."""
    k = np.zeros(len(PRIMITIVES))
    for i in range(int(seconds * 100)):
        k = p.update(LEVEL, i / 100)
    return k


@pytest.mark.parametrize(
    ("key", "axis", "turn"),
    [("up", 1, "pitch-"), ("down", 1, "pitch+"), ("left", 0, "yaw+"), ("right", 0, "yaw-"),
     ("roll-left", 2, "roll+"), ("roll-right", 2, "roll-")],
)  # fmt: skip
def test_each_key_nudges_its_own_way_and_asks_for_its_own_turn(
    key: str, axis: int, turn: str
) -> None:
    """up raises the target and the nose (pitch- lifts it), left moves it to the swimmer's
    left (+y when facing +x) and yaws left, the roll keys raise that side (roll+: the left)."""
    p = pilot(f"0:{key}")
    k = drive(p)
    sign = -1.0 if key in ("down", "right", "roll-right") else 1.0
    assert sign * p.offset[axis] > 0 and np.count_nonzero(p.offset) == 1, p.offset
    if axis < 2:  # the target moved that way: the offset's axis in the world (y, z)
        assert sign * (p.target()[axis + 1] - LEVEL.com[axis + 1]) > 0.5
    else:
        assert sign * p.roll_offset > 0
    assert k[PRIMITIVES.index(turn)] > 0.01, dict(zip(PRIMITIVES, k.round(3), strict=True))
    opposite = turn[:-1] + ("-" if turn.endswith("+") else "+")
    assert k[PRIMITIVES.index(opposite)] == 0


def test_nudges_stop_at_their_limits() -> None:
    """A key held on and on moves the target at most 2 x lead (m) and rolls at most 60 deg."""
    p = pilot("0-5:up 0-5:left 0-5:roll-left")
    top = np.zeros(3)
    for i in range(50):
        p.update(LEVEL, i / 100)
        top = np.maximum(top, p.offset)
    assert top.tolist() == [6.0, 6.0, 60.0]  # lead 3 m; 16 m and 160 deg were pressed
    assert p.roll_offset == pytest.approx(math.radians(p.offset[2]))


@pytest.mark.skipif(sys.platform == "win32", reason="needs a pseudo-terminal")
def test_terminal_arrows_are_the_vt100_sequences() -> None:
    """ESC [ A is up, B down, C right, D left (VT100 cursor keys); q, e roll; x quits."""
    master, slave = os.openpty()
    keys = TerminalKeys.__new__(TerminalKeys)  # its own tty, without touching stdin's mode
    keys._fd, keys._buffer = slave, b""
    import tty

    tty.setcbreak(slave)  # as TerminalKeys sets stdin: bytes arrive without Enter
    try:
        os.write(master, b"\x1b[A\x1b[B\x1b[C\x1b[Dwasdqez")
        time.sleep(0.05)
        got = keys.poll(0.0)
    finally:
        os.close(master)
        os.close(slave)
    assert got == ["up", "down", "right", "left", "up", "left", "down", "right", "roll-left",
                   "roll-right"]  # fmt: skip
