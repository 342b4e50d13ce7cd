"""The twin as a :class:`controller.interfaces.Hardware`: MuJoCo physics under the controller."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, Literal

import mujoco
import numpy as np

from controller.config.schema import Config
from controller.errors import HardwareFault, InputError
from controller.interfaces import F64, BodyPose, JointCommand, JointState
from controller.stroke.servo_model import RAD_PER_TICK, VELOCITY_UNIT, ServoModel
from twin.added_mass import AddedMass
from twin.builder import ROOT_JOINT, build_mjcf
from twin.energy import Actuation, EnergyLedger
from twin.flow import FlowField, check_flow, make_flow
from twin.fluid import FluidForces, check_drag_stiffness
from twin.kernels import stepper
from twin.kernels.energy import CORRECTION
from twin.kernels.momentum import add_impulse, passive_on_root
from twin.kernels.stepper import health, run_steps
from twin.mjlog import keep_warnings_in_memory
from twin.momentum import MomentumKeeper
from twin.panels import robot_panels
from twin.tick import pack_tick


class SimulationDiverged(HardwareFault):
    """The physics blew up (non-finite state, runaway speed or a MuJoCo instability warning)."""


class TwinHardware:
    """MuJoCo drag twin of a robot description.

    Joint order is the robot's; torques are held for one control period of ``substeps``
    physics steps. Fluid drag and buoyancy are applied every physics step from the
    kinematics of that step (``mj_step1`` -> forces -> ``mj_step2``).

    A robot with a servo bus gets its servos modelled (:class:`ServoModel`): a torque command
    becomes a goal current (host PD), a position command drives the servo PID (servo PD),
    either way limited by the motor's speed-torque line every physics step; angles read back
    in whole encoder ticks and rates in whole velocity units.
    """

    def __init__(self, config: Config, source: str = "config") -> None:
        self.config = config
        self.source = source
        self.joints: tuple[str, ...] = config.robot.hinge_names
        keep_warnings_in_memory()  # no MUJOCO_LOG.TXT in the working directory
        self.xml = build_mjcf(config)
        try:
            self.model = mujoco.MjModel.from_xml_string(self.xml)
        except ValueError as exc:  # a model MuJoCo refuses: the config's fault
            why = " ".join(str(exc).split())
            raise InputError(source, "robot", f"MuJoCo refuses the model: {why}") from None
        self.data = mujoco.MjData(self.model)
        m = self.model
        self._qadr = np.array([m.joint(n).qposadr[0] for n in self.joints], dtype=np.int64)
        self._dadr = np.array([m.joint(n).dofadr[0] for n in self.joints], dtype=np.int64)
        self._act = np.array([m.actuator(n).id for n in self.joints], dtype=np.int64)
        self._limit = np.array([h.torque_limit for h in config.robot.hinges])
        self.body_names = tuple(b.name for b in config.robot.bodies)
        self._body_ids = np.array([m.body(n).id for n in self.body_names], dtype=np.int64)
        self._root_body = int(self._body_ids[0])
        self._root_qadr = int(m.joint(ROOT_JOINT).qposadr[0])
        self.substeps = config.substeps
        self.flow: FlowField = make_flow(config.fluid.flow, source)
        self.fluid = self._make_fluid()
        if self.fluid is not None and not self.flow.steady_uniform:
            mujoco.mj_forward(self.model, self.data)  # the panels where the run starts
            points = self.fluid.panel_positions(self.data.xpos, self.data.xmat).copy()
            check_flow(self.flow, points, source)
        self._drag_sum = np.zeros((len(self._body_ids), 3))
        self._armed = False
        self._opened = False
        self.servos = ServoModel.from_config(config) if config.bus is not None else None
        n = len(self.joints)
        self._lower = np.array([h.range_rad[0] for h in config.robot.hinges])
        self._upper = np.array([h.range_rad[1] for h in config.robot.hinges])
        self._mode = "torque"
        self._goal = np.zeros(n)  # A (torque mode with servos), rad (position mode)
        self._integral = np.zeros(n)  # rad·s, the servo PID's integral
        self.enabled = np.ones(n)  # 1 where a servo's motor is driven (mock bus: torque on)
        self._pd = config.bus is None  # the muscle layer's PD runs as MuJoCo actuators
        self._kp = np.array([h.kp for h in config.robot.hinges])
        self._kd = np.array([h.kd for h in config.robot.hinges])
        root_joint = m.joint(ROOT_JOINT)
        tree = np.nonzero(m.body_rootid == self._root_body)[0]
        self.momentum = MomentumKeeper(
            int(tree.min()),
            int(tree.max()) + 1,
            self._root_body,
            int(root_joint.qposadr[0]),
            int(root_joint.dofadr[0]),
            float(m.body_subtreemass[self._root_body]),
            m.opt.gravity.copy(),
            float(m.opt.timestep),
        )
        motors = Actuation(self._dadr, self._act, self._limit, self._pd)
        self.ledger = EnergyLedger(m, self.data, motors, config.fluid.model == "mujoco")
        self.added = self._make_added_mass()
        if self.added is not None and self.fluid is not None:
            self.fluid.point_added[:] = self.added.point_masses
        self._packed = self._pack()
        self._h = float(m.opt.timestep)
        self._warnings = self.data.warning.number
        self._health = np.zeros(1)

    def _make_fluid(self) -> FluidForces | None:
        fluid = self.config.fluid
        if fluid.model == "none" and not fluid.buoyancy:
            return None
        robot = self.config.robot
        law: Literal["stokes", "quadratic", "none"] = "none"
        if fluid.model in ("stokes", "quadratic"):
            law = "stokes" if fluid.model == "stokes" else "quadratic"
        n = len(robot.bodies)
        if law == "stokes":
            coefs = np.full(n, 1000.0 * fluid.viscosity)
        else:
            cd = [fluid.body_drag_coefficients.get(b.name, fluid.drag_coefficient)
                  for b in robot.bodies]  # fmt: skip
            coefs = 0.5 * fluid.density * np.array(cd)
        friction = 0.5 * fluid.density * fluid.skin_friction if law == "quadratic" else 0.0
        return FluidForces(
            robot_panels(robot.bodies, fluid.panels, fluid.shield_joined_faces),
            self._body_ids,
            self.model.body_rootid[self._body_ids],
            np.array([b.center for b in robot.bodies], dtype=float),
            np.array([b.volume for b in robot.bodies]),
            law,
            coefs,
            friction,
            fluid.density if fluid.buoyancy else 0.0,
            flow_density=0.0 if law == "none" else fluid.density,
        )

    def _make_added_mass(self) -> AddedMass | None:
        fluid = self.config.fluid
        if self.fluid is None or fluid.model != "quadratic" or not fluid.added_mass:
            return None
        try:
            return AddedMass(self.model, self._body_ids, self.config.robot.bodies,
                             self.fluid.panels, fluid.density)  # fmt: skip
        except ValueError as exc:
            raise InputError(self.source, "fluid.added_mass", f"{exc}; or set it false") from None

    # -- Hardware ---------------------------------------------------------------------------

    def open(self) -> None:
        """Reset to the reference pose; load the drag kernels now, not in the first tick.

        Refuses (HardwareFault) a linear drag too stiff for the timestep to stay accurate.
        """
        check_drag_stiffness(self.config, float(self.model.opt.timestep))
        mujoco.mj_resetData(self.model, self.data)
        self._settle()
        self._opened = True

    def arm(self) -> None:
        """Let torques through."""
        if not self._opened:
            raise HardwareFault("arm() before open()")
        self._armed = True
        self._apply_arming()

    def read(self) -> JointState:
        """Hinge angles and rates, and the torque each motor applied, averaged over the
        physics steps since the last read (servo robots: angles in whole encoder ticks,
        rates in whole velocity units, as the servos report them)."""
        d = self.data
        q = d.qpos[self._qadr].copy()
        dq = d.qvel[self._dadr].copy()
        if self.servos is not None:
            q = np.round(q / RAD_PER_TICK) * RAD_PER_TICK
            dq = np.round(dq / VELOCITY_UNIT) * VELOCITY_UNIT
        effort, power = self.ledger.take_joint_means()
        return JointState(t=float(d.time), q=q, dq=dq, effort=effort, power=power)

    def motor_torques(self) -> F64:
        """Each motor's torque at this instant (N·m), as a servo's Present Current reads it."""
        out: F64 = self.data.actuator_force[self._act].copy()
        return out

    def write(self, cmd: JointCommand) -> None:
        """Hold a command until the next write.

        A robot without servos takes desired angles (rad, clamped to the joint limits): its
        PD runs inside the physics at every step. A servo robot takes torques (N·m, clamped
        to each hinge's torque limit, sent as goal current) or desired angles (the servo PID).
        """
        if self._pd:
            if cmd.mode != "position":
                raise HardwareFault(
                    "this twin runs the PD at every physics step: send desired angles"
                )
            self.data.ctrl[self._act] = np.clip(cmd.values, self._lower, self._upper)
            return
        if cmd.mode == "torque":
            tau = np.clip(cmd.values, -self._limit, self._limit)
            assert self.servos is not None
            self._goal = tau / self.servos.torque_constant
        else:
            goal = np.clip(cmd.values, self._lower, self._upper)
            if self._mode != "position":
                self._integral[:] = 0.0
            self._goal = goal
        self._mode = cmd.mode

    def wait(self) -> float:
        """Step physics through one control period; return the simulated time (s)."""
        self._drag_sum[:] = 0.0
        if self._packed is not None:
            code = run_steps(
                self.model._address, self.data._address, self.substeps, self._h,
                *self._packed, self._drag_sum, self._warnings, self._health,
            )  # fmt: skip
            self._raise_unhealthy(code)
        else:
            for _ in range(self.substeps):
                self.step()
            self.check()
        return float(self.data.time)

    @property
    def compiled(self) -> bool:
        """True if a control tick is one compiled call (else it steps from Python)."""
        return self._packed is not None

    def _pack(self) -> tuple[Any, ...] | None:
        """The arrays of one compiled tick (:func:`twin.tick.pack_tick`), or ``None`` where a
        tick must step from Python: servos to model, or a flow to re-evaluate."""
        if not (stepper.AVAILABLE and self._pd and self.flow.steady_uniform):
            return None
        return pack_tick(
            self.model, self.data, self.fluid, self.config.robot.bodies[0], self._body_ids[:1],
            self.momentum, self.ledger, self.added, use_flow=not self.flow.still,
            mujoco_fluid=self.config.fluid.model == "mujoco",
        )  # fmt: skip

    def close(self) -> None:
        """Zero every motor torque."""
        self._armed = False
        self._goal[:] = 0.0
        self._mode = "torque"
        self._apply_arming()

    # -- twin specifics ---------------------------------------------------------------------

    def _apply_arming(self) -> None:
        """Unarmed motors are limp: PD actuators get zero gain, motors zero torque."""
        m = self.model
        if self._pd:
            on = 1.0 if self._armed else 0.0
            m.actuator_gainprm[self._act, 0] = on * self._kp
            m.actuator_biasprm[self._act, 1] = -on * self._kp
            m.actuator_biasprm[self._act, 2] = -on * self._kd
        else:
            self.data.ctrl[:] = 0.0

    def step(self) -> None:
        """One physics step: fluid forces from this step's kinematics, the momentum kept."""
        m, d = self.model, self.data
        if self.servos is not None:
            self._servo_torques()
        mujoco.mj_step1(m, d)
        fluid, mom, am = self.fluid, self.momentum, self.added
        if fluid is not None:
            self.apply_fluid(refresh_flow=not self.flow.steady_uniform)
            self._drag_sum += fluid.drag[:, :3]
        if am is not None:
            am.before_step2(d)
            mujoco.mj_factorM(m, d)
        if self.config.fluid.model == "mujoco" or am is not None:
            src = d.qfrc_applied if am is not None else d.qfrc_passive
            passive_on_root(src, mom.dadr, d.xpos[mom.root], d.xmat[mom.root], mom.root_force)
        mom.after_forces(
            d.cinert, d.cvel, d.subtree_com, d.crb, d.xpos, d.xmat, d.xipos, d.xfrc_applied
        )
        self.ledger.before_step2()
        mujoco.mj_step2(m, d)
        self.ledger.after_step2()
        if am is not None:
            am.after_step2(d, self.ledger.v0, self._h)
            self.ledger.book_added_mass(d.qfrc_applied, am.reaction)
            add_impulse(am.reaction_negated(), mom.dadr, self._h, mom.mass, mom.com,
                        mom.xpos_root, mom.xmat_root, mom.target)  # fmt: skip
        self.ledger.work[CORRECTION] += mom.after_step(d.qpos, d.qvel)

    def _servo_torques(self) -> None:
        """Motor torques for this physics step from the held command and the shaft speeds."""
        servos, d = self.servos, self.data
        assert servos is not None
        if not self._armed:
            d.ctrl[self._act] = 0.0
            return
        w = d.qvel[self._dadr]
        if self._mode == "torque":
            d.ctrl[self._act] = self.enabled * servos.from_current(self._goal, w)
            return
        error = self._goal - d.qpos[self._qadr]
        self._integral += error * self.model.opt.timestep * self.enabled
        duty = servos.position_duty(error, self._integral, w)
        d.ctrl[self._act] = self.enabled * servos.from_duty(duty, w)

    def set_pose(self, q: F64) -> None:
        """Place the hinges at ``q`` (rad), at rest, with the whole-body COM at the origin."""
        d = self.data
        d.qpos[self._qadr] = q
        d.qvel[:] = 0.0
        if self._pd:
            d.ctrl[self._act] = np.clip(q, self._lower, self._upper)
        mujoco.mj_forward(self.model, self.data)
        d.qpos[self._root_qadr : self._root_qadr + 3] -= d.subtree_com[self._root_body]
        self._settle()

    def _settle(self) -> None:
        """Fresh kinematics of the current state; it becomes the momentum balance's start,
        and the flow at the panels and the compiled kernels are loaded outside any tick."""
        m, d = self.model, self.data
        mujoco.mj_forward(m, d)
        self.momentum.reset(d.cinert, d.cvel, d.subtree_com)
        self.ledger.reset()
        self._apply_arming()
        if self.fluid is not None:
            self.fluid.panel_positions(d.xpos, d.xmat)
            self.apply_fluid(refresh_flow=True)
            d.xfrc_applied[:] = 0.0

    def apply_fluid(self, refresh_flow: bool = True) -> None:
        """Write drag and buoyancy from the current kinematics into ``xfrc_applied``.

        Call after ``mj_step1`` or ``mj_forward``. ``refresh_flow`` re-evaluates u(x, t) at
        the panels; a steady uniform flow keeps the values it was primed with.
        """
        fluid, d = self.fluid, self.data
        if fluid is None:
            return
        if refresh_flow and not self.flow.still:
            pts = fluid.panel_positions(d.xpos, d.xmat)
            fluid.flow[:] = self.flow.velocity(pts, float(d.time))
            if self.flow.acceleration is not None:  # one call: panels, then box centres
                both = np.concatenate((pts, fluid.center_positions(d.xpos, d.xmat)))
                accel = self.flow.acceleration(both, float(d.time))
                fluid.flow_accel[:] = accel[: len(pts)]
                fluid.center_accel[:] = accel[len(pts) :]
        fluid.apply(
            d.xpos, d.xmat, d.xipos, d.cvel, d.subtree_com, d.xfrc_applied, not self.flow.still
        )

    def pose(self) -> BodyPose:
        """Whole-body centre of mass (m) and the root body's heading about z (rad), from the
        kinematics of the last physics step (at most one step old: 0.5 ms by default)."""
        R = self.data.xmat[self._root_body]
        return BodyPose(
            com=self.data.subtree_com[self._root_body].copy(),
            heading=math.atan2(R[3], R[0]),
            quat=self.data.xquat[self._root_body].copy(),
        )

    def body_rates(self) -> F64:
        """The root body's angular velocity in its own axes (rad/s: roll, pitch, yaw rates)."""
        d, b = self.data, self._root_body
        R = d.xmat[b].reshape(3, 3)
        out: F64 = R.T @ d.cvel[b, :3]  # cvel's angular part is in world axes
        return out

    def drag_forces(self) -> F64:
        """Mean fluid drag force on each body over the last control period (N, world)."""
        return self._drag_sum / self.substeps

    def check(self) -> None:
        """Raise :class:`SimulationDiverged` if the physics blew up."""
        d, mom = self.data, self.momentum
        code = health(d.qpos, d.qvel, d.warning.number, mom.dadr, mom.target, mom.mass,
                      self._health)  # fmt: skip
        self._raise_unhealthy(code)

    def _raise_unhealthy(self, code: int) -> None:
        d, top = self.data, float(self._health[0])
        if code == stepper.WARNED:
            name = mujoco.mjtWarning(int(top)).name
            raise SimulationDiverged(f"MuJoCo warning {name} at t={d.time:.3f} s")
        if code == stepper.NON_FINITE:
            raise SimulationDiverged(f"non-finite state at t={d.time:.3f} s")
        if top > self.config.sim.max_speed:
            raise SimulationDiverged(
                f"a joint or body moved at {top:.1f} (m/s or rad/s, relative to the centre of "
                f"mass) at t={d.time:.3f} s, beyond sim.max_speed={self.config.sim.max_speed:g}"
            )


class DragProbe:
    """Telemetry: mean fluid force on each body over the tick, the paper's force vectors."""

    def __init__(self, twin: TwinHardware) -> None:
        self.twin = twin
        self.columns = tuple(f"drag_{b}_{a}" for b in twin.body_names for a in "xyz")

    def sample(self) -> Sequence[float]:
        """Forces in N, world frame; NaN where MuJoCo's own model hides the per-body split."""
        if self.twin.fluid is None:
            return [math.nan] * len(self.columns)
        return self.twin.drag_forces().ravel().tolist()
