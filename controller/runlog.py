"""The run directory: resolved config, telemetry.csv (flushed every second), summary.json."""

from __future__ import annotations

import json
import os
import time
from collections.abc import Sequence
from datetime import datetime, timezone
from pathlib import Path
from typing import Any

import yaml

FLUSH_PERIOD_S = 1.0  # wall-clock seconds between telemetry flushes: a crash loses at most this


def new_run_dir(base: Path, backend: str) -> Path:
    """Create ``base/<UTC time>-<backend>`` (with a suffix if taken) and return it."""
    stamp = datetime.now(timezone.utc).strftime("%Y%m%d-%H%M%S")
    for i in range(1000):
        path = base / (f"{stamp}-{backend}" + (f"-{i}" if i else ""))
        try:
            path.mkdir(parents=True)
            return path
        except FileExistsError:
            continue
    raise FileExistsError(f"no free run directory name under {base}")


def write_yaml(path: Path, data: dict[str, Any]) -> None:
    """Write ``data`` as YAML (keys in their given order)."""
    path.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")


def write_summary(path: Path, summary: dict[str, Any]) -> None:
    """Write summary.json atomically (a reader never sees half a file)."""
    tmp = path.with_suffix(".json.tmp")
    tmp.write_text(json.dumps(summary, indent=2, allow_nan=False) + "\n", encoding="utf-8")
    os.replace(tmp, path)


class TelemetryWriter:
    """CSV telemetry, one row per control tick.

    Rows are kept in memory and written with one unbuffered write at least every
    :data:`FLUSH_PERIOD_S` of wall time, so the file always ends on a whole row.
    """

    def __init__(self, path: Path, columns: Sequence[str]) -> None:
        self.path = path
        self.columns = tuple(columns)
        self._row_format = ",".join(["%.12g"] * len(self.columns)) + "\n"  # 12 digits: ms over days
        self._file = open(path, "wb", buffering=0)  # noqa: SIM115 - closed in close()
        self._pending: list[str] = [",".join(self.columns) + "\n"]
        self._last_flush = time.monotonic()
        self.flush()

    def row(self, values: Sequence[float]) -> None:
        """Queue one row of numbers; flush if a second has passed since the last flush."""
        self._pending.append(self._row_format % tuple(values))
        if time.monotonic() - self._last_flush >= FLUSH_PERIOD_S:
            self.flush()

    def flush(self) -> None:
        """Write every queued row to disk now."""
        if self._pending:
            self._file.write("".join(self._pending).encode())
            self._pending.clear()
        self._last_flush = time.monotonic()

    def close(self) -> None:
        """Flush and close; safe to call twice."""
        if not self._file.closed:
            self.flush()
            self._file.close()
