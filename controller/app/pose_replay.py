"""A run's body poses played back as motion-capture UDP packets (``dynswim tracker
replay``): each telemetry row (t, com_x/y/z, qw..qz) becomes one ``{"t", "p", "q"}``
datagram, sent at the run's own timing scaled by a speed, so a tank session can be
rehearsed with ``swim --pose-source tracker`` listening (see :mod:`controller.tracker`)."""

from __future__ import annotations

import csv
import json
import math
import socket
import stat
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from controller.errors import InputError
from controller.interfaces import F64
from controller.records.writer import binary_path, recover_csv

POSE_COLUMNS = ("t", "com_x", "com_y", "com_z", "qw", "qx", "qy", "qz")
MAX_WAIT_S = 1.0  # s of wall time between two packets at most: a run's time jump plays as this


def read_poses(run_dir: Path) -> F64:
    """The rows of ``run_dir/telemetry.csv`` (or of the CSV file given) that carry a finite
    pose, as an (N, 8) array of t (s), com x, y, z (m), qw, qx, qy, qz; InputError for a
    missing file, missing columns, unreadable numbers, or fewer than 2 poses."""
    path = run_dir / "telemetry.csv" if run_dir.is_dir() else run_dir
    if run_dir.is_dir():
        _regular(binary_path(path))
        _regular(path)
        recover_csv(path)  # a killed run left only its binary rows
    else:
        _regular(path)
    name = str(path)
    try:
        with path.open(newline="", encoding="utf-8") as f:
            reader = csv.reader(f)
            header = next(reader, None)
            if header is None:
                raise InputError(name, "-", "empty file")
            missing = [c for c in POSE_COLUMNS if c not in header]
            if missing:
                raise InputError(name, missing[0], "missing column (not a dynswim telemetry file?)")
            cols = [header.index(c) for c in POSE_COLUMNS]
            rows: list[list[float]] = []
            for line, row in enumerate(reader, start=2):
                try:
                    rows.append([float(row[c]) for c in cols])
                except (ValueError, IndexError):
                    raise InputError(name, f"line {line}", "not a row of numbers") from None
    except FileNotFoundError:
        where = "no telemetry.csv in the run directory" if run_dir.is_dir() else "not found"
        raise InputError(str(run_dir), "RUN_DIR", where) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(name, "-", f"cannot read ({exc})") from None
    data: F64 = np.array(rows, dtype=np.float64).reshape(-1, len(POSE_COLUMNS))
    data = data[np.all(np.isfinite(data), axis=1)]
    if len(data) < 2:
        raise InputError(name, "com_x", "fewer than 2 rows with a body pose")
    with np.errstate(over="ignore", invalid="ignore"):  # 1e308 - -1e308 is inf: said below
        steps = np.diff(data[:, 0])
        span = data[-1, 0] - data[0, 0]
    if not (np.all(np.isfinite(steps)) and np.isfinite(span)):
        raise InputError(name, "t", "the times span more than a float holds")
    if np.any(steps <= 0):
        raise InputError(name, "t", "times do not increase")
    return data


def _regular(path: Path) -> None:
    """InputError unless ``path`` is missing or a regular file (reading a FIFO, device or
    socket would block or never end)."""
    try:
        mode = path.stat().st_mode
    except FileNotFoundError:
        return
    except OSError as exc:
        raise InputError(str(path), "-", f"cannot read ({exc.strerror})") from None
    if not stat.S_ISREG(mode):
        raise InputError(str(path), "-", "not a regular file (a FIFO, device or directory?)")


def packet(t: float, row: F64) -> bytes:
    """The datagram for one pose: tracker time ``t`` (s) and row (x, y, z, qw, qx, qy, qz)."""
    return json.dumps({"t": t, "p": row[0:3].tolist(), "q": row[3:7].tolist()}).encode()


def replay(
    poses: F64,
    sock: socket.socket,
    address: tuple[Any, ...],
    speed: float = 1.0,
    laps: int | None = 1,
    clock: Callable[[], float] = time.monotonic,
    sleep: Callable[[float], None] = time.sleep,
) -> tuple[int, int]:
    """Send each pose (rows of :func:`read_poses`) to ``address`` when it is due: row i at
    (t_i - t_0) / speed after the start, the whole run ``laps`` times (None: until
    interrupted), each lap one period after the last. A row's packet carries t_0 + that
    delay, so t goes on increasing from lap to lap and at speed 1 the first lap sends the
    run's own times. No wait is longer than :data:`MAX_WAIT_S` of wall time: a longer gap
    between two rows (a run whose clock jumped) is cut to it, the packets still carrying
    the jump in t, and the rows after it keep their spacing. Returns (packets sent, send
    errors); the first packet failing to send raises InputError (a bad ``--host``)."""
    t = poses[:, 0] - poses[0, 0]
    period = float(t[-1] + (t[-1] - t[-2]))  # one more tick closes the loop
    start = clock()
    skipped = 0.0  # s of wall time cut from the schedule by capped waits
    sent = errors = 0
    lap = 0
    while True:
        for i in range(len(poses)):
            delay = (lap * period + t[i]) / speed
            wait = start + delay - skipped - clock()
            if wait > MAX_WAIT_S:
                skipped += wait - MAX_WAIT_S
                wait = MAX_WAIT_S
            if wait > 0:
                sleep(wait)
            try:
                sock.sendto(packet(float(poses[0, 0] + delay), poses[i, 1:]), address)
                sent += 1
            except OSError as exc:
                if sent == 0:
                    raise InputError("argument", "host", f"cannot send: {exc}") from None
                errors += 1
        lap += 1
        if laps is not None and lap >= laps:
            return sent, errors


def check_replay(port: int, speed: float) -> None:
    """InputError unless ``port`` is a UDP port and ``speed`` a positive time scale."""
    if not 1 <= port <= 65535:
        raise InputError("argument", "port", "must be a UDP port, 1-65535")
    if not (math.isfinite(speed) and speed > 0):
        raise InputError("argument", "speed", "must be a positive number")


@dataclass(frozen=True)
class ReplayTarget:
    """Where the packets go: a resolved UDP ``address`` of socket ``family``, at ``speed``
    (the run's time scale: 2 = twice as fast)."""

    family: int
    address: tuple[Any, ...]
    speed: float = 1.0

    @classmethod
    def of(cls, host: str, port: int, speed: float = 1.0) -> ReplayTarget:
        """``host``:``port`` resolved; InputError naming ``--port``, ``--speed`` or
        ``--host`` for one that cannot be used."""
        check_replay(port, speed)
        try:
            info = socket.getaddrinfo(host, port, type=socket.SOCK_DGRAM)[0]
        except socket.gaierror as exc:
            raise InputError("argument", "host", f"{host!r}: {exc.strerror}") from None
        family, _, _, _, address = info
        return cls(int(family), tuple(address), speed)


def send_poses(poses: F64, target: ReplayTarget, laps: int | None = 1) -> tuple[int, int]:
    """:func:`replay` on a new UDP socket to ``target``; (packets sent, send errors)."""
    with socket.socket(target.family, socket.SOCK_DGRAM) as sock:
        return replay(poses, sock, target.address, target.speed, laps)
