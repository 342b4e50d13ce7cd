"""``dynswim render RUN_DIR`` and the options of ``swim --video/--rerun``: a run's video,
still or rerun recording, made from its run directory (``swim``'s are made after the run by
:mod:`controller.app.views`)."""

from __future__ import annotations

import argparse
import math
import os
from pathlib import Path
from typing import Any

from controller import extras
from controller.app.views import CAMERA_CHOICES, DEFAULT_GL, DEFAULT_SIZE, check_out, parse_size
from controller.errors import InputError


def _add_look_options(p: argparse.ArgumentParser) -> None:
    size_help = f"video size in pixels (default {DEFAULT_SIZE})"
    p.add_argument("--video-size", default=DEFAULT_SIZE, metavar="WxH", help=size_help)
    camera_help = "follow the swimmer, or frame the whole run from the side or the top"
    p.add_argument("--camera", choices=CAMERA_CHOICES, default="follow", help=camera_help)


def _add_rerun_option(p: argparse.ArgumentParser, what: str) -> None:
    p.add_argument("--rerun", type=Path, default=None, metavar="FILE.rrd", help=what)


def add_video_options(p: argparse.ArgumentParser) -> None:
    """``swim``'s ``--video FILE``, ``--video-size``, ``--camera`` and ``--rerun FILE``."""
    p.add_argument("--video", type=Path, default=None, metavar="FILE.mp4",
                   help="render the run to this H.264 video afterwards")  # fmt: skip
    _add_look_options(p)
    _add_rerun_option(p, "write the run as a rerun recording afterwards")


def add_parser(verbs: Any) -> None:
    """Register ``render``."""
    p = verbs.add_parser("render", help="make a run's video from its run directory")
    p.add_argument("run_dir", type=Path, metavar="RUN_DIR")
    p.add_argument("--out", type=Path, default=None, help="video file (default RUN_DIR/video.mp4)")
    p.add_argument("--fps", type=float, default=30.0, help="frames per second of run time")
    still_help = "write only the frame at this run time (s), a PNG (default RUN_DIR/still.png)"
    p.add_argument("--still", type=float, default=None, metavar="SECONDS", help=still_help)
    _add_look_options(p)
    _add_rerun_option(p, "write a rerun recording instead of a video")
    p.add_argument("--trust-flow-module", action="append", default=[], metavar="MODULE",
                   help="let the run's fluid.flow.function import this installed module (its "
                   "code runs with dynswim's rights; repeatable)")  # fmt: skip
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Render RUN_DIR's video (or one still, or a rerun recording); 0 when written. Bad
    input is exit 2 before anything is written. Renders in this process: MuJoCo must not
    have been imported yet with an OpenGL backend that cannot draw here (``MUJOCO_GL``, EGL
    unless set)."""
    if not (math.isfinite(args.fps) and args.fps > 0):
        raise InputError("argument", "--fps", "must be a positive number")
    width, height = parse_size(args.video_size)
    still = args.still is not None
    if still and not (math.isfinite(args.still) and args.still >= 0):
        raise InputError("argument", "--still", "must be a run time >= 0 (s)")
    if args.rerun is not None and (still or args.out is not None):
        raise InputError("argument", "--rerun", "writes the recording alone: no --still, --out")
    default = "still.png" if still else "video.mp4"
    out = args.out if args.out is not None else args.run_dir / default
    if not args.run_dir.is_dir():
        raise InputError(str(args.run_dir), "RUN_DIR", "no such run directory")
    if args.rerun is not None:
        return _rerun(args)
    check_out(out, "--out", ".png" if still else ".mp4")
    if still:  # a still is drawn with pillow alone
        extras.require("video", "--still", ("PIL",))
    else:
        extras.require("video", "render")
    os.environ.setdefault("MUJOCO_GL", DEFAULT_GL)  # before MuJoCo is first imported
    from twin.replay import load_replay
    from twin.video import write_still, write_video

    replay = load_replay(args.run_dir, args.fps, tuple(args.trust_flow_module))
    if still:
        t = write_still(replay, out, width, height, args.camera, args.still)
        print(f"wrote {out}: the frame at {t:.3f} s, {width}x{height}, camera {args.camera}")
        return 0
    frames = write_video(replay, out, width, height, args.camera, progress=True)
    print(
        f"wrote {out}: {frames} frames at {args.fps:g} fps, {width}x{height}, camera {args.camera}"
    )
    return 0


def _rerun(args: argparse.Namespace) -> int:
    check_out(args.rerun, "--rerun", ".rrd")
    extras.require("rerun", "--rerun")
    from twin.recording import write_recording
    from twin.replay import load_replay

    replay = load_replay(args.run_dir, args.fps, tuple(args.trust_flow_module))
    frames = write_recording(replay, args.rerun)
    print(f"wrote {args.rerun}: {frames} frames at {args.fps:g} fps")
    return 0
