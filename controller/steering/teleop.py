"""Interactive steering, the paper's hotkeys: keys nudge a target that rides ahead of the
swimmer, and each nudge relaxes back over ``steering.relax_s``, so a tap turns a little and
levels off while a held key (its auto-repeat) keeps turning."""

from __future__ import annotations

import math
import os
import select
import sys
import time
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from controller.config.schema import Steering
from controller.errors import InputError
from controller.interfaces import F64, BodyPose
from controller.steering.primitives import PRIMITIVES
from controller.steering.trajectory import Calibration, Waypoint, WaypointPilot

# key name -> (lateral m to the left, vertical m up, roll deg left side up) per press
NUDGES: dict[str, tuple[float, float, float]] = {
    "left": (1.0, 0.0, 0.0),
    "right": (-1.0, 0.0, 0.0),
    "up": (0.0, 1.0, 0.0),
    "down": (0.0, -1.0, 0.0),
    "roll-left": (0.0, 0.0, 1.0),
    "roll-right": (0.0, 0.0, -1.0),
}
KEY_NAMES = (*NUDGES, "quit")
REPEAT_HZ = 30.0  # a held key's auto-repeat, as terminals send it
MAX_PRESSES = 1_000_000  # a key script longer than this is a mistake (a day of held key is 2.6 M)
# terminal bytes -> key: arrows (ESC [ A..D), WASD, Q/E roll, X or Ctrl-D quit
TERMINAL_KEYS = {
    b"\x1b[D": "left", b"\x1b[C": "right", b"\x1b[A": "up", b"\x1b[B": "down",
    b"a": "left", b"d": "right", b"w": "up", b"s": "down",
    b"q": "roll-left", b"e": "roll-right", b"x": "quit", b"\x04": "quit",
}  # fmt: skip


class KeySource(Protocol):
    """Where key presses come from: a script (tests, rehearsals) or the terminal."""

    def poll(self, t: float) -> list[str]:
        """Key presses due by run time ``t`` (s), oldest first; never blocks."""

    def close(self) -> None:
        """Release the keyboard (restore the terminal)."""


@dataclass(frozen=True)
class ScriptedKey:
    """One scripted press at ``t`` (s), or a key held from ``t`` to ``until`` (repeats)."""

    t: float
    key: str
    until: float | None = None

    def times(self) -> Iterator[float]:
        """The run times (s) of its presses."""
        if self.until is None:
            yield self.t
            return
        n = math.floor((self.until - self.t) * REPEAT_HZ + 1e-9) + 1
        for i in range(n):
            yield self.t + i / REPEAT_HZ


def parse_keys(text: str, source: str = "argument", key: str = "--keys") -> list[ScriptedKey]:
    """``T:KEY`` (a tap at T s) or ``T1-T2:KEY`` (held), separated by spaces or commas."""
    out = []
    for item in text.replace(",", " ").split():
        when, sep, name = item.partition(":")
        if not sep or name not in KEY_NAMES:
            raise InputError(source, key, f"{item!r}: expected T:KEY or T1-T2:KEY, KEY one of "
                             f"{', '.join(KEY_NAMES)}")  # fmt: skip
        start, dash, end = when.partition("-")
        try:
            t0, t1 = float(start), float(end) if dash else None
        except ValueError:
            raise InputError(source, key, f"{item!r}: times must be numbers (s)") from None
        if not (math.isfinite(t0) and t0 >= 0) or (t1 is not None and not
                                                    (math.isfinite(t1) and t1 >= t0)):  # fmt: skip
            raise InputError(source, key, f"{item!r}: times must be finite, >= 0, in order")
        out.append(ScriptedKey(t0, name, t1))
    if not out:
        raise InputError(source, key, "no keys")
    presses = sum(1 if k.until is None else (k.until - k.t) * REPEAT_HZ + 1 for k in out)
    if presses > MAX_PRESSES:
        raise InputError(source, key, f"{presses:.0f} presses: at most {MAX_PRESSES} (held "
                         f"keys repeat {REPEAT_HZ:g} times a second)")  # fmt: skip
    return out


class ScriptedKeys:
    """Presses at fixed run times."""

    def __init__(self, keys: list[ScriptedKey]) -> None:
        self._due = sorted((t, k.key) for k in keys for t in k.times())
        self._next = 0

    def poll(self, t: float) -> list[str]:
        """Presses due by ``t``."""
        out = []
        while self._next < len(self._due) and self._due[self._next][0] <= t + 1e-9:
            out.append(self._due[self._next][1])
            self._next += 1
        return out

    def close(self) -> None:
        """Nothing to release."""


class TerminalKeys:
    """Keys from the terminal on stdin, read without waiting for Enter or echoing."""

    def __init__(self) -> None:
        import termios
        import tty

        if not sys.stdin.isatty():
            raise InputError("argument", "--keys", "stdin is not a terminal: give --keys")
        self._fd = sys.stdin.fileno()
        self._saved = termios.tcgetattr(self._fd)
        tty.setcbreak(self._fd)
        self._buffer = b""

    def poll(self, t: float) -> list[str]:
        """Presses typed since the last poll."""
        while select.select([self._fd], [], [], 0.0)[0]:
            chunk = os.read(self._fd, 64)
            if not chunk:
                break
            self._buffer += chunk
        out = []
        while self._buffer:
            for seq, name in TERMINAL_KEYS.items():
                if self._buffer.startswith(seq):
                    out.append(name)
                    self._buffer = self._buffer[len(seq) :]
                    break
            else:
                if self._buffer.startswith(b"\x1b") and len(self._buffer) < 3:
                    break  # the rest of an arrow's escape sequence is on its way
                self._buffer = self._buffer[1:]  # a key with no meaning here
        return out

    def close(self) -> None:
        """Restore the terminal's mode."""
        import termios

        termios.tcsetattr(self._fd, termios.TCSADRAIN, self._saved)


class TeleopPilot(WaypointPilot):
    """Steers toward a target ``lead_m`` ahead along the travel direction, at the swimmer's
    depth, displaced by the keys' nudges (``step_m`` per press, at most ``2 lead_m``; roll
    ``step_deg`` per press, at most 60 deg), each decaying with time constant relax_s / 3."""

    def __init__(
        self,
        keys: KeySource,
        calibration: Calibration,
        steering: Steering,
        window_s: float,
        lead_m: float = 3.0,
        step_m: float = 1.0,
        step_deg: float = 10.0,
        pace: bool = False,
        status: Callable[[str], None] | None = None,
    ) -> None:
        super().__init__([Waypoint(np.zeros(3), 0.0)], calibration, steering, window_s)
        self.go_around = False  # a held key circles on purpose
        self.keys = keys
        self.lead_m, self.step_m, self.step_deg = lead_m, step_m, step_deg
        self.offset = np.zeros(3)  # lateral (m, + left), vertical (m, + up), roll (deg)
        self.presses = 0
        self.pace = pace
        self.status = status
        self._target = np.full(3, math.nan)
        self._last_t: float | None = None
        self._wall0: float | None = None
        self._run0 = 0.0
        self._last_status = -math.inf
        self._pose: BodyPose | None = None
        # the bus backend's counters so far (cycles, errors, missed_periods, ...), or None
        self.bus: Callable[[], Mapping[str, Any]] | None = None
        self._bus_last: tuple[float, float] | None = None  # (cycles, mean ms) last shown

    def target(self) -> F64:
        """The nudged target (m, world)."""
        return self._target

    def update(self, pose: BodyPose, t: float) -> F64:
        """Read keys, relax the nudges, steer; hold real time when pacing."""
        if self.pace:
            self._hold_real_time(t)
        dt = 0.0 if self._last_t is None else t - self._last_t
        self._last_t = t
        self.offset *= math.exp(-dt / (self.steering.relax_s / 3.0))
        limits = np.array([2.0 * self.lead_m, 2.0 * self.lead_m, 60.0])
        for key in self.keys.poll(t):
            if key == "quit":
                self.done = True
                continue
            self.presses += 1
            step = np.array(NUDGES[key]) * [self.step_m, self.step_m, self.step_deg]
            self.offset = np.clip(self.offset + step, -limits, limits)
        self.roll_offset = math.radians(float(self.offset[2]))
        self._pose = pose
        k = super().update(pose, t) if not self.done else np.zeros(len(PRIMITIVES))
        if self.status is not None and time.monotonic() - self._last_status >= 0.25:
            self._last_status = time.monotonic()
            self.status(self.status_line(t, k))
        return k

    def _place_target(self, com: F64, forward: F64, t: float) -> None:
        h = np.array([forward[0], forward[1], 0.0])
        n = float(np.linalg.norm(h))
        h = h / n if n > 1e-6 else np.array([1.0, 0.0, 0.0])
        left = np.array([-h[1], h[0], 0.0])
        up = np.array([0.0, 0.0, 1.0])
        self._target = com + self.lead_m * h + self.offset[0] * left + self.offset[1] * up

    def _reached(self, com: F64, t: float) -> bool:
        return False  # the target rides ahead: never reached

    def _hold_real_time(self, t: float) -> None:
        now = time.monotonic()
        if self._wall0 is None:
            self._wall0, self._run0 = now, t
            return
        ahead = (t - self._run0) - (now - self._wall0)
        if ahead > 0:
            time.sleep(ahead)

    def status_line(self, t: float, k: F64) -> str:
        """One line for a person at the tank: time, speed, heading, depth, nudges, k, and
        on a bus backend the bus's health."""
        p = self._pose
        heading = math.degrees(p.heading) if p is not None else math.nan
        depth = float(p.com[2]) if p is not None else math.nan
        speed = self.current_speed()
        ks = " ".join(f"{n} {v:.2f}" for n, v in zip(PRIMITIVES, k, strict=True) if v > 0.005)
        line = (f"t {t:6.1f} s  speed {speed:4.2f} m/s  heading {heading:6.1f} deg  depth "
                f"{depth:5.2f} m  target {self.offset[0]:+4.1f} m left {self.offset[1]:+4.1f} "
                f"m up roll {self.offset[2]:+3.0f} deg  k {ks or '-'}")  # fmt: skip
        return line if self.bus is None else f"{line}  {self.bus_status()}"

    def bus_status(self) -> str:
        """``bus 0.82 ms, 0 errors, 0 failed, 0 missed``: the mean cycle time (ms) since the
        last status line (the run's so far on the first), errors, failed cycles and control
        periods missed over the run."""
        assert self.bus is not None
        b = self.bus()
        cycles, mean = float(b.get("cycles", 0)), float(b.get("mean_cycle_ms", math.nan))
        recent = mean
        if self._bus_last is not None and cycles > self._bus_last[0]:
            c0, m0 = self._bus_last
            recent = (cycles * mean - c0 * m0) / (cycles - c0)
        self._bus_last = (cycles, mean)
        errors, failed = b.get("errors", 0), b.get("failed_cycles", 0)
        return (f"bus {recent:.2f} ms, {errors} errors, {failed} failed, "
                f"{b.get('missed_periods', 0)} missed")  # fmt: skip


# GLFW key codes (what MuJoCo's viewer passes to a key callback) -> key
VIEWER_KEYS = {
    263: "left", 262: "right", 265: "up", 264: "down",
    65: "left", 68: "right", 87: "up", 83: "down",
    81: "roll-left", 69: "roll-right", 88: "quit",
}  # fmt: skip
VIEWER_FPS = 30.0


class ViewerKeys:
    """MuJoCo's passive viewer (``mujoco.viewer.launch_passive``) showing the twin live, its
    key presses steering; closing the window quits. ``view`` is the rig's (model, data,
    lock): the lock is held while the viewer copies the state."""

    def __init__(self) -> None:
        import queue

        self._queue: queue.SimpleQueue[str] = queue.SimpleQueue()
        self._viewer: Any = None
        self._lock: Any = None
        self._last_sync = -math.inf

    def attach(self, view: tuple[Any, Any, Any] | None) -> None:
        """Open the window on the rig's model and data (InputError without a display)."""
        if view is None:
            raise InputError("argument", "--viewer", "needs the twin (--backend twin or mock)")
        if not os.environ.get("DISPLAY") and not os.environ.get("WAYLAND_DISPLAY"):
            raise InputError("argument", "--viewer", "no display (DISPLAY is not set)")
        import mujoco.viewer

        model, data, self._lock = view
        self._viewer = mujoco.viewer.launch_passive(
            model, data, key_callback=self._key, show_left_ui=False, show_right_ui=False
        )

    def _key(self, keycode: int) -> None:
        name = VIEWER_KEYS.get(keycode)
        if name is not None:
            self._queue.put(name)

    def poll(self, t: float) -> list[str]:
        """Presses since the last poll; redraws the window at most 30 times a second."""
        out = []
        while not self._queue.empty():
            out.append(self._queue.get())
        v = self._viewer
        if v is not None:
            if not v.is_running():
                out.append("quit")
            elif time.monotonic() - self._last_sync >= 1.0 / VIEWER_FPS:
                self._last_sync = time.monotonic()
                with self._lock:
                    v.sync()
        return out

    def close(self) -> None:
        """Close the window."""
        if self._viewer is not None:
            self._viewer.close()
            deadline = time.monotonic() + 2.0
            while self._viewer.is_running() and time.monotonic() < deadline:
                time.sleep(0.01)
            time.sleep(0.5)  # the viewer's render thread lets go of the GL context
            self._viewer = None


class LiveViewer:
    """A probe (no telemetry columns) that shows the run in MuJoCo's passive viewer: redrawn
    at most 30 times a second, the twin held to real time when ``pace``; closing the window
    stops the run as an interrupt would (torque off, the summary kept)."""

    columns: tuple[str, ...] = ()

    def __init__(self, view: tuple[Any, Any, Any] | None, pace: bool) -> None:
        self.keys = ViewerKeys()
        self.keys.attach(view)
        self.pace = pace
        self._wall0: float | None = None
        self._run0 = 0.0
        self._data = None if view is None else view[1]

    def sample(self) -> list[float]:
        """Redraw, hold real time; KeyboardInterrupt once the window is closed."""
        t = float(self._data.time) if self._data is not None else 0.0
        if "quit" in self.keys.poll(t):
            raise KeyboardInterrupt("the viewer was closed")
        if self.pace:
            now = time.monotonic()
            if self._wall0 is None:
                self._wall0, self._run0 = now, t
            elif (ahead := (t - self._run0) - (now - self._wall0)) > 0:
                time.sleep(ahead)
        return []

    def close(self) -> None:
        """Close the window."""
        self.keys.close()
