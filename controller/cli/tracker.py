"""``dynswim tracker replay``: play a run's body poses as motion-capture UDP packets.

Each telemetry row (t, com_x/y/z, qw..qz) becomes one ``{"t", "p", "q"}`` datagram, sent at
the run's own timing scaled by ``--speed``, so a tank session can be rehearsed with
``swim --pose-source tracker`` listening (see :mod:`controller.tracker`).
"""

from __future__ import annotations

import argparse
import csv
import json
import socket
import stat
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from controller.cli.bounds import check_speed
from controller.errors import InputError
from controller.interfaces import F64
from controller.records.writer import binary_path, recover_csv

POSE_COLUMNS = ("t", "com_x", "com_y", "com_z", "qw", "qx", "qy", "qz")
MAX_WAIT_S = 1.0  # s of wall time between two packets at most: a run's time jump plays as this
EXIT_INTERRUPTED = 130


def add_parser(verbs: Any) -> None:
    """Register ``tracker replay``."""
    from controller.cli.parsing import Parser

    p = verbs.add_parser("tracker", help="motion-capture tracker tools")
    sub = p.add_subparsers(dest="tracker_verb", required=True, parser_class=Parser)
    rp = sub.add_parser("replay", help="send a run's body poses as tracker UDP packets")
    rp.add_argument("run_dir", type=Path, metavar="RUN_DIR", help="run directory (telemetry.csv)")
    rp.add_argument("--port", type=int, required=True, help="UDP port the swim listens on")
    rp.add_argument("--host", default="127.0.0.1", help="where to send (default 127.0.0.1)")
    rp.add_argument("--speed", type=float, default=1.0, help="time scale (2 = twice as fast)")
    rp.add_argument("--loop", action="store_true", help="play again and again (Ctrl-C ends)")
    rp.set_defaults(run=run_replay)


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
        raise InputError(str(run_dir), "-", where) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(name, "-", f"cannot read ({exc})") from None
    data: F64 = np.array(rows, dtype=np.float64).reshape(-1, len(POSE_COLUMNS))
    data = data[np.all(np.isfinite(data), axis=1)]
    if len(data) < 2:
        raise InputError(name, "com_x", "fewer than 2 rows with a body pose")
    if np.any(np.diff(data[:, 0]) <= 0):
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
    errors);
    the first packet failing to send raises InputError (a bad ``--host``)."""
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
                    raise InputError("argument", "--host", f"cannot send: {exc}") from None
                errors += 1
        lap += 1
        if laps is not None and lap >= laps:
            return sent, errors


def run_replay(args: argparse.Namespace) -> int:
    """``dynswim tracker replay``: 0 when the run was sent, 130 on Ctrl-C."""
    if not 1 <= args.port <= 65535:
        raise InputError("argument", "--port", "must be a UDP port, 1-65535")
    check_speed(args.speed)
    poses = read_poses(args.run_dir)
    try:
        info = socket.getaddrinfo(args.host, args.port, type=socket.SOCK_DGRAM)[0]
    except socket.gaierror as exc:
        raise InputError("argument", "--host", f"{args.host!r}: {exc.strerror}") from None
    family, _, _, _, address = info
    span = (poses[-1, 0] - poses[0, 0]) / args.speed
    print(
        f"replaying {len(poses)} poses ({span:.2f} s{', looped' if args.loop else ''}) "
        f"to {args.host}:{args.port}",
        flush=True,
    )
    t0 = time.monotonic()
    with socket.socket(family, socket.SOCK_DGRAM) as sock:
        try:
            sent, errors = replay(poses, sock, address, args.speed, None if args.loop else 1)
        except KeyboardInterrupt:
            sys.stderr.write("dynswim: tracker replay: interrupted\n")
            return EXIT_INTERRUPTED
    failed = f", {errors} failed to send" if errors else ""
    print(f"sent {sent} packets in {time.monotonic() - t0:.2f} s{failed}", flush=True)
    return 0
