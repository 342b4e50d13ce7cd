"""Per-face fluid forces on box bodies: Stokes or quadratic drag on panels, plus buoyancy.

For a panel of area A and outward normal n whose velocity relative to the fluid is V, only a
face moving into the fluid pushes, with its projected area A·max(0, n·V̂), against V:

- stokes (the paper):   F = -eta A max(0, n·V̂) V
- quadratic (water):    F = -1/2 rho Cd A max(0, n·V̂) |V| V

Summed over a box's faces this is the paper's F = -eta A_proj V. Each panel force acts at the
panel centre, so the body gets both a force and a torque about its centre of mass. Buoyancy,
rho g V_box upward, acts at the box centre. The kernel runs every physics step, compiled.
"""

from __future__ import annotations

from typing import Literal

import numba
import numpy as np
from numpy.typing import NDArray

from twin.panels import Panels

F64 = NDArray[np.float64]
I64 = NDArray[np.int64]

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


@numba.njit(cache=True, fastmath=False, nogil=True)
def fluid_forces_kernel(  # pragma: no cover - compiled
    law: int,
    coef: float,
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
        last = (b + 1) * count if coef > 0.0 else b * count  # coef 0: no drag law, buoyancy only
        for k in range(b * count, last):
            r0, r1, r2 = centers[k, 0], centers[k, 1], centers[k, 2]
            p0 = vl0 + wl1 * r2 - wl2 * r1
            p1 = vl1 + wl2 * r0 - wl0 * r2
            p2 = vl2 + wl0 * r1 - wl1 * r0
            if use_flow:
                u0, u1, u2 = flow[k, 0], flow[k, 1], flow[k, 2]
                p0 -= R[0] * u0 + R[3] * u1 + R[6] * u2
                p1 -= R[1] * u0 + R[4] * u1 + R[7] * u2
                p2 -= R[2] * u0 + R[5] * u1 + R[8] * u2
            un = normals[k, 0] * p0 + normals[k, 1] * p1 + normals[k, 2] * p2
            if un <= 0.0:
                continue
            if law == STOKES:
                speed = np.sqrt(p0 * p0 + p1 * p1 + p2 * p2)
                s = coef * areas[k] * un / speed
            else:
                s = coef * areas[k] * un
            g0, g1, g2 = -s * p0, -s * p1, -s * p2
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
        coef: N·s/m³ for stokes (1000·eta), kg/m³ for quadratic (rho·Cd/2).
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
        coef: float,
        density: float,
    ) -> None:
        self.panels = panels
        self.body_ids = np.ascontiguousarray(body_ids, dtype=np.int64)
        self.root_ids = np.ascontiguousarray(root_ids, dtype=np.int64)
        self.box_centers = np.ascontiguousarray(box_centers, dtype=float)
        self.buoyancy = np.ascontiguousarray(density * GRAVITY * volumes, dtype=float)
        self.law = LAW_CODES.get(law, STOKES)
        self.coef = coef if law != "none" else 0.0
        n = len(panels.areas)
        self.positions = np.zeros((n, 3))
        self.flow = np.zeros((n, 3))
        self.drag = np.zeros((len(self.body_ids), 6))  # world force (N), torque about COM (N·m)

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
            self.coef,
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
        )
