"""Momentum bookkeeping of the free-floating swimmer: internal forces never move its centre.

MuJoCo integrates in joint coordinates, where the mass matrix changes with the pose. Its
semi-implicit (and implicit) Euler steps then keep the whole body's linear and angular
momentum only to O(dt): every stroke leaks a little spurious momentum, and in a vacuum the
centre of mass drifts (0.23 m over the default run at 2 ms). The physics says exactly how the
whole-body quantities evolve, whatever the joints do:

- linear momentum:            dP/dt = F_ext            (gravity + fluid + buoyancy)
- angular momentum about COM: dL/dt = tau_ext (about the COM)
- centre of mass:             dc/dt = P / M

:class:`MomentumKeeper` integrates these three with the same semi-implicit Euler rule the
step uses (P and L with this step's forces, c with the new P) and, after each step, moves
the free root so the state carries exactly those values: a velocity twist on the root
(every body gets the same rigid-body velocity change, so joint rates are untouched) and a
translation of the root (every body moves by the same vector). The error it removes is
measured one step late, at the next step's kinematics, and the twist is built from that
step's geometry (COM, root pose, composite inertia), so the state is never off by more than
one step's integration error and the error never accumulates.

Under ``fluid.model: mujoco`` the balance takes MuJoCo's fluid force at the start of the
step; the implicit integrators also apply its velocity derivative, which the balance then
removes, so that baseline's fluid damping acts explicitly on the whole body's momentum.
Momentum is taken from MuJoCo's own com-based body inertias and velocities (``cinert``,
``cvel``, ``crb``).
"""

from __future__ import annotations

import numpy as np

from controller.interfaces import F64
from twin.kernels.momentum import balance, correct, measure


class MomentumKeeper:
    """Holds the whole body's L, P and COM to their exact evolution (see the module doc).

    Args:
        first, last: MuJoCo body ids of the swimmer's tree (``last`` exclusive).
        root: body id of the free root; ``qadr``/``dadr`` its joint's qpos/qvel addresses.
        mass: total mass (kg); ``gravity`` (m/s², world); ``dt`` the physics step (s).
    """

    def __init__(
        self,
        first: int,
        last: int,
        root: int,
        qadr: int,
        dadr: int,
        mass: float,
        gravity: F64,
        dt: float,
    ) -> None:
        self.first, self.last, self.root = first, last, root
        self.qadr, self.dadr = qadr, dadr
        self.mass, self.dt = mass, dt
        self.weight = mass * np.asarray(gravity, dtype=float)
        self.target = np.zeros(9)  # L (about COM), P, COM
        self.measured = np.zeros(9)
        self.error = np.zeros(9)
        self.wrench = np.zeros(6)  # torque about COM, force (N·m, N, world)
        self.root_force = np.zeros(9)  # on the root: MuJoCo's fluid model or the added mass
        self.com = np.zeros(3)
        self.xpos_root = np.zeros(3)
        self.xmat_root = np.zeros(9)
        self.crb = np.zeros(10)

    def reset(self, cinert: F64, cvel: F64, subtree_com: F64) -> None:
        """Take the current state (fresh kinematics) as the truth."""
        measure(self.first, self.last, self.root, cinert, cvel, subtree_com, self.target)
        self.error[:] = 0.0

    def after_forces(
        self,
        cinert: F64,
        cvel: F64,
        subtree_com: F64,
        crb: F64,
        xpos: F64,
        xmat: F64,
        xipos: F64,
        xfrc: F64,
    ) -> None:
        """Call after ``mj_step1`` and after every external force of the step is set: measure
        the error of the state and advance the targets by one step."""
        balance(
            self.first,
            self.last,
            self.root,
            self.mass,
            self.dt,
            cinert,
            cvel,
            subtree_com,
            crb,
            xpos,
            xmat,
            xipos,
            xfrc,
            self.weight,
            self.root_force,
            self.target,
            self.measured,
            self.error,
            self.com,
            self.xpos_root,
            self.xmat_root,
            self.crb,
            self.wrench,
        )

    def after_step(self, qpos: F64, qvel: F64) -> float:
        """Call after ``mj_step2``: move the new state onto the targets; return the kinetic
        energy (J) that added."""
        added: float = correct(
            qpos,
            qvel,
            self.qadr,
            self.dadr,
            self.mass,
            self.dt,
            self.error,
            self.target,
            self.crb,
            self.com,
            self.xpos_root,
            self.xmat_root,
        )
        return added
