"""Added mass: the water a face accelerates into moves with it.

A box moving along one of its axes carries the potential-flow added mass of a box, from the
tables of DNV-RP-H103 (*Modelling and Analysis of Marine Operations*, 2010/2011), Table A-2
(three-dimensional bodies, after Blevins, *Formulas for Natural Frequency and Mode Shape*):

- a flat a x b plate (a <= b) broadside: m = C_A rho pi (a/2)² b, C_A by b/a (0.579 for a
  square, 1 for an endless strip);
- a square prism a x a x b moving along b: m = C_A rho a² b, C_A by b/a (0.68 for the cube,
  0.36 at 2, ... 0.08 at 10).

A box of face p x q moving along its side b takes the plate value of its face times the square
prism's growth from its flat limit, m_prism(x) / m_prism(0) at x = b / sqrt(p q) (linear
between the square plate, x = 0, and the cube, x = 1; the table beyond; constant past 10,
where only the ends count): exact for the cube and for thin plates and strips, the tables'
own shapes. That mass is shared by the box's two faces of that normal and spread over their
quadrature points by exposed area.

Turning, a face's points carry the same masses on lever arms (their offsets in the face),
shortened so that the face's added moment of inertia about each in-plane axis is k times the
strip-theory value m_a l²/12 (l the face's side across that axis), with k from potential
flow: 3/8 for a plate turning about its long axis (the two-dimensional flat plate's
pi/8 rho a⁴ a unit length, a the half-chord: Newman, *Marine Hydrodynamics*, 1977, Table
4.2; DNV-RP-H103 Table A-1), 8/15 for a square face (the circular disc's 16/45 rho R⁵ about
a diameter over its 8/3 rho R³ R²/4, Lamb, *Hydrodynamics* §108, as the square's stand-in),
and 1 for a plate turning end over end about its short axis (each section translates:
strip theory), linear in s/(1 + s) between, s = l over the face's side along the axis. A
point p of added mass m_p, normal n, at its lever position x_p feels

    F_p = -m_p n d/dt(n·V_p)        (the normal force of SWUM's elements, Nakashima 2007)

so its power is -d/dt(1/2 m_p (n·V_p)²): the fluid's kinetic energy is a store, not a loss.
(x_p is the lever position: the panel point, nearer the face centre within the face). With
g_p = [(x_p - c) x n; n] in MuJoCo's com-based coordinates, n·V_p = g_p·xi (xi the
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


# DNV-RP-H103 Table A-2: square prism a x a x b moving along b, C_A by b/a (V_R = a² b)
PRISM_RATIO = np.array([1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 10.0])
PRISM_CA = np.array([0.68, 0.36, 0.24, 0.19, 0.15, 0.13, 0.11, 0.08])
# the prism's added mass over rho a³ by b/a, from the square plate (b = 0) on
_PRISM_X = np.concatenate(([0.0], PRISM_RATIO))
_PRISM_M = np.concatenate(([PLATE_CA[0] * math.pi / 4], PRISM_CA * PRISM_RATIO))
# a face's added moment of inertia over strip theory's m_a l²/12, by s/(1 + s) (module doc)
_TURN_Z = np.array([0.0, 0.5, 1.0])
_TURN_K = np.array([3.0 / 8.0, 8.0 / 15.0, 1.0])


def box_added_mass(length: float, p: float, q: float, density: float) -> float:
    """Added mass (kg) of a box moving along its side ``length`` (m), its face p x q (m):
    the face's plate value grown as the square prism's (see the module doc)."""
    x = length / math.sqrt(p * q)
    growth = float(np.interp(x, _PRISM_X, _PRISM_M)) / _PRISM_M[0]
    return float(plate_added_mass(p, q, density) * growth)


def turning_factor(lever: float, along: float) -> float:
    """k: a face's added moment of inertia about an in-plane axis over m_a lever²/12, for
    the face's side ``lever`` across the axis and ``along`` it (m; see the module doc)."""
    z = lever / (lever + along)
    return float(np.interp(z, _TURN_Z, _TURN_K))


def point_added_masses(body: Body, panels: Panels, first: int, density: float) -> F64:
    """The added mass m_p (kg) each quadrature point ``first .. first + panels.count`` of one
    box carries along its normal: the box's value along that axis, shared by the two faces
    of that normal and over their points by area."""
    size = body.size
    face_area = (size[1] * size[2], size[0] * size[2], size[0] * size[1])
    per_axis = [box_added_mass(size[i], size[(i + 1) % 3], size[(i + 2) % 3], density)
                for i in range(3)]  # fmt: skip
    out = np.zeros(panels.count)
    for i, k in enumerate(range(first, first + panels.count)):
        axis = int(np.argmax(np.abs(panels.normals[k])))
        out[i] = per_axis[axis] * panels.areas[k] / (2.0 * face_area[axis])
    return out


def lever_points(body: Body, panels: Panels, first: int) -> F64:
    """Where each quadrature point ``first .. first + panels.count`` of one box carries its
    added mass (m, body frame): its offset within its face shortened by sqrt(k) along each
    in-plane axis, so a face turning about the other one has k times strip theory's added
    inertia (:func:`turning_factor`); the offset along the normal is kept."""
    size, center = body.size, np.asarray(body.center, dtype=float)
    out = np.array(panels.centers[first : first + panels.count], dtype=float)
    for i, k in enumerate(range(first, first + panels.count)):
        axis = int(np.argmax(np.abs(panels.normals[k])))
        for lever_axis in ((axis + 1) % 3, (axis + 2) % 3):
            along = 3 - axis - lever_axis  # the face's other in-plane axis: the turning axis
            scale = math.sqrt(turning_factor(size[lever_axis], size[along]))
            out[i, lever_axis] = center[lever_axis] + scale * (
                out[i, lever_axis] - center[lever_axis]
            )
    return out


def body_added_mass(body: Body, panels: Panels, first: int, density: float) -> F64:
    """The 6x6 added-mass matrix of one box about its body origin, body frame, in MuJoCo's
    [angular; linear] order, from its quadrature points ``first .. first + panels.count``."""
    masses = point_added_masses(body, panels, first, density)
    levers = lever_points(body, panels, first)
    A = np.zeros((6, 6))
    for m, k in zip(masses, range(panels.count), strict=True):
        n = panels.normals[first + k]
        g = np.concatenate((np.cross(levers[k], n), n))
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
        # per quadrature point (kg) and where it acts, for the flow's part of the force
        self.point_masses = np.concatenate(
            [point_added_masses(b, panels, i * per, density) for i, b in enumerate(bodies)]
        )
        self.levers = np.concatenate(
            [lever_points(b, panels, i * per) for i, b in enumerate(bodies)]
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
