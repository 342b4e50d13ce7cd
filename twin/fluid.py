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

The flow's own forces, where the water moves (u(x, t) of :mod:`twin.flow`): an accelerating
or curving flow has a pressure gradient -grad p = rho Du/Dt (Euler's equation), which pushes a
box of volume V with rho V Du/Dt (the Froude-Krylov force; for a neutral body exactly the force
that keeps it with the water), with Du/Dt taken at the box centre: exact for a field whose
acceleration varies linearly over the box; the pressure's curvature over it is left out (in
a Rankine vortex at 1 m a 0.2 m box's mean Du/Dt is ~1% off its centre's, enough to move a
neutral body's orbit by 3% a revolution, since the vortex's force ~r⁻³ holds no orbit
stable: measured with a face-averaged Du/Dt). The added mass acts on the velocity
relative to the water, which adds m_p n [(w x n)·u + n·Du/Dt] at each point (see
:mod:`twin.added_mass`). Both are in ``xfrc_applied`` with drag and buoyancy, so the energy
books count their work as the fluid's (the water's pressure field does work on the body), and
the momentum keeper counts them as external forces; they are not in ``drag``.
"""

from __future__ import annotations

from typing import Literal

import numpy as np

from controller.config.schema import Config
from controller.errors import HardwareFault
from controller.interfaces import F64, I64
from twin.kernels.fluid import (
    QUADRATIC,
    STOKES,
    FluidArrays,
    Kinematics,
    fluid_forces_kernel,
    panel_positions_kernel,
)
from twin.panels import Panels

LAW_CODES: dict[str, int] = {"stokes": STOKES, "quadratic": QUADRATIC}
GRAVITY = 9.81  # m/s², matches the MJCF gravity
MAX_DRAG_STIFFNESS = 0.3  # h·c·A/m above which explicit linear drag errs by more than ~1%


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
        flow_density: fluid density for the pressure gradient of a moving flow (kg/m³);
            0 switches it off.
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
        flow_density: float = 0.0,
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
        self.displaced = np.ascontiguousarray(flow_density * volumes, dtype=float)
        self.point_added = np.zeros(n)  # kg a point; the plant fills it if added mass is on
        self.flow_accel = np.zeros((n, 3))  # Du/Dt at the panels; zero in a uniform flow
        self.center_accel = np.zeros((len(self.body_ids), 3))  # and at the box centres
        self.arrays = FluidArrays(
            self.law, self.coefs, self.friction, self.body_ids, self.root_ids, panels.centers,
            panels.normals, panels.areas, self.box_centers, self.buoyancy, self.flow, self.drag,
            self.body_faces, self.face_points, self.face_mid, self.face_half, self.displaced,
            self.point_added, self.flow_accel, self.center_accel,
        )  # fmt: skip

    def panel_positions(self, xpos: F64, xmat: F64) -> F64:
        """World positions of every panel centre (m), refreshed in place."""
        panel_positions_kernel(
            self.body_ids, self.panels.count, self.panels.centers, xpos, xmat, self.positions
        )
        return self.positions

    def center_positions(self, xpos: F64, xmat: F64) -> F64:
        """World positions of every box centre (m), a new (bodies, 3) array."""
        R = xmat[self.body_ids].reshape(-1, 3, 3)
        out: F64 = xpos[self.body_ids] + np.einsum("bij,bj->bi", R, self.box_centers)
        return out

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

        ``self.flow`` (world, m/s, one row per panel), ``self.flow_accel`` and
        ``self.center_accel`` (Du/Dt, m/s², at the panels and the box centres) are used when
        ``use_flow`` is set; the caller fills them (:meth:`panel_positions`,
        :meth:`center_positions`) for position-dependent flows.
        """
        kin = Kinematics(xpos, xmat, xipos, cvel, subtree_com)
        fluid_forces_kernel(self.arrays, kin, use_flow, xfrc)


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


def check_drag_stiffness(config: Config, h: float) -> None:
    """HardwareFault if the config's Stokes drag is too stiff for the physics step ``h`` (s).

    Explicit drag on a light box is accurate only while h·lambda is small, where
    lambda = c·A/m is the rate at which Stokes drag (c = 1000·eta) on its largest face A
    stops the box of mass m (the same rate holds for a slab turning about one end).
    Measured on the humanoid under Euler at eta 20 against the converged reference
    (``bench/twin_tradeoff.py``): forward-distance error 0.2% or less up to h·lambda =
    0.28, 0.5% at 0.33, 1.4% at 0.4, 2.4% at 0.5."""
    fluid = config.fluid
    if fluid.model != "stokes":
        return
    robot = config.robot
    rates = []
    for b in robot.bodies:
        sx, sy, sz = b.size
        face = max(sx * sy, sy * sz, sx * sz)
        rates.append(1000.0 * fluid.viscosity * face / robot.mass_of(b))
    worst = max(rates)
    if h * worst > MAX_DRAG_STIFFNESS:
        body = robot.bodies[rates.index(worst)].name
        raise HardwareFault(
            f"Stokes drag at viscosity {fluid.viscosity:g} is too stiff for "
            f"sim.timestep={h:g} s: h·c·A/m = {h * worst:.2f} on {body} (above "
            f"{MAX_DRAG_STIFFNESS:g}, where the explicit drag loses accuracy); use "
            f"sim.timestep <= {MAX_DRAG_STIFFNESS / worst:.2g}"
        )
