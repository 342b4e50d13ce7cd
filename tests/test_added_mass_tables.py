"""Added mass against the potential-flow tables (DNV-RP-H103 Tables A-1/A-2, Newman's
*Marine Hydrodynamics* Table 4.2): a cube and a plate in translation, a strip turning about
its long axis, and a robot of one body that carries its added mass."""

from __future__ import annotations

import math

import pytest

from controller.interfaces import F64
from tests.helpers import WATER, box_config, twin_at_rest
from twin.added_mass import body_added_mass
from twin.panels import box_panels

G = 9.81


def added(size: tuple[float, float, float]) -> F64:
    """The 6x6 added-mass matrix of a box of ``size`` (m) about its centre, body frame."""
    body = box_config(size, WATER).robot.bodies[0]
    return body_added_mass(body, box_panels(size, (0.0, 0.0, 0.0), 2), 0, WATER)


def test_cube_in_translation() -> None:
    """Table A-2, square prisms at b/a = 1: 0.68 rho a³ along every axis (the plate model
    gave 0.579 pi/4 = 0.455 rho a³, 0.67x)."""
    a = 0.1
    A = added((a, a, a))
    for i in (3, 4, 5):
        assert A[i, i] == pytest.approx(0.68 * WATER * a**3, rel=0.10)


def test_thin_plate_broadside() -> None:
    """Table A-2, rectangular plates: C_A at b/a = 4/3 is 0.658 (between 0.642 at 1.25 and
    0.690 at 1.5), m = C_A rho pi (a/2)² b for a 0.3 x 0.4 m plate 2 mm thick."""
    A = added((0.4, 0.3, 0.002))
    c_a = 0.642 + (0.690 - 0.642) * (4 / 3 - 1.25) / 0.25
    assert A[5, 5] == pytest.approx(c_a * WATER * math.pi * 0.15**2 * 0.4, rel=0.10)


def test_strip_turning_about_its_long_axis() -> None:
    """A 1 m x 5 cm strip (2 mm thick) turning about its length: the two-dimensional flat
    plate's pi/8 rho a⁴ a metre (a the half-chord; Newman Table 4.2, DNV Table A-1), within
    10%. Points on their panel positions gave strip theory's m_a c²/12: 2.60x."""
    A = added((1.0, 0.05, 0.002))
    expected = math.pi / 8 * WATER * 0.025**4 * 1.0
    assert A[0, 0] == pytest.approx(expected, rel=0.10)


def test_a_one_body_robot_falls_broadside_with_its_added_mass() -> None:
    """A lone plate of water's density, weight alone (no buoyancy, no drag): a = g m / (m +
    m_a) with the plate's tabulated m_a. A robot of one body was refused before."""
    size = (0.4, 0.3, 0.01)
    fluid = {"model": "quadratic", "added_mass": True, "buoyancy": False,
             "drag_coefficient": 0.0, "skin_friction": 0.0}  # fmt: skip
    tw = twin_at_rest(box_config(size, WATER, fluid))
    assert tw.added is not None
    tw.arm()
    for _ in range(200):
        tw.step()
    m = float(tw.model.body_subtreemass[1])
    m_a = float(added(size)[5, 5])
    assert m_a > 10 * m  # the water, not the plate, sets the pace
    assert tw.data.qvel[2] / tw.data.time == pytest.approx(-G * m / (m + m_a), rel=1e-3)
