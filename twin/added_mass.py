"""Added mass: the water a face accelerates into moves with it.

Each face of a box carries part of the added mass of a flat plate of its size moving along its
normal, m_a = C_A rho pi (a/2)² b (a <= b its sides, C_A from the aspect ratio b/a: DNV-RP-H103
Table A-2 after Blevins, *Formulas for Natural Frequency and Mode Shape*), shared by the box's
two faces of that normal and spread over their quadrature points by exposed area. A point p
of added mass m_p, normal n, feels

    F_p = -m_p n d/dt(n·V_p)        (the normal force of SWUM's elements, Nakashima 2007)

so its power is -d/dt(1/2 m_p (n·V_p)²): the fluid's kinetic energy is a store, not a loss.
With g_p = [(x_p - c) x n; n] in MuJoCo's com-based coordinates, n·V_p = g_p·xi (xi the
body's com-based twist) and d/dt(n·V_p) = g_p·a, a the body's spatial acceleration, so a body
gets the wrench -A a with A = sum_p m_p g_p g_pᵀ. Its part in the joint accelerations enters
the mass matrix (J_bᵀ A J_b added to MuJoCo's M before the step's acceleration is solved, so
it is implicit and stays stable for light paddles with several times their mass of water);
its velocity part, -A (sum_j cdof_dot_j v_j), is a generalized force in ``qfrc_applied``.
In moving water the force is on the velocity relative to the water u(x, t),

    F_p = -m_p n d/dt(n·(V_p - u_p)) = -m_p n d/dt(n·V_p) + m_p n [(w x n)·u_p + n·Du/Dt]

(w the body's angular velocity, Du/Dt the water's own acceleration, the form of Auton, Hunt
& Prud'homme, J. Fluid Mech. 197, 1988). The first term is the one above; the flow's part, an
explicit force at each point, is computed with the drag (:mod:`twin.fluid`), so a body moving
with the water stays with it and a swim in a uniform current is the still-water swim carried
along.
"""

from __future__ import annotations

import math

import numpy as np

from controller.config.robot import Body
from controller.interfaces import F64, I64
from twin.kernels.added_mass import add_to_step, reaction_of_step
from twin.panels import Panels

# DNV-RP-H103 Table A-2: added-mass coefficient of a rectangular flat plate by side ratio b/a
# (1 for an endless strip), here by a/b so that the strip's limit sits at 0
PLATE_RATIO = np.array([1.0, 1.25, 1.5, 1.59, 2.0, 2.5, 3.0, 4.0, 5.0, 6.25, 8.0, 10.0])
PLATE_CA = np.array([0.579, 0.642, 0.690, 0.704, 0.757, 0.801, 0.830, 0.871, 0.897, 0.917,
                     0.934, 0.947])  # fmt: skip
_SHORT_OVER_LONG = np.concatenate(([0.0], 1.0 / PLATE_RATIO[::-1]))
_CA_BY_SHORT_OVER_LONG = np.concatenate(([1.0], PLATE_CA[::-1]))


def plate_added_mass(a: float, b: float, density: float) -> float:
    """Added mass (kg) of a flat a x b plate (m) moving along its normal."""
    short, long = min(a, b), max(a, b)
    ca = float(np.interp(short / long, _SHORT_OVER_LONG, _CA_BY_SHORT_OVER_LONG))
    return ca * density * math.pi * (short / 2) ** 2 * long


def point_added_masses(body: Body, panels: Panels, first: int, density: float) -> F64:
    """The added mass m_p (kg) each quadrature point ``first .. first + panels.count`` of one
    box carries along its normal: its face's plate value, shared by the two faces of that
    normal and over their points by area."""
    size = body.size
    face_area = (size[1] * size[2], size[0] * size[2], size[0] * size[1])
    per_axis = [
        plate_added_mass(size[1], size[2], density),
        plate_added_mass(size[0], size[2], density),
        plate_added_mass(size[0], size[1], density),
    ]
    out = np.zeros(panels.count)
    for i, k in enumerate(range(first, first + panels.count)):
        axis = int(np.argmax(np.abs(panels.normals[k])))
        out[i] = per_axis[axis] * panels.areas[k] / (2.0 * face_area[axis])
    return out


def body_added_mass(body: Body, panels: Panels, first: int, density: float) -> F64:
    """The 6x6 added-mass matrix of one box about its body origin, body frame, in MuJoCo's
    [angular; linear] order, from its quadrature points ``first .. first + panels.count``."""
    masses = point_added_masses(body, panels, first, density)
    A = np.zeros((6, 6))
    for m, k in zip(masses, range(first, first + panels.count), strict=True):
        n = panels.normals[k]
        g = np.concatenate((np.cross(panels.centers[k], n), n))
        A += m * np.outer(g, g)
    return A


def dof_chains(model: object, body_ids: I64) -> tuple[I64, I64, I64]:
    """For each body: the dofs from the root down to it (padded with -1), their count, and the
    index in MuJoCo's sparse M (``M_rowadr``/``M_colind``) of each pair (row a >= column c)."""
    m = model
    chains = []
    for bid in body_ids:
        dofs: list[int] = []
        b = int(bid)
        while b > 0:
            start, num = int(m.body_dofadr[b]), int(m.body_dofnum[b])  # type: ignore[attr-defined]
            dofs = list(range(start, start + num)) + dofs
            b = int(m.body_parentid[b])  # type: ignore[attr-defined]
        chains.append(dofs)
    longest = max(len(c) for c in chains)
    chain = np.full((len(chains), longest), -1, dtype=np.int64)
    length = np.array([len(c) for c in chains], dtype=np.int64)
    index = np.full((len(chains), longest, longest), -1, dtype=np.int64)
    rowadr, rownnz, colind = m.M_rowadr, m.M_rownnz, m.M_colind  # type: ignore[attr-defined]
    for i, dofs in enumerate(chains):
        chain[i, : len(dofs)] = dofs
        for a, row in enumerate(dofs):
            cols = list(colind[rowadr[row] : rowadr[row] + rownnz[row]])
            for c in range(a + 1):
                if dofs[c] not in cols:
                    raise ValueError(
                        "added mass couples dofs that MuJoCo's sparse inertia leaves out "
                        "(a lone free body's 'simple' dofs); give the root a child body"
                    )
                index[i, a, c] = rowadr[row] + cols.index(dofs[c])
    return chain, length, index


class AddedMass:
    """The added mass of a robot's boxes in a MuJoCo model (see the module doc)."""

    def __init__(
        self,
        model: object,
        body_ids: I64,
        bodies: tuple[Body, ...],
        panels: Panels,
        density: float,
    ) -> None:
        self.body_ids = np.ascontiguousarray(body_ids, dtype=np.int64)
        per = panels.count
        self.A_body = np.array(
            [body_added_mass(b, panels, i * per, density) for i, b in enumerate(bodies)]
        )
        # per quadrature point (kg), for the flow's part of the force (twin.fluid)
        self.point_masses = np.concatenate(
            [point_added_masses(b, panels, i * per, density) for i, b in enumerate(bodies)]
        )
        self.chain, self.length, self.index = dof_chains(model, self.body_ids)
        self.root = int(model.body_rootid[int(body_ids[0])])  # type: ignore[attr-defined]
        nv = int(model.nv)  # type: ignore[attr-defined]
        self.A_com = np.zeros((len(bodies), 6, 6))
        self.accel = np.zeros(nv)
        self.reaction = np.zeros(nv)
        self.impulse = np.zeros(nv)

    def before_step2(self, d: object) -> None:
        """After ``mj_step1``: into M and ``qfrc_applied`` (then refactor M)."""
        add_to_step(
            self.body_ids, self.A_body, self.chain, self.length, self.index,
            d.subtree_com[self.root], d.xpos, d.xmat, d.cdof, d.cdof_dot, d.qvel, d.M,  # type: ignore[attr-defined]
            d.qfrc_applied, self.A_com,  # type: ignore[attr-defined]
        )  # fmt: skip

    def after_step2(self, d: object, v0: F64, h: float) -> None:
        """After ``mj_step2``: the reaction to the step's accelerations."""
        reaction_of_step(
            self.body_ids, self.chain, self.length, d.cdof, self.A_com, v0, d.qvel, h,  # type: ignore[attr-defined]
            self.accel, self.reaction, self.impulse,
        )  # fmt: skip

    def reaction_negated(self) -> F64:
        """-M_a a: the force the water puts on the joints and the root this step."""
        return self.impulse
