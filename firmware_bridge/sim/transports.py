"""Ways to reach a :class:`VirtualBus`: a pseudo-terminal for any Dynamixel client, and an
in-process port for the official SDK in fast unit tests."""

from __future__ import annotations

import array
import contextlib
import fcntl
import os
import select
import termios
import threading
import time
import tty
from collections.abc import Callable
from typing import Any

from dynamixel_sdk import PortHandler

from firmware_bridge.port import port_holders
from firmware_bridge.sim.virtual_bus import Plant, VirtualBus

# termios speed constant -> bits per second, for the rates this platform defines
_SPEEDS = {
    getattr(termios, n): int(n[1:]) for n in dir(termios) if n[:1] == "B" and n[1:].isdigit()
}
TIOCGEXCL = 0x80045440  # Linux's _IOR('T', 0x40, int): is TIOCEXCL set? (not in termios)
STALE_CHECK_S = 0.5  # s between checks for a TIOCEXCL left by a client that was killed


_BOTHER = 0o010000  # Linux: "the speed is in c_ospeed" (how pyserial sets a custom rate)
_TCGETS2 = 0x802C542A  # Linux ioctl: read struct termios2


def _custom_speed(fd: int) -> int | None:
    """The custom output speed (bps) set on terminal ``fd``, Linux only (None elsewhere)."""
    import array
    import fcntl

    buf = array.array("i", [0] * 64)
    try:
        fcntl.ioctl(fd, _TCGETS2, buf)
    except OSError:
        return None
    return int(buf[10])  # c_ospeed, after c_iflag..c_lflag, c_line, c_cc[19] and c_ispeed


class PtyServer:
    """Serves ``bus`` on a pseudo-terminal: clients open :attr:`device` like a USB adapter.

    A reader thread answers packets; a clock thread runs the plant and the servos' firmware
    every ``period_s``. The servos hear the host only at their own baud rate, as the line
    speed the client set on the terminal tells.

    The server keeps the terminal's client end open too (to read its line speed), so the
    terminal outlives its clients: a client that set ``TIOCEXCL`` and was killed before it
    could clear it would leave every later open refused (EBUSY, for anyone but root). While
    the line is idle the server clears such a flag once no process holds the device's lock,
    as a USB adapter's last close does.
    """

    def __init__(
        self,
        bus: VirtualBus,
        plant: Plant | None = None,
        period_s: float = 0.001,
        thread_setup: Callable[[], object] | None = None,
    ):
        # thread_setup runs first in each serving thread: the composition passes the app's
        # raise_priority (the servos answer at once, whatever else the host runs); the
        # bridge's packages sit below the app and do not import it
        self.thread_setup = thread_setup or (lambda: None)
        self.bus = bus
        self.plant = plant
        self.period_s = period_s
        self._master, self._slave = os.openpty()
        tty.setraw(self._slave)
        self.device = os.ttyname(self._slave)
        self._stop = threading.Event()
        self._threads = [
            threading.Thread(target=self._serve, name="pty-bus", daemon=True),
            threading.Thread(target=self._clock, name="bus-clock", daemon=True),
        ]
        self.error: BaseException | None = None
        self._stale_checked = 0.0

    def start(self) -> PtyServer:
        """Start serving; returns self."""
        for t in self._threads:
            t.start()
        return self

    def stop(self) -> None:
        """Stop the threads and close the terminal."""
        self._stop.set()
        for t in self._threads:
            if t.is_alive() and t is not threading.current_thread():
                t.join(timeout=2.0)
        for fd in (self._master, self._slave):
            with contextlib.suppress(OSError):
                os.close(fd)

    def __enter__(self) -> PtyServer:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.stop()

    def line_speed(self) -> int | None:
        """The baud rate the client set on the terminal (None if unknown)."""
        try:
            speed = termios.tcgetattr(self._slave)[4]
        except termios.error:
            return None
        if speed == _BOTHER:  # a custom rate (4.5 Mbps): Linux keeps it in termios2
            return _custom_speed(self._slave)
        return _SPEEDS.get(speed)

    def _serve(self) -> None:
        self.thread_setup()
        try:
            while not self._stop.is_set():
                ready, _, _ = select.select([self._master], [], [], 0.05)
                if not ready:
                    self._clear_stale_exclusive()
                    continue
                try:
                    data = os.read(self._master, 4096)
                except OSError:
                    time.sleep(0.01)  # no client has the terminal open
                    continue
                reply = self.bus.handle(data, self.line_speed())
                if reply:
                    if self.bus.reply_delay_s > 0:
                        time.sleep(self.bus.reply_delay_s)
                    os.write(self._master, reply)
        except BaseException as exc:
            self.error = exc

    def _clear_stale_exclusive(self) -> None:
        """Clear ``TIOCEXCL`` if it is set and no process holds the device's lock (its
        holder died without clearing it); at most once per :data:`STALE_CHECK_S`."""
        now = time.monotonic()
        if now - self._stale_checked < STALE_CHECK_S:
            return
        self._stale_checked = now
        if self.is_exclusive() and not port_holders(self.device):
            with contextlib.suppress(OSError):  # closed under us: stopping
                fcntl.ioctl(self._slave, termios.TIOCNXCL)

    def is_exclusive(self) -> bool:
        """Whether ``TIOCEXCL`` is set on the terminal (False where that cannot be read: no
        TIOCGEXCL on this system, or the terminal is closed)."""
        flag = array.array("i", [0])
        try:
            fcntl.ioctl(self._slave, TIOCGEXCL, flag)
        except OSError:
            return False
        return bool(flag[0])

    def _clock(self) -> None:
        self.thread_setup()
        try:
            next_t = time.monotonic()
            while not self._stop.is_set():
                # bytes the serving thread has not read yet reached the servos' wire: a
                # host that sent them is not silent, however late this process reads them
                waiting = bool(select.select([self._master], [], [], 0.0)[0])
                self.bus.tick(self.plant, waiting)
                next_t += self.period_s
                delay = next_t - time.monotonic()
                if delay > 0:
                    time.sleep(delay)
                else:
                    next_t = time.monotonic()
        except BaseException as exc:
            self.error = exc


class InProcessPort(PortHandler):  # type: ignore[misc]
    """A ``dynamixel_sdk.PortHandler`` wired straight to a bus, no serial device.

    The bus's firmware (watchdog, plant) runs on every write, on the bus clock. Replies
    become readable after the bus's reply delay, as on a wire.
    """

    def __init__(self, bus: VirtualBus, plant: Plant | None = None) -> None:
        super().__init__("inprocess")
        self.bus = bus
        self.plant = plant
        self._rx = bytearray()
        self._pending: list[tuple[float, bytes]] = []

    def _arrived(self) -> None:
        now = time.monotonic()
        while self._pending and self._pending[0][0] <= now:
            self._rx += self._pending.pop(0)[1]

    def getCFlagBaud(self, baudrate: int) -> int:  # noqa: N802 - SDK name
        """The SDK's rates and 4.5 Mbps (X-series Baud Rate 7), as the bridge's port."""
        return baudrate if baudrate == 4_500_000 else int(super().getCFlagBaud(baudrate))

    def setupPort(self, cflag_baud: Any) -> bool:  # noqa: N802 - SDK name
        """Nothing to open."""
        self.is_open = True
        self.tx_time_per_byte = (1000.0 / self.baudrate) * 10.0
        return True

    def closePort(self) -> None:  # noqa: N802 - SDK name
        """Nothing to close."""
        self.is_open = False

    def clearPort(self) -> None:  # noqa: N802 - SDK name
        """Drop unread replies (those still on the wire arrive later, as on a real bus)."""
        self._rx.clear()

    def getBytesAvailable(self) -> int:  # noqa: N802 - SDK name
        """Bytes waiting."""
        self._arrived()
        return len(self._rx)

    def readPort(self, length: int) -> bytes:  # noqa: N802 - SDK name
        """Up to ``length`` waiting bytes."""
        self._arrived()
        out = bytes(self._rx[:length])
        del self._rx[:length]
        return out

    def writePort(self, packet: Any) -> int:  # noqa: N802 - SDK name
        """Send a packet; the replies are waiting at once."""
        data = bytes(packet)
        self.bus.tick(self.plant)
        reply = self.bus.handle(data, self.baudrate)
        if reply:
            self._pending.append((time.monotonic() + self.bus.reply_delay_s, reply))
            self._arrived()
        return len(data)
