"""The kill matrix: a swim ended by SIGINT, SIGTERM, a second signal while torque goes off,
SIGKILL, SIGSTOP/SIGCONT past the Bus Watchdog, or a servo that vanishes from the bus, on the
``mock`` backend and on ``--backend dynamixel`` against ``dynswim mockbus`` on a pty. Each
leaves every torque off (after SIGKILL: every Bus Watchdog tripped), a true summary (the
ticks it ran, never ``ok``), its exit code and a whole telemetry file.

The controllers are real processes (real signals). So that a loaded machine's scheduling is
not what ends them, they get a 500 ms Bus Watchdog with a 450 ms tick-gap budget and a longer
failed-cycle grace (the default budgets are tested on a virtual clock in ``test_hil.py``);
every wait is for a condition (telemetry rows, the process's end) with a generous deadline,
and every process is killed and reaped on the way out."""

from __future__ import annotations

import csv
import io
import json
import os
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import pytest

from controller.app.priority import REALTIME_NICE
from controller.errors import InputError
from controller.records.writer import binary_path, read_binary, recover_csv
from firmware_bridge.port import open_port
from firmware_bridge.robot_bus import servo_bus
from firmware_bridge.sim.transports import PtyServer
from firmware_bridge.sim.virtual_bus import FirstOrderPlant, VirtualBus
from firmware_bridge.sim.virtual_robot import virtual_servos
from tests.bus_helpers import (
    IDEAL_SHAFTS,
    REPO,
    SLACK,
    SLACK_WATCHDOG_MS,
    TANKBOT,
    TANKBOT_POSES,
    mockbus_process,
    tankbot,
)

WATCHDOG_MS = SLACK_WATCHDOG_MS  # the runs' Bus Watchdog
STOP_S = 2 * WATCHDOG_MS / 1000  # s a stopped controller stays stopped: past the watchdog
VANISHING = 5  # the servo that leaves the bus in the vanish case
DEADLINE_S = 60.0  # s, for anything a loaded machine could make slow


def wait_for_stroke(proc: subprocess.Popen[str], run: Path, timeout: float = DEADLINE_S) -> None:
    """Wait until ``run``'s telemetry has two stroke rows (so a whole tick, its wait
    included, ran: with one, an interrupt in that first wait found 1 tick and 0 s of
    stroke); fail if ``proc`` ended first (with what it said) or after ``timeout`` s."""
    end = time.monotonic() + timeout
    while stroke_rows(run) < 2:
        if proc.poll() is not None:
            out, err = proc.communicate()
            raise AssertionError(f"the swim ended first ({proc.returncode}): {err}{out}")
        if time.monotonic() > end:
            raise AssertionError(f"no stroke in the telemetry within {timeout} s")
        time.sleep(0.01)


@contextmanager
def swimming(backend: str, device: str | None, run: Path, *extra: str) -> Iterator[Any]:
    """``dynswim swim`` on the tank robot as its own process (30 s unless ended), killed and
    reaped on the way out whatever happened: host PD on ``mock`` (the twin's shafts), servo
    PD on the mockbus's ideal shafts (see :data:`IDEAL_SHAFTS`)."""
    argv = ["swim", "--backend", backend, "--robot", str(TANKBOT), "--poses", str(TANKBOT_POSES),
            "--seconds", "30", "--out", str(run), "--json",
            *SLACK, *(["--port", device, *IDEAL_SHAFTS] if device else []), *extra]  # fmt: skip
    proc = subprocess.Popen(
        [sys.executable, "-m", "controller.cli.main", *argv],
        cwd=REPO,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        yield proc
    finally:
        if proc.poll() is None:
            proc.kill()
        proc.communicate()


def telemetry(run: Path) -> list[list[str]]:
    """The rows of ``run``'s telemetry, each checked whole: as many fields as the header,
    every one a number, the file ending on a row's end."""
    path = run / "telemetry.csv"
    if not path.exists():
        return []
    text = path.read_text()
    assert text.endswith("\n"), "the last row is cut"
    header, *rows = list(csv.reader(io.StringIO(text)))
    for i, row in enumerate(rows):
        assert len(row) == len(header), f"row {i + 1} has {len(row)} of {len(header)} fields"
        for value in row:
            float(value)  # raises on anything that is not a number
    return rows


def stroke_rows(run: Path) -> int:
    """Telemetry rows of the stroke (after the lead-in) on disk so far: the binary rows
    while the swim runs; 0 while there are none."""
    path = binary_path(run / "telemetry.csv")
    try:
        _columns, rows = read_binary(path)
    except (OSError, InputError):  # not there yet, or its header not yet whole
        return 0
    return int((rows[:, 1] >= 0).sum())


def servo_states(device: str) -> dict[int, tuple[int, int] | None]:
    """Torque Enable and Bus Watchdog of every servo of the tank robot on ``device``, by id
    (None: it does not answer), read with the bridge's own bus class."""
    config = tankbot()
    assert config.bus is not None
    port = open_port(device, config.bus.baudrate)
    try:
        bus = servo_bus(config, port, device)
        states: dict[int, tuple[int, int] | None] = {}
        for k, dxl_id in enumerate(bus.ids):
            if bus.ping(k) is None:
                states[dxl_id] = None
                continue
            states[dxl_id] = (bus.read_item(k, "Torque Enable"), bus.read_item(k, "Bus Watchdog"))
        return states
    finally:
        port.closePort()


def priority_is_raised(pid: int) -> bool:
    """Whether process ``pid`` runs at the real-time nice value (only root may always raise
    it: elsewhere this holds trivially)."""
    return os.geteuid() != 0 or os.getpriority(os.PRIO_PROCESS, pid) == REALTIME_NICE


@pytest.fixture
def mockbus() -> Iterator[str]:
    """A ``dynswim mockbus`` (ideal shafts) of its own for each dynamixel run: a killed or
    stopped host leaves its last goal current driving the shafts until the watchdog trips,
    which can leave a joint out of its range for the next run to refuse."""
    with mockbus_process("--plant", "ideal") as (device, proc):
        assert priority_is_raised(proc.pid)  # it stands in for servos, which are never late
        yield device


def interrupt(proc: subprocess.Popen[str], first: int, second: int | None = None) -> None:
    """Send ``first``; then ``second`` 2 ms later (it lands while torque goes off)."""
    proc.send_signal(first)
    if second is not None:
        time.sleep(0.002)
        proc.send_signal(second)


SIGNALS = {
    "sigint": (signal.SIGINT, None),
    "sigterm": (signal.SIGTERM, None),
    "double": (signal.SIGTERM, signal.SIGINT),
}


def check_interrupted(proc: subprocess.Popen[str], run: Path) -> dict[str, Any]:
    """The interrupted run's record: exit 130 with no traceback, a summary that says
    interrupted and counts the stroke's rows, a whole telemetry file; returns the summary."""
    out, err = proc.communicate(timeout=DEADLINE_S)
    assert proc.returncode == 130, err
    assert "Traceback" not in err, err
    s: dict[str, Any] = json.loads(out)
    assert s == json.loads((run / "summary.json").read_text())
    assert s["status"] == "failed" and "interrupted" in s["reason"]
    rows = telemetry(run)
    assert s["ticks"] > 0 and s["sim_time_s"] > 0
    assert s["ticks"] == sum(1 for r in rows if float(r[1]) >= 0)  # every tick it ran
    assert s["bus"]["cycles"] >= s["ticks"]
    assert s["bus"]["torque_off_unconfirmed"] == []
    return s


@pytest.mark.parametrize("backend", ["mock", "dynamixel"])
@pytest.mark.parametrize("how", list(SIGNALS))
def test_an_interrupt_leaves_torque_off_and_a_true_record(
    tmp_path: Path, request: pytest.FixtureRequest, backend: str, how: str
) -> None:
    device = request.getfixturevalue("mockbus") if backend == "dynamixel" else None
    run = tmp_path / "run"
    with swimming(backend, device, run) as proc:
        wait_for_stroke(proc, run)
        assert priority_is_raised(proc.pid)
        interrupt(proc, *SIGNALS[how])
        check_interrupted(proc, run)
    if device is not None:  # the servos themselves: every torque off
        assert {i: s[0] if s else None for i, s in servo_states(device).items()} == dict.fromkeys(
            range(1, 13), 0
        )


@pytest.mark.parametrize("backend", ["mock", "dynamixel"])
def test_sigkill_leaves_a_whole_telemetry_and_servos_the_watchdog_stops(
    tmp_path: Path, request: pytest.FixtureRequest, backend: str
) -> None:
    """Nothing runs after SIGKILL: the rows already written are whole, no summary claims
    anything, and on the bus every servo's Bus Watchdog trips (torque is never turned off:
    the watchdog is what stops the motors)."""
    device = request.getfixturevalue("mockbus") if backend == "dynamixel" else None
    run = tmp_path / "run"
    with swimming(backend, device, run) as proc:
        wait_for_stroke(proc, run)
        proc.send_signal(signal.SIGKILL)
        proc.communicate(timeout=DEADLINE_S)
    assert proc.returncode == -signal.SIGKILL
    assert recover_csv(run / "telemetry.csv")  # from the whole binary rows on disk
    assert len(telemetry(run)) > 0
    assert not (run / "summary.json").exists()
    if device is not None:
        # a read feeds the watchdog: look once the host has been silent past it
        time.sleep(3 * WATCHDOG_MS / 1000)
        states = servo_states(device)
        assert states == dict.fromkeys(range(1, 13), (1, -1)), states  # on, but stopped


@pytest.mark.parametrize("backend", ["mock", "dynamixel"])
def test_a_stop_past_the_watchdog_fails_the_run(
    tmp_path: Path, request: pytest.FixtureRequest, backend: str
) -> None:
    """SIGSTOP for twice the watchdog, then SIGCONT: the run ends ``failed`` (never ``ok``:
    the servos stopped being driven), torque off, the record true. On the bus the servos'
    watchdogs tripped and the reason names them; on ``mock`` the virtual servos were stopped
    with the host, so the stall is what the run names (or the watchdog, had the bus clock
    run first after the stop)."""
    device = request.getfixturevalue("mockbus") if backend == "dynamixel" else None
    run = tmp_path / "run"
    with swimming(backend, device, run) as proc:
        wait_for_stroke(proc, run)
        proc.send_signal(signal.SIGSTOP)
        time.sleep(STOP_S)  # the stall itself: the condition under test
        proc.send_signal(signal.SIGCONT)
        out, err = proc.communicate(timeout=DEADLINE_S)
    assert proc.returncode == 1, err
    s = json.loads(out)
    assert s["status"] == "failed"
    if backend == "dynamixel":
        assert "Bus Watchdog stopped servo id 1 (shoulder_l_sweep)" in s["reason"], s["reason"]
    else:
        assert "Bus Watchdog stopped" in s["reason"] or "stalled" in s["reason"], s["reason"]
    rows = telemetry(run)
    assert s["ticks"] > 0 and s["ticks"] == sum(1 for r in rows if float(r[1]) >= 0)
    # the stop lands between two reads (a tick gap) or inside one (no good cycle for it)
    assert max(s["bus"]["max_tick_gap_ms"], s["bus"]["max_gap_ms"]) >= STOP_S * 1000
    assert s["bus"]["torque_off_unconfirmed"] == []
    if device is not None:
        assert all(st is not None and st[0] == 0 for st in servo_states(device).values())


@pytest.mark.parametrize("backend", ["mock", "dynamixel"])
def test_a_servo_that_vanishes_fails_the_run_naming_it(tmp_path: Path, backend: str) -> None:
    """Servo 5 leaves the bus mid-stroke (on ``mock``: ``--fault vanish:5@0.3``, counted from
    the stroke's start; on the bus, served here as ``dynswim mockbus --plant ideal`` serves
    it, once the stroke's rows are on disk: a fault counted from the server's start came
    during a loaded machine's slow start-up): the run ends ``failed`` naming it, every other
    torque off, servo 5 the only one unconfirmed, the record true."""
    run = tmp_path / "run"
    if backend == "mock":
        with swimming("mock", None, run, "--fault", f"vanish:{VANISHING}@0.3") as proc:
            out, err = proc.communicate(timeout=DEADLINE_S)
        states = None
    else:
        bus = VirtualBus(virtual_servos(tankbot()))
        with PtyServer(bus, FirstOrderPlant()) as server:
            with swimming("dynamixel", server.device, run) as proc:
                wait_for_stroke(proc, run)
                bus.inject("vanish", VANISHING)
                out, err = proc.communicate(timeout=DEADLINE_S)
            states = servo_states(server.device)
    assert proc.returncode == 1, err
    s = json.loads(out)
    assert s["status"] == "failed"
    assert f"id {VANISHING} (shoulder_r_roll)" in s["reason"], s["reason"]
    assert s["bus"]["torque_off_unconfirmed"] == [VANISHING]
    rows = telemetry(run)
    assert s["ticks"] > 0 and s["ticks"] == sum(1 for r in rows if float(r[1]) >= 0)
    if states is not None:
        assert states.pop(VANISHING) is None
        assert all(st is not None and st[0] == 0 for st in states.values())


# -- the link itself fails: the mockbus stopped, replies dropped --------------------------------

OUTAGE_S = 0.3  # s the mockbus process is stopped: a bus outage
OUTAGE_BUDGET_MS = 150  # the link budget of that run: past a loaded machine's gaps, under 0.3 s


def test_a_bus_outage_past_the_link_budget_fails_naming_the_servos(tmp_path: Path) -> None:
    """``dynswim mockbus`` stopped for 0.3 s mid-stroke (SIGSTOP/SIGCONT: every servo silent;
    it ended ``ok``: the grace counted failed cycles, not time): the controller's reads fail
    and, once 150 ms of bus time pass without a good cycle, the run ends ``failed`` naming
    every servo not heard from, torque off on all of them once the bus is back."""
    run = tmp_path / "run"
    with mockbus_process("--plant", "ideal") as (device, server):
        extra = ("--set", f"bus.max_tick_gap_ms={OUTAGE_BUDGET_MS}")
        with swimming("dynamixel", device, run, *extra) as proc:
            wait_for_stroke(proc, run)
            server.send_signal(signal.SIGSTOP)
            time.sleep(OUTAGE_S)  # the outage itself: the condition under test
            server.send_signal(signal.SIGCONT)
            out, err = proc.communicate(timeout=DEADLINE_S)
        assert proc.returncode == 1, err
        s = json.loads(out)
        assert s["status"] == "failed", s["reason"]
        assert s["reason"].startswith("bus: no good cycle for "), s["reason"]
        assert f"budget {OUTAGE_BUDGET_MS} ms" in s["reason"]
        assert "not heard from servo id 1 (shoulder_l_sweep), id 2 (shoulder_l_roll)" in s["reason"]
        assert "id 12 (knee_r); stopping" in s["reason"]
        assert OUTAGE_BUDGET_MS < s["link"]["max_gap_ms"] < OUTAGE_S * 1000 + 100
        assert s["bus"]["torque_off_unconfirmed"] == []
        assert all(st is not None and st[0] == 0 for st in servo_states(device).values())
    rows = telemetry(run)
    assert s["ticks"] > 0 and s["ticks"] == sum(1 for r in rows if float(r[1]) >= 0)


def test_a_fifth_of_the_replies_dropped_is_degraded_in_real_time(tmp_path: Path) -> None:
    """``--drop 0.2`` on the mock backend as its own process, in real time (it ended ``ok``
    with 47% of the periods missed): ``degraded``, exit 1, never ``ok``; a load on the
    machine can only add late ticks to it."""
    run = tmp_path / "run"
    budget = ("--set", "control.degraded_budget=0.05")  # the default, over SLACK's
    with swimming("mock", None, run, "--drop", "0.2", "--seconds", "3", *budget) as proc:
        out, err = proc.communicate(timeout=DEADLINE_S)
    assert proc.returncode == 1, err
    s = json.loads(out)
    assert s["status"] == "degraded", s["reason"]
    assert "bus transfers failed (lost or damaged replies, retried)" in s["reason"]
    assert s["link"]["bus_errors"] > 0.05 * s["link"]["cycles"]
    assert "warning: link degraded so far" in err
