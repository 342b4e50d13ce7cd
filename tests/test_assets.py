"""Every config and pose file: loads, builds, simulates 1 s without MuJoCo warnings; the
humanoid carries the paper's Table 1 masses."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import mujoco
import numpy as np
import pytest

from controller.config.schema import load_config
from controller.config.yamlio import load_yaml
from tests.helpers import ROOT, stroke
from twin.plant import TwinHardware

CONFIGS = sorted((ROOT / "config").glob("*.yaml"))
POSES = sorted(
    p for p in (ROOT / "poses").glob("*.yaml") if not p.name.endswith(".calibration.yaml")
)

TABLE_1 = {  # simulation mass %, paper Table 1
    "head": 8, "torso": 49, "pelvis": 19,
    "upper_arm_r": 1, "lower_arm_r": 0.6, "hand_r": 1.4,
    "upper_arm_l": 1, "lower_arm_l": 0.6, "hand_l": 1.4,
    "thigh_r": 5, "shin_r": 3, "foot_r": 1, "thigh_l": 5, "shin_l": 3, "foot_l": 1,
}  # fmt: skip
POUND = 0.45359237  # kg


def test_assets_exist() -> None:
    assert CONFIGS and POSES


def test_generated_model_has_table_1_masses() -> None:
    config = load_config(ROOT / "config" / "humanoid.yaml")
    m = mujoco.MjModel.from_xml_string(TwinHardware(config).xml)
    assert abs(float(m.body_mass.sum()) - 200 * POUND) < 0.1
    for body, pct in TABLE_1.items():
        assert m.body(body).mass[0] == pytest.approx(pct / 100 * 90.7, rel=1e-9)
    assert m.nbody - 1 == len(TABLE_1)


def test_shoulders_and_hips_are_ball_like() -> None:
    robot = load_config(ROOT / "config" / "humanoid.yaml").robot
    for body in robot.bodies:
        if body.joint and body.joint.name.startswith(("shoulder", "hip")):
            axes = np.array([h.axis for h in body.joint.hinges], dtype=float)
            assert len(axes) == 3
            np.testing.assert_allclose(axes @ axes.T, np.eye(3), atol=1e-12)


def _robot_of(poses_path: Path) -> str:
    robot = load_yaml(poses_path).get("robot")
    assert isinstance(robot, str), f"{poses_path} names no robot"
    return robot


PAIRS = [(c, p) for c in CONFIGS for p in POSES if load_config(c).robot.name == _robot_of(p)]


def test_every_pose_file_has_its_robot() -> None:
    robots = {load_config(c).robot.name for c in CONFIGS}
    assert all(_robot_of(p) in robots for p in POSES)
    assert {c for c, _ in PAIRS} == set(CONFIGS)


@pytest.mark.parametrize(("config_path", "poses_path"), PAIRS, ids=str)
@pytest.mark.parametrize("model", ["stokes", "quadratic", "mujoco", "none"])
def test_asset_simulates_one_second_cleanly(
    config_path: Path, poses_path: Path, model: str
) -> None:
    tw = stroke((f"fluid.model={model}",), 1.0, config_path, poses_path)
    assert not tw.data.warning.number.any()
    assert np.all(np.isfinite(tw.data.qpos))


UV = Path(sys.executable).with_name("uv")  # make puts the pinned uv into the environment
COPY_IGNORE = shutil.ignore_patterns(".git", ".venv*", "build", "dist", "runs", "*.egg-info",
                                     "__pycache__", ".*_cache")  # fmt: skip


@pytest.mark.skipif(not UV.is_file(), reason="needs uv beside the interpreter (make test has it)")
def test_shipped_robots_are_found_by_name_under_pip_install_target(tmp_path: Path) -> None:
    """A wheel installed with ``--target`` (no share/ under sys.prefix to look in): the
    shipped robots, strokes and calibration tables are its package data, found by name from
    another directory. Built offline from a copy of the tree (nothing written into it)."""
    src, target, elsewhere = tmp_path / "src", tmp_path / "target", tmp_path / "elsewhere"
    shutil.copytree(ROOT, src, ignore=COPY_IGNORE)
    elsewhere.mkdir()
    subprocess.run([str(UV), "pip", "install", "--quiet", "--offline", "--no-deps", "--python",
                    sys.executable, "--target", str(target), str(src)],
                   check=True, capture_output=True, timeout=300)  # fmt: skip
    code = (
        "import json; from controller.config import assets\n"
        "print(json.dumps({'robot': str(assets.find('config', 'tankbot', '--robot')),\n"
        "    'poses': str(assets.find('poses', 'tankbot_breaststroke', '--poses')),\n"
        "    'calibration': str(assets.find('poses', 'breaststroke.calibration', '--poses')),\n"
        "    'robots': assets.shipped('config'), 'strokes': assets.shipped('poses')}))\n"
    )
    env = {**os.environ, "PYTHONPATH": str(target)}
    done = subprocess.run([sys.executable, "-c", code], cwd=elsewhere, env=env, text=True,
                          capture_output=True, timeout=120)  # fmt: skip
    assert done.returncode == 0, done.stderr
    found = json.loads(done.stdout)
    package_data = target / "controller" / "config"
    assert found["robot"] == str(package_data / "robots" / "tankbot.yaml")
    assert found["poses"] == str(package_data / "poses" / "tankbot_breaststroke.yaml")
    assert found["calibration"] == str(package_data / "poses" / "breaststroke.calibration.yaml")
    assert found["robots"] == sorted(p.stem for p in CONFIGS)
    assert found["strokes"] == sorted(p.stem for p in POSES)
    assert (package_data / "robots" / "tankbot.yaml").read_bytes() == (
        ROOT / "config" / "tankbot.yaml"
    ).read_bytes()
    assert not (target / "share").exists()
