"""The momentum keeper's compiled kernels (the method is described in :mod:`twin.momentum`)."""

from __future__ import annotations

from controller.interfaces import F64
from twin.kernels import kernel


@kernel()
def _mul_inert(i: F64, v: F64, out: F64) -> None:  # pragma: no cover - compiled
    """Spatial momentum of a com-based inertia (MuJoCo's 10-vector) moving with twist v."""
    out[0] += i[0] * v[0] + i[3] * v[1] + i[4] * v[2] - i[8] * v[4] + i[7] * v[5]
    out[1] += i[3] * v[0] + i[1] * v[1] + i[5] * v[2] + i[8] * v[3] - i[6] * v[5]
    out[2] += i[4] * v[0] + i[5] * v[1] + i[2] * v[2] - i[7] * v[3] + i[6] * v[4]
    out[3] += i[8] * v[1] - i[7] * v[2] + i[9] * v[3]
    out[4] += i[6] * v[2] - i[8] * v[0] + i[9] * v[4]
    out[5] += i[7] * v[0] - i[6] * v[1] + i[9] * v[5]


@kernel()
def measure(
    first: int, last: int, root: int, cinert: F64, cvel: F64, subtree_com: F64, out: F64
) -> None:  # pragma: no cover - compiled
    """out[0:3] = L about the COM, out[3:6] = P, out[6:9] = COM, for bodies first..last-1."""
    out[:] = 0.0
    for b in range(first, last):
        _mul_inert(cinert[b], cvel[b], out)
    out[6:9] = subtree_com[root]


@kernel()
def external_wrench(
    first: int,
    last: int,
    xfrc: F64,
    xipos: F64,
    com: F64,
    weight: F64,
    root_force: F64,
    out: F64,
) -> None:  # pragma: no cover - compiled
    """out[0:3] = torque about ``com``, out[3:6] = force, of gravity (``weight``, N, acting at
    the COM), the ``xfrc_applied`` rows and ``root_force`` (a force and torque about the
    root's origin already summed over the bodies, world frame; index 6:9 its origin)."""
    for k in range(3):
        out[k] = root_force[3 + k]
        out[3 + k] = weight[k] + root_force[k]
    r0 = root_force[6] - com[0]
    r1 = root_force[7] - com[1]
    r2 = root_force[8] - com[2]
    out[0] += r1 * root_force[2] - r2 * root_force[1]
    out[1] += r2 * root_force[0] - r0 * root_force[2]
    out[2] += r0 * root_force[1] - r1 * root_force[0]
    for b in range(first, last):
        f0, f1, f2 = xfrc[b, 0], xfrc[b, 1], xfrc[b, 2]
        d0 = xipos[b, 0] - com[0]
        d1 = xipos[b, 1] - com[1]
        d2 = xipos[b, 2] - com[2]
        out[0] += d1 * f2 - d2 * f1 + xfrc[b, 3]
        out[1] += d2 * f0 - d0 * f2 + xfrc[b, 4]
        out[2] += d0 * f1 - d1 * f0 + xfrc[b, 5]
        out[3] += f0
        out[4] += f1
        out[5] += f2


@kernel()
def correct(
    qpos: F64,
    qvel: F64,
    qadr: int,
    dadr: int,
    mass: float,
    dt: float,
    error: F64,
    target: F64,
    crb: F64,
    com: F64,
    xpos_root: F64,
    xmat_root: F64,
) -> float:  # pragma: no cover - compiled
    """Apply the root twist and shift that remove ``error`` (L, P, COM: target - measured);
    return the kinetic energy (J) the twist adds to a state of momentum ``target - error``."""
    # world angular velocity change: solve I w = error[0:3], I symmetric (crb: xx yy zz xy xz yz)
    a, b, c, d, e, f = crb[0], crb[1], crb[2], crb[3], crb[4], crb[5]
    c00, c01, c02 = b * c - f * f, e * f - d * c, d * f - e * b
    c11, c12, c22 = a * c - e * e, d * e - a * f, a * b - d * d
    det = a * c00 + d * c01 + e * c02
    x, y, z = error[0], error[1], error[2]
    w = (
        (c00 * x + c01 * y + c02 * z) / det,
        (c01 * x + c11 * y + c12 * z) / det,
        (c02 * x + c12 * y + c22 * z) / det,
    )
    r0 = com[0] - xpos_root[0]
    r1 = com[1] - xpos_root[1]
    r2 = com[2] - xpos_root[2]
    # a rotation about the root origin also moves the COM: take that out of the linear part
    dv0 = error[3] / mass - (w[1] * r2 - w[2] * r1)
    dv1 = error[4] / mass - (w[2] * r0 - w[0] * r2)
    dv2 = error[5] / mass - (w[0] * r1 - w[1] * r0)
    qvel[dadr + 0] += dv0
    qvel[dadr + 1] += dv1
    qvel[dadr + 2] += dv2
    R = xmat_root
    qvel[dadr + 3] += R[0] * w[0] + R[3] * w[1] + R[6] * w[2]  # free joint: local frame
    qvel[dadr + 4] += R[1] * w[0] + R[4] * w[1] + R[7] * w[2]
    qvel[dadr + 5] += R[2] * w[0] + R[5] * w[1] + R[8] * w[2]
    for k in range(3):
        qpos[qadr + k] += error[6 + k] + dt * error[3 + k] / mass
    # dKE = twist . (M v) + 1/2 twist . M twist, with (M v) the state's momentum about the root
    P0, P1, P2 = target[3] - error[3], target[4] - error[4], target[5] - error[5]
    L0 = target[0] - error[0] + r1 * P2 - r2 * P1  # about the root origin
    L1 = target[1] - error[1] + r2 * P0 - r0 * P2
    L2 = target[2] - error[2] + r0 * P1 - r1 * P0
    first = P0 * dv0 + P1 * dv1 + P2 * dv2 + L0 * w[0] + L1 * w[1] + L2 * w[2]
    e2 = error[3] * error[3] + error[4] * error[4] + error[5] * error[5]
    second = 0.5 * e2 / mass + 0.5 * (w[0] * error[0] + w[1] * error[1] + w[2] * error[2])
    return float(first + second)


@kernel()
def balance(  # pragma: no cover - compiled
    first: int,
    last: int,
    root: int,
    mass: float,
    h: float,
    cinert: F64,
    cvel: F64,
    subtree_com: F64,
    crb: F64,
    xpos: F64,
    xmat: F64,
    xipos: F64,
    xfrc: F64,
    weight: F64,
    root_force: F64,
    target: F64,
    measured: F64,
    error: F64,
    com: F64,
    xpos_root: F64,
    xmat_root: F64,
    crb_root: F64,
    wrench: F64,
) -> None:
    """After ``mj_step1`` and every external force of the step: measure the state's error
    against the targets, keep what :func:`correct` needs, advance the targets one step."""
    measure(first, last, root, cinert, cvel, subtree_com, measured)
    for k in range(9):
        error[k] = target[k] - measured[k]
    for k in range(3):
        com[k] = measured[6 + k]
        xpos_root[k] = xpos[root, k]
    for k in range(9):
        xmat_root[k] = xmat[root, k]
    for k in range(10):
        crb_root[k] = crb[root, k]
    external_wrench(first, last, xfrc, xipos, com, weight, root_force, wrench)
    for k in range(6):
        target[k] += h * wrench[k]
    for k in range(3):
        target[6 + k] += h * target[3 + k] / mass


@kernel()
def passive_on_root(
    qfrc: F64, dadr: int, xpos_root: F64, xmat_root: F64, out: F64
) -> None:  # pragma: no cover - compiled
    """External forces given as generalized forces (MuJoCo's own fluid model in
    ``qfrc_passive``, the added mass's velocity part in ``qfrc_applied``) as the force and the
    torque about the root's origin (world) that they put on the whole body, and that origin:
    a free joint's rows of a generalized force are exactly those, the torque in its frame."""
    R = xmat_root
    for k in range(3):
        out[k] = qfrc[dadr + k]
        out[3 + k] = (
            R[3 * k] * qfrc[dadr + 3]
            + R[3 * k + 1] * qfrc[dadr + 4]
            + R[3 * k + 2] * qfrc[dadr + 5]
        )
        out[6 + k] = xpos_root[k]


@kernel()
def add_impulse(
    qfrc: F64,
    dadr: int,
    h: float,
    mass: float,
    com: F64,
    xpos_root: F64,
    xmat_root: F64,
    target: F64,
) -> None:  # pragma: no cover - compiled
    """Advance the targets by a generalized external force known only after the step (the
    added mass's reaction to the step's accelerations), acting over the step."""
    R = xmat_root
    r0, r1, r2 = xpos_root[0] - com[0], xpos_root[1] - com[1], xpos_root[2] - com[2]
    f0, f1, f2 = qfrc[dadr], qfrc[dadr + 1], qfrc[dadr + 2]
    for k in range(3):
        target[k] += h * (R[3 * k] * qfrc[dadr + 3] + R[3 * k + 1] * qfrc[dadr + 4]
                          + R[3 * k + 2] * qfrc[dadr + 5])  # fmt: skip
    target[0] += h * (r1 * f2 - r2 * f1)
    target[1] += h * (r2 * f0 - r0 * f2)
    target[2] += h * (r0 * f1 - r1 * f0)
    target[3] += h * f0
    target[4] += h * f1
    target[5] += h * f2
    target[6] += h * h * f0 / mass
    target[7] += h * h * f1 / mass
    target[8] += h * h * f2 / mass
