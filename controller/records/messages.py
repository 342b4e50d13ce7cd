"""What a run says while it runs: phase and progress lines on stderr through Python logging
(logger ``dynswim``), quiet under ``--json`` or ``-q``, more under ``-v``, and a copy of
every message in the run directory's ``run.log``."""

from __future__ import annotations

import logging
import sys
from pathlib import Path

log = logging.getLogger("dynswim")
_FORMAT = "%(asctime)s %(levelname)s %(name)s: %(message)s"


class _Console(logging.StreamHandler):  # type: ignore[type-arg]
    """A stream handler on whatever ``sys.stderr`` is when a message comes (a caller that
    swaps stderr, as pytest's capture does, must not leave it writing to a closed file)."""

    def __init__(self) -> None:
        super().__init__(sys.stderr)

    _dynswim_console = True  # what tests look for to remove it

    @property
    def stream(self) -> object:
        """The current ``sys.stderr``."""
        return sys.stderr

    @stream.setter
    def stream(self, value: object) -> None:
        pass  # always sys.stderr


def setup(verbosity: int = 0, quiet: bool = False) -> None:
    """Send ``dynswim`` messages to stderr: warnings only when ``quiet``, else info (phases,
    progress), debug with ``verbosity`` > 0. Safe to call again (reconfigures)."""
    level = logging.WARNING if quiet else (logging.DEBUG if verbosity > 0 else logging.INFO)
    for h in [h for h in log.handlers if isinstance(h, _Console)]:
        log.removeHandler(h)
    handler = _Console()
    handler.setFormatter(logging.Formatter("dynswim: %(message)s"))
    handler.setLevel(level)
    log.addHandler(handler)
    log.setLevel(logging.DEBUG)
    log.propagate = False


class _RunLog(logging.FileHandler):
    """The run log file: a line it cannot write (a full disk) is dropped, not printed with
    a traceback on stderr; :attr:`failed` says whether that happened."""

    failed = False

    def handleError(self, record: logging.LogRecord) -> None:  # noqa: N802 - logging's name
        """Note the failure; the run's own record says what went wrong with the disk."""
        self.failed = True


def attach_run_log(run_dir: Path) -> logging.Handler:
    """Copy every message (debug and up) into ``run_dir/run.log``; detach with
    :func:`detach`."""
    handler = _RunLog(run_dir / "run.log", encoding="utf-8")
    handler.setFormatter(logging.Formatter(_FORMAT))
    handler.setLevel(logging.DEBUG)
    log.addHandler(handler)
    log.setLevel(logging.DEBUG)
    return handler


def detach(handler: logging.Handler) -> None:
    """Stop copying into a run log and close it."""
    log.removeHandler(handler)
    handler.close()
