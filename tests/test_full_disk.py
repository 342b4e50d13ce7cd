"""A disk that fills (or a file-size limit, ``ulimit -f``) during a run: the run ends failed
with one line naming the file and the error, exit 1, torque off as for any fault, and what
was written before stays readable: the telemetry's whole rows, and the summary (room kept
for it by the run directory's ballast)."""

from __future__ import annotations

import errno
import json
import os
import resource
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from controller.records import writer
from controller.records.writer import (
    RESERVE_NAME,
    RecordError,
    TelemetryError,
    TelemetryWriter,
    binary_path,
    read_binary,
    recover_csv,
    reserve,
    write_summary,
)
from tests.helpers import ROOT

COLUMNS = ("t", "a", "b")


class FillingFile:
    """A binary file that takes ``room`` bytes more, then says the disk is full (a short
    write first, as a real one does, then ENOSPC)."""

    def __init__(self, real: Any, room: int) -> None:
        self.real, self.room = real, room

    def write(self, data: Any) -> int:
        data = bytes(data)
        if self.room <= 0:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        part = data[: self.room]
        self.room -= len(part)
        return int(self.real.write(part))

    def __getattr__(self, name: str) -> Any:
        return getattr(self.real, name)


def filling_writer(tmp_path: Path, room: int) -> TelemetryWriter:
    w = TelemetryWriter(tmp_path / "telemetry.csv", COLUMNS, rows=4)
    w._file = FillingFile(w._file, room)  # type: ignore[assignment]
    return w


def test_telemetry_on_a_disk_that_fills_keeps_its_whole_rows(tmp_path: Path) -> None:
    w = filling_writer(tmp_path, room=4 * 24 + 30)  # one flush of 4 rows, then 30 bytes
    for i in range(4):
        w.row((i, 2 * i, 3 * i))
    with pytest.raises(TelemetryError) as info:
        for i in range(4, 8):
            w.row((i, 2 * i, 3 * i))
    assert str(info.value) == (f"telemetry: cannot write {tmp_path / 'telemetry.f64'}: "
                               "No space left on device")  # fmt: skip
    w.row((9, 9, 9))  # later rows are dropped, not raised again
    w.close()  # never raises for the disk: the binary rows stay
    assert w.error is not None and not (tmp_path / "telemetry.csv").exists()
    columns, rows = read_binary(binary_path(tmp_path / "telemetry.csv"))
    assert columns == list(COLUMNS)
    assert rows.tolist() == [[i, 2 * i, 3 * i] for i in range(4)]  # the torn flush cut off
    assert recover_csv(tmp_path / "telemetry.csv")  # once there is room: the CSV from them
    assert (tmp_path / "telemetry.csv").read_text().splitlines()[-1] == "3,6,9"


def test_a_csv_that_does_not_fit_at_the_end_leaves_the_binary_rows(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    w = TelemetryWriter(tmp_path / "telemetry.csv", COLUMNS)
    w.row((1.0, 2.0, 3.0))

    def full(binary: Path, csv_path: Path) -> int:
        (csv_path.with_suffix(".csv.tmp")).write_text("t,a")
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(writer, "write_csv", full)
    w.close()
    assert w.error == f"cannot write {tmp_path / 'telemetry.csv'}: No space left on device"
    assert read_binary(binary_path(tmp_path / "telemetry.csv"))[1].tolist() == [[1.0, 2.0, 3.0]]


def test_the_summary_takes_the_ballasts_room_on_a_full_disk(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    reserve(tmp_path)
    assert (tmp_path / RESERVE_NAME).stat().st_size == writer.RESERVE_BYTES
    real = Path.write_text
    tries: list[bool] = []

    def write_text(self: Path, text: str, **kw: Any) -> int:
        tries.append((tmp_path / RESERVE_NAME).exists())
        if (tmp_path / RESERVE_NAME).exists():  # full until the ballast goes
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        return real(self, text, **kw)

    monkeypatch.setattr(Path, "write_text", write_text)
    write_summary(tmp_path / "summary.json", {"status": "failed"})
    assert tries == [True, False]
    assert json.loads((tmp_path / "summary.json").read_text()) == {"status": "failed"}
    assert sorted(p.name for p in tmp_path.iterdir()) == ["summary.json"]


def test_a_summary_that_cannot_be_written_at_all_is_a_record_error_naming_it(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    def full(self: Path, text: str, **kw: Any) -> int:
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(Path, "write_text", full)
    with pytest.raises(RecordError) as info:
        write_summary(tmp_path / "summary.json", {"status": "ok"})
    assert str(info.value) == f"cannot write {tmp_path / 'summary.json'}: No space left on device"


def test_a_kernel_that_cannot_be_saved_to_the_cache_runs_all_the_same() -> None:
    from twin.kernels import _save_or_skip

    class Cache:
        def save_overload(self, sig: Any, data: Any) -> None:
            raise OSError(errno.EFBIG, os.strerror(errno.EFBIG))

    class Dispatcher:
        _cache = Cache()

    _save_or_skip(Dispatcher())
    Dispatcher._cache.save_overload("sig", "data")  # said in the debug log, not raised


def limited_swim(
    tmp_path: Path, limit_bytes: int, seconds: str
) -> subprocess.CompletedProcess[str]:
    """``dynswim swim --robot tankbot`` under a file-size limit (``ulimit -f``)."""

    def limit() -> None:
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit_bytes, limit_bytes))

    return subprocess.run(
        [sys.executable, "-m", "controller.cli.main", "swim", "--robot", "tankbot",
         "--seconds", seconds, "--out", str(tmp_path / "run")],
        cwd=ROOT, capture_output=True, text=True, preexec_fn=limit, timeout=300,
    )  # fmt: skip


def test_a_file_size_limit_mid_run_fails_it_in_one_line_with_its_record_readable(
    tmp_path: Path,
) -> None:
    done = limited_swim(tmp_path, 60_000, "1")
    run = tmp_path / "run"
    problem = f"telemetry: cannot write {run / 'telemetry.f64'}: File too large"
    assert done.returncode == 1, done.stderr
    assert "Traceback" not in done.stderr
    assert done.stderr.splitlines()[-1] == f"dynswim: run failed: {problem}"
    summary = json.loads((run / "summary.json").read_text())
    assert (summary["status"], summary["reason"]) == ("failed", problem)
    columns, rows = read_binary(run / "telemetry.f64")
    assert "t" in columns and np.all(np.diff(rows[:, columns.index("t")]) > 0)
    assert not (run / RESERVE_NAME).exists()


def test_a_run_directory_that_cannot_take_its_config_does_not_start(tmp_path: Path) -> None:
    done = limited_swim(tmp_path, 4_000, "1")
    assert done.returncode == 1 and "Traceback" not in done.stderr
    (line,) = done.stderr.splitlines()
    assert line.startswith(f"dynswim: cannot write {tmp_path / 'run'}")
    assert line.endswith(": File too large; the run did not start")


def test_a_disk_full_at_the_last_flush_is_said_by_close_not_raised(tmp_path: Path) -> None:
    w = filling_writer(tmp_path, room=0)
    w.row((1.0, 2.0, 3.0))  # kept in memory: the buffer holds 4
    w.close()  # the flush inside close finds the disk full: torque-off paths call this
    assert w.error == f"cannot write {tmp_path / 'telemetry.f64'}: No space left on device"
    assert read_binary(binary_path(tmp_path / "telemetry.csv"))[1].shape == (0, 3)


def test_a_write_that_takes_nothing_is_a_full_disk_not_a_spin(tmp_path: Path) -> None:
    w = TelemetryWriter(tmp_path / "telemetry.csv", COLUMNS, rows=1)

    class Stuck(FillingFile):
        def write(self, data: Any) -> int:
            return 0

    w._file = Stuck(w._file, 0)  # type: ignore[assignment]
    with pytest.raises(TelemetryError, match="No space left on device"):
        w.row((1.0, 2.0, 3.0))


def test_output_to_a_full_disk_behind_stdout_is_exit_1_and_said(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """``dynswim twin export > FILE`` on a full disk: the MJCF was cut short, exit 0 and
    nothing said (or a traceback, once the write itself failed). Now one line, exit 1."""
    import errno as errno_codes
    import io

    from controller.cli.main import main

    class Full(io.StringIO):
        def write(self, s: str) -> int:
            raise OSError(errno_codes.ENOSPC, "No space left on device")

    capsys.readouterr()
    monkeypatch.setattr(sys, "stdout", Full())
    assert main(["twin", "export"]) == 1
    assert capsys.readouterr().err == "dynswim: cannot write the output: No space left on device\n"
