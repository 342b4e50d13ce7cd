"""The application layer: a SwimRequest run by the session from Python (``controller.api``),
errors that name the request's fields (the CLI spells them as flags), the progress line's
stroke count, and what a run leaves behind: nothing in a git checkout (not even a refreshed
index) or the current directory without ``out``; ``steer calibrate``'s plot in its run or
``--out`` directory."""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path
from typing import Any, cast

import numpy as np
import pytest
import yaml

from controller.api import Swim, swim
from controller.app.backends import Rig
from controller.app.request import FaultOptions, SwimRequest
from controller.app.session import SwimSession
from controller.app.summary import progress_line
from controller.cli.main import main
from controller.errors import InputError
from controller.interfaces import BodyPose
from controller.records.provenance import git_commit
from controller.stroke.loop import LoopResult

REPO = Path(__file__).resolve().parent.parent


def test_progress_line_counts_the_strokes_swum_so_far() -> None:
    """``LoopResult.cycles`` is set only when the loop ends; while it runs the cycle starts
    after the stroke's start say how many strokes were swum."""
    r = LoopResult(cycle_t=[0.0, 1.0, 2.0, 3.0], cycle_com_x=[0.0, 0.3, 0.6, 0.9])
    r.start = BodyPose(np.zeros(3), 0.0)
    rig = Rig(hardware=cast(Any, object()), pose_source=None)
    line = progress_line(r, 3.2, 6.0, BodyPose(np.array([1.25, 0.0, 0.0]), 0.0), rig)
    assert line == "t 3.2/6.0 s, stroke 3, forward 1.25 m"


@pytest.mark.parametrize(
    ("request_", "key", "problem"),
    [
        (SwimRequest(seconds=0.0), "seconds", "must be a positive number"),
        (SwimRequest(backend="x"), "backend", "'x': one of dynamixel, mock, twin"),
        (SwimRequest(turn=("yaw+=1",), target="1,0,0"), "turn",
         "give one of `target`, `waypoints`, `turn` (not `target` and `turn`)"),
        (SwimRequest(faults=FaultOptions(drop=0.5)), "faults.drop",
         "fault injection needs `backend` mock"),
        (SwimRequest(port="/dev/ttyUSB0"), "port", "the twin backend has no port (use "
         "`backend` dynamixel)"),
    ],
)  # fmt: skip
def test_the_core_names_request_fields_and_the_cli_its_flags(
    request_: SwimRequest, key: str, problem: str
) -> None:
    with pytest.raises(InputError) as exc:
        SwimSession(request_).run()
    assert (exc.value.source, exc.value.key, exc.value.problem) == ("swim request", key, problem)
    assert "--" not in str(exc.value)


def test_cli_spells_the_fields_as_its_flags(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["swim", "--turn", "yaw+=1", "--target", "1,0,0"]) == 2
    err = capsys.readouterr().err
    assert err == ("dynswim: argument: --turn: give one of --target, --waypoints, --turn "
                   "(not --target and --turn)\n")  # fmt: skip
    assert main(["swim", "--frames", "1", "--fps", "1000"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("dynswim: argument: --frames/--fps: 0.001 s is shorter than one")


def test_swim_object_runs_the_session_and_keeps_its_record(tmp_path: Path) -> None:
    s = Swim(robot="tankbot", frames=15, target=(2, 0.5, 0), out=tmp_path / "run")
    assert s.request.target == "2.0,0.5,0.0" and s.request.seconds == 0.5
    assert s.run() is s and s.code == 0
    assert s.summary["status"] == "ok" and s.summary["waypoints_total"] == 1
    assert len(s.telemetry) == s.summary["ticks"]
    assert s.summary["run_dir"] == str((tmp_path / "run").resolve())
    assert s.summary["command_line"][0] == "controller.api.swim"
    with pytest.raises(InputError, match=r"^controller.api: Swim: give a SwimRequest or "):
        Swim(SwimRequest(), seconds=1)
    with pytest.raises(RuntimeError, match="not been called"):
        _ = Swim(seconds=1).summary


def _untracked_and_changed(root: Path) -> set[str]:
    env = {**os.environ, "GIT_OPTIONAL_LOCKS": "0"}
    out = subprocess.run(["git", "--no-optional-locks", "-C", str(root), "status",
                          "--porcelain", "--untracked-files=all"], capture_output=True,
                         text=True, check=True, env=env)  # fmt: skip
    return set(out.stdout.splitlines())


def _index(root: Path) -> Path:
    out = subprocess.run(["git", "-C", str(root), "rev-parse", "--git-path", "index"],
                         capture_output=True, text=True, check=True)  # fmt: skip
    return (root / out.stdout.strip()).resolve()


def test_git_provenance_reads_the_checkout_without_refreshing_its_index(tmp_path: Path) -> None:
    """A stat-dirty checkout (a tracked file touched, content unchanged): a plain ``git
    status`` would rewrite ``.git/index``; the run record's look at it must not."""
    repo = tmp_path / "clone"
    repo.mkdir()
    git = ["git", "-C", str(repo), "-c", "user.name=t", "-c", "user.email=t@t"]
    subprocess.run(["git", "init", "-q", str(repo)], check=True)
    (repo / "f.txt").write_text("one\n")
    subprocess.run([*git, "add", "f.txt"], check=True)
    subprocess.run([*git, "commit", "-qm", "one"], check=True)
    os.utime(repo / "f.txt", (1_000_000_000, 1_000_000_000))  # stat info the index lacks
    index = _index(repo)
    os.utime(index, (1_000_000_000, 1_000_000_000))
    before = index.read_bytes()
    got = git_commit(repo)
    assert got is not None and got["dirty"] is False and len(got["commit"]) == 40
    assert index.stat().st_mtime == 1_000_000_000 and index.read_bytes() == before


def test_a_run_without_out_writes_nothing_here_or_in_the_checkout(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    index = _index(REPO)
    stamp = index.stat().st_mtime_ns if index.exists() else None
    changed = _untracked_and_changed(REPO)
    r = swim(seconds=0.2)
    assert r.summary["status"] == "ok" and r.summary["git"] is not None
    assert list(tmp_path.iterdir()) == []
    assert _untracked_and_changed(REPO) <= changed  # nothing new in the source checkout
    assert (index.stat().st_mtime_ns if index.exists() else None) == stamp


def _one_turn_poses(folder: Path, turn: str) -> Path:
    """The humanoid's breaststroke with one turning variant, its saved table beside it."""
    data = yaml.safe_load((REPO / "poses" / "breaststroke.yaml").read_text())
    data["turns"] = {turn: data["turns"][turn]}
    folder.mkdir()
    shutil.copy(REPO / "poses" / "breaststroke.calibration.yaml", folder)
    path = folder / "breaststroke.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def test_steer_calibrate_writes_its_plot_into_its_run_or_out_directory(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """Without ``--out`` the plot goes to a new run directory under runs/ (with ``--out``
    into that: test_courses.py), never loose into the current directory. Where the plot goes
    does not depend on how many turns are measured: the humanoid's stroke with its yaw+ turn
    only (5 runs, not 25), measured in its table's fluid (the table copied beside it)."""
    monkeypatch.chdir(tmp_path)
    poses = _one_turn_poses(tmp_path / "poses", "yaw+")
    argv = ["steer", "calibrate", "--poses", str(poses), "--seconds", "2.05", "--json"]
    assert main(argv) == 0  # 2 cycles a point
    plots = sorted(tmp_path.rglob("calibration.png"))
    assert not (tmp_path / "calibration.png").exists()
    assert len(plots) == 1 and plots[0].parent.parent == tmp_path / "runs", plots
    assert plots[0].parent.name.endswith("-steer-calibrate") and plots[0].stat().st_size > 10_000
    capsys.readouterr()


def test_no_module_cites_a_document_the_repository_lacks() -> None:
    """Docstrings and comments point at files that exist (``DESIGN.md`` does not)."""
    for path in sorted((REPO / "controller").rglob("*.py")):
        for n, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            for doc in ("DESIGN.md", "ARCHITECTURE.md"):
                if doc in line:
                    assert (REPO / doc).exists(), f"{path.relative_to(REPO)}:{n} cites {doc}"


def test_every_request_field_a_user_sets_has_a_flag() -> None:
    """An error about any field the CLI fills reads as that field's flag."""
    import dataclasses

    from controller.app.request import request_fields
    from controller.cli.parsing import FIELD_FLAGS

    internal = {"runs_dir", "command_line", "faults"}  # not options (faults: by sub-field)
    for name in set(request_fields()) - internal:
        assert name in FIELD_FLAGS, name
    for f in dataclasses.fields(FaultOptions):
        assert f"faults.{f.name}" in FIELD_FLAGS, f.name


def test_a_bad_output_file_is_named_by_its_flag(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bad = tmp_path / "run.avi"
    with pytest.raises(InputError) as exc:
        SwimSession(SwimRequest(video=bad)).run()
    assert (exc.value.source, exc.value.key) == (str(bad), "video")
    assert main(["swim", "--video", str(bad)]) == 2
    assert (
        capsys.readouterr().err == f"dynswim: {bad}: --video: the video must be an .mp4 "
        "file (H.264)\n"
    )
    assert not (tmp_path / "runs").exists()


def test_a_signal_after_the_record_is_written_still_reports_it(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """A second Ctrl-C/SIGTERM that lands after the session wrote summary.json but before
    the CLI printed it: exit 130 with the summary on stdout, not a bare 'interrupted'."""

    def run_then_late_signal(self: SwimSession) -> int:
        self.summary = {"status": "failed", "reason": "interrupted (Ctrl-C or SIGTERM)"}
        raise KeyboardInterrupt

    monkeypatch.setattr(SwimSession, "run", run_then_late_signal)
    assert main(["swim", "--json"]) == 130
    out, err = capsys.readouterr()
    assert out == '{"status": "failed", "reason": "interrupted (Ctrl-C or SIGTERM)"}\n'
    assert err == ""

    def signal_before_any_record(self: SwimSession) -> int:
        raise KeyboardInterrupt

    monkeypatch.setattr(SwimSession, "run", signal_before_any_record)
    assert main(["swim", "--json"]) == 130
    assert capsys.readouterr() == ("", "dynswim: interrupted\n")


def test_a_signal_while_the_rig_closes_lets_it_finish(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Releasing what the rig holds (a tracker's socket) is not cut short by a signal; the
    run then counts as interrupted."""
    import signal

    from controller.app.backends import build_rig as real

    closed: list[bool] = []

    def rig_whose_close_is_interrupted(*args: Any, **kwargs: Any) -> Rig:
        rig = real(*args, **kwargs)

        def close() -> None:
            os.kill(os.getpid(), signal.SIGINT)
            closed.append(True)  # reached: the signal did not cut the close short

        rig.close = close
        return rig

    monkeypatch.setattr("controller.app.session.build_rig", rig_whose_close_is_interrupted)
    s = SwimSession(SwimRequest(seconds=0.1, out=tmp_path / "run"))
    assert s.run() == 130 and closed == [True]
    assert s.summary["status"] == "ok"  # the run itself was whole; its record says so


def test_a_failed_run_during_a_tracker_flood_names_the_flood() -> None:
    from controller.app.summary import flood_named

    stalled = "the control loop stalled: the bus was silent for 64 ms (budget 50 ms)"
    summary = {"status": "failed", "reason": stalled, "tracker": {"flood": 4000}}
    said = "(meanwhile the tracker received a flood: 4000 packets past "
    assert flood_named(summary) == f"{stalled} {said}tracker.max_packet_rate_hz, dropped unread)"
    assert flood_named({**summary, "tracker": {"flood": 0}}) == stalled
    assert flood_named({**summary, "status": "ok", "reason": None}) is None
    assert flood_named({"status": "failed", "reason": stalled}) == stalled
