"""Pilots: what chooses the rotation primitives' k_j each tick (the trajectory layer, a
fixed turn for calibration, teleop). The control loop asks one after every pose update."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from controller.errors import InputError
from controller.interfaces import F64, BodyPose
from controller.steering.primitives import PRIMITIVES
from controller.steering.rotation import K_MAX


class Pilot(Protocol):
    """Chooses k_j (one per primitive, in :data:`PRIMITIVES` order) from the body pose."""

    done: bool  # the pilot's task is over (the last waypoint reached): the run may end

    def update(self, pose: BodyPose, t: float) -> F64:
        """k_j for the next tick, given the pose at time ``t`` (s)."""

    def target(self) -> F64:
        """Where it steers to (m, world), NaN when it has no target."""


@dataclass
class FixedTurn:
    """The same k_j every tick (open loop): a calibration run, or ``swim --turn``."""

    k: F64
    done: bool = False
    _nan: F64 = field(default_factory=lambda: np.full(3, math.nan))

    def update(self, pose: BodyPose, t: float) -> F64:
        """The fixed k_j."""
        return self.k

    def target(self) -> F64:
        """No target."""
        return self._nan


def parse_turns(items: list[str], source: str = "argument", key: str = "--turn") -> F64:
    """k_j from ``PRIM=K`` items (e.g. ``yaw+=1.5``); InputError naming the bad one."""
    k = np.zeros(len(PRIMITIVES))
    given: set[str] = set()
    for item in items:
        name, sep, value = item.partition("=")
        if not sep or name not in PRIMITIVES:
            raise InputError(
                source, key, f"{item!r}: expected PRIMITIVE=K, PRIMITIVE one of "
                f"{', '.join(PRIMITIVES)}"
            )  # fmt: skip
        try:
            kv = float(value)
        except ValueError:
            kv = math.nan
        if not 0.0 <= kv <= K_MAX:
            raise InputError(source, key, f"{item!r}: k must be a number in [0, {K_MAX:g}]")
        if name in given:  # even as PRIM=0: which of the two was meant is not ours to guess
            raise InputError(source, key, f"{item!r}: {name} given twice")
        given.add(name)
        k[PRIMITIVES.index(name)] = kv
    return k
