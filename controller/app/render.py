"""``dynswim render``: a run's video, still or rerun recording, made from its run directory
(``swim``'s own are made after the run by :mod:`controller.app.views`). Bad input is said
before anything is written."""

from __future__ import annotations

import math
import os
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, cast

from controller import extras
from controller.app.views import DEFAULT_GL, check_out, parse_size
from controller.errors import InputError

if TYPE_CHECKING:
    from twin.video import Camera


@dataclass(frozen=True)
class RenderRequest:
    """What to make of ``run_dir``: a video at ``fps`` (frames per second of run time) of
    ``size`` (``WxH`` pixels) seen by ``camera``, to ``out`` (None: ``RUN_DIR/video.mp4``);
    with ``still`` only the frame at that run time (s), a PNG (None: ``RUN_DIR/still.png``);
    with ``rerun`` a rerun recording to that file instead. ``trusted``: the installed
    modules the run's flow function may import (trusted code)."""

    run_dir: Path
    out: Path | None = None
    fps: float = 30.0
    size: str = "640x480"
    camera: Camera = "follow"
    still: float | None = None
    rerun: Path | None = None
    trusted: tuple[str, ...] = ()


def render(req: RenderRequest) -> str:
    """Render what ``req`` asks for; the line saying what was written. Renders in this
    process: MuJoCo must not have been imported yet with an OpenGL backend that cannot
    draw here (``MUJOCO_GL``, EGL unless set)."""
    if not (math.isfinite(req.fps) and req.fps > 0):
        raise InputError("argument", "fps", "must be a positive number")
    width, height = parse_size(req.size)
    still = req.still is not None
    if req.still is not None and not (math.isfinite(req.still) and req.still >= 0):
        raise InputError("argument", "still", "must be a run time >= 0 (s)")
    if req.rerun is not None and (still or req.out is not None):
        raise InputError("argument", "rerun", "writes the recording alone: no `still`, `out`")
    default = "still.png" if still else "video.mp4"
    out = req.out if req.out is not None else req.run_dir / default
    if not req.run_dir.is_dir():
        raise InputError(str(req.run_dir), "RUN_DIR", "no such run directory")
    if req.rerun is not None:
        return _rerun(req.run_dir, req.fps, req.rerun, req.trusted)
    check_out(out, "out", ".png" if still else ".mp4")
    if still:  # a still is drawn with pillow alone
        extras.require("video", "still", ("PIL",))
    else:
        extras.require("video", "render")
    os.environ.setdefault("MUJOCO_GL", DEFAULT_GL)  # before MuJoCo is first imported
    from twin.replay import load_replay
    from twin.video import write_still, write_video

    replay = load_replay(req.run_dir, req.fps, req.trusted)
    try:
        if req.still is not None:
            t = write_still(replay, out, width, height, req.camera, req.still)
            return f"wrote {out}: the frame at {t:.3f} s, {width}x{height}, camera {req.camera}"
        frames = write_video(replay, out, width, height, req.camera, progress=True)
    except OSError as exc:  # a location that looked writable and was not (a full disk too)
        raise InputError(str(out), "out", f"cannot write it ({_first_line(exc)})") from None
    return f"wrote {out}: {frames} frames at {req.fps:g} fps, {width}x{height}, camera {req.camera}"


def _first_line(exc: BaseException) -> str:
    """The first line of what ``exc`` says (ffmpeg's carries its whole command after it)."""
    text = getattr(exc, "strerror", None) or str(exc)
    return text.strip().splitlines()[0] if text.strip() else type(exc).__name__


def _rerun(run_dir: Path, fps: float, rrd: Path, trusted: tuple[str, ...]) -> str:
    check_out(rrd, "rerun", ".rrd")
    extras.require("rerun", "rerun")
    from twin.recording import write_recording
    from twin.replay import load_replay

    replay = load_replay(run_dir, fps, trusted)
    try:
        frames = write_recording(replay, rrd)
    except (OSError, RuntimeError) as exc:  # rerun says a file it cannot open as RuntimeError
        raise InputError(str(rrd), "rerun", f"cannot write it ({_first_line(exc)})") from None
    return f"wrote {rrd}: {frames} frames at {fps:g} fps"


def child_main(argv: list[str]) -> int:
    """The child process that renders ``swim --video`` after the run (see
    :func:`controller.app.views.render_after_run`): ``RUN_DIR OUT FPS WxH CAMERA
    [MODULE ...]`` (the trusted flow modules). 0 when written; bad input one line on
    stderr, exit 2; a stop request exit 130."""
    run_dir, out, fps, size, camera, *trusted = argv
    try:
        look = cast("Camera", camera)  # the parent's checked request
        request = RenderRequest(Path(run_dir), Path(out), float(fps), size, look,
                                trusted=tuple(trusted))  # fmt: skip
        print(render(request))
    except InputError as exc:
        sys.stderr.write(f"dynswim: {exc}\n")
        return 2
    except KeyboardInterrupt:
        sys.stderr.write("dynswim: interrupted\n")
        return 130
    return 0


if __name__ == "__main__":
    sys.exit(child_main(sys.argv[1:]))
