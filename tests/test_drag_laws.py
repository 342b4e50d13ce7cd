"""The drag laws against analytic cases: plates in still fluid and in a current, terminal
velocity, a spinning plate, and the kernel's kinematics against MuJoCo's own."""

from __future__ import annotations

import math
from typing import Any

import mujoco
import numpy as np
import pytest

from controller.config.robot import Body, Hinge, Joint
from controller.config.schema import load_config
from tests.helpers import (
    ROOT,
    WATER,
    box_config,
    fluid_wrench,
    fluid_wrench_total,
    set_root_velocity,
    twin_at_rest,
)
from twin.panels import box_panels, robot_panels
from twin.plant import TwinHardware

PLATE = (0.4, 0.3, 0.01)  # m: a thin plate, broad faces normal to z
G = 9.81


@pytest.mark.parametrize("model", ["stokes", "quadratic"])
def test_plate_translating_broadside(model: str) -> None:
    eta, rho, cd, v = 0.2, WATER, 1.1, 0.7
    tw = twin_at_rest(box_config(PLATE, WATER, {"model": model, "viscosity": eta}))
    set_root_velocity(tw, (0, 0, -v))
    f = fluid_wrench(tw)
    area = PLATE[0] * PLATE[1]
    edges = 2 * (PLATE[0] + PLATE[1]) * PLATE[2]  # water: skin friction on the thin edges
    quadratic = 0.5 * rho * (cd * area + 0.004 * edges) * v * v
    expected = 1000 * eta * area * v if model == "stokes" else quadratic
    np.testing.assert_allclose(f[:3], [0, 0, expected], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(f[3:], 0, atol=1e-12)


@pytest.mark.parametrize("model", ["stokes"])
def test_box_projected_area_any_direction(model: str) -> None:
    """Stokes, summed over faces: F = -c A_proj(V) V with A_proj = sum over axes of A_i |V̂_i|."""
    size = (0.3, 0.2, 0.1)
    rng = np.random.default_rng(3)
    tw = twin_at_rest(box_config(size, WATER, {"model": model, "viscosity": 0.1}))
    areas = np.array([size[1] * size[2], size[0] * size[2], size[0] * size[1]])
    for _ in range(5):
        vel = rng.normal(size=3)
        set_root_velocity(tw, vel)
        f = fluid_wrench(tw)
        speed = np.linalg.norm(vel)
        a_proj = float(areas @ np.abs(vel / speed))
        np.testing.assert_allclose(f[:3], -100.0 * a_proj * vel, rtol=1e-12)


def test_quadratic_box_cross_flow_and_friction_any_direction() -> None:
    """Water, summed over a box's faces translating at V: along each axis i the leading face
    gives pressure 1/2 rho Cd A_i V_i² against V_i, and the four faces parallel to axis i give
    friction 1/2 rho Cf (their area) |V_t| V_i, V_t the velocity along their plane."""
    size = np.array([0.3, 0.2, 0.1])
    cd, cf = 1.1, 0.004
    tw = twin_at_rest(box_config(tuple(size), WATER, {"model": "quadratic"}))
    rng = np.random.default_rng(5)
    areas = np.array([size[1] * size[2], size[0] * size[2], size[0] * size[1]])
    for _ in range(5):
        vel = rng.normal(size=3)
        set_root_velocity(tw, vel)
        expected = -0.5 * WATER * cd * areas * np.abs(vel) * vel
        for face in range(3):  # the two faces normal to axis `face`
            vt = vel.copy()
            vt[face] = 0.0
            expected += -0.5 * WATER * cf * 2 * areas[face] * np.linalg.norm(vt) * vt
        np.testing.assert_allclose(fluid_wrench(tw)[:3], expected, rtol=1e-12)


def test_oblique_plate_gets_lift() -> None:
    """A plate at 30 degrees to the flow feels 1/2 rho Cd A (V sin 30)² along its normal: a
    force with a component across the flow (lift), which the projected-area law lacked."""
    v, alpha = 1.2, math.radians(30)
    tw = twin_at_rest(box_config(PLATE, WATER, {"model": "quadratic", "skin_friction": 0.0}))
    set_root_velocity(tw, (v * math.cos(alpha), 0.0, -v * math.sin(alpha)))
    f = fluid_wrench(tw)
    area = PLATE[0] * PLATE[1]
    normal = 0.5 * WATER * 1.1 * area * (v * math.sin(alpha)) ** 2
    edge = 0.5 * WATER * 1.1 * PLATE[1] * PLATE[2] * (v * math.cos(alpha)) ** 2
    np.testing.assert_allclose(f[:3], [-edge, 0.0, normal], rtol=1e-12)


def test_skin_friction_on_a_plate_moving_edgewise() -> None:
    """In its own plane a thin plate feels friction on both wetted faces,
    2 · 1/2 rho Cf A V², plus the pressure on its thin leading edge."""
    v, cf = 0.8, 0.004
    tw = twin_at_rest(box_config(PLATE, WATER, {"model": "quadratic", "skin_friction": cf}))
    set_root_velocity(tw, (0.0, v, 0.0))
    f = fluid_wrench(tw)
    area = PLATE[0] * PLATE[1]
    edge_area = PLATE[0] * PLATE[2]
    friction = 0.5 * WATER * cf * (2 * area + 2 * PLATE[1] * PLATE[2]) * v * v
    pressure = 0.5 * WATER * 1.1 * edge_area * v * v
    np.testing.assert_allclose(f[:3], [0.0, -(friction + pressure), 0.0], rtol=1e-12)


def test_plate_in_uniform_current_pushes_downstream_and_is_carried() -> None:
    eta, u = 0.2, np.array([0.5, 0.0, 0.0])
    fluid = {"model": "stokes", "viscosity": eta, "flow": {"kind": "uniform", "velocity": list(u)}}
    size = (0.01, 0.3, 0.4)  # broad faces normal to x, facing the current
    tw = twin_at_rest(box_config(size, WATER, fluid))
    f = fluid_wrench(tw)
    np.testing.assert_allclose(f[:3], 1000 * eta * size[1] * size[2] * u, rtol=1e-12)
    # a neutrally buoyant plate released in the current ends up moving with it
    tw = twin_at_rest(box_config(size, WATER, fluid))
    for _ in range(3000):
        tw.step()
    np.testing.assert_allclose(tw.data.qvel[:3], u, atol=1e-3)


@pytest.mark.parametrize("model", ["stokes", "quadratic"])
def test_box_settles_at_terminal_velocity(model: str) -> None:
    size, density, eta = (0.2, 0.2, 0.05), 2000.0, 0.2
    tw = twin_at_rest(box_config(size, density, {"model": model, "viscosity": eta}))
    volume = size[0] * size[1] * size[2]
    weight = (density - WATER) * volume * G  # net of buoyancy, N
    area = size[0] * size[1]
    if model == "stokes":
        expected = weight / (1000 * eta * area)
    else:
        side = 2 * (size[0] + size[1]) * size[2]  # wetted faces along the fall: friction
        expected = math.sqrt(2 * weight / (WATER * (1.1 * area + 0.004 * side)))
    for _ in range(4000):
        tw.step()
    vz = tw.data.qvel[2]
    assert vz < 0
    assert abs(-vz - expected) / expected < 2e-3
    np.testing.assert_allclose(tw.data.qvel[[0, 1, 3, 4, 5]], 0, atol=1e-9)


def test_spinning_plate_torque_is_exact_at_the_default_resolution() -> None:
    """A plate spinning about its in-plane mid-line: quadratic torque = rho Cd w omega² (L/2)⁴/4,
    Stokes torque = 1000 eta w omega (L/2)³ · 2/3, from the exact integrals. Each panel has
    2 x 2 Gauss points (exact for a cubic), and with an even panel count the mid-line, where
    the face stops moving into the fluid, is a panel edge: the torque is exact (but for the
    plate's 1 mm edges). A single
    panel straddles that kink (measured 23% low, quadratic)."""
    L, w, omega, eta = 0.4, 0.3, 2.0, 0.2
    exact = {
        "quadratic": WATER * 1.1 * w * omega**2 * (L / 2) ** 4 / 4,
        "stokes": 1000 * eta * w * omega * (L / 2) ** 3 * 2 / 3,
    }
    for model, torque in exact.items():
        for n in (1, 2, 4):
            fluid = {"model": model, "viscosity": eta}
            tw = twin_at_rest(box_config((L, w, 1e-3), WATER, fluid, panels=n))
            set_root_velocity(tw, (0, 0, 0), (0, omega, 0))
            f = fluid_wrench(tw)
            np.testing.assert_allclose(f[:3], 0, atol=1e-12)
            assert f[4] < 0  # opposes the spin
            error = abs(torque + f[4]) / torque
            assert error < (0.3 if n == 1 else 1e-4), (model, n, error)  # 1e-4: the 1 mm edges


@pytest.mark.parametrize("model", ["stokes", "quadratic"])
def test_spinning_box_torque_converged_at_default_panels(model: str) -> None:
    """A box spinning about a tilted axis (no face plane lines up with the kinks): the
    default 2 panels per edge are within 1% of 8 (midpoint panels were 13-42% low at 2)."""
    size = (0.3, 0.2, 0.1)
    axis = np.array([0.3, 1.0, 0.5]) / np.linalg.norm([0.3, 1.0, 0.5])
    torques = []
    for n in (2, 8):
        tw = twin_at_rest(box_config(size, WATER, {"model": model, "viscosity": 0.2}, panels=n))
        set_root_velocity(tw, (0.05, 0, 0), 3.0 * axis)
        torques.append(fluid_wrench(tw)[3:])
    np.testing.assert_allclose(torques[0], torques[1], rtol=0.01)


def test_panel_areas_cover_every_face() -> None:
    size = (0.3, 0.2, 0.1)
    p = box_panels(size, (0.0, 0.0, 0.0), 3)
    assert p.count == 6 * 9 * 4  # 6 faces, 3 x 3 panels, 2 x 2 Gauss points
    total = 2 * (size[0] * size[1] + size[1] * size[2] + size[0] * size[2])
    assert math.isclose(float(p.areas.sum()), total, rel_tol=1e-12)
    half = np.asarray(size) / 2
    # every point lies on the face its normal names
    np.testing.assert_allclose(
        np.abs((p.centers * p.normals).sum(axis=1)), (half @ np.abs(p.normals.T))
    )


def test_kernel_matches_mujoco_object_velocities() -> None:
    """Independent check of the compiled kernel on the humanoid in a random state: panel
    velocities from mj_objectVelocity, forces and torques summed in numpy."""
    config = load_config(ROOT / "config" / "humanoid.yaml", ("fluid.model=quadratic",))
    tw = TwinHardware(config)
    tw.open()
    rng = np.random.default_rng(7)
    for name in tw.joints:
        tw.data.joint(name).qpos = rng.uniform(-0.5, 0.5)
    tw.data.qvel[:] = rng.normal(size=tw.model.nv)
    mujoco.mj_step1(tw.model, tw.data)
    fl = tw.fluid
    assert fl is not None
    tw.apply_fluid()
    for b, bid in enumerate(fl.body_ids):
        vel = np.zeros(6)
        mujoco.mj_objectVelocity(tw.model, tw.data, mujoco.mjtObj.mjOBJ_BODY, bid, vel, 1)
        ang, lin_com = vel[:3], vel[3:]  # body frame, linear velocity at the body's COM
        R = tw.data.xmat[bid].reshape(3, 3)
        com_local = R.T @ (tw.data.xipos[bid] - tw.data.xpos[bid])
        sel = fl.panels.body == b
        r = fl.panels.centers[sel]
        n = fl.panels.normals[sel]
        area = fl.panels.areas[sel]
        v = lin_com + np.cross(ang, r - com_local)
        un = (v * n).sum(axis=1)
        vt = v - un[:, None] * n
        name = tw.body_names[b]
        cd = config.fluid.body_drag_coefficients.get(name, config.fluid.drag_coefficient)
        pressure = 0.5 * WATER * cd * area * np.maximum(un, 0.0) ** 2
        friction = 0.5 * WATER * config.fluid.skin_friction * area * np.linalg.norm(vt, axis=1)
        forces = -pressure[:, None] * n - friction[:, None] * vt
        torque = np.cross(r - com_local, forces).sum(axis=0)
        np.testing.assert_allclose(fl.drag[b, :3], R @ forces.sum(axis=0), rtol=1e-9, atol=1e-9)
        np.testing.assert_allclose(fl.drag[b, 3:], R @ torque, rtol=1e-9, atol=1e-9)


def test_shielding_is_exact_whatever_the_panel_count() -> None:
    """Faces glued at joints are cut by exact rectangle overlaps: the humanoid's exposed area
    and its passive drag in a stream do not depend on the panel count (they swung 55-161 N
    at 1.5 m/s with centre-point shielding)."""
    config = load_config(ROOT / "config" / "humanoid.yaml")
    full = robot_panels(config.robot.bodies, 2, shield_joined=False).areas.sum()
    areas, drags = [], []
    for n in (1, 2, 3, 8):
        areas.append(robot_panels(config.robot.bodies, n).areas.sum())
        tw = TwinHardware(load_config(ROOT / "config" / "humanoid.yaml",
                                      ("fluid.model=quadratic", f"fluid.panels={n}")))  # fmt: skip
        tw.open()
        set_root_velocity(tw, (1.5, 0, 0))
        drags.append(-fluid_wrench_total(tw)[0])
    np.testing.assert_allclose(areas, areas[0], rtol=1e-12)
    assert 0.25 < full - areas[0] < 0.35  # m² shielded: torso/pelvis, hips, neck, shoulders
    np.testing.assert_allclose(drags, drags[0], rtol=1e-9)


def two_boxes() -> tuple[Body, Body]:
    """A 0.2 x 0.1 x 0.1 m box and, hinged to its +x face, a 0.1 m cube: the parent's +x face
    and the child's -x face (0.01 m² each) lie against each other."""
    hinge = Hinge(name="h", axis=(0, 0, 1), range_deg=(-90, 90), kp=1, kd=0.1, torque_limit=1)
    return (
        Body(name="parent", size=(0.2, 0.1, 0.1), mass_share=0.5),
        Body(name="child", parent="parent", anchor=(0.1, 0, 0), center=(0.05, 0, 0),
             size=(0.1, 0.1, 0.1), mass_share=0.5, joint=Joint(name="j", hinges=(hinge,))),
    )  # fmt: skip


def test_joined_faces_are_shielded_on_both_sides_of_the_joint() -> None:
    """Both faces of a joint meet no fluid: the parent's face under its child and the child's
    face on its parent; every other face keeps its whole area."""
    bodies = two_boxes()
    full = robot_panels(bodies, 2, shield_joined=False)
    cut = robot_panels(bodies, 2)
    for b, normal in ((0, (1, 0, 0)), (1, (-1, 0, 0))):
        face = (cut.body == b) & (cut.normals == normal).all(axis=1)
        assert math.isclose(float(full.areas[face].sum()), 0.01, rel_tol=1e-12)
        assert float(cut.areas[face].sum()) == 0.0, (bodies[b].name, normal)
    assert math.isclose(float(full.areas.sum() - cut.areas.sum()), 0.02, rel_tol=1e-12)


def test_the_twin_shields_joined_faces_unless_told_not_to() -> None:
    """``fluid.shield_joined_faces`` (default on) reaches the twin's fluid model."""
    path = ROOT / "config" / "humanoid.yaml"
    areas = {}
    for on in (True, False):
        config = load_config(path, (f"fluid.shield_joined_faces={str(on).lower()}",))
        tw = TwinHardware(config)
        tw.open()
        assert tw.fluid is not None
        areas[on] = float(tw.fluid.panels.areas.sum())
        want = robot_panels(config.robot.bodies, config.fluid.panels, on).areas.sum()
        assert math.isclose(areas[on], float(want), rel_tol=1e-12)
    assert areas[False] - areas[True] > 0.25  # m²: torso/pelvis, hips, neck, shoulders


@pytest.mark.parametrize("speed", [1.0, 1.5, 2.0])
def test_humanoid_passive_drag_matches_gliding_humans(speed: float) -> None:
    """The humanoid held rigid in the streamline, moving through still water: within 20% of
    the passive drag measured on gliding swimmers, ~23.5 v² N over 0.9-1.5 m/s (Narita et
    al., J. Biomech. 2017). Flat-plate Cd on every face gave 72 v² N; the twin now gives
    22.7 v² N (head and torso Cd calibrated, see config/humanoid.yaml)."""
    tw = TwinHardware(load_config(ROOT / "config" / "humanoid.yaml", ("fluid.model=quadratic",)))
    tw.open()
    set_root_velocity(tw, (speed, 0, 0))
    drag = -fluid_wrench_total(tw)[0]
    assert abs(drag - 23.5 * speed**2) <= 0.2 * 23.5 * speed**2


@pytest.mark.parametrize("model", ["stokes", "quadratic"])
def test_current_on_a_turned_plate_is_seen_in_its_own_frame(model: str) -> None:
    """A plate yawed 90 degrees (its broad faces now normal to y) held in a current along y:
    the flow must be rotated into the body frame to push the broad faces."""
    u = np.array([0.0, 0.4, 0.0])
    fluid = {"model": model, "viscosity": 0.2, "flow": {"kind": "uniform", "velocity": list(u)}}
    size = (0.01, 0.3, 0.4)  # broad faces normal to the body's x
    tw = TwinHardware(box_config(size, WATER, fluid))
    tw.open()
    tw.data.qpos[3:7] = [math.cos(math.pi / 4), 0.0, 0.0, math.sin(math.pi / 4)]  # yaw +90
    tw._settle()
    f = fluid_wrench(tw)
    area = size[1] * size[2]
    push = 1000 * 0.2 * area * 0.4 if model == "stokes" else 0.5 * WATER * 1.1 * area * 0.16
    if model == "quadratic":  # plus skin friction on the four thin edges along the current
        push += 0.5 * WATER * 0.004 * 2 * size[0] * (size[1] + size[2]) * 0.16
    np.testing.assert_allclose(f[:3], [0.0, push, 0.0], rtol=1e-9, atol=1e-9)


def test_mujoco_baseline_has_drag_and_our_buoyancy() -> None:
    """Under ``fluid.model: mujoco`` MuJoCo's ellipsoid model (density and viscosity in the
    MJCF) drags a body through still water, and the twin adds the buoyancy it lacks."""
    config = load_config(ROOT / "config" / "humanoid.yaml", ("fluid.model=mujoco",))
    tw = TwinHardware(config)
    tw.open()
    assert tw.model.opt.density == 1000.0
    set_root_velocity(tw, (1.5, 0, 0))
    mujoco.mj_step1(tw.model, tw.data)
    assert tw.data.qfrc_passive[0] < -10.0  # N: MuJoCo's own drag on the root's x
    tw.apply_fluid()
    volume = sum(b.volume for b in config.robot.bodies)
    np.testing.assert_allclose(tw.data.xfrc_applied[:, 2].sum(), WATER * G * volume, rtol=1e-12)


def test_stokes_skips_only_faces_that_feel_nothing() -> None:
    """Stokes skips a face whose every point moves out of the fluid (its largest V_n, bounded
    on the box around its points, is negative): the forces equal, to the last bit, those of
    the kernel visiting every point (a zero current turns the skip off), over random
    motions of the humanoid's 15 bodies, in which about half the faces move out."""
    tw = TwinHardware(load_config(ROOT / "config" / "humanoid.yaml"))
    tw.open()
    fl, d = tw.fluid, tw.data
    assert fl is not None and fl.law == 0  # stokes
    assert len(fl.face_points) - 1 == 6 * 15 and np.all(np.diff(fl.body_faces) == 6)
    rng = np.random.default_rng(7)
    skipped = 0
    for _ in range(20):
        d.qvel[:] = rng.normal(size=tw.model.nv)
        mujoco.mj_step1(tw.model, d)
        fl.flow[:] = 0.0
        fl.apply(d.xpos, d.xmat, d.xipos, d.cvel, d.subtree_com, d.xfrc_applied, True)
        every_point = d.xfrc_applied.copy()
        fl.apply(d.xpos, d.xmat, d.xipos, d.cvel, d.subtree_com, d.xfrc_applied, False)
        np.testing.assert_array_equal(d.xfrc_applied, every_point)
        skipped += sum(_face_moves_out(fl, d, tw, f) for f in range(len(fl.face_mid)))
    assert 0.3 * 20 * 90 < skipped < 0.7 * 20 * 90


def _face_moves_out(fl: Any, d: mujoco.MjData, tw: TwinHardware, f: int) -> bool:
    """Whether every quadrature point of face ``f`` moves out of the fluid (V_n < 0)."""
    b = int(np.searchsorted(fl.body_faces, f, side="right") - 1)
    pts = slice(fl.face_points[f], fl.face_points[f + 1])
    R = d.xmat[tw._body_ids[b]].reshape(3, 3)
    world = d.xpos[tw._body_ids[b]] + fl.panels.centers[pts] @ R.T
    c = d.subtree_com[tw._root_body]
    w, v = d.cvel[tw._body_ids[b], :3], d.cvel[tw._body_ids[b], 3:]
    vel = v + np.cross(w, world - c)
    return bool(np.all((vel @ R) @ fl.panels.normals[fl.face_points[f]] < 0))
