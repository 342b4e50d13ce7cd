"""``bus calibrate``: read the zero pose with torque off and write the robot's zero-offset
file; bad input said before anything is measured, stop requests held from the write on."""

from __future__ import annotations

import json
import os
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

from controller.app.backends import require_bus
from controller.app.chores import EXIT_INTERRUPTED
from controller.app.chores.ports import robot_port
from controller.app.signals import interrupts_held
from controller.config.robot import MAX_ZERO_OFFSET_DEG
from controller.config.schema import Config, load_config
from controller.config.yamlio import load_yaml, validate
from controller.config.zero import SUFFIX, ZeroFile, is_shipped, write_zero_file, zero_file_for
from controller.errors import HardwareFault, InputError
from firmware_bridge import bus_zero, robot_bus
from firmware_bridge.bus_zero import ZeroReading


def calibrate(
    config: Config,
    robot_path: Path,
    port: str | None,
    out: Path | None,
    overrides: tuple[str, ...],
    yes: bool,
    json_out: bool,
    trusted: tuple[str, ...] = (),
) -> int:
    """Turn torque off on every servo of ``config`` (loaded without its zero file), read every
    joint's angle in the zero pose and write them as the robot's zero offsets (to ``out``,
    by default the robot's zero file); exit 1 if a servo does not answer or a joint is too
    far off to be the zero pose, 130 when a stop request ended it. Bad input (port, ``out``)
    is said before anything is asked or measured; nothing is written (not even a
    directory) unless it all worked. ``yes``: do not wait for Enter. ``trusted``: the
    installed modules the config's flow function may import."""
    bus = require_bus(config, str(robot_path))
    chosen = robot_port(port, bus, "bus calibrate")
    default_out = zero_file_for(robot_path)
    target: Path = out if out is not None else default_out
    key = "out" if out is not None else "XDG_CONFIG_HOME" if is_shipped(robot_path) else "-"
    _check_out(target, key, robot_path, config, made=out is None)
    written: list[Path] = []
    try:
        return _calibrate(Zeroing(config, robot_path, chosen, target, key, default_out,
                                  overrides, yes, json_out, trusted), written)  # fmt: skip
    except KeyboardInterrupt:  # _calibrate holds stop requests from the file write on
        said = f"{target} was written whole before" if written else "nothing written"
        sys.stderr.write(f"dynswim: bus calibrate: interrupted; {said}\n")
        return EXIT_INTERRUPTED


@dataclass(frozen=True)
class Zeroing:
    """One ``bus calibrate``: the robot (``config`` without its zero file, from
    ``robot_path`` with ``overrides``), its ``port``, the file ``out`` (named ``key`` in
    messages) and the robot's own zero file ``default_out``; ``yes``: no Enter awaited."""

    config: Config
    robot_path: Path
    port: str
    out: Path
    key: str
    default_out: Path
    overrides: tuple[str, ...]
    yes: bool
    json_out: bool
    trusted: tuple[str, ...] = ()


def _calibrate(z: Zeroing, written: list[Path]) -> int:
    """Torque off, the prompt, the zero pose read and written to ``out`` (then appended to
    ``written``). A stop request raises KeyboardInterrupt up to the file write (nothing
    written); from the write on it waits: the file is written whole, what it holds is said,
    then exit 130."""
    config, port, out, robot_path = z.config, z.port, z.out, z.robot_path
    try:  # before anyone holds the robot; a bad port is said here too, not after the Enter
        with interrupts_held() as held:  # torque off finishes and is confirmed
            robot_bus.torque_off_all(config, port)
    except HardwareFault as exc:
        sys.stderr.write(f"dynswim: bus calibrate: {exc}; nothing written\n")
        return 1
    if held:
        raise KeyboardInterrupt
    if not z.yes:
        sys.stderr.write(
            f"Torque is off on every servo of {config.robot.name}. Hold the robot in its "
            "zero pose (every hinge at 0 deg: the reference pose of its config), then press "
            "Enter (Ctrl-C: nothing is written) "
        )
        sys.stderr.flush()
        _wait_for_enter()
    try:
        readings = bus_zero.read_zero_pose(config, port)
    except HardwareFault as exc:
        sys.stderr.write(f"dynswim: bus calibrate: {exc}; nothing written\n")
        return 1
    far = [r for r in readings if abs(r.angle_deg) > MAX_ZERO_OFFSET_DEG]
    if far:
        listed = ", ".join(f"{r.joint} {r.angle_deg:.1f} deg" for r in far)
        sys.stderr.write(f"dynswim: bus calibrate: more than {MAX_ZERO_OFFSET_DEG:g} deg off "
                         f"zero ({listed}): fix zero_offset_ticks in the config first; nothing "
                         "written\n")  # fmt: skip
        return 1
    offsets = {r.joint: (r.dxl_id, r.angle_deg) for r in readings}
    applied = out.resolve() == z.default_out.resolve()
    with interrupts_held() as held:  # the file (written atomically) and what it holds, said
        try:
            write_zero_file(out, config.robot.name, offsets)
            written.append(out)
        except OSError as exc:
            raise InputError(str(out), z.key, f"cannot write it ({exc.strerror or exc}); "
                             "nothing written") from None  # fmt: skip
        residual = None
        if applied and not held:  # read again through the config as every verb now loads it
            zeroed = load_config(robot_path, z.overrides, trusted_flow_modules=z.trusted)
            try:
                residual = max(abs(r.angle_deg) for r in bus_zero.read_zero_pose(zeroed, port))
            except HardwareFault:
                residual = None
        _say_calibrated(z.json_out, config.robot.name, readings, out, applied, residual,
                        robot_path, z.default_out)  # fmt: skip
    if held:
        what = f"every load of {robot_path} applies it" if applied else "it is not applied"
        sys.stderr.write(f"dynswim: bus calibrate: interrupted after {out} was written whole "
                         f"({what}; delete it to undo)\n")  # fmt: skip
        return EXIT_INTERRUPTED
    return 0


def _say_calibrated(
    json_out: bool,
    robot: str,
    readings: list[ZeroReading],
    out: Path,
    applied: bool,
    residual: float | None,
    robot_path: Path,
    default_out: Path,
) -> None:
    """Print the offsets written to ``out`` (a JSON object with ``json_out``)."""
    if json_out:
        sys.stdout.write(json.dumps({
            "robot": robot, "file": str(out), "applied_on_load": applied,
            "residual_deg": residual,
            "joints": {r.joint: {"id": r.dxl_id, "offset_deg": round(r.angle_deg, 3)}
                       for r in readings},
        }) + "\n")  # fmt: skip
        sys.stdout.flush()
        return
    for r in readings:
        print(f"id {r.dxl_id:>3} {r.joint:<18} zero offset {round(r.angle_deg, 3) + 0.0:+8.3f}°")
    print(f"wrote {out}")
    if applied:
        left = "" if residual is None else f"; the zero pose now reads within {residual:.2f}°"
        print(f"every load of {robot_path} applies it (`dynswim bus check` shows it){left}")
    else:
        print(f"not applied from there: copy it to {default_out} to use it")
    sys.stdout.flush()


def _wait_for_enter() -> None:
    """Wait for Enter on stdin; the prompt line is ended before any error (a closed stdin:
    InputError; Ctrl-C: KeyboardInterrupt), so the error has a line of its own."""
    try:
        line = sys.stdin.readline() if sys.stdin is not None else ""
    except KeyboardInterrupt:
        sys.stderr.write("\n")
        raise
    except (OSError, ValueError):  # a closed or unreadable stdin
        line = ""
    if line == "":
        sys.stderr.write("\n")
        raise InputError("argument", "yes", "no Enter on stdin: give `yes` to skip it")


def _check_out(out: Path, key: str, robot_path: Path, config: Config, made: bool) -> None:
    """InputError unless the zero file can be written at ``out``: not a directory, not the
    robot config, not an existing file that is not a zero file of this robot; its directory
    there (``made``: or creatable, as the user's config dir is) and taking a new file (tried
    for real: a temporary file is made and removed). Nothing is left behind."""
    where = str(out)
    if out.is_dir():
        raise InputError(where, key, "is a directory: give a file name")
    if out.exists() and os.path.samefile(out, robot_path):
        raise InputError(where, key, "is the robot config itself: give the zero file's own "
                         f"name, e.g. {zero_name(robot_path)}")  # fmt: skip
    if out.exists() and key == "out":  # only a zero file of this robot is replaced
        try:
            old = validate(ZeroFile, load_yaml(out), where)
            if old.robot != config.robot.name:
                raise InputError(where, "robot", f"is {old.robot!r}")
        except InputError as exc:
            raise InputError(where, key, f"exists and is not a zero-offset file of "
                             f"{config.robot.name} ({exc.key}: {exc.problem}): not replaced; "
                             "remove it or give another file") from None  # fmt: skip
    directory = out.parent
    if made:
        while not directory.exists() and not directory.is_symlink():
            directory = directory.parent  # the nearest that is there: the rest gets made
    elif not directory.exists():
        raise InputError(where, key, "its directory does not exist")
    if not directory.is_dir():
        raise InputError(where, key, f"{directory} is not a directory")
    try:
        with tempfile.NamedTemporaryFile(dir=directory, prefix=".dynswim-", suffix=".tmp"):
            pass
    except OSError as exc:
        raise InputError(where, key, f"cannot write in {directory} ({exc.strerror or exc}): "
                         "give `out` FILE") from None  # fmt: skip


def zero_name(robot_path: Path) -> str:
    """``my/robot.zero.yaml`` for ``my/robot.yaml``: a zero file's name beside its config."""
    return str(robot_path.with_name(robot_path.name.removesuffix(".yaml") + SUFFIX))
