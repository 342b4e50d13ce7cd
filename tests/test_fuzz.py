"""Bad input, as a hostile or careless lab user gives it: every case is one line
``dynswim: FILE-or-argument: KEY: problem`` on stderr, exit 2, no traceback, and nothing
written (no run directory, no partial file, nothing in the working directory), before
anything runs. Plus hypothesis-generated configs and pose files, which load or are refused
as bad input, never with another exception."""

from __future__ import annotations

import contextlib
import functools
import json
import math
import os
import signal
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from controller.cli.main import main
from controller.config.schema import Config, load_config
from controller.errors import InputError
from controller.records.lock import RunDirLock, lock_run_dir
from controller.stroke.pose_graph import load_pose_graph

ROOT = Path(__file__).resolve().parents[1]
HUMANOID = ROOT / "config" / "humanoid.yaml"
TANKBOT = ROOT / "config" / "tankbot.yaml"
STROKE = ROOT / "poses" / "breaststroke.yaml"
TANK_STROKE = ROOT / "poses" / "tankbot_breaststroke.yaml"
CALIBRATION = ROOT / "poses" / "breaststroke.calibration.yaml"
CASE_TIMEOUT_S = 20  # a case that runs longer has started something (or hangs)

Maker = Callable[[Path], None]  # writes one input file at the given path


@dataclass(frozen=True)
class Case:
    """One bad input: argv (``{in}`` = the inputs directory), the files to make there, and
    what the one line must name."""

    id: str
    argv: tuple[str, ...]
    source: str  # the file name (its last part) or ``--set`` / ``argument``
    key: str  # a substring of the line's KEY field
    files: dict[str, Maker] = field(default_factory=dict)
    says: str = ""  # a substring of the line's problem (where the key alone is not the case)


def _data(path: Path) -> dict[str, Any]:
    data: dict[str, Any] = yaml.safe_load(path.read_text(encoding="utf-8"))
    return data


def text(content: str | bytes) -> Maker:
    """A file with this content."""

    def make(path: Path) -> None:
        if isinstance(content, bytes):
            path.write_bytes(content)
        else:
            path.write_text(content, encoding="utf-8")

    return make


def edited(base: Path, edit: Callable[[dict[str, Any]], None]) -> Maker:
    """``base`` loaded, changed by ``edit`` and written back as YAML."""

    def make(path: Path) -> None:
        data = _data(base)
        edit(data)
        path.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")

    return make


def appended(base: Path, extra: str) -> Maker:
    """``base``'s text with ``extra`` added at the end (e.g. a second top-level key)."""
    return text(base.read_text(encoding="utf-8") + extra)


def fifo(path: Path) -> None:
    """A named pipe (opening it for reading would block forever)."""
    os.mkfifo(path)


def directory(path: Path) -> None:
    """A directory where a file is expected."""
    path.mkdir()


HELD_LOCKS: list[RunDirLock] = []  # live runs' locks the makers took (held to the session's end)


def live_run(path: Path) -> None:
    """A run directory a live run holds: its lock taken, a config written."""
    HELD_LOCKS.append(lock_run_dir(path))
    (path / "config.yaml").write_text("robot: {}\n", encoding="utf-8")


def alias_bomb(top: str) -> str:
    """The billion-laughs document: 9 levels of 9 aliases (~3.9e8 leaves) in ~1 KB."""
    lines = [f"{top}:", '  a0: &a0 ["lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol"]']
    for i in range(1, 10):
        refs = ", ".join([f"*a{i - 1}"] * 9)
        lines.append(f"  a{i}: &a{i} [{refs}]")
    return "\n".join(lines) + "\n"


def swim(*extra: str, robot: Path = HUMANOID, poses: Path = STROKE) -> tuple[str, ...]:
    """A swim on the twin writing to {in}/../run (3 frames, unless ``extra`` gives
    ``--seconds``)."""
    frames = () if "--seconds" in extra else ("--frames", "3")
    return ("swim", "--robot", str(robot), "--poses", str(poses), *frames, *extra)


def tank(*extra: str) -> tuple[str, ...]:
    """A swim of the tank robot on the mock bus."""
    return swim("--backend", "mock", *extra, robot=TANKBOT, poses=TANK_STROKE)


def sets(key: str, *values: str, tank_robot: bool = False) -> list[Case]:
    """One case per value of ``--set KEY=VALUE``; the line must blame ``--set`` and KEY."""
    out = []
    for v in values:
        argv = tank(f"--set={key}={v}") if tank_robot else swim(f"--set={key}={v}")
        prefix = "tank-set" if tank_robot else "set"
        out.append(Case(f"{prefix}-{key}={v}", argv, "--set", key.split(".")[-1]))
    return out


def robot_file(name: str, maker: Maker, key: str, **kw: Any) -> Case:
    """A bad robot file given as --robot."""
    argv = swim(robot=Path("{in}/robot.yaml"), **kw)
    return Case(name, argv, "robot.yaml", key, {"robot.yaml": maker})


def pose_file(name: str, maker: Maker, key: str) -> Case:
    """A bad pose file given as --poses."""
    return Case(name, swim(poses=Path("{in}/poses.yaml")), "poses.yaml", key, {"poses.yaml": maker})


def _body(i: int, **changes: Any) -> Callable[[dict[str, Any]], None]:
    def edit(d: dict[str, Any]) -> None:
        d["robot"]["bodies"][i].update(changes)

    return edit


def _hinge(i: int, **changes: Any) -> Callable[[dict[str, Any]], None]:
    def edit(d: dict[str, Any]) -> None:
        d["robot"]["bodies"][i]["joint"]["hinges"][0].update(changes)

    return edit


def _state(**changes: Any) -> Callable[[dict[str, Any]], None]:
    def edit(d: dict[str, Any]) -> None:
        d["states"]["glide"].update(changes)

    return edit


H1 = "robot.bodies.1.joint.hinges.0"  # waist_pitch
NONFINITE = (".nan", ".inf", "-.inf")

CASES: list[Case] = [
    # numbers in the config, through --set: NaN/inf everywhere, physical bounds
    *sets("robot.total_mass_kg", *NONFINITE, "1e308", "0", "-1"),
    *sets("robot.bodies.0.size", "[.inf, 0.3, 0.2]", "[.nan, 0.3, 0.2]", "[1e9, 0.3, 0.2]"),
    *sets("robot.bodies.1.anchor", "[.nan, 0, 0]", "[.inf, 0, 0]", "[1e12, 0, 0]"),
    *sets("robot.bodies.1.center", "[0, .inf, 0]", "[0, .nan, 0]"),
    *sets("robot.bodies.1.mass_share", ".nan"),
    *sets(f"{H1}.axis", "[.nan, -1, 0]", "[.inf, 0, 0]"),
    *sets(f"{H1}.kp", *NONFINITE, "1e300"),
    *sets(f"{H1}.kd", ".inf", ".nan"),
    *sets(f"{H1}.torque_limit", ".inf", ".nan", "1e300"),
    *sets(f"{H1}.armature", ".inf"),
    *sets(f"{H1}.damping", ".nan"),
    *sets(f"{H1}.range_deg", "[-.inf, .inf]", "[.nan, 10]", "[-1e9, 1e9]", "[-1e5, 1e5]"),
    *sets("fluid.viscosity", *NONFINITE, "1e300"),
    *sets("fluid.density", ".inf", ".nan", "1e300"),
    *sets("fluid.drag_coefficient", ".nan"),
    *sets("fluid.skin_friction", ".inf"),
    *sets("fluid.dynamic_viscosity", ".inf"),
    *sets("fluid.body_drag_coefficients", "{torso: .inf}"),
    *sets("fluid.flow.velocity", "[.nan, 0, 0]", "[.inf, 0, 0]", "[1e300, 0, 0]"),
    *sets("fluid.flow.shear_rate", ".nan"),
    *sets("fluid.flow.circulation", ".inf"),
    *sets("fluid.flow.core_radius", ".inf"),
    *sets("fluid.flow.center", "[.nan, 0, 0]"),
    *sets("fluid.flow.axis", "[0, 0, .inf]"),
    *sets("sim.timestep", "1e-9", ".nan", "0", "-0.001"),
    *sets("sim.max_speed", ".inf"),
    *sets("control.rate_hz", "0.001", ".nan", ".inf", "0", "!!float x"),
    *sets("steering.turn_time_s", ".nan"),
    *sets("steering.relax_s", ".inf"),
    *sets("variation.gain_scale", ".nan"),
    *sets("variation.hand_width_delta_m", ".nan"),
    # names: identifiers only (a ',' or newline would break telemetry.csv's header)
    *sets("robot.bodies.1.name", "'a,b'", '"a\\nb"', "''"),
    *sets(f"{H1}.name", "'x,y'", '"x\\ny"', "'1abc'", "'two words'"),
    *sets(f"{H1}.name", "root", "neck_pitch"),  # the free joint's name, a hinge's twice
    *sets("robot.bodies.1.joint.name", "neck"),  # the next joint's name, twice
    # flow functions: checked at load at the twin's own panels
    *[
        Case(
            f"flow-{fn}",
            swim("--set", f"fluid.flow={{kind: function, function: {fn}}}"),
            "humanoid.yaml",
            "fluid.flow.function",
        )
        for fn in (  # files, from config/ (humanoid.yaml's directory)
            "../tests/flows.py:raises",
            "../tests/flows.py:strings",
            "../tests/flows.py:two_points",
            "../tests/flows.py:nan_flow",
            "../tests/flows_broken_import.py:f",
            "../tests/flows.py:nowhere",
            "../tests/nowhere.py:f",
        )
    ],
    # a module: only with --trust-flow-module (a config alone imports nothing)
    *[
        Case(
            f"flow-module-{fn}",
            swim("--set", f"fluid.flow={{kind: function, function: '{fn}'}}"),
            "humanoid.yaml",
            "fluid.flow.function",
            says="is a module",
        )
        for fn in ("this:s", "tests.flows:raises", "tests.nowhere:f", "os:system")
    ],
    Case(
        "flow-trusted-broken",
        swim(
            "--set",
            "fluid.flow={kind: function, function: tests.flows_broken_import:f}",
            "--trust-flow-module",
            "tests.flows_broken_import",
        ),
        "humanoid.yaml",
        "fluid.flow.function",
        says="cannot import",
    ),
    Case(
        "flow-no-colon", swim("--set", "fluid.flow={kind: function, function: x}"), "--set", "flow"
    ),
    # the tank robot's servos and bus
    *sets(f"{H1}.servo.zero_offset_ticks", "999999999999", tank_robot=True),
    *sets("servo_models.XW540-T260.current_unit_ma", "1e-300", ".nan", tank_robot=True),
    *sets("servo_models.XW540-T260.stall_torque_nm", ".inf", tank_robot=True),
    *sets("servo_models.XW430-T200.no_load_speed_rpm", ".nan", tank_robot=True),
    *sets(f"{H1}.range_deg", "[-.inf, .inf]", tank_robot=True),
    *sets(f"{H1}.torque_limit", ".inf", tank_robot=True),
    *sets("bus.supply_voltage", ".nan", tank_robot=True),
    *sets("bus.lead_in_s", ".nan", tank_robot=True),
    # --set itself: unknown keys (with a suggestion), malformed items, YAML tags
    Case("set-unknown", swim("--set", "fluid.viscosty=0.1"), "--set", "viscosty"),
    Case("set-unknown-deep", swim("--set", f"{H1}.kpp=3"), "--set", "kpp"),
    Case("set-3000-deep", swim("--set", "fluid.flow=" + "[" * 3000 + "]" * 3000), "--set", "flow"),
    Case("set-unknown-top", swim("--set", "contrl.rate_hz=3"), "--set", "contrl"),
    Case("set-no-equals", swim("--set", "fluid.viscosity"), "--set", "fluid.viscosity"),
    Case("set-no-key", swim("--set", "=3"), "--set", "="),
    Case("set-newline-key", swim("--set", "fluid.visc\nosity=3"), "--set", "fluid.visc"),
    Case("set-newline-value", swim("--set", "fluid.model=sto\nkes"), "--set", "model"),
    Case("robot-newline-path", swim(robot=Path("{in}/robot\nx.yaml")), "x.yaml", "-"),
    Case("set-into-number", swim("--set", "fluid.viscosity.x=1"), "--set", "viscosity"),
    Case("set-bad-yaml", swim("--set", "fluid.viscosity=[1"), "--set", "viscosity"),
    Case(
        "set-python-tag",
        swim("--set", "fluid.viscosity=!!python/name:os.system"),
        "--set",
        "viscosity",
    ),
    Case("set-binary-tag", swim("--set", "fluid.viscosity=!!binary AAAA"), "--set", "viscosity"),
    Case("set-int-tag", swim("--set", "control.rate_hz=!!int x"), "--set", "rate_hz"),
    Case("set-bad-index", swim("--set", "robot.bodies.99.name=x"), "--set", "bodies"),
    # robot files
    robot_file("robot-binary", text(b"\x00\x01\x02\xff\xfe robot"), "-"),
    robot_file("robot-latin1", text("robot:\n  name: h\xe9\n".encode("latin-1")), "-"),
    robot_file("robot-utf16", text("robot: {}\n".encode("utf-16")), "-"),
    robot_file("robot-empty", text(""), "-"),
    robot_file("robot-list", text("- 1\n- 2\n"), "-"),
    robot_file("robot-bad-yaml", text("robot: [\n"), "-"),
    robot_file("robot-fifo", fifo, "-"),
    robot_file("robot-dir", directory, "-"),
    robot_file("robot-huge", text("# padding\n" * 300_000 + "robot: {}\n"), "-"),
    robot_file("robot-alias-bomb", appended(HUMANOID, alias_bomb("extra")), "-"),
    robot_file("robot-5000-deep", appended(HUMANOID, "extra: " + "[" * 5000 + "]" * 5000), "-"),
    robot_file(
        "robot-deep-maps", appended(HUMANOID, "extra:" + " {a:" * 3000 + " 1" + "}" * 3000), "-"
    ),
    robot_file("robot-dup-top", appended(HUMANOID, "fluid:\n  viscosity: 0.1\n"), "fluid"),
    robot_file(
        "robot-dup-nested",
        text(
            HUMANOID.read_text().replace(
                "total_mass_kg: 90.7", "total_mass_kg: 90.7\n  total_mass_kg: 80"
            )
        ),
        "total_mass_kg",
    ),
    robot_file(
        "robot-python-tag", appended(HUMANOID, "x: !!python/object/apply:os.getcwd []\n"), "-"
    ),
    robot_file("robot-dup-body", edited(HUMANOID, _body(2, name="torso")), "bodies"),
    robot_file("robot-comma-body", edited(HUMANOID, _body(2, name="he,ad")), "name"),
    robot_file("robot-newline-hinge", edited(HUMANOID, _hinge(1, name="wa\nist")), "name"),
    robot_file("robot-nan-size", edited(HUMANOID, _body(0, size=[math.nan, 1, 1])), "size"),
    robot_file(
        "robot-inf-mass",
        text(HUMANOID.read_text().replace("total_mass_kg: 90.7", "total_mass_kg: .inf")),
        "total_mass_kg",
    ),
    robot_file("robot-unknown-key", appended(HUMANOID, "fluidd: {}\n"), "fluidd"),
    robot_file("robot-missing", lambda p: None, "-"),
    # pose files
    pose_file("poses-binary", text(b"\xff\xd8\xff\xe0JFIF\x00\x01"), "-"),
    pose_file("poses-latin1", text("name: gl\xefde\n".encode("latin-1")), "-"),
    pose_file("poses-fifo", fifo, "-"),
    pose_file("poses-dir", directory, "-"),
    pose_file("poses-alias-bomb", appended(STROKE, alias_bomb("extra")), "-"),
    pose_file("poses-5000-deep", appended(STROKE, "extra: " + "[" * 5000 + "]" * 5000), "-"),
    pose_file(
        "poses-dup-state",
        text(
            STROKE.read_text().replace(
                "  outsweep:\n", "  glide:\n    duration: 1\n    next: glide\n  outsweep:\n", 1
            )
        ),
        "glide",
    ),
    pose_file("poses-dup-top", appended(STROKE, "initial: glide\n"), "initial"),
    pose_file("poses-tiny-duration", edited(STROKE, _state(duration=1e-12)), "duration"),
    pose_file("poses-nan-duration", edited(STROKE, _state(duration=math.nan)), "duration"),
    pose_file("poses-inf-duration", edited(STROKE, _state(duration=math.inf)), "duration"),
    pose_file("poses-inf-ramp", edited(STROKE, _state(ramp=math.inf)), "ramp"),
    pose_file("poses-nan-angle", edited(STROKE, _state(angles={"knee_l": math.nan})), "knee_l"),
    pose_file(
        "poses-inf-neutral",
        edited(STROKE, lambda d: d.update(neutral={"knee_l": math.inf})),
        "knee_l",
    ),
    pose_file("poses-comma-state", edited(STROKE, lambda d: d.update(initial="a,b")), "initial"),
    pose_file("poses-empty", text(""), "-"),
    # arguments
    Case("seconds-tiny", swim("--seconds", "1e-12"), "argument", "--seconds"),
    Case("seconds-nan", swim("--seconds", "nan"), "argument", "--seconds"),
    Case("seconds-inf", swim("--seconds", "inf"), "argument", "--seconds"),
    Case("seconds-negative", swim("--seconds", "-1"), "argument", "--seconds"),
    Case("frames-zero", swim("--frames", "0"), "argument", "--frames"),
    Case(
        "frames-and-seconds",
        swim("--frames", "3", "--seconds", "1"),
        "argument",
        "--frames",
        says="not both",
    ),
    Case(
        "teleop-frames-and-seconds",
        ("teleop", *swim("--keys", "1:quit", "--frames", "3", "--seconds", "1")[1:]),
        "argument",
        "--frames",
        says="not both",
    ),
    Case("fps-inf", swim("--fps", "inf"), "argument", "--fps"),
    Case("fps-huge", swim("--fps", "1e12"), "argument", "--fps"),
    Case("out-file", swim("--out", "{in}/afile"), "afile", "--out", {"afile": text("x")}),
    Case("out-under-file", swim("--out", "{in}/afile/run"), "run", "--out", {"afile": text("x")}),
    Case("out-not-empty", swim("--out", "{in}"), "in", "--out", {"x": text("x")}),
    Case("runs-a-file", swim(), "runs", "--out", {"../cwd/runs": text("x")}),
    *[
        Case(
            f"out-in-use-{name}",
            argv,
            "live",
            "--out",
            {"live": live_run},
            f"in use by a live run (pid {os.getpid()})",
        )
        for name, argv in (
            ("twin", swim("--out", "{in}/live")),
            ("mock", tank("--out", "{in}/live")),
        )
    ],
    Case("port-with-twin", swim("--port", "/dev/ttyUSB0"), "argument", "--port"),
    Case(
        "port-empty",
        swim("--backend", "dynamixel", "--port", "", robot=TANKBOT, poses=TANK_STROKE),
        "argument",
        "--port",
    ),
    Case("drop-on-twin", swim("--drop", "0.1"), "argument", "--drop"),
    Case("delay-on-twin", swim("--delay-ms", "5"), "argument", "--delay-ms"),
    Case("fault-on-twin", swim("--fault", "vanish:1"), "argument", "--fault"),
    Case("fault-no-servo", tank("--fault", "vanish:99"), "argument", "--fault"),
    Case("fault-bad-time", tank("--fault", "vanish:1@1.2.3"), "argument", "--fault"),
    Case("fault-bad-kind", tank("--fault", "melt:1"), "argument", "--fault"),
    Case("delay-inf", tank("--delay-ms", "inf"), "argument", "--delay-ms"),
    Case("drop-above-one", tank("--drop", "2"), "argument", "--drop"),
    Case("mock-humanoid", swim("--backend", "mock"), "humanoid.yaml", "bus"),
    # options that do not apply to the backend or verb, refused by name (issue 17 item 7)
    *[
        Case(f"{flag[2:]}-{value}-on-{backend}", argv, "argument", flag, says=says)
        for flag, value, backend, argv, says in (
            ("--seed", "3", "twin", swim("--seed", "3"), "mock only"),
            ("--seed", "0", "twin", swim("--seed", "0"), "mock only"),
            ("--faults-from", "start", "twin", swim("--faults-from", "start"), "mock only"),
            ("--faults-from", "arm", "twin", swim("--faults-from", "arm"), "mock only"),
            (
                "--seed",
                "3",
                "dynamixel",
                swim(
                    "--backend",
                    "dynamixel",
                    "--port",
                    "/dev/null",
                    "--seed",
                    "3",
                    robot=TANKBOT,
                    poses=TANK_STROKE,
                ),
                "mock only",
            ),
            ("--video-size", "64x64", "twin", swim("--video-size", "64x64"), "--video"),
            ("--camera", "top", "twin", swim("--camera", "top"), "--video"),
            ("--video-size", "64x64", "mock", tank("--video-size", "64x64"), "--video"),
        )
    ],
    # bounds of the CLI's own numbers (issue 17 item 7)
    *[
        Case(
            f"figure-workers{n}",
            ("figure", "fig7", "--workers", n),
            "argument",
            "--workers",
            says="between 1 and 256",
        )
        for n in ("0", "-1", "257", "100000")
    ],
    Case(
        "figure-workers-cluster",
        ("figure", "fig7", "--workers", "2", "--cluster", "tcp://127.0.0.1:1"),
        "argument",
        "--workers",
        says="--cluster",
    ),
    *[
        Case(
            f"sweep-{name}",
            ("sweep", *args, "--frames", "3"),
            "sweep" if key == "fluid.viscosity" else "argument",  # an axis's own error
            key,
            says=says,
        )
        for name, args, key, says in (
            (
                "points-1e9",
                ("fluid.viscosity", "0.1", "1", "--points", "1000000000"),
                "--points",
                "between 1 and 10000",
            ),
            (
                "points-0",
                ("fluid.viscosity", "0.1", "1", "--points", "0"),
                "--points",
                "between 1 and 10000",
            ),
            (
                "axis-n-1e9",
                ("--sweep", "fluid.viscosity=0.1:1:1000000000"),
                "fluid.viscosity",
                "between 1 and 10000",
            ),
            (
                "grid-40000",
                ("--sweep", "fluid.viscosity=0.1:1:200", "--sweep", "fluid.density=900:1000:200"),
                "--points",
                "40000 runs",
            ),
            (
                "workers-0",
                ("fluid.viscosity", "--values", "0.1", "--workers", "0"),
                "--workers",
                "between 1 and 256",
            ),
            (
                "workers-1e5",
                ("fluid.viscosity", "--values", "0.1", "--workers", "100000"),
                "--workers",
                "between 1 and 256",
            ),
        )
    ],
    *[
        Case(
            f"replay-speed-{v}",
            ("tracker", "replay", "{in}/run", "--port", "9", "--speed", v),
            "argument",
            "--speed",
            says="between 0.001 and 1000",
        )
        for v in ("1e-300", "1e-4", "1e300", "2000", "nan", "inf", "0", "-1")
    ],
    *[
        Case(
            f"teleop-{flag}-{v}",
            ("teleop", *swim("--keys", "1:quit", f"--{flag}", v)[1:]),
            "argument",
            f"--{flag}",
            says="(0, 100] m",
        )
        for flag in ("lead", "step")
        for v in ("1e300", "101", "inf", "nan", "0")
    ],
    Case(
        "replay-fifo",
        ("tracker", "replay", "{in}/t.csv", "--port", "9"),
        "t.csv",
        "-",
        {"t.csv": fifo},
        "not a regular file",
    ),
    Case(
        "replay-run-fifo",
        ("tracker", "replay", "{in}/run", "--port", "9"),
        "telemetry.csv",
        "-",
        {"run": directory, "run/telemetry.csv": fifo},
        "not a regular file",
    ),
    Case(
        "figure-out-file",
        ("figure", "fig7", "--out", "{in}/afile"),
        "afile",
        "--out",
        {"afile": text("x")},
        "is a file",
    ),
    Case(
        "figure-out-under-file",
        ("figure", "fig7", "--out", "{in}/afile/f"),
        "f",
        "--out",
        {"afile": text("x")},
        "is a file",
    ),
    Case(
        "sweep-out-file",
        ("sweep", "fluid.viscosity", "--values", "0.1", "--frames", "3", "--out", "{in}/afile"),
        "afile",
        "--out",
        {"afile": text("x")},
        "is a file",
    ),
    Case("target-1e300", swim("--target", "1e300,0,0"), "argument", "--target", says="100 m"),
    Case("target-101", swim("--target", "0,-101,0"), "argument", "--target", says="100 m"),
    Case(
        "waypoints-far",
        swim("--waypoints", "{in}/w.yaml"),
        "w.yaml",
        "waypoints",
        {"w.yaml": text("waypoints: [{x: 1.0e+300, y: 0, z: 0}]\n")},
        "100 m",
    ),
    Case("target-bad", swim("--target", "1,2"), "argument", "--target"),
    Case("turn-bad", swim("--turn", "spin+=1"), "argument", "--turn"),
    Case("turn-twice", swim("--turn", "yaw+=0", "--turn", "yaw+=1.5"), "argument", "--turn"),
    Case("calibration-alone", swim("--calibration", "x.yaml"), "argument", "--calibration"),
    Case("waypoints-missing", swim("--waypoints", "{in}/none.yaml"), "none.yaml", "-"),
    Case(
        "waypoints-binary",
        swim("--waypoints", "{in}/w.yaml"),
        "w.yaml",
        "-",
        {"w.yaml": text(b"\x00\xff\x00")},
    ),
    Case("waypoints-csv-fifo", swim("--waypoints", "{in}/w.csv"), "w.csv", "-", {"w.csv": fifo}),
    Case(
        "waypoints-csv-latin1",
        swim("--waypoints", "{in}/w.csv"),
        "w.csv",
        "-",
        {"w.csv": text("x,y,z\n1,2,3\n# caf\xe9\n".encode("latin-1"))},
    ),
    Case(
        "waypoints-nan",
        swim("--waypoints", "{in}/w.yaml"),
        "w.yaml",
        "waypoints",
        {"w.yaml": text("waypoints: [{x: .nan, y: 0, z: 0}]\n")},
    ),
    *[
        Case(
            f"calibration-{name}",
            swim("--target", "1,0,0", "--calibration", "{in}/cal.yaml"),
            "cal.yaml",
            key,
            {"cal.yaml": edited(CALIBRATION, change)},
        )
        for name, key, change in (
            ("nan-k", "ks", lambda d: d["ks"].__setitem__(0, math.nan)),
            (
                "inf-rate",
                "rates",
                lambda d: next(iter(d["rates"].values())).__setitem__(0, math.inf),
            ),
            ("inf-seconds", "seconds_per_point", lambda d: d.update(seconds_per_point=math.inf)),
        )
    ],
    Case(
        "mockbus-seconds-inf",
        ("mockbus", "--robot", str(TANKBOT), "--seconds", "inf"),
        "argument",
        "--seconds",
    ),
    Case(
        "mockbus-seconds-zero",
        ("mockbus", "--robot", str(TANKBOT), "--seconds", "0"),
        "argument",
        "--seconds",
    ),
    Case(
        "mockbus-vanish-99",
        ("mockbus", "--robot", str(TANKBOT), "--fault", "vanish:99"),
        "argument",
        "--fault",
    ),
    Case(
        "mockbus-bad-time",
        ("mockbus", "--robot", str(TANKBOT), "--fault", "vanish:1@1.2.3"),
        "argument",
        "--fault",
    ),
    Case("mockbus-humanoid", ("mockbus", "--robot", str(HUMANOID)), "humanoid.yaml", "bus"),
    Case(
        "bus-check-no-bus",
        ("bus", "check", "--robot", str(HUMANOID), "--port", "/dev/null"),
        "humanoid.yaml",
        "bus",
    ),
    Case(
        "export-exists",
        ("twin", "export", "--robot", str(HUMANOID), "--out", "{in}/m.xml"),
        "m.xml",
        "--out",
        {"m.xml": text("<keep/>")},
    ),
    Case(
        "export-under-file",
        ("twin", "export", "--robot", str(HUMANOID), "--out", "{in}/afile/m.xml"),
        "m.xml",
        "--out",
        {"afile": text("x")},
    ),
    Case(
        "export-bad-set",
        ("twin", "export", "--robot", str(HUMANOID), "--set", f"{H1}.name=root"),
        "--set",
        "name",
    ),
    Case(
        "record-out-nodir",
        (
            "poses",
            "record",
            "--robot",
            str(TANKBOT),
            "--port",
            "/dev/null",
            "--out",
            "{in}/nodir/x.yaml",
        ),
        "x.yaml",
        "--out",
    ),
    Case(
        "record-duration-nan",
        (
            "poses",
            "record",
            "--robot",
            str(TANKBOT),
            "--port",
            "/dev/null",
            "--out",
            "{in}/x.yaml",
            "--duration",
            "nan",
        ),
        "argument",
        "--duration",
    ),
]


class Timeout(Exception):
    """The case ran past CASE_TIMEOUT_S."""


@contextlib.contextmanager
def deadline(seconds: int) -> Iterator[None]:
    """Raise Timeout in the main thread after ``seconds`` (a hang is a failure, not a stall)."""

    def fire(signum: int, frame: object) -> None:
        raise Timeout(f"still running after {seconds} s")

    previous = signal.signal(signal.SIGALRM, fire)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)


def tree(root: Path) -> dict[str, tuple[int, int]]:
    """Every path under ``root`` with its size and mtime (ns)."""
    out = {}
    for p in sorted(root.rglob("*")):
        s = p.lstat()
        out[str(p.relative_to(root))] = (s.st_size, s.st_mtime_ns)
    return out


def run_case(case: Case, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> tuple[int, str]:
    """Make the case's files, run it in a fresh working directory; (exit code, stderr)."""
    inputs, cwd = tmp_path / "in", tmp_path / "cwd"
    inputs.mkdir()
    cwd.mkdir()
    for name, make in case.files.items():
        make(inputs / name)
    argv = [a.replace("{in}", str(inputs)) for a in case.argv]
    before = tree(tmp_path)
    old = Path.cwd()
    os.chdir(cwd)
    capsys.readouterr()
    try:
        with deadline(CASE_TIMEOUT_S):
            try:
                code = main(argv)
            except SystemExit as exc:  # argparse's own errors
                code = int(exc.code or 0)
    finally:
        os.chdir(old)
    err = capsys.readouterr().err
    assert tree(tmp_path) == before, f"something was written: {set(tree(tmp_path)) - set(before)}"
    return code, err


def test_the_table_is_big_enough() -> None:
    assert len(CASES) >= 100
    assert len({c.id for c in CASES}) == len(CASES), "case ids must be unique"


@pytest.mark.parametrize("case", CASES, ids=[c.id for c in CASES])
def test_bad_input_is_one_line_exit_2_nothing_written(
    case: Case, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code, err = run_case(case, tmp_path, capsys)
    lines = err.splitlines()
    assert code == 2, err
    assert len(lines) == 1, err
    line = lines[0]
    assert line.startswith("dynswim: "), line
    source, _, rest = line.removeprefix("dynswim: ").partition(": ")
    if case.source in ("--set", "argument"):
        assert source == case.source, line
    else:
        assert Path(source).name == case.source or source.endswith(case.source), line
    key, _, problem = rest.partition(": ")
    assert case.key in key, line
    assert case.says in problem, line
    assert "Traceback" not in err


def test_unknown_set_key_suggests_the_close_one(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    case = Case("x", swim("--set", "fluid.viscosty=0.1"), "--set", "viscosty")
    _, err = run_case(case, tmp_path, capsys)
    assert "did you mean 'viscosity'" in err


# --- hypothesis: generated configs and pose files load or are bad input, nothing else ---

FLOATS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0.0, -0.0, 1e-300, 1e300, -1.0, 1e-12]),
    st.integers(min_value=-(10**20), max_value=10**20),
)
SCALARS = st.one_of(FLOATS, st.text(max_size=8), st.booleans(), st.none())
VALUES = st.recursive(
    SCALARS,
    lambda inner: (
        st.lists(inner, max_size=3) | st.dictionaries(st.text(max_size=6), inner, max_size=3)
    ),
    max_leaves=6,
)


def _number_paths(node: Any, path: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    if isinstance(node, dict):
        return [p for k, v in node.items() for p in _number_paths(v, (*path, k))]
    if isinstance(node, list):
        return [p for i, v in enumerate(node) for p in _number_paths(v, (*path, i))]
    return [path] if isinstance(node, (int, float)) and not isinstance(node, bool) else []


def _set_path(node: Any, path: tuple[Any, ...], value: Any) -> None:
    for part in path[:-1]:
        node = node[part]
    node[path[-1]] = value


HUMANOID_DATA = _data(HUMANOID)
HUMANOID_NUMBERS = _number_paths(HUMANOID_DATA)
STROKE_DATA = _data(STROKE)
STROKE_NUMBERS = _number_paths(STROKE_DATA)


@functools.cache
def _humanoid() -> Config:
    return load_config(HUMANOID)


FUZZ = settings(
    max_examples=30,
    derandomize=True,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)


def _loads_or_refuses(load: Callable[[], object], source: str) -> None:
    try:
        load()
    except InputError as exc:
        assert exc.source == source
        assert "\n" not in str(exc)


@FUZZ
@given(st.lists(st.tuples(st.sampled_from(HUMANOID_NUMBERS), VALUES), min_size=1, max_size=4))
def test_generated_configs_load_or_are_bad_input(
    tmp_path: Path, changes: list[tuple[tuple[Any, ...], Any]]
) -> None:
    data = _data(HUMANOID)
    for path, value in changes:
        _set_path(data, path, value)
    f = tmp_path / "robot.yaml"
    f.write_text(yaml.safe_dump(data), encoding="utf-8")
    _loads_or_refuses(lambda: load_config(f), str(f))


@FUZZ
@given(
    st.lists(st.tuples(st.sampled_from(STROKE_NUMBERS), VALUES), min_size=1, max_size=4),
    st.dictionaries(
        st.sampled_from(["states", "turns", "neutral", "initial", "x"]), VALUES, max_size=2
    ),
)
def test_generated_pose_files_load_or_are_bad_input(
    tmp_path: Path, changes: list[tuple[tuple[Any, ...], Any]], top: dict[str, Any]
) -> None:
    robot = _humanoid().robot
    data = _data(STROKE)
    for path, value in changes:
        _set_path(data, path, value)
    data.update(top)
    f = tmp_path / "poses.yaml"
    f.write_text(yaml.safe_dump(data), encoding="utf-8")
    _loads_or_refuses(lambda: load_pose_graph(f, robot), str(f))


@FUZZ
@given(st.binary(max_size=200))
def test_generated_bytes_as_a_config_are_bad_input(tmp_path: Path, raw: bytes) -> None:
    f = tmp_path / "robot.yaml"
    f.write_bytes(raw)
    _loads_or_refuses(lambda: load_config(f), str(f))


def test_a_flow_function_failing_mid_run_ends_the_run_failed(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "run"
    flow = "fluid.flow={kind: function, function: ../tests/flows.py:fails_later}"
    code = main([*swim("--set", flow, "--frames", "6", "--out", str(out), "--json")])
    summary = json.loads(capsys.readouterr().out)
    assert code == 1
    assert summary["status"] == "failed"
    assert "tests/flows.py:fails_later" in summary["reason"]
    assert "the flow table ran out" in summary["reason"]
    assert summary["ticks"] > 0  # it ran, then stopped at the fault
    assert (out / "summary.json").exists()


def test_mujoco_warnings_write_no_log_file(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import mujoco

    from twin.mjlog import WARNINGS
    from twin.plant import TwinHardware

    monkeypatch.chdir(tmp_path)
    hw = TwinHardware(load_config(HUMANOID), str(HUMANOID))
    hw.data.qvel[:] = 1e30  # MuJoCo warns: "Nan, Inf or huge value in QVEL"
    mujoco.mj_step(hw.model, hw.data)
    assert any("QVEL" in w for w in WARNINGS)
    assert list(tmp_path.iterdir()) == []


def test_numba_caches_in_the_user_cache_dir() -> None:
    import twin
    from twin import kernels
    from twin.kernels import fluid

    kernel: Any = fluid.panel_positions_kernel  # a numba dispatcher
    kernel_cache = Path(kernel._cache._cache_path)
    assert kernels.cache_dir() in kernel_cache.parents
    assert ROOT not in kernel_cache.parents  # not beside the sources
    assert twin.user_cache_dir().name == "dynswim"


def test_twin_export_overwrites_only_with_force(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "m.xml"
    out.write_text("<keep/>")
    argv = ["twin", "export", "--robot", str(HUMANOID), "--out", str(out)]
    assert main(argv) == 2
    assert out.read_text() == "<keep/>"
    assert main([*argv, "--force"]) == 0
    assert out.read_text().startswith("<mujoco")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["m.xml"]  # no temporary left


def test_poses_record_with_stdin_closed_is_bad_input(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr("sys.stdin", None)
    out = tmp_path / "x.yaml"
    argv = ["poses", "record", "--robot", str(TANKBOT), "--port", "/dev/null", "--out", str(out)]
    assert main(argv) == 2
    assert capsys.readouterr().err.startswith("dynswim: argument: stdin: closed")
    assert list(tmp_path.iterdir()) == []


@settings(FUZZ, max_examples=20)
@given(st.lists(st.tuples(st.sampled_from(HUMANOID_NUMBERS), VALUES), min_size=1, max_size=3))
def test_generated_configs_through_the_cli_export_or_are_one_line(
    tmp_path_factory: pytest.TempPathFactory, changes: list[tuple[tuple[Any, ...], Any]]
) -> None:
    """``twin export`` of a generated config: exit 0 with the MJCF on stdout, or exit 2 with
    one line naming the file; nothing written beside the input either way."""
    import io
    from contextlib import redirect_stderr, redirect_stdout

    folder = tmp_path_factory.mktemp("gen")
    data = _data(HUMANOID)
    for path, value in changes:
        _set_path(data, path, value)
    f = folder / "robot.yaml"
    f.write_text(yaml.safe_dump(data), encoding="utf-8")
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        code = main(["twin", "export", "--robot", str(f)])
    assert [p.name for p in folder.iterdir()] == ["robot.yaml"]
    if code == 0:
        assert out.getvalue().startswith("<mujoco")
    else:
        assert code == 2
        lines = err.getvalue().splitlines()
        assert len(lines) == 1 and lines[0].startswith(f"dynswim: {f}: "), err.getvalue()
