"""What a new user meets first: --version, help, robots by name from any directory."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from controller.cli.main import main

REPO = Path(__file__).resolve().parent.parent


def test_version_and_bare_help(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exc:
        main(["--version"])
    assert exc.value.code == 0
    out = capsys.readouterr().out
    assert out.startswith("dynswim 0.") and "mujoco" in out
    assert main([]) == 0
    out = capsys.readouterr().out
    assert "swim" in out and "teleop" in out and "exit codes: 0 ok, 1" in out


def test_help_shows_defaults_and_sub_verbs_by_name(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit):
        main(["swim", "--help"])
    out = capsys.readouterr().out
    assert "(default: humanoid)" in out and "(default: twin)" in out
    assert "probability a reply is lost (default: 0.0)" in out  # a default of 0 is shown
    assert "random seed of drop/corrupt (default: 0)" in out
    with pytest.raises(SystemExit) as exc:
        main(["twin"])
    assert exc.value.code == 2
    assert "{export}" in capsys.readouterr().err


def test_robot_by_name_swims_its_own_stroke_from_any_directory(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """In this process from another directory (a name resolves the same whatever the
    current directory; an installed copy finds its robots by name: test_assets.py)."""
    monkeypatch.chdir(tmp_path)
    argv = ["swim", "--robot", "tankbot", "--frames", "15", "--json", "--out", "run"]
    assert main(argv) == 0
    s = json.loads(capsys.readouterr().out)
    assert s["status"] == "ok" and s["forward_m"] > 0
    poses = (tmp_path / "run" / "poses.yaml").read_text()
    assert "name: tankbot_breaststroke" in poses  # the robot's own stroke, not the humanoid's
    assert main(["swim", "--robot", "submarine"]) == 2
    bad = capsys.readouterr()
    assert bad.out == ""
    assert bad.err == ("dynswim: argument: --robot: no shipped config file named "
                       "'submarine' (known: humanoid, tankbot)\n")  # fmt: skip


def test_python_api_swims_and_writes_nothing(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from controller.api import load_run, swim

    monkeypatch.chdir(tmp_path)
    r = swim(seconds=1, overrides={"fluid.model": "quadratic"})
    assert r.summary["status"] == "ok" and r.summary["forward_m"] > 0
    assert len(r.telemetry) == 250 and r.telemetry["com_x"].iloc[-1] > 0
    assert r.summary["command_line"][0] == "controller.api.swim"
    assert list(tmp_path.iterdir()) == [] and not r.path.exists()
    assert r.summary["run_dir"] is None  # not the name of a directory already removed
    kept = swim(robot="tankbot", frames=10, out=tmp_path / "kept")
    again = load_run(tmp_path / "kept")
    assert again.summary == kept.summary and len(again.telemetry) == len(kept.telemetry)
    assert kept.summary["run_dir"] == str((tmp_path / "kept").resolve())


def test_python_api_bad_options_raise_input_error_not_system_exit() -> None:
    from controller.api import swim
    from controller.errors import InputError

    with pytest.raises(InputError, match=r"^swim request: backend: 'x': one of dynamixel, mock"):
        swim(backend="x", seconds=0.1)
    with pytest.raises(InputError, match=r"^controller.api: bogus: unknown keyword"):
        swim(bogus=1, seconds=0.1)
    with pytest.raises(InputError, match=r"^controller.api: target: \[1, 2\]: expected X,Y,Z"):
        swim(target=[1, 2], seconds=0.1)


def test_argparse_errors_name_the_option_once(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exc:
        main(["swim", "--seconds", "abc"])
    assert exc.value.code == 2
    assert capsys.readouterr().err == "dynswim: argument: --seconds: invalid float value: 'abc'\n"


SUMMARY_KEYS = {"schema_version", "dynswim_version", "versions", "started_utc", "command_line",
                "config_sha256", "git", "run_dir", "stroke_rate_hz", "stroke_rate_nominal_hz",
                "fluid_model", "energy_j", "bus", "port", "pose_source", "tracker",
                "waypoints_reached", "waypoints_total"}  # fmt: skip


def test_summary_is_a_record_a_lab_can_file(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "twin"
    assert main(["swim", "--frames", "70", "--json", "--out", str(out)]) == 0
    s = json.loads(capsys.readouterr().out)
    assert set(s) >= SUMMARY_KEYS
    assert s["run_dir"] == str(out.resolve()) and Path(s["run_dir"]).is_absolute()
    assert s["stroke_rate_hz"] == pytest.approx(1.0, abs=0.01)  # measured: two whole cycles
    assert s["bus"] is None and s["port"] is None  # not a bus backend: null, not missing
    assert s["command_line"][:2] == ["dynswim", "swim"]
    schema = json.loads((out / "telemetry.schema.json").read_text())
    header = (out / "telemetry.csv").read_text().splitlines()[0].split(",")
    assert [c["column"] for c in schema] == header
    assert all(c["unit"] and c["meaning"] for c in schema), [c for c in schema if not c["meaning"]]
    again = tmp_path / "again"
    assert main(["swim", "--frames", "3", "--json", "--out", str(again)]) == 0
    assert json.loads(capsys.readouterr().out)["config_sha256"] == s["config_sha256"]
    assert main(["swim", "--frames", "3", "--json", "--out", str(tmp_path / "v"),
                 "--set", "fluid.viscosity=0.1"]) == 0  # fmt: skip
    assert json.loads(capsys.readouterr().out)["config_sha256"] != s["config_sha256"]


def test_a_run_talks_unless_asked_not_to(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["swim", "--seconds", "1.5", "--out", str(tmp_path / "a")]) == 0
    err = capsys.readouterr().err
    assert "dynswim: humanoid on twin" in err and "dynswim: run ok" in err
    log = (tmp_path / "a" / "run.log").read_text()
    assert "building the twin" in log and "run ok" in log
    for quiet in (["-q"], ["--json"]):
        assert main(["swim", *quiet, "--frames", "3", "--out", str(tmp_path / quiet[0])]) == 0
        assert capsys.readouterr().err == ""
        assert "run ok" in (tmp_path / quiet[0] / "run.log").read_text()  # kept all the same
    assert "dynswim: twin: 16 bodies" not in err  # debug lines only under -v
    assert main(["-v", "swim", "--frames", "3", "--out", str(tmp_path / "v")]) == 0
    err = capsys.readouterr().err
    assert "run ok" in err and "dynswim: twin: 16 bodies, 28 dof" in err
    assert "dynswim: telemetry: 25 ticks" in err  # 3 frames at 30 fps, 250 Hz ticks
    assert "telemetry: 25 ticks" in (tmp_path / "v" / "run.log").read_text()


def test_exported_scene_opens_in_mujoco(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    import mujoco

    assert main(["twin", "export", "--scene", str(tmp_path / "s")]) == 0
    m = mujoco.MjModel.from_xml_path(str(tmp_path / "s" / "scene.xml"))
    assert m.camera("track").mode == mujoco.mjtCamLight.mjCAMLIGHT_TRACKCOM
    assert list(m.opt.gravity) == [0, 0, 0] and m.opt.density == 1000  # MuJoCo's own fluid
    d = mujoco.MjData(m)
    mujoco.mj_step(m, d, 2500)  # 1 s: it floats, held in its glide pose, no limp fall
    assert abs(d.qpos[2]) < 0.01
    capsys.readouterr()
    assert main(["twin", "export", "--scene", str(tmp_path / "s")]) == 2  # no silent overwrite
    assert "--force" in capsys.readouterr().err
    out = tmp_path / "h.xml"
    assert main(["twin", "export", "--out", str(out)]) == 0
    assert main(["twin", "export", "--out", str(out)]) == 2
    assert main(["twin", "export", "--out", str(out), "--force"]) == 0


@pytest.mark.skipif(not shutil.which("Xvfb"), reason="needs Xvfb (.ci/run installs it)")
@pytest.mark.xdist_group("x_display")  # one virtual X server at a time (test_teleop's too)
def test_view_shows_the_twin_live_at_real_time(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    r = subprocess.run(
        ["xvfb-run", "-a", sys.executable, "-m", "controller.cli.main", "view", "--seconds", "2",
         "--json", "--out", str(tmp_path / "v")],
        capture_output=True, text=True, timeout=120, cwd=REPO,
        env={k: v for k, v in os.environ.items() if k != "MUJOCO_GL"},
    )  # fmt: skip
    assert r.returncode == 0, r.stderr
    s = json.loads(r.stdout)
    # paced to the wall clock: never faster than real time (a machine too loaded to keep up
    # is slower, which says nothing of the viewer: no lower bound on the factor), the whole
    # 2 s shown
    assert s["status"] == "ok" and s["realtime_factor"] < 1.1
    assert s["sim_time_s"] == pytest.approx(2.0, abs=0.02)
    monkeypatch.chdir(tmp_path)
    for name in ("DISPLAY", "WAYLAND_DISPLAY"):
        monkeypatch.delenv(name, raising=False)
    assert main(["view", "--seconds", "1"]) == 2
    assert "no display" in capsys.readouterr().err and not any(tmp_path.glob("runs/*"))


def test_a_target_may_start_with_a_minus_sign(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    argv = ["swim", "--target", "-3,0,0", "--frames", "3", "--out", str(tmp_path / "r"), "--json"]
    assert main(argv) == 0
    s = json.loads(capsys.readouterr().out)
    assert s["waypoints_total"] == 1
    assert main(["swim", "--frames", "3", "--out", str(tmp_path / "t")]) == 0
    assert "simulated" in capsys.readouterr().out  # the twin's clock, even with bus: null


BUS_MODULES = ("dynamixel_sdk", "dynamixel_easy_sdk", "serial")
PLAIN_DATA = ("firmware_bridge.sim", "firmware_bridge.sim.faults")  # fault options' kinds


@pytest.mark.parametrize("robot", ["humanoid", "tankbot"])
def test_a_twin_run_imports_nothing_of_the_bus(robot: str, tmp_path: Path) -> None:
    code = (
        "import sys\n"
        "from controller.cli.main import main\n"
        f"rc = main(['swim', '--robot', '{robot}', '--seconds', '0.1', '--json', '-q',\n"
        f"           '--out', {str(tmp_path / 'run')!r}])\n"
        "assert rc == 0, rc\n"
        "loaded = [m for m in sys.modules if m.split('.')[0] in %r\n"
        "          or (m.startswith('firmware_bridge.') and m not in %r)]\n"
        "print(sorted(loaded), file=sys.stderr)\n"
        "sys.exit(3 if loaded else 0)\n" % (BUS_MODULES, PLAIN_DATA)
    )
    env = {"PYTHONPATH": str(REPO), "PATH": "/usr/bin:/bin"}
    r = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True,
                       text=True, timeout=120, env=env)  # fmt: skip
    assert r.returncode == 0, r.stderr
