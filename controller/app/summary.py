"""What a run reports: the summary.json object, the course fields, the progress line."""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

from controller.app.backends import Rig
from controller.steering.pilot import Pilot
from controller.steering.trajectory import WaypointPilot
from controller.stroke.loop import LoopResult

GRAVITY = 9.81  # m/s², for the cost of transport


def make_summary(
    result: LoopResult, backend: str, run_dir: Path, cycle_period_s: float, mass_kg: float
) -> dict[str, Any]:
    """The summary.json object of a run. ``cost_of_transport`` is the joints' positive work
    over weight times forward distance (dimensionless)."""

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


def flood_named(summary: dict[str, Any]) -> str | None:
    """The summary's reason, with the tracker's flood named when a failed run had one: a
    stalled loop or a silent bus then says what was taking the host's time."""
    reason = summary.get("reason")
    tracker = summary.get("tracker")
    flood = tracker.get("flood", 0) if isinstance(tracker, dict) else 0
    if summary.get("status") == "ok" or not reason or not flood:
        return reason
    return (f"{reason} (meanwhile the tracker received a flood: {flood} packets past "
            "tracker.max_packet_rate_hz, dropped unread)")  # fmt: skip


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


def held_ticks(pilot: Pilot | None) -> int:
    """Ticks a waypoint pilot held its course for want of a fresh pose so far (0 without)."""
    return pilot.log.held_ticks if isinstance(pilot, WaypointPilot) else 0


def progress_line(r: LoopResult, t: float, duration: float, pose: Any, rig: Rig) -> str:
    """``t 4.2/6.7 s, stroke 3, forward 2.10 m[, bus 1.1 ms, 0 errors]``: the stroke
    cycles so far are the cycle starts after the stroke's start (``r.cycles`` is set only
    when the loop ends)."""
    line = f"t {t:.1f}/{duration:.1f} s, stroke {max(r.cycles, len(r.cycle_t) - 1)}"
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
