"""The serial port to a Dynamixel bus: the SDK's port opened exclusively with reply timeouts
from the measured USB latency timer, opening and probing a port by name with the reason and
fix when it fails (a busy port names the process that holds it), and the FTDI latency timer
itself."""

from __future__ import annotations

import contextlib
import errno
import fcntl
import os
import select
import termios
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import serial
from dynamixel_sdk import PortHandler
from serial.tools.list_ports import comports

from controller.errors import InputError
from firmware_bridge.sdk import Port

MAX_BAUD = 4_500_000  # bps: X-series Baud Rate 7, not in the SDK's list of rates
DEFAULT_LATENCY_MS = 16.0  # what the SDK assumes when the USB latency timer is unknown
USB_SERIAL_SYSFS = Path("/sys/bus/usb-serial/devices")
PROC = Path("/proc")  # the kernel's lock table (locks) and every process's open files (N/fd)
FTDI_VID = 0x0403  # FTDI: the U2D2's chip and most RS-485 adapters for Dynamixel
# FT232H (the U2D2), FT232R, FT2232, FT4232, FT231X
FTDI_PIDS = (0x6014, 0x6001, 0x6010, 0x6011, 0x6015)


@dataclass(frozen=True)
class Adapter:
    """A USB serial adapter that may have a Dynamixel bus on it."""

    device: str  # e.g. /dev/ttyUSB0
    description: str  # what the USB descriptor calls it, e.g. "USB <-> Serial Converter"
    serial_number: str


def find_adapters(
    list_ports: Callable[[], Iterable[Any]] | None = None,
) -> list[Adapter]:
    """The U2D2 / FTDI adapters plugged in, by device name: ``list_ports`` (default pyserial's
    ``serial.tools.list_ports.comports``) filtered to FTDI's vendor id and its USB-serial
    chips' product ids."""
    ports = (list_ports or comports)()
    found = [
        Adapter(str(p.device), str(p.description or ""), str(p.serial_number or ""))
        for p in ports
        if p.vid == FTDI_VID and p.pid in FTDI_PIDS
    ]
    return sorted(found, key=lambda a: a.device)


class BridgePort(PortHandler):  # type: ignore[misc]
    """The SDK's port with these changes:

    - the device is opened exclusively: an advisory ``flock`` (pyserial's ``exclusive``,
      taken before anything about the port is changed), then ``TIOCEXCL`` (further opens of
      the tty fail with EBUSY, whatever the program; the flag is cleared again on close). A
      second dynswim on a port in use is refused before it sends a byte, instead of writing
      torque-off into a running swim; and the lock is kept while the baud rate changes (the
      SDK closes and reopens the device for that);
    - reply timeouts from the measured USB latency timer instead of the SDK's fixed 16 ms,
      so a lost reply costs a few ms, not 34;
    - a read with nothing waiting sleeps in ``select`` until bytes arrive or the reply
      timeout ends, instead of the SDK's busy loop (which burns a core while it waits);
    - it takes 4.5 Mbps too (X-series Baud Rate 7), which the SDK's list of rates lacks.
    """

    latency_ms: float = DEFAULT_LATENCY_MS

    def getCFlagBaud(self, baudrate: int) -> int:  # noqa: N802 - SDK name
        """The SDK's rates and 4.5 Mbps, which X-series servos take (Baud Rate 7) and the
        SDK's list lacks; pyserial sets it as a custom rate."""
        return baudrate if baudrate == MAX_BAUD else int(super().getCFlagBaud(baudrate))

    def setupPort(self, cflag_baud: int) -> bool:  # noqa: N802 - SDK name
        """The SDK's ``setupPort``, opening the device exclusively; on a port already open,
        only the baud rate changes (the device stays open and locked)."""
        if self.is_open:  # type: ignore[has-type]
            self.ser.baudrate = self.baudrate  # type: ignore[has-type]
        else:
            self.ser = serial.Serial(
                port=self.port_name,
                baudrate=self.baudrate,
                bytesize=serial.EIGHTBITS,
                timeout=0,
                exclusive=True,
            )
            # ours now (the flock is won): keep other programs from opening the tty at all
            with contextlib.suppress(OSError):  # not a tty (a test's file): the flock remains
                fcntl.ioctl(self.ser.fileno(), termios.TIOCEXCL)
            self.is_open = True
        self.ser.reset_input_buffer()
        self.tx_time_per_byte = (1000.0 / self.baudrate) * 10.0
        return True

    def closePort(self) -> None:  # noqa: N802 - SDK name
        """Clear ``TIOCEXCL`` (a tty that stays open elsewhere, e.g. a pty's other end, keeps
        the flag past our close and would refuse every later open), then close."""
        if self.ser is not None and self.ser.is_open:
            with contextlib.suppress(OSError):
                fcntl.ioctl(self.ser.fileno(), termios.TIOCNXCL)
        super().closePort()

    def setPacketTimeout(self, packet_length: int) -> None:  # noqa: N802 - SDK name
        """Timeout (ms) for a reply of ``packet_length`` bytes."""
        self.packet_start_time = self.getCurrentTime()
        self.packet_timeout = self.tx_time_per_byte * packet_length + reply_wait_ms(self.latency_ms)

    def readPort(self, length: int) -> bytes:  # noqa: N802 - SDK name
        """Up to ``length`` bytes; waits (without spinning) until some arrive or time is up."""
        ser = self.ser
        if ser.in_waiting == 0:
            remaining_ms = self.packet_timeout - self.getTimeSinceStart()
            if remaining_ms > 0:
                select.select([ser.fileno()], [], [], remaining_ms / 1000.0)
        data: bytes = ser.read(min(length, ser.in_waiting)) if ser.in_waiting else b""
        return data


def open_port(name: str, baudrate: int, port: Port | None = None) -> Port:
    """Open ``name`` at ``baudrate`` (``port``: an already made port object to open instead,
    e.g. an in-process one); bad ports raise InputError with the reason and fix."""
    p: Port = port if port is not None else BridgePort(name)
    try:
        ok = p.openPort() and p.setBaudRate(baudrate)
    except OSError as exc:  # serial.SerialException is an OSError too
        raise InputError(name, "port", _port_problem(name, exc)) from None
    if not ok:
        raise InputError(name, "baudrate", f"the port does not take {baudrate} baud")
    return p


def probe_port(name: str, baudrate: int) -> None:
    """Open and close ``name`` (nothing is sent): InputError now, before a run is logged."""
    open_port(name, baudrate).closePort()


def reply_wait_ms(latency_ms: float) -> float:
    """What a reply may take beyond its bytes' time on the wire, ms: the USB adapter's
    latency timer there and back, and 2 ms (the SDK's margin)."""
    return 2.0 * latency_ms + 2.0


def use_latency_timer(
    port: Port, port_name: str, default_ms: float = DEFAULT_LATENCY_MS
) -> float | None:
    """Read ``port_name``'s USB latency timer (ms, None if it has none) and size the reply
    timeouts of a :class:`BridgePort` from it (from ``default_ms`` if it has none)."""
    latency = latency_timer_ms(port_name)
    if isinstance(port, BridgePort):
        port.latency_ms = latency if latency is not None else default_ms
    return latency


def _port_problem(name: str, exc: BaseException) -> str:
    code = getattr(exc, "errno", None)
    text = str(exc)
    if code == errno.ENOENT or "No such file" in text:
        return "no such device (is the U2D2 plugged in? see `ls /dev/ttyUSB*`)"
    if code == errno.EACCES or "Permission denied" in text:
        return (
            "permission denied (add yourself to the dialout group: sudo usermod -aG dialout $USER)"
        )
    if code == errno.EBUSY or "busy" in text.lower() or "exclusively" in text.lower():
        holders = port_holders(name)
        if not holders:
            return "port busy: another program has it open (close the Dynamixel Wizard?)"
        pids = ", ".join(map(str, holders))
        commands = "; ".join(c for c in map(_command, holders) if c)
        return f"port busy (held by pid {pids}): stop it first" + (
            f" ({commands})" if commands else ""
        )
    return f"cannot open: {text}"


def port_holders(name: str) -> list[int]:
    """The processes (pids) holding device ``name``: the one with an advisory lock on it (the
    kernel's lock table: a dynswim, or any program that locks), else the others that have it
    open (for a program that only set TIOCEXCL). Empty if none is found (it just closed, or
    they are not ours to see)."""
    try:
        st = os.stat(name)
    except OSError:
        return []
    key = f"{os.major(st.st_dev):02x}:{os.minor(st.st_dev):02x}:{st.st_ino}"
    locked: list[int] = []
    with contextlib.suppress(OSError):
        locked = lock_holders((PROC / "locks").read_text(), key)
    me = os.getpid()
    if any(pid > 0 for pid in locked):
        return sorted({pid for pid in locked if pid > 0 and pid != me})
    return _openers(os.path.realpath(name), me)


def lock_holders(locks: str, key: str) -> list[int]:
    """The pids holding a lock on the file ``key`` (``MAJOR:MINOR:INODE``, hex device numbers)
    in ``locks``, the text of ``/proc/locks``. A process blocked waiting for the lock has a
    line of its own marked ``->`` (``1: -> FLOCK ...``, or ``1:  ->FLOCK ...`` deeper in the
    tree of waiters): it does not hold the port and is not named."""
    holders = []
    for line in locks.splitlines():
        _, colon, rest = line.partition(":")
        waiter = "->" in rest
        # KIND ADVISORY|MANDATORY|... MODE PID KEY START END, the waiter's arrow taken out
        fields = rest.replace("->", " ").split()
        if not colon or waiter or len(fields) < 5 or fields[4] != key:
            continue
        with contextlib.suppress(ValueError):
            holders.append(int(fields[3]))
    return holders


def _openers(device: str, me: int) -> list[int]:
    """Pids other than ``me`` with ``device`` open (by their /proc/PID/fd links)."""
    pids = []
    with contextlib.suppress(OSError):
        for entry in PROC.iterdir():
            if not entry.name.isdigit() or int(entry.name) == me:
                continue
            try:
                fds = list((entry / "fd").iterdir())
                if any(os.readlink(fd) == device for fd in fds):
                    pids.append(int(entry.name))
            except OSError:  # gone, or not ours to read
                continue
    return sorted(pids)


def _command(pid: int, width: int = 60) -> str:
    """The command line of ``pid``, cut to ``width`` characters; empty if unreadable."""
    try:
        raw = (PROC / str(pid) / "cmdline").read_bytes()
    except OSError:
        return ""
    words = " ".join(w.decode(errors="replace") for w in raw.split(b"\0") if w)
    if not words:
        return ""
    return words if len(words) <= width else words[: width - 3] + "..."


def latency_timer_ms(port_name: str) -> float | None:
    """The FTDI USB latency timer of ``port_name`` (ms), or None if it has none."""
    try:
        dev = Path(os.path.realpath(port_name)).name
    except OSError:
        return None
    path = USB_SERIAL_SYSFS / dev / "latency_timer"
    try:
        return float(path.read_text().strip())
    except (OSError, ValueError):
        return None


def latency_advice(port_name: str, value: float) -> str:
    """The warning for a latency timer that is not 1 ms, with its fix."""
    dev = Path(os.path.realpath(port_name)).name
    return (
        f"{port_name}: USB latency timer is {value:g} ms, not 1 ms: every bus cycle waits for it. "
        f"Fix: echo 1 | sudo tee {USB_SERIAL_SYSFS / dev / 'latency_timer'}"
    )
