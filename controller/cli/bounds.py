"""Bounds of the CLI's numeric options that no config field checks: worker counts, sweep
points, replay speed, teleop distances. Each refusal is one line naming the option."""

from __future__ import annotations

import math

from controller.config.robot import MAX_COORD_M
from controller.errors import InputError

MAX_WORKERS = 256  # local processes: far past any lab machine's cores
MIN_SPEED, MAX_SPEED = 1e-3, 1e3  # tracker replay's time scale: 17 min a second .. 1000x
MAX_LEAD_M = MAX_COORD_M  # m, teleop's --lead and --step: no tank (or config) is larger


def check_workers(workers: int | None, cluster: str | None) -> None:
    """``--workers``: None (the cores) or 1..:data:`MAX_WORKERS`, and not with ``--cluster``."""
    if workers is None:
        return
    if not 1 <= workers <= MAX_WORKERS:
        raise InputError("argument", "--workers", f"{workers} must be between 1 and {MAX_WORKERS}")
    if cluster is not None:
        raise InputError("argument", "--workers", "a --cluster brings its own workers")


def check_speed(speed: float) -> None:
    """``tracker replay --speed``: a finite time scale in [MIN_SPEED, MAX_SPEED]."""
    if not (math.isfinite(speed) and MIN_SPEED <= speed <= MAX_SPEED):
        raise InputError("argument", "--speed", f"{speed!r} must be a number between "
                         f"{MIN_SPEED:g} and {MAX_SPEED:g}")  # fmt: skip


def check_distance(flag: str, metres: float) -> None:
    """A teleop distance (``--lead``, ``--step``): finite, in (0, MAX_LEAD_M] m."""
    if not (math.isfinite(metres) and 0 < metres <= MAX_LEAD_M):
        raise InputError("argument", flag, f"{metres!r} must be a number in (0, {MAX_LEAD_M:g}] m")
