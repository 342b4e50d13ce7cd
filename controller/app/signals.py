"""SIGINT and SIGTERM for the CLI: from the first line of ``main`` both take the interrupt
path (KeyboardInterrupt: a swim stops, turns torque off and writes what it measured), and
while torque goes off and the run record is written a further signal waits its turn."""

from __future__ import annotations

import signal
import sys
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from types import FrameType

SIGNALS = (signal.SIGINT, signal.SIGTERM)


pending: list[int] = []  # signals that came, even where their exception was swallowed
_depth = 0  # interrupts_as_keyboard_interrupt blocks open (main's, then a session's inside)


def _interrupt(signum: int, frame: FrameType | None) -> None:
    pending.append(signum)
    raise KeyboardInterrupt(f"signal {signum}")


def _quiet_unraisable(hook: object) -> object:
    """An unraisable-exception hook that keeps quiet about our KeyboardInterrupt (raised in
    a callback or destructor during an import, where Python can only print it): the signal
    is in :data:`pending`, and main ends the run as interrupted."""

    def quiet(unraisable: sys.UnraisableHookArgs) -> None:
        if unraisable.exc_type is KeyboardInterrupt and pending:
            return
        hook(unraisable)  # type: ignore[operator]

    return quiet


@contextmanager
def interrupts_as_keyboard_interrupt() -> Iterator[None]:
    """SIGINT and SIGTERM raise KeyboardInterrupt inside the block. Only the main thread
    may set handlers; elsewhere (a sweep's worker thread) this does nothing."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    global _depth
    if _depth == 0:  # a signal belongs to the run it came in (tests call main many times);
        pending.clear()  # a nested block (the session's inside main's) keeps what came
    _depth += 1
    previous = {s: signal.signal(s, _interrupt) for s in SIGNALS}
    hook = sys.unraisablehook
    sys.unraisablehook = _quiet_unraisable(hook)  # type: ignore[assignment]
    try:
        yield
    finally:
        sys.unraisablehook = hook
        for s, handler in previous.items():
            signal.signal(s, handler)
        _depth -= 1
        if _depth == 0:
            pending.clear()


@contextmanager
def interrupts_held() -> Iterator[list[int]]:
    """SIGINT and SIGTERM recorded, not raised, inside the block (torque off must finish and
    be confirmed; the run record must be written whole); yields the signals that came."""
    held: list[int] = []
    if threading.current_thread() is not threading.main_thread():
        yield held
        return

    def hold(signum: int, frame: FrameType | None) -> None:
        held.append(signum)

    previous = {s: signal.signal(s, hold) for s in SIGNALS}
    try:
        yield held
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)
