"""The PD law, its torque limits and the clamping of targets to joint limits."""

from __future__ import annotations

import numpy as np

from controller.stroke.pd import PDGains


def gains() -> PDGains:
    return PDGains(
        kp=np.array([100.0, 10.0]),
        kd=np.array([5.0, 1.0]),
        torque_limit=np.array([50.0, 3.0]),
        lower=np.array([-1.0, 0.0]),
        upper=np.array([1.0, 2.0]),
    )


def test_pd_law() -> None:
    tau = gains().torque(np.array([0.2, 1.0]), np.array([0.0, 1.1]), np.array([1.0, -0.5]))
    np.testing.assert_allclose(tau, [100 * 0.2 - 5 * 1.0, 10 * (-0.1) + 1 * 0.5])


def test_torque_saturates() -> None:
    tau = gains().torque(np.array([1.0, 2.0]), np.array([-1.0, 0.0]), np.zeros(2))
    np.testing.assert_allclose(tau, [50.0, 3.0])
    tau = gains().torque(np.array([-1.0, 0.0]), np.array([1.0, 2.0]), np.zeros(2))
    np.testing.assert_allclose(tau, [-50.0, -3.0])


def test_targets_clamped_to_joint_limits() -> None:
    g = gains()
    np.testing.assert_allclose(g.clamp_angles(np.array([5.0, -5.0])), [1.0, 0.0])
    tau = g.torque(np.array([5.0, 0.0]), np.array([0.9, 0.0]), np.zeros(2))
    np.testing.assert_allclose(tau[0], 100 * (1.0 - 0.9))
