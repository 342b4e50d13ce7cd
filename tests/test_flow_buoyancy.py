"""Flow fields u(x, t) against their formulas, and buoyancy: floating, sinking, righting."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from controller.config.schema import Config, Flow
from controller.errors import InputError
from tests.helpers import WATER, box_config, twin_at_rest
from twin.flow import make_flow
from twin.plant import TwinHardware

G = 9.81
PTS = np.array([[0.0, 0.0, 0.0], [1.0, 2.0, 3.0], [-0.5, 0.1, -2.0]])


def test_shear_flow() -> None:
    f = make_flow(Flow(kind="shear", velocity=(0.1, 0, 0), shear_rate=0.5))
    u = f.velocity(PTS, 0.0)
    np.testing.assert_allclose(u[:, 0], 0.1 + 0.5 * PTS[:, 2])
    np.testing.assert_allclose(u[:, 1:], 0)


def test_rankine_vortex() -> None:
    gamma, core = 2.0, 0.5
    f = make_flow(Flow(kind="vortex", circulation=gamma, core_radius=core))
    pts = np.array([[2.0, 0.0, 7.0], [0.0, 0.25, -1.0]])
    u = f.velocity(pts, 0.0)
    np.testing.assert_allclose(u[0], [0, gamma / (2 * math.pi * 2.0), 0])  # outside: Γ/2πr
    np.testing.assert_allclose(u[1], [-gamma * 0.25 / (2 * math.pi * core**2), 0, 0])  # inside


def test_user_function_flow() -> None:
    f = make_flow(Flow(kind="function", function="tests.flows:swirl"))
    np.testing.assert_allclose(f.velocity(PTS, 1.0)[1], [-4.0, 2.0, 0.0])


def test_user_function_flow_from_a_file() -> None:
    """A config's flow function is a file (controller.config.fluid.trusted_flow)."""
    spec = f"{Path(__file__).with_name('flows.py')}:swirl"
    f = make_flow(Flow(kind="function", function=spec))
    np.testing.assert_allclose(f.velocity(PTS, 1.0)[1], [-4.0, 2.0, 0.0])
    with pytest.raises(InputError, match="cannot import"):
        make_flow(Flow(kind="function", function=f"{Path(__file__).parent}/x.py:f"), "c.yaml")


def test_bad_user_functions_are_input_errors() -> None:
    with pytest.raises(InputError, match="cannot import"):
        make_flow(Flow(kind="function", function="tests.nowhere:swirl"), "c.yaml")
    with pytest.raises(InputError, match="shape"):
        make_flow(Flow(kind="function", function="tests.flows:wrong_shape"), "c.yaml")


def test_drag_follows_a_moving_flow() -> None:
    """A plate at rest in the function flow feels Stokes drag from the local u(x, t)."""
    size = (0.3, 0.3, 0.01)
    fluid = {"model": "stokes", "viscosity": 0.1, "flow": {"kind": "function",
             "function": "tests.flows:swirl"}}  # fmt: skip
    tw = twin_at_rest(box_config(size, WATER, fluid))
    tw.step()
    # u = (-y, x, 0): in-plane only, so no broad face is pushed; forces cancel, torque spins it
    f = tw.fluid.drag[0] if tw.fluid else np.zeros(6)
    np.testing.assert_allclose(f[:3], 0, atol=1e-12)
    assert f[5] > 0  # pushed to turn with the swirl


def test_neutral_box_stays_put() -> None:
    tw = twin_at_rest(box_config((0.3, 0.2, 0.1), WATER, {"model": "stokes"}))
    for _ in range(1000):
        tw.step()
    np.testing.assert_allclose(tw.data.qpos[:3], 0, atol=1e-9)


@pytest.mark.parametrize("density", [500.0, 1500.0])
def test_box_floats_or_sinks_at_archimedes_rate(density: float) -> None:
    tw = twin_at_rest(box_config((0.3, 0.2, 0.1), density, {"model": "none"}))
    tw.step()
    expected = (WATER - density) / density * G  # m/s², before any drag
    assert tw.data.qacc[2] == pytest.approx(expected, rel=1e-9)


def test_light_end_rights_itself_up() -> None:
    """Two boxes held together, one light and one heavy, start side by side: buoyancy at each
    box's centre of volume turns the pair until the light box is on top."""
    cfg = Config.model_validate(
        {
            "robot": {
                "name": "dumbbell",
                "total_mass_kg": 0.02 * (400 + 1600),
                "bodies": [
                    {"name": "light", "size": [0.2, 0.2, 0.5], "mass_share": 0.2},
                    {"name": "heavy", "parent": "light", "anchor": [0.2, 0, 0],
                     "size": [0.2, 0.2, 0.5], "mass_share": 0.8,
                     "joint": {"name": "j", "hinges": [{"name": "j", "axis": [0, 1, 0],
                               "range_deg": [-0.01, 0.01], "kp": 0, "kd": 0,
                               "torque_limit": 1}]}},
                ],
            },
            "fluid": {"model": "stokes", "viscosity": 0.05},
            "sim": {"timestep": 0.002},
        }
    )  # fmt: skip
    tw = TwinHardware(cfg)
    tw.open()
    for _ in range(10000):
        tw.step()
    light = tw.data.body("light").xpos
    heavy = tw.data.body("heavy").xpos
    assert light[2] - heavy[2] > 0.19  # 0.2 m apart, now stacked light over heavy
