"""Whether a run's links held: the ``degraded`` verdict from the bus and pose counters.

A run can end with every servo driven and every command sent, and still not have been the
run it was asked to be: ticks late, control periods with no tick, bus cycles that kept the
last good state, steering held for want of a fresh pose. Past ``control.degraded_budget``
(a fraction) such a run ends ``degraded`` (exit 1), not ``ok``; the summary's ``link``
object gives the counts and the budget, and :class:`LinkWatch` warns while it runs.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Mapping
from typing import Any

log = logging.getLogger("dynswim.health")

# (key in the bus summary, what it counts, its denominator: "periods" or "cycles")
BUS_BUDGETS = (
    ("overruns", "control ticks late", "periods"),
    ("missed_periods", "control periods with no tick", "periods"),
    ("failed_cycles", "bus cycles failed (the last good state kept)", "cycles"),
    ("errors", "bus transfers failed (lost or damaged replies, retried)", "cycles"),
)


def link_report(
    bus: Mapping[str, Any] | None,
    tracker: Mapping[str, Any] | None,
    steering_ticks: int,
    held_ticks: int,
    budget: float,
) -> dict[str, Any]:
    """The summary's ``link`` object (see :func:`link_state`)."""
    return link_state(bus, tracker, steering_ticks, held_ticks, budget)[0]


def link_state(
    bus: Mapping[str, Any] | None,
    tracker: Mapping[str, Any] | None,
    steering_ticks: int,
    held_ticks: int,
    budget: float,
) -> tuple[dict[str, Any], list[str]]:
    """The summary's ``link`` object: the bus's late ticks, missed periods, failed cycles
    and transfer errors with what they are counted against (control periods, bus cycles),
    its longest time without a good cycle (``max_gap_ms``) and its budget (ms); the
    steering ticks held for want of a fresh pose, the tracker's good poses; the budget
    (a fraction) and the ``problems`` past it, each a sentence (none: the links held);
    with the kind of each problem (a key, the same from one check to the next)."""
    out: dict[str, Any] = {"budget_fraction": budget}
    problems: list[tuple[str, str]] = []  # (kind, sentence)
    if bus is not None:
        cycles = int(bus.get("cycles", 0))
        periods = cycles + int(bus.get("missed_periods", 0))
        whole = {"periods": periods, "cycles": cycles}
        out.update(
            late_ticks=int(bus.get("overruns", 0)),
            missed_periods=int(bus.get("missed_periods", 0)),
            failed_cycles=int(bus.get("failed_cycles", 0)),
            bus_errors=int(bus.get("errors", 0)),
            periods=periods,
            cycles=cycles,
            max_gap_ms=bus.get("max_gap_ms"),
            gap_budget_ms=bus.get("tick_gap_budget_ms"),
        )
        for key, what, per in BUS_BUDGETS:
            n, of = int(bus.get(key, 0)), whole[per]
            if of and n > budget * of:
                problems.append((key, f"{n} of {of} {what} ({100 * n / of:.1f}%, "
                                 f"budget {100 * budget:g}%)"))  # fmt: skip
    if tracker is not None:
        good = int(tracker.get("good", 0))
        out["tracker_good_poses"] = good
        if good == 0:
            problems.append(("tracker", "the tracker never gave a good pose"))
    out.update(steering_ticks=steering_ticks, steering_held_ticks=held_ticks)
    if steering_ticks and held_ticks > budget * steering_ticks:
        problems.append(("held", f"steering held for want of a fresh pose on {held_ticks} of "
                         f"{steering_ticks} ticks ({100 * held_ticks / steering_ticks:.1f}%, "
                         f"budget {100 * budget:g}%)"))  # fmt: skip
    out["problems"] = [text for _, text in problems]
    return out, [kind for kind, _ in problems]


def verdict(status: str, reason: str | None, link: Mapping[str, Any]) -> tuple[str, str | None]:
    """A run ``ok`` so far becomes ``degraded`` when its link has problems (the reason lists
    them); a failed run stays failed (its reason is the first thing that went wrong)."""
    problems = link.get("problems") or []
    if status != "ok" or not problems:
        return status, reason
    return "degraded", "; ".join(problems)


class LinkWatch:
    """Warns, once per kind, while a run goes on, when a link passes its budget so far.

    A telemetry probe with no columns: each tick's :meth:`sample` counts, and every
    ``every`` ticks (the control rate: once a second of run time, whatever the wall clock)
    it checks ``state()``, the current :func:`link_state`."""

    columns: tuple[str, ...] = ()

    def __init__(self, state: Callable[[], tuple[dict[str, Any], list[str]]], every: int) -> None:
        self.state = state
        self.every = max(1, every)
        self.warned: set[str] = set()
        self._ticks = 0

    def sample(self) -> list[float]:
        """Count a tick; check every :attr:`every` of them. No telemetry values."""
        self._ticks += 1
        if self._ticks % self.every == 0:
            self.check()
        return []

    def check(self) -> None:
        """Warn of each kind of problem not warned of before."""
        report, kinds = self.state()
        for kind, problem in zip(kinds, report["problems"], strict=True):
            if kind not in self.warned:
                self.warned.add(kind)
                log.warning("warning: link degraded so far: %s", problem)
