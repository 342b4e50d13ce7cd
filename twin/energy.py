"""The twin's energy books: the work every force does in every physics step.

Over a step from velocity v0 to v1 a generalized force f does work h f·(v0 + v1)/2 - with a
fixed mass matrix that is exactly how much kinetic energy it adds under (semi-)implicit
Euler. Forces the integrator treats implicitly (the PD's kd and joint damping under
``implicitfast``) act at the end-of-step velocity, so their effective value is
f + (df/dv)(v1 - v0). The books close when

    kinetic change + potential change = joints + fluid + passive + limits + correction

where ``fluid`` is drag and buoyancy (and MuJoCo's own fluid model), ``added_mass`` the
work of the water a face drags along (its kinetic energy; ~0 over whole strokes), ``passive``
joint damping, ``limits`` the joint-limit constraints, and ``correction`` the energy of the
momentum keeper's root twist; the residual is the integrator's own energy error.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from controller.interfaces import F64, I64
from twin.kernels.energy import TERMS, book_added, book_step


@dataclass(frozen=True)
class Actuation:
    """The twin's motors as the books see them, one entry per joint in the robot's order:
    each joint's dof address and actuator id, its torque limit (N·m), and whether its PD
    runs inside the physics as a MuJoCo actuator (then the integrator treats kd implicitly).
    Built by the plant, so the books need none of its internals."""

    dof: I64
    actuator: I64
    torque_limit: F64
    pd_in_physics: bool


class EnergyLedger:
    """Work per force over a run (J), and each joint's mean torque and power between reads.

    ``model`` and ``data`` are the twin's MuJoCo model and state (the books read the state
    after every step); ``passive_is_fluid``: MuJoCo's own fluid model is on, so its forces
    sit in ``qfrc_passive`` and count as fluid work."""

    def __init__(
        self, model: mujoco.MjModel, data: mujoco.MjData, joints: Actuation, passive_is_fluid: bool
    ) -> None:
        self.model, self.data, self.joints = model, data, joints
        m = model
        self.h = float(m.opt.timestep)
        implicit = m.opt.integrator in (
            mujoco.mjtIntegrator.mjINT_IMPLICIT,
            mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
        )
        eulerdamp = not (m.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_EULERDAMP)
        self.damping = m.dof_damping.copy() if (implicit or eulerdamp) else np.zeros(m.nv)
        n = len(joints.dof)
        self.act_dof = np.ascontiguousarray(joints.dof, dtype=np.int64)
        self.kv = np.zeros(n)
        if joints.pd_in_physics and implicit:
            self.kv[:] = -m.actuator_biasprm[joints.actuator, 2]
        self.limit = np.ascontiguousarray(joints.torque_limit, dtype=float)
        self.passive_is_fluid = passive_is_fluid
        self.v0 = np.zeros(m.nv)
        self.work = np.zeros(len(TERMS))
        self.kinetic0 = self.potential0 = 0.0
        self.opened = False  # the books open when the twin is reset
        self.effort_sum = np.zeros(n)
        self.power_sum = np.zeros(n)
        self.steps = np.zeros(1, dtype=np.int64)  # steps booked since the last joint means

    def reset(self) -> None:
        """Open the books at the current state (kinematics fresh)."""
        d = self.data
        mujoco.mj_energyPos(self.model, d)
        mujoco.mj_energyVel(self.model, d)
        self.kinetic0, self.potential0 = float(d.energy[1]), float(d.energy[0])
        self.opened = True
        self.work[:] = 0.0
        self.steps[0] = 0
        self.effort_sum[:] = 0.0
        self.power_sum[:] = 0.0

    def book_added_mass(self, qfrc_applied: F64, reaction: F64) -> None:
        """Book the added mass's work this step: its velocity part ``qfrc_applied`` and the
        reaction ``-reaction`` (= -M_a a) to the step's accelerations (generalized, N)."""
        book_added(self.h, self.v0, self.data.qvel, qfrc_applied, reaction, self.work)

    def before_step2(self) -> None:
        """Call after ``mj_step1`` and the external forces: remember the start velocity."""
        self.v0[:] = self.data.qvel

    def after_step2(self) -> None:
        """Call after ``mj_step2`` (before the momentum correction): book the step's work."""
        d = self.data
        book_step(
            self.h,
            self.v0,
            d.qvel,
            self.act_dof,
            self.kv,
            self.limit,
            d.actuator_force,
            d.qfrc_actuator,
            self.damping,
            d.qfrc_passive,
            d.qfrc_smooth,
            d.qfrc_bias,
            d.qfrc_applied,
            d.qfrc_constraint,
            self.passive_is_fluid,
            self.work,
            self.effort_sum,
            self.power_sum,
        )
        self.steps[0] += 1

    def take_joint_means(self) -> tuple[F64, F64]:
        """Mean torque (N·m) and mechanical power (W) of each joint since the last call."""
        d, steps = self.data, int(self.steps[0])
        if steps == 0:
            effort = d.actuator_force[self.joints.actuator].copy()
            return effort, effort * d.qvel[self.joints.dof]
        out = self.effort_sum / steps, self.power_sum / steps
        self.effort_sum[:] = 0.0
        self.power_sum[:] = 0.0
        self.steps[0] = 0
        return out

    def budget(self) -> dict[str, float] | None:
        """The run's energy books so far (J): each term, the changes, and the residual;
        ``None`` if the twin never opened (a failed start-up)."""
        if not self.opened:
            return None
        m, d = self.model, self.data
        mujoco.mj_forward(m, d)  # kinematics and mass matrix of the current state
        mujoco.mj_energyPos(m, d)
        mujoco.mj_energyVel(m, d)
        out = {k: round(float(self.work[i]), 6) for i, k in enumerate(TERMS)}
        out["kinetic_change"] = round(float(d.energy[1]) - self.kinetic0, 6)
        out["potential_change"] = round(float(d.energy[0]) - self.potential0, 6)
        total = float(self.work.sum())
        out["residual"] = round(out["kinetic_change"] + out["potential_change"] - total, 6)
        return out
