"""The arrays of one compiled tick: what :func:`twin.kernels.stepper.run_steps` takes, packed
from the plant's parts in the order it unpacks them (fluid kernel, momentum keeper, energy
books, mjData, added mass). The arrays are the parts' own, not copies: the compiled tick
updates the same state the Python steps do."""

from __future__ import annotations

from typing import Any

import mujoco
import numpy as np

from controller.config.robot import Body
from controller.interfaces import I64
from twin.added_mass import AddedMass
from twin.energy import EnergyLedger
from twin.fluid import FluidForces
from twin.kernels.fluid import Kinematics
from twin.momentum import MomentumKeeper
from twin.panels import robot_panels


def pack_tick(
    m: mujoco.MjModel,
    d: mujoco.MjData,
    fluid: FluidForces | None,
    first_body: Body,
    first_body_id: I64,
    mom: MomentumKeeper,
    led: EnergyLedger,
    added: AddedMass | None,
    use_flow: bool,
    mujoco_fluid: bool,
) -> tuple[Any, ...]:
    """The five tuples of arrays of one compiled tick. Without fluid forces (``fluid`` None)
    the fluid kernel gets a placeholder on the robot's first body (``first_body``, MuJoCo id
    ``first_body_id`` as a 1-array) that it never runs; ``use_flow``: the water moves
    (steady and uniform, primed at the panels); ``mujoco_fluid``: MuJoCo's own fluid model
    is on."""
    f = fluid
    if f is None:
        f = FluidForces(
            robot_panels((first_body,), 1),
            first_body_id,
            first_body_id,
            np.zeros((1, 3)),
            np.zeros(1),
            "none",
            np.zeros(1),
            0.0,
            0.0,
        )
    kin = Kinematics(d.xpos, d.xmat, d.xipos, d.cvel, d.subtree_com)
    fluid_t = (f.arrays, kin, use_flow, fluid is not None)
    mom_t = (
        mom.first, mom.last, mom.root, mom.qadr, mom.dadr, mom.mass, mom.weight, mom.target,
        mom.measured, mom.error, mom.wrench, mom.root_force, mom.com, mom.xpos_root,
        mom.xmat_root, mom.crb, mujoco_fluid,
    )  # fmt: skip
    books = (
        led.act_dof, led.kv, led.limit, led.damping, led.passive_is_fluid, led.v0, led.work,
        led.effort_sum, led.power_sum, led.steps,
    )  # fmt: skip
    data = (
        d.qpos, d.qvel, d.xpos, d.xmat, d.xipos, d.cvel, d.subtree_com, d.cinert, d.crb,
        d.xfrc_applied, d.actuator_force, d.qfrc_actuator, d.qfrc_passive, d.qfrc_smooth,
        d.qfrc_bias, d.qfrc_applied, d.qfrc_constraint, d.cdof, d.cdof_dot, d.M,
    )  # fmt: skip
    a = added
    if a is None:
        none_i, none_f = np.zeros((1, 1), dtype=np.int64), np.zeros((1, 6, 6))
        added_t: tuple[Any, ...] = (
            False, np.zeros(1, dtype=np.int64), none_f, none_i, np.zeros(1, dtype=np.int64),
            np.zeros((1, 1, 1), dtype=np.int64), none_f.copy(), np.zeros(m.nv),
            np.zeros(m.nv), np.zeros(m.nv),
        )  # fmt: skip
    else:
        added_t = (True, a.body_ids, a.A_body, a.chain, a.length, a.index, a.A_com, a.accel,
                   a.reaction, a.impulse)  # fmt: skip
    return (fluid_t, mom_t, books, data, added_t)
