"""What can go wrong on the virtual bus: reply loss, damage and delay, and faults scheduled on
one servo. Plain data, importable without the SDK (the CLI parses fault options with it)."""

from __future__ import annotations

from dataclasses import dataclass, field

FAULT_KINDS = ("vanish", "overheat", "overload")


@dataclass
class ScheduledFault:
    """``kind`` happens to servo ``dxl_id`` once the bus clock passes ``at`` (s)."""

    kind: str
    dxl_id: int
    at: float = 0.0


@dataclass
class Faults:
    """What goes wrong on the bus. Probabilities are per status packet; ``delay_s`` is added
    before every reply; scheduled faults hit one servo at a time on the bus clock."""

    drop: float = 0.0
    corrupt: float = 0.0
    delay_s: float = 0.0
    scheduled: list[ScheduledFault] = field(default_factory=list)
    seed: int = 0
