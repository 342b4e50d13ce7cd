"""The ``degraded`` verdict: each link count against its budget, and the warning while a run
goes on (the runs themselves: tests/test_hil.py, test_tracker.py, test_kill_matrix.py)."""

from __future__ import annotations

import logging
from typing import Any

import pytest

from controller.app.health import LinkWatch, link_report, link_state, verdict
from tests.helpers import dynswim_log


def bus(**counts: int) -> dict[str, Any]:
    """A bus summary of 1000 clean cycles, with ``counts`` changed."""
    out: dict[str, Any] = {"cycles": 1000, "errors": 0, "failed_cycles": 0, "overruns": 0,
                           "missed_periods": 0, "max_gap_ms": 10.0,
                           "tick_gap_budget_ms": 50.0}  # fmt: skip
    out.update(counts)
    return out


@pytest.mark.parametrize(
    ("counts", "words"),
    [
        ({"overruns": 60}, "60 of 1000 control ticks late (6.0%, budget 5%)"),
        ({"missed_periods": 60}, "60 of 1060 control periods with no tick (5.7%, budget 5%)"),
        ({"failed_cycles": 51}, "51 of 1000 bus cycles failed"),
        ({"errors": 200}, "200 of 1000 bus transfers failed"),
    ],
)
def test_each_bus_count_past_its_budget_is_named(counts: dict[str, int], words: str) -> None:
    link = link_report(bus(**counts), None, 0, 0, 0.05)
    assert len(link["problems"]) == 1 and link["problems"][0].startswith(words)
    assert verdict("ok", None, link) == ("degraded", link["problems"][0])


def test_counts_at_the_budget_are_ok_and_a_failed_run_stays_failed() -> None:
    link = link_report(bus(overruns=50, missed_periods=52, failed_cycles=50, errors=50), None,
                       0, 0, 0.05)  # fmt: skip
    assert link["problems"] == [] and verdict("ok", None, link) == ("ok", None)
    assert link["late_ticks"] == 50 and link["periods"] == 1052 and link["max_gap_ms"] == 10.0
    bad = link_report(bus(overruns=500), None, 0, 0, 0.05)
    assert verdict("failed", "stalled", bad) == ("failed", "stalled")


def test_a_silent_tracker_and_held_steering_are_degraded() -> None:
    link = link_report(None, {"good": 0}, 301, 301, 0.05)
    assert link["problems"] == [
        "the tracker never gave a good pose",
        "steering held for want of a fresh pose on 301 of 301 ticks (100.0%, budget 5%)",
    ]
    assert link_report(None, {"good": 40}, 300, 15, 0.05)["problems"] == []  # 5%: at it
    assert "late_ticks" not in link  # no bus, no bus counts


def test_the_watch_warns_once_per_kind_on_the_run_clock(caplog: pytest.LogCaptureFixture) -> None:
    """Checked every ``every`` ticks (run time, not wall time); each kind warned once."""
    counts = {"overruns": 0}
    calls = []

    def report() -> tuple[dict[str, Any], list[str]]:
        calls.append(1)
        return link_state(bus(**counts), None, 0, 0, 0.05)

    watch = LinkWatch(report, every=100)
    with dynswim_log(caplog) as records:
        for tick in range(1, 501):
            counts["overruns"] = tick  # late from the start
            assert watch.sample() == []
    assert len(calls) == 5 and watch.columns == ()
    assert [r.levelno for r in records] == [logging.WARNING]
    assert "link degraded so far: 100 of 1000 control ticks late" in records[0].getMessage()
