"""The energy books' compiled kernels and the order of their terms (the books are described
in :mod:`twin.energy`).
"""

from __future__ import annotations

from controller.interfaces import F64, I64
from twin.kernels import kernel

TERMS = ("joints", "fluid", "added_mass", "passive", "limits", "correction")
JOINTS, FLUID, ADDED_MASS, PASSIVE, LIMITS = (TERMS.index(t) for t in TERMS[:5])
CORRECTION = TERMS.index("correction")


@kernel()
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


@kernel()
def book_added(
    h: float, v0: F64, v1: F64, qfrc_applied: F64, reaction: F64, work: F64
) -> None:  # pragma: no cover - compiled
    """Add the added mass's work over one step (J): h (applied - reaction)·(v0 + v1)/2."""
    for i in range(v0.shape[0]):
        work[ADDED_MASS] += h * (qfrc_applied[i] - reaction[i]) * 0.5 * (v0[i] + v1[i])
