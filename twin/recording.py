"""A run as a rerun recording (``.rrd``, open with ``rerun FILE.rrd``): the bodies as boxes in
3D, the fluid force on each body as an arrow, the centre-of-mass path, the steering target,
and every telemetry column as a time series, all on one ``time`` timeline (s of run time).

Made from the run directory after the run, like the video; rerun-sdk (the ``rerun`` extra) is
imported only here.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from controller.interfaces import F64
from twin.builder import build_mjcf
from twin.replay import Poser, Replay
from twin.video import nice_ceil

TIMELINE = "time"
BODY_RGBA = (204, 153, 102, 255)
FORCE_RGBA = (25, 240, 25, 255)
FORCE_ARROW_M = 0.8  # m: the typical frame's largest force is drawn at most this long


def body_boxes(replay: Replay) -> tuple[F64, F64, F64]:
    """Per frame and body: box centres (m, world), orientations (x, y, z, w) and half sizes
    (m); shapes (frames, bodies, 3), (frames, bodies, 4), (bodies, 3)."""
    config = replay.config
    model = mujoco.MjModel.from_xml_string(build_mjcf(config))
    poser = Poser(model, config)
    geoms = [model.geom(b.name).id for b in config.robot.bodies]
    centers = np.zeros((replay.frames, len(geoms), 3))
    quats = np.zeros((replay.frames, len(geoms), 4))
    wxyz = np.zeros(4)
    for k in range(replay.frames):
        poser.set(replay.com[k], replay.quat[k], replay.q[k])
        centers[k] = poser.data.geom_xpos[geoms]
        for i, g in enumerate(geoms):
            mujoco.mju_mat2Quat(wxyz, poser.data.geom_xmat[g])
            quats[k, i] = (wxyz[1], wxyz[2], wxyz[3], wxyz[0])
    half = np.array(model.geom_size[geoms], dtype=float)
    return centers, quats, half


def write_recording(replay: Replay, out: Path) -> int:
    """Write ``replay`` to the rerun recording ``out``; the file appears only when complete.
    Returns the number of 3D frames (one per video frame)."""
    import rerun as rr

    names = [b.name for b in replay.config.robot.bodies]
    centers, quats, half = body_boxes(replay)
    forces = replay.forces
    newton_per_m = 1.0
    if forces is not None:
        typical = float(np.median(np.linalg.norm(forces, axis=2).max(axis=1)))
        newton_per_m = nice_ceil(typical / FORCE_ARROW_M)
    tmp = out.with_name(f".{out.name}.part")
    rec = rr.RecordingStream("dynswim", recording_id=str(replay.run_dir.resolve()))
    rec.save(tmp)
    try:
        rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        rec.log("world/com_path", rr.LineStrips3D([replay.com_path]), static=True)
        rec.log("notes", rr.TextDocument(_notes(replay, newton_per_m)), static=True)
        for k in range(replay.frames):
            rec.set_time(TIMELINE, duration=float(replay.t[k]))
            rec.log("world/bodies", rr.Boxes3D(
                centers=centers[k], half_sizes=half, quaternions=quats[k], labels=names,
                colors=[BODY_RGBA], fill_mode=rr.components.FillMode.Solid,
            ))  # fmt: skip
            rec.log("world/com", rr.Points3D([replay.com[k]], radii=0.03))
            if forces is not None:
                rec.log("world/fluid_force", rr.Arrows3D(
                    origins=centers[k], vectors=forces[k] / newton_per_m, colors=[FORCE_RGBA],
                ))  # fmt: skip
            if np.isfinite(replay.target[k]).all():
                rec.log("world/target", rr.Points3D([replay.target[k]], radii=0.08,
                                                    colors=[(255, 50, 40, 255)]))  # fmt: skip
        _log_series(rec, rr, replay)
        rec.flush()
    finally:
        rec.disconnect()
    os.replace(tmp, out)
    return replay.frames


def _log_series(rec: Any, rr: Any, replay: Replay) -> None:
    """Every telemetry column but ``t`` as a scalar series on the timeline (NaN rows left
    out: a column that is all NaN, e.g. tau where the PD runs in the physics, is skipped)."""
    run = replay.run
    t = run.t - run.t[0]
    for name, values in run.columns.items():
        if name == "t":
            continue
        ok = np.isfinite(values)
        if not ok.any():
            continue
        rec.send_columns(
            f"telemetry/{name}",
            indexes=[rr.TimeColumn(TIMELINE, duration=t[ok])],
            columns=rr.Scalars.columns(scalars=values[ok]),
        )


def _notes(replay: Replay, newton_per_m: float) -> str:
    c = replay.config
    flow = c.fluid.flow.kind
    return (
        f"{c.robot.name}, fluid {c.fluid.model}, flow {flow}; {replay.frames} frames at "
        f"{replay.fps:g} fps of run time. Green arrows: mean fluid force on each body over "
        f"the tick, 1 m = {newton_per_m:g} N. telemetry/*: every column of telemetry.csv."
    )
