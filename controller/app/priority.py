"""A higher CPU scheduling priority for the real-time side of a run, where the OS permits it:
a control loop (or the virtual servos standing in for hardware) that waits behind other
programs misses its deadlines and lets the servos' Bus Watchdog trip."""

from __future__ import annotations

import contextlib
import os

REALTIME_NICE = -10  # nice value asked for: well ahead of ordinary (0) and background (10) work


def raise_priority(nice: int = REALTIME_NICE) -> int | None:
    """Raise the calling thread's priority to ``nice`` (Linux keeps one per thread; threads
    it starts afterwards inherit it) if that is permitted (root, CAP_SYS_NICE or an
    RLIMIT_NICE that allows it); never lowers it. Returns the nice value it had if it was
    raised (for :func:`restore_priority`), else None."""
    try:
        before = os.getpriority(os.PRIO_PROCESS, 0)
        if before <= nice:
            return None
        os.setpriority(os.PRIO_PROCESS, 0, nice)
    except (OSError, AttributeError):  # not permitted, or no such call on this system
        return None
    return before


def restore_priority(before: int | None) -> None:
    """Put back the nice value :func:`raise_priority` returned (None: nothing to undo), so an
    in-process caller's thread does not keep the run's priority."""
    if before is not None:
        with contextlib.suppress(OSError):  # lowering one's own priority is always allowed
            os.setpriority(os.PRIO_PROCESS, 0, before)
