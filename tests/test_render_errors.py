"""``render`` into a place that cannot take the file: one line, exit 2, no traceback (it was
a FileNotFoundError, BrokenPipeError or RuntimeError from the writer)."""

from __future__ import annotations

from pathlib import Path

import pytest

import twin.video
from controller.cli.main import main


def test_a_write_that_fails_is_one_line_exit_2(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    run = tmp_path / "run"
    assert main(["swim", "--seconds", "0.1", "--out", str(run), "--json"]) == 0

    def refused(*args: object, **kwargs: object) -> float:
        raise BrokenPipeError(32, "Broken pipe")

    monkeypatch.setattr(twin.video, "write_still", refused)
    capsys.readouterr()
    assert main(["render", str(run), "--still", "0.05", "--out", str(tmp_path / "s.png")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [f"dynswim: {tmp_path / 's.png'}: --out: cannot write it (Broken pipe)"], err
