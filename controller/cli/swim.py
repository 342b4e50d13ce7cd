"""``dynswim swim``: parse the options into a :class:`SwimRequest`, run it in a
:class:`SwimSession`, print the summary."""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from typing import Any

from controller.app.backends import BACKENDS, POSE_SOURCES
from controller.app.request import SwimRequest
from controller.app.session import EXIT_FAILED, EXIT_INTERRUPTED, SwimSession
from controller.app.signals import interrupts_held
from controller.app.steering import PilotFactory
from controller.app.summary_text import summary_lines
from controller.app.views import DEFAULT_CAMERA, DEFAULT_SIZE
from controller.cli.common import add_config_options, add_poses_option
from controller.cli.faults import add_fault_options, add_faults_from_option, fault_options
from controller.cli.parsing import add_talk_options, as_flags
from controller.cli.render import add_video_options
from controller.errors import InputError
from controller.records.writer import RecordError


def add_parser(verbs: Any) -> None:
    """Register ``swim``."""
    from controller.cli.parsing import EPILOG

    p = verbs.add_parser("swim", help="swim the breaststroke and log the run", epilog=EPILOG)
    add_swim_options(p)
    p.set_defaults(run=run)


def add_swim_options(p: argparse.ArgumentParser) -> None:
    """Every ``swim`` option (``teleop``, ``view`` and ``sweep`` take them too)."""
    add_config_options(p)
    add_poses_option(p)
    p.add_argument(
        "--backend",
        choices=sorted(BACKENDS),
        default="twin",
        help="the MuJoCo twin, virtual servos on a mock bus, or the real robot",
    )
    p.add_argument(
        "--port", default=None, help="serial port of the bus (sets bus.port; default: the config's)"
    )
    p.add_argument("--frames", type=int, default=None, help="frames to run (default 200)")
    p.add_argument("--fps", type=float, default=30.0, help="frames per second (default 30)")
    p.add_argument("--seconds", type=float, default=None, help="run time in s (over --frames)")
    p.add_argument("--out", type=Path, default=None, help="run directory (default runs/<time>)")
    p.add_argument("--json", action="store_true", help="print only the JSON summary")
    p.add_argument(
        "--turn",
        action="append",
        default=[],
        metavar="PRIM=K",
        help="hold a rotation primitive at a fixed scale k in [0, 2] (open loop), e.g. "
        "yaw+=1; repeatable",
    )
    p.add_argument("--target", default=None, metavar="X,Y,Z",
                   help="steer to this point (m, world frame: start at the origin facing +x, "
                   "z up)")  # fmt: skip
    p.add_argument("--waypoints", type=Path, default=None, metavar="FILE",
                   help="steer through a course: YAML waypoints: [{x, y, z, radius}] or CSV "
                   "x,y,z,radius (m)")  # fmt: skip
    p.add_argument("--calibration", type=Path, default=None, metavar="FILE",
                   help="rate-vs-k table (default: POSES.calibration.yaml)")  # fmt: skip
    p.add_argument(
        "--pose-source",
        choices=POSE_SOURCES,
        default=None,
        help="where the body pose comes from (default: twin truth on twin and mock; on "
        "dynamixel the UDP tracker if the config has a tracker section, else none)",
    )
    p.add_argument(
        "--viewer", action="store_true", help="show the run live in MuJoCo's viewer (twin, mock)"
    )
    add_fault_options(p)
    add_talk_options(p)
    add_faults_from_option(p)
    add_video_options(p)
    p.set_defaults(video_size=None, camera=None)  # given without --video: refused by name


DEFAULT_FRAMES = 200


def seconds_from_args(args: argparse.Namespace) -> float:
    """Run time (s): ``--seconds``, else ``--frames / --fps``, else the verb's
    ``default_seconds`` (teleop, view) or :data:`DEFAULT_FRAMES` frames; InputError for
    both ``--seconds`` and ``--frames`` (one of them would be ignored)."""
    if args.seconds is not None and args.frames is not None:
        raise InputError("argument", "--frames", "give --frames or --seconds, not both")
    if args.seconds is not None:
        return float(args.seconds)  # the session checks it (and names --seconds)
    default_seconds = getattr(args, "default_seconds", None)
    if args.frames is None and default_seconds is not None:
        return float(default_seconds)
    frames = DEFAULT_FRAMES if args.frames is None else args.frames
    if frames <= 0:
        raise InputError("argument", "--frames", "must be a positive integer")
    if not (math.isfinite(args.fps) and args.fps > 0):
        raise InputError("argument", "--fps", "must be a positive number")
    return float(frames / args.fps)


def request_from_args(args: argparse.Namespace) -> SwimRequest:
    """The :class:`SwimRequest` the parsed ``swim`` options ask for; InputError for an
    option that does not apply (``--video-size`` or ``--camera`` without ``--video``)."""
    if args.video is None:
        for flag, value in (("--video-size", args.video_size), ("--camera", args.camera)):
            if value is not None:
                raise InputError("argument", flag, "goes with --video")
    return SwimRequest(
        robot=str(args.robot),
        poses=None if args.poses is None else str(args.poses),
        backend=args.backend,
        seconds=seconds_from_args(args),
        overrides=tuple(args.overrides),
        trusted_flow_modules=tuple(args.trust_flow_module),
        port=args.port,
        turn=tuple(args.turn),
        target=args.target,
        waypoints=args.waypoints,
        calibration=args.calibration,
        pose_source=args.pose_source,
        viewer=args.viewer,
        faults=fault_options(args),
        video=args.video,
        video_size=args.video_size or DEFAULT_SIZE,
        camera=args.camera or DEFAULT_CAMERA,
        rerun=args.rerun,
        fps=args.fps,
        out=args.out,
        command_line=tuple(getattr(args, "command_line", None) or sys.argv[1:]),
    )


def execute(
    args: argparse.Namespace, teleop: PilotFactory | None = None
) -> tuple[int, dict[str, Any]]:
    """Swim what ``args`` ask for; the exit code and the summary. Request errors are
    raised with the CLI's flags."""
    seconds = "--seconds" if args.seconds is not None else "--frames/--fps"
    try:
        session = SwimSession(request_from_args(args), teleop)
        code = session.run()
    except InputError as exc:
        raise as_flags(exc, {"seconds": seconds}) from None
    except KeyboardInterrupt:
        if not session.summary:
            raise  # before the run's record was written: main says "interrupted"
        code = EXIT_INTERRUPTED  # a late signal, after the record: it is still reported
    except RecordError as exc:  # the disk: one line; torque went off as for any end
        sys.stderr.write(f"dynswim: {exc}\n")
        return EXIT_FAILED, {}
    return code, session.summary


def run(args: argparse.Namespace) -> int:
    """Validate every input, then swim; 0 on success, 1 if the run failed, 130 if stopped."""
    code, summary = execute(args)
    if not summary:  # the record could not be written: said on stderr
        return code
    try:
        with interrupts_held() as held:  # a late second signal must not cut the report short
            report(args, summary)
    except KeyboardInterrupt:  # it landed before the hold began: the report was not made
        with interrupts_held():
            report(args, summary)
        return EXIT_INTERRUPTED
    return EXIT_INTERRUPTED if held else code


def report(args: argparse.Namespace, summary: dict[str, Any]) -> None:
    """Print the summary: JSON with ``--json``, else the human-readable table."""
    if args.json:
        sys.stdout.write(json.dumps(summary) + "\n")
    else:
        print("\n".join(summary_lines(summary)))
