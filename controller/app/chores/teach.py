"""``poses record``: teach mode. Torque off, a person poses the robot by hand, each Enter
stores the joint angles as one state of a new pose file (the paper's hand-posed skeleton, on
the real robot)."""

from __future__ import annotations

import math
import os
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

from controller.app.backends import require_bus
from controller.config.schema import Config
from controller.errors import HardwareFault, InputError
from controller.interfaces import F64
from controller.records.writer import write_yaml
from controller.stroke.pose_graph import MAX_DURATION_S, MIN_DURATION_S
from firmware_bridge import port as bridge_port
from firmware_bridge.bus_check import check
from firmware_bridge.robot_bus import read_angles, servo_bus
from firmware_bridge.units import JointUnits


def record(config: Config, robot_path: Path, port: str | None, out: Path, duration: float) -> int:
    """Teach mode on the robot of ``config`` (from ``robot_path``) on ``port`` (None: the
    config's ``bus.port``): torque off, states recorded until an empty line, ``q`` or end of
    stdin, then the pose file written to ``out`` (a new file), each state ``duration`` (s)
    long. Exit 1 when a servo is missing or stops answering, or nothing was recorded
    (nothing written); bad input is said before the bus is opened."""
    bus = require_bus(config, str(robot_path))
    if out.exists() or out.is_symlink():
        raise InputError(str(out), "out", "file exists; choose a new name")
    folder = out.absolute().parent
    if not folder.is_dir():
        raise InputError(str(out), "out", f"no directory {folder}")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise InputError(str(out), "out", f"{folder} is not writable")
    if not MIN_DURATION_S <= duration <= MAX_DURATION_S:
        raise InputError("argument", "duration", f"must be a number of s in "
                         f"[{MIN_DURATION_S:g}, {MAX_DURATION_S:g}]")  # fmt: skip
    if sys.stdin is None or getattr(sys.stdin, "closed", False):
        raise InputError("argument", "stdin", "closed: teach mode reads state names from it")
    port_name = port or bus.port
    report = check(config, port_name)
    missing = [
        f"id {s.dxl_id} ({s.joint}): {'; '.join(s.problems)}"
        for s in report.servos
        if not s.present or not s.model_ok
    ]
    if missing:
        sys.stderr.write("dynswim: servo check failed: " + "; ".join(missing) + "\n")
        return 1
    opened = bridge_port.open_port(port_name, bus.baudrate)
    servos = servo_bus(config, opened, port_name)
    units = JointUnits.from_config(config)
    try:
        failed = servos.torque_off()
        if failed:
            sys.stderr.write(f"dynswim: torque off not confirmed on ids {failed}; stopping\n")
            return 1
        states = record_states(config, lambda: read_angles(servos, units), input_line=_prompt)
    except HardwareFault as exc:  # BusError: a servo stopped answering mid-teach
        sys.stderr.write(f"dynswim: {exc}; nothing written\n")
        return 1
    finally:
        opened.closePort()
    if not states:
        sys.stderr.write("dynswim: no state recorded, nothing written\n")
        return 1
    write_yaml(out, pose_file(config, out.stem, states, duration))
    print(f"wrote {len(states)} state(s) to {out}")
    return 0


def _prompt() -> str | None:
    sys.stderr.write("pose the robot; state name + Enter stores it (empty line ends): ")
    sys.stderr.flush()
    try:
        line = sys.stdin.readline()
    except (OSError, ValueError):  # stdin closed or gone: end the recording, keep the states
        return None
    return None if line == "" else line.strip()


def record_states(
    config: Config, angles: Callable[[], F64], input_line: Callable[[], str | None]
) -> list[tuple[str, dict[str, float]]]:
    """Ask for state names; after each, read the joint angles (deg, clamped to the limits)."""
    states: list[tuple[str, dict[str, float]]] = []
    hinges = config.robot.hinges
    while True:
        line = input_line()
        if line is None or line in ("", "q"):
            return states
        name = line or f"pose_{len(states) + 1}"
        if not name.isidentifier() or not name.isascii():
            sys.stderr.write(f"state {name!r}: letters, digits and _ only; give another name\n")
            continue
        if any(n == name for n, _ in states):
            sys.stderr.write(f"state {name!r} exists; give another name\n")
            continue
        q = angles()
        row = {}
        for h, a in zip(hinges, q.tolist(), strict=True):
            lo, hi = h.range_deg
            deg = math.degrees(a)
            if not lo <= deg <= hi:
                sys.stderr.write(f"  {h.name}: {deg:.1f} deg outside [{lo:g}, {hi:g}], clamped\n")
            row[h.name] = round(min(hi, max(lo, deg)), 2)
        states.append((name, row))
        sys.stderr.write(f"  stored {name}\n")


def pose_file(
    config: Config, name: str, states: list[tuple[str, dict[str, float]]], duration: float
) -> dict[str, Any]:
    """A pose file that plays the recorded states in order, looping back to the first."""
    names = [n for n, _ in states]
    return {
        "name": name,
        "robot": config.robot.name,
        "initial": names[0],
        "cycle_start": names[0],
        "states": {
            n: {
                "duration": duration,
                "ramp": duration,
                "next": names[(k + 1) % len(names)],
                "angles": a,
            }
            for k, (n, a) in enumerate(states)
        },
    }
