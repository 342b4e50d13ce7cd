"""What ``bus setup`` did to the one servo connected: the result, the refusal (and what was
changed before it), the journal a caller stopped part way reads, and the command that undoes
a change."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class SetupResult:
    """What ``bus setup`` changed on the one servo connected."""

    model: str
    old_id: int
    old_baudrate: int
    new_id: int
    new_baudrate: int
    interrupted: bool = False  # a stop request came while the change was being made


@dataclass
class SetupJournal:
    """What :func:`setup_servo` has done so far, for a caller stopped part way: whether a write
    to the servo was begun, and the outcome once it is known (set inside the critical
    section, so a stop request after it still finds it)."""

    writing: bool = False
    result: SetupResult | None = None
    refused: SetupRefused | None = None


class SetupRefused(Exception):
    """``bus setup`` will not go on (no servo, several servos, it did not take the change);
    the message says why, ``changed`` what was changed on the servo before it stopped
    (empty: nothing). Exit 1."""

    def __init__(self, message: str, changed: str = "", interrupted: bool = False) -> None:
        super().__init__(message)
        self.changed = changed
        self.interrupted = interrupted
        self.old: tuple[int, int] | None = None  # the servo's id and rate before, once found


def undo_command(port: str, done: SetupResult | SetupRefused) -> str:
    """``; to undo: dynswim bus setup ...`` when the servo on ``port`` was changed, else ""."""
    if isinstance(done, SetupRefused):
        if not done.changed or done.old is None:
            return ""
        old_id, old_rate = done.old
    elif (done.old_id, done.old_baudrate) == (done.new_id, done.new_baudrate):
        return ""
    else:
        old_id, old_rate = done.old_id, done.old_baudrate
    return f"; to undo: dynswim bus setup --port {port} --id {old_id} --baud {old_rate}"
