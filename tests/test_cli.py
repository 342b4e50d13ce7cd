"""``dynswim`` from the outside: bad input (exit 2, one line, nothing written), the JSON and
run-directory contract, stability across viscosities, and runs cut short."""

from __future__ import annotations

import csv
import json
import math
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import pytest

from controller.cli.main import main
from controller.config.schema import load_config
from controller.errors import InputError
from controller.records.reader import load_run

REPO = Path(__file__).resolve().parent.parent
ROBOT = REPO / "config" / "humanoid.yaml"
POSES = REPO / "poses" / "breaststroke.yaml"
SUMMARY_KEYS = {
    "forward_m", "lateral_m", "vertical_m", "displacement_m", "heading_change_deg",
    "sim_time_s", "wall_time_s", "ticks", "stroke_cycles", "backend", "run_dir", "status",
    "mean_power_w", "cost_of_transport",
}  # fmt: skip


def swim(tmp_path: Path, *args: str, name: str = "run") -> tuple[int, dict[str, Any], Path]:
    out = tmp_path / name
    argv = ["swim", "--robot", str(ROBOT), "--poses", str(POSES), "--out", str(out), "--json"]
    code = main([*argv, *args])
    return code, json.loads((out / "summary.json").read_text()), out


def bad_input(tmp_path: Path, capsys: pytest.CaptureFixture[str], *argv: str) -> str:
    """Run dynswim in ``tmp_path`` expecting exit 2, one line on stderr, nothing written."""
    with pytest.MonkeyPatch.context() as mp, pytest.raises(SystemExit) as exc:
        mp.chdir(tmp_path)
        raise SystemExit(main(list(argv)))
    assert exc.value.code == 2
    out, err = capsys.readouterr()
    assert out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert "Traceback" not in err
    assert not (tmp_path / "runs").exists() and not (tmp_path / "out").exists()
    return lines[0]


def write(tmp_path: Path, name: str, text: str) -> str:
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def test_missing_config(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    line = bad_input(tmp_path, capsys, "swim", "--robot", "nope.yaml")
    assert "nope.yaml" in line and "file not found" in line


def test_config_not_yaml(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = write(tmp_path, "c.yaml", "robot: [unclosed\n")
    line = bad_input(tmp_path, capsys, "swim", "--robot", path)
    assert path in line and "not valid YAML at line" in line


def test_config_unknown_key(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    text = ROBOT.read_text().replace("  viscosity: 0.2", "  viscosty: 0.2")
    path = write(tmp_path, "c.yaml", text)
    line = bad_input(tmp_path, capsys, "swim", "--robot", path, "--poses", str(POSES))
    assert path in line and "fluid.viscosty" in line and "unknown key" in line


def test_config_bad_value(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    text = ROBOT.read_text().replace("mass_share: 0.49", "mass_share: 0.59")
    path = write(tmp_path, "c.yaml", text)
    line = bad_input(tmp_path, capsys, "swim", "--robot", path, "--poses", str(POSES))
    assert path in line and "mass_share values sum to 1.100000" in line


@pytest.mark.parametrize(
    ("override", "needles"),
    [
        ("fluid.colour=blue", ("dynswim: --set: fluid.colour", "unknown key")),
        ("fluid.viscosity=-1", ("fluid.viscosity", "greater than or equal to 0")),
        ("fluid.flow={kind: function, function: 'nomodule:f'}",
         (str(ROBOT), "fluid.flow.function", "'nomodule' is a module")),
    ],
    ids=["unknown-key", "bad-value", "bad-flow-function"],
)  # fmt: skip
def test_bad_set_override(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], override: str, needles: tuple[str, ...]
) -> None:
    line = bad_input(
        tmp_path, capsys, "swim", "--robot", str(ROBOT), "--poses", str(POSES), "--set", override
    )
    assert all(n in line for n in needles), line


def test_set_without_equals(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    line = bad_input(tmp_path, capsys, "swim", "--robot", str(ROBOT), "--set", "fluid.model")
    assert "--set" in line and "KEY=VALUE" in line


def test_pose_file_unknown_joint(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    text = POSES.read_text().replace("elbow_l:", "elbow_x:", 1)
    path = write(tmp_path, "p.yaml", text)
    line = bad_input(tmp_path, capsys, "swim", "--robot", str(ROBOT), "--poses", path)
    assert path in line and ".angles.elbow_x" in line and "unknown joint" in line


def test_pose_file_missing(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    line = bad_input(tmp_path, capsys, "swim", "--robot", str(ROBOT), "--poses", "gone.yaml")
    assert "gone.yaml" in line and "file not found" in line


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--frames", "0"], "--frames"),
        (["--fps", "abc"], "--fps"),
        (["--backend", "warp"], "--backend"),
        (["--seconds", "-3"], "--seconds"),
        (["--port", "/dev/ttyUSB0"], "the twin backend has no port"),  # was silently ignored
    ],
)
def test_bad_arguments(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], args: list[str], needle: str
) -> None:
    line = bad_input(tmp_path, capsys, "swim", "--robot", str(ROBOT), "--poses", str(POSES), *args)
    assert needle in line


def test_out_dir_not_empty_keeps_earlier_run(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    old = tmp_path / "old"
    old.mkdir()
    (old / "telemetry.csv").write_text("t\n0\n")
    line = bad_input(
        tmp_path, capsys, "swim", "--robot", str(ROBOT), "--poses", str(POSES), "--out", str(old)
    )
    assert "not empty" in line
    assert (old / "telemetry.csv").read_text() == "t\n0\n"


def test_default_run_swims_forward_straight(tmp_path: Path) -> None:
    """The issue's goal: >= 0.5 m in the paper's 200 frames, |lateral| <= 10%, every stroke
    cycle ending ahead of where it began. Also pins the JSON and run-directory contract."""
    code, s, out = swim(tmp_path)
    assert code == 0 and s["status"] == "ok"
    assert set(s) >= SUMMARY_KEYS
    assert s["sim_time_s"] == pytest.approx(200 / 30, abs=0.005)
    assert s["forward_m"] >= 0.5
    assert abs(s["lateral_m"]) <= 0.1 * s["forward_m"]
    assert s["stroke_cycles"] >= 3 and len(s["cycle_advance_m"]) == s["stroke_cycles"]
    assert all(a > 0 for a in s["cycle_advance_m"])
    load_config(out / "config.yaml")  # the resolved config is itself a valid config
    with open(out / "telemetry.csv") as f:
        rows = list(csv.reader(f))
    assert len(rows) == s["ticks"] + 1
    header = rows[0]
    assert {"t", "com_x", "power", "q_knee_l", "pow_knee_l", "drag_hand_r_x"} <= set(header)
    # power and energy: the joints' mean power, the cost of transport, books that close
    assert s["mean_power_w"] > 0 and s["cost_of_transport"] > 0
    energy = s["energy_j"]
    assert abs(energy["residual"]) <= 0.05 * energy["joints"]
    assert s["mean_power_w"] == pytest.approx(energy["joints"] / s["sim_time_s"], rel=0.01)


def test_water_swims_faster_than_0_3_m_per_s(tmp_path: Path) -> None:
    """In water the stroke (re-tuned on the corrected law) swims 1.00 m/s, facing ahead."""
    code, s, _ = swim(tmp_path, "--set", "fluid.model=quadratic")
    assert code == 0 and s["mean_speed_mps"] >= 0.3
    assert abs(s["heading_change_deg"]) < 1
    assert abs(s["lateral_m"]) <= 0.1 * s["forward_m"]


@pytest.mark.parametrize("eta", [0.029, 0.2, 2.0, 20.0])
def test_stable_over_paper_range_and_100x_beyond(tmp_path: Path, eta: float) -> None:
    code, s, _ = swim(tmp_path, "--set", f"fluid.viscosity={eta}")
    assert code == 0 and s["status"] == "ok"
    assert all(math.isfinite(s[k]) for k in ("forward_m", "lateral_m", "vertical_m"))


def test_diverging_simulation_fails_with_reason(tmp_path: Path) -> None:
    code, s, out = swim(
        tmp_path, "--set", "fluid.viscosity=5000", "--set", "sim.timestep=0.01",
        "--set", "control.rate_hz=100",
    )  # fmt: skip
    assert code == 1 and s["status"] == "failed" and s["reason"]
    assert "nan" not in (out / "summary.json").read_text().lower()


def test_mujoco_fluid_model_floats(tmp_path: Path) -> None:
    """MuJoCo's own fluid model gets the same buoyancy: the near-neutral swimmer no longer
    sinks (it fell 10.9 m over the run without it; with it the stroke lifts it 2.2 m)."""
    code, s, _ = swim(tmp_path, "--set", "fluid.model=mujoco")
    assert code == 0 and s["fluid_model"] == "mujoco"
    assert s["vertical_m"] > -1.0


def _start(tmp_path: Path) -> tuple[subprocess.Popen[bytes], Path]:
    out = tmp_path / "long"
    cmd = [sys.executable, "-m", "controller.cli.main", "swim", "--robot", str(ROBOT),
           "--poses", str(POSES), "--seconds", "600", "--out", str(out), "--json"]  # fmt: skip
    proc = subprocess.Popen(cmd, cwd=REPO, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    rows = out / "telemetry.f64"  # the binary rows, flushed every second
    # a few flushes in, and more than 100 rows (a row is ~1.6 kB): waited for, not slept
    # for (1.5 s after the first flush had too few rows on a loaded machine)
    deadline = time.monotonic() + 120
    sizes = {0}
    while len(sizes) < 4 or max(sizes) < 250_000:
        assert time.monotonic() < deadline and proc.poll() is None, sizes
        sizes.add(rows.stat().st_size if rows.exists() else 0)
        time.sleep(0.05)
    return proc, out


def test_killed_run_leaves_readable_telemetry(tmp_path: Path) -> None:
    proc, out = _start(tmp_path)
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=30)
    assert not (out / "telemetry.csv").exists()  # written at the end; the rows are binary
    load_run(out)  # rebuilds telemetry.csv from them, as plot, compare and replay do
    assert not (out / "telemetry.f64").exists()
    with open(out / "telemetry.csv") as f:
        rows = list(csv.reader(f))
    assert len(rows) > 100
    width = len(rows[0])
    assert all(len(r) == width for r in rows)
    assert all(math.isfinite(float(v)) for r in rows[1:] for v in r[:6])
    assert not (out / "summary.json").exists()


def test_sigterm_ends_run_as_failed_with_summary(tmp_path: Path) -> None:
    proc, out = _start(tmp_path)
    proc.send_signal(signal.SIGTERM)
    stdout, _ = proc.communicate(timeout=30)
    assert proc.returncode == 130
    s = json.loads(stdout)
    assert s["status"] == "failed" and "interrupted" in s["reason"]
    assert json.loads((out / "summary.json").read_text()) == s
    # what ran is kept (it said ticks 0, sim_time 0, distances null): as many ticks as rows
    rows = (out / "telemetry.csv").read_text().count("\n") - 1
    assert s["ticks"] > 50 and abs(s["ticks"] - rows) <= 1
    assert s["sim_time_s"] > 0 and s["forward_m"] is not None


def test_twin_export_opens_in_mujoco(tmp_path: Path) -> None:
    import mujoco

    path = tmp_path / "humanoid.xml"
    assert main(["twin", "export", "--robot", str(ROBOT), "--out", str(path)]) == 0
    m = mujoco.MjModel.from_xml_path(str(path))
    assert m.nu == 22 and m.nbody == 16


def test_telemetry_keeps_full_precision(tmp_path: Path) -> None:
    """Every float64 reads back exactly (t = 1000.004 s read 1000 at 6 digits); whole
    numbers (the state index) are written as integers."""
    from controller.records.writer import TelemetryWriter

    w = TelemetryWriter(tmp_path / "t.csv", ["t", "x", "state"])
    w.row([1000.004, 1.0 / 3.0, -1])
    w.close()
    t, x, state = (tmp_path / "t.csv").read_text().splitlines()[1].split(",")
    assert float(t) == 1000.004 and float(x) == 1.0 / 3.0 and state == "-1"
    assert not (tmp_path / "t.f64").exists()


def test_body_drag_coefficient_of_unknown_body(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    line = bad_input(
        tmp_path, capsys, "swim", "--robot", str(ROBOT), "--poses", str(POSES),
        "--set", "fluid.body_drag_coefficients={tail: 1}",
    )  # fmt: skip
    assert "fluid.body_drag_coefficients.tail" in line and "no body named 'tail'" in line


def test_added_mass_on_a_lone_box_is_bad_input(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A one-body robot cannot carry added mass in MuJoCo's sparse inertia: one clear line."""
    robot = write(tmp_path, "box.yaml", """
robot: {name: box, total_mass_kg: 10, bodies: [{name: box, size: [0.3, 0.2, 0.1], mass_share: 1}]}
fluid: {model: quadratic}
""")  # fmt: skip
    poses = write(tmp_path, "p.yaml", "name: p\ninitial: a\nstates: {a: {duration: 1, next: a}}\n")
    line = bad_input(tmp_path, capsys, "swim", "--robot", robot, "--poses", poses)
    assert "fluid.added_mass" in line and "set it false" in line


def test_twin_export_checks_its_out_file_before_building(tmp_path: Path) -> None:
    from twin.export import check_out

    (tmp_path / "m.xml").write_text("<keep/>", encoding="utf-8")
    (tmp_path / "afile").write_text("x", encoding="utf-8")
    for out, problem in [
        (tmp_path, "is a directory"),
        (tmp_path / "m.xml", "exists (`force` overwrites it)"),
        (tmp_path / "afile" / "m.xml", "its directory does not exist"),
        (tmp_path / "no" / "m.xml", "its directory does not exist"),
    ]:
        with pytest.raises(InputError) as caught:
            check_out(out, force=False)
        assert (caught.value.key, caught.value.problem) == ("out", problem)
    check_out(tmp_path / "m.xml", force=True)  # an existing file with --force
    check_out(tmp_path / "new.xml", force=False)


@pytest.mark.parametrize(
    ("key", "flag"),
    [("id", "--id"), ("joint", "--joint"), ("yes", "--yes"), ("duration", "--duration"),
     ("still", "--still"), ("force", "--force"), ("speed", "--speed"), ("host", "--host"),
     ("baud", "--baud"), ("port", "--port")],
)  # fmt: skip
def test_the_chores_fields_are_said_as_their_flags(key: str, flag: str) -> None:
    """The core (bus chores, render, twin export, tracker replay) names fields; the CLI says
    them as its flags, in the key and in the problem's backticks."""
    from controller.cli.parsing import as_flags

    said = as_flags(InputError("argument", key, f"give `{key}` again"))
    assert (said.source, said.key, said.problem) == ("argument", flag, f"give {flag} again")


def test_a_files_scene_and_out_keys_are_said_as_flags(tmp_path: Path) -> None:
    from controller.cli.parsing import as_flags

    for key in ("scene", "out"):
        said = as_flags(InputError(str(tmp_path), key, "exists (`force` overwrites it)"))
        assert (said.key, said.problem) == (f"--{key}", "exists (--force overwrites it)")
