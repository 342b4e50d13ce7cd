"""What a run says while it runs: phase and progress lines on stderr through Python logging
(logger ``dynswim``), quiet under ``--json`` or ``-q``, more under ``-v``, and a copy of
every message in the run directory's ``run.log``."""

from __future__ import annotations

import logging
import sys
from pathlib import Path

log = logging.getLogger("dynswim")
_FORMAT = "%(asctime)s %(levelname)s %(name)s: %(message)s"


def setup(verbosity: int = 0, quiet: bool = False) -> None:
    """Send ``dynswim`` messages to stderr: warnings only when ``quiet``, else info (phases,
    progress), debug with ``verbosity`` > 0. Safe to call again (reconfigures)."""
    level = logging.WARNING if quiet else (logging.DEBUG if verbosity > 0 else logging.INFO)
    for h in [h for h in log.handlers if getattr(h, "_dynswim_console", False)]:
        log.removeHandler(h)
    handler = logging.StreamHandler(sys.stderr)
    handler.setFormatter(logging.Formatter("dynswim: %(message)s"))
    handler.setLevel(level)
    handler._dynswim_console = True  # type: ignore[attr-defined]
    log.addHandler(handler)
    log.setLevel(logging.DEBUG)
    log.propagate = False


def attach_run_log(run_dir: Path) -> logging.Handler:
    """Copy every message (debug and up) into ``run_dir/run.log``; detach with
    :func:`detach`."""
    handler = logging.FileHandler(run_dir / "run.log", encoding="utf-8")
    handler.setFormatter(logging.Formatter(_FORMAT))
    handler.setLevel(logging.DEBUG)
    log.addHandler(handler)
    log.setLevel(logging.DEBUG)
    return handler


def detach(handler: logging.Handler) -> None:
    """Stop copying into a run log and close it."""
    log.removeHandler(handler)
    handler.close()
