"""One live run per run directory: a second swim given a live run's ``--out`` is refused at
once (one line naming the directory and the holder's pid, exit 2, nothing written), and a
killed run's lock file does not block (an ``flock`` dies with its process)."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from controller.cli.main import main
from controller.errors import InputError
from controller.records.lock import LOCK_NAME, check_not_in_use, lock_run_dir
from tests.bus_helpers import REPO, SLACK, TANKBOT, TANKBOT_POSES

HUMANOID = REPO / "config" / "humanoid.yaml"
DEADLINE_S = 60.0  # s, for anything a loaded machine could make slow


def twin_swim(out: Path, *extra: str) -> list[str]:
    """A 3-frame swim of the humanoid on the twin into ``out``."""
    return ["swim", "--robot", str(HUMANOID), "--frames", "3", "--out", str(out), *extra]


def test_a_held_lock_refuses_a_second_lock_naming_the_pid(tmp_path: Path) -> None:
    run = tmp_path / "run"
    held = lock_run_dir(run)
    assert (run / LOCK_NAME).read_text() == f"{os.getpid()}\n"
    with pytest.raises(InputError) as err:
        lock_run_dir(run)
    assert err.value.source == str(run) and err.value.key == "out"
    assert f"in use by a live run (pid {os.getpid()})" in err.value.problem
    with pytest.raises(InputError):
        check_not_in_use(run)
    held.release()
    assert list(run.iterdir()) == []  # the lock file goes with the lock
    check_not_in_use(run)  # and nothing holds it now
    lock_run_dir(run).release()


def test_a_swim_into_a_held_directory_is_one_line_and_writes_nothing(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    run = tmp_path / "run"
    held = lock_run_dir(run)
    try:
        capsys.readouterr()
        assert main(twin_swim(run)) == 2
        lines = capsys.readouterr().err.splitlines()
        assert lines == [f"dynswim: {run}: --out: directory is in use by a live run "
                         f"(pid {os.getpid()})"]  # fmt: skip
        assert [p.name for p in run.iterdir()] == [LOCK_NAME]
    finally:
        held.release()


def test_the_lock_is_taken_where_the_run_directory_is_made(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    """Two swims that both passed the directory check before either locked it (the race):
    the second is refused when it takes the lock, before it writes anything."""
    run = tmp_path / "run"
    held = lock_run_dir(run)
    monkeypatch.setattr("controller.app.session.check_not_in_use", lambda path: None)
    try:
        capsys.readouterr()
        assert main(twin_swim(run)) == 2
        err = capsys.readouterr().err
        lines = [ln for ln in err.splitlines() if "compiling the twin's kernels" not in ln]
        assert lines == [f"dynswim: {run}: --out: directory is in use by a live run "
                         f"(pid {os.getpid()})"], err  # fmt: skip
        assert [p.name for p in run.iterdir()] == [LOCK_NAME]
    finally:
        held.release()


def test_a_lock_file_left_by_a_killed_run_does_not_block(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    run = tmp_path / "run"
    run.mkdir()
    (run / LOCK_NAME).write_text("999999999\n")  # no live process holds it
    assert main(twin_swim(run, "--json")) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["status"] == "ok"
    assert not (run / LOCK_NAME).exists()  # released (and removed) at the run's end
    assert (run / "summary.json").exists()


def test_two_swims_given_the_same_out_the_second_is_refused_at_once(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A live mock-bus swim in its own process, then a second swim with the same --out:
    exit 2 naming the first's pid while the first still runs; the first's run.log holds
    only its own lines and it ends as it would have."""
    run = tmp_path / "run"
    argv = ["swim", "--backend", "mock", "--robot", str(TANKBOT), "--poses", str(TANKBOT_POSES),
            "--seconds", "60", "--out", str(run), "--json", *SLACK]  # fmt: skip
    first = subprocess.Popen([sys.executable, "-m", "controller.cli.main", *argv], cwd=REPO,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)  # fmt: skip
    try:
        end = time.monotonic() + DEADLINE_S
        while not (run / "run.log").exists():
            assert first.poll() is None, first.communicate()
            assert time.monotonic() < end, "the first swim wrote no run.log"
            time.sleep(0.02)
        capsys.readouterr()
        assert main(argv) == 2
        err = capsys.readouterr().err
        assert err.splitlines() == [f"dynswim: {run}: --out: directory is in use by a live "
                                    f"run (pid {first.pid})"], err  # fmt: skip
        assert first.poll() is None  # refused while the first still runs
        first.send_signal(signal.SIGINT)
        out, first_err = first.communicate(timeout=DEADLINE_S)
    finally:
        if first.poll() is None:
            first.kill()
            first.communicate()
    assert first.returncode == 130, first_err
    assert json.loads(out)["status"] == "failed"  # interrupted, and said so
    log = (run / "run.log").read_text()
    assert log.count("run dir") == 1, log  # one run's start line: the first's
    assert "in use" not in log  # the refused swim wrote nothing there
    assert not (run / LOCK_NAME).exists()


def test_reading_a_live_runs_directory_is_refused_and_touches_nothing(tmp_path: Path) -> None:
    """``plot``/``compare``/``render``/``tracker replay`` of a run still going on: its
    telemetry is still the binary rows, which a reader took for a killed run's and turned
    into the CSV, deleting them under the live writer (the run then failed with half its
    rows). Refused by name while the lock is held; read as before once the run ends."""
    from controller.app.pose_replay import read_poses
    from controller.records.reader import load_run
    from controller.records.writer import TelemetryWriter, binary_path

    run = tmp_path / "run"
    lock = lock_run_dir(run)
    (run / "config.yaml").write_text("robot: {name: box}\n")  # what a live run wrote first
    columns = ["t", "state", "com_x", "com_y", "com_z", "heading", "qw", "qx", "qy", "qz"]
    writer = TelemetryWriter(run / "telemetry.csv", columns)
    for i in range(3):
        writer.row([0.01 * i, 0, 0.1 * i, 0, 0, 0, 1, 0, 0, 0])
    writer.flush()
    f64 = binary_path(run / "telemetry.csv")
    assert f64.exists() and not (run / "telemetry.csv").exists()
    for read in (load_run, read_poses):
        with pytest.raises(InputError) as err:
            read(run)
        assert err.value.key == "RUN_DIR" and "in use by a live run" in err.value.problem
        assert f64.exists() and not (run / "telemetry.csv").exists()  # nothing touched
    writer.close()
    lock.release()
    assert len(read_poses(run)) == 3  # once it has ended
