"""``dynswim plot`` and ``dynswim compare`` on real short runs (humanoid and tank robot on the
twin, the tank robot on the mock bus), the run loader against the CSV read by hand, and bad
run directories (exit 2, one line, nothing written)."""

from __future__ import annotations

import csv
import json
import math
import shutil
import struct
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from controller.api import load_run
from controller.cli.main import build_parser, main
from controller.cli.swim import execute
from controller.experiments.plots import path_figure
from controller.records.reader import cycle_period_s, window_mean
from tests.bus_helpers import use_virtual_time_mock

REPO = Path(__file__).resolve().parent.parent
TANKBOT = ["--robot", str(REPO / "config/tankbot.yaml"),
           "--poses", str(REPO / "poses/tankbot_breaststroke.yaml")]  # fmt: skip
MOCK_SHORT = ["--seconds", "0.3", "--backend", "mock", "--set", "bus.lead_in_s=0.1"]
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
TWIN_PLOTS = {"joints.png", "path.png", "speed.png", "fluid_force.png"}


def swim(out: Path, *argv: str) -> Path:
    args = build_parser().parse_args(["swim", "--out", str(out), *argv])
    code, _ = execute(args)
    assert code == 0
    return out


@pytest.fixture(scope="module")
def runs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    base = tmp_path_factory.mktemp("runs")
    robot = ["--robot", str(REPO / "config/humanoid.yaml"),
             "--poses", str(REPO / "poses/breaststroke.yaml")]  # fmt: skip
    out = {
        "humanoid": swim(base / "humanoid", *robot, "--frames", "20"),
        "tank": swim(base / "tank", *TANKBOT, "--seconds", "1.5"),
        "tank_cd2": swim(
            base / "tank_cd2", *TANKBOT, "--seconds", "1.5", "--set", "fluid.drag_coefficient=2"
        ),
    }
    with pytest.MonkeyPatch.context() as mp:
        use_virtual_time_mock(mp)  # the same run every time, however loaded the machine
        out["mock"] = swim(base / "mock", *TANKBOT, *MOCK_SHORT)
    return out


def png_size(path: Path) -> tuple[int, int]:
    """Width and height from a PNG's IHDR chunk (fails on anything that is not a PNG)."""
    data = path.read_bytes()
    assert data[:8] == PNG_SIGNATURE, path
    assert data[12:16] == b"IHDR"
    width, height = struct.unpack(">II", data[16:24])
    return width, height


def plot(capsys: pytest.CaptureFixture[str], run_dir: Path, *extra: str) -> list[Path]:
    assert main(["plot", str(run_dir), *extra]) == 0
    return [Path(line) for line in capsys.readouterr().out.splitlines()]


def test_plot_twin_runs(
    runs: dict[str, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    written = plot(capsys, runs["humanoid"])
    assert {p.name for p in written} == TWIN_PLOTS
    assert all(p.parent == runs["humanoid"] / "plots" for p in written)
    for p in written:
        w, h = png_size(p)
        assert w > 300 and h > 300
    out = tmp_path / "elsewhere"
    written = plot(capsys, runs["tank"], "--out", str(out))
    assert {p.name for p in written} == TWIN_PLOTS
    assert sorted(p.name for p in out.iterdir()) == sorted(TWIN_PLOTS)


def set_columns(run_dir: Path, values: dict[str, str]) -> None:
    """Overwrite the named telemetry columns with one value on every row."""
    rows = list(csv.reader((run_dir / "telemetry.csv").open()))
    cols = {name: i for i, name in enumerate(rows[0])}
    for row in rows[1:]:
        for name, value in values.items():
            row[cols[name]] = value
    with (run_dir / "telemetry.csv").open("w", newline="") as f:
        csv.writer(f, lineterminator="\n").writerows(rows)


def test_plot_bus_runs(
    runs: dict[str, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    written = plot(capsys, runs["mock"])
    names = {p.name for p in written}
    assert names == {"joints.png", "path.png", "speed.png", "bus.png"}  # no drag on the bus
    png_size(runs["mock"] / "plots" / "bus.png")
    # the dynamixel backend has no body tracker: its COM columns are NaN
    tank = tmp_path / "tank"
    shutil.copytree(runs["mock"], tank, ignore=shutil.ignore_patterns("plots"))
    set_columns(tank, {"com_x": "nan", "com_y": "nan", "com_z": "nan"})
    assert {p.name for p in plot(capsys, tank)} == {"joints.png", "bus.png"}


def test_path_plot_draws_targets(runs: dict[str, Path], tmp_path: Path) -> None:
    copy = tmp_path / "targeted"
    shutil.copytree(runs["tank"], copy, ignore=shutil.ignore_patterns("plots"))
    set_columns(copy, {"target_x": "3", "target_y": "1", "target_z": "-0.5"})

    def labels(run_dir: Path) -> list[str]:
        fig = path_figure(load_run(run_dir))
        assert fig is not None
        return [str(ln.get_label()) for ax in fig.axes for ln in ax.lines]

    assert labels(copy).count("target") == 2  # top and side view
    assert "target" not in labels(runs["tank"])


def test_load_run_matches_the_csv(runs: dict[str, Path]) -> None:
    run = load_run(runs["tank"])
    with (runs["tank"] / "telemetry.csv").open() as f:
        table = list(csv.DictReader(f))
    assert run.robot == "tankbot"
    assert len(run.joints) == 12 and run.joints[0] == "shoulder_l_sweep"
    assert len(run.t) == len(table) == run.summary["ticks"]
    assert run["q_knee_l"][7] == float(table[7]["q_knee_l"])
    assert run.bodies[0] == "hull"
    assert run.columns["com_x"].dtype == np.float64


def rms_by_hand(run_dir: Path, joint: str) -> float:
    with (run_dir / "telemetry.csv").open() as f:
        rows = [r for r in csv.DictReader(f) if float(r["state"]) >= 0]
    err = [math.degrees(float(r[f"q_{joint}"]) - float(r[f"qdes_{joint}"])) for r in rows]
    return math.sqrt(sum(e * e for e in err) / len(err))


def compare_json(capsys: pytest.CaptureFixture[str], a: Path, b: Path, out: Path) -> dict[str, Any]:
    assert main(["compare", str(a), str(b), "--json", "--out", str(out)]) == 0
    stdout = capsys.readouterr().out
    assert stdout.count("\n") == 1
    figures: dict[str, Any] = json.loads(stdout)
    return figures


def test_compare_json(runs: dict[str, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]):
    same = compare_json(capsys, runs["tank"], runs["tank"], tmp_path)
    keys = {"robot", "a", "b", "forward_m_b_minus_a", "mean_speed_mps_b_minus_a",
            "common_time_s", "joint_diff_rms_deg", "joint_diff_rms_deg_mean", "plot"}  # fmt: skip
    assert set(same) == keys
    assert set(same["a"]) >= {"forward_m", "displacement_m", "mean_speed_mps",
                              "tracking_rms_deg", "tracking_rms_deg_mean", "backend"}  # fmt: skip
    assert same["robot"] == "tankbot"
    assert set(same["joint_diff_rms_deg"].values()) == {0.0}
    assert same["common_time_s"] == pytest.approx(1.49, abs=0.011)
    assert same["a"]["tracking_rms_deg"]["hip_l_sweep"] == pytest.approx(
        rms_by_hand(runs["tank"], "hip_l_sweep"), rel=1e-9
    )
    assert (
        same["a"]["forward_m"]
        == json.loads((runs["tank"] / "summary.json").read_text())["forward_m"]
    )
    png_size(Path(same["plot"]))
    assert Path(same["plot"]).parent == tmp_path

    other = compare_json(capsys, runs["tank"], runs["tank_cd2"], tmp_path)
    assert all(v > 0.01 for v in other["joint_diff_rms_deg"].values())
    assert other["forward_m_b_minus_a"] == pytest.approx(
        other["b"]["forward_m"] - other["a"]["forward_m"]
    )
    assert other["forward_m_b_minus_a"] != 0

    # the mock bus against its twin: the lead-in is left out, stroke time lines them up
    mock = compare_json(capsys, runs["mock"], runs["tank"], tmp_path)
    assert mock["a"]["backend"] == "mock" and mock["b"]["backend"] == "twin"
    assert mock["common_time_s"] == pytest.approx(0.3, abs=0.02)
    assert mock["joint_diff_rms_deg_mean"] < 1.0  # the same stroke on the same physics


def test_compare_text_and_default_out(runs: dict[str, Path], capsys: pytest.CaptureFixture[str]):
    assert main(["compare", str(runs["tank"]), str(runs["tank_cd2"])]) == 0
    out = capsys.readouterr().out
    assert "forward (m)" in out and "hip_l_sweep" in out
    png_size(runs["tank"] / "plots" / "compare-tank_cd2.png")


def one_line_exit_2(capsys: pytest.CaptureFixture[str], *argv: str) -> str:
    assert main(list(argv)) == 2
    out, err = capsys.readouterr()
    assert out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("dynswim: "), err
    return lines[0]


def test_compare_different_robots(runs: dict[str, Path], capsys: pytest.CaptureFixture[str]):
    line = one_line_exit_2(capsys, "compare", str(runs["tank"]), str(runs["humanoid"]))
    assert "robot.name" in line and "humanoid" in line and "tankbot" in line
    assert not (runs["tank"] / "plots" / "compare-humanoid.png").exists()


def damaged(tmp_path: Path, src: Path, kind: str) -> tuple[Path, str]:
    """A copy of run ``src`` damaged as ``kind``, and the file the error must name."""
    d = tmp_path / kind
    if kind == "missing":
        return d, str(d)
    shutil.copytree(src, d, ignore=shutil.ignore_patterns("plots"))
    telemetry = d / "telemetry.csv"
    text = telemetry.read_text()
    if kind == "no_telemetry":
        telemetry.unlink()
    elif kind == "truncated":
        telemetry.write_text(text[: len(text) // 2])  # cut inside a row
    elif kind == "ragged":
        lines = text.splitlines(keepends=True)
        lines[5] = lines[5].split(",", 1)[1]
        telemetry.write_text("".join(lines))
    elif kind == "not_numbers":
        lines = text.splitlines(keepends=True)
        lines[3] = "oops" + lines[3][lines[3].index(",") :]
        telemetry.write_text("".join(lines))
    elif kind == "header_only":
        telemetry.write_text(text.splitlines(keepends=True)[0])
    elif kind == "no_config":
        (d / "config.yaml").unlink()
        return d, str(d / "config.yaml")
    elif kind == "bad_summary":
        (d / "summary.json").write_text("{")
        return d, str(d / "summary.json")
    return d, str(telemetry)


@pytest.mark.parametrize(
    ("kind", "problem"),
    [
        ("missing", "no such run directory"),
        ("no_telemetry", "file not found"),
        ("truncated", "truncated"),
        ("ragged", "line 6"),
        ("not_numbers", "'oops' is not a number"),
        ("header_only", "no rows"),
        ("no_config", "file not found"),
        ("bad_summary", "not valid JSON"),
    ],
)
def test_bad_run_dir(
    runs: dict[str, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str], kind: str,
    problem: str,
) -> None:  # fmt: skip
    bad, named = damaged(tmp_path, runs["tank"], kind)
    for argv in (["plot", str(bad)], ["compare", str(runs["tank"]), str(bad)]):
        line = one_line_exit_2(capsys, *argv)
        prefix = f"dynswim: {named}: "
        assert line.startswith(prefix) and problem in line[len(prefix) :], line
    assert not (bad / "plots").exists()
    assert not (runs["tank"] / "plots" / f"compare-{kind}.png").exists()


def test_summary_may_be_missing(runs: dict[str, Path], tmp_path: Path) -> None:
    """A run killed before it wrote summary.json still plots (its telemetry is on disk)."""
    d = tmp_path / "killed"
    shutil.copytree(runs["tank"], d)
    (d / "summary.json").unlink()
    run = load_run(d)
    assert run.summary == {}
    assert cycle_period_s(run) == pytest.approx(1 / 0.675219, rel=0.02)  # from the states


def test_window_mean() -> None:
    t = np.linspace(0.0, 4.0, 401)
    period = 0.5
    m = window_mean(t, 2.0 + np.sin(2 * np.pi * t / period), period)
    inside = np.isfinite(m)
    assert inside.sum() == 401 - 50  # a quarter second at each end has no whole window
    np.testing.assert_allclose(m[inside], 2.0, atol=1e-4)
    np.testing.assert_allclose(window_mean(t, 3 * t, period)[inside], 3 * t[inside], atol=1e-9)


def test_core_does_not_import_matplotlib() -> None:
    code = ("import sys, controller.cli.main, controller.api, controller.records.reader; "
            "assert 'matplotlib' not in sys.modules")  # fmt: skip
    subprocess.run([sys.executable, "-c", code], cwd=REPO, check=True)


def test_the_compare_table_puts_each_figure_in_its_column() -> None:
    from controller.experiments.compare import compare_lines

    run = {"run_dir": "runs/a", "backend": "twin", "status": "ok", "displacement_m": 1.0,
           "tracking_rms_deg": {"knee": 1.0}, "tracking_rms_deg_mean": 1.0}  # fmt: skip
    fig = {
        "robot": "tankbot",
        "a": {**run, "forward_m": 1.25, "mean_speed_mps": 0.5},
        "b": {
            **run,
            "run_dir": "runs/b",
            "forward_m": 1.0,
            "mean_speed_mps": None,
            "tracking_rms_deg": {"knee": 2.5},
            "tracking_rms_deg_mean": 2.5,
        },
        "forward_m_b_minus_a": -0.25,
        "mean_speed_mps_b_minus_a": None,
        "joint_diff_rms_deg": {"knee": 3.0},
        "joint_diff_rms_deg_mean": 3.0,
        "common_time_s": 4.0,
        "plot": "runs/a/plots/compare-b.png",
    }
    lines = compare_lines(fig)
    assert lines[0] == "robot tankbot"
    assert lines[2].split() == ["run", "a", "b"]
    assert lines[4].split() == ["forward", "(m)", "1.250", "1.000", "-0.250"]
    assert lines[6].split() == ["speed", "(m/s)", "0.500", "n/a", "n/a"]
    assert lines[8].split() == ["knee", "1.00", "2.50", "3.00"]
    assert lines[-2] == "(A against B: RMS of the angle difference over 4.00 s of stroke time)"
    assert lines[-1] == "wrote runs/a/plots/compare-b.png"
