"""``dynswim bus scan|check|setup|calibrate``: look at a Dynamixel bus and do the lab's chores.

``scan`` and ``check`` only read; ``setup`` writes a new servo's ID and Baud Rate (EEPROM,
torque off); ``calibrate`` reads the zero pose with torque off and writes the robot's
zero-offset file. None of them turns torque on.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

from controller.app.signals import interrupts_held
from controller.cli.bus_ports import adapter_ports, given_port, robot_port
from controller.cli.bus_zero import run_calibrate
from controller.cli.common import BUS_ROBOT, add_config_options, config_from_args, require_bus
from controller.cli.parsing import EXIT_INTERRUPTED
from controller.errors import HardwareFault, InputError

if TYPE_CHECKING:
    from controller.config.schema import Bus
    from firmware_bridge.bus_journal import SetupJournal, SetupRefused, SetupResult

MAX_ID = 252  # 253-255 are reserved or broadcast (e-manual)


def add_parser(verbs: Any) -> None:
    """Register ``bus scan``, ``bus check``, ``bus setup`` and ``bus calibrate``."""
    from controller.cli.parsing import Parser

    p = verbs.add_parser("bus", help="look at a Dynamixel bus, set up servos, measure zero offsets")
    sub = p.add_subparsers(dest="bus_verb", required=True, parser_class=Parser)
    scan = sub.add_parser("scan", help="find every servo on a port, across baud rates")
    scan.add_argument("--port", default=None, help="serial port, e.g. /dev/ttyUSB0 "
                      "(default: every U2D2/FTDI adapter plugged in)")  # fmt: skip
    scan.add_argument(
        "--baud",
        type=int,
        action="append",
        default=None,
        help="baud rate to try (repeatable; default: every rate an X-series servo takes, "
        "9600 bps to 4.5 Mbps)",
    )
    scan.add_argument("--json", action="store_true", help="print JSON")
    scan.set_defaults(run=run_scan)

    check = sub.add_parser("check", help="check a robot's servos against its config")
    add_config_options(check, BUS_ROBOT)
    check.add_argument("--port", default=None, help="serial port (default: the config's bus.port; "
                       "if that does not exist, the one U2D2/FTDI adapter plugged in)")  # fmt: skip
    check.add_argument("--json", action="store_true", help="print JSON")
    check.set_defaults(run=run_check)

    setup = sub.add_parser("setup", help="give the one servo connected its id and baud rate")
    setup.add_argument("--port", default=None, help="serial port (default: the one U2D2/FTDI "
                       "adapter plugged in)")  # fmt: skip
    setup.add_argument("--id", type=int, default=None, help="the id to give it (0-252)")
    setup.add_argument("--baud", type=int, default=None,
                       help="the baud rate to give it, any an X-series servo takes (default: "
                       "the robot's bus.baudrate with --robot, else the rate it has)")  # fmt: skip
    setup.add_argument("--robot", default=None, metavar="NAME|FILE",
                       help="take the id, rate and model from this robot's config")  # fmt: skip
    setup.add_argument("--set", dest="overrides", action="append", default=[],
                       metavar="KEY=VALUE", help="with --robot: override a config key by "
                       "dotted path, e.g. bus.baudrate=1000000 (repeatable)")  # fmt: skip
    setup.add_argument("--joint", default=None,
                       help="with --robot: the hinge whose servo this is (its id)")  # fmt: skip
    setup.add_argument("--json", action="store_true", help="print JSON")
    setup.set_defaults(run=run_setup)

    cal = sub.add_parser("calibrate", help="measure each joint's zero offset (torque stays off)")
    add_config_options(cal, BUS_ROBOT)
    cal.add_argument("--port", default=None, help="serial port (default: the config's bus.port; "
                     "if that does not exist, the one U2D2/FTDI adapter plugged in)")  # fmt: skip
    cal.add_argument("--out", type=Path, default=None, help="write the offsets here (default: "
                     "<robot>.zero.yaml beside the config; for a shipped robot in "
                     "~/.config/dynswim)")  # fmt: skip
    cal.add_argument(
        "--yes", action="store_true", help="do not wait for Enter: the robot is in its zero pose"
    )
    cal.add_argument("--json", action="store_true", help="print JSON")
    cal.set_defaults(run=run_calibrate)


# -- scan ------------------------------------------------------------------------------------


def run_scan(args: argparse.Namespace) -> int:
    """Print every servo found on ``--port`` (or on every adapter found); exit 1 if none
    answered."""
    from firmware_bridge.bus_rates import ALL_RATES
    from firmware_bridge.bus_scan import scan

    rates = tuple(args.baud) if args.baud else ALL_RATES
    bad = [r for r in rates if r not in ALL_RATES]
    if bad:
        raise InputError("argument", "--baud", f"{bad[0]} is not a Dynamixel baud rate")
    port = given_port(args)
    ports = [port] if port is not None else adapter_ports("bus scan")
    try:
        found = [(port, f) for port in ports for f in scan(port, rates)]
    except HardwareFault as exc:
        sys.stderr.write(f"dynswim: bus scan: {exc}\n")
        return 1
    if args.json:
        rows = [
            {
                "port": port,
                "baudrate": f.baudrate,
                "id": f.dxl_id,
                "model": f.model,
                "model_number": f.model_number,
                "firmware": f.firmware,
            }
            for port, f in found
        ]
        sys.stdout.write(json.dumps(rows) + "\n")
    else:
        for port in ports:
            here = [f for p, f in found if p == port]
            for f in here:
                print(
                    f"{f.baudrate:>8} baud  id {f.dxl_id:>3}  {f.model:<14} "
                    f"(model number {f.model_number}, firmware {f.firmware})"
                )
            print(f"{len(here)} servo(s) on {port}")
    return 0 if found else 1


# -- check -----------------------------------------------------------------------------------


def run_check(args: argparse.Namespace) -> int:
    """Print one line per configured servo; exit 0 only if every servo is fine. Servos that
    do not answer at the config's rate are looked for at the others."""
    from controller.config.zero import zero_file_for
    from firmware_bridge.bus_check import check
    from firmware_bridge.bus_rates import rate_text

    config = config_from_args(args)  # a dangling symlink for a zero file is refused here
    bus = require_bus(config, str(args.robot))  # a robot without a bus has nothing to check
    port = robot_port(args, bus, "bus check")
    zero_file = zero_file_for(Path(args.robot))
    zero = str(zero_file) if zero_file.exists() else None
    try:
        report = check(config, port)
    except HardwareFault as exc:
        sys.stderr.write(f"dynswim: bus check: {exc}\n")
        return 1
    if args.json:
        sys.stdout.write(json.dumps(_check_json(report, zero)) + "\n")
        return 0 if report.ok else 1
    lat = report.latency_timer_ms
    print(
        f"port {report.port} at {report.baudrate} baud, USB latency timer "
        f"{'n/a' if lat is None else f'{lat:g} ms'}, zero offsets "
        f"{f'from {zero}' if zero else 'none (no zero-offset file; bus calibrate writes one)'}"
    )
    for w in report.warnings:
        print(f"warning: {w}")
    if any(s.present for s in report.servos):
        for s in report.servos:
            head = f"id {s.dxl_id:>3} {s.joint:<18} {s.model:<11}"
            if not s.present:
                seen = "; ".join(f"answers at {rate_text(f.baudrate)}" for f in s.elsewhere)
                print(f"{head}  {'; '.join(s.problems)}{f' ({seen})' if seen else ''}")
                continue
            print(
                f"{head} {s.voltage_v:5.1f} V {s.temperature_c:4.0f} °C  zero "
                f"{round(s.zero_offset_deg, 2) + 0.0:+7.2f}°  "
                f"{'ok' if s.ok else '; '.join(s.problems)}"
            )
    else:
        print(f"none of the {len(report.servos)} servos answers at {rate_text(report.baudrate)}")
    if report.hint:
        print(report.hint)
    print("all servos ok" if report.ok else "PROBLEMS FOUND")
    return 0 if report.ok else 1


def _check_json(report: Any, zero_file: str | None) -> dict[str, Any]:
    def num(x: float) -> float | None:
        return None if math.isnan(x) else x

    return {
        "ok": report.ok,
        "port": report.port,
        "baudrate": report.baudrate,
        "latency_timer_ms": report.latency_timer_ms,
        "warnings": report.warnings,
        "zero_file": zero_file,
        "hint": report.hint or None,
        "elsewhere": [
            {"baudrate": f.baudrate, "id": f.dxl_id, "model": f.model} for f in report.others
        ],
        "servos": [
            {
                "joint": s.joint,
                "id": s.dxl_id,
                "model": s.model,
                "present": s.present,
                "model_ok": s.model_ok,
                "voltage_v": num(s.voltage_v),
                "temperature_c": num(s.temperature_c),
                "hardware_error": s.hardware_error,
                "torque_on": s.torque_on,
                "zero_offset_deg": s.zero_offset_deg,
                "answers_at": [f.baudrate for f in s.elsewhere],
                "problems": s.problems,
            }
            for s in report.servos
        ],
    }


# -- setup -----------------------------------------------------------------------------------


def run_setup(args: argparse.Namespace) -> int:
    """Give the one servo on the port its id and baud rate; exit 1 if it cannot (none or
    several answer, it does not take the change)."""
    from controller.config.assets import find
    from controller.config.schema import load_config
    from firmware_bridge import bus_setup
    from firmware_bridge.bus_journal import SetupJournal, SetupRefused
    from firmware_bridge.bus_rates import ALL_RATES

    new_id, rate, model = args.id, args.baud, None
    bus: Bus | None = None
    robot = ""
    if args.joint is not None and args.robot is None:
        raise InputError("argument", "--joint", "needs --robot (the config that names it)")
    if args.overrides and args.robot is None:
        raise InputError("argument", "--set", "needs --robot (the config it changes)")
    if args.robot is not None:
        path = find("config", str(args.robot), "--robot")
        # ids, rate and models only: a zero-offset file (even a bad one) is not used here
        config = load_config(path, tuple(args.overrides), zero=False)
        bus = require_bus(config, str(path))
        robot = config.robot.name
        servos = {h.name: h.servo for h in config.robot.hinges if h.servo is not None}
        owners = {s.id: name for name, s in servos.items()}
        if args.joint is not None:
            if args.joint not in servos:
                raise InputError("argument", "--joint", f"{config.robot.name} has no hinge "
                                 f"{args.joint!r} (one of {', '.join(servos)})")  # fmt: skip
            joint_id = servos[args.joint].id
            if new_id is not None and new_id != joint_id:
                raise InputError("argument", "--id", f"id {new_id} is not {args.joint}'s: the "
                                 f"config gives it id {joint_id}"
                                 + (f" (id {new_id} is {owners[new_id]}'s)"
                                    if new_id in owners else ""))  # fmt: skip
            new_id = joint_id
        elif new_id is not None and new_id not in owners:
            raise InputError("argument", "--id", f"{config.robot.name}'s config has no servo "
                             f"with id {new_id} (ids {min(owners)}-{max(owners)})")  # fmt: skip
        if new_id is not None:
            model = servos[owners[new_id]].model
        rate = bus.baudrate if rate is None else rate
    if new_id is None:
        raise InputError("argument", "--id", "give the id (or --robot and --joint)")
    if not 0 <= new_id <= MAX_ID:
        raise InputError("argument", "--id", f"{new_id} is not a servo id (0-{MAX_ID})")
    if rate is not None and rate not in ALL_RATES:
        raise InputError("argument", "--baud", f"{rate} is not a rate an X-series servo takes "
                         f"({', '.join(map(str, ALL_RATES))})")  # fmt: skip
    port = given_port(args)
    if port is None:
        ports = adapter_ports("bus setup")
        if len(ports) > 1:
            raise InputError("argument", "--port", f"{len(ports)} adapters found "
                             f"({', '.join(ports)}): say which")  # fmt: skip
        port = ports[0]
    if rate is not None:
        _warn_rate(rate, bus, robot)
    journal = SetupJournal()
    try:
        r = bus_setup.setup_servo(port, new_id, rate, model, hold=interrupts_held, journal=journal)
    except SetupRefused as exc:
        stopped = "; a stop request came meanwhile, it waited" if exc.interrupted else ""
        sys.stderr.write(f"dynswim: bus setup: {exc}; {exc.changed or 'nothing changed'}"
                         f"{_undo(port, exc)}{stopped}\n")  # fmt: skip
        return 1
    except HardwareFault as exc:
        sys.stderr.write(f"dynswim: bus setup: {exc} (`dynswim bus scan` says where the servo "
                         "answers now)\n")  # fmt: skip
        return 1
    except KeyboardInterrupt:
        return _setup_interrupted(port, journal, args.json)
    _say_setup(port, r, args.json)
    if r.interrupted:
        sys.stderr.write("dynswim: bus setup: interrupted; the change was finished and "
                         f"confirmed first{_undo(port, r)}\n")  # fmt: skip
        return EXIT_INTERRUPTED
    return 0


def _undo(port: str, done: SetupResult | SetupRefused) -> str:
    """``; to undo: dynswim bus setup ...`` when the servo was changed, else ""."""
    from firmware_bridge.bus_journal import SetupRefused

    if isinstance(done, SetupRefused):
        if not done.changed or done.old is None:
            return ""
        old_id, old_rate = done.old
    elif (done.old_id, done.old_baudrate) == (done.new_id, done.new_baudrate):
        return ""
    else:
        old_id, old_rate = done.old_id, done.old_baudrate
    return f"; to undo: dynswim bus setup --port {port} --id {old_id} --baud {old_rate}"


def _setup_interrupted(port: str, journal: SetupJournal, json_out: bool) -> int:
    """What to say when a stop request ended ``bus setup``: the outcome, if the change had
    been made (the request came after it), else that nothing was written."""
    if journal.result is not None:
        _say_setup(port, journal.result, json_out)
        undo = _undo(port, journal.result)
        sys.stderr.write(f"dynswim: bus setup: interrupted after the change{undo}\n")
    elif journal.refused is not None:
        exc = journal.refused
        sys.stderr.write(f"dynswim: bus setup: interrupted; {exc}; "
                         f"{exc.changed or 'nothing changed'}{_undo(port, exc)}\n")  # fmt: skip
    elif not journal.writing:
        sys.stderr.write("dynswim: bus setup: interrupted before anything was written; "
                         "nothing changed\n")  # fmt: skip
    else:  # only where no critical section held the stop request
        sys.stderr.write("dynswim: bus setup: interrupted while writing to the servo; "
                         f"`dynswim bus scan --port {port}` says where it is\n")  # fmt: skip
    return EXIT_INTERRUPTED


def _say_setup(port: str, r: SetupResult, json_out: bool) -> None:
    """Print what ``bus setup`` changed (a JSON object with ``json_out``)."""
    from firmware_bridge.bus_rates import rate_text

    if json_out:
        sys.stdout.write(json.dumps({"port": port, "model": r.model, "old_id": r.old_id,
                                     "old_baudrate": r.old_baudrate, "id": r.new_id,
                                     "baudrate": r.new_baudrate,
                                     "interrupted": r.interrupted}) + "\n")  # fmt: skip
        sys.stdout.flush()
        return
    changes = [
        f"id {r.old_id} -> {r.new_id}" if r.old_id != r.new_id else f"id {r.new_id} (kept)",
        f"{rate_text(r.old_baudrate)} -> {rate_text(r.new_baudrate)}"
        if r.old_baudrate != r.new_baudrate
        else f"{rate_text(r.new_baudrate)} (kept)",
    ]
    print(f"{r.model} on {port}: {', '.join(changes)}; it answers at id {r.new_id}, "
          f"{rate_text(r.new_baudrate)}", flush=True)  # fmt: skip


def _warn_rate(rate: int, bus: Bus | None, robot: str) -> None:
    """Say on stderr when the servo is about to get a rate its robot's config will not find
    it at: not ``bus.baudrate`` (with --robot), or one no config takes."""
    from firmware_bridge.bus_rates import CONFIG_RATES, rate_text

    if bus is not None and rate != bus.baudrate:
        sys.stderr.write(f"warning: {rate_text(rate)} is not {robot}'s bus.baudrate "
                         f"({rate_text(bus.baudrate)}): its config will not find this servo "
                         "until they match\n")  # fmt: skip
    elif bus is None and rate not in CONFIG_RATES:
        sys.stderr.write(f"warning: no robot config takes {rate_text(rate)} (bus.baudrate: "
                         f"{', '.join(map(str, CONFIG_RATES))})\n")  # fmt: skip
