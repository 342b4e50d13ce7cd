"""MJCF generated from the robot description: one box geom per body, hinges, motors."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from collections.abc import Iterable

from controller.config.robot import ROOT_JOINT_NAME, Body, Robot
from controller.config.schema import Config

ROOT_JOINT = ROOT_JOINT_NAME  # the free joint: no hinge may take its name


def _vec(values: Iterable[float]) -> str:
    return " ".join(f"{v:.9g}" for v in values)


def build_mjcf(config: Config) -> str:
    """Return the MJCF text of the twin for ``config``.

    A robot without servos gets the muscle layer's PD servos as MuJoCo position actuators
    (control = desired angle); a servo robot gets torque motors that the twin's servo model
    drives.

    MuJoCo's own fluid model is switched on only for ``fluid.model: mujoco``; for the other
    laws the twin applies its per-face drag and buoyancy itself every physics step.
    Contacts are off: the swimmer floats in an unbounded fluid and its limbs may pass through
    each other, as in the paper.
    """
    robot = config.robot
    fluid = config.fluid
    builtin = fluid.model == "mujoco"
    root = ET.Element("mujoco", model=robot.name)
    ET.SubElement(root, "compiler", angle="radian", autolimits="true")
    option = ET.SubElement(
        root,
        "option",
        timestep=f"{config.sim.timestep:.9g}",
        integrator=config.sim.integrator,
        gravity="0 0 -9.81",
        density=f"{fluid.density:.9g}" if builtin else "0",
        viscosity=f"{fluid.dynamic_viscosity:.9g}" if builtin else "0",
    )
    ET.SubElement(option, "flag", contact="disable")
    if builtin and fluid.flow.kind == "uniform":
        option.set("wind", _vec(fluid.flow.velocity))
    ET.SubElement(ET.SubElement(root, "visual"), "global", offwidth="1280", offheight="720")
    default = ET.SubElement(root, "default")
    geom_default = ET.SubElement(default, "geom", contype="0", conaffinity="0", rgba=".8 .6 .4 1")
    if builtin:
        geom_default.set("fluidshape", "ellipsoid")

    world = ET.SubElement(root, "worldbody")
    ET.SubElement(world, "light", pos="0 0 4", dir="0 0 -1", directional="true")
    elements: dict[str, ET.Element] = {}
    for body in robot.bodies:
        parent = world if body.parent is None else elements[body.parent]
        elements[body.name] = _body_element(parent, robot, body)

    actuators = ET.SubElement(root, "actuator")
    for hinge in robot.hinges:
        lim = f"{hinge.torque_limit:.9g}"
        if config.bus is not None:  # servos: the twin's servo model sets the motor torque
            ET.SubElement(
                actuators, "motor", name=hinge.name, joint=hinge.name, ctrlrange=f"-{lim} {lim}"
            )
            continue
        # the muscle layer's PD, tau = kp (ctrl - q) - kd dq, evaluated by MuJoCo at every
        # physics step (kd treated implicitly by implicitfast), ctrl = desired angle (rad)
        ET.SubElement(
            actuators,
            "position",
            name=hinge.name,
            joint=hinge.name,
            kp=f"{hinge.kp:.9g}",
            kv=f"{hinge.kd:.9g}",
            ctrlrange=_vec(math.radians(a) for a in hinge.range_deg),
            forcerange=f"-{lim} {lim}",
        )
    ET.indent(root)
    return ET.tostring(root, encoding="unicode")


def _body_element(parent: ET.Element, robot: Robot, body: Body) -> ET.Element:
    el = ET.SubElement(parent, "body", name=body.name, pos=_vec(body.anchor))
    if body.joint is None:
        ET.SubElement(el, "freejoint", name=ROOT_JOINT)
    else:
        for h in body.joint.hinges:
            ET.SubElement(
                el,
                "joint",
                name=h.name,
                type="hinge",
                axis=_vec(h.axis),
                range=_vec(math.radians(a) for a in h.range_deg),
                armature=f"{h.armature:.9g}",
                damping=f"{h.damping:.9g}",
            )
    ET.SubElement(
        el,
        "geom",
        name=body.name,
        type="box",
        pos=_vec(body.center),
        size=_vec(s / 2 for s in body.size),
        mass=f"{robot.mass_of(body):.9g}",
    )
    return el
