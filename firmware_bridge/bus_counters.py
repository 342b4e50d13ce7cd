"""What the bus did during a run: the counters of the summary's ``bus`` object, and the
telemetry probe of each tick's bus time."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Protocol


@dataclass
class BusCounters:
    """What the bus did during a run (the summary's ``bus`` field)."""

    cycles: int = 0
    errors: int = 0
    retries: int = 0
    failed_cycles: int = 0
    overruns: int = 0  # ticks that started after their deadline
    missed_periods: int = 0  # control periods that passed with no tick at all
    cycle_time_s: float = 0.0
    max_gap_s: float = 0.0  # the longest time between the starts of two cycles
    max_silence_s: float = 0.0  # the longest time between two packets the host sent
    max_unheard_s: float = 0.0  # the longest time without a good cycle (armed)
    gap_budget_s: float = 0.0  # a longer silence, or time without a good cycle, stops the run

    def summary(self) -> dict[str, Any]:
        """Plain-data view, times in ms."""
        mean = self.cycle_time_s / self.cycles if self.cycles else 0.0
        return {
            "cycles": self.cycles,
            "errors": self.errors,
            "retries": self.retries,
            "failed_cycles": self.failed_cycles,
            "overruns": self.overruns,
            "missed_periods": self.missed_periods,
            "mean_cycle_ms": round(mean * 1000.0, 4),
            "max_tick_gap_ms": round(self.max_gap_s * 1000.0, 3),
            "max_silence_ms": round(self.max_silence_s * 1000.0, 3),
            "max_gap_ms": round(self.max_unheard_s * 1000.0, 3),
            "tick_gap_budget_ms": round(self.gap_budget_s * 1000.0, 3),
        }


class TimedBridge(Protocol):
    """What :class:`BusProbe` reads of the bridge: the latest tick's transfer times (s)."""

    last_read_s: float
    last_write_s: float
    last_failed: bool


class BusProbe:
    """Telemetry: each tick's bus time (the previous write and this read, ms) and whether the
    read failed (the tick kept the last good state)."""

    columns: tuple[str, ...] = ("bus_cycle_ms", "bus_failed")

    def __init__(self, bridge: TimedBridge) -> None:
        self.bridge = bridge

    def sample(self) -> list[float]:
        """Values for :attr:`columns`."""
        b = self.bridge
        return [round((b.last_read_s + b.last_write_s) * 1000.0, 4), float(b.last_failed)]
