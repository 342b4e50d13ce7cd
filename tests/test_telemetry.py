"""Telemetry kept as binary float64 rows while a run runs, telemetry.csv written at the end:
exact values, whole rows on disk after a crash, and every reader rebuilding a killed run's CSV."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import controller.records.writer as runlog
from controller.app.pose_replay import read_poses
from controller.errors import InputError
from controller.records.reader import load_run
from controller.records.writer import TelemetryWriter, binary_path, read_binary, recover_csv

POSE = ["t", "state", "com_x", "com_y", "com_z", "qw", "qx", "qy", "qz"]


def _rows(n: int) -> list[list[float]]:
    return [[0.004 * i, -1 if i < 2 else 0, 1 / 3 + i, 0.0, math.nan, 1, 0, 0, 0]
            for i in range(n)]  # fmt: skip


def _killed_run(tmp_path: Path, n: int, keep: int, cut: int = 0) -> Path:
    """A run directory as a SIGKILL leaves it: config.yaml and the binary rows flushed so
    far (the first ``keep`` of ``n``), ``cut`` bytes of a torn last write appended."""
    run = tmp_path / "run"
    run.mkdir()
    (run / "config.yaml").write_text("robot: {name: humanoid}\n")
    w = TelemetryWriter(run / "telemetry.csv", POSE)
    for r in _rows(n)[:keep]:
        w.row(r)
    w.flush()
    for r in _rows(n)[keep:]:
        w.row(r)  # kept in memory, never flushed: what the kill loses
    with binary_path(run / "telemetry.csv").open("ab") as f:
        f.write(b"\x01" * cut)
    return run


def test_rows_are_binary_until_close_then_csv_exact(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Nothing is formatted in the tick: the rows go to telemetry.f64 (whole float64 rows,
    flushed when the buffer fills or a second passes); close writes the CSV exactly and
    removes the binary file."""
    monkeypatch.setattr(runlog, "FLUSH_PERIOD_S", 1e9)
    path = tmp_path / "telemetry.csv"
    w = TelemetryWriter(path, POSE, rows=4)
    for r in _rows(10):
        w.row(r)
    assert not path.exists()
    columns, on_disk = read_binary(binary_path(path))  # two full buffers flushed, 2 rows held
    assert columns == POSE and on_disk.shape == (8, len(POSE))
    np.testing.assert_array_equal(on_disk, np.array(_rows(10)[:8]))
    w.close()
    w.close()
    assert not binary_path(path).exists()
    lines = path.read_text().splitlines()
    assert lines[0] == ",".join(POSE) and len(lines) == 11
    back = np.loadtxt(lines[1:], delimiter=",")
    np.testing.assert_array_equal(back, np.array(_rows(10)))  # NaN == NaN here
    assert lines[1].split(",")[1] == "-1" and lines[3].split(",")[1] == "0"


def test_a_second_of_wall_time_flushes(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(runlog, "FLUSH_PERIOD_S", 0.0)
    w = TelemetryWriter(tmp_path / "telemetry.csv", POSE)
    w.row(_rows(1)[0])
    assert read_binary(binary_path(tmp_path / "telemetry.csv"))[1].shape == (1, len(POSE))
    w.close()


@pytest.mark.parametrize("cut", [0, 13])
def test_a_killed_run_is_rebuilt_by_load_run(tmp_path: Path, cut: int) -> None:
    """A SIGKILL leaves the flushed rows (a torn last write is left out); load_run (plot,
    compare, the api) writes telemetry.csv from them."""
    run = _killed_run(tmp_path, 12, 7, cut)
    r = load_run(run)
    assert len(r.t) == 7 and r.t[-1] == 0.004 * 6
    assert (run / "telemetry.csv").exists() and not (run / "telemetry.f64").exists()
    assert not recover_csv(run / "telemetry.csv")  # once is enough


def test_tracker_replay_rebuilds_too(tmp_path: Path) -> None:
    run = _killed_run(tmp_path, 12, 7)
    with pytest.raises(InputError, match="com_x"):
        read_poses(run)  # rebuilt, read: no row with a finite pose (com_z is NaN here)
    assert (run / "telemetry.csv").exists()


def test_not_a_binary_telemetry_file(tmp_path: Path) -> None:
    bad = tmp_path / "telemetry.f64"
    bad.write_bytes(b"something else\n")
    with pytest.raises(InputError, match="not a dynswim binary telemetry file"):
        read_binary(bad)


def test_none_keeps_nothing(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    w = TelemetryWriter(None, POSE)
    w.row(_rows(1)[0])
    w.close()
    assert list(tmp_path.iterdir()) == []


def test_run_messages_go_to_the_stderr_of_the_moment_not_a_closed_one(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """A caller that swaps stderr (pytest's capture, a notebook) and closes the old one: the
    next message goes to the new stderr, with no '--- Logging error ---' traceback."""
    import io

    from controller.records import messages as talk

    old, new = io.StringIO(), io.StringIO()
    monkeypatch.setattr("sys.stderr", old)
    talk.setup()
    try:
        old.close()
        monkeypatch.setattr("sys.stderr", new)
        talk.log.warning("still heard")
    finally:
        for h in [h for h in talk.log.handlers if getattr(h, "_dynswim_console", False)]:
            talk.log.removeHandler(h)
    assert new.getvalue() == "dynswim: still heard\n"
