"""The twin at its default settings against physics: a converged reference by another method,
convergence in the timestep, no PD chatter, energy books that close, the compiled tick equal
to the Python one, and stiff drag refused rather than silently wrong."""

from __future__ import annotations

import functools

import numpy as np
import pytest

import twin.plant as twin_hardware
from controller.config.schema import load_config
from controller.errors import HardwareFault
from controller.interfaces import JointCommand
from controller.stroke.pose_graph import PoseGraphRunner, load_pose_graph
from tests.helpers import ROOT, stroke
from tests.reference import reference_com
from twin.plant import TwinHardware

RUN_S = 200 / 30  # the paper's 200 frames
CASES = {
    "stokes-0.029": ("fluid.viscosity=0.029",),  # the low end of the paper's Fig. 7
    "stokes-0.2": (),  # the paper's default
    "stokes-20": ("fluid.viscosity=20",),  # 100x the paper's default
    "water": ("fluid.model=quadratic", "fluid.added_mass=false"),  # RK4's stages rebuild M
}


@functools.cache
def _reference_x(overrides: tuple[str, ...]) -> float:
    return reference_com(overrides, RUN_S)[0]


@functools.cache
def _default_run(overrides: tuple[str, ...]) -> TwinHardware:
    """The stroke over the paper's 200 frames, swum once per case for every test that reads
    its end (forward distance, convergence, energy books): read it, never step it."""
    return stroke(overrides, RUN_S)


@pytest.mark.parametrize("overrides", CASES.values(), ids=CASES.keys())
def test_forward_distance_within_1_percent_of_converged_reference(
    overrides: tuple[str, ...],
) -> None:
    """Default step, integrator and panels vs RK4 with finer drag quadrature (drag at every
    stage, no momentum keeper; see tests/reference.py). Measured at 0.5 ms and 2 panels:
    -0.34% at eta 0.029, -0.76% at 0.2, -0.02% at 20, -0.28% in water. Where thrust and drag
    nearly cancel (the earlier stroke made 0.05 m at eta 20) the bound is 1% of the
    paper-default run's distance, the scale of the figure it belongs to."""
    ref_x = _reference_x(overrides)
    scale = max(abs(ref_x), _reference_x(()))
    x = float(_default_run(overrides).pose().com[0])
    assert abs(x - ref_x) <= 0.01 * scale


@pytest.mark.parametrize("overrides", [(), ("fluid.model=quadratic",)], ids=["stokes", "water"])
def test_converged_in_timestep(overrides: tuple[str, ...]) -> None:
    """Halving the default step moves the forward distance by less than 2% (measured 0.13%
    in Stokes, 0.38% in water)."""
    h = load_config(ROOT / "config" / "humanoid.yaml").sim.timestep
    x1 = float(_default_run(overrides).pose().com[0])
    x2 = float(stroke((*overrides, f"sim.timestep={h / 2}"), RUN_S).pose().com[0])
    assert abs(x1 - x2) <= 0.02 * abs(x2)


@pytest.mark.parametrize("overrides", [(), ("fluid.model=quadratic",)], ids=["stokes", "water"])
def test_converged_in_panels(overrides: tuple[str, ...]) -> None:
    """The default 2 panels per face edge against 8: within 2% (measured 0.34% in Stokes,
    0.19% in water; with midpoint panels and centre-point shielding it swung 0.58-0.73 m)."""
    x2 = float(_default_run(overrides).pose().com[0])
    x8 = float(stroke((*overrides, "fluid.panels=8"), RUN_S).pose().com[0])
    assert abs(x2 - x8) <= 0.02 * abs(x8)


def _rates_per_tick(overrides: tuple[str, ...]) -> np.ndarray:
    """Joint rates (rad/s) read at every control tick of the default run (ticks x joints)."""
    config = load_config(ROOT / "config" / "humanoid.yaml", overrides)
    graph = load_pose_graph(ROOT / "poses" / "breaststroke.yaml", config.robot)
    tw = TwinHardware(config)
    tw.open()
    tw.set_pose(graph.matrix[graph.initial])
    tw.arm()
    runner = PoseGraphRunner(graph)
    runner.start(0.0)
    rates = []
    while tw.data.time < RUN_S - 1e-9:
        st = tw.read()
        rates.append(st.dq)
        runner.advance(st.t)
        tw.write(JointCommand("position", runner.desired(st.t)))
        tw.wait()
    return np.array(rates)


@pytest.mark.parametrize("overrides", [(), ("fluid.model=quadratic",)], ids=["stokes", "water"])
def test_no_joint_chatters(overrides: tuple[str, ...]) -> None:
    """With the PD in the physics step, no joint rate alternates sign tick to tick: the lag-1
    autocorrelation of every joint's rate is strongly positive (it was -0.74 to -0.89 on the
    waist, hips and knees with the torque held for the tick)."""
    dq = _rates_per_tick(overrides)
    dq = dq - dq.mean(axis=0)
    lag1 = (dq[1:] * dq[:-1]).sum(axis=0) / (dq * dq).sum(axis=0)
    names = load_config(ROOT / "config" / "humanoid.yaml").robot.hinge_names
    assert lag1.min() > 0.8, dict(zip(names, lag1.round(2), strict=True))


@pytest.mark.parametrize(
    "overrides",
    [(), ("fluid.model=quadratic",), ("sim.integrator=implicitfast",)],
    ids=["stokes", "water", "stokes-implicitfast"],
)
def test_energy_budget_closes(overrides: tuple[str, ...]) -> None:
    """Kinetic + potential change = work of joints + fluid + joint limits (+ the momentum
    keeper's tiny share) over the default run. The issue asks for 5%; measured 0.52% (Stokes)
    and 0.065% (water), so this holds it to 1%: under implicitfast, booking the PD's kd at the
    start-of-step rate instead of the implicit end-of-step one left 2.5%."""
    b = _default_run(overrides).ledger.budget()
    assert b is not None
    assert b["joints"] > 100.0  # J: the stroke does real work
    assert b["fluid"] < 0.0  # the fluid takes energy out
    assert abs(b["correction"]) <= 0.001 * b["joints"]
    assert abs(b["residual"]) <= 0.01 * b["joints"]


@pytest.mark.parametrize(
    "overrides",
    [(), ("fluid.model=quadratic",), ("fluid.model=mujoco",), ("fluid.model=none",)],
    ids=["stokes", "water", "mujoco", "vacuum"],
)
def test_compiled_tick_equals_python_steps(
    overrides: tuple[str, ...], monkeypatch: pytest.MonkeyPatch
) -> None:
    """The compiled tick runs exactly the sequence of ``TwinHardware.step``: bit-identical."""
    fast = stroke(overrides, 0.5)
    assert fast._packed is not None
    monkeypatch.setattr(twin_hardware.TwinHardware, "_pack", lambda self: None)
    slow = stroke(overrides, 0.5)
    assert slow._packed is None
    np.testing.assert_array_equal(fast.data.qpos, slow.data.qpos)
    np.testing.assert_array_equal(fast.data.qvel, slow.data.qvel)
    np.testing.assert_array_equal(fast.ledger.work, slow.ledger.work)


def test_stiff_stokes_drag_is_refused_before_the_run() -> None:
    """At viscosity 50 the explicit drag would go silently wrong at the default step (it
    reported -0.205 m against -0.043 m converged): the twin refuses and says what to set."""
    tw = TwinHardware(load_config(ROOT / "config" / "humanoid.yaml", ("fluid.viscosity=50",)))
    with pytest.raises(HardwareFault, match=r"sim.timestep <= "):
        tw.open()
    ok = TwinHardware(
        load_config(
            ROOT / "config" / "humanoid.yaml", ("fluid.viscosity=50", "sim.timestep=0.0001")
        )
    )
    ok.open()
