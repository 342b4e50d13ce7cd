"""A run's views, made from its run directory after the run: the video (rendered in a
child process, ``dynswim render``: rendering cannot touch the physics, and the child picks its
OpenGL backend, ``MUJOCO_GL``, EGL unless set, before it imports MuJoCo) and the rerun
recording (in this process; it needs no OpenGL)."""

from __future__ import annotations

import os
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

from controller import extras
from controller.app.request import REQUEST, SwimRequest
from controller.errors import InputError
from controller.records.writer import cannot_write_in

CAMERA_CHOICES = ("follow", "side", "top")
DEFAULT_SIZE = "640x480"
DEFAULT_CAMERA = "follow"
DEFAULT_GL = "egl"  # headless OpenGL: works without a display
MAX_SIZE = (3840, 2160)  # pixels
SUFFIX_PROBLEM = {
    ".mp4": "the video must be an .mp4 file (H.264)",
    ".png": "the still must be a .png file",
    ".rrd": "the recording must be an .rrd file (rerun)",
}


@dataclass(frozen=True)
class VideoRequest:
    """What ``video`` asked for: the file, size (pixels) and camera."""

    out: Path
    width: int
    height: int
    camera: str


@dataclass(frozen=True)
class ViewRequest:
    """What a swim makes from its run directory after the run: a video, a recording."""

    video: VideoRequest | None
    rerun: Path | None
    trusted: tuple[str, ...] = ()  # the flow modules the swim was trusted with

    @property
    def wanted(self) -> str:
        """The first request field that asked for a view (``video``, ``rerun``), or ''."""
        return "video" if self.video is not None else "rerun" if self.rerun else ""


def parse_size(text: str) -> tuple[int, int]:
    """``WIDTHxHEIGHT`` in pixels, both even (H.264 yuv420p), 16 to 3840x2160."""
    w, sep, h = text.lower().partition("x")
    problem = "expected WIDTHxHEIGHT in even pixels, 16 or more, e.g. 640x480"
    if not sep or not w.isdigit() or not h.isdigit():
        raise InputError(REQUEST, "video_size", f"{text!r}: {problem}")
    width, height = int(w), int(h)
    if width < 16 or height < 16 or width % 2 or height % 2:
        raise InputError(REQUEST, "video_size", f"{text!r}: {problem}")
    if width > MAX_SIZE[0] or height > MAX_SIZE[1]:
        raise InputError(REQUEST, "video_size", f"{text!r}: at most {MAX_SIZE[0]}x{MAX_SIZE[1]}")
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
    # checked before the run, so a swim is not made only to lose its video afterwards
    why = cannot_write_in(out.parent)
    if why is not None:
        raise InputError(str(out), key, f"cannot write in {out.parent}: not writable ({why})")
    if out.exists() and not os.access(out, os.W_OK):
        raise InputError(str(out), key, "exists and is not writable")


def view_request(request: SwimRequest) -> ViewRequest:
    """Check the request's ``video`` and ``rerun`` before the run, the extras they need
    included (the rig must also have a body pose to draw: the caller checks)."""
    video = None
    if request.video is not None:
        check_out(request.video, "video")
        if request.camera not in CAMERA_CHOICES:
            raise InputError(REQUEST, "camera", f"{request.camera!r}: one of "
                             + ", ".join(CAMERA_CHOICES))  # fmt: skip
        width, height = parse_size(request.video_size)
        extras.require("video", "video")
        video = VideoRequest(request.video, width, height, request.camera)
    if request.rerun is not None:
        check_out(request.rerun, "rerun", ".rrd")
        extras.require("rerun", "rerun")
    return ViewRequest(video, request.rerun, request.trusted_flow_modules)


def make_views(run_dir: Path, request: ViewRequest, fps: float) -> bool:
    """After the run: the recording (in this process) and the video (in a child process);
    True if everything asked for was written. Progress and result lines go to stderr."""
    ok = True
    if request.rerun is not None:
        from twin.recording import write_recording
        from twin.replay import load_replay

        try:
            frames = write_recording(load_replay(run_dir, fps, request.trusted), request.rerun)
            sys.stderr.write(f"wrote {request.rerun}: {frames} frames at {fps:g} fps\n")
        except InputError as exc:
            sys.stderr.write(f"dynswim: {exc}\n")
            ok = False
    if request.video is not None:
        ok = render_after_run(run_dir, request.video, fps, request.trusted) and ok
    return ok


def render_after_run(
    run_dir: Path, request: VideoRequest, fps: float, trusted: tuple[str, ...] = ()
) -> bool:
    """Render ``run_dir`` into ``request.out`` in a child process (what ``dynswim render``
    does, run by :func:`controller.app.render.child_main`, trusting the flow modules of
    ``trusted``); its progress and result lines go to stderr. True if the video was
    written."""
    env = dict(os.environ)
    env.setdefault("MUJOCO_GL", DEFAULT_GL)
    package_root = str(Path(__file__).resolve().parents[2])  # the tree holding controller/
    env["PYTHONPATH"] = os.pathsep.join(p for p in (package_root, env.get("PYTHONPATH")) if p)
    size = f"{request.width}x{request.height}"
    cmd = [sys.executable, "-m", "controller.app.render", str(run_dir), str(request.out),
           repr(fps), size, request.camera, *trusted]  # fmt: skip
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
