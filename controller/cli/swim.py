"""``dynswim swim``: run the breaststroke on a backend and log the run."""

from __future__ import annotations

import argparse
import gc
import itertools
import json
import logging
import math
import os
import sys
from collections.abc import Callable
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from controller.app import signals
from controller.app.backends import BACKENDS, POSE_SOURCES, Rig, build_rig
from controller.app.priority import raise_priority, restore_priority
from controller.app.signals import interrupts_as_keyboard_interrupt, interrupts_held
from controller.cli.common import add_config_options, add_poses_option, config_from_args
from controller.cli.faults import add_fault_options, add_faults_from_option
from controller.cli.parsing import add_talk_options
from controller.cli.render import add_video_options, make_views, view_request
from controller.config.schema import Config, config_dict
from controller.config.yamlio import load_yaml
from controller.errors import HardwareFault, InputError
from controller.records import messages as talk
from controller.records.provenance import column_schema, provenance, uniform
from controller.records.writer import TelemetryWriter, new_run_dir, write_summary, write_yaml
from controller.steering.course import (
    calibration_path,
    load_calibration,
    load_waypoints,
    parse_target,
)
from controller.steering.pilot import FixedTurn, Pilot, parse_turns
from controller.steering.primitives import PRIMITIVES
from controller.steering.rotation import RotationLayer
from controller.steering.teleop import TeleopPilot
from controller.steering.trajectory import Calibration, WaypointPilot
from controller.stroke.loop import LoopResult, run_loop, telemetry_columns
from controller.stroke.pd import PDGains
from controller.stroke.pose_graph import PoseGraph, PoseGraphRunner, load_pose_graph

log = talk.log
MAX_RUN_S = 30 * 86400.0  # s: a longer run is a typo, not an experiment
GRAVITY = 9.81  # m/s², for the cost of transport
EXIT_FAILED = 1
EXIT_INTERRUPTED = 130


def add_parser(verbs: Any) -> None:
    """Register ``swim``."""
    p = verbs.add_parser("swim", help="swim the breaststroke and log the run")
    add_swim_options(p)
    p.set_defaults(run=run)


def add_swim_options(p: argparse.ArgumentParser) -> None:
    """Every ``swim`` option (``teleop`` takes them too)."""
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
    p.add_argument("--frames", type=int, default=200, help="frames to run (default 200)")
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


def duration_from_args(args: argparse.Namespace) -> float:
    """Run time (s): ``--seconds``, else ``--frames / --fps``."""
    if args.seconds is not None:
        if not (math.isfinite(args.seconds) and args.seconds > 0):
            raise InputError("argument", "--seconds", "must be a positive number")
        return float(args.seconds)
    if args.frames <= 0:
        raise InputError("argument", "--frames", "must be a positive integer")
    if not (math.isfinite(args.fps) and args.fps > 0):
        raise InputError("argument", "--fps", "must be a positive number")
    return float(args.frames / args.fps)


def check_ticks(duration_s: float, config: Config, option: str) -> None:
    """InputError (naming ``option``) unless the run lasts at least one control tick and
    at most :data:`MAX_RUN_S`."""
    period = 1.0 / config.control.rate_hz
    if duration_s < period * (1 - 1e-9):
        raise InputError("argument", option, f"{duration_s:g} s is shorter than one "
                         f"control period ({period:g} s at control.rate_hz)")  # fmt: skip
    if duration_s > MAX_RUN_S:
        raise InputError("argument", option, f"{duration_s:g} s is more than "
                         f"{MAX_RUN_S:g} s")  # fmt: skip


def check_out_dir(path: Path, must_be_new: bool) -> None:
    """InputError unless ``path`` is (or can be made as) an empty directory we may write
    in: not a file, not under a file, not read-only. ``must_be_new=False`` lets ``path``
    hold entries (the ``runs`` base directory)."""
    source = str(path)
    if path.exists() or path.is_symlink():
        if not path.is_dir():
            raise InputError(source, "--out", "is a file, not a directory")
        if not os.access(path, os.W_OK | os.X_OK):
            raise InputError(source, "--out", "directory is not writable")
        if must_be_new and any(path.iterdir()):
            raise InputError(source, "--out", "directory exists and is not empty")
        return
    parent = path.absolute().parent
    while not parent.exists():
        parent = parent.parent
    if not parent.is_dir():
        raise InputError(source, "--out", f"{parent} is a file, not a directory")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise InputError(source, "--out", f"cannot create it: {parent} is not writable")


def steering_from_args(
    args: argparse.Namespace, config: Config, graph: PoseGraph
) -> tuple[RotationLayer, Pilot] | None:
    """The rotation layer and its pilot: a fixed turn (``--turn``), a course (``--target``,
    ``--waypoints``, with the calibration), or None (straight ahead)."""
    teleop = getattr(args, "teleop", None)  # set by the teleop verb: its key source etc.
    options = (
        ("--target", args.target is not None),
        ("--waypoints", args.waypoints is not None),
        ("--turn", bool(args.turn)),
    )
    given = [name for name, on in options if on]
    if teleop is not None and given:
        raise InputError("argument", given[0], "teleop steers by keys: no " + given[0])
    if len(given) > 1:
        raise InputError("argument", given[1], f"give one of --target, --waypoints, --turn "
                         f"(not {' and '.join(given)})")  # fmt: skip
    if args.calibration is not None and (bool(args.turn) or not (given or teleop)):
        raise InputError("argument", "--calibration", "is for --target, --waypoints, teleop")
    if not given and teleop is None:
        return None
    gains = PDGains.from_robot(config.robot)
    rotation = RotationLayer.from_graph(graph, gains.lower, gains.upper)
    if args.turn:
        k = parse_turns(args.turn)
        missing = [
            p for p, kj in zip(PRIMITIVES, k, strict=True) if kj > 0 and p not in graph.turns
        ]
        if missing:
            raise InputError(str(args.poses), f"turns.{missing[0]}", "not in the pose file")
        return rotation, FixedTurn(k)
    radius = config.steering.default_radius_m
    waypoints = []
    if args.target is not None:
        waypoints = [parse_target(args.target, radius)]
    elif args.waypoints is not None:
        waypoints = load_waypoints(args.waypoints, radius)
    calibration, fluid = _calibration(args, config, graph)
    pilot = (
        teleop(calibration, config.steering, graph.cycle_period)
        if teleop is not None
        else WaypointPilot(waypoints, calibration, config.steering, graph.cycle_period)
    )
    pilot.calibration_fluid = fluid
    return rotation, pilot


def _calibration(
    args: argparse.Namespace, config: Config, graph: PoseGraph
) -> tuple[Calibration, str]:
    """The rate-vs-k table to steer by and the fluid model it was measured in; InputError
    if it or a needed primitive is missing."""
    if args.calibration is not None and not args.calibration.exists():
        raise InputError(str(args.calibration), "--calibration", "file not found")
    cal_path = args.calibration or calibration_path(args.poses)
    if not cal_path.exists():
        raise InputError(str(cal_path), "-", "no calibration: run dynswim steer calibrate "
                         f"--robot {args.robot} --poses {args.poses} --write")  # fmt: skip
    calibration, fluid = load_calibration(cal_path, config.robot.name)
    for prim in ("yaw+", "yaw-", "pitch+", "pitch-"):
        if prim not in graph.turns:
            raise InputError(str(args.poses), f"turns.{prim}", "steering needs it")
    return calibration, fluid


class StartFailed(Exception):
    """Open, prepare or arm failed: the run never started (torque was not enabled)."""


def run(args: argparse.Namespace) -> int:
    """Validate every input, then swim; 0 on success, 1 if the run failed, 130 if stopped."""
    code, summary = execute(args)
    with interrupts_held() as held:  # a late second signal must not cut the report short
        report(args, summary)
    return EXIT_INTERRUPTED if held else code


def report(args: argparse.Namespace, summary: dict[str, Any]) -> None:
    """Print the summary: JSON with ``--json``, else the human-readable table."""
    if args.json:
        sys.stdout.write(json.dumps(summary) + "\n")
    else:
        print_summary(summary)


def execute(args: argparse.Namespace) -> tuple[int, dict[str, Any]]:
    """Validate every input, swim, write the run directory; return the exit code (0 ok,
    1 failed, 130 interrupted) and the summary. Bad input raises InputError before any run
    directory exists. In-process callers (sweeps, tests) parse ``swim`` arguments with
    :func:`controller.cli.main.build_parser` and call this."""
    if args.port is not None:
        if not args.port.strip():
            raise InputError("argument", "--port", "must name a serial device")
        if args.backend != "dynamixel":
            raise InputError(
                "argument",
                "--port",
                f"the {args.backend} backend has no port (use --backend dynamixel)",
            )
        args.overrides.append(f"bus.port={args.port}")
    config = config_from_args(args)
    graph = load_pose_graph(args.poses, config.robot, config.variation.stroke_time_scale)
    duration = duration_from_args(args)
    check_ticks(duration, config, "--seconds" if args.seconds is not None else "--frames/--fps")
    steering = steering_from_args(args, config, graph)
    check_out_dir(args.out or Path("runs"), must_be_new=args.out is not None)
    views = view_request(args)
    rig = build_rig(args.backend, config, str(args.robot), args)
    try:
        pilot = steering[1] if steering is not None else None
        if isinstance(pilot, WaypointPilot):
            if rig.pose_source is None:
                raise InputError("argument", "--target", f"the {args.backend} backend has no "
                                 "pose source to steer by (configure a tracker)")  # fmt: skip
            pilot.fresh = getattr(rig.pose_source, "fresh", None)
        if views.wanted and rig.pose_source is None:
            raise InputError("argument", views.wanted, f"the {args.backend} backend has no "
                             "body pose to draw (configure a tracker)")  # fmt: skip
        if isinstance(pilot, TeleopPilot):
            pilot.bus = bus_health(rig.hardware)  # its status line shows the bus's health
        attach = getattr(getattr(pilot, "keys", None), "attach", None)
        viewer = None
        if attach is not None:
            attach(rig.view)  # a key source that shows the twin (teleop --viewer)
        elif args.viewer:
            from controller.steering.teleop import LiveViewer

            viewer = LiveViewer(rig.view, pace=args.backend == "twin")
            rig.probes.append(viewer)
        try:
            code, summary = _swim(args, config, graph, duration, rig, steering)
        finally:
            if viewer is not None:
                viewer.close()
    finally:
        rig.close()
    made = (
        code == EXIT_INTERRUPTED
        or summary["ticks"] == 0
        or make_views(Path(summary["run_dir"]), views, args.fps)
    )  # after the run and its rig are closed: the views are made from the run directory
    if not made:
        return EXIT_FAILED, summary  # the video or recording said why on stderr
    return code, summary


def _swim(
    args: argparse.Namespace,
    config: Config,
    graph: PoseGraph,
    duration: float,
    rig: Rig,
    steering: tuple[RotationLayer, Pilot] | None,
) -> tuple[int, dict[str, Any]]:
    """Write the run directory, run the rig, write the summary (see :func:`execute`)."""
    pilot = steering[1] if steering is not None else None
    run_dir = args.out if args.out is not None else new_run_dir(Path("runs"), args.backend)
    run_dir.mkdir(parents=True, exist_ok=True)
    run_dir = run_dir.resolve()
    started = datetime.now(UTC)
    resolved = config_dict(config)
    write_yaml(run_dir / "config.yaml", resolved)
    write_yaml(run_dir / "poses.yaml", load_yaml(args.poses))
    hw = rig.hardware
    columns = telemetry_columns(hw.joints, rig.probes)
    (run_dir / "telemetry.schema.json").write_text(
        json.dumps(column_schema(columns), indent=1) + "\n", encoding="utf-8"
    )
    telemetry = TelemetryWriter(run_dir / "telemetry.csv", columns)
    run_log = talk.attach_run_log(run_dir)
    bus_backend = args.backend != "twin"
    log.info("%s on %s: %s, stroke %s, %.1f s; run dir %s", config.robot.name, args.backend,
             args.robot, graph.name, duration, run_dir)  # fmt: skip
    cal_fluid = getattr(pilot, "calibration_fluid", None)
    if cal_fluid is not None and cal_fluid != config.fluid.model:
        log.warning("the steering calibration was measured with fluid %s, this run is %s: "
                    "its turn rates will differ and a course may not converge", cal_fluid,
                    config.fluid.model)  # fmt: skip
    result = LoopResult()
    interrupted = False
    lifted = None  # the nice value to put back after a bus run
    with interrupts_as_keyboard_interrupt():  # SIGTERM as Ctrl-C, in-process callers too
        try:
            try:
                log.info("checking the servos" if bus_backend else "building the twin")
                if signals.pending:  # a signal that an import swallowed: stop before starting
                    raise KeyboardInterrupt
                if bus_backend:  # before open: the mock's bus threads inherit it
                    lifted = raise_priority()
                    log.info("scheduling priority: nice %d", os.getpriority(os.PRIO_PROCESS, 0))
                hw.open()
                if bus_backend:
                    bridge = getattr(hw, "bridge", hw)  # the mock wraps the real bridge
                    log.debug("servos ok: %s", getattr(bridge, "info", {}))
                rig.prepare(graph.matrix[graph.initial])
                gc.collect()  # start-up's garbage now, then none of it scanned in the loop
                gc.freeze()
                hw.arm()
                if bus_backend:
                    log.info("torque ON (Ctrl-C turns it off)")
                if rig.lead_in_s > 0:
                    log.info("lead-in %.1f s to the first pose", rig.lead_in_s)
            except HardwareFault as exc:
                raise StartFailed(str(exc)) from exc
            result = run_loop(
                hw,
                PoseGraphRunner(graph),
                PDGains.from_robot(config.robot),
                duration,
                telemetry,
                rig.pose_source,
                rig.probes,
                rig.mode,
                rig.lead_in_s,
                steering,
                progress=lambda r, t, pose: log.info(progress_line(r, t, duration, pose, rig)),
                result=result,  # filled as it runs: kept if a second signal cuts the loop short
            )
            interrupted = result.interrupted
        except StartFailed as exc:
            result.status, result.reason = "failed", f"start-up: {exc}"
        except KeyboardInterrupt:
            interrupted = True
            result.status, result.reason = "failed", "interrupted (Ctrl-C or SIGTERM)"
        finally:
            with interrupts_held() as held:  # a further signal waits for torque off
                hw.close()
                if bus_backend:
                    log.info("torque off")
                telemetry.close()
                gc.unfreeze()
                restore_priority(lifted)
                log.debug("telemetry: %d ticks in %s", result.ticks, run_dir / "telemetry.csv")
        if held and not interrupted:
            interrupted = True
            if result.status == "ok":
                result.status, result.reason = "failed", "interrupted (Ctrl-C or SIGTERM)"
        with interrupts_held() as held:  # and for the run record
            summary = make_summary(
                result, args.backend, run_dir, graph.cycle_period, config.robot.total_mass_kg
            )
            summary.update(rig.info)
            summary.update(course_summary(pilot, result.sim_time_s))
            summary.update(rig.report())
            command = getattr(args, "command_line", None) or sys.argv[1:]
            summary.update(provenance(command, resolved, started))
            write_summary(run_dir / "summary.json", uniform(summary))
            log.log(logging.INFO if result.status == "ok" else logging.WARNING, "run %s%s",
                    result.status, f": {result.reason}" if result.reason else "")  # fmt: skip
            talk.detach(run_log)
    if interrupted or held:
        return EXIT_INTERRUPTED, summary
    return (0 if result.status == "ok" else EXIT_FAILED), summary


def make_summary(
    result: LoopResult, backend: str, run_dir: Path, cycle_period_s: float, mass_kg: float
) -> dict[str, Any]:
    """The summary.json object of a run (the DESIGN.md contract). ``cost_of_transport`` is
    the joints' positive work over weight times forward distance (dimensionless)."""

    def num(x: float) -> float | None:
        return round(x, 6) if math.isfinite(x) else None

    start, end = result.start, result.end
    fwd = lat = vert = disp = heading = math.nan
    if start is not None and end is not None:
        d = end.com - start.com
        fwd, lat, vert = float(d[0]), float(d[1]), float(d[2])
        disp = math.sqrt(fwd * fwd + lat * lat + vert * vert)
        dh = end.heading - start.heading
        heading = math.degrees(math.atan2(math.sin(dh), math.cos(dh)))
    xs = result.cycle_com_x
    advances = [num(b - a) for a, b in itertools.pairwise(xs)]
    sim_t = result.sim_time_s
    return {
        "status": result.status,
        "reason": result.reason,
        "backend": backend,
        "forward_m": num(fwd),
        "lateral_m": num(lat),
        "vertical_m": num(vert),
        "displacement_m": num(disp),
        "heading_change_deg": num(heading),
        "mean_speed_mps": num(fwd / sim_t) if sim_t > 0 else None,
        "sim_time_s": num(sim_t),
        "wall_time_s": num(result.wall_time_s),
        "realtime_factor": num(sim_t / result.wall_time_s) if result.wall_time_s > 0 else None,
        "ticks": result.ticks,
        "stroke_cycles": result.cycles,
        "stroke_rate_hz": num(measured_rate(result.cycle_t)),
        "stroke_rate_nominal_hz": num(1.0 / cycle_period_s),
        "cycle_advance_m": advances,
        "mean_power_w": num(result.joint_work_j / sim_t) if sim_t > 0 else None,
        "cost_of_transport": (
            num(result.positive_joint_work_j / (mass_kg * GRAVITY * fwd))
            if math.isfinite(fwd) and fwd > 0
            else None
        ),
        "run_dir": str(run_dir),
    }


def course_summary(pilot: Pilot | None, sim_time_s: float) -> dict[str, Any]:
    """Summary fields of a course: waypoints passed (and when, s after the stroke began),
    path length (m), how far and how fast the travel direction turned, the tightest
    quarter turn (m); zeros and nulls when the run had no course."""

    def num(x: float) -> float | None:
        return round(x, 6) if math.isfinite(x) else None

    if not isinstance(pilot, WaypointPilot):
        return {"waypoints_reached": 0, "waypoints_total": 0, "waypoint_times_s": [],
                "path_length_m": None, "turned_deg": None, "mean_turn_rate_deg_s": None,
                "max_turn_rate_deg_s": None, "turn_radius_90_m": None,
                "steering_held_ticks": 0, "go_arounds": 0}  # fmt: skip
    log = pilot.log
    presses = getattr(pilot, "presses", None)  # a teleop pilot: its target is never reached
    extra = {} if presses is None else {"key_presses": presses}
    return {
        **extra,
        "waypoints_reached": len(log.reached_at),
        "waypoints_total": len(pilot.waypoints) if presses is None else 0,
        "waypoint_times_s": [num(t) for t in log.reached_at],
        "path_length_m": num(log.path_length_m),
        "turned_deg": num(log.turned_deg),
        "mean_turn_rate_deg_s": num(log.turned_deg / sim_time_s) if sim_time_s > 0 else None,
        "max_turn_rate_deg_s": num(log.max_turn_rate(pilot.window_s)),
        "turn_radius_90_m": num(log.turn_radius_90()),
        "steering_held_ticks": log.held_ticks,
        "go_arounds": log.go_arounds,
        "calibration_fluid_model": getattr(pilot, "calibration_fluid", None),
        "steering_mode": "bank" if pilot.bank else "direct",
    }


def progress_line(r: LoopResult, t: float, duration: float, pose: Any, rig: Rig) -> str:
    """``t 4.2/6.7 s, stroke 3, forward 2.10 m[, bus 1.1 ms, 0 errors]``."""
    line = f"t {t:.1f}/{duration:.1f} s, stroke {r.cycles}"
    if r.start is not None and math.isfinite(float(pose.com[0])):
        line += f", forward {float(pose.com[0] - r.start.com[0]):.2f} m"
    bus = bus_health(rig.hardware)
    if bus is not None:
        b = bus()
        line += f", bus {b.get('mean_cycle_ms', math.nan):.2f} ms, {b.get('errors', 0)} errors"
    return line


def bus_health(hw: object) -> Callable[[], dict[str, Any]] | None:
    """The bus backend's counters so far (the summary's ``bus`` field), or None off a bus."""
    bus = getattr(hw, "bus_summary", None) or getattr(
        getattr(hw, "bridge", None), "bus_summary", None
    )
    return bus if callable(bus) else None


def measured_rate(cycle_t: list[float]) -> float:
    """Stroke cycles per second between the first and last whole cycle's start (the first
    entry is the stroke's start, a cycle start only if the graph begins on one); NaN if the
    run had fewer than two cycle starts after it."""
    starts = cycle_t[1:]
    if len(starts) < 2:
        return math.nan
    return (len(starts) - 1) / (starts[-1] - starts[0])


def print_summary(s: dict[str, Any]) -> None:
    """Human-readable summary on stdout."""

    def f(key: str, unit: str = "") -> str:
        v = s.get(key)
        return "n/a" if v is None else f"{v:.3f}{unit}"

    fluid = f", fluid {s['fluid_model']}" if s.get("fluid_model") else ""
    clock = "of stroke" if s.get("bus") else "simulated"  # a bus backend runs on the wall clock
    bus = s.get("bus")
    bus_line = (
        [f"bus         {bus['cycles']} cycles, {bus['errors']} errors, {bus['retries']} retries, "
         f"{bus['failed_cycles']} failed, mean {bus['mean_cycle_ms']:.2f} ms, worst tick gap "
         f"{bus['max_tick_gap_ms']:.1f} ms, {bus.get('missed_periods', 0)} missed periods"]
        if isinstance(bus, dict) else []
    )  # fmt: skip
    trk = s.get("tracker")
    tracker_line = (
        [f"tracker     {trk['packets']} packets: {trk['good']} good, {trk['stale']} stale, "
         f"{trk['out_of_order']} out of order, {trk.get('ahead', 0)} ahead, "
         f"{trk.get('jumped', 0)} jumped, {trk['malformed']} malformed; longest gap "
         f"{'n/a' if trk['max_gap_s'] is None else format(trk['max_gap_s'], '.3f') + ' s'}, "
         f"{'fresh' if trk['fresh_at_end'] else 'NOT fresh'} at the end"]
        if isinstance(trk, dict) else []
    )  # fmt: skip
    lines = [
        f"status      {s['status']}" + (f" ({s['reason']})" if s.get("reason") else ""),
        f"backend     {s['backend']}{fluid}",
        f"forward     {f('forward_m', ' m')}   lateral {f('lateral_m', ' m')}   "
        f"vertical {f('vertical_m', ' m')}",
        f"speed       {f('mean_speed_mps', ' m/s')}   "
        f"heading change {f('heading_change_deg', ' deg')}",
        f"power       {f('mean_power_w', ' W')} mean at the joints   "
        f"cost of transport {f('cost_of_transport')}",
        f"strokes     {s['stroke_cycles']} at {f('stroke_rate_hz', ' Hz')}",
        f"time        {f('sim_time_s', ' s')} {clock} in {f('wall_time_s', ' s')} "
        f"({f('realtime_factor', 'x')} real time), {s['ticks']} ticks",
        *bus_line,
        *(
            [
                f"course      {s['waypoints_reached']} of {s['waypoints_total']} waypoints, "
                f"path {f('path_length_m', ' m')}, turned {f('turned_deg', ' deg')}, "
                f"quarter-turn radius {f('turn_radius_90_m', ' m')}"
            ]
            if s.get("waypoints_total")
            else []
        ),
        *tracker_line,
        f"run dir     {s['run_dir']}",
    ]
    print("\n".join(lines))
