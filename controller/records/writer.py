"""The run directory: resolved config, telemetry (binary rows while running, telemetry.csv at
the end), summary.json."""

from __future__ import annotations

import contextlib
import errno
import json
import os
import tempfile
import time
from collections.abc import Sequence
from datetime import UTC, datetime
from pathlib import Path
from typing import Any, BinaryIO

import numpy as np
import yaml

from controller.errors import HardwareFault, InputError
from controller.interfaces import F64
from controller.records.lock import check_not_in_use

FLUSH_PERIOD_S = 1.0  # wall-clock seconds between telemetry flushes: a crash loses at most this
RESERVE_NAME = ".reserve"  # a run directory's ballast: freed so the summary fits a full disk
RESERVE_BYTES = 64 * 1024  # a summary is 2-10 KB: room for it and the log's last lines


class RecordError(Exception):
    """The run directory cannot be written (a full disk, a file-size limit, a read-only
    mount): one line naming the path and the error, exit 1."""


class TelemetryError(HardwareFault):
    """Telemetry could not be written while the run ran: it ends the run as failed (torque
    off as for any fault); the rows written before it stay readable."""


def disk_problem(path: Path, exc: OSError) -> str:
    """``cannot write PATH: No space left on device`` (the OS's words for ``exc``)."""
    return f"cannot write {path}: {exc.strerror or exc}"


def reserve(run_dir: Path) -> None:
    """Write the run directory's ballast (:data:`RESERVE_BYTES` of real blocks): on a disk
    that fills during the run, :func:`write_summary` frees it to make room. OSError if even
    that cannot be written (the run should not start); none is kept under a per-file size
    limit (``ulimit -f``) smaller than it, which leaves every other file its own room."""
    path = run_dir / RESERVE_NAME
    try:
        with open(path, "wb") as f:
            f.write(b"\0" * RESERVE_BYTES)
            f.flush()
            os.fsync(f.fileno())
    except OSError as exc:
        path.unlink(missing_ok=True)
        if exc.errno != errno.EFBIG:
            raise


def release(run_dir: Path) -> None:
    """Remove the ballast (at the end of every run, or to make room)."""
    with contextlib.suppress(OSError):
        (run_dir / RESERVE_NAME).unlink(missing_ok=True)


def new_run_dir(base: Path, backend: str) -> Path:
    """Create ``base/<UTC time>-<backend>`` (with a suffix if taken) and return it."""
    stamp = datetime.now(UTC).strftime("%Y%m%d-%H%M%S")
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
    """Write summary.json atomically (a reader never sees half a file), then remove the run
    directory's ballast; on a full disk the ballast is freed first and the write tried
    again. RecordError (naming the path) if it still cannot be written."""
    text = json.dumps(summary, indent=2, allow_nan=False) + "\n"
    tmp = path.with_suffix(".json.tmp")
    for attempt in range(2):
        try:
            tmp.write_text(text, encoding="utf-8")
            os.replace(tmp, path)
            break
        except OSError as exc:
            with contextlib.suppress(OSError):
                tmp.unlink(missing_ok=True)
            if attempt:
                raise RecordError(disk_problem(path, exc)) from None
            release(path.parent)  # room for the summary: the ballast goes first
    release(path.parent)


BINARY_MAGIC = b"dynswim telemetry float64 v1\n"  # first line of telemetry.f64
CSV_CHUNK_ROWS = 4096  # rows formatted at a time when the CSV is written from the binary rows
CSV_FORMAT = "%.17g"  # round-trips every float64 exactly (t = 1000.004 reads 1000.004)


def binary_path(csv_path: Path) -> Path:
    """Where the binary rows of ``csv_path`` are kept while a run runs (``telemetry.f64``)."""
    return csv_path.with_suffix(".f64")


class TelemetryWriter:
    """Telemetry, one row of float64 per control tick; ``telemetry.csv`` at the end.

    A tick only copies its numbers into a preallocated float64 buffer. At least every
    :data:`FLUSH_PERIOD_S` of wall time the buffered rows are appended, as raw little-endian
    float64, to ``telemetry.f64`` beside the CSV (a header line, the column names as a JSON
    line, then the rows), with one unbuffered write: a SIGKILL loses at most a second of rows,
    and what is on disk is whole rows (:func:`recover_csv` turns it into the CSV). ``close``
    writes ``telemetry.csv`` from those rows, every value exact (``%.17g``), atomically (a
    reader never sees half a file), and removes ``telemetry.f64``.

    ``path=None`` keeps nothing (a run whose telemetry nobody reads).
    """

    def __init__(self, path: Path | None, columns: Sequence[str], rows: int = 1024) -> None:
        self.path = path
        self.columns = tuple(columns)
        self._buf = np.empty((rows, len(self.columns)))
        self._n = 0
        self._file: BinaryIO | None = None
        self.error: str | None = None  # why the telemetry could not be written, if it was not
        if path is not None:
            self._file = open(binary_path(path), "wb", buffering=0)  # noqa: SIM115 - close()
            self._file.write(_binary_header(self.columns))
        self._last_flush = time.monotonic()

    def row(self, values: Sequence[float]) -> None:
        """Keep one row of numbers; flush if a second has passed or the buffer is full."""
        self._buf[self._n] = values
        self._n += 1
        if self._n == len(self._buf) or time.monotonic() - self._last_flush >= FLUSH_PERIOD_S:
            self.flush()

    def flush(self) -> None:
        """Append every kept row to the binary file now. The rows count as written once the
        file has grown by them: an interrupt (a second Ctrl-C) raised right after the write
        returns must not keep them to be written again (it did: every row of the run's
        first part twice in the telemetry)."""
        if self._n and self._file is not None and not self._file.closed and self.error is None:
            data = self._buf[: self._n].astype("<f8", copy=False).data.cast("B")
            start = self._file.tell()
            pos = 0
            try:
                while pos < len(data):  # a short write (a disk filling up) goes on where it was
                    n = self._file.write(data[pos:])
                    if not n:  # no progress at all: as full as a refusal (never spin here)
                        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
                    pos += n
            except OSError as exc:  # a full disk, a file-size limit: the rows on disk stay whole
                self._cut(start)
                self._n = 0
                self.error = disk_problem(binary_path(self.path or Path()), exc)
                raise TelemetryError(f"telemetry: {self.error}") from None
            finally:
                if self._file.tell() >= start + len(data):
                    self._n = 0
                elif self.error is None:  # an interrupt mid-write: whole rows only, kept
                    self._cut(start)
        else:
            self._n = 0  # nothing kept, no file to keep them in, or the file cannot grow
        self._last_flush = time.monotonic()

    def _cut(self, size: int) -> None:
        """Put the binary file back to ``size`` bytes (whole rows), where the next write goes."""
        assert self._file is not None
        with contextlib.suppress(OSError):
            self._file.truncate(size)
            self._file.seek(size)

    def close(self) -> None:
        """Flush, write telemetry.csv from the binary rows, remove them; safe to call twice.
        Never raises for the disk: if a write fails (here or before), :attr:`error` says
        why and ``telemetry.f64`` stays, its whole rows readable (:func:`recover_csv`)."""
        if self._file is None or self._file.closed:
            return
        with contextlib.suppress(TelemetryError):
            self.flush()
        self._file.close()
        assert self.path is not None
        if self.error is not None:
            return
        try:
            write_csv(binary_path(self.path), self.path)
        except OSError as exc:
            self.error = disk_problem(self.path, exc)
            return
        binary_path(self.path).unlink()


def _binary_header(columns: Sequence[str]) -> bytes:
    """The magic line and the column names as one JSON line, padded to whole float64s."""
    names = json.dumps(list(columns)).encode()
    pad = -(len(BINARY_MAGIC) + len(names) + 1) % 8
    return BINARY_MAGIC + names + b" " * pad + b"\n"


def read_binary(path: Path) -> tuple[list[str], F64]:
    """The columns and whole rows of a ``telemetry.f64`` (a torn last row is left out; the
    rows are mapped from the file, not read into memory); InputError if it is not one."""
    with open(path, "rb") as f:
        head = f.read(len(BINARY_MAGIC) + 1_000_000)
    end = head.find(b"\n", len(BINARY_MAGIC))
    columns: Any = None
    if head.startswith(BINARY_MAGIC) and end > 0:
        try:
            columns = json.loads(head[len(BINARY_MAGIC) : end])
        except ValueError:
            columns = None
    if not isinstance(columns, list) or not columns:
        raise InputError(str(path), "-", "not a dynswim binary telemetry file")
    n_rows = (path.stat().st_size - end - 1) // (8 * len(columns))
    if n_rows == 0:
        return [str(c) for c in columns], np.zeros((0, len(columns)))
    rows = np.memmap(path, dtype="<f8", mode="r", offset=end + 1, shape=(n_rows, len(columns)))
    return [str(c) for c in columns], rows


def write_csv(binary: Path, csv_path: Path) -> int:
    """Write ``csv_path`` (header, then one exact row per binary row) from ``binary``,
    atomically; return the number of rows."""
    columns, rows = read_binary(binary)
    fmt = ",".join([CSV_FORMAT] * len(columns))
    tmp = csv_path.with_suffix(".csv.tmp")
    try:
        with open(tmp, "w", encoding="utf-8", newline="\n") as f:
            f.write(",".join(columns) + "\n")
            for i in range(0, len(rows), CSV_CHUNK_ROWS):
                lines = [fmt % tuple(r) for r in rows[i : i + CSV_CHUNK_ROWS].tolist()]
                f.write("\n".join(lines) + "\n")
        os.replace(tmp, csv_path)
    except OSError:
        with contextlib.suppress(OSError):
            tmp.unlink(missing_ok=True)  # no half CSV left beside the whole binary rows
        raise
    return len(rows)


def cannot_write_in(directory: Path) -> str | None:
    """Why no file can be made in ``directory`` (tried: a probe file made and removed at
    once, the directory's times put back), or None if one can. ``os.access`` says yes to
    root for /proc, /sys and the like, where the write itself then fails after the run."""
    if not os.access(directory, os.W_OK | os.X_OK):
        return "permission denied or a read-only file system"
    try:
        before = os.stat(directory)
        fd, name = tempfile.mkstemp(prefix=".dynswim-probe-", dir=directory)
    except OSError as exc:
        return exc.strerror or str(exc)
    os.close(fd)
    with contextlib.suppress(OSError):
        os.unlink(name)
        os.utime(directory, ns=(before.st_atime_ns, before.st_mtime_ns))
    return None


def recover_csv(csv_path: Path) -> bool:
    """Rebuild a killed run's ``telemetry.csv`` from its ``telemetry.f64``, if the CSV is
    missing and the binary rows are there (then remove them); True if it did. A run still
    going on has them too: InputError (naming ``RUN_DIR``) while a live run holds the
    directory's lock, and nothing is touched (its telemetry was cut short)."""
    binary = binary_path(csv_path)
    if csv_path.exists() or not binary.exists():
        return False
    try:
        check_not_in_use(csv_path.parent)
    except InputError as exc:
        raise InputError(str(csv_path.parent), "RUN_DIR",
                         f"{exc.problem}: read it once it has ended") from None  # fmt: skip
    write_csv(binary, csv_path)
    binary.unlink()
    return True
