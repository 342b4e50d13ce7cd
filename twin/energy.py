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

from typing import TYPE_CHECKING

import mujoco
import numba
import numpy as np
from numpy.typing import NDArray

from controller.interfaces import F64

I64 = NDArray[np.int64]

if TYPE_CHECKING:
    from twin.plant import TwinHardware

TERMS = ("joints", "fluid", "added_mass", "passive", "limits", "correction")
JOINTS, FLUID, ADDED_MASS, PASSIVE, LIMITS = (TERMS.index(t) for t in TERMS[:5])
CORRECTION = TERMS.index("correction")


@numba.njit(cache=True, nogil=True)
def book_step(
    h: float,
    v0: F64,
    v1: F64,
    act_dof: I64,
    kv: F64,
    limit: F64,
    actuator_force: F64,
    qfrc_actuator: F64,
    damping: F64,
    qfrc_passive: F64,
    qfrc_smooth: F64,
    qfrc_bias: F64,
    qfrc_applied: F64,
    qfrc_constraint: F64,
    passive_is_fluid: bool,
    work: F64,
    effort_sum: F64,
    power_sum: F64,
) -> None:  # pragma: no cover - compiled
    """Add one step's work of every force to ``work`` (J), each joint's torque and power to
    the sums. ``kv`` is the implicitly treated d(torque)/d(rate) of each actuator (0 if
    none), taken only while the actuator is not at its torque ``limit``."""
    nv = v0.shape[0]
    for i in range(nv):
        vbar = 0.5 * (v0[i] + v1[i])
        dv = v1[i] - v0[i]
        other = qfrc_smooth[i] - qfrc_passive[i] + qfrc_bias[i] - qfrc_actuator[i]
        other -= qfrc_applied[i]
        passive = qfrc_passive[i] - damping[i] * dv
        if passive_is_fluid:  # MuJoCo's own fluid model sits in qfrc_passive
            other += qfrc_passive[i] + damping[i] * v0[i]
            passive = -damping[i] * v1[i]
        work[FLUID] += h * other * vbar
        work[PASSIVE] += h * passive * vbar
        work[LIMITS] += h * qfrc_constraint[i] * vbar
    for j in range(act_dof.shape[0]):
        i = act_dof[j]
        tau = qfrc_actuator[i]
        if abs(actuator_force[j]) < limit[j] * (1.0 - 1e-12):
            tau -= kv[j] * (v1[i] - v0[i])
        p = tau * 0.5 * (v0[i] + v1[i])
        work[JOINTS] += h * p
        effort_sum[j] += tau
        power_sum[j] += p


@numba.njit(cache=True, nogil=True)
def book_added(
    h: float, v0: F64, v1: F64, qfrc_applied: F64, reaction: F64, work: F64
) -> None:  # pragma: no cover - compiled
    """Add the added mass's work over one step (J): h (applied - reaction)·(v0 + v1)/2."""
    for i in range(v0.shape[0]):
        work[ADDED_MASS] += h * (qfrc_applied[i] - reaction[i]) * 0.5 * (v0[i] + v1[i])


class EnergyLedger:
    """Work per force over a run (J), and each joint's mean torque and power between reads."""

    def __init__(self, tw: TwinHardware) -> None:
        self.tw = tw
        m = tw.model
        self.h = float(m.opt.timestep)
        implicit = m.opt.integrator in (
            mujoco.mjtIntegrator.mjINT_IMPLICIT,
            mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
        )
        eulerdamp = not (m.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_EULERDAMP)
        self.damping = m.dof_damping.copy() if (implicit or eulerdamp) else np.zeros(m.nv)
        self.act_dof = np.ascontiguousarray(tw._dadr, dtype=np.int64)
        self.kv = np.zeros(len(tw.joints))
        if tw._pd and implicit:
            self.kv[:] = -m.actuator_biasprm[tw._act, 2]
        self.limit = np.ascontiguousarray(tw._limit, dtype=float)
        self.passive_is_fluid = tw.config.fluid.model == "mujoco"
        self.v0 = np.zeros(m.nv)
        self.work = np.zeros(len(TERMS))
        self.kinetic0 = self.potential0 = 0.0
        self.opened = False  # the books open when the twin is reset
        n = len(tw.joints)
        self.effort_sum = np.zeros(n)
        self.power_sum = np.zeros(n)
        self.steps = np.zeros(1, dtype=np.int64)  # steps booked since the last joint means

    def reset(self) -> None:
        """Open the books at the current state (kinematics fresh)."""
        d = self.tw.data
        mujoco.mj_energyPos(self.tw.model, d)
        mujoco.mj_energyVel(self.tw.model, d)
        self.kinetic0, self.potential0 = float(d.energy[1]), float(d.energy[0])
        self.opened = True
        self.work[:] = 0.0
        self.steps[0] = 0
        self.effort_sum[:] = 0.0
        self.power_sum[:] = 0.0

    def book_added_mass(self, qfrc_applied: F64, reaction: F64) -> None:
        """Book the added mass's work this step: its velocity part ``qfrc_applied`` and the
        reaction ``-reaction`` (= -M_a a) to the step's accelerations (generalized, N)."""
        book_added(self.h, self.v0, self.tw.data.qvel, qfrc_applied, reaction, self.work)

    def before_step2(self) -> None:
        """Call after ``mj_step1`` and the external forces: remember the start velocity."""
        self.v0[:] = self.tw.data.qvel

    def after_step2(self) -> None:
        """Call after ``mj_step2`` (before the momentum correction): book the step's work."""
        d = self.tw.data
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
        d, steps = self.tw.data, int(self.steps[0])
        if steps == 0:
            effort = d.actuator_force[self.tw._act].copy()
            return effort, effort * d.qvel[self.tw._dadr]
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
        tw, d = self.tw, self.tw.data
        mujoco.mj_forward(tw.model, d)  # kinematics and mass matrix of the current state
        mujoco.mj_energyPos(tw.model, d)
        mujoco.mj_energyVel(tw.model, d)
        out = {k: round(float(self.work[i]), 6) for i, k in enumerate(TERMS)}
        out["kinetic_change"] = round(float(d.energy[1]) - self.kinetic0, 6)
        out["potential_change"] = round(float(d.energy[0]) - self.potential0, 6)
        total = float(self.work.sum())
        out["residual"] = round(out["kinetic_change"] + out["potential_change"] - total, 6)
        return out
