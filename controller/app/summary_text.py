"""A run's summary as the human-readable table ``swim`` prints (``--json`` prints the
object itself)."""

from __future__ import annotations

from typing import Any


def summary_lines(s: dict[str, Any]) -> list[str]:
    """A run's summary (summary.json's object) as the lines of its human-readable table:
    status, distances (m), speed (m/s), power (W), strokes, time (s); the bus, course and
    tracker lines when the run had them."""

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
    return lines
