"""Per-face fluid forces on box bodies: Stokes or quadratic (water) drag, plus buoyancy.

At each quadrature point of a face (area A, outward normal n) whose velocity relative to the
fluid is V, with normal part V_n = n·V and tangential part V_t = V - V_n n:

- stokes (the paper): only a face moving into the fluid pushes, with its projected area,
  against V:  F = -1000 eta A max(0, V_n/|V|) V (eta in kN·s/m³). Summed over a box: the
  paper's F = -eta A_proj V.
- quadratic (water): the cross-flow form of Hoerner's *Fluid-Dynamic Drag* (1965) and of
  SWUM's normal force (Nakashima et al., J. Biomech. Sci. Eng. 2007): a face moving into the
  fluid feels pressure along its normal from its normal speed alone,
  F_n = -1/2 rho Cd A max(0, V_n)² n (so an oblique paddle gets lift as well as drag), and
  every wetted face feels skin friction along its tangential velocity,
  F_t = -1/2 rho Cf A |V_t| V_t, Cf a turbulent flat plate's (0.074 Re^-1/5 of Schlichting's
  *Boundary-Layer Theory*: 0.0047 at Re 10^6, 0.0038 at 3·10^6).

Each force acts at its point, so the body gets a force and a torque about its centre of mass.
Buoyancy, rho g V_box upward, acts at the box centre. The kernel runs every physics step.
"""

from __future__ import annotations

from typing import Literal

import numba
import numpy as np

from controller.interfaces import F64, I64
from twin.panels import Panels

STOKES = 0
QUADRATIC = 1
LAW_CODES: dict[str, int] = {"stokes": STOKES, "quadratic": QUADRATIC}
GRAVITY = 9.81  # m/s², matches the MJCF gravity


@numba.njit(cache=True, fastmath=False, nogil=True)
def _panel_positions(  # pragma: no cover - compiled
    body_ids: I64, count: int, centers: F64, xpos: F64, xmat: F64, out: F64
) -> None:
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


@numba.njit(cache=True, fastmath=True, nogil=True)  # 13% faster; results equal to 1e-12
def fluid_forces_kernel(  # pragma: no cover - compiled
    law: int,
    coefs: F64,
    friction: float,
    body_ids: I64,
    root_ids: I64,
    count: int,
    centers: F64,
    normals: F64,
    areas: F64,
    box_centers: F64,
    buoyancy: F64,
    flow: F64,
    use_flow: bool,
    xpos: F64,
    xmat: F64,
    xipos: F64,
    cvel: F64,
    subtree_com: F64,
    drag_out: F64,
    xfrc: F64,
    body_faces: I64,
    face_points: I64,
    face_mid: F64,
    face_half: F64,
) -> None:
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
        # back to world; torque moved from the frame origin to the centre of mass
        F0 = R[0] * f0 + R[1] * f1 + R[2] * f2
        F1 = R[3] * f0 + R[4] * f1 + R[5] * f2
        F2 = R[6] * f0 + R[7] * f1 + R[8] * f2
        T0 = R[0] * t0 + R[1] * t1 + R[2] * t2
        T1 = R[3] * t0 + R[4] * t1 + R[5] * t2
        T2 = R[6] * t0 + R[7] * t1 + R[8] * t2
        e0, e1, e2 = o[0] - xipos[bid, 0], o[1] - xipos[bid, 1], o[2] - xipos[bid, 2]
        T0 += e1 * F2 - e2 * F1
        T1 += e2 * F0 - e0 * F2
        T2 += e0 * F1 - e1 * F0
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


class FluidForces:
    """Fluid forces on a set of MuJoCo bodies, written into ``data.xfrc_applied``.

    Args:
        panels: panel geometry, grouped per body in the order of ``body_ids``.
        body_ids: MuJoCo body id of each box.
        root_ids: MuJoCo id of each box's tree root (where ``cvel`` is taken).
        box_centers: box centre of each body in its frame (m).
        volumes: box volumes (m³).
        law: ``stokes``, ``quadratic`` or ``none`` (buoyancy only).
        coefs: per body, N·s/m³ for stokes (1000·eta), kg/m³ for quadratic (rho·Cd/2).
        friction: kg/m³, the quadratic law's skin friction rho·Cf/2.
        density: fluid density for buoyancy (kg/m³); 0 switches buoyancy off.
    """

    def __init__(
        self,
        panels: Panels,
        body_ids: I64,
        root_ids: I64,
        box_centers: F64,
        volumes: F64,
        law: Literal["stokes", "quadratic", "none"],
        coefs: F64,
        friction: float,
        density: float,
    ) -> None:
        self.panels = panels
        self.body_ids = np.ascontiguousarray(body_ids, dtype=np.int64)
        self.root_ids = np.ascontiguousarray(root_ids, dtype=np.int64)
        self.box_centers = np.ascontiguousarray(box_centers, dtype=float)
        self.buoyancy = np.ascontiguousarray(density * GRAVITY * volumes, dtype=float)
        self.law = LAW_CODES.get(law, STOKES)
        on = 0.0 if law == "none" else 1.0
        self.coefs = np.ascontiguousarray(coefs, dtype=float) * on
        self.friction = friction * on
        n = len(panels.areas)
        self.positions = np.zeros((n, 3))
        self.flow = np.zeros((n, 3))
        self.drag = np.zeros((len(self.body_ids), 6))  # world force (N), torque about COM (N·m)
        self.body_faces, self.face_points, self.face_mid, self.face_half = faces(panels)

    def panel_positions(self, xpos: F64, xmat: F64) -> F64:
        """World positions of every panel centre (m), refreshed in place."""
        _panel_positions(
            self.body_ids, self.panels.count, self.panels.centers, xpos, xmat, self.positions
        )
        return self.positions

    def apply(
        self,
        xpos: F64,
        xmat: F64,
        xipos: F64,
        cvel: F64,
        subtree_com: F64,
        xfrc: F64,
        use_flow: bool,
    ) -> None:
        """Compute drag and buoyancy from the current kinematics and write ``xfrc`` rows.

        ``self.flow`` (world, m/s, one row per panel) is used when ``use_flow`` is set; the
        caller fills it from :meth:`panel_positions` for position-dependent flows.
        """
        p = self.panels
        fluid_forces_kernel(
            self.law,
            self.coefs,
            self.friction,
            self.body_ids,
            self.root_ids,
            p.count,
            p.centers,
            p.normals,
            p.areas,
            self.box_centers,
            self.buoyancy,
            self.flow,
            use_flow,
            xpos,
            xmat,
            xipos,
            cvel,
            subtree_com,
            self.drag,
            xfrc,
            self.body_faces,
            self.face_points,
            self.face_mid,
            self.face_half,
        )


def faces(panels: Panels) -> tuple[I64, I64, F64, F64]:
    """The panels' faces: runs of consecutive points of one body with one normal. Returns
    each body's first face (and one past the last: ``body_faces[b]:body_faces[b + 1]``), each
    face's first point (and one past the last), and the centre and half extents (m, body
    frame) of the box around each face's points."""
    body_faces, face_points = [0], [0]
    for b in range(len(panels.areas) // panels.count):
        lo = b * panels.count
        for k in range(lo + 1, lo + panels.count + 1):
            end = k == lo + panels.count
            if end or not np.array_equal(panels.normals[k], panels.normals[k - 1]):
                face_points.append(k)
        body_faces.append(len(face_points) - 1)
    mid, half = [], []
    for f in range(len(face_points) - 1):
        pts = panels.centers[face_points[f] : face_points[f + 1]]
        lo_, hi = pts.min(axis=0), pts.max(axis=0)
        mid.append((lo_ + hi) / 2)
        half.append((hi - lo_) / 2)
    return (np.array(body_faces, dtype=np.int64), np.array(face_points, dtype=np.int64),
            np.array(mid).reshape(-1, 3), np.array(half).reshape(-1, 3))  # fmt: skip
