"""``bus setup``: the one servo connected given its id and baud rate (from ``--id`` and
``--baud``, or a robot config's hinge), the change held against stop requests, and what is
true afterwards said (with the command that undoes it)."""

from __future__ import annotations

import json
import sys
from dataclasses import dataclass

from controller.app.backends import require_bus
from controller.app.chores import EXIT_INTERRUPTED
from controller.app.chores.ports import adapter_ports, given_port
from controller.app.signals import interrupts_held
from controller.config.assets import find
from controller.config.schema import Bus, load_config
from controller.errors import HardwareFault, InputError
from firmware_bridge import bus_setup
from firmware_bridge.bus_journal import SetupJournal, SetupRefused, SetupResult, undo_command
from firmware_bridge.bus_rates import ALL_RATES, CONFIG_RATES, rate_text

MAX_ID = 252  # 253-255 are reserved or broadcast (e-manual)


@dataclass(frozen=True)
class SetupTarget:
    """What ``bus setup`` gives the servo on ``port``: ``new_id``, ``rate`` (bps; None: keep
    its own), checked to be ``model`` (None: any); ``bus`` and ``robot`` of the config that
    named them (None, "": none)."""

    port: str
    new_id: int
    rate: int | None
    model: str | None = None
    bus: Bus | None = None
    robot: str = ""


def setup_target(
    port: str | None,
    new_id: int | None,
    rate: int | None,
    robot_file: str | None,
    overrides: tuple[str, ...],
    joint: str | None,
) -> SetupTarget:
    """The target of ``--port``, ``--id``, ``--baud``, ``--robot``, ``--set`` and ``--joint``;
    InputError (naming the field: port, id, baud, robot, overrides, joint) for what does not
    fit, before any port is opened."""
    model = None
    bus: Bus | None = None
    robot = ""
    if joint is not None and robot_file is None:
        raise InputError("argument", "joint", "needs `robot` (the config that names it)")
    if overrides and robot_file is None:
        raise InputError("argument", "overrides", "needs `robot` (the config it changes)")
    if robot_file is not None:
        path = find("config", robot_file, "robot")
        # ids, rate and models only: a zero-offset file (even a bad one) is not used here
        config = load_config(path, overrides, zero=False)
        bus = require_bus(config, str(path))
        robot = config.robot.name
        servos = {h.name: h.servo for h in config.robot.hinges if h.servo is not None}
        owners = {s.id: name for name, s in servos.items()}
        if joint is not None:
            if joint not in servos:
                raise InputError("argument", "joint", f"{config.robot.name} has no hinge "
                                 f"{joint!r} (one of {', '.join(servos)})")  # fmt: skip
            joint_id = servos[joint].id
            if new_id is not None and new_id != joint_id:
                raise InputError("argument", "id", f"id {new_id} is not {joint}'s: the "
                                 f"config gives it id {joint_id}"
                                 + (f" (id {new_id} is {owners[new_id]}'s)"
                                    if new_id in owners else ""))  # fmt: skip
            new_id = joint_id
        elif new_id is not None and new_id not in owners:
            raise InputError("argument", "id", f"{config.robot.name}'s config has no servo "
                             f"with id {new_id} (ids {min(owners)}-{max(owners)})")  # fmt: skip
        if new_id is not None:
            model = servos[owners[new_id]].model
        rate = bus.baudrate if rate is None else rate
    if new_id is None:
        raise InputError("argument", "id", "give the id (or `robot` and `joint`)")
    if not 0 <= new_id <= MAX_ID:
        raise InputError("argument", "id", f"{new_id} is not a servo id (0-{MAX_ID})")
    if rate is not None and rate not in ALL_RATES:
        raise InputError("argument", "baud", f"{rate} is not a rate an X-series servo takes "
                         f"({', '.join(map(str, ALL_RATES))})")  # fmt: skip
    chosen = given_port(port)
    if chosen is None:
        ports = adapter_ports("bus setup")
        if len(ports) > 1:
            raise InputError("argument", "port", f"{len(ports)} adapters found "
                             f"({', '.join(ports)}): say which")  # fmt: skip
        chosen = ports[0]
    return SetupTarget(chosen, new_id, rate, model, bus, robot)


def set_up(target: SetupTarget, json_out: bool) -> int:
    """Give the one servo on the port its id and baud rate, say what changed (a JSON object
    with ``json_out``); exit 1 if it cannot (none or several answer, it does not take the
    change), 130 when a stop request ended it (saying what is true then)."""
    port = target.port
    if target.rate is not None:
        _warn_rate(target.rate, target.bus, target.robot)
    journal = SetupJournal()
    try:
        r = bus_setup.setup_servo(port, target.new_id, target.rate, target.model,
                                  hold=interrupts_held, journal=journal)  # fmt: skip
    except SetupRefused as exc:
        stopped = "; a stop request came meanwhile, it waited" if exc.interrupted else ""
        sys.stderr.write(f"dynswim: bus setup: {exc}; {exc.changed or 'nothing changed'}"
                         f"{undo_command(port, exc)}{stopped}\n")  # fmt: skip
        return 1
    except HardwareFault as exc:
        sys.stderr.write(f"dynswim: bus setup: {exc} (`dynswim bus scan` says where the servo "
                         "answers now)\n")  # fmt: skip
        return 1
    except KeyboardInterrupt:
        return _setup_interrupted(port, journal, json_out)
    _say_setup(port, r, json_out)
    if r.interrupted:
        sys.stderr.write("dynswim: bus setup: interrupted; the change was finished and "
                         f"confirmed first{undo_command(port, r)}\n")  # fmt: skip
        return EXIT_INTERRUPTED
    return 0


def _setup_interrupted(port: str, journal: SetupJournal, json_out: bool) -> int:
    """What to say when a stop request ended ``bus setup``: the outcome, if the change had
    been made (the request came after it), else that nothing was written."""
    if journal.result is not None:
        _say_setup(port, journal.result, json_out)
        undo = undo_command(port, journal.result)
        sys.stderr.write(f"dynswim: bus setup: interrupted after the change{undo}\n")
    elif journal.refused is not None:
        exc = journal.refused
        undo = undo_command(port, exc)
        sys.stderr.write(f"dynswim: bus setup: interrupted; {exc}; "
                         f"{exc.changed or 'nothing changed'}{undo}\n")  # fmt: skip
    elif not journal.writing:
        sys.stderr.write("dynswim: bus setup: interrupted before anything was written; "
                         "nothing changed\n")  # fmt: skip
    else:  # only where no critical section held the stop request
        sys.stderr.write("dynswim: bus setup: interrupted while writing to the servo; "
                         f"`dynswim bus scan --port {port}` says where it is\n")  # fmt: skip
    return EXIT_INTERRUPTED


def _say_setup(port: str, r: SetupResult, json_out: bool) -> None:
    """Print what ``bus setup`` changed (a JSON object with ``json_out``)."""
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
    """Say on stderr when the servo is about to get a rate (bps) its robot's config will not
    find it at: not ``bus.baudrate`` (with --robot), or one no config takes."""
    if bus is not None and rate != bus.baudrate:
        sys.stderr.write(f"warning: {rate_text(rate)} is not {robot}'s bus.baudrate "
                         f"({rate_text(bus.baudrate)}): its config will not find this servo "
                         "until they match\n")  # fmt: skip
    elif bus is None and rate not in CONFIG_RATES:
        sys.stderr.write(f"warning: no robot config takes {rate_text(rate)} (bus.baudrate: "
                         f"{', '.join(map(str, CONFIG_RATES))})\n")  # fmt: skip
