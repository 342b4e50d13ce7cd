"""The added mass's compiled kernels (the model is described in :mod:`twin.added_mass`)."""

from __future__ import annotations

import numpy as np

from controller.interfaces import F64, I64
from twin.kernels import kernel


@kernel()
def _congruence(T: F64, A: F64, tmp: F64, out: F64) -> None:  # pragma: no cover - compiled
    """out = T A Tᵀ for 6x6 matrices (numba's matrix product needs SciPy's BLAS)."""
    for i in range(6):
        for j in range(6):
            acc = 0.0
            for k in range(6):
                acc += T[i, k] * A[k, j]
            tmp[i, j] = acc
    for i in range(6):
        for j in range(6):
            acc = 0.0
            for k in range(6):
                acc += tmp[i, k] * T[j, k]
            out[i, j] = acc


@kernel()
def add_to_step(  # pragma: no cover - compiled
    body_ids: I64,
    A_body: F64,
    chain: I64,
    length: I64,
    index: I64,
    com: F64,
    xpos: F64,
    xmat: F64,
    cdof: F64,
    cdof_dot: F64,
    qvel: F64,
    M: F64,
    qfrc_applied: F64,
    A_com: F64,
) -> None:
    """After ``mj_step1``: add each body's J_bᵀ A J_b to ``M`` (refactor it next), and set
    ``qfrc_applied`` to the velocity part of the added-mass forces. ``A_com`` keeps each
    body's added mass in com-based coordinates (about ``com``, world axes) for later."""
    qfrc_applied[:] = 0.0
    T = np.zeros((6, 6))
    tmp = np.zeros((6, 6))
    y = np.zeros((chain.shape[1], 6))
    s = np.zeros(6)
    for b in range(body_ids.shape[0]):
        bid = body_ids[b]
        R = xmat[bid]
        d0, d1, d2 = xpos[bid, 0] - com[0], xpos[bid, 1] - com[1], xpos[bid, 2] - com[2]
        # g_com = T g_body, T = [[R, [d]x R], [0, R]]
        for i in range(3):
            for j in range(3):
                r = R[3 * i + j]
                T[i, j] = r
                T[3 + i, 3 + j] = r
                T[3 + i, j] = 0.0
        for j in range(3):
            c0, c1, c2 = R[j], R[3 + j], R[6 + j]  # column j of R
            T[0, 3 + j] = d1 * c2 - d2 * c1
            T[1, 3 + j] = d2 * c0 - d0 * c2
            T[2, 3 + j] = d0 * c1 - d1 * c0
        Ac = A_com[b]
        _congruence(T, A_body[b], tmp, Ac)
        n = length[b]
        s[:] = 0.0
        for a in range(n):
            dof = chain[b, a]
            for i in range(6):
                acc = 0.0
                for k in range(6):
                    acc += Ac[i, k] * cdof[dof, k]
                y[a, i] = acc
                s[i] += cdof_dot[dof, i] * qvel[dof]
        for a in range(n):
            row = chain[b, a]
            for c in range(a + 1):
                acc = 0.0
                for k in range(6):
                    acc += cdof[row, k] * y[c, k]
                M[index[b, a, c]] += acc
        # velocity part: wrench -A s, as generalized forces cdof_j . wrench
        for i in range(6):
            acc = 0.0
            for k in range(6):
                acc += Ac[i, k] * s[k]
            tmp[0, i] = -acc
        for a in range(n):
            dof = chain[b, a]
            acc = 0.0
            for k in range(6):
                acc += cdof[dof, k] * tmp[0, k]
            qfrc_applied[dof] += acc


@kernel()
def times_accel(  # pragma: no cover - compiled
    body_ids: I64, chain: I64, length: I64, cdof: F64, A_com: F64, qacc: F64, out: F64
) -> None:
    """out = M_a qacc: the generalized added-mass force of the step's accelerations (sign +)."""
    out[:] = 0.0
    s = np.zeros(6)
    w = np.zeros(6)
    for b in range(body_ids.shape[0]):
        n = length[b]
        s[:] = 0.0
        for a in range(n):
            dof = chain[b, a]
            for k in range(6):
                s[k] += cdof[dof, k] * qacc[dof]
        for i in range(6):
            acc = 0.0
            for k in range(6):
                acc += A_com[b, i, k] * s[k]
            w[i] = acc
        for a in range(n):
            dof = chain[b, a]
            acc = 0.0
            for k in range(6):
                acc += cdof[dof, k] * w[k]
            out[dof] += acc


@kernel()
def reaction_of_step(  # pragma: no cover - compiled
    body_ids: I64,
    chain: I64,
    length: I64,
    cdof: F64,
    A_com: F64,
    v0: F64,
    v1: F64,
    h: float,
    accel: F64,
    reaction: F64,
    impulse: F64,
) -> None:
    """After ``mj_step2``: the step's accelerations (v1 - v0)/h (whatever the integrator), the
    added mass's generalized force on them, ``reaction`` = M_a a, and ``impulse`` = -M_a a."""
    for i in range(v0.shape[0]):
        accel[i] = (v1[i] - v0[i]) / h
    times_accel(body_ids, chain, length, cdof, A_com, accel, reaction)
    for i in range(v0.shape[0]):
        impulse[i] = -reaction[i]
