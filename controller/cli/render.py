"""``dynswim render RUN_DIR`` and ``swim --video/--rerun``: a run's video, still or rerun
recording, made from its run directory.

``swim --video`` runs first and renders afterwards, from the run directory it wrote, in a
child process: rendering cannot touch the physics, and the child picks its OpenGL backend
(``MUJOCO_GL``, EGL unless set) before it imports MuJoCo. ``swim --rerun`` writes the
recording from the run directory too, after the run (it needs no OpenGL).
"""

from __future__ import annotations

import argparse
import math
import os
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import controller
from controller import extras
from controller.errors import InputError

CAMERA_CHOICES = ("follow", "side", "top")
DEFAULT_SIZE = "640x480"
DEFAULT_GL = "egl"  # headless OpenGL: works without a display
MAX_SIZE = (3840, 2160)  # pixels
SUFFIX_PROBLEM = {
    ".mp4": "the video must be an .mp4 file (H.264)",
    ".png": "the still must be a .png file",
    ".rrd": "the recording must be an .rrd file (rerun)",
}


@dataclass(frozen=True)
class VideoRequest:
    """What ``--video`` asked for: the file, size (pixels) and camera."""

    out: Path
    width: int
    height: int
    camera: str


@dataclass(frozen=True)
class ViewRequest:
    """What ``swim`` makes from its run directory after the run: a video, a recording."""

    video: VideoRequest | None
    rerun: Path | None

    @property
    def wanted(self) -> str:
        """The first option that asked for a view (``--video``, ``--rerun``), or ''."""
        return "--video" if self.video is not None else "--rerun" if self.rerun else ""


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
    p.set_defaults(run=run)


def parse_size(text: str) -> tuple[int, int]:
    """``WIDTHxHEIGHT`` in pixels, both even (H.264 yuv420p), 16 to 3840x2160."""
    w, sep, h = text.lower().partition("x")
    problem = "expected WIDTHxHEIGHT in even pixels, 16 or more, e.g. 640x480"
    if not sep or not w.isdigit() or not h.isdigit():
        raise InputError("argument", "--video-size", f"{text!r}: {problem}")
    width, height = int(w), int(h)
    if width < 16 or height < 16 or width % 2 or height % 2:
        raise InputError("argument", "--video-size", f"{text!r}: {problem}")
    if width > MAX_SIZE[0] or height > MAX_SIZE[1]:
        raise InputError(
            "argument", "--video-size", f"{text!r}: at most {MAX_SIZE[0]}x{MAX_SIZE[1]}"
        )
    return width, height


def check_out(out: Path, key: str, suffix: str = ".mp4") -> None:
    """The output must be a ``suffix`` file (.mp4 video, .png still, .rrd recording) in an
    existing directory."""
    if out.suffix.lower() != suffix:
        raise InputError(str(out), key, SUFFIX_PROBLEM[suffix])
    if not out.parent.is_dir():
        raise InputError(str(out), key, "no such directory")
    if out.is_dir():
        raise InputError(str(out), key, "is a directory")


def view_request(args: argparse.Namespace) -> ViewRequest:
    """Check ``swim``'s ``--video`` and ``--rerun`` options before the run, the extras they
    need included (the rig must also have a body pose to draw: the caller checks)."""
    video = None
    if args.video is not None:
        check_out(args.video, "--video")
        width, height = parse_size(args.video_size)
        extras.require("video", "--video")
        video = VideoRequest(args.video, width, height, args.camera)
    if args.rerun is not None:
        check_out(args.rerun, "--rerun", ".rrd")
        extras.require("rerun", "--rerun")
    return ViewRequest(video, args.rerun)


def make_views(run_dir: Path, request: ViewRequest, fps: float) -> bool:
    """After the run: the recording (in this process) and the video (in a child process);
    True if everything asked for was written. Progress and result lines go to stderr."""
    ok = True
    if request.rerun is not None:
        from twin.recording import write_recording
        from twin.replay import load_replay

        try:
            frames = write_recording(load_replay(run_dir, fps), request.rerun)
            sys.stderr.write(f"wrote {request.rerun}: {frames} frames at {fps:g} fps\n")
        except InputError as exc:
            sys.stderr.write(f"dynswim: {exc}\n")
            ok = False
    if request.video is not None:
        ok = render_after_run(run_dir, request.video, fps) and ok
    return ok


def render_after_run(run_dir: Path, request: VideoRequest, fps: float) -> bool:
    """Render ``run_dir`` into ``request.out`` in a child process (``dynswim render``);
    its progress and result lines go to stderr. True if the video was written."""
    env = dict(os.environ)
    env.setdefault("MUJOCO_GL", DEFAULT_GL)
    package_root = str(Path(controller.__file__).resolve().parent.parent)
    env["PYTHONPATH"] = os.pathsep.join(p for p in (package_root, env.get("PYTHONPATH")) if p)
    size = f"{request.width}x{request.height}"
    cmd = [sys.executable, "-m", "controller.cli.main", "render", str(run_dir),
           "--out", str(request.out), "--fps", repr(fps),
           "--video-size", size, "--camera", request.camera]  # fmt: skip
    sys.stdout.flush()
    sys.stderr.flush()
    done = subprocess.run(cmd, env=env, stdout=sys.stderr.fileno() if _has_fd() else None)
    return done.returncode == 0


def _has_fd() -> bool:
    try:
        sys.stderr.fileno()
    except (AttributeError, OSError, ValueError):
        return False
    return True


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

    replay = load_replay(args.run_dir, args.fps)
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

    frames = write_recording(load_replay(args.run_dir, args.fps), args.rerun)
    print(f"wrote {args.rerun}: {frames} frames at {args.fps:g} fps")
    return 0
