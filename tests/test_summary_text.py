"""The human-readable summary ``swim`` prints: each figure on its line, with its unit, and
the bus, course and tracker lines only for runs that had them."""

from __future__ import annotations

from typing import Any

from controller.app.summary_text import summary_lines

TWIN: dict[str, Any] = {
    "status": "ok", "backend": "twin", "fluid_model": "stokes", "forward_m": 1.5,
    "lateral_m": -0.02, "vertical_m": None, "mean_speed_mps": 0.3, "heading_change_deg": 2.0,
    "mean_power_w": 4.25, "cost_of_transport": 0.125, "stroke_cycles": 5,
    "stroke_rate_hz": 1.0, "sim_time_s": 5.0, "wall_time_s": 2.5, "realtime_factor": 2.0,
    "ticks": 2500, "run_dir": "runs/r",
}  # fmt: skip


def test_a_twin_run_says_each_figure_with_its_unit() -> None:
    assert summary_lines(TWIN) == [
        "status      ok",
        "backend     twin, fluid stokes",
        "forward     1.500 m   lateral -0.020 m   vertical n/a",
        "speed       0.300 m/s   heading change 2.000 deg",
        "power       4.250 W mean at the joints   cost of transport 0.125",
        "strokes     5 at 1.000 Hz",
        "time        5.000 s simulated in 2.500 s (2.000x real time), 2500 ticks",
        "run dir     runs/r",
    ]


def test_a_bus_run_with_a_course_and_a_tracker_has_their_lines() -> None:
    bus = {"cycles": 100, "errors": 1, "retries": 2, "failed_cycles": 0, "mean_cycle_ms": 1.5,
           "max_tick_gap_ms": 12.25, "missed_periods": 3}  # fmt: skip
    tracker = {"packets": 10, "good": 8, "stale": 1, "out_of_order": 1, "ahead": 0,
               "jumped": 0, "malformed": 0, "max_gap_s": None, "fresh_at_end": False}  # fmt: skip
    course = {"waypoints_total": 3, "waypoints_reached": 2, "path_length_m": 4.0,
              "turned_deg": 90.0, "turn_radius_90_m": 0.5}  # fmt: skip
    s = {**TWIN, "status": "failed", "reason": "a servo stopped answering", "backend": "mock",
         "fluid_model": None, "bus": bus, "tracker": tracker, **course}  # fmt: skip
    lines = summary_lines(s)
    assert lines[0] == "status      failed (a servo stopped answering)"
    assert lines[1] == "backend     mock"
    assert lines[6].startswith("time        5.000 s of stroke in")  # the wall clock's
    assert lines[7] == ("bus         100 cycles, 1 errors, 2 retries, 0 failed, mean 1.50 ms, "
                        "worst tick gap 12.2 ms, 3 missed periods")  # fmt: skip
    assert lines[8] == ("course      2 of 3 waypoints, path 4.000 m, turned 90.000 deg, "
                        "quarter-turn radius 0.500 m")  # fmt: skip
    assert lines[9] == ("tracker     10 packets: 8 good, 1 stale, 1 out of order, 0 ahead, "
                        "0 jumped, 0 malformed; longest gap n/a, NOT fresh at the end")  # fmt: skip
    assert lines[10] == "run dir     runs/r"
