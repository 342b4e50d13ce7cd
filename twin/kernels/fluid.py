"""Per-face drag and buoyancy kernels (the physics is described in :mod:`twin.fluid`).

The law codes live here because the compiled kernel reads them.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from controller.interfaces import F64, I64
from twin.kernels import kernel

STOKES = 0
QUADRATIC = 1


@kernel()
def panel_positions_kernel(  # pragma: no cover - compiled
    body_ids: I64, count: int, centers: F64, xpos: F64, xmat: F64, out: F64
) -> None:
    """World position (m) of every panel: ``out[k]`` for panel ``k`` of body ``b`` (``count``
    panels a body) from its centre in the body frame and that body's ``xpos``/``xmat``."""
    for b in range(body_ids.shape[0]):
        bid = body_ids[b]
        for k in range(b * count, (b + 1) * count):
            for i in range(3):
                out[k, i] = (
                    xpos[bid, i]
                    + xmat[bid, 3 * i] * centers[k, 0]
                    + xmat[bid, 3 * i + 1] * centers[k, 1]
                    + xmat[bid, 3 * i + 2] * centers[k, 2]
                )


class FluidArrays(NamedTuple):
    """What the fluid kernel knows of the robot and the water (built once by
    :class:`twin.fluid.FluidForces`), and its drag output.

    The law: ``law`` (:data:`STOKES` or :data:`QUADRATIC`), ``coefs`` per body (N·s/m³ or
    kg/m³), ``friction`` (kg/m³, quadratic only). The bodies: MuJoCo ``body_ids``, their tree
    roots ``root_ids`` (where ``cvel`` is taken), ``box_centers`` (body frame, m),
    ``buoyancy`` (N, upward). The panels: ``centers``, ``normals`` (body frame), ``areas``
    (m²), the water's velocity at each, ``flow`` (m/s, world). The faces: ``body_faces`` (the
    first face of each body), ``face_points`` (the first panel of each face),
    ``face_mid``/``face_half`` (each face's box, for the Stokes cull). ``drag``: each body's
    drag, written by the kernel (N and N·m about the COM, world). The flow's own forces:
    ``displaced``, each body's displaced water (kg, rho V: 0 without a drag law),
    ``point_added`` (kg, the added mass of each panel point along its normal, 0 without
    added mass) and the water's acceleration (Du/Dt, m/s², world) at each panel point,
    ``flow_accel``, and at each box centre, ``center_accel``."""

    law: int
    coefs: F64
    friction: float
    body_ids: I64
    root_ids: I64
    centers: F64
    normals: F64
    areas: F64
    box_centers: F64
    buoyancy: F64
    flow: F64
    drag: F64
    body_faces: I64
    face_points: I64
    face_mid: F64
    face_half: F64
    displaced: F64
    point_added: F64
    flow_accel: F64
    center_accel: F64


class Kinematics(NamedTuple):
    """The mjData arrays the fluid kernel reads: ``xpos``, ``xmat``, ``xipos``, ``cvel``,
    ``subtree_com`` (MuJoCo's names and frames)."""

    xpos: F64
    xmat: F64
    xipos: F64
    cvel: F64
    subtree_com: F64


@kernel(fastmath=True)  # 13% faster; results equal to 1e-12
def fluid_forces_kernel(  # pragma: no cover - compiled
    fa: FluidArrays, kin: Kinematics, use_flow: bool, xfrc: F64
) -> None:
    """Drag and buoyancy on every body from this step's kinematics ``kin``, written (not
    added) into ``xfrc[body_ids[b]]`` (N, N·m about the body's COM, world) and the drag alone
    into ``fa.drag[b]``; the water's velocity ``fa.flow`` is read only if ``use_flow``, and
    then the flow's own forces (:func:`flow_inertia`) are added to ``xfrc``."""
    (law, coefs, friction, body_ids, root_ids, centers, normals, areas, box_centers, buoyancy,
     flow, drag_out, body_faces, face_points, face_mid, face_half, displaced, _point_added,
     _flow_accel, center_accel) = fa  # fmt: skip
    xpos, xmat, xipos, cvel, subtree_com = kin
    for b in range(body_ids.shape[0]):
        bid = body_ids[b]
        R = xmat[bid]
        o = xpos[bid]
        c = subtree_com[root_ids[b]]
        w0, w1, w2 = cvel[bid, 0], cvel[bid, 1], cvel[bid, 2]
        # linear velocity of the body-frame origin (cvel's linear part is taken at c)
        d0, d1, d2 = o[0] - c[0], o[1] - c[1], o[2] - c[2]
        v0 = cvel[bid, 3] + w1 * d2 - w2 * d1
        v1 = cvel[bid, 4] + w2 * d0 - w0 * d2
        v2 = cvel[bid, 5] + w0 * d1 - w1 * d0
        # into the body frame: x_local = R^T x_world
        wl0 = R[0] * w0 + R[3] * w1 + R[6] * w2
        wl1 = R[1] * w0 + R[4] * w1 + R[7] * w2
        wl2 = R[2] * w0 + R[5] * w1 + R[8] * w2
        vl0 = R[0] * v0 + R[3] * v1 + R[6] * v2
        vl1 = R[1] * v0 + R[4] * v1 + R[7] * v2
        vl2 = R[2] * v0 + R[5] * v1 + R[8] * v2
        f0 = f1 = f2 = 0.0
        t0 = t1 = t2 = 0.0
        coef = coefs[b]
        active = coef > 0.0 or (law == QUADRATIC and friction > 0.0)
        last_face = body_faces[b + 1] if active else body_faces[b]  # no law: buoyancy only
        cull = law == STOKES and not use_flow
        scale = 1e-9 * (abs(vl0) + abs(vl1) + abs(vl2) + abs(wl0) + abs(wl1) + abs(wl2))
        for f in range(body_faces[b], last_face):
            if cull:  # Stokes: a face whose every point moves out of the fluid feels nothing
                j = face_points[f]
                n0, n1, n2 = normals[j, 0], normals[j, 1], normals[j, 2]
                a0, a1, a2 = n1 * wl2 - n2 * wl1, n2 * wl0 - n0 * wl2, n0 * wl1 - n1 * wl0
                m, e = face_mid[f], face_half[f]
                top = n0 * vl0 + n1 * vl1 + n2 * vl2 + a0 * m[0] + a1 * m[1] + a2 * m[2]
                top += abs(a0) * e[0] + abs(a1) * e[1] + abs(a2) * e[2]
                if top < -scale:  # V_n = n·(v + w x r) is linear: its largest value on the
                    continue  #     face's box bounds every point's (then each gives 0)
            for k in range(face_points[f], face_points[f + 1]):
                r0, r1, r2 = centers[k, 0], centers[k, 1], centers[k, 2]
                p0 = vl0 + wl1 * r2 - wl2 * r1
                p1 = vl1 + wl2 * r0 - wl0 * r2
                p2 = vl2 + wl0 * r1 - wl1 * r0
                if use_flow:
                    u0, u1, u2 = flow[k, 0], flow[k, 1], flow[k, 2]
                    p0 -= R[0] * u0 + R[3] * u1 + R[6] * u2
                    p1 -= R[1] * u0 + R[4] * u1 + R[7] * u2
                    p2 -= R[2] * u0 + R[5] * u1 + R[8] * u2
                n0, n1, n2 = normals[k, 0], normals[k, 1], normals[k, 2]
                un = n0 * p0 + n1 * p1 + n2 * p2
                if law == STOKES:
                    if un <= 0.0:
                        continue
                    speed = np.sqrt(p0 * p0 + p1 * p1 + p2 * p2)
                    s = coef * areas[k] * un / speed
                    g0, g1, g2 = -s * p0, -s * p1, -s * p2
                else:
                    q0, q1, q2 = p0 - un * n0, p1 - un * n1, p2 - un * n2  # tangential velocity
                    s = friction * areas[k] * np.sqrt(q0 * q0 + q1 * q1 + q2 * q2)
                    g0, g1, g2 = -s * q0, -s * q1, -s * q2
                    if un > 0.0:
                        pn = coef * areas[k] * un * un
                        g0 -= pn * n0
                        g1 -= pn * n1
                        g2 -= pn * n2
                f0 += g0
                f1 += g1
                f2 += g2
                t0 += r1 * g2 - r2 * g1
                t1 += r2 * g0 - r0 * g2
                t2 += r0 * g1 - r1 * g0
        F0, F1, F2, T0, T1, T2 = wrench_to_world(R, o, xipos[bid], f0, f1, f2, t0, t1, t2)
        drag_out[b, 0], drag_out[b, 1], drag_out[b, 2] = F0, F1, F2
        drag_out[b, 3], drag_out[b, 4], drag_out[b, 5] = T0, T1, T2
        # buoyancy at the box centre
        bz = buoyancy[b]
        bc = box_centers[b]
        q0 = o[0] + R[0] * bc[0] + R[1] * bc[1] + R[2] * bc[2] - xipos[bid, 0]
        q1 = o[1] + R[3] * bc[0] + R[4] * bc[1] + R[5] * bc[2] - xipos[bid, 1]
        xfrc[bid, 0] = F0
        xfrc[bid, 1] = F1
        xfrc[bid, 2] = F2 + bz
        xfrc[bid, 3] = T0 + q1 * bz
        xfrc[bid, 4] = T1 - q0 * bz
        xfrc[bid, 5] = T2
        if use_flow:
            q2 = o[2] + R[6] * bc[0] + R[7] * bc[1] + R[8] * bc[2] - xipos[bid, 2]
            lo, hi = face_points[body_faces[b]], face_points[body_faces[b + 1]]
            flow_inertia(fa, lo, hi, R, o, xipos[bid], wl0, wl1, wl2, xfrc[bid])
            # the pressure gradient rho V Du/Dt at the box centre (q from the COM)
            P0, P1, P2 = (displaced[b] * center_accel[b, 0], displaced[b] * center_accel[b, 1],
                          displaced[b] * center_accel[b, 2])  # fmt: skip
            xfrc[bid, 0] += P0
            xfrc[bid, 1] += P1
            xfrc[bid, 2] += P2
            xfrc[bid, 3] += q1 * P2 - q2 * P1
            xfrc[bid, 4] += q2 * P0 - q0 * P2
            xfrc[bid, 5] += q0 * P1 - q1 * P0


@kernel(fastmath=True)
def wrench_to_world(  # pragma: no cover - compiled
    R: F64, o: F64, com: F64, f0: float, f1: float, f2: float, t0: float, t1: float, t2: float
) -> tuple[float, float, float, float, float, float]:
    """A wrench summed in a body's frame (force f, N; torque t about the frame's origin
    ``o``, N·m) in the world (``R`` the frame's orientation, row-major), its torque moved
    to ``com`` (m, world): (F0, F1, F2, T0, T1, T2)."""
    F0 = R[0] * f0 + R[1] * f1 + R[2] * f2
    F1 = R[3] * f0 + R[4] * f1 + R[5] * f2
    F2 = R[6] * f0 + R[7] * f1 + R[8] * f2
    T0 = R[0] * t0 + R[1] * t1 + R[2] * t2
    T1 = R[3] * t0 + R[4] * t1 + R[5] * t2
    T2 = R[6] * t0 + R[7] * t1 + R[8] * t2
    e0, e1, e2 = o[0] - com[0], o[1] - com[1], o[2] - com[2]
    T0 += e1 * F2 - e2 * F1
    T1 += e2 * F0 - e0 * F2
    T2 += e0 * F1 - e1 * F0
    return F0, F1, F2, T0, T1, T2


@kernel(fastmath=True)
def flow_inertia(  # pragma: no cover - compiled
    fa: FluidArrays,
    lo: int,
    hi: int,
    R: F64,
    o: F64,
    com: F64,
    wl0: float,
    wl1: float,
    wl2: float,
    out: F64,
) -> None:
    """Add to one body's wrench ``out`` (N, N·m about its COM ``com``, world) the added
    mass's part of the flow's forces (see :mod:`twin.added_mass`) from its panel points
    ``lo:hi``: m_p n [(w x n)·u + n·Du/Dt] at each (``w`` = (wl0, wl1, wl2), the body's
    angular velocity in its frame; ``R``/``o`` its orientation and origin)."""
    centers, normals, flow, point_added, accel = (
        fa.centers, fa.normals, fa.flow, fa.point_added, fa.flow_accel
    )  # fmt: skip
    f0 = f1 = f2 = t0 = t1 = t2 = 0.0
    for k in range(lo, hi):
        mp = point_added[k]
        if mp == 0.0:
            continue
        u0, u1, u2 = flow[k, 0], flow[k, 1], flow[k, 2]
        ul0 = R[0] * u0 + R[3] * u1 + R[6] * u2
        ul1 = R[1] * u0 + R[4] * u1 + R[7] * u2
        ul2 = R[2] * u0 + R[5] * u1 + R[8] * u2
        c0, c1, c2 = accel[k, 0], accel[k, 1], accel[k, 2]
        al0 = R[0] * c0 + R[3] * c1 + R[6] * c2
        al1 = R[1] * c0 + R[4] * c1 + R[7] * c2
        al2 = R[2] * c0 + R[5] * c1 + R[8] * c2
        n0, n1, n2 = normals[k, 0], normals[k, 1], normals[k, 2]
        # (w x n)·u + n·Du/Dt, all in the body frame
        s = (wl1 * n2 - wl2 * n1) * ul0 + (wl2 * n0 - wl0 * n2) * ul1
        s += (wl0 * n1 - wl1 * n0) * ul2 + n0 * al0 + n1 * al1 + n2 * al2
        s *= mp
        g0, g1, g2 = s * n0, s * n1, s * n2
        r0, r1, r2 = centers[k, 0], centers[k, 1], centers[k, 2]
        f0 += g0
        f1 += g1
        f2 += g2
        t0 += r1 * g2 - r2 * g1
        t1 += r2 * g0 - r0 * g2
        t2 += r0 * g1 - r1 * g0
    F0, F1, F2, T0, T1, T2 = wrench_to_world(R, o, com, f0, f1, f2, t0, t1, t2)
    out[0] += F0
    out[1] += F1
    out[2] += F2
    out[3] += T0
    out[4] += T1
    out[5] += T2
