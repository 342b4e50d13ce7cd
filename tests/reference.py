"""A converged reference of the twin, by an independent method: MuJoCo's RK4, with the drag
and buoyancy evaluated at every RK4 stage (MuJoCo's passive-force callback), 4x the drag
quadrature and no momentum keeper. The production twin (semi-implicit Euler plus the momentum
balance) must agree with it to 1% in forward distance."""

from __future__ import annotations

from pathlib import Path

import mujoco

from controller.config.schema import load_config
from controller.interfaces import JointCommand
from controller.stroke.pose_graph import PoseGraphRunner, load_pose_graph
from tests.helpers import ROOT
from twin.plant import TwinHardware

REFERENCE_STEP_S = 0.0004  # s; RK4 here is within 0.1% of itself at a quarter of the step
REFERENCE_PANELS = 4  # per face edge, each with 2 x 2 Gauss points: within 0.1% of 8 (0.4%
#                       at eta 20, where the forward distance nearly cancels)


def reference_com(
    overrides: tuple[str, ...],
    seconds: float,
    config_path: Path = ROOT / "config" / "humanoid.yaml",
    poses_path: Path = ROOT / "poses" / "breaststroke.yaml",
) -> tuple[float, float, float]:
    """Whole-body COM (m) after ``seconds`` of the stroke, RK4 at :data:`REFERENCE_STEP_S`
    with :data:`REFERENCE_PANELS`, the desired angles held per control tick as the twin
    holds them."""
    config = load_config(
        config_path,
        (*overrides, f"sim.timestep={REFERENCE_STEP_S}", f"fluid.panels={REFERENCE_PANELS}"),
    )
    graph = load_pose_graph(poses_path, config.robot)
    tw = TwinHardware(config)
    tw.model.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
    tw.open()
    tw.set_pose(graph.matrix[graph.initial])
    tw.arm()
    runner = PoseGraphRunner(graph)
    runner.start(0.0)

    def passive(m: mujoco.MjModel, d: mujoco.MjData) -> None:
        tw.apply_fluid(refresh_flow=not tw.flow.steady_uniform)

    mujoco.set_mjcb_passive(passive)
    try:
        while tw.data.time < seconds - 1e-9:
            st = tw.read()
            runner.advance(st.t)
            tw.write(JointCommand("position", runner.desired(st.t)))
            for _ in range(tw.substeps):
                mujoco.mj_step(tw.model, tw.data)
    finally:
        mujoco.set_mjcb_passive(None)
    mujoco.mj_forward(tw.model, tw.data)
    c = tw.data.subtree_com[tw.model.body("pelvis").id]
    return float(c[0]), float(c[1]), float(c[2])
