"""``dynswim render RUN_DIR`` and the options of ``swim --video/--rerun``: a run's video,
still or rerun recording, made from its run directory by :mod:`controller.app.render`
(``swim``'s are made after the run by :mod:`controller.app.views`)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from controller.app.views import CAMERA_CHOICES, DEFAULT_SIZE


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
    input is exit 2 before anything is written."""
    from controller.app.render import RenderRequest, render

    request = RenderRequest(args.run_dir, args.out, args.fps, args.video_size, args.camera,
                            args.still, args.rerun, tuple(args.trust_flow_module))  # fmt: skip
    print(render(request))
    return 0
