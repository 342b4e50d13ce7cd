"""Signals from the first line of ``main``: an interrupt at any time is exit 130 with what
the run measured; a second signal while torque goes off waits for it."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import pytest

from controller.cli import main as cli_main
from tests.bus_helpers import REPO, TANKBOT, TANKBOT_POSES


def test_a_signal_during_the_imports_is_an_interrupt(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """The verbs are imported after the handlers are set: SIGTERM there is exit 130 and one
    line (it was exit 143 with nothing said, and Ctrl-C a traceback)."""
    real = cli_main.build_parser

    def importing() -> object:
        os.kill(os.getpid(), signal.SIGTERM)
        time.sleep(0.5)  # the handler runs at once; this sleep is cut short
        return real()

    monkeypatch.setattr(cli_main, "build_parser", importing)
    assert cli_main.main(["swim", "--seconds", "0.1"]) == 130
    assert capsys.readouterr().err == "dynswim: interrupted\n"
    assert signal.getsignal(signal.SIGTERM) is signal.SIG_DFL  # put back


def test_a_signal_during_close_waits_and_the_run_is_kept(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """SIGINT lands inside close() (as a second Ctrl-C does): close finishes, the summary
    is written with what the run measured, exit 130."""
    from twin.plant import TwinHardware

    real_close = TwinHardware.close
    closed: list[bool] = []

    def interrupted_close(self: TwinHardware) -> None:
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(0.01)
        real_close(self)
        closed.append(True)

    monkeypatch.setattr(TwinHardware, "close", interrupted_close)
    out = tmp_path / "run"
    code = cli_main.main(["swim", "--seconds", "0.3", "--out", str(out), "--json"])
    assert code == 130 and closed
    s = json.loads((out / "summary.json").read_text())
    assert s["status"] == "failed" and "interrupted" in s["reason"]
    assert s["ticks"] > 0 and s["sim_time_s"] > 0
    rows = (out / "telemetry.csv").read_text().splitlines()
    assert len(rows) == s["ticks"] + 1


def catches(status: Path, signum: int) -> bool:
    """Whether the process whose /proc status file is ``status`` has a handler for
    ``signum`` (its SigCgt mask)."""
    for line in status.read_text().splitlines():
        if line.startswith("SigCgt:"):
            return bool(int(line.split()[1], 16) >> (signum - 1) & 1)
    return False


def test_sigterm_right_after_start_is_exit_130_without_a_traceback(tmp_path: Path) -> None:
    """SIGTERM while the process is still importing or starting up (as soon as main's
    handler is set): 130, at most one line."""
    proc = subprocess.Popen(
        [sys.executable, "-m", "controller.cli.main", "swim", "--robot", str(TANKBOT),
         "--poses", str(TANKBOT_POSES), "--seconds", "1", "--out", str(tmp_path / "r")],
        cwd=REPO, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )  # fmt: skip
    try:
        # once main's handler is set (not before: the default SIGTERM kills with 143)
        status = Path(f"/proc/{proc.pid}/status")
        deadline = time.monotonic() + 60
        while not catches(status, signal.SIGTERM):
            assert proc.poll() is None and time.monotonic() < deadline, proc.returncode
            time.sleep(0.001)
        proc.send_signal(signal.SIGTERM)
        _out, err = proc.communicate(timeout=30)
    finally:
        proc.kill()
        proc.wait()
    assert proc.returncode == 130, err
    assert "Traceback" not in err and len(err.strip().splitlines()) <= 1, err


def test_a_second_signal_that_cuts_the_loop_short_keeps_its_ticks(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Ctrl-C, then a second one while the loop is still winding up (in its last telemetry
    flush, before close): the interrupt leaves the loop early, and the summary still counts
    the ticks it ran (it said 0, with stroke rows in the telemetry)."""
    from controller.records.writer import TelemetryWriter
    from twin.plant import TwinHardware

    real_wait, real_flush = TwinHardware.wait, TelemetryWriter.flush
    waits: list[int] = []
    sent: list[int] = []

    def wait(self: TwinHardware) -> float:
        waits.append(1)
        if len(waits) == 30:
            sent.append(signal.SIGINT)
            os.kill(os.getpid(), signal.SIGINT)  # the first Ctrl-C, in the stroke
        return real_wait(self)

    def flush(self: TelemetryWriter) -> None:
        if len(sent) == 1:  # the loop's own flush after the first: the second Ctrl-C
            sent.append(signal.SIGINT)
            os.kill(os.getpid(), signal.SIGINT)
        real_flush(self)

    monkeypatch.setattr(TwinHardware, "wait", wait)
    monkeypatch.setattr(TelemetryWriter, "flush", flush)
    out = tmp_path / "run"
    code = cli_main.main(["swim", "--seconds", "1", "--out", str(out), "--json"])
    assert code == 130 and len(sent) == 2
    s = json.loads((out / "summary.json").read_text())
    assert s["status"] == "failed" and "interrupted" in s["reason"]
    rows = (out / "telemetry.csv").read_text().splitlines()
    assert s["ticks"] == 30 == len(rows) - 1
    assert s["sim_time_s"] > 0


def test_an_interrupt_right_after_a_telemetry_write_does_not_write_its_rows_twice(
    tmp_path: Path,
) -> None:
    """A second Ctrl-C raised the moment the telemetry flush's write returns (before the
    writer marked its rows written): the rows are on disk once, not again at the next flush
    (the kill matrix found every early row of a run twice)."""
    from controller.records.writer import TelemetryWriter, binary_path, read_binary

    path = tmp_path / "telemetry.csv"
    writer = TelemetryWriter(path, ["t", "state"])
    assert writer._file is not None
    real = writer._file

    class InterruptedAfterWrite:
        closed = False

        def write(self, data: Any) -> None:
            real.write(data)
            raise KeyboardInterrupt  # the signal's handler runs as write returns

        def tell(self) -> int:
            return real.tell()

    for i in range(5):
        writer.row([i * 0.01, 0])
    writer._file = InterruptedAfterWrite()  # type: ignore[assignment]
    with pytest.raises(KeyboardInterrupt):
        writer.flush()
    writer._file = real
    writer.row([0.05, 0])
    writer.flush()
    _columns, rows = read_binary(binary_path(path))
    assert rows[:, 0].tolist() == pytest.approx([0.0, 0.01, 0.02, 0.03, 0.04, 0.05])
    writer.close()


def test_a_signal_swallowed_before_a_nested_block_is_not_forgotten() -> None:
    """A signal whose KeyboardInterrupt was swallowed (an import's callback) before the
    session's own block opened inside main's: that block keeps it in ``pending``, so the
    session's check stops the run (the nested block cleared it: the run went on 60 s)."""
    from controller.app import signals

    with signals.interrupts_as_keyboard_interrupt():
        signals.pending.append(2)  # what the handler records before its exception is lost
        with signals.interrupts_as_keyboard_interrupt():
            assert signals.pending == [2]
        assert signals.pending == [2]
    assert signals.pending == []  # the outermost block ends the run's signals
