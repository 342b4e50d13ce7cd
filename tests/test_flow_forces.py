"""The flow's own forces against closed-form physics: the water's acceleration Du/Dt of each
flow kind, a neutral body carried round a Rankine vortex, and a swim in a uniform current
that is the still-water swim carried along (both drag laws, added mass on)."""

from __future__ import annotations

import math
from typing import Any

import mujoco
import numpy as np
import pytest

from controller.config.schema import Config, Flow, load_config
from controller.interfaces import F64, JointCommand
from controller.stroke.pose_graph import PoseGraphRunner, load_pose_graph
from tests.helpers import ROOT, WATER, box_config, set_root_velocity
from twin.flow import make_flow, material_derivative, rankine_vortex
from twin.plant import TwinHardware

GAMMA, CORE = 2.0, 0.5  # m²/s, m: 0.32 m/s at 1 m, a revolution in 19.7 s
PTS = np.array([[1.0, 0.0, 0.3], [0.3, -0.2, 0.0], [-1.5, 2.0, 1.0], [0.0, 0.45, -2.0]])


def unsteady(x: F64, t: float) -> F64:
    """u = (sin(x - t), y z, cos t) m/s: unsteady, nonuniform, with a closed-form Du/Dt."""
    return np.stack([np.sin(x[:, 0] - t), x[:, 1] * x[:, 2], np.full(len(x), math.cos(t))], 1)


def unsteady_accel(x: F64, t: float) -> F64:
    """Du/Dt of :func:`unsteady`: du/dt + (u·grad)u by hand."""
    u = unsteady(x, t)
    c = np.cos(x[:, 0] - t)
    ax = -c + u[:, 0] * c
    ay = u[:, 1] * x[:, 2] + u[:, 2] * x[:, 1]
    az = np.full(len(x), -math.sin(t))
    return np.stack([ax, ay, az], 1)


def test_vortex_acceleration_is_centripetal() -> None:
    """No base flow: -u_θ²/r toward the axis, inside the core (solid rotation) and outside."""
    f = make_flow(Flow(kind="vortex", circulation=GAMMA, core_radius=CORE))
    assert f.acceleration is not None
    pts = np.array([[2.0, 0.0, 7.0], [0.0, 0.25, -1.0], [-0.6, 0.8, 0.0]])
    r = np.hypot(pts[:, 0], pts[:, 1])
    speed = np.where(r < CORE, GAMMA * r / (2 * math.pi * CORE**2), GAMMA / (2 * math.pi * r))
    expected = -(speed**2 / r)[:, None] * np.c_[pts[:, :2] / r[:, None], np.zeros(3)]
    np.testing.assert_allclose(f.acceleration(pts, 0.0), expected, rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize(
    "flow",
    [
        {"kind": "vortex", "circulation": GAMMA, "core_radius": CORE, "velocity": (0.2, -0.1, 0.3),
         "axis": (0.2, 0.1, 1.0), "center": (0.1, 0.0, 0.0)},
        {"kind": "shear", "velocity": (0.1, 0.2, 0.05), "shear_rate": 0.7,
         "shear_direction": (1.0, 0.0, 0.5), "gradient_axis": (0.0, 0.3, 1.0)},
    ],
    ids=["vortex-in-a-stream", "oblique-shear"],
)  # fmt: skip
def test_closed_forms_match_the_material_derivative(flow: dict[str, Any]) -> None:
    """The closed forms (base flow, tilted axis, a shear along its own gradient) against a
    central difference along the water's path at a tenth of the default step."""
    f = make_flow(Flow.model_validate(flow))
    assert f.acceleration is not None
    numeric = material_derivative(f.velocity, 1e-5)(PTS, 0.0)
    np.testing.assert_allclose(f.acceleration(PTS, 0.0), numeric, rtol=1e-7, atol=1e-9)


def test_material_derivative_converges_at_second_order() -> None:
    """The central difference's error falls 4x per halved step (second order) and is under
    1e-7 of Du/Dt at the default step (0.1 ms) on an unsteady, nonuniform field."""
    exact = unsteady_accel(PTS, 0.4)
    errors = [
        float(np.abs(material_derivative(unsteady, e)(PTS, 0.4) - exact).max())
        for e in (0.02, 0.01, 0.005)
    ]
    assert errors[0] / errors[1] == pytest.approx(4.0, rel=0.05)
    assert errors[1] / errors[2] == pytest.approx(4.0, rel=0.05)
    default = material_derivative(unsteady)(PTS, 0.4)
    assert np.abs(default - exact).max() <= 1e-7 * np.abs(exact).max()


def test_a_function_flow_gets_its_acceleration_numerically() -> None:
    """``kind: function`` (tests.flows:swirl, u = (-y, x, 0)(1 + t)): Du/Dt = (-y, x, 0)
    - (1 + t)² (x, y, 0), the spin-up plus the centripetal part."""
    f = make_flow(Flow(kind="function", function="tests.flows:swirl"))
    assert f.acceleration is not None
    t = 0.5
    x, y = PTS[:, 0], PTS[:, 1]
    expected = np.stack([-y - (1 + t) ** 2 * x, x - (1 + t) ** 2 * y, 0 * x], 1)
    np.testing.assert_allclose(f.acceleration(PTS, t), expected, rtol=1e-7, atol=1e-9)


def tagged_box(size: tuple[float, float, float], fluid: dict[str, Any], h: float) -> Config:
    """A neutral box with a 2 mm, 0.1 g tag on a limp hinge (a lone free body cannot carry
    added mass: tests/test_added_mass.py)."""
    mass = size[0] * size[1] * size[2] * WATER
    hinge = {"name": "tag", "axis": [0, 0, 1], "range_deg": [-90, 90], "kp": 0, "kd": 0,
             "torque_limit": 1}  # fmt: skip
    bodies = [
        {"name": "box", "size": list(size), "mass_share": 1 - 1e-4},
        {"name": "tag", "parent": "box", "size": [0.002] * 3, "mass_share": 1e-4,
         "joint": {"name": "tag", "hinges": [hinge]}},
    ]  # fmt: skip
    return Config.model_validate(
        {
            "robot": {"name": "box", "total_mass_kg": mass, "bodies": bodies},
            "fluid": fluid,
            "sim": {"timestep": h},
            "control": {"rate_hz": 1 / h},
        }
    )


VORTEX = {"kind": "vortex", "circulation": GAMMA, "core_radius": CORE}
BOX = (0.1, 0.05, 0.025)  # m; the finite size's error goes as (size / r)², 2.2% at 0.2 m
ORBITS = {
    "stokes": box_config(BOX, WATER, {"model": "stokes", "flow": VORTEX}, timestep=0.002),
    "water": box_config(BOX, WATER, {"model": "quadratic", "flow": VORTEX}, timestep=0.002),
    "water-added-mass": tagged_box(BOX, {"model": "quadratic", "flow": VORTEX}, 0.002),
}


@pytest.mark.parametrize("config", ORBITS.values(), ids=ORBITS.keys())
def test_a_neutral_body_goes_round_a_vortex_with_the_water(config: Config) -> None:
    """Started at r = 1 m with the water's velocity, a neutrally buoyant box stays within 2%
    of its radius over one revolution (19.7 s): measured 0.19% (Stokes), 0.38% (water),
    0.27% (water, added mass). Without the pressure gradient it strayed 32%, 107% and 108%
    off; with the added mass's n·Du/Dt part left out, 67%."""
    tw = TwinHardware(config)
    tw.open()
    r0 = 1.0
    tw.data.qpos[:3] = [r0, 0.0, 0.0]
    speed = float(rankine_vortex((0, 0, 0), np.array([0.0, 0, 1]), GAMMA, CORE,
                                 np.zeros(3))(np.array([[r0, 0, 0]]), 0.0)[0, 1])  # fmt: skip
    set_root_velocity(tw, (0.0, speed, 0.0))
    tw._settle()
    revolution = 2 * math.pi * r0 / speed
    worst = 0.0
    while tw.data.time < revolution:
        tw.step()
        worst = max(worst, abs(math.hypot(*tw.data.qpos[:2]) - r0))
    angle = math.atan2(tw.data.qpos[1], tw.data.qpos[0])
    print(f"worst {worst / r0:.2%}, angle {math.degrees(angle):.2f} deg")
    assert worst <= 0.02 * r0
    assert abs(angle) <= math.radians(10)  # and it kept pace with the water round the ring
    b = tw.ledger.budget()  # the flow's work is the fluid's: the books still close
    assert b is not None and abs(b["residual"]) <= 1e-3 * abs(b["fluid"]) + 1e-9


def swim_from(overrides: tuple[str, ...], seconds: float, drift: tuple[float, ...]) -> TwinHardware:
    """The breaststroke on the humanoid for ``seconds`` started moving at ``drift`` (m/s,
    every body, as the water it floats in); kinematics of the end state fresh."""
    config = load_config(ROOT / "config" / "humanoid.yaml", overrides)
    graph = load_pose_graph(ROOT / "poses" / "breaststroke.yaml", config.robot)
    tw = TwinHardware(config)
    tw.open()
    tw.set_pose(graph.matrix[graph.initial])
    set_root_velocity(tw, drift)
    tw._settle()
    tw.arm()
    runner = PoseGraphRunner(graph)
    runner.start(0.0)
    while tw.data.time < seconds - 1e-9:
        st = tw.read()
        runner.advance(st.t)
        tw.write(JointCommand("position", runner.desired(st.t)))
        tw.wait()
    mujoco.mj_forward(tw.model, tw.data)  # the COM of the end state, not of the last step's start
    return tw


CURRENT = (0.5, 0.0, 0.0)  # m/s
LAWS = {
    "stokes": ("fluid.model=stokes",),
    "water-added-mass": ("fluid.model=quadratic", "fluid.added_mass=true"),
}


@pytest.mark.parametrize("overrides", LAWS.values(), ids=LAWS.keys())
def test_a_swim_in_a_uniform_current_is_the_still_swim_carried_along(
    overrides: tuple[str, ...],
) -> None:
    """3 s of breaststroke in a 0.5 m/s current, started moving with it, ends where the
    still-water swim ends plus u t, within 0.1% of the distance swum (the added mass on the
    velocity relative to the water; on the absolute one, water was 7.1 cm = 3.0% off).
    Measured: 4e-15 m (Stokes) and 1e-14 m (water) off: the same swim to rounding."""
    seconds = 3.0
    still = swim_from(overrides, seconds, (0.0, 0.0, 0.0)).pose().com
    flow = f"fluid.flow={{kind: uniform, velocity: [{', '.join(map(str, CURRENT))}]}}"
    tw = swim_from((*overrides, flow), seconds, CURRENT)
    carried = tw.pose().com
    shift = np.asarray(CURRENT) * seconds
    off = float(np.linalg.norm(carried - shift - still))
    print(f"off by {off * 1000:.2e} mm of {np.linalg.norm(still) * 1000:.0f} mm swum")
    assert off <= 1e-3 * float(np.linalg.norm(still))
    b = tw.ledger.budget()  # the current's work on the swimmer is booked as the fluid's
    assert b is not None and abs(b["residual"]) <= 0.01 * b["joints"]


def test_compiled_tick_in_a_current_equals_python_steps(monkeypatch: pytest.MonkeyPatch) -> None:
    """In a uniform current (a steady flow: the compiled tick), the flow's part of the added
    mass runs in the compiled tick exactly as in the Python steps: bit-identical."""
    flow = f"fluid.flow={{kind: uniform, velocity: [{', '.join(map(str, CURRENT))}]}}"
    overrides = ("fluid.model=quadratic", "fluid.added_mass=true", flow)
    fast = swim_from(overrides, 0.5, CURRENT)
    assert fast._packed is not None
    monkeypatch.setattr(TwinHardware, "_pack", lambda self: None)
    slow = swim_from(overrides, 0.5, CURRENT)
    assert slow._packed is None
    np.testing.assert_array_equal(fast.data.qpos, slow.data.qpos)
