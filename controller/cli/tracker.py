"""``dynswim tracker replay``: play a run's body poses as motion-capture UDP packets.

Each telemetry row (t, com_x/y/z, qw..qz) becomes one ``{"t", "p", "q"}`` datagram, sent at
the run's own timing scaled by ``--speed``, so a tank session can be rehearsed with
``swim --pose-source tracker`` listening (see :mod:`controller.tracker`). The poses are read
and sent by :mod:`controller.app.pose_replay`.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import Any

from controller.cli.bounds import check_speed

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


def run_replay(args: argparse.Namespace) -> int:
    """``dynswim tracker replay``: 0 when the run was sent, 130 on Ctrl-C."""
    from controller.app.pose_replay import ReplayTarget, check_replay, read_poses, send_poses

    check_speed(args.speed)
    check_replay(args.port, args.speed)  # before the run is read, as the host after it
    poses = read_poses(args.run_dir)
    target = ReplayTarget.of(args.host, args.port, args.speed)
    span = (poses[-1, 0] - poses[0, 0]) / args.speed
    print(
        f"replaying {len(poses)} poses ({span:.2f} s{', looped' if args.loop else ''}) "
        f"to {args.host}:{args.port}",
        flush=True,
    )
    t0 = time.monotonic()
    try:
        sent, errors = send_poses(poses, target, None if args.loop else 1)
    except KeyboardInterrupt:
        sys.stderr.write("dynswim: tracker replay: interrupted\n")
        return EXIT_INTERRUPTED
    failed = f", {errors} failed to send" if errors else ""
    print(f"sent {sent} packets in {time.monotonic() - t0:.2f} s{failed}", flush=True)
    return 0
