"""The paper's figures as sweeps: their shapes (not exact numbers) on few points."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from controller.cli.main import main
from controller.config.schema import load_config
from controller.experiments import figures
from tests.helpers import ROOT


def run_figure(
    name: str, points: int, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> dict[str, Any]:
    out = tmp_path / name
    code = main(["figure", name, "--points", str(points), "--out", str(out), "--json",
                 "--no-progress"])  # fmt: skip
    obj: dict[str, Any] = json.loads(capsys.readouterr().out)
    assert code == 0, obj
    for suffix in ("png", "csv", "json"):
        assert (out / f"{name}.{suffix}").stat().st_size > 100
    return obj


def test_fig7_rises_through_the_papers_range_then_falls_toward_zero(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    obj = run_figure("fig7", 7, tmp_path, capsys)  # 0.029 .. 20, log spaced
    eta = [p["value"] for p in obj["curves"][0]["points"]]
    d = figures.shape(obj)
    assert eta[0] == pytest.approx(0.029) and eta[-1] == pytest.approx(20.0)
    assert d[0] < d[1] < d[2]  # 0.029, 0.08, 0.24: low at first, rising
    peak = int(np.argmax(d))
    assert 0.2 <= eta[peak] <= 2.0  # flattening at the paper's upper end, beyond it a peak
    assert all(b < a for a, b in zip(d[peak:], d[peak + 1 :], strict=False))  # then falling
    assert d[-1] < 0.3 * d[peak]  # toward zero at 100x the paper's viscosity


def test_fig8_bigger_hands_swim_further(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    obj = run_figure("fig8", 3, tmp_path, capsys)  # 0, 50, 100 cm² more per hand
    for curve in (0, 1):
        d = figures.shape(obj, curve)
        assert d[-1] > 1.2 * d[0], (obj["curves"][curve]["label"], d)
    wide, long = obj["curves"][0]["points"], obj["curves"][1]["points"]
    assert wide[-1]["value"] == pytest.approx(0.05) and long[-1]["value"] == pytest.approx(
        0.01 / 0.11, rel=1e-4
    )  # the same added area: 0.2 m x 5 cm, 0.11 m x 9.1 cm


def test_speed_has_a_best_stroke_rate_and_grows_with_muscle_strength(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    rate = figures.shape(run_figure("rate", 3, tmp_path, capsys))  # 1.43, 0.87, 0.63 Hz
    assert rate[1] > max(rate[0], rate[2])
    gains = figures.shape(run_figure("gains", 3, tmp_path, capsys))  # x0.25, x0.71, x2
    assert gains[0] < gains[1] < gains[2]


def test_variation_keys_change_the_robot_and_reload_the_same(tmp_path: Path) -> None:
    base = load_config(ROOT / "config" / "humanoid.yaml")
    v = load_config(ROOT / "config" / "humanoid.yaml", ("variation.hand_width_delta_m=0.02",
                    "variation.hand_length_delta_m=-0.05", "variation.gain_scale=2"))  # fmt: skip
    hand = {b.name: b for b in v.robot.bodies}["hand_r"]
    assert hand.size[:2] == pytest.approx((0.15, 0.13))
    assert {b.name: b for b in base.robot.bodies}["hand_r"].size[:2] == (0.2, 0.11)
    assert v.robot.hinges[0].kp == 2 * base.robot.hinges[0].kp
    assert v.robot.hinges[0].kd == 2 * base.robot.hinges[0].kd
    # the run directory's config.yaml holds the varied robot and reloads to it
    from controller.config.schema import config_dict
    from controller.records.writer import write_yaml

    write_yaml(tmp_path / "c.yaml", config_dict(v))
    again = load_config(tmp_path / "c.yaml")
    assert again.robot == v.robot


def test_figure_bad_input(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exc:
        main(["figure", "fig9"])
    assert exc.value.code == 2
    capsys.readouterr()
    for argv in (["figure", "fig7", "--points", "1"], ["figure", "fig7", "--frames", "0"]):
        assert main([*argv, "--out", str(tmp_path / "x")]) == 2
        assert capsys.readouterr().err.count("\n") == 1
    assert not (tmp_path / "x").exists()
    bad = ["swim", "--set", "variation.hand_bodies=[fin]", "--out", str(tmp_path / "y")]
    assert main(bad) == 2
    assert "variation.hand_bodies[0]: no body named 'fin'" in capsys.readouterr().err
    assert not (tmp_path / "y").exists()
