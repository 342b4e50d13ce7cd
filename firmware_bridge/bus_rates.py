"""The baud rates of a Dynamixel X-series bus: the ones a servo takes, the ones a robot
config takes, the order they are looked at, and how they are said."""

from __future__ import annotations

import typing

from controller.config.schema import Bus
from firmware_bridge.control_table import BAUD_RATES

SCAN_RATES = (57_600, 115_200, 1_000_000, 2_000_000, 3_000_000, 4_000_000)
ALL_RATES = tuple(sorted(BAUD_RATES.values()))  # every rate an X-series servo can be set to
FACTORY_ID, FACTORY_BAUD = 1, 57_600  # a servo as it ships (e-manual)
# every rate an X-series servo takes, the most used first: the factory's, Dynamixel's 1 Mbps,
# the fast ones, then the rare ones (9600 bps: each broadcast ping there waits ~4.5 s)
LOOK_ORDER = (FACTORY_BAUD, 1_000_000, 4_000_000, 2_000_000, 3_000_000, 115_200, 4_500_000,
              9_600)  # fmt: skip
assert sorted(LOOK_ORDER) == list(ALL_RATES)
CONFIG_RATES: tuple[int, ...] = typing.get_args(Bus.model_fields["baudrate"].annotation)


def rate_text(bps: int) -> str:
    """``4 Mbps``, ``57600 bps``: a baud rate (bps) as people say it."""
    return f"{bps / 1e6:g} Mbps" if bps >= 1_000_000 else f"{bps} bps"
