"""The port a ``dynswim bus`` chore talks on: ``--port``, the robot config's ``bus.port``, or
the one U2D2/FTDI adapter plugged in."""

from __future__ import annotations

import os
import sys
from typing import TYPE_CHECKING

from controller.errors import InputError

if TYPE_CHECKING:
    from controller.config.schema import Bus


def given_port(port: str | None) -> str | None:
    """``--port`` as given (None: not given); InputError for an empty one."""
    if port is not None and not port.strip():
        raise InputError("argument", "port", "empty: give a device, e.g. `port` /dev/ttyUSB0")
    return port


def robot_port(port: str | None, bus: Bus, what: str) -> str:
    """The port of a robot's bus: ``--port``; else the config's ``bus.port`` if it exists;
    else the one U2D2/FTDI adapter plugged in (said on stderr); InputError when several
    are. With no adapter either, the config's port (opening it says it is not there)."""
    from firmware_bridge.port import find_adapters

    given = given_port(port)
    if given is not None:
        return given
    if os.path.exists(bus.port):
        return bus.port
    found = [a.device for a in find_adapters()]
    if len(found) > 1:
        raise InputError("argument", "port", f"the config's bus.port {bus.port} does not "
                         f"exist and {len(found)} U2D2/FTDI adapters are plugged in "
                         f"({', '.join(found)}): give `port` for {what}")  # fmt: skip
    if found:
        sys.stderr.write(f"{what}: the config's bus.port {bus.port} does not exist: using the "
                         f"one U2D2/FTDI adapter plugged in, {found[0]}\n")  # fmt: skip
        return found[0]
    return bus.port


def adapter_ports(what: str) -> list[str]:
    """The U2D2/FTDI adapters plugged in, said on stderr; InputError saying how to give
    ``--port`` when there is none. ``what``: the verb, for the message."""
    from firmware_bridge.port import find_adapters

    found = find_adapters()
    if not found:
        raise InputError("argument", "port", f"no U2D2/FTDI USB adapter found for {what} "
                         "(plugged in? `ls /dev/ttyUSB*`): give the port, e.g. "
                         "`port` /dev/ttyUSB0")  # fmt: skip
    for a in found:
        serial = f"serial {a.serial_number}" if a.serial_number else ""
        extra = ", ".join(x for x in (a.description, serial) if x)
        sys.stderr.write(f"found adapter {a.device}{f' ({extra})' if extra else ''}\n")
    return [a.device for a in found]
