"""``dynswim sweep``: the values it makes, bad sweeps (exit 2, one line, nothing written), the
JSON object and files, failed points kept with their reason, and the same numbers from one
worker, two workers, a plain ``swim`` and a Dask cluster."""

from __future__ import annotations

import csv
import json
from pathlib import Path
from typing import Any

import pytest

from controller.app.request import SwimRequest
from controller.cli.main import main
from controller.errors import InputError
from controller.experiments.sweep import (
    Axis,
    PointResult,
    format_value,
    grid_points,
    linear,
    logarithmic,
    parse_axis,
    parse_values,
    run_sweep,
)

REPO = Path(__file__).resolve().parent.parent
ROBOT = str(REPO / "config" / "humanoid.yaml")
POSES = str(REPO / "poses" / "breaststroke.yaml")
BASE = ["--robot", ROBOT, "--poses", POSES, "--frames", "10"]
REQUEST = SwimRequest(robot=ROBOT, poses=POSES, seconds=10 / 30)  # BASE as a swim request
STIFF = 5000.0  # kN·s/m³: Stokes drag the twin refuses at open at the humanoid's timestep
# A grid with a value the schema rejects (-1) and one the twin refuses (STIFF) under Stokes
GRID = [
    Axis("fluid.viscosity", (0.1, -1, STIFF)),
    Axis("fluid.model", ("stokes", "quadratic")),
]
# differ between two identical runs
VARYING = {"wall_time_s", "realtime_factor", "run_dir", "started_utc", "command_line"}


def physics(r: PointResult) -> tuple[Any, ...]:
    """What a point measured, without wall times and paths."""
    summary = None if r.summary is None else {k: v for k, v in r.summary.items()
                                              if k not in VARYING}  # fmt: skip
    return r.index, r.values, r.status, r.reason, summary


def test_linear_log_and_listed_values() -> None:
    assert linear(0.05, 0.2, 4) == (0.05, 0.1, 0.15, 0.2)
    assert linear(1.0, 3.0, 1) == (1.0,)
    assert logarithmic(0.01, 1.0, 3) == (0.01, 0.1, 1.0)
    assert logarithmic(0.029, 20.0, 5)[-1] == 20.0
    assert parse_values("0.1,stokes,[0, 0.2, 0],{kind: still}", "k") == (
        0.1, "stokes", [0, 0.2, 0], {"kind": "still"},
    )  # fmt: skip
    assert parse_axis("fluid.viscosity=0.1:0.3:3") == Axis(
        "fluid.viscosity", (0.1, 0.2, 0.3), "lin"
    )
    assert parse_axis("a.b=1:100:3:log") == Axis("a.b", (1.0, 10.0, 100.0), "log")
    assert parse_axis("fluid.model=stokes,quadratic").values == ("stokes", "quadratic")
    assert grid_points(GRID)[:3] == [(0.1, "stokes"), (0.1, "quadratic"), (-1, "stokes")]
    for v in (1e-05, 0.1, 2.0, 7, "stokes", [0, 0.25, 0], {"kind": "uniform"}, True):
        assert parse_values(format_value(v), "k") == (v,)  # what --set reads back


@pytest.mark.parametrize(
    ("argv", "expect"),
    [
        (["fluid.viscosty", "0.1", "0.2", "--points", "3"], "fluid.viscosty: unknown key"),
        (["fluid.viscosity", "0", "0.2", "--points", "3", "--scale", "log"], "log needs"),
        (
            ["fluid.viscosity", "0.1", "0.2", "--points", "0"],
            "--points: 0 must be between 1 and 10000",
        ),
        (["fluid.viscosity", "0.1", "0.2"], "--points: START STOP need --points N"),
        (["fluid.viscosity", "0.1", "x", "--points", "2"], "STOP: 'x' is not a number"),
        (["fluid.viscosity"], "give START STOP --points N or --values"),
        (["fluid.viscosity", "--values", "0.1,,0.2"], "no empty item"),
        (["--sweep", "fluid.viscosity=0.1:0.2"], "expected START:STOP:N"),
        (["--sweep", "fluid.viscosity=0.1:0.2:2", "--sweep", "fluid.viscosity=1,2"], "twice"),
        ([], "nothing to sweep"),
        (["fluid.viscosity", "--values", "0.1", "--backend", "mock"], "twin only, not mock"),
        (["fluid.viscosity", "--values", "0.1", "--workers", "0"], "--workers: 0 must be"),
        (["fluid.viscosity", "--values", "0.1", "--set", "fluid.nope=1"], "fluid.nope: unknown"),
        (["fluid.viscosity", "--values", "0.1", "--frames", "0"], "--frames: must be a positive"),
        (["fluid.viscosity", "--values", "0.1", "--calibration", "c.yaml"], "is for --target"),
        (["fluid.viscosity", "--values", "0.1", "--cluster", "nonsense://x"], "--cluster: cannot"),
        (["fluid.viscosity", "--values", "0.1", "--cluster", "x", "--workers", "2"], "own workers"),
    ],
)
def test_bad_sweep_is_one_line_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], argv: list[str], expect: str
) -> None:
    out = tmp_path / "out"
    with pytest.MonkeyPatch.context() as mp, pytest.raises(SystemExit) as exc:
        mp.chdir(tmp_path)
        raise SystemExit(main(["sweep", *BASE, *argv, "--out", str(out), "--json"]))
    assert exc.value.code == 2
    stdout, err = capsys.readouterr()
    assert stdout == "" and "Traceback" not in err
    assert len(err.strip().splitlines()) == 1 and expect in err, err
    assert not out.exists() and not (tmp_path / "runs").exists()


def test_sweep_into_a_used_directory_is_bad_input(tmp_path: Path) -> None:
    (tmp_path / "s" / "old").mkdir(parents=True)
    with pytest.raises(InputError, match="not an empty directory"):
        run_sweep(REQUEST, GRID, tmp_path / "s", progress=False)
    assert [p.name for p in (tmp_path / "s").iterdir()] == ["old"]


def test_python_api_rejects_out_in_the_base_request(tmp_path: Path) -> None:
    """The core names the request's field (``out``), not the CLI's flag."""
    with pytest.raises(InputError, match=r"^swim request: out: the sweep sets"):
        run_sweep(REQUEST.replace(out=tmp_path / "x"), GRID, tmp_path / "s", progress=False)
    assert not (tmp_path / "s").exists()


def test_cli_json_files_and_failed_points(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A grid on two workers: every point reported in grid order, the failed ones with their
    reason; the files hold the same; and a point's run equals a plain swim of its values."""
    out = tmp_path / "sweep"
    grid = ["--sweep", "fluid.viscosity=0.1,-1,5000", "--sweep", "fluid.model=stokes,quadratic"]
    argv = ["sweep", *grid, *BASE, "--workers", "2", "--out", str(out), "--json"]
    assert main(argv) == 1  # some points failed
    obj = json.loads(capsys.readouterr().out)
    assert obj["keys"] == ["fluid.viscosity", "fluid.model"] and "key" not in obj
    assert (obj["ok"], obj["failed"]) == (3, 3)
    points = obj["points"]
    assert [p["values"] for p in points] == [list(v) for v in grid_points(GRID)]
    status = {tuple(p["values"]): (p["status"], p["reason"]) for p in points}
    assert status[(0.1, "stokes")] == ("ok", None)
    assert status[(STIFF, "quadratic")] == ("ok", None)  # the Stokes-only refusal is not hit
    assert status[(-1, "stokes")][0] == "failed"
    assert "fluid.viscosity" in status[(-1, "stokes")][1]
    assert "greater than or equal to 0" in status[(-1, "quadratic")][1]
    assert status[(STIFF, "stokes")][0] == "failed" and "too stiff" in status[(STIFF, "stokes")][1]
    for p in points:
        assert set(p) >= {"values", "forward_m", "displacement_m", "mean_speed_mps", "status",
                          "reason", "run_dir"}  # fmt: skip
        ran = p["run_dir"] is not None
        assert ran == (p["values"][0] != -1)  # a refused start-up still writes its run dir
        assert (p["forward_m"] is not None) == (p["status"] == "ok")
        if ran:
            assert (Path(p["run_dir"]) / "summary.json").is_file()
            assert Path(p["run_dir"]).parent == out / "points"
    rows = list(csv.DictReader((out / "sweep.csv").open()))
    assert [r["status"] for r in rows] == [p["status"] for p in points]
    assert rows[0]["fluid.viscosity"] == "0.1" and rows[1]["fluid.model"] == "quadratic"
    assert float(rows[1]["forward_m"]) == points[1]["forward_m"]
    full = json.loads((out / "sweep.json").read_text())
    assert full["points"][0]["summary"]["forward_m"] == points[0]["forward_m"]
    assert (out / "sweep.png").stat().st_size > 10_000

    one = tmp_path / "swim"
    code = main(["swim", *BASE, "--set", "fluid.model=quadratic", "--set", "fluid.viscosity=0.1",
                 "--out", str(one), "--json"])  # fmt: skip
    capsys.readouterr()
    swum = json.loads((one / "summary.json").read_text())
    pointed = full["points"][1]["summary"]
    assert code == 0 and {k: v for k, v in swum.items() if k not in VARYING} == {
        k: v for k, v in pointed.items() if k not in VARYING
    }


def test_one_key_json_shape(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "s"
    argv = ["sweep", "fluid.viscosity", "0.1", "0.2", "--points", "2", *BASE, "--out", str(out),
            "--json", "--workers", "1", "--no-progress"]  # fmt: skip
    assert main(argv) == 0
    obj = json.loads(capsys.readouterr().out)
    assert obj["key"] == "fluid.viscosity" and obj["keys"] == ["fluid.viscosity"]
    assert [p["value"] for p in obj["points"]] == [0.1, 0.2]
    assert all(p["status"] == "ok" and p["forward_m"] > 0 for p in obj["points"])
    assert obj["points"][1]["forward_m"] > obj["points"][0]["forward_m"]  # thicker, further


@pytest.fixture(scope="module")
def serial(tmp_path_factory: pytest.TempPathFactory) -> list[PointResult]:
    """The test grid on one worker: the reference for every parallel run."""
    out = tmp_path_factory.mktemp("serial")
    return run_sweep(REQUEST, GRID, out, workers=1, progress=False)


def test_two_workers_equal_one(serial: list[PointResult], tmp_path: Path) -> None:
    two = run_sweep(REQUEST, GRID, tmp_path / "two", workers=2, progress=False)
    assert [physics(r) for r in two] == [physics(r) for r in serial]
    assert [r.status for r in serial] == ["ok", "ok", "failed", "failed", "failed", "ok"]


def test_dask_cluster_equals_local(serial: list[PointResult], tmp_path: Path) -> None:
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0"
    ) as cluster:
        remote = run_sweep(REQUEST, GRID, tmp_path / "dask", cluster=cluster.scheduler_address,
                           progress=False)  # fmt: skip
    assert [physics(r) for r in remote] == [physics(r) for r in serial]


def test_the_cli_spells_the_grid_sources_field_names_as_flags() -> None:
    """A change of the grid's error source must not leak ``sweep: points`` to the CLI."""
    from controller.cli.parsing import FIELD_SOURCES
    from controller.experiments.sweep import SWEEP

    assert SWEEP in FIELD_SOURCES
    with pytest.raises(InputError, match=r"^sweep: points: 0 must be between 1 and 10000$"):
        linear(0.0, 1.0, 0)  # the core names its field, not the flag


def test_the_sweep_table_has_a_line_per_point_and_says_where_the_files_are(
    tmp_path: Path,
) -> None:
    from controller.experiments.sweep import Axis, PointResult
    from controller.experiments.sweep.study import table_lines

    grid = [Axis("fluid.viscosity", (0.1, 0.2))]
    results = [
        PointResult(0, (0.1,), "ok", None, {"forward_m": 1.5, "mean_speed_mps": 0.25}, "p0"),
        PointResult(1, (0.2,), "failed", "diverged", None, None),
    ]
    lines = table_lines(grid, results, tmp_path)
    assert lines[0].split() == ["fluid.viscosity", "status", "forward_m", "displacement_m",
                                "mean_speed_mps"]  # fmt: skip
    assert lines[1].split() == ["0.1", "ok", "1.5000", "n/a", "0.2500"]
    assert lines[2].split() == ["0.2", "failed", "n/a", "n/a", "n/a", "diverged"]
    assert (
        lines[3] == f"wrote {tmp_path}/sweep.csv, sweep.json, sweep.png; runs in {tmp_path}/points/"
    )


def test_a_figure_goes_to_a_new_or_empty_directory_and_prints_its_points(tmp_path: Path) -> None:
    from controller.experiments import figures

    assert figures.figure_dir("fig7", tmp_path) == tmp_path  # empty: taken
    (tmp_path / "old.csv").write_text("x\n", encoding="utf-8")
    with pytest.raises(InputError, match="exists and is not an empty directory"):
        figures.figure_dir("fig7", tmp_path)
    assert figures.figure_dir("fig7", None).name.startswith("figure-fig7-")
    fig = figures.build("fig7", 2)
    obj = {"curves": [{"label": "humanoid", "points": [
        {"x": 0.1, "y": 0.25, "reason": None}, {"x": 1.0, "y": None, "reason": "diverged"},
    ]}]}  # fmt: skip
    lines = figures.figure_lines(fig, obj, tmp_path)
    assert lines[0] == f"humanoid  ({fig.x_label} -> {fig.y_label})"
    assert lines[1].split() == ["0.1", "0.2500"]
    assert lines[2].split() == ["1", "failed:", "diverged"]
    assert lines[3] == f"plot        {tmp_path / 'fig7.png'}"
