"""controller.quaternions against rotation matrices built independently (w, x, y, z order)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from controller.quaternions import (
    IDENTITY,
    conjugate,
    heading_of,
    normalised,
    quat_matrix,
    quat_mul,
    quat_rotate,
    yaw_quat,
)


def _axis_angle(axis: tuple[float, float, float], angle: float) -> np.ndarray:
    u = np.array(axis) / np.linalg.norm(axis)
    return np.concatenate(([math.cos(angle / 2)], math.sin(angle / 2) * u))


def _rodrigues(axis: tuple[float, float, float], angle: float) -> np.ndarray:
    """The rotation matrix by ``angle`` about ``axis``, from Rodrigues' formula."""
    u = np.array(axis) / np.linalg.norm(axis)
    k = np.array([[0, -u[2], u[1]], [u[2], 0, -u[0]], [-u[1], u[0], 0]])
    out: np.ndarray = np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * k @ k
    return out


CASES = [((1.0, 0.0, 0.0), 0.3), ((0.0, 1.0, 0.0), -1.2), ((0.0, 0.0, 1.0), 2.5),
         ((1.0, -2.0, 0.5), 0.9)]  # fmt: skip


def test_identity_leaves_vectors_and_products_alone() -> None:
    one = np.array(IDENTITY)
    q = _axis_angle((1.0, 2.0, 3.0), 0.7)
    np.testing.assert_allclose(quat_mul(one, q), q, atol=1e-15)
    np.testing.assert_allclose(quat_mul(q, one), q, atol=1e-15)
    np.testing.assert_allclose(quat_rotate(one, np.array([0.3, -1.0, 2.0])), [0.3, -1.0, 2.0])
    np.testing.assert_allclose(quat_matrix(one), np.eye(3))


@pytest.mark.parametrize(("axis", "angle"), CASES)
def test_rotation_of_a_vector_matches_the_rotation_matrix(
    axis: tuple[float, float, float], angle: float
) -> None:
    q, v = _axis_angle(axis, angle), np.array([0.4, -0.7, 1.3])
    R = _rodrigues(axis, angle)
    np.testing.assert_allclose(quat_matrix(q), R, atol=1e-12)
    np.testing.assert_allclose(quat_rotate(q, v), R @ v, atol=1e-12)


def test_composition_rotates_by_the_right_factor_first() -> None:
    """quat_mul(a, b) is "b, then a": its matrix is R_a R_b (not R_b R_a)."""
    (ax_a, an_a), (ax_b, an_b) = ((1.0, -2.0, 0.5), 0.9), ((0.3, 1.0, -0.8), -1.4)
    a, b = _axis_angle(ax_a, an_a), _axis_angle(ax_b, an_b)
    Ra, Rb = _rodrigues(ax_a, an_a), _rodrigues(ax_b, an_b)
    np.testing.assert_allclose(quat_matrix(quat_mul(a, b)), Ra @ Rb, atol=1e-12)
    assert not np.allclose(Ra @ Rb, Rb @ Ra)  # the order is observable
    stacked = quat_mul(np.stack([a, b]), np.stack([b, a]))  # arrays broadcast row by row
    np.testing.assert_allclose(quat_matrix(stacked[1]), Rb @ Ra, atol=1e-12)


def test_conjugate_inverts_and_normalised_has_unit_norm() -> None:
    q = _axis_angle((0.2, 1.0, -0.4), 1.1)
    np.testing.assert_allclose(quat_mul(q, conjugate(q)), IDENTITY, atol=1e-15)
    n = normalised(3.0 * q)
    assert float(np.linalg.norm(n)) == pytest.approx(1.0, abs=1e-15)
    np.testing.assert_allclose(n, q, atol=1e-15)
    with pytest.raises(ValueError, match="norm 0"):
        normalised(np.zeros(4))


def test_yaw_and_heading_are_inverse() -> None:
    for angle in (-3.0, -0.5, 0.0, 1.0, 3.1):
        q = yaw_quat(angle)
        np.testing.assert_allclose(quat_matrix(q), _rodrigues((0.0, 0.0, 1.0), angle), atol=1e-12)
        assert heading_of(q) == pytest.approx(angle, abs=1e-12)
